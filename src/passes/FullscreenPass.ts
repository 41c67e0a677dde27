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
 * A two-channel half-float target for K (fp16 resolves K in [0, 1] to 2^-11) and the
 * linear depth of its surface (aoPack), which the half-resolution upsample weighs by.
 */
export function aoTarget(): THREE.WebGLRenderTarget {
  return new THREE.WebGLRenderTarget(1, 1, {
    type: THREE.HalfFloatType,
    format: THREE.RGFormat,
    minFilter: THREE.NearestFilter,
    magFilter: THREE.NearestFilter,
    depthBuffer: false,
    generateMipmaps: false,
  });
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
