import { test, expect, type Page } from '@playwright/test';
import { boxes, dracoGlb, glb, ktx2Glb, meshoptGlb } from './glb';
import type * as THREE from 'three';
import { drawnOnItsOwn, type Image, openDemo, referenceRays, screenshot, watchErrors } from './helpers';

// a slab with a block standing on it, far from the origin and in its own units (x100)
const MODEL = boxes([[1000, 0, 1000, 1400, 20, 1400], [1150, 20, 1150, 1250, 120, 1250]]);
const BLOCK = boxes([[1150, 20, 1150, 1250, 120, 1250]]);

test('a model URL is loaded, repaired (no normals), framed and gets AO at its own scale', async ({ page }) => {
  const errors = watchErrors(page);
  await page.route('**/test/model.glb', (route) => route.fulfill({ body: glb(MODEL.positions, MODEL.indices), contentType: 'model/gltf-binary' }));
  await openDemo(page, 'model=test/model.glb');
  const s = await page.evaluate(() => window.demo.getState());
  expect(s.model).toBe('test/model.glb');
  // framed: the camera looks at the model's centre; radius follows its size
  expect(s.cam!.slice(3).map(Math.round)).toEqual([1200, 60, 1200]);
  expect(s.radius).toBeGreaterThan(10);
  expect(s.radius).toBeLessThan(40);
  const ao = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  expect(ao.every(Number.isFinite)).toBe(true);
  // the foot of the block is occluded; most of the slab is open
  expect(ao.filter((k) => k < 0.8).length).toBeGreaterThan(30);
  expect(ao.filter((k) => k > 0.98).length / ao.length).toBeGreaterThan(0.3);
  expect(errors).toEqual([]);
});

test('a model\'s default camera keeps it whole in a wide or a tall window, and close', async ({ page }) => {
  // fitted to the bounding sphere in the vertical field of view alone, both models ran off
  // both sides of a tall window, and spanned 45 % (slab) and 46 % (bar) of a wide one
  const bar = boxes([[-10, 0, -1, 10, 1, 1]]);
  const models: Record<string, Buffer> = { slab: glb(MODEL.positions, MODEL.indices), bar: glb(bar.positions, bar.indices) };
  await page.route('**/test/*.glb', (route) => route.fulfill({ body: models[new URL(route.request().url()).pathname.split('/').pop()!.slice(0, -4)], contentType: 'model/gltf-binary' }));
  for (const [w, h] of [[320, 180], [180, 320]]) {
    await page.setViewportSize({ width: w, height: h });
    for (const model of Object.keys(models)) {
      await openDemo(page, `model=test/${model}.glb&method=off`);
      const box = await page.evaluate(async () => {
        const d = await window.demo.readBuffer('depth');
        let x0 = Infinity, y0 = Infinity, x1 = -1, y1 = -1;
        for (let i = 0; i < d.width * d.height; i++) if (d.data[i * 4] > 0) {
          const x = i % d.width, y = Math.floor(i / d.width);
          x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
        }
        return { x0, y0, x1, y1, width: d.width, height: d.height };
      });
      const where = `${model} at ${w}x${h}`;
      // whole: no pixel of it on the image's border
      expect(box.x0, where).toBeGreaterThan(0);
      expect(box.y0, where).toBeGreaterThan(0);
      expect(box.x1, where).toBeLessThan(box.width - 1);
      expect(box.y1, where).toBeLessThan(box.height - 1);
      // close: it spans most of the width or of the height
      expect(Math.max((box.x1 - box.x0 + 1) / box.width, (box.y1 - box.y0 + 1) / box.height), where).toBeGreaterThan(0.55);
    }
  }
});

