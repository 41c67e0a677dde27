import { test, expect, type Page } from '@playwright/test';
import { leavesScene, meanAt, openDemo, pixelOf, referenceRays, screenshot, type Image } from './helpers';
import { runDepth } from '../../bench/depth';
import { SweepOrder } from '../../src/reference';

const readAO = (page: Page) => page.evaluate(async () => { const a = await window.demo.readAO(); return { width: a.width, height: a.height, data: Array.from(a.data) }; });

test('the reference method converges progressively without blocking the page', async ({ page }) => {
  await openDemo(page, 'scene=corner&method=reference&view=ao');
  await referenceRays(page, 8);
  // the page keeps answering while the reference runs
  const t0 = Date.now();
  await page.evaluate(() => window.demo.getState());
  expect(Date.now() - t0).toBeLessThan(2000);
  const ao = await readAO(page);
  expect(ao.data.every((k) => Number.isFinite(k) && k >= 0 && k <= 1)).toBe(true);
  const corner = (await pixelOf(page, [-1.95, 0.05, -1.95]))!;
  const open = (await pixelOf(page, [2.6, 0, 0.6]))!;
  // a floor-wall-wall corner: K near 1/4 for R much larger than the distance to the walls
  expect(meanAt(ao, corner)).toBeLessThan(0.5);
  expect(meanAt(ao, open)).toBe(1);
});

test('the error view measures SSAO and SAAO against the reference', async ({ page }) => {
  await openDemo(page, 'scene=corner&method=ssao&view=error');
  await referenceRays(page, 8);
  for (const method of ['ssao', 'saao', 'off'] as const) {
    await page.evaluate((m) => window.demo.setState({ method: m }), method);
    const e = await page.evaluate(() => window.demo.measureError());
    expect(e, method).not.toBeNull();
    expect(Number.isFinite(e!.rmse) && Number.isFinite(e!.bias)).toBe(true);
    if (method === 'off') {
      // no AO means K = 1 everywhere: the error is the reference's own occlusion, positive
      expect(e!.bias).toBeGreaterThan(0.01);
    } else {
      expect(e!.rmse, method).toBeLessThan(0.25);
    }
  }
  // a camera moved starts the reference over: no error until it has rays of the new view
  // (once, K of the new view was measured against the old view's image, samples 0)
  const e = await page.evaluate(() => {
    window.demo.camera.position.x += 1;
    window.demo.camera.lookAt(-0.6, 0.4, -0.4);
    return window.demo.measureError();
  });
  expect(e).toBeNull();
  await referenceRays(page, 8);
  expect(await page.evaluate(() => window.demo.measureError())).not.toBeNull();
});

test('while the reference accumulates, the error view shows the method\'s K in greys where it has no rays yet, and only the view is drawn again', async ({ page }) => {
  await openDemo(page, 'scene=corner&method=ssao');
  // the canvas's pixels from row y0 down in the error view's "no rays yet" greys, K in
  // 64-191 (an error's colour has its blue or its red channel at 255, white included)
  const grey = (img: Image, y0 = 0) => {
    let n = 0;
    for (let i = y0 * img.width * 4; i < img.data.length; i += 4) {
      const [r, g, b] = img.data.subarray(i, i + 3);
      if (r === g && g === b && r >= 63 && r <= 192) n++;
    }
    return n;
  };
  // the frame that opens the error view, read in its own task (before the canvas is shown
  // and cleared): the reference has no rays yet (its workers get a view once it has held
  // for two updates; traced on the page's thread, it has one frame's 12 ms)
  const first = await page.evaluate(async () => {
    await window.demo.setState({ view: 'error' });
    const canvas = document.getElementById('canvas') as HTMLCanvasElement;
    const copy = Object.assign(document.createElement('canvas'), { width: canvas.width, height: canvas.height });
    const ctx = copy.getContext('2d')!;
    ctx.drawImage(canvas, 0, 0);
    return { width: copy.width, height: copy.height, data: Array.from(ctx.getImageData(0, 0, copy.width, copy.height).data), samples: window.demo.reference().samples };
  });
  // the first sweep gives 4 rays to each pixel, coarse to fine: its lower rows, the floor,
  // have none or few yet. They read K = 1, and showed K - 1 as error (no grey)
  expect(first.samples).toBe(0);
  const rows = 10;
  expect(grey({ ...first, data: new Uint8Array(first.data) }, first.height - rows)).toBeGreaterThan(0.9 * rows * first.width);
  // the frames after it have nothing new but rays: they draw only the view, over the
  // G-buffer and AO of the last full frame
  await page.waitForTimeout(300);
  expect(await page.evaluate(() => window.demo.passes())).toEqual(['display']);
  await referenceRays(page, 4);
  expect(grey(await screenshot(page))).toBe(0);
  // the panel's error, measured once a second from what the last full frame read back,
  // is what a measure that draws its own frame gives, once the reference is done
  await expect.poll(() => page.evaluate(() => window.demo.reference().done), { timeout: 120_000 }).toBe(true);
  const shown = page.locator('.lil-controller', { hasText: 'error vs reference' }).locator('input');
  await expect.poll(() => shown.inputValue(), { timeout: 5000 }).toContain('(256 rays)');
  const e = (await page.evaluate(() => window.demo.measureError()))!;
  expect(await shown.inputValue()).toContain(`RMSE ${e.rmse.toFixed(4)}`);
});

