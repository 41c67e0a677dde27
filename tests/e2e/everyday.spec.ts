import { test, expect } from '@playwright/test';
import { PNG } from 'pngjs';
import { readFileSync } from 'node:fs';
import { boxes, dracoGlb, glb } from './glb';
import { diffFraction, drag, hideWebGLExtension, largeKnotScene, openDemo, screenshot } from './helpers';

const MODEL = glb(...Object.values(boxes([[-2, -0.2, -2, 2, 0, 2], [-0.5, 0, -0.5, 0.5, 1, 0.5]])) as [number[], number[]]);

test('copy link: the link reproduces the same image in a new page', async ({ page, context }) => {
  await context.grantPermissions(['clipboard-read', 'clipboard-write']);
  await openDemo(page, 'scene=city&method=saao&view=ao&samples=6&radius=0.7&cam=6,5,8,0,0.5,0');
  await page.keyboard.press('KeyL');
  await expect(page.locator('#notes')).toContainText('link copied');
  const link = await page.evaluate(() => navigator.clipboard.readText());
  expect(link).toContain('samples=6');
  const first = await screenshot(page);
  const other = await context.newPage();
  await other.goto(link);
  await other.waitForFunction(() => window.demo !== undefined);
  await other.evaluate(() => window.demo.ready);
  expect(await other.evaluate(() => window.demo.getState())).toEqual(await page.evaluate(() => window.demo.getState()));
  expect(diffFraction(first, await screenshot(other))).toBeLessThan(0.005);
});

test('export: PNG of the view, PNG of the AO buffer, benchmark JSON', async ({ page }) => {
  await openDemo(page, 'scene=corner');
  const save = async (act: () => Promise<unknown>) => {
    const [d] = await Promise.all([page.waitForEvent('download'), act()]);
    return { name: d.suggestedFilename(), body: readFileSync((await d.path())!) };
  };
  const view = await save(() => page.keyboard.press('KeyP'));
  expect(view.name).toMatch(/^ssao-lit-.*\.png$/);
  const png = PNG.sync.read(view.body);
  expect([png.width, png.height]).toEqual([320, 180]);
  // a real picture, not a cleared buffer: many distinct grey levels
  expect(new Set(Array.from(png.data.filter((_, i) => i % 4 === 0))).size).toBeGreaterThan(20);
  const ao = PNG.sync.read((await save(() => page.keyboard.press('KeyO'))).body);
  expect([ao.width, ao.height]).toEqual([320, 180]);
  expect(Math.min(...Array.from(ao.data.filter((_, i) => i % 4 === 0)))).toBeLessThan(200);
  const bench = await save(() => page.locator('.lil-controller', { hasText: 'run benchmark' }).locator('button').click());
  const j = JSON.parse(bench.body.toString());
  expect(j.msPerFrame).toBeGreaterThan(0);
  expect(j.passes.length).toBeGreaterThan(2);
  expect(j.state.scene).toBe('corner');
});

test('your own model: the file button and a drop both load it; a broken file keeps the scene', async ({ page }) => {
  await openDemo(page, 'scene=corner');
  await page.locator('#file').setInputFiles({ name: 'boxes.glb', mimeType: 'model/gltf-binary', buffer: MODEL });
  await expect.poll(() => page.evaluate(() => window.demo.getState().model)).toMatch(/^blob:/);
  await page.evaluate(() => window.demo.ready);
  const ao = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  expect(ao.every(Number.isFinite)).toBe(true);
  expect(ao.filter((k) => k < 0.8).length).toBeGreaterThan(30);

  // a drop of a broken file: a message, and the model shown before stays
  await page.evaluate(() => {
    const dt = new DataTransfer();
    dt.items.add(new File([new Uint8Array([1, 2, 3, 4])], 'broken.glb'));
    window.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, cancelable: true }));
  });
  await expect(page.locator('#error')).toContainText('Could not load model');
  expect(await page.evaluate(() => window.demo.getState().model)).toMatch(/^blob:/);
  const again = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  expect(again.filter((k) => k < 0.8).length).toBeGreaterThan(30);
});

