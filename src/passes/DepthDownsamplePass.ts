import * as THREE from 'three';
import { TargetPass } from './FullscreenPass';
import type { GeometryPass } from './GeometryPass';

/**
 * The G-buffer's depth at the AO target's size (R32F). At half resolution the AO taps
 * read it instead of the full-size depth: a quarter of the memory, so more of it stays
 * in cache while the taps scatter over R.
 */
export class DepthDownsamplePass extends TargetPass {
  constructor(gbuffer: GeometryPass) {
    super('depth-half', 'depth-downsample.frag.glsl', { ...gbuffer.uniforms }, {}, new THREE.WebGLRenderTarget(1, 1, {
      type: THREE.FloatType,
      format: THREE.RedFormat,
      minFilter: THREE.NearestFilter,
      magFilter: THREE.NearestFilter,
      depthBuffer: false,
      generateMipmaps: false,
    }));
  }
}
