import { test, expect, type Page } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { drag, drawnOnItsOwn, hideWebGLExtension, largeKnotScene, leavesScene, maxAbsDiff, meanAt, openDemo, pixelOf, referenceRays, screenshot, watchErrors } from './helpers';

test('the URL hash restores the state and follows setState', async ({ page }) => {
  await openDemo(page, 'scene=corner&method=saao&view=ao&samples=12&radius=0.6&bias=0.1&power=2&cam=3,2,4,0,0.5,0&fov=60');
  const s = await page.evaluate(() => window.demo.getState());
  expect(s).toMatchObject({ scene: 'corner', method: 'saao', view: 'ao', saaoSamples: 12, radius: 0.6, bias: 0.1, power: 2, cam: [3, 2, 4, 0, 0.5, 0], fov: 60 });
  const cam = await page.evaluate(() => window.demo.camera.position.toArray());
  expect(cam.map((v) => +v.toFixed(4))).toEqual([3, 2, 4]);
  await page.evaluate(() => window.demo.setState({ radius: 0.9, method: 'ssao', ssaoSamples: 24 }));
  await expect.poll(() => page.evaluate(() => location.hash)).toContain('radius=0.9');
  const hash = await page.evaluate(() => location.hash);
  expect(hash).toContain('method=ssao');
  expect(hash).toContain('samples=24');
});

test('a bad link is ignored with a visible note, never a broken page', async ({ page }) => {
  await openDemo(page, 'method=nope&samples=9999&colour=red');
  await expect(page.locator('#notes')).toContainText('unknown key colour');
  const s = await page.evaluate(() => window.demo.getState());
  expect(s.method).toBe('ssao');
  expect(s.ssaoSamples).toBe(64);
});

test('setState skips bad values with a visible note, as a link does; readBuffer refuses an unknown buffer; the page goes on drawing', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner');
  const before = await page.evaluate(() => window.demo.getState());
  // each was once taken as it was: an unknown scene threw, a short camera became nulls, a bad colour warned every frame
  await page.evaluate(() => window.demo.setState({ scene: 'nowhere', method: 'bogus', cam: [1, 2], lightColor: 'not a colour' } as any));
  await expect(page.locator('#notes')).toContainText('ignored scene: "nowhere"');
  expect(await page.evaluate(() => window.demo.getState())).toEqual(before);
  expect(await page.evaluate(() => window.demo.readBuffer('bogus' as any).then(() => 'read', (e) => String(e)))).toContain('no buffer "bogus"');
  // still drawing: a good change after them is drawn
  const f0 = await page.evaluate(() => window.demo.frames);
  await page.evaluate(() => window.demo.setState({ view: 'normal' }));
  expect(await page.evaluate(() => window.demo.frames)).toBeGreaterThan(f0);
  expect(errors).toEqual([]);
});

test('readAO: canvas size, row 0 at the top, background 1, K in [0, 1], no NaN', async ({ page }) => {
  // from the corner, looking away from the walls and up: the top rows are background
  await openDemo(page, 'scene=corner&cam=-1,0.8,-1,4,1.6,4');
  const r = await page.evaluate(async () => { const a = await window.demo.readAO(); return { w: a.width, h: a.height, d: Array.from(a.data) }; });
  expect([r.w, r.h]).toEqual([320, 180]);
  expect(r.d.filter((k) => !(Number.isFinite(k) && k >= 0 && k <= 1))).toEqual([]);
  expect(r.d.slice(0, r.w * 5).every((k) => k === 1)).toBe(true);
  const depth = await page.evaluate(async () => Array.from((await window.demo.readBuffer('depth')).data));
  expect(depth[0]).toBe(0);
  expect(depth[(r.h - 1) * r.w * 4]).toBeGreaterThan(0);
  // the split view: still the current method's K over the whole width, as measureError
  // measures it (the compared SAAO right of the divider differs from SSAO by up to 0.29 here)
  const split = await page.evaluate(async () => {
    const d = window.demo;
    await d.setState({ cam: [3.2, 2.6, 4.4, -0.6, 0.4, -0.4] });
    const alone = (await d.readAO()).data;
    await d.setState({ compare: 'saao' });
    const both = (await d.readAO()).data;
    return alone.reduce((m, k, i) => Math.max(m, Math.abs(k - both[i])), 0);
  });
  expect(split).toBe(0);
});

test('bench times frames with per-pass GPU times', async ({ page }) => {
  await openDemo(page, 'method=saao');
  const b = await page.evaluate(() => window.demo.bench(3));
  expect(b.msPerFrame).toBeGreaterThan(0);
  expect(b.timer).toBe(true);
  expect(b.passes.map((p) => p.name)).toEqual(['geometry', 'saao-x', 'saao-y', 'blur-h', 'blur-v', 'lighting']);
  for (const p of b.passes) expect(p.ms).toBeGreaterThan(0);
  // in the continuous mode the loop draws none of its own frames among the timed ones
  // (once, they were timed with them: a setState's passes mixed into another method's)
  const frames = await page.evaluate(async () => {
    const d = window.demo;
    d.setContinuous(true);
    await d.ready;
    const f0 = d.frames;
    await d.bench(4);
    const f1 = d.frames;
    d.setContinuous(false);
    return f1 - f0;
  });
  // the loop's frame bench waits for (ready), then its own 4; it was 69 here, the loop
  // drawing on while bench waited for the GPU timer's queries
  expect(frames).toBe(1 + 4);
  // a frame drawn just before, of another method, whose GPU queries come back while bench
  // runs: its passes are not the timed frames' (they were: SAAO's passes in an `off` bench)
  const names = await page.evaluate(async () => {
    const d = window.demo, seen: string[] = [];
    for (let i = 0; i < 3; i++) {
      await d.setState({ method: 'saao' });
      void d.setState({ method: 'off' });
      seen.push((await d.bench(1)).passes.map((p) => p.name).join(','));
    }
    return seen;
  });
  expect(names).toEqual(Array(3).fill('geometry,lighting'));
  // two benches called together run one after the other: at once, the first to end let
  // the continuous loop draw among the other's timed frames
  const together = await page.evaluate(async () => {
    const d = window.demo;
    d.setContinuous(true);
    await d.ready;
    const f0 = d.frames;
    const [a, b] = await Promise.all([d.bench(2), d.bench(6)]);
    const f1 = d.frames;
    d.setContinuous(false);
    return { frames: f1 - f0, a: a.frames, b: b.frames, passes: b.passes.length };
  });
  // each bench's frame it waits for (ready), then its own; it was 72 here
  expect(together).toEqual({ frames: 1 + 2 + 1 + 6, a: 2, b: 6, passes: 2 });
});

test('a panel slider changes the state, the hash and the image', async ({ page }) => {
  await openDemo(page, 'view=ao');
  const read = () => page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  const before = await read();
  const input = page.locator('.lil-gui .lil-controller', { hasText: 'radius' }).first().locator('input');
  await input.fill('2');
  await input.press('Enter');
  await expect.poll(() => page.evaluate(() => window.demo.getState().radius)).toBe(2);
  const after = await read();
  // a larger radius darkens more of the image
  const changed = before.filter((k, i) => Math.abs(k - after[i]) > 0.05).length / before.length;
  expect(changed).toBeGreaterThan(0.05);
  await expect.poll(() => page.evaluate(() => location.hash)).toContain('radius=2');
});

test('the passes that run follow the view', async ({ page }) => {
  await openDemo(page);
  const ran = async (s: object) => page.evaluate(async (st) => { await window.demo.setState(st); return window.demo.passes(); }, s);
  expect(await ran({ view: 'lit', method: 'ssao' })).toEqual(['geometry', 'ssao', 'blur', 'lighting']);
  // the AO views show K with no lighting; the G-buffer views run nothing after the geometry but their display
  expect(await ran({ view: 'ao' })).toEqual(['geometry', 'ssao', 'blur', 'display']);
  expect(await ran({ view: 'ao-raw' })).toEqual(['geometry', 'ssao', 'display']);
  expect(await ran({ view: 'normal' })).toEqual(['geometry', 'display']);
  expect(await ran({ view: 'samples' })).toEqual(['geometry', 'display']);
  expect(await ran({ view: 'ao', method: 'off' })).toEqual(['geometry', 'display']);
  expect(await ran({ view: 'lit', method: 'off' })).toEqual(['geometry', 'lighting']);
  expect(await ran({ method: 'saao' })).toEqual(['geometry', 'saao-x', 'saao-y', 'blur-h', 'blur-v', 'lighting']);
  // the back layer, and the depth copy that carries it to the taps, only for the AO stages' thickness test
  expect(await ran({ backdepth: true })).toEqual(['geometry', 'geometry-back', 'depth-copy', 'saao-x', 'saao-y', 'blur-h', 'blur-v', 'lighting']);
  expect(await ran({ occlusion: 'range' })).toEqual(['geometry', 'saao-x', 'saao-y', 'blur-h', 'blur-v', 'lighting']);
  expect(await ran({ occlusion: 'thickness', method: 'off' })).toEqual(['geometry', 'lighting']);
  expect(await ran({ method: 'ssao', view: 'normal' })).toEqual(['geometry', 'display']);
  // the split view measured against the depth buffer, its right side showing that reference: it runs once (it ran twice a frame)
  expect(await ran({ view: 'lit', method: 'saao', compare: 'reference-depth', errorRef: 'depth', backdepth: false }))
    .toEqual(['geometry', 'saao-x', 'saao-y', 'blur-h', 'blur-v', 'reference-depth', 'lighting']);
  expect(await ran({ compare: 'ssao' })).toEqual(['geometry', 'saao-x', 'saao-y', 'blur-h', 'blur-v', 'reference-depth', 'ssao', 'blur', 'lighting']);
});