test('keyboard shortcuts: method, view, panel and help', async ({ page }) => {
  await openDemo(page, 'method=ssao&view=lit');
  await page.keyboard.press('KeyM');
  expect(await page.evaluate(() => window.demo.getState().method)).toBe('saao');
  await page.keyboard.press('KeyV');
  expect(await page.evaluate(() => window.demo.getState().view)).toBe('ao');
  await expect(page.locator('.lil-gui.lil-root')).toBeVisible();
  await page.keyboard.press('KeyG');
  await expect(page.locator('.lil-gui.lil-root')).toBeHidden();
  await page.keyboard.press('KeyH');
  await expect(page.locator('#help')).toBeHidden();
});

// The panel's GPU times: a row per pass of the frame (window.demo.passes()), its ms and
// a bar of its share, then their total. In one text field the list was cut off at the
// panel's edge after its second pass.
test('the panel shows GPU ms per pass, a row each with a bar of its share, and their total', async ({ page }) => {
  await openDemo(page, 'scene=corner');
  const rows = () => page.locator('.pass-times tr').evaluateAll((trs) => trs.map((tr) => [...tr.querySelectorAll('td')].map((td) => ({ text: td.textContent ?? '', bar: td.querySelector('div')?.getBoundingClientRect().width ?? null }))));
  const expectPasses = async (present: string[]) => {
    const passes = await page.evaluate(() => window.demo.passes());
    for (const p of present) expect(passes).toContain(p);
    await expect.poll(async () => (await rows()).map((r) => r[0].text).join(), { timeout: 10_000 }).toBe([...passes, 'total'].join());
    const r = await rows();
    const ms = r.slice(0, -1).map((x) => Number(x[1].text));
    for (const v of ms) expect(v).toBeGreaterThanOrEqual(0);
    // the total is their sum, to the rounding of the rows' two decimals
    expect(Math.abs(ms.reduce((a, b) => a + b, 0) - Number(r.at(-1)![1].text))).toBeLessThanOrEqual(0.005 * ms.length + 1e-9);
    // the bars are as long as the shares: the longest pass has the longest bar
    const bars = r.slice(0, -1).map((x) => x[2].bar!);
    expect(bars.indexOf(Math.max(...bars))).toBe(ms.indexOf(Math.max(...ms)));
    expect(Math.max(...bars)).toBeGreaterThan(10);
    return passes;
  };
  await expectPasses(['geometry', 'ssao', 'blur', 'lighting']);
  await page.evaluate(() => window.demo.setState({ method: 'off' }));
  expect(await expectPasses(['geometry', 'lighting'])).not.toContain('ssao');
  await page.evaluate(() => window.demo.setState({ method: 'saao' }));
  await expectPasses(['saao-x', 'saao-y', 'blur-h', 'blur-v']);
});

test('the panel says "timer unavailable" where EXT_disjoint_timer_query_webgl2 is missing', async ({ page }) => {
  await hideWebGLExtension(page, 'EXT_disjoint_timer_query_webgl2');
  await openDemo(page, 'scene=corner');
  await expect(page.locator('.pass-times')).toContainText('timer unavailable');
});

