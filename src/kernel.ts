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
  const lengths = Array.from({ length: n }, (_, i) => 0.7 + 0.3 * Math.sqrt((i + r()) / n));
  for (let i = n - 1; i > 0; i--) {
    const j = Math.floor(r() * (i + 1));
    [lengths[i], lengths[j]] = [lengths[j], lengths[i]];
  }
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

/**
 * Kernel for one SAAO axis in the (axis, normal) plane of tangent space: 2D points
 * (t, z) in the unit half-disc z >= 0, sides alternating so a small n covers both
 * halves; the x pass uses (t, 0, z), the y pass (0, t, z). `cosine`: elevations with
 * the density sin(a)cos(a) of K's cos-weighted hemisphere, stratified, lengths in
 * [0.7, 1] as in cosineKernel; otherwise the seed's random elevations and clustered lengths.
 */
export function axisKernel(n: number, seed: number, cosine: boolean): Float32Array {
  const r = rng(seed ^ 0x5a5a5a5a);
  const out = new Float32Array(n * 2);
  const pairs = Math.ceil(n / 2);
  const strata = prefixStrata(pairs);
  for (let i = 0; i < n; i++) {
    const side = i % 2 === 0 ? 1 : -1;
    const u = cosine ? (strata[Math.floor(i / 2)] + r()) / pairs : r();
    const a = cosine ? Math.asin(Math.sqrt(u)) : u * Math.PI / 2;
    const s = cosine ? 0.7 + 0.3 * Math.sqrt((i + r()) / n) : Math.max(r(), 0.05) * kernelScale(i, n);
    out.set([side * Math.cos(a) * s, Math.sin(a) * s], i * 2);
  }
  return out;
}

/**
 * 4x4 rotation noise: 16 unit vectors in the tangent plane (z = 0) at stratified
 * angles k*2pi/16 + jitter, shuffled. A 4x4 box blur averages exactly one of each.
 * RGBA floats (z = 0, w = 1) for a 4x4 RGBA32F texture.
 */
export function rotationNoise(seed: number, size = 4): Float32Array {
  const r = rng(seed ^ 0x9e3779b9);
  const n = size * size;
  const angles = Array.from({ length: n }, (_, k) => ((k + r()) / n) * Math.PI * 2);
  for (let i = n - 1; i > 0; i--) {
    const j = Math.floor(r() * (i + 1));
    [angles[i], angles[j]] = [angles[j], angles[i]];
  }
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
