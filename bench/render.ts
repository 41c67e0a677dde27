// Rewrites latest.md and latest.svg from a benchmark's latest.json (after a change to
// bench/report.ts, without running the benchmark again).
//   npx tsx bench/render.ts [bench/results/latest.json]
import { readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { markdown, svgChart, type BenchOutput } from './report';

const file = resolve(process.argv[2] ?? join(dirname(new URL(import.meta.url).pathname), 'results/latest.json'));
const o = JSON.parse(readFileSync(file, 'utf8')) as BenchOutput;
writeFileSync(join(dirname(file), 'latest.md'), markdown(o));
writeFileSync(join(dirname(file), 'latest.svg'), svgChart(o));
process.stdout.write(`rewrote ${join(dirname(file), 'latest.{md,svg}')}\n`);
