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
