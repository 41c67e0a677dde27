import { test, expect } from '@playwright/test';
import * as THREE from 'three';
import { rng } from '../../src/kernel';
import { buildReferenceScene, geometrySignature, ReferenceAO, SWEEP_STRIDE, SweepOrder, type ReferenceScene } from '../../src/reference';

// Tolerances: K is a fraction of N rays, so the plain Monte Carlo standard error is
// sqrt(K(1-K)/N). The rays are a scrambled (0,m,2)-net, whose variance Owen (1997)
// bounds by twice the Monte Carlo variance (Burley's hash approximates that scrambling),
// so every check allows 4 standard errors of sqrt(2 K(1-K)/N); in practice the
// stratified error is far smaller.
const tolerance = (k: number, n: number) => 4 * Math.sqrt((2 * k * (1 - k)) / n);

const white = new THREE.MeshBasicMaterial();

/** A w x h plane in the xz plane (normal +y) centred at (x, y, z). */
function floor(w: number, h: number, x = 0, y = 0, z = 0): THREE.Mesh {
  const m = new THREE.Mesh(new THREE.PlaneGeometry(w, h), white);
  m.rotation.x = -Math.PI / 2;
  m.position.set(x, y, z);
  return m;
}

/** A vertical wall in the plane x = x0, from y = 0 to `height`, z in [-width/2, width/2]. */
function wall(x0: number, width: number, height: number): THREE.Mesh {
  const m = new THREE.Mesh(new THREE.PlaneGeometry(width, height), white);
  m.rotation.y = Math.PI / 2;
  m.position.set(x0, height / 2, 0);
  return m;
}

function group(...meshes: THREE.Object3D[]): THREE.Group {
  const g = new THREE.Group();
  g.add(...meshes);
  return g;
}

/**
 * Floor point at horizontal distance d from an infinite vertical wall, radius R,
 * a = d / R. Cosine-weighted directions w projected to the floor, (w_x, w_z), are
 * uniform on the unit disc (Malley). The ray hits the wall at distance d / w_x when it
 * heads towards it (w_x > 0 with the wall at x = +d), so within R iff w_x >= a. The
 * occluded fraction is the disc segment {x >= a} over the disc's area pi:
 *   (acos(a) - a sqrt(1 - a^2)) / pi,   so   K = 1 - (acos(a) - a sqrt(1 - a^2)) / pi,
 * with K = 1/2 at the foot of the wall (a = 0) and K = 1 once d >= R.
 */
function wallK(d: number, radius: number): number {
  const a = Math.min(1, d / radius);
  return 1 - (Math.acos(a) - a * Math.sqrt(1 - a * a)) / Math.PI;
}

/** The same K by brute force: midpoint rule in (theta, phi) of the hit indicator times cos(theta)/pi. */
function wallKQuadrature(d: number, radius: number, nt = 800, np = 1600): number {
  let hit = 0;
  const dt = Math.PI / 2 / nt, dp = (2 * Math.PI) / np;
  for (let i = 0; i < nt; i++) {
    const t = (i + 0.5) * dt;
    const s = Math.sin(t), c = Math.cos(t);
    for (let j = 0; j < np; j++) {
      const wx = s * Math.cos((j + 0.5) * dp);
      if (wx > 0 && d / wx <= radius) hit += (c * s * dt * dp) / Math.PI;
    }
  }
  return 1 - hit;
}

test('open plane: K = 1 exactly on both sides, through a transformed mesh; radius 0 gives K = 1', () => {
  const plane = new THREE.Mesh(new THREE.PlaneGeometry(8, 8), white);
  const root = group(plane);
  root.position.set(3, -1, 2);
  root.rotation.set(0.4, -0.7, 0.2);
  root.scale.set(2, 0.5, 1.5);
  const scene = buildReferenceScene(root);
  const p = plane.localToWorld(new THREE.Vector3(0.3, -0.2, 0));
  const n = new THREE.Vector3(0, 0, 1).transformDirection(plane.matrixWorld);
  expect(scene.intersect(p.clone().addScaledVector(n, 1), n.clone().negate())?.distance).toBeCloseTo(1, 6);
  expect(scene.visibility(p, n, 1, 512, rng(1))).toBe(512);
  expect(scene.visibility(p, n.clone().negate(), 1, 512, rng(2))).toBe(512);
  expect(scene.visibility(p, new THREE.Vector3(1, 0, 0), 0, 64, rng(3))).toBe(64);
  scene.dispose();
});

