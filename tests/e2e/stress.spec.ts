// Numerical stress suite: tries to break SSAO and SAAO with scale, distance, degenerate
// frames, parameter extremes, odd render sizes, broken meshes, long runs and a lost
// context. Every K is read back as floats on the CPU (GLSL isnan is unreliable on ES 3.0).
// Each case's worst measured value goes to tests/e2e/__output__/stress.json
// (scripts/stress-report.mjs turns it into a Markdown table).
import { test, expect, type Page } from '@playwright/test';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { PNG } from 'pngjs';
import { boxes } from './glb';
import { hideOverlays, maxAbsDiff, openDemo, watchErrors } from './helpers';
import { rotationNoise } from '../../src/kernel';

test.use({ viewport: { width: 160, height: 90 } });

const METHODS = ['ssao', 'saao'] as const;
type Cam = [number, number, number, number, number, number];

// ---------------------------------------------------------------- report

interface Row { case: string; method: string; metric: string; worst: number; tolerance: string; pass: boolean; date?: string }
const rows: Row[] = [];
const OUT = join(dirname(new URL(import.meta.url).pathname), '__output__', 'stress.json');

/** Records a measurement; `ok` decides pass, the test asserts on it afterwards. */
function record(c: string, method: string, metric: string, worst: number, tolerance: string, ok: boolean): boolean {
  rows.push({ case: c, method, metric, worst: Number(worst.toPrecision(4)), tolerance, pass: ok });
  return ok;
}

// a failing test restarts the worker (and this module), so rows are merged into the
// file by (case, method, metric) rather than written once
test.afterAll(() => {
  mkdirSync(dirname(OUT), { recursive: true });
  const key = (r: Row) => `${r.case}\u0000${r.method}\u0000${r.metric}`;
  const merged = new Map<string, Row>();
  if (existsSync(OUT)) {
    try { for (const r of (JSON.parse(readFileSync(OUT, 'utf8')) as { rows: Row[] }).rows) merged.set(key(r), r); } catch { /* rewrite */ }
  }
  const date = new Date().toISOString();
  for (const r of rows) merged.set(key(r), { ...r, date });
  writeFileSync(OUT, JSON.stringify({ browser: 'headless Chromium, SwiftShader', viewport: '160x90', rows: [...merged.values()] }, null, 2) + '\n');
  rows.length = 0;
});

// ---------------------------------------------------------------- GLB with several meshes

interface MeshData { positions: number[]; indices: number[]; normals?: number[] }

/** A GLB with one node per mesh; normals only where given (NaN and zeros are written as is). */
function glbMeshes(meshes: MeshData[]): Buffer {
  const chunks: Buffer[] = [];
  const views: object[] = [];
  const accessors: object[] = [];
  let offset = 0;
  const add = (buf: Buffer, target: number) => {
    chunks.push(buf);
    views.push({ buffer: 0, byteOffset: offset, byteLength: buf.length, target });
    offset += buf.length;
    return views.length - 1;
  };
  const vec3 = (a: number[]) => {
    const view = add(Buffer.from(new Float32Array(a).buffer), 34962);
    const fin = (c: number) => a.filter((v, i) => i % 3 === c && Number.isFinite(v));
    const min = [0, 1, 2].map((c) => Math.min(...fin(c)));
    const max = [0, 1, 2].map((c) => Math.max(...fin(c)));
    accessors.push({ bufferView: view, componentType: 5126, count: a.length / 3, type: 'VEC3', min, max });
    return accessors.length - 1;
  };
  const primitives = meshes.map((m) => {
    const attributes: Record<string, number> = { POSITION: vec3(m.positions) };
    if (m.normals) attributes.NORMAL = vec3(m.normals);
    const view = add(Buffer.from(new Uint32Array(m.indices).buffer), 34963);
    accessors.push({ bufferView: view, componentType: 5125, count: m.indices.length, type: 'SCALAR' });
    return { attributes, indices: accessors.length - 1 };
  });
  const json = {
    asset: { version: '2.0' },
    buffers: [{ byteLength: offset }],
    bufferViews: views,
    accessors,
    meshes: primitives.map((p, i) => ({ name: `m${i}`, primitives: [p] })),
    nodes: primitives.map((_, i) => ({ name: `m${i}`, mesh: i })),
    scenes: [{ nodes: primitives.map((_, i) => i) }],
    scene: 0,
  };
  const pad = (b: Buffer, fill: number) => Buffer.concat([b, Buffer.alloc((4 - (b.length % 4)) % 4, fill)]);
  const jsonChunk = pad(Buffer.from(JSON.stringify(json)), 0x20);
  const binChunk = pad(Buffer.concat(chunks), 0);
  const header = (len: number, type: number) => { const h = Buffer.alloc(8); h.writeUInt32LE(len, 0); h.writeUInt32LE(type, 4); return h; };
  const top = Buffer.alloc(12);
  top.write('glTF', 0, 'ascii');
  top.writeUInt32LE(2, 4);
  top.writeUInt32LE(12 + 8 + jsonChunk.length + 8 + binChunk.length, 8);
  return Buffer.concat([top, header(jsonChunk.length, 0x4e4f534a), jsonChunk, header(binChunk.length, 0x004e4942), binChunk]);
}

type Box = [number, number, number, number, number, number];
const boxMesh = (list: Box[], s = 1, o: [number, number, number] = [0, 0, 0]): MeshData => {
  const b = boxes(list.map((q) => q.map((v, i) => v * s + o[i % 3]) as Box));
  return { positions: b.positions, indices: b.indices };
};

