import * as THREE from 'three';
import { FullscreenPass } from './FullscreenPass';
import type { GeometryPass } from './GeometryPass';

/**
 * The G-buffer's depth at the AO target's size (R32F). At half resolution the AO taps
 * read it instead of the full-size depth: a quarter of the memory, so more of it stays
 * in cache while the taps scatter over R.
 */
export class DepthDownsamplePass extends FullscreenPass {
  readonly target = new THREE.WebGLRenderTarget(1, 1, {
    type: THREE.FloatType,
    format: THREE.RedFormat,
    minFilter: THREE.NearestFilter,
    magFilter: THREE.NearestFilter,
    depthBuffer: false,
    generateMipmaps: false,
  });

  constructor(gbuffer: GeometryPass) {
    super('depth-half', 'depth-downsample.frag.glsl', { ...gbuffer.uniforms });
  }

  setSize(w: number, h: number): void {
    this.target.setSize(w, h);
  }

  render(renderer: THREE.WebGLRenderer, bounds: THREE.Vector4 | null): void {
    this.draw(renderer, this.target, bounds);
  }

  /** Frees the target's GPU memory; it is allocated again when next drawn. */
  release(): void {
    this.target.dispose();
  }

  dispose(): void {
    super.dispose();
    this.target.dispose();
  }
}
