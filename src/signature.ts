import type * as THREE from 'three';

// A 64-bit hash of numbers (two multiply-xor lanes over their float64 bits), for the
// signatures that tell when window.demo.scene was edited (geometrySignature,
// appearanceSignature). A hash, not the numbers joined: joining them took 92 ms for
// 10,000 meshes. Also what the signatures and the scene's readers share of a mesh: its
// map's matrix and texture-coordinate set, an attribute's version, its materials, which
// meshes are drawn.

const bits = new Float64Array(1);
const words = new Uint32Array(bits.buffer);

export class Hash64 {
  private a = 0x811c9dc5;
  private b = 0x01000193;

  add(x: number): void {
    bits[0] = x;
    this.a = Math.imul(this.a ^ words[0], 0x01000193);
    this.a = Math.imul(this.a ^ words[1], 0x01000193);
    this.b = Math.imul(this.b ^ words[1], 0x5bd1e995);
    this.b = Math.imul(this.b ^ words[0], 0x5bd1e995);
  }

  get value(): string {
    return `${this.a >>> 0}:${this.b >>> 0}`;
  }
}

/** A map's texture-coordinate transform (offset, repeat, rotation, centre), brought up to date where three would (matrixAutoUpdate). */
export function mapMatrix(map: THREE.Texture): THREE.Matrix3 {
  if (map.matrixAutoUpdate) map.updateMatrix();
  return map.matrix;
}

/**
 * The texture-coordinate set a map reads (three's `channel`, glTF's `texCoord`), 0 to 3;
 * above 3, which three has no attribute for, the first.
 */
export function mapChannel(map: THREE.Texture): 0 | 1 | 2 | 3 {
  const c = map.channel;
  return c === 1 || c === 2 || c === 3 ? c : 0;
}

/** The attribute of the texture-coordinate set a map reads (mapChannel), as three names it: 'uv', then 'uv1' to 'uv3'. */
export function mapUvAttribute(map: THREE.Texture): string {
  const c = mapChannel(map);
  return c === 0 ? 'uv' : `uv${c}`;
}

/** An attribute's version (-1 when there is none); an interleaved one keeps its version on its buffer. */
export function attributeVersion(a: THREE.BufferAttribute | THREE.InterleavedBufferAttribute | undefined): number {
  if (!a) return -1;
  return (a as THREE.InterleavedBufferAttribute).isInterleavedBufferAttribute ? (a as THREE.InterleavedBufferAttribute).data.version : (a as THREE.BufferAttribute).version;
}

/** A mesh's materials, one or an array, without an array's holes (three skips a group whose material is missing). */
export function materialsOf(mesh: THREE.Mesh): THREE.Material[] {
  return Array.isArray(mesh.material) ? mesh.material.filter(Boolean) : mesh.material ? [mesh.material] : [];
}

/** A mesh's own materials, noted while a pass draws it with others (swapMaterials). */
export type SwappedMaterials = [THREE.Mesh, THREE.Material | THREE.Material[]][];

/**
 * Gives `mesh` the material `swap` makes of each of its own (an array's holes stay holes,
 * which three skips as it does for the mesh's own), noting its own in `swapped` for
 * restoreMaterials. `swap` runs first: where it throws, the mesh keeps its own.
 */
export function swapMaterials(mesh: THREE.Mesh, swap: (m: THREE.Material) => THREE.Material, swapped: SwappedMaterials): void {
  const materials = Array.isArray(mesh.material) ? mesh.material.map((m) => m && swap(m)) : swap(mesh.material);
  swapped.push([mesh, mesh.material]);
  mesh.material = materials;
}

/** Gives back the materials swapMaterials noted, and empties the list. */
export function restoreMaterials(swapped: SwappedMaterials): void {
  for (const [mesh, material] of swapped) mesh.material = material;
  swapped.length = 0;
}

/**
 * Brings the world matrices under `root` up to date as three's render does for a scene:
 * unless the scene turned that off (matrixWorldAutoUpdate false: its owner updates them),
 * so what is measured and traced is what three draws.
 */
export function updateWorldAsDrawn(root: THREE.Object3D): void {
  if (root.matrixWorldAutoUpdate !== false) root.updateMatrixWorld();
}

/**
 * Calls `fn` for each mesh under `root` that three draws: visible, and on one of `layers`
 * where given (a camera's: three tests each object's own layers).
 */
export function forEachDrawnMesh(root: THREE.Object3D, layers: THREE.Layers | undefined, fn: (mesh: THREE.Mesh) => void): void {
  root.traverseVisible((o) => {
    if ((o as THREE.Mesh).isMesh && (!layers || layers.test(o.layers))) fn(o as THREE.Mesh);
  });
}

