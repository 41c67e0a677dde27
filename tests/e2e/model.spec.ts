import { test, expect } from '@playwright/test';
import { boxes, glb } from './glb';
import { openDemo, watchErrors } from './helpers';

// a slab with a block standing on it, far from the origin and in its own units (x100)
const MODEL = boxes([[1000, 0, 1000, 1400, 20, 1400], [1150, 20, 1150, 1250, 120, 1250]]);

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

test('a model URL that fails shows a message and keeps the scene', async ({ page }) => {
  await page.route('**/missing.glb', (route) => route.fulfill({ status: 404, body: 'not found' }));
  await openDemo(page, 'scene=corner');
  await page.evaluate(() => window.demo.setState({ model: 'missing.glb' }));
  await expect(page.locator('#error')).toContainText('missing.glb');
  const s = await page.evaluate(() => window.demo.getState());
  expect(s.model).toBe('');
  expect(await page.evaluate(() => window.demo.scene.children.length)).toBeGreaterThan(1);
  const ao = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
  expect(Math.min(...ao)).toBeLessThan(0.8);
});