/** An n x n grid of quads on y = 0 (facing +y), `size` wide, centred on (cx, cz). */
function grid(n: number, size: number, cx: number, cz: number): MeshData {
  const positions: number[] = [], indices: number[] = [];
  for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) positions.push(cx + (i / n - 0.5) * size, 0, cz + (j / n - 0.5) * size);
  for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) {
    const a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
    indices.push(a, c, b, b, c, d);
  }
  return { positions, indices };
}

/** Serves generated models at **\/stress/<name>.glb. */
async function serve(page: Page, models: Record<string, () => MeshData[]>): Promise<void> {
  await page.route('**/stress/*.glb', (route) => {
    const name = /stress\/([^/]+)\.glb/.exec(route.request().url())![1];
    const make = models[decodeURIComponent(name)];
    if (!make) return route.fulfill({ status: 404, body: 'no such model' });
    return route.fulfill({ body: glbMeshes(make()), contentType: 'model/gltf-binary' });
  });
}

// ---------------------------------------------------------------- readback and statistics

async function readK(page: Page): Promise<{ width: number; height: number; k: number[] }> {
  return page.evaluate(async () => {
    const ao = await window.demo.readAO();
    return { width: ao.width, height: ao.height, k: Array.from(ao.data) };
  });
}

async function readBuf(page: Page, which: 'ao' | 'depth' | 'normal'): Promise<number[]> {
  return page.evaluate(async (w) => Array.from((await window.demo.readBuffer(w)).data), which);
}

/** Non-finite or out-of-[0,1] values. */
function badCount(k: number[]): number {
  return k.filter((v) => !(Number.isFinite(v) && v >= 0 && v <= 1)).length;
}

function minOf(k: number[]): number { return k.reduce((a, b) => Math.min(a, b), Infinity); }
function meanOf(k: number[]): number { return k.reduce((a, b) => a + b, 0) / Math.max(1, k.length); }

/** Asserts the AO image is finite and in [0, 1]; records the bad count. */
function checkRange(c: string, method: string, k: number[]): void {
  const bad = badCount(k);
  record(c, method, 'non-finite or outside [0,1] (pixels)', bad, '0', bad === 0);
  expect(bad, `${c} ${method}: K non-finite or outside [0,1]`).toBe(0);
}

/**
 * The G-buffer normal is finite and unit length: read from the fp16 target (precision
 * mixed), which stores the vector itself, so a bad normal shows; and the default packed
 * target decodes to the same normal (its octahedral code rounds to 5e-4 per coordinate).
 */
async function checkNormals(page: Page, c: string): Promise<void> {
  const found = await page.evaluate(() => window.demo.getState().precision);
  const d = await readBuf(page, 'depth');
  await page.evaluate(() => window.demo.setState({ precision: 'packed' }));
  const packed = await readBuf(page, 'normal');
  await page.evaluate(() => window.demo.setState({ precision: 'mixed' }));
  const n = await readBuf(page, 'normal');
  await page.evaluate((p) => window.demo.setState({ precision: p }), found);
  let worst = 0, apart = 0;
  for (let i = 0; i < d.length / 4; i++) {
    if (!(d[i * 4] > 0)) continue;
    const l = Math.hypot(n[i * 4], n[i * 4 + 1], n[i * 4 + 2]);
    worst = Math.max(worst, Number.isFinite(l) ? Math.abs(l - 1) : Infinity);
    for (let k = 0; k < 3; k++) {
      const dk = Math.abs(packed[i * 4 + k] - n[i * 4 + k]);
      apart = Math.max(apart, Number.isFinite(dk) ? dk : Infinity);
    }
  }
  const ok = record(c, 'gbuffer', 'max | |n| - 1 | (RGBA16F)', worst, '< 2e-3', worst < 2e-3);
  expect(ok, `${c}: normal buffer not unit/finite (${worst})`).toBe(true);
  const same = record(c, 'gbuffer', 'max |n_packed - n_RGBA16F| per coordinate', apart, '< 3e-3', apart < 3e-3);
  expect(same, `${c}: the packed normal decodes to another normal (${apart})`).toBe(true);
}

/** The canvas screenshot (lit view), decoded. */
async function shot(page: Page): Promise<PNG> {
  await hideOverlays(page);
  return PNG.sync.read(await page.locator('#canvas').screenshot());
}

/** Pure black pixels of the lit image where K (and hence the ambient term) is well above 0. */
async function blackWhereLit(page: Page, k: number[]): Promise<number> {
  const png = await shot(page);
  let black = 0;
  for (let i = 0; i < png.width * png.height && i < k.length; i++) {
    const d = png.data;
    if (d[i * 4] === 0 && d[i * 4 + 1] === 0 && d[i * 4 + 2] === 0 && k[i] > 0.5) black++;
  }
  return black;
}

const scaleCam = (c: Cam, s: number, o: [number, number, number] = [0, 0, 0]): Cam =>
  c.map((v, i) => v * s + o[i % 3]) as Cam;

// ---------------------------------------------------------------- 1. scale invariance

// slab, a block and a low box: corners, crevices and open floor, in units of 1
const UNIT: Box[] = [[-2, -0.2, -2, 2, 0, 2], [-0.5, 0, -0.5, 0.5, 1, 0.5], [0.8, 0, -1.5, 1.6, 0.6, -0.7]];
const UNIT_CAM: Cam = [2.6, 2.2, 3.2, 0, 0.3, 0];
const UNIT_R = 0.4;
const SCALES = [1e-3, 1e-2, 1, 1e2, 1e4, 1e5];

