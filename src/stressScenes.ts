// Stress scenes for the numerical suite (tests/e2e/stress.spec.ts): the cases that break
// screen-space AO most easily, as built-in scenes in the panel's scene list.
import * as THREE from 'three';
import type { SceneInfo } from './scenes';

const material = () => new THREE.MeshStandardMaterial({ color: 0xd0d0d0, roughness: 0.7 });

function box(root: THREE.Group, w: number, h: number, d: number, x: number, y: number, z: number): void {
  const m = new THREE.Mesh(new THREE.BoxGeometry(w, h, d), material());
  m.position.set(x, y, z);
  root.add(m);
}

/** Plates 0.01 thick (R = 0.5) over a floor and standing on it: thinner than the radius. */
export function stressThin(): SceneInfo {
  const root = new THREE.Group();
  box(root, 12, 0.2, 12, 0, -0.1, 0);
  box(root, 3, 0.01, 3, 0, 1, 0);
  box(root, 0.005, 1.2, 2, 2, 0.6, 0);
  box(root, 2, 0.6, 0.01, -2, 0.3, 1);
  return { root, radius: 0.5, cam: [3.5, 3, 4.5, 0, 0.5, 0], light: [1, 3, 2] };
}

/** The corner scene's floor, wall and block, 1e5 units from the origin on x and z. */
export function stressFar(): SceneInfo {
  const root = new THREE.Group();
  const o = 1e5;
  box(root, 8, 0.2, 8, o, -0.1, o);
  box(root, 8, 3, 0.2, o, 1.5, o - 2.1);
  box(root, 1, 1, 1, o + 0.9, 0.5, o + 0.2);
  return { root, radius: 0.8, cam: [o + 3.2, 2.6, o + 4.4, o - 0.6, 0.4, o - 0.4], light: [o + 1.5, 2.5, o + 2] };
}

/** A long floor and a low step seen from 0.05 above the floor: grazing angles. */
export function stressGrazing(): SceneInfo {
  const root = new THREE.Group();
  box(root, 6, 0.2, 200, 0, -0.1, -90);
  box(root, 6, 0.1, 0.5, 0, 0.05, -6);
  return { root, radius: 0.5, cam: [0.3, 0.05, 2, 0.3, 0.05, -20], light: [0, 2, 0] };
}

export const STRESS_BUILDERS = { 'stress-thin': stressThin, 'stress-far': stressFar, 'stress-grazing': stressGrazing };