test('the first sweep goes coarse to fine: part way, the greys are the pixels past each tracer\'s progress in the sweep order', async ({ page }) => {
  // 640x360, so that the sweep lasts the few screenshots it takes to catch it part way
  await page.setViewportSize({ width: 640, height: 360 });
  await openDemo(page, 'scene=corner&method=ssao');
  const depth = await page.evaluate(async () => { const d = await window.demo.readBuffer('depth'); return { width: d.width, height: d.height, z: Array.from(d.data.filter((_, i) => i % 4 === 0)) }; });
  const { width, height } = depth;
  const order = new SweepOrder(width, height);
  await page.evaluate(() => window.demo.setState({ view: 'error' }));
  // a screenshot part way through the sweep: between 5 % and 95 % of the pixels with geometry in greys
  let greys: boolean[] = [];
  let share = 0;
  for (let i = 0; i < 60 && !(share > 0.05 && share < 0.95); i++) {
    const img = await screenshot(page);
    expect([img.width, img.height]).toEqual([width, height]);
    greys = depth.z.map((z, j) => {
      const [r, g, b] = img.data.subarray(4 * j, 4 * j + 3);
      return z > 0 && r === g && g === b && r >= 63 && r <= 192;
    });
    share = greys.filter(Boolean).length / depth.z.filter((z) => z > 0).length;
  }
  expect(share).toBeGreaterThan(0.05);
  expect(share).toBeLessThan(0.95);
  // per tracer (ranks r with r mod parts its index), every pixel with geometry it has reached
  // comes before every one it has not (the lighting shader's rank is SweepOrder's)
  const parts = Math.max(1, await page.evaluate(() => window.demo.reference().threads));
  const reached = new Array(parts).fill(-1), unreached = new Array(parts).fill(Infinity);
  depth.z.forEach((z, j) => {
    if (z <= 0) return;
    const rank = order.rank(j % width, Math.floor(j / width));
    if (greys[j]) unreached[rank % parts] = Math.min(unreached[rank % parts], rank);
    else reached[rank % parts] = Math.max(reached[rank % parts], rank);
  });
  for (let p = 0; p < parts; p++) expect(reached[p], `part ${p}`).toBeLessThan(unreached[p]);
  // coarse to fine: pixels in the bottom 16 rows have rays already (a top-down sweep reached them last)
  expect(depth.z.some((z, j) => z > 0 && !greys[j] && j >= (height - 16) * width)).toBe(true);
});

