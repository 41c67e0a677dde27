import * as THREE from 'three';
import { FullscreenPass, kReader } from './FullscreenPass';
import type { GeometryPass } from './GeometryPass';

/** What a read returns: the texture as stored, K as the lighting reads it, or a G-buffer normal target decoded. */
export type ReadMode = 'raw' | 'ao' | 'normal';
const MODES: Record<ReadMode, number> = { raw: 0, ao: 1, normal: 2 };

/** The R of each texel of an RGBA read (ReadbackPass.read): the depth, or K. */
export function redOf(rgba: Float32Array): Float32Array {
  const out = new Float32Array(rgba.length / 4);
  for (let i = 0; i < out.length; i++) out[i] = rgba[i * 4];
  return out;
}

/**
 * Copies a texture into RGBA32F and reads it back as floats, row 0 at the top. Its target
 * (16 bytes a texel: 15 MB at 1280x720, 64 MB for a 2048 x 2048 map the reference reads)
 * is freed after a read unless `keep`, for reads that come again soon at that size.
 */
export class ReadbackPass extends FullscreenPass {
  private target: THREE.WebGLRenderTarget | null = null;

  constructor(gbuffer: GeometryPass) {
    super('readback', 'readback.frag.glsl', { ...gbuffer.uniforms, tSource: { value: null }, mode: { value: 0 } }, { SOURCE_READ: 'aoReadDirect' });
  }

  /** RGBA floats of `source` at w x h, row 0 at the top; mode 'ao' keeps only K with the background set to 1, 'normal' decodes `source` as the G-buffer's normal target (xyz, w = 0). */
  read(renderer: THREE.WebGLRenderer, source: THREE.Texture, w: number, h: number, mode: ReadMode, keep = false): Float32Array {
    const rgba = this.readRows(renderer, source, w, h, mode, keep);
    const out = new Float32Array(w * h * 4);
    const row = w * 4;
    for (let y = 0; y < h; y++) out.set(rgba.subarray((h - 1 - y) * row, (h - y) * row), y * row);
    return out;
  }

  /** The same as read, with GL's row order: row 0 at the bottom, as a texture's rows are stored. */
  readRows(renderer: THREE.WebGLRenderer, source: THREE.Texture, w: number, h: number, mode: ReadMode, keep = false): Float32Array {
    if (!this.target || this.target.width !== w || this.target.height !== h) {
      this.target?.dispose();
      this.target = new THREE.WebGLRenderTarget(w, h, { type: THREE.FloatType, minFilter: THREE.NearestFilter, magFilter: THREE.NearestFilter, depthBuffer: false });
    }
    this.material.uniforms.tSource.value = source;
    // mode 'ao' reads K as the lighting does (kReader)
    this.setDefines({ SOURCE_READ: kReader(source, w, h) });
    this.material.uniforms.mode.value = MODES[mode];
    this.draw(renderer, this.target);
    const rgba = new Float32Array(w * h * 4);
    renderer.readRenderTargetPixels(this.target, 0, 0, w, h, rgba);
    renderer.setRenderTarget(null);
    if (!keep) this.release();
    return rgba;
  }

  /** Frees the target; the next read makes it again. */
  release(): void {
    this.target?.dispose();
    this.target = null;
  }

  dispose(): void {
    super.dispose();
    this.release();
  }
}
