// The ray-traced reference off the page's thread: the messages between the page
// (ReferenceRunner) and its tracers (referenceWorker.ts), the scene as plain data for
// them, and what a tracer does with each message. Each tracer takes interleaved pixels of
// the view's sweep order (ReferencePart) and sends K back as it traces them.

import * as THREE from 'three';
import { MeshBVH, type SerializedBVH } from 'three-mesh-bvh';
import { ReferenceAO, tracedReferenceScene, type CutOut, type ReferenceGeometry, type ReferencePart, type ReferenceScene } from './reference';

/** A cut-out as plain data: its map's alpha and the part of the map that transformUv reads. */
interface PackedCut extends Omit<CutOut, 'map'> {
  mapping: THREE.AnyMapping;
  matrix: number[];
  wrapS: THREE.Wrapping;
  wrapT: THREE.Wrapping;
  flipY: boolean;
}

/** A ReferenceGeometry and its BVH as plain data (structured-cloneable). */
export interface PackedScene {
  positions: Float32Array;
  uv: Float32Array | null;
  index: Uint32Array;
  groups: { start: number; count: number; materialIndex: number }[];
  triangles: number;
  bounds: number[];
  offset: number[];
  cuts: PackedCut[];
  vertexCut: Int32Array | null;
  bvh: SerializedBVH | null;
}

export function packScene(gathered: ReferenceGeometry, bvh: MeshBVH | null): PackedScene {
  const g = gathered.geometry;
  return {
    positions: g.getAttribute('position').array as Float32Array,
    uv: (g.getAttribute('uv')?.array as Float32Array | undefined) ?? null,
    index: g.getIndex()!.array as Uint32Array,
    groups: g.groups.map((gr) => ({ start: gr.start, count: gr.count, materialIndex: gr.materialIndex ?? 0 })),
    triangles: gathered.triangles,
    bounds: [...gathered.bounds.min.toArray(), ...gathered.bounds.max.toArray()],
    offset: gathered.offset.toArray(),
    cuts: gathered.cuts.map(({ map, ...c }) => ({ ...c, mapping: map.mapping, matrix: map.matrix.toArray(), wrapS: map.wrapS, wrapT: map.wrapT, flipY: map.flipY })),
    vertexCut: gathered.vertexCut,
    // the page keeps its BVH: postMessage copies the buffers
    bvh: bvh ? MeshBVH.serialize(bvh, { cloneBuffers: false }) : null,
  };
}

/** The bytes of a PackedScene's arrays: what each tracer holds a copy of. */
export function packedBytes(p: PackedScene): number {
  const cuts = p.cuts.reduce((n, c) => n + c.alpha.length * ((c.alpha as Float32Array).BYTES_PER_ELEMENT ?? 8), 0);
  const bvh = p.bvh ? p.bvh.roots.reduce((n, r) => n + r.byteLength, 0) : 0;
  return p.positions.byteLength + (p.uv?.byteLength ?? 0) + p.index.byteLength + (p.vertexCut?.byteLength ?? 0) + cuts + bvh;
}

/** The ReferenceScene of a PackedScene, as tracedReferenceScene makes it from the gathered geometry and BVH. */
export function unpackScene(p: PackedScene): ReferenceScene {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(p.positions, 3));
  if (p.uv) geometry.setAttribute('uv', new THREE.BufferAttribute(p.uv, 2));
  geometry.setIndex(new THREE.BufferAttribute(p.index, 1));
  for (const gr of p.groups) geometry.addGroup(gr.start, gr.count, gr.materialIndex);
  const cuts = p.cuts.map(({ mapping, matrix, wrapS, wrapT, flipY, ...c }) => {
    // a texture with no image: only its transform, wrapping and flip (Texture.transformUv)
    const map = new THREE.Texture();
    map.mapping = mapping;
    map.matrixAutoUpdate = false;
    map.matrix.fromArray(matrix);
    map.wrapS = wrapS;
    map.wrapT = wrapT;
    map.flipY = flipY;
    return { ...c, map };
  });
  const bounds = new THREE.Box3(new THREE.Vector3().fromArray(p.bounds), new THREE.Vector3().fromArray(p.bounds, 3));
  const gathered: ReferenceGeometry = { geometry, triangles: p.triangles, bounds, offset: new THREE.Vector3().fromArray(p.offset), cuts, vertexCut: p.vertexCut };
  return tracedReferenceScene(gathered, p.bvh ? MeshBVH.deserialize(p.bvh, geometry, { setIndex: false }) : null);
}

