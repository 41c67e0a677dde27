// Ray-traced ground truth for K, on the CPU, so the reference shares no code path
// with the GL passes it judges. three-mesh-bvh does the ray casts; everything is
// in world space and seeded, so a reference image is reproducible.

import * as THREE from 'three';
import { attributeVersion, forEachDrawnMesh, Hash64, isWireframe, mapChannel, mapMatrix, mapUvAttribute, materialsOf, updateWorldAsDrawn, type SurfaceMaterial } from './signature';
import { MeshBVH, SAH } from 'three-mesh-bvh';
import { mix32, rng } from './kernel';

/** The closest surface along a ray. */
export interface SurfaceHit {
  point: THREE.Vector3;
  /** Unit geometric (face) normal, turned to face the ray's origin. */
  normal: THREE.Vector3;
  distance: number;
}

/** The visible triangles of a scene, in world space, behind one BVH. */
export interface ReferenceScene {
  /** World bounds of all triangles (empty when there are none). */
  readonly bounds: THREE.Box3;
  /** Number of triangles traced. */
  readonly triangles: number;
  /**
   * The closest hit within `far` of `origin` along the unit `direction`. `sides`:
   * 'material' culls by each material's side like the rasteriser (a BackSide room is
   * seen through from outside); 'both' counts both sides of every triangle.
   */
  intersect(origin: THREE.Vector3, direction: THREE.Vector3, far?: number, sides?: 'material' | 'both'): SurfaceHit | null;
  /**
   * How many of `rays` cosine-weighted hemisphere directions around the unit normal `n`
   * hit no surface within `radius` of `p`; K(p) is that count over `rays`.
   *
   * Ray i (firstIndex <= i < firstIndex + rays) is point i of a 2D Sobol sequence,
   * Owen-scrambled (Burley's hash) with two seeds drawn from `random` (called exactly
   * twice), mapped to the disc as (sqrt(u), 2 pi v) and lifted to the hemisphere
   * (Malley's method). Every aligned block of 2^k points is a (0,k,2)-net, so calls
   * with firstIndex = rays taken so far and a `random` that yields the same seeds
   * continue one stratification; each point is uniform, so the estimate is unbiased.
   * `radius` <= 0 means K = 1 (nothing is hit within 0): returns `rays`.
   */
  visibility(p: THREE.Vector3, n: THREE.Vector3, radius: number, rays: number, random: () => number, firstIndex?: number): number;
  dispose(): void;
}

function reverseBits(x: number): number {
  x = ((x >>> 1) & 0x55555555) | ((x & 0x55555555) << 1);
  x = ((x >>> 2) & 0x33333333) | ((x & 0x33333333) << 2);
  x = ((x >>> 4) & 0x0f0f0f0f) | ((x & 0x0f0f0f0f) << 4);
  x = ((x >>> 8) & 0x00ff00ff) | ((x & 0x00ff00ff) << 8);
  return ((x >>> 16) | (x << 16)) >>> 0;
}

/** Second Sobol dimension (Pascal matrix mod 2); the first is reverseBits(i). */
function sobol2(i: number): number {
  let r = 0;
  for (let v = 0x80000000; i; i >>>= 1, v ^= v >>> 1) if (i & 1) r ^= v;
  return r >>> 0;
}

/**
 * Owen scrambling by Burley's hash (JCGT 9(4), 2020): a Laine-Karras permutation on
 * the reversed bits. The seed is added first and the rest is a fixed bijection, so
 * for a uniform seed every scrambled point is exactly uniform.
 */
function owen(x: number, seed: number): number {
  x = (reverseBits(x) + seed) | 0;
  x ^= Math.imul(x, 0x6c50b47c);
  x ^= Math.imul(x, 0xb82f1e52);
  x ^= Math.imul(x, 0xc7afe638);
  x ^= Math.imul(x, 0x8d22f6e6);
  return reverseBits(x >>> 0);
}

const TWO32 = 4294967296;

/** The triangle ranges of a geometry the renderer draws: groups (for a material array) clipped to drawRange. */
function drawnRanges(mesh: THREE.Mesh): { start: number; end: number; material: THREE.Material }[] {
  const g = mesh.geometry;
  const total = g.index ? g.index.count : g.getAttribute('position').count;
  const lo = Math.max(0, g.drawRange.start), hi = Math.min(total, lo + g.drawRange.count);
  const clip = (start: number, end: number, material: THREE.Material | undefined) =>
    // a wireframe draws lines, no faces (isWireframe)
    material && material.visible && !isWireframe(material) ? [{ start: Math.max(start, lo), end: Math.min(end, hi), material }] : [];
  if (!Array.isArray(mesh.material)) return clip(lo, hi, mesh.material);
  const materials = mesh.material;
  return g.groups.flatMap((gr) => clip(gr.start, gr.start + gr.count, materials[gr.materialIndex ?? 0]));
}

/**
 * A cut-out material (alphaTest > 0, glTF alphaMode MASK) as the reference reads it: a
 * surface point is there where opacity times its colour map's alpha, at the nearest texel,
 * is at least alphaTest, as the G-buffer's fragments are (geometry.frag.glsl).
 */
export interface CutOut {
  map: THREE.Texture;
  alpha: ArrayLike<number>;
  width: number;
  height: number;
  /** alpha = opacity * alpha[i] * scale, from the texel's bytes or floats */
  scale: number;
  alphaTest: number;
}

/** A texture's RGBA texels (bytes, or floats in [0, 1]), rows in the order they are stored; null where they cannot be read. */
export type Texels = { data: ArrayLike<number>; width: number; height: number } | null;