test('the split view\'s labels measure each side\'s own method against the reference, right of the divider the compared one', async ({ page }) => {
  // against the depth-buffer reference, which is the same in every page once done
  const hash = 'scene=corner&errorref=depth';
  const done = () => page.waitForFunction(() => window.demo.depthReference().done, null, { timeout: 60_000, polling: 200 });
  await openDemo(page, `${hash}&method=reference-depth`);
  await done();
  const ref = await readAO(page);
  const depth = await page.evaluate(async () => Array.from((await window.demo.readBuffer('depth')).data.filter((_, i) => i % 4 === 0)));
  const cut = Math.round(0.5 * ref.width);
  const rmse = (k: number[], x0: number, x1: number) => {
    let se = 0, n = 0;
    for (let i = 0; i < k.length; i++) { const x = i % ref.width; if (depth[i] > 0 && x >= x0 && x < x1) { se += (k[i] - ref.data[i]) ** 2; n++; } }
    return Math.sqrt(se / n);
  };
  const own: Record<string, number[]> = {};
  for (const m of ['ssao', 'saao']) {
    await openDemo(page, `${hash}&method=${m}`);
    const k = (await readAO(page)).data;
    own[m] = [rmse(k, 0, cut), rmse(k, cut, ref.width)];
  }
  // SSAO's and SAAO's errors on the right differ: the label tells which it measured
  expect(Math.abs(own.ssao[1] - own.saao[1])).toBeGreaterThan(0.003);
  await openDemo(page, `${hash}&method=ssao&compare=saao&split=0.5`);
  await done();
  const shown = async (side: string) => Number((await page.locator(`#label-${side}`).textContent())?.match(/RMSE ([0-9.]+)/)?.[1]);
  await expect.poll(() => shown('right'), { timeout: 10_000 }).toBeGreaterThan(0);
  // the labels round to 3 decimals; the right one read SSAO's error there before. They
  // are measured once a second: the last measure with the reference done may come up to
  // a second after it (read at once, a full run's label once came from the rays before)
  await expect.poll(async () => Math.abs((await shown('left')) - own.ssao[0]), { timeout: 5000 }).toBeLessThan(0.0006);
  await expect.poll(async () => Math.abs((await shown('right')) - own.saao[1]), { timeout: 5000 }).toBeLessThan(0.0006);
});

test('the depth-buffer reference converges on the GPU, and the error view can use it', async ({ page }) => {
  await openDemo(page, 'scene=corner&method=reference-depth&view=ao');
  await expect.poll(() => page.evaluate(() => window.demo.depthReference().done), { timeout: 90_000 }).toBe(true);
  expect(await page.evaluate(() => window.demo.depthReference().samples)).toBe(256);
  const ao = await readAO(page);
  expect(ao.data.every((k) => Number.isFinite(k) && k >= 0 && k <= 1)).toBe(true);
  const corner = (await pixelOf(page, [-1.95, 0.05, -1.95]))!;
  const open = (await pixelOf(page, [2.6, 0, 0.6]))!;
  expect(meanAt(ao, corner)).toBeLessThan(0.5);
  expect(meanAt(ao, open)).toBeGreaterThan(0.97);
  await page.evaluate(() => window.demo.setState({ method: 'ssao', view: 'error', errorRef: 'depth' }));
  const e = await page.evaluate(() => window.demo.measureError());
  expect(e!.samples).toBe(256);
  expect(e!.rmse).toBeGreaterThan(0);
  expect(e!.rmse).toBeLessThan(0.2);
});

test('SAAO\'s error does not hinge on the kernel seed: each tile place has its own elevation', async ({ page }) => {
  // with one kernel for every pixel, SAAO 8 (one ray per axis) had one elevation per
  // image, drawn by the seed: against this reference its RMSE ran from 0.034 to 0.077
  // over seeds 1-6 here, the bias from -0.019 to +0.027 (0.034-0.039 and within 0.004 now)
  await openDemo(page, 'scene=corner&method=reference-depth&view=ao');
  await expect.poll(() => page.evaluate(() => window.demo.depthReference().done), { timeout: 90_000 }).toBe(true);
  const rmse: number[] = [];
  for (const seed of [1, 2, 3, 4, 5, 6]) {
    await page.evaluate((sd) => window.demo.setState({ method: 'saao', saaoSamples: 8, view: 'error', errorRef: 'depth', seed: sd }), seed);
    const e = (await page.evaluate(() => window.demo.measureError()))!;
    expect(Math.abs(e.bias), `seed ${seed}`).toBeLessThan(0.012);
    rmse.push(e.rmse);
  }
  expect(Math.max(...rmse) - Math.min(...rmse)).toBeLessThan(0.012);
  expect(Math.max(...rmse)).toBeLessThan(0.045);
});

