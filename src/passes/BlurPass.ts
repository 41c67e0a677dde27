import * as THREE from 'three';
import type { DemoState } from '../state';
import { pairedTaps, unitSum } from '../kernel';
import { unrollCalls } from '../include';
import { projectedPixels } from '../viewRay';
import { FullscreenPass, aoTarget, momentsTarget } from './FullscreenPass';
import type { GeometryPass } from './GeometryPass';

/** Separable blur kernels: the centre's weight, the other taps' offsets in texels and weights. */
const KERNELS = {
  /** SSAO (seed 2.2.3): a box over the 4x4 noise tile, offsets -2..1 on each axis. */
  box: { centre: 1, offsets: [-2, -1, 1], weights: [1, 1, 1] },
  /** SAAO (seed 2.3): learnopengl's 9-tap Gaussian. */
  gaussian: {
    centre: 0.227027,
    offsets: [-4, -3, -2, -1, 1, 2, 3, 4],
    weights: [0.016216, 0.054054, 0.1216216, 0.1945946, 0.1945946, 0.1216216, 0.054054, 0.016216],
  },
};

/**
 * R's length on screen, AO pixels, from which each kernel is drawn whole: under it the box
 * fades to a 2x2 block, the Gaussian to a binomial (blur.frag.glsl, BLUR_FADE_FROM, where
 * they were measured). With R at least this long at the frame's deepest pixel, no pixel
 * fades, and the fade is compiled out (BLUR_FADE 0; K the same but for float rounding:
 * the sum of K on bunny's default view 859219.49716 both ways).
 */
const FADE_TO = { box: 8, gaussian: 16 };

/** A GLSL float literal (an integer needs its point), and an array constructor, for a define. */
const glslFloat = (x: number) => (Number.isInteger(x) ? x.toFixed(1) : String(x));
const glslFloats = (a: number[]) => `float[${a.length}](${a.map(glslFloat).join(', ')})`;

/**
 * Blur stage: one shader drawn twice, horizontally into `h`, vertically into `target`.
 * A separable bilateral: each draw fetches its kernel's taps along one axis, not taps^2.
 */
export class BlurPass extends FullscreenPass {
  private readonly h = aoTarget();
  /** The blurred K as moments (aoPackMoments: K, depth, K depth, depth^2), which the
   *  half-resolution upsample reads in one fetch (kReader): its cost in the lighting,
   *  timed against AO off in the same round, went from 15.6 to 5.7 ms at 1280x720
   *  (bunny; corner 14.3 to 4.6; 12 rounds), the blur's no more than 2 ms up (RG to RGBA) */
  readonly target = momentsTarget();
  private readonly texel = new THREE.Vector2();
  private readonly fadeTo: number;
  /** The box over moments: one draw (BLUR_MOMENTS 1) instead of two. */
  private readonly oneDraw: boolean;
  background = [1, 0, 0, 0]; // aoPackBackground

