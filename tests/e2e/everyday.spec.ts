import { test, expect } from '@playwright/test';
import { PNG } from 'pngjs';
import { readFileSync } from 'node:fs';
import { boxes, glb } from './glb';
import { diffFraction, openDemo, screenshot } from './helpers';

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

test('no EXT_color_buffer_float: a clear message', async ({ page }) => {
  await page.addInitScript(() => {
    const get = WebGL2RenderingContext.prototype.getExtension as (this: WebGL2RenderingContext, name: string) => unknown;
    (WebGL2RenderingContext.prototype as unknown as { getExtension: unknown }).getExtension = function (this: WebGL2RenderingContext, name: string) {
      return name === 'EXT_color_buffer_float' ? null : get.call(this, name);
    };
  });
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
  await page.mouse.move(160, 90);
  await page.mouse.down();
  await page.mouse.move(80, 90, { steps: 4 });
  await page.mouse.up();
  await expect.poll(() => page.evaluate(() => window.demo.getState().split)).toBeCloseTo(0.25, 1);
  expect(await page.evaluate(() => location.hash)).toContain('compare=saao');
});
