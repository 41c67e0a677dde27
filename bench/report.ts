// The benchmark's outputs: the JSON's shape, the Markdown report and a hand-written SVG chart.
import type { SpeedResult } from './speed';
import { median, quantile } from './metrics';

/**
 * The SAAO target's comparisons among the demo's configs `ids`: the default SAAO (its one
 * plain saao-N) against SSAO 64, and the seed preset's pair (its own 2x claim), each
 * where both configs ran. The speed phase times these in pairs; the report judges them.
 */
export function saaoComparisons(ids: string[]): [string, string][] {
  const saao = ids.find((id) => /^saao-\d+$/.test(id));
  if (!saao) return [];
  return ([[saao, 'ssao-64'], [`${saao}-seed`, 'ssao-64-seed']] as [string, string][]).filter(([a, b]) => ids.includes(a) && ids.includes(b));
}

export interface ConfigInfo {
  id: string;
  label: string;
  /** variant: the default with one speed-up undone or added (not drawn in the chart). */
  family: 'ssao' | 'saao' | 'preset' | 'variant' | 'off' | 'peer';
  method: 'ssao' | 'saao' | 'off' | 'peer';
  /** ssaoSamples or saaoSamples (per axis); a peer's kernel size / samples. */
  samples: number;
  /** Depth taps per pixel: n for SSAO, 2n for SAAO; a peer's samples. */
  taps: number;
  /** '' or 'seed' (kernel seed, no bilateral blur, no gather); 'half' for a peer at half resolution. */
  preset: string;
  /** Peers: the grid point chosen (multiples of the grid's units, see meta.peers.grids). */
  peerPoint?: Record<string, number>;
}

/** The peers' parameter search: the grids, every point's error on the search view, the chosen points. */
export interface PeerSearch {
  gridView: string;
  grids: Record<string, { param: string; unit: string; values: number[] }[]>;
  chosen: { config: string; point: Record<string, number>; params: Record<string, number>; rmse: number; bias: number }[];
  points: { config: string; point: Record<string, number>; rmse: number; bias: number }[];
}

export interface RunResult {
  config: string;
  view: string;
  /** Median over the timed frames of window.demo.bench(1).msPerFrame. */
  msPerFrame: number;
  /** Fastest timed frame: less disturbed by other load on the machine. */
  msMin: number;
  msSamples: number[];
  /** Median GPU ms per pass. */
  passes: { name: string; ms: number }[];
  /** Sum of the AO and blur passes. */
  aoGpuMs: number;
  gpuMs: number;
  /** K after blur (readAO) minus the reference, over the mask. */
  rmse: number;
  bias: number;
  /** K before blur (readBuffer('ao')) minus the reference. */
  rmseRaw: number;
  biasRaw: number;
  nonFinite: number;
  outOfRange: number;
  /** Background pixels (page depth 0) whose readAO K is not exactly 1. */
  backgroundNot1: number;
}

export interface ViewResult {
  id: string;
  scene: string;
  camera: string;
  cam: number[];
  fov: number;
  radius: number;
  sceneDefaultRadius: number;
  near: number;
  far: number;
  validPixels: number;
  validFraction: number;
  /** Pixels that are background in one of the reference and the page but not the other. */
  backgroundMismatch: number;
  /** |page depth - reference depth| / reference depth over the mask. */
  depthAgreement: { median: number; p99: number; max: number };
  cameraMatrixDiff: number;
  reference: {
    rays: number;
    seeds: number[];
    cached: boolean;
    cpuSeconds: number;
    /** RMSE between the two seeds' images after 16, 64, ... rays. */
    noise: Record<string, number>;
    converges: boolean;
    /** Estimated RMSE of one reference image against the exact K: noise at `rays` / sqrt 2. */
    noiseAtRays: number;
    file: string;
  };
  depthRef: { rays: number; steps: number; variants: { label: string; thickness: number | string; rmse: number; bias: number; n: number }[] } | null;
}

export interface Summary { config: string; msPerFrame: number; msMin: number; aoGpuMs: number; rmse: number; bias: number; rmseRaw: number; biasRaw: number }

/** The accuracy targets per view: the default SSAO closes half the distance from the best peer to the floor; SAAO 8+8 is at least as accurate as the best peer. */
export interface TargetRow {
  view: string;
  /** RMSE of the depth-buffer reference with thickness R: what screen space can reach. */
  floor: number;
  bestPeer: string;
  bestPeerRmse: number;
  /** floor + 0.5 (best peer - floor) */
  ssaoTarget: number;
  ssao: { config: string; rmse: number; ok: boolean };
  saao: { config: string; rmse: number; ok: boolean };
}

export interface BenchOutput {
  meta: {
    date: string;
    quick: boolean;
    machine: { cpu: string; cores: number; memoryGiB: number; platform: string; node: string };
    chromium: string;
    webgl: string;
    gpuTimer: boolean;
    resolution: [number, number];
    frames: number;
    warmup: string;
    referenceRays: number;
    referenceSeeds: number[];
    mask: string;
    edgeJump: number;
    depthRef: { rays: number; steps: number; variants: string[]; rule: string } | null;
    url: string;
    built: boolean;
    /** HEAD, uncommitted source changes and build time of the site measured. */
    source?: { commit: string; dirty: string[]; siteBuilt: string | null; note?: string };
    seconds: number;
    pageErrors: string[];
    /** The peers (peers.html) and how their parameters were chosen; absent without peers. */
    peers?: PeerSearch;
  };
  configs: (ConfigInfo & { state: object })[];
  views: ViewResult[];
  results: RunResult[];
  summary: Summary[];
  /** Absent without peers or without the depth-buffer reference. */
  targets?: TargetRow[];
  /** The speed phase (bench/speed.ts); absent with --no-speed. */
  speed?: SpeedResult;
  checks: { ok: boolean; failures: string[] };
}

