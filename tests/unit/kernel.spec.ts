import { test, expect } from '@playwright/test';
import { axisKernel, cosineKernel, hemisphereKernel, kernelScale, pairedTaps, rotationNoise, TILE_PLACES, unitSum } from '../../src/kernel';

const vecs = (a: Float32Array, k: number) => Array.from({ length: a.length / k }, (_, i) => Array.from(a.subarray(i * k, i * k + k)));

test('seed kernel: seeded, in the unit hemisphere, lengths within the seed scale lerp(0.1, 1, (i/n)^2)', () => {
  const n = 64;
  const a = hemisphereKernel(n, 3);
  expect(Array.from(hemisphereKernel(n, 3))).toEqual(Array.from(a));
  expect(Array.from(hemisphereKernel(n, 4))).not.toEqual(Array.from(a));
  vecs(a, 3).forEach(([x, y, z], i) => {
    expect(z).toBeGreaterThanOrEqual(0);
    expect(Math.hypot(x, y, z)).toBeLessThanOrEqual(kernelScale(i, n) + 1e-6);
  });
  expect(kernelScale(0, n)).toBeCloseTo(0.1, 6);
  expect(kernelScale(32, 64)).toBeCloseTo(0.1 + 0.9 * 0.25, 6);
  // the scale makes the second half of the kernel reach much further than the first
  const len = vecs(a, 3).map((v) => Math.hypot(...v));
  const mean = (xs: number[]) => xs.reduce((s, x) => s + x, 0) / xs.length;
  expect(mean(len.slice(32))).toBeGreaterThan(2 * mean(len.slice(0, 32)));
});

test('cosine kernel: in the hemisphere, directions cos-weighted (E[cos] = 2/3), lengths in [0.7, 1]', () => {
  const n = 64;
  const v = vecs(cosineKernel(n, 1), 3);
  const cos = v.map(([x, y, z]) => z / Math.hypot(x, y, z));
  for (const c of cos) expect(c).toBeGreaterThanOrEqual(0);
  expect(cos.reduce((s, c) => s + c, 0) / n).toBeCloseTo(2 / 3, 1);
  const len = v.map((p) => Math.hypot(...p)).sort((a, b) => a - b);
  for (const l of len) { expect(l).toBeLessThanOrEqual(1 + 1e-6); expect(l).toBeGreaterThanOrEqual(0.7); }
  expect(len[n - 1]).toBeGreaterThan(0.98);
  expect(len[0]).toBeLessThan(0.75);
});

test('axis kernels stay in the half-disc and alternate sides', () => {
  for (const cosine of [true, false]) {
    vecs(axisKernel(9, 2, cosine), 2).forEach(([t, z], i) => {
      expect(z).toBeGreaterThanOrEqual(0);
      expect(Math.hypot(t, z)).toBeLessThanOrEqual(1 + 1e-6);
      expect(Math.sign(t)).toBe(i % 2 === 0 ? 1 : -1);
    });
  }
});

test('axis kernel per tile place: each place its own elevation stratum, cos-weighted over the tile; the seed kernel the same everywhere', () => {
  for (const n of [1, 4]) {
    const pts = vecs(axisKernel(n, 3, true, TILE_PLACES), 2);
    expect(pts).toHaveLength(n * TILE_PLACES);
    pts.forEach(([t, z], j) => {
      expect(z).toBeGreaterThanOrEqual(0);
      expect(Math.hypot(t, z)).toBeLessThanOrEqual(1 + 1e-6);
      expect(Math.hypot(t, z)).toBeGreaterThanOrEqual(0.7 - 1e-6);
      expect(Math.sign(t)).toBe((j % n) % 2 === 0 ? 1 : -1);
    });
    // sin^2 of the elevation is uniform under K's cos weighting: the places of point 0
    // fill the strata of its pair's range, one each, so no image shares one elevation
    const pairs = Math.ceil(n / 2);
    const u = Array.from({ length: TILE_PLACES }, (_, k) => { const [t, z] = pts[k * n]; return z * z / (t * t + z * z); });
    const sub = u.map((x) => Math.floor((x * pairs % 1) * TILE_PLACES)).sort((a, b) => a - b);
    expect(sub).toEqual(Array.from({ length: TILE_PLACES }, (_, i) => i));
    if (n === 1) expect(u.reduce((s, x) => s + Math.sqrt(x), 0) / TILE_PLACES).toBeCloseTo(2 / 3, 2);
  }
  const seed = axisKernel(4, 3, false, TILE_PLACES);
  for (let k = 1; k < TILE_PLACES; k++) expect(Array.from(seed.subarray(8 * k, 8 * k + 8))).toEqual(Array.from(seed.subarray(0, 8)));
  expect(Array.from(axisKernel(4, 3, false))).toEqual(Array.from(seed.subarray(0, 8)));
});