test('1. scale invariance: the scene x1e-3..1e5 with camera and radius alike gives the same K', async ({ page }) => {
  const errors = watchErrors(page);
  const models: Record<string, () => MeshData[]> = {};
  for (const s of SCALES) models[`scale-${s}`] = () => [boxMesh(UNIT, s)];
  await serve(page, models);
  await openDemo(page, `model=stress/scale-1.glb&cam=${UNIT_CAM.join(',')}&radius=${UNIT_R}`);
  // half-resolution AO too: its upsample fits K against depth and depth^2 (aoUpsampleMoments)
  for (const method of METHODS) for (const aoRes of ['full', 'half'] as const) {
    await page.evaluate(([m, aoRes]) => window.demo.setState({ method: m, aoRes }), [method, aoRes] as const);
    const at = aoRes === 'half' ? ', half-res AO' : '';
    let ref: number[] | null = null;
    for (const s of [1, ...SCALES.filter((x) => x !== 1)]) {
      await page.evaluate(([model, cam, radius]) => window.demo.setState({ model, cam, radius } as never),
        [`stress/scale-${s}.glb`, scaleCam(UNIT_CAM, s), UNIT_R * s] as const);
      const { k } = await readK(page);
      checkRange(`scale x${s}${at}`, method, k);
      expect(minOf(k)).toBeLessThan(0.8); // the scale's corners are really occluded
      if (!ref) { ref = k; continue; }
      const diff = k.map((v, i) => Math.abs(v - ref![i]));
      const mean = meanOf(diff), max = diff.reduce((a, b) => Math.max(a, b), 0);
      const over = diff.filter((d) => d > 0.1).length / diff.length;
      const okMean = record(`scale x${s} vs x1${at}`, method, 'mean |dK|', mean, '< 1e-3', mean < 1e-3);
      const okMax = record(`scale x${s} vs x1${at}`, method, 'max |dK|', max, '< 0.01', max < 0.01);
      const okOver = record(`scale x${s} vs x1${at}`, method, 'fraction |dK| > 0.1', over, '< 0.005', over < 0.005);
      expect(okMean && okMax && okOver, `scale ${s} ${method}${at}: mean ${mean} max ${max} over ${over}`).toBe(true);
    }
  }
  expect(errors).toEqual([]);
});

// ---------------------------------------------------------------- 2. far from the origin, near/far

const FAR = 1e5;

test('2. an open floor 1e5 from the origin and a huge floor (large far/near): K = 1, no acne or banding', async ({ page }) => {
  const errors = watchErrors(page);
  await serve(page, {
    'floor-0': () => [grid(16, 100, 0, 0)],
    'floor-far': () => [grid(16, 100, FAR, FAR)],
    'floor-huge': () => [grid(64, 4000, 0, 0)],
  });
  // looking down at 63 degrees: the floor fills the view, the slab edges are out of it
  const cam: Cam = [0, 6, 3, 0, 0, 0];
  await openDemo(page, `model=stress/floor-0.glb&cam=${cam.join(',')}&radius=0.5`);
  const cases: [string, string, Cam][] = [
    ['open floor at origin', 'stress/floor-0.glb', cam],
    // looking down at 32 degrees: the top rows meet the floor at 7, a depth step per pixel 8 times the normal's
    ['open floor at origin, 32 degrees', 'stress/floor-0.glb', [0, 3, 4.8, 0, 0, 0]],
    ['open floor at 1e5', 'stress/floor-far.glb', scaleCam(cam, 1, [FAR, 0, FAR])],
    ['floor 4000 wide, camera 3 up', 'stress/floor-huge.glb', [0, 3, 1.5, 0, 0, 0]],
  ];
  for (const method of METHODS) {
    for (const [name, model, c] of cases) {
      for (const bias of [0.05, 0.01, 0]) {
        await page.evaluate(([m, model, cam, bias]) => window.demo.setState({ method: m, model, cam, radius: 0.5, bias } as never), [method, model, c, bias] as const);
        const { k } = await readK(page);
        checkRange(name, method, k);
        const depth = (await readBuf(page, 'depth')).filter((_, i) => i % 4 === 0);
        const floor = k.filter((_, i) => depth[i] > 0);
        const mn = minOf(floor), dark = 1 - meanOf(floor);
        // before the blur, which would dilute a lone self-occluded pixel: SAAO's one ray
        // per axis read 0.5 at 13 pixels here at bias 0, each tap reading its nearest
        // texel's depth (now moved to that texel along the plane: common/occlusion.glsl)
        const raw = (await readBuf(page, 'ao')).filter((_, i) => i % 4 === 0 && depth[i / 4] > 0);
        const rawMin = minOf(raw);
        const okRaw = record(`${name}, bias ${bias}`, method, 'min K before blur', rawMin, '>= 0.97', rawMin >= 0.97);
        const coverage = floor.length / k.length;
        const ratio = await page.evaluate(() => window.demo.camera.far / window.demo.camera.near);
        // the app's near plane is >= 1e-3 x the scene radius: close to a huge scene it clips the floor
        record(`${name}, bias ${bias}`, method, 'floor coverage (fraction of pixels)', coverage, '> 0.8', coverage > 0.8);
        record(`${name}, bias ${bias}`, method, 'far/near', ratio, 'reported', true);
        // bias 0 too: measured, a flat floor in R32F depth does not self-occlude even without a bias
        const okMin = record(`${name}, bias ${bias}`, method, 'min K', mn, '>= 0.97', mn >= 0.97);
        const okMean = record(`${name}, bias ${bias}`, method, '1 - mean K', dark, '< 0.002', dark < 0.002);
        expect(coverage, `${name}: floor must fill the view`).toBeGreaterThan(0.8);
        expect(okMin && okMean && okRaw, `${name} bias ${bias} ${method}: min ${mn} (before blur ${rawMin}) 1-mean ${dark}`).toBe(true);
      }
    }
  }
  expect(errors).toEqual([]);
});

