// The one typed state object of the demo. The URL hash, the lil-gui panel and
// window.demo all read and write it; passes only read it. Pure: no DOM, no GL.

/** reference: ray-traced ground truth (CPU, progressive); reference-depth: rays marched against the depth buffer (GPU, progressive). */
export const METHODS = ['ssao', 'saao', 'off', 'reference', 'reference-depth'] as const;

/** G-buffer formats: packed = R32F depth + RGBA8 octahedral normal (measured default), mixed = R32F depth + RGBA16F normal, half = both fp16, full = both fp32. */
export const PRECISIONS = ['packed', 'mixed', 'half', 'full'] as const;
export type Precision = (typeof PRECISIONS)[number];

/** What the error view compares against: the scene's triangles or the depth buffer. */
export const ERROR_REFS = ['scene', 'depth'] as const;
export type ErrorRef = (typeof ERROR_REFS)[number];
export type Method = (typeof METHODS)[number];

/** lit: deferred Blinn-Phong; ao: K after blur (as lighting uses it); ao-raw: K before blur; error: K - K_reference; samples: taps per pixel. */
export const VIEWS = ['lit', 'ao', 'ao-raw', 'normal', 'depth', 'albedo', 'error', 'samples'] as const;
export type View = (typeof VIEWS)[number];

/** The stress-* scenes are the numerical stress cases (tests/e2e/stress.spec.ts), to look at. */
export const SCENES = ['bunny', 'city', 'corner', 'rocks', 'stress-thin', 'stress-far', 'stress-grazing'] as const;

/**
 * When a tap counts as occluded. thickness: the depth buffer lies in front of the tap by
 * more than the bias and less than R (surfaces are taken to be R thick, as in the
 * depth-buffer reference); range: learnopengl's test, in front by more than the bias,
 * faded by smoothstep(R / |pixel depth - buffer depth|) (the seed's).
 */
export const OCCLUSION_TESTS = ['thickness', 'range'] as const;
export type OcclusionTest = (typeof OCCLUSION_TESTS)[number];

/**
 * Resolution of the AO and blur targets. half: half the render size, upsampled with depth
 * weights; auto: half where the render is at least AUTO_HALF_HEIGHT pixels tall, full
 * below. Measured (README): over the 6 accuracy views, half-res AO adds 0.008 to the mean
 * RMSE against the ray-traced reference at 320x180, 0.003 at 640x360 and 0.001 at
 * 1280x720 (silhouette pixels, a fixed count per edge, are a larger share of a small
 * image).
 */
export const AO_RESOLUTIONS = ['auto', 'full', 'half'] as const;
export type AORes = (typeof AO_RESOLUTIONS)[number];
export const AUTO_HALF_HEIGHT = 720;

/** Whether the AO stages' thickness test reads the back layer (backdepth; the range test has no use for it). */
export const backLayer = (s: DemoState): boolean => s.backdepth && s.occlusion === 'thickness';

/** Whether the page measures the error against a reference (the error view, and the split view's two sides: App.stepReference), once a second while it draws. */
export const measuresError = (s: DemoState): boolean => s.view === 'error' || s.compare !== '';

/** Whether the AO runs at half resolution for a render `height` device pixels tall. */
export function aoHalf(s: DemoState, height: number): boolean {
  return s.aoRes === 'half' || (s.aoRes === 'auto' && height >= AUTO_HALF_HEIGHT);
}

/** seed: learnopengl's random hemisphere, clustered at the centre; cosine: K's cos weighting, reaching R. */
export const KERNELS = ['cosine', 'seed'] as const;
export type Kernel = (typeof KERNELS)[number];
export type SceneId = (typeof SCENES)[number];

