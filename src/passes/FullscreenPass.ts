import * as THREE from 'three';
import { shader } from '../shaders';

/** Base of the screen-space stages: a GLSL3 ShaderMaterial on one full-screen triangle. */
export class FullscreenPass {
  readonly material: THREE.ShaderMaterial;
  private readonly mesh: THREE.Mesh;
  private static readonly camera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1);
  /**
   * The triangle every pass draws, one geometry for all of them and for the page's life (its
   * GL buffer is 36 bytes): one each, memory().geometries counted a pass the first time it
   * ran, so it grew with the methods and views visited (5 -> 9 with the split view)
   */
  private static readonly triangle = new THREE.BufferGeometry().setAttribute('position', new THREE.Float32BufferAttribute([-1, -1, 0, 3, -1, 0, -1, 3, 0], 3));
  /** What the shader writes where there is no geometry (RGBA as stored): a bounded or masked draw's clear. */
  background = [0, 0, 0, 0];
  /** The target already holds what goes where there is no geometry (LightingPass's backdrop): a bounded draw keeps it instead of clearing to `background`. */
  protected keepsBackground = false;
  /** Clears the target's depth buffer (to 1) before drawing: the pass writes a mask there (DepthDownsamplePass). */
  protected clearsDepth = false;
  /** Whether the depth test leaves the background's texels unshaded (OcclusionPass.setMask): the draw clears them to `background` first. */
  protected get masked(): boolean { return false; }

  /** `stage` names the pass in timings and in shader error messages. */
  constructor(readonly stage: string, fragment: string, uniforms: Record<string, THREE.IUniform>, defines: Record<string, string | number> = {}) {
    this.material = new THREE.ShaderMaterial({
      name: stage,
      glslVersion: THREE.GLSL3,
      vertexShader: shader('common/fullscreen.vert.glsl'),
      fragmentShader: `// stage: ${stage}\n${shader(fragment)}`,
      uniforms,
      defines,
      depthTest: false,
      depthWrite: false,
    });
    this.mesh = new THREE.Mesh(FullscreenPass.triangle, this.material);
    this.mesh.frustumCulled = false;
  }

  /**
   * Sets compile-time switches of the shader, rebuilding the program only when one
   * changes. SwiftShader runs the untaken side of a branch on a uniform with its lanes
   * masked off, so a switch read in a hot loop is a define, not a uniform.
   */
  protected setDefines(values: Record<string, number | string>): void {
    const d = this.material.defines;
    if (Object.entries(values).every(([k, v]) => d[k] === v)) return;
    Object.assign(d, values);
    this.material.needsUpdate = true;
  }

  /**
   * Draws into `target` (null: the canvas). With `bounds` (texture coordinates, from
   * screenBounds) covering less than 90 % of it, the target is cleared to `background`
   * and only the pixels of the bounds, two wider on each side, are shaded: outside them
   * every pixel has no geometry, and `background` is what the shader writes there. So is
   * a masked target (OcclusionPass.setMask) cleared, whose background the depth test skips.
   */
  draw(renderer: THREE.WebGLRenderer, target: THREE.WebGLRenderTarget | null, bounds: THREE.Vector4 | null = null): void {
    const u = this.material.uniforms;
    // the G-buffer's normal format and the camera's kind, compiled in (common/gbuffer.glsl)
    if (u.normalPacked) this.setDefines({ NORMAL_PACKED: Number(u.normalPacked.value), CAMERA_ORTHO: Number(u.cameraOrtho.value) });
    renderer.setRenderTarget(target);
    const rect = bounds && scissorRect(renderer, target, bounds);
    if ((rect || this.masked) && !this.keepsBackground) (renderer.getContext() as WebGL2RenderingContext).clearBufferfv(WebGL2RenderingContext.COLOR, 0, this.background);
    if (this.clearsDepth) renderer.clear(false, true, false);
    if (rect) {
      if (target) {
        target.scissor.copy(rect);
        target.scissorTest = true;
        renderer.setRenderTarget(target);
      } else {
        const r = renderer.getPixelRatio();
        renderer.setScissor(rect.x / r, rect.y / r, rect.z / r, rect.w / r);
        renderer.setScissorTest(true);
      }
    }
    renderer.render(this.mesh, FullscreenPass.camera);
    if (rect) {
      if (target) target.scissorTest = false;
      else renderer.setScissorTest(false);
      renderer.setRenderTarget(target);
    }
  }

  dispose(): void {
    this.material.dispose();
  }
}