test('wall closed form matches an independent quadrature', () => {
  for (const a of [0, 0.1, 0.5, 0.9, 1]) expect(Math.abs(wallK(a, 1) - wallKQuadrature(a, 1))).toBeLessThan(2e-3);
  expect(wallK(0, 1)).toBe(0.5);
  expect(wallK(2, 1)).toBe(1);
});

test('floor at the foot of a very large wall, huge R: K = 1/2', () => {
  const scene = buildReferenceScene(group(floor(2e4, 2e4), wall(0, 2e4, 1e4)));
  const n = 4096;
  // rays that miss go over a 1e4 high wall from 1e-3 away: a 1e-7 bias, far below the tolerance
  const open = scene.visibility(new THREE.Vector3(1e-3, 0, 0), new THREE.Vector3(0, 1, 0), 1e6, n, rng(4));
  expect(Math.abs(open / n - 0.5)).toBeLessThan(tolerance(0.5, n));
  scene.dispose();
});

test('floor at distance d from a wall, finite R: K = 1 - (acos(a) - a sqrt(1 - a^2)) / pi, a = d / R', () => {
  const radius = 1;
  // a wall reaching past R in every direction is exact: no ray gets further than R
  const scene = buildReferenceScene(group(floor(6, 6), wall(0, 6, 3)));
  // 8 independently seeded runs of 4096 rays: 32768 rays per distance, tolerance < 0.015
  const runs = 8, n = 4096;
  for (const d of [0.05, 0.3, 0.6, 0.9, 1.2]) {
    const k = wallK(d, radius);
    let open = 0;
    for (let s = 0; s < runs; s++) open += scene.visibility(new THREE.Vector3(-d, 0, 0), new THREE.Vector3(0, 1, 0), radius, n, rng(100 * s + d * 10));
    if (d >= radius) expect(open).toBe(runs * n);
    else expect(Math.abs(open / (runs * n) - k), `d = ${d}, K = ${k}`).toBeLessThan(tolerance(k, runs * n));
  }
  scene.dispose();
});

test('primary rays cull by material side like the rasteriser; occlusion counts both sides', () => {
  const room = new THREE.Mesh(new THREE.BoxGeometry(4, 4, 4), new THREE.MeshBasicMaterial({ side: THREE.BackSide }));
  const mirrored = new THREE.Mesh(new THREE.PlaneGeometry(1, 1), white);
  mirrored.scale.set(-1, 1, 1);
  mirrored.position.set(0, 0, 1);
  const hidden = new THREE.Mesh(new THREE.PlaneGeometry(1, 1), white);
  hidden.position.set(0, 0, 1.5);
  hidden.visible = false;
  const scene = buildReferenceScene(group(room, mirrored, hidden));
  const towards = new THREE.Vector3(0, 0, -1);
  // from outside, the near wall of a BackSide room is culled and the far wall faces us
  const inner = scene.intersect(new THREE.Vector3(0.8, 0, 5), towards)!;
  expect(inner.point.z).toBeCloseTo(-2, 6);
  expect(inner.normal.z).toBeCloseTo(1, 6);
  expect(scene.intersect(new THREE.Vector3(0.8, 0, 5), towards, Infinity, 'both')!.point.z).toBeCloseTo(2, 6);
  // a mirrored FrontSide plane is still drawn from its front (+z), not from behind
  expect(scene.intersect(new THREE.Vector3(0, 0, 5), towards)!.point.z).toBeCloseTo(1, 6);
  expect(scene.intersect(new THREE.Vector3(0, 0, 0), new THREE.Vector3(0, 0, 1))!.point.z).toBeCloseTo(2, 6);
  // invisible objects neither show nor occlude
  expect(scene.visibility(new THREE.Vector3(0, 0, 1.2), new THREE.Vector3(0, 0, 1), 0.5, 256, rng(1))).toBe(256);
  // the room's wall, hit from its back, occludes: facing a plane h away, a ray hits
  // within R iff cos(theta) >= h / R, which cosine weighting gives with probability
  // 1 - (h/R)^2, so K = (h/R)^2 = 0.16 for h = 0.2, R = 0.5
  const n = 4096;
  const open = scene.visibility(new THREE.Vector3(0, 0, 1.8), new THREE.Vector3(0, 0, 1), 0.5, n, rng(1));
  expect(Math.abs(open / n - 0.16)).toBeLessThan(tolerance(0.16, n));
  scene.dispose();
});