/**
 * Reads a compressed texture's texels back from the GPU, which alone can decode it
 * (Pipeline.readTexels); the reference is given one where it runs beside a renderer.
 */
export type TexelReader = (map: THREE.CompressedTexture) => Texels;

/**
 * The RGBA texels of a colour map: a DataTexture's, an image's through a 2D canvas, a
 * compressed texture's (KTX2) through `readTexels`; null where they cannot be read
 * (cross-origin, or compressed with no reader).
 */
function mapTexels(map: THREE.Texture, readTexels?: TexelReader): Texels {
  const img = map.image as { data?: ArrayLike<number>; width?: number; height?: number } | null;
  const width = img?.width ?? 0, height = img?.height ?? 0;
  if (!img || !(width > 0 && height > 0)) return null;
  // three never flips a compressed texture (flipY has no effect on it): its rows are as stored
  if ((map as THREE.CompressedTexture).isCompressedTexture) return readTexels?.(map as THREE.CompressedTexture) ?? null;
  // a DataTexture: RGBA bytes or floats (other formats and types are traced as opaque)
  if (img.data) {
    const known = img.data instanceof Uint8Array || img.data instanceof Uint8ClampedArray || img.data instanceof Float32Array;
    return known && map.format === THREE.RGBAFormat && img.data.length >= width * height * 4 ? { data: img.data, width, height } : null;
  }
  if (typeof OffscreenCanvas === 'undefined') return null;
  try {
    const ctx = new OffscreenCanvas(width, height).getContext('2d')!;
    ctx.drawImage(img as CanvasImageSource, 0, 0);
    return { data: ctx.getImageData(0, 0, width, height).data, width, height };
  } catch {
    // a tainted (cross-origin) canvas cannot be read: the material is traced as opaque
    return null;
  }
}

/** The cut-out a material makes (CutOut), 'none' where it draws whole, 'all' where it draws nothing. */
function cutOutOf(material: THREE.Material, readTexels?: TexelReader): CutOut | 'none' | 'all' {
  if (!(material.alphaTest > 0)) return 'none';
  const map = (material as SurfaceMaterial).map;
  const texels = map ? mapTexels(map, readTexels) : null;
  if (!map || !texels) return material.opacity < material.alphaTest ? 'all' : 'none';
  mapMatrix(map);
  const bytes = !(texels.data instanceof Float32Array);
  return { map, alpha: texels.data, width: texels.width, height: texels.height, scale: material.opacity / (bytes ? 255 : 1), alphaTest: material.alphaTest };
}

/** Whether the cut-out is clear at texture coordinate uv (changed in place by the map's transform and wrapping). */
function cutAway(c: CutOut, uv: THREE.Vector2): boolean {
  // the map's matrix (mapMatrix, brought up to date in cutOutOf), wrapping and flipY
  c.map.transformUv(uv);
  const x = Math.min(c.width - 1, Math.max(0, Math.floor(uv.x * c.width)));
  const y = Math.min(c.height - 1, Math.max(0, Math.floor(uv.y * c.height)));
  return c.alpha[(y * c.width + x) * 4 + 3] * c.scale < c.alphaTest;
}

/**
 * A typed array written at its end, for the gather: sized once for the scene
 * (gatherReferenceScene), doubled should a write pass that. Pushed onto JS arrays and
 * copied into typed ones after, 10.6M triangles (10,000 instanced spheres and a
 * 1M-triangle one) took 2.1-3.5 s in Node, 0.7-1.0 s written in place (docs/changes.md).
 */
class Growing<A extends Float64Array | Uint32Array> {
  length = 0;
  constructor(private data: A, private readonly make: (n: number) => A) {}
  /** The array, with room for `n` more at [length, length + n). */
  reserve(n: number): A {
    if (this.length + n > this.data.length) {
      const next = this.make(Math.max(2 * this.data.length, this.length + n));
      next.set(this.data.subarray(0, this.length));
      this.data = next;
    }
    return this.data;
  }
  push(x: number): void { this.reserve(1)[this.length++] = x; }
  /** What was written, not a copy. */
  view(): A { return this.data.subarray(0, this.length) as A; }
}
const growingFloats = () => new Growing(new Float64Array(1024), (n) => new Float64Array(n));
const growingIndices = () => new Growing(new Uint32Array(1024), (n) => new Uint32Array(n));

/** Where appendMesh writes: the triangles by material side, and the cut-out ones apart with their own vertices. */
interface Gathered {
  /** world positions, in doubles until they are made relative to their centre */
  positions: Growing<Float64Array>;
  buckets: Growing<Uint32Array>[];
  /** cut-out triangles: three vertices each, their texture coordinates, and the CutOut each belongs to */
  cutPositions: number[];
  cutUvs: number[];
  cutIds: number[];
  cutBuckets: number[][];
  cuts: CutOut[];
  /** each material's cut-out once (its map is read once): an index into cuts, or 'none' / 'all' */
  cutOf: Map<THREE.Material, number | 'none' | 'all'>;
  readTexels?: TexelReader;
}

/** A BatchedMesh's instance as three keeps it (its private list: three has no public way to list the instances in use). */
interface BatchedInstance { active: boolean; visible: boolean; geometryIndex: number }
function batchedInstances(mesh: THREE.BatchedMesh): BatchedInstance[] {
  return (mesh as unknown as { _instanceInfo: BatchedInstance[] })._instanceInfo;
}