const f = (v: number, d = 3) => (Number.isFinite(v) ? v.toFixed(d) : String(v));
const sgn = (v: number, d = 3) => (Number.isFinite(v) ? (v >= 0 ? '+' : '') + v.toFixed(d) : String(v));
const ms = (v: number) => (Number.isFinite(v) ? (v >= 100 ? v.toFixed(0) : v.toFixed(1)) : String(v));

/** The accuracy targets of every view, for the default SSAO and SAAO configs given. */
export function accuracyTargets(o: Pick<BenchOutput, 'configs' | 'views' | 'results'>, ssaoConfig: string, saaoConfig: string): TargetRow[] | undefined {
  const peers = o.configs.filter((c) => c.family === 'peer');
  if (!peers.length || !o.views.every((v) => v.depthRef)) return undefined;
  const rmse = (config: string, view: string) => o.results.find((r) => r.config === config && r.view === view)?.rmse ?? NaN;
  return o.views.map((v) => {
    const floor = v.depthRef!.variants.find((x) => x.thickness === v.radius)?.rmse ?? v.depthRef!.variants[0].rmse;
    const best = peers.map((c) => ({ c, e: rmse(c.id, v.id) })).sort((a, b) => a.e - b.e)[0];
    const ssaoTarget = floor + 0.5 * (best.e - floor);
    const ssao = rmse(ssaoConfig, v.id), saao = rmse(saaoConfig, v.id);
    return {
      view: v.id, floor, bestPeer: best.c.id, bestPeerRmse: best.e, ssaoTarget,
      ssao: { config: ssaoConfig, rmse: ssao, ok: ssao <= ssaoTarget }, saao: { config: saaoConfig, rmse: saao, ok: saao <= best.e },
    };
  });
}

function table(head: string[], rows: string[][], align?: string[]): string {
  const a = align ?? head.map((_, i) => (i === 0 ? ':--' : '--:'));
  return [`| ${head.join(' | ')} |`, `| ${a.join(' | ')} |`, ...rows.map((r) => `| ${r.join(' | ')} |`)].join('\n');
}