test('an InstancedMesh\'s instances face as three draws them: the front face follows the mesh\'s matrix, not the instance\'s', () => {
  const towards = new THREE.Vector3(0, 0, -1), away = new THREE.Vector3(0, 0, 1);
  const planes = (meshScale: number, instanceScale: number) => {
    const inst = new THREE.InstancedMesh(new THREE.PlaneGeometry(1, 1), white, 1);
    inst.scale.set(meshScale, 1, 1);
    inst.setMatrixAt(0, new THREE.Matrix4().makeScale(instanceScale, 1, 1));
    return buildReferenceScene(group(inst));
  };
  // a mirrored instance of an unmirrored mesh: three draws it from behind (-z), inside out
  let scene = planes(1, -1);
  expect(scene.intersect(new THREE.Vector3(0, 0, 5), towards)).toBeNull();
  expect(scene.intersect(new THREE.Vector3(0, 0, -5), away)!.point.z).toBeCloseTo(0, 6);
  scene.dispose();
  // a mirrored mesh (its instance not): drawn from its front (+z), as a mirrored plain mesh is
  scene = planes(-1, 1);
  expect(scene.intersect(new THREE.Vector3(0, 0, 5), towards)!.point.z).toBeCloseTo(0, 6);
  expect(scene.intersect(new THREE.Vector3(0, 0, -5), away)).toBeNull();
  scene.dispose();
});

test('progressive calls continue one sequence: 16 + 16 rays equal 32', () => {
  const scene = buildReferenceScene(group(floor(6, 6), wall(0, 6, 3)));
  const p = new THREE.Vector3(-0.4, 0, 0), n = new THREE.Vector3(0, 1, 0);
  const halves: number[] = [];
  for (let seed = 0; seed < 8; seed++) {
    const whole = scene.visibility(p, n, 1, 32, rng(seed));
    const first = scene.visibility(p, n, 1, 16, rng(seed)), second = scene.visibility(p, n, 1, 16, rng(seed), 16);
    expect(first + second).toBe(whole);
    halves.push(first - second);
  }
  // the second half is new rays, not the first half again
  expect(halves.some((h) => h !== 0)).toBe(true);
  scene.dispose();
});

test('inside a closed box: K = 1 with R below the distance to every wall, K = 0 past every corner', () => {
  const box = new THREE.Mesh(new THREE.BoxGeometry(10, 8, 6), white);
  box.position.set(3, -2, 1);
  const scene = buildReferenceScene(box);
  const p = new THREE.Vector3(3.2, -2.1, 0.9);
  for (const n of [new THREE.Vector3(0, 1, 0), new THREE.Vector3(1, -2, 0.5), new THREE.Vector3(0, 0, -1)]) {
    expect(scene.visibility(p, n, 2.8, 1024, rng(5))).toBe(1024);
    expect(scene.visibility(p, n, 100, 1024, rng(6))).toBe(0);
  }
  scene.dispose();
});

/** A unit cube on a 20 x 20 floor; the camera sees sky in its top rows. */
function cubeScene(): THREE.Group {
  const cube = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1), white);
  cube.position.set(0, 0.5, 0);
  return group(floor(20, 20), cube);
}

/** Which pixels (row 0 at the top) three's own Raycaster sees nothing through. */
function backgroundMask(root: THREE.Object3D, camera: THREE.Camera, w: number, h: number): boolean[] {
  const caster = new THREE.Raycaster();
  const mask: boolean[] = [];
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      caster.setFromCamera(new THREE.Vector2(((x + 0.5) / w) * 2 - 1, 1 - ((y + 0.5) / h) * 2), camera);
      mask.push(caster.intersectObject(root, true).length === 0);
    }
  }
  return mask;
}

function expectSane(img: Float32Array, mask: boolean[]): void {
  const all = Array.from(img);
  expect(all.filter((k) => !(Number.isFinite(k) && k >= 0 && k <= 1))).toEqual([]);
  expect(all.filter((k, i) => mask[i] && k !== 1)).toEqual([]);
  const occluded = all.flatMap((k, i) => (k < 0.95 ? [i] : []));
  expect(occluded.length).toBeGreaterThan(0);
  expect(occluded.filter((i) => mask[i])).toEqual([]);
}

