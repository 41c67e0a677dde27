import * as THREE from 'three';
import type { Precision } from '../state';
import { shader } from '../shaders';
import { freeTarget } from './FullscreenPass';
import { viewRay } from '../viewRay';
import { reachesPastScreen } from '../screenBounds';
import { isOverlay, isWireframe, mapChannel, mapMatrix, materialsOf, restoreMaterials, swapMaterials, type SurfaceMaterial, type SwappedMaterials } from '../signature';

/**
 * Geometry stage (seed 2.2.1): draws the scene once into a three-target G-buffer.
 * Formats, chosen for what the later stages read (float targets need EXT_color_buffer_float):
 * - 0, R32F linear view depth: fp16 depth steps by 0.03 at z = 32 (larger than a typical
 *   bias) and bands; fp32 is exact enough at any scale. Position is rebuilt from it.
 * - 1, RGBA8 view normal, its octahedral code in 12 + 12 bits (common/octahedral.glsl):
 *   a step of 5e-4 per coordinate, as fine as fp16's, in half of RGBA16F's bytes, and
 *   SwiftShader converts to fp16 slowly (this pass took 38 against 29 ms on bunny at
 *   1280x720).
 *   The `precision` key's float formats hold xyz (RGB16F is not renderable).
 * - 2, RGBA8 albedo + specular: colours need only 8 bits.
 * Plus a depth texture for the depth test, which the AO stages at full resolution reuse as
 * their geometry mask (OcclusionPass.setMask).
 */
export class GeometryPass {
  readonly target: THREE.WebGLRenderTarget;
  /** Shared by reference with every screen-space pass; updated once per frame here. */
  readonly uniforms = {
    tDepth: { value: null as THREE.Texture | null },
    tNormal: { value: null as THREE.Texture | null },
    cameraProjectionMatrix: { value: new THREE.Matrix4() },
    viewRay: { value: new THREE.Vector4() },
    cameraOrtho: { value: false },
    normalPacked: { value: true },
  };
  /** Each scene material's stand-ins (standIn) for the G-buffer and the back layer, and the listener that frees them with its material. */
  private readonly materials = new Map<THREE.Material, { standIn: THREE.ShaderMaterial; back: THREE.ShaderMaterial | null; freed: () => void }>();
  /**
   * The back layer (renderBack, state backdepth), RG32F at the G-buffer's size: at each
   * pixel 1/z of the nearest face behind the G-buffer's surface that faces away from the
   * camera (R) and of the nearest that faces it (G), 0 for none. Made when first drawn,
   * freed by releaseBack.
   */
  private back: THREE.WebGLRenderTarget | null = null;
  private width = 1;
  private height = 1;
  /** The stand-ins' view ray and projection (geometry.frag.glsl, surfaceDepth): this pass's uniforms and the target's size, shared by reference. */
  private readonly rayUniforms = {
    viewRay: this.uniforms.viewRay,
    cameraProjectionMatrix: this.uniforms.cameraProjectionMatrix,
    targetSize: { value: new THREE.Vector2(1, 1) },
  };
  private readonly swapped: SwappedMaterials = [];
  /** This frame's scene materials of a mesh whose faces may reach far past the screen (reachesPastScreen), found in the G-buffer's draw and kept for the back layer's: their stand-ins take the depth from the face's plane (PLANE_DEPTH). */
  private readonly pastScreen = new Set<THREE.Material>();
  private readonly eye = new THREE.Vector3();
  private readonly hidden: THREE.Object3D[] = [];
  /** How many visible points, lines and sprites the last draw left out (isOverlay), which OverlayPass draws over the lit view. */
  overlays = 0;
  private readonly clearColor = new THREE.Color();
  private readonly vertex = shader('geometry.vert.glsl');
  private readonly fragment = `// stage: geometry\n${shader('geometry.frag.glsl')}`;
  private readonly backFragment = `// stage: geometry-back\n${shader('geometry.frag.glsl')}`;

