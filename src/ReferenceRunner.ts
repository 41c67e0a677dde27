import * as THREE from 'three';
import type { MeshBVH } from 'three-mesh-bvh';
import { ReferenceAO, SweepOrder, gatherReferenceScene, geometrySignature, ndcToWorld, partPixels, referenceBVH, tracedReferenceScene, type ReferenceGeometry, type ReferenceScene, type TexelReader } from './reference';
import { packedBytes, packScene, type PackedScene, type TracerPort, type TracerReply, type TracerRequest } from './tracer';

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

/** A tracer in a worker (src/referenceWorker.ts): a Worker, or a stand-in with its methods. */
export interface Tracer extends TracerPort {
  onerror: ((event: ErrorEvent) => void) | null;
  terminate(): void;
}

/**
 * The tracers get a view once it has held for this many updates after the one that
 * started it (startView).
 */
export const STILL_UPDATES = 2;

/**
 * The tracers' rays go to the texture (and a view-only frame is drawn) at most this often.
 * Each of their replies (every SLICE_MS) drew one, and on SwiftShader those frames took CPU
 * from the tracers: in bunny's error view at 640x360, 32 rays a pixel came in 15.0 and
 * 16.0 s with 137 and 146 frames, against 17.6 and 18.1 s with 646 and 667.
 */
export const SHOW_MS = 100;

/**
 * Each tracer holds a copy of the scene (structured clones: SharedArrayBuffer needs a
 * cross-origin-isolated page, which static hosts such as GitHub Pages do not serve): as
 * many tracers take a scene as their copies fit in this, and at least one.
 */
export const TRACER_SCENE_BYTES = 1 << 30;

/** At most this many tracers share a view (the error view's greys take each one's progress: lighting.frag.glsl). */
export const MAX_TRACERS = 8;