const rmse = (a: Float32Array, b: Float32Array) => Math.sqrt(a.reduce((s, v, i) => s + (v - b[i]) ** 2, 0) / a.length);

function run(scene: ReferenceScene, camera: THREE.PerspectiveCamera | THREE.OrthographicCamera, rays: number, seed: number): Float32Array {
  const ao = new ReferenceAO(scene, camera, 16, 9, 0.8, seed);
  while (ao.samples < rays) ao.step(rays, Infinity);
  expect(ao.samples).toBe(rays);
  return ao.image.slice();
}

/** cubeScene traced, seen at 16x9 from (0.5, 1.2, 3) towards (0, targetY, 0), with its background mask. */
function cubeView(targetY: number) {
  const root = cubeScene();
  const scene = buildReferenceScene(root);
  const camera = new THREE.PerspectiveCamera(60, 16 / 9, 0.1, 100);
  camera.position.set(0.5, 1.2, 3);
  camera.lookAt(0, targetY, 0);
  camera.updateMatrixWorld();
  return { scene, camera, mask: backgroundMask(root, camera, 16, 9) };
}

test('ReferenceAO (perspective): background is 1, K in [0, 1], row 0 at the top, error falls with rays', () => {
  const { scene, camera, mask } = cubeView(0.6);
  expect(mask.slice(0, 16).every(Boolean)).toBe(true);
  expect(mask.slice(-16).some(Boolean)).toBe(false);
  const low = [run(scene, camera, 16, 1), run(scene, camera, 16, 2)];
  const high = [run(scene, camera, 256, 1), run(scene, camera, 256, 2)];
  for (const img of [...low, ...high]) expectSane(img, mask);
  // pure Monte Carlo would give a ratio of 1/4; stratification makes it smaller still
  expect(rmse(high[0], high[1])).toBeLessThan(0.5 * rmse(low[0], low[1]));
  scene.dispose();
});

test('ReferenceAO (orthographic): same invariants looking down at the cube', () => {
  const root = cubeScene();
  const scene = buildReferenceScene(root);
  // wider than the floor, so the corners see past its edge
  const camera = new THREE.OrthographicCamera(-16, 16, 9, -9, 0.1, 50);
  camera.position.set(0, 10, 0);
  camera.lookAt(0, 0, 0);
  camera.updateMatrixWorld();
  const mask = backgroundMask(root, camera, 16, 9);
  expect(mask.some(Boolean)).toBe(true);
  expectSane(run(scene, camera, 64, 3), mask);
  scene.dispose();
});

test('ReferenceAO respects the time budget and resumes where it stopped', () => {
  const scene = buildReferenceScene(cubeScene());
  const camera = new THREE.PerspectiveCamera(60, 16 / 9, 0.1, 100);
  camera.position.set(0.5, 1.2, 3);
  camera.lookAt(0, 0.6, 0);
  const ao = new ReferenceAO(scene, camera, 16, 9, 0.8, 1, 8);
  expect(ao.known).toBe(0);
  ao.step(4, 0);
  expect(ao.samples).toBe(0);
  let calls = 1;
  // the pixels with rays are those the first sweep has reached, in its order (SweepOrder)
  while (ao.samples < 4) { expect(ao.known).toBe(calls); ao.step(4, 0); calls++; }
  // a zero budget still advances one pixel per call
  expect(calls).toBe(16 * 9);
  expect(ao.known).toBe(16 * 9);
  ao.step(4, Infinity);
  expect(ao.samples).toBe(8);
  expect(ao.done).toBe(true);
  // the second sweep wraps the cursor round again: every pixel is still known
  expect(ao.known).toBe(16 * 9);
  ao.step(4, Infinity);
  expect(ao.samples).toBe(8);
  // the same seed and schedule reproduce the image
  const again = new ReferenceAO(scene, camera, 16, 9, 0.8, 1, 8);
  again.step(8, Infinity);
  expect(Array.from(again.image)).toEqual(Array.from(ao.image));
  scene.dispose();
});