/** What the page asks of a tracer. */
export type TracerRequest =
  /** trace this scene from now on (no view until the next `view`); null: none, free the last */
  | { type: 'scene'; scene: PackedScene | null }
  /** trace the pixels of `part` of this view until each has maxSamples rays; `view` numbers the replies */
  | { type: 'view'; view: number; toWorld: number[]; width: number; height: number; radius: number; seed: number; maxSamples: number; part: ReferencePart }
  /** stop tracing (the reference is not shown), keeping the rays so far */
  | { type: 'pause' }
  | { type: 'resume' };

/**
 * What a tracer sends after each slice of work: K of the `k.length` pixels of its part it
 * visited, from its pixel `start` on (wrapping past the last to the first), and the part's
 * progress (ReferenceAO.samples and known).
 */
export interface TracerReply { view: number; start: number; k: Float32Array; samples: number; known: number }

/** One end of a channel to a tracer: a Worker on the page, the worker's global scope in it. */
export interface TracerPort {
  postMessage(message: unknown, transfer?: Transferable[]): void;
  onmessage: ((event: MessageEvent) => void) | null;
}

/** How long a tracer works before it sends what it traced and reads its messages. */
export const SLICE_MS = 25;

/** Runs `task` in a later task of the thread's event loop. */
export type Defer = (task: () => void) => void;

/**
 * A tracer: answers the page's requests on `port`. It traces in slices of SLICE_MS,
 * yielding between them (by default through a MessageChannel, which browsers do not clamp
 * as they do nested timeouts) so that a new view or a pause is read within a slice.
 * Returns a function that stops it.
 */
export function serveTracer(port: TracerPort, defer?: Defer): () => void {
  let scene: ReferenceScene | null = null;
  let ao: ReferenceAO | null = null;
  let view = -1;
  let paused = false;
  let pending = false;
  const channel = defer ? null : new MessageChannel();
  if (channel) channel.port1.onmessage = () => slice();
  const later: Defer = defer ?? (() => channel!.port2.postMessage(0));
  const schedule = () => {
    if (pending || paused || !ao || ao.done) return;
    pending = true;
    later(slice);
  };
  const slice = () => {
    pending = false;
    if (paused || !ao || ao.done) return;
    const { start, visited } = ao.step(4, SLICE_MS);
    // the visited pixels' K alone: refreshing the whole image took 6.7-7.0 ms of each slice at 1280x720
    const k = ao.kOf(start, visited);
    const reply: TracerReply = { view, start, k, samples: ao.samples, known: ao.known };
    port.postMessage(reply, [k.buffer]);
    schedule();
  };
  port.onmessage = ({ data }) => {
    const m = data as TracerRequest;
    if (m.type === 'scene') {
      scene?.dispose();
      scene = m.scene ? unpackScene(m.scene) : null;
      ao = null;
    } else if (m.type === 'view') {
      if (!scene) return;
      ao = new ReferenceAO(scene, new THREE.Matrix4().fromArray(m.toWorld), m.width, m.height, m.radius, m.seed, m.maxSamples, ao ?? undefined, m.part);
      view = m.view;
      paused = false;
    } else paused = m.type === 'pause';
    schedule();
  };
  return () => {
    port.onmessage = null;
    channel?.port1.close();
    scene?.dispose();
    scene = ao = null;
  };
}