/**
 * The ray-traced reference in the app: rebuilt when the scene's meshes (geometrySignature),
 * the camera, size or radius change. Its tracers (workers) trace interleaved pixels of the
 * view's sweep order and send K back as they go; without them (no workers, or one failed)
 * it is advanced a few milliseconds per frame on the page's thread, so the page stays
 * responsive. Either way a pixel's K is the same (ReferenceAO seeds it by its place in the
 * image).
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
  /** `texture` may be on the GPU: it was updated since the last pause. */
  private held = false;

  /** the tracers, made at the first scene; null without them */
  private tracers: Tracer[] | null = null;
  /** how many of them (the first) hold the scene and trace its views (TRACER_SCENE_BYTES) */
  private active = 0;
  /** numbers the views given to the tracers: replies of an older one are dropped */
  private views = 0;
  /** each tracer's part of the view: its pixels, their rays per pixel and its first sweep's progress (TracerReply) */
  private parts: { pixels: number; samples: number; known: number }[] = [];
  /** the view's K as it was traced, row 0 at the top (1 where none came yet) */
  private merged: Float32Array | null = null;
  /** which of its pixels have K (the texture shows a coarser pixel's in the others: show) */
  private has = new Uint8Array(0);
  /** the order the view's pixels are traced in */
  private order = new SweepOrder(0, 0);
  private width = 0;
  private height = 0;
  /** a reply came since the last update */
  private changed = false;
  /** the view the tracers get once it has held (startView) */
  private pending: TracerRequest | null = null;
  /** the scene the tracers are to get with the next view they trace */
  private unsent: PackedScene | null = null;
  /** updates since the view last changed */
  private still = 0;
  private paused = false;
  /** when the image last went to the texture */
  private shown = -Infinity;

  /**
   * `readTexels` reads a compressed cut-out map back from the GPU (gatherReferenceScene);
   * `buildBVH` builds large scenes' BVHs off the page's thread (WORKER_TRIANGLES);
   * `makeTracers` makes the tracers (at most MAX_TRACERS), at the first scene;
   * `sceneBytes` caps their copies of a scene (TRACER_SCENE_BYTES).
   */
  constructor(private readonly readTexels?: TexelReader, private buildBVH?: BVHBuilder, private makeTracers?: () => Tracer[],
    private readonly sceneBytes = TRACER_SCENE_BYTES) {
    this.texture.minFilter = this.texture.magFilter = THREE.NearestFilter;
    // DataTexture rows start at the bottom; the reference image starts at the top
    this.texture.flipY = false;
  }

  /** How many tracers trace the view (0: the page's thread does). */
  get threads(): number { return this.tracers ? this.active : 0; }
  get samples(): number {
    if (this.tracers) return this.parts.length ? Math.min(...this.parts.map((p) => p.samples)) : 0;
    return this.ao?.samples ?? 0;
  }
  get done(): boolean { return this.samples >= REFERENCE_RAYS; }
  /**
   * Per part of the view (the pixels whose rank in the SweepOrder is index mod the parts:
   * ReferencePart), how many of its pixels, in its order, have rays (ReferenceAO.known);
   * one part when the page's thread traces. Null once every pixel has rays (the first
   * sweep is over).
   */
  get known(): number[] | null {
    if (this.tracers) {
      const swept = this.parts.length > 0 && this.parts.every((p) => p.known >= p.pixels);
      return swept ? null : this.parts.map((p) => p.known);
    }
    if (!this.ao) return [0];
    return this.ao.known >= this.ao.pixels ? null : [this.ao.known];
  }
  /** K per pixel, row 0 at the top (background 1, and 1 where none came yet), or null before the first view. */
  get image(): Float32Array | null { return this.merged; }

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
      if (this.data.length !== width * height) {
        this.data = new Float32Array(width * height);
        this.texture.image = { data: this.data, width, height };
        // a texture of a new size needs a new GL allocation
        this.texture.dispose();
      }
      this.startView(camera, width, height, radius, seed);
    }
    if (this.tracers) {
      this.still = started ? 0 : this.still + 1;
      if (this.pending && this.still >= STILL_UPDATES) {
        // the view held: the tracers trace it (the others free the last scene's copy)
        const scene = this.unsent;
        if (scene) this.tracers.forEach((t, index) => t.postMessage({ type: 'scene', scene: index < this.active ? scene : null } satisfies TracerRequest));
        this.unsent = null;
        this.post(this.pending);
        this.pending = null;
        this.paused = false;
      } else if (!this.pending && this.paused) {
        this.post({ type: 'resume' });
        this.paused = false;
      }
      // the tracers' rays shown at most every SHOW_MS, and the last ones at once
      if (!this.changed || (!started && !this.done && performance.now() - this.shown < SHOW_MS)) return 'idle';
      this.shown = performance.now();
      this.changed = false;
      this.texture.needsUpdate = true;
      return started ? 'started' : 'rays';
    }
    const ao = this.ao!;
    if (ao.done) return 'idle';
    const { start, visited } = ao.step(4, budgetMs);
    // the visited pixels alone: refreshing the whole image took 2.4 ms of every 12 ms update
    // at 1280x720 (Node, 12 spheres on a floor), 0.26 ms this way
    this.show(0, 1, ao.pixels, start, ao.kOf(start, visited));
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
    // the tracers' replies about the last scene are stale from now on
    this.views++;
    const gathered = gatherReferenceScene(root, camera.layers, this.readTexels);
    if (!this.buildBVH || gathered.triangles < WORKER_TRIANGLES) {
      const bvh = referenceBVH(gathered);
      this.traced = tracedReferenceScene(gathered, bvh);
      this.geometry = geometry;
      this.share(gathered, bvh);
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
      this.share(gathered, bvh);
    }, (error: unknown) => {
      // a worker that cannot run (or fails) leaves the geometry's arrays with it: gather
      // again at the next update, and build here from then on
      console.warn('the reference\'s BVH worker failed; building on the page instead:', error);
      this.buildBVH = undefined;
    }).finally(() => { this.building = null; });
    return false;
  }

  /**
   * Readies the scene just built for the tracers (made here the first time), which get it
   * with their next view (update); the page keeps its own, should they fail.
   */
  private share(gathered: ReferenceGeometry, bvh: MeshBVH | null): void {
    if (!this.tracers && this.makeTracers) {
      const make = this.makeTracers;
      this.makeTracers = undefined;
      try {
        const made = make().slice(0, MAX_TRACERS);
        this.tracers = made.length ? made : null;
      } catch (error) {
        this.dropTracers(error);
        return;
      }
      this.tracers?.forEach((t, index) => {
        t.onmessage = ({ data }) => this.receive(index, data as TracerReply);
        t.onerror = (error) => this.dropTracers(error);
      });
      this.paused = false;
    }
    if (!this.tracers?.length) return;
    // packing copies nothing; the copies are made as it is posted, with the first view that
    // holds (update): a scene that changed every frame (an animation) was copied to every
    // tracer each frame, for no view
    this.unsent = packScene(gathered, bvh);
    this.active = Math.max(1, Math.min(this.tracers.length, Math.floor(this.sceneBytes / packedBytes(this.unsent))));
  }

  /** Posts `request` to every tracer; a view's part to each of the parts' count its own. */
  private post(request: TracerRequest): void {
    this.tracers?.forEach((t, index) => {
      if (request.type !== 'view') t.postMessage(request);
      else if (index < request.part.count) t.postMessage({ ...request, part: { index, count: request.part.count } });
    });
  }

  /**
   * Starts a new view: the image reads 1 until its K comes. Traced on the page's thread,
   * it starts at the next step. Else the tracers get their parts of it (ReferencePart)
   * once it has held for STILL_UPDATES updates; until then they pause. A camera that
   * moves makes a new view each frame, and tracing those took a core from the frames that
   * SwiftShader draws on the CPU: a 6 s drag in bunny's error view at 1280x720 drew 36 and
   * 41 frames against 74 and 75 with the rays cast on the page.
   */
  private startView(camera: THREE.PerspectiveCamera, width: number, height: number, radius: number, seed: number): void {
    this.width = width;
    this.height = height;
    if (this.merged?.length !== width * height) {
      this.merged = new Float32Array(width * height);
      this.has = new Uint8Array(width * height);
    }
    if (this.order.width !== width || this.order.height !== height) this.order = new SweepOrder(width, height);
    this.merged.fill(1);
    this.has.fill(0);
    this.data.fill(1);
    if (!this.tracers) {
      this.ao = new ReferenceAO(this.traced!, camera, width, height, radius, seed, REFERENCE_RAYS, this.ao ?? undefined);
      return;
    }
    const count = this.active;
    this.views++;
    // a part with no pixels (an image of fewer pixels than the tracers) has nothing to wait for
    this.parts = Array.from({ length: count }, (_, index) => {
      const pixels = partPixels({ index, count }, width, height);
      return { pixels, samples: pixels ? 0 : REFERENCE_RAYS, known: 0 };
    });
    this.pending = { type: 'view', view: this.views, toWorld: ndcToWorld(camera).toArray(), width, height, radius, seed, maxSamples: REFERENCE_RAYS, part: { index: 0, count } };
    this.post({ type: 'pause' });
    this.paused = true;
    this.changed = true;
  }

  /** A tracer's K of its pixels, into the image and the texture (show). */
  private receive(index: number, r: TracerReply): void {
    if (r.view !== this.views || !this.tracers || !this.merged) return;
    const { pixels } = this.parts[index];
    this.show(index, this.active, pixels, r.start, r.k);
    this.parts[index] = { pixels, samples: r.samples, known: r.known };
    this.changed = true;
  }

  /**
   * K of the `pixels`-pixel part { index, count } from its pixel `start` on (wrapping),
   * into the image and the texture's rows (row 0 at the bottom, as GL expects). In the
   * first sweep a pixel's K also goes to the texels of the block it stands for
   * (SweepOrder.stride) that have none yet, so the reference method's views show the whole
   * view coarse at once and finer as the sweep goes, not a blank (K = 1) below the rows traced.
   */
  private show(index: number, count: number, pixels: number, start: number, k: Float32Array): void {
    const w = this.width, h = this.height, merged = this.merged!, has = this.has, data = this.data;
    for (let j = 0; j < k.length; j++) {
      const i = this.order.pixel(index + count * ((start + j) % pixels));
      const x = i % w, y = (i - x) / w;
      merged[i] = k[j];
      data[(h - 1 - y) * w + x] = k[j];
      if (has[i]) continue;
      has[i] = 1;
      const s = this.order.stride(x, y);
      for (let by = y; by < Math.min(h, y + s); by++) {
        for (let bx = x; bx < Math.min(w, x + s); bx++) if (!has[by * w + bx]) data[(h - 1 - by) * w + bx] = k[j];
      }
    }
  }

  /**
   * A tracer that cannot run (its script did not load, or it threw): all of them are
   * stopped, and the page's thread traces from the next update on, the view started over.
   */
  private dropTracers(error: unknown): void {
    console.warn('the reference\'s tracer failed; tracing on the page instead:', error);
    for (const t of this.tracers ?? []) t.terminate();
    this.tracers = null;
    this.merged = null;
    this.parts = [];
    this.pending = null;
    this.unsent = null;
    this.key = '';
  }

  /**
   * Frees the image's GPU copy (4 bytes a pixel) and pauses the tracers while nothing shows
   * the reference; its rays so far are kept, and three uploads the image again when it is
   * next drawn.
   */
  pause(): void {
    if (!this.held) return;
    this.held = false;
    this.texture.dispose();
    if (this.tracers) this.post({ type: 'pause' });
    this.paused = true;
  }

  dispose(): void {
    for (const t of this.tracers ?? []) t.terminate();
    this.tracers = null;
    this.generation++;
    this.traced?.dispose();
    this.traced = null;
    this.ao = null;
    this.geometry = '';
    this.texture.dispose();
  }
}