test('ReferenceAO gives background pixels no rays: a sweep visits only the pixels with geometry, and a view of none is done at once', () => {
  const { scene, camera, mask } = cubeView(1.4);
  const sky = mask.filter(Boolean).length;
  expect(sky).toBeGreaterThan(10);
  expect(sky).toBeLessThan(16 * 9 - 10);
  const ao = new ReferenceAO(scene, camera, 16, 9, 0.8, 1, 8);
  ao.step(4, Infinity);
  expect(ao.samples).toBe(4);
  // with a zero budget a call traces one pixel: the second sweep takes one call per pixel with geometry
  let calls = 0;
  while (ao.samples < 8) { ao.step(4, 0); calls++; }
  expect(calls).toBe(16 * 9 - sky);
  expect(ao.done).toBe(true);
  const image = Array.from(ao.image);
  mask.forEach((bg, i) => { if (bg) expect(image[i]).toBe(1); });
  // the same rays as one call of 8 per pixel
  const again = new ReferenceAO(scene, camera, 16, 9, 0.8, 1, 8);
  again.step(8, Infinity);
  expect(Array.from(again.image)).toEqual(image);
  // turned away from everything: done after its primary rays, K 1, all its rays counted
  camera.position.set(0, 5, 0);
  camera.lookAt(0, 10, 0);
  const away = new ReferenceAO(scene, camera, 16, 9, 0.8, 1, 256);
  away.step(4, Infinity);
  expect(away.done).toBe(true);
  expect(away.samples).toBe(256);
  expect(Array.from(away.image).every((k) => k === 1)).toBe(true);
  // turned back, taking over the arrays of the view turned away (as a camera move does):
  // the same rays and image as a new reference, none of the old view's state left
  camera.position.set(0.5, 1.2, 3);
  camera.lookAt(0, 1.4, 0);
  const back = new ReferenceAO(scene, camera, 16, 9, 0.8, 1, 8, away);
  expect(back.known).toBe(0);
  back.step(8, Infinity);
  expect(back.done).toBe(true);
  expect(Array.from(back.image)).toEqual(image);
  // and over the rays of another radius and seed
  const other = new ReferenceAO(scene, camera, 16, 9, 0.5, 7, 8);
  other.step(8, Infinity);
  const reseeded = new ReferenceAO(scene, camera, 16, 9, 0.8, 1, 8, other);
  reseeded.step(8, Infinity);
  expect(Array.from(reseeded.image)).toEqual(image);
  scene.dispose();
});

test('geometrySignature changes with what the reference traces, and only with that', () => {
  const root = new THREE.Group();
  const a = floor(2, 2);
  root.add(a, wall(1, 2, 1));
  const seen = new Set<string>();
  // each edit must give a signature not seen before
  const fresh = () => { const s = geometrySignature(root); expect(seen.has(s)).toBe(false); seen.add(s); return s; };
  const first = fresh();
  // nothing changed, or only what the reference does not read (a colour, a name): the same
  a.name = 'floor';
  white.color.set(0xff0000);
  expect(geometrySignature(root)).toBe(first);
  white.color.set(0xffffff);
  const added = floor(1, 1, 0, 0.5, 0);
  root.add(added);
  fresh();
  added.position.y = 0.25;
  fresh();
  added.rotation.z = 0.1;
  const turned = fresh();
  // hidden, it is traced as if it were gone
  added.visible = false;
  expect(geometrySignature(root)).toBe(first);
  added.visible = true;
  expect(geometrySignature(root)).toBe(turned);
  const pos = added.geometry.getAttribute('position') as THREE.BufferAttribute;
  pos.setY(0, 0.3);
  pos.needsUpdate = true;
  fresh();
  added.material = new THREE.MeshBasicMaterial({ side: THREE.DoubleSide });
  fresh();
  added.geometry.setDrawRange(0, 3);
  fresh();
  root.remove(added);
  expect(geometrySignature(root)).toBe(first);
  // a morph's weight, and a skinned mesh's bone moved
  const morphed = floor(1, 1);
  morphed.geometry.morphAttributes.position = [morphed.geometry.getAttribute('position').clone()];
  morphed.updateMorphTargets();
  root.add(morphed);
  fresh();
  morphed.morphTargetInfluences![0] = 0.5;
  fresh();
  const bone = new THREE.Bone();
  const skinnedGeometry = floor(1, 1).geometry;
  const count = skinnedGeometry.getAttribute('position').count;
  skinnedGeometry.setAttribute('skinIndex', new THREE.Uint16BufferAttribute(new Array(4 * count).fill(0), 4));
  skinnedGeometry.setAttribute('skinWeight', new THREE.Float32BufferAttribute(new Array(4 * count).fill(0).map((_, i) => (i % 4 ? 0 : 1)), 4));
  const skinned = new THREE.SkinnedMesh(skinnedGeometry, white);
  skinned.add(bone);
  skinned.bind(new THREE.Skeleton([bone]));
  root.add(skinned);
  fresh();
  bone.position.y = 0.3;
  fresh();
});

