// The Chromium the tests use, shared by the benchmark: the same discovery as
// playwright.config.ts (which stays untouched) and the same launch flags.
import { existsSync } from 'node:fs';
import { chromium } from '@playwright/test';

/** SwiftShader WebGL, no background traffic: as in playwright.config.ts. */
export const CHROMIUM_ARGS = ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'];

/** A system Chromium (CHROMIUM_PATH, then Debian's /usr/bin/chromium), else Playwright's own (undefined). */
export function findChromium(): string | undefined {
  for (const p of [process.env.CHROMIUM_PATH, '/usr/bin/chromium']) if (p && existsSync(p)) return p;
  let own = '';
  try { own = chromium.executablePath(); } catch { /* not installed */ }
  if (own && existsSync(own)) return undefined;
  throw new Error('No Chromium found. Install one (Debian: apt-get install -y chromium), or set CHROMIUM_PATH, or run npx playwright install chromium.');
}

export async function launchChromium() {
  return chromium.launch({ executablePath: findChromium(), args: CHROMIUM_ARGS });
}