export interface DemoState {
  scene: SceneId;
  /** URL of a .glb/.gltf shown instead of the built-in scene ('' = none). */
  model: string;
  /** Show the model inside the seed's room (scaled to the bunny's size) rather than alone. */
  room: boolean;
  method: Method;
  view: View;
  ssaoSamples: number;
  saaoSamples: number;
  /** Distribution of the SSAO kernel (SAAO axes use the same choice). */
  kernel: Kernel;
  /** Taps per kernel direction (a short ray march), 0 = auto (raySteps); the sample counts are taps. */
  steps: number;
  /** The per-tap occlusion test. */
  occlusion: OcclusionTest;
  /** Shorter marches where R projects to few pixels (at most one tap per ray per pixel), none below one pixel. */
  adaptive: boolean;
  /** The AO stages' (SSAO's, SAAO's) rays and taps as straight-line code (a program per ray and tap count) where no pixel would take fewer taps; the loop otherwise. K is the same either way. */
  unroll: boolean;
  /** The screen-space stages shade only the screen rectangle the meshes' bounding boxes project to (screenBounds), and the AO stages only its pixels with geometry (a depth test against the geometry mask); the rest is background. */
  bounds: boolean;
  /** AO and blur resolution (AO_RESOLUTIONS): full, half, or auto by the render size (aoHalf). */
  aoRes: AORes;
  /** Formats of the G-buffer's depth and normal targets (PRECISIONS). */
  precision: Precision;
  /** The reference of the error view. */
  errorRef: ErrorRef;
  /** Split view: the method right of the divider ('' = no split). */
  compare: Method | '';
  /** Divider position, 0 (left edge) to 1 (right edge). */
  split: number;
  /** AO radius R in world units. */
  radius: number;
  /** Depth bias as a fraction of the radius (scale-invariant). */
  bias: number;
  /** Exponent applied to K in the lighting (1 = linear K). */
  power: number;
  /** Geometry-aware (depth/normal weighted) blur; off = the seed's plain blur. */
  bilateral: boolean;
  /** SAAO y pass gathers the x result at its samples (Huang et al.); off = the seed's own-pixel variant. */
  gather: boolean;
  ambient: number;
  light: [number, number, number];
  lightColor: string;
  linear: number;
  quadratic: number;
  shininess: number;
  /** Multiplies the (capped) device pixel ratio. */
  renderScale: number;
  /** Camera position and target in world units; null = frame the scene. */
  cam: [number, number, number, number, number, number] | null;
  fov: number;
  /** Camera roll about the line of sight, degrees (0 = level: the world's +y up in the view). */
  roll: number;
  /** Seed of the kernel and noise generators. */
  seed: number;
  /** How far behind its surface the depth buffer's geometry is taken to reach, as a fraction of R (the thickness test). */
  thickness: number;
  /** The thickness test reads the back layer (GeometryPass.renderBack): a surface ends at the nearest back face behind it (a pillar thinner than the thickness occludes only as deep as it is), and a solid hidden behind begins at the nearest front face there. */
  backdepth: boolean;
}

export interface Range { min: number; max: number; step: number; hint: string }

/** Numeric parameters: bounds, slider step and the hint shown in the panel. */
export const RANGES = {
  ssaoSamples: { min: 1, max: 64, step: 1, hint: 'SSAO hemisphere kernel size (seed maximum 64)' },
  saaoSamples: { min: 1, max: 32, step: 1, hint: 'SAAO samples per axis (seed maximum 32)' },
  steps: { min: 0, max: 16, step: 1, hint: 'taps per direction: samples / steps rays, each tapped at steps points out to R; 0 = auto' },
  radius: { min: 0, max: 1e6, step: 0.01, hint: 'AO radius R in world units' },
  bias: { min: 0, max: 0.5, step: 0.005, hint: 'depth bias, as a fraction of the radius' },
  thickness: { min: 0.05, max: 4, step: 0.01, hint: 'how deep a surface of the depth buffer is taken to be, as a fraction of the radius (the thickness test)' },
  power: { min: 0.1, max: 8, step: 0.05, hint: 'K^power in the ambient term (1 = linear)' },
  ambient: { min: 0, max: 2, step: 0.01, hint: 'ambient strength' },
  linear: { min: 0, max: 2, step: 0.001, hint: 'light attenuation, linear term' },
  quadratic: { min: 0, max: 2, step: 0.001, hint: 'light attenuation, quadratic term' },
  shininess: { min: 1, max: 256, step: 1, hint: 'Blinn-Phong exponent' },
  renderScale: { min: 0.25, max: 1, step: 0.05, hint: 'render resolution relative to the canvas' },
  fov: { min: 10, max: 120, step: 0.1, hint: 'vertical field of view, degrees' },
  roll: { min: -180, max: 180, step: 0.1, hint: 'camera roll about the line of sight, degrees' },
  seed: { min: 0, max: 1e6, step: 1, hint: 'seed of the kernel and noise' },
  split: { min: 0, max: 1, step: 0.001, hint: 'split view divider, left to right' },
} satisfies Record<string, Range>;
export type NumericKey = keyof typeof RANGES;

