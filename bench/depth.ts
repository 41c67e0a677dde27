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
 * when the four texels are within 5 % of each other, else the nearest texel, whose plane
 * may lie up to 0.71 of its depth step per pixel in front of the step before it occludes
 * it, and which gives no data where it is the pixel's own (as reference-depth.frag.glsl).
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
  const ortho = P[11] === 0;
  /** View position of texel (x, y) (row 0 at the top) at linear depth d, as common/gbuffer.glsl rebuilds it. */
  const viewPosition = (x: number, y: number, d: number): [number, number, number] => {
    const ndx = ((x + 0.5) / W) * 2 - 1, ndy = 1 - ((y + 0.5) / H) * 2;
    const vw = Pi[3] * ndx + Pi[7] * ndy - Pi[11] + Pi[15];
    const vx = (Pi[0] * ndx + Pi[4] * ndy - Pi[8] + Pi[12]) / vw;
    const vy = (Pi[1] * ndx + Pi[5] * ndy - Pi[9] + Pi[13]) / vw;
    const vz = (Pi[2] * ndx + Pi[6] * ndy - Pi[10] + Pi[14]) / vw;
    if (ortho) return [vx, vy, -d];
    const s = d / -vz;
    return [vx * s, vy * s, vz * s];
  };
  /** The unit G-buffer normal of pixel idx; a zero one faces the camera. */
  const unitNormal = (idx: number): [number, number, number] => {
    const nx = normal[idx * 3], ny = normal[idx * 3 + 1], nz = normal[idx * 3 + 2];
    const nl = Math.hypot(nx, ny, nz);
    return nl > 1e-6 ? [nx / nl, ny / nl, nz / nl] : [0, 0, 1];
  };
  /**
   * The buffer's surface at continuous texel coordinates (fx, fy), texel centres at
   * integers, row 0 at the top, for the pixel (x, y): its depth (0 where it gives no data)
   * and how far in front of a point there it may lie while being that point's surface.
   */
  const surface = (fx: number, fy: number, x: number, y: number): [number, number] => {
    const x0 = Math.floor(fx), y0 = Math.floor(fy);
    const ax = fx - x0, ay = fy - y0;
    const a = at(x0, y0), b = at(x0 + 1, y0), c = at(x0, y0 + 1), d = at(x0 + 1, y0 + 1);
    const lo = Math.min(a, b, c, d), hi = Math.max(a, b, c, d);
    if (lo > 0 && hi - lo <= 0.05 * lo) return [1 / ((1 - ay) * ((1 - ax) / a + ax / b) + ay * ((1 - ax) / c + ax / d)), 0];
    const tx = Math.min(W - 1, Math.max(0, Math.floor(fx + 0.5))), ty = Math.min(H - 1, Math.max(0, Math.floor(fy + 0.5)));
    // the pixel's own texel is the surface the ray leaves: no data
    if (tx === x && ty === y) return [0, 0];
    const dt = depth[ty * W + tx];
    if (!(dt > 0)) return [0, 0];
    const [qx, qy, qz] = viewPosition(tx, ty, dt);
    const [nx, ny, nz] = unitNormal(ty * W + tx);
    // aoSlopeAt (common/gbuffer.glsl): tan of the normal's angle to the view, capped at 8
    const ql = ortho ? 1 : Math.hypot(qx, qy, qz);
    const cos = Math.abs(ortho ? nz : -(nx * qx + ny * qy + nz * qz) / ql);
    const tan = Math.min(Math.sqrt(Math.max(1 - cos * cos, 0)) / Math.max(cos, 1e-3), 8);
    const slope = (tan * 2) / (P[5] * H);
    return [dt, 0.71 * slope * (ortho ? 1 : dt)];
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
      const [px, py, pz] = viewPosition(x, y, d);
      const [nx, ny, nz] = unitNormal(idx);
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
            const [db, own] = surface(sp[0] - 0.5, H - sp[1] - 0.5, x, y);
            if (!(db > 0)) continue;
            const diff = -qz - db;
            // 1e-4 of the depth: the rounding of a plane's interpolated depth is no occluder
            if (diff <= Math.max(1e-4 * -qz, own)) continue;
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
