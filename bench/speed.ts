// The speed phase of the benchmark: frame times at a large size (1280x720 by default)
// on each scene's default camera and on a half-sky view of it, every config interleaved
// in the same browser, the peers in a second tab; the error of every config at that size
// on the default cameras (a ray-traced reference at that size); and the idle draw count.
import type { Browser, Page } from '@playwright/test';
import type { DemoState, SceneId } from '../src/state';
import { buildScene } from '../src/scenes';
import { absoluteParams, PEERS, type GridPoint, type PeerId } from '../src/peers/peers';
import type { CameraSpec } from './jobs';
import { errorStats, validMask } from './metrics';
import { peerReadAO, readAO, readBuffer } from './page';
import { benchFrame, timeInterleaved } from './timing';
import { saaoComparisons } from './report';

export interface SpeedConfig { id: string; label: string; state?: Partial<DemoState>; peer?: PeerId; point?: GridPoint }

export interface SpeedView {
  id: string;
  scene: SceneId;
  /** The default view this one is the half-sky variant of ('' for a default view). */
  fullView: string;
  cam: number[];
  /** Fraction of pixels with no geometry. */
  skyFraction: number;
}

export interface SpeedRow {
  view: string; config: string; msPerFrame: number; msMin: number; aoGpuMs: number; gpuMs: number; passes: { name: string; ms: number }[];
  /** RMSE against the reference at this size (default cameras only; not for off). */
  rmse?: number;
  /** The demo's configs: whether its AO stage ran straight-line code (window.demo.aoUnrolled). */
  unrolled?: boolean;
}

/**
 * A ratio target's two frames (config and view each), timed alternately in the same
 * page: one ratio a / b per pair, the order swapped every pair. A slow spell of the
 * machine then falls on both frames of a pair, where the interleaved rows (seconds
 * apart) each catch it on their own.
 */
export interface SpeedPair {
  a: { config: string; view: string };
  b: { config: string; view: string };
  /** a's frame ms / b's, one per pair, in order. */
  ratios: number[];
}

/** The error at the speed size: a ray-traced reference of a view at that size (cached on disk). */
export interface SpeedAccuracy {
  rays: number;
  reference: (scene: SceneId, spec: CameraSpec, radius: number) => Promise<{ k: Float32Array; depth: Float32Array }>;
}

export interface SpeedResult {
  size: [number, number];
  frames: number;
  configs: { id: string; label: string; peer: boolean }[];
  views: SpeedView[];
  /** Scenes with no half-sky view and why. */
  notes: string[];
  rows: SpeedRow[];
  /** Frames drawn in `seconds` with nothing changing: render on demand, and the continuous mode for comparison. */
  idle: { seconds: number; onDemand: number; onDemandDraws: number; continuous: number; continuousDraws: number };
  /** Rays per pixel of the references at this size (0: no errors measured at this size). */
  referenceRays: number;
  /** The ratio targets measured in pairs (pairedRatios). */
  pairs: SpeedPair[];
}

type Cam = [number, number, number, number, number, number];

const skyFraction = (page: Page) => page.evaluate(async () => {
  const b = await window.demo.readBuffer('depth');
  let n = 0;
  for (let i = 0; i < b.width * b.height; i++) if (!(b.data[i * 4] > 0)) n++;
  return n / (b.width * b.height);
});

/**
 * The camera `cam` with its target moved up or down by h times its distance (the camera
 * stays where it is), h found by bisection so that the sky fraction is near `goal`;
 * null when no h in [-3, 3] comes within `tol` (a closed room has no half-sky view).
 */
async function tiltTo(page: Page, cam: Cam, goal: number, tol: number): Promise<{ cam: Cam; sky: number } | null> {
  const dist = Math.hypot(cam[0] - cam[3], cam[1] - cam[4], cam[2] - cam[5]);
  const at = async (h: number) => {
    const c: Cam = [cam[0], cam[1], cam[2], cam[3], cam[4] + h * dist, cam[5]];
    await page.evaluate((x) => window.demo.setState({ cam: x }), c);
    return { cam: c, sky: await skyFraction(page) };
  };
  // more sky as the target rises
  let lo = -3, hi = 3;
  let best = await at(0);
  for (let i = 0; i < 14 && Math.abs(best.sky - goal) > tol; i++) {
    const mid = (lo + hi) / 2;
    const r = await at(mid);
    if (Math.abs(r.sky - goal) < Math.abs(best.sky - goal)) best = r;
    if (r.sky < goal) lo = mid; else hi = mid;
  }
  return Math.abs(best.sky - goal) <= tol ? best : null;
}

/**
 * The demo's frames that the ratio targets compare, per full view: the default (the
 * first config) against AO off, and each SAAO comparison (saaoComparisons); per
 * half-sky view, the default there against the default on its full view. Then the
 * before/after rows: each variant of the default (id `default-…`) against the default,
 * per full view, since a row's median of a few interleaved frames carried about 10 % of
 * noise, as much as the effects it shows.
 */
