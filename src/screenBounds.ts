import * as THREE from 'three';

const corner = new THREE.Vector3();
const clips = Array.from({ length: 8 }, () => new THREE.Vector4());
const edgePoint = new THREE.Vector4();
const viewProjection = new THREE.Matrix4();
const box = new THREE.Box3();

/**
 * The part of the screen the visible meshes under `root` can cover: the union of their
 * world bounding boxes projected by `camera`, written to `out` as (x0, y0, x1, y1) in
 * texture coordinates (0..1, y up). Outside it every pixel is background, so the
 * screen-space stages need not run there (Pipeline). A box is clipped at the near plane
 * first, as the rasterizer clips what it draws; where a corner is not finite (NaN
 * positions) the whole screen counts.
 */
export function screenBounds(root: THREE.Object3D, camera: THREE.Camera, out: THREE.Vector4): THREE.Vector4 {
  // the geometry pass would update them only after this
  root.updateMatrixWorld();
  viewProjection.multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse);
  // clip w is the view depth for a perspective camera (its near plane: w = near), 1 for an orthographic one
  const near = (camera as THREE.PerspectiveCamera).isPerspectiveCamera ? (camera as THREE.PerspectiveCamera).near : 0;
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  let whole = false;
  const add = (p: THREE.Vector4) => {
    const u = (p.x / p.w) * 0.5 + 0.5, v = (p.y / p.w) * 0.5 + 0.5;
    x0 = Math.min(x0, u); y0 = Math.min(y0, v); x1 = Math.max(x1, u); y1 = Math.max(y1, v);
  };
  root.traverseVisible((o) => {
    const mesh = o as THREE.Mesh;
    if (whole || !mesh.isMesh) return;
    const instanced = mesh as THREE.InstancedMesh;
    if (instanced.isInstancedMesh) {
      if (!instanced.boundingBox) instanced.computeBoundingBox();
      box.copy(instanced.boundingBox!);
    } else {
      if (!mesh.geometry.boundingBox) mesh.geometry.computeBoundingBox();
      box.copy(mesh.geometry.boundingBox!);
    }
    // an empty geometry has an inverted box: nothing to draw
    if (box.isEmpty()) return;
    for (let i = 0; i < 8; i++) {
      corner.set(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y, i & 4 ? box.max.z : box.min.z).applyMatrix4(mesh.matrixWorld);
      const p = clips[i].set(corner.x, corner.y, corner.z, 1).applyMatrix4(viewProjection);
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
  });
  if (whole) return out.set(0, 0, 1, 1);
  // nothing in front of the camera: an empty rectangle
  if (!(x1 >= x0)) return out.set(0, 0, 0, 0);
  const c = (x: number) => Math.min(1, Math.max(0, x));
  return out.set(c(x0), c(y0), c(x1), c(y1));
}
