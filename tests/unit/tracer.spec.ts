import { test, expect } from '@playwright/test';
import * as THREE from 'three';
import { buildReferenceScene, gatherReferenceScene, partPixels, ReferenceAO, referenceBVH, SweepOrder } from '../../src/reference';
import { REFERENCE_RAYS, ReferenceRunner, STILL_UPDATES, type Tracer } from '../../src/ReferenceRunner';
import { packedBytes, packScene, serveTracer, type TracerPort } from '../../src/tracer';

const white = new THREE.MeshBasicMaterial({ side: THREE.DoubleSide });

/**
 * A floor, a box and a cut-out wall (alphaTest over a 2x1 map, its right texel clear,
 * shifted by its transform): what the tracers get is all of it, the cut-out's map as data.
 */
function sceneRoot(): THREE.Group {
  const root = new THREE.Group();
  const floor = new THREE.Mesh(new THREE.PlaneGeometry(20, 20), white);
  floor.rotation.x = -Math.PI / 2;
  const box = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1), white);
  box.position.set(0, 0.5, 0);
  const map = new THREE.DataTexture(new Uint8Array([255, 255, 255, 255, 255, 255, 255, 0]), 2, 1, THREE.RGBAFormat);
  map.offset.set(0.5, 0);
  const wall = new THREE.Mesh(new THREE.PlaneGeometry(3, 2, 4, 1), new THREE.MeshBasicMaterial({ map, alphaTest: 0.5, side: THREE.DoubleSide }));
  wall.position.set(-1, 1, -0.8);
  root.add(floor, box, wall);
  return root;
}

function makeCamera(): THREE.PerspectiveCamera {
  const camera = new THREE.PerspectiveCamera(60, 16 / 9, 0.1, 100);
  camera.position.set(0.5, 1.6, 3);
  camera.lookAt(0, 0.4, 0);
  camera.updateMatrixWorld();
  return camera;
}

test('a view traced in interleaved parts is the whole view\'s reference, pixel for pixel, and a part with no pixels is done at once', () => {
  const scene = buildReferenceScene(sceneRoot());
  const camera = makeCamera();
  const whole = new ReferenceAO(scene, camera, 16, 9, 0.8, 3, 16);
  while (!whole.done) whole.step(16, Infinity);
  for (const count of [2, 4, 10]) {
    const image = new Float32Array(16 * 9).fill(-1);
    for (let index = 0; index < count; index++) {
      const part = new ReferenceAO(scene, camera, 16, 9, 0.8, 3, 16, undefined, { index, count });
      expect(part.pixels).toBe(partPixels({ index, count }, 16, 9));
      // in small steps, so that each resumes where the last stopped
      while (!part.done) {
        const { visited } = part.step(4, 0);
        expect(visited).toBeGreaterThan(0);
      }
      expect(part.known).toBe(part.pixels);
      for (let l = 0; l < part.pixels; l++) {
        const i = part.pixelOf(l);
        expect(image[i]).toBe(-1);
        image[i] = part.image[i];
      }
    }
    // every pixel came from exactly one part, with the whole view's K
    expect(Array.from(image)).toEqual(Array.from(whole.image));
  }
  // with 200 parts of a 144-pixel image the 151st has no pixels: nothing to trace
  const empty = new ReferenceAO(scene, camera, 16, 9, 0.8, 3, 16, undefined, { index: 150, count: 200 });
  expect(empty.done).toBe(true);
  expect(empty.step(4, 0).visited).toBe(0);
  expect(Array.from(whole.image).some((k) => k < 0.9)).toBe(true);
  scene.dispose();
});

/** The tasks of the stand-in tracers' messages and slices, run in order by `run`. */
const tasks: (() => void)[] = [];
/** Runs the queued tasks (and those they queue) in order, up to `most`; returns how many ran. */
function run(most = Infinity): number {
  let n = 0;
  for (; n < most && tasks.length; n++) tasks.shift()!();
  return n;
}

/**
 * A tracer in this thread: the page's end and the worker's exchange structured clones in
 * later tasks, as a Worker's messages are, and its slices are tasks of the same queue.
 * `fail`: it reports an error instead of answering.
 */
function standIn(fail = false): Tracer & { replies: number; got: string[] } {
  const page: Tracer & { replies: number; got: string[] } = {
    onmessage: null,
    onerror: null,
    replies: 0,
    got: [],
    postMessage(message) {
      const data = structuredClone(message);
      page.got.push((message as { type: string }).type);
      tasks.push(() => {
        if (fail) page.onerror?.({ message: 'stand-in failed' } as ErrorEvent);
        else worker.onmessage?.({ data } as MessageEvent);
      });
    },
    terminate() { stop(); },
  };
  const worker: TracerPort = {
    onmessage: null,
    postMessage(message) {
      const data = structuredClone(message);
      tasks.push(() => {
        page.replies++;
        page.onmessage?.({ data } as MessageEvent);
      });
    },
  };
  const stop = serveTracer(worker, (task) => tasks.push(task));
  return page;
}