test('movement keys: W moves camera and target forward, at a speed that follows the view\'s scale (a scene 200 times larger too); released, the page idles', async ({ page }) => {
  await openDemo(page, 'scene=corner');
  type Cam = [number, number, number, number, number, number];
  const cam = async () => (await page.evaluate(() => window.demo.getState().cam)) as Cam;
  // W held for 0.6 s: how far camera and target moved, as a fraction of their distance
  const holdW = async () => {
    const c0 = await cam();
    const t0 = Date.now();
    await page.keyboard.down('KeyW');
    await page.waitForTimeout(600);
    await page.keyboard.up('KeyW');
    const held = (Date.now() - t0) / 1000;
    await page.evaluate(() => window.demo.ready);
    const c1 = await cam();
    const d = [0, 1, 2].map((i) => c1[i] - c0[i]), dt = [3, 4, 5].map((i) => c1[i] - c0[i]);
    const sight = [0, 1, 2].map((i) => c0[i + 3] - c0[i]);
    const len = (v: number[]) => Math.hypot(...v);
    return {
      held,
      moved: len(d) / len(sight),
      // along the line of sight, and the target with the camera
      cos: d.reduce((s, v, i) => s + v * sight[i], 0) / (len(d) * len(sight)),
      targetOff: len(d.map((v, i) => v - dt[i])) / len(sight),
    };
  };
  const small = await holdW();
  expect(small.cos).toBeGreaterThan(0.999);
  expect(small.targetOff).toBeLessThan(1e-6);
  // half the target distance a second at most, while held, and a frame's step at most 0.1 s
  // (the first frame's step reaches back to the last frame drawn): frames over 0.1 s move less
  expect(small.moved).toBeGreaterThan(0.02);
  expect(small.moved).toBeLessThan(0.5 * (small.held + 0.1) + 1e-3);
  // once the key is up nothing moves: no frame is drawn
  const frames = await page.evaluate(() => window.demo.frames);
  await page.waitForTimeout(500);
  expect(await page.evaluate(() => window.demo.frames)).toBe(frames);

  // a scene 200 times larger, built through window.demo, seen from 1100 units: the keys
  // move as far in proportion (at the corner's speed they moved 1/200 of that)
  await largeKnotScene(page);
  await page.evaluate(() => window.demo.ready);
  await expect.poll(async () => (await cam())[0]).toBe(400);
  const large = await holdW();
  expect(large.cos).toBeGreaterThan(0.999);
  const speed = (x: { moved: number; held: number }) => x.moved / x.held;
  expect(speed(large)).toBeGreaterThan(speed(small) / 4);
  expect(speed(large)).toBeLessThan(speed(small) * 4);
});

test('no EXT_color_buffer_float: a clear message', async ({ page }) => {
  await hideWebGLExtension(page, 'EXT_color_buffer_float');
  await page.goto('./');
  await expect(page.locator('#error')).toContainText('EXT_color_buffer_float');
});

test('split view: SSAO left of the divider, SAAO right, labelled; the divider drags', async ({ page }) => {
  const half = (img: { width: number; height: number; data: Uint8Array }, right: boolean) => {
    const w = img.width / 2, data = new Uint8Array(w * img.height * 4);
    for (let y = 0; y < img.height; y++) data.set(img.data.subarray((y * img.width + (right ? w : 0)) * 4, (y * img.width + (right ? w : 0) + w) * 4), y * w * 4);
    return { width: w, height: img.height, data };
  };
  await openDemo(page, 'scene=corner&view=ao&method=saao');
  const saao = await screenshot(page);
  await page.evaluate(() => window.demo.setState({ method: 'ssao' }));
  const ssao = await screenshot(page);
  await page.evaluate(() => window.demo.setState({ compare: 'saao', split: 0.5 }));
  await page.addStyleTag({ content: '#divider, .side { display: none !important; }' });
  const split = await screenshot(page);
  // a 1-pixel column at the divider may differ
  expect(diffFraction(half(split, false), half(ssao, false))).toBeLessThan(0.01);
  expect(diffFraction(half(split, true), half(saao, true))).toBeLessThan(0.01);
  expect(diffFraction(half(split, true), half(ssao, true))).toBeGreaterThan(0.005);

  await page.addStyleTag({ content: '#divider, .side { display: block !important; }' });
  await expect(page.locator('#label-left')).toContainText('ssao');
  await expect(page.locator('#label-right')).toContainText('saao');
  await expect(page.locator('#label-right')).toContainText('GPU ms');
  await drag(page, [160, 90], [80, 90]);
  await expect.poll(() => page.evaluate(() => window.demo.getState().split)).toBeCloseTo(0.25, 1);
  expect(await page.evaluate(() => location.hash)).toContain('compare=saao');
});

