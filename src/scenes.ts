import * as THREE from 'three';
import bunny from 'bunny';
import type { SceneId } from './state';
import { rng } from './kernel';
import { materialsOf } from './signature';
import { STRESS_BUILDERS } from './stressScenes';
import { WORLD_UP } from './controls';

/** A loaded scene: its root plus the defaults that suit its scale. */
export interface SceneInfo {
  root: THREE.Group;
  /** Suggested AO radius, world units. */
  radius: number;
  cam: [number, number, number, number, number, number];
  light: [number, number, number];
}

const mat = (color: number, roughness = 0.6, side: THREE.Side = THREE.FrontSide) => new THREE.MeshStandardMaterial({ color, roughness, side });

function mesh(geometry: THREE.BufferGeometry, material: THREE.Material, x = 0, y = 0, z = 0): THREE.Mesh {
  const m = new THREE.Mesh(geometry, material);
  m.position.set(x, y, z);
  return m;
}

/** The Stanford bunny (the `bunny` package: a real scan), feet at y = 0, `height` tall. */
export function bunnyGeometry(height: number): THREE.BufferGeometry {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(bunny.positions.flat(), 3));
  g.setIndex(bunny.cells.flat());
  g.computeBoundingBox();
  const b = g.boundingBox!;
  const s = height / (b.max.y - b.min.y);
  g.translate(-(b.min.x + b.max.x) / 2, -b.min.y, -(b.min.z + b.max.z) / 2);
  g.scale(s, s, s);
  g.computeVertexNormals();
  return g;
}

/** The room's inside: 6 x 4 x 6 with its floor at y = 0. */
const ROOM = new THREE.Box3(new THREE.Vector3(-3, 0, -3), new THREE.Vector3(3, 4, 3));

/** The seed's cube: the room (ROOM) seen from inside. */
function room(): THREE.Mesh {
  const size = ROOM.getSize(new THREE.Vector3()), centre = ROOM.getCenter(new THREE.Vector3());
  const r = mesh(new THREE.BoxGeometry(size.x, size.y, size.z), mat(0xd8d2c8, 0.8, THREE.BackSide), centre.x, centre.y, centre.z);
  r.name = 'room';
  return r;
}

/** Size of the room's occupant: the bunny's height, and at most this wide. */
const OCCUPANT = { height: 1.8, width: 3.6 };
/** The room's defaults, made for an occupant of OCCUPANT's size. */
const ROOM_VIEW = { radius: 0.8, light: [1.2, 2.6, 1.5] as [number, number, number] };

/** The seed's scene: a model inside a cube (the bunny stands in for the cat). */
function bunnyRoom(): SceneInfo {
  const root = new THREE.Group();
  const b = mesh(bunnyGeometry(OCCUPANT.height), mat(0xe6e0f0, 0.4));
  b.name = 'bunny';
  root.add(room(), b);
  return { root, ...ROOM_VIEW, cam: [2.2, 1.6, 2.6, 0, 0.7, 0] };
}

/**
 * Puts a loaded model in the seed's room in place of the bunny: scaled to the bunny's
 * height (or the room's width, if flatter), standing on the floor at the centre, and
 * framed by the camera.
 */
export function modelInRoom(model: THREE.Object3D, fovDeg: number, aspect: number): SceneInfo {
  const box = new THREE.Box3().setFromObject(model);
  const size = box.getSize(new THREE.Vector3());
  const s = Math.min(OCCUPANT.height / size.y, OCCUPANT.width / Math.max(size.x, size.z));
  const occupant = new THREE.Group();
  occupant.name = 'occupant';
  occupant.add(model);
  // an empty or zero-size model would scale by Infinity (or NaN): leave it as it is
  if (!box.isEmpty() && Number.isFinite(s) && s > 0) {
    occupant.scale.setScalar(s);
    const c = box.getCenter(new THREE.Vector3());
    occupant.position.set(-c.x * s, -box.min.y * s, -c.z * s);
  }
  const root = new THREE.Group();
  root.add(room(), occupant);
  return { root, ...ROOM_VIEW, cam: insideRoom(frameObject(occupant, fovDeg, aspect).cam) };
}

/**
 * A camera moved towards its target until it stands 0.2 inside the room's walls. Framed
 * from its bounding sphere alone, a wide occupant's camera stood outside the room (at
 * about (2.9, 2.7, 5.2)), where the BackSide near walls are culled by the rasteriser but
 * traced by the reference: the walls' edges read too bright (SSAO bias +0.067).
 */
