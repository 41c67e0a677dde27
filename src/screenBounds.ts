import * as THREE from 'three';
import { attributeVersion, forEachDrawnMesh, isOverlay, updateWorldAsDrawn } from './signature';

const corner = new THREE.Vector3();
const clips = Array.from({ length: 8 }, () => new THREE.Vector4());
const edgePoint = new THREE.Vector4();
const viewProjection = new THREE.Matrix4();
const toClip = new THREE.Matrix4();
const boneMatrix = new THREE.Matrix4();
const unionBox = new THREE.Box3();
const worldBox = new THREE.Box3();
const identity = new THREE.Matrix4();

/** What each cached box was computed from: three computes a bounding box once and never again. */
const boxKeys = new WeakMap<object, string>();

/** A geometry's bounding box (with its morph targets) for its positions as they are now. */
function geometryBox(g: THREE.BufferGeometry): THREE.Box3 {
  const key = [g.getAttribute('position'), ...(g.morphAttributes.position ?? [])].map(attributeVersion).join();
  // positions given new values (needsUpdate) leave three's box where they were
  if (!g.boundingBox || boxKeys.get(g) !== key) { g.computeBoundingBox(); boxKeys.set(g, key); }
  return g.boundingBox!;
}

/**
 * Calls `fn` with boxes in a local space and their matrices to world space, whose union
 * holds `mesh` as it is drawn now: its instances, its morph targets and its skeleton's
 * pose. Three's own boxes are computed once: an instance moved, a position edited or a
 * bone turned afterwards would leave them behind.
 */
function forEachBox(mesh: THREE.Mesh, fn: (box: THREE.Box3, toWorld: THREE.Matrix4) => void): void {
  const batched = mesh as unknown as THREE.BatchedMesh;
  if (batched.isBatchedMesh) {
    // its instances can be moved with nothing to tell: measured again every time
    batched.computeBoundingBox();
    fn(batched.boundingBox!, mesh.matrixWorld);
    return;
  }
  const box = geometryBox(mesh.geometry);
  const instanced = mesh as THREE.InstancedMesh;
  if (instanced.isInstancedMesh) {
    const key = `${attributeVersion(instanced.instanceMatrix)},${instanced.count},${box.min.toArray()},${box.max.toArray()}`;
    if (!instanced.boundingBox || boxKeys.get(instanced) !== key) { instanced.computeBoundingBox(); boxKeys.set(instanced, key); }
    fn(instanced.boundingBox!, mesh.matrixWorld);
    return;
  }
  const skinned = mesh as THREE.SkinnedMesh;
  if (skinned.isSkinnedMesh) {
    // a skinned vertex is a weighted mean (weights summing to 1, as glTF requires) of
    // its bind-space position moved by each bone, so it lies in the union of the box
    // moved by each bone (as three's skinning does it: bindMatrixInverse, the bone's
    // world matrix and inverse, bindMatrix)
    const { bones, boneInverses } = skinned.skeleton;
    for (let i = 0; i < bones.length; i++) {
      boneMatrix.multiplyMatrices(bones[i] ? bones[i].matrixWorld : identity, boneInverses[i] ?? identity)
        .premultiply(skinned.bindMatrixInverse).premultiply(mesh.matrixWorld).multiply(skinned.bindMatrix);
      fn(box, boneMatrix);
    }
    return;
  }
  fn(box, mesh.matrixWorld);
}

/**
 * How many times the eye's distance to a mesh's box (to its nearest face, from inside)
 * the box's longest side may be before its faces are taken to reach far past the screen
 * (reachesPastScreen). SwiftShader's depth of a one-quad ground seen from 1.5 above, off
 * by this much of itself at 1280x720 / 640x360 / 160x90: its side 16 times that distance
 * 9e-5 / 2e-4 / 2e-3, 33 times 2e-4 / 9e-5 / 2e-3, 67 times 5e-4 / 5e-4 / 6e-3, 1300
 * times 1.2e-2 / 1.4e-2 / 3.9e-2. The depth from the plane costs the geometry pass
 * 40-60 % more (1280x720), so a room around the eye (bunny's: 15 times the distance to
 * its nearest wall, off by 3e-6 in the sum of K) keeps the interpolated depth.
 */
const PAST_SCREEN = 32;

/**
 * Whether `mesh` may have faces large enough, seen from `eye` (world space), that
 * SwiftShader skews their depth (geometry.frag.glsl, surfaceDepth): a box of it
 * (forEachBox) whose longest side is over PAST_SCREEN times the eye's distance to it.
 * `mesh` and its parents' world matrices must be up to date.
 */
