import * as THREE from 'three';
import { shader } from '../shaders';

/** Base of the screen-space stages: a GLSL3 ShaderMaterial on one full-screen triangle. */
export class FullscreenPass {
  readonly material: THREE.ShaderMaterial;
  private readonly geometry = new THREE.BufferGeometry();
  private readonly mesh: THREE.Mesh;
  private static readonly camera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1);

  /** `stage` names the pass in timings and in shader error messages. */
  constructor(readonly stage: string, fragment: string, uniforms: Record<string, THREE.IUniform>, defines: Record<string, string | number> = {}) {
    this.geometry.setAttribute('position', new THREE.Float32BufferAttribute([-1, -1, 0, 3, -1, 0, -1, 3, 0], 3));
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
    this.mesh = new THREE.Mesh(this.geometry, this.material);
    this.mesh.frustumCulled = false;
  }

  draw(renderer: THREE.WebGLRenderer, target: THREE.WebGLRenderTarget | null): void {
    renderer.setRenderTarget(target);
    renderer.render(this.mesh, FullscreenPass.camera);
  }

  dispose(): void {
    this.geometry.dispose();
    this.material.dispose();
  }
}

/**
 * A float RGBA target for K and its surface (aoPack: linear depth, octahedral normal),
 * which the blur and the half-resolution upsample weigh by. fp32, not fp16: fp16 depth
 * overflows past 65504 and rounds to 5e-4 of itself, and SwiftShader writes fp32 faster.
 */
export function aoTarget(): THREE.WebGLRenderTarget {
  return new THREE.WebGLRenderTarget(1, 1, {
    type: THREE.FloatType,
    format: THREE.RGBAFormat,
    minFilter: THREE.NearestFilter,
    magFilter: THREE.NearestFilter,
    depthBuffer: false,
    generateMipmaps: false,
  });
}

/** Whether a texture is read bilinear-filtered (the upsample's one-fetch path, aoUpsample). */
export function isFiltered(t: THREE.Texture): boolean {
  return t.magFilter === THREE.LinearFilter;
}

/** A full-screen stage that draws K into a target of its own. */
export class AOTargetPass extends FullscreenPass {
  readonly target = aoTarget();

  setSize(w: number, h: number): void {
    this.target.setSize(w, h);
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
