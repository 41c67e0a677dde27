import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { DRACOLoader } from 'three/examples/jsm/loaders/DRACOLoader.js';
import { KTX2Loader } from 'three/examples/jsm/loaders/KTX2Loader.js';
import { MeshoptDecoder } from 'three/examples/jsm/libs/meshopt_decoder.module.js';
import { materialsOf } from './signature';

function allFinite(a: THREE.BufferAttribute | THREE.InterleavedBufferAttribute): boolean {
  for (let i = 0; i < a.count; i++) {
    for (let c = 0; c < a.itemSize; c++) if (!Number.isFinite(a.getComponent(i, c))) return false;
  }
  return true;
}

function hasZeroNormal(a: THREE.BufferAttribute | THREE.InterleavedBufferAttribute): boolean {
  for (let i = 0; i < a.count; i++) if (a.getX(i) === 0 && a.getY(i) === 0 && a.getZ(i) === 0) return true;
  return false;
}

/**
 * Makes a loaded model safe to draw: meshes with non-finite positions are removed
 * (they would poison the depth buffer), missing, non-finite or zero normals are
 * recomputed. Returns a message per repair.
 */
export function sanitize(root: THREE.Object3D): string[] {
  const notes: string[] = [];
  const drop: THREE.Mesh[] = [];
  root.traverse((o) => {
    const m = o as THREE.Mesh;
    if (!m.isMesh) return;
    const g = m.geometry;
    const pos = g.getAttribute('position');
    const name = m.name || g.name || 'mesh';
    if (!pos || !allFinite(pos)) {
      notes.push(`${name}: non-finite vertex positions, mesh removed`);
      drop.push(m);
      return;
    }
    const n = g.getAttribute('normal');
    if (!n) {
      // glTF 2.0 (3.7.2.1): a primitive without normals is shaded with flat ones. Normals
      // averaged over shared vertices would bend a hard edge's faces towards each other,
      // and AO would shade the edge as a crease
      const flat = g.index ? g.toNonIndexed() : g;
      flat.computeVertexNormals();
      if (flat !== g) {
        m.geometry = flat;
        g.dispose();
      }
      // GLTFLoader gave such a primitive a flat-shaded copy of its material, whose normals
      // from screen derivatives are less exact than these (a tap at scale 0.01 of the
      // stress suite flipped): the computed flat normals shade the same
      for (const x of materialsOf(m)) {
        (x as THREE.MeshStandardMaterial).flatShading = false;
        x.needsUpdate = true;
      }
      notes.push(`${name}: no normals, flat ones computed`);
    } else if (!allFinite(n) || hasZeroNormal(n)) {
      notes.push(`${name}: invalid normals, recomputed`);
      g.deleteAttribute('normal');
      g.computeVertexNormals();
    }
  });
  for (const m of drop) {
    m.removeFromParent();
    m.geometry.dispose();
  }
  return notes;
}

/**
 * Loads a .glb/.gltf (Draco- or meshopt-compressed too, with KTX2 textures too),
 * reporting progress in [0, 1] where known. The Draco decoder and the Basis Universal
 * transcoder are fetched from ./draco/ and ./basis/ (see vite.config.ts) only when a
 * file uses them, and their workers end with the load. `renderer` tells the KTX2 loader
 * which compressed formats the GPU takes.
 */
export async function loadModel(url: string, renderer: THREE.WebGLRenderer, onProgress: (f: number) => void): Promise<THREE.Group> {
  // the WebAssembly decoder (the loader's default where WebAssembly exists)
  const draco = new DRACOLoader().setDecoderPath(new URL('draco/', document.baseURI).href);
  const ktx2 = new KTX2Loader().setTranscoderPath(new URL('basis/', document.baseURI).href).detectSupport(renderer);
  const loader = new GLTFLoader().setMeshoptDecoder(MeshoptDecoder).setDRACOLoader(draco).setKTX2Loader(ktx2);
  try {
    const gltf = await loader.loadAsync(url, (e) => {
      if (e.lengthComputable && e.total > 0) onProgress(e.loaded / e.total);
    });
    const root = new THREE.Group();
    root.add(gltf.scene);
    return root;
  } finally {
    draco.dispose();
    ktx2.dispose();
  }
}
