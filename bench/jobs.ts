// Work the benchmark hands to its worker processes (bench/worker.ts): bands of the
// ray-traced reference and of the depth-buffer reference. Pure data in, pure data out.
import type { SceneId } from '../src/state';

/** A camera exactly as the page builds it from its state: position, target, fov, canvas size, clip planes. */
export interface CameraSpec {
  position: [number, number, number];
  target: [number, number, number];
  fov: number;
  width: number;
  height: number;
  near: number;
  far: number;
}

/** Rows [y0, y1) (row 0 at the top) of the ray-traced K, with snapshots after each count of rays. */
export interface RefJob {
  kind: 'ref';
  scene: SceneId;
  camera: CameraSpec;
  y0: number;
  y1: number;
  radius: number;
  seed: number;
  /** Ascending ray counts per pixel at which the band's K is copied out. */
  snapshots: number[];
}

export interface RefResult {
  /** One band image (width x (y1 - y0)) per snapshot. */
  images: Float32Array[];
  /** Linear view depth of each pixel's primary hit (0 = background), as the G-buffer stores it. */
  depth: Float32Array;
  /** Rays traced (primary rays not counted). */
  rays: number;
  ms: number;
}

/** Rows [y0, y1) of K ray-marched against the page's depth buffer. */
export interface DepthJob {
  kind: 'depth';
  width: number;
  height: number;
  y0: number;
  y1: number;
  /** Linear view depth, width x height, row 0 at the top, 0 = background. */
  depth: Float32Array;
  /** View-space normals, 3 per pixel. */
  normal: Float32Array;
  /** The page camera's projection matrix and inverse (column-major, as three stores them). */
  proj: number[];
  projInv: number[];
  radius: number;
  rays: number;
  steps: number;
  seed: number;
  variants: DepthVariant[];
}

/**
 * ray: march each ray, occluded where the buffer is in front by less than `thickness`
 * (world units, Infinity allowed). point: SSAO's own test (common/occlusion.glsl) at one
 * point per ray at length max(sqrt(u), 0.05) R, with its bias (fraction of R) and range
 * check: the limit of infinitely many cosine-kernel SSAO samples.
 */
export type DepthVariant = { kind: 'ray'; thickness: number } | { kind: 'point'; bias: number };

export interface DepthResult {
  /** One band image per variant. */
  images: Float32Array[];
  ms: number;
}

export type Job = RefJob | DepthJob;
export type JobResult<J extends Job> = J extends RefJob ? RefResult : DepthResult;
