// Bands of the ray-traced reference (src/reference.ts) and the camera they share with
// the page. Everything that decides a reference image is in this file, src/ and
// bench/reference.ts: those are what the cache key hashes.
import * as THREE from 'three';
import { buildScene } from '../src/scenes';
import { buildReferenceScene, ReferenceAO, type ReferenceScene } from '../src/reference';
import type { SceneId } from '../src/state';
import type { CameraSpec, RefJob, RefResult } from './jobs';

/** The PerspectiveCamera of a spec (lookAt the target, aspect = width / height), matrices updated. */
export function makeCamera(spec: CameraSpec): THREE.PerspectiveCamera {
  const cam = new THREE.PerspectiveCamera(spec.fov, spec.width / spec.height, spec.near, spec.far);
  cam.position.set(...spec.position);
  cam.lookAt(new THREE.Vector3(...spec.target));
  cam.updateProjectionMatrix();
  cam.updateMatrixWorld(true);
  return cam;
}

const scenes = new Map<SceneId, ReferenceScene>();

function sceneFor(id: SceneId): ReferenceScene {
  let s = scenes.get(id);
  if (!s) {
    s = buildReferenceScene(buildScene(id).root);
    scenes.set(id, s);
  }
  return s;
}

export function runRef(job: RefJob): RefResult {
  const t0 = performance.now();
  const { width: W } = job.camera;
  const H = job.camera.height;
  const h = job.y1 - job.y0;
  const scene = sceneFor(job.scene);
  const cam = makeCamera(job.camera);
  // the band's own frustum: pixel (x, y) of the band is pixel (x, y0 + y) of the full image,
  // centres at ((x + 0.5) / W, (y0 + y + 0.5) / H) in the full view
  cam.setViewOffset(W, H, 0, job.y0, W, h);
  cam.updateMatrixWorld(true);
  const last = job.snapshots[job.snapshots.length - 1];
  const ao = new ReferenceAO(scene, cam, W, h, job.radius, job.seed, last);
  const images: Float32Array[] = [];
  const counts: number[] = [];
  let taken = 0;
  for (const s of job.snapshots) {
    ao.step(s - taken, Infinity);
    taken = s;
    counts.push(ao.samples);
    images.push(ao.image.slice());
  }
  // primary hits again, through the same pixel centres as ReferenceAO.castPrimary, for the depth mask
  const toWorld = new THREE.Matrix4().multiplyMatrices(cam.matrixWorld, cam.projectionMatrixInverse);
  const view = cam.matrixWorldInverse;
  const depth = new Float32Array(W * h);
  let surface = 0;
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < W; x++) {
      const nx = ((x + 0.5) / W) * 2 - 1, ny = 1 - ((y + 0.5) / h) * 2;
      const from = new THREE.Vector3(nx, ny, -1).applyMatrix4(toWorld);
      const dir = new THREE.Vector3(nx, ny, 1).applyMatrix4(toWorld).sub(from);
      const far = dir.length();
      const hit = far > 0 ? scene.intersect(from, dir.divideScalar(far), far) : null;
      if (hit) {
        depth[y * W + x] = -hit.point.clone().applyMatrix4(view).z;
        surface++;
      }
    }
  }
  // a band with no geometry is exact from its primary rays on, and counts every ray (ReferenceAO.samples)
  job.snapshots.forEach((s, i) => {
    const want = surface > 0 ? s : last;
    if (counts[i] !== want) throw new Error(`reference band has ${counts[i]} rays, expected ${want}`);
  });
  return { images, depth, rays: surface * last, ms: performance.now() - t0 };
}
