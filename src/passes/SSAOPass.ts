import * as THREE from 'three';
import { rayCount, raySteps, spreadRays, type DemoState } from '../state';
import { cosineKernel, hemisphereKernel } from '../kernel';
import { OcclusionPass } from './OcclusionPass';
import type { GeometryPass } from './GeometryPass';
import type { Noise } from './Noise';

/** SSAO stage (seed 2.2.2): hemisphere kernel, 1..64 samples, into an AO target (aoTarget); `moments` as in OcclusionPass. */
export class SSAOPass extends OcclusionPass {
  private kernelKey = '';

  constructor(gbuffer: GeometryPass, noise: Noise, moments: boolean) {
    super('ssao', 'ssao.frag.glsl', 'ssao', gbuffer, noise, moments, {
      kernel: { value: new Float32Array(64 * 3) },
      tSpread: { value: null },
    });
  }

  update(s: DemoState, depthMax = Infinity): void {
    super.update(s, depthMax);
    const u = this.material.uniforms;
    const steps = raySteps(s, 'ssao');
    // the kernel's scale distribution depends on its size, so it is rebuilt when n changes
    const key = `${s.ssaoSamples}:${s.seed}:${s.kernel}:${steps}`;
    if (key !== this.kernelKey) {
      this.kernelKey = key;
      const make = s.kernel === 'seed' ? hemisphereKernel : cosineKernel;
      // one kernel direction per ray of `steps` taps
      const full = make(rayCount(s, 'ssao'), s.seed);
      (u.kernel.value as Float32Array).set(full);
      // row t - 1: a kernel of spreadRays(t) directions, for the pixels whose rays take t taps
      // (its ray count in the first texel's w); the last row, at the full taps, is `full`
      const texels = new Float32Array(MAX_SPREAD_RAYS * steps * 4);
      for (let t = 1; t <= steps; t++) {
        // more rays than the row is wide would write into the next row
        const rays = Math.min(spreadRays(s, t), MAX_SPREAD_RAYS);
        const k = t === steps ? full : make(rays, s.seed);
        for (let i = 0; i < rays; i++) texels.set([k[3 * i], k[3 * i + 1], k[3 * i + 2], i ? 0 : rays], 4 * (MAX_SPREAD_RAYS * (t - 1) + i));
      }
      this.freeSpread();
      u.tSpread.value = new THREE.DataTexture(texels, MAX_SPREAD_RAYS, steps, THREE.RGBAFormat, THREE.FloatType);
      u.tSpread.value.needsUpdate = true;
    }
  }

  /** Frees the target's and the spread kernel's GPU memory; they are made again when next used. */
  release(): void {
    super.release();
    this.freeSpread();
    this.kernelKey = '';
  }

  dispose(): void {
    super.dispose();
    this.freeSpread();
  }

  private freeSpread(): void {
    this.material.uniforms.tSpread.value?.dispose();
    this.material.uniforms.tSpread.value = null;
  }
}

/** The most rays a pixel takes (spreadRays), the spread kernel's width. */
const MAX_SPREAD_RAYS = 64;
