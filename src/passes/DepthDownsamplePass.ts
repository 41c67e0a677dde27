import * as THREE from 'three';
import { freeTarget, TargetPass } from './FullscreenPass';
import type { GeometryPass } from './GeometryPass';

/**
 * The G-buffer's depth at the AO target's size (R32F). At half resolution the AO taps
 * read it instead of the full-size depth: a quarter of the memory, so more of it stays
 * in cache while the taps scatter over R. Its depth buffer is the half-size geometry
 * mask (OcclusionPass.setMask): 1 on the background, 0 on geometry. With the back layer
 * (setBack) it is RGBA32F, the back layer's texel in G and B, at full resolution too.
 */
export class DepthDownsamplePass extends TargetPass {
  constructor(gbuffer: GeometryPass) {
    super('depth-half', 'depth-downsample.frag.glsl', { ...gbuffer.uniforms, tBack: { value: null } }, { BACK_LAYER: 0 }, new THREE.WebGLRenderTarget(1, 1, {
      type: THREE.FloatType,
      format: THREE.RedFormat,
      minFilter: THREE.NearestFilter,
      magFilter: THREE.NearestFilter,
      depthBuffer: true,
      generateMipmaps: false,
      // made here first, so this target owns it (three frees it with this target only)
      depthTexture: new THREE.DepthTexture(1, 1),
    }));
    // every shaded texel writes the mask's depth; outside the bounds the clear (1) stands
    this.material.depthTest = true;
    this.material.depthWrite = true;
    this.material.depthFunc = THREE.AlwaysDepth;
    this.clearsDepth = true;
  }

  /** Copies the back layer `back` (GeometryPass.backDepth) into G and B too, or (null) the depth alone. */
  setBack(back: THREE.Texture | null): void {
    this.material.uniforms.tBack.value = back;
    this.setDefines({ BACK_LAYER: Number(back !== null) });
    const format = back ? THREE.RGBAFormat : THREE.RedFormat;
    if (this.target.texture.format === format) return;
    this.target.texture.format = format;
    // the GL texture was made in the other format: free it, three makes a new one
    freeTarget(this.target);
  }

  /** The half-size geometry mask. */
  get mask(): THREE.DepthTexture {
    return this.target.depthTexture!;
  }
}