// large enough that the tracers take many slices to finish
const W = 48, H = 27;

/** Updates `runner`, a few tasks between updates, until its reference is done and drawn; returns what the updates returned, in order, without repeats. */
function untilDone(runner: ReferenceRunner, root: THREE.Object3D, camera: THREE.PerspectiveCamera): string[] {
  const said: string[] = [];
  // the first update may start a new view: a done one is done until then
  for (let i = 0; i === 0 || (i < 100_000 && !runner.done); i++) {
    const r = runner.update(root, camera, W, H, 0.8, 3, 20);
    if (said[said.length - 1] !== r) said.push(r);
    run(4);
  }
  expect(runner.done).toBe(true);
  // the last rays, if they came after the last update, are the next one's
  const r = runner.update(root, camera, W, H, 0.8, 3, 20);
  if (said[said.length - 1] !== r) said.push(r);
  return said;
}

test('the tracers give the reference the page\'s thread gives, through a pause, a moved camera and a new scene; the greys follow each one\'s progress', () => {
  test.setTimeout(120_000);
  const root = sceneRoot(), camera = makeCamera();
  const onPage = new ReferenceRunner();
  untilDone(onPage, root, camera);
  const expected = Array.from(onPage.image!);
  expect(onPage.known).toBeNull();

  const tracers = [standIn(), standIn(), standIn()];
  const runner = new ReferenceRunner(undefined, undefined, () => tracers);
  // the first update starts the view: all 1, no pixel known in any of the three parts
  expect(runner.update(root, camera, W, H, 0.8, 3, 20)).toBe('started');
  expect(runner.threads).toBe(3);
  expect(runner.known).toEqual([0, 0, 0]);
  expect(Array.from(runner.image!).every((k) => k === 1)).toBe(true);
  // the view goes to the tracers once it has held for STILL_UPDATES updates
  for (let i = 0; i < STILL_UPDATES; i++) {
    run();
    expect(tracers.map((t) => t.replies)).toEqual([0, 0, 0]);
    expect(runner.update(root, camera, W, H, 0.8, 3, 20)).toBe('idle');
  }
  // part way: the greys are each part's progress; paused, the tracers stop
  for (let i = 0; i < 100 && Math.max(...runner.known!) === 0; i++) run(1);
  const part = runner.known!;
  expect(part.length).toBe(3);
  expect(Math.max(...part)).toBeGreaterThan(0);
  expect(Math.min(...part)).toBeLessThan(W * H / 3);
  for (let i = 0; i < 10_000 && runner.samples < 8; i++) { runner.update(root, camera, W, H, 0.8, 3, 20); run(2); }
  expect(runner.samples).toBeGreaterThanOrEqual(8);
  expect(runner.samples).toBeLessThan(REFERENCE_RAYS);
  runner.pause();
  const ran = run(1000);
  expect(ran).toBeLessThan(1000);
  const samples = runner.samples;
  expect(samples).toBeLessThan(REFERENCE_RAYS);
  // resumed, done: the same K in every pixel
  const resumed = untilDone(runner, root, camera);
  expect(resumed).toContain('rays');
  expect(runner.samples).toBeGreaterThan(samples);
  expect(Array.from(runner.image!)).toEqual(expected);
  expect(runner.known).toBeNull();
  expect(runner.update(root, camera, W, H, 0.8, 3, 20)).toBe('idle');

  // the camera moved: a new view, started over
  camera.position.x -= 0.7;
  camera.lookAt(0, 0.4, 0);
  camera.updateMatrixWorld();
  const movedOnPage = new ReferenceRunner();
  untilDone(movedOnPage, root, camera);
  expect(Array.from(movedOnPage.image!)).not.toEqual(expected);
  const said = untilDone(runner, root, camera);
  expect(said[0]).toBe('started');
  expect(Array.from(runner.image!)).toEqual(Array.from(movedOnPage.image!));

  // a new scene (the box moved): sent to the tracers again
  root.children[1].position.x += 0.5;
  const newOnPage = new ReferenceRunner();
  untilDone(newOnPage, root, camera);
  untilDone(runner, root, camera);
  expect(Array.from(runner.image!)).toEqual(Array.from(newOnPage.image!));
  runner.dispose();
  onPage.dispose();
  movedOnPage.dispose();
  newOnPage.dispose();
});

test('tracers that fail hand the reference back to the page\'s thread, which gives the same K', () => {
  test.setTimeout(60_000);
  const root = sceneRoot(), camera = makeCamera();
  const onPage = new ReferenceRunner();
  untilDone(onPage, root, camera);
  const warn = console.warn;
  const warnings: string[] = [];
  console.warn = (...args: unknown[]) => { warnings.push(String(args[0])); };
  try {
    const runner = new ReferenceRunner(undefined, undefined, () => [standIn(true), standIn(true)]);
    untilDone(runner, root, camera);
    expect(runner.threads).toBe(0);
    expect(Array.from(runner.image!)).toEqual(Array.from(onPage.image!));
    runner.dispose();
  } finally {
    console.warn = warn;
  }
  expect(warnings.some((w) => /tracer failed/.test(w))).toBe(true);
  onPage.dispose();
});

