// The ray-traced reference of one view, in bands over the worker pool, cached on disk.
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import type { SceneId } from '../src/state';
import { rng } from '../src/kernel';
import type { CameraSpec, RefJob } from './jobs';
import type { Pool } from './pool';

/** Rows per job: fixed, so the per-band seeds (and so the image) do not depend on the worker count. */
export const BAND_ROWS = 8;

export interface Reference {
  /** K per pixel after each snapshot's ray count, row 0 at the top. */
  snapshots: Map<number, Float32Array>;
  /** Linear view depth of the primary hit, 0 = background. */
  depth: Float32Array;
  cached: boolean;
  /** Compute time summed over the bands (0 when cached). */
  ms: number;
  file: string;
}

/** What decides a reference image (the cache key hashes them, and the source of src/kernel.ts's rng). */
const SOURCES = ['src/reference.ts', 'src/scenes.ts', 'bench/trace.ts'];

const b64 = (a: Float32Array) => Buffer.from(a.buffer, a.byteOffset, a.byteLength).toString('base64');
const unb64 = (s: string) => {
  const b = Buffer.from(s, 'base64');
  return new Float32Array(b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength));
};

export interface ReferenceRequest {
  scene: SceneId;
  /** A short name of the camera for the cache file (e.g. 'default'). */
  cameraName: string;
  camera: CameraSpec;
  radius: number;
  seed: number;
  snapshots: number[];
}

/** The cache file of a request: scene, camera, size, radius, rays, seed and a hash of all that decides the image. */
export function cacheFile(req: ReferenceRequest, root: string, cacheDir: string): string {
  const snaps = [...new Set(req.snapshots)].sort((a, b) => a - b);
  const hash = createHash('sha256');
  for (const f of SOURCES) hash.update(existsSync(join(root, f)) ? readFileSync(join(root, f)) : f);
  hash.update(rng.toString());
  hash.update(JSON.stringify({ ...req, snapshots: snaps, band: BAND_ROWS }));
  const key = hash.digest('hex').slice(0, 12);
  const { width: W, height: H } = req.camera;
  return join(cacheDir, `${req.scene}-${req.cameraName}-${W}x${H}-R${req.radius}-${snaps[snaps.length - 1]}rays-seed${req.seed}-${key}.json`);
}

export async function computeReference(pool: Pool, req: ReferenceRequest, root: string, cacheDir: string): Promise<Reference> {
  const snaps = [...new Set(req.snapshots)].sort((a, b) => a - b);
  const { width: W, height: H } = req.camera;
  const file = cacheFile(req, root, cacheDir);
  if (existsSync(file)) {
    try {
      const j = JSON.parse(readFileSync(file, 'utf8'));
      const snapshots = new Map<number, Float32Array>(Object.entries(j.snapshots as Record<string, string>).map(([k, v]) => [Number(k), unb64(v)]));
      const depth = unb64(j.depth);
      if (depth.length === W * H && snaps.every((s) => snapshots.get(s)?.length === W * H)) return { snapshots, depth, cached: true, ms: 0, file };
    } catch { /* recompute */ }
  }
  const jobs: Promise<{ y0: number; r: Awaited<ReturnType<Pool['run']>> }>[] = [];
  for (let y0 = 0; y0 < H; y0 += BAND_ROWS) {
    const y1 = Math.min(H, y0 + BAND_ROWS);
    // every band its own seed: the same seed would repeat one band's noise pattern in the next
    const job: RefJob = { kind: 'ref', scene: req.scene, camera: req.camera, y0, y1, radius: req.radius, seed: (req.seed * 100003 + y0) >>> 0, snapshots: snaps };
    jobs.push(pool.run(job).then((r) => ({ y0, r })));
  }
  const snapshots = new Map(snaps.map((s) => [s, new Float32Array(W * H)]));
  const depth = new Float32Array(W * H);
  let ms = 0;
  for (const { y0, r } of await Promise.all(jobs)) {
    const res = r as { images: Float32Array[]; depth: Float32Array; ms: number };
    snaps.forEach((s, i) => snapshots.get(s)!.set(res.images[i], y0 * W));
    depth.set(res.depth, y0 * W);
    ms += res.ms;
  }
  mkdirSync(cacheDir, { recursive: true });
  writeFileSync(file, JSON.stringify({
    scene: req.scene, camera: req.cameraName, spec: req.camera, radius: req.radius, seed: req.seed, width: W, height: H, snapshotRays: snaps,
    snapshots: Object.fromEntries([...snapshots].map(([k, v]) => [k, b64(v)])), depth: b64(depth),
  }));
  return { snapshots, depth, cached: false, ms, file };
}