test('render targets exist only for the methods in use', async ({ page }) => {
  // from off first, so the textures every method shares (the white K of method off) exist
  await openDemo(page, 'method=off');
  const textures = () => page.evaluate(() => window.demo.memory().textures);
  await page.evaluate(() => window.demo.setState({ method: 'ssao' }));
  const ssao = await textures();
  await page.evaluate(() => window.demo.setState({ method: 'off' }));
  const off = await textures();
  // SSAO's AO and blur targets are freed
  expect(off).toBeLessThanOrEqual(ssao - 2);
  await page.evaluate(() => window.demo.setState({ method: 'saao' }));
  // SAAO's x, y, horizontal and vertical blur targets
  expect(await textures()).toBeGreaterThanOrEqual(off + 4);
  await page.evaluate(() => window.demo.setState({ method: 'ssao' }));
  expect(await textures()).toBe(ssao);
  // a read frees its readback target (RGBA32F at the canvas size) once read
  const ao = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  expect(Math.min(...ao)).toBeLessThan(0.8);
  expect(await textures()).toBe(ssao);
  // the back layer's target and the depth copy (colour and depth) are freed when it is
  // switched off
  await page.evaluate(() => window.demo.setState({ backdepth: true }));
  expect(await textures()).toBeGreaterThanOrEqual(ssao + 3);
  await page.evaluate(() => window.demo.setState({ backdepth: false }));
  expect(await textures()).toBe(ssao);
  // a round of every method and of the views that run references: memory() as it was,
  // geometries too (the ray-traced reference's image, the error view's readback target and
  // a geometry per full-screen pass stayed: textures +2, geometries +4)
  const start = await page.evaluate(() => window.demo.memory());
  const rounds = await page.evaluate(async () => {
    const d = window.demo, seen: { geometries: number; textures: number }[] = [];
    for (const s of [{ method: 'reference' }, { method: 'reference-depth' }, { method: 'saao', view: 'error' }, { errorRef: 'depth' }, { compare: 'ssao', view: 'lit' }, { view: 'samples' }] as const) {
      await d.setState(s);
      // the error view measures its error every second (it reads the buffers back then)
      await new Promise((r) => setTimeout(r, 1200));
    }
    await d.readAO();
    await d.setState({ method: 'ssao', view: 'lit', errorRef: 'scene', compare: '' });
    seen.push(d.memory());
    return seen;
  });
  expect(rounds).toEqual([start]);
});

/** Mean |a - b| over the surface pixels next to a depth edge (a 3x3 neighbour off by over 5 % or background) and over the rest. */
function edgeAndFlatDiff(a: number[], b: number[], depth: number[], W: number, H: number): { edge: number; flat: number } {
  const edge: number[] = [], flat: number[] = [];
  for (let y = 1; y < H - 1; y++) for (let x = 1; x < W - 1; x++) {
    const i = y * W + x, d = depth[i];
    if (!(d > 0)) continue;
    let jump = false;
    for (let j = -1; j <= 1; j++) for (let k = -1; k <= 1; k++) { const n = depth[i + j * W + k]; if (!(n > 0) || Math.abs(n - d) > 0.05 * d) jump = true; }
    (jump ? edge : flat).push(Math.abs(a[i] - b[i]));
  }
  const mean = (v: number[]) => v.reduce((s, x) => s + x, 0) / v.length;
  return { edge: mean(edge), flat: mean(flat) };
}

// measured here with the moment fit (aoUpsampleMoments): edge / flat 0.024 / 0.008
// (corner) and 0.041 / 0.028 (city); the four-texel upsample 0.024 / 0.008 and
// 0.041 / 0.029; a plain nearest-texel upsample gives edge 0.033 and 0.056
for (const [scene, maxEdge, maxFlat] of [['corner', 0.03, 0.012], ['city', 0.05, 0.03]] as const) {
  test(`AO resolution (${scene}): half-res with the depth-aware upsample stays close to full-res, edges included`, async ({ page }) => {
    await openDemo(page, `scene=${scene}&view=ao&aores=full`);
    const read = () => page.evaluate(async () => Array.from((await window.demo.readAO()).data));
    const full = await read();
    const depth = await page.evaluate(async () => Array.from((await window.demo.readBuffer('depth')).data).filter((_, i) => i % 4 === 0));
    expect(await page.evaluate(() => window.demo.aoSize())).toEqual([320, 180]);
    await page.evaluate(() => window.demo.setState({ aoRes: 'half' }));
    expect(await page.evaluate(() => window.demo.aoSize())).toEqual([160, 90]);
    const half = await read();
    expect(half.filter((k) => !(k >= 0 && k <= 1))).toEqual([]);
    const d = edgeAndFlatDiff(full, half, depth, 320, 180);
    expect(d.edge).toBeLessThan(maxEdge);
    expect(d.flat).toBeLessThan(maxFlat);
  });
}

// Where no half-resolution texel holds a pixel's surface (a silhouette's turned normal,
// a sliver a pixel wide), the upsample's line in the key ran past its texels to K 0:
// measured before the key was held within the nearest texel's reach (UPSAMPLE_REACH),
// 5 such pixels of the spheres at 1280x720 and 2 of the leaves at 320x180 (SSAO; SAAO
// none), none after. A sphere's own dark contact region, which the half-resolution
// pass itself sees dark, is not one of them at 1280x720
for (const [name, size] of [['150 touching spheres', [1280, 720]], ['25 floating double-sided leaves', [320, 180]]] as const) {
  test(`AO resolution: half-res reads no pixel black where full-res sees it open (${name}, ${size.join('x')})`, async ({ page }) => {
    await page.setViewportSize({ width: size[0], height: size[1] });
    await openDemo(page, 'scene=corner&view=ao');
    if (name.includes('leaves')) await leavesScene(page);
    else await page.evaluate(async () => {
      const d = window.demo, T = d.THREE;
      d.scene.clear();
      const grey = new T.MeshStandardMaterial({ color: 0xcccccc });
      d.scene.add(new T.Mesh(new T.PlaneGeometry(12, 12).rotateX(-Math.PI / 2), grey));
      // a sunflower's spiral of spheres at three heights, touching and overlapping
      const spheres = new T.InstancedMesh(new T.SphereGeometry(0.3, 24, 12), grey, 150);
      const m = new T.Matrix4();
      for (let i = 0; i < 150; i++) spheres.setMatrixAt(i, m.makeTranslation(0.25 * Math.sqrt(i) * Math.cos(i * 2.4), 0.28 + (i % 3) * 0.05, 0.25 * Math.sqrt(i) * Math.sin(i * 2.4)));
      d.scene.add(spheres);
      await d.setState({ cam: [0, 4, 7, 0, 0, 0], radius: 0.3, fov: 50 });
    });
    for (const method of ['ssao', 'saao'] as const) {
      const k = await page.evaluate(async (method) => {
        const d = window.demo;
        await d.setState({ method, aoRes: 'full' });
        const full = (await d.readAO()).data;
        await d.setState({ aoRes: 'half' });
        const half = (await d.readAO()).data;
        const black: number[] = [];
        for (let i = 0; i < full.length; i++) if (half[i] < 0.02 && full[i] > 0.1) black.push(i);
        return { black, size: d.aoSize() };
      }, method);
      expect(k.size).toEqual([size[0] / 2, size[1] / 2]);
      expect(k.black, method).toEqual([]);
    }
  });
}

test('AO resolution auto: half once the canvas is 720 px tall, full again below', async ({ page }) => {
  await openDemo(page, 'scene=corner&view=ao');
  expect(await page.evaluate(() => window.demo.getState().aoRes)).toBe('auto');
  expect(await page.evaluate(() => window.demo.aoSize())).toEqual([320, 180]);
  await page.setViewportSize({ width: 1280, height: 720 });
  await expect.poll(() => page.evaluate(() => window.demo.aoSize())).toEqual([640, 360]);
  await page.setViewportSize({ width: 320, height: 180 });
  await expect.poll(() => page.evaluate(() => window.demo.aoSize())).toEqual([320, 180]);
  expect(await page.evaluate(() => location.hash)).toContain('aores=auto');
});

test('skipping the background (the meshes\' screen bounds, the geometry mask) changes no pixel and skips the sky above the walls', async ({ page }) => {
  // the corner from the front, looking up: the top of the image is sky above the walls
  await openDemo(page, 'scene=corner&cam=3.2,2.6,4.4,-0.6,3.0,-0.4');
  const b = await page.evaluate(() => window.demo.screenBounds());
  expect(b).not.toBeNull();
  const [x0, y0, x1, y1] = b!;
  expect((x1 - x0) * (y1 - y0)).toBeLessThan(0.7);
  expect(y1).toBeLessThan(0.7);
  // the mask at half resolution (the depth copy's) and at full (the G-buffer's depth), with the loop and unrolled
  for (const st of [{ method: 'ssao', aoRes: 'half' }, { method: 'ssao', aoRes: 'full' }, { method: 'saao', aoRes: 'half' }, { method: 'saao', aoRes: 'full' },
    { method: 'ssao', aoRes: 'half', view: 'ao' }, { method: 'ssao', aoRes: 'full', radius: 2 }, { method: 'ssao', aoRes: 'half', adaptive: false }] as const) {
    const frame = async (bounds: boolean) => {
      await page.evaluate((s) => window.demo.setState(s), { view: 'lit' as const, ...st, bounds });
      const k = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
      const raw = await page.evaluate(async () => Array.from((await window.demo.readBuffer('ao')).data));
      return { k, raw, img: await screenshot(page) };
    };
    const on = await frame(true);
    const off = await frame(false);
    const label = JSON.stringify(st);
    expect(maxAbsDiff(on.k, off.k), label).toBe(0);
    expect(maxAbsDiff(on.raw, off.raw), label).toBe(0);
    // the sky outside the bounds is a clear to the colour the shader writes: the same 8-bit value
    expect(maxAbsDiff(on.img.data, off.img.data), label).toBeLessThanOrEqual(1);
  }
});

