// A minimal GLB writer for tests: one mesh, positions and indices, no normals
// (so the loader's normal repair runs too), optionally with a colour map (PNG, or KTX2),
// vertex colours or cut-outs; and the same mesh Draco- or meshopt-compressed.
import { createRequire } from 'node:module';
import { MeshoptEncoder } from 'meshoptimizer';
import { PNG } from 'pngjs';
import { encodeToKTX2 } from 'ktx2-encoder';

const { createEncoderModule } = createRequire(import.meta.url)('draco3dgltf') as { createEncoderModule(o: object): Promise<any> }; // the encoder's emscripten API is untyped

export function boxes(list: [number, number, number, number, number, number][]): { positions: number[]; indices: number[] } {
  const positions: number[] = [];
  const indices: number[] = [];
  for (const [x0, y0, z0, x1, y1, z1] of list) {
    const b = positions.length / 3;
    for (const z of [z0, z1]) for (const y of [y0, y1]) for (const x of [x0, x1]) positions.push(x, y, z);
    // two triangles per face of the cube with corners b + (x + 2y + 4z), counter-clockwise from outside
    const faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    for (const [a, c, d, e] of faces) indices.push(b + a, b + c, b + d, b + a, b + d, b + e);
  }
  return { positions, indices };
}

type Json = Record<string, unknown>;

function bounds(positions: number[]): { min: number[]; max: number[] } {
  const min = [0, 1, 2].map((c) => Math.min(...positions.filter((_, i) => i % 3 === c)));
  const max = [0, 1, 2].map((c) => Math.max(...positions.filter((_, i) => i % 3 === c)));
  return { min, max };
}

/** A GLB container around a glTF JSON and its one binary buffer. */
function container(json: Json, bin: Buffer, moreBuffers: Json[] = []): Buffer {
  const pad = (b: Buffer, fill: number) => Buffer.concat([b, Buffer.alloc((4 - (b.length % 4)) % 4, fill)]);
  const jsonChunk = pad(Buffer.from(JSON.stringify({ asset: { version: '2.0' }, ...json, buffers: [{ byteLength: bin.length }, ...moreBuffers] })), 0x20);
  const binChunk = pad(bin, 0);
  const header = (len: number, type: number) => { const h = Buffer.alloc(8); h.writeUInt32LE(len, 0); h.writeUInt32LE(type, 4); return h; };
  const total = 12 + 8 + jsonChunk.length + 8 + binChunk.length;
  const top = Buffer.alloc(12);
  top.write('glTF', 0, 'ascii');
  top.writeUInt32LE(2, 4);
  top.writeUInt32LE(total, 8);
  return Buffer.concat([top, header(jsonChunk.length, 0x4e4f534a), jsonChunk, header(binChunk.length, 0x004e4942), binChunk]);
}

/** One mesh node in one scene, with the given primitive. */
const oneMesh = (primitive: Json): Json => ({ meshes: [{ primitives: [primitive] }], nodes: [{ mesh: 0 }], scenes: [{ nodes: [0] }], scene: 0 });

/** How a test mesh looks, beyond its positions. */
export interface Look {
  /** a colour map of these bytes (sRGB) */
  map?: [number, number, number];
  /** linear RGB per vertex (COLOR_0), three floats a vertex */
  colors?: number[];
  /** per vertex: true puts it on a clear texel of the map (alpha 0), and the material cuts out below alpha 0.5 (alphaMode MASK) */
  cut?: boolean[];
  /** the map's texture-coordinate offset (KHR_texture_transform) */
  offset?: [number, number];
  /** the map reads the second set (texCoord 1, TEXCOORD_1), which then carries `cut`, and the first set puts every vertex on the opaque texel */
  second?: boolean;
  /** the map's image as a KTX2 file (KHR_texture_basisu, required) instead of a PNG: ktx2Glb */
  ktx2?: Buffer;
}

/** The colour map's texels, RGBA bytes in a row: the map's colour (white without one), opaque, and with `cut` a second, clear texel. */
function mapTexels(look: Look): { data: number[]; width: number } {
  return { data: [...(look.map ?? [255, 255, 255]), 255, ...(look.cut ? [255, 255, 255, 0] : [])], width: look.cut ? 2 : 1 };
}