export const DEFAULTS: DemoState = {
  scene: 'bunny',
  model: '',
  room: false,
  method: 'ssao',
  view: 'lit',
  ssaoSamples: 32,
  saaoSamples: 8,
  kernel: 'cosine',
  steps: 0,
  occlusion: 'thickness',
  adaptive: true,
  unroll: true,
  bounds: true,
  aoRes: 'auto',
  precision: 'packed',
  errorRef: 'scene',
  compare: '',
  split: 0.5,
  radius: 0.5,
  bias: 0.01,
  power: 1,
  bilateral: true,
  gather: true,
  ambient: 0.8,
  light: [1.2, 2.6, 1.5],
  lightColor: '#ffffff',
  linear: 0.22,
  quadratic: 0.2,
  shininess: 32,
  renderScale: 1,
  cam: null,
  fov: 50,
  roll: 0,
  seed: 1,
  thickness: 1,
  backdepth: false,
};

/**
 * Named estimator settings. `seed` is the report's estimator: learnopengl's kernel, one
 * tap per kernel point, the plain box and Gaussian blurs, SAAO's own-pixel y pass.
 * `accurate` is the default, chosen by the benchmark against the ray-traced reference.
 */
export const PRESETS = {
  accurate: { kernel: 'cosine', occlusion: 'thickness', steps: 0, bilateral: true, gather: true, ssaoSamples: 32, saaoSamples: 8, bias: 0.01 },
  seed: { kernel: 'seed', occlusion: 'range', steps: 1, bilateral: false, gather: false, bias: 0.05 },
  fast: { kernel: 'cosine', occlusion: 'thickness', steps: 0, bilateral: true, gather: true, ssaoSamples: 16, saaoSamples: 4, bias: 0.01 },
  mobile: { kernel: 'cosine', occlusion: 'thickness', steps: 0, bilateral: true, gather: true, ssaoSamples: 16, saaoSamples: 4, bias: 0.01, renderScale: 0.5 },
} satisfies Record<string, Partial<DemoState>>;
export type PresetId = keyof typeof PRESETS;

/** The preset the state matches, or '' when it matches none. */
export function presetOf(s: DemoState): PresetId | '' {
  for (const [id, p] of Object.entries(PRESETS)) {
    if (Object.entries(p).every(([k, v]) => s[k as keyof DemoState] === v)) return id as PresetId;
  }
  return '';
}

export function clampNumber(key: NumericKey, v: number): number {
  const r: Range = RANGES[key];
  const c = Math.min(r.max, Math.max(r.min, v));
  return r.step >= 1 ? Math.round(c) : c;
}

/**
 * Taps per ray for a method: the state's `steps`, or for 0 (auto) as many as keep enough
 * directions: SSAO keeps at least 4 rays (with the 4x4 rotation tile, 64 directions per
 * blurred pixel), SAAO's slices 1 ray per axis; at most 8 taps per ray.
 */
export function raySteps(s: DemoState, method: 'ssao' | 'saao'): number {
  if (s.steps > 0) return s.steps;
  const n = s[samplesField(method)];
  return Math.min(8, Math.max(1, method === 'saao' ? n : Math.floor(n / 4)));
}

