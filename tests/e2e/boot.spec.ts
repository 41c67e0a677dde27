import { test, expect } from '@playwright/test';
import { diffFraction, lumaStd, openDemo, screenshot, watchErrors, type Image } from './helpers';
import { SCENES } from '../../src/state';

test('boots with no console errors and draws the default scene with visible AO', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page);
  const ao = await page.evaluate(async () => { const a = await window.demo.readAO(); return Array.from(a.data); });
  // a newcomer's first frame: a clear share of the image is visibly occluded
  const occluded = ao.filter((k) => k < 0.8).length / ao.length;
  expect(occluded).toBeGreaterThan(0.03);
  expect(lumaStd(await screenshot(page))).toBeGreaterThan(10);
  expect(errors).toEqual([]);
});

test('every built-in scene draws from its own camera: K in [0, 1] with no NaN, some of it occluded (outside the stress scenes), a lit image', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page);
  for (const scene of SCENES) {
    await page.evaluate((id) => window.demo.setState({ scene: id }), scene);
    expect((await page.evaluate(() => window.demo.getState())).scene).toBe(scene);
    const ao = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
    expect(ao.every((k) => k >= 0 && k <= 1), scene).toBe(true);
    // the stress scenes are numerical cases (a far floor, a grazing floor), not all with visible AO
    if (!scene.startsWith('stress-')) expect(ao.filter((k) => k < 0.8).length / ao.length, scene).toBeGreaterThan(0.005);
    expect(lumaStd(await screenshot(page)), scene).toBeGreaterThan(5);
  }
  expect(errors).toEqual([]);
});

test('every view draws something non-trivial and the views differ', async ({ page }) => {
  await openDemo(page);
  const views = ['lit', 'ao', 'ao-raw', 'normal', 'depth', 'albedo'] as const;
  const shots: Record<string, Image> = {};
  for (const view of views) {
    await page.evaluate((v) => window.demo.setState({ view: v }), view);
    shots[view] = await screenshot(page);
    expect(lumaStd(shots[view]), view).toBeGreaterThan(3);
  }
  for (let i = 0; i < views.length; i++) {
    for (let j = i + 1; j < views.length; j++) {
      expect(diffFraction(shots[views[i]], shots[views[j]]), `${views[i]} vs ${views[j]}`).toBeGreaterThan(0.01);
    }
  }
});

test('the methods differ and off removes the AO', async ({ page }) => {
  await openDemo(page, 'view=ao');
  const read = () => page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  const ssao = await read();
  await page.evaluate(() => window.demo.setState({ method: 'saao' }));
  const saao = await read();
  await page.evaluate(() => window.demo.setState({ method: 'off' }));
  const off = await read();
  // same quantity, different estimators: close on average, but not the same image
  const differing = ssao.filter((k, i) => Math.abs(k - saao[i]) > 0.02).length / ssao.length;
  expect(differing).toBeGreaterThan(0.02);
  expect(Math.min(...off)).toBe(1);
});

test('no WebGL2: a clear message instead of a blank canvas', async ({ page }) => {
  await page.addInitScript(() => {
    const get = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (this: HTMLCanvasElement, type: string, ...rest: unknown[]) {
      return type === 'webgl2' ? null : (get as (...a: unknown[]) => unknown).call(this, type, ...rest);
    } as typeof get;
  });
  await page.goto('./');
  await expect(page.locator('#error')).toBeVisible();
  await expect(page.locator('#error')).toContainText('WebGL2');
});

test('a shader compile error names its stage in the page and the console', async ({ page }) => {
  const errors = watchErrors(page);
  await page.addInitScript(() => {
    const source = WebGL2RenderingContext.prototype.shaderSource;
    WebGL2RenderingContext.prototype.shaderSource = function (shader, src) {
      return source.call(this, shader, src.includes('// stage: blur') ? src.replace('void main()', 'void main() { syntax error; }\nvoid unused()') : src);
    };
  });
  await page.goto('./');
  await expect(page.locator('#error')).toContainText('stage "blur"');
  expect(errors.join('\n')).toContain('stage "blur"');
});
