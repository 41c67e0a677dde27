import * as THREE from 'three';
import { ReferenceAO, buildReferenceScene, geometrySignature, type ReferenceScene, type TexelReader } from './reference';

/** Rays per pixel at which the progressive reference stops. */
export const REFERENCE_RAYS = 256;

/**
 * The ray-traced reference in the app: rebuilt when the scene's meshes (geometrySignature),
 * the camera, size or radius change, then advanced a few milliseconds per frame so the
 * page stays responsive.
 */
export class ReferenceRunner {
  private geometry = '';
  private traced: ReferenceScene | null = null;
  private ao: ReferenceAO | null = null;
  private key = '';
  private data = new Float32Array(1);
  readonly texture = new THREE.DataTexture(this.data, 1, 1, THREE.RedFormat, THREE.FloatType);

  /** `readTexels` reads a compressed cut-out map back from the GPU (buildReferenceScene). */
  constructor(private readonly readTexels?: TexelReader) {
    this.texture.minFilter = this.texture.magFilter = THREE.NearestFilter;
    // DataTexture rows start at the bottom; the reference image starts at the top
    this.texture.flipY = false;
  }

  get samples(): number { return this.ao?.samples ?? 0; }
  get done(): boolean { return this.ao?.done ?? false; }
  /** K per pixel, row 0 at the top (background 1), or null before the first step. */
  get image(): Float32Array | null { return this.ao ? this.ao.image : null; }

  /** Advances the reference; returns true when the image changed. */
  update(root: THREE.Object3D, camera: THREE.PerspectiveCamera, width: number, height: number, radius: number, seed: number, budgetMs: number): boolean {
    const geometry = geometrySignature(root, camera.layers);
    if (geometry !== this.geometry || !this.traced) {
      this.traced?.dispose();
      this.traced = buildReferenceScene(root, camera.layers, this.readTexels);
      this.geometry = geometry;
      this.key = '';
    }
    const key = [...camera.matrixWorld.elements, ...camera.projectionMatrix.elements, width, height, radius, seed].join(',');
    if (key !== this.key) {
      this.key = key;
      this.ao = new ReferenceAO(this.traced!, camera, width, height, radius, seed, REFERENCE_RAYS);
      if (this.data.length !== width * height) {
        this.data = new Float32Array(width * height);
        this.texture.image = { data: this.data, width, height };
        // a texture of a new size needs a new GL allocation
        this.texture.dispose();
      }
    }
    if (this.ao!.done) return false;
    this.ao!.step(4, budgetMs);
    // upload with row 0 at the bottom, as GL expects
    const img = this.ao!.image;
    for (let y = 0; y < height; y++) this.data.set(img.subarray(y * width, (y + 1) * width), (height - 1 - y) * width);
    this.texture.needsUpdate = true;
    return true;
  }

  dispose(): void {
    this.traced?.dispose();
    this.traced = null;
    this.ao = null;
    this.geometry = '';
    this.texture.dispose();
  }
}
