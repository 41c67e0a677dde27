// Sample kernels and rotation noise, seeded so every frame and every benchmark
// run is reproducible (three's SSAOPass uses Math.random). Pure: no GL.

/** mulberry32: a small, fast 32-bit PRNG; returns floats in [0, 1). */
export function rng(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** lowbias32 (Wellons): a 32-bit integer hash that decorrelates consecutive seeds for rng. */
export function mix32(x: number): number {
  x ^= x >>> 16;
  x = Math.imul(x, 0x7feb352d);
  x ^= x >>> 15;
  x = Math.imul(x, 0x846ca68b);
  x ^= x >>> 16;
  return x >>> 0;
}

const lerp = (a: number, b: number, t: number) => a + (b - a) * t;

/** Radical inverse in base 2 (van der Corput): the bits of i mirrored after the point. */
function vanDerCorput(i: number): number {
  let x = 0;
  for (let f = 0.5; i; i >>>= 1, f /= 2) if (i & 1) x += f;
  return x;
}

/**
 * A permutation of the strata 0..n-1 in which every prefix is spread over all of them
 * (ranked by van der Corput), so the adaptive tap count, which uses only the first
 * taps of a kernel, still samples the whole hemisphere.
 */
export function prefixStrata(n: number): number[] {
  const order = Array.from({ length: n }, (_, i) => i).sort((a, b) => vanDerCorput(a) - vanDerCorput(b));
  const rank = new Array<number>(n);
  order.forEach((i, k) => { rank[i] = k; });
  return rank;
}

/** The seed's (learnopengl's) scale: samples cluster near the centre, lerp(0.1, 1, (i/n)^2). */
export function kernelScale(i: number, n: number): number {
  return lerp(0.1, 1, (i / n) ** 2);
}

/**
 * The seed's hemisphere kernel in tangent space (+z = normal): random direction with
 * x, y in [-1, 1], z in [0, 1], normalised, times a random length, times kernelScale.
 * Returns n vec3 packed in a Float32Array.
 */
export function hemisphereKernel(n: number, seed: number): Float32Array {
  const r = rng(seed);
  const out = new Float32Array(n * 3);
  for (let i = 0; i < n; i++) {
    let x = r() * 2 - 1, y = r() * 2 - 1, z = r();
    // zero-length direction: normalising it would give NaN
    const len = Math.hypot(x, y, z) || 1;
    const s = (r() * kernelScale(i, n)) / len;
    x *= s; y *= s; z *= s;
    out.set([x, y, z], i * 3);
  }
  return out;
}

/**
 * Cosine-weighted hemisphere kernel (Malley's method on a golden-angle disc, so the
 * directions are stratified and follow K's cos weighting). A tap behind the depth
 * buffer means its segment from p crossed a surface, so a tap near R tests "hit within
 * R", which is K's definition; taps inside the ball would only test shorter segments and
 * under-count occlusion. Lengths are stratified in [0.7, 1] so thin occluders that a
 * segment crosses and leaves are still caught sometimes (measured: 0.7 beat 0.5 and 1).
 */
export function cosineKernel(n: number, seed: number): Float32Array {
  const r = rng(seed);
  const out = new Float32Array(n * 3);
  const golden = Math.PI * (3 - Math.sqrt(5));
  const offset = r() * Math.PI * 2;
  const strata = prefixStrata(n);
  const lengths = shuffle(Array.from({ length: n }, (_, i) => 0.7 + 0.3 * Math.sqrt((i + r()) / n)), r);
  for (let i = 0; i < n; i++) {
    const rad = Math.sqrt((strata[i] + 0.5) / n);
    const a = offset + i * golden;
    const x = rad * Math.cos(a), y = rad * Math.sin(a);
    // a disc point on the rim has z = 0 exactly; max() keeps sqrt off negative rounding
    const z = Math.sqrt(Math.max(0, 1 - x * x - y * y));
    const l = lengths[i];
    out.set([x * l, y * l, z * l], i * 3);
  }
  return out;
}

/** Places in the 4x4 noise tile; the 4x4 box weighs each alike, SAAO's 9-tap Gaussian within 0.243-0.259 per axis. */
export const TILE_PLACES = 16;

/**
 * Kernel for one SAAO axis in the (axis, normal) plane of tangent space: 2D points
 * (t, z) in the unit half-disc z >= 0, sides alternating so a small n covers both
 * halves; the x pass uses (t, 0, z), the y pass (0, t, z). One set of n points per
 * place of the 4x4 tile, `places` sets, place-major (row aoTilePlace of the kernel
 * texture). `cosine`: elevations with the density sin(a)cos(a) of K's cos-weighted
 * hemisphere and lengths in [0.7, 1] as in cosineKernel, stratified over the n points
 * and, within each stratum, over the places: each place takes its own sub-stratum of
 * elevation and of length, in orders shuffled apart from the noise's rotations, so the
 * blur, which averages the tile, sees 16 elevations per point. With one set for every
 * place, SAAO 8 (one ray per axis) had a single elevation for the whole image, drawn by
 * the seed: its mean RMSE on the six accuracy views ran from 0.063 to 0.097 over seeds
 * 1-4 (seed 4's 68 degrees misses low occluders), against 0.061-0.066 over seeds 1-8
 * now (0.068 -> 0.061 at the default seed 1). Otherwise the seed's random elevations and
 * clustered lengths, the same set at every place.
 */
export function axisKernel(n: number, seed: number, cosine: boolean, places = 1): Float32Array {
  const r = rng(seed ^ 0x5a5a5a5a);
  const out = new Float32Array(places * n * 2);
  const put = (j: number, a: number, s: number) => out.set([(j % n) % 2 === 0 ? Math.cos(a) * s : -Math.cos(a) * s, Math.sin(a) * s], j * 2);
  if (!cosine) {
    for (let i = 0; i < n; i++) put(i, r() * Math.PI / 2, Math.max(r(), 0.05) * kernelScale(i, n));
    for (let k = 1; k < places; k++) out.copyWithin(k * n * 2, 0, n * 2);
    return out;
  }
  const pairs = Math.ceil(n / 2);
  const strata = prefixStrata(pairs);
  const elevation = shuffle(range(places), r), length = shuffle(range(places), r);
  for (let k = 0; k < places; k++) {
    for (let i = 0; i < n; i++) {
      const u = (strata[Math.floor(i / 2)] + (elevation[k] + 0.5) / places) / pairs;
      put(k * n + i, Math.asin(Math.sqrt(u)), 0.7 + 0.3 * Math.sqrt((i + (length[k] + 0.5) / places) / n));
    }
  }
  return out;
}

const range = (n: number) => Array.from({ length: n }, (_, i) => i);

/** Shuffles `a` in place (Fisher-Yates with r); returns it. */
function shuffle<T>(a: T[], r: () => number): T[] {
  for (let i = a.length - 1; i > 0; i--) {
    const j = Math.floor(r() * (i + 1));
    [a[i], a[j]] = [a[j], a[i]];
  }
  return a;
}

/**
 * 4x4 rotation noise: 16 unit vectors in the tangent plane (z = 0) at stratified
 * angles k*2pi/16 + jitter, shuffled. A 4x4 box blur averages exactly one of each.
 * RGBA floats (z = 0, w = 1) for a 4x4 RGBA32F texture.
 */
export function rotationNoise(seed: number, size = 4): Float32Array {
  const r = rng(seed ^ 0x9e3779b9);
  const n = size * size;
  const angles = shuffle(Array.from({ length: n }, (_, k) => ((k + r()) / n) * Math.PI * 2), r);
  const out = new Float32Array(n * 4);
  angles.forEach((a, i) => out.set([Math.cos(a), Math.sin(a), 0, 1], i * 4));
  return out;
}

/** A 1D blur kernel: the centre's weight, the other taps' offsets in texels and weights. */
export type BlurKernel = { centre: number; offsets: number[]; weights: number[] };

/**
 * The kernel for a bilinear-filtered input: each pair of neighbouring taps on one side
 * (offsets a, a + 1, weights w1, w2) as one fetch at a + w2 / (w1 + w2) weighing
 * w1 + w2, where the filter returns w1 and w2's mix; a tap left without a neighbour stays.
 */
export function pairedTaps(k: BlurKernel): BlurKernel {
  const offsets: number[] = [], weights: number[] = [];
  for (const side of [-1, 1]) {
    const taps = k.offsets.map((o, i) => ({ o, w: k.weights[i] })).filter((t) => Math.sign(t.o) === side).sort((a, b) => Math.abs(a.o) - Math.abs(b.o));
    for (let i = 0; i < taps.length; i += 2) {
      const [a, b] = [taps[i], taps[i + 1]];
      // bilinear filtering mixes neighbouring texels only: a tap without a neighbour stays single
      if (!b || Math.abs(b.o - a.o) !== 1) { offsets.push(a.o); weights.push(a.w); i--; continue; }
      offsets.push(a.o + (b.o - a.o) * b.w / (a.w + b.w));
      weights.push(a.w + b.w);
    }
  }
  return { centre: k.centre, offsets, weights };
}

/**
 * The kernel with its weights scaled to sum to 1, and its centre's weight nudged by a few
 * float32 steps so that the sum in the shader's order (centre, then the taps in turn),
 * rounded to float32 at each step, is exactly 1. The Gaussian over moments is not
 * normalised by a weight sum per pixel, and the learnopengl weights sum to 0.9999994:
 * K = 1 everywhere came out of its fit as 1 - 1e-4.
 */
export function unitSum(k: BlurKernel): BlurKernel {
  const total = k.weights.reduce((a, w) => a + w, k.centre);
  const weights = k.weights.map((w) => Math.fround(w / total));
  const sum = (c: number) => weights.reduce((a, w) => Math.fround(a + w), c);
  const bits = new Float32Array([k.centre / total]);
  const ulps = new Uint32Array(bits.buffer);
  // the centre (> 0) steps one float32 ulp at a time, finer than the sum's ulp near 1
  for (let i = 0; i < 64 && sum(bits[0]) !== 1; i++) ulps[0] += sum(bits[0]) < 1 ? 1 : -1;
  return { centre: bits[0], offsets: k.offsets, weights };
}