  constructor() {
    this.target = new THREE.WebGLRenderTarget(1, 1, {
      count: 3,
      type: THREE.FloatType,
      format: THREE.RedFormat,
      minFilter: THREE.NearestFilter,
      magFilter: THREE.NearestFilter,
      depthBuffer: true,
      generateMipmaps: false,
      // the depth buffer as a texture: at full AO resolution the AO stages' targets test
      // against it to skip the background (mask), and the back layer to draw only behind
      // the surface; made here first, so this target owns it
      depthTexture: new THREE.DepthTexture(1, 1),
    });
    const [depth, normal, albedo] = this.target.textures;
    depth.name = 'gDepth';
    normal.name = 'gNormal';
    normal.type = THREE.UnsignedByteType;
    normal.format = THREE.RGBAFormat;
    albedo.name = 'gAlbedo';
    albedo.type = THREE.UnsignedByteType;
    albedo.format = THREE.RGBAFormat;
    this.uniforms.tDepth.value = depth;
    this.uniforms.tNormal.value = normal;
  }

  /**
   * Switches the formats (the stress suite compares them): packed (the default) and mixed
   * keep fp32 depth, with the packed or an fp16 normal; half is fp16 for both, full fp32.
   * fp16 depth has 11 bits, an error of 5e-4 of z, which reaches the bias (0.05 R) where
   * z > 100 R.
   */
  setPrecision(p: Precision): void {
    const [depth, normal] = this.target.textures;
    const depthType = p === 'half' ? THREE.HalfFloatType : THREE.FloatType;
    const normalType = p === 'packed' ? THREE.UnsignedByteType : p === 'full' ? THREE.FloatType : THREE.HalfFloatType;
    this.uniforms.normalPacked.value = p === 'packed';
    if (depth.type === depthType && normal.type === normalType) return;
    depth.type = depthType;
    normal.type = normalType;
    // the GL textures are made with the old formats: free them, three makes new ones
    freeTarget(this.target);
  }

  /** The depth buffer: 1 (the clear value) where no geometry was drawn, less where some was (the full-size mask). */
  get mask(): THREE.DepthTexture { return this.target.depthTexture!; }
  get depth(): THREE.Texture { return this.target.textures[0]; }
  get normal(): THREE.Texture { return this.target.textures[1]; }
  get albedo(): THREE.Texture { return this.target.textures[2]; }

  setSize(w: number, h: number): void {
    this.width = w;
    this.height = h;
    this.rayUniforms.targetSize.value.set(w, h);
    this.target.setSize(w, h);
    this.back?.setSize(w, h);
  }

  /** The back layer's texture (renderBack draws it), null until drawn. */
  get backDepth(): THREE.Texture | null { return this.back?.texture ?? null; }

