import GUI, { type Controller } from 'lil-gui';
import type { App, Ui } from './App';
import type { DemoApi } from './demoApi';
import { copyLink, saveAO, saveBench, savePNG } from './actions';
import { AO_RESOLUTIONS, AUTO_HALF_HEIGHT, ERROR_REFS, KERNELS, METHODS, OCCLUSION_TESTS, PRECISIONS, PRESETS, RANGES, SCENES, VIEWS, presetOf, type DemoState, type Method, type NumericKey, type PresetId, type View } from './state';

/** The seed's display modes, as (method, view) pairs. */
const SEED_MODES: Record<string, [Method, View]> = {
  'SSAO Lighting': ['ssao', 'lit'], SSAO: ['ssao', 'ao-raw'], 'SSAO Blur': ['ssao', 'ao'],
  'SAAO Lighting': ['saao', 'lit'], SAAO: ['saao', 'ao-raw'], 'SAAO Blur': ['saao', 'ao'],
  'No AO': ['off', 'lit'],
};

function modeOf(s: DemoState): string {
  return Object.entries(SEED_MODES).find(([, [m, v]]) => m === s.method && v === s.view)?.[0] ?? 'custom';
}

/**
 * The panel's table of GPU ms per pass (null: no timer): a row per pass, its name, its
 * ms and a bar of its share of their total, then the total; one row saying why when there
 * is nothing to show.
 */
function showPassTimes(table: HTMLTableElement, passes: readonly { name: string; ms: number }[] | null): void {
  const row = (name: string, ms: string, share: number | null) => {
    const tr = document.createElement('tr');
    const [n, v, bar] = [0, 1, 2].map(() => tr.appendChild(document.createElement('td')));
    n.textContent = name;
    v.textContent = ms;
    if (share !== null) bar.appendChild(document.createElement('div')).style.width = `${(100 * share).toFixed(1)}%`;
    return tr;
  };
  const total = passes?.reduce((sum, p) => sum + p.ms, 0) ?? 0;
  const rows = !passes ? [row('', 'timer unavailable', null)]
    : !passes.length ? [row('', 'waiting', null)]
    // passes that all read 0 ms, or NaN (a disjoint timer event): no total to divide by
    : [...passes.map((p) => row(p.name, p.ms.toFixed(2), total > 0 ? p.ms / total : 0)), row('total', total.toFixed(2), null)];
  const caption = document.createElement('caption');
  caption.textContent = 'GPU ms per pass';
  table.replaceChildren(caption, ...rows);
}