function insideRoom([px, py, pz, tx, ty, tz]: SceneInfo['cam']): SceneInfo['cam'] {
  const lo = ROOM.min.clone().addScalar(0.2), hi = ROOM.max.clone().addScalar(-0.2);
  const eye = [px, py, pz], target = [tx, ty, tz];
  let t = 1;
  for (let a = 0; a < 3; a++) {
    const d = eye[a] - target[a];
    const wall = d > 0 ? hi.getComponent(a) : lo.getComponent(a);
    // a target within 0.2 of a wall would give a negative t, a camera behind the target: 0 at least
    if (d !== 0) t = Math.min(t, Math.max(0, (wall - target[a]) / d));
  }
  return [tx + (px - tx) * t, ty + (py - ty) * t, tz + (pz - tz) * t, tx, ty, tz];
}

/** Many crevices (the seed's future work): a city of tightly packed blocks, stairs, spheres in gaps. */
function city(): SceneInfo {
  const root = new THREE.Group();
  const r = rng(7);
  root.add(mesh(new THREE.BoxGeometry(14, 0.2, 14), mat(0xb8b8b0), 0, -0.1, 0));
  const box = new THREE.BoxGeometry(1, 1, 1);
  const colors = [0xc9b8a0, 0xa8b8c8, 0xc8c8c8, 0xb0c4a8];
  for (let i = -3; i <= 3; i++) {
    for (let j = -3; j <= 3; j++) {
      if ((i + j) % 4 === 0 && r() < 0.5) {
        root.add(mesh(new THREE.SphereGeometry(0.45, 32, 16), mat(0xe0d0c0, 0.3), i * 1.2, 0.45, j * 1.2));
        continue;
      }
      const h = 0.3 + r() * 2.2;
      const b = mesh(box, mat(colors[Math.floor(r() * colors.length)]), i * 1.2, h / 2, j * 1.2);
      b.scale.set(1, h, 1);
      b.rotation.y = (r() - 0.5) * 0.3;
      root.add(b);
    }
  }
  for (let k = 0; k < 8; k++) {
    const step = mesh(box, mat(0xd0c8b8), 5.2, 0.15 + k * 0.15, -3 + k * 0.35);
    step.scale.set(1.2, 0.3 + k * 0.3, 0.35);
    step.position.y = step.scale.y / 2;
    root.add(step);
  }
  root.add(mesh(new THREE.TorusKnotGeometry(0.8, 0.28, 160, 24), mat(0xd8a878, 0.35), -5.2, 1.3, 4.6));
  return { root, radius: 0.6, cam: [7.5, 6.5, 9, 0, 0.5, 0], light: [2, 6, 3] };
}

/** A floor, two walls meeting in an inside corner, a box and a sphere: the simple cases. */
function corner(): SceneInfo {
  const root = new THREE.Group();
  const wall = mat(0xd8d8d8, 0.8);
  root.add(mesh(new THREE.BoxGeometry(8, 0.2, 8), wall, 0, -0.1, 0));
  root.add(mesh(new THREE.BoxGeometry(8, 3, 0.2), wall, 0, 1.5, -2.1));
  root.add(mesh(new THREE.BoxGeometry(0.2, 3, 8), wall, -2.1, 1.5, 0));
  root.add(mesh(new THREE.BoxGeometry(1, 1, 1), mat(0xc8a080), 0.9, 0.5, 0.2));
  root.add(mesh(new THREE.SphereGeometry(0.6, 48, 24), mat(0x90a8c8, 0.3), -0.5, 0.6, 1.3));
  return { root, radius: 0.8, cam: [3.2, 2.6, 4.4, -0.6, 0.4, -0.4], light: [1.5, 2.5, 2] };
}

/**
 * Organic contacts: rocks (icosahedra with bumpy surfaces) half sunk into a floor, in
 * piles that touch and overlap, and two slabs leaning on them. Made after the defaults
 * were set, as a scene none of them was chosen on (README: the benchmark on it).
 */