test('a window resized just before a model loads frames it for the new shape, even before the resize event; a canvas resized by the page is followed', async ({ page }) => {
  // the resize event came after a model loaded in the same page was framed: it was fitted
  // to the old window's shape and ran off both sides of a tall one (1 run in 10 under load)
  await page.addInitScript(() => {
    const add = window.addEventListener;
    window.addEventListener = function (this: Window, type: string, fn: EventListenerOrEventListenerObject, opts?: boolean | AddEventListenerOptions) {
      const late = (e: Event) => setTimeout(() => (typeof fn === 'function' ? fn.call(window, e) : fn.handleEvent(e)), 3000);
      return add.call(this, type, type === 'resize' ? late : fn, opts);
    } as typeof window.addEventListener;
  });
  await page.route('**/test/slab.glb', (route) => route.fulfill({ body: glb(MODEL.positions, MODEL.indices), contentType: 'model/gltf-binary' }));
  await page.setViewportSize({ width: 320, height: 180 });
  await openDemo(page, 'method=off');
  await page.setViewportSize({ width: 180, height: 320 });
  await openDemo(page, 'model=test/slab.glb&method=off');
  const box = await page.evaluate(async () => {
    const d = await window.demo.readBuffer('depth');
    let x0 = Infinity, x1 = -1;
    for (let i = 0; i < d.width * d.height; i++) if (d.data[i * 4] > 0) { x0 = Math.min(x0, i % d.width); x1 = Math.max(x1, i % d.width); }
    return { x0, x1, width: d.width, height: d.height };
  });
  expect([box.width, box.height]).toEqual([180, 320]);
  expect(box.x0).toBeGreaterThan(0);
  expect(box.x1).toBeLessThan(box.width - 1);
  // no window resize at all: the page lays the canvas out at another size
  await page.evaluate(() => { const c = document.getElementById('canvas')!; c.style.width = '100px'; c.style.height = '60px'; });
  const size = await page.evaluate(async () => { const d = await window.demo.readAO(); return [d.width, d.height]; });
  expect(size).toEqual([100, 60]);
});

test('a model\'s colour map reaches the G-buffer\'s albedo', async ({ page }) => {
  const errors = watchErrors(page);
  await page.route('**/test/textured.glb', (route) => route.fulfill({ body: glb(MODEL.positions, MODEL.indices, { map: [40, 200, 90] }), contentType: 'model/gltf-binary' }));
  await openDemo(page, 'model=test/textured.glb&view=albedo');
  await expectAlbedo(page, [40, 200, 90], 2);
  expect(errors).toEqual([]);
});

/** Every surface pixel's albedo is the sRGB colour `bytes`, decoded to linear as the G-buffer stores it, to within `tolerance` / 255. */
async function expectAlbedo(page: Page, bytes: [number, number, number], tolerance: number): Promise<void> {
  const depth = await page.evaluate(async () => Array.from((await window.demo.readBuffer('depth')).data));
  const albedo = await page.evaluate(async () => Array.from((await window.demo.readBuffer('albedo')).data));
  const linear = bytes.map((b) => ((b / 255 + 0.055) / 1.055) ** 2.4);
  let surface = 0, off = 0;
  for (let i = 0; i < depth.length / 4; i++) {
    if (!(depth[i * 4] > 0)) continue;
    surface++;
    if ([0, 1, 2].some((c) => Math.abs(albedo[i * 4 + c] - linear[c]) > tolerance / 255)) off++;
  }
  expect(surface).toBeGreaterThan(1000);
  expect(off, `${off} of ${surface} surface pixels without the map's colour`).toBe(0);
}

