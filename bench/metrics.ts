// Where the error is measured and how.

/** Relative depth jump between a pixel and any of its 8 neighbours that marks a discontinuity. */
export const EDGE_JUMP = 0.05;

export const MASK_RULE = `pixels that are surface in both the reference (primary hit) and the page (depth buffer > 0) ` +
  `and whose 3x3 neighbourhood in the reference's primary-hit depth is all surface with no relative depth jump ` +
  `|d_n - d| / d above ${EDGE_JUMP}; the 1-pixel image border is excluded`;

/** The pixels the error is measured over (see MASK_RULE). */
export function validMask(refDepth: Float32Array, pageDepth: Float32Array, W: number, H: number): Uint8Array {
  const m = new Uint8Array(W * H);
  for (let y = 1; y < H - 1; y++) {
    for (let x = 1; x < W - 1; x++) {
      const i = y * W + x, d = refDepth[i];
      if (!(d > 0) || !(pageDepth[i] > 0)) continue;
      let ok = true;
      for (let j = -1; j <= 1 && ok; j++) {
        for (let k = -1; k <= 1 && ok; k++) {
          const e = refDepth[i + j * W + k];
          if (!(e > 0) || Math.abs(e - d) > EDGE_JUMP * d) ok = false;
        }
      }
      if (ok) m[i] = 1;
    }
  }
  return m;
}

export interface ErrorStats { rmse: number; bias: number; n: number }

/** RMSE and mean of (a - ref) over the mask. */
export function errorStats(a: ArrayLike<number>, ref: ArrayLike<number>, mask: Uint8Array): ErrorStats {
  let s = 0, s2 = 0, n = 0;
  for (let i = 0; i < mask.length; i++) {
    if (!mask[i]) continue;
    const e = a[i] - ref[i];
    s += e; s2 += e * e; n++;
  }
  return n ? { rmse: Math.sqrt(s2 / n), bias: s / n, n } : { rmse: NaN, bias: NaN, n: 0 };
}

export function median(xs: number[]): number {
  const s = xs.filter(Number.isFinite).sort((a, b) => a - b);
  if (!s.length) return NaN;
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

export function quantile(xs: number[], q: number): number {
  const s = xs.filter(Number.isFinite).sort((a, b) => a - b);
  if (!s.length) return NaN;
  return s[Math.min(s.length - 1, Math.max(0, Math.round(q * (s.length - 1))))];
}

export const mean = (xs: number[]) => xs.reduce((a, b) => a + b, 0) / xs.length;

/** Values outside [0, 1] or not finite. */
export function outOfRange(a: ArrayLike<number>): { nonFinite: number; outside: number } {
  let nonFinite = 0, outside = 0;
  for (let i = 0; i < a.length; i++) {
    const v = a[i];
    if (!Number.isFinite(v)) nonFinite++;
    else if (v < -1e-6 || v > 1 + 1e-6) outside++;
  }
  return { nonFinite, outside };
}
