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