// ---------------------------------------------------------------- 2b. a ground far larger than the screen

test('2b. a ground of one quad 2e4 and 1e5 wide under the objects: drawn at its depth, the same K as on a small one', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner&method=ssao');
  // SwiftShader interpolated a 2e4 quad's depth 3.8 % too deep (640x360), so the objects
  // stood off the ground and a mesh dipping into it showed through; from 1e5 every pixel read one
  // vertex's depth (common to three's own draws: geometry.frag.glsl, surfaceDepth)
  const look = async (size: number, method: string) => page.evaluate(async ([size, method]) => {
    const d = window.demo, T = d.THREE;
    d.scene.clear();
    const ground = new T.MeshStandardMaterial(), m = new T.MeshStandardMaterial();
    const add = (o: InstanceType<typeof T.Mesh>, x: number, y: number, z: number) => { o.position.set(x, y, z); d.scene.add(o); };
    add(new T.Mesh(new T.PlaneGeometry(size, size).rotateX(-Math.PI / 2), ground), 0, 0, 0);
    add(new T.Mesh(new T.BoxGeometry(1, 1, 1), m), 1.5, 0.5, -1);
    // sunk 0.3 into the ground
    add(new T.Mesh(new T.BoxGeometry(1, 1, 1), m), -1.3, 0.2, -0.4);
    add(new T.Mesh(new T.SphereGeometry(0.5, 32, 16), m), 0, 0.5, 0.8);
    await d.setState({ method, cam: [0, 1.5, 5, 0, 0.5, 0], radius: 0.3 } as never);
    const depth = (await d.readBuffer('depth')).data.filter((_, i) => i % 4 === 0);
    return { depth: Array.from(depth), k: Array.from((await d.readAO()).data) };
  }, [size, method] as const);
  const failed: string[] = [];
  for (const method of METHODS) {
    // 8 wide: its triangles reach a few screens past the image, where the depth holds
    const small = await look(8, method);
    const mask = small.depth.map((z) => z > 0);
    expect(mask.filter(Boolean).length, 'the small ground fills half the view').toBeGreaterThan(0.4 * mask.length);
    for (const size of [2e4, 1e5]) {
      const big = await look(size, method);
      let dz = 0, dk = 0, sum = 0, n = 0;
      mask.forEach((on, i) => {
        if (!on) return;
        dz = Math.max(dz, Math.abs(big.depth[i] / small.depth[i] - 1));
        dk = Math.max(dk, Math.abs(big.k[i] - small.k[i]));
        sum += Math.abs(big.k[i] - small.k[i]);
        n++;
      });
      checkRange(`ground ${size} wide`, method, big.k);
      // 1e5 wide, its vertices are 5e4 away: float32 places its plane to 1e-3 of its depth
      const okZ = record(`ground of one quad ${size} wide`, method, 'max relative depth difference from an 8-wide one', dz, '< 2e-3', dz < 2e-3);
      const okK = record(`ground of one quad ${size} wide`, method, 'max |dK| from an 8-wide one', dk, '< 0.15', dk < 0.15);
      const okMean = record(`ground of one quad ${size} wide`, method, 'mean |dK| from an 8-wide one', sum / n, '< 0.002', sum / n < 0.002);
      if (!(okZ && okK && okMean)) failed.push(`${method}, ground ${size}: depth ${dz}, |dK| max ${dk} mean ${sum / n}`);
    }
  }
  expect(failed).toEqual([]);
  expect(errors).toEqual([]);
});

// ---------------------------------------------------------------- 3. axis-aligned normals vs the noise

// a corridor along z: floor, ceiling, two walls, a back wall; every normal is exactly an
// axis in view space when the camera looks straight down the corridor or at a wall
const CORRIDOR: Box[] = [[-1.1, -0.1, -20, 1.1, 0, 6], [-1.1, 2, -20, 1.1, 2.1, 6], [-1.1, 0, -20, -1, 2, 6], [1, 0, -20, 1.1, 2, 6], [-1.1, 0, -20.1, 1.1, 2, -20]];

/** A noise seed with one rotation vector within 3e-7 rad of an axis, so r is parallel to a normal (the TBN fallback runs). */
function parallelSeed(): { seed: number; dist: number } {
  for (let seed = 16115; ; seed++) {
    const n = rotationNoise(seed);
    for (let i = 0; i < 16; i++) {
      const a = Math.atan2(n[i * 4 + 1], n[i * 4]);
      const d = Math.abs(a - Math.round(a / (Math.PI / 2)) * (Math.PI / 2));
      if (d < 1e-6) return { seed, dist: d };
    }
  }
}

