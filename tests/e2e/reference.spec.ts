import { test, expect, type Page } from '@playwright/test';
import { meanAt, openDemo, pixelOf, referenceRays } from './helpers';

const readAO = (page: Page) => page.evaluate(async () => { const a = await window.demo.readAO(); return { width: a.width, height: a.height, data: Array.from(a.data) }; });

test('the reference method converges progressively without blocking the page', async ({ page }) => {
  await openDemo(page, 'scene=corner&method=reference&view=ao');
  await referenceRays(page, 8);
  // the page keeps answering while the reference runs
  const t0 = Date.now();
  await page.evaluate(() => window.demo.getState());
  expect(Date.now() - t0).toBeLessThan(2000);
  const ao = await readAO(page);
  expect(ao.data.every((k) => Number.isFinite(k) && k >= 0 && k <= 1)).toBe(true);
  const corner = (await pixelOf(page, [-1.95, 0.05, -1.95]))!;
  const open = (await pixelOf(page, [2.6, 0, 0.6]))!;
  // a floor-wall-wall corner: K near 1/4 for R much larger than the distance to the walls
  expect(meanAt(ao, corner)).toBeLessThan(0.5);
  expect(meanAt(ao, open)).toBe(1);
});

test('the error view measures SSAO and SAAO against the reference', async ({ page }) => {
  await openDemo(page, 'scene=corner&method=ssao&view=error');
  await referenceRays(page, 8);
  for (const method of ['ssao', 'saao', 'off'] as const) {
    await page.evaluate((m) => window.demo.setState({ method: m }), method);
    const e = await page.evaluate(() => window.demo.measureError());
    expect(e, method).not.toBeNull();
    expect(Number.isFinite(e!.rmse) && Number.isFinite(e!.bias)).toBe(true);
    if (method === 'off') {
      // no AO means K = 1 everywhere: the error is the reference's own occlusion, positive
      expect(e!.bias).toBeGreaterThan(0.01);
    } else {
      expect(e!.rmse, method).toBeLessThan(0.25);
    }
  }
  // a camera moved starts the reference over: no error until it has rays of the new view
  // (once, K of the new view was measured against the old view's image, samples 0)
  const e = await page.evaluate(() => {
    window.demo.camera.position.x += 1;
    window.demo.camera.lookAt(-0.6, 0.4, -0.4);
    return window.demo.measureError();
  });
  expect(e).toBeNull();
  await referenceRays(page, 8);
  expect(await page.evaluate(() => window.demo.measureError())).not.toBeNull();
});

test('the depth-buffer reference converges on the GPU, and the error view can use it', async ({ page }) => {
  await openDemo(page, 'scene=corner&method=reference-depth&view=ao');
  await expect.poll(() => page.evaluate(() => window.demo.depthReference().done), { timeout: 90_000 }).toBe(true);
  expect(await page.evaluate(() => window.demo.depthReference().samples)).toBe(256);
  const ao = await readAO(page);
  expect(ao.data.every((k) => Number.isFinite(k) && k >= 0 && k <= 1)).toBe(true);
  const corner = (await pixelOf(page, [-1.95, 0.05, -1.95]))!;
  const open = (await pixelOf(page, [2.6, 0, 0.6]))!;
  expect(meanAt(ao, corner)).toBeLessThan(0.5);
  expect(meanAt(ao, open)).toBeGreaterThan(0.97);
  await page.evaluate(() => window.demo.setState({ method: 'ssao', view: 'error', errorRef: 'depth' }));
  const e = await page.evaluate(() => window.demo.measureError());
  expect(e!.samples).toBe(256);
  expect(e!.rmse).toBeGreaterThan(0);
  expect(e!.rmse).toBeLessThan(0.2);
});

