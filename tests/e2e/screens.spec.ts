import { test, expect } from '@playwright/test';
import { matchBaseline, openDemo, screenshot } from './helpers';

// Baselines in tests/e2e/baselines/ are made by this code (UPDATE_BASELINES=1) and checked by eye.
// SwiftShader is deterministic for a fixed seed, so at most 0.5% of pixels may differ.
const CASES = [
  ['ssao', 'lit'], ['ssao', 'ao'], ['ssao', 'ao-raw'], ['saao', 'lit'], ['saao', 'ao'], ['saao', 'ao-raw'],
  ['off', 'lit'], ['ssao', 'normal'], ['ssao', 'depth'], ['ssao', 'albedo'],
] as const;

for (const scene of ['bunny', 'city'] as const) {
  for (const [method, view] of CASES) {
    if (scene === 'city' && !['lit', 'ao'].includes(view)) continue;
    test(`baseline ${scene} ${method} ${view}`, async ({ page }) => {
      await openDemo(page, `scene=${scene}&method=${method}&view=${view}`);
      expect(matchBaseline(await screenshot(page), `${scene}-${method}-${view}`)).toBeLessThanOrEqual(0.005);
    });
  }
}
