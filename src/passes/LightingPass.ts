import * as THREE from 'three';
import { raySteps, type DemoState, type View } from '../state';
import { FullscreenPass, kReader } from './FullscreenPass';
import type { GeometryPass } from './GeometryPass';
import { MAX_TRACERS } from '../ReferenceRunner';
import { SWEEP_STRIDE } from '../reference';

/** The sky's colour (linear 0.05, 0.055, 0.065), sRGB-encoded, and the AO views' white. */
const BACKGROUND_SRGB = new THREE.Color(0.05, 0.055, 0.065).convertLinearToSRGB();
const WHITE = new THREE.Color(1, 1, 1);

const VIEW_INDEX: Record<View, number> = { lit: 0, ao: 1, 'ao-raw': 1, normal: 2, depth: 3, albedo: 4, error: 5, samples: 6 };

/** Lighting stage (seed 2.2.4): deferred Blinn-Phong with AO on the ambient term, and the debug views. */
export class LightingPass extends FullscreenPass {
  private readonly lightWorld = new THREE.Vector3();
  private readonly size = new THREE.Vector2();
  /** The scene's background texture or cube map, which three draws under the lit quad (render); empty otherwise. */
  private readonly backdrop = new THREE.Scene();

  constructor(gbuffer: GeometryPass) {
    super('lighting', 'lighting.frag.glsl', {
      ...gbuffer.uniforms,
      tAlbedo: { value: gbuffer.albedo },
      tMask: { value: gbuffer.mask },
      tAO: { value: null },
      tReference: { value: null },
      referenceKnown: { value: new Array<number>(MAX_TRACERS).fill(0) },
      referenceParts: { value: 1 },
      tCompare: { value: null },
      split: { value: -1 },
      radius: { value: 1 },
      adaptive: { value: true },
      viewHeight: { value: 1 },
      steps: { value: 4 },
      lightPosition: { value: new THREE.Vector3() },
      lightColor: { value: new THREE.Color() },
      lightLinear: { value: 0.09 },
      lightQuadratic: { value: 0.032 },
      ambient: { value: 0.3 },
      power: { value: 1 },
      shininess: { value: 32 },
      depthMax: { value: 1 },
      sky: { value: new THREE.Color() },
    }, { VIEW: 0, SPLIT: 0, BACKDROP: 0, WRITE_DEPTH: 0, REFERENCE_SWEEP: 0, REFERENCE_PARTS: MAX_TRACERS, SWEEP_STRIDE, AO_READ: 'aoReadDirect', COMPARE_READ: 'aoReadDirect' });
  }

  /**
   * `depthMax` maps the depth view to [0, 1]: the far side of the scene's bounds. The sky
   * is the scene's background (`scene.background`) where one is set: a colour, or a texture
   * or cube map as three draws it (its blurriness, intensity and rotation too).
   */
  update(s: DemoState, camera: THREE.Camera, depthMax: number, scene: THREE.Object3D): void {
    const u = this.material.uniforms;
    const view = VIEW_INDEX[s.view];
    const sc = scene as THREE.Scene;
    const background = sc.isScene ? sc.background : null;
    // the AO views' sky is white (K = 1), whatever the scene's background
    const texture = view !== 1 && (background as THREE.Texture | null)?.isTexture ? background as THREE.Texture : null;
    this.backdrop.background = texture;
    if (texture) {
      this.backdrop.backgroundBlurriness = sc.backgroundBlurriness;
      this.backdrop.backgroundIntensity = sc.backgroundIntensity;
      this.backdrop.backgroundRotation.copy(sc.backgroundRotation);
    }
    this.keepsBackground = texture !== null;
    // the split flag is render's to set: resetting it here recompiled the split view's program twice a frame
    // each view (and the split view) compiles to a program of its own
    this.setDefines({ VIEW: view, BACKDROP: Number(texture !== null) });
    // the sky: white in the AO views, else the background colour; sRGB-encoded here once,
    // not per pixel, and the same value clears what a bounded draw leaves out
    const sky = u.sky.value as THREE.Color;
    if (view === 1) sky.copy(WHITE);
    else if ((background as THREE.Color | null)?.isColor) sky.copy(background as THREE.Color).convertLinearToSRGB();
    else sky.copy(BACKGROUND_SRGB);
    this.background = [sky.r, sky.g, sky.b, 1];
    u.lightPosition.value.copy(this.lightWorld.fromArray(s.light).applyMatrix4(camera.matrixWorldInverse));
    u.lightColor.value.set(s.lightColor);
    u.lightLinear.value = s.linear;
    u.lightQuadratic.value = s.quadratic;
    u.ambient.value = s.ambient;
    u.power.value = s.power;
    u.shininess.value = s.shininess;
    u.depthMax.value = depthMax;
    u.radius.value = s.radius;
    u.adaptive.value = s.adaptive;
    u.steps.value = raySteps(s, s.method === 'saao' ? 'saao' : 'ssao');
  }

  /** The render size: the G-buffer's, against which the AO texture's size is read (kReader). */
  setSize(w: number, h: number): void {
    this.size.set(w, h);
    this.material.uniforms.viewHeight.value = h;
  }

  /**
   * `known`: per part of `reference`'s pixels (ReferencePart), how many in its order have
   * rays (the error view shows the others in greys); null when all have.
   * `compare`, when given, is the K right of `split` (a fraction of the width); `camera`
   * draws the backdrop. `depth`: the canvas's depth buffer gets the scene's depth (the
   * G-buffer's), for the points, lines and sprites three draws over this (OverlayPass);
   * else the depth is left alone.
   */
  render(renderer: THREE.WebGLRenderer, camera: THREE.Camera, ao: THREE.Texture, reference: THREE.Texture, known: readonly number[] | null, compare: THREE.Texture | null, split: number,
    bounds: THREE.Vector4 | null, depth = false): void {
    const u = this.material.uniforms;
    // the depth test must be on for a depth write; Always, so the quad writes every pixel's
    this.material.depthTest = this.material.depthWrite = depth;
    this.material.depthFunc = THREE.AlwaysDepth;
    u.tAO.value = ao;
    u.tReference.value = reference;
    if (known) {
      u.referenceParts.value = known.length;
      (u.referenceKnown.value as number[]).splice(0, known.length, ...known);
    }
    u.tCompare.value = compare ?? ao;
    u.split.value = split;
    // how each K is read at this size (kReader), compiled in
    this.setDefines({
      SPLIT: Number(compare !== null),
      // the error view's test of which pixels have rays, only while some have none (and
      // only in that view, so that no other view compiles a program for it)
      REFERENCE_SWEEP: Number(known !== null && this.material.defines.VIEW === VIEW_INDEX.error),
      WRITE_DEPTH: Number(depth),
      AO_READ: kReader(ao, this.size.x, this.size.y),
      COMPARE_READ: kReader(compare ?? ao, this.size.x, this.size.y),
    });
    renderer.setRenderTarget(null);
    // outside the shaded rectangle, and on its sky, nothing: the far plane's depth
    if (depth) renderer.clear(false, true, false);
    // the background texture first, over the whole canvas; the lit quad leaves its sky pixels
    if (this.backdrop.background) renderer.render(this.backdrop, camera);
    this.draw(renderer, null, bounds);
  }
}