/** Kernel directions of a method: its sample count in rays of raySteps taps, the last one rounded up. */
export function rayCount(s: DemoState, method: 'ssao' | 'saao'): number {
  return Math.ceil(s[samplesField(method)] / raySteps(s, method));
}

/**
 * SSAO's rays at a pixel whose rays take `taps` taps, fewer than raySteps where R covers
 * few pixels (adaptive): half the sample count spread over rays of `taps` taps, and not
 * fewer rays than at the full taps. There a pixel's error is in its few directions more
 * than in its taps, which re-read the same few texels (README, Blur).
 */
export function spreadRays(s: DemoState, taps: number): number {
  const rays = rayCount(s, 'ssao');
  if (taps >= raySteps(s, 'ssao')) return rays;
  return Math.max(rays, Math.ceil(0.5 * s.ssaoSamples / taps));
}

/** The state field of a method's sample count: SAAO's, or SSAO's for every other method (the URL's `samples`). */
function samplesField(method: Method | ''): 'saaoSamples' | 'ssaoSamples' {
  return method === 'saao' ? 'saaoSamples' : 'ssaoSamples';
}

/** The sample count of the current method (the URL's `samples`). */
export function currentSamples(s: DemoState): number {
  return s[samplesField(s.method)];
}

export interface Parsed { state: Partial<DemoState>; notes: string[] }

const NUMBER_KEYS: Record<string, NumericKey> = {
  radius: 'radius', bias: 'bias', thickness: 'thickness', power: 'power', ambient: 'ambient', linear: 'linear',
  quadratic: 'quadratic', shininess: 'shininess', scale: 'renderScale', fov: 'fov', roll: 'roll', seed: 'seed', steps: 'steps', split: 'split',
};

/** URL keys whose value is one of a list: the state field each sets, and the list. */
const CHOICE_KEYS: Record<string, [keyof DemoState, readonly string[]]> = {
  scene: ['scene', SCENES], method: ['method', METHODS], kernel: ['kernel', KERNELS], occlusion: ['occlusion', OCCLUSION_TESTS],
  precision: ['precision', PRECISIONS], errorref: ['errorRef', ERROR_REFS], view: ['view', VIEWS], aores: ['aoRes', AO_RESOLUTIONS],
};

/** On/off URL keys, each the state field of its name ('room' goes with 'model'). */
const BOOL_KEYS = ['bilateral', 'gather', 'adaptive', 'unroll', 'bounds', 'backdepth'] as const;

/**
 * The largest magnitude of a camera or light coordinate. Its square (1e36) stays within
 * float32's range (3.4e38), so the shaders' products of positions stay finite; past about
 * 1e154 even the CPU's doubles overflow: a camera at 1e200 got NaN matrices and drew nothing.
 */
const COORDINATE_MAX = 1e18;

/** A camera or light coordinate: a number within COORDINATE_MAX (NaN and infinities are not). */
export const isCoordinate = (x: unknown): x is number => typeof x === 'number' && Math.abs(x) <= COORDINATE_MAX;

/** A link's number, NaN for none: a blank one too, which Number('') and Number(' ') read as 0. */
const linkNumber = (raw: string): number => (raw.trim() === '' ? NaN : Number(raw));

/** n coordinates (isCoordinate), comma-separated; an empty entry is none (linkNumber). */
function parseList(v: string, n: number): number[] | null {
  const parts = v.split(',').map(linkNumber);
  return parts.length === n && parts.every(isCoordinate) ? parts : null;
}

function parseBool(v: string): boolean | null {
  return v === '1' || v === 'true' ? true : v === '0' || v === 'false' ? false : null;
}

/**
 * Reads `#key=value&...`. Unknown keys and bad values are skipped with a note;
 * out-of-range numbers are clamped with a note. Never throws.
 */
