import * as THREE from 'three';
import { isWireframe, materialsOf, restoreMaterials, swapMaterials, type SwappedMaterials } from '../signature';

/**
 * Overlay stage: the scene's visible points, lines and sprites (isOverlay) and wireframe
 * meshes (isWireframe), which have no surface for the G-buffer, drawn by three with their
 * own materials over the lit view, depth-tested against the scene's depth (LightingPass
 * writes it to the canvas). The other meshes are left out of this draw by a material
 * three skips (visible false), not by hiding them, which would hide a line that is a
 * mesh's child too. Runs only in frames that have such objects (GeometryPass.overlays).
 */
export class OverlayPass {
  private readonly skip = new THREE.MeshBasicMaterial({ visible: false });
  private readonly swapped: SwappedMaterials = [];

  render(renderer: THREE.WebGLRenderer, scene: THREE.Object3D, camera: THREE.Camera): void {
    const sc = scene as THREE.Scene;
    const background = sc.isScene ? sc.background : null;
    // whatever throws in this draw, the scene gets its materials and background back
    try {
      scene.traverseVisible((o) => {
        const mesh = o as THREE.Mesh;
        // a wireframe is lines (isWireframe): drawn with its own material
        if (mesh.isMesh && materialsOf(mesh).length) swapMaterials(mesh, (m) => (isWireframe(m) ? m : this.skip), this.swapped);
      });
      // the sky is drawn already (LightingPass): three would clear to a colour or draw a texture again
      if (sc.isScene) sc.background = null;
      renderer.setRenderTarget(null);
      renderer.render(scene, camera);
    } finally {
      if (sc.isScene) sc.background = background;
      restoreMaterials(this.swapped);
    }
  }

  dispose(): void {
    this.skip.dispose();
  }
}
