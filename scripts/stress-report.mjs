#!/usr/bin/env node
// Turns tests/e2e/__output__/stress.json (written by tests/e2e/stress.spec.ts) into a
// Markdown table on stdout. The per-image range checks (non-finite or outside [0, 1])
// are folded into one row per method unless --all is given.
//   node scripts/stress-report.mjs [--all] [file]
import { readFileSync } from 'node:fs';

const args = process.argv.slice(2);
const all = args.includes('--all');
const file = args.find((a) => a !== '--all') ?? new URL('../tests/e2e/__output__/stress.json', import.meta.url).pathname;
const { rows, browser, viewport } = JSON.parse(readFileSync(file, 'utf8'));
const RANGE = 'non-finite or outside [0,1] (pixels)';
let shown = rows;
if (!all) {
  const folded = new Map();
  for (const r of rows.filter((r) => r.metric === RANGE)) {
    const f = folded.get(r.method) ?? { case: 'every image of every case', method: r.method, metric: RANGE, worst: 0, tolerance: r.tolerance, pass: true, n: 0 };
    f.worst = Math.max(f.worst, r.worst);
    f.pass &&= r.pass;
    f.n++;
    folded.set(r.method, f);
  }
  shown = [...[...folded.values()].map((f) => ({ ...f, case: `${f.case} (${f.n} images)` })), ...rows.filter((r) => r.metric !== RANGE)];
}
const esc = (s) => String(s).replace(/\|/g, '\\|');
console.log([
  `Stress suite (${browser}, ${viewport}): ${rows.filter((r) => r.pass).length} of ${rows.length} measurements within tolerance.`,
  '',
  '| case | method | measured | worst | tolerance | ok |',
  '|---|---|---|---|---|---|',
  ...shown.map((r) => `| ${esc(r.case)} | ${esc(r.method)} | ${esc(r.metric)} | ${r.worst} | ${esc(r.tolerance)} | ${r.pass ? 'yes' : '**no**'} |`),
].join('\n'));
