import { test, expect } from '@playwright/test';
import * as THREE from 'three';
import { boxesSphere, clipPlanes, coversPixels, drawnBoxes, lineOfSightDepth, reachesPastScreen, screenBounds } from '../../src/screenBounds';

/** The union of what drawnBoxes gives: empty when nothing is drawn. */
const drawnBox = (root: THREE.Object3D, layers: THREE.Layers) => drawnBoxes(root, layers).reduce((u, b) => u.union(b), new THREE.Box3());
/** clipPlanes for a camera at `eye` and the meshes under `root`. */
const planes = (eye: [number, number, number], root: THREE.Object3D) => {
  const boxes = drawnBoxes(root, new THREE.Camera().layers);
  return clipPlanes(new THREE.Vector3(...eye), boxes, boxesSphere(boxes, new THREE.Sphere()));
};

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
const bounds = (root: THREE.Object3D, c: THREE.Camera) => { root.updateMatrixWorld(); return screenBounds(root, c, new THREE.Vector4()).toArray(); };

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

test('coversPixels: whether a rectangle holds a pixel centre, its edges widened by a quarter of a pixel', () => {
  const covers = (b: [number, number, number, number], w = 4, h = 4) => coversPixels(new THREE.Vector4(...b), w, h);
  // nothing in front of the camera, and off the image at each edge (the rectangle clamped to it)
  expect(covers([0, 0, 0, 0])).toBe(false);
  expect(covers([1, 0.2, 1, 0.8])).toBe(false);
  expect(covers([0.2, 1, 0.8, 1])).toBe(false);
  expect(covers([0, 0.2, 0, 0.8])).toBe(false);
  // the whole image, and a rectangle inside one pixel around its centre (pixel 1 of 4: 0.375)
  expect(covers([0, 0, 1, 1])).toBe(true);
  expect(covers([0.37, 0.37, 0.38, 0.38])).toBe(true);
  // between two centres (0.375 and 0.625), more than a quarter of a pixel (1/16) from both
  expect(covers([0.45, 0.2, 0.55, 0.8])).toBe(false);
  // within a quarter of a pixel of a centre: counted, for the GPU's rounding
  expect(covers([0.43, 0.2, 0.55, 0.8])).toBe(true);
  expect(covers([0.45, 0.2, 0.57, 0.8])).toBe(true);
  // a pixel in x but none in y
  expect(covers([0, 0.45, 1, 0.55])).toBe(false);
  // the first and last pixel's centres (0.125 and 0.875), within a quarter pixel of the edge
  expect(covers([0, 0, 0.07, 1])).toBe(true);
  expect(covers([0.93, 0, 1, 1])).toBe(true);
  expect(covers([0, 0, 0.06, 1])).toBe(false);
  // a NaN edge: counted as covering, so no frame's AO is skipped for it
  expect(covers([NaN, 0, 1, 1])).toBe(true);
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

test('a mesh counts where it is drawn now: positions edited, an instance moved, a bone moved; not on a layer the camera does not see', () => {
  const c = camera([0, 0, 0], [0, 0, -1]);
  // each starts at the centre (the test can fail: its rectangle straddles 0.5), then moves 2 to the right
  const right = (r: number[]) => { expect(r[0]).toBeGreaterThan(0.5); expect(r[2]).toBeGreaterThan(r[0]); };
  const centred = (r: number[]) => { expect(r[0]).toBeLessThan(0.5); expect(r[2]).toBeGreaterThan(0.5); };

  // positions given new values (needsUpdate), after a box was computed for the old ones
  const edited = cube(0, 0, -5);
  centred(bounds(edited, c));
  const pos = edited.geometry.getAttribute('position') as THREE.BufferAttribute;
  for (let i = 0; i < pos.count; i++) pos.setX(i, pos.getX(i) + 2);
  pos.needsUpdate = true;
  right(bounds(edited, c));

  // an instance's matrix set again
  const instanced = new THREE.InstancedMesh(new THREE.BoxGeometry(), undefined, 1);
  instanced.position.z = -5;
  centred(bounds(instanced, c));
  instanced.setMatrixAt(0, new THREE.Matrix4().makeTranslation(2, 0, 0));
  instanced.instanceMatrix.needsUpdate = true;
  right(bounds(instanced, c));

  // a skinned box whose one bone moves, from its bind pose
  const g = new THREE.BoxGeometry();
  const n = g.getAttribute('position').count;
  g.setAttribute('skinIndex', new THREE.Uint16BufferAttribute(new Uint16Array(4 * n), 4));
  g.setAttribute('skinWeight', new THREE.Float32BufferAttribute(new Float32Array(4 * n).map((_, i) => Number(i % 4 === 0)), 4));
  const skinned = new THREE.SkinnedMesh(g);
  const bone = new THREE.Bone();
  skinned.add(bone);
  skinned.position.z = -5;
  skinned.updateMatrixWorld();
  skinned.bind(new THREE.Skeleton([bone]));
  centred(bounds(skinned, c));
  bone.position.x = 2;
  right(bounds(skinned, c));
  // its world box holds what three computes from its vertices as posed now
  skinned.updateMatrixWorld();
  skinned.computeBoundingBox();
  const posed = skinned.boundingBox!.clone().applyMatrix4(skinned.matrixWorld);
  const box = drawnBox(skinned, c.layers);
  expect(box.containsBox(posed.expandByScalar(-1e-6))).toBe(true);

  // on layer 1 only: not drawn by a camera on layer 0
  const unseen = cube(0, 0, -5);
  unseen.layers.set(1);
  expect(bounds(unseen, c)).toEqual([0, 0, 0, 0]);
});

test('drawnBoxes take what three draws: no hidden mesh nor a mesh on another layer; lines, points and sprites too', () => {
  const root = new THREE.Group();
  root.add(cube(0, 0, 0));
  const hidden = cube(50, 0, 0); hidden.visible = false;
  const unseen = cube(-50, 0, 0); unseen.layers.set(1);
  root.add(hidden, unseen);
  const layers = new THREE.Camera().layers;
  const box = drawnBox(root, layers);
  expect(box.min.toArray()).toEqual([-0.5, -0.5, -0.5]);
  expect(box.max.toArray()).toEqual([0.5, 0.5, 0.5]);
  // three draws lines, points and sprites over the lit view (OverlayPass): the clip planes hold them
  const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(0, 0, 0), new THREE.Vector3(0, 50, 0)]));
  const points = new THREE.Points(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(0, 0, 50)]));
  const sprite = new THREE.Sprite();
  sprite.position.set(-20, 0, 0);
  sprite.scale.set(2, 3, 1);
  root.add(line, points, sprite);
  const all = drawnBox(root, layers);
  expect(all.min.toArray()).toEqual([-23, -3, -3]);
  expect(all.max.toArray()).toEqual([0.5, 50, 50]);
  // nothing drawn: an empty box
  line.visible = points.visible = sprite.visible = false;
  expect(drawnBox(new THREE.Group().add(line, points, sprite), layers).isEmpty()).toBe(true);
});

