// The SSAO / SAAO benchmark: cost and error against a ray-traced ground truth.
//
//   npm run bench                      full run: 3 scenes x 2 cameras, 320x180, 256 reference rays
//   npm run bench -- --quick           one view at 160x90 with a few configs (a smoke test, < 3 min)
//   options: --size WxH --rays N --frames N --out DIR --cache DIR --url URL --rebuild
//            --workers N --depth-rays N --depth-steps N --no-depth-ref --peers all|none|ID,ID --only-peers
//            --speed-size WxH (1280x720) --speed-frames N (3) --speed-rays N (64) --no-speed
//
// It builds the site into bench/results/tmp/site when the sources are newer (leaving
// dist/ to the test server), serves it with vite preview on a free port, drives the
// page's window.demo in Chromium (SwiftShader) and computes the reference K in worker
// processes with src/reference.ts. The peers (three.js SSAOPass / GTAOPass, N8AO) run in a
// second tab on peers.html (src/peers/), each at the best point of a fixed parameter grid
// (searched on the first view). Then the speed phase (bench/speed.ts): frame times at
// 1280x720 on each scene's default camera and a half-sky view of it, with the before/after
// rows of the speed-ups. Writes latest.json, latest.md and latest.svg to --out.

import { spawn, spawnSync, type ChildProcess } from 'node:child_process';
import { existsSync, mkdirSync, readdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { createServer } from 'node:net';
import os from 'node:os';
import { dirname, join, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { Page } from '@playwright/test';
import { aoHalf, DEFAULTS, PRESETS, SCENES, type DemoState, type SceneId } from '../src/state';
import { buildScene } from '../src/scenes';
import { launchChromium } from './chromium';
import type { CameraSpec, DepthJob, DepthVariant } from './jobs';
import { makeCamera } from './trace';
import { runSpeed, type SpeedConfig, type SpeedResult } from './speed';
import { peerReadAO, readAO, readBuffer } from './page';
import { benchFrame, timeInterleaved, type ConfigTiming } from './timing';
import { Pool } from './pool';
import { computeReference, type Reference } from './reference';
import { EDGE_JUMP, MASK_RULE, errorStats, mean, median, outOfRange, quantile, validMask } from './metrics';
import { accuracyTargets, markdown, svgChart, type BenchOutput, type ConfigInfo, type PeerSearch, type RunResult, type ViewResult } from './report';
import { absoluteParams, gridPoints, GRIDS, isPeerId, PEER_IDS, PEERS, type GridPoint, type PeerId, type PeerParams } from '../src/peers/peers';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');

// ---------------------------------------------------------------- options

interface Options {
  quick: boolean;
  width: number;
  height: number;
  rays: number;
  frames: number;
  out: string;
  cache: string;
  url: string;
  rebuild: boolean;
  /** Only rewrite latest.md and latest.svg in `out` from its latest.json (after a change to the report). */
  reportOnly: boolean;
  workers: number;
  depthRef: boolean;
  depthRays: number;
  depthSteps: number;
  peers: PeerId[];
  onlyPeers: boolean;
  /** The speed phase's size (null: no speed phase) and timed frames. */
  speedSize: [number, number] | null;
  speedFrames: number;
  /** Pairs per ratio target timed alternately (speed.ts pairedRatios; 0: none). */
  pairRounds: number;
  /** Rays of the speed size's references (the errors at that size). */
  speedRays: number;
  /** The scenes measured: bunny, city and corner with two cameras each; any other built-in scene with its default camera. */
  scenes: SceneId[];
}

function parseArgs(argv: string[]): Options {
  const quick = argv.includes('--quick');
  const o: Options = {
    quick,
    width: quick ? 160 : 320,
    height: quick ? 90 : 180,
    rays: quick ? 64 : 256,
    frames: quick ? 2 : 5,
    out: join(ROOT, 'bench/results'),
    cache: join(ROOT, 'bench/results/cache'),
    url: '',
    rebuild: false,
    reportOnly: false,
    workers: Math.max(1, Math.min(2, os.cpus().length)),
    depthRef: true,
    depthRays: quick ? 16 : 64,
    depthSteps: quick ? 16 : 32,
    peers: quick ? [] : [...PEER_IDS],
    onlyPeers: false,
    speedSize: quick ? [240, 135] : [1280, 720],
    speedFrames: quick ? 1 : 3,
    pairRounds: quick ? 2 : 15,
    speedRays: quick ? 16 : 64,
    scenes: quick ? ['corner'] : ['bunny', 'city', 'corner'],
  };
  const value = (i: number) => {
    const v = argv[i + 1];
    if (v === undefined || v.startsWith('--')) throw new Error(`${argv[i]} needs a value`);
    return v;
  };
  const int = (i: number, min: number) => {
    const v = Number(value(i));
    if (!Number.isInteger(v) || v < min) throw new Error(`${argv[i]} needs an integer >= ${min}`);
    return v;
  };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    switch (a) {
      case '--quick': break;
      case '--size': {
        const m = /^(\d+)x(\d+)$/.exec(value(i));
        if (!m || +m[1] < 8 || +m[2] < 8) throw new Error('--size needs WxH, both >= 8');
        o.width = +m[1]; o.height = +m[2]; i++;
        break;
      }
      case '--rays': o.rays = int(i++, 16); break;
      case '--frames': o.frames = int(i++, 1); break;
      case '--out': o.out = resolve(value(i++)); break;
      case '--cache': o.cache = resolve(value(i++)); break;
      case '--url': o.url = value(i++); break;
      case '--rebuild': o.rebuild = true; break;
      case '--report-only': o.reportOnly = true; break;
      case '--workers': o.workers = int(i++, 1); break;
      case '--depth-rays': o.depthRays = int(i++, 1); break;
      case '--depth-steps': o.depthSteps = int(i++, 1); break;
      case '--no-depth-ref': o.depthRef = false; break;
      case '--peers': {
        const v = value(i++);
        o.peers = v === 'all' ? [...PEER_IDS] : v === 'none' ? [] : v.split(',').map((x) => {
          if (!isPeerId(x)) throw new Error(`--peers: unknown peer ${x} (known: ${PEER_IDS.join(', ')})`);
          return x;
        });
        break;
      }
      case '--only-peers': o.onlyPeers = true; break;
      case '--no-speed': o.speedSize = null; break;
      case '--speed-frames': o.speedFrames = int(i++, 1); break;
      case '--pair-rounds': o.pairRounds = int(i++, 0); break;
      case '--speed-rays': o.speedRays = int(i++, 1); break;
      case '--scenes': {
        o.scenes = value(i++).split(',').map((x) => {
          if (!(SCENES as readonly string[]).includes(x)) throw new Error(`--scenes: unknown scene ${x} (known: ${SCENES.join(', ')})`);
          return x as SceneId;
        });
        break;
      }
      case '--speed-size': {
        const m = /^(\d+)x(\d+)$/.exec(value(i++));
        if (!m || +m[1] < 8 || +m[2] < 8) throw new Error('--speed-size needs WxH, both >= 8');
        o.speedSize = [+m[1], +m[2]];
        break;
      }
      default: throw new Error(`unknown option ${a}`);
    }
  }
  if (o.url && !o.url.endsWith('/')) o.url += '/';
  return o;
}

// ---------------------------------------------------------------- what is measured

type Cam = [number, number, number, number, number, number];

interface View { scene: SceneId; camera: string; cam: Cam }

/**
 * Two cameras per scene: the scene's default, and a second one fixed here once (chosen
 * for a different kind of view, not for the results): a low view into the bunny room's
 * far corner, a street-level view along the city's west edge, a close low view into
 * the corner.
 */
const OTHER: Record<'bunny' | 'city' | 'corner', [string, Cam]> = {
  bunny: ['low', [-2.4, 1.1, -2.2, 0.3, 0.6, 0.4]],
  city: ['street', [-6.8, 1.4, -1.8, 0, 0.6, 0.6]],
  corner: ['close', [1.8, 0.9, 2.2, -1.2, 0.5, -1.0]],
};

function views(quick: boolean, scenes: SceneId[]): View[] {
  return scenes.flatMap((scene) => {
    const def: View = { scene, camera: 'default', cam: buildScene(scene).cam };
    const other = Object.hasOwn(OTHER, scene) ? OTHER[scene as keyof typeof OTHER] : null;
    return quick || !other ? [def] : [def, { scene, camera: other[0], cam: other[1] }];
  });
}

interface Config extends ConfigInfo { state: Partial<DemoState>; peer?: PeerId }

// the default preset's estimator and the seed's, each at the table's sample counts
const { ssaoSamples: DEFAULT_SSAO, saaoSamples: DEFAULT_SAAO, ...ACCURATE } = PRESETS.accurate;
// every key a config or variant sets is set by every config: setState merges, so one
// config's key would stay for the next (unroll was missing here, and every config timed
// after 'unrolled taps off' ran the loops: the row read 0.95x the default)
const BASE: Partial<DemoState> = {
  view: 'lit', adaptive: DEFAULTS.adaptive, unroll: DEFAULTS.unroll, bounds: DEFAULTS.bounds, backdepth: DEFAULTS.backdepth, aoRes: DEFAULTS.aoRes, precision: DEFAULTS.precision, seed: DEFAULTS.seed, ...ACCURATE,
};
const SEED: Partial<DemoState> = { ...BASE, ...PRESETS.seed };

const defaultMark = (n: number, d: number, preset: string) => (!preset && n === d ? ' (default)' : '');

function ssao(n: number, preset = ''): Config {
  return {
    id: `ssao-${n}${preset ? '-' + preset : ''}`, label: `SSAO ${n}${preset ? ' ' + preset : ''}${defaultMark(n, DEFAULT_SSAO, preset)}`, family: preset ? 'preset' : 'ssao',
    method: 'ssao', samples: n, taps: n, preset, state: { ...(preset ? SEED : BASE), method: 'ssao', ssaoSamples: n },
  };
}

function saao(n: number, preset = ''): Config {
  return {
    id: `saao-${n}${preset ? '-' + preset : ''}`, label: `SAAO ${n}${preset ? ' ' + preset : ''}${defaultMark(n, DEFAULT_SAAO, preset)}`, family: preset ? 'preset' : 'saao',
    method: 'saao', samples: n, taps: 2 * n, preset, state: { ...(preset ? SEED : BASE), method: 'saao', saaoSamples: n },
  };
}

/** The default with one speed-up undone or an option added: a before/after row (issue: skip what a scene doesn't need). */
function variant(def: Config, suffix: string, what: string, state: Partial<DemoState>): Config {
  // a key the other configs do not set would leak from this one into the next (setState merges)
  const leaks = Object.keys(state).filter((k) => !(k in def.state));
  if (leaks.length) throw new Error(`variant ${suffix}: ${leaks.join(', ')} missing from the configs' base state`);
  return { ...def, id: `${def.id}-${suffix}`, label: `${def.label.replace(' (default)', '')}, ${what}`, family: 'variant', state: { ...def.state, ...state } };
}

/**
 * The before/after rows. At the accuracy size the default's AO resolution (auto) is full,
 * so half-res is the option added; at the speed size auto picks half, so the row there is
 * full resolution, the speed-up undone.
 */
function variants(def: Config, halfByDefault: boolean): Config[] {
  return [
    variant(def, 'no-adaptive', 'adaptive taps off', { adaptive: false }),
    variant(def, 'no-unroll', 'unrolled taps off', { unroll: false }),
    variant(def, 'no-bounds', 'background skipping off (screen bounds, mask)', { bounds: false }),
    halfByDefault ? variant(def, 'full', 'full-resolution AO', { aoRes: 'full' }) : variant(def, 'half', 'half-resolution AO', { aoRes: 'half' }),
    variant(def, 'fp16n', 'fp16 normals', { precision: 'mixed' }),
    variant(def, 'fp32', 'fp32 G-buffer', { precision: 'full' }),
    variant(def, 'back', 'back layer on (backdepth)', { backdepth: true }),
  ];
}

/**
 * The default at two more kernel and noise seeds: how much of its error is the default
 * seed's luck (over seeds 1-8, SSAO 32's mean RMSE on the six views ran from 0.061 to
 * 0.065, README).
 */
const otherSeeds = (def: Config) => [2, 3].map((seed) => variant(def, `seed${seed}`, `seed ${seed}`, { seed }));

const OFF: Config = { id: 'off', label: 'off', family: 'off', method: 'off', samples: 0, taps: 0, preset: '', state: { ...BASE, method: 'off' } };

/** A peer on peers.html: no demo state; its parameters are chosen by the grid search. */
function peer(id: PeerId): Config {
  const p = PEERS[id];
  return { id: `peer-${id}`, label: p.label, family: 'peer', method: 'peer', samples: p.samples, taps: p.samples, preset: p.halfRes ? 'half' : '', state: {}, peer: id };
}

function configs(o: Options): Config[] {
  const peers = o.peers.map(peer);
  // off stays with --only-peers: the cost floor, and a check that the two tabs see the same scene
  if (o.onlyPeers) return [...peers, OFF];
  if (o.quick) return [ssao(8), saao(4), ...peers, OFF];
  return [...[4, 8, 16, 32, 64].map((n) => ssao(n)), ...[2, 4, 8, 16, 32].map((n) => saao(n)), ssao(16, 'seed'), saao(8, 'seed'),
    ...variants(ssao(defaultSamples(o).ssao), aoHalf(DEFAULTS, o.height)), ...otherSeeds(ssao(DEFAULT_SSAO)), ...otherSeeds(saao(DEFAULT_SAAO)), ...peers, OFF];
}

/**
 * The speed phase's configs: the default and its before/after variants (adaptive taps
 * off, unrolled taps off, background skipping off, half-resolution AO on, fp16 normals, fp32 G-buffer, the back layer on), AO off, the SSAO sample counts, the
 * default SAAO, the seed preset's SAAO and SSAO 64, and the peers at their chosen grid points.
 */
function speedConfigs(o: Options, peers: Config[]): SpeedConfig[] {
  const d = defaultSamples(o);
  const def = ssao(d.ssao);
  const counts = o.quick ? [4] : [4, 8, 16, 64];
  const half = aoHalf(DEFAULTS, o.speedSize?.[1] ?? 0);
  // the default's AO resolution (auto) at this size, in its label
  const mine = (c: Config) => ({ id: c.id, label: half && c.label.endsWith(' (default)') ? c.label.replace(' (default)', ' (default: auto, half-res AO here)') : c.label, state: c.state });
  return [
    mine(def), ...variants(def, half).map(mine), mine(OFF),
    ...counts.map((k) => mine(ssao(k))), mine(saao(d.saao)),
    // the seed's own comparison (its 2x): its preset's SAAO against its SSAO 64
    ...(o.quick ? [] : [mine(saao(d.saao, 'seed')), mine(ssao(64, 'seed'))]),
    ...peers.map((c) => ({ id: c.id, label: c.label, peer: c.peer, point: c.peerPoint })),
  ];
}

/** The default preset's sample counts (the accuracy targets' subjects); the quick run's nearest. */
function defaultSamples(o: Options): { ssao: number; saao: number } {
  return o.quick ? { ssao: 8, saao: 4 } : { ssao: DEFAULT_SSAO, saao: DEFAULT_SAAO };
}

// ---------------------------------------------------------------- site and server

function newestMtime(path: string): number {
  if (!existsSync(path)) return 0;
  const st = statSync(path);
  if (!st.isDirectory()) return st.mtimeMs;
  let t = st.mtimeMs;
  for (const e of readdirSync(path)) t = Math.max(t, newestMtime(join(path, e)));
  return t;
}

const SITE = join(ROOT, 'bench/results/tmp/site');

/** Builds the site into SITE when it is missing or older than its sources; returns whether it built. */
function buildIfNeeded(force: boolean): boolean {
  const built = existsSync(join(SITE, 'index.html')) && existsSync(join(SITE, 'peers.html')) ? statSync(join(SITE, 'index.html')).mtimeMs : 0;
  const sources = Math.max(...['src', 'shaders', 'public', 'index.html', 'peers.html', 'vite.config.ts', 'package.json', 'package-lock.json'].map((p) => newestMtime(join(ROOT, p))));
  if (!force && built > sources) return false;
  log(`building the site into ${SITE}`);
  // npm run build, with its own output folder so a dist/ served by the tests is never rewritten under them
  const r = spawnSync('npm', ['run', 'build', '--', '--outDir', SITE, '--emptyOutDir', '--logLevel', 'warn'], { cwd: ROOT, stdio: ['ignore', 'inherit', 'inherit'] });
  if (r.status !== 0) throw new Error(`npm run build failed (${r.status ?? r.signal})`);
  return true;
}

function freePort(): Promise<number> {
  return new Promise((res, rej) => {
    const s = createServer();
    s.unref();
    s.on('error', rej);
    s.listen(0, '127.0.0.1', () => {
      const port = (s.address() as { port: number }).port;
      s.close(() => res(port));
    });
  });
}

async function startPreview(): Promise<{ url: string; proc: ChildProcess }> {
  const port = await freePort();
  const vite = join(ROOT, 'node_modules/vite/bin/vite.js');
  const proc = spawn(process.execPath, [vite, 'preview', '--outDir', SITE, '--port', String(port), '--strictPort', '--host', '127.0.0.1', '--bypass-lock'],
    { cwd: ROOT, stdio: ['ignore', 'pipe', 'pipe'] });
  let output = '';
  proc.stdout!.on('data', (d) => { output += d; });
  proc.stderr!.on('data', (d) => { output += d; });
  const url = `http://127.0.0.1:${port}/`;
  const t0 = Date.now();
  while (Date.now() - t0 < 30_000) {
    if (proc.exitCode !== null) throw new Error(`vite preview exited (${proc.exitCode}):\n${output}`);
    try {
      const r = await fetch(url);
      if (r.ok) return { url, proc };
    } catch { /* not up yet */ }
    await new Promise((r) => setTimeout(r, 200));
  }
  proc.kill();
  throw new Error(`vite preview did not answer on ${url} within 30 s:\n${output}`);
}

/** The commit, uncommitted changes of the site's sources and the build time: what was measured. */
function sourceInfo(site: string | null): { commit: string; dirty: string[]; siteBuilt: string | null } {
  const git = (args: string[]) => spawnSync('git', args, { cwd: ROOT, encoding: 'utf8' }).stdout?.trim() ?? '';
  return {
    commit: git(['rev-parse', '--short', 'HEAD']) || 'unknown',
    dirty: git(['status', '--porcelain', '--', 'src', 'shaders', 'index.html', 'peers.html', 'public', 'vite.config.ts']).split('\n').filter(Boolean),
    siteBuilt: site && existsSync(site) ? new Date(statSync(site).mtimeMs).toISOString() : null,
  };
}

// ---------------------------------------------------------------- the page

const t0 = Date.now();
function log(msg: string): void {
  process.stderr.write(`[bench ${((Date.now() - t0) / 1000).toFixed(0).padStart(4)} s] ${msg}\n`);
}

async function setState(page: Page, s: Partial<DemoState>): Promise<void> {
  await page.evaluate((st) => window.demo.setState(st), s);
}


// ---------------------------------------------------------------- the peers' page (peers.html)

/** The view of `d` on the peers' page: scene, camera, fov, the demo's radius and clip planes. */
async function peerView(pp: Page, d: { view: View; state: DemoState; spec: CameraSpec }): Promise<void> {
  const v = { scene: d.view.scene, cam: d.state.cam!, fov: d.state.fov, radius: d.state.radius, near: d.spec.near, far: d.spec.far };
  await pp.evaluate((x) => window.peer.set(x), v);
}

async function peerSet(pp: Page, id: PeerId, params: PeerParams): Promise<void> {
  await pp.evaluate(([peer, p]) => window.peer.set({ peer, params: p }), [id, params] as const);
}


interface PageCamera { near: number; far: number; projection: number[]; projectionInverse: number[]; world: number[]; fov: number; aspect: number }

async function pageCamera(page: Page): Promise<PageCamera> {
  return page.evaluate(() => {
    const c = window.demo.camera;
    c.updateMatrixWorld();
    return {
      near: c.near, far: c.far, fov: c.fov, aspect: c.aspect,
      projection: [...c.projectionMatrix.elements], projectionInverse: [...c.projectionMatrixInverse.elements], world: [...c.matrixWorld.elements],
    };
  });
}

// ---------------------------------------------------------------- main

interface ViewData {
  view: View;
  id: string;
  spec: CameraSpec;
  state: DemoState;
  cameraDiff: number;
  pageDepth: Float32Array;
  refs: Promise<[Reference, Reference]>;
  depthRef: Promise<Float32Array[]> | null;
  images: Map<string, { blurred: Float32Array; raw: Float32Array }>;
}

/** The depth-buffer references: rays with occluders R thick or infinitely thick, and SSAO's own point test in the limit. */
const DEPTH_VARIANTS: { label: string; make: (s: DemoState) => DepthVariant; describe: (s: DemoState) => number | string }[] = [
  { label: 'rays, thickness R', make: (s) => ({ kind: 'ray', thickness: s.radius }), describe: (s) => s.radius },
  { label: 'rays, thickness inf', make: () => ({ kind: 'ray', thickness: Infinity }), describe: () => 'inf' },
  { label: 'SSAO point test, infinitely many samples', make: (s) => ({ kind: 'point', bias: s.bias }), describe: (s) => `points, bias ${s.bias}` },
];

async function main(): Promise<number> {
  const opt = parseArgs(process.argv.slice(2));
  if (opt.reportOnly) {
    // the same run's numbers, laid out again; nothing is measured
    const output = JSON.parse(readFileSync(join(opt.out, 'latest.json'), 'utf8')) as BenchOutput;
    writeFileSync(join(opt.out, 'latest.md'), markdown(output));
    writeFileSync(join(opt.out, 'latest.svg'), svgChart(output));
    log(`rewrote ${join(opt.out, 'latest.{md,svg}')} from latest.json`);
    return output.checks.ok ? 0 : 1;
  }
  const W = opt.width, H = opt.height;
  const VIEWS = views(opt.quick, opt.scenes), CONFIGS = configs(opt);
  const PEER_CONFIGS = CONFIGS.filter((c) => c.peer);
  const snapshots = [...new Set([16, 64, opt.rays])].filter((s) => s <= opt.rays).sort((a, b) => a - b);
  log(`${opt.quick ? 'quick' : 'full'} run: ${VIEWS.length} views, ${CONFIGS.length} configs, ${W}x${H}, ${opt.rays} reference rays, ${opt.frames} frames, ${opt.workers} workers`);

  const cleanup: (() => void | Promise<void>)[] = [];
  const stop = async () => { for (const f of cleanup.splice(0).reverse()) { try { await f(); } catch { /* keep going */ } } };
  const onSignal = () => { void stop().then(() => process.exit(130)); };
  process.on('SIGINT', onSignal);
  process.on('SIGTERM', onSignal);

  try {
    let url = opt.url;
    let built = false;
    if (!url) {
      built = buildIfNeeded(opt.rebuild);
      const server = await startPreview();
      url = server.url;
      cleanup.push(() => { server.proc.kill(); });
      log(`serving ${SITE} at ${url}`);
    }
    const source = sourceInfo(opt.url ? null : join(SITE, 'index.html'));
    const browser = await launchChromium();
    cleanup.push(() => browser.close());
    const chromiumVersion = browser.version();
    const page = await browser.newPage({ viewport: { width: W, height: H }, deviceScaleFactor: 1 });
    const pageErrors: string[] = [];
    page.on('console', (m) => { if (m.type() === 'error') pageErrors.push(m.text()); });
    page.on('pageerror', (e) => pageErrors.push(e.message));
    await page.goto(url);
    await page.waitForFunction(() => window.demo !== undefined, undefined, { timeout: 60_000 });
    await page.evaluate(() => window.demo.ready);
    await page.addStyleTag({ content: '.lil-gui, .overlay { display: none !important; }' });

    // the peers in a second tab of the same browser, same viewport
    let ppage: Page | null = null;
    if (PEER_CONFIGS.length) {
      ppage = await browser.newPage({ viewport: { width: W, height: H }, deviceScaleFactor: 1 });
      ppage.on('console', (m) => { if (m.type() === 'error') pageErrors.push(`peers.html: ${m.text()}`); });
      ppage.on('pageerror', (e) => pageErrors.push(`peers.html: ${e.message}`));
      await ppage.goto(`${url}peers.html#scene=${VIEWS[0].scene}&peer=${PEER_CONFIGS[0].peer}`);
      await ppage.waitForFunction(() => window.peer !== undefined, undefined, { timeout: 60_000 });
      await ppage.evaluate(() => window.peer.ready);
    }

    const pool = new Pool(opt.workers);
    cleanup.push(() => pool.close());

    // ---- phase 1: per view, the camera, the G-buffer and every config's K; references computing meanwhile
    const data: ViewData[] = [];
    for (const view of VIEWS) {
      const id = `${view.scene}/${view.camera}`;
      await setState(page, { ...OFF.state, scene: view.scene, cam: view.cam });
      const state = await page.evaluate(() => window.demo.getState());
      if (state.scene !== view.scene || !state.cam) throw new Error(`${id}: the page did not take the scene or camera`);
      const pc = await pageCamera(page);
      const spec: CameraSpec = {
        position: [state.cam[0], state.cam[1], state.cam[2]], target: [state.cam[3], state.cam[4], state.cam[5]],
        fov: state.fov, width: W, height: H, near: pc.near, far: pc.far,
      };
      // the camera rebuilt from the state must be the one the page renders with
      const mine = makeCamera(spec);
      const cameraDiff = Math.max(
        ...mine.projectionMatrix.elements.map((v, i) => Math.abs(v - pc.projection[i]) / Math.max(1, Math.abs(v))),
        ...mine.matrixWorld.elements.map((v, i) => Math.abs(v - pc.world[i]) / Math.max(1, Math.abs(v))),
      );
      const depth = await readBuffer(page, 'depth', 1);
      if (depth.width !== W || depth.height !== H) throw new Error(`${id}: canvas is ${depth.width}x${depth.height}, expected ${W}x${H}`);
      const normal = await readBuffer(page, 'normal', 3);
      const refReq = (seed: number) => ({ scene: view.scene, cameraName: view.camera, camera: spec, radius: state.radius, seed, snapshots });
      const refs = Promise.all([computeReference(pool, refReq(1), ROOT, opt.cache), computeReference(pool, refReq(2), ROOT, opt.cache)]);
      let depthRef: Promise<Float32Array[]> | null = null;
      if (opt.depthRef) {
        const bands = opt.workers * 2, rows = Math.ceil(H / bands);
        const parts: Promise<{ y0: number; images: Float32Array[] }>[] = [];
        for (let y0 = 0; y0 < H; y0 += rows) {
          const job: DepthJob = {
            kind: 'depth', width: W, height: H, y0, y1: Math.min(H, y0 + rows), depth: depth.data, normal: normal.data,
            proj: pc.projection, projInv: pc.projectionInverse, radius: state.radius, rays: opt.depthRays, steps: opt.depthSteps,
            seed: 7, variants: DEPTH_VARIANTS.map((v) => v.make(state)),
          };
          parts.push(pool.run(job).then((r) => ({ y0, images: r.images })));
        }
        depthRef = Promise.all(parts).then((ps) => DEPTH_VARIANTS.map((_, i) => {
          const img = new Float32Array(W * H);
          for (const p of ps) img.set(p.images[i], p.y0 * W);
          return img;
        }));
      }
      const images = new Map<string, { blurred: Float32Array; raw: Float32Array }>();
      for (const c of CONFIGS) {
        if (c.peer) continue; // below, once the grid search has chosen their parameters
        await setState(page, c.state);
        const blurred = (await readAO(page)).data;
        const raw = (await readBuffer(page, 'ao', 1)).data;
        images.set(c.id, { blurred, raw });
      }
      data.push({ view, id, spec, state, cameraDiff, pageDepth: depth.data, refs, depthRef, images });
      log(`${id}: radius ${state.radius}, fov ${state.fov}, near ${pc.near.toPrecision(4)} far ${pc.far.toPrecision(4)}, camera match ${cameraDiff.toExponential(1)}; K read for ${CONFIGS.length - PEER_CONFIGS.length} configs`);
    }
    // ---- phase 1b: the peers. Grid search on the first view (against its reference), then K of every view
    const peerSearch: PeerSearch | null = PEER_CONFIGS.length ? { gridView: data[0].id, grids: {}, chosen: [], points: [] } : null;
    const best = new Map<string, GridPoint>();
    const peerCameraDiff = new Map<string, number>();
    if (ppage && peerSearch) {
      const d0 = data[0];
      log(`${d0.id}: waiting for its reference (the peers' grid search)`);
      const [A0] = await d0.refs;
      const ref0 = A0.snapshots.get(opt.rays)!;
      const mask0 = validMask(A0.depth, d0.pageDepth, W, H);
      await peerView(ppage, d0);
      for (const c of PEER_CONFIGS) {
        const kind = PEERS[c.peer!].kind;
        peerSearch.grids[kind] = GRIDS[kind];
        let top: { point: GridPoint; rmse: number; bias: number; params: PeerParams } | null = null;
        for (const point of gridPoints(kind)) {
          const params = absoluteParams(kind, point, d0.state.radius, d0.spec.near, d0.spec.far);
          await peerSet(ppage, c.peer!, params);
          const e = errorStats(await peerReadAO(ppage), ref0, mask0);
          peerSearch.points.push({ config: c.id, point, rmse: e.rmse, bias: e.bias });
          if (!top || e.rmse < top.rmse) top = { point, rmse: e.rmse, bias: e.bias, params };
        }
        best.set(c.id, top!.point);
        c.peerPoint = top!.point;
        peerSearch.chosen.push({ config: c.id, ...top! });
        log(`${c.label}: best of ${gridPoints(kind).length} grid points on ${d0.id}: ${JSON.stringify(top!.point)} (RMSE ${top!.rmse.toFixed(4)})`);
      }
      for (const d of data) {
        await peerView(ppage, d);
        const pcam = await ppage.evaluate(() => window.peer.camera);
        const mine = makeCamera(d.spec);
        peerCameraDiff.set(d.id, Math.max(
          ...mine.projectionMatrix.elements.map((v, i) => Math.abs(v - pcam.projection[i]) / Math.max(1, Math.abs(v))),
          ...mine.matrixWorld.elements.map((v, i) => Math.abs(v - pcam.world[i]) / Math.max(1, Math.abs(v))),
        ));
        for (const c of PEER_CONFIGS) {
          await peerSet(ppage, c.peer!, absoluteParams(PEERS[c.peer!].kind, best.get(c.id)!, d.state.radius, d.spec.near, d.spec.far));
          const k = await peerReadAO(ppage);
          d.images.set(c.id, { blurred: k, raw: k }); // the peers' K is after their denoise; no raw
        }
        log(`${d.id}: K read for ${PEER_CONFIGS.length} peers (camera match ${peerCameraDiff.get(d.id)!.toExponential(1)})`);
      }
    }

    log('waiting for the references');
    const refs = await Promise.all(data.map((d) => d.refs));
    const depthRefs = await Promise.all(data.map((d) => d.depthRef ?? Promise.resolve(null)));
    pool.close();
    refs.forEach(([a, b], i) => log(`${data[i].id}: reference ${a.cached && b.cached ? 'from cache' : `traced in ${((a.ms + b.ms) / 1000).toFixed(0)} CPU s`}`));

    // ---- phase 2: timing, workers stopped; configs interleaved, rotated each round
    const timing = new Map<string, ConfigTiming>();
    for (const d of data) {
      await setState(page, { ...OFF.state, scene: d.view.scene, cam: d.view.cam });
      if (ppage) await peerView(ppage, d);
      const times = await timeInterleaved(CONFIGS, opt.frames, [W, H], async (c) => {
        if (c.peer && ppage) {
          // the peer's tab: set (draws a frame: the warm-up), then one timed frame
          await peerSet(ppage, c.peer, absoluteParams(PEERS[c.peer].kind, best.get(c.id)!, d.state.radius, d.spec.near, d.spec.far));
        } else {
          await setState(page, c.state); // draws a frame with this config: the warm-up
        }
        return benchFrame(page, ppage, Boolean(c.peer));
      }, (c) => (c.peer ? 'peer' : 'demo'));
      for (const [id, t] of times) timing.set(`${d.id}|${id}`, t);
      log(`${d.id}: timed`);
    }
    const timerAvailable = await page.evaluate(() => window.demo.bench(1).then((b) => b.timer));

    // ---- phase 3: speed at the large size, in new tabs of the same browser
    let speed: SpeedResult | null = null;
    if (opt.speedSize) {
      const scenes = [...new Set(VIEWS.map((v) => v.scene))];
      // a new pool for the references at this size, idle while frames are timed
      const speedPool = new Pool(opt.workers);
      cleanup.push(() => speedPool.close());
      const reference = async (scene: SceneId, camera: CameraSpec, radius: number) => {
        const r = await computeReference(speedPool, { scene, cameraName: 'default', camera, radius, seed: 1, snapshots: [opt.speedRays] }, ROOT, opt.cache);
        return { k: r.snapshots.get(opt.speedRays)!, depth: r.depth };
      };
      speed = await runSpeed(browser, url, opt.speedSize, opt.speedFrames, scenes, speedConfigs(opt, PEER_CONFIGS), { rays: opt.speedRays, reference }, log, opt.pairRounds);
      speedPool.close();
    }

    // ---- metrics
    const viewResults: ViewResult[] = [];
    const results: RunResult[] = [];
    const failures: string[] = [];
    data.forEach((d, vi) => {
      const [A, B] = refs[vi];
      const ref = A.snapshots.get(opt.rays)!;
      const mask = validMask(A.depth, d.pageDepth, W, H);
      const valid = mask.reduce((s, v) => s + v, 0);
      const rel: number[] = [];
      let bgMismatch = 0;
      for (let i = 0; i < mask.length; i++) {
        if (mask[i]) rel.push(Math.abs(d.pageDepth[i] - A.depth[i]) / A.depth[i]);
        if ((A.depth[i] > 0) !== (d.pageDepth[i] > 0)) bgMismatch++;
      }
      const noise: Record<string, number> = {};
      for (const s of snapshots) noise[s] = errorStats(A.snapshots.get(s)!, B.snapshots.get(s)!, mask).rmse;
      const converges = snapshots.every((s, i) => i === 0 || noise[s] < noise[snapshots[i - 1]]);
      if (!converges) failures.push(`${d.id}: the reference does not converge: rmse(seed 1, seed 2) = ${JSON.stringify(noise)}`);
      if (!(d.cameraDiff < 1e-4)) failures.push(`${d.id}: the camera rebuilt from the state differs from the page's by ${d.cameraDiff}`);
      const pd = peerCameraDiff.get(d.id);
      if (pd !== undefined && !(pd < 1e-4)) failures.push(`${d.id}: the peers' camera differs from the page's by ${pd}`);
      if (valid < 0.05 * W * H) failures.push(`${d.id}: only ${valid} valid pixels`);
      const dr = depthRefs[vi];
      viewResults.push({
        id: d.id, scene: d.view.scene, camera: d.view.camera, cam: d.state.cam as Cam, fov: d.state.fov, radius: d.state.radius,
        sceneDefaultRadius: buildScene(d.view.scene).radius, near: d.spec.near, far: d.spec.far,
        validPixels: valid, validFraction: valid / (W * H), backgroundMismatch: bgMismatch,
        depthAgreement: { median: median(rel), p99: quantile(rel, 0.99), max: rel.length ? Math.max(...rel) : NaN },
        cameraMatrixDiff: d.cameraDiff,
        reference: { rays: opt.rays, seeds: [1, 2], cached: A.cached && B.cached, cpuSeconds: (A.ms + B.ms) / 1000, noise, converges, noiseAtRays: noise[opt.rays] / Math.SQRT2, file: relative(ROOT, A.file) },
        depthRef: dr ? {
          rays: opt.depthRays, steps: opt.depthSteps,
          variants: DEPTH_VARIANTS.map((v, i) => ({ label: v.label, thickness: v.describe(d.state), ...errorStats(dr[i], ref, mask) })),
        } : null,
      });
      for (const c of CONFIGS) {
        const img = d.images.get(c.id)!;
        // ours: every pass but geometry and lighting; the peers: their pass ('peer': its own normal/depth pre-pass, AO, denoise, composite)
        const t = timing.get(`${d.id}|${c.id}`)!;
        const e = errorStats(img.blurred, ref, mask), er = errorStats(img.raw, ref, mask);
        const range = outOfRange(img.blurred), rangeRaw = outOfRange(img.raw);
        let bgNot1 = 0;
        for (let i = 0; i < img.blurred.length; i++) if (!(d.pageDepth[i] > 0) && img.blurred[i] !== 1) bgNot1++;
        results.push({
          config: c.id, view: d.id, msPerFrame: t.msPerFrame, msMin: t.msMin, msSamples: t.ms, passes: t.passes, aoGpuMs: t.aoGpuMs,
          gpuMs: t.gpuMs, rmse: e.rmse, bias: e.bias, rmseRaw: er.rmse, biasRaw: er.bias,
          nonFinite: range.nonFinite + rangeRaw.nonFinite, outOfRange: range.outside + rangeRaw.outside, backgroundNot1: bgNot1,
        });
      }
    });

    const summary = CONFIGS.map((c) => {
      const rs = results.filter((r) => r.config === c.id);
      return {
        config: c.id, msPerFrame: mean(rs.map((r) => r.msPerFrame)), msMin: mean(rs.map((r) => r.msMin)), aoGpuMs: mean(rs.map((r) => r.aoGpuMs)),
        rmse: mean(rs.map((r) => r.rmse)), bias: mean(rs.map((r) => r.bias)), rmseRaw: mean(rs.map((r) => r.rmseRaw)), biasRaw: mean(rs.map((r) => r.biasRaw)),
      };
    });

    // ---- checks: complete and finite
    for (const v of VIEWS) for (const c of CONFIGS) {
      const r = results.find((x) => x.view === `${v.scene}/${v.camera}` && x.config === c.id);
      if (!r) { failures.push(`missing result ${v.scene}/${v.camera} ${c.id}`); continue; }
      const nums = [r.msPerFrame, r.msMin, r.rmse, r.bias, r.rmseRaw, r.biasRaw, r.aoGpuMs, r.gpuMs, ...r.msSamples, ...r.passes.map((p) => p.ms)];
      if (!nums.every(Number.isFinite)) failures.push(`${r.view} ${r.config}: a number is not finite`);
      if (r.msSamples.length !== opt.frames || !(r.msPerFrame > 0)) failures.push(`${r.view} ${r.config}: ${r.msSamples.length} frame times`);
      if (timerAvailable && !r.passes.length) failures.push(`${r.view} ${r.config}: no pass times`);
      if (r.nonFinite) failures.push(`${r.view} ${r.config}: ${r.nonFinite} non-finite K values in the page's output`);
    }
    for (const r of speed?.rows ?? []) {
      if (![r.msPerFrame, r.msMin, r.aoGpuMs, ...r.passes.map((p) => p.ms), r.rmse ?? 0].every(Number.isFinite)) failures.push(`speed ${r.view} ${r.config}: a number is not finite`);
    }
    if (speed && (speed.idle.onDemand !== 0 || speed.idle.onDemandDraws !== 0)) failures.push(`speed: ${speed.idle.onDemand} frames and ${speed.idle.onDemandDraws} draw calls in ${speed.idle.seconds} s with nothing changing`);
    for (const v of viewResults) {
      const nums = [v.validFraction, ...Object.values(v.reference.noise), v.reference.noiseAtRays, ...(v.depthRef?.variants.flatMap((x) => [x.rmse, x.bias]) ?? [])];
      if (!nums.every(Number.isFinite)) failures.push(`${v.id}: a view statistic is not finite`);
    }

    const output: BenchOutput = {
      meta: {
        date: new Date().toISOString(), quick: opt.quick,
        machine: { cpu: os.cpus()[0]?.model ?? 'unknown', cores: os.cpus().length, memoryGiB: +(os.totalmem() / 2 ** 30).toFixed(1), platform: `${os.platform()} ${os.release()}`, node: process.version },
        chromium: chromiumVersion, webgl: 'SwiftShader (ANGLE)', gpuTimer: timerAvailable,
        resolution: [W, H], frames: opt.frames, warmup: 'one whole round of every config, then one setState frame before each timed frame',
        referenceRays: opt.rays, referenceSeeds: [1, 2], mask: MASK_RULE, edgeJump: EDGE_JUMP,
        depthRef: opt.depthRef ? {
          rays: opt.depthRays, steps: opt.depthSteps, variants: DEPTH_VARIANTS.map((v) => v.label),
          rule: 'cosine rays from the G-buffer position and normal, marched in jittered steps up to R against the depth buffer; a step is occluded when the buffer lies in front of it by more than 1e-4 of its depth and less than the thickness; between texel centres the buffer is 1/z interpolated where the four texels agree within 5 %, else the nearest texel, which must lie in front by more than 0.71 of its own depth step per pixel too and gives no data where it is the pixel\'s own; rays leaving the screen are open. The point variant tests one point per ray at length max(sqrt(u), 0.05) R with the shader\'s bias and range check (SSAO with the cosine kernel in the limit of infinitely many samples)',
        } : null,
        url: opt.url || '(own vite preview)', built, source, seconds: 0, pageErrors,
        ...(peerSearch ? { peers: peerSearch } : {}), // absent without peers (the JSON has no nulls)
      },
      configs: CONFIGS.map(({ state: _s, ...c }) => ({ ...c, state: _s })),
      views: viewResults,
      results,
      summary,
      checks: { ok: failures.length === 0, failures },
    };
    if (speed) output.speed = speed;
    const subjects = defaultSamples(opt);
    const targets = accuracyTargets(output, ssao(subjects.ssao).id, saao(subjects.saao).id);
    if (targets) output.targets = targets;
    output.meta.seconds = Math.round((Date.now() - t0) / 1000);
    mkdirSync(opt.out, { recursive: true });
    const md = markdown(output);
    writeFileSync(join(opt.out, 'latest.json'), JSON.stringify(output, null, 1));
    writeFileSync(join(opt.out, 'latest.md'), md);
    writeFileSync(join(opt.out, 'latest.svg'), svgChart(output));
    process.stdout.write(md + '\n');
    log(`wrote ${join(opt.out, 'latest.{json,md,svg}')} in ${output.meta.seconds} s`);
    if (failures.length) {
      for (const f of failures) log(`FAILED: ${f}`);
      return 1;
    }
    return 0;
  } finally {
    await stop();
  }
}

main().then((code) => process.exit(code), (e) => {
  log(`error: ${(e as Error).stack ?? e}`);
  process.exit(2);
});
