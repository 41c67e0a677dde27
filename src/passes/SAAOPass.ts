import * as THREE from 'three';
import { raySteps, type DemoState } from '../state';
import { axisKernel } from '../kernel';
import { OcclusionPass } from './OcclusionPass';
import type { GeometryPass } from './GeometryPass';
import type { Noise } from './Noise';

/** One SAAO draw: pass 0 (x) or pass 1 (y), each 1..32 samples along its axis. */
class SAAOAxisPass extends OcclusionPass {
  constructor(axis: 0 | 1, gbuffer: GeometryPass, noise: Noise, kernel: THREE.IUniform, kernelSize: THREE.IUniform, tAOx: THREE.IUniform) {
    super(axis === 0 ? 'saao-x' : 'saao-y', 'saao.frag.glsl', 'saao', gbuffer, noise, {
      axisKernel: kernel,
      kernelSize,
      tAOx,
    }, { SAAO_PASS: axis, GATHER: 1 });
  }

  update(s: DemoState): void {
    super.update(s);
    this.setDefines({ GATHER: Number(s.gather) });
  }
}

/** SAAO stage (seed 2.3): the x pass, then the y pass reading it; K ends in `target`. */
export class SAAOPass {
  readonly x: SAAOAxisPass;
  readonly y: SAAOAxisPass;
  private readonly kernel = { value: new Float32Array(32 * 2) };
  private readonly kernelSize = { value: 8 };
  private kernelKey = '';

  constructor(gbuffer: GeometryPass, noise: Noise) {
    const tAOx = { value: null as THREE.Texture | null };
    this.x = new SAAOAxisPass(0, gbuffer, noise, this.kernel, this.kernelSize, tAOx);
    this.y = new SAAOAxisPass(1, gbuffer, noise, this.kernel, this.kernelSize, tAOx);
    tAOx.value = this.x.target.texture;
  }

  get target(): THREE.WebGLRenderTarget { return this.y.target; }

  setSize(w: number, h: number): void {
    this.x.setSize(w, h);
    this.y.setSize(w, h);
  }

  /** The depth texture both axes' taps read (OcclusionPass.setDepth). */
  setDepth(t: THREE.Texture): void {
    this.x.setDepth(t);
    this.y.setDepth(t);
  }

  update(s: DemoState): void {
    const steps = raySteps(s, 'saao');
    const key = `${s.saaoSamples}:${s.seed}:${s.kernel}:${steps}`;
    if (key !== this.kernelKey) {
      this.kernelKey = key;
      this.kernel.value.set(axisKernel(Math.ceil(s.saaoSamples / steps), s.seed, s.kernel === 'cosine'));
      this.kernelSize.value = s.saaoSamples;
    }
    this.x.update(s);
    this.y.update(s);
  }

  /** Frees the targets' GPU memory; they are allocated again when next drawn. */
  release(): void {
    this.x.release();
    this.y.release();
  }

  dispose(): void {
    this.x.dispose();
    this.y.dispose();
  }
}
