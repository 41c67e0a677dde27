import { expect, type Page } from '@playwright/test';
import { PNG } from 'pngjs';
import pixelmatch from 'pixelmatch';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';

/** Console errors and warnings of the page, collected from the start. */
export function watchErrors(page: Page): string[] {
  const errors: string[] = [];
  // warnings too: three's deprecations and shader warnings are for the demo to fix
  page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
  return errors;
}

/** Opens the demo with a hash, waits for demo.ready and hides the overlays (panel, help). */
export async function openDemo(page: Page, hash = ''): Promise<void> {
  await page.goto('./#' + hash);
  await page.waitForFunction(() => window.demo !== undefined);
  await page.evaluate(() => window.demo.ready);
}

/** Hides a WebGL2 extension from the page's scripts (getExtension, getSupportedExtensions), as on a GPU without it. */
export async function hideWebGLExtension(page: Page, name: string): Promise<void> {
  await page.addInitScript((hidden) => {
    const get = WebGL2RenderingContext.prototype.getExtension;
    WebGL2RenderingContext.prototype.getExtension = function (this: WebGL2RenderingContext, n: string) {
      return n === hidden ? null : (get as (this: WebGL2RenderingContext, n: string) => unknown).call(this, n);
    } as typeof get;
    const list = WebGL2RenderingContext.prototype.getSupportedExtensions;
    WebGL2RenderingContext.prototype.getSupportedExtensions = function (this: WebGL2RenderingContext) {
      return (list.call(this) ?? []).filter((n) => n !== hidden);
    };
  }, name);
}

/** Runs `edit` and waits for the frame the demo then draws on its own, with no setState or read. */
export async function drawnOnItsOwn(page: Page, edit: () => Promise<unknown>): Promise<void> {
  const f0 = await page.evaluate(() => window.demo.frames);
  await edit();
  await expect.poll(() => page.evaluate(() => window.demo.frames)).toBeGreaterThan(f0);
}

/** Waits (up to a minute) until the ray-traced reference has at least `rays` rays per pixel. */
export async function referenceRays(page: Page, rays: number): Promise<void> {
  await expect.poll(() => page.evaluate(() => window.demo.reference().samples), { timeout: 60_000 }).toBeGreaterThanOrEqual(rays);
}

export async function hideOverlays(page: Page): Promise<void> {
  await page.addStyleTag({ content: '.lil-gui, .overlay { display: none !important; }' });
}

export interface Image { width: number; height: number; data: Uint8Array }

/** The canvas as the user sees it (overlays hidden), decoded. */
export async function screenshot(page: Page): Promise<Image> {
  await hideOverlays(page);
  const png = PNG.sync.read(await page.locator('#canvas').screenshot());
  return { width: png.width, height: png.height, data: new Uint8Array(png.data) };
}

/** Fraction of pixels that differ (pixelmatch, colour threshold 0.1). */
export function diffFraction(a: Image, b: Image): number {
  expect([a.width, a.height]).toEqual([b.width, b.height]);
  return pixelmatch(a.data, b.data, undefined, a.width, a.height, { threshold: 0.1 }) / (a.width * a.height);
}

/** Standard deviation of the luminance: 0 for a constant image. */
export function lumaStd(img: Image): number {
  let s = 0, s2 = 0;
  const n = img.width * img.height;
  for (let i = 0; i < n; i++) {
    const l = 0.299 * img.data[i * 4] + 0.587 * img.data[i * 4 + 1] + 0.114 * img.data[i * 4 + 2];
    s += l; s2 += l * l;
  }
  return Math.sqrt(Math.max(0, s2 / n - (s / n) ** 2));
}

const BASELINES = join(dirname(new URL(import.meta.url).pathname), 'baselines');

/**
 * Compares with the committed baseline `name`.png; UPDATE_BASELINES=1 writes it instead
 * (baselines are made by the code under test and checked by eye once).
 */
export function matchBaseline(img: Image, name: string): number {
  const file = join(BASELINES, `${name}.png`);
  if (process.env.UPDATE_BASELINES || !existsSync(file)) {
    if (!process.env.UPDATE_BASELINES) throw new Error(`missing baseline ${file}: run with UPDATE_BASELINES=1 and check it by eye`);
    mkdirSync(BASELINES, { recursive: true });
    const png = new PNG({ width: img.width, height: img.height });
    png.data = Buffer.from(img.data);
    writeFileSync(file, PNG.sync.write(png));
    return 0;
  }
  const ref = PNG.sync.read(readFileSync(file));
  return diffFraction(img, { width: ref.width, height: ref.height, data: new Uint8Array(ref.data) });
}

