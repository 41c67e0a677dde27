import * as THREE from 'three';
import { rayCount, raySteps, type DemoState } from '../state';
import { axisKernel, TILE_PLACES } from '../kernel';
import { OcclusionPass } from './OcclusionPass';
import type { GeometryPass } from './GeometryPass';
import type { Noise } from './Noise';

/** One SAAO draw: pass 0 (x) or pass 1 (y), each 1..32 samples along its axis. */
class SAAOAxisPass extends OcclusionPass {
  constructor(axis: 0 | 1, gbuffer: GeometryPass, noise: Noise, kernel: THREE.IUniform, kernelSize: THREE.IUniform, tAOx: THREE.IUniform,
    moments: boolean) {
    super(axis === 0 ? 'saao-x' : 'saao-y', 'saao.frag.glsl', 'saao', gbuffer, noise, moments, {
      tAxisKernel: kernel,
      kernelSize,
      tAOx,
    }, { SAAO_PASS: axis, GATHER: 1 });
  }

  update(s: DemoState, depthMax = Infinity): void {
    super.update(s, depthMax);
    this.setDefines({ GATHER: Number(s.gather) });
  }
}

/**
 * SAAO stage (seed 2.3): the x pass, then the y pass reading it; K ends in `target`.
 * `moments` (where fp32 filters): the y pass writes K as moments keyed by its surface
 * (aoPackMoments), for the Gaussian over moments (BlurPass `moments`); the x pass always
 * writes aoPack, whose surface the y pass's gather weighs.
 */
export class SAAOPass {
  readonly x: SAAOAxisPass;
  readonly y: SAAOAxisPass;
  /** rays x TILE_PLACES RGBA32F texels, (t, z) of axisKernel: one row per place of the 4x4 tile */
  private readonly kernel = { value: null as THREE.DataTexture | null };
  private readonly kernelSize = { value: 8 };
  private kernelKey = '';

  constructor(gbuffer: GeometryPass, noise: Noise, moments: boolean) {
    const tAOx = { value: null as THREE.Texture | null };
    this.x = new SAAOAxisPass(0, gbuffer, noise, this.kernel, this.kernelSize, tAOx, false);
    this.y = new SAAOAxisPass(1, gbuffer, noise, this.kernel, this.kernelSize, tAOx, moments);
    tAOx.value = this.x.target.texture;
  }

  get target(): THREE.WebGLRenderTarget { return this.y.target; }

  setSize(w: number, h: number): void {
    this.x.setSize(w, h);
    this.y.setSize(w, h);
  }

  /** The geometry mask both axes shade under (OcclusionPass.setMask). */
  setMask(mask: THREE.DepthTexture): void {
    this.x.setMask(mask);
    this.y.setMask(mask);
  }

  /** The depth texture both axes' taps read (OcclusionPass.setDepth). */
  setDepth(t: THREE.Texture): void {
    this.x.setDepth(t);
    this.y.setDepth(t);
  }

  /** `depthMax` as in OcclusionPass.update. */
  update(s: DemoState, depthMax = Infinity): void {
    const steps = raySteps(s, 'saao');
    const key = `${s.saaoSamples}:${s.seed}:${s.kernel}:${steps}`;
    if (key !== this.kernelKey) {
      this.kernelKey = key;
      const rays = rayCount(s, 'saao');
      const k = axisKernel(rays, s.seed, s.kernel === 'cosine', TILE_PLACES);
      const texels = new Float32Array(rays * TILE_PLACES * 4);
      for (let i = 0; i < rays * TILE_PLACES; i++) texels.set([k[2 * i], k[2 * i + 1], 0, 1], 4 * i);
      this.kernel.value?.dispose();
      this.kernel.value = new THREE.DataTexture(texels, rays, TILE_PLACES, THREE.RGBAFormat, THREE.FloatType);
      this.kernel.value.needsUpdate = true;
      this.kernelSize.value = s.saaoSamples;
    }
    this.x.update(s, depthMax);
    this.y.update(s, depthMax);
  }

  /** Frees the targets' and the kernel's GPU memory; they are made again when next used. */
  release(): void {
    this.x.release();
    this.y.release();
    this.kernel.value?.dispose();
    this.kernel.value = null;
    this.kernelKey = '';
  }

  dispose(): void {
    this.release();
    this.x.dispose();
    this.y.dispose();
  }
}