export function reachesPastScreen(mesh: THREE.Mesh, eye: THREE.Vector3): boolean {
  let past = false;
  forEachBox(mesh, (box, toWorld) => {
    if (past || box.isEmpty()) return;
    const b = worldBox.copy(box).applyMatrix4(toWorld);
    const side = Math.max(b.max.x - b.min.x, b.max.y - b.min.y, b.max.z - b.min.z);
    // from inside, the nearest face: a room's walls around the eye
    const inside = Math.min(eye.x - b.min.x, b.max.x - eye.x, eye.y - b.min.y, b.max.y - eye.y, eye.z - b.min.z, b.max.z - eye.z);
    const d = b.containsPoint(eye) ? inside : b.distanceToPoint(eye);
    past = side > PAST_SCREEN * d;
  });
  return past;
}

/**
 * The world boxes of what three draws of `root` for a camera on `layers`: one per part of
 * each visible mesh as it is now (forEachBox), and one per visible point cloud, line and
 * sprite (isOverlay, drawn over the lit view: OverlayPass), appended to `out`. Brings the
 * world matrices up to date first, as three does (updateWorldAsDrawn).
 */
export function drawnBoxes(root: THREE.Object3D, layers: THREE.Layers, out: THREE.Box3[] = []): THREE.Box3[] {
  updateWorldAsDrawn(root);
  forEachDrawnMesh(root, layers, (mesh) => forEachBox(mesh, (box, toWorld) => {
    // an empty geometry has an inverted box: nothing to draw
    if (!box.isEmpty()) out.push(box.clone().applyMatrix4(toWorld));
  }));
  root.traverseVisible((o) => {
    if (!isOverlay(o) || !layers.test(o.layers)) return;
    if ((o as THREE.Sprite).isSprite) {
      // a sprite's quad turns to face the camera: it lies within its largest scale of its centre
      const centre = new THREE.Vector3().setFromMatrixPosition(o.matrixWorld);
      out.push(new THREE.Box3().setFromCenterAndSize(centre, corner.setScalar(2 * o.matrixWorld.getMaxScaleOnAxis())));
      return;
    }
    const box = geometryBox((o as THREE.Line).geometry);
    if (!box.isEmpty()) out.push(box.clone().applyMatrix4(o.matrixWorld));
  });
  return out;
}

/** The bounding sphere of the union of `boxes`, written to `out` (empty, radius < 0, for none). */
export function boxesSphere(boxes: readonly THREE.Box3[], out: THREE.Sphere): THREE.Sphere {
  unionBox.makeEmpty();
  for (const b of boxes) unionBox.union(b);
  return unionBox.getBoundingSphere(out);
}

/**
 * Near and far planes for a camera at `eye` (world space) that clip nothing drawn: the
 * world `boxes` of what is drawn (drawnBoxes) and their bounding `sphere`. Far is 1.5 x
 * the sphere's far side from the eye (`depthMax`: no visible point lies deeper). Near is
 * the least of, per box, half the eye's distance to it, or for a box around the eye (a
 * room, a sky dome), whose nearest surface could be anywhere in it, 1e-3 of its radius:
 * one large box (a ground or a sky dome around the scene) does not push the near plane
 * past the rest. 1e-3 of the size, not less: a smaller near plane coarsens the 24-bit
 * depth test (z-fighting), and the peers in the benchmark, which read that depth buffer,
 * lost accuracy at 1e-5 (N8AO's best RMSE on bunny/default went from 0.048 to 0.093).
 */
export function clipPlanes(eye: THREE.Vector3, boxes: readonly THREE.Box3[], sphere: THREE.Sphere): { near: number; far: number; depthMax: number } {
  const depthMax = eye.distanceTo(sphere.center) + sphere.radius;
  const far = depthMax * 1.5;
  let near = Infinity;
  for (const b of boxes) {
    const d = b.distanceToPoint(eye);
    near = Math.min(near, d > 0 ? 0.5 * d : 1e-3 * 0.5 * b.min.distanceTo(b.max));
  }
  // no box (near left infinite), a box of no size around the eye (0) or one at NaN: the
  // projection would be singular; 1e-6 of the far plane instead
  if (!(near >= 1e-6 * far && near < far)) near = 1e-6 * far;
  return { near, far, depthMax };
}

/**
 * How far along the line of sight from `eye` (world space) in the unit direction `dir`
 * lies what the camera looks at, from the world `boxes` of what is drawn (drawnBoxes):
 * the middle of the line's stretch through the nearest box it enters in front of the eye
 * (for a flat box, a ground, where the line meets it), or null if it enters none. A box
 * around the eye (a room, a sky dome) does not count: its nearest surface could be anywhere.
 */
