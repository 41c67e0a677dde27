import { rayCount, raySteps, type DemoState } from '../state';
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
      kernelSize: { value: 16 },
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
      (u.kernel.value as Float32Array).set(make(rayCount(s, 'ssao'), s.seed));
      u.kernelSize.value = s.ssaoSamples;
    }
  }
}