// A sphere of 112,000 triangles (over WORKER_TRIANGLES) on corner's floor, made with the page's own three classes
async function addBigSphere(page: Page): Promise<void> {
  await page.evaluate(() => {
    const d = window.demo, mesh0 = d.scene.getObjectByProperty('isMesh', true) as any;
    const W = 400, H = 140, pos = new Float32Array((W + 1) * (H + 1) * 3);
    let k = 0;
    for (let j = 0; j <= H; j++) for (let i = 0; i <= W; i++) {
      const th = (j / H) * Math.PI, ph = (i / W) * 2 * Math.PI;
      pos[k++] = 0.5 + 0.4 * Math.sin(th) * Math.cos(ph); pos[k++] = 0.4 + 0.4 * Math.cos(th); pos[k++] = 0.5 + 0.4 * Math.sin(th) * Math.sin(ph);
    }
    const idx = new Uint32Array(W * H * 6);
    let q = 0;
    for (let j = 0; j < H; j++) for (let i = 0; i < W; i++) { const a = j * (W + 1) + i, b = a + W + 1; idx.set([a, b, a + 1, b, b + 1, a + 1], q); q += 6; }
    const BA = Object.getPrototypeOf(mesh0.geometry.getAttribute('position').constructor);
    const g = new mesh0.geometry.constructor();
    g.setAttribute('position', new BA(pos, 3));
    g.setIndex(new BA(idx, 1));
    g.computeVertexNormals();
    d.scene.add(new mesh0.constructor(g, mesh0.material));
  });
}

test('a large scene\'s BVH is built in a worker, with the same reference K as one built on the page', async ({ page, context }) => {
  // two BVH builds of 112,000 triangles and two references: about a minute alone on this
  // machine's SwiftShader, two in a fresh clone's full run (which once hit the default 120 s)
  test.setTimeout(360_000);
  const traced = async (p: Page) => {
    await p.setViewportSize({ width: 160, height: 90 });
    await openDemo(p, 'scene=corner&method=reference&view=ao');
    await addBigSphere(p);
    await expect.poll(() => p.evaluate(() => window.demo.reference().done), { timeout: 170_000 }).toBe(true);
    return {
      k: await p.evaluate(async () => Array.from((await window.demo.readAO()).data)),
      worker: await p.evaluate(() => performance.getEntriesByType('resource').some((e) => /generateMeshBVH\.worker/.test(e.name))),
    };
  };
  const inWorker = await traced(page);
  expect(inWorker.worker).toBe(true);
  // a page whose worker cannot load builds the same BVH itself, once the worker has failed
  const other = await context.newPage();
  const warnings: string[] = [];
  other.on('console', (m) => { if (m.type() === 'warning') warnings.push(m.text()); });
  await other.route(/generateMeshBVH\.worker/, (r) => r.abort());
  const onPage = await traced(other);
  expect(warnings.some((w) => /BVH worker failed/.test(w))).toBe(true);
  // the same triangles and BVH options: the same hits, so the same K
  expect(inWorker.k.length).toBe(160 * 90);
  expect(inWorker.k).toEqual(onPage.k);
  // and the sphere occludes the floor around it
  expect(inWorker.k.filter((k) => k < 0.9).length).toBeGreaterThan(500);
});