test('a mesh on no layer of the camera\'s is neither traced nor signed, as three does not draw it', () => {
  const seen = new THREE.Layers();
  const away = wall(0, 40, 40);
  away.layers.set(1);
  const root = group(floor(40, 40), away);
  const p = new THREE.Vector3(-0.05, 0, 0), up = new THREE.Vector3(0, 1, 0), n = 1024;
  // with the camera's layers (0): the floor alone, open
  const onLayer0 = buildReferenceScene(root, seen);
  expect(onLayer0.triangles).toBe(2);
  expect(onLayer0.visibility(p, up, 1, n, rng(5))).toBe(n);
  onLayer0.dispose();
  // without layers (every mesh), and with the camera on layer 1 too: the wall occludes
  seen.enable(1);
  for (const scene of [buildReferenceScene(root), buildReferenceScene(root, seen)]) {
    expect(scene.triangles).toBeGreaterThan(2);
    expect(scene.visibility(p, up, 1, n, rng(5))).toBeLessThan(0.6 * n);
    scene.dispose();
  }
  // the signature: moving the unseen wall changes nothing; the camera seeing its layer does
  seen.set(0);
  const before = geometrySignature(root, seen);
  away.position.x = 0.5;
  expect(geometrySignature(root, seen)).toBe(before);
  seen.enable(1);
  expect(geometrySignature(root, seen)).not.toBe(before);
});

test('a wireframe mesh is not traced, as three draws its edges and no faces; turning it to wireframe and back changes the signature', () => {
  const wired = wall(0, 40, 40);
  const material = new THREE.MeshBasicMaterial({ side: THREE.DoubleSide });
  wired.material = material;
  const root = group(floor(40, 40), wired);
  const p = new THREE.Vector3(-0.05, 0, 0), up = new THREE.Vector3(0, 1, 0), n = 1024;
  const solid = geometrySignature(root);
  const withWall = buildReferenceScene(root);
  expect(withWall.triangles).toBeGreaterThan(2);
  expect(withWall.visibility(p, up, 1, n, rng(5))).toBeLessThan(0.6 * n);
  withWall.dispose();
  material.wireframe = true;
  const wire = geometrySignature(root);
  expect(wire).not.toBe(solid);
  // the floor alone, open
  const without = buildReferenceScene(root);
  expect(without.triangles).toBe(2);
  expect(without.visibility(p, up, 1, n, rng(5))).toBe(n);
  without.dispose();
  material.wireframe = false;
  expect(geometrySignature(root)).toBe(solid);
});