/**
 * Whether three draws `o` as points, a line or a sprite: no surface to occlude, so the
 * G-buffer leaves it out, and three draws it over the lit view (OverlayPass).
 */
export function isOverlay(o: THREE.Object3D): boolean {
  return (o as THREE.Points).isPoints === true || (o as THREE.Line).isLine === true || (o as THREE.Sprite).isSprite === true;
}

/**
 * Whether three draws the faces of a mesh with material `m` as their edges (`wireframe`):
 * lines, with no surface to occlude, so like points and lines (isOverlay) the G-buffer and
 * the reference leave them out and three draws them over the lit view (OverlayPass).
 */
export function isWireframe(m: THREE.Material): boolean {
  return (m as THREE.MeshBasicMaterial).wireframe === true;
}

/** What the G-buffer takes from a scene material (GeometryPass.standIn): the fields any of three's materials may have. */
export type SurfaceMaterial = THREE.Material & { color?: THREE.Color; roughness?: number; map?: THREE.Texture | null; flatShading?: boolean };

/**
 * What the G-buffer reads of the materials under `root` beyond the geometry
 * (geometrySignature), as a hash: each visible mesh's materials' colour, roughness, map
 * (its transform and texture-coordinate set), opacity, cut-out, vertex colours, side, visibility and flat shading, and its instances' colours; the
 * visible points, lines and sprites (isOverlay: where, their vertices, their materials' colour, opacity and visibility); and the
 * scene's background (the lit view's sky: a colour, or a texture or cube map). A
 * material edited through window.demo.scene changes it (App.followDirectEdits), and the
 * frame is drawn again.
 */
export function appearanceSignature(root: THREE.Object3D): string {
  const h = new Hash64();
  // one walk for the meshes and for the points, lines and sprites
  root.traverseVisible((o) => {
    const mesh = o as THREE.Mesh;
    if (mesh.isMesh) { meshLook(h, mesh); return; }
    // the points, lines and sprites three draws over the lit view (OverlayPass): which,
    // where, their vertices and their materials' look
    if (!isOverlay(o)) return;
    h.add(o.id); h.add(o.layers.mask);
    for (const e of o.matrixWorld.elements) h.add(e);
    const g = (o as THREE.Line).geometry;
    h.add(g.id); h.add(attributeVersion(g.getAttribute('position'))); h.add(attributeVersion(g.getAttribute('color')));
    h.add(g.drawRange.start); h.add(g.drawRange.count);
    for (const m of [(o as THREE.Line).material].flat()) {
      if (!m) continue;
      const c = (m as SurfaceMaterial).color;
      if (c) { h.add(c.r); h.add(c.g); h.add(c.b); }
      h.add(m.id); h.add(m.version); h.add(m.opacity); h.add(Number(m.visible));
    }
  });
  // the scene's background, which the lit view shows as the sky: a colour, or a texture
  // or cube map (loaded later: its version) as three draws it
  const sc = root as THREE.Scene;
  const background = sc.isScene ? sc.background as (THREE.Color & THREE.Texture) | null : null;
  if (background?.isColor) { h.add(background.r); h.add(background.g); h.add(background.b); } else h.add(-1);
  if (background?.isTexture) {
    h.add(background.id); h.add(background.version); h.add(background.mapping);
    for (const e of mapMatrix(background).elements) h.add(e);
    h.add(sc.backgroundBlurriness); h.add(sc.backgroundIntensity);
    h.add(sc.backgroundRotation.x); h.add(sc.backgroundRotation.y); h.add(sc.backgroundRotation.z);
  } else h.add(-1);
  return h.value;
}

/** A visible mesh's part of appearanceSignature: its materials' look and its instances' colours. */
function meshLook(h: Hash64, mesh: THREE.Mesh): void {
  h.add(mesh.id);
  for (const x of materialsOf(mesh)) {
    const src = x as SurfaceMaterial;
    if (src.color) { h.add(src.color.r); h.add(src.color.g); h.add(src.color.b); }
    h.add(src.roughness ?? -1);
    h.add(src.map ? src.map.id : -1);
    h.add(src.map ? src.map.version : -1);
    if (src.map) { for (const e of mapMatrix(src.map).elements) h.add(e); h.add(mapChannel(src.map)); }
    h.add(src.opacity); h.add(src.alphaTest); h.add(Number(src.vertexColors));
    h.add(src.side); h.add(Number(src.visible)); h.add(Number(Boolean(src.flatShading)));
  }
  const colours = (mesh as THREE.InstancedMesh).instanceColor;
  if (colours) h.add(colours.version);
}