function ratioPairs(configs: SpeedConfig[], views: SpeedView[]): Omit<SpeedPair, 'ratios'>[] {
  const ids = configs.filter((c) => !c.peer).map((c) => c.id);
  const def = configs[0].id;
  const pair = (a: string, b: string, view: string) => ({ a: { config: a, view }, b: { config: b, view } });
  const targets = views.flatMap((v) => (v.fullView
    ? [{ a: { config: def, view: v.id }, b: { config: def, view: v.fullView } }]
    : [
      ...(ids.includes('off') ? [pair(def, 'off', v.id)] : []),
      ...saaoComparisons(ids).map(([a, b]) => pair(a, b, v.id)),
    ]));
  const variants = ids.filter((id) => id.startsWith(`${def}-`));
  return [...targets, ...views.filter((v) => !v.fullView).flatMap((v) => variants.map((id) => pair(id, def, v.id)))];
}

/** Times each pair `rounds` times (SpeedPair), after one untimed pair. */
async function pairedRatios(page: Page, configs: SpeedConfig[], views: SpeedView[], pairs: Omit<SpeedPair, 'ratios'>[], rounds: number): Promise<SpeedPair[]> {
  const frame = async (x: { config: string; view: string }) => {
    const c = configs.find((k) => k.id === x.config)!;
    const v = views.find((k) => k.id === x.view)!;
    // draws a frame with this config and view: the warm-up
    await page.evaluate((s) => window.demo.setState(s), { ...c.state, scene: v.scene, cam: v.cam as Cam });
    return (await benchFrame(page, null, false)).msPerFrame;
  };
  const out: SpeedPair[] = [];
  for (const p of pairs) {
    const ratios: number[] = [];
    for (let i = -1; i < rounds; i++) {
      const swap = i % 2 !== 0;
      const first = await frame(swap ? p.b : p.a);
      const second = await frame(swap ? p.a : p.b);
      if (i >= 0) ratios.push(swap ? second / first : first / second);
    }
    out.push({ ...p, ratios });
  }
  return out;
}