export function markdown(o: BenchOutput): string {
  const m = o.meta;
  const [W, H] = m.resolution;
  const out: string[] = [];
  const cfg = new Map(o.configs.map((c) => [c.id, c]));
  out.push(`# SSAO / SAAO benchmark${m.quick ? ' (quick)' : ''}`, '');
  out.push(`- date: ${m.date}; took ${m.seconds} s`);
  if (m.source) out.push(`- source: HEAD ${m.source.commit}${m.source.dirty.length ? ` with uncommitted changes (${m.source.dirty.map((d) => d.trim()).join(', ')})` : ''}; site built ${m.source.siteBuilt ?? '(external URL)'}${m.source.note ? `; ${m.source.note}` : ''}`);
  out.push(`- machine: ${m.machine.cpu}, ${m.machine.cores} cores, ${m.machine.memoryGiB} GiB, ${m.machine.platform}, Node ${m.machine.node}`);
  out.push(`- browser: Chromium ${m.chromium}, WebGL2 on ${m.webgl}; GPU timer queries ${m.gpuTimer ? 'available' : 'not available'}`);
  out.push(`- resolution ${W}x${H} (device scale 1); ms per frame = median of ${m.frames} frames of \`demo.bench(1)\` (CPU + GPU, synchronised), configs interleaved; warm-up: ${m.warmup}`);
  out.push(`- reference: \`ReferenceAO\` (three-mesh-bvh ray casts, cosine-weighted, K = unoccluded fraction within R), ${m.referenceRays} rays per pixel, same camera, pixel centres and radius as the page; seeds ${m.referenceSeeds.join(' and ')} (the second only for its noise)`);
  out.push(`- error = K_method - K_ref over ${m.mask}; "K" is after the blur (\`readAO\`), "raw" before it (\`readBuffer('ao')\`)`);
  if (m.depthRef) out.push(`- depth-buffer reference: ${m.depthRef.rays} rays x ${m.depthRef.steps} steps per pixel; ${m.depthRef.rule}`);
  out.push('');

  const views = o.views;
  out.push(`## Mean over ${views.length} view${views.length > 1 ? 's' : ''}`, '');
  out.push(table(['config', 'taps/px', 'ms/frame (median)', 'ms/frame (min)', 'AO+blur GPU ms', 'RMSE', 'bias', 'RMSE raw', 'bias raw'],
    o.summary.map((s) => {
      const c = cfg.get(s.config)!, peer = c.family === 'peer';
      return [c.label, String(c.taps), ms(s.msPerFrame), ms(s.msMin), ms(s.aoGpuMs), f(s.rmse), sgn(s.bias), peer ? '-' : f(s.rmseRaw), peer ? '-' : sgn(s.biasRaw)];
    })));
  out.push('');
  if (m.peers) {
    const p = m.peers;
    out.push('## Peers at their best parameters for the same radius', '');
    out.push(`Peers run on \`peers.html\` (\`src/peers/\`) in a second tab of the same browser: the same scene (\`buildScene\`), camera (position, target, fov, the demo's near and far) and canvas size. ` +
      'A peer\'s frame is the peer as an application uses it: the lit scene with three\'s forward MeshStandardMaterial (the scene\'s point light and an ambient light), ' +
      'the peer\'s pass composited onto it, OutputPass; its "AO+blur GPU ms" is the peer\'s pass alone (its own normal/depth pre-pass for SSAOPass / GTAOPass, the beauty render for N8AO, AO, denoise, composite). ' +
      'K is the peer\'s AO buffer after its own denoise, as it is applied: SSAOPass `blurRenderTarget` (OUTPUT.Blur), GTAOPass `pdRenderTarget` (OUTPUT.Denoise), ' +
      'N8AO\'s compositor in display mode AO (black colour, no colour multiply), i.e. denoised (and at half resolution upsampled) AO ^ intensity; all three store visibility. ' +
      'SSAOPass\'s and GTAOPass\'s normal pre-pass material is made double-sided (the bunny room is a BackSide box). No raw K (before denoise) for the peers.', '');
    out.push(`Each peer's parameters: the best RMSE over a fixed grid on ${p.gridView}, relative to the view's radius R (and the depth range for SSAOPass's linear-depth thresholds), the chosen point applied to every view with that view's R:`, '');
    for (const [kind, axes] of Object.entries(p.grids)) {
      out.push(`- ${kind}: ${axes.map((a) => `${a.param} in {${a.values.join(', ')}}${a.unit === '1' ? '' : ` x ${a.unit}`}`).join('; ')}`);
    }
    out.push('');
    out.push(table(['peer', 'chosen (multiples of the units)', `params on ${p.gridView}`, 'RMSE there', 'bias there', 'grid RMSE range'],
      p.chosen.map((c) => {
        const rs = p.points.filter((x) => x.config === c.config).map((x) => x.rmse);
        return [cfg.get(c.config)?.label ?? c.config, Object.entries(c.point).map(([k, v]) => `${k} ${v}`).join(', '),
          Object.entries(c.params).map(([k, v]) => `${k} ${+v.toPrecision(4)}`).join(', '), f(c.rmse), sgn(c.bias), `${f(Math.min(...rs))} .. ${f(Math.max(...rs))}`];
      })));
    out.push('');
  }
  const floors: string[] = [];
  const meanOf = (xs: number[]) => xs.reduce((a, b) => a + b, 0) / xs.length;
  floors.push(`reference noise at ${m.referenceRays} rays (RMSE of one reference against the exact K, estimated from two seeds): ${f(meanOf(views.map((v) => v.reference.noiseAtRays)), 4)}`);
  if (views[0]?.depthRef) {
    for (let i = 0; i < views[0].depthRef.variants.length; i++) {
      const vs = views.map((v) => v.depthRef!.variants[i]);
      floors.push(`depth-buffer reference (${vs[0].label}): RMSE ${f(meanOf(vs.map((x) => x.rmse)))}, bias ${sgn(meanOf(vs.map((x) => x.bias)))}`);
    }
  }
  out.push('Floors (mean over views):', '', ...floors.map((x) => `- ${x}`), '');

  const per = (title: string, get: (r: RunResult) => string) => {
    out.push(`## ${title}`, '');
    out.push(table(['config', ...views.map((v) => v.id)], o.configs.map((c) => [c.label, ...views.map((v) => {
      const r = o.results.find((x) => x.config === c.id && x.view === v.id);
      return r ? get(r) : '-';
    })])));
    out.push('');
  };
  per('RMSE per view (K after blur)', (r) => f(r.rmse));
  if (views[0]?.depthRef) {
    out.push('Floors per view (the depth-buffer references, same mask):', '');
    out.push(table(['floor', ...views.map((v) => v.id)], views[0].depthRef.variants.map((x, i) => [`depth-buffer reference (${x.label})`, ...views.map((v) => f(v.depthRef!.variants[i].rmse))])));
    out.push('');
  }
  if (o.targets) {
    const t = o.targets;
    const lab = (id: string) => cfg.get(id)?.label ?? id;
    const mark = (ok: boolean) => (ok ? 'yes' : '**no**');
    out.push('## Accuracy targets per view', '');
    out.push(`The default SSAO (${lab(t[0].ssao.config)}) must close half the distance from the best peer down to the floor (RMSE <= floor + 0.5 x (best peer - floor)); ` +
      `${lab(t[0].saao.config)} must be at least as accurate as the best peer. Floor: the depth-buffer reference with thickness R.`, '');
    out.push(table(['view', 'floor', 'best peer', 'its RMSE', 'SSAO target', `${lab(t[0].ssao.config)}`, 'met', `${lab(t[0].saao.config)}`, 'met'],
      t.map((r) => [r.view, f(r.floor), lab(r.bestPeer), f(r.bestPeerRmse), f(r.ssaoTarget), f(r.ssao.rmse), mark(r.ssao.ok), f(r.saao.rmse), mark(r.saao.ok)])));
    out.push('', `Met on ${t.filter((r) => r.ssao.ok).length} of ${t.length} views (SSAO) and ${t.filter((r) => r.saao.ok).length} of ${t.length} (SAAO).`, '');
  }
  per('Bias per view (K after blur)', (r) => sgn(r.bias));
  per('ms per frame per view', (r) => ms(r.msPerFrame));

  const passNames = [...new Set(o.results.flatMap((r) => r.passes.map((p) => p.name)))];
  if (passNames.length) {
    out.push('## GPU ms per pass (median per view, mean over views)', '');
    out.push(table(['config', ...passNames], o.configs.map((c) => [c.label, ...passNames.map((n) => {
      const xs = o.results.filter((r) => r.config === c.id).map((r) => r.passes.find((p) => p.name === n)?.ms).filter((x): x is number => x !== undefined);
      return xs.length ? ms(meanOf(xs)) : '';
    })])));
    out.push('');
  }

  if (o.speed) out.push(...speedMarkdown(o, o.speed));

  out.push('## Views', '');
  const dnames = views[0]?.depthRef?.variants.map((v) => `depth-ref (${v.label}) RMSE / bias`) ?? [];
  out.push(table(['view', 'cam (position, target)', 'R', 'valid px', 'depth agreement median / p99', `ref noise RMSE(seed 1, seed 2) at ${Object.keys(views[0]?.reference.noise ?? {}).join(' / ')} rays`, ...dnames],
    views.map((v) => [v.id, v.cam.map((x) => +x.toFixed(3)).join(', '), String(v.radius), `${v.validPixels} (${(100 * v.validFraction).toFixed(0)} %)`,
      `${v.depthAgreement.median.toExponential(1)} / ${v.depthAgreement.p99.toExponential(1)}`,
      Object.values(v.reference.noise).map((x) => f(x, 4)).join(' / '),
      ...(v.depthRef?.variants.map((x) => `${f(x.rmse)} / ${sgn(x.bias)}`) ?? [])])));
  out.push('');

  const odd = o.results.filter((r) => r.nonFinite || r.outOfRange || r.backgroundNot1);
  if (odd.length || m.pageErrors.length) {
    out.push('## Page output anomalies', '');
    for (const r of odd) out.push(`- ${r.view} ${r.config}: ${r.nonFinite} non-finite, ${r.outOfRange} outside [0, 1], ${r.backgroundNot1} background pixels with K != 1 after blur`);
    for (const e of m.pageErrors.slice(0, 10)) out.push(`- console error: ${e}`);
    out.push('');
  }
  out.push(`## Checks: ${o.checks.ok ? 'all passed' : 'FAILED'}`, '');
  for (const x of o.checks.failures) out.push(`- ${x}`);
  return out.join('\n');
}