test('SAAO\'s error does not hinge on the kernel seed: each tile place has its own elevation', async ({ page }) => {
  // with one kernel for every pixel, SAAO 8 (one ray per axis) had one elevation per
  // image, drawn by the seed: against this reference its RMSE ran from 0.034 to 0.077
  // over seeds 1-6 here, the bias from -0.019 to +0.027 (0.034-0.039 and within 0.004 now)
  await openDemo(page, 'scene=corner&method=reference-depth&view=ao');
  await expect.poll(() => page.evaluate(() => window.demo.depthReference().done), { timeout: 90_000 }).toBe(true);
  const rmse: number[] = [];
  for (const seed of [1, 2, 3, 4, 5, 6]) {
    await page.evaluate((sd) => window.demo.setState({ method: 'saao', saaoSamples: 8, view: 'error', errorRef: 'depth', seed: sd }), seed);
    const e = (await page.evaluate(() => window.demo.measureError()))!;
    expect(Math.abs(e.bias), `seed ${seed}`).toBeLessThan(0.012);
    rmse.push(e.rmse);
  }
  expect(Math.max(...rmse) - Math.min(...rmse)).toBeLessThan(0.012);
  expect(Math.max(...rmse)).toBeLessThan(0.045);
});

// A sphere of 112,000 triangles (over WORKER_TRIANGLES) on corner's floor, made with the page's own three classes
async function addBigSphere(page: Page): Promise<void> {
  await page.evaluate(() => {
    const d = window.demo, mesh0 = d.scene.getObjectByProperty('isMesh', true) as any;
    const W = 400, H = 140, pos = new Float32Array((W + 1) * (H + 1) * 3);
    let k = 0;
    for (let j = 0; j <= H; j++) for (let i = 0; i <= W; i++) {
      const th = (j / H) * Math.PI, ph = (i / W) * 2 * Math.PI;
      pos[k++] = 0.5 + 0.4 * Math.sin(th) * Math.cos(ph); pos[k++] = 0.4 + 0.4 * Math.cos(th); pos[k++] = 0.5 + 0.4 * Math.sin(th) * Math.sin(ph);
    }
    const idx = new Uint32Array(W * H * 6);
    let q = 0;
    for (let j = 0; j < H; j++) for (let i = 0; i < W; i++) { const a = j * (W + 1) + i, b = a + W + 1; idx.set([a, b, a + 1, b, b + 1, a + 1], q); q += 6; }
    const BA = Object.getPrototypeOf(mesh0.geometry.getAttribute('position').constructor);
    const g = new mesh0.geometry.constructor();
    g.setAttribute('position', new BA(pos, 3));
    g.setIndex(new BA(idx, 1));
    g.computeVertexNormals();
    d.scene.add(new mesh0.constructor(g, mesh0.material));
  });
}

test('a large scene\'s BVH is built in a worker, with the same reference K as one built on the page', async ({ page, context }) => {
  // two BVH builds of 112,000 triangles and two references: about a minute alone on this
  // machine's SwiftShader, two in a fresh clone's full run (which once hit the default 120 s)
  test.setTimeout(360_000);
  const traced = async (p: Page) => {
    await p.setViewportSize({ width: 160, height: 90 });
    await openDemo(p, 'scene=corner&method=reference&view=ao');
    await addBigSphere(p);
    await expect.poll(() => p.evaluate(() => window.demo.reference().done), { timeout: 170_000 }).toBe(true);
    return {
      k: await p.evaluate(async () => Array.from((await window.demo.readAO()).data)),
      worker: await p.evaluate(() => performance.getEntriesByType('resource').some((e) => /generateMeshBVH\.worker/.test(e.name))),
    };
  };
  const inWorker = await traced(page);
  expect(inWorker.worker).toBe(true);
  // a page whose worker cannot load builds the same BVH itself, once the worker has failed
  const other = await context.newPage();
  const warnings: string[] = [];
  other.on('console', (m) => { if (m.type() === 'warning') warnings.push(m.text()); });
  await other.route(/generateMeshBVH\.worker/, (r) => r.abort());
  const onPage = await traced(other);
  expect(warnings.some((w) => /BVH worker failed/.test(w))).toBe(true);
  // the same triangles and BVH options: the same hits, so the same K
  expect(inWorker.k.length).toBe(160 * 90);
  expect(inWorker.k).toEqual(onPage.k);
  // and the sphere occludes the floor around it
  expect(inWorker.k.filter((k) => k < 0.9).length).toBeGreaterThan(500);
});