type Cam = [number, number, number, number, number, number];
/** A camera of corner's turned away from all its geometry: no pixel has any. */
const AWAY: Cam = [30, 1, 30, 60, 1, 60];

test('a view with no geometry (the camera turned away, an empty scene) runs no AO pass: K 1, the image of the passes, and the next view\'s K as with the passes', async ({ page }) => {
  await openDemo(page, 'scene=corner');
  const read = async () => page.evaluate(async () => ({
    passes: window.demo.passes(), k: Array.from((await window.demo.readAO()).data),
    // all four channels: the sky reads (1, 0, 0, 0) whether an AO pass ran or not
    raw: Array.from((await window.demo.readBuffer('ao')).data),
  }));
  for (const st of [{ method: 'ssao', aoRes: 'half' }, { method: 'ssao', aoRes: 'full' }, { method: 'saao', aoRes: 'half' }, { method: 'saao', aoRes: 'full', view: 'ao' }] as const) {
    const label = JSON.stringify(st);
    await page.evaluate((s) => window.demo.setState(s), { view: 'lit' as const, ...st, bounds: true, cam: AWAY });
    expect(await page.evaluate(() => window.demo.screenBounds()), label).toEqual([0, 0, 0, 0]);
    const skipped = await read();
    expect(skipped.passes, label).toEqual(['geometry', st.view === 'ao' ? 'display' : 'lighting']);
    const skippedImg = await screenshot(page);
    // the passes over the whole screen, bounds off
    await page.evaluate(() => window.demo.setState({ bounds: false }));
    const full = await read();
    expect(full.passes.length, label).toBeGreaterThan(2);
    expect(skipped.k.every((k) => k === 1), label).toBe(true);
    expect(maxAbsDiff(skipped.k, full.k), label).toBe(0);
    expect(maxAbsDiff(skipped.raw, full.raw), label).toBe(0);
    expect(maxAbsDiff(skippedImg.data, (await screenshot(page)).data), label).toBeLessThanOrEqual(1);
    // back to the scene from another camera after the skipped frames: what the targets
    // held from before the sky does not show
    const cam: Cam = [3.5, 2.2, 4.0, -0.4, 0.6, -0.3];
    await page.evaluate(() => window.demo.setState({ bounds: true, cam: null }));
    await page.evaluate((c) => window.demo.setState({ cam: c }), AWAY);
    await page.evaluate((c) => window.demo.setState({ cam: c }), cam);
    const back = await read();
    await page.evaluate(() => window.demo.setState({ bounds: false }));
    const backFull = await read();
    expect(back.k.filter((k) => k < 0.9).length, label).toBeGreaterThan(1000);
    expect(maxAbsDiff(back.k, backFull.k), label).toBe(0);
    expect(maxAbsDiff(back.raw, backFull.raw), label).toBe(0);
  }
  // an empty scene
  await page.evaluate(async () => { window.demo.scene.clear(); await window.demo.setState({ method: 'saao', view: 'lit', bounds: true, cam: null }); });
  const empty = await read();
  expect(empty.passes).toEqual(['geometry', 'lighting']);
  expect(empty.k.every((k) => k === 1)).toBe(true);
});

test('a view with no geometry completes the depth-buffer reference at once (K 1, its 256 rays, no pass), as its frames over the sky end', async ({ page }) => {
  await openDemo(page, 'scene=corner');
  const awayToo: Cam = [30, 1, 30, 60, 2, 60];
  const show = async (st: object) => page.evaluate(async (s) => {
    await window.demo.setState(s);
    return { passes: window.demo.passes(), ref: window.demo.depthReference() };
  }, st);
  const k = async () => page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  for (const st of [{ method: 'reference-depth', view: 'ao' }, { method: 'ssao', view: 'error', errorRef: 'depth' }, { method: 'saao', view: 'lit', compare: 'reference-depth', errorRef: 'depth' }] as const) {
    const label = JSON.stringify(st);
    await page.evaluate(() => window.demo.setState({ compare: '' }));
    // done at the frame that first shows the empty view, with no reference pass in it
    const first = await show({ ...st, bounds: true, cam: AWAY });
    expect(first.ref, label).toEqual({ samples: 256, done: true });
    expect(first.passes, label).not.toContain('reference-depth');
    // and the page then goes idle (after the error view's measurement, once a second):
    // no frame in a second
    await page.waitForTimeout(1500);
    const f0 = await page.evaluate(() => window.demo.frames);
    await page.waitForTimeout(1000);
    expect(await page.evaluate(() => window.demo.frames), label).toBe(f0);
    await page.evaluate(() => window.demo.setState({ method: 'reference-depth', compare: '' }));
    const skipped = await k();
    expect(skipped.every((v) => v === 1), label).toBe(true);
    // bounds off, from another empty view: its 32 frames over the sky end with the same K
    const ran = await show({ bounds: false, cam: awayToo });
    expect(ran.passes, label).toContain('reference-depth');
    await expect.poll(() => page.evaluate(() => window.demo.depthReference().done), { timeout: 60_000 }).toBe(true);
    expect(maxAbsDiff(skipped, await k()), label).toBe(0);
  }
  // back to the scene: the reference starts over and marches its rays
  const back = await show({ method: 'reference-depth', view: 'ao', compare: '', cam: null });
  expect(back.passes).toContain('reference-depth');
  expect(back.ref.samples).toBeLessThan(256);
  await expect.poll(() => page.evaluate(() => window.demo.depthReference().done), { timeout: 60_000 }).toBe(true);
  expect((await k()).filter((v) => v < 0.9).length).toBeGreaterThan(1000);
});

test('without OES_texture_float_linear the blurs fall back to per-tap weights: K finite and close to the filtered path', async ({ page, context }) => {
  // the filtered path (one-draw box, Gaussian over moments, one-fetch upsample) against
  // the separable weighted blurs and the four-texel upsample, which run without the extension
  const bare = await context.newPage();
  await hideWebGLExtension(bare, 'OES_texture_float_linear');
  await openDemo(page, 'scene=city');
  await openDemo(bare, 'scene=city');
  for (const st of [{ method: 'ssao', aoRes: 'full' }, { method: 'ssao', aoRes: 'half' }, { method: 'saao', aoRes: 'full' }, { method: 'saao', aoRes: 'half' }] as const) {
    const read = async (p: typeof page) => {
      await p.evaluate((s) => window.demo.setState(s), st);
      return p.evaluate(async () => Array.from((await window.demo.readAO()).data));
    };
    const [k, f] = [await read(page), await read(bare)];
    const label = JSON.stringify(st);
    expect(f.filter((v) => !(Number.isFinite(v) && v >= 0 && v <= 1)).length, label).toBe(0);
    const d = k.map((v, i) => Math.abs(v - f[i]));
    const mean = d.reduce((a, v) => a + v, 0) / d.length;
    // measured on city at 320x180: mean |dK| 0.005 (full) to 0.011 (SAAO half), 0.9-2.9 % of
    // pixels over 0.1, at silhouettes; a float target sampled with a filter it cannot use
    // reads 0 and would be far off
    expect(mean, label).toBeGreaterThan(1e-4);
    expect(mean, label).toBeLessThan(0.02);
    expect(d.filter((v) => v > 0.1).length / d.length, label).toBeLessThan(0.05);
  }
  await bare.close();
});

test('without EXT_float_blend the back layer blends in fp16: K finite and close to the fp32 path', async ({ page, context }) => {
  const bare = await context.newPage();
  await hideWebGLExtension(bare, 'EXT_float_blend');
  const errors = watchErrors(bare);
  let differ = 0;
  for (const scene of ['city', 'corner']) {
    const read = async (p: typeof page) => {
      await openDemo(p, `scene=${scene}&backdepth=1`);
      return p.evaluate(async () => Array.from((await window.demo.readAO()).data));
    };
    const [k, h] = [await read(page), await read(bare)];
    expect(h.filter((v) => !(Number.isFinite(v) && v >= 0 && v <= 1)).length, scene).toBe(0);
    const d = k.map((v, i) => Math.abs(v - h[i]));
    // measured: mean |dK| 5e-5 (city) and 0 (corner; 1.4e-5 before the taps moved to their
    // texel's centre), at most 0.10, where fp16's 1/z (11 bits) moves a back face across a tap
    differ += d.filter((v) => v > 0).length;
    expect(d.reduce((a, v) => a + v, 0) / d.length, scene).toBeLessThan(0.002);
    expect(Math.max(...d), scene).toBeLessThan(0.15);
  }
  // not 0 in both, so the fp16 target was drawn
  expect(differ).toBeGreaterThan(0);
  expect(errors).toEqual([]);
  await bare.close();
});