test('the reference is traced in workers, and a page whose worker cannot load traces the same K on its own thread', async ({ page, context }) => {
  const traced = async (p: Page) => {
    await p.setViewportSize({ width: 160, height: 90 });
    await openDemo(p, 'scene=corner&method=reference&view=ao');
    await expect.poll(() => p.evaluate(() => window.demo.reference().done), { timeout: 100_000 }).toBe(true);
    return {
      k: await p.evaluate(async () => Array.from((await window.demo.readAO()).data)),
      threads: await p.evaluate(() => window.demo.reference().threads),
      loaded: await p.evaluate(() => performance.getEntriesByType('resource').some((e) => /referenceWorker/.test(e.name))),
    };
  };
  const inWorkers = await traced(page);
  expect(inWorkers.loaded).toBe(true);
  expect(inWorkers.threads).toBeGreaterThanOrEqual(1);
  const other = await context.newPage();
  const warnings: string[] = [];
  other.on('console', (m) => { if (m.type() === 'warning') warnings.push(m.text()); });
  await other.route(/referenceWorker/, (r) => r.abort());
  const onPage = await traced(other);
  expect(warnings.some((w) => /tracer failed/.test(w))).toBe(true);
  expect(onPage.threads).toBe(0);
  // each pixel seeded by its place in the image, whoever traces it: the same K
  expect(inWorkers.k.length).toBe(160 * 90);
  expect(inWorkers.k).toEqual(onPage.k);
  expect(inWorkers.k.filter((k) => k < 0.5).length).toBeGreaterThan(100);
});

// Four spheres on a floor in place of corner's meshes, made with the page's own three classes
async function spheresOnFloor(page: Page): Promise<void> {
  await page.evaluate(() => {
    const d = window.demo, mesh0 = d.scene.getObjectByProperty('isMesh', true) as any;
    d.scene.traverse((o: any) => { if (o.isMesh) o.visible = false; });
    const BA = Object.getPrototypeOf(mesh0.geometry.getAttribute('position').constructor);
    const grid = (W: number, H: number, f: (u: number, v: number) => number[]) => {
      const pos = new Float32Array((W + 1) * (H + 1) * 3), idx = new Uint32Array(W * H * 6);
      let k = 0, q = 0;
      for (let j = 0; j <= H; j++) for (let i = 0; i <= W; i++) for (const c of f(i / W, j / H)) pos[k++] = c;
      for (let j = 0; j < H; j++) for (let i = 0; i < W; i++) { const a = j * (W + 1) + i, b = a + W + 1; idx.set([a, b, a + 1, b, b + 1, a + 1], q); q += 6; }
      const g = new mesh0.geometry.constructor();
      g.setAttribute('position', new BA(pos, 3));
      g.setIndex(new BA(idx, 1));
      g.computeVertexNormals();
      d.scene.add(new mesh0.constructor(g, mesh0.material));
    };
    grid(2, 2, (u, v) => [(u - 0.5) * 20, 0, (v - 0.5) * 20]);
    for (const [cx, cz, r] of [[-1.2, 0, 0.6], [0.3, -0.5, 0.8], [1.5, 0.6, 0.4], [0, 1.2, 0.3]]) {
      grid(96, 48, (u, v) => [cx + r * Math.sin(v * Math.PI) * Math.cos(-u * 2 * Math.PI), r + r * Math.cos(v * Math.PI), cz + r * Math.sin(v * Math.PI) * Math.sin(-u * 2 * Math.PI)]);
    }
  });
  await page.evaluate(() => window.demo.setState({}));
}