const bufferSize = new THREE.Vector2();
const scissor = new THREE.Vector4();

/** `bounds` as a pixel rectangle (x, y, width, height) of the target, two pixels wider per side; null where it is 90 % of it or more. */
function scissorRect(renderer: THREE.WebGLRenderer, target: THREE.WebGLRenderTarget | null, bounds: THREE.Vector4): THREE.Vector4 | null {
  const [w, h] = target ? [target.width, target.height] : renderer.getDrawingBufferSize(bufferSize).toArray();
  const x0 = Math.max(0, Math.floor(bounds.x * w) - 2), y0 = Math.max(0, Math.floor(bounds.y * h) - 2);
  const x1 = Math.min(w, Math.ceil(bounds.z * w) + 2), y1 = Math.min(h, Math.ceil(bounds.w * h) + 2);
  const area = Math.max(0, x1 - x0) * Math.max(0, y1 - y0);
  return area >= 0.9 * w * h ? null : scissor.set(x0, y0, Math.max(0, x1 - x0), Math.max(0, y1 - y0));
}

/**
 * A float RGBA target for K and its surface (aoPack: linear depth, octahedral normal),
 * which the blur and the half-resolution upsample weigh by. fp32, not fp16: fp16 depth
 * overflows past 65504 and rounds to 5e-4 of itself, and SwiftShader writes fp32 faster.
 */
export function aoTarget(): THREE.WebGLRenderTarget {
  return new THREE.WebGLRenderTarget(1, 1, {
    type: THREE.FloatType,
    minFilter: THREE.NearestFilter,
    magFilter: THREE.NearestFilter,
    depthBuffer: false,
    generateMipmaps: false,
  });
}

/** An AO target holding K as moments (aoPackMoments), marked so for kReader. */
export function momentsTarget(): THREE.WebGLRenderTarget {
  const t = aoTarget();
  t.texture.userData.moments = true;
  return t;
}

/**
 * The GLSL function (common/upsample.glsl) that reads K from `t` at a render size of
 * w x h, compiled in as a define: the texel itself at that size or 1x1; else one fetch of
 * bilinear-filtered moments (momentsTarget; fp32 filters only with
 * OES_texture_float_linear), or four texels weighted by their key (moments) or depth (aoPack).
 */
export function kReader(t: THREE.Texture, w: number, h: number): string {
  const { width, height } = t.image as { width: number; height: number };
  if ((width === w && height === h) || (width === 1 && height === 1)) return 'aoReadDirect';
  if (!t.userData.moments) return 'aoUpsampleBilateral';
  return t.magFilter === THREE.LinearFilter ? 'aoUpsampleMoments' : 'aoUpsampleKeyed';
}

/**
 * Frees a render target's GPU memory while it stays in use, with the depth texture it owns,
 * which other targets share as their depth buffer (the AO stages' geometry masks, the
 * back layer). three binds a shared depth texture to a framebuffer once: freed with its
 * owner alone, the others kept the old one, a stale mask (K off by up to 0.40 after a
 * precision switch, until a resize); its dispose event makes them bind the new one.
 */
export function freeTarget(target: THREE.WebGLRenderTarget): void {
  target.dispose();
  if (target.depthTexture?.renderTarget === target) target.depthTexture.dispose();
}

/** A full-screen stage that draws into a target of its own (an AO target unless given). */
export class TargetPass extends FullscreenPass {
  constructor(stage: string, fragment: string, uniforms: Record<string, THREE.IUniform>, defines: Record<string, string | number> = {},
    readonly target: THREE.WebGLRenderTarget = aoTarget()) {
    super(stage, fragment, uniforms, defines);
  }

  setSize(w: number, h: number): void {
    this.target.setSize(w, h);
  }

  render(renderer: THREE.WebGLRenderer, bounds: THREE.Vector4 | null): void {
    this.draw(renderer, this.target, bounds);
  }

  /** Frees the target's GPU memory; it is allocated again when next drawn. */
  release(): void {
    freeTarget(this.target);
  }

  dispose(): void {
    super.dispose();
    this.target.dispose();
  }
}

/** A full-screen stage that draws K into an AO target of its own. */
export class AOTargetPass extends TargetPass {
  background = [1, 0, 0, 0]; // aoPackBackground
}
