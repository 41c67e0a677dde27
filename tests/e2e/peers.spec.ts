import { test, expect, type Page } from '@playwright/test';
import { maxAbsDiff, watchErrors } from './helpers';

/** The benchmark's peers page (peers.html), loaded afresh with `hash`. */
async function openPeers(page: Page, hash: string): Promise<void> {
  await page.goto('about:blank');
  await page.goto('./peers.html#' + hash);
  await page.waitForFunction(() => window.peer !== undefined);
  await page.evaluate(() => window.peer.ready);
}

const readK = (page: Page) => page.evaluate(async () => { const k = await window.peer.readAO(); return { width: k.width, height: k.height, data: Array.from(k.data) }; });

test('the peers page follows a window resize: K at the new size, as a page opened at that size has it', async ({ page }) => {
  const errors = watchErrors(page);
  for (const peer of ['ssao16', 'n8ao8half']) {
    await page.setViewportSize({ width: 320, height: 180 });
    await openPeers(page, `scene=corner&peer=${peer}`);
    await readK(page);
    // once, its canvas, K's targets and the peer's passes kept the size the page opened at
    await page.setViewportSize({ width: 200, height: 240 });
    await expect.poll(() => page.evaluate(() => window.peer.camera.aspect)).toBeCloseTo(200 / 240, 6);
    const resized = await readK(page);
    await openPeers(page, `scene=corner&peer=${peer}`);
    const fresh = await readK(page);
    expect([resized.width, resized.height], peer).toEqual([200, 240]);
    expect(resized.data.every(Number.isFinite), peer).toBe(true);
    expect(resized.data.filter((k) => k < 0.9).length, `${peer}: occluded pixels`).toBeGreaterThan(500);
    const worst = maxAbsDiff(resized.data, fresh.data);
    expect(worst, peer).toBeLessThan(1e-6);
  }
  expect(errors).toEqual([]);
});