  /**
   * `pairTaps`: the input and the intermediate are bilinear-filtered, and each pair of
   * taps is one fetch (pairedTaps): the Gaussian's 8 taps off the centre become 4. Measured
   * (1280x720, 10 rounds, the two builds interleaved): blur-h 29.6 / 31.9 -> 25.2 / 25.0
   * ms on bunny, 25.4 / 26.3 -> 21.3 / 20.9 on corner, blur-v about 5 ms less too; mean
   * RMSE of SAAO 8 on the six accuracy views 0.0684 -> 0.0680 (the bilateral weights
   * judge a pair by its mean surface).
   *
   * `moments` with the box: its input holds K as moments (aoPackMoments) and is
   * bilinear-filtered, and the 4x4 box is one draw of four fetches at texel corners
   * (BLUR_MOMENTS), K fitted to the surface key instead of weighted per tap. Measured
   * (1280x720, 8 rounds, the two builds interleaved): the SSAO blur 20.1 -> 6.3 ms on
   * bunny, 21.5 -> 6.7 on corner, 11.8 -> 4.1 on city; mean RMSE of SSAO 32 on the six
   * accuracy views 0.0618 -> 0.0609, every view at or below the separable blur's. Its
   * 2x2 blocks weighted by their surface instead cost edge quality (docs/changes.md).
   * Where the blocks lie off the fitted line (more surfaces than two), the draw weighs the
   * 16 texels by key instead: 0.9-1.3 ms more at 1280x720 (README, Blur).
   *
   * `moments` with the Gaussian: its input holds K as moments too, and its two draws
   * blur the moments (paired taps, as above) without weights; the second fits K at the
   * centre's key (BLUR_MOMENTS 2). Measured (1280x720, 5 rounds, the two builds
   * interleaved): blur-h + blur-v 29.9 -> 22.6 ms on bunny, 27.8 -> 22.4 on corner; mean
   * RMSE of SAAO 8 on the six accuracy views 0.0612 -> 0.0610, every view at or below.
   */
  constructor(gbuffer: GeometryPass, kernel: keyof typeof KERNELS, pairTaps = false, moments = false) {
    const taps = pairTaps ? pairedTaps(KERNELS[kernel]) : KERNELS[kernel];
    // over moments the weights are not divided by their sum per pixel: they must sum to 1
    const k = moments ? unitSum(taps) : taps;
    super('blur', 'blur.frag.glsl', {
      ...gbuffer.uniforms,
      tAO: { value: null },
      tKey: { value: null },
      direction: { value: new THREE.Vector2() },
      blurRadius: { value: 0.5 },
    }, {
      BILATERAL: 1,
      BLUR_LAST: 0,
      BLUR_MOMENTS: moments ? (kernel === 'box' ? 1 : 2) : 0,
      BLUR_FADE: 1,
      BLUR_FADE_TO: glslFloat(FADE_TO[kernel]),
      // the kernel is compiled in: read from uniform arrays in a loop over a uniform count,
      // the box blur's two draws took 23.6 ms at 640x360 against 19.8 (bunny, 8 rounds;
      // 24.7 against 23.4 in a second run), with K unchanged
      BLUR_TAPS: k.offsets.length,
      BLUR_OFFSETS: glslFloats(k.offsets),
      BLUR_WEIGHTS: glslFloats(k.weights),
      BLUR_CENTRE: glslFloat(k.centre),
      BLUR_TAP_CODE: unrollCalls('BLUR_TAP', k.offsets.length),
    });
    this.oneDraw = moments && kernel === 'box';
    this.fadeTo = FADE_TO[kernel];
    if (pairTaps) this.h.texture.minFilter = this.h.texture.magFilter = THREE.LinearFilter;
  }

  setSize(w: number, h: number): void {
    this.h.setSize(w, h);
    this.target.setSize(w, h);
    this.texel.set(1 / w, 1 / h);
  }

  /**
   * `depthMax`: no visible point lies deeper. Where R covers FADE_TO AO pixels even there,
   * the fade is compiled out (as OcclusionPass.fullTaps unrolls the taps). On bunny's
   * default view at 1280x720, where no pixel fades, the Gaussian's two draws took 13.5 ms
   * against 15.1 with the fade computed per pixel, the box 6.5 against 6.9 (6 rounds).
   */
  update(s: DemoState, depthMax = Infinity): void {
    const u = this.material.uniforms;
    const fade = projectedPixels(s.radius, u.cameraProjectionMatrix.value, u.cameraOrtho.value, this.target.height, depthMax) < this.fadeTo;
    this.setDefines({ BILATERAL: Number(s.bilateral), BLUR_FADE: Number(fade) });
    u.blurRadius.value = s.radius;
  }

  /** The whole blur of `input` into `target`: the box over moments in one draw, else both axes' draws. */
  renderBox(renderer: THREE.WebGLRenderer, input: THREE.Texture, bounds: THREE.Vector4 | null): void {
    if (!this.oneDraw) {
      this.render(renderer, input, 0, bounds);
      this.render(renderer, input, 1, bounds);
      return;
    }
    this.material.uniforms.tAO.value = input;
    this.material.uniforms.direction.value.copy(this.texel);
    this.draw(renderer, this.target, bounds);
  }

  /** `axis` 0 blurs `input` horizontally into the intermediate, 1 vertically into `target` (the separable draws). */
  render(renderer: THREE.WebGLRenderer, input: THREE.Texture, axis: 0 | 1, bounds: THREE.Vector4 | null): void {
    const u = this.material.uniforms;
    u.tAO.value = axis === 0 ? input : this.h.texture;
    u.tKey.value = input;
    u.direction.value.set(axis === 0 ? this.texel.x : 0, axis === 0 ? 0 : this.texel.y);
    // a program per draw: three keeps both, so switching is a lookup, not a compile
    this.setDefines({ BLUR_LAST: axis });
    this.draw(renderer, axis === 0 ? this.h : this.target, bounds);
  }

  /** Frees the targets' GPU memory; they are allocated again when next drawn. */
  release(): void {
    this.h.dispose();
    this.target.dispose();
  }

  dispose(): void {
    super.dispose();
    this.h.dispose();
    this.target.dispose();
  }
}
