// Interleaved frame timing, shared by the accuracy run's timing phase (run.ts) and the
// speed phase (speed.ts).
import type { Page } from '@playwright/test';
import { median } from './metrics';

/** What window.demo.bench(1) and window.peer.bench(1) return. */
export interface FrameTiming { msPerFrame: number; passes: { name: string; ms: number }[]; width: number; height: number }

/** One timed frame (bench(1)) of the peer's tab for a peer config, else of the demo's page. */
export function benchFrame(page: Page, peerPage: Page | null, peer: boolean): Promise<FrameTiming> {
  return peer && peerPage ? peerPage.evaluate(() => window.peer.bench(1)) : page.evaluate(() => window.demo.bench(1));
}

export interface ConfigTiming {
  /** Every timed frame, in order. */
  ms: number[];
  msPerFrame: number;
  msMin: number;
  /** Median GPU ms per pass. */
  passes: { name: string; ms: number }[];
  /** The AO work: every pass but our geometry and lighting and the peers' scene render and output. */
  aoGpuMs: number;
  gpuMs: number;
}

const NOT_AO = new Set(['geometry', 'lighting', 'scene', 'output']);

/**
 * Times every config: one whole warm-up round first (shader compiles, caches), then
 * `frames` rounds, the order rotated each round so that a slow spell of the machine
 * spreads over all configs. `frame` sets a config up (which draws a frame with it: the
 * config's own warm-up) and times one frame. Keyed by config id.
 */
export async function timeInterleaved<C extends { id: string }>(configs: C[], frames: number, size: [number, number],
  frame: (c: C) => Promise<FrameTiming>): Promise<Map<string, ConfigTiming>> {
  const raw = new Map<string, { ms: number[]; passes: Map<string, number[]> }>(configs.map((c) => [c.id, { ms: [], passes: new Map() }]));
  for (let round = -1; round < frames; round++) {
    for (let i = 0; i < configs.length; i++) {
      const c = configs[(i + Math.max(0, round)) % configs.length];
      const b = await frame(c);
      if (b.width !== size[0] || b.height !== size[1]) throw new Error(`${c.id} ran at ${b.width}x${b.height}, expected ${size[0]}x${size[1]}`);
      if (round < 0) continue;
      const t = raw.get(c.id)!;
      t.ms.push(b.msPerFrame);
      for (const p of b.passes) {
        if (!t.passes.has(p.name)) t.passes.set(p.name, []);
        t.passes.get(p.name)!.push(p.ms);
      }
    }
  }
  return new Map([...raw].map(([id, t]) => {
    const passes = [...t.passes].map(([name, ms]) => ({ name, ms: median(ms) }));
    return [id, {
      ms: t.ms, msPerFrame: median(t.ms), msMin: Math.min(...t.ms), passes,
      aoGpuMs: passes.filter((p) => !NOT_AO.has(p.name)).reduce((s, p) => s + p.ms, 0), gpuMs: passes.reduce((s, p) => s + p.ms, 0),
    }];
  }));
}