function rocks(): SceneInfo {
  const root = new THREE.Group();
  const r = rng(11);
  root.add(mesh(new THREE.BoxGeometry(10, 0.2, 10), mat(0xb8b0a4, 0.8), 0, -0.1, 0));
  const stone = [0xa8a49c, 0x98a0a8, 0xb4aa98];
  for (let k = 0; k < 36; k++) {
    // in three piles, the first rocks of each the largest
    const pile = k % 3, a = (pile * 2 * Math.PI) / 3 + 0.4, d = 0.4 + r() * 1.3 * Math.sqrt(k / 36);
    const size = 0.25 + 0.65 * r() * (1 - k / 50);
    const g = new THREE.IcosahedronGeometry(size, 3);
    // the same bump at the same point (PolyhedronGeometry repeats a vertex per face): no cracks
    const [f1, f2, f3] = [r() * 6, r() * 6, r() * 6];
    const pos = g.getAttribute('position');
    for (let i = 0; i < pos.count; i++) {
      const x = pos.getX(i) / size, y = pos.getY(i) / size, z = pos.getZ(i) / size;
      const bump = 1 + 0.22 * Math.sin(3.1 * x + f1) * Math.sin(2.7 * y + f2) * Math.sin(3.3 * z + f3);
      pos.setXYZ(i, pos.getX(i) * bump, pos.getY(i) * bump * 0.75, pos.getZ(i) * bump);
    }
    g.computeVertexNormals();
    const m = mesh(g, mat(stone[Math.floor(r() * 3)], 0.9), 2.2 * Math.cos(a) + d * Math.cos(a + k), size * 0.35, 2.2 * Math.sin(a) + d * Math.sin(a + k));
    m.rotation.set(r() * 0.6, r() * Math.PI * 2, r() * 0.6);
    root.add(m);
  }
  for (const [x, z, yaw] of [[0.2, 0.1, 0.5], [-1.6, 1.9, 2.2]]) {
    const slab = mesh(new THREE.BoxGeometry(2.2, 0.08, 0.9), mat(0xc8c0b0, 0.7), x, 0.55, z);
    slab.rotation.set(0, yaw, 0.45);
    root.add(slab);
  }
  return { root, radius: 0.5, cam: [3.3, 2.4, 3.9, 0, 0.25, 0], light: [1, 4, 2] };
}

const BUILDERS: Record<SceneId, () => SceneInfo> = { bunny: bunnyRoom, city, corner, rocks, ...STRESS_BUILDERS };

export function buildScene(id: SceneId): SceneInfo {
  return BUILDERS[id]();
}

/** Frees every geometry, material and texture under `root`. */
export function disposeTree(root: THREE.Object3D): void {
  const done = new Set<{ dispose(): void }>();
  const free = (x: { dispose(): void } | null | undefined) => {
    if (x && !done.has(x)) { done.add(x); x.dispose(); }
  };
  root.traverse((o) => {
    const m = o as THREE.Mesh;
    if (!m.isMesh) return;
    free(m.geometry);
    for (const material of materialsOf(m)) {
      // isTexture, not instanceof: a texture made by another copy of three.js is one too
      for (const v of Object.values(material)) if ((v as THREE.Texture | null)?.isTexture) free(v as THREE.Texture);
      free(material);
    }
  });
}

/** How far out from the image's middle the framed box's corners reach: 0.9 of the half-width or half-height. */
const FRAME_FILL = 0.9;

/**
 * Camera and radius defaults that frame any object: the radius from its bounding sphere,
 * the camera, seen from above front right, as close as keeps every corner of its box
 * within FRAME_FILL of the image (fov vertical, aspect width / height). Fitted to the
 * bounding sphere in the vertical field of view alone, a model ran off both sides of a
 * tall window, and a long one spanned under half of a wide one's width.
 */
export function frameObject(root: THREE.Object3D, fovDeg: number, aspect: number): Omit<SceneInfo, 'root'> {
  const box = new THREE.Box3().setFromObject(root);
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  // an empty or degenerate model has no size: frame a unit sphere's box instead
  if (!(Number.isFinite(sphere.radius) && sphere.radius > 0)) {
    if (!sphere.center.toArray().every(Number.isFinite)) sphere.center.set(0, 0, 0);
    sphere.radius = 1;
    box.setFromCenterAndSize(sphere.center, new THREE.Vector3(2, 2, 2).divideScalar(Math.sqrt(3)));
  }
  const { center: c, radius } = sphere;
  // the camera's axes: back (from the target to the camera), right and up, level
  const back = new THREE.Vector3(0.55, 0.45, 1).normalize();
  const right = new THREE.Vector3().crossVectors(WORLD_UP, back).normalize();
  const up = new THREE.Vector3().crossVectors(back, right);
  const tanY = Math.tan(THREE.MathUtils.degToRad(fovDeg) / 2) * FRAME_FILL;
  // a zero or non-finite aspect (no canvas yet) would divide by zero: frame it square
  const tanX = tanY * (Number.isFinite(aspect) && aspect > 0 ? aspect : 1);
  // a corner at offset o lies in the image when its depth, dist - o.back, is at least |o.right| / tanX
  // and |o.up| / tanY; and the camera stays outside the bounding sphere
  let dist = radius * 1.05;
  const o = new THREE.Vector3();
  for (let i = 0; i < 8; i++) {
    o.set(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y, i & 4 ? box.max.z : box.min.z).sub(c);
    dist = Math.max(dist, o.dot(back) + Math.abs(o.dot(right)) / tanX, o.dot(back) + Math.abs(o.dot(up)) / tanY);
  }
  const eye = back.multiplyScalar(dist).add(c);
  return {
    radius: radius * 0.1,
    cam: [eye.x, eye.y, eye.z, c.x, c.y, c.z],
    light: [c.x + radius, c.y + radius * 1.5, c.z + radius],
  };
}