test('3. normals exactly axis-aligned and parallel to a noise vector: no NaN, no black', async ({ page }) => {
  const errors = watchErrors(page);
  await serve(page, { corridor: () => [boxMesh(CORRIDOR)] });
  const along: Cam = [0, 1, 5, 0, 1, -5];      // walls, floor and ceiling at 90 degrees, back wall head-on
  const atWall: Cam = [0.9, 1, 0, -1, 1, 0];  // left wall head-on
  await openDemo(page, `model=stress/corridor.glb&cam=${along.join(',')}&radius=0.5`);
  const { seed, dist } = parallelSeed();
  record('noise seed with r parallel to an axis', '-', 'angle to the axis (rad)', dist, '< 1e-6', true);
  for (const method of METHODS) {
    for (const [name, cam] of [['corridor, walls at 90 deg', along], ['corridor, wall head-on', atWall]] as const) {
      for (const s of [1, seed]) {
        await page.evaluate(([m, cam, s]) => window.demo.setState({ method: m, cam, seed: s } as never), [method, cam, s] as const);
        const { k } = await readK(page);
        checkRange(`${name}, seed ${s}`, method, k);
        const raw = (await readBuf(page, 'ao')).filter((_, i) => i % 4 === 0);
        checkRange(`${name}, seed ${s}, before blur`, method, raw);
        const black = await blackWhereLit(page, k);
        const ok = record(`${name}, seed ${s}`, method, 'black lit pixels where K > 0.5', black, '0', black === 0);
        expect(ok).toBe(true);
        // the middle of the open wall/floor is far from any corner relative to R: not dark
        const mid = k[Math.floor(k.length / 2) + 80];
        expect(mid, `${name} centre`).toBeGreaterThan(0.5);
      }
      await checkNormals(page, name);
    }
  }
  expect(errors).toEqual([]);
});

// ---------------------------------------------------------------- 4. grazing, thin, inside, background, border

test('4. grazing angles, thin plates, camera inside, background next to geometry, the image border', async ({ page }) => {
  const errors = watchErrors(page);
  // plates 0.01 thick (R = 0.5) floating 1 above a floor; a floor ending in the void
  await serve(page, {
    thin: () => [grid(8, 40, 0, 0), boxMesh([[-1.5, 1, -1.5, 1.5, 1.01, 1.5], [2, 0.3, -1, 2.005, 1.3, 1]])],
    ledge: () => [boxMesh([[-2, -0.2, -2, 2, 0, 2]])],
    floor: () => [grid(16, 100, 0, 0)],
  });
  await openDemo(page, 'model=stress/thin.glb&cam=0,3,5,0,0.8,0&radius=0.5');
  for (const method of METHODS) {
    await page.evaluate((m) => window.demo.setState({ method: m, seed: 1, bias: 0.05 }), method);

    // thin plates: the top of the plate is open; K finite everywhere
    await page.evaluate(() => window.demo.setState({ model: 'stress/thin.glb', cam: [0, 4, 3, 0, 1, 0], radius: 0.5 }));
    let { k, width } = await readK(page);
    checkRange('thin plates 0.01 < R', method, k);
    const top = await page.evaluate(() => {
      const v = window.demo.camera.position.clone().set(0, 1.01, 0.3).project(window.demo.camera);
      return [Math.floor((v.x * 0.5 + 0.5) * 160), Math.floor((0.5 - v.y * 0.5) * 90)];
    });
    const plateTop = k[top[1] * width + top[0]];
    expect(record('thin plate, top centre', method, '1 - K', 1 - plateTop, '< 0.05', 1 - plateTop < 0.05)).toBe(true);

    // grazing: the camera 0.02 above an open floor, looking at the horizon
    await page.evaluate(() => window.demo.setState({ model: 'stress/floor.glb', cam: [0, 0.02, 0, 0, 0.02, -10], radius: 0.5 }));
    ({ k } = await readK(page));
    checkRange('grazing floor (camera 0.02 up)', method, k);
    const depth = (await readBuf(page, 'depth')).filter((_, i) => i % 4 === 0);
    const floorK = k.filter((_, i) => depth[i] > 0);
    // a floor vertex exactly in the camera plane (clip w = 0) used to zero the whole triangle's depth on SwiftShader
    const cover = floorK.length / k.length;
    expect(record('grazing floor (camera 0.02 up)', method, 'floor coverage (fraction of pixels)', cover, '> 0.2 (below the horizon, minus what the near plane clips)', cover > 0.2)).toBe(true);
    const g = 1 - meanOf(floorK);
    expect(record('grazing floor (camera 0.02 up)', method, '1 - mean K', g, '< 0.02', g < 0.02)).toBe(true);
    record('grazing floor (camera 0.02 up)', method, 'min K', minOf(floorK), 'reported', true);

    // the image border: an open floor reaching every edge; border pixels vs the centre
    await page.evaluate(() => window.demo.setState({ model: 'stress/floor.glb', cam: [0, 6, 3, 0, 0, 0], radius: 0.5 }));
    ({ k, width } = await readK(page));
    const h = k.length / width;
    const border: number[] = [];
    for (let x = 0; x < width; x++) border.push(k[x], k[(h - 1) * width + x]);
    for (let y = 0; y < h; y++) border.push(k[y * width], k[y * width + width - 1]);
    const b = 1 - minOf(border);
    expect(record('open floor, image border', method, '1 - min K on the border', b, '< 0.03', b < 0.03)).toBe(true);

    // background next to geometry: the edge of a slab over the void is not darkened
    await page.evaluate(() => window.demo.setState({ model: 'stress/ledge.glb', cam: [0, 3, 4.5, 0, 0, 0], radius: 0.5 }));
    ({ k, width } = await readK(page));
    const edge = await page.evaluate(() => {
      const v = window.demo.camera.position.clone().set(0, 0, 1.97).project(window.demo.camera);
      return [Math.floor((v.x * 0.5 + 0.5) * 160), Math.floor((0.5 - v.y * 0.5) * 90)];
    });
    const e = 1 - k[edge[1] * width + edge[0]];
    expect(record('slab edge over the background', method, '1 - K at the edge', e, '< 0.05', e < 0.05)).toBe(true);
    // at half resolution the upsample's four texels hold the slab and the background: neither bleeds into the other
    await page.evaluate(() => window.demo.setState({ aoRes: 'half' }));
    ({ k } = await readK(page));
    checkRange('slab edge over the background, half-res AO', method, k);
    const eHalf = 1 - k[edge[1] * width + edge[0]];
    expect(record('slab edge over the background, half-res AO', method, '1 - K at the edge', eHalf, '< 0.05', eHalf < 0.05)).toBe(true);
    await page.evaluate(() => window.demo.setState({ aoRes: 'auto' }));

    // camera inside geometry: inside the slab (faces culled) and inside the thin plate
    for (const [name, cam] of [['camera inside the slab', [0, -0.1, 0, 0, -0.1, -1]], ['camera inside a thin plate', [0, 1.005, 0, 1, 1.005, 0]]] as const) {
      await page.evaluate(([model, cam]) => window.demo.setState({ model, cam } as never), [name.includes('slab') ? 'stress/ledge.glb' : 'stress/thin.glb', cam] as const);
      ({ k } = await readK(page));
      checkRange(name, method, k);
    }
  }
  // the room scene with the camera inside the bunny
  await page.evaluate(() => window.demo.setState({ model: '', scene: 'bunny', cam: [0, 0.6, 0, 1, 0.6, 0] }));
  for (const method of METHODS) {
    await page.evaluate((m) => window.demo.setState({ method: m }), method);
    checkRange('camera inside the bunny', method, (await readK(page)).k);
  }
  expect(errors).toEqual([]);
});

