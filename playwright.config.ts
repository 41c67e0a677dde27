import { defineConfig } from '@playwright/test';
import { existsSync } from 'node:fs';
import { chromium } from '@playwright/test';

/** A system Chromium (CHROMIUM_PATH, then Debian's /usr/bin/chromium), else Playwright's own. */
function findChromium(): string | undefined {
  for (const p of [process.env.CHROMIUM_PATH, '/usr/bin/chromium']) if (p && existsSync(p)) return p;
  let own = '';
  try { own = chromium.executablePath(); } catch { /* not installed */ }
  if (own && existsSync(own)) return undefined;
  throw new Error('No Chromium found. Install one (Debian: apt-get install -y chromium), or set CHROMIUM_PATH, or run npx playwright install chromium.');
}

const PORT = 4173;

export default defineConfig({
  testDir: 'tests',
  timeout: 120_000,
  expect: { timeout: 30_000 },
  fullyParallel: false,
  workers: 1,
  reporter: [['list']],
  use: {
    baseURL: `http://localhost:${PORT}/`,
    viewport: { width: 320, height: 180 },
    deviceScaleFactor: 1,
    launchOptions: {
      executablePath: findChromium(),
      args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
        '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
    },
  },
  projects: [
    { name: 'unit', testMatch: /unit\/.*\.spec\.ts/ },
    { name: 'e2e', testMatch: /e2e\/.*\.spec\.ts/ },
  ],
  // the tests run against the production build, so the shipped site is what is tested
  webServer: {
    command: `npm run build && npx vite preview --port ${PORT} --strictPort --bypass-lock`,
    url: `http://localhost:${PORT}/`,
    reuseExistingServer: !process.env.CI,
    timeout: 120_000,
  },
});
