// Loads every shaders/**/*.glsl as text (Vite) and resolves the project's includes.
import { resolveIncludes } from './include';

const raw = import.meta.glob('/shaders/**/*.glsl', { query: '?raw', import: 'default', eager: true }) as Record<string, string>;
const files: Record<string, string> = {};
for (const [path, src] of Object.entries(raw)) files[path.replace(/^\/shaders\//, '')] = src;

/** The GLSL of `shaders/<name>` with its includes inlined. */
export function shader(name: string): string {
  return resolveIncludes(name, files);
}
