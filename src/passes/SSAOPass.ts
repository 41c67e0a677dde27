import * as THREE from 'three';
import type { DemoState } from '../state';
import { cosineKernel, hemisphereKernel } from '../kernel';
import { AOTargetPass } from './FullscreenPass';
import type { GeometryPass } from './GeometryPass';
import type { Noise } from './Noise';

/** SSAO stage (seed 2.2.2): hemisphere kernel, 1..64 samples, into an R16F target. */
export class SSAOPass extends AOTargetPass {
  private kernelKey = '';

  constructor(gbuffer: GeometryPass, noise: Noise) {
    super('ssao', 'ssao.frag.glsl', {
      ...gbuffer.uniforms,
      ...noise.uniforms,
      radius: { value: 0.5 },
      bias: { value: 0.05 },
      kernel: { value: new Float32Array(64 * 3) },
      kernelSize: { value: 16 },
      steps: { value: 2 },
      adaptive: { value: true },
      viewHeight: { value: 1 },
    });
  }

  setSize(w: number, h: number): void {
    super.setSize(w, h);
    this.material.uniforms.viewHeight.value = h;
  }

  update(s: DemoState): void {
    const u = this.material.uniforms;
    u.radius.value = s.radius;
    u.bias.value = s.bias;
    u.steps.value = s.steps;
    u.adaptive.value = s.adaptive;
    // the kernel's scale distribution depends on its size, so it is rebuilt when n changes
    const key = `${s.ssaoSamples}:${s.seed}:${s.kernel}:${s.steps}`;
    if (key !== this.kernelKey) {
      this.kernelKey = key;
      const make = s.kernel === 'seed' ? hemisphereKernel : cosineKernel;
      // one kernel direction per ray of `steps` taps
      (u.kernel.value as Float32Array).set(make(Math.ceil(s.ssaoSamples / s.steps), s.seed));
      u.kernelSize.value = s.ssaoSamples;
    }
  }

  render(renderer: THREE.WebGLRenderer): void {
    this.draw(renderer, this.target);
  }

}