/** A part of a mesh drawn with one world matrix (drawnParts). */
interface DrawnPart { matrix: THREE.Matrix4; first: number; count: number; ranges: ReturnType<typeof drawnRanges> }

/**
 * The parts of `mesh` that are drawn, each a world matrix with the vertices it moves and
 * its ranges of the index (or of the vertices): the mesh once, each instance of an
 * InstancedMesh, and each visible instance of a BatchedMesh with its geometry's part of
 * the batch.
 */
function drawnParts(mesh: THREE.Mesh): DrawnPart[] {
  const batched = mesh as unknown as THREE.BatchedMesh;
  if (batched.isBatchedMesh) {
    const material = mesh.material as THREE.Material;
    return batchedInstances(batched).flatMap((inst, id) => {
      if (!inst.active || !inst.visible || !material.visible) return [];
      const r = batched.getGeometryRangeAt(inst.geometryIndex);
      const matrix = batched.getMatrixAt(id, new THREE.Matrix4()).premultiply(mesh.matrixWorld);
      return [{ matrix, first: r.vertexStart, count: r.vertexCount, ranges: [{ start: r.start, end: r.start + r.count, material }] }];
    });
  }
  const count = mesh.geometry.getAttribute('position').count, ranges = drawnRanges(mesh);
  const inst = mesh as THREE.InstancedMesh;
  if (!inst.isInstancedMesh) return [{ matrix: mesh.matrixWorld, first: 0, count, ranges }];
  return Array.from({ length: inst.count }, (_, k) => ({ matrix: inst.getMatrixAt(k, new THREE.Matrix4()).premultiply(mesh.matrixWorld), first: 0, count, ranges }));
}

/**
 * Appends the triangles of `mesh` (which has positions) as drawn (morphs and skinning
 * applied, once per part of it: drawnParts) in world space, each to the bucket of its
 * material's side; a cut-out material's with their texture coordinates, and none of a
 * material that cuts out all.
 */
function appendMesh(mesh: THREE.Mesh, parts: DrawnPart[], out: Gathered): void {
  const g = mesh.geometry;
  const pos = g.getAttribute('position');
  // a material's cut-out once per mesh, and its texture coordinates: the set its map reads (glTF texCoord), as the G-buffer does
  const cutOf = (material: THREE.Material) => {
    let cut = out.cutOf.get(material);
    if (cut === undefined) {
      const c = cutOutOf(material, out.readTexels);
      cut = c !== 'none' && c !== 'all' ? out.cuts.push(c) - 1 : c;
      out.cutOf.set(material, cut);
    }
    const uv = typeof cut === 'number' ? g.getAttribute(mapUvAttribute(out.cuts[cut].map)) : undefined;
    return { cut, uv };
  };
  // the vertices as drawn (morphs, skinning), once per mesh for all its instances; flat,
  // not a Vector3 each (0.3 s and their garbage for a 1M-triangle sphere in Node)
  const local = new Float64Array(3 * pos.count);
  const v = new THREE.Vector3();
  for (let i = 0; i < pos.count; i++) mesh.getVertexPosition(i, v).toArray(local, 3 * i);
  const index = g.index ? g.index.array : null;
  const vertex = (i: number) => (index ? index[i] : i);
  const mirrored = mesh.matrixWorld.determinant() < 0;
  for (const part of parts) {
    // vertex j of the part is base + j - part.first
    const base = out.positions.length / 3 - part.first;
    // vertices with a non-finite coordinate: the rasteriser drops their triangles, and the
    // BVH's bounds would be NaN with them
    const bad = new Set<number>();
    const p = out.positions.reserve(3 * part.count);
    let at = out.positions.length;
    // Vector3.applyMatrix4's arithmetic, in the same order, written out
    const e = part.matrix.elements;
    for (let j = part.first; j < part.first + part.count; j++) {
      const x = local[3 * j], y = local[3 * j + 1], z = local[3 * j + 2];
      const w = 1 / (e[3] * x + e[7] * y + e[11] * z + e[15]);
      let wx = (e[0] * x + e[4] * y + e[8] * z + e[12]) * w;
      let wy = (e[1] * x + e[5] * y + e[9] * z + e[13]) * w;
      let wz = (e[2] * x + e[6] * y + e[10] * z + e[14]) * w;
      // (such a vertex is kept, at the origin and unused, so the bounds stay finite)
      if (!Number.isFinite(wx + wy + wz)) { bad.add(j); wx = wy = wz = 0; }
      p[at++] = wx; p[at++] = wy; p[at++] = wz;
    }
    out.positions.length = at;
    const drawn = (i: number) => !bad.size || !(bad.has(vertex(i)) || bad.has(vertex(i + 1)) || bad.has(vertex(i + 2)));
    // a mirroring transform flips the winding; the renderer flips its front face to match,
    // by the object's matrix alone: a mirrored instance of an InstancedMesh or a BatchedMesh
    // is drawn inside out, and traced so (once traced the right way out: RMSE 0.74 on it)
    const [b, c] = mirrored ? [2, 1] : [1, 2];
    for (const r of part.ranges) {
      const { cut, uv } = cutOf(r.material);
      if (cut === 'all') continue;
      const side = SIDES.indexOf(r.material.side);
      if (cut === 'none') {
        const bucket = out.buckets[side];
        const dst = bucket.reserve(r.end - r.start);
        let n = bucket.length;
        for (let i = r.start; i + 2 < r.end; i += 3) {
          if (!drawn(i)) continue;
          dst[n++] = base + vertex(i); dst[n++] = base + vertex(i + b); dst[n++] = base + vertex(i + c);
        }
        bucket.length = n;
        continue;
      }
      const bucket = out.cutBuckets[side];
      for (let i = r.start; i + 2 < r.end; i += 3) {
        if (!drawn(i)) continue;
        for (const k of [0, b, c]) {
          const j = vertex(i + k);
          bucket.push(out.cutPositions.length / 3);
          const q = (base + j) * 3;
          out.cutPositions.push(p[q], p[q + 1], p[q + 2]);
          // without texture coordinates the G-buffer reads the map at (0, 0) too
          out.cutUvs.push(uv ? uv.getX(j) : 0, uv ? uv.getY(j) : 0);
          out.cutIds.push(cut);
        }
      }
    }
  }
}

