import * as THREE from 'three';
import type { DemoState } from '../state';
import { FullscreenPass, aoTarget } from './FullscreenPass';
import type { GeometryPass } from './GeometryPass';

/** learnopengl's 9-tap Gaussian (the seed's SAAO blur), centre first. */
const WEIGHTS = [0.227027, 0.1945946, 0.1216216, 0.054054, 0.016216];

/** SAAO blur stage (seed 2.3): one shader drawn twice, horizontal into `h`, vertical into `target`. */
export class GaussianBlurPass extends FullscreenPass {
  private readonly h = aoTarget();
  readonly target = aoTarget();
  private readonly texel = new THREE.Vector2();

  constructor(gbuffer: GeometryPass) {
    super('gaussian-blur', 'gaussian-blur.frag.glsl', {
      ...gbuffer.uniforms,
      tAO: { value: null },
      direction: { value: new THREE.Vector2() },
      weights: { value: WEIGHTS },
      bilateral: { value: true },
      blurRadius: { value: 0.5 },
    });
  }

  setSize(w: number, h: number): void {
    this.h.setSize(w, h);
    this.target.setSize(w, h);
    this.texel.set(1 / w, 1 / h);
  }

  update(s: DemoState): void {
    this.material.uniforms.bilateral.value = s.bilateral;
    this.material.uniforms.blurRadius.value = s.radius;
  }

  /** `axis` 0 blurs `input` horizontally into the intermediate, 1 vertically into `target`. */
  render(renderer: THREE.WebGLRenderer, input: THREE.Texture, axis: 0 | 1): void {
    const u = this.material.uniforms;
    u.tAO.value = axis === 0 ? input : this.h.texture;
    u.direction.value.set(axis === 0 ? this.texel.x : 0, axis === 0 ? 0 : this.texel.y);
    this.draw(renderer, axis === 0 ? this.h : this.target);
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