test('the wheel zooms out as far as a link can hold and back: the camera never leaves ±1e18 or becomes NaN', async ({ page }) => {
  await openDemo(page, 'scene=corner');
  // the panel covers the canvas's middle at this size
  await page.addStyleTag({ content: '.lil-gui.lil-root { display: none !important; }' });
  await page.mouse.move(160, 90);
  const cam = async () => (await page.evaluate(() => window.demo.getState().cam))!;
  const dist = (c: number[]) => Math.hypot(c[0] - c[3], c[1] - c[4], c[2] - c[5]);
  const start = dist(await cam());
  // once: a few dozen fast notches took the camera to Infinity, then NaN, for good
  for (let i = 0; i < 60; i++) await page.mouse.wheel(0, 5000);
  await page.evaluate(() => window.demo.ready);
  const far = await cam();
  expect(far.every((v) => Math.abs(v) <= 1e18)).toBe(true);
  expect(dist(far)).toBeGreaterThan(1e15);
  await expect.poll(() => page.evaluate(() => location.hash)).toContain(`cam=${far.map((v) => String(Number(v.toPrecision(12)))).join(',')}`);
  for (let i = 0; i < 60; i++) await page.mouse.wheel(0, -5000);
  await page.evaluate(() => window.demo.ready);
  const back = await cam();
  expect(back.every(Number.isFinite)).toBe(true);
  expect(dist(back)).toBeLessThan(10 * start);
});

test.describe('touch', () => {
  test.use({ hasTouch: true });

  test('the panel starts collapsed; one finger orbits, a pinch zooms, two fingers pan', async ({ page }) => {
    await openDemo(page, 'scene=corner');
    // collapsed, so the canvas under it takes the gestures; a tap on the title opens it
    await expect(page.locator('.lil-gui.lil-root')).toHaveClass(/lil-closed/);
    const box = (await page.locator('#canvas').boundingBox())!;
    const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
    const cdp = await page.context().newCDPSession(page);
    const touch = (type: 'touchStart' | 'touchMove' | 'touchEnd', points: [number, number][]) =>
      cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points.map(([x, y], id) => ({ x, y, id })) });
    /** Moves fingers from `a` to `b` in steps, one point list per finger. */
    const gesture = async (a: [number, number][], b: [number, number][]) => {
      await touch('touchStart', a);
      for (let t = 1; t <= 8; t++) await touch('touchMove', a.map(([x, y], i) => [x + (b[i][0] - x) * t / 8, y + (b[i][1] - y) * t / 8]));
      await touch('touchEnd', []);
      await page.evaluate(() => window.demo.ready);
    };
    const cam = async () => {
      const c = (await page.evaluate(() => window.demo.getState().cam))!;
      return { eye: c.slice(0, 3), target: c.slice(3), dist: Math.hypot(c[0] - c[3], c[1] - c[4], c[2] - c[5]) };
    };
    const before = await cam();

    await gesture([[cx - 40, cy]], [[cx + 40, cy]]);
    const orbited = await cam();
    expect(Math.hypot(...orbited.eye.map((v, i) => v - before.eye[i]))).toBeGreaterThan(0.1 * before.dist);
    orbited.target.forEach((v, i) => expect(v).toBeCloseTo(before.target[i], 6));
    expect(orbited.dist).toBeCloseTo(before.dist, 4);

    await gesture([[cx - 20, cy], [cx + 20, cy]], [[cx - 80, cy], [cx + 80, cy]]);
    const zoomed = await cam();
    expect(zoomed.dist).toBeLessThan(0.9 * orbited.dist);

    await gesture([[cx - 40, cy], [cx + 40, cy]], [[cx - 40, cy + 60], [cx + 40, cy + 60]]);
    const panned = await cam();
    expect(Math.hypot(...panned.target.map((v, i) => v - zoomed.target[i]))).toBeGreaterThan(0.02 * zoomed.dist);
    expect(panned.dist).toBeCloseTo(zoomed.dist, 2);

    // Chromium makes no click of a tap that comes right after a two-finger gesture (here
    // 100 ms after the pan's fingers lifted: touch and pointer events on the title, no
    // click, in about half the runs on Chromium 150); a user's next tap comes later
    await page.waitForTimeout(500);
    await page.locator('.lil-gui.lil-root > .lil-title').tap();
    await expect(page.locator('.lil-gui.lil-root')).not.toHaveClass(/lil-closed/);
  });
});

