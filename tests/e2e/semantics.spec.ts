import { test, expect, type Page } from '@playwright/test';
import { maxAbsDiff, meanAt, openDemo, pixelOf, screenshot } from './helpers';

const readAO = (page: Page) => page.evaluate(async () => { const a = await window.demo.readAO(); return { width: a.width, height: a.height, data: Array.from(a.data) }; });
const readRaw = (page: Page) => page.evaluate(async () => { const a = await window.demo.readBuffer('ao'); return { width: a.width, height: a.height, data: Array.from(a.data).filter((_, i) => i % 4 === 0) }; });

for (const method of ['ssao', 'saao'] as const) {
  test(`${method}: the inside corner is darker than the open floor`, async ({ page }) => {
    await openDemo(page, `scene=corner&method=${method}`);
    const ao = await readAO(page);
    const corner = await pixelOf(page, [-1.95, 0.05, -1.95]);
    const open = await pixelOf(page, [2.6, 0, 0.6]);
    expect(corner).not.toBeNull();
    expect(open).not.toBeNull();
    const kCorner = meanAt(ao, corner!), kOpen = meanAt(ao, open!);
    // the floor far from everything is open (K = 1); a wall-wall-floor corner keeps about a quarter of the sky
    expect(kOpen).toBeGreaterThan(0.95);
    expect(kCorner).toBeLessThan(0.7);
  });

  test(`${method}: AO grows with the radius`, async ({ page }) => {
    await openDemo(page, `scene=corner&method=${method}`);
    const occlusion: number[] = [];
    for (const radius of [0.2, 0.6, 1.5]) {
      await page.evaluate((r) => window.demo.setState({ radius: r }), radius);
      const ao = await readAO(page);
      occlusion.push(ao.data.reduce((s, k) => s + (1 - k), 0) / ao.data.length);
    }
    expect(occlusion[1]).toBeGreaterThan(occlusion[0] * 1.3);
    expect(occlusion[2]).toBeGreaterThan(occlusion[1] * 1.3);
  });

  test(`${method}: a thinner thickness counts fewer taps behind surfaces: K before blur rises or stays, pixel by pixel`, async ({ page }) => {
    await openDemo(page, `scene=city&method=${method}`);
    const thick = await readRaw(page);
    await page.evaluate(() => window.demo.setState({ thickness: 0.1 }));
    const thin = await readRaw(page);
    expect(await page.evaluate(() => location.hash)).toContain('thickness=0.1');
    const fell = thin.data.filter((k, i) => k < thick.data[i] - 1e-6).length;
    expect(fell).toBe(0);
    // the taps behind the blocks, which R thick would take as inside them
    const rose = thin.data.filter((k, i) => k > thick.data[i] + 0.2).length;
    expect(rose).toBeGreaterThan(50);
  });

  test(`${method}: the blur lowers local variance`, async ({ page }) => {
    await openDemo(page, `scene=bunny&method=${method}`);
    const blurred = await readAO(page);
    const raw = await readRaw(page);
    // mean squared difference between horizontal neighbours: the noise the blur removes
    const roughness = (img: { width: number; data: number[] }) => {
      let s = 0, n = 0;
      for (let i = 0; i + 1 < img.data.length; i++) if ((i + 1) % img.width) { s += (img.data[i + 1] - img.data[i]) ** 2; n++; }
      return s / n;
    };
    expect(roughness(raw)).toBeGreaterThan(3 * roughness(blurred));
  });
}

test('ssao: on a field of boxes two or three pixels wide, the blur keeps K near the depth-buffer reference', async ({ page }) => {
  // 4000 boxes 0.3 wide, 0.2 apart, seen from 13 units: a 4x4 window holds box tops, sides
  // and the floor between them, more surfaces than the box's line in the key can fit
  await openDemo(page, 'scene=corner&method=ssao');
  const rmse = await page.evaluate(async () => {
    const d = window.demo, T = d.THREE;
    d.scene.clear();
    const mat = new T.MeshStandardMaterial({ color: 0xcccccc });
    const floor = new T.Mesh(new T.PlaneGeometry(40, 40), mat);
    floor.rotation.x = -Math.PI / 2;
    d.scene.add(floor);
    const box = new T.BoxGeometry(0.3, 0.6, 0.3);
    for (let i = 0; i < 4000; i++) {
      const m = new T.Mesh(box, mat);
      m.position.set((i % 63) * 0.5 - 15, 0.3, Math.floor(i / 63) * 0.5 - 15);
      d.scene.add(m);
    }
    d.camera.position.set(0, 6, 12);
    d.camera.lookAt(0, 0, 0);
    // the error view against the depth-buffer reference: measureError once it is done
    await d.setState({ method: 'ssao', radius: 0.8, view: 'error', errorRef: 'depth' });
    while (!d.depthReference().done) await new Promise((r) => setTimeout(r, 200));
    return (await d.measureError())!.rmse;
  });
  // measured at 320x180: 0.167, against 0.216 with the line fit alone (the blur then
  // further from the reference than its unblurred K, 0.137)
  expect(rmse).toBeLessThan(0.18);
});