/**
 * One mesh as a GLB. With `map` or `cut`, a colour map: a PNG whose first texel is the
 * map's colour (white without one), opaque, and with `cut` a second, clear texel; each
 * vertex lies at its texel's centre.
 */
export function glb(positions: number[], indices: number[], look: Look = {}): Buffer {
  const vertices = positions.length / 3;
  // the binary chunk's parts in order, each one buffer view (its target, if any)
  const parts: [Buffer, number?][] = [[Buffer.from(new Float32Array(positions).buffer), 34962], [Buffer.from(new Uint32Array(indices).buffer), 34963]];
  const accessors: Json[] = [
    { bufferView: 0, componentType: 5126, count: vertices, type: 'VEC3', ...bounds(positions) },
    { bufferView: 1, componentType: 5125, count: indices.length, type: 'SCALAR' },
  ];
  const attributes: Record<string, number> = { POSITION: 0 };
  const vertexData = (data: number[], type: string, attribute: string) => {
    attributes[attribute] = parts.length;
    accessors.push({ bufferView: parts.length, componentType: 5126, count: vertices, type });
    parts.push([Buffer.from(new Float32Array(data).buffer), 34962]);
  };
  if (look.colors) vertexData(look.colors, 'VEC3', 'COLOR_0');
  let textured: Json = {};
  if (look.map || look.cut) {
    const texels = mapTexels(look);
    const png = new PNG({ width: texels.width, height: 1 });
    png.data.set(texels.data);
    const uv = (clear: (i: number) => boolean | undefined) => Array.from({ length: vertices }, (_, i) => [look.cut ? (clear(i) ? 0.75 : 0.25) : 0.5, 0.5]).flat();
    vertexData(uv((i) => !look.second && look.cut?.[i]), 'VEC2', 'TEXCOORD_0');
    if (look.second) vertexData(uv((i) => look.cut?.[i]), 'VEC2', 'TEXCOORD_1');
    const extensions = [...(look.offset ? ['KHR_texture_transform'] : []), ...(look.ktx2 ? ['KHR_texture_basisu'] : [])];
    textured = {
      images: [{ bufferView: parts.length, mimeType: look.ktx2 ? 'image/ktx2' : 'image/png' }],
      samplers: [{ wrapS: 10497, wrapT: 10497 }],
      textures: [look.ktx2 ? { sampler: 0, extensions: { KHR_texture_basisu: { source: 0 } } } : { source: 0, sampler: 0 }],
      materials: [{
        pbrMetallicRoughness: { baseColorTexture: { index: 0, ...(look.second ? { texCoord: 1 } : {}), ...(look.offset ? { extensions: { KHR_texture_transform: { offset: look.offset } } } : {}) }, metallicFactor: 0 },
        ...(look.cut ? { alphaMode: 'MASK', alphaCutoff: 0.5 } : {}),
      }],
      ...(extensions.length ? { extensionsUsed: extensions } : {}),
      ...(look.ktx2 ? { extensionsRequired: ['KHR_texture_basisu'] } : {}),
    };
    // last: the data after it would start at its length, and a float accessor's on a multiple of 4 bytes (glTF 3.6.2.4)
    parts.push([look.ktx2 ?? PNG.sync.write(png)]);
  }
  let byteOffset = 0;
  const bufferViews = parts.map(([data, target]) => {
    const v = { buffer: 0, byteOffset, byteLength: data.length, ...(target ? { target } : {}) };
    byteOffset += data.length;
    return v;
  });
  return container({ bufferViews, accessors, ...textured, ...oneMesh({ attributes, indices: 1, ...(textured.materials ? { material: 0 } : {}) }) },
    Buffer.concat(parts.map(([data]) => data)));
}

/**
 * The same mesh with its map (`map` or `cut`) as a KTX2 image of `size` texels (4 x 4 by
 * default; Basis blocks are 4 x 4), Basis-encoded (UASTC) by ktx2-encoder.
 */
export async function ktx2Glb(positions: number[], indices: number[], look: Look, [w, h]: [number, number] = [4, 4]): Promise<Buffer> {
  const { data, width } = mapTexels(look);
  // the map's texels widened to w columns (the same texel under each vertex's coordinate) and repeated over h rows
  const image = new Uint8Array(w * h * 4);
  for (let x = 0; x < w; x++) {
    const texel = data.slice(4 * Math.floor((x * width) / w), 4 * Math.floor((x * width) / w) + 4);
    for (let y = 0; y < h; y++) image.set(texel, 4 * (y * w + x));
  }
  const ktx2 = await encodeToKTX2(new Uint8Array(0), { isUASTC: true, generateMipmap: false, imageDecoder: async () => ({ data: image, width: w, height: h }) });
  return glb(positions, indices, { ...look, ktx2: Buffer.from(ktx2) });
}

