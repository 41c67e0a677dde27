import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

/** The up of a level camera (roll 0), whatever the camera's own `up` says. */
export const WORLD_UP = new THREE.Vector3(0, 1, 0);

const MOVE_KEYS: Record<string, [number, number, number]> = {
  KeyW: [0, 0, 1], ArrowUp: [0, 0, 1], KeyS: [0, 0, -1], ArrowDown: [0, 0, -1],
  KeyA: [-1, 0, 0], ArrowLeft: [-1, 0, 0], KeyD: [1, 0, 0], ArrowRight: [1, 0, 0],
  KeyE: [0, 1, 0], KeyQ: [0, -1, 0],
};

/**
 * The seed's controls, adapted so the panel needs no modifier key: drag on the canvas
 * to rotate (right-drag or two fingers to pan), wheel or pinch to zoom, WASD/arrows to
 * move, Q/E down/up. Keys are ignored while a panel input has focus.
 */
export class CameraControls {
  readonly orbit: OrbitControls;
  private readonly held = new Set<string>();
  private readonly forward = new THREE.Vector3();
  private readonly right = new THREE.Vector3();
  private readonly move = new THREE.Vector3();
  private readonly delta = new THREE.Vector3();
  /** Turn about the line of sight, radians, kept while the camera orbits (the state's `roll`). */
  roll = 0;
  private readonly level = new THREE.Matrix4();
  private readonly worldQuat = new THREE.Quaternion();
  private readonly levelUp = new THREE.Vector3();
  private readonly up = new THREE.Vector3();
  private readonly back = new THREE.Vector3();

  constructor(private readonly camera: THREE.PerspectiveCamera, element: HTMLElement, onChange: () => void) {
    this.orbit = new OrbitControls(camera, element);
    this.orbit.enableDamping = false;
    // the orbit turns the camera level (lookAt): its roll is put back before the change is taken
    this.orbit.addEventListener('change', () => { this.applyRoll(); onChange(); });
    window.addEventListener('keydown', this.onKeyDown);
    window.addEventListener('keyup', this.onKeyUp);
    window.addEventListener('blur', this.onBlur);
  }

  private onKeyDown = (e: KeyboardEvent) => {
    const t = e.target as HTMLElement | null;
    if (t && (t.tagName === 'INPUT' || t.tagName === 'SELECT' || t.tagName === 'TEXTAREA')) return;
    if (e.code in MOVE_KEYS && !e.ctrlKey && !e.metaKey && !e.altKey) {
      this.held.add(e.code);
      e.preventDefault();
    }
  };

  private onKeyUp = (e: KeyboardEvent) => { this.held.delete(e.code); };
  private onBlur = () => { this.held.clear(); };

  /** True while a movement key is held (the loop must keep drawing). */
  get moving(): boolean { return this.held.size > 0; }

  /** Moves camera and target together for held keys; returns true if anything moved. */
  update(dt: number): boolean {
    if (!this.held.size) return false;
    this.move.set(0, 0, 0);
    for (const code of this.held) {
      const [x, y, z] = MOVE_KEYS[code];
      this.move.x += x; this.move.y += y; this.move.z += z;
    }
    this.camera.getWorldDirection(this.forward);
    this.right.crossVectors(this.forward, this.camera.up).normalize();
    // half the distance to the orbit target per second: the view's own scale, whatever the
    // scene's (one built through window.demo 200 times the loaded one's size crept at the
    // loaded scene's speed); a frame over 0.1 s moves as one of 0.1 s, not in a jump
    const step = 0.5 * this.camera.position.distanceTo(this.orbit.target) * Math.min(dt, 0.1);
    const delta = this.delta.set(0, 0, 0)
      .addScaledVector(this.right, this.move.x * step)
      .addScaledVector(this.camera.up, this.move.y * step)
      .addScaledVector(this.forward, this.move.z * step);
    this.camera.position.add(delta);
    this.orbit.target.add(delta);
    this.orbit.update();
    return true;
  }

  /** Places the camera and its orbit target, turned by `roll` radians about the line of sight. */
  set(px: number, py: number, pz: number, tx: number, ty: number, tz: number, roll = 0): void {
    this.roll = roll;
    this.camera.position.set(px, py, pz);
    this.orbit.target.set(tx, ty, tz);
    this.orbit.update();
    this.applyRoll();
  }

  private applyRoll(): void {
    this.level.lookAt(this.camera.position, this.orbit.target, WORLD_UP);
    this.camera.quaternion.setFromRotationMatrix(this.level);
    if (this.roll) this.camera.rotateZ(this.roll);
  }

  /**
   * The camera's turn about its line of sight, radians: the angle from the up of the level
   * pose (looking at the target with the world's +y up) to the camera's own, signed about
   * its local z. A camera given another `up` and turned by lookAt is a roll too.
   */
  measureRoll(): number {
    this.level.lookAt(this.camera.position, this.orbit.target, WORLD_UP);
    // the level pose's up: its rotation's y column
    this.levelUp.setFromMatrixColumn(this.level, 1);
    const q = this.camera.getWorldQuaternion(this.worldQuat);
    this.up.set(0, 1, 0).applyQuaternion(q);
    this.back.set(0, 0, 1).applyQuaternion(q);
    const cos = this.levelUp.dot(this.up);
    return Math.atan2(this.levelUp.cross(this.up).dot(this.back), cos);
  }

  dispose(): void {
    this.orbit.dispose();
    window.removeEventListener('keydown', this.onKeyDown);
    window.removeEventListener('keyup', this.onKeyUp);
    window.removeEventListener('blur', this.onBlur);
  }
}