const SIDES = [THREE.FrontSide, THREE.BackSide, THREE.DoubleSide];

const instanceMatrix = new THREE.Matrix4();

/**
 * What buildReferenceScene reads of `root`, as a 64-bit hash (Hash64): its visible
 * meshes (on one of `layers`, where given), their geometry (by id and the versions of its positions and index), materials'
 * sides and cut-outs, instances (a BatchedMesh's too), world matrices, morph weights and skeleton poses. A mesh added, removed, moved, hidden or given new
 * positions (needsUpdate) through window.demo.scene changes it. Brings the world matrices
 * up to date first, as three does (updateWorldAsDrawn).
 */
export function geometrySignature(root: THREE.Object3D, layers?: THREE.Layers): string {
  updateWorldAsDrawn(root);
  const h = new Hash64();
  const add = (x: number) => h.add(x);
  forEachDrawnMesh(root, layers, (m) => {
    const g = m.geometry;
    add(attributeVersion(g.getAttribute('position')));
    add(m.id); add(g.id); add(g.index?.version ?? -1); add(g.drawRange.start); add(g.drawRange.count);
    for (const x of materialsOf(m)) {
      add(x.visible && !isWireframe(x) ? x.side : -1);
      // a cut-out (CutOut): what it cuts with
      if (x.alphaTest > 0) {
        const map = (x as SurfaceMaterial).map;
        add(x.alphaTest); add(x.opacity); add(map?.id ?? -1); add(map?.version ?? -1);
        if (map) { for (const e of mapMatrix(map).elements) add(e); add(mapChannel(map)); add(attributeVersion(g.getAttribute(mapUvAttribute(map)))); }
      }
    }
    const inst = m as THREE.InstancedMesh;
    if (inst.isInstancedMesh) { add(inst.count); add(inst.instanceMatrix.version); }
    // a BatchedMesh's instances: which are drawn, with which geometry, where (it keeps no version of them)
    const batched = m as unknown as THREE.BatchedMesh;
    if (batched.isBatchedMesh) {
      batchedInstances(batched).forEach((b, id) => {
        if (!b.active) return;
        add(id); add(Number(b.visible)); add(b.geometryIndex);
        for (const e of batched.getMatrixAt(id, instanceMatrix).elements) add(e);
      });
    }
    for (const e of m.matrixWorld.elements) add(e);
    // a morph's weights and a skeleton's pose move the vertices as drawn (appendMesh)
    for (const w of m.morphTargetInfluences ?? []) add(w);
    const skinned = m as THREE.SkinnedMesh;
    if (skinned.isSkinnedMesh) for (const b of skinned.skeleton.bones) for (const e of b.matrixWorld.elements) add(e);
  });
  return h.value;
}

/** The drawn triangles of a scene in one world-space geometry, before their BVH (gatherReferenceScene). */
export interface ReferenceGeometry {
  /** positions, the index in one group per side (SIDES), and with cut-outs `uv` */
  readonly geometry: THREE.BufferGeometry;
  readonly triangles: number;
  /** world bounds of the triangles (empty when there are none) */
  readonly bounds: THREE.Box3;
  /** the world point the geometry's positions are relative to: the centre of `bounds` */
  readonly offset: THREE.Vector3;
  readonly cuts: CutOut[];
  /** which CutOut a vertex belongs to (-1: none), or null without cut-outs */
  readonly vertexCut: Int32Array | null;
}

/** How the reference's BVH is built (here, or in a worker: ReferenceRunner). */
export const BVH_OPTIONS = { strategy: SAH };

/**
 * Gathers the drawn triangles of every visible Mesh under `root` (on one of `layers`,
 * where given: the camera's; an InstancedMesh or a BatchedMesh per instance) into one
 * world-space geometry, for a BVH (tracedReferenceScene). Brings the world matrices up to
 * date first, as three does (updateWorldAsDrawn). `readTexels` reads a compressed cut-out
 * map (mapTexels).
 */