test('a model\'s vertex colours reach the albedo, and its cut-out texels (under its map\'s transform and texture-coordinate set) are not surfaces, in the G-buffer and the reference', async ({ page }) => {
  const errors = watchErrors(page);
  // 8 vertices a box: the slab's first, then the block's
  const perBox = <T>(slab: T, block: T): T[] => [...Array<T>(8).fill(slab), ...Array<T>(8).fill(block)];
  const colors = perBox([0.8, 0.1, 0.1], [0.1, 0.6, 0.3]);
  const models: Record<string, Buffer> = {
    coloured: glb(MODEL.positions, MODEL.indices, { colors: colors.flat() }),
    // the block on a clear texel: cut out
    cut: glb(MODEL.positions, MODEL.indices, { cut: perBox(false, true) }),
    kept: glb(MODEL.positions, MODEL.indices, { cut: perBox(false, false) }),
    slab: glb(MODEL.positions.slice(0, 24), MODEL.indices.slice(0, 36)),
    // the cut model with its map shifted by half its width (KHR_texture_transform): now the slab is on the clear texel
    shifted: glb(MODEL.positions, MODEL.indices, { cut: perBox(false, true), offset: [0.5, 0] }),
    block: glb(BLOCK.positions, BLOCK.indices),
    // the cut model with its map on the second texture-coordinate set; the first set would cut nothing
    second: glb(MODEL.positions, MODEL.indices, { cut: perBox(false, true), second: true }),
  };
  await page.route('**/test/*.glb', (route) => route.fulfill({ body: models[new URL(route.request().url()).pathname.split('/').pop()!.slice(0, -4)], contentType: 'model/gltf-binary' }));
  const buffer = (name: 'depth' | 'albedo') => page.evaluate(async (n) => Array.from((await window.demo.readBuffer(n)).data), name);

  await openDemo(page, 'model=test/coloured.glb&view=albedo');
  const depth = await buffer('depth');
  const albedo = await buffer('albedo');
  const counts = [0, 0];
  let other = 0;
  for (let i = 0; i < depth.length / 4; i++) {
    if (!(depth[i * 4] > 0)) continue;
    // each vertex colour as the RGBA8 albedo target stores it
    const which = [colors[0], colors[8]].findIndex((c) => c.every((v, k) => Math.abs(albedo[i * 4 + k] - v) < 1.5 / 255));
    if (which < 0) other++;
    else counts[which]++;
  }
  expect(other).toBe(0);
  expect(Math.min(...counts)).toBeGreaterThan(300);

  // one camera for all three, so only the surfaces differ
  const depthOf = async (model: string) => {
    await page.evaluate((m) => window.demo.setState({ model: m, cam: [1700, 500, 1700, 1200, 60, 1200] }), `test/${model}.glb`);
    return buffer('depth');
  };
  const [slab, cut, kept, shifted, block, second] = [await depthOf('slab'), await depthOf('cut'), await depthOf('kept'), await depthOf('shifted'), await depthOf('block'), await depthOf('second')];
  const differ = (a: number[], b: number[]) => a.filter((d, i) => i % 4 === 0 && Math.abs(d - b[i]) > 1e-4 * Math.max(d, b[i])).length;
  // the block is drawn where it stands on the slab (the test can fail) ...
  expect(differ(kept, slab)).toBeGreaterThan(300);
  // ... and cut out, it is not there: the slab shows through
  expect(differ(cut, slab)).toBe(0);
  // the map's transform moves the cut: the block stands alone
  expect(differ(shifted, block)).toBe(0);
  expect(differ(shifted, kept)).toBeGreaterThan(1000);
  // the map's own texture-coordinate set decides: read with the first set, nothing would be cut
  expect(differ(second, slab)).toBe(0);

  // the ray-traced reference does not see it either: the slab's K, not the block's shadow
  const referenceK = async (model: string) => {
    await page.evaluate((m) => window.demo.setState({ model: m, cam: [1700, 500, 1700, 1200, 60, 1200], method: 'reference' }), `test/${model}.glb`);
    await referenceRays(page, 4);
    return page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  };
  const [slabK, cutK, keptK, shiftedK, blockK, secondK] = [await referenceK('slab'), await referenceK('cut'), await referenceK('kept'), await referenceK('shifted'), await referenceK('block'), await referenceK('second')];
  // pixels whose K differs (4 rays: by 0.25 or more)
  const changed = (a: number[], b: number[]) => a.filter((k, i) => Math.abs(k - b[i]) > 0.1).length;
  expect(changed(keptK, slabK)).toBeGreaterThan(150);
  expect(changed(cutK, slabK)).toBe(0);
  expect(changed(shiftedK, blockK)).toBe(0);
  expect(changed(secondK, slabK)).toBe(0);
  expect(errors).toEqual([]);
});

