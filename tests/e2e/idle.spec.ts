import { test, expect, type Page } from '@playwright/test';
import { openDemo } from './helpers';

/** Counts the page's WebGL draw calls in window.draws. */
async function countDraws(page: Page): Promise<void> {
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
}

const draws = (page: Page) => page.evaluate(() => (window as unknown as { draws: number }).draws);

// Render on demand: with nothing changing, the page issues no draw calls.
test('idle: zero draw calls over 5 seconds with nothing changing; a change draws again', async ({ page }) => {
  await countDraws(page);
  await openDemo(page, 'scene=corner');
  await page.waitForTimeout(500);
  const before = await draws(page);
  expect(before).toBeGreaterThan(0);
  await page.waitForTimeout(5000);
  expect(await draws(page)).toBe(before);
  await page.evaluate(() => window.demo.setState({ radius: 0.5 }));
  expect(await draws(page)).toBeGreaterThan(before);
});

// The error view measures its error once a second by drawing a frame: only while
// something changes (it drew 5 frames, 65 calls, in 5 s with its reference done). The
// split view against the depth buffer never had its reference run, and drew every frame
for (const split of [false, true]) {
  test(`idle: ${split ? 'the split view' : 'the error view'} draws nothing once the reference is done`, async ({ page }) => {
    await countDraws(page);
    await openDemo(page, `scene=corner&errorref=depth&${split ? 'compare=saao' : 'view=error'}`);
    // the panel says what the page is doing: drawing while the reference accumulates, then idle
    const panel = () => page.locator('.lil-gui input').evaluateAll((els) => els.map((e) => (e as HTMLInputElement).value).join('|'));
    await expect.poll(panel, { timeout: 5000 }).toContain('on demand (drawing)');
    await page.waitForFunction(() => window.demo.depthReference().done, null, { timeout: 60_000, polling: 200 });
    // the last measurement, of the reference's last frame, comes within a second
    await page.waitForTimeout(1500);
    const before = await draws(page);
    await page.waitForTimeout(4000);
    expect(await draws(page)).toBe(before);
    expect(await panel()).toContain('on demand (idle)');
    // the last error measured is shown: the panel's (the error view), the side's label (the split view)
    if (split) await expect(page.locator('#label-right')).toContainText('RMSE');
    else expect(await page.locator('.lil-gui input').evaluateAll((els) => els.map((e) => (e as HTMLInputElement).value).join())).toContain('RMSE');
  });
}

// The panel's row read "drawing" only when a frame had come since its last refresh (every
// 250 ms). Where animation frames come slower than that (a slow machine, a throttled tab;
// once in a CI run, for a few seconds), the page draws one per animation frame and
// lil-gui shows the row at the same animation frames, by which time the refreshes after
// the frame had set it to idle: it read idle while the page drew on
test('idle: the panel reads drawing for as long as the page draws, with animation frames slower than its refresh', async ({ page }) => {
  // animation frames 0.7 s apart
  await page.addInitScript(() => {
    const raf = window.requestAnimationFrame.bind(window);
    window.requestAnimationFrame = (cb) => window.setTimeout(() => raf(cb), 700);
  });
  await openDemo(page, 'scene=corner&errorref=depth&view=error');
  const read = () => page.evaluate(() => ({
    row: [...document.querySelectorAll('.lil-gui input')].map((e) => (e as HTMLInputElement).value).find((v) => v.startsWith('on demand')) ?? '',
    done: window.demo.depthReference().done,
  }));
  const rows: string[] = [];
  for (let i = 0; i < 20; i++) {
    const r = await read();
    if (i >= 5 && !r.done) rows.push(r.row);
    await page.waitForTimeout(200);
  }
  expect(rows.length).toBeGreaterThan(10);
  expect(rows.filter((r) => r !== 'on demand (drawing)')).toEqual([]);
  await page.waitForFunction(() => window.demo.depthReference().done, null, { timeout: 90_000, polling: 500 });
  await expect.poll(async () => (await read()).row, { timeout: 10_000 }).toBe('on demand (idle)');
});
