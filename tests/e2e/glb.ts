// A minimal GLB writer for tests: one mesh, positions and indices, no normals
// (so the loader's normal repair runs too).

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

export function glb(positions: number[], indices: number[]): Buffer {
  const pos = Buffer.from(new Float32Array(positions).buffer);
  const idx = Buffer.from(new Uint32Array(indices).buffer);
  const min = [0, 1, 2].map((c) => Math.min(...positions.filter((_, i) => i % 3 === c)));
  const max = [0, 1, 2].map((c) => Math.max(...positions.filter((_, i) => i % 3 === c)));
  const json = {
    asset: { version: '2.0' },
    buffers: [{ byteLength: pos.length + idx.length }],
    bufferViews: [{ buffer: 0, byteOffset: 0, byteLength: pos.length, target: 34962 }, { buffer: 0, byteOffset: pos.length, byteLength: idx.length, target: 34963 }],
    accessors: [
      { bufferView: 0, componentType: 5126, count: positions.length / 3, type: 'VEC3', min, max },
      { bufferView: 1, componentType: 5125, count: indices.length, type: 'SCALAR' },
    ],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 }, indices: 1 }] }],
    nodes: [{ mesh: 0 }],
    scenes: [{ nodes: [0] }],
    scene: 0,
  };
  const pad = (b: Buffer, fill: number) => Buffer.concat([b, Buffer.alloc((4 - (b.length % 4)) % 4, fill)]);
  const jsonChunk = pad(Buffer.from(JSON.stringify(json)), 0x20);
  const binChunk = pad(Buffer.concat([pos, idx]), 0);
  const header = (len: number, type: number) => { const h = Buffer.alloc(8); h.writeUInt32LE(len, 0); h.writeUInt32LE(type, 4); return h; };
  const total = 12 + 8 + jsonChunk.length + 8 + binChunk.length;
  const top = Buffer.alloc(12);
  top.write('glTF', 0, 'ascii');
  top.writeUInt32LE(2, 4);
  top.writeUInt32LE(total, 8);
  return Buffer.concat([top, header(jsonChunk.length, 0x4e4f534a), jsonChunk, header(binChunk.length, 0x004e4942), binChunk]);
}