export function parseHash(hash: string): Parsed {
  const state: Partial<DemoState> = {};
  const notes: string[] = [];
  const params = new URLSearchParams(hash.replace(/^#/, ''));
  let samples: number | null = null, compareSamples: number | null = null;
  // a preset comes first wherever it stands: the link's own keys override it; repeated,
  // the last one counts, as for every other key
  const preset = params.getAll('preset').at(-1) ?? null;
  if (preset !== null) {
    if (preset in PRESETS) Object.assign(state, PRESETS[preset as PresetId]);
    else notes.push(`ignored preset=${preset}`);
  }
  for (const [key, raw] of params) {
    if (key === 'preset') continue;
    const bad = () => notes.push(`ignored ${key}=${raw}`);
    // own keys only: 'constructor' or 'toString' would find Object.prototype's
    if (Object.hasOwn(NUMBER_KEYS, key)) {
      const k = NUMBER_KEYS[key];
      const v = linkNumber(raw);
      if (!Number.isFinite(v)) { bad(); continue; }
      const c = clampNumber(k, v);
      if (c !== v) notes.push(`${key}=${raw} clamped to ${c}`);
      state[k] = c;
      continue;
    }
    if (Object.hasOwn(CHOICE_KEYS, key)) {
      const [field, choices] = CHOICE_KEYS[key];
      if (choices.includes(raw)) (state as Record<string, unknown>)[field] = raw; else bad();
      continue;
    }
    if (key === 'room' || (BOOL_KEYS as readonly string[]).includes(key)) {
      const b = parseBool(raw);
      if (b === null) bad(); else state[key as 'room' | typeof BOOL_KEYS[number]] = b;
      continue;
    }
    switch (key) {
      case 'model': state.model = raw; break;
      case 'compare':
        if (raw === '' || (METHODS as readonly string[]).includes(raw)) state.compare = raw as Method | ''; else bad();
        break;
      case 'samples':
      case 'comparesamples': {
        const v = linkNumber(raw);
        if (!Number.isFinite(v)) bad(); else if (key === 'samples') samples = v; else compareSamples = v;
        break;
      }
      case 'half': {
        // the key of older links, from before aores=auto
        const b = parseBool(raw);
        if (b === null) bad(); else state.aoRes = b ? 'half' : 'full';
        break;
      }
      case 'light': {
        const l = parseList(raw, 3);
        if (l) state.light = l as DemoState['light']; else bad();
        break;
      }
      case 'color':
        if (/^#?[0-9a-fA-F]{6}$/.test(raw)) state.lightColor = '#' + raw.replace('#', '').toLowerCase(); else bad();
        break;
      case 'cam': {
        const c = parseList(raw, 6);
        if (c) state.cam = c as DemoState['cam']; else bad();
        break;
      }
      default: notes.push(`unknown key ${key}`);
    }
  }
  // the split view's side first, so that `samples` counts where both name one method
  const counts: [string, number | null, Method | '' | undefined][] = [['comparesamples', compareSamples, state.compare], ['samples', samples, state.method ?? DEFAULTS.method]];
  for (const [name, n, method] of counts) {
    if (n === null) continue;
    if (name === 'comparesamples' && method !== 'ssao' && method !== 'saao') { notes.push(`ignored comparesamples=${n}: the split view shows no SSAO or SAAO`); continue; }
    const key = samplesField(method ?? '');
    const c = clampNumber(key, n);
    if (c !== n) notes.push(`${name}=${n} clamped to ${c}`);
    state[key] = c;
  }
  return { state, notes };
}

/**
 * A number for the link: 12 significant digits, so a camera or light 1e5 from the origin
 * keeps its place to 1e-7 (6 digits moved stress-far's camera by 0.4 and changed K by up
 * to 0.42), while an orbit's 3.1999999999999997 still reads 3.2.
 */
function fmt(v: number): string {
  return String(Number(v.toPrecision(12)));
}

/** Writes the whole state (the camera only when set) as a URL hash without '#'. */
export function encodeHash(s: DemoState): string {
  const p: string[] = [];
  const put = (k: string, v: string) => p.push(`${k}=${encodeURIComponent(v).replace(/%2C/g, ',')}`);
  if (s.model) {
    put('model', s.model);
    put('room', s.room ? '1' : '0');
  }
  // a model replaces the scene
  for (const [key, [field]] of Object.entries(CHOICE_KEYS)) if (key !== 'scene' || !s.model) put(key, String(s[field]));
  put('samples', String(currentSamples(s)));
  if (s.compare) put('compare', s.compare);
  // the split view's other AO method keeps its own count
  const other = s.compare === 'saao' || s.compare === 'ssao' ? samplesField(s.compare) : null;
  if (other && other !== samplesField(s.method)) put('comparesamples', String(s[other]));
  for (const [key, k] of Object.entries(NUMBER_KEYS)) put(key, fmt(s[k]));
  for (const key of BOOL_KEYS) put(key, s[key] ? '1' : '0');
  put('light', s.light.map(fmt).join(','));
  put('color', s.lightColor.replace('#', ''));
  if (s.cam) put('cam', s.cam.map(fmt).join(','));
  return p.join('&');
}

/** The state fields whose value is one of a list (CHOICE_KEYS by field, and the split view's method or none). */
const CHOICES: Partial<Record<keyof DemoState, readonly string[]>> = {
  ...Object.fromEntries(Object.values(CHOICE_KEYS)), compare: ['', ...METHODS],
};

const coordinates = (v: unknown, n: number): v is number[] => Array.isArray(v) && v.length === n && v.every(isCoordinate);

/**
 * A value for state field `key` as the state holds it (numbers clamped, colours in
 * lower case), or undefined where it is not one: an unknown field, another type, a choice
 * off its list, a list of the wrong length or with an entry that is not a coordinate
 * (isCoordinate).
 */
function validValue(key: string, v: unknown): unknown {
  if (!Object.hasOwn(DEFAULTS, key)) return undefined;
  if (Object.hasOwn(RANGES, key)) return typeof v === 'number' && Number.isFinite(v) ? clampNumber(key as NumericKey, v) : undefined;
  const choices = CHOICES[key as keyof DemoState];
  if (choices) return typeof v === 'string' && choices.includes(v) ? v : undefined;
  switch (key) {
    case 'model': return typeof v === 'string' ? v : undefined;
    case 'light': return coordinates(v, 3) ? v : undefined;
    case 'cam': return v === null || coordinates(v, 6) ? v : undefined;
    case 'lightColor': return typeof v === 'string' && /^#[0-9a-fA-F]{6}$/.test(v) ? v.toLowerCase() : undefined;
    default: return typeof v === 'boolean' ? v : undefined;
  }
}

/**
 * Applies a partial update with clamping; returns the keys that changed. A value that is
 * not one for its field (validValue), or an unknown field, is skipped with a note in
 * `notes`, as a link's bad keys are (parseHash).
 */
export function applyPartial(s: DemoState, partial: Partial<DemoState>, notes: string[] = []): (keyof DemoState)[] {
  const changed: (keyof DemoState)[] = [];
  // setState(null) or a number: nothing to apply
  if (typeof partial !== 'object' || partial === null) { notes.push(`ignored state ${String(partial)}`); return changed; }
  for (const key of Object.keys(partial) as (keyof DemoState)[]) {
    const given = partial[key] as unknown;
    if (given === undefined) continue;
    const v = validValue(key, given);
    if (v === undefined) { notes.push(`ignored ${key}: ${JSON.stringify(given) ?? String(given)}`); continue; }
    const old = s[key] as unknown;
    if (JSON.stringify(old) === JSON.stringify(v)) continue;
    // arrays are copied in place so the panel's controllers stay bound to them
    if (Array.isArray(old) && Array.isArray(v) && old.length === v.length) old.splice(0, old.length, ...v);
    else (s as unknown as Record<string, unknown>)[key] = Array.isArray(v) ? [...v] : v;
    changed.push(key);
  }
  return changed;
}