test('a model whose map is a KTX2 texture (KHR_texture_basisu) loads with three\'s Basis transcoder: its colour reaches the albedo, and its cut-out is cut in the G-buffer and the reference, also on a map over 2048 x 2048 texels', async ({ page }) => {
  const errors = watchErrors(page);
  const perBox = <T>(slab: T, block: T): T[] => [...Array<T>(8).fill(slab), ...Array<T>(8).fill(block)];
  const models: Record<string, Buffer> = {
    green: await ktx2Glb(MODEL.positions, MODEL.indices, { map: [40, 200, 90] }),
    cut: await ktx2Glb(MODEL.positions, MODEL.indices, { cut: perBox(false, true) }),
    // over 2048 x 2048 texels: the reference reads it back at half size
    big: await ktx2Glb(MODEL.positions, MODEL.indices, { cut: perBox(false, true) }, [4104, 1024]),
    slab: glb(MODEL.positions.slice(0, 24), MODEL.indices.slice(0, 36)),
  };
  await page.route('**/test/*.glb', (route) => route.fulfill({ body: models[new URL(route.request().url()).pathname.split('/').pop()!.slice(0, -4)], contentType: 'model/gltf-binary' }));
  // the transcoder is fetched from ./basis/ next to the page (copied there by the build)
  const fetched: string[] = [];
  page.on('response', (r) => { if (/\/basis\/basis_transcoder\.(wasm|js)$/.test(r.url()) && r.ok()) fetched.push(r.url()); });
  await openDemo(page, 'model=test/green.glb&view=albedo');
  expect(fetched.length).toBe(2);
  // the transcoded texel within 3 of the map's bytes
  await expectAlbedo(page, [40, 200, 90], 3);
  const buffer = (name: 'depth' | 'albedo') => page.evaluate(async (n) => Array.from((await window.demo.readBuffer(n)).data), name);
  // the block on the map's clear texel: neither drawn nor traced, as with a PNG map
  const at = async (model: string, method: string) => {
    await page.evaluate(([m, method]) => window.demo.setState({ model: m, cam: [1700, 500, 1700, 1200, 60, 1200], method: method as 'ssao', view: 'ao' }), [`test/${model}.glb`, method]);
    if (method === 'reference') await referenceRays(page, 4);
    return { depth: await buffer('depth'), k: await page.evaluate(async () => Array.from((await window.demo.readAO()).data)) };
  };
  const slab = await at('slab', 'reference');
  for (const model of ['cut', 'big']) {
    const cut = await at(model, 'reference');
    expect(cut.depth.filter((d, i) => i % 4 === 0 && Math.abs(d - slab.depth[i]) > 1e-4 * d).length, model).toBe(0);
    expect(cut.k.filter((k, i) => Math.abs(k - slab.k[i]) > 0.1).length, model).toBe(0);
  }
  expect(errors).toEqual([]);
});