test('presets: from the URL and from the panel; a hand edit shows custom', async ({ page }) => {
  await openDemo(page, 'scene=corner&preset=seed');
  let s = await page.evaluate(() => window.demo.getState());
  expect([s.kernel, s.steps, s.bilateral, s.gather]).toEqual(['seed', 1, false, false]);
  const preset = page.locator('.lil-controller', { hasText: 'preset' }).locator('select');
  await expect(preset).toHaveValue('seed');
  const seedAO = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));

  await preset.selectOption('fast');
  await page.evaluate(() => window.demo.ready);
  s = await page.evaluate(() => window.demo.getState());
  expect([s.kernel, s.ssaoSamples, s.bilateral]).toEqual(['cosine', 16, true]);
  const fastAO = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  // a different estimator: the AO buffer changes visibly
  expect(fastAO.reduce((a, k, i) => a + Math.abs(k - seedAO[i]), 0) / fastAO.length).toBeGreaterThan(0.01);

  await page.evaluate(() => window.demo.setState({ ssaoSamples: 12 }));
  await expect(preset).toHaveValue('custom');
});

test('the built site works from a sub-path of any static host', async ({ page }) => {
  // serve dist/ under /some/deep/path/ only: every asset must be found relative to the page
  const dist = new URL('../../dist/', import.meta.url).pathname;
  await page.route('**/some/deep/path/**', (route) => {
    const rel = new URL(route.request().url()).pathname.replace('/some/deep/path/', '') || 'index.html';
    route.fulfill({ path: dist + rel }).catch(() => route.fulfill({ status: 404 }));
  });
  const packed = await dracoGlb(...Object.values(boxes([[-2, -0.2, -2, 2, 0, 2], [-0.5, 0, -0.5, 0.5, 1, 0.5]])) as [number[], number[]]);
  await page.route('**/some/deep/path/packed.glb', (route) => route.fulfill({ body: packed }));
  const missing: string[] = [];
  page.on('response', (r) => { if (r.status() >= 400) missing.push(r.url()); });
  await page.goto('/some/deep/path/#scene=corner');
  await page.waitForFunction(() => window.demo !== undefined);
  await page.evaluate(() => window.demo.ready);
  // and a Draco model, whose decoder is found next to the page too
  await page.evaluate(() => window.demo.setState({ model: 'packed.glb' }));
  expect(missing).toEqual([]);
  const requested = await page.evaluate(() => performance.getEntriesByType('resource').map((e) => new URL(e.name).pathname));
  expect(requested.filter((p) => !p.startsWith('/some/deep/path/'))).toEqual([]);
  expect(requested).toContain('/some/deep/path/draco/draco_decoder.wasm');
  const ao = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  expect(Math.min(...ao)).toBeLessThan(0.8);
});

test.describe('high-DPI', () => {
  test.use({ deviceScaleFactor: 2 });

  test('the canvas renders at the device pixel ratio, so it is sharp', async ({ page }) => {
    await openDemo(page, 'scene=corner');
    const size = await page.evaluate(() => {
      const c = document.querySelector('canvas')!;
      return [c.width, c.height, c.clientWidth, c.clientHeight];
    });
    expect(size).toEqual([640, 360, 320, 180]);
    const ao = await page.evaluate(async () => { const a = await window.demo.readAO(); return [a.width, a.height]; });
    expect(ao).toEqual([640, 360]);
  });
});
