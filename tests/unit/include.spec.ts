import { test, expect } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { resolveIncludes, unrollCalls } from '../../src/include';

test('includes are inlined once, three chunks are left alone', () => {
  const files = { 'a.glsl': '#include "common/x.glsl"\n#include "common/x.glsl"\n#include <common>\nmain', 'common/x.glsl': 'X' };
  expect(resolveIncludes('a.glsl', files)).toBe('X\n\n#include <common>\nmain');
});

test('a missing include or a cycle is an error naming the files', () => {
  expect(() => resolveIncludes('a', { a: '#include "b"' })).toThrow(/not found: b \(from a\)/);
  expect(() => resolveIncludes('a', { a: '#include "b"', b: '#include "a"' })).toThrow(/cycle: a -> b -> a/);
});

test('unrollCalls covers indices 0..n-1 once each, in order, with the blocks of common/unroll.glsl', () => {
  const glsl = readFileSync(resolve(import.meta.dirname, '../../shaders/common/unroll.glsl'), 'utf8');
  // each UNROLLn is two UNROLL(n/2) blocks, at B and B + n/2 (UNROLL1 is M(B))
  const defined = new Map([...glsl.matchAll(/^#define UNROLL(\d+)\(M, B\) (.*)$/gm)].map((m) => [Number(m[1]), m[2]]));
  expect(defined.get(1)).toBe('M(B)');
  for (let n = 2; n <= 64; n *= 2) expect(defined.get(n), `UNROLL${n}`).toBe(`UNROLL${n / 2}(M, B) UNROLL${n / 2}(M, (B) + ${n / 2})`);
  // expanding the blocks as the preprocessor would gives 0..n-1
  const expand = (code: string): number[] => [...code.matchAll(/UNROLL(\d+)\(M, (\d+)\)/g)].flatMap((m) => Array.from({ length: Number(m[1]) }, (_, i) => Number(m[2]) + i));
  for (let n = 0; n <= 127; n++) {
    const code = unrollCalls('M', n);
    expect(expand(code), `n = ${n}`).toEqual(Array.from({ length: n }, (_, i) => i));
    expect([...code.matchAll(/UNROLL/g)].length, `n = ${n}`).toBeLessThanOrEqual(7);
    // every block is one that unroll.glsl defines
    for (const m of code.matchAll(/UNROLL(\d+)/g)) expect(defined.has(Number(m[1])), code).toBe(true);
  }
  expect(unrollCalls('AO_TAP', 5)).toBe('UNROLL4(AO_TAP, 0) UNROLL1(AO_TAP, 4)');
  expect(() => unrollCalls('M', 128)).toThrow(/0\.\.127/);
  expect(() => unrollCalls('M', 2.5)).toThrow();
});
