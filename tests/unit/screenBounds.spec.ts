import { test, expect } from '@playwright/test';
import * as THREE from 'three';
import { screenBounds } from '../../src/screenBounds';

const camera = (pos: [number, number, number], target: [number, number, number]) => {
  const c = new THREE.PerspectiveCamera(50, 16 / 9, 0.1, 100);
  c.position.set(...pos);
  c.lookAt(...target);
  c.updateMatrixWorld();
  return c;
};
const cube = (x: number, y: number, z: number, size = 1) => {
  const m = new THREE.Mesh(new THREE.BoxGeometry(size, size, size));
  m.position.set(x, y, z);
  return m;
};
const bounds = (root: THREE.Object3D, c: THREE.Camera) => screenBounds(root, c, new THREE.Vector4()).toArray();

test('a cube in front of the camera bounds a centred rectangle inside the screen', () => {
  const r = bounds(cube(0, 0, 0), camera([0, 0, 5], [0, 0, 0]));
  expect(r[0]).toBeGreaterThan(0.3);
  expect(r[2]).toBeLessThan(0.7);
  expect(r[0] + r[2]).toBeCloseTo(1, 6);
  expect(r[1] + r[3]).toBeCloseTo(1, 6);
  // the nearest face, 4.5 away, is half a unit wide: its half-width in NDC is 0.5 / (4.5 tan(25°) 16/9)
  const half = 0.5 / (4.5 * Math.tan(THREE.MathUtils.degToRad(25)) * (16 / 9));
  expect(r[2] - 0.5).toBeCloseTo(half / 2, 6);
});

test('a floor reaching behind the camera is clipped at the near plane, not taken as the whole screen', () => {
  const floor = new THREE.Mesh(new THREE.BoxGeometry(20, 0.1, 20));
  floor.position.set(0, -0.05, 0);
  // standing on it, looking along it: only the lower half of the screen, up to the horizon
  const r = bounds(floor, camera([0, 1, 0], [0, 1, -5]));
  expect(r[0]).toBe(0);
  expect(r[1]).toBe(0);
  expect(r[2]).toBe(1);
  expect(r[3]).toBeLessThan(0.5);
  expect(r[3]).toBeGreaterThan(0.3);
});

test('inside a box, behind the camera, empty, NaN', () => {
  const c = camera([0, 0, 0], [0, 0, -1]);
  // the camera inside a room: the whole screen
  expect(bounds(cube(0, 0, 0, 10), c)).toEqual([0, 0, 1, 1]);
  // entirely behind the camera: nothing drawn, an empty rectangle
  const behind = bounds(cube(0, 0, 5), c);
  expect(behind[2] - behind[0] <= 0 || behind[3] - behind[1] <= 0).toBe(true);
  // an empty geometry bounds nothing
  expect(bounds(new THREE.Mesh(new THREE.BufferGeometry()), c)).toEqual([0, 0, 0, 0]);
  // NaN positions: the whole screen
  const nan = new THREE.BufferGeometry();
  nan.setAttribute('position', new THREE.Float32BufferAttribute([NaN, 0, -2, 1, 0, -2, 0, 1, -2], 3));
  expect(bounds(new THREE.Mesh(nan), c)).toEqual([0, 0, 1, 1]);
});

test('an invisible mesh does not count; a moved one counts where it now is', () => {
  const root = new THREE.Group();
  const a = cube(-2, 0, -5), b = cube(2, 0, -5);
  root.add(a, b);
  const c = camera([0, 0, 0], [0, 0, -1]);
  const both = bounds(root, c);
  b.visible = false;
  const left = bounds(root, c);
  expect(left[2]).toBeLessThan(0.5);
  expect(both[2]).toBeGreaterThan(0.5);
  a.position.x = 2;
  expect(bounds(root, c)[0]).toBeGreaterThan(0.5);
});