test('cut-outs (alphaTest): a wall on a clear texel is not there, for AO rays and primary rays, also under the map\'s transform and on its texture-coordinate set; on an opaque one it is', () => {
  // 2x1 RGBA map: texel 0 opaque, texel 1 clear
  const map = new THREE.DataTexture(new Uint8Array([255, 255, 255, 255, 255, 255, 255, 0]), 2, 1, THREE.RGBAFormat);
  const cutWall = (u: number) => {
    const w = wall(0, 40, 40);
    const g = w.geometry;
    // every vertex at the centre of texel u
    g.setAttribute('uv', new THREE.Float32BufferAttribute(new Array(2 * g.getAttribute('position').count).fill(0).map((_, i) => (i % 2 ? 0.5 : u)), 2));
    w.material = new THREE.MeshBasicMaterial({ map, alphaTest: 0.5, side: THREE.DoubleSide });
    return w;
  };
  const p = new THREE.Vector3(-0.05, 0, 0), up = new THREE.Vector3(0, 1, 0), n = 4096;
  for (const [u, want] of [[0.25, wallK(0.05, 1)], [0.75, 1]] as const) {
    const root = group(floor(40, 40), cutWall(u));
    const scene = buildReferenceScene(root);
    // by the foot of the wall: its K where it stands, 1 where it is cut away
    expect(Math.abs(scene.visibility(p, up, 1, n, rng(5)) / n - want)).toBeLessThanOrEqual(tolerance(want, n) + 1e-9);
    // a primary ray towards the wall from x = -1 ends on it, or passes through to nothing
    const hit = scene.intersect(new THREE.Vector3(-1, 1, 0), new THREE.Vector3(1, 0, 0));
    if (want === 1) expect(hit).toBeNull();
    else expect(hit!.distance).toBeCloseTo(1, 9);
    scene.dispose();
  }
  // the map's transform moves the cut: texel 0's wall, its map shifted by half its width, is clear
  const shifted = cutWall(0.25);
  const moved = map.clone();
  moved.offset.set(0.5, 0);
  (shifted.material as THREE.MeshBasicMaterial).map = moved;
  const through = buildReferenceScene(group(floor(40, 40), shifted));
  expect(through.visibility(p, up, 1, n, rng(5))).toBe(n);
  through.dispose();
  // the map on the second texture-coordinate set (channel 1: uv1) reads that set: the opaque texel's wall with its uv1 on the clear one is clear
  const second = cutWall(0.25);
  second.geometry.setAttribute('uv1', cutWall(0.75).geometry.getAttribute('uv'));
  const onSecond = map.clone();
  onSecond.channel = 1;
  (second.material as THREE.MeshBasicMaterial).map = onSecond;
  const viaSecond = buildReferenceScene(group(floor(40, 40), second));
  expect(viaSecond.visibility(p, up, 1, n, rng(5))).toBe(n);
  viaSecond.dispose();
  // cut out whole (opacity under alphaTest, no map): no triangles
  const none = wall(0, 40, 40);
  none.material = new THREE.MeshBasicMaterial({ opacity: 0.2, alphaTest: 0.5 });
  const scene = buildReferenceScene(group(floor(40, 40), none));
  expect(scene.triangles).toBe(2);
  scene.dispose();
  // the signature follows what cuts
  const w = cutWall(0.25), root = group(w);
  const before = geometrySignature(root);
  (w.material as THREE.Material).alphaTest = 0.8;
  const tested = geometrySignature(root);
  expect(tested).not.toBe(before);
  (w.material as THREE.MeshBasicMaterial).map!.offset.set(0.5, 0);
  const shiftedBy = geometrySignature(root);
  expect(shiftedBy).not.toBe(tested);
  // the map read through another texture-coordinate set, then that set given new values
  (w.material as THREE.MeshBasicMaterial).map!.channel = 1;
  const onChannel1 = geometrySignature(root);
  expect(onChannel1).not.toBe(shiftedBy);
  w.geometry.setAttribute('uv1', w.geometry.getAttribute('uv').clone());
  expect(geometrySignature(root)).not.toBe(onChannel1);
});

test('a BatchedMesh is traced per visible instance, each with its own geometry and matrix, and its instances are signed', () => {
  // a batch of two geometries: a plane (the floor) and a box; one instance of each
  const batch = new THREE.BatchedMesh(4, 1000, 2000, white);
  const plane = batch.addGeometry(new THREE.PlaneGeometry(6, 6));
  const slab = batch.addGeometry(new THREE.BoxGeometry(0.1, 3, 6));
  const floorId = batch.addInstance(plane), wallId = batch.addInstance(slab);
  batch.setMatrixAt(floorId, new THREE.Matrix4().makeRotationX(-Math.PI / 2));
  // the box's face towards the floor point at x = 0, as wall(0, 6, 3) is
  const at = (x: number) => new THREE.Matrix4().makeTranslation(x + 0.05, 1.5, 0);
  batch.setMatrixAt(wallId, at(0));
  const p = new THREE.Vector3(-0.3, 0, 0), up = new THREE.Vector3(0, 1, 0), n = 4096;
  const open = (root: THREE.Object3D) => {
    const scene = buildReferenceScene(root);
    const k = scene.visibility(p, up, 1, n, rng(3)) / n;
    scene.dispose();
    return k;
  };
  // K of the floor point 0.3 from the wall, as for a wall of plain meshes
  const k = wallK(0.3, 1);
  expect(Math.abs(open(group(batch)) - k), `K = ${k}`).toBeLessThan(tolerance(k, n));
  // the wall's instance hidden: the floor alone, open
  const before = geometrySignature(group(batch));
  batch.setVisibleAt(wallId, false);
  expect(open(group(batch))).toBe(1);
  expect(geometrySignature(group(batch))).not.toBe(before);
  batch.setVisibleAt(wallId, true);
  expect(geometrySignature(group(batch))).toBe(before);
  // moved out of reach: open, and signed
  batch.setMatrixAt(wallId, at(2));
  expect(open(group(batch))).toBe(1);
  expect(geometrySignature(group(batch))).not.toBe(before);
});