export async function runSpeed(browser: Browser, url: string, size: [number, number], frames: number, scenes: SceneId[], configs: SpeedConfig[],
  accuracy: SpeedAccuracy | null, log: (m: string) => void, pairRounds = 0): Promise<SpeedResult> {
  const [W, H] = size;
  const page = await browser.newPage({ viewport: { width: W, height: H }, deviceScaleFactor: 1 });
  const peers = configs.filter((c) => c.peer);
  const ppage = peers.length ? await browser.newPage({ viewport: { width: W, height: H }, deviceScaleFactor: 1 }) : null;
  try {
    await page.goto(url);
    await page.waitForFunction(() => window.demo !== undefined, undefined, { timeout: 60_000 });
    await page.evaluate(() => window.demo.ready);
    await page.addStyleTag({ content: '.lil-gui, .overlay { display: none !important; }' });
    if (ppage) {
      await ppage.goto(`${url}peers.html#scene=${scenes[0]}&peer=${peers[0].peer}`);
      await ppage.waitForFunction(() => window.peer !== undefined, undefined, { timeout: 60_000 });
      await ppage.evaluate(() => window.peer.ready);
    }
    const off: Partial<DemoState> = configs.find((c) => c.id === 'off')?.state ?? { method: 'off' };

    // ---- views: each scene's default camera; for scenes with sky, the same camera looking
    // a little down until at most 5 % is sky (full) and up until half is (half-sky)
    const views: SpeedView[] = [];
    const notes: string[] = [];
    for (const scene of scenes) {
      const cam = buildScene(scene).cam;
      await page.evaluate((s) => window.demo.setState(s), { ...off, scene, cam });
      const id = `${scene}/default`;
      const sky = await skyFraction(page);
      views.push({ id, scene, fullView: '', cam, skyFraction: sky });
      const full = sky <= 0.05 ? { cam, sky } : await tiltTo(page, cam, 0.025, 0.025);
      const half = full && await tiltTo(page, full.cam, 0.5, 0.03);
      if (!full || !half) { notes.push(`${scene}: no half-sky pair (the camera cannot tilt to ${full ? '50' : 'under 5'} % sky)`); continue; }
      if (full.cam !== cam) views.push({ id: `${scene}/full`, scene, fullView: '', cam: full.cam, skyFraction: full.sky });
      views.push({ id: `${scene}/half-sky`, scene, fullView: full.cam === cam ? id : `${scene}/full`, cam: half.cam, skyFraction: half.sky });
    }

    // ---- timing: configs interleaved, the order rotated each round, one warm-up round
    const rows: SpeedRow[] = [];
    for (const v of views) {
      await page.evaluate((s) => window.demo.setState(s), { ...off, scene: v.scene, cam: v.cam as Cam });
      const st = await page.evaluate(() => ({ state: window.demo.getState(), near: window.demo.camera.near, far: window.demo.camera.far }));
      if (ppage) {
        await ppage.evaluate((x) => window.peer.set(x), { scene: v.scene, cam: st.state.cam!, fov: st.state.fov, radius: st.state.radius, near: st.near, far: st.far });
      }
      const setUp = async (c: SpeedConfig) => {
        if (c.peer && ppage) {
          const params = absoluteParams(PEERS[c.peer].kind, c.point!, st.state.radius, st.near, st.far);
          await ppage.evaluate(([peer, p]) => window.peer.set({ peer, params: p }), [c.peer, params] as const);
        } else {
          await page.evaluate((s) => window.demo.setState(s), c.state!);
        }
      };
      // the error at this size, on the scenes' default cameras, before the timing (the
      // reference's workers would slow the browser down)
      const rmse = new Map<string, number>();
      if (accuracy && v.id === `${v.scene}/default`) {
        const spec: CameraSpec = {
          position: [v.cam[0], v.cam[1], v.cam[2]], target: [v.cam[3], v.cam[4], v.cam[5]], fov: st.state.fov, width: W, height: H, near: st.near, far: st.far,
        };
        const ref = await accuracy.reference(v.scene, spec, st.state.radius);
        const mask = validMask(ref.depth, (await readBuffer(page, 'depth', 1)).data, W, H);
        for (const c of configs) {
          if (c.id === 'off') continue;
          await setUp(c);
          const k = c.peer && ppage ? await peerReadAO(ppage) : (await readAO(page)).data;
          rmse.set(c.id, errorStats(k, ref.k, mask).rmse);
        }
        log(`speed ${W}x${H}: ${v.id} errors against a ${accuracy.rays}-ray reference measured`);
      }
      const unrolled = new Map<string, boolean>();
      const times = await timeInterleaved(configs, frames, size, async (c) => {
        await setUp(c);
        if (!c.peer) unrolled.set(c.id, await page.evaluate(() => window.demo.aoUnrolled()));
        return benchFrame(page, ppage, Boolean(c.peer));
      }, (c) => (c.peer ? 'peer' : 'demo'));
      for (const c of configs) {
        const { ms: _ms, ...t } = times.get(c.id)!;
        rows.push({ view: v.id, config: c.id, ...t, ...(rmse.has(c.id) ? { rmse: rmse.get(c.id) } : {}), ...(unrolled.has(c.id) ? { unrolled: unrolled.get(c.id) } : {}) });
      }
      log(`speed ${W}x${H}: ${v.id} (sky ${(100 * v.skyFraction).toFixed(0)} %) timed`);
    }

    // ---- the ratio targets again, each as frames timed in pairs
    const pairs = pairRounds > 0 ? await pairedRatios(page, configs, views, ratioPairs(configs, views), pairRounds) : [];
    if (pairs.length) log(`speed ${W}x${H}: ${pairs.length} ratios timed in ${pairRounds} pairs each`);

    // ---- idle: frames and draw calls (the context's draw functions wrapped) while nothing
    // changes, on demand and in the continuous mode
    const seconds = 5;
    await page.evaluate((s) => window.demo.setState(s), { ...(configs[0].state ?? {}), scene: views[0].scene, cam: views[0].cam as Cam });
    const count = (continuous: boolean) => page.evaluate(async ([on, s]) => {
      const proto = WebGL2RenderingContext.prototype as unknown as Record<string, (...a: unknown[]) => unknown>;
      const names = ['drawArrays', 'drawElements', 'drawArraysInstanced', 'drawElementsInstanced', 'drawRangeElements'];
      const originals = names.map((n) => proto[n]);
      let draws = 0;
      names.forEach((n, i) => { proto[n] = function (this: unknown, ...a: unknown[]) { draws++; return originals[i].apply(this, a); }; });
      window.demo.setContinuous(on);
      await new Promise((r) => setTimeout(r, 300));
      const f0 = window.demo.frames, d0 = draws;
      await new Promise((r) => setTimeout(r, s * 1000));
      const n = window.demo.frames - f0, d = draws - d0;
      window.demo.setContinuous(false);
      names.forEach((n, i) => { proto[n] = originals[i]; });
      return { frames: n, draws: d };
    }, [continuous, seconds] as const);
    const onDemand = await count(false), continuous = await count(true);
    const idle = { seconds, onDemand: onDemand.frames, onDemandDraws: onDemand.draws, continuous: continuous.frames, continuousDraws: continuous.draws };
    log(`speed: idle ${idle.onDemand} frames (${idle.onDemandDraws} draw calls) in ${seconds} s on demand, ${idle.continuous} (${idle.continuousDraws}) continuous`);
    return { size, frames, configs: configs.map((c) => ({ id: c.id, label: c.label, peer: !!c.peer })), views, notes, rows, idle, referenceRays: accuracy?.rays ?? 0, pairs };
  } finally {
    await page.close();
    await ppage?.close();
  }
}