// ---------------------------------------------------------------- 5. parameter extremes and render sizes

test('5. parameter extremes: radius 0 and huge, bias 0/0.5, samples 1/max, steps 1..4, power 0.1/8', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner');
  for (const method of METHODS) {
    const max = method === 'ssao' ? 64 : 32;
    const samples = (n: number) => (method === 'ssao' ? { ssaoSamples: n } : { saaoSamples: n });
    const base = { method, radius: 0.8, bias: 0.05, power: 1, steps: 2, ...samples(method === 'ssao' ? 16 : 8) };
    const cases: [string, object][] = [
      ['radius 0', { radius: 0 }], ['radius 1e3 (scene is ~6)', { radius: 1e3 }],
      ['bias 0', { bias: 0 }], ['bias 0.5', { bias: 0.5 }],
      ['samples 1', samples(1)], [`samples ${max}`, samples(max)],
      ['steps 1', { steps: 1 }], ['steps 2', { steps: 2 }], ['steps 3', { steps: 3 }], ['steps 4', { steps: 4 }],
      ['samples 1, steps 4', { ...samples(1), steps: 4 }], [`samples ${max}, steps 3`, { ...samples(max), steps: 3 }],
      ['power 0.1', { power: 0.1 }], ['power 8', { power: 8 }],
    ];
    for (const [name, p] of cases) {
      await page.evaluate((s) => window.demo.setState(s as never), { ...base, ...p });
      const { k } = await readK(page);
      checkRange(name, method, k);
      const raw = (await readBuf(page, 'ao')).filter((_, i) => i % 4 === 0);
      checkRange(`${name}, before blur`, method, raw);
      if (name === 'radius 0') {
        const d = 1 - minOf(k);
        expect(record('radius 0', method, '1 - min K', d, '0 (K = 1)', d === 0)).toBe(true);
      }
      if (name.startsWith('power')) {
        const black = await blackWhereLit(page, k);
        expect(record(name, method, 'black lit pixels where K > 0.5', black, '0', black === 0)).toBe(true);
      }
    }
  }
  expect(errors).toEqual([]);
});

test('5b. render sizes: 1x1, odd, 400x20, 20x400, and at scale 0.25 down to a 0-pixel buffer', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner');
  /** The page at w x h, with a frame drawn at that size. */
  const resize = async (w: number, h: number) => {
    await page.setViewportSize({ width: w, height: h });
    await page.waitForFunction(([w, h]) => window.innerWidth === w && window.innerHeight === h, [w, h]);
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(r)));
  };
  for (const [w, h] of [[1, 1], [7, 5], [161, 91], [400, 20], [20, 400], [2, 3]]) {
    await resize(w, h);
    for (const method of METHODS) {
      await page.evaluate((m) => window.demo.setState({ method: m, view: 'lit' }), method);
      const ao = await readK(page);
      expect([ao.width, ao.height]).toEqual([w, h]);
      checkRange(`render size ${w}x${h}`, method, ao.k);
      if (w * h >= 400) {
        // the lit frame too: no NaN-black where K is well above 0
        const black = await blackWhereLit(page, ao.k);
        expect(record(`render size ${w}x${h}`, method, 'black lit pixels where K > 0.5', black, '0', black === 0)).toBe(true);
      }
    }
  }
  // a render scale of 0.25 rounds these to a buffer 0 pixels across: the targets keep at
  // least one (no GL error, which the console watch would catch)
  await page.evaluate(() => window.demo.setState({ renderScale: 0.25 }));
  for (const [w, h] of [[1, 1], [400, 2], [2, 400]]) {
    await resize(w, h);
    const ao = await readK(page);
    expect([ao.width, ao.height]).toEqual([Math.max(1, Math.floor(w / 4)), Math.max(1, Math.floor(h / 4))]);
    expect(badCount(ao.k), `${w}x${h} at scale 0.25: K non-finite or outside [0,1]`).toBe(0);
  }
  expect(errors).toEqual([]);
});

// ---------------------------------------------------------------- 6. degenerate meshes