export function gatherReferenceScene(root: THREE.Object3D, layers?: THREE.Layers, readTexels?: TexelReader): ReferenceGeometry {
  updateWorldAsDrawn(root);
  const out: Gathered = { positions: growingFloats(), buckets: SIDES.map(growingIndices), cutPositions: [], cutUvs: [], cutIds: [], cutBuckets: SIDES.map(() => []), cuts: [], cutOf: new Map(), readTexels };
  // the drawn parts first, to size the arrays once: grown as they filled, their copies
  // took a third of the gather of 10.6M triangles
  const meshes: { mesh: THREE.Mesh; parts: DrawnPart[] }[] = [];
  let vertices = 0;
  const sideIndices = SIDES.map(() => 0);
  forEachDrawnMesh(root, layers, (mesh) => {
    if (!mesh.geometry.getAttribute('position')) return;
    const parts = drawnParts(mesh);
    meshes.push({ mesh, parts });
    for (const part of parts) {
      vertices += part.count;
      for (const r of part.ranges) sideIndices[SIDES.indexOf(r.material.side)] += Math.max(0, r.end - r.start);
    }
  });
  out.positions.reserve(3 * vertices);
  sideIndices.forEach((n, i) => out.buckets[i].reserve(n));
  for (const { mesh, parts } of meshes) appendMesh(mesh, parts, out);
  // the cut-out triangles' own vertices after all others
  const first = out.positions.length / 3;
  out.cutBuckets.forEach((bucket, i) => { for (const j of bucket) out.buckets[i].push(first + j); });
  const geometry = new THREE.BufferGeometry();
  const world = out.positions.view();
  const positions = new Float32Array(world.length + out.cutPositions.length);
  // float32 world coordinates step by 0.008 at 1e5 from the origin, which speckled the
  // reference there (K off by over 0.1 in 900 of 57,600 pixels, the estimators unmoved):
  // the triangles are stored relative to the centre of their bounds (taken in doubles).
  // The cut-out vertices are copies of gathered ones, so they leave the bounds as they are
  const bounds = new THREE.Box3().setFromArray(world);
  const offset = bounds.isEmpty() ? new THREE.Vector3() : bounds.getCenter(new THREE.Vector3());
  const o = offset.toArray();
  for (let i = 0; i < world.length; i += 3) {
    positions[i] = world[i] - o[0];
    positions[i + 1] = world[i + 1] - o[1];
    positions[i + 2] = world[i + 2] - o[2];
  }
  for (let i = 0, at = world.length; i < out.cutPositions.length; i++) positions[at + i] = out.cutPositions[i] - o[i % 3];
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  // which CutOut a vertex belongs to (-1: none); only with cut-outs, so that no other scene pays for the hits' texture coordinates
  let vertexCut: Int32Array | null = null;
  if (out.cuts.length) {
    vertexCut = new Int32Array(first + out.cutIds.length).fill(-1);
    vertexCut.set(out.cutIds, first);
    const uvs = new Float32Array(2 * vertexCut.length);
    uvs.set(out.cutUvs, 2 * first);
    geometry.setAttribute('uv', new THREE.BufferAttribute(uvs, 2));
  }
  const buckets = out.buckets;
  const indices = new Uint32Array(buckets.reduce((n, bucket) => n + bucket.length, 0));
  buckets.reduce((at, bucket) => { indices.set(bucket.view(), at); return at + bucket.length; }, 0);
  geometry.setIndex(new THREE.BufferAttribute(indices, 1));
  // one group per side (so at most three BVH roots): group i is drawn with sideMaterials[i]
  let start = 0;
  buckets.forEach((bucket, i) => {
    if (bucket.length) geometry.addGroup(start, bucket.length, i);
    start += bucket.length;
  });
  return { geometry, triangles: start / 3, bounds, offset, cuts: out.cuts, vertexCut };
}

/**
 * The scene of `gathered` (gatherReferenceScene) and `bvh`, its BVH built with
 * BVH_OPTIONS (null for a scene without triangles). Occlusion ignores materials: both
 * sides of every triangle occlude, since rooms are seen from inside. Primary rays
 * (intersect) honour each material's side, as the rasteriser does.
 */
export function tracedReferenceScene(gathered: ReferenceGeometry, bvh: MeshBVH | null): ReferenceScene {
  const { geometry, bounds, offset, cuts, vertexCut } = gathered;
  const count = gathered.triangles;
  const sideMaterials = SIDES.map((side) => new THREE.MeshBasicMaterial({ side }));
  const size = bounds.isEmpty() ? 0 : bounds.getSize(new THREE.Vector3()).length();
  const ray = new THREE.Ray();
  const t1 = new THREE.Vector3(), t2 = new THREE.Vector3(), nn = new THREE.Vector3();
  // The closest hit that is not cut away, from near on: past a clear texel of a cut-out,
  // cast again from just beyond it (a relative step, so large distances advance too)
  const firstHit = (side: THREE.Side | THREE.Material[], near: number, far: number) => {
    for (;;) {
      const hit = bvh!.raycastFirst(ray, side, near, far);
      if (!hit || !vertexCut || !hit.face || vertexCut[hit.face.a] < 0 || !hit.uv || !cutAway(cuts[vertexCut[hit.face.a]], hit.uv)) return hit;
      near = Math.max(hit.distance * (1 + 1e-6), near + 1e-9 * size);
    }
  };

  return {
    bounds,
    triangles: count,
    intersect(origin, direction, far = Infinity, sides = 'material') {
      if (!bvh) return null;
      // in the geometry's frame (gatherReferenceScene's offset), and the hit back in the world's
      ray.origin.copy(origin).sub(offset);
      ray.direction.copy(direction);
      const hit = firstHit(sides === 'both' ? THREE.DoubleSide : sideMaterials, 0, far);
      if (!hit || !hit.face) return null;
      // the vertices are in world axes (only offset), so the face normal is the world
      // normal (no inverse transpose needed)
      const normal = hit.face.normal.clone();
      if (normal.dot(direction) > 0) normal.negate();
      return { point: hit.point.add(offset), normal, distance: hit.distance };
    },
    visibility(p, n, radius, rays, random, firstIndex = 0) {
      const s0 = (random() * TWO32) >>> 0, s1 = (random() * TWO32) >>> 0;
      rays = Math.max(0, Math.floor(rays));
      if (!(radius > 0) || !bvh) return rays;
      nn.copy(n).normalize();
      // Duff et al.'s branchless orthonormal basis (JCGT 6(1), 2017) around nn
      const sign = nn.z >= 0 ? 1 : -1;
      const a = -1 / (sign + nn.z), b = nn.x * nn.y * a;
      t1.set(1 + sign * nn.x * nn.x * a, sign * b, -sign * nn.x);
      t2.set(b, sign + nn.y * nn.y * a, -nn.y);
      // Self-intersection guard: start off the surface along n. 1e-4 R hides no real
      // occluder, capped by the scene size so a huge R does not lift the origin off
      // the scene; 1e-6 |p| (in the geometry's frame, relative to offset) stays above
      // float32 rounding of p and the vertices at large coordinates.
      ray.origin.copy(p).sub(offset);
      const big = Math.max(Math.abs(ray.origin.x), Math.abs(ray.origin.y), Math.abs(ray.origin.z));
      const eps = Math.max(1e-4 * Math.min(radius, size), 1e-6 * big);
      ray.origin.addScaledVector(nn, eps);
      let open = 0;
      for (let i = firstIndex; i < firstIndex + rays; i++) {
        const u = (owen(reverseBits(i), s0) + 0.5) / TWO32;
        const phi = 2 * Math.PI * ((owen(sobol2(i), s1) + 0.5) / TWO32);
        const r = Math.sqrt(u), z = Math.sqrt(1 - u);
        const x = r * Math.cos(phi), y = r * Math.sin(phi);
        ray.direction.set(
          x * t1.x + y * t2.x + z * nn.x,
          x * t1.y + y * t2.y + z * nn.y,
          x * t1.z + y * t2.z + z * nn.z,
        );
        if (!firstHit(THREE.DoubleSide, 0, radius)) open++;
      }
      return open;
    },
    dispose() {
      geometry.dispose();
      for (const m of sideMaterials) m.dispose();
      bvh = null;
    },
  };
}