test('the clip planes: a large ground, a sky dome around the scene or a far mesh does not push the near plane past the rest', () => {
  // a unit cube 4.5 from the eye (its near face): near is half that, far beyond its far side
  const scene = new THREE.Group().add(cube(0, 0, -5));
  const alone = planes([0, 0, 0], scene);
  expect(alone.near).toBeCloseTo(2.25, 12);
  expect(alone.far).toBeGreaterThan(5.5);
  // a ground 20000 wide, 1 below the eye: half the eye's height, not 1e-3 of the ground's size (14)
  const ground = cube(0, -1e4 - 1, 0, 2e4);
  expect(planes([0, 0, 0], new THREE.Group().add(cube(0, 0, -5), ground)).near).toBeCloseTo(0.5, 9);
  // a sky dome of radius 5000 around the eye (its box holds the eye): the cube's 2.25, not 1e-3 of the dome (8.7)
  const dome = new THREE.Mesh(new THREE.SphereGeometry(5000, 8, 4));
  const domed = planes([0, 0, 0], new THREE.Group().add(cube(0, 0, -5), dome));
  expect(domed.near).toBeCloseTo(2.25, 9);
  expect(domed.far).toBeGreaterThan(5000);
  // a box 1e5 away: the cube's near plane still, and a far plane past the box
  const far = planes([0, 0, 0], new THREE.Group().add(cube(0, 0, -5), cube(0, 0, -1e5)));
  expect(far.near).toBeCloseTo(2.25, 9);
  expect(far.far).toBeGreaterThan(1e5);
  // inside a room (its box holds the eye) with nothing else: 1e-3 of the room's radius
  const room = cube(0, 0, 0, 10);
  expect(planes([0, 0, 0], new THREE.Group().add(room)).near).toBeCloseTo(1e-3 * 5 * Math.sqrt(3), 12);
  // nothing drawn, or a box of no size at the eye: a finite, positive near plane below the far one
  for (const root of [new THREE.Group(), new THREE.Group().add(new THREE.Mesh(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3(), new THREE.Vector3()])))]) {
    const p = clipPlanes(new THREE.Vector3(), drawnBoxes(root, new THREE.Camera().layers), new THREE.Sphere(new THREE.Vector3(), 1));
    expect(p.near).toBeGreaterThan(0);
    expect(p.near).toBeLessThan(p.far);
  }
});

