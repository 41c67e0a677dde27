import { test, expect } from '@playwright/test';
import { resolveIncludes } from '../../src/include';

test('includes are inlined once, three chunks are left alone', () => {
  const files = { 'a.glsl': '#include "common/x.glsl"\n#include "common/x.glsl"\n#include <common>\nmain', 'common/x.glsl': 'X' };
  expect(resolveIncludes('a.glsl', files)).toBe('X\n\n#include <common>\nmain');
});

test('a missing include or a cycle is an error naming the files', () => {
  expect(() => resolveIncludes('a', { a: '#include "b"' })).toThrow(/not found: b \(from a\)/);
  expect(() => resolveIncludes('a', { a: '#include "b"', b: '#include "a"' })).toThrow(/cycle: a -> b -> a/);
});