/** The BVH of `gathered` built here, on this thread; null for a scene without triangles, which hits nothing. */
export function referenceBVH(gathered: ReferenceGeometry): MeshBVH | null {
  // MeshBVH needs at least one triangle
  return gathered.triangles ? new MeshBVH(gathered.geometry, BVH_OPTIONS) : null;
}

/** gatherReferenceScene, then its BVH built here (referenceBVH). */
export function buildReferenceScene(root: THREE.Object3D, layers?: THREE.Layers, readTexels?: TexelReader): ReferenceScene {
  const gathered = gatherReferenceScene(root, layers, readTexels);
  return tracedReferenceScene(gathered, referenceBVH(gathered));
}

const UNTRACED = 0, SURFACE = 1, BACKGROUND = 2;

/**
 * The coarsest grid of the order a reference visits a view's pixels in (SweepOrder): its
 * first sweep shows the whole view after 1/256 of it, then at a finer grid at each step.
 */
export const SWEEP_STRIDE = 16;

/**
 * The order in which a reference visits the pixels of a `width` x `height` image (row 0
 * at the top), coarse to fine: first the pixels whose x and y are multiples of
 * SWEEP_STRIDE, then at each halved stride s those of its grid that are not on the
 * coarser one, each level in scanline order. A pixel's place in it is its rank; the error
 * view's greys compute the same rank (sweepRank in lighting.frag.glsl). At 1280x720 the
 * first level is 3600 pixels; a sixteenth of the sweep in, every fourth pixel of every
 * fourth row has its rays, where a top-down sweep had reached row 45.
 */
export class SweepOrder {
  readonly width: number;
  readonly height: number;
  /** how many grid points the stride SWEEP_STRIDE >> j has: the rank where level j + 1 begins */
  private readonly ends: number[] = [];

  constructor(width: number, height: number) {
    this.width = width;
    this.height = height;
    for (let s = SWEEP_STRIDE; s >= 1; s >>= 1) this.ends.push(Math.ceil(width / s) * Math.ceil(height / s));
  }

  /** The pixel (y * width + x) of rank c. */
  pixel(c: number): number {
    let j = 0;
    while (c >= this.ends[j]) j++;
    const s = SWEEP_STRIDE >> j, gw = Math.ceil(this.width / s);
    let gx: number, gy: number;
    if (j === 0) {
      gx = c % gw;
      gy = Math.floor(c / gw);
    } else {
      // a pair of grid rows: the even one's odd columns (the even ones are coarser), then the odd row whole
      const q = c - this.ends[j - 1], half = gw >> 1, pair = Math.floor(q / (half + gw)), r = q % (half + gw);
      gy = 2 * pair + (r < half ? 0 : 1);
      gx = r < half ? 2 * r + 1 : r - half;
    }
    return gy * s * this.width + gx * s;
  }

  /** The rank of pixel (x, y). */
  rank(x: number, y: number): number {
    const s = this.stride(x, y);
    const gx = x / s, gy = y / s, gw = Math.ceil(this.width / s);
    if (s === SWEEP_STRIDE) return gy * gw + gx;
    const half = gw >> 1;
    return this.ends[Math.log2(SWEEP_STRIDE / s) - 1] + (gy >> 1) * (half + gw) + (gy % 2 === 0 ? (gx - 1) >> 1 : half + gx);
  }

