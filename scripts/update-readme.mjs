#!/usr/bin/env node
// Rewrites the generated sections of README.md: the benchmark summary (from
// bench/results/latest.md, written by `npm run bench`) and the stress report (from
// tests/e2e/__output__/stress.json, written by `npm test`, via scripts/stress-report.mjs).
//   node scripts/update-readme.mjs
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';

const root = new URL('..', import.meta.url).pathname;
let readme = readFileSync(root + 'README.md', 'utf8');

function replace(name, body) {
  const re = new RegExp(`(<!-- ${name}:start -->\\n)[\\s\\S]*?(<!-- ${name}:end -->)`);
  if (!re.test(readme)) throw new Error(`README.md has no ${name} markers`);
  readme = readme.replace(re, `$1${body.trim()}\n$2`);
}

/** The lines of a Markdown section, from its heading to the next heading of the same level. */
function section(md, heading) {
  const lines = md.split('\n');
  const start = lines.findIndex((l) => l === heading);
  if (start < 0) throw new Error(`no section ${heading}`);
  const level = heading.match(/^#+/)[0];
  const end = lines.findIndex((l, i) => i > start && l.startsWith(level + ' '));
  return lines.slice(start + 1, end < 0 ? undefined : end).join('\n').trim();
}

const bench = readFileSync(root + 'bench/results/latest.md', 'utf8');
const meta = bench.split('\n').filter((l) => /^- (date|machine|browser|resolution):/.test(l)).join('\n');
const floors = bench.split('\n').filter((l) => /^- (reference noise|depth-buffer reference)/.test(l)).join('\n');
// the speed section's own ### subsections become ####
const speedHeading = bench.split('\n').find((l) => l.startsWith('## Speed at '));
const speed = speedHeading ? ['', `#### ${speedHeading.slice(3)}`, '', section(bench, speedHeading).replace(/^### /gm, '##### ')] : [];
replace('bench', [meta, '', '#### Accuracy targets per view', '', section(bench, '## Accuracy targets per view'), '',
  '#### Mean over the 6 views', '', section(bench, '## Mean over 6 views'), '', '#### Floors', '', floors, '',
  '#### RMSE per view', '', section(bench, '## RMSE per view (K after blur)'), ...speed].join('\n'));

const stress = root + 'tests/e2e/__output__/stress.json';
if (existsSync(stress)) replace('stress', execFileSync('node', [root + 'scripts/stress-report.mjs', stress], { encoding: 'utf8' }));
writeFileSync(root + 'README.md', readme);
