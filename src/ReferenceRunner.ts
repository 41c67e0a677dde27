import * as THREE from 'three';
import type { MeshBVH } from 'three-mesh-bvh';
import { ReferenceAO, gatherReferenceScene, geometrySignature, referenceBVH, tracedReferenceScene, type ReferenceScene, type TexelReader } from './reference';

/** Rays per pixel at which the progressive reference stops. */
export const REFERENCE_RAYS = 256;

/**
 * Builds the BVH of `geometry` with BVH_OPTIONS off the page's thread (a worker), and may
 * replace the geometry's position and index arrays (the worker's are transferred back).
 */
export type BVHBuilder = (geometry: THREE.BufferGeometry) => Promise<MeshBVH>;

/**
 * From this many triangles the BVH is built by the BVHBuilder, so the page does not stop
 * while it is built: with a 1M-triangle mesh the page's longest pause went from 2.1-3.1 s
 * (about 1.6 s of it the SAH build) to 0.49-0.62 s, the gather (Chromium, AMD EPYC).
 * Smaller scenes build here, quicker than a round trip to a worker (the built-in ones in
 * at most 41 ms, in Node).
 */
export const WORKER_TRIANGLES = 100_000;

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
  /** a BVHBuilder's build under way: one at a time, and the next update starts over after it */
  private building: Promise<void> | null = null;
  /** counts rebuilds and the dispose, so a build that ends after either is dropped */
  private generation = 0;
  private data = new Float32Array(1);
  readonly texture = new THREE.DataTexture(this.data, 1, 1, THREE.RedFormat, THREE.FloatType);
  /** `texture` may be on the GPU: it was updated since the last releaseTexture. */
  private held = false;

  /**
   * `readTexels` reads a compressed cut-out map back from the GPU (gatherReferenceScene);
   * `buildBVH` builds large scenes' BVHs off the page's thread (WORKER_TRIANGLES).
   */
  constructor(private readonly readTexels?: TexelReader, private buildBVH?: BVHBuilder) {
    this.texture.minFilter = this.texture.magFilter = THREE.NearestFilter;
    // DataTexture rows start at the bottom; the reference image starts at the top
    this.texture.flipY = false;
  }

  get samples(): number { return this.ao?.samples ?? 0; }
  get done(): boolean { return this.ao?.done ?? false; }
  /** Pixels of the image, in scanline order from the top, that have rays (ReferenceAO.known). */
  get known(): number { return this.ao?.known ?? 0; }
  /** K per pixel, row 0 at the top (background 1), or null before the first step. */
  get image(): Float32Array | null { return this.ao ? this.ao.image : null; }

  /**
   * Advances the reference. Returns `started` when it began a new image (a new scene,
   * camera, size, radius or seed), `rays` when it added rays to the same one, `idle` when
   * the image did not change (done, or a BVH still being built).
   */
  update(root: THREE.Object3D, camera: THREE.PerspectiveCamera, width: number, height: number, radius: number, seed: number, budgetMs: number): 'idle' | 'started' | 'rays' {
    this.held = true;
    const geometry = geometrySignature(root, camera.layers);
    if ((geometry !== this.geometry || !this.traced) && !this.rebuild(root, camera, geometry)) return 'idle';
    const key = [...camera.matrixWorld.elements, ...camera.projectionMatrix.elements, width, height, radius, seed].join(',');
    const started = key !== this.key;
    if (started) {
      this.key = key;
      this.ao = new ReferenceAO(this.traced!, camera, width, height, radius, seed, REFERENCE_RAYS, this.ao ?? undefined);
      if (this.data.length !== width * height) {
        this.data = new Float32Array(width * height);
        this.texture.image = { data: this.data, width, height };
        // a texture of a new size needs a new GL allocation
        this.texture.dispose();
      }
    }
    if (this.ao!.done) return 'idle';
    this.ao!.step(4, budgetMs);
    // upload with row 0 at the bottom, as GL expects
    const img = this.ao!.image;
    for (let y = 0; y < height; y++) this.data.set(img.subarray(y * width, (y + 1) * width), (height - 1 - y) * width);
    this.texture.needsUpdate = true;
    return started ? 'started' : 'rays';
  }

  /**
   * Traces the scene of signature `geometry` from now on; false while its BVH is being
   * built off the page's thread (the reference then shows K = 1 and has no samples).
   */
  private rebuild(root: THREE.Object3D, camera: THREE.Camera, geometry: string): boolean {
    if (this.building) return false;
    const generation = ++this.generation;
    this.traced?.dispose();
    this.traced = null;
    this.ao = null;
    this.key = '';
    const gathered = gatherReferenceScene(root, camera.layers, this.readTexels);
    if (!this.buildBVH || gathered.triangles < WORKER_TRIANGLES) {
      this.traced = tracedReferenceScene(gathered, referenceBVH(gathered));
      this.geometry = geometry;
      return true;
    }
    this.data.fill(1);
    this.texture.needsUpdate = true;
    const build = this.buildBVH;
    // through a promise, so that a worker which throws as it is made fails like one that cannot load
    this.building = Promise.resolve().then(() => build(gathered.geometry)).then((bvh) => {
      const traced = tracedReferenceScene(gathered, bvh);
      if (generation !== this.generation) { traced.dispose(); return; }
      this.traced = traced;
      this.geometry = geometry;
    }, (error: unknown) => {
      // a worker that cannot run (or fails) leaves the geometry's arrays with it: gather
      // again at the next update, and build here from then on
      console.warn('the reference\'s BVH worker failed; building on the page instead:', error);
      this.buildBVH = undefined;
    }).finally(() => { this.building = null; });
    return false;
  }

  /**
   * Frees the image's GPU copy (4 bytes a pixel) while nothing shows the reference; its rays
   * so far are kept, and three uploads the image again when it is next drawn.
   */
  releaseTexture(): void {
    if (!this.held) return;
    this.held = false;
    this.texture.dispose();
  }

  dispose(): void {
    this.generation++;
    this.traced?.dispose();
    this.traced = null;
    this.ao = null;
    this.geometry = '';
    this.texture.dispose();
  }
}