/** The speed phase: frame times per view, then the speed targets and the before/after rows. */
function speedMarkdown(o: BenchOutput, sp: SpeedResult): string[] {
  const out: string[] = [];
  const [W, H] = sp.size;
  const lab = new Map(sp.configs.map((c) => [c.id, c.label]));
  const at = (config: string, view: string) => sp.rows.find((r) => r.config === config && r.view === view);
  const t = (config: string, view: string) => at(config, view)?.msPerFrame ?? NaN;
  const main = o.meta.resolution.join('x');
  // errors at this size where measured (the default cameras), else from the main run
  const sized = sp.referenceRays > 0;
  const errSize = sized ? `${W}x${H}` : main;
  const err = (config: string, view: string) => (sized ? at(config, view)?.rmse : o.results.find((r) => r.config === config && r.view === view)?.rmse) ?? NaN;
  const fe = (v: number) => (Number.isFinite(v) ? f(v) : '-');
  const meanOf = (xs: number[]) => (xs.length ? xs.reduce((a, b) => a + b, 0) / xs.length : NaN);
  const meanErr = (config: string) => meanOf(o.results.filter((r) => r.config === config).map((r) => r.rmse));
  const meanErrSized = (config: string) => meanOf(sp.rows.filter((r) => r.config === config && r.rmse !== undefined).map((r) => r.rmse!));
  const def = sp.configs[0].id;
  const fulls = sp.views.filter((v) => !v.fullView);
  const halves = sp.views.filter((v) => v.fullView);
  const peers = sp.configs.filter((c) => c.peer);
  const ssaoCounts = sp.configs.filter((c) => /^ssao-\d+$/.test(c.id)).map((c) => Number(c.id.split('-')[1])).sort((a, b) => a - b);
  const saaoPairs = saaoComparisons(sp.configs.filter((c) => !c.peer).map((c) => c.id));
  const yes = (ok: boolean) => (ok ? 'yes' : '**no**');
  const x = (v: number) => (Number.isFinite(v) ? `${v.toFixed(2)}x` : '-');
  // a ratio target: the median of its pairs where they were timed (speed.ts SpeedPair),
  // else the ratio of the interleaved rows' medians; returns the ratio judged and its text
  const pairOf = (a: string, av: string, b: string, bv: string) => sp.pairs?.find((q) => q.a.config === a && q.a.view === av && q.b.config === b && q.b.view === bv);
  const iqr = (r: number[]) => `IQR ${quantile(r, 0.25).toFixed(2)}-${quantile(r, 0.75).toFixed(2)}`;
  const ratio = (a: string, av: string, b: string, bv: string): [number, string] => {
    const rows = t(a, av) / t(b, bv);
    const p = pairOf(a, av, b, bv);
    if (!p?.ratios.length) return [rows, x(rows)];
    const m = median(p.ratios);
    return [m, `${x(m)} (${iqr(p.ratios)}; rows ${x(rows)})`];
  };
  // a before/after cell's ratio to the default: paired where timed so, else the rows'
  const against = (id: string, v: string) => {
    const p = pairOf(id, v, def, v);
    return p?.ratios.length ? `${x(median(p.ratios))}, ${iqr(p.ratios)}` : x(t(id, v) / t(def, v));
  };

  out.push(`## Speed at ${W}x${H}`, '');
  out.push(`Same browser, configs interleaved (order rotated each round within the demo's and the peers' blocks, one warm-up round), median of ${sp.frames} frames of \`bench(1)\` per config and view; ` +
    `the peers in a second tab at the same size. Views: each scene's default camera; where the scene has sky, a full view (the same camera, its target lowered until at most 5 % is sky) ` +
    'and a half-sky view (the target raised until about half the image is sky). ' +
    (sized ? `Errors are measured at ${W}x${H} on the default cameras, against a ${sp.referenceRays}-ray reference at that size (one seed, so each RMSE also holds ` +
      `the reference's own noise, the same for every config).` : `Errors are from the ${main} run above (same scene and camera).`), '');
  for (const n of sp.notes) out.push(`- ${n}`);
  if (sp.notes.length) out.push('');
  out.push(table(['config', ...sp.views.map((v) => `${v.id} (sky ${(100 * v.skyFraction).toFixed(0)} %)`), 'AO GPU ms (mean)'],
    sp.configs.map((c) => [c.label, ...sp.views.map((v) => ms(t(c.id, v.id))),
      ms(sp.rows.filter((r) => r.config === c.id).reduce((a, r, _, all) => a + r.aoGpuMs / all.length, 0))])));
  out.push('');

  const rows: string[][] = [];
  for (const v of fulls) {
    if (peers.length) {
      const fastest = peers.map((p) => ({ p, ms: t(p.id, v.id) })).sort((a, b) => a.ms - b.ms)[0];
      const r = t(def, v.id) / fastest.ms;
      rows.push([v.id, `${lab.get(def)} frame vs the fastest peer (${fastest.p.label})`, '<= 0.5x', x(r), yes(r <= 0.5)]);
      const worse = peers.filter((p) => !(err(def, v.id) <= err(p.id, v.id)));
      rows.push([v.id, `${lab.get(def)} RMSE vs every peer's (${errSize})`, '<= each', `${f(err(def, v.id))} vs ${peers.map((p) => f(err(p.id, v.id))).join(' / ')}`,
        worse.length ? `**no** (${worse.map((p) => p.label).join(', ')})` : 'yes']);
    }
    const off = t('off', v.id);
    const [r2, r2Text] = ratio(def, v.id, 'off', v.id);
    rows.push([v.id, `${lab.get(def)} frame vs AO off`, '<= 2x', r2Text, yes(r2 <= 2)]);
    for (const [a, b] of saaoPairs) {
      const [rf, rfText] = ratio(a, v.id, b, v.id);
      const ra = (at(a, v.id)?.aoGpuMs ?? NaN) / (at(b, v.id)?.aoGpuMs ?? NaN);
      rows.push([v.id, `${lab.get(a)} vs ${lab.get(b)}: frame; AO passes`, '<= 0.5x', `${rfText}; ${x(ra)}; RMSE ${f(err(a, v.id))} vs ${f(err(b, v.id))}`, yes(rf <= 0.5)]);
    }
    // AO cost per step of n: linear growth means at most n2/n1. Judged on the AO passes'
    // GPU time (each pass timed by its own query), with the frame minus AO off after it:
    // a difference of two interleaved medians, which carries both their noise
    const growth: string[] = [];
    let linear = true;
    for (let i = 1; i < ssaoCounts.length; i++) {
      const a = ssaoCounts[i - 1], b = ssaoCounts[i];
      const gpu = (at(`ssao-${b}`, v.id)?.aoGpuMs ?? NaN) / (at(`ssao-${a}`, v.id)?.aoGpuMs ?? NaN);
      const g = (t(`ssao-${b}`, v.id) - off) / (t(`ssao-${a}`, v.id) - off);
      growth.push(`${a}->${b}: ${x(gpu)} (${x(g)})`);
      if (!(gpu <= b / a)) linear = false;
    }
    if (growth.length) rows.push([v.id, 'AO cost as the SSAO samples grow: AO passes\' GPU time (frame - off)', '<= n2/n1', growth.join(', '), yes(linear)]);
  }
  for (const v of halves) {
    const [r, rText] = ratio(def, v.id, def, v.fullView);
    rows.push([v.id, `${lab.get(def)} half-sky (${(100 * v.skyFraction).toFixed(0)} % sky) vs full view (${(100 * (fulls.find((u) => u.id === v.fullView)?.skyFraction ?? NaN)).toFixed(0)} %)`, '<= 0.65x', rText, yes(r <= 0.65)]);
  }
  if (sized) {
    const dv = sp.views.filter((v) => sp.rows.some((r) => r.view === v.id && r.rmse !== undefined));
    out.push(`### Error at ${W}x${H}`, '');
    out.push(`RMSE against the ${sp.referenceRays}-ray reference at this size, on the pixels of the accuracy run's mask rule.`, '');
    out.push(table(['config', ...dv.map((v) => v.id), 'mean'],
      sp.configs.filter((c) => c.id !== 'off').map((c) => [c.label, ...dv.map((v) => f(err(c.id, v.id))), f(meanErrSized(c.id))])));
    out.push('');
  }
  out.push('### Speed targets', '');
  const nPairs = Math.max(0, ...(sp.pairs ?? []).map((p) => p.ratios.length));
  if (nPairs) {
    out.push(`The ratio targets (AO off, SAAO vs SSAO 64, half-sky) and the before/after rows below are timed again as ${nPairs} pairs of their two frames, one right after the other, ` +
      'the order swapped every pair; each is judged on the median of its pairs\' ratios, shown with their interquartile range and the ratio of the rows above. ' +
      'The SAAO row adds the ratio of the AO passes\' GPU time.', '');
  }
  out.push(table(['view', 'measure', 'target', 'measured', 'met'], rows, [':--', ':--', '--:', '--:', ':--']));
  out.push('');

  const pairs = sp.configs.filter((c) => c.id.startsWith(`${def}-`));
  if (pairs.length) {
    out.push('### Before / after', '');
    out.push(`Each speed-up against the default with it undone (or the option turned on): frame time at this size per full view (the row's median), ` +
      `the ratio to the default${nPairs ? ' timed in pairs as the targets are (median, and IQR)' : ''}, and the mean RMSE ` +
      `of the ${main} run${sized ? ` and at ${W}x${H}` : ''}. A variant that is not in the ${main} run shows -.`, '');
    out.push(table(['config', ...fulls.map((v) => `${v.id} ms (x default)`), `RMSE (mean, ${main})`, ...(sized ? [`RMSE (mean, ${W}x${H})`] : [])],
      [def, ...pairs.map((c) => c.id)].map((id) => [lab.get(id) ?? id, ...fulls.map((v) => `${ms(t(id, v.id))} (${id === def ? x(1) : against(id, v.id)})`),
        fe(meanErr(id)), ...(sized ? [fe(meanErrSized(id))] : [])])));
    out.push('');
    out.push(`- render on demand: ${sp.idle.onDemand} frames and ${sp.idle.onDemandDraws} draw calls (the context's draw functions wrapped) in ${sp.idle.seconds} s with nothing changing; ${sp.idle.continuous} frames and ${sp.idle.continuousDraws} draw calls in the continuous mode`);
    const codeOn = (id: string) => {
      const r = sp.rows.filter((q) => q.config === id && q.unrolled !== undefined);
      const on = r.filter((q) => q.unrolled).map((q) => q.view);
      return !r.length ? 'not recorded' : on.length === r.length ? 'straight-line code on every view' : on.length ? `straight-line code on ${on.join(', ')}, loops elsewhere` : 'loops on every view';
    };
    // the variants whose code differs from the default's (by their setting, or by a leaked key)
    const other = pairs.filter((c) => codeOn(c.id) !== codeOn(def)).map((c) => `${lab.get(c.id)}: ${codeOn(c.id)}`);
    out.push(`- unrolled taps (window.demo.aoUnrolled() per row): ${lab.get(def)} ran ${codeOn(def)}; ` +
      (other.length ? `other code in ${other.join('; ')}` : 'every variant the same'));
    out.push('- background: the half-sky rows above (outside the meshes\' screen bounds nothing is shaded; inside, the AO stages depth-test sky pixels away against the geometry mask)');
    out.push('');
  }
  return out;
}