test('edits made directly to demo.scene and demo.camera are drawn without a call, not clipped, traced by the reference, and kept in the state', async ({ page, context }) => {
  await openDemo(page, 'scene=corner&method=ssao&view=ao');
  const readK = () => page.evaluate(async () => { const a = await window.demo.readAO(); return { width: a.width, data: Array.from(a.data) }; });
  const depthAt = ([x, y]: [number, number]) => page.evaluate(async (i) => (await window.demo.readBuffer('depth')).data[4 * i], y * 320 + x);
  const drawnAfter = (edit: () => Promise<unknown>) => drawnOnItsOwn(page, edit);
  // the inside corner of floor and walls, occluded
  const crease = (await pixelOf(page, [-1.95, 0.05, -1.95]))!;
  const creaseDepth = await depthAt(crease);

  // a copy of the box, 0.3 wide, 40 % of the way from the camera to the corner: it hides it
  await drawnAfter(() => page.evaluate(() => {
    const d = window.demo;
    // the scene's unit box, named for the copy further down
    let box: any = null;
    d.scene.traverse((o: any) => { if (o.isMesh && o.geometry.type === 'BoxGeometry' && o.geometry.parameters.width === 1) box = o; });
    box.name = 'unit box';
    const copy = box.clone();
    copy.name = 'added';
    copy.position.set(-1.95, 0.05, -1.95).lerp(d.camera.position, 0.6);
    copy.scale.setScalar(0.3);
    d.scene.add(copy);
  }));
  expect(await depthAt(crease)).toBeLessThan(0.6 * creaseDepth);
  // nothing lies in front of its face: the ray-traced reference must see it too (open), not the corner behind it (K < 0.5)
  await page.evaluate(() => window.demo.setState({ method: 'reference' }));
  await referenceRays(page, 8);
  expect(meanAt(await readK(), crease)).toBeGreaterThan(0.9);
  await page.evaluate(() => window.demo.setState({ method: 'ssao' }));
  await drawnAfter(() => page.evaluate(() => { const d = window.demo; d.scene.remove(d.scene.getObjectByName('added')!); }));
  expect(await depthAt(crease)).toBe(creaseDepth);

  // the camera moved and turned directly (away from the walls, looking up), and its field of view
  await drawnAfter(() => page.evaluate(() => {
    const c = window.demo.camera;
    c.position.set(-1, 0.8, -1);
    c.lookAt(4, 1.6, 4);
    c.fov = 40;
    c.updateProjectionMatrix();
  }));
  const s = await page.evaluate(() => window.demo.getState());
  expect(s.fov).toBe(40);
  expect(s.cam!.slice(0, 3)).toEqual([-1, 0.8, -1]);
  // the orbit target on the new line of sight
  const dir = [s.cam![3] + 1, s.cam![4] - 0.8, s.cam![5] + 1];
  const len = Math.hypot(...dir), want = Math.hypot(5, 0.8, 5);
  expect(Math.max(...dir.map((v, i) => Math.abs(v / len - [5, 0.8, 5][i] / want)))).toBeLessThan(1e-6);
  // the link holds that camera: it draws the same K in a new page
  await expect.poll(() => page.evaluate(() => location.hash)).toContain('fov=40');
  const hash = await page.evaluate(() => location.hash.slice(1));
  const other = await context.newPage();
  await openDemo(other, hash);
  const mine = await readK();
  const theirs = await other.evaluate(async () => Array.from((await window.demo.readAO()).data));
  // the link rounds the target to 6 digits, which can move a tap across a texel edge here and there
  const off = theirs.filter((k, i) => Math.abs(k - mine.data[i]) > 0.02).length;
  expect(off / theirs.length).toBeLessThan(0.005);
  await other.close();

  // a camera moved directly, then at once a setState of another field: the state and the
  // link take the move too (the setState once took the camera's pose as the state's own,
  // and getState and the link kept the camera before the move while the moved one drew)
  const moved = await page.evaluate(async () => {
    const d = window.demo;
    d.camera.position.set(-1.2, 0.9, -0.8);
    d.camera.lookAt(4, 1.6, 4);
    await d.setState({ radius: 0.75 });
    return d.getState().cam!.slice(0, 3);
  });
  expect(moved).toEqual([-1.2, 0.9, -0.8]);
  await expect.poll(() => page.evaluate(() => location.hash)).toContain('cam=-1.2,0.9,-0.8,');

  // a copy of the box far out in the sky, beyond the clip planes the scene alone would give
  const far = await page.evaluate(() => window.demo.camera.far);
  await drawnAfter(() => page.evaluate((f) => {
    const d = window.demo;
    const copy = d.scene.getObjectByName('unit box')!.clone();
    copy.position.copy(d.camera.position).addScaledVector(d.camera.getWorldDirection(copy.position.clone()), 3 * f);
    copy.scale.setScalar(0.5 * f);
    d.scene.add(copy);
  }, far));
  const centre = await depthAt([160, 90]);
  expect(centre).toBeGreaterThan(far);
  const k = await readK();
  expect(k.data.every((v) => Number.isFinite(v) && v >= 0 && v <= 1)).toBe(true);
});

test('a scene whose owner updates its world matrices (matrixWorldAutoUpdate off) is drawn as three draws it: moved only once they are updated', async ({ page }) => {
  // the edit checks, the clip planes and the screen bounds updated the matrices whatever
  // the scene asked: the content moved the moment its position did
  await openDemo(page, 'scene=corner&view=ao');
  const depth = () => page.evaluate(async () => Array.from((await window.demo.readBuffer('depth')).data).filter((_, i) => i % 4 === 0));
  const before = await depth();
  await page.evaluate(() => {
    const d = window.demo;
    d.scene.matrixWorldAutoUpdate = false;
    // the content, not the camera (a child of the scene too, which the app places itself)
    for (const c of d.scene.children) if (!(c as { isCamera?: boolean }).isCamera) c.position.x += 0.7;
  });
  // a frame of the loop's (the edit check, every 0.2 s) and a read's
  await page.waitForTimeout(500);
  expect(maxAbsDiff(await depth(), before)).toBe(0);
  await page.evaluate(() => window.demo.scene.updateMatrixWorld());
  const moved = await depth();
  expect(moved.filter((v, i) => Math.abs(v - before[i]) > 1e-3).length).toBeGreaterThan(1000);
  // the scene's own update again: as it is now
  await page.evaluate(() => { window.demo.scene.matrixWorldAutoUpdate = true; });
  expect(maxAbsDiff(await depth(), moved)).toBe(0);
});

test('a material edited directly through demo.scene is drawn without a call: its colour, its visibility, its disposal', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner&view=albedo');
  // the scene's unit box, given a material of its own
  const centre = await page.evaluate(() => {
    let box: any = null;
    window.demo.scene.traverse((o: any) => { if (o.isMesh && o.geometry.type === 'BoxGeometry' && o.geometry.parameters.width === 1) box = o; });
    box.name = 'unit box';
    box.material = box.material.clone();
    return box.getWorldPosition(box.position.clone()).toArray() as [number, number, number];
  });
  const at = (await pixelOf(page, centre))!;
  const texel = (name: 'depth' | 'albedo') => page.evaluate(async ([n, i]) => Array.from((await window.demo.readBuffer(n)).data.slice(4 * i, 4 * i + 3)), [name, at[1] * 320 + at[0]] as const);
  const boxDepth = (await texel('depth'))[0];
  const material = (edit: string) => drawnOnItsOwn(page, () => page.evaluate(`(window.demo.scene.getObjectByName('unit box').material${edit})`));

  await material('.color.setRGB(1, 0, 0)');
  expect(await texel('albedo')).toEqual([1, 0, 0]);
  // hidden: the wall behind it shows
  await material('.visible = false');
  expect((await texel('depth'))[0]).toBeGreaterThan(boxDepth + 0.2);
  await material('.visible = true');
  expect((await texel('depth'))[0]).toBe(boxDepth);
  // disposed (which frees its G-buffer stand-in) and replaced by a new one: drawn with the new one's colour
  await page.evaluate(() => (window.demo.scene.getObjectByName('unit box') as any).material.dispose());
  await drawnOnItsOwn(page, () => page.evaluate(() => {
    const box = window.demo.scene.getObjectByName('unit box') as any;
    box.material = box.material.clone();
    box.material.color.setRGB(0, 0, 1);
  }));
  expect(await texel('albedo')).toEqual([0, 0, 1]);
  expect(errors).toEqual([]);
});

/**
 * Page code: the square `name`, placed 1.5 in front of the camera and facing it, then
 * `after` with it as `sq`. Made on first use from a scene mesh's classes (the page's three
 * cannot be imported): 0.4 wide, two triangles of its own, every vertex normal along its
 * own axis `axis`; then `made` runs with it as `sq` and the attribute class as `P`.
 */
function squareCode(name: string, axis: 0 | 1 | 2, made: string, after = ''): string {
  return `(() => {
    const d = window.demo;
    let sq = d.scene.getObjectByName('${name}');
    if (!sq) {
      let any = null;
      d.scene.traverse((o) => { if (!any && o.isMesh) any = o; });
      sq = new any.constructor(any.geometry.clone(), any.material.clone());
      // two triangles of their own: no index, groups or texture coordinates
      sq.geometry.setIndex(null); sq.geometry.clearGroups(); sq.geometry.deleteAttribute('uv');
      const p = [-0.2, -0.2, 0, 0.2, -0.2, 0, 0.2, 0.2, 0, -0.2, -0.2, 0, 0.2, 0.2, 0, -0.2, 0.2, 0];
      const P = any.geometry.getAttribute('position').constructor;
      sq.geometry.setAttribute('position', new P(new Float32Array(p), 3));
      sq.geometry.setAttribute('normal', new P(new Float32Array(18).map((_, i) => (i % 3 === ${axis} ? 1 : 0)), 3));
      ${made}
      sq.name = '${name}';
      d.scene.add(sq);
    }
    const dir = d.camera.getWorldDirection(d.camera.position.clone());
    sq.position.copy(d.camera.position).addScaledVector(dir, 1.5);
    sq.lookAt(d.camera.position);
    ${after}
  })()`;
}