test('as many tracers take a scene as their copies fit in the budget, at least one, and fewer give the same K', () => {
  const root = sceneRoot(), camera = makeCamera();
  const onPage = new ReferenceRunner();
  untilDone(onPage, root, camera);
  const gathered = gatherReferenceScene(root);
  const bytes = packedBytes(packScene(gathered, referenceBVH(gathered)));
  expect(bytes).toBeGreaterThan(0);
  const budgets: [number, number][] = [[1, 1], [2.5 * bytes, 2], [100 * bytes, 3]];
  for (const [budget, threads] of budgets) {
    const tracers = [standIn(), standIn(), standIn()];
    const runner = new ReferenceRunner(undefined, undefined, () => tracers, budget);
    untilDone(runner, root, camera);
    expect(runner.threads).toBe(threads);
    // the others got no view
    expect(tracers.slice(threads).every((t) => t.replies === 0)).toBe(true);
    expect(Array.from(runner.image!)).toEqual(Array.from(onPage.image!));
    runner.dispose();
  }
  onPage.dispose();
});

test('a scene that changes at every update goes to the tracers only once it holds, with the view', () => {
  const root = sceneRoot(), camera = makeCamera();
  const tracers = [standIn(), standIn()];
  const runner = new ReferenceRunner(undefined, undefined, () => tracers);
  const box = root.children[1];
  // an animation: the box moves every update, so no view holds
  for (let i = 0; i < 6; i++) {
    box.position.x = 0.1 * i;
    expect(runner.update(root, camera, W, H, 0.8, 3, 20)).toBe('started');
    run();
  }
  expect(tracers.map((t) => t.got.filter((g) => g === 'scene' || g === 'view'))).toEqual([[], []]);
  // it stops: the last scene, then its view, once each
  untilDone(runner, root, camera);
  expect(tracers.map((t) => t.got.filter((g) => g === 'scene' || g === 'view'))).toEqual([['scene', 'view'], ['scene', 'view']]);
  const onPage = new ReferenceRunner();
  untilDone(onPage, root, camera);
  expect(Array.from(runner.image!)).toEqual(Array.from(onPage.image!));
  runner.dispose();
  onPage.dispose();
});


test('in the first sweep the texture shows each pixel with rays over the block it stands for, and the image itself only where rays came', () => {
  const root = sceneRoot(), camera = makeCamera();
  const order = new SweepOrder(W, H);
  // the coarsest grid's pixels, one per update (a zero budget traces one pixel a step)
  const coarse = Math.ceil(W / 16) * Math.ceil(H / 16);
  const runner = new ReferenceRunner();
  const texel = (x: number, y: number) => (runner.texture.image.data as Float32Array)[(H - 1 - y) * W + x];
  // the texels that differ from the image's pixel `want` gives them, as "x,y"
  const differing = (want: (x: number, y: number) => number) => {
    const out: string[] = [];
    for (let y = 0; y < H; y++) for (let x = 0; x < W; x++) if (texel(x, y) !== runner.image![want(x, y)]) out.push(`${x},${y}`);
    return out;
  };
  for (let i = 0; i < 10_000 && (runner.known?.[0] ?? 0) < coarse; i++) runner.update(root, camera, W, H, 0.8, 3, 0);
  expect(runner.known).toEqual([coarse]);
  const coarseK = Array.from({ length: coarse }, (_, c) => runner.image![order.pixel(c)]);
  // occluded and open corners both, so a block that kept K = 1 would show
  expect(coarseK.some((k) => k < 0.9) && coarseK.some((k) => k === 1)).toBe(true);
  expect(differing((x, y) => (y & ~15) * W + (x & ~15))).toEqual([]);
  // the image (what the error is measured against once the sweep is over) has the coarse pixels' K alone
  expect(Array.from(runner.image!).filter((k, i) => order.rank(i % W, Math.floor(i / W)) >= coarse && k !== 1)).toEqual([]);
  // half way through the finer levels: each texel shows its own K or that of the finest pixel with rays standing for it
  for (let i = 0; i < 10_000 && runner.known![0] < W * H / 2; i++) runner.update(root, camera, W, H, 0.8, 3, 0);
  const known = runner.known![0];
  expect(differing((x, y) => {
    let s = 1;
    while (order.rank(x & ~(s - 1), y & ~(s - 1)) >= known) s *= 2;
    return (y & ~(s - 1)) * W + (x & ~(s - 1));
  })).toEqual([]);
  // once swept, the texture is the image
  for (let i = 0; i < 10_000 && runner.known; i++) runner.update(root, camera, W, H, 0.8, 3, 0);
  expect(runner.known).toBeNull();
  expect(differing((x, y) => y * W + x)).toEqual([]);
  runner.dispose();
});