  /**
   * The G-buffer material standing in for a scene material (or, `back`, the back layer's),
   * made once and brought up to date every frame with what this pass reads of it
   * (appearanceSignature): so a material edited through window.demo.scene is drawn as it
   * is now. Freed when its source is disposed.
   */
  private standIn(source: THREE.Material, back = false): THREE.ShaderMaterial {
    let entry = this.materials.get(source);
    if (!entry) {
      const made = { standIn: this.makeStandIn(source, false), back: null as THREE.ShaderMaterial | null, freed: () => {} };
      made.freed = () => {
        source.removeEventListener('dispose', made.freed);
        made.standIn.dispose();
        made.back?.dispose();
        this.materials.delete(source);
      };
      source.addEventListener('dispose', made.freed);
      this.materials.set(source, made);
      entry = made;
    }
    if (back && !entry.back) entry.back = this.makeStandIn(source, true);
    const m = back ? entry.back! : entry.standIn;
    const src = source as SurfaceMaterial;
    const u = m.uniforms;
    if (src.color) u.albedo.value.copy(src.color);
    else u.albedo.value.setRGB(0.8, 0.8, 0.8);
    u.specular.value = 0.5 * (1 - (src.roughness ?? 0.5));
    u.map.value = src.map ?? null;
    // the map's offset, repeat and rotation, as three's own materials apply them (and glTF's KHR_texture_transform)
    if (src.map) u.mapTransform.value.copy(mapMatrix(src.map));
    u.opacity.value = src.opacity;
    u.alphaCut.value = src.alphaTest;
    // the back layer takes both sides of every face: the surface behind may face either way
    m.side = back ? THREE.DoubleSide : source.side;
    // a wireframe's lines have no surface: drawn over the lit view instead (OverlayPass)
    m.visible = source.visible && !isWireframe(source);
    const defines = {
      USE_MAP: Number(Boolean(src.map)),
      // the texture-coordinate set the map reads (glTF texCoord)
      MAP_CHANNEL: src.map ? mapChannel(src.map) : 0,
      // the cut-out test only where the material has one: a discard in every fragment would cost them all
      ALPHA_CUT: Number(src.alphaTest > 0),
      FLAT_NORMALS: Number(Boolean(src.flatShading)),
      NORMAL_PACKED: Number(this.uniforms.normalPacked.value),
      CAMERA_ORTHO: Number(this.uniforms.cameraOrtho.value),
      // a face far larger than the screen: its depth from its plane (geometry.frag.glsl,
      // surfaceDepth), which costs the pass 40-60 % more at 1280x720, so only there
      PLANE_DEPTH: Number(this.pastScreen.has(source)),
      BACK_LAYER: Number(back),
      SIDE_BACK: Number(source.side === THREE.BackSide),
    };
    if (m.vertexColors !== source.vertexColors || Object.entries(defines).some(([k, v]) => m.defines[k] !== v)) {
      m.vertexColors = source.vertexColors;
      Object.assign(m.defines, defines);
      m.needsUpdate = true;
    }
    return m;
  }

  private makeStandIn(source: THREE.Material, back: boolean): THREE.ShaderMaterial {
    // the back layer keeps the nearest of each kind by MAX of 1/z (geometry.frag.glsl),
    // behind the G-buffer's surface: the G-buffer's depth buffer, tested GREATER and not
    // written, drops that surface drawn again (the same rasterization, the same depth) and
    // all in front of it before the shader runs
    const blend: THREE.ShaderMaterialParameters = back ? {
      blending: THREE.CustomBlending, blendEquation: THREE.MaxEquation, blendSrc: THREE.OneFactor, blendDst: THREE.OneFactor,
      depthTest: true, depthFunc: THREE.GreaterDepth, depthWrite: false,
    } : {};
    return new THREE.ShaderMaterial({
      ...blend,
      name: `${back ? 'geometry-back' : 'geometry'}:${source.name || source.type}`,
      glslVersion: THREE.GLSL3,
      vertexShader: this.vertex,
      fragmentShader: back ? this.backFragment : this.fragment,
      uniforms: {
        albedo: { value: new THREE.Color() },
        specular: { value: 0 },
        map: { value: null },
        mapTransform: { value: new THREE.Matrix3() },
        opacity: { value: 1 },
        alphaCut: { value: 0 },
        ...this.rayUniforms,
      },
    });
  }

  /**
   * Draws the G-buffer. The scene's world matrices must be up to date (Pipeline.render
   * brings them up to date as three would for its draw), for reachesPastScreen.
   */
  render(renderer: THREE.WebGLRenderer, scene: THREE.Object3D, camera: THREE.Camera): void {
    const u = this.uniforms;
    u.cameraProjectionMatrix.value.copy(camera.projectionMatrix);
    u.cameraOrtho.value = (camera as THREE.OrthographicCamera).isOrthographicCamera === true;
    viewRay(camera.projectionMatrix, u.cameraOrtho.value, u.viewRay.value);
    this.draw(renderer, scene, camera, this.target, false);
  }