/** The same mesh, Draco-compressed (KHR_draco_mesh_compression) with Google's encoder. */
export async function dracoGlb(positions: number[], indices: number[]): Promise<Buffer> {
  const draco = await createEncoderModule({});
  const encoder = new draco.Encoder();
  const builder = new draco.MeshBuilder();
  const mesh = new draco.Mesh();
  builder.AddFacesToMesh(mesh, indices.length / 3, new Uint32Array(indices));
  const attribute = builder.AddFloatAttributeToMesh(mesh, draco.POSITION, positions.length / 3, 3, new Float32Array(positions));
  encoder.SetAttributeQuantization(draco.POSITION, 14);
  encoder.SetEncodingMethod(draco.MESH_EDGEBREAKER_ENCODING);
  const out = new draco.DracoInt8Array();
  const length = encoder.EncodeMeshToDracoBuffer(mesh, out);
  const bytes = Buffer.alloc(length);
  for (let i = 0; i < length; i++) bytes[i] = out.GetValue(i) & 0xff;
  for (const o of [out, mesh, builder, encoder]) draco.destroy(o);
  if (length === 0) throw new Error('Draco encoding failed');
  return container({
    extensionsUsed: ['KHR_draco_mesh_compression'],
    extensionsRequired: ['KHR_draco_mesh_compression'],
    bufferViews: [{ buffer: 0, byteOffset: 0, byteLength: length }],
    // the accessors describe the decoded data; Draco holds the values
    accessors: [
      { componentType: 5126, count: positions.length / 3, type: 'VEC3', ...bounds(positions) },
      { componentType: 5125, count: indices.length, type: 'SCALAR' },
    ],
    ...oneMesh({ attributes: { POSITION: 0 }, indices: 1, extensions: { KHR_draco_mesh_compression: { bufferView: 0, attributes: { POSITION: attribute } } } }),
  }, bytes);
}

/** The same mesh, meshopt-compressed (EXT_meshopt_compression) with meshoptimizer's encoder. */
export async function meshoptGlb(positions: number[], indices: number[]): Promise<Buffer> {
  await MeshoptEncoder.ready;
  const pos = MeshoptEncoder.encodeGltfBuffer(new Uint8Array(new Float32Array(positions).buffer), positions.length / 3, 12, 'ATTRIBUTES');
  const idx = MeshoptEncoder.encodeGltfBuffer(new Uint8Array(new Uint32Array(indices).buffer), indices.length, 4, 'TRIANGLES');
  const view = (byteOffset: number, data: Uint8Array, count: number, byteStride: number, mode: string, target: number) => ({
    // buffer 1 is the extension's fallback: it has no data, so the loader must decode
    buffer: 1, byteOffset: 0, byteLength: count * byteStride, target, ...(target === 34962 ? { byteStride } : {}),
    extensions: { EXT_meshopt_compression: { buffer: 0, byteOffset, byteLength: data.length, byteStride, mode, count } },
  });
  const posAt = 0, idxAt = Math.ceil(pos.length / 4) * 4;
  const bin = Buffer.concat([Buffer.from(pos), Buffer.alloc(idxAt - pos.length), Buffer.from(idx)]);
  return container({
    extensionsUsed: ['EXT_meshopt_compression'],
    extensionsRequired: ['EXT_meshopt_compression'],
    bufferViews: [view(posAt, pos, positions.length / 3, 12, 'ATTRIBUTES', 34962), view(idxAt, idx, indices.length, 4, 'TRIANGLES', 34963)],
    accessors: [
      { bufferView: 0, componentType: 5126, count: positions.length / 3, type: 'VEC3', ...bounds(positions) },
      { bufferView: 1, componentType: 5125, count: indices.length, type: 'SCALAR' },
    ],
    ...oneMesh({ attributes: { POSITION: 0 }, indices: 1 }),
  }, bin, [{ byteLength: positions.length * 4 + indices.length * 4, extensions: { EXT_meshopt_compression: { fallback: true } } }]);
}
