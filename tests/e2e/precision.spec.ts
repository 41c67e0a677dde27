import { test, expect } from '@playwright/test';
import { meanAt, openDemo, pixelOf } from './helpers';

// fp16 against fp32 G-buffer targets where it matters: far geometry with a small radius
// (z / R of 166 and 830). Open floor must read K = 1; self-occlusion (acne) lowers it.
test('G-buffer precision and acne on far surfaces, per kernel and format', async ({ page }) => {
  const open: [number, number, number][] = [[2.6, 0, 0.6], [3.2, 0, -1], [2.6, 0, 2.6], [-1, 0, 3.2]];
  const r: Record<string, number> = {};
  await openDemo(page, 'scene=corner&method=ssao&fov=10&cam=62,30,52,0,0.5,0&radius=0.5');
  const pixels = await Promise.all(open.map((p) => pixelOf(page, p)));
  expect(pixels.every((p) => p !== null)).toBe(true);
  for (const [kernel, radius] of [['cosine', 0.5], ['cosine', 0.1], ['seed', 0.5], ['seed', 0.1]] as const) {
    for (const precision of ['packed', 'mixed', 'half', 'full'] as const) {
      await page.evaluate(([p, k, rad]) => window.demo.setState({ precision: p, kernel: k, radius: rad }), [precision, kernel, radius] as const);
      const ao = await page.evaluate(async () => { const a = await window.demo.readAO(); return { width: a.width, data: Array.from(a.data) }; });
      // occlusion 1 - K where there is nothing to occlude, worst of the four spots
      r[`${kernel} R=${radius} ${precision}`] = Math.max(...pixels.map((p) => 1 - meanAt(ao, p!, 1)));
    }
  }
  console.log('open-floor occlusion', JSON.stringify(r));
  // the default test (thickness, slope-scaled bias) has no acne with either kernel, in any format
  for (const [k, v] of Object.entries(r)) expect(v, k).toBeLessThan(0.01);
  // packed (RGBA8) and fp16 normals (mixed) do as well as fp32 (full); fp16 depth (half)
  // adds at most a little
  for (const k of ['cosine R=0.5', 'cosine R=0.1', 'seed R=0.5', 'seed R=0.1']) {
    expect(Math.abs(r[`${k} packed`] - r[`${k} full`]), k).toBeLessThan(0.005);
    expect(Math.abs(r[`${k} mixed`] - r[`${k} full`]), k).toBeLessThan(0.005);
    expect(r[`${k} half`] - r[`${k} mixed`], k).toBeLessThan(0.01);
  }
  // the seed's estimator (its kernel's short taps, and learnopengl's test with no slope
  // bias) lands a pixel or two away, on the plane's nearest-texel depth: acne at any precision
  await page.evaluate(() => window.demo.setState({ precision: 'packed', kernel: 'seed', occlusion: 'range', bias: 0.05, steps: 1, radius: 0.5 }));
  const seed = await page.evaluate(async () => { const a = await window.demo.readAO(); return { width: a.width, data: Array.from(a.data) }; });
  // (0.038 measured; the default above is 0)
  expect(Math.max(...pixels.map((p) => 1 - meanAt(seed, p!, 1)))).toBeGreaterThan(0.02);
});