test('a mesh added through demo.scene gets the normals three would shade it with: its face\'s with flatShading, and facing the camera from either side without normals', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner&view=normal');
  // the square turned by `turn` about its vertical from facing the camera, its vertex normals
  // all along its plane (wrong for any shading); the view-space normal at the centre
  const normalAt = async (turn: number, edit: string) => {
    await drawnOnItsOwn(page, () => page.evaluate(squareCode('square', 0, '', `sq.rotateY(${turn}); ${edit}`)));
    return page.evaluate(async () => Array.from((await window.demo.readBuffer('normal')).data.slice(4 * (90 * 320 + 160), 4 * (90 * 320 + 160) + 3)));
  };
  // the face's normal, towards the camera, of a square turned by t
  const face = (t: number) => [Math.sin(t) * Math.sign(Math.cos(t)), 0, Math.abs(Math.cos(t))];
  const near = (n: number[], m: number[]) => expect(Math.hypot(n[0] - m[0], n[1] - m[1], n[2] - m[2]), `normal ${n} against ${m}`).toBeLessThan(0.01);
  // as three draws it: the vertex normals, along the plane (the test can fail)
  near(await normalAt(0, ''), [1, 0, 0]);
  // flatShading: the face's normal
  near(await normalAt(0.5, 'sq.material.flatShading = true; sq.material.needsUpdate = true;'), face(0.5));
  // no normals, double-sided: the face's normal, towards the camera from the front and from behind
  near(await normalAt(1, 'sq.material.flatShading = false; sq.material.side = 2; sq.geometry.deleteAttribute("normal");'), face(1));
  near(await normalAt(2, ''), face(2));
  expect(errors).toEqual([]);
});

test('a morph target\'s weight set through demo.scene is drawn without a call', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner&view=depth');
  const centreDepth = () => page.evaluate(async () => (await window.demo.readBuffer('depth')).data[4 * (90 * 320 + 160)]);
  // the square facing the camera, with a morph target 0.5 nearer
  await drawnOnItsOwn(page, () => page.evaluate(squareCode('morphed', 2, `
    sq.geometry.morphAttributes.position = [new P(new Float32Array(18).map((_, i) => (i % 3 === 2 ? 0.5 : 0)), 3)];
    sq.geometry.morphTargetsRelative = true;
    sq.updateMorphTargets();`)));
  expect(await centreDepth()).toBeCloseTo(1.5, 3);
  await drawnOnItsOwn(page, () => page.evaluate(() => { (window.demo.scene.getObjectByName('morphed') as any).morphTargetInfluences[0] = 1; }));
  expect(await centreDepth()).toBeCloseTo(1.0, 3);
  expect(errors).toEqual([]);
});

test('a mesh added through demo.scene on a layer the camera does not see is not drawn, and the reference does not trace it', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner&method=reference&view=ao');
  const crease = (await pixelOf(page, [-1.95, 0.05, -1.95]))!;
  const depthAt = () => page.evaluate(async (i) => (await window.demo.readBuffer('depth')).data[4 * i], crease[1] * 320 + crease[0]);
  const creaseDepth = await depthAt();
  // a copy of the unit box 40 % of the way from the camera to the corner, on layer 1 only
  await page.evaluate((layer) => {
    const d = window.demo;
    let box: any = null;
    d.scene.traverse((o: any) => { if (o.isMesh && o.geometry.type === 'BoxGeometry' && o.geometry.parameters.width === 1) box = o; });
    const copy = box.clone();
    copy.position.set(-1.95, 0.05, -1.95).lerp(d.camera.position, 0.6);
    copy.scale.setScalar(0.3);
    copy.layers.set(layer);
    copy.name = 'unseen';
    d.scene.add(copy);
  }, 1);
  await referenceRays(page, 8);
  // the corner, drawn and traced as if the box were not there (seen, its open face reads above 0.9: the edits test above)
  expect(await depthAt()).toBe(creaseDepth);
  expect(meanAt(await page.evaluate(async () => { const a = await window.demo.readAO(); return { width: a.width, data: Array.from(a.data) }; }), crease)).toBeLessThan(0.5);
  expect(errors).toEqual([]);
});

test('a background colour or an override material set on demo.scene stays out of the G-buffer, and the colour is the lit view\'s sky', async ({ page }) => {
  const errors = watchErrors(page);
  // half-resolution AO: its depth copy reads the G-buffer's depth target, which three would clear to the colour
  await openDemo(page, 'scene=city&aores=half');
  const buffers = () => page.evaluate(async () => {
    const d = window.demo;
    const sum = (a: Float32Array) => a.reduce((s, x) => s + x, 0);
    return { depth: sum((await d.readBuffer('depth')).data), albedo: sum((await d.readBuffer('albedo')).data), k: sum((await d.readAO()).data) };
  });
  const before = await buffers();
  // the top-left pixel is sky from city's default camera
  const sky = async () => Array.from((await screenshot(page)).data.slice(0, 3));
  const defaultSky = await sky();
  await drawnOnItsOwn(page, () => page.evaluate(() => {
    let any: any = null;
    window.demo.scene.traverse((o: any) => { if (!any && o.isMesh) any = o; });
    // linear 0.2 is sRGB 124
    (window.demo.scene as any).background = new any.material.color.constructor(1, 0.2, 0);
    window.demo.scene.overrideMaterial = any.material.clone();
    (window.demo.scene.overrideMaterial as any).color.setRGB(0, 0, 1);
  }));
  expect(await buffers()).toEqual(before);
  const red = await sky();
  expect(red[0], `sky ${red} (before ${defaultSky})`).toBe(255);
  expect(Math.abs(red[1] - 124)).toBeLessThanOrEqual(1);
  expect(red[2]).toBe(0);
  expect(errors).toEqual([]);
});

test('a mesh given new positions through demo.scene is shaded where it is drawn now, not where it was', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=city');
  // the top-left pixel is sky from city's default camera (the test above)
  const sky = Array.from((await screenshot(page)).data.slice(0, 3));
  // a block 0.3 wide, 3 in front of the camera, drawn there once (three computes its box then)
  await drawnOnItsOwn(page, () => page.evaluate(() => {
    const d = window.demo;
    let any: any = null;
    d.scene.traverse((o: any) => { if (!any && o.isMesh && o.geometry.type === 'BoxGeometry') any = o; });
    const copy = new any.constructor(new any.geometry.constructor(0.3, 0.3, 0.3), any.material);
    copy.name = 'moved';
    copy.position.copy(d.camera.position).addScaledVector(d.camera.getWorldDirection(copy.position.clone()), 3);
    copy.quaternion.copy(d.camera.quaternion);
    d.scene.add(copy);
  }));
  // its vertices moved up the screen by 1.1 (its local y is the camera's up), into the sky above the city
  await drawnOnItsOwn(page, () => page.evaluate(() => {
    const m = window.demo.scene.getObjectByName('moved') as any;
    const pos = m.geometry.getAttribute('position');
    for (let i = 0; i < pos.count; i++) pos.setY(i, pos.getY(i) + 1.1);
    pos.needsUpdate = true;
  }));
  const centre = await page.evaluate(() => {
    const m = window.demo.scene.getObjectByName('moved') as any;
    m.geometry.computeBoundingBox();
    return m.geometry.boundingBox.getCenter(m.position.clone()).applyMatrix4(m.matrixWorld).toArray() as [number, number, number];
  });
  const [x, y] = (await pixelOf(page, centre))!;
  // the place is sky without the block (outside the city's screen rectangle)
  expect(y).toBeLessThan(40);
  const img = await screenshot(page);
  const lit = Array.from(img.data.slice(4 * (y * img.width + x), 4 * (y * img.width + x) + 3));
  expect(lit, `the block's pixel ${lit} against the sky ${sky}`).not.toEqual(sky);
  expect(errors).toEqual([]);
});

test('a zoom set through demo.camera is drawn without a call, as the field of view it gives, which the state keeps to the fraction of a degree', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner&view=depth');
  const depth = () => page.evaluate(async () => Array.from((await window.demo.readBuffer('depth')).data.filter((_, i) => i % 4 === 0)));
  await drawnOnItsOwn(page, () => page.evaluate(() => { window.demo.camera.zoom = 2; }));
  const zoomed = await depth();
  const state = await page.evaluate(() => ({ fov: window.demo.getState().fov, zoom: window.demo.camera.zoom }));
  // 2 atan(tan(25°) / 2) = 26.25°: not rounded to a whole degree
  expect(Math.abs(state.fov - (2 * Math.atan(Math.tan((25 * Math.PI) / 180) / 2) * 180) / Math.PI)).toBeLessThan(1e-9);
  expect(state.zoom).toBe(1);
  // the same image as that field of view set through the state, from the default one
  await page.evaluate(() => window.demo.setState({ fov: 50 }));
  expect(await depth()).not.toEqual(zoomed);
  await page.evaluate((fov) => window.demo.setState({ fov }), state.fov);
  expect(await depth()).toEqual(zoomed);
  expect(errors).toEqual([]);
});

/** Pixels of `img` in a pure colour: each channel over 200 where the mask has 1, under 60 where 0. */
function count(img: { data: Uint8Array }, [r, g, b]: [number, number, number]): number {
  let n = 0;
  for (let i = 0; i < img.data.length; i += 4) {
    const d = [img.data[i], img.data[i + 1], img.data[i + 2]];
    if ([r, g, b].every((c, k) => (c ? d[k] > 200 : d[k] < 60))) n++;
  }
  return n;
}