/**
 * A scene of its own through window.demo, 200 times the corner's size: a torus knot 200
 * across, its centre at (0, 260, 0), over a ground 4000 wide, and the camera moved
 * directly to (400, 600, 1000), looking at the knot's centre, some 1100 units away.
 */
export function largeKnotScene(page: Page): Promise<void> {
  return page.evaluate(() => {
    const d = window.demo, T = d.THREE;
    d.scene.clear();
    const m = new T.MeshStandardMaterial({ color: 0xcccccc });
    const knot = new T.Mesh(new T.TorusKnotGeometry(200, 50, 128, 16), m);
    knot.geometry.center();
    knot.position.set(0, 260, 0);
    d.scene.add(new T.Mesh(new T.PlaneGeometry(4000, 4000).rotateX(-Math.PI / 2), m), knot);
    d.camera.position.set(400, 600, 1000);
    d.camera.lookAt(0, 260, 0);
  });
}

/**
 * 25 small double-sided leaves floating over an 8-wide ground, each turned its own way
 * (some seen edge-on), with the camera on them and R 0.3: thin sheets over a surface.
 */
export function leavesScene(page: Page): Promise<void> {
  return page.evaluate(async () => {
    const d = window.demo, T = d.THREE;
    d.scene.clear();
    d.scene.add(new T.Mesh(new T.PlaneGeometry(8, 8).rotateX(-Math.PI / 2), new T.MeshStandardMaterial({ color: 0xcccccc })));
    const two = new T.MeshStandardMaterial({ side: T.DoubleSide });
    for (let i = 0; i < 25; i++) {
      const leaf = new T.Mesh(new T.PlaneGeometry(0.6, 0.3), two);
      leaf.position.set(Math.sin(i * 1.7) * 1.2, 0.2 + (i % 5) * 0.2, Math.cos(i * 2.3) * 1.2);
      leaf.rotation.set(i * 0.7, i * 1.3, i * 0.4);
      d.scene.add(leaf);
    }
    await d.setState({ cam: [2, 2, 3, 0, 0.5, 0], radius: 0.3, fov: 50 });
  });
}

/** A left-button drag from one page pixel to another, in 4 moves. */
export async function drag(page: Page, [x0, y0]: [number, number], [x1, y1]: [number, number]): Promise<void> {
  await page.mouse.move(x0, y0);
  await page.mouse.down();
  await page.mouse.move(x1, y1, { steps: 4 });
  await page.mouse.up();
}

/** Pixel of a world point in the current camera (row 0 at the top), or null off screen. */
export async function pixelOf(page: Page, p: [number, number, number]): Promise<[number, number] | null> {
  return page.evaluate(([x, y, z]) => {
    const v = window.demo.camera.position.clone().set(x, y, z).project(window.demo.camera);
    const { width, height } = document.getElementById('canvas') as HTMLCanvasElement;
    const px = Math.floor((v.x * 0.5 + 0.5) * width), py = Math.floor((0.5 - v.y * 0.5) * height);
    return px >= 0 && py >= 0 && px < width && py < height && v.z < 1 ? [px, py] as [number, number] : null;
  }, p);
}

/** Mean of K over a (2r+1)^2 window of a readAO image. */
export function meanAt(ao: { width: number; data: Float32Array | number[] }, [x, y]: [number, number], r = 2): number {
  let s = 0, n = 0;
  for (let j = -r; j <= r; j++) for (let i = -r; i <= r; i++) { s += ao.data[(y + j) * ao.width + x + i]; n++; }
  return s / n;
}

/** The largest |a[i] − b[i]| over two images of K or depth of one size; Infinity if a value of `a` is not finite (a NaN would compare as no difference). */
export function maxAbsDiff(a: ArrayLike<number>, b: ArrayLike<number>): number {
  expect(a.length).toBe(b.length);
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Number.isFinite(a[i]) ? Math.abs(a[i] - b[i]) : Infinity);
  return m;
}
