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
  /** The AO work: every pass but our geometry and lighting (or display) and the peers' scene render and output. */
  aoGpuMs: number;
  gpuMs: number;
}

const NOT_AO = new Set(['geometry', 'lighting', 'display', 'scene', 'output']);

/**
 * The configs in the order of one round: each block (the demo's configs, the peers')
 * rotated by the round within itself. Rotating the whole list put the same config, the
 * default, first after the switch back from the peers' tab in every round, and its row
 * read 4-28 % above variants doing its exact work (not seen with the peers left out).
 * Rotated within its block, a different config takes that place each round, so whatever
 * that place costs lands in one round of each and the median over rounds drops it.
 */
export function roundOrder<C>(configs: C[], round: number, block: (c: C) => string): C[] {
  const blocks = new Map<string, C[]>();
  for (const c of configs) {
    const k = block(c);
    if (!blocks.has(k)) blocks.set(k, []);
    blocks.get(k)!.push(c);
  }
  return [...blocks.values()].flatMap((b) => b.map((_, i) => b[(i + round) % b.length]));
}

/**
 * Times every config: one whole warm-up round first (shader compiles, caches), then
 * `frames` rounds, the order rotated each round (roundOrder) so that a slow spell of the
 * machine spreads over all configs. `frame` sets a config up (which draws a frame with
 * it: the config's own warm-up) and times one frame; `block` names the page a config
 * runs on. Keyed by config id.
 */
export async function timeInterleaved<C extends { id: string }>(configs: C[], frames: number, size: [number, number],
  frame: (c: C) => Promise<FrameTiming>, block: (c: C) => string = () => ''): Promise<Map<string, ConfigTiming>> {
  const raw = new Map<string, { ms: number[]; passes: Map<string, number[]> }>(configs.map((c) => [c.id, { ms: [], passes: new Map() }]));
  for (let round = -1; round < frames; round++) {
    for (const c of roundOrder(configs, Math.max(0, round), block)) {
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
