import type * as THREE from 'three';

/**
 * The unprojection of texture coordinates as scale and offset (aoViewPosition): view xy
 * at unit depth for a perspective projection, view xy for an orthographic one. Holds for
 * the projections three's cameras build (no skew; a view offset only shifts the centre).
 */
export function viewRay(p: THREE.Matrix4, ortho: boolean, out: THREE.Vector4): THREE.Vector4 {
  const e = p.elements;
  // perspective: ndc = P00 x / -z - P20; orthographic: ndc = P00 x + P30 (and y alike)
  return ortho
    ? out.set(2 / e[0], 2 / e[5], (-1 - e[12]) / e[0], (-1 - e[13]) / e[5])
    : out.set(2 / e[0], 2 / e[5], (e[8] - 1) / e[0], (e[9] - 1) / e[5]);
}

/**
 * A length at a linear depth, in pixels of a target `height` pixels high: aoProjectedPixels
 * (common/gbuffer.glsl) on the CPU. At the frame's deepest depth, the least over its pixels.
 */
export function projectedPixels(length: number, p: THREE.Matrix4, ortho: boolean, height: number, depth: number): number {
  return length * p.elements[5] * 0.5 * height / (ortho ? 1 : depth);
}