/** The lil-gui panel: every parameter of the state, bound to it, one route per parameter. */
export function buildGui(app: App, api: DemoApi, ui: Ui, openFile: () => void): GUI {
  const s = app.state;
  const gui = new GUI({ title: 'SSAO / SAAO' });
  // on a touch screen the open panel would cover most of the view: start it collapsed
  if (matchMedia('(pointer: coarse)').matches) gui.close();
  const edited = (key: keyof DemoState) => () => app.edited(key);
  const num = (folder: GUI, key: NumericKey, label: string): Controller => {
    const r = RANGES[key];
    const c = folder.add(s, key, r.min, r.max, r.step).name(label).onChange(edited(key));
    c.domElement.title = r.hint;
    return c;
  };
  const mode = { mode: modeOf(s), preset: presetOf(s) || 'custom' };

  const ao = gui.addFolder('Ambient occlusion');
  ao.add(mode, 'mode', [...Object.keys(SEED_MODES), 'custom']).name('seed mode').onChange((m: string) => {
    if (m in SEED_MODES) void app.setState({ method: SEED_MODES[m][0], view: SEED_MODES[m][1] });
  });
  ao.add(mode, 'preset', [...Object.keys(PRESETS), 'custom']).onChange((p: string) => {
    if (p in PRESETS) void app.setState(PRESETS[p as PresetId]);
  });
  ao.add(s, 'method', [...METHODS]).onChange(edited('method'));
  ao.add(s, 'view', [...VIEWS]).onChange(edited('view'));
  ao.add(s, 'errorRef', [...ERROR_REFS]).name('error view against').onChange(edited('errorRef'));
  ao.add(s, 'compare', ['', ...METHODS]).name('split: right side').onChange(edited('compare'));
  num(ao, 'split', 'split position');
  ao.add(s, 'kernel', [...KERNELS]).onChange(edited('kernel'));
  ao.add(s, 'occlusion', [...OCCLUSION_TESTS]).name('occlusion test').onChange(edited('occlusion'));
  num(ao, 'ssaoSamples', 'SSAO samples');
  num(ao, 'steps', 'steps per ray (0 auto)');
  num(ao, 'saaoSamples', 'SAAO samples / axis');
  const radius = num(ao, 'radius', 'radius');
  num(ao, 'bias', 'bias (× radius)');
  num(ao, 'thickness', 'thickness (× radius)');
  ao.add(s, 'backdepth').name('thickness ends at back faces').onChange(edited('backdepth'));
  num(ao, 'power', 'AO power');
  ao.add(s, 'bilateral').name('geometry-aware blur').onChange(edited('bilateral'));
  ao.add(s, 'gather').name('SAAO y gathers x').onChange(edited('gather'));
  ao.add(s, 'adaptive').name('adaptive tap count').onChange(edited('adaptive'));
  ao.add(s, 'unroll').name('unrolled taps where all are full').onChange(edited('unroll'));
  ao.add(s, 'bounds').name('skip the background (bounds, mask)').onChange(edited('bounds'));
  ao.add(s, 'aoRes', [...AO_RESOLUTIONS]).name(`AO resolution (auto: half from ${AUTO_HALF_HEIGHT} px)`).onChange(edited('aoRes'));
  ao.add(s, 'precision', [...PRECISIONS]).name('G-buffer formats').onChange(edited('precision'));
  num(ao, 'seed', 'noise seed');

  const light = gui.addFolder('Lighting');
  num(light, 'ambient', 'ambient');
  const lightAxes = (['x', 'y', 'z'] as const).map((axis, i) => light.add(s.light, i, -10, 10, 0.01).name(`light ${axis}`).onChange(edited('light')));
  light.addColor(s, 'lightColor').name('light colour').onChange(edited('lightColor'));
  num(light, 'linear', 'linear');
  num(light, 'quadratic', 'quadratic');
  num(light, 'shininess', 'shininess');

  const view = gui.addFolder('Scene and camera');
  view.add(s, 'scene', [...SCENES]).onChange(() => void app.setState({ model: '' }).then(() => app.edited('scene')));
  view.add(s, 'room').name('model in the room').onChange(edited('room'));
  num(view, 'fov', 'fov');
  num(view, 'roll', 'camera roll');
  num(view, 'renderScale', 'render scale');

  const share = gui.addFolder('Share and export');
  const buttons = {
    link: () => void copyLink(app, ui),
    png: () => void savePNG(app),
    ao: () => void saveAO(api),
    bench: () => void saveBench(app, api),
    open: openFile,
  };
  share.add(buttons, 'link').name('copy link (L)');
  share.add(buttons, 'png').name('save PNG of the view (P)');
  share.add(buttons, 'ao').name('save PNG of the AO buffer (O)');
  share.add(buttons, 'bench').name('run benchmark, save JSON');
  share.add(buttons, 'open').name('open a .glb / .gltf… (or drop one)');

  const perf = gui.addFolder('Performance');
  const stats = { continuous: app.continuous, fps: '', frame: '', aoSize: '', reference: '', error: '' };
  perf.add(stats, 'continuous').name('continuous (else on demand)').onChange((v: boolean) => { app.continuous = v; });
  perf.add(stats, 'fps').name('FPS').disable().listen();
  perf.add(stats, 'frame').name('frame (CPU)').disable().listen();
  perf.add(stats, 'aoSize').name('AO buffer').disable().listen();
  // GPU ms per pass, a row each with its share of the frame's GPU time: in one text
  // field the list ran past the panel's width after the second pass
  const passTimes = document.createElement('table');
  passTimes.className = 'pass-times';
  passTimes.title = 'GPU milliseconds per pass of the last frame that ran every pass (EXT_disjoint_timer_query_webgl2)';
  perf.$children.appendChild(passTimes);
  perf.add(stats, 'reference').name('reference rays / px').disable().listen();
  perf.add(stats, 'error').name('error vs reference').disable().listen();
  // on demand, the page draws while something changes (a reference accumulating, the
  // camera moving) and is idle otherwise: drawing if a frame came since the last refresh
  // or the loop's last tick drew one (with animation frames slower than the refresh, on a
  // slow machine or a throttled tab, it read idle in between)
  let framesSeen = app.frames;
  window.setInterval(() => {
    const drawing = app.frames !== framesSeen || app.drawing;
    framesSeen = app.frames;
    stats.fps = app.continuous ? app.fps.toFixed(1) : `on demand (${drawing ? 'drawing' : 'idle'})`;
    stats.frame = `${app.frameMs.toFixed(1)} ms`;
    const [aw, ah] = app.pipeline.aoSize;
    stats.aoSize = `${aw}×${ah}${app.pipeline.half ? ' (half)' : ''}`;
    const t = app.pipeline.timer;
    const threads = app.referenceThreads;
    const workers = threads ? ` (${threads} worker${threads > 1 ? 's' : ''})` : '';
    stats.reference = s.method.startsWith('reference') || s.view === 'error' ? `${app.referenceSamples}${workers}` : 'off';
    const e = app.error;
    stats.error = s.view === 'error' && e ? `RMSE ${e.rmse.toFixed(4)} · bias ${e.bias >= 0 ? '+' : ''}${e.bias.toFixed(4)} (${e.samples} rays)` : 'view "error" to measure';
    showPassTimes(passTimes, t.available ? t.last : null);
  }, 250);

  /** Slider ranges that depend on the scene's size follow it. */
  const fitRanges = () => {
    const r = app.sceneRadius;
    // a round step (a power of ten) so typed values like 2 stay exact
    const step = 10 ** Math.floor(Math.log10(r * 1e-3));
    radius.min(0).max(Math.min(RANGES.radius.max, r * 0.5)).step(step);
    for (const c of lightAxes) c.min(-r * 2).max(r * 2).step(step);
    for (const c of [radius, ...lightAxes]) c.updateDisplay();
  };
  fitRanges();
  app.listeners.push((changed) => {
    if (changed.includes('scene') || changed.includes('model') || changed.includes('radius')) fitRanges();
    mode.mode = modeOf(s);
    mode.preset = presetOf(s) || 'custom';
    for (const c of gui.controllersRecursive()) c.updateDisplay();
  });
  return gui;
}