test('the depth-buffer reference is not darkened by its own surface on silhouettes and grazing floors, and the benchmark\'s CPU one agrees with it', async ({ page }) => {
  // Once, a step read the nearest texel of a silhouette or of a far grazing floor at a
  // depth slope above its 1e-4 tolerance, or the pixel's own texel: occluded by its own
  // surface. On this view its RMSE against the ray-traced reference was 0.086 (bias
  // -0.019, 1,724 pixels over 0.15 too dark; at 128 rays), above SSAO 32's 0.029
  test.setTimeout(240_000);
  await openDemo(page, 'scene=corner&radius=0.4&cam=0,1.2,5,0,0.6,0&method=reference&view=ao');
  await spheresOnFloor(page);
  await referenceRays(page, 64);
  const traced = await readAO(page);
  await page.evaluate(() => window.demo.setState({ method: 'reference-depth' }));
  await expect.poll(() => page.evaluate(() => window.demo.depthReference().done), { timeout: 90_000 }).toBe(true);
  const gpu = await readAO(page);
  const buffers = await page.evaluate(async () => {
    const d = await window.demo.readBuffer('depth'), n = await window.demo.readBuffer('normal');
    const depth: number[] = [], normal: number[] = [];
    for (let i = 0; i < d.data.length; i += 4) { depth.push(d.data[i]); normal.push(n.data[i], n.data[i + 1], n.data[i + 2]); }
    return { depth, normal, proj: window.demo.camera.projectionMatrix.elements.slice(), projInv: window.demo.camera.projectionMatrixInverse.elements.slice(), radius: window.demo.getState().radius };
  });
  const W = gpu.width, H = gpu.height;
  const depth = Float32Array.from(buffers.depth);
  const cpu = runDepth({
    kind: 'depth', width: W, height: H, y0: 0, y1: H, depth, normal: Float32Array.from(buffers.normal),
    proj: buffers.proj, projInv: buffers.projInv, radius: buffers.radius, rays: 64, steps: 24, seed: 1,
    variants: [{ kind: 'ray', thickness: buffers.radius }],
  }).images[0];
  // error over the geometry; silhouettes: pixels whose depth differs from a neighbour's by over 5 %
  const stats = (a: ArrayLike<number>, b: ArrayLike<number>, only = (_i: number) => true) => {
    let s = 0, s2 = 0, n = 0;
    for (let i = 0; i < W * H; i++) if (depth[i] > 0 && only(i)) { const e = a[i] - b[i]; s += e; s2 += e * e; n++; }
    return { bias: s / n, rmse: Math.sqrt(s2 / n), n };
  };
  const edge = (i: number) => [i - 1, i + 1, i - W, i + W].some((j) => j >= 0 && j < W * H && Math.abs(depth[j] - depth[i]) > 0.05 * depth[i]);
  const gpuErr = stats(gpu.data, traced.data);
  expect(gpuErr.rmse).toBeLessThan(0.045);
  expect(Math.abs(gpuErr.bias)).toBeLessThan(0.008);
  // on the silhouettes the two agree too, within the noise of 64 and 256 rays
  const edges = stats(cpu, gpu.data, edge);
  expect(edges.n).toBeGreaterThan(300);
  expect(Math.abs(edges.bias)).toBeLessThan(0.01);
  expect(edges.rmse).toBeLessThan(0.04);
  const all = stats(cpu, gpu.data);
  expect(Math.abs(all.bias)).toBeLessThan(0.005);
  expect(all.rmse).toBeLessThan(0.03);
  expect(stats(cpu, traced.data).rmse).toBeLessThan(0.045);
});

test('with the back layer on, the depth-buffer reference reads it too: the floor of what two layers tell', async ({ page }) => {
  // one layer, R thick: the colonnade's depth-buffer reference read 0.127 against the
  // ray-traced one, above SSAO 32 with the back layer (0.036); with both layers 0.021, and
  // on city 0.053 -> 0.037 (320x180, 128-ray reference)
  test.setTimeout(240_000);
  const error = async (backdepth: boolean) => {
    // the passes of the frame that draws the change (later ones, while only the ray-traced
    // reference gains rays, draw the view alone)
    const passes = await page.evaluate(async (b) => { await window.demo.setState({ backdepth: b }); return window.demo.passes(); }, backdepth);
    expect(passes.includes('geometry-back')).toBe(backdepth);
    await expect.poll(() => page.evaluate(() => window.demo.depthReference().done), { timeout: 120_000 }).toBe(true);
    return (await page.evaluate(() => window.demo.measureError()))!.rmse;
  };
  for (const [view, factor] of [['model=models/colonnade.glb', 0.5], ['scene=city', 0.9]] as const) {
    await openDemo(page, `${view}&view=error&method=reference-depth`);
    await referenceRays(page, 64);
    const one = await error(false), two = await error(true);
    expect(two, view).toBeLessThan(factor * one);
  }
});