test('a background texture or cube map set on demo.scene is the lit view\'s sky, outside the shaded rectangle too, and the AO view\'s sky stays white', async ({ page }) => {
  const errors = watchErrors(page);
  await page.route('**/test/textured.glb', (route) => route.fulfill({ body: glb(MODEL.positions, MODEL.indices, { map: [40, 200, 90] }), contentType: 'model/gltf-binary' }));
  await openDemo(page, 'model=test/textured.glb');
  // the framed model leaves sky outside the rectangle the lit view shades
  const [x0, y0, x1, y1] = (await page.evaluate(() => window.demo.screenBounds()))!;
  expect((x1 - x0) * (y1 - y0)).toBeLessThan(0.9);
  const depth = await page.evaluate(async () => Array.from((await window.demo.readBuffer('depth')).data.filter((_, i) => i % 4 === 0)));
  const before = await screenshot(page);
  expect(before.width * before.height).toBe(depth.length);
  /** Pixels of `img` off `rgb` by more than 2 levels on the sky, and pixels off `before` on the surface. */
  const offs = (img: Image, rgb: number[]) => {
    let sky = 0, surface = 0;
    depth.forEach((d, i) => {
      const px = Array.from(img.data.slice(4 * i, 4 * i + 3));
      if (d > 0) surface += Number(px.some((v, c) => v !== before.data[4 * i + c]));
      else sky += Number(px.some((v, c) => Math.abs(v - rgb[c]) > 2));
    });
    return { sky, surface };
  };
  expect(depth.filter((d) => !(d > 0)).length).toBeGreaterThan(5000);
  // a flat texture (drawn across the screen), then the same kind of canvas as an
  // equirectangular map (drawn as a cube), sharp and blurred (three's PMREM)
  for (const [rgb, mapping, blur] of [[[200, 40, 90], 300, 0], [[30, 160, 220], 303, 0], [[150, 120, 30], 303, 0.4]] as const) {
    await drawnOnItsOwn(page, () => page.evaluate(([rgb, mapping, blur]) => {
      let map: any = null;
      window.demo.scene.traverse((o: any) => { if (!map && o.isMesh) map = o.material.map; });
      const canvas = document.createElement('canvas');
      canvas.width = 8; canvas.height = 4;
      const c = canvas.getContext('2d')!;
      c.fillStyle = `rgb(${rgb.join(',')})`;
      c.fillRect(0, 0, 8, 4);
      const tex = new map.constructor(canvas);
      tex.colorSpace = 'srgb';
      tex.mapping = mapping;
      tex.needsUpdate = true;
      (window.demo.scene as any).background = tex;
      (window.demo.scene as any).backgroundBlurriness = blur;
    }, [rgb, mapping, blur] as const));
    expect(offs(await screenshot(page), [...rgb]), `sky ${rgb}, mapping ${mapping}, blurriness ${blur}`).toEqual({ sky: 0, surface: 0 });
  }
  await page.evaluate(() => window.demo.setState({ view: 'ao' }));
  expect(offs(await screenshot(page), [255, 255, 255]).sky).toBe(0);
  expect(errors).toEqual([]);
});

test('a model URL that fails shows a message and keeps the scene, until a model loads', async ({ page }) => {
  await page.route('**/missing.glb', (route) => route.fulfill({ status: 404, body: 'not found' }));
  await page.route('**/test/model.glb', (route) => route.fulfill({ body: glb(MODEL.positions, MODEL.indices), contentType: 'model/gltf-binary' }));
  await openDemo(page, 'scene=corner');
  await page.evaluate(() => window.demo.setState({ model: 'missing.glb' }));
  await expect(page.locator('#error')).toContainText('missing.glb');
  const s = await page.evaluate(() => window.demo.getState());
  expect(s.model).toBe('');
  expect(await page.evaluate(() => window.demo.scene.children.length)).toBeGreaterThan(1);
  const ao = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  expect(Math.min(...ao)).toBeLessThan(0.8);
  // the message stays while the scene is shown, and goes with a model that loads
  await page.evaluate(() => window.demo.setState({ radius: 0.6 }));
  await expect(page.locator('#error')).toBeVisible();
  await page.evaluate(() => window.demo.setState({ model: 'test/model.glb' }));
  await expect(page.locator('#error')).toBeHidden();
});

/** Triangles drawn in the scene. */
const triangles = (page: Page) => page.evaluate(() => {
  let n = 0;
  // indexed or not (a model without normals gets flat ones on unshared vertices)
  window.demo.scene.traverse((o) => {
    const g = (o as unknown as { geometry?: { index: { count: number } | null; attributes: { position: { count: number } } } }).geometry;
    if (g) n += (g.index ? g.index.count : g.attributes.position.count) / 3;
  });
  return n;
});

