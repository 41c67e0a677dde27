import { test, expect } from '@playwright/test';
import { spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');

/** Every number anywhere in a JSON value. */
function numbers(v: unknown): number[] {
  if (typeof v === 'number') return [v];
  if (Array.isArray(v)) return v.flatMap(numbers);
  if (v && typeof v === 'object') return Object.values(v).flatMap(numbers);
  return [];
}

// The quick benchmark end to end: its own build and preview server (on a free port,
// not the tests' 4173), Chromium, the reference in worker processes, the outputs.
test('the quick benchmark runs, its output is complete and finite, its reference converges', async () => {
  test.setTimeout(300_000);
  const out = mkdtempSync(join(tmpdir(), 'bench-'));
  try {
    const child = spawn('npx', ['tsx', 'bench/run.ts', '--quick', '--out', out, '--cache', join(out, 'cache')], { cwd: ROOT, stdio: ['ignore', 'pipe', 'pipe'] });
    let log = '';
    child.stdout.on('data', (d) => { log += d; });
    child.stderr.on('data', (d) => { log += d; });
    const code = await new Promise<number | null>((res) => child.on('close', (c) => res(c)));
    expect(code, log).toBe(0);

    const j = JSON.parse(readFileSync(join(out, 'latest.json'), 'utf8'));
    expect(j.checks).toEqual({ ok: true, failures: [] });
    expect(j.meta.quick).toBe(true);
    expect(j.meta.resolution).toEqual([160, 90]);
    expect(j.meta.chromium).toMatch(/^\d+\./);
    expect(j.meta.machine.cores).toBeGreaterThan(0);
    expect(j.views).toHaveLength(1);
    expect(j.configs.map((c: { id: string }) => c.id).sort()).toEqual(['off', 'saao-4', 'ssao-8']);
    expect(j.results).toHaveLength(j.configs.length * j.views.length);
    for (const r of j.results) {
      expect(r.msPerFrame).toBeGreaterThan(0);
      expect(r.msSamples).toHaveLength(j.meta.frames);
      for (const k of ['rmse', 'bias', 'rmseRaw', 'biasRaw']) expect(Number.isFinite(r[k]), `${r.config} ${k}`).toBe(true);
      expect(r.rmse).toBeGreaterThanOrEqual(0);
      expect(r.rmse).toBeLessThan(1);
      expect(r.nonFinite).toBe(0);
    }
    // the JSON writer turns NaN and Infinity into null: there must be none
    const nullPaths: string[] = [];
    const walk = (v: unknown, path: string) => {
      if (v === null) nullPaths.push(path);
      else if (Array.isArray(v)) v.forEach((x, i) => walk(x, `${path}[${i}]`));
      else if (typeof v === 'object') for (const [k, x] of Object.entries(v as object)) walk(x, `${path}.${k}`);
    };
    walk(j, '$');
    expect(nullPaths).toEqual([]);
    expect(numbers(j).every(Number.isFinite)).toBe(true);
    // the reference converges: two seeds agree better at 64 rays than at 16
    const v = j.views[0];
    expect(v.reference.noise['64']).toBeLessThan(v.reference.noise['16']);
    expect(v.validFraction).toBeGreaterThan(0.3);
    // off (K = 1) is (with real occlusion in the view) the least accurate; times are not compared here
    const by = (id: string) => j.results.find((r: { config: string }) => r.config === id);
    expect(by('off').rmse).toBeGreaterThan(by('ssao-8').rmse);
    // the speed phase: the default view and a half-sky view of it, every config timed, nothing drawn when idle
    const sp = j.speed;
    expect(sp.size).toEqual([240, 135]);
    expect(sp.views.map((x: { id: string }) => x.id)).toEqual(['corner/default', 'corner/half-sky']);
    expect(Math.abs(sp.views[1].skyFraction - 0.5)).toBeLessThan(0.05);
    expect(sp.views[0].skyFraction).toBeLessThan(0.2);
    expect(sp.rows).toHaveLength(sp.configs.length * sp.views.length);
    for (const r of sp.rows) expect(r.msPerFrame, `${r.view} ${r.config}`).toBeGreaterThan(0);
    // which code each row ran: unrolled wherever unroll is on (on corner at this size R covers
    // every pixel's taps), loops for 'unrolled taps off' only; a config timed after that
    // variant running loops would mean its key leaked into the next config (setState merges)
    for (const r of sp.rows.filter((q: { config: string }) => !q.config.startsWith('peer-') && q.config !== 'off')) {
      expect(r.unrolled, `${r.view} ${r.config}`).toBe(r.config !== 'ssao-8-no-unroll');
    }
    // the ratio targets timed again in pairs: AO off on the default view, half-sky against
    // full; then each before/after variant against the default on the default view
    const variants = ['no-adaptive', 'no-unroll', 'no-bounds', 'half', 'fp16n', 'fp32', 'back'];
    expect(sp.pairs.map((p: { a: { config: string; view: string }; b: { config: string; view: string } }) => `${p.a.config} ${p.a.view} / ${p.b.config} ${p.b.view}`))
      .toEqual(['ssao-8 corner/default / off corner/default', 'ssao-8 corner/half-sky / ssao-8 corner/default',
        ...variants.map((v) => `ssao-8-${v} corner/default / ssao-8 corner/default`)]);
    for (const p of sp.pairs) {
      expect(p.ratios).toHaveLength(2);
      for (const r of p.ratios) expect(r).toBeGreaterThan(0);
    }
    expect(sp.idle.onDemand).toBe(0);
    expect(sp.idle.continuous).toBeGreaterThan(0);
    const md = readFileSync(join(out, 'latest.md'), 'utf8');
    expect(md).toContain('| SSAO 8 |');
    expect(md).toContain('### Speed targets');
    expect(md).toContain('timed again as 2 pairs');
    expect(readFileSync(join(out, 'latest.svg'), 'utf8')).toMatch(/^<svg[\s\S]*<polyline[\s\S]*<\/svg>\n$/);
  } finally {
    rmSync(out, { recursive: true, force: true });
  }
});