test('rotation noise: 16 unit tangent-plane vectors, one per 1/16 of the circle', () => {
  const v = vecs(rotationNoise(5), 4);
  expect(v).toHaveLength(16);
  const bins = new Set<number>();
  for (const [x, y, z, w] of v) {
    expect(Math.hypot(x, y)).toBeCloseTo(1, 6);
    expect(z).toBe(0);
    expect(w).toBe(1);
    bins.add(Math.floor(((Math.atan2(y, x) + 2 * Math.PI) % (2 * Math.PI)) / (Math.PI / 8)));
  }
  expect(bins.size).toBe(16);
});

test('paired blur taps: a bilinear fetch per pair gives the taps\' weighted sum on any signal', () => {
  const gaussian = { centre: 0.227027, offsets: [-4, -3, -2, -1, 1, 2, 3, 4], weights: [0.016216, 0.054054, 0.1216216, 0.1945946, 0.1945946, 0.1216216, 0.054054, 0.016216] };
  const p = pairedTaps(gaussian);
  expect(p.offsets.length).toBe(4);
  expect(p.centre).toBe(gaussian.centre);
  // a bilinear fetch at x between texels floor(x) and floor(x) + 1
  const signal = (i: number) => Math.sin(1.7 * i) + 0.3 * i * i;
  const fetch = (x: number) => { const i = Math.floor(x), t = x - i; return signal(i) * (1 - t) + signal(i + 1) * t; };
  const direct = gaussian.offsets.reduce((s, o, i) => s + gaussian.weights[i] * signal(o), 0);
  const viaPairs = p.offsets.reduce((s, o, i) => s + p.weights[i] * fetch(o), 0);
  expect(Math.abs(viaPairs - direct)).toBeLessThan(1e-12);
  // the box's -2, -1 pair up, 1 stays single; taps two texels apart do not pair
  expect(pairedTaps({ centre: 1, offsets: [-2, -1, 1], weights: [1, 1, 1] })).toEqual({ centre: 1, offsets: [-1.5, 1], weights: [2, 1] });
  expect(pairedTaps({ centre: 1, offsets: [2, 4], weights: [1, 1] }).offsets).toEqual([2, 4]);
});

test('unit-sum blur kernel: float32 sums in the shader\'s order are exactly 1, the shape kept to 1e-6', () => {
  const gaussian = { centre: 0.227027, offsets: [-4, -3, -2, -1, 1, 2, 3, 4], weights: [0.016216, 0.054054, 0.1216216, 0.1945946, 0.1945946, 0.1216216, 0.054054, 0.016216] };
  const f32Sum = (k: { centre: number; weights: number[] }) => k.weights.reduce((a, w) => Math.fround(a + Math.fround(w)), Math.fround(k.centre));
  // the learnopengl weights as they are: not 1, which left K = 1 as 1 - 1e-4 after the fit
  expect(f32Sum(gaussian)).not.toBe(1);
  for (const k of [gaussian, pairedTaps(gaussian), { centre: 0.3, offsets: [1, 2], weights: [0.33, 0.33] }]) {
    const u = unitSum(k);
    expect(f32Sum(u)).toBe(1);
    expect(u.offsets).toEqual(k.offsets);
    const total = k.weights.reduce((a, w) => a + w, k.centre);
    expect(Math.abs(u.centre - k.centre / total)).toBeLessThan(1e-6);
    u.weights.forEach((w, i) => expect(Math.abs(w - k.weights[i] / total)).toBeLessThan(1e-6));
  }
});