  /** The stride of the level pixel (x, y) is on: the side of the block below and right of it that it stands for until the finer levels come. */
  stride(x: number, y: number): number {
    const bits = x | y;
    // the lowest set bit of either coordinate; (0, 0) is on every grid
    return bits === 0 ? SWEEP_STRIDE : Math.min(bits & -bits, SWEEP_STRIDE);
  }
}

/**
 * The pixels of an image one tracer takes: those whose rank in the SweepOrder is index,
 * index + count, ... Interleaved ranks share the work of a view with sky above and
 * geometry below evenly; the whole image is { index: 0, count: 1 }.
 */
export interface ReferencePart { readonly index: number; readonly count: number }
export const WHOLE: ReferencePart = { index: 0, count: 1 };

/** How many pixels of a `width` x `height` image `part` takes. */
export function partPixels(part: ReferencePart, width: number, height: number): number {
  return Math.max(0, Math.ceil((width * height - part.index) / part.count));
}

/** The matrix from a camera's normalized device coordinates to world space (its world matrix updated here). */
export function ndcToWorld(camera: THREE.PerspectiveCamera | THREE.OrthographicCamera): THREE.Matrix4 {
  camera.updateMatrixWorld();
  return new THREE.Matrix4().multiplyMatrices(camera.matrixWorld, camera.projectionMatrixInverse);
}

/**
 * Ground-truth K per pixel, accumulated progressively: call step() each frame. Each
 * pixel's visible point comes from a primary ray through its centre (cast once and
 * kept), its AO rays from ReferenceScene.visibility with a per-pixel seed derived from
 * `seed` and the pixel's place in the whole image, continuing one stratified sequence
 * across calls: a pixel's K does not depend on which part traced it.
 */
export class ReferenceAO {
  readonly width: number;
  readonly height: number;
  readonly radius: number;
  /** A pixel stops taking rays once it has this many. */
  readonly maxSamples: number;
  /** The pixels this reference traces; its arrays hold those only, in their order (pixelOf). */
  readonly part: ReferencePart;
  /** How many pixels the part has. */
  readonly pixels: number;
  /** The order it visits the image's pixels in. */
  readonly order: SweepOrder;
  private readonly scene: ReferenceScene;
  private readonly seed: number;
  private readonly toWorld: THREE.Matrix4;
  private readonly state: Uint8Array;
  private readonly points: Float64Array;
  private readonly normals: Float32Array;
  private readonly taken: Uint32Array;
  private readonly open: Uint32Array;
  /** the image `image` reads, made at the first read */
  private out: Float32Array | null;
  private cursor = 0;
  /** the first sweep has visited every pixel: each has had its primary ray */
  private swept = false;
  private fresh = false;
  /**
   * The fewest rays of a pixel not known to be background (maxSamples when there is none),
   * and how many pixels have that many: kept as rays are added, and found again by a scan
   * only when the last of those pixels gains rays (once a sweep). Scanned every call, it
   * took a worker 6.7-7.0 ms of every 25 ms slice at 1280x720 (Node, this machine).
   */
  private minTaken = 0;
  private atMin = 0;
  private readonly p = new THREE.Vector3();
  private readonly n = new THREE.Vector3();

  /**
   * `view`: the camera, whose world matrix (updated here) and projection matrix are
   * taken as they are now (call updateProjectionMatrix first if its aspect or planes
   * changed), or its ndcToWorld matrix. `recycle`: a reference of the same size and part
   * that is no longer used, whose arrays this one takes over (its image among them).
   */
  constructor(scene: ReferenceScene, view: THREE.PerspectiveCamera | THREE.OrthographicCamera | THREE.Matrix4,
    width: number, height: number, radius: number, seed: number, maxSamples = Infinity, recycle?: ReferenceAO, part: ReferencePart = WHOLE) {
    this.scene = scene;
    this.width = Math.max(1, Math.floor(width));
    this.height = Math.max(1, Math.floor(height));
    this.radius = radius;
    this.seed = mix32(seed >>> 0);
    this.maxSamples = maxSamples;
    this.part = part;
    this.toWorld = view instanceof THREE.Matrix4 ? view.clone() : ndcToWorld(view);
    this.order = new SweepOrder(this.width, this.height);
    const count = this.pixels = partPixels(part, this.width, this.height);
    // a new view of the same size, as each frame of a camera move in the error view makes,
    // reuses the arrays (49 bytes a pixel: 45 MB to allocate at 1280x720, 7-12 ms in Node).
    // Only the counts need clearing: a point and normal are written before they are read,
    // and the image is written whole on each refresh
    const old = recycle?.state.length === count && recycle.width === this.width && recycle.height === this.height ? recycle : null;
    this.state = old ? old.state.fill(UNTRACED) : new Uint8Array(count);
    // float64: a float32 point would sit up to an ulp off its triangle
    this.points = old ? old.points : new Float64Array(count * 3);
    this.normals = old ? old.normals : new Float32Array(count * 3);
    this.taken = old ? old.taken.fill(0) : new Uint32Array(count);
    this.open = old ? old.open.fill(0) : new Uint32Array(count);
    this.out = old ? old.out : null;
    // every pixel untraced, with no rays; none at all: nothing to trace
    this.minTaken = count ? 0 : this.maxSamples;
    this.atMin = count;
  }

  /**
   * Rays per pixel accumulated so far: the minimum over the pixels with geometry (a
   * background pixel is exact with none), and maxSamples once every pixel is known to be
   * background.
   */
  get samples(): number {
    return this.minTaken;
  }

  /** Every pixel with geometry has maxSamples rays. */
  get done(): boolean {
    return this.samples >= this.maxSamples;
  }