test('6. degenerate meshes: zero-area triangles, missing/zero/NaN normals, NaN positions', async ({ page }) => {
  const errors = watchErrors(page);
  const floor = boxMesh([[-2, -0.2, -2, 2, 0, 2]]);
  const block = boxMesh([[-0.5, 0, -0.5, 0.5, 1, 0.5]]);
  const zeroNormals = { ...boxMesh([[0.8, 0, -1.5, 1.6, 0.6, -0.7]]), normals: new Array(24).fill(0) };
  const nanNormals = { ...boxMesh([[-1.6, 0, -1.5, -0.8, 0.6, -0.7]]), normals: new Array(24).fill(NaN) };
  const nanPos = boxMesh([[-1.6, 0, 0.8, -0.8, 0.6, 1.6]]);
  nanPos.positions[4] = NaN;
  // zero-area triangles: repeated indices and three collinear points, mixed into a real mesh
  const degenerate = boxMesh([[0.8, 0, 0.8, 1.6, 0.6, 1.6]]);
  degenerate.positions.push(1, 0.6, 1, 1.2, 0.6, 1.2, 1.4, 0.6, 1.4);
  degenerate.indices.push(0, 0, 0, 1, 1, 2, 8, 9, 10);
  await serve(page, { broken: () => [floor, block, zeroNormals, nanNormals, nanPos, degenerate] });
  await openDemo(page, `model=stress/broken.glb&cam=${UNIT_CAM.join(',')}&radius=${UNIT_R}`);
  const notes = await page.locator('#notes').innerText();
  const meshes = await page.evaluate(() => {
    let n = 0;
    window.demo.scene.traverse((o) => { if ((o as { isMesh?: boolean }).isMesh) n++; });
    return n;
  });
  record('degenerate model', '-', 'meshes left (6 loaded, 1 with NaN positions)', meshes, '5', meshes === 5);
  expect(meshes, 'the NaN-position mesh is removed, the rest kept').toBe(5);
  expect(notes).toContain('non-finite vertex positions, mesh removed');
  expect(notes).toMatch(/invalid normals, recomputed/);
  expect((notes.match(/invalid normals, recomputed/g) ?? []).length, 'zero and NaN normals both noted').toBe(2);
  // finding, not asserted: sanitize() recomputes missing normals without a note (every mesh here but two has none)
  const notesCount = (notes.match(/\n/g) ?? []).length + (notes.trim() ? 1 : 0);
  record('degenerate model', '-', 'notes shown (NaN positions, zero normals, NaN normals; missing normals get none)', notesCount, 'reported', true);
  for (const method of METHODS) {
    await page.evaluate((m) => window.demo.setState({ method: m }), method);
    const { k } = await readK(page);
    checkRange('degenerate model', method, k);
    const black = await blackWhereLit(page, k);
    expect(record('degenerate model', method, 'black lit pixels where K > 0.5', black, '0', black === 0)).toBe(true);
  }
  await checkNormals(page, 'degenerate model');
  expect(errors).toEqual([]);
});

test('6b. meshes whose vertex normals point inwards get the K and the normals of the same meshes with them outwards', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner');
  // the hemisphere of an inward normal lies inside the surface: a sphere and a knot read
  // K near 0 (RMSE 0.32 against the reference at 320x180, 0.036 with the normals outwards)
  const look = (inwards: boolean, method: string) => page.evaluate(async ([inwards, method]) => {
    const d = window.demo, T = d.THREE;
    d.scene.clear();
    const m = new T.MeshStandardMaterial();
    const shapes = [new T.SphereGeometry(0.6, 32, 16), new T.TorusKnotGeometry(0.3, 0.1, 96, 12)];
    if (inwards) for (const g of shapes) g.getAttribute('normal').applyMatrix4(new T.Matrix4().makeScale(-1, -1, -1));
    const [sphere, knot] = shapes.map((g) => new T.Mesh(g, m));
    sphere.position.set(0, 0.6, 0);
    knot.position.set(1.3, 0.45, 0);
    d.scene.add(new T.Mesh(new T.PlaneGeometry(8, 8).rotateX(-Math.PI / 2), m), sphere, knot);
    await d.setState({ method, cam: [0, 1.5, 4, 0.5, 0.5, 0], radius: 0.4 } as never);
    return { k: Array.from((await d.readAO()).data), n: Array.from((await d.readBuffer('normal')).data) };
  }, [inwards, method] as const);
  for (const method of METHODS) {
    const out = await look(false, method), inw = await look(true, method);
    const dk = maxAbsDiff(out.k, inw.k), dn = maxAbsDiff(out.n, inw.n);
    checkRange('inward normals', method, inw.k);
    const ok = record('inward vertex normals', method, 'max |dK| from outward ones', dk, '< 1e-6', dk < 1e-6);
    record('inward vertex normals', method, 'max |dn| from outward ones', dn, '< 1e-6', dn < 1e-6);
    expect(ok && dn < 1e-6, `${method}: |dK| ${dk}, |dn| ${dn}`).toBe(true);
  }
  expect(errors).toEqual([]);
});

// ---------------------------------------------------------------- 7. long run, memory, lost context

const LONG_RUN = 1000;

