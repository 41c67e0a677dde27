import * as THREE from 'three';
import type { DemoState } from '../state';
import { FullscreenPass } from './FullscreenPass';
import type { GeometryPass } from './GeometryPass';

/** Rays per pixel per frame, steps per ray, and the total at which it stops. */
const RAYS = 8, STEPS = 24, TOTAL = 256;

const accumTarget = () => new THREE.WebGLRenderTarget(1, 1, {
  type: THREE.FloatType, minFilter: THREE.NearestFilter, magFilter: THREE.NearestFilter, depthBuffer: false, generateMipmaps: false,
});

/**
 * The depth-buffer reference on the GPU: rays marched against the G-buffer with thickness
 * R, accumulated over frames until TOTAL rays per pixel. Any change of view restarts it.
 */
export class DepthReferencePass extends FullscreenPass {
  private read = accumTarget();
  private write = accumTarget();
  private key = '';
  private frame = 0;
  /** Rays per pixel so far. */
  samples = 0;

  constructor(gbuffer: GeometryPass) {
    super('reference-depth', 'reference-depth.frag.glsl', {
      ...gbuffer.uniforms,
      tAccum: { value: null },
      radius: { value: 1 },
      thickness: { value: 1 },
      rays: { value: RAYS },
      steps: { value: STEPS },
      frame: { value: 0 },
      reset: { value: true },
      tBack: { value: null },
    }, { BACK_LAYER: 0 });
  }

  get done(): boolean { return this.samples >= TOTAL; }
  /** K so far in the red channel. */
  get texture(): THREE.Texture { return this.read.texture; }

  setSize(w: number, h: number): void {
    this.read.setSize(w, h);
    this.write.setSize(w, h);
    this.key = '';
  }

  /** Starts over at the next frame: the G-buffer's meshes changed, or the sum was lost with the context. */
  restart(): void {
    this.key = '';
  }

  /**
   * Takes this frame's view; returns whether render adds rays to it (not once done). A new
   * camera, radius, G-buffer format, scene or back layer starts over (restart for edits of
   * the scene). `back`: the back layer (GeometryPass.backDepth, state backdepth), which the
   * thickness test then reads. `empty`: no pixel has geometry (Pipeline.noGeometry), so
   * every pixel is open and the sum is complete at once, with no ray marched (it ran its
   * TOTAL / RAYS frames over the sky).
   */
  prepare(renderer: THREE.WebGLRenderer, s: DemoState, camera: THREE.Camera, back: THREE.Texture | null, empty: boolean): boolean {
    const key = [...camera.matrixWorld.elements, ...camera.projectionMatrix.elements, s.radius, s.thickness, s.precision, s.scene, s.model, back !== null].join(',');
    if (key !== this.key) {
      this.key = key;
      this.samples = 0;
      this.frame = 0;
    }
    if (this.done) return false;
    if (empty) {
      // what the shader's TOTAL rays sum to where there is no geometry: K 1, count TOTAL
      renderer.setRenderTarget(this.read);
      (renderer.getContext() as WebGL2RenderingContext).clearBufferfv(WebGL2RenderingContext.COLOR, 0, [1, TOTAL, 0, 1]);
      this.samples = TOTAL;
      return false;
    }
    const u = this.material.uniforms;
    u.reset.value = this.frame === 0;
    u.tAccum.value = this.read.texture;
    u.tBack.value = back;
    this.setDefines({ BACK_LAYER: Number(back !== null) });
    u.radius.value = s.radius;
    u.thickness.value = s.thickness * s.radius;
    return true;
  }

  /** Adds a frame of rays to the view of the last prepare that returned true. */
  render(renderer: THREE.WebGLRenderer): void {
    this.material.uniforms.frame.value = ++this.frame;
    this.draw(renderer, this.write);
    [this.read, this.write] = [this.write, this.read];
    this.samples += RAYS;
  }

  /** Frees the targets' GPU memory (and the sum so far); allocated again when next drawn. */
  release(): void {
    this.read.dispose();
    this.write.dispose();
    this.key = '';
  }

  dispose(): void {
    super.dispose();
    this.read.dispose();
    this.write.dispose();
  }
}
