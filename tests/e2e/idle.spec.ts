import { test, expect } from '@playwright/test';
import { openDemo } from './helpers';

// Render on demand: with nothing changing, the page issues no draw calls.
test('idle: zero draw calls over 5 seconds with nothing changing; a change draws again', async ({ page }) => {
  await page.addInitScript(() => {
    const w = window as unknown as { draws: number };
    w.draws = 0;
    const proto = WebGL2RenderingContext.prototype;
    for (const name of ['drawArrays', 'drawElements', 'drawArraysInstanced', 'drawElementsInstanced', 'drawRangeElements'] as const) {
      const original = proto[name] as (...a: unknown[]) => void;
      (proto as unknown as Record<string, unknown>)[name] = function (this: WebGL2RenderingContext, ...args: unknown[]) {
        w.draws++;
        return original.apply(this, args);
      };
    }
  });
  await openDemo(page, 'scene=corner');
  await page.waitForTimeout(500);
  const before = await page.evaluate(() => (window as unknown as { draws: number }).draws);
  expect(before).toBeGreaterThan(0);
  await page.waitForTimeout(5000);
  expect(await page.evaluate(() => (window as unknown as { draws: number }).draws)).toBe(before);
  await page.evaluate(() => window.demo.setState({ radius: 0.5 }));
  expect(await page.evaluate(() => (window as unknown as { draws: number }).draws)).toBeGreaterThan(before);
});
