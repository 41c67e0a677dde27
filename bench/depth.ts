// The depth-buffer reference: K from the page's own G-buffer (depth and normals), by
// marching rays against the depth buffer. No screen-space method knows more than that
// buffer, so its error against the ray-traced reference is (close to) their floor.
import { mix32, rng } from '../src/kernel';
import type { DepthJob, DepthResult } from './jobs';


/**
 * Rays: jittered strata of the disc lifted to the hemisphere around the G-buffer normal
 * (Malley: cosine-weighted), from the G-buffer position rebuilt as common/gbuffer.glsl does.
 * 'ray' variants march `steps` jittered steps up to R; a step is occluded when the
 * buffer's surface lies in front of it by more than 1e-4 of its depth and less than the
 * thickness. A ray that leaves the screen (or passes behind the camera) is open from
 * there on. Depth between texel centres: 1/z interpolated bilinearly (exact on a plane)
 * when the four texels are within 5 % of each other, else the nearest texel.
 * 'point' variants test one point per ray exactly as common/occlusion.glsl does
 * (nearest texel, bias, range check, off-screen points left out of the average).
 */
export function runDepth(job: DepthJob): DepthResult {
  const t0 = performance.now();
  const { width: W, height: H, depth, normal, radius: R, rays, steps } = job;
  const P = job.proj, Pi = job.projInv;
  const rayVariants = job.variants.flatMap((v, i) => (v.kind === 'ray' ? [{ i, T: v.thickness }] : []));
  const pointVariants = job.variants.flatMap((v, i) => (v.kind === 'point' ? [{ i, bias: v.bias }] : []));
  const h = job.y1 - job.y0;
  const images = job.variants.map(() => new Float32Array(W * h));
  const gx = Math.max(1, Math.round(Math.sqrt(rays)));
  const gy = Math.max(1, Math.ceil(rays / gx));
  const M = gx * gy;
  const occ = new Array<boolean>(rayVariants.length);
  const open = new Float64Array(rayVariants.length);
  const pOcc = new Float64Array(pointVariants.length), pW = new Float64Array(pointVariants.length);

  const at = (x: number, y: number) => depth[Math.min(H - 1, Math.max(0, y)) * W + Math.min(W - 1, Math.max(0, x))];
  /** Buffer depth at continuous texel coordinates (fx, fy), texel centres at integers, row 0 at the top. */
  const sample = (fx: number, fy: number): number => {
    const x0 = Math.floor(fx), y0 = Math.floor(fy);
    const ax = fx - x0, ay = fy - y0;
    const a = at(x0, y0), b = at(x0 + 1, y0), c = at(x0, y0 + 1), d = at(x0 + 1, y0 + 1);
    const lo = Math.min(a, b, c, d), hi = Math.max(a, b, c, d);
    if (lo > 0 && hi - lo <= 0.05 * lo) return 1 / ((1 - ay) * ((1 - ax) / a + ax / b) + ay * ((1 - ax) / c + ax / d));
    return at(Math.round(fx), Math.round(fy));
  };
  /** Screen position of view point q: [x in pixels, y in pixels from the bottom], or null behind the camera. */
  const project = (qx: number, qy: number, qz: number): [number, number] | null => {
    const cw = P[3] * qx + P[7] * qy + P[11] * qz + P[15];
    if (cw <= 1e-20) return null;
    return [((P[0] * qx + P[4] * qy + P[8] * qz + P[12]) / cw * 0.5 + 0.5) * W, ((P[1] * qx + P[5] * qy + P[9] * qz + P[13]) / cw * 0.5 + 0.5) * H];
  };
  const smoothstep = (e0: number, e1: number, x: number) => {
    const t = Math.min(1, Math.max(0, (x - e0) / (e1 - e0)));
    return t * t * (3 - 2 * t);
  };

  for (let by = 0; by < h; by++) {
    const y = job.y0 + by;
    for (let x = 0; x < W; x++) {
      const idx = y * W + x;
      const d = depth[idx];
      if (!(d > 0)) { for (const im of images) im[by * W + x] = 1; continue; }
      const ndx = ((x + 0.5) / W) * 2 - 1, ndy = 1 - ((y + 0.5) / H) * 2;
      let vx = Pi[0] * ndx + Pi[4] * ndy - Pi[8] + Pi[12];
      let vy = Pi[1] * ndx + Pi[5] * ndy - Pi[9] + Pi[13];
      let vz = Pi[2] * ndx + Pi[6] * ndy - Pi[10] + Pi[14];
      const vw = Pi[3] * ndx + Pi[7] * ndy - Pi[11] + Pi[15];
      vx /= vw; vy /= vw; vz /= vw;
      const s = d / -vz;
      const px = vx * s, py = vy * s, pz = vz * s;
      let nx = normal[idx * 3], ny = normal[idx * 3 + 1], nz = normal[idx * 3 + 2];
      const nl = Math.hypot(nx, ny, nz);
      if (nl > 1e-6) { nx /= nl; ny /= nl; nz /= nl; } else { nx = 0; ny = 0; nz = 1; }
      // Duff et al.'s orthonormal basis
      const sign = nz >= 0 ? 1 : -1;
      const ea = -1 / (sign + nz), eb = nx * ny * ea;
      const t1x = 1 + sign * nx * nx * ea, t1y = sign * eb, t1z = -sign * nx;
      const t2x = eb, t2y = sign + ny * ny * ea, t2z = -ny;
      const random = rng(mix32((job.seed * 0x9e3779b1 + idx) >>> 0));
      const eps = 1e-3 * R;
      const ox = px + nx * eps, oy = py + ny * eps, oz = pz + nz * eps;
      open.fill(0);
      pOcc.fill(0);
      pW.fill(0);
      for (let k = 0; k < M; k++) {
        const u = ((k % gx) + random()) / gx, v = (Math.floor(k / gx) + random()) / gy;
        const r = Math.sqrt(u), phi = 2 * Math.PI * v;
        const lx = r * Math.cos(phi), ly = r * Math.sin(phi), lz = Math.sqrt(Math.max(0, 1 - u));
        const dx = lx * t1x + ly * t2x + lz * nx, dy = lx * t1y + ly * t2y + lz * ny, dz = lx * t1z + ly * t2z + lz * nz;
        const jitter = random(), len = Math.max(Math.sqrt(random()), 0.05);
        if (rayVariants.length) {
          occ.fill(false);
          let left = rayVariants.length;
          for (let j = 0; j < steps && left > 0; j++) {
            const t = (R * (j + jitter)) / steps;
            const qz = oz + dz * t;
            const sp = project(ox + dx * t, oy + dy * t, qz);
            if (!sp || !(sp[0] >= 0 && sp[0] <= W && sp[1] >= 0 && sp[1] <= H)) break;
            const db = sample(sp[0] - 0.5, H - sp[1] - 0.5);
            if (!(db > 0)) continue;
            const diff = -qz - db;
            if (diff <= 1e-4 * -qz) continue;
            for (let i = 0; i < rayVariants.length; i++) if (!occ[i] && diff < rayVariants[i].T) { occ[i] = true; left--; }
          }
          for (let i = 0; i < rayVariants.length; i++) if (!occ[i]) open[i]++;
        }
        if (pointVariants.length) {
          // the SSAO sample p + tbn * kernel * R: no offset along n
          const qz = pz + dz * len * R;
          const sp = project(px + dx * len * R, py + dy * len * R, qz);
          if (!sp || !(sp[0] >= 0 && sp[0] <= W && sp[1] >= 0 && sp[1] <= H)) continue;
          const db = at(Math.min(W - 1, Math.floor(sp[0])), H - 1 - Math.min(H - 1, Math.floor(sp[1])));
          for (let i = 0; i < pointVariants.length; i++) {
            pW[i]++;
            if (!(db > 0)) continue;
            if (db <= -qz - pointVariants[i].bias * R) pOcc[i] += smoothstep(0, 1, R / Math.max(Math.abs(d - db), 1e-6 * d));
          }
        }
      }
      for (let i = 0; i < rayVariants.length; i++) images[rayVariants[i].i][by * W + x] = open[i] / M;
      for (let i = 0; i < pointVariants.length; i++) images[pointVariants[i].i][by * W + x] = pW[i] > 0 ? 1 - pOcc[i] / pW[i] : 1;
    }
  }
  return { images, ms: performance.now() - t0 };
}