test('the back layer (backdepth) takes the halo off a wall behind thin pillars, and keeps a city\'s blocks occluding', async ({ page }) => {
  // without it, R thick, every tap behind a pillar (0.16 thick, R 0.45) counted as inside
  // it: SSAO 32's RMSE on the sample colonnade 0.106, darker than no AO (0.103); with it
  // 0.036 (SAAO 8 0.097 -> 0.039), and on city 0.058 -> 0.051 (320x180, 128-ray reference)
  test.setTimeout(240_000);
  const error = async (method: string, backdepth: boolean) => {
    await page.evaluate(([m, b]) => window.demo.setState({ method: m as 'ssao', backdepth: b as boolean }), [method, backdepth]);
    const k = await page.evaluate(async () => Array.from((await window.demo.readAO()).data));
    expect(k.every((x) => Number.isFinite(x) && x >= 0 && x <= 1)).toBe(true);
    return (await page.evaluate(() => window.demo.measureError()))!.rmse;
  };
  await openDemo(page, 'model=models/colonnade.glb&view=error');
  await referenceRays(page, 64);
  for (const method of ['ssao', 'saao']) {
    const without = await error(method, false), withBack = await error(method, true);
    expect(withBack, method).toBeLessThan(0.6 * without);
  }
  await openDemo(page, 'scene=city&view=error');
  await referenceRays(page, 64);
  const without = await error('ssao', false), withBack = await error('ssao', true);
  expect(withBack).toBeLessThan(without);
});

test('the back layer takes a leaf over the ground for a sheet, not a solid reaching down to the ground', async ({ page }) => {
  // behind a double-sided leaf the back layer finds no face turned away, only the ground
  // facing the camera. The leaf was taken R deep there, as with one layer, and the back
  // layer changed little: without / with it SSAO 32 0.0602 / 0.0600, SAAO 8 0.0562 /
  // 0.0560, the depth-buffer reference 0.0681 / 0.0679. Taken a stride deep: 0.0462,
  // 0.0474 and 0.0491 with it (320x180, 64-ray reference)
  test.setTimeout(240_000);
  await openDemo(page, 'scene=corner&view=error');
  await leavesScene(page);
  await referenceRays(page, 64);
  const error = async (method: string, backdepth: boolean) => {
    await page.evaluate(([m, b]) => window.demo.setState({ method: m as 'ssao', backdepth: b as boolean }), [method, backdepth]);
    if (method === 'reference-depth') await expect.poll(() => page.evaluate(() => window.demo.depthReference().done), { timeout: 120_000 }).toBe(true);
    return (await page.evaluate(() => window.demo.measureError()))!.rmse;
  };
  for (const [method, factor] of [['ssao', 0.85], ['saao', 0.9], ['reference-depth', 0.85]] as const) {
    const without = await error(method, false), withBack = await error(method, true);
    expect(withBack, method).toBeLessThan(factor * without);
  }
});

test('where R covers a few pixels, zoomed out or small, the SSAO box gives way to a 2x2 block and the SAAO Gaussian to a binomial: the creases keep their dark', async ({ page }) => {
  // the corner scene's default camera 10 times as far out (R over 1-4 pixels), and the
  // corner with R = 0.1 (2-5 pixels). The 4x4 box reached past R there and smeared each
  // crease's dark over open floor: 0.1035 and 0.0297 before the change, 0.0859 and 0.0257
  // after (0.0826 and 0.0245 since the taps move to their texel's centre), against 256- and
  // 128-ray references. SAAO's 9-tap Gaussian did the same 10 times out: 0.1169 before its
  // binomial, 0.1006 after
  const cases = [
    ['cam=37.4,22.4,47.6,-0.6,0.4,-0.4', 64, { ssao: 0.095, saao: 0.107 }],
    ['radius=0.1', 128, { ssao: 0.028 }],
  ] as const;
  for (const [hash, rays, limits] of cases) {
    await openDemo(page, `scene=corner&method=ssao&view=error&${hash}`);
    await referenceRays(page, rays);
    for (const [method, limit] of Object.entries(limits)) {
      await page.evaluate((method) => window.demo.setState({ method: method as 'ssao' | 'saao' }), method);
      expect((await page.evaluate(() => window.demo.measureError()))!.rmse, `${method} ${hash}`).toBeLessThan(limit);
    }
  }
});