test('points and lines added through demo.scene are drawn over the lit view with no call, hidden behind the scene\'s surfaces, and cast no AO', async ({ page }) => {
  const errors = watchErrors(page);
  // the classes the page does not expose, from a second copy of three.js (as a user's own code would be)
  await page.route('**/__three/*', (route) => route.fulfill({ contentType: 'text/javascript', body: readFileSync(`node_modules/three/build/${route.request().url().split('/__three/')[1]}`) }));
  await openDemo(page, 'scene=corner');
  await page.addScriptTag({ type: 'module', content: "import * as T from '/__three/three.module.js'; window.T = T;" });
  await page.waitForFunction(() => 'T' in window);
  const before = await page.evaluate(() => window.demo.readAO().then((a) => Array.from(a.data)));
  expect(count(await screenshot(page), [1, 0, 0]) + count(await screenshot(page), [0, 1, 0])).toBe(0);
  await drawnOnItsOwn(page, () => page.evaluate(() => {
    const T = (window as any).T;
    const line = (points: number[][], color: number) => new T.Line(new T.BufferGeometry().setFromPoints(points.map((p) => new T.Vector3(...p))), new T.LineBasicMaterial({ color }));
    // red in the open air between the camera and the box; green behind the back wall (z -2.0 to -2.2)
    const red = line([[0.8, 1.5, 2.5], [1.8, 1.5, 1.5]], 0xff0000);
    const green = line([[-1, 1.5, -3], [1, 1.5, -3]], 0x00ff00);
    const blue = new T.Points(new T.BufferGeometry().setFromPoints([new T.Vector3(1.3, 1.2, 2.0)]), new T.PointsMaterial({ color: 0x0000ff, size: 8, sizeAttenuation: false }));
    red.name = 'red';
    window.demo.scene.add(red, green, blue);
  }));
  const lit = await screenshot(page);
  expect(count(lit, [1, 0, 0])).toBeGreaterThan(20);
  expect(count(lit, [0, 0, 1])).toBeGreaterThan(20);
  // the wall hides the green line
  expect(count(lit, [0, 1, 0])).toBe(0);
  expect(await page.evaluate(() => window.demo.passes())).toContain('overlay');
  // no surface, no AO: K is the same in every pixel
  const after = await page.evaluate(() => window.demo.readAO().then((a) => Array.from(a.data)));
  expect(after.filter((k, i) => k !== before[i]).length).toBe(0);
  // the AO view shows K only
  await page.evaluate(() => window.demo.setState({ view: 'ao' }));
  expect(count(await screenshot(page), [1, 0, 0])).toBe(0);
  expect(await page.evaluate(() => window.demo.passes())).not.toContain('overlay');
  // moved through demo.scene: drawn again with no call, where it is now
  await page.evaluate(() => window.demo.setState({ view: 'lit' }));
  // the mean row of the red pixels (row 0 at the top)
  const redRow = (img: { width: number; data: Uint8Array }) => {
    let sum = 0, n = 0;
    for (let i = 0; i < img.data.length; i += 4) {
      if (img.data[i] > 200 && img.data[i + 1] < 60 && img.data[i + 2] < 60) { sum += Math.floor(i / 4 / img.width); n++; }
    }
    return sum / n;
  };
  const high = redRow(await screenshot(page));
  await drawnOnItsOwn(page, () => page.evaluate(() => { window.demo.scene.getObjectByName('red')!.position.y = -0.7; }));
  expect(redRow(await screenshot(page))).toBeGreaterThan(high + 10);
  // the second copy's own warning aside
  expect(errors.filter((e) => !/Multiple instances of Three\.js/.test(e))).toEqual([]);
});

test('a mesh turned to wireframe through demo.scene is drawn as its lines over the lit view, and like a line has no surface: the depth and K of the scene without it', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner');
  const read = () => page.evaluate(async () => ({
    depth: Array.from((await window.demo.readBuffer('depth')).data.filter((_, i) => i % 4 === 0)),
    k: Array.from((await window.demo.readAO()).data),
  }));
  const red = (img: { data: Uint8Array }) => count(img, [1, 0, 0]);
  const without = await read();
  expect(red(await screenshot(page))).toBe(0);
  // a red box in the open air between the camera and the box, solid first
  await drawnOnItsOwn(page, () => page.evaluate(() => {
    const T = window.demo.THREE;
    const box = new T.Mesh(new T.BoxGeometry(0.6, 0.6, 0.6), new T.MeshBasicMaterial({ color: 0xff0000 }));
    box.position.set(1.3, 1.4, 1.9);
    box.name = 'wire';
    window.demo.scene.add(box);
  }));
  // (the passes of the frame drawn on its own, before the reads draw theirs)
  expect(await page.evaluate(() => window.demo.passes())).not.toContain('overlay');
  const solid = await read();
  const covered = solid.depth.filter((d, i) => d !== without.depth[i]).length;
  expect(covered).toBeGreaterThan(500);
  // the same box as a wireframe: three draws its edges, no faces
  await drawnOnItsOwn(page, () => page.evaluate(() => { (window.demo.scene.getObjectByName('wire') as any).material.wireframe = true; }));
  expect(await page.evaluate(() => window.demo.passes())).toContain('overlay');
  const lit = await screenshot(page);
  const wire = await read();
  expect(maxAbsDiff(wire.depth, without.depth)).toBe(0);
  expect(maxAbsDiff(wire.k, without.k)).toBe(0);
  expect(red(lit)).toBeGreaterThan(20);
  // edges only: far fewer red pixels than the solid box's depth covered
  expect(red(lit)).toBeLessThan(0.5 * covered);
  expect(errors).toEqual([]);
});

test('a sky box around the scene, a ground reaching far past it or a mesh far away, added through demo.scene, does not clip the scene: the near plane stays short of it', async ({ page }) => {
  await openDemo(page, 'scene=corner&view=depth');
  const depth = () => page.evaluate(() => window.demo.readBuffer('depth').then((b) => Array.from(b.data.filter((_, i) => i % 4 === 0))));
  const before = await depth();
  const kinds = ['sky box', 'ground', 'far box'] as const;
  for (const kind of kinds) {
    await page.evaluate((kind) => {
      const d = window.demo;
      let box: any = null;
      d.scene.traverse((o: any) => { if (!box && o.isMesh && o.geometry.type === 'BoxGeometry') box = o; });
      // a 10000-wide box seen from inside (its back faces), a 20000-wide slab under the
      // floor (its top 0.1 below the floor's bottom: at -0.1 it hid the lower half of the
      // floor's edge, as it should, once drawn at its depth), or a unit box 1e5 away
      // behind the camera
      const size = kind === 'sky box' ? [1e4, 1e4, 1e4] : kind === 'ground' ? [2e4, 1, 2e4] : [1, 1, 1];
      const material = box.material.clone();
      if (kind === 'sky box') material.side = 1;
      const added = new box.constructor(new box.geometry.constructor(...size), material);
      added.name = 'added';
      if (kind === 'ground') added.position.y = -0.8;
      if (kind === 'far box') added.position.set(1e5, 0, 1e5);
      d.scene.add(added);
    }, kind);
    const after = await depth();
    // every pixel that showed the scene still shows it at the same depth (the added mesh
    // is behind it: the sky box around it, the ground under its floor, the far box behind the camera)
    const moved = before.filter((z, i) => z > 0 && Math.abs(after[i] - z) > 1e-4 * z).length;
    expect(moved, kind).toBe(0);
    await page.evaluate(() => { const d = window.demo; d.scene.remove(d.scene.getObjectByName('added')!); });
  }
});

test('a mesh added through demo.scene with holes in its material array is drawn, its faces with a material as three draws them, and the page goes on', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner&view=depth');
  const depthAtCentre = () => page.evaluate(async () => (await window.demo.readBuffer('depth')).data[4 * (90 * 320 + 160)]);
  const behind = await depthAtCentre();
  // a box 1.5 in front of the camera, facing it, whose groups 0-3 (its side faces) have no material, and 4-5 (front and back) one
  await drawnOnItsOwn(page, () => page.evaluate(() => {
    const d = window.demo;
    let any: any = null;
    d.scene.traverse((o: any) => { if (!any && o.isMesh && o.geometry.type === 'BoxGeometry') any = o; });
    const box = new any.constructor(new any.geometry.constructor(0.3, 0.3, 0.3), [undefined, undefined, undefined, undefined, any.material, any.material]);
    box.position.copy(d.camera.position).addScaledVector(d.camera.getWorldDirection(box.position.clone()), 1.5);
    box.quaternion.copy(d.camera.quaternion);
    d.scene.add(box);
  }));
  // its front face, 1.35 away
  expect(Math.abs((await depthAtCentre()) - 1.35)).toBeLessThan(1e-3);
  expect(behind).toBeGreaterThan(2);
  expect(errors).toEqual([]);
});

test('a frame that throws (here a mesh whose onBeforeRender throws) shows the error on the page and rejects the promises waiting for it; removed, drawing goes on with the scene\'s own materials and background', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner');
  const albedo = async () => Array.from((await page.evaluate(() => window.demo.readBuffer('albedo').then((b) => Array.from(b.data)))));
  const before = await albedo();
  await page.evaluate(() => {
    const d = window.demo;
    let any: any = null;
    // each mesh's own material, to compare after the throw
    d.scene.traverse((o: any) => { if (o.isMesh) { o.userData.own = o.material; any ??= o; } });
    d.scene.background = new any.material.color.constructor(0x336699);
    const bad = new any.constructor(any.geometry, any.material);
    bad.name = 'throws';
    bad.onBeforeRender = () => { throw new Error('this mesh cannot be drawn'); };
    d.scene.add(bad);
  });
  const result = await page.evaluate(() => window.demo.setState({ view: 'normal' }).then(() => 'drawn', (e) => `rejected: ${e.message}`));
  expect(result).toBe('rejected: this mesh cannot be drawn');
  await expect(page.locator('#error')).toContainText('Drawing failed: this mesh cannot be drawn');
  await page.evaluate(() => { const d = window.demo; d.scene.remove(d.scene.getObjectByName('throws')!); });
  expect(await page.evaluate(() => window.demo.setState({ view: 'depth' }).then(() => 'drawn', (e) => `rejected: ${e.message}`))).toBe('drawn');
  // the cause gone, its message is too
  await expect(page.locator('#error')).toBeHidden();
  // the G-buffer's draw gave the scene back what it swapped out for the throwing frame:
  // its materials (not the stand-ins), its background, and so the same albedo as before
  expect(await page.evaluate(() => {
    const wrong: string[] = [];
    window.demo.scene.traverse((o: any) => { if (o.isMesh && o.material !== o.userData.own) wrong.push(o.material?.name); });
    return wrong;
  })).toEqual([]);
  expect(await page.evaluate(() => (window.demo.scene.background as any)?.getHexString())).toBe('336699');
  const after = await albedo();
  expect(after.length).toBe(before.length);
  expect(after.filter((v, i) => v !== before[i]).length).toBe(0);
  // the one error, logged once
  expect(errors.length).toBe(1);
  expect(errors[0]).toContain('this mesh cannot be drawn');
});

