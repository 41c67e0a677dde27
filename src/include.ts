// Resolves `#include "path"` lines in GLSL sources against a map of files.
// Pure, so the unit tests can check it; three's own `#include <chunk>` lines are left alone.

const INCLUDE = /^[ \t]*#include\s+"([^"]+)"[ \t]*$/gm;

/** Inlines every `#include "name"` (each file once per shader); throws on a missing file or a cycle. */
export function resolveIncludes(name: string, files: Record<string, string>): string {
  const done = new Set<string>();
  const expand = (file: string, stack: string[]): string => {
    const chain = [...stack, file];
    if (stack.includes(file)) throw new Error(`GLSL include cycle: ${chain.join(' -> ')}`);
    const src = files[file];
    if (src === undefined) throw new Error(`GLSL include not found: ${file}${stack.length ? ` (from ${stack[stack.length - 1]})` : ''}`);
    done.add(file);
    // a file already inlined is skipped, unless it is on the chain: that is a cycle
    return src.replace(INCLUDE, (_, inc: string) => (done.has(inc) && !chain.includes(inc) ? '' : expand(inc, chain)));
  };
  return expand(name, []);
}

/**
 * GLSL that expands to M(0) M(1) ... M(n - 1), for a function-like macro M taking a
 * constant index: n split into powers of two, each a block of common/unroll.glsl
 * (UNROLL1 ... UNROLL64), so n up to 127 needs at most seven blocks. '' for n = 0.
 */
export function unrollCalls(macro: string, n: number): string {
  if (!Number.isInteger(n) || n < 0 || n > 127) throw new Error(`unrollCalls: ${n} is not an integer in 0..127`);
  const blocks: string[] = [];
  let base = 0;
  for (let size = 64; size >= 1; size >>= 1) {
    if ((n & size) === 0) continue;
    blocks.push(`UNROLL${size}(${macro}, ${base})`);
    base += size;
  }
  return blocks.join(' ');
}