test('a triangle with a non-finite vertex is not traced, as the rasteriser drops it; the rest of its mesh is', () => {
  const g = new THREE.BufferGeometry();
  // two triangles of a wall at x = 0: the first with a NaN vertex, the second whole
  g.setAttribute('position', new THREE.Float32BufferAttribute([0, 0, -1, NaN, 2, 0, 0, 0, 1, 0, 0, -20, 0, 20, 0, 0, 0, 20], 3));
  const warn = console.warn;
  const warned: unknown[] = [];
  console.warn = (...a: unknown[]) => { warned.push(a); };
  try {
    const scene = buildReferenceScene(group(floor(40, 40), new THREE.Mesh(g, white)));
    expect(scene.triangles).toBe(3);
    // the whole triangle still occludes the floor beside it
    const n = 1024, k = scene.visibility(new THREE.Vector3(-0.05, 0, 0), new THREE.Vector3(0, 1, 0), 1, n, rng(9)) / n;
    expect(k).toBeLessThan(0.8);
    scene.dispose();
  } finally {
    console.warn = warn;
  }
  // three's bounding box warns of NaN values; the reference's geometry has none
  expect(warned).toEqual([]);
});

test('far from the origin the reference is the same as at it: a knot on a floor moved by 1e5 and 1e6 with its camera', () => {
  // 64 x 36 pixels, 64 rays each, radius 0.5
  const image = (t: number) => {
    const knot = new THREE.Mesh(new THREE.TorusKnotGeometry(0.6, 0.2, 128, 16), white);
    knot.position.set(0, 0.9, 0);
    const root = group(knot, floor(6, 6));
    root.position.set(t, 0, t);
    const camera = new THREE.PerspectiveCamera(50, 16 / 9, 0.5, 20);
    camera.position.set(t + 2.5, 2, t + 3);
    camera.lookAt(t, 0.7, t);
    camera.updateMatrixWorld();
    const scene = buildReferenceScene(root);
    const ao = new ReferenceAO(scene, camera, 64, 36, 0.5, 1, 64);
    while (!ao.done) ao.step(64, Infinity);
    scene.dispose();
    return ao.image;
  };
  const near = image(0);
  // in float32 world coordinates (a step of 0.008 at 1e5) 47 and 157 of the 2,304 pixels were off by over 0.1
  for (const t of [1e5, 1e6]) {
    const far = image(t);
    let worst = 0;
    for (let i = 0; i < near.length; i++) worst = Math.max(worst, Math.abs(far[i] - near[i]));
    expect(worst, `moved by ${t}`).toBeLessThanOrEqual(1 / 64);
  }
});

test('the sweep order visits every pixel once, coarse grids first: each stride\'s grid whole before the finer one', () => {
  // failures collected, one expect each (an expect per pixel made the test run for minutes)
  const wrong: string[] = [];
  for (const [w, h] of [[1, 1], [1, 5], [5, 1], [16, 16], [17, 17], [33, 9], [48, 27], [160, 90], [321, 181]]) {
    const order = new SweepOrder(w, h);
    const seen = new Uint8Array(w * h);
    for (let c = 0; c < w * h; c++) {
      const i = order.pixel(c), x = i % w, y = Math.floor(i / w);
      if (!(i >= 0 && i < w * h) || seen[i] || order.rank(x, y) !== c) wrong.push(`${w}x${h} rank ${c}: pixel ${i}`);
      seen[i] = 1;
    }
    // the grid of each stride s comes first: its points are the first ceil(w/s) ceil(h/s) ranks
    for (let s = SWEEP_STRIDE; s >= 1; s >>= 1) {
      const n = Math.ceil(w / s) * Math.ceil(h / s);
      for (let c = 0; c < n; c++) {
        const i = order.pixel(c);
        if ((i % w) % s !== 0 || Math.floor(i / w) % s !== 0) wrong.push(`${w}x${h} stride ${s}: rank ${c} at pixel ${i}`);
      }
    }
  }
  expect(wrong.slice(0, 5)).toEqual([]);
  // the coarsest grid in scanline order from the top left
  const order = new SweepOrder(48, 27);
  expect([0, 1, 2, 3].map((c) => order.pixel(c))).toEqual([0, 16, 32, 16 * 48]);
});