test('a camera rolled directly becomes the state\'s roll: its link draws the same view, an orbit keeps it, a new scene is level', async ({ page, context }) => {
  await openDemo(page, 'scene=corner&view=ao');
  const readK = async () => page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  const level = await readK();
  // once lost: the link held the position and target only, so a new page drew the view level
  await drawnOnItsOwn(page, () => page.evaluate(() => { window.demo.camera.rotateZ(0.5); }));
  expect((await page.evaluate(() => window.demo.getState())).roll).toBeCloseTo(28.6479, 3);
  const rolled = await readK();
  expect(rolled.filter((k, i) => Math.abs(k - level[i]) > 0.05).length / level.length).toBeGreaterThan(0.05);
  await expect.poll(() => page.evaluate(() => location.hash)).toContain('roll=28.6478897');

  const other = await context.newPage();
  await openDemo(other, await page.evaluate(() => location.hash.slice(1)));
  const q = await page.evaluate(() => window.demo.camera.quaternion.toArray());
  const q2 = await other.evaluate(() => window.demo.camera.quaternion.toArray());
  expect(Math.abs(q.reduce((d, v, i) => d + v * q2[i], 0))).toBeGreaterThan(1 - 1e-9);
  const theirs = await other.evaluate(async () => Array.from((await window.demo.readAO()).data));
  expect(theirs.filter((k, i) => Math.abs(k - rolled[i]) > 0.02).length / rolled.length).toBeLessThan(0.005);
  await other.close();

  // a drag orbits the camera and keeps its roll: the view's up stays turned from the world's
  const cam0 = (await page.evaluate(() => window.demo.getState().cam))!;
  // the panel covers the canvas's middle at this size
  await page.addStyleTag({ content: '.lil-gui.lil-root { display: none !important; }' });
  await drag(page, [160, 90], [120, 90]);
  await page.evaluate(() => window.demo.ready);
  const after = await page.evaluate(() => window.demo.getState());
  expect(Math.hypot(...after.cam!.slice(0, 3).map((v, i) => v - cam0[i]))).toBeGreaterThan(0.1);
  expect(after.roll).toBeCloseTo(28.6479, 3);

  // the state's roll turns the camera: 90 turns the view's right to the world's up
  await page.evaluate(() => window.demo.setState({ roll: 90 }));
  const right = await page.evaluate(() => {
    const c = window.demo.camera;
    return c.localToWorld(c.position.clone().set(1, 0, 0)).sub(c.position).normalize().y;
  });
  expect(right).toBeGreaterThan(0.8);
  await expect.poll(() => page.evaluate(() => location.hash)).toContain('roll=90&');

  // a camera given another up and turned to look by it is a roll too (-90: the world's +x,
  // right of the level view, at the top)
  await drawnOnItsOwn(page, () => page.evaluate(() => {
    const c = window.demo.camera;
    c.up.set(1, 0, 0);
    c.position.set(0, 1, 4);
    c.lookAt(0, 1, 0);
    c.up.set(0, 1, 0);
  }));
  expect((await page.evaluate(() => window.demo.getState())).roll).toBeCloseTo(-90, 6);

  // a new scene frames its own camera, level
  await page.evaluate(() => window.demo.setState({ scene: 'bunny' }));
  expect((await page.evaluate(() => window.demo.getState())).roll).toBe(0);
  const up = await page.evaluate(() => {
    const c = window.demo.camera;
    return c.localToWorld(c.position.clone().set(1, 0, 0)).sub(c.position).y;
  });
  expect(Math.abs(up)).toBeLessThan(1e-9);
});

test('a lost and restored WebGL context: reads are refused while lost, a setState is drawn once restored, and every method draws as before, the depth-buffer reference too', async ({ page }) => {
  // the depth-buffer reference takes 32 frames: a small view keeps them quick
  await page.setViewportSize({ width: 160, height: 90 });
  await openDemo(page, 'scene=corner&method=ssao&view=ao');
  const readK = () => page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  const depthDone = () => expect.poll(() => page.evaluate(() => window.demo.depthReference().done), { timeout: 60_000 }).toBe(true);
  const ssao = await readK();
  await page.evaluate(() => window.demo.setState({ method: 'reference-depth' }));
  await depthDone();
  const depthRef = await readK();

  await page.evaluate(() => {
    const ext = (document.getElementById('canvas') as HTMLCanvasElement).getContext('webgl2')!.getExtension('WEBGL_lose_context')!;
    (window as unknown as { lose: WEBGL_lose_context }).lose = ext;
    ext.loseContext();
  });
  await expect.poll(() => page.evaluate(() => (document.getElementById('canvas') as HTMLCanvasElement).getContext('webgl2')!.isContextLost())).toBe(true);
  // once: readAO gave all zeros (the background too), bench timed nothing
  for (const read of ['readAO', 'bench', 'measureError'] as const) {
    expect(await page.evaluate((r) => (window.demo[r]() as Promise<unknown>).then(() => 'resolved', (e) => String(e)), read)).toContain('context is lost');
  }
  await page.evaluate(() => { (window as unknown as { set: Promise<void> }).set = window.demo.setState({ ambient: 0.5 }); });
  const settled = () => page.evaluate(() => Promise.race([(window as unknown as { set: Promise<void> }).set.then(() => 'drawn'), new Promise((r) => setTimeout(() => r('waiting'), 300))]));
  expect(await settled()).toBe('waiting');
  await page.evaluate(() => (window as unknown as { lose: WEBGL_lose_context }).lose.restoreContext());
  expect(await settled()).toBe('drawn');

  // once: the depth-buffer reference kept its count (256, done) and lost its sum, K about 0
  await depthDone();
  expect(maxAbsDiff(await readK(), depthRef)).toBeLessThan(1e-6);
  await page.evaluate(() => window.demo.setState({ method: 'ssao' }));
  expect(maxAbsDiff(await readK(), ssao)).toBeLessThan(1e-6);
});

test('the depth-buffer reference starts over when the scene is edited through demo.scene', async ({ page }) => {
  // the depth-buffer reference takes 32 frames: a small view keeps them quick
  await page.setViewportSize({ width: 160, height: 90 });
  await openDemo(page, 'scene=corner&method=reference-depth&view=ao');
  const readK = () => page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  const depthDone = () => expect.poll(() => page.evaluate(() => window.demo.depthReference().done), { timeout: 60_000 }).toBe(true);
  await depthDone();
  const before = await readK();
  // a copy of the unit box beside it, inside the scene's bounds (the clip planes stay):
  // once, the reference stayed done with the old depth
  await drawnOnItsOwn(page, () => page.evaluate(() => {
    const d = window.demo;
    let box: any = null;
    d.scene.traverse((o: any) => { if (o.isMesh && o.geometry.type === 'BoxGeometry' && o.geometry.parameters.width === 1) box = o; });
    const copy = box.clone();
    copy.position.x += 1.2;
    copy.scale.setScalar(0.6);
    d.scene.add(copy);
  }));
  await depthDone();
  const edited = await readK();
  expect(edited.filter((k, i) => Math.abs(k - before[i]) > 0.1).length).toBeGreaterThan(100);
  // the same as a reference started afresh on the edited scene (a radius away and back)
  await page.evaluate(() => window.demo.setState({ radius: 0.5 }));
  await page.evaluate(() => window.demo.setState({ radius: 0.8 }));
  await depthDone();
  const fresh = await readK();
  expect(maxAbsDiff(fresh, edited)).toBeLessThan(1e-6);
});

test('a hash edited by hand and a setState right after it: the setState, which came last, wins', async ({ page }) => {
  await openDemo(page, 'scene=corner');
  // once, the hashchange event came after the call and set the hash's radius over it
  await page.evaluate(() => { location.hash = '#scene=corner&radius=0.3&bias=0.02'; return window.demo.setState({ radius: 0.7 }); });
  // the page writes its own hash back once the change is drawn: the event has come by then
  await expect.poll(() => page.evaluate(() => location.hash)).toContain('radius=0.7');
  await page.evaluate(() => new Promise((r) => setTimeout(r, 100)));
  const s = await page.evaluate(() => window.demo.getState());
  expect(s.radius).toBe(0.7);
  expect(s.bias).toBe(0.02);
  // a hand edit alone is applied as before
  await page.evaluate(() => { location.hash = '#scene=corner&radius=0.4'; });
  await expect.poll(() => page.evaluate(() => window.demo.getState().radius)).toBe(0.4);
});

/** The page's state and K (readAO), to compare with another page's. */
const stateAndK = (p: Page) => p.evaluate(async () => ({ s: window.demo.getState(), k: Array.from((await window.demo.readAO()).data) }));

