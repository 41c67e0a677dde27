import * as THREE from 'three';
import type { DemoState } from '../state';
import { AOTargetPass } from './FullscreenPass';
import type { GeometryPass } from './GeometryPass';

/** SSAO blur stage (seed 2.2.3): 4x4 box over the noise tile, optionally geometry-aware. */
export class BlurPass extends AOTargetPass {
  constructor(gbuffer: GeometryPass) {
    super('blur', 'blur.frag.glsl', {
      ...gbuffer.uniforms,
      tAO: { value: null },
      texelSize: { value: new THREE.Vector2() },
      bilateral: { value: true },
      blurRadius: { value: 0.5 },
    });
  }

  setSize(w: number, h: number): void {
    super.setSize(w, h);
    this.material.uniforms.texelSize.value.set(1 / w, 1 / h);
  }

  update(s: DemoState): void {
    this.material.uniforms.bilateral.value = s.bilateral;
    this.material.uniforms.blurRadius.value = s.radius;
  }

  render(renderer: THREE.WebGLRenderer, input: THREE.Texture): void {
    this.material.uniforms.tAO.value = input;
    this.draw(renderer, this.target);
  }

}
