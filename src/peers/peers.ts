// The peers the benchmark compares against: three.js SSAOPass and GTAOPass and N8AO's
// N8AOPass, with their ids, their main parameters and the grid of them the benchmark
// searches. Pure data: no DOM, no GL (bench/run.ts imports it too).

export const PEER_IDS = ['ssao16', 'ssao32', 'gtao16', 'n8ao8', 'n8ao16', 'n8ao8half', 'n8ao16half'] as const;
export type PeerId = (typeof PEER_IDS)[number];
export type PeerKind = 'ssao' | 'gtao' | 'n8ao';

export interface PeerSpec {
  id: PeerId;
  kind: PeerKind;
  label: string;
  /** SSAOPass kernelSize, GTAOPass SAMPLES, N8AO aoSamples. */
  samples: number;
  halfRes: boolean;
}

export const PEERS: Record<PeerId, PeerSpec> = {
  ssao16: { id: 'ssao16', kind: 'ssao', label: 'three SSAOPass 16', samples: 16, halfRes: false },
  ssao32: { id: 'ssao32', kind: 'ssao', label: 'three SSAOPass 32', samples: 32, halfRes: false },
  gtao16: { id: 'gtao16', kind: 'gtao', label: 'three GTAOPass 16', samples: 16, halfRes: false },
  n8ao8: { id: 'n8ao8', kind: 'n8ao', label: 'N8AO 8', samples: 8, halfRes: false },
  n8ao16: { id: 'n8ao16', kind: 'n8ao', label: 'N8AO 16', samples: 16, halfRes: false },
  n8ao8half: { id: 'n8ao8half', kind: 'n8ao', label: 'N8AO 8 half-res', samples: 8, halfRes: true },
  n8ao16half: { id: 'n8ao16half', kind: 'n8ao', label: 'N8AO 16 half-res', samples: 16, halfRes: true },
};

export function isPeerId(s: string): s is PeerId {
  return (PEER_IDS as readonly string[]).includes(s);
}

/**
 * The peers' parameters, in each peer's own units (what the page sets):
 * - SSAOPass: kernelRadius (view-space world units), minDistance and maxDistance (linear
 *   depth (z - near) / (far - near), i.e. world distance / (far - near));
 * - GTAOPass: radius and thickness (view-space world units), distanceFallOff (0..1), scale (exponent);
 * - N8AO: aoRadius (world units), distanceFalloff (relative to aoRadius), intensity (exponent on its AO).
 */
export type PeerParams = Record<string, number>;

/** One grid axis: the parameter, and its values as multiples of `unit`. */
export interface GridAxis { param: string; unit: 'R' | 'R/(far-near)' | '1'; values: number[] }

/**
 * The grid searched for each peer kind, relative to the AO radius R of the view (and, for
 * SSAOPass's depth thresholds, the depth range far - near), so one grid means the same
 * world distances on every scene. Fixed parameters are listed with a single value.
 */
export const GRIDS: Record<PeerKind, GridAxis[]> = {
  ssao: [
    { param: 'kernelRadius', unit: 'R', values: [0.75, 1, 1.5, 2, 3] },
    { param: 'maxDistance', unit: 'R/(far-near)', values: [1, 2, 4, 8] },
    { param: 'minDistance', unit: 'R/(far-near)', values: [0.01] },
  ],
  gtao: [
    { param: 'radius', unit: 'R', values: [0.75, 1, 1.5, 2, 3] },
    { param: 'thickness', unit: 'R', values: [0.5, 1, 2, 4] },
    { param: 'distanceFallOff', unit: '1', values: [0, 0.5, 1] },
    { param: 'scale', unit: '1', values: [1] },
  ],
  n8ao: [
    { param: 'aoRadius', unit: 'R', values: [0.75, 1, 1.5, 2, 3] },
    { param: 'distanceFalloff', unit: '1', values: [1, 2, 4] },
    { param: 'intensity', unit: '1', values: [1, 2, 3, 5] },
  ],
};

/** A point of the grid: each parameter's multiple of its unit. */
export type GridPoint = Record<string, number>;

export function gridPoints(kind: PeerKind): GridPoint[] {
  let pts: GridPoint[] = [{}];
  for (const a of GRIDS[kind]) pts = pts.flatMap((p) => a.values.map((v) => ({ ...p, [a.param]: v })));
  return pts;
}

/** The peer's own parameter values of a grid point, for radius R and the view's clip planes. */
export function absoluteParams(kind: PeerKind, point: GridPoint, R: number, near: number, far: number): PeerParams {
  const out: PeerParams = {};
  for (const a of GRIDS[kind]) {
    const m = point[a.param] ?? a.values[0];
    out[a.param] = a.unit === 'R' ? m * R : a.unit === 'R/(far-near)' ? (m * R) / (far - near) : m;
  }
  return out;
}