export function lineOfSightDepth(eye: THREE.Vector3, dir: THREE.Vector3, boxes: readonly THREE.Box3[]): number | null {
  let best: number | null = null, bestEnter = Infinity;
  for (const b of boxes) {
    if (b.containsPoint(eye)) continue;
    let enter = 0, exit = Infinity;
    for (const axis of ['x', 'y', 'z'] as const) {
      const o = eye[axis], d = dir[axis], lo = b.min[axis], hi = b.max[axis];
      // a line parallel to this axis's slab: 1/d would be infinite, so in it or not at all
      if (Math.abs(d) < 1e-12) { if (o < lo || o > hi) exit = -1; continue; }
      const t0 = (lo - o) / d, t1 = (hi - o) / d;
      enter = Math.max(enter, Math.min(t0, t1));
      exit = Math.min(exit, Math.max(t0, t1));
    }
    if (enter <= exit && exit > 0 && enter < bestEnter) {
      bestEnter = enter;
      best = 0.5 * (enter + exit);
    }
  }
  return best;
}

/**
 * The part of the screen the meshes under `root` that `camera` draws can cover: the union
 * of their boxes (forEachBox) projected by `camera`, written to `out` as (x0, y0, x1, y1)
 * in texture coordinates (0..1, y up). Outside it every pixel is background, so the
 * screen-space stages need not run there (Pipeline). A box is clipped at the near plane
 * first, as the rasterizer clips what it draws; where a corner is not finite (NaN
 * positions) the whole screen counts. The world matrices must be up to date (Pipeline.render
 * brings them up to date as three would for its draw).
 */
export function screenBounds(root: THREE.Object3D, camera: THREE.Camera, out: THREE.Vector4): THREE.Vector4 {
  viewProjection.multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse);
  // clip w is the view depth for a perspective camera (its near plane: w = near), 1 for an orthographic one
  const near = (camera as THREE.PerspectiveCamera).isPerspectiveCamera ? (camera as THREE.PerspectiveCamera).near : 0;
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  let whole = false;
  const add = (p: THREE.Vector4) => {
    const u = (p.x / p.w) * 0.5 + 0.5, v = (p.y / p.w) * 0.5 + 0.5;
    x0 = Math.min(x0, u); y0 = Math.min(y0, v); x1 = Math.max(x1, u); y1 = Math.max(y1, v);
  };
  const project = (box: THREE.Box3, toWorld: THREE.Matrix4) => {
    // an empty geometry has an inverted box: nothing to draw
    if (whole || box.isEmpty()) return;
    toClip.multiplyMatrices(viewProjection, toWorld);
    for (let i = 0; i < 8; i++) {
      corner.set(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y, i & 4 ? box.max.z : box.min.z);
      const p = clips[i].set(corner.x, corner.y, corner.z, 1).applyMatrix4(toClip);
      // NaN positions give NaN boxes, which no comparison below would catch: take the whole screen
      if (!Number.isFinite(p.x) || !Number.isFinite(p.y) || !Number.isFinite(p.w)) { whole = true; return; }
      if (p.w > near) add(p);
    }
    // where an edge crosses the near plane, its crossing point bounds the visible part
    for (let i = 0; i < 8; i++) {
      for (const bit of [1, 2, 4]) {
        const j = i | bit;
        if (j === i) continue;
        const a = clips[i], b = clips[j];
        if ((a.w > near) === (b.w > near)) continue;
        add(edgePoint.copy(a).lerp(b, (near - a.w) / (b.w - a.w)));
      }
    }
  };
  forEachDrawnMesh(root, camera.layers, (mesh) => forEachBox(mesh, project));
  if (whole) return out.set(0, 0, 1, 1);
  // nothing in front of the camera: an empty rectangle
  if (!(x1 >= x0)) return out.set(0, 0, 0, 0);
  const c = (x: number) => Math.min(1, Math.max(0, x));
  return out.set(c(x0), c(y0), c(x1), c(y1));
}

/**
 * Whether the rectangle `b` (screenBounds) holds the centre of a pixel of a w x h image.
 * Its edges are widened by a quarter of a pixel: the GPU rounds the same projection in
 * float32, far less than that. A triangle covers no pixel whose centre lies outside its
 * vertices' rectangle, so with none no pixel has geometry.
 */
export function coversPixels(b: THREE.Vector4, w: number, h: number): boolean {
  // a NaN edge compares false everywhere, which would skip the AO of a whole frame: count it as covering
  if (!(Number.isFinite(b.x) && Number.isFinite(b.y) && Number.isFinite(b.z) && Number.isFinite(b.w))) return true;
  // pixel i's centre is (i + 0.5) / n: the first and last i within [lo, hi], widened
  const has = (lo: number, hi: number, n: number) => Math.max(0, Math.ceil(lo * n - 0.75)) <= Math.min(n - 1, Math.floor(hi * n - 0.25));
  return has(b.x, b.z, w) && has(b.y, b.w, h);
}