// ---------------------------------------------------------------- SVG

const esc = (s: string) => s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
const COLORS = { ssao: '#1f77b4', saao: '#e8710a', off: '#777', depthR: '#2a9d3a', depthInf: '#2a9d3a', point: '#7b3fb8', noise: '#999', peer: '#c0392b' };

interface Pt { config: ConfigInfo; x: number; y: number }

function niceStep(range: number, n: number): number {
  const raw = range / n, p = 10 ** Math.floor(Math.log10(raw));
  const m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

function panel(title: string, pts: Pt[], floors: { label: string; y: number; color: string; dash: string }[], x0: number, y0: number, w: number, h: number): string {
  const L = 52, R = 12, T = 26, B = 36;
  const pw = w - L - R, ph = h - T - B;
  const xs = pts.map((p) => p.x).filter((v) => v > 0 && Number.isFinite(v));
  const ys = [...pts.map((p) => p.y), ...floors.map((fl) => fl.y)].filter(Number.isFinite);
  const lx0 = Math.log10(Math.min(...xs) / 1.25), lx1 = Math.log10(Math.max(...xs) * 1.25);
  const yMax = Math.max(...ys, 1e-3) * 1.08;
  const X = (v: number) => x0 + L + ((Math.log10(v) - lx0) / (lx1 - lx0)) * pw;
  const Y = (v: number) => y0 + T + ph - (v / yMax) * ph;
  const s: string[] = [];
  s.push(`<rect x="${x0 + L}" y="${y0 + T}" width="${pw}" height="${ph}" fill="#fff" stroke="#bbb"/>`);
  s.push(`<text x="${x0 + L + pw / 2}" y="${y0 + 16}" text-anchor="middle" font-weight="bold">${esc(title)}</text>`);
  // y grid
  const ys2 = niceStep(yMax, 5);
  for (let v = 0; v <= yMax + 1e-12; v += ys2) {
    s.push(`<line x1="${x0 + L}" x2="${x0 + L + pw}" y1="${Y(v).toFixed(1)}" y2="${Y(v).toFixed(1)}" stroke="#eee"/>`);
    s.push(`<text x="${x0 + L - 4}" y="${(Y(v) + 4).toFixed(1)}" text-anchor="end">${+v.toFixed(3)}</text>`);
  }
  // x grid: 1, 2, 5 x 10^k
  for (let k = Math.floor(lx0); k <= Math.ceil(lx1); k++) {
    for (const m of [1, 2, 5]) {
      const v = m * 10 ** k, lv = Math.log10(v);
      if (lv < lx0 || lv > lx1) continue;
      s.push(`<line y1="${y0 + T}" y2="${y0 + T + ph}" x1="${X(v).toFixed(1)}" x2="${X(v).toFixed(1)}" stroke="#eee"/>`);
      s.push(`<text x="${X(v).toFixed(1)}" y="${y0 + T + ph + 14}" text-anchor="middle">${+v.toPrecision(3)}</text>`);
    }
  }
  s.push(`<text x="${x0 + L + pw / 2}" y="${y0 + h - 6}" text-anchor="middle">ms per frame (log)</text>`);
  s.push(`<text transform="translate(${x0 + 12},${y0 + T + ph / 2}) rotate(-90)" text-anchor="middle">RMSE of K</text>`);
  for (const fl of floors) {
    if (!Number.isFinite(fl.y)) continue;
    s.push(`<line x1="${x0 + L}" x2="${x0 + L + pw}" y1="${Y(fl.y).toFixed(1)}" y2="${Y(fl.y).toFixed(1)}" stroke="${fl.color}" stroke-dasharray="${fl.dash}"/>`);
    // the point-test line runs through the SSAO curve: its label goes below it, on the left
    const left = fl.color === COLORS.point;
    s.push(`<text x="${left ? x0 + L + 3 : x0 + L + pw - 3}" y="${(Y(fl.y) + (left ? 11 : -3)).toFixed(1)}" text-anchor="${left ? 'start' : 'end'}" fill="${fl.color}" font-size="9">${esc(fl.label)}</text>`);
  }
  for (const fam of ['ssao', 'saao'] as const) {
    const line = pts.filter((p) => p.config.family === fam && Number.isFinite(p.y)).sort((a, b) => a.config.samples - b.config.samples);
    if (!line.length) continue;
    s.push(`<polyline fill="none" stroke="${COLORS[fam]}" stroke-width="1.8" points="${line.map((p) => `${X(p.x).toFixed(1)},${Y(p.y).toFixed(1)}`).join(' ')}"/>`);
    for (const p of line) {
      s.push(`<circle cx="${X(p.x).toFixed(1)}" cy="${Y(p.y).toFixed(1)}" r="3" fill="${COLORS[fam]}"/>`);
      s.push(`<text x="${(X(p.x) + 4).toFixed(1)}" y="${(Y(p.y) - 4).toFixed(1)}" font-size="9" fill="${COLORS[fam]}">${p.config.samples}</text>`);
    }
  }
  for (const p of pts.filter((q) => q.config.family === 'preset' && Number.isFinite(q.y))) {
    const c = COLORS[p.config.method as 'ssao' | 'saao'];
    s.push(`<rect x="${(X(p.x) - 4).toFixed(1)}" y="${(Y(p.y) - 4).toFixed(1)}" width="8" height="8" fill="none" stroke="${c}" stroke-width="1.6"/>`);
    s.push(`<text x="${(X(p.x) + 6).toFixed(1)}" y="${(Y(p.y) + 3).toFixed(1)}" font-size="9" fill="${c}">${esc(p.config.label)}</text>`);
  }
  for (const p of pts.filter((q) => q.config.family === 'peer' && Number.isFinite(q.y))) {
    const cx = X(p.x), cy = Y(p.y);
    s.push(`<path d="M${cx},${cy - 5}L${cx + 5},${cy}L${cx},${cy + 5}L${cx - 5},${cy}Z" fill="${p.config.preset === 'half' ? '#fff' : COLORS.peer}" stroke="${COLORS.peer}" stroke-width="1.4"/>`);
    s.push(`<text x="${(cx + 7).toFixed(1)}" y="${(cy + 3).toFixed(1)}" font-size="8" fill="${COLORS.peer}">${esc(p.config.label.replace(/^three /, ''))}</text>`);
  }
  for (const p of pts.filter((q) => q.config.family === 'off' && Number.isFinite(q.y))) {
    const cx = X(p.x), cy = Y(p.y);
    s.push(`<path d="M${cx - 4},${cy - 4}L${cx + 4},${cy + 4}M${cx - 4},${cy + 4}L${cx + 4},${cy - 4}" stroke="${COLORS.off}" stroke-width="1.6"/>`);
    s.push(`<text x="${(cx + 6).toFixed(1)}" y="${(cy + 3).toFixed(1)}" font-size="9" fill="${COLORS.off}">off (K = 1)</text>`);
  }
  return s.join('\n');
}

export function svgChart(o: BenchOutput): string {
  const m = o.meta;
  const cfg = new Map(o.configs.map((c) => [c.id, c]));
  const pw = 420, ph = 290, cols = Math.min(3, o.views.length + 2);
  const panels: { title: string; pts: Pt[]; floors: { label: string; y: number; color: string; dash: string }[] }[] = [];
  const floorsOf = (vs: ViewResult[]) => {
    const avg = (xs: number[]) => xs.reduce((a, b) => a + b, 0) / xs.length;
    const fl = [{ label: `reference noise (${m.referenceRays} rays)`, y: avg(vs.map((v) => v.reference.noiseAtRays)), color: COLORS.noise, dash: '2,3' }];
    if (vs[0]?.depthRef) {
      vs[0].depthRef.variants.forEach((d, i) => fl.push({ label: `depth buffer: ${d.label}`, y: avg(vs.map((v) => v.depthRef!.variants[i].rmse)), color: i < 2 ? COLORS.depthR : COLORS.point, dash: ['6,3', '1,3', '4,2,1,2'][i] ?? '3,3' }));
    }
    return fl;
  };
  panels.push({
    title: `mean over ${o.views.length} view${o.views.length > 1 ? 's' : ''}`,
    pts: o.summary.map((s) => ({ config: cfg.get(s.config)!, x: s.msPerFrame, y: s.rmse })),
    floors: floorsOf(o.views),
  });
  for (const v of o.views) {
    panels.push({
      title: v.id,
      pts: o.results.filter((r) => r.view === v.id).map((r) => ({ config: cfg.get(r.config)!, x: r.msPerFrame, y: r.rmse })),
      floors: floorsOf([v]),
    });
  }
  const rows = Math.ceil((panels.length + 1) / cols);
  const head = 64;
  const W = cols * pw, H = head + rows * ph;
  const s: string[] = [];
  s.push(`<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}" font-family="system-ui, sans-serif" font-size="11">`);
  s.push(`<rect width="${W}" height="${H}" fill="#fafafa"/>`);
  s.push(`<text x="12" y="22" font-size="15" font-weight="bold">RMSE of K against a ray-traced reference vs. ms per frame${m.quick ? ' (quick run)' : ''}</text>`);
  s.push(`<text x="12" y="40">${esc(`${m.resolution[0]}x${m.resolution[1]}, Chromium ${m.chromium} (${m.webgl}), ${m.machine.cpu} x ${m.machine.cores} cores, ${m.date.slice(0, 10)}`)}</text>`);
  s.push(`<text x="12" y="56">${esc(`K after blur; reference ${m.referenceRays} rays/px; median of ${m.frames} frames; lower left is better`)}</text>`);
  panels.forEach((p, i) => {
    s.push(panel(p.title, p.pts, p.floors, (i % cols) * pw, head + Math.floor(i / cols) * ph, pw, ph));
  });
  // legend in the next free cell
  const li = panels.length, lx = (li % cols) * pw + 60, ly = head + Math.floor(li / cols) * ph + 40;
  const items: [string, string][] = [
    [`<line x1="0" x2="22" y1="0" y2="0" stroke="${COLORS.ssao}" stroke-width="1.8"/><circle cx="11" cy="0" r="3" fill="${COLORS.ssao}"/>`, 'SSAO (cosine kernel, bilateral blur); label = samples'],
    [`<line x1="0" x2="22" y1="0" y2="0" stroke="${COLORS.saao}" stroke-width="1.8"/><circle cx="11" cy="0" r="3" fill="${COLORS.saao}"/>`, 'SAAO (cosine, gather, Gaussian blur); label = per axis'],
    [`<rect x="7" y="-4" width="8" height="8" fill="none" stroke="${COLORS.ssao}" stroke-width="1.6"/>`, 'seed preset (seed kernel, plain blur, no gather)'],
    [`<path d="M7,-4L15,4M7,4L15,-4" stroke="${COLORS.off}" stroke-width="1.6"/>`, 'method off: the cost floor (K = 1)'],
    ...(o.configs.some((c) => c.family === 'peer') ? [[`<path d="M11,-5L16,0L11,5L6,0Z" fill="${COLORS.peer}" stroke="${COLORS.peer}"/>`, 'peers at their best grid point (hollow: half-res)'] as [string, string]] : []),
    [`<line x1="0" x2="22" y1="0" y2="0" stroke="${COLORS.depthR}" stroke-dasharray="6,3"/>`, 'depth-buffer reference, thickness R'],
    [`<line x1="0" x2="22" y1="0" y2="0" stroke="${COLORS.depthInf}" stroke-dasharray="1,3"/>`, 'depth-buffer reference, infinite thickness'],
    [`<line x1="0" x2="22" y1="0" y2="0" stroke="${COLORS.point}" stroke-dasharray="4,2,1,2"/>`, "SSAO's point test with infinitely many samples"],
    [`<line x1="0" x2="22" y1="0" y2="0" stroke="${COLORS.noise}" stroke-dasharray="2,3"/>`, 'noise of the reference itself'],
  ];
  items.forEach(([g, t], i) => {
    s.push(`<g transform="translate(${lx},${ly + i * 22})">${g}<text x="30" y="4">${esc(t)}</text></g>`);
  });
  s.push('</svg>');
  return s.join('\n') + '\n';
}