for (const [name, encode, decoderFiles] of [
  ['Draco', dracoGlb, /\/draco\/draco_(decoder\.wasm|wasm_wrapper\.js)$/],
  ['meshopt', meshoptGlb, null],
] as const) {
  test(`a ${name}-compressed model decodes with three's decoder`, async ({ page }) => {
    const errors = watchErrors(page);
    const body = await encode(MODEL.positions, MODEL.indices);
    await page.route('**/test/packed.glb', (route) => route.fulfill({ body, contentType: 'model/gltf-binary' }));
    // Draco's decoder is fetched from ./draco/ next to the page (copied there by the build)
    const fetched: string[] = [];
    page.on('response', (r) => { if (decoderFiles?.test(r.url()) && r.ok()) fetched.push(r.url()); });
    await openDemo(page, 'model=test/packed.glb');
    expect(fetched.length).toBe(decoderFiles ? 2 : 0);
    // the same two boxes as the uncompressed file: 24 triangles, framed at their centre
    expect(await triangles(page)).toBe(24);
    expect((await page.evaluate(() => window.demo.getState())).cam!.slice(3).map(Math.round)).toEqual([1200, 60, 1200]);
    const ao = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
    expect(ao.every(Number.isFinite)).toBe(true);
    expect(ao.filter((k) => k < 0.8).length).toBeGreaterThan(30);
    expect(errors).toEqual([]);
  });
}

test('a model placed in the room stands on its floor at the bunny\'s scale, and can leave it', async ({ page }) => {
  await page.route('**/test/model.glb', (route) => route.fulfill({ body: glb(MODEL.positions, MODEL.indices), contentType: 'model/gltf-binary' }));
  await openDemo(page, 'model=test/model.glb&room=1');
  // world-space bounds of the model, and whether the room is there
  const look = () => page.evaluate(() => {
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    let room = false;
    window.demo.scene.updateMatrixWorld(true);
    window.demo.scene.traverse((o) => {
      const m = o as unknown as THREE.Mesh;
      if (!m.isMesh) return;
      if (m.name === 'room') { room = true; return; }
      const p = m.geometry.getAttribute('position');
      const v = m.position.clone();
      for (let i = 0; i < p.count; i++) {
        v.fromBufferAttribute(p, i).applyMatrix4(m.matrixWorld);
        v.toArray().forEach((x, c) => { lo[c] = Math.min(lo[c], x); hi[c] = Math.max(hi[c], x); });
      }
    });
    return { room, lo, hi };
  });
  const inRoom = await look();
  expect(inRoom.room).toBe(true);
  // 400 x 120 x 400 scaled to the room's 3.6 width, feet on the floor, centred
  expect(inRoom.lo[1]).toBeCloseTo(0, 4);
  expect(inRoom.hi[0] - inRoom.lo[0]).toBeCloseTo(3.6, 3);
  expect(inRoom.hi[1]).toBeCloseTo(1.08, 3);
  expect((inRoom.lo[0] + inRoom.hi[0]) / 2).toBeCloseTo(0, 4);
  const s = await page.evaluate(() => window.demo.getState());
  expect(s.radius).toBe(0.8);
  // the camera stands inside the room (x and z within +-3, y within 0..4): framed from the
  // model's bounding sphere alone it stood at about (2.9, 2.7, 5.2), behind the near wall
  const [x, y, z] = s.cam!;
  expect(Math.max(Math.abs(x), Math.abs(z))).toBeLessThan(3);
  expect(y).toBeGreaterThan(0);
  expect(y).toBeLessThan(4);
  expect(await page.evaluate(() => location.hash)).toContain('room=1');
  const ao = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  expect(ao.filter((k) => k < 0.8).length).toBeGreaterThan(30);

  await page.evaluate(() => window.demo.setState({ room: false }));
  const alone = await look();
  expect(alone.room).toBe(false);
  expect(alone.lo.map(Math.round)).toEqual([1000, 0, 1000]);
});