test('a link opened in the same page shows what it shows in a new page: the fields it leaves out take their defaults, not their last values', async ({ page, context }) => {
  // the fields a link left out kept their last values: a split view stayed split under a
  // link without `compare`, and a radius, camera or method set before stayed
  const link = 'scene=corner&view=ao&samples=8';
  const fresh = await context.newPage();
  await openDemo(fresh, link);
  const want = await stateAndK(fresh);
  await openDemo(page, 'scene=corner&method=saao&compare=ssao&split=0.3&radius=0.3&bias=0.05&bilateral=0&cam=3,2,4,0,0.5,0&roll=10');
  await openDemo(page, link);
  const got = await stateAndK(page);
  expect(got.s).toEqual(want.s);
  expect(got.s.compare).toBe('');
  expect(maxAbsDiff(got.k, want.k)).toBeLessThan(1e-6);
  // the same with a scene change: the new scene's own radius and camera
  await openDemo(page, 'scene=city&method=saao&compare=ssao&radius=0.3&cam=3,2,4,0,0.5,0');
  await openDemo(page, link);
  expect(await page.evaluate(() => window.demo.getState())).toEqual(want.s);
  // a link to another scene with a camera and no roll is level: it kept the last link's roll
  const camLink = 'scene=city&view=ao&cam=9,7,11,0,0.5,0';
  await openDemo(fresh, camLink);
  const level = await stateAndK(fresh);
  expect(level.s.roll).toBe(0);
  await openDemo(page, 'scene=corner&view=ao&cam=3,2,4,0,0.5,0&roll=30');
  await openDemo(page, camLink);
  const taken = await stateAndK(page);
  expect(taken.s).toEqual(level.s);
  expect(maxAbsDiff(taken.k, level.k)).toBeLessThan(1e-6);
});

test('setState({ cam: null }) frames the scene, as a link without cam opens: the state, the link and K of a fresh page', async ({ page, context }) => {
  // the camera stayed where it was while the state and the link said null (framed elsewhere)
  const fresh = await context.newPage();
  const want: Record<string, { cam: unknown; k: number[] }> = {};
  for (const scene of ['corner', 'city']) {
    await openDemo(fresh, `scene=${scene}&view=ao`);
    want[scene] = await fresh.evaluate(async () => ({ cam: window.demo.getState().cam, k: Array.from((await window.demo.readAO()).data) }));
  }
  await openDemo(page, 'scene=corner&view=ao&cam=3,2,4,0,0.5,0&roll=15');
  for (const [partial, scene] of [[{ cam: null }, 'corner'], [{ scene: 'city', cam: null }, 'city']] as const) {
    await page.evaluate((p) => window.demo.setState({ ...p, cam: null }), partial);
    const got = await stateAndK(page);
    expect(got.s.cam, scene).toEqual(want[scene].cam);
    expect(got.s.roll, scene).toBe(0);
    expect(maxAbsDiff(got.k, want[scene].k), scene).toBeLessThan(1e-6);
    await expect.poll(() => page.evaluate(() => location.hash)).toContain(`scene=${scene}`);
    await page.evaluate(() => window.demo.setState({ cam: [3, 2, 4, 0, 0.5, 0], roll: 15 }));
  }
});

test('demo.THREE builds a scene of its own in demo.scene: drawn, occluded at a box\'s foot, and traced by the reference', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner&view=ao');
  const k = await page.evaluate(async () => {
    const d = window.demo, T = d.THREE;
    // the page's own three: its meshes are the classes the passes and the reference know
    d.scene.clear();
    const m = new T.MeshStandardMaterial({ color: 0x999999 });
    d.scene.add(new T.Mesh(new T.PlaneGeometry(10, 10).rotateX(-Math.PI / 2), m), new T.Mesh(new T.BoxGeometry(1, 1, 1).translate(0, 0.5, 0), m));
    d.camera.position.set(2.5, 2, 2.5);
    d.camera.lookAt(0, 0.3, 0);
    const ao = (await d.readAO()).data;
    return { rev: T.REVISION, ao: Array.from(ao) };
  });
  expect(Number(k.rev)).toBeGreaterThan(150);
  expect(k.ao.every(Number.isFinite)).toBe(true);
  expect(k.ao.filter((v) => v < 0.7).length).toBeGreaterThan(50);
  expect(k.ao.filter((v) => v > 0.98).length / k.ao.length).toBeGreaterThan(0.5);
  await page.evaluate(() => window.demo.setState({ method: 'reference' }));
  await referenceRays(page, 32);
  const ref = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  const mean = (a: number[]) => a.reduce((s, v) => s + v, 0) / a.length;
  expect(Math.abs(mean(ref) - mean(k.ao))).toBeLessThan(0.02);
  expect(errors).toEqual([]);
});

test('a camera moved directly to look at a larger scene orbits around what it looks at: its target there, and a drag keeps it in the middle of the view', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page, 'scene=corner');
  // a knot 200 units across over a ground 4000 wide, seen from some 1100 units away
  await drawnOnItsOwn(page, () => largeKnotScene(page));
  const s = await page.evaluate(() => window.demo.getState());
  const seen = 1000 * Math.hypot(0.4, 0.34, 1);
  // the target at the knot's centre, on the line of sight through it (the middle of the
  // line's stretch through the knot's box); it was 5 units in front of the camera, the
  // corner's target distance
  expect(Math.hypot(s.cam![3], s.cam![4] - 260, s.cam![5])).toBeLessThan(1e-6 * seen);
  // a drag turns the camera about it: the knot's centre stays in the middle of the view
  await page.addStyleTag({ content: '.lil-gui.lil-root { display: none !important; }' });
  await drag(page, [160, 90], [100, 70]);
  await page.evaluate(() => window.demo.ready);
  const after = await page.evaluate(() => window.demo.getState().cam!);
  expect(Math.hypot(after[0] - 400, after[1] - 600, after[2] - 1000)).toBeGreaterThan(50);
  const centre = await pixelOf(page, [0, 260, 0]);
  expect(centre).not.toBeNull();
  expect(Math.hypot(centre![0] - 160, centre![1] - 90)).toBeLessThan(2);
  expect(errors).toEqual([]);
});

test('a hash edited by hand, then demo.ready or a read right away: they wait for the hash\'s scene', async ({ page }) => {
  const depthOf = () => page.evaluate(async () => Array.from((await window.demo.readBuffer('depth')).data.filter((_, i) => i % 4 === 0)));
  await openDemo(page, 'scene=city&method=off');
  const city = await depthOf();
  await openDemo(page, 'scene=corner&method=off');
  // once, demo.ready (and every read after it) resolved on the scene before the edit,
  // whose hashchange event had not come yet: a link opened in the same page read the old scene
  const scene = await page.evaluate(async () => {
    location.hash = '#scene=city&method=off';
    const s = window.demo.getState().scene;
    await window.demo.ready;
    return s;
  });
  expect(scene).toBe('city');
  const after = await depthOf();
  expect(after.length).toBe(city.length);
  expect(maxAbsDiff(after, city)).toBeLessThan(1e-6 * Math.max(...city));
});

test('a hash edited by hand while the page is about to write its own: the edit is applied, not written over', async ({ page }) => {
  // the page writes the hash 150 ms after a change; a hand edit whose hashchange event came
  // after that was written over with the state before it, and lost (the model-framing
  // test read the last model in 1 run of 5). Here the event is held back from the page.
  await page.addInitScript(() => window.addEventListener('hashchange', (e) => e.stopImmediatePropagation()));
  await openDemo(page, 'scene=corner&method=off');
  const hash = await page.evaluate(async () => {
    void window.demo.setState({ radius: 0.7 });
    location.hash = '#scene=city&method=off';
    await new Promise((r) => setTimeout(r, 600));
    return location.hash;
  });
  expect(hash).toContain('scene=city');
  expect(await page.evaluate(() => window.demo.getState().scene)).toBe('city');
});

test('after a switch of G-buffer precision, back layer or method, a moved camera gives the K of a fresh load', async ({ page }) => {
  // the AO stages' targets and the back layer share their depth buffer (the geometry mask)
  // with the G-buffer or the depth copy: a switch that freed the owner left them the old
  // one, frozen at the last frame, so the masked stages shaded the old silhouettes (K off by
  // 0.40 after packed -> full at full-resolution AO, 0.35 after the back layer at half)
  const cam = [3.3, 2.6, 4.4, 0, 0.5, 0];
  const cases: [object, object][] = [
    [{ precision: 'packed' }, { precision: 'full' }],
    [{ backdepth: true }, { backdepth: false }],
    [{ backdepth: false }, { backdepth: true }],
    [{ method: 'off' }, { method: 'ssao' }],
  ];
  const readK = () => page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  for (const aoRes of ['full', 'half']) {
    for (const [from, to] of cases) {
      await page.goto('about:blank');
      await openDemo(page, `scene=corner&aores=${aoRes}`);
      await page.evaluate((s) => window.demo.setState(s), from);
      await readK();
      await page.evaluate((s) => window.demo.setState(s), to);
      await page.evaluate((c) => window.demo.setState({ cam: c as [number, number, number, number, number, number] }), cam);
      const switched = await readK();
      await page.goto('about:blank');
      await openDemo(page, `scene=corner&aores=${aoRes}&cam=${cam.join(',')}`);
      await page.evaluate((s) => window.demo.setState(s), to);
      const fresh = await readK();
      const worst = maxAbsDiff(switched, fresh);
      expect(worst, `${JSON.stringify(from)} -> ${JSON.stringify(to)}, AO at ${aoRes} resolution`).toBeLessThan(1e-6);
    }
  }
});
