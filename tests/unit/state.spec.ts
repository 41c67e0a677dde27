import { test, expect } from '@playwright/test';
import { AUTO_HALF_HEIGHT, DEFAULTS, PRESETS, aoHalf, applyPartial, encodeHash, parseHash, presetOf, rayCount, spreadRays, type DemoState } from '../../src/state';

test('URL hash round trip keeps every field', () => {
  const s: DemoState = { ...structuredClone(DEFAULTS), scene: 'city', method: 'saao', view: 'ao-raw', saaoSamples: 12, radius: 0.37, bias: 0.1,
    power: 2.5, bilateral: false, gather: false, kernel: 'seed', aoRes: 'half', light: [1, -2, 3.5], lightColor: '#ff8800', cam: [1, 2, 3, 0, 0.5, -1], fov: 65, roll: -35.5, seed: 42, thickness: 0.35, renderScale: 0.5 };
  const parsed = parseHash('#' + encodeHash(s));
  expect(parsed.notes).toEqual([]);
  const back = { ...structuredClone(DEFAULTS), ...parsed.state };
  expect(back).toEqual({ ...s, ssaoSamples: DEFAULTS.ssaoSamples });
});

test('the link keeps a camera and a light far from the origin in place, and writes an orbit\'s rounding error as the number meant', () => {
  const s: DemoState = { ...structuredClone(DEFAULTS), scene: 'stress-far', light: [100002.5, 3, 100001.25], cam: [100003.2, 2.6, 100004.4, 100000.1, 0.9, 100000.3] };
  const back = parseHash('#' + encodeHash(s)).state;
  for (let i = 0; i < 6; i++) expect(Math.abs(back.cam![i] - s.cam![i])).toBeLessThan(1e-6);
  for (let i = 0; i < 3; i++) expect(Math.abs(back.light![i] - s.light[i])).toBeLessThan(1e-6);
  expect(encodeHash({ ...s, cam: [3.1999999999999997, 1, 1, 0, 0, 0] })).toContain('cam=3.2,1,1,0,0,0');
});

test('a model link keeps the model and its room flag (the scene is not written)', () => {
  const s: DemoState = { ...structuredClone(DEFAULTS), model: 'https://example.org/a b.glb', room: true };
  const parsed = parseHash('#' + encodeHash(s));
  expect(parsed.notes).toEqual([]);
  expect({ ...structuredClone(DEFAULTS), ...parsed.state }).toEqual(s);
});

test('a link\'s list with an empty entry, a blank number or a coordinate past 1e18 is skipped with a note, not read as 0', () => {
  for (const hash of ['cam=,,,,,', 'cam=3,3,3,0,0,', 'light=,,', 'cam=1e200,0,0,0,0,0', 'light=1e19,0,0', 'radius=+', 'samples=%20']) {
    const { state, notes } = parseHash('#' + hash);
    expect(state, hash).toEqual({});
    expect(notes, hash).toHaveLength(1);
  }
  expect(parseHash('#cam=1e18,-2,3.5,0,0,0&light=-1e18,0,1').state).toEqual({ cam: [1e18, -2, 3.5, 0, 0, 0], light: [-1e18, 0, 1] });
});

test('samples goes to the current method', () => {
  expect(parseHash('#method=ssao&samples=40').state.ssaoSamples).toBe(40);
  expect(parseHash('#samples=20&method=saao').state.saaoSamples).toBe(20);
});

test('unknown keys and bad values are ignored with a note; out-of-range values are clamped', () => {
  const { state, notes } = parseHash('#foo=1&method=bogus&radius=abc&samples=500&fov=1&roll=400&cam=1,2');
  expect(state.method).toBeUndefined();
  expect(state.radius).toBeUndefined();
  expect(state.cam).toBeUndefined();
  expect(state.ssaoSamples).toBe(64);
  expect(state.fov).toBe(10);
  expect(state.roll).toBe(180);
  expect(notes).toHaveLength(7);
  expect(notes.join(' ')).toContain('unknown key foo');
});

test('keys that name Object.prototype members are unknown keys, not a crash', () => {
  const { state, notes } = parseHash('#constructor=1&toString=x&hasOwnProperty=2&method=saao');
  expect(state).toEqual({ method: 'saao' });
  expect(notes).toEqual(['unknown key constructor', 'unknown key toString', 'unknown key hasOwnProperty']);
});

test('applyPartial clamps, ignores non-finite numbers and reports only real changes', () => {
  const s = structuredClone(DEFAULTS);
  const light = s.light;
  expect(applyPartial(s, { radius: DEFAULTS.radius })).toEqual([]);
  expect(applyPartial(s, { ssaoSamples: 1000, bias: NaN, light: [0, 1, 2] })).toEqual(['ssaoSamples', 'light']);
  expect(s.ssaoSamples).toBe(64);
  expect(s.bias).toBe(DEFAULTS.bias);
  expect(s.light).toBe(light);
  expect(s.light).toEqual([0, 1, 2]);
});

