import { test, expect } from '@playwright/test';
import * as THREE from 'three';
import { viewRay } from '../../src/viewRay';

// aoViewPosition's rule (shaders/common/gbuffer.glsl), in TypeScript
function unproject(c: THREE.PerspectiveCamera | THREE.OrthographicCamera, u: number, v: number, depth: number): THREE.Vector3 {
  const ortho = (c as THREE.OrthographicCamera).isOrthographicCamera === true;
  const r = viewRay(c.projectionMatrix, ortho, new THREE.Vector4());
  const x = u * r.x + r.z, y = v * r.y + r.w;
  return ortho ? new THREE.Vector3(x, y, -depth) : new THREE.Vector3(x * depth, y * depth, -depth);
}

// the view position must project back to its texture coordinates, at its depth
function expectRoundTrip(c: THREE.PerspectiveCamera | THREE.OrthographicCamera): void {
  c.updateProjectionMatrix();
  for (const [u, v] of [[0, 0], [1, 1], [0.5, 0.5], [0.13, 0.91], [0.77, 0.04]]) {
    for (const depth of [c.near * 1.01, 1, 37.5, c.far * 0.99]) {
      const p = unproject(c, u, v, depth);
      const ndc = p.clone().applyMatrix4(c.projectionMatrix);
      expect(ndc.x * 0.5 + 0.5).toBeCloseTo(u, 6);
      expect(ndc.y * 0.5 + 0.5).toBeCloseTo(v, 6);
      expect(-p.z).toBe(depth);
    }
  }
}

test('perspective cameras: fovs, aspects and a view offset unproject like the inverse projection', () => {
  expectRoundTrip(new THREE.PerspectiveCamera(50, 16 / 9, 0.1, 100));
  expectRoundTrip(new THREE.PerspectiveCamera(10, 0.2, 1e-3, 1e5));
  expectRoundTrip(new THREE.PerspectiveCamera(150, 5, 0.5, 50));
  const offset = new THREE.PerspectiveCamera(60, 4 / 3, 0.1, 100);
  offset.setViewOffset(1600, 900, 300, 100, 640, 480);
  expectRoundTrip(offset);
  // against three's own inverse at one point, not only the round trip
  const c = new THREE.PerspectiveCamera(45, 2, 0.1, 100);
  c.updateProjectionMatrix();
  const p = unproject(c, 0.3, 0.8, 5);
  const q = new THREE.Vector3(0.3 * 2 - 1, 0.8 * 2 - 1, 0).applyMatrix4(c.projectionMatrixInverse);
  q.multiplyScalar(5 / -q.z);
  expect(p.distanceTo(q)).toBeLessThan(1e-9 * 5);
});

test('orthographic cameras, also off-centre, unproject like the inverse projection', () => {
  expectRoundTrip(new THREE.OrthographicCamera(-2, 2, 1, -1, 0.1, 100));
  expectRoundTrip(new THREE.OrthographicCamera(-1, 7, 3, -0.5, 0.1, 100));
});