  /**
   * How many pixels of the part, in its order (pixelOf), have had their primary ray (and a
   * pixel with geometry its first rays): the first sweep's progress, all of them after
   * it. The others read 1 in `image` for want of data.
   */
  get known(): number {
    return this.swept ? this.pixels : this.cursor;
  }

  /**
   * K per pixel of the image, row 0 at the top; background pixels, those not yet traced
   * and those of other parts read 1. The same array every time, refreshed on read: copy it
   * to keep a snapshot.
   */
  get image(): Float32Array {
    return this.refresh();
  }

  /**
   * Gives up to `raysPerPixel` more rays to each pixel, in the part's order from where
   * the last call stopped, until one sweep is complete or `timeBudgetMs` has passed
   * (checked after each pixel, so every call with pixels to visit advances by at least
   * one). Returns where it began, in the part's pixels, and how many it visited from
   * there (wrapping past the last to the first).
   */
  step(raysPerPixel: number, timeBudgetMs: number): { start: number; visited: number } {
    const rays = Math.max(1, Math.floor(raysPerPixel));
    const count = this.pixels;
    const start = this.cursor;
    const t0 = performance.now();
    let visited = 0;
    while (visited < count) {
      const traced = this.trace(this.cursor, rays);
      visited++;
      this.cursor = (this.cursor + 1) % count;
      if (this.cursor === 0) this.swept = true;
      // the clock is read after a pixel that traced: a known background pixel is a compare
      if (traced && performance.now() - t0 >= timeBudgetMs) break;
    }
    this.fresh = false;
    return { start, visited };
  }

  /** The pixel of the image (y * width + x, row 0 at the top) that the part's pixel `l` is. */
  pixelOf(l: number): number {
    return this.order.pixel(this.part.index + this.part.count * l);
  }

  /** Gives the part's pixel l up to `rays` more rays; returns whether it traced any (its primary ray included). */
  private trace(l: number, rays: number): boolean {
    const primary = this.state[l] === UNTRACED;
    const i = this.pixelOf(l);
    if (primary) this.castPrimary(l, i);
    // a background pixel takes no rays: nothing under it to occlude (K = 1, exact)
    if (this.state[l] !== SURFACE) return primary;
    const want = Math.min(rays, this.maxSamples - this.taken[l]);
    if (want <= 0) return primary;
    const pt = this.points, nm = this.normals;
    this.p.set(pt[l * 3], pt[l * 3 + 1], pt[l * 3 + 2]);
    this.n.set(nm[l * 3], nm[l * 3 + 1], nm[l * 3 + 2]);
    // seeded by the pixel's place in the whole image, whichever part traces it
    const before = this.taken[l];
    this.open[l] += this.scene.visibility(this.p, this.n, this.radius, want, rng(this.seed ^ i), before);
    this.taken[l] = before + want;
    this.leaveMin(before);
    return true;
  }

  /** Casts the primary ray of pixel i of the whole image, the part's pixel l. */
  private castPrimary(l: number, i: number): void {
    const x = i % this.width, y = Math.floor(i / this.width);
    const nx = ((x + 0.5) / this.width) * 2 - 1;
    const ny = 1 - ((y + 0.5) / this.height) * 2;
    // near and far plane points: one path for perspective and orthographic cameras,
    // clipped like the rasteriser clips
    const from = new THREE.Vector3(nx, ny, -1).applyMatrix4(this.toWorld);
    const dir = new THREE.Vector3(nx, ny, 1).applyMatrix4(this.toWorld).sub(from);
    const far = dir.length();
    const hit = far > 0 ? this.scene.intersect(from, dir.divideScalar(far), far) : null;
    if (!hit) {
      this.state[l] = BACKGROUND;
      this.leaveMin(0);
      return;
    }
    this.state[l] = SURFACE;
    this.points.set([hit.point.x, hit.point.y, hit.point.z], l * 3);
    this.normals.set([hit.normal.x, hit.normal.y, hit.normal.z], l * 3);
  }

  /** K of the part's pixel l as `image` reads it, without refreshing the whole image. */
  kAt(l: number): number {
    const t = this.taken[l];
    return this.state[l] === BACKGROUND || t === 0 ? 1 : this.open[l] / t;
  }

  /** K of the `visited` pixels of the part from its pixel `start` on (wrapping), as step() returns them. */
  kOf(start: number, visited: number): Float32Array {
    const k = new Float32Array(visited);
    for (let j = 0; j < visited; j++) k[j] = this.kAt((start + j) % this.pixels);
    return k;
  }

  private refresh(): Float32Array {
    const out = this.out ??= new Float32Array(this.width * this.height);
    if (this.fresh) return out;
    if (this.part.count > 1) out.fill(1);
    for (let l = 0; l < this.pixels; l++) out[this.pixelOf(l)] = this.kAt(l);
    this.fresh = true;
    return out;
  }

  /** Pixel l, which had `before` rays, has left the fewest (its rays grew, or it is background): minTaken found again once none is left there. */
  private leaveMin(before: number): void {
    if (before !== this.minTaken || --this.atMin > 0) return;
    let min = Infinity, at = 0;
    for (let l = 0; l < this.state.length; l++) {
      if (this.state[l] === BACKGROUND) continue;
      const t = this.taken[l];
      if (t < min) { min = t; at = 1; } else if (t === min) at++;
    }
    // no pixel with geometry: the image is exact
    this.minTaken = min === Infinity ? this.maxSamples : min;
    this.atMin = at;
  }
}