test('the noise tiles every 4 pixels, also after a resize to an odd size', async ({ page }) => {
  await openDemo(page, 'scene=bunny&method=ssao&view=ao-raw');
  for (const size of [{ width: 320, height: 180 }, { width: 257, height: 143 }]) {
    await page.setViewportSize(size);
    await page.evaluate(() => window.demo.ready);
    const raw = await readRaw(page);
    const blurred = await readAO(page);
    expect([raw.width, raw.height]).toEqual([size.width, size.height]);
    // the residual raw - blurred is the noise pattern; tiled at one texel per pixel it repeats
    // every 4 pixels, so it correlates best at a lag of 4 (a wrong noise scale moves the peak)
    const r = raw.data.map((k, i) => k - blurred.data[i]);
    const corr = (dx: number) => {
      let sab = 0, saa = 0, sbb = 0;
      for (let y = 0; y < raw.height; y++) for (let x = 0; x + dx < raw.width; x++) {
        const a = r[y * raw.width + x], b = r[y * raw.width + x + dx];
        sab += a * b; saa += a * a; sbb += b * b;
      }
      return sab / Math.sqrt(saa * sbb);
    };
    const lags = [1, 2, 3, 4, 5, 6, 7].map(corr);
    expect(lags[3]).toBeGreaterThan(0.2);
    for (const [i, c] of lags.entries()) if (i !== 3) expect(c, `lag ${i + 1}`).toBeLessThan(lags[3]);
  }
});

test('unrolled taps: the same K as the loop, and only where no pixel takes fewer taps', async ({ page }) => {
  await openDemo(page, 'scene=bunny');
  const base = { ssaoSamples: 32, saaoSamples: 8, steps: 0, aoRes: 'auto', adaptive: true, gather: true } as const;
  // R = 1 covers at least 8 AO pixels at the far side of the bunny's bounds (320x180, full
  // resolution): every pixel takes the full taps. Odd counts leave a last ray of fewer kernel points
  for (const st of [{ method: 'ssao', radius: 1 }, { method: 'ssao', radius: 1, ssaoSamples: 13, steps: 3 }, { method: 'ssao', radius: 1, ssaoSamples: 5, steps: 1 },
    { method: 'saao', radius: 1 }, { method: 'saao', radius: 1, gather: false }, { method: 'saao', radius: 1, aoRes: 'half', adaptive: false },
    { method: 'ssao', radius: 0.2, adaptive: false }] as const) {
    const label = JSON.stringify(st);
    await page.evaluate((s) => window.demo.setState(s), { ...base, ...st, unroll: false });
    const loop = { k: (await readAO(page)).data, raw: (await readRaw(page)).data, unrolled: await page.evaluate(() => window.demo.aoUnrolled()) };
    await page.evaluate((s) => window.demo.setState(s), { ...base, ...st, unroll: true });
    const k = (await readAO(page)).data, raw = (await readRaw(page)).data;
    expect(loop.unrolled, label).toBe(false);
    expect(await page.evaluate(() => window.demo.aoUnrolled()), label).toBe(true);
    expect(maxAbsDiff(raw, loop.raw), label).toBe(0);
    expect(maxAbsDiff(k, loop.k), label).toBe(0);
    // and the frame has occlusion (K is not 1 everywhere)
    expect(Math.min(...k), label).toBeLessThan(0.8);
  }
  // R = 0.2 covers fewer than 8 AO pixels at the far side: some pixels take fewer taps, which the loop skips
  await page.evaluate((s) => window.demo.setState(s), { ...base, method: 'ssao' as const, radius: 0.2, unroll: true });
  expect(await page.evaluate(() => window.demo.aoUnrolled())).toBe(false);
  await page.evaluate(() => window.demo.setState({ method: 'saao' }));
  expect(await page.evaluate(() => window.demo.aoUnrolled())).toBe(false);
});

test('adaptive taps: none where R projects under a pixel, fewer far away; the samples view shows it', async ({ page }) => {
  await openDemo(page, 'scene=city&method=ssao&view=samples');
  // pixels with all taps (red), fewer (blue to yellow) and none (black); the background is grey
  const shot = async () => {
    const { data: d } = await screenshot(page);
    const c = { all: 0, fewer: 0, none: 0 };
    for (let i = 0; i < d.length; i += 4) {
      if (d[i] < 30 && d[i + 1] < 30 && d[i + 2] < 30) c.none++;
      else if (d[i] > 200 && d[i + 1] < 60 && d[i + 2] < 60) c.all++;
      else if (Math.max(d[i], d[i + 1], d[i + 2]) - Math.min(d[i], d[i + 1], d[i + 2]) > 100) c.fewer++;
    }
    return c;
  };
  await page.evaluate(() => window.demo.setState({ view: 'samples' }));
  const close = await shot();
  expect(close.all).toBeGreaterThan(close.fewer);
  expect(close.none).toBe(0);
  await page.evaluate(() => window.demo.setState({ cam: [20, 15, 25, 0, 0, 0] }));
  const mid = await shot();
  expect(mid.fewer).toBeGreaterThan(mid.all);
  await page.evaluate(() => window.demo.setState({ cam: [90, 75, 110, 0, 0, 0] }));
  const far = await shot();
  expect(far.none).toBeGreaterThan(20);
  expect(far.all).toBe(0);
  // R far under a pixel everywhere: K = 1 with no taps taken
  await page.evaluate(() => window.demo.setState({ radius: 0.001, view: 'ao' }));
  const ao = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  expect(Math.min(...ao)).toBe(1);
});