test('applyPartial (setState) skips what is not a value of its field, with a note, as a link\'s bad keys are', () => {
  const s = structuredClone(DEFAULTS);
  const notes: string[] = [];
  const bad = {
    method: 'bogus', scene: 'nowhere', compare: 'x', view: 3, cam: [1, 2], light: [1, 'a', 3], lightColor: 'not a colour',
    bilateral: 1, model: 5, radius: '2', nothing: 1, constructor: 2,
  } as unknown as Partial<DemoState>;
  expect(applyPartial(s, bad, notes)).toEqual([]);
  expect(s).toEqual(DEFAULTS);
  expect(notes).toHaveLength(12);
  expect(notes[0]).toBe('ignored method: "bogus"');
  // a camera with a non-finite entry is no camera, nor one so far out that its squares
  // overflow (a camera at 1e160 got NaN matrices), nor a light past float32's squares
  expect(applyPartial(s, { cam: [NaN, 0, 0, 0, 0, 0] }, notes)).toEqual([]);
  expect(applyPartial(s, { cam: [1e160, 1e160, 0, 0, 0, 0] }, notes)).toEqual([]);
  expect(applyPartial(s, { light: [1e20, 0, 0] }, notes)).toEqual([]);
  expect(applyPartial(s, { cam: [1e18, 0, 0, 0, 0, 0] })).toEqual(['cam']);
  expect(applyPartial(s, { cam: DEFAULTS.cam })).toEqual(['cam']);
  // good values of each kind go through (the colour in lower case), null clears the camera
  expect(applyPartial(s, { method: 'saao', compare: '', cam: [1, 2, 3, 0, 0, 0], lightColor: '#FF8800', room: true, model: 'a.glb' })).toEqual(['method', 'cam', 'lightColor', 'room', 'model']);
  expect(s.lightColor).toBe('#ff8800');
  expect(applyPartial(s, { cam: null })).toEqual(['cam']);
  // not an object at all: nothing, and a note
  expect(applyPartial(s, null as unknown as Partial<DemoState>, notes)).toEqual([]);
  expect(notes.at(-1)).toBe('ignored state null');
});

test('a preset in the link applies first, the link keys override it', () => {
  const { state, notes } = parseHash('#steps=3&preset=seed');
  expect(notes).toEqual([]);
  expect(state).toMatchObject({ kernel: 'seed', bilateral: false, gather: false, steps: 3 });
  expect(parseHash('#preset=nope').notes).toEqual(['ignored preset=nope']);
  // a key given twice: the last one, for the preset as for the others
  expect(parseHash('#preset=seed&radius=1&preset=fast&radius=2').state).toMatchObject({ ...PRESETS.fast, radius: 2 });
  const s = { ...structuredClone(DEFAULTS), ...PRESETS.seed };
  expect(presetOf(s)).toBe('seed');
  expect(presetOf(structuredClone(DEFAULTS))).toBe('accurate');
});

test('AO resolution: aores in the link, the older half=1/0 still read; auto is half from AUTO_HALF_HEIGHT px up', () => {
  expect(parseHash('#aores=full').state.aoRes).toBe('full');
  expect(parseHash('#half=1').state.aoRes).toBe('half');
  expect(parseHash('#half=0').state.aoRes).toBe('full');
  expect(parseHash('#aores=quarter').notes).toEqual(['ignored aores=quarter']);
  const s = structuredClone(DEFAULTS);
  expect(s.aoRes).toBe('auto');
  expect([aoHalf(s, AUTO_HALF_HEIGHT - 1), aoHalf(s, AUTO_HALF_HEIGHT)]).toEqual([false, true]);
  expect([aoHalf({ ...s, aoRes: 'full' }, 4000), aoHalf({ ...s, aoRes: 'half' }, 10)]).toEqual([false, true]);
});

test('a split view\'s link keeps the right side\'s sample count too (comparesamples)', () => {
  // once: only the left method's count was written, so the right side came back at its default
  const s: DemoState = { ...structuredClone(DEFAULTS), method: 'ssao', compare: 'saao', ssaoSamples: 24, saaoSamples: 2 };
  const hash = encodeHash(s);
  expect(hash).toContain('samples=24');
  expect(hash).toContain('comparesamples=2');
  expect({ ...structuredClone(DEFAULTS), ...parseHash('#' + hash).state }).toEqual(s);
  // the other way round, and with the reference on the left
  for (const t of [{ ...s, method: 'saao', compare: 'ssao' }, { ...s, method: 'reference', compare: 'saao' }] as DemoState[]) {
    expect({ ...structuredClone(DEFAULTS), ...parseHash('#' + encodeHash(t)).state }).toEqual(t);
  }
  // one count per method: the same method on both sides, or no AO on the right, writes none
  expect(encodeHash({ ...s, compare: 'ssao' })).not.toContain('comparesamples');
  expect(encodeHash({ ...s, compare: 'reference' })).not.toContain('comparesamples');
  expect(parseHash('#compare=off&comparesamples=3').notes).toHaveLength(1);
  expect(parseHash('#method=saao&compare=ssao&samples=3&comparesamples=99').state).toMatchObject({ saaoSamples: 3, ssaoSamples: 64 });
});

test('spreadRays: where rays take fewer taps, half the samples over more rays, never fewer rays than at the full taps', () => {
  const s: DemoState = { ...structuredClone(DEFAULTS), ssaoSamples: 32 };
  // 32 samples: 4 rays of 8 taps
  expect(rayCount(s, 'ssao')).toBe(4);
  expect([1, 2, 3, 4, 6, 8].map((t) => spreadRays(s, t))).toEqual([16, 8, 6, 4, 4, 4]);
  // an explicit steps: 8 samples in rays of 2 taps are 4 rays; 1 tap takes 4 too
  const few: DemoState = { ...s, ssaoSamples: 8, steps: 2 };
  expect([1, 2].map((t) => spreadRays(few, t))).toEqual([4, 4]);
  // 64 samples: 8 rays of 8 taps; 1 tap: 32 rays, within the kernel texture's 64
  expect(spreadRays({ ...s, ssaoSamples: 64 }, 1)).toBe(32);
});
