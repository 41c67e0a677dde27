import * as THREE from 'three';
import { unrollCalls } from '../include';
import { backLayer, rayCount, raySteps, type DemoState } from '../state';
import { projectedPixels } from '../viewRay';
import { AOTargetPass } from './FullscreenPass';
import type { GeometryPass } from './GeometryPass';
import type { Noise } from './Noise';

/**
 * Base of the two AO estimators (SSAO, the SAAO axes): the uniforms of
 * common/occlusion.glsl and common/adaptive.glsl, set from the state. `moments` (where
 * fp32 filters): K goes out as moments keyed by its surface (aoOutput, AO_MOMENTS), for
 * the blurs over moments (BlurPass `moments`); else with its surface (aoPack).
 */
export class OcclusionPass extends AOTargetPass {
  constructor(stage: string, fragment: string, private readonly method: 'ssao' | 'saao', gbuffer: GeometryPass, noise: Noise,
    moments: boolean, uniforms: Record<string, THREE.IUniform>, defines: Record<string, string | number> = {}) {
    super(stage, fragment, {
      ...gbuffer.uniforms,
      ...noise.uniforms,
      // its own: the G-buffer's depth, or at half resolution its downsampled copy (Pipeline)
      tDepth: { value: gbuffer.uniforms.tDepth.value },
      radius: { value: 0.5 },
      bias: { value: 0.01 },
      thickness: { value: 1 },
      steps: { value: 4 },
      adaptive: { value: true },
      viewHeight: { value: 1 },
      ...uniforms,
    }, { RANGE_TEST: 0, BACK_LAYER: 0, AO_MOMENTS: Number(moments), AO_UNROLL: 0, AO_TAP_CODE: '', AO_RAY_CODE: '', ...defines });
    // marked so for kReader; the Pipeline filters it with the other AO targets
    this.target.texture.userData.moments = moments;
    // with a mask (setMask) and `bounds`, the depth test passes where it holds geometry (fullscreen.vert.glsl)
    this.material.depthWrite = false;
    this.material.depthFunc = THREE.GreaterDepth;
  }

  /**
   * With `bounds`, shades only the pixels where `mask`, a depth texture at the AO size (1
   * on the background: GeometryPass.mask, DepthDownsamplePass.mask), holds geometry: the depth
   * test drops the background before the shader runs, and the target is cleared to what
   * the shader writes there (FullscreenPass.draw), so K is the same. SwiftShader runs every
   * branch for every pixel and skips only a loop whose pixels are all done; the depth test
   * skips the rest of a background pixel's work too, as the unrolled code needs (measured
   * on city, 54 % sky, with the taps unrolled: the SSAO pass 36.7 ms unmasked, 32.2 masked).
   */
  setMask(mask: THREE.DepthTexture): void {
    if (this.target.depthTexture === mask) return;
    this.target.depthTexture = mask;
    this.target.depthBuffer = true;
  }

  /** A mask is set and `bounds` on (update): the depth test skips the background. */
  protected get masked(): boolean {
    return this.material.depthTest && Boolean(this.target.depthTexture);
  }

  setSize(w: number, h: number): void {
    super.setSize(w, h);
    this.material.uniforms.viewHeight.value = h;
  }

  /** The depth texture the taps read: the G-buffer's, or its copy at the AO size. */
  setDepth(t: THREE.Texture): void {
    this.material.uniforms.tDepth.value = t;
  }

  /**
   * Whether every pixel of the frame takes the full `steps` taps per ray: adaptive taps
   * off, or R projected at depthMax (no visible point lies deeper) covering at least
   * `steps` AO pixels. Only then are the taps unrolled (update): where some pixels
   * take fewer, the loop's early exit saves their work, and straight-line code cannot
   * skip any (measured on city with R = 0.05: 21 ms looped against 34 unrolled).
   */
  fullTaps(s: DemoState, depthMax: number): boolean {
    if (!s.adaptive) return true;
    const u = this.material.uniforms;
    return projectedPixels(s.radius, u.cameraProjectionMatrix.value, u.cameraOrtho.value, u.viewHeight.value, depthMax) >= raySteps(s, this.method);
  }

  /** Whether the last update unrolled the rays and taps (state `unroll`, fullTaps). */
  unrolled = false;

  /**
   * `depthMax`: no visible point lies deeper (for the choice of unrolled code). Unrolled,
   * the stage's rays and each ray's taps are straight-line code: AO_RAY_CODE repeats the
   * stage's AO_RAY(i) macro for its rays, AO_TAP_CODE common/occlusion.glsl's AO_TAP(k),
   * a program per ray and tap count (three's SSAOPass and N8AO compile their sample counts
   * in too). The same K either way.
   */
  update(s: DemoState, depthMax = Infinity): void {
    const u = this.material.uniforms;
    const steps = raySteps(s, this.method);
    u.radius.value = s.radius;
    u.bias.value = s.bias;
    u.thickness.value = s.thickness;
    u.steps.value = steps;
    u.adaptive.value = s.adaptive;
    // the background is skipped with `bounds` (as its screen rectangle is), where a mask is set
    this.material.depthTest = s.bounds;
    this.unrolled = s.unroll && this.fullTaps(s, depthMax);
    this.setDefines({
      RANGE_TEST: Number(s.occlusion === 'range'),
      // tDepth is then DepthDownsamplePass's RGBA copy with the back layer (Pipeline)
      BACK_LAYER: Number(backLayer(s)),
      AO_UNROLL: Number(this.unrolled),
      AO_RAY_CODE: this.unrolled ? unrollCalls('AO_RAY', rayCount(s, this.method)) : '',
      AO_TAP_CODE: this.unrolled ? unrollCalls('AO_TAP', steps) : '',
    });
  }
}