test('7. 1000 frames with a moving camera and changing parameters: no drift, no leak; lost context restores', async ({ page }) => {
  test.setTimeout(400_000);
  const errors = watchErrors(page);
  const warnings: string[] = [];
  page.on('console', (m) => { if (m.type() === 'warning' && /WebGL/.test(m.text())) warnings.push(m.text()); });
  await openDemo(page, 'scene=corner&method=ssao');
  // reach three's renderer through the scene's render hook (window.demo does not expose it)
  await page.evaluate(() => {
    const w = window as unknown as { __renderer?: unknown };
    window.demo.scene.onBeforeRender = (r) => { w.__renderer = r; };
  });
  const start = await page.evaluate(() => window.demo.getState());
  const info = () => page.evaluate(() => {
    const r = (window as unknown as { __renderer: { info: { memory: { geometries: number; textures: number }; programs: unknown[] | null } } }).__renderer;
    const mem = (performance as unknown as { memory?: { usedJSHeapSize: number } }).memory;
    return { geometries: r.info.memory.geometries, textures: r.info.memory.textures, programs: r.info.programs?.length ?? 0, heap: mem ? mem.usedJSHeapSize : -1 };
  });
  const states = [{ method: 'ssao', steps: 2 }, { method: 'saao', steps: 3 }, { method: 'ssao', ssaoSamples: 32, radius: 1.2 }, { method: 'saao', saaoSamples: 16, bias: 0.2 }, { method: 'ssao', steps: 1, kernel: 'seed' }];
  // warm up: every program of the loop compiled once
  for (const s of states) await page.evaluate((s) => window.demo.setState(s as never), s);
  await page.evaluate((s) => window.demo.setState(s), start);
  const k0 = (await readK(page)).k;
  const before = await info();
  const frames0 = await page.evaluate(() => window.demo.frames);
  const t0 = Date.now();
  await page.evaluate(async ([states, cam, n]) => {
    for (let i = 0; i < n; i++) {
      const a = (i / n) * Math.PI * 2;
      const c = cam.slice() as typeof cam;
      c[0] = cam[3] + (cam[0] - cam[3]) * Math.cos(a) - (cam[2] - cam[5]) * Math.sin(a) * 0.3;
      c[1] = cam[1] * (1 + 0.3 * Math.sin(a));
      const p = i % 20 === 0 ? states[(i / 20) % states.length] : {};
      await window.demo.setState({ ...p, cam: c } as never);
    }
  }, [states, start.cam!, LONG_RUN] as const);
  const frames = (await page.evaluate(() => window.demo.frames)) - frames0;
  record('long run', 'mixed', 'frames drawn', frames, `>= ${LONG_RUN}`, frames >= LONG_RUN);
  record('long run', 'mixed', 'seconds', (Date.now() - t0) / 1000, 'reported', true);
  expect(frames).toBeGreaterThanOrEqual(LONG_RUN);
  await page.evaluate((s) => window.demo.setState(s), start);
  const k1 = (await readK(page)).k;
  const drift = maxAbsDiff(k1, k0);
  expect(record('long run: same state at the end', 'ssao', 'max |dK| vs the start', drift, '0 (deterministic)', drift === 0)).toBe(true);
  const after = await info();
  record('long run', 'mixed', 'geometries after - before', after.geometries - before.geometries, '0', after.geometries === before.geometries);
  record('long run', 'mixed', 'textures after - before', after.textures - before.textures, '0', after.textures === before.textures);
  record('long run', 'mixed', 'programs after - before', after.programs - before.programs, '0', after.programs === before.programs);
  if (before.heap >= 0) record('long run', 'mixed', 'JS heap growth (MB, no forced GC)', (after.heap - before.heap) / 1e6, '< 20', after.heap - before.heap < 20e6);
  expect([after.geometries, after.textures, after.programs]).toEqual([before.geometries, before.textures, before.programs]);
  if (before.heap >= 0) expect(after.heap - before.heap).toBeLessThan(20e6);

  // lost context: lose, restore, then the same state must draw the same K again
  for (const method of METHODS) {
    await page.evaluate((m) => window.demo.setState({ ...m }), { ...start, method });
    const ka = (await readK(page)).k;
    const lost = await page.evaluate(async () => {
      const canvas = document.getElementById('canvas') as HTMLCanvasElement;
      const gl = canvas.getContext('webgl2')!;
      const ext = gl.getExtension('WEBGL_lose_context')!;
      const once = (name: string) => new Promise<void>((r) => canvas.addEventListener(name, () => r(), { once: true }));
      const wait = (ms: number) => new Promise((r) => setTimeout(r, ms));
      const l = once('webglcontextlost');
      ext.loseContext();
      await Promise.race([l, wait(5000)]);
      const wasLost = gl.isContextLost();
      const message = document.getElementById('status')!.textContent ?? '';
      // restoring in the same task as the loss is ignored by Chromium: let the loss settle first
      await wait(200);
      const restored = once('webglcontextrestored');
      ext.restoreContext();
      await Promise.race([restored, wait(5000)]);
      return { wasLost, lostNow: gl.isContextLost(), message, after: document.getElementById('status')!.hidden };
    });
    expect(lost).toMatchObject({ wasLost: true, lostNow: false, after: true });
    // the page says so while the context is gone
    expect(lost.message).toContain('context was lost');
    await page.evaluate(() => window.demo.setState({ radius: 0.81 }).then(() => window.demo.setState({ radius: 0.8 })));
    const kb = (await readK(page)).k;
    checkRange('after context restore', method, kb);
    const black = await blackWhereLit(page, kb);
    expect(record('lost + restored context', method, 'black lit pixels where K > 0.5', black, '0', black === 0)).toBe(true);
    const d = maxAbsDiff(kb, ka);
    expect(record('lost + restored context', method, 'max |dK| vs before the loss', d, '< 1e-3', d < 1e-3)).toBe(true);
  }
  // GpuTimer resets on webglcontextrestored; what WebGL still warns about is reported
  record('lost + restored context', '-', 'WebGL warnings after restore (GpuTimer)', warnings.length, 'reported', true);
  // WebGL warns about the old context's objects; only real errors count
  expect(errors.filter((e) => !/WebGL|context/i.test(e))).toEqual([]);
});