  /**
   * The back layer (state backdepth), after render in the same frame: the scene drawn
   * again with both sides of its faces, behind the G-buffer's surface only.
   */
  renderBack(renderer: THREE.WebGLRenderer, scene: THREE.Object3D, camera: THREE.Camera): void {
    if (!this.back) {
      this.back = new THREE.WebGLRenderTarget(this.width, this.height, {
        // fp32 blends only with EXT_float_blend; fp16 does with EXT_color_buffer_float, which
        // the G-buffer needs anyway (its 1/z: 11 bits, from z = 1.5e-5 to 1.6e7)
        type: renderer.extensions.has('EXT_float_blend') ? THREE.FloatType : THREE.HalfFloatType, format: THREE.RGFormat, minFilter: THREE.NearestFilter, magFilter: THREE.NearestFilter,
        generateMipmaps: false,
        // the G-buffer's depth buffer, to test against (makeStandIn); the G-buffer's target owns it
        depthBuffer: true, depthTexture: this.mask,
      });
      this.back.texture.name = 'gBack';
    }
    this.draw(renderer, scene, camera, this.back, true);
  }

  /** Frees the back layer's target (state backdepth off); made again when next drawn. */
  releaseBack(): void {
    this.back?.dispose();
    this.back = null;
  }

  private draw(renderer: THREE.WebGLRenderer, scene: THREE.Object3D, camera: THREE.Camera, target: THREE.WebGLRenderTarget, back: boolean): void {
    const sc = scene as THREE.Scene;
    const background = sc.background, override = sc.overrideMaterial;
    const clear = renderer.getClearColor(this.clearColor);
    const alpha = renderer.getClearAlpha();
    let wireframes = 0;
    // the back layer, drawn after the G-buffer in the same frame, takes the G-buffer's set
    if (!back) {
      this.pastScreen.clear();
      this.eye.setFromMatrixPosition(camera.matrixWorld);
    }
    // whatever throws in this draw (a material three cannot draw, a mesh's onBeforeRender),
    // the scene gets its own materials, background and objects back: else the stand-ins
    // would stay the scene's materials for good
    try {
      scene.traverseVisible((o) => {
        const mesh = o as THREE.Mesh;
        // points, lines and sprites have no surface to occlude and their materials write one
        // target only: left out here, drawn over the lit view (OverlayPass)
        if (isOverlay(o)) this.hidden.push(o);
        if (mesh.isMesh) {
          // (its own materials, before the stand-ins take their place)
          if (materialsOf(mesh).some(isWireframe)) wireframes++;
          // (before the swap, so a material this mesh shares with one swapped before gets it too)
          if (!back && reachesPastScreen(mesh, this.eye)) for (const m of materialsOf(mesh)) this.pastScreen.add(m);
          swapMaterials(mesh, (m) => this.standIn(m, back), this.swapped);
        }
      });
      for (const o of this.hidden) o.visible = false;
      // three would clear the G-buffer to a scene's background colour (its red read as the
      // sky's depth: geometry) or draw its background's box into it, and would draw an
      // override material instead of the stand-ins: neither, for this draw
      if (sc.isScene) { sc.background = null; sc.overrideMaterial = null; }
      renderer.setRenderTarget(target);
      // depth 0 marks the background, normal 0 and albedo 0 alike (and no back face); the
      // back layer keeps the G-buffer's depth buffer it tests against
      renderer.setClearColor(0x000000, 0);
      renderer.clear(true, !back, false);
      renderer.render(scene, camera);
    } finally {
      renderer.setClearColor(clear, alpha);
      if (sc.isScene) { sc.background = background; sc.overrideMaterial = override; }
      restoreMaterials(this.swapped);
      for (const o of this.hidden) o.visible = true;
      this.overlays = this.hidden.length + wireframes;
      this.hidden.length = 0;
    }
  }

  /** Frees the G-buffer materials of a scene that is gone. */
  clearMaterials(): void {
    for (const [source, { standIn, back, freed }] of this.materials) {
      source.removeEventListener('dispose', freed);
      standIn.dispose();
      back?.dispose();
    }
    this.materials.clear();
  }

  dispose(): void {
    this.clearMaterials();
    this.target.dispose();
    this.releaseBack();
  }
}