test('lineOfSightDepth: the middle of the nearest box the line of sight enters; a ground where it meets it; a box around the eye or off the line none', () => {
  const box = (min: [number, number, number], max: [number, number, number]) => new THREE.Box3(new THREE.Vector3(...min), new THREE.Vector3(...max));
  const eye = new THREE.Vector3(0, 0, 10), dir = new THREE.Vector3(0, 0, -1);
  // a unit cube at the origin: entered at 9.5, left at 10.5
  expect(lineOfSightDepth(eye, dir, [box([-0.5, -0.5, -0.5], [0.5, 0.5, 0.5])])).toBeCloseTo(10, 12);
  // the nearer of two on the line, whichever comes first in the list
  const far = box([-1, -1, -21], [1, 1, -19]), near = box([-1, -1, 3], [1, 1, 5]);
  expect(lineOfSightDepth(eye, dir, [far, near])).toBeCloseTo(6, 12);
  // a box around the eye (a room) does not count, and nothing else is on the line
  expect(lineOfSightDepth(eye, dir, [box([-50, -50, -50], [50, 50, 50])])).toBeNull();
  // a box off the line, and one behind the eye
  expect(lineOfSightDepth(eye, dir, [box([5, 5, -1], [6, 6, 1]), box([-1, -1, 11], [1, 1, 12])])).toBeNull();
  // a flat ground seen from 2 up at 45 degrees down: met 2 * sqrt(2) along the line (its
  // y slab has no thickness, and the line's x component is 0: parallel to the x slab)
  const down = new THREE.Vector3(0, -1, -1).normalize();
  expect(lineOfSightDepth(new THREE.Vector3(0, 2, 0), down, [box([-100, 0, -100], [100, 0, 100])])).toBeCloseTo(2 * Math.SQRT2, 9);
  // parallel to a slab outside it: never enters
  expect(lineOfSightDepth(new THREE.Vector3(3, 0, 10), dir, [box([-1, -1, -1], [1, 1, 1])])).toBeNull();
});

test('reachesPastScreen: a ground far wider than the eye is high, not a small one, a room around the eye or an object', () => {
  const at = (m: THREE.Mesh, eye: [number, number, number]) => { m.updateMatrixWorld(); return reachesPastScreen(m, new THREE.Vector3(...eye)); };
  const ground = (size: number) => new THREE.Mesh(new THREE.PlaneGeometry(size, size).rotateX(-Math.PI / 2));
  // 1.5 above: 2e4 and 200 wide take the plane's depth; 8 wide does not
  expect(at(ground(2e4), [0, 1.5, 5])).toBe(true);
  expect(at(ground(200), [0, 1.5, 5])).toBe(true);
  expect(at(ground(8), [0, 1.5, 5])).toBe(false);
  // the same 200-wide ground from 10 above: 20 times its distance
  expect(at(ground(200), [0, 10, 0])).toBe(false);
  // a 6-wide room with the eye 0.4 from a wall (15 times), and 0.1 from it (60 times)
  const room = new THREE.Mesh(new THREE.BoxGeometry(6, 4, 6).translate(0, 2, 0));
  expect(at(room, [2.2, 1.6, 2.6])).toBe(false);
  expect(at(room, [2.2, 1.6, 2.9])).toBe(true);
  // scaled through its matrix: a unit plane scaled 2e4
  const scaled = ground(1);
  scaled.scale.setScalar(2e4);
  expect(at(scaled, [0, 1.5, 5])).toBe(true);
  expect(at(cube(0, 0, 0), [0, 0, 5])).toBe(false);
  // an empty geometry: nothing drawn, nothing to skew
  expect(at(new THREE.Mesh(new THREE.BufferGeometry()), [0, 0, 0])).toBe(false);
});