test('a model that takes a while shows its loading progress, then the model', async ({ page }) => {
  let release!: () => void;
  const held = new Promise<void>((r) => { release = r; });
  await page.route('**/test/slow.glb', async (route) => { await held; await route.fulfill({ body: glb(MODEL.positions, MODEL.indices) }); });
  await openDemo(page, 'scene=corner');
  const loaded = page.evaluate(() => window.demo.setState({ model: 'test/slow.glb' }));
  await expect(page.locator('#status')).toContainText('Loading model');
  release();
  await loaded;
  await expect(page.locator('#status')).toBeHidden();
  expect(await triangles(page)).toBe(24);
});

test('a model load overtaken by a newer one or a scene leaves the page to it (a late failure shows nothing, changes no state); fields set while a model loads are kept', async ({ page }) => {
  const hold = () => { let release!: () => void; const held = new Promise<void>((r) => { release = r; }); return { held, release }; };
  let bad = hold(), good = hold();
  await page.route('**/test/slow-bad.glb', async (route) => { await bad.held; await route.fulfill({ status: 404, body: 'not found' }); });
  await page.route('**/test/slow-good*.glb', async (route) => { await good.held; await route.fulfill({ body: glb(MODEL.positions, MODEL.indices), contentType: 'model/gltf-binary' }); });
  await openDemo(page, 'scene=corner');
  const loading = () => expect(page.locator('#status')).toContainText('Loading model');

  // a failing model, then a scene: once, "Could not load model : ..." stood over the city
  const a = page.evaluate(() => window.demo.setState({ model: 'test/slow-bad.glb' }));
  await loading();
  await page.evaluate(() => window.demo.setState({ model: '', scene: 'city' }));
  bad.release();
  await a;
  await expect(page.locator('#error')).toBeHidden();
  expect(await page.evaluate(() => window.demo.getState())).toMatchObject({ scene: 'city', model: '' });

  // a failing model, then a slower good one: once, the good one was drawn while the state
  // (and the link) said no model
  bad = hold();
  const b = page.evaluate(() => window.demo.setState({ model: 'test/slow-bad.glb' }));
  await loading();
  const c = page.evaluate(() => window.demo.setState({ model: 'test/slow-good.glb' }));
  bad.release();
  await b;
  good.release();
  await c;
  await expect(page.locator('#error')).toBeHidden();
  expect((await page.evaluate(() => window.demo.getState())).model).toBe('test/slow-good.glb');
  await expect.poll(() => page.evaluate(() => location.hash)).toContain('model=test%2Fslow-good.glb');
  expect(await triangles(page)).toBe(24);

  // the radius, camera and light set while a model loads: once, its defaults replaced them
  good = hold();
  const d = page.evaluate(() => window.demo.setState({ model: 'test/slow-good-2.glb' }));
  await loading();
  await page.evaluate(() => { void window.demo.setState({ radius: 0.123, cam: [1700, 500, 1700, 1200, 60, 1200], light: [1, 2, 3] }); });
  good.release();
  await d;
  await page.evaluate(() => window.demo.ready);
  const s = await page.evaluate(() => window.demo.getState());
  expect(s).toMatchObject({ model: 'test/slow-good-2.glb', radius: 0.123, light: [1, 2, 3] });
  // the orbit places the camera from its angles, to a rounding error
  s.cam!.forEach((v, i) => expect(v).toBeCloseTo([1700, 500, 1700, 1200, 60, 1200][i], 6));
  const pos = await page.evaluate(() => window.demo.camera.position.toArray());
  pos.forEach((v, i) => expect(v).toBeCloseTo(s.cam![i], 9));
});
