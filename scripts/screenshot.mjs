// Writes docs/screenshot.png from the built demo: `npm run build && npx vite preview --port 4173`, then `node scripts/screenshot.mjs [hash]`.
import { chromium } from '@playwright/test';
import { existsSync } from 'node:fs';

const exe = [process.env.CHROMIUM_PATH, '/usr/bin/chromium'].find((p) => p && existsSync(p));
const browser = await chromium.launch({ executablePath: exe, args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'] });
const page = await browser.newPage({ viewport: { width: 1100, height: 620 } });
await page.goto('http://localhost:4173/#' + (process.argv[2] ?? ''));
await page.waitForFunction(() => window.demo);
await page.evaluate(() => window.demo.ready);
await page.waitForTimeout(500);
await page.screenshot({ path: 'docs/screenshot.png' });
await browser.close();
