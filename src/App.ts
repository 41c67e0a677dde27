import * as THREE from 'three';
import { DEFAULTS, applyPartial, encodeHash, isCoordinate, measuresError, parseHash, type DemoState } from './state';
import { Pipeline } from './Pipeline';
import { redOf } from './passes/ReadbackPass';
import { CameraControls } from './controls';
import { buildScene, disposeTree, frameObject, modelInRoom, type SceneInfo } from './scenes';
import { loadModel, sanitize } from './model';
import { MAX_TRACERS, ReferenceRunner } from './ReferenceRunner';
import { BVH_OPTIONS, geometrySignature } from './reference';
import { GenerateMeshBVHWorker } from 'three-mesh-bvh/worker';
import { appearanceSignature } from './signature';
import { boxesSphere, clipPlanes, drawnBoxes, lineOfSightDepth } from './screenBounds';

/** K against a reference: RMSE and mean bias over the pixels with geometry, and the reference's rays per pixel. */
export interface ErrorStats { rmse: number; bias: number; samples: number }

export interface Ui {
  status(text: string): void;
  /** Shows an error on the page until the returned function takes it away. */
  error(text: string): () => void;
  note(text: string): void;
}

/** Keys whose change means a new scene. */
const SCENE_KEYS: (keyof DemoState)[] = ['scene', 'model', 'room'];

/**
 * Owns the renderer, the scene, the camera and the pipeline, and the one state object.
 * Every change goes through setState (panel, URL hash, window.demo).
 */
export class App {
  readonly state: DemoState = structuredClone(DEFAULTS);
  readonly renderer: THREE.WebGLRenderer;
  readonly camera = new THREE.PerspectiveCamera(50, 1, 0.01, 100);
  readonly scene = new THREE.Scene();
  readonly pipeline: Pipeline;
  readonly controls: CameraControls;
  // a compressed cut-out map is read back through the pipeline's renderer; a large scene's
  // BVH is built in a worker (three-mesh-bvh's), made when first needed; the rays are cast
  // by tracers in workers, one per core but the page's
  readonly reference = new ReferenceRunner((map) => this.pipeline.readTexels(map),
    (geometry) => (this.bvhWorker ??= new GenerateMeshBVHWorker()).generate(geometry, BVH_OPTIONS),
    () => Array.from({ length: Math.min(MAX_TRACERS, Math.max(1, (navigator.hardwareConcurrency || 2) - 1)) },
      () => new Worker(new URL('./referenceWorker.ts', import.meta.url), { type: 'module' })));
  private bvhWorker: GenerateMeshBVHWorker | null = null;
  /** RMSE and mean bias of the method against the reference, over non-background pixels (left of the divider in the split view). */
  error: ErrorStats | null = null;
  /** The same for the split view's compared method, right of the divider. */
  compareError: ErrorStats | null = null;
  private errorTime = 0;
  /** `frames` when error and compareError were measured. */
  private errorFrame = -1;
  /** What the last measure read back: the depth and K per side (R of each pixel, row 0 at the top), after `drawn` full frames. */
  private measured: { drawn: number; depth: Float32Array; ks: Float32Array[] } | null = null;
  /** Full frames drawn (renderNow); a view-only frame (Pipeline.redisplay) leaves the G-buffer and AO as they were. */
  private drawn = 0;
  /** Listeners told after every state change (the panel refreshes from it). */
  readonly listeners: ((changed: (keyof DemoState)[]) => void)[] = [];
  continuous = false;
  /** True while window.demo.bench times its frames: the loop draws none of its own meanwhile. */
  benching = false;
  /** Frames drawn since start; FPS over the last second while continuous. */
  frames = 0;
  /** Whether the loop's last tick drew a frame: it goes on drawing (a reference accumulating, the camera moving) until a tick has nothing to draw. */
  drawing = false;
  fps = 0;
  frameMs = 0;
  private content: THREE.Group | null = null;
  /** The model URL of the content shown ('' for a built-in scene). */
  private shownModel = '';
  /** The content's bounding sphere (the scene's defaults). */
  private readonly bounds = new THREE.Sphere();
  /** The bounding sphere of everything drawn, content or not, for the clip planes (fitClipPlanes). */
  private readonly drawnBounds = new THREE.Sphere();
  /** The world boxes of everything drawn (drawnBoxes), for the near plane (fitClipPlanes). */
  private drawnBoxes: THREE.Box3[] = [];
  /** The camera's world matrix as the state last placed it (notePose), and the meshes the
   *  last frame drew (geometrySignature): either changed otherwise means an edit through
   *  window.demo's camera or scene objects (followDirectEdits). */
  private readonly statePose = new THREE.Matrix4();
  private drawnGeometry = '';
  private geometry = '';
  /** The materials' look the last frame drew, and now (appearanceSignature). */
  private drawnAppearance = '';
  private appearance = '';
  /** The signatures (geometry and appearance) drawnBoxes were measured for (null: not yet measured). */
  private boxesDrawn: string | null = null;
  /** When the tick last looked for direct edits (it does 5 times a second while idle). */
  private editCheck = 0;
  private readonly v = new THREE.Vector3();
  private dirty = true;
  /** The fields the shown scene suggests (its radius, light and camera): a link that leaves them out takes these. */
  private sceneDefaults: Partial<DemoState> = {};
  /** The canvas size and pixel ratio the last resize applied (followSize). */
  private sizeSeen = '';
  /** Promises waiting for the next drawn frame (nextDraw): resolved by it, rejected if it throws. */
  private afterDraw: { resolve: () => void; reject: (e: unknown) => void }[] = [];
  /** The message of the last frame that threw, shown once (tick). */
  private drawError = '';
  /** Takes the shown error of the last frame that threw off the page (Ui.error). */
  private hideDrawError = () => {};
  /** Takes the shown error of the last model that failed to load off the page. */
  private hideLoadError = () => {};
  private loading: Promise<void> = Promise.resolve();
  private loadId = 0;
  /** The fields the last load was asked for or given since (setState, the panel): its scene's defaults leave them. */
  private loadExplicit = new Set<string>();
  private lastTime = performance.now();
  private fpsFrames = 0;
  private fpsStart = performance.now();
  private hashTimer = 0;
  /** The hash as the page last read or wrote it; another one is an edit whose hashchange event has not come yet. */
  private seenHash = location.hash;
  private readonly syncPixel = new Uint8Array(4);

  constructor(private readonly canvas: HTMLCanvasElement, private readonly ui: Ui) {
    const gl = canvas.getContext('webgl2', { antialias: false, alpha: false, powerPreference: 'high-performance' });
    if (!gl) throw new Error('This demo needs WebGL2, which this browser or GPU does not provide.');
    if (!gl.getExtension('EXT_color_buffer_float')) throw new Error('This demo needs EXT_color_buffer_float (rendering to float targets), which this GPU does not provide.');
    this.renderer = new THREE.WebGLRenderer({ canvas, context: gl });
    this.renderer.autoClear = false;
    this.renderer.debug.onShaderError = (g, _program, vs, fs) => {
      const stage = /\/\/ stage: (\S+)/.exec(g.getShaderSource(fs) ?? '')?.[1] ?? 'unknown';
      const log = [g.getShaderInfoLog(vs), g.getShaderInfoLog(fs)].filter(Boolean).join('\n');
      const msg = `Shader compile error in stage "${stage}":\n${log}`;
      console.error(msg);
      ui.error(msg);
    };
    this.pipeline = new Pipeline(this.renderer);
    this.scene.add(this.camera);
    this.controls = new CameraControls(this.camera, canvas, () => this.onCameraMoved());
    this.notePose();

    const { state, notes } = parseHash(location.hash);
    for (const n of notes) ui.note(n);
    applyPartial(this.state, state);
    // the link's field of view before the scene loads, or followDirectEdits would take the camera's default for an edit
    this.camera.fov = this.state.fov;
    this.resize();
    this.loading = this.loadScene(new Set(Object.keys(state)));
    // the tick may have followed the new size already (followSize): a second resize at the
    // same size restarted the depth-buffer reference and drew a frame for nothing
    window.addEventListener('resize', () => this.followSize());
    window.addEventListener('hashchange', () => this.takeHash());
    canvas.addEventListener('webglcontextlost', () => ui.status('The WebGL context was lost; waiting for the browser to restore it…'));
    // three restores its own resources, not what they held (the depth-buffer reference's
    // sum); the timer's queries belong to the lost context
    canvas.addEventListener('webglcontextrestored', () => { ui.status(''); this.pipeline.timer.reset(); this.pipeline.depthReference.restart(); this.dirty = true; });
    requestAnimationFrame(this.tick);
  }

  /** Whether the WebGL context is lost (nothing is drawn until the browser restores it). */
  get contextLost(): boolean {
    return this.renderer.getContext().isContextLost();
  }

  /** Resolves once the current scene is loaded and a frame with it is drawn. */
  get ready(): Promise<void> {
    // a hash edited just before (a link opened in the same page): its scene, not the last one
    this.takeHash();
    return this.loading.then(() => this.nextDraw());
  }

  nextDraw(): Promise<void> {
    this.dirty = true;
    return new Promise((resolve, reject) => this.afterDraw.push({ resolve, reject }));
  }

  /** Applies a partial state (bad values skipped, with a note); resolves once the change is drawn. */
  setState(partial: Partial<DemoState>): Promise<void> {
    // a hash edited just before this call is applied first, as it came first: its
    // hashchange event comes after the call and undid the fields the call set
    this.takeHash();
    return this.apply(partial, Object.keys(partial));
  }

  /**
   * Applies a partial state; `given` are the fields it names (they are not replaced by a
   * new scene's defaults, and are kept through a model's load).
   */
  private apply(partial: Partial<DemoState>, given: string[]): Promise<void> {
    if (partial.cam === null) {
      // a null camera frames the scene, as a link without `cam` opens with: the scene's own
      // camera, level unless a roll is given (the camera stayed where it was while the state
      // and the link said null, and the link opened elsewhere); not a given field, so a
      // scene loading (this one's, or the first) frames it too
      const { cam: _, ...rest } = partial;
      partial = this.sceneDefaults.cam ? { roll: 0, ...rest, cam: this.sceneDefaults.cam } : rest;
      given = given.filter((k) => k !== 'cam');
    }
    const notes: string[] = [];
    const changed = applyPartial(this.state, partial, notes);
    // a bad value is skipped with a note on the page, as a link's is
    for (const n of notes) this.ui.note(n);
    if (SCENE_KEYS.some((k) => changed.includes(k))) this.loading = this.loadScene(new Set(given));
    else this.keepThroughLoad(given);
    this.applyChanges(changed);
    return this.loading.then(() => this.nextDraw());
  }

  /** Tells the app that the panel edited state fields in place. */
  edited(key: keyof DemoState): void {
    if (SCENE_KEYS.includes(key)) this.loading = this.loadScene(new Set([key]));
    else this.keepThroughLoad([key]);
    this.applyChanges([key]);
  }

  /**
   * Fields set while a model loads are kept when it arrives: once, the radius, camera and
   * light given 200 ms into a 1.5 s load gave way to the model's defaults.
   */
  private keepThroughLoad(keys: string[]): void {
    for (const k of keys) this.loadExplicit.add(k);
  }

  private applyChanges(changed: (keyof DemoState)[]): void {
    if (!changed.length) return;
    // the state's pose is noted only where it placed the camera: noted after any change, a
    // camera moved through window.demo just before a setState was taken as the state's pose
    // without its cam, so the link and getState kept the old camera while the new one drew
    if ((changed.includes('cam') || changed.includes('roll')) && this.state.cam) this.placeCamera();
    if (changed.includes('fov')) this.camera.fov = this.state.fov;
    if (changed.includes('renderScale')) this.resize();
    for (const l of this.listeners) l(changed);
    this.writeHash();
    this.dirty = true;
  }

  private onCameraMoved(): void {
    this.takeCamera();
    this.dirty = true;
  }

  /** Places the camera at the state's `cam`, turned by its `roll`: the state's pose (notePose). */
  private placeCamera(): void {
    this.controls.set(...this.state.cam!, THREE.MathUtils.degToRad(this.state.roll));
    this.notePose();
  }

  /** The camera's pose, orbit target and roll as the state's camera. */
  private takeCamera(): void {
    const p = this.camera.position, t = this.controls.orbit.target;
    const cam: DemoState['cam'] = [p.x, p.y, p.z, t.x, t.y, t.z];
    // a wheel zoomed out some 800 notches took the camera past the link's ±1e18, and on
    // to Infinity and NaN, from which no control came back: it stays where it last was
    if (!cam.every(isCoordinate) && this.state.cam) { this.placeCamera(); return; }
    this.state.cam = cam;
    const roll = THREE.MathUtils.radToDeg(this.controls.measureRoll());
    // an orbit measures the roll it kept to about 1e-14 degrees (a level camera too): the
    // state's stays, so the link and the panel do not change with each step
    const rolled = Math.abs(roll - this.state.roll) > 1e-9;
    if (rolled) this.state.roll = roll;
    this.controls.roll = THREE.MathUtils.degToRad(this.state.roll);
    this.notePose();
    this.writeHash();
    if (rolled) for (const l of this.listeners) l(['roll']);
  }

  /** Records the camera's pose as the state's (followDirectEdits). */
  private notePose(): void {
    this.camera.updateMatrixWorld();
    this.statePose.copy(this.camera.matrixWorld);
  }

  /**
   * Edits to window.demo's `camera` and `scene` objects made directly, not through
   * setState. A camera moved or turned there becomes the state's camera, its orbit target
   * on the new line of sight at what it looks at (orbitDistance); a field of view set there
   * becomes the state's, and so does a zoom, as the field of view it gives. A mesh added,
   * removed or moved is drawn (the next frame's clip planes and screen bounds include it,
   * and so does the reference); so is a material
   * given another colour, map, cut-out or side. Returns whether the camera, the meshes or
   * their materials differ from the last frame's.
   */
  private followDirectEdits(): boolean {
    let edited = false;
    this.camera.updateMatrixWorld();
    const moved = !this.camera.matrixWorld.equals(this.statePose);
    const zoom = this.camera.zoom;
    if (zoom !== 1) {
      // a zoom narrows the view as a smaller field of view does: taken as that one, which
      // the state and the link hold (a zoom of 0, negative or NaN would give no view: dropped)
      if (zoom > 0 && Number.isFinite(zoom)) this.camera.fov = THREE.MathUtils.radToDeg(2 * Math.atan(Math.tan(THREE.MathUtils.degToRad(this.camera.fov) / 2) / zoom));
      this.camera.zoom = 1;
    }
    if (this.camera.fov !== this.state.fov) {
      const changed = applyPartial(this.state, { fov: this.camera.fov });
      // out of range (applyPartial clamps it): the clamped value is the one drawn
      this.camera.fov = this.state.fov;
      this.applyChanges(changed);
    }
    this.geometry = geometrySignature(this.scene, this.camera.layers);
    this.appearance = appearanceSignature(this.scene);
    // after the scene's edits, so that a scene and a camera set up together orbit around the new scene
    if (moved) {
      const d = this.orbitDistance();
      this.controls.orbit.target.copy(this.camera.position).addScaledVector(this.camera.getWorldDirection(this.v), d);
      this.takeCamera();
      edited = true;
    }
    return edited || this.geometry !== this.drawnGeometry || this.appearance !== this.drawnAppearance;
  }

  /**
   * How far along a camera moved directly its orbit target lies: at what it looks at, the
   * nearest drawn box on its line of sight in front of it (lineOfSightDepth), so that a
   * drag orbits around that (a camera moved 1000 units out over a larger scene turned
   * about a point 5 units in front of it, the old target's distance); past every box, or
   * inside the only ones it looks through (a room's walls), the old target's distance.
   */
  private orbitDistance(): number {
    this.measureDrawn();
    const pos = this.camera.position;
    const seen = lineOfSightDepth(pos, this.camera.getWorldDirection(this.v), this.drawnBoxes);
    if (seen !== null) return seen;
    const c = this.state.cam;
    const dist = c ? Math.hypot(c[3] - c[0], c[4] - c[1], c[5] - c[2]) : pos.distanceTo(this.controls.orbit.target);
    // a target on the camera would leave no line of sight to orbit around: use the scene's size
    return dist > 0 ? dist : this.bounds.radius;
  }

  /** A link to this page that reproduces the current state. */
  link(): string {
    return location.href.replace(/#.*$/, '') + '#' + encodeHash(this.state);
  }

  private writeHash(): void {
    clearTimeout(this.hashTimer);
    this.hashTimer = window.setTimeout(() => {
      // a hash edited by hand since (a link opened in this page) whose hashchange event has
      // not come yet: written over with this state, the edit was lost (the model-framing
      // test read the last model, 1 run in 5); it is applied instead, and written after it
      if (location.hash !== this.seenHash) { this.takeHash(); return; }
      const hash = '#' + encodeHash(this.state);
      if (hash !== location.hash) history.replaceState(null, '', hash);
      this.seenHash = location.hash;
    }, 150);
  }

  /**
   * Applies a hash edited since it was last read, before its hashchange event comes (the
   * event then does nothing): a call right after the edit sees the state the edit made.
   */
  takeHash(): void {
    // taken already, by a call made before the event came
    if (location.hash === this.seenHash) return;
    this.seenHash = location.hash;
    const { state, notes } = parseHash(location.hash);
    for (const n of notes) this.ui.note(n);
    // the link as it opens in a new page: a field it leaves out takes its default (the
    // scene's, for those the scene suggests), not the field's last value (a split view
    // stayed split under a link without `compare`, unlike the same link opened fresh)
    const next: DemoState = { ...structuredClone(DEFAULTS), ...state };
    // another scene suggests its own once loaded: until then the camera stays where it is.
    // A link's camera is level unless it gives a roll: a link to another scene with `cam`
    // and no `roll` kept the last roll, which the new scene's load does not reset for a given `cam`
    const { radius, light, cam } = this.state;
    const roll = 'cam' in state ? next.roll : this.state.roll;
    const suggested = SCENE_KEYS.some((k) => next[k] !== this.state[k]) ? { radius, light, cam, roll } : this.sceneDefaults;
    void this.apply({ ...next, ...structuredClone(suggested), ...state }, Object.keys(state));
  }

  /**
   * Builds the state's scene, or loads its model. Defaults that depend on the scene's
   * size (radius, camera, light) are taken from it unless `explicit` names them.
   */
  private async loadScene(explicit: Set<string>): Promise<void> {
    const id = ++this.loadId;
    this.loadExplicit = explicit;
    let info: SceneInfo;
    if (this.state.model) {
      this.ui.status('Loading model… 0%');
      try {
        const root = await loadModel(this.state.model, this.renderer, (f) => { if (id === this.loadId) this.ui.status(`Loading model… ${Math.round(f * 100)}%`); });
        if (id !== this.loadId) { disposeTree(root); return; }
        for (const n of sanitize(root)) this.ui.note(n);
        // a model that loads takes the last one's failure off the page
        this.hideLoadError();
        this.followSize();
        info = this.state.room ? modelInRoom(root, this.state.fov, this.camera.aspect) : { root, ...frameObject(root, this.state.fov, this.camera.aspect) };
      } catch (e) {
        // a load asked for since (another model, a scene) owns the page, its state and its messages
        if (id !== this.loadId) return;
        this.ui.status('');
        this.hideLoadError();
        this.hideLoadError = this.ui.error(`Could not load model ${this.state.model}: ${(e as Error).message ?? e}`);
        // keep what is shown, and the state that describes it
        this.state.model = this.shownModel;
        this.applyChanges(['model']);
        if (this.content) return;
        info = buildScene(this.state.scene);
      }
      this.ui.status('');
    } else {
      info = buildScene(this.state.scene);
    }
    this.setContent(info.root);
    this.shownModel = this.state.model;
    const suggested: Partial<DemoState> = {};
    if (!explicit.has('radius')) suggested.radius = info.radius;
    if (!explicit.has('light')) suggested.light = info.light;
    if (!explicit.has('cam')) {
      suggested.cam = info.cam;
      // the scene's own camera is level
      if (!explicit.has('roll')) suggested.roll = 0;
    }
    this.sceneDefaults = { radius: info.radius, light: info.light, cam: info.cam, roll: 0 };
    const changed = applyPartial(this.state, suggested);
    if (this.state.cam) this.placeCamera();
    this.camera.fov = this.state.fov;
    this.applyChanges([...changed, 'scene']);
  }

  /** Radius of the scene's bounding sphere, world units. */
  get sceneRadius(): number { return this.bounds.radius; }

  private setContent(root: THREE.Group): void {
    if (this.content) {
      this.scene.remove(this.content);
      disposeTree(this.content);
      this.pipeline.gbuffer.clearMaterials();
    }
    this.content = root;
    this.scene.add(root);
    new THREE.Box3().setFromObject(root).getBoundingSphere(this.bounds);
    // an empty scene has an empty (negative-radius) sphere: give it a unit size
    if (!(this.bounds.radius > 0)) this.bounds.set(new THREE.Vector3(), 1);
  }

  /** The canvas's size in CSS pixels now, and the pixel ratio it is drawn at. */
  private sizeNow(): { w: number; h: number; ratio: number } {
    return {
      w: Math.max(1, this.canvas.clientWidth || window.innerWidth),
      h: Math.max(1, this.canvas.clientHeight || window.innerHeight),
      ratio: Math.min(window.devicePixelRatio || 1, 2) * this.state.renderScale,
    };
  }

  /**
   * Resizes if the canvas's size changed since the last resize, before its resize event
   * comes: a model framed in between was fitted to the old window's shape (a slab ran off
   * both sides of a tall window, 1 run in 10 under load), and a canvas sized by its page's
   * layout, not the window, has no resize event at all.
   */
  followSize(): void {
    const { w, h, ratio } = this.sizeNow();
    if (`${w}x${h}@${ratio}` !== this.sizeSeen) this.resize();
  }

  resize(): void {
    const { w, h, ratio } = this.sizeNow();
    this.sizeSeen = `${w}x${h}@${ratio}`;
    this.renderer.setPixelRatio(ratio);
    this.renderer.setSize(w, h, false);
    const size = this.renderer.getDrawingBufferSize(new THREE.Vector2());
    // a render scale under 1 rounds a canvas a few pixels across to a 0-pixel buffer, and
    // a target of size 0 is a GL error (INVALID_VALUE, incomplete framebuffers): at least 1
    this.pipeline.setSize(Math.max(1, size.x), Math.max(1, size.y));
    this.camera.aspect = w / h;
    this.dirty = true;
  }

  /**
   * The boxes of what is drawn and the sphere around them (drawnBoxes, drawnBounds),
   * measured again only when what is drawn changed (followDirectEdits): the meshes (their
   * geometry) or the points, lines and sprites (in the appearance: OverlayPass).
   */
  private measureDrawn(): void {
    const drawn = `${this.geometry}|${this.appearance}`;
    if (drawn !== this.boxesDrawn) {
      this.boxesDrawn = drawn;
      this.drawnBoxes = drawnBoxes(this.scene, this.camera.layers);
      boxesSphere(this.drawnBoxes, this.drawnBounds);
      // nothing drawn (an empty scene) gives an empty sphere: use the content's unit size
      if (!(this.drawnBounds.radius > 0)) this.drawnBounds.copy(this.bounds);
    }
  }

  /** Near and far from the boxes of what is drawn, so depth precision follows the scene's scale (clipPlanes). */
  private fitClipPlanes(): number {
    // everything drawn, not only the content, so a mesh added to window.demo.scene is not
    // clipped, and only what is drawn (drawnBoxes: no hidden mesh, and each mesh as it is now)
    this.measureDrawn();
    this.camera.updateMatrixWorld();
    const { near, far, depthMax } = clipPlanes(this.v.setFromMatrixPosition(this.camera.matrixWorld), this.drawnBoxes, this.drawnBounds);
    this.camera.near = near;
    this.camera.far = far;
    this.camera.updateProjectionMatrix();
    return depthMax;
  }

  /**
   * The references run only when shown (method `reference` or `reference-depth`) or
   * compared against (view `error`). Returns what needs drawing: `view` when only the
   * ray-traced reference has more rays of the same view (the last frame's G-buffer and AO
   * still hold: Pipeline.redisplay), `frame` when the depth-buffer reference has rays to
   * add or the ray-traced one began a new image, null when neither progresses.
   */
  private stepReference(): 'frame' | 'view' | null {
    const s = this.state;
    if (!this.content) return null;
    const shows = (m: string) => s.method === m || s.compare === m;
    const measured = measuresError(s);
    const scene = shows('reference') || (measured && s.errorRef === 'scene');
    const depth = shows('reference-depth') || (measured && s.errorRef === 'depth');
    let traced: 'idle' | 'started' | 'rays' = 'idle';
    if (scene) {
      this.fitClipPlanes();
      this.camera.updateMatrixWorld();
      traced = this.reference.update(this.scene, this.camera, this.pipeline.width, this.pipeline.height, s.radius, s.seed, 12);
      this.pipeline.reference = this.reference.texture;
      this.pipeline.referenceKnown = this.reference.known;
    } else this.reference.pause();
    // the depth-buffer reference accumulates on the GPU, one batch of rays per drawn frame
    const draws = (depth && !this.pipeline.depthReference.done) || traced === 'started' ? 'frame' : traced === 'rays' ? 'view' : null;
    // measured again once a second, if a frame was drawn since (the K, the reference or the
    // view changed): measuring draws a frame, so an unchanged error view drew one every second.
    // After view-only frames it reads nothing back: only the reference changed (at 1280x720 a
    // measure that draws and reads took 0.45 s)
    if (measured && this.frames !== this.errorFrame && performance.now() - this.errorTime > 1000) {
      this.errorTime = performance.now();
      const cut = Math.round(s.split * this.pipeline.width);
      [this.error, this.compareError] = this.measureErrors(s.compare ? [[0, cut], [cut, this.pipeline.width]] : [[0, this.pipeline.width]], true);
      this.errorFrame = this.frames;
    } else if (!measured) this.measured = null;
    return draws;
  }

  /** Whether the reference the state uses is the depth-buffer one (else the ray-traced one). */
  private get depthReferenceUsed(): boolean {
    const s = this.state;
    return s.method === 'reference-depth' || (s.method !== 'reference' && s.errorRef === 'depth');
  }

  /** Rays per pixel of the reference the state uses. */
  get referenceSamples(): number {
    return this.depthReferenceUsed ? this.pipeline.depthReference.samples : this.reference.samples;
  }

  /** The workers that trace the reference the state uses (0: the GPU's, or the page's thread). */
  get referenceThreads(): number {
    return this.depthReferenceUsed ? 0 : this.reference.threads;
  }

  /** RMSE and bias of the method's K (after blur) against the error view's reference so far, over the whole image. */
  measureError(): ErrorStats | null {
    return this.measureErrors([[0, this.pipeline.width]])[0];
  }

  /**
   * RMSE and bias of K (after blur) against the error view's reference so far, from one
   * frame: the method's over the pixel columns `sides[0]` = [x0, x1), and with a second
   * range the split view's compared method's over those columns (each null without data).
   * `periodic`: the once-a-second measure, right after the reference's step. It takes the
   * depth and K read by the last measure if nothing waits to be drawn and no frame but
   * view-only ones (Pipeline.redisplay) was drawn since, so they are as a new frame would
   * draw them; else, and always for the others, it draws a frame and reads them back.
   */
  private measureErrors(sides: [number, number][], periodic = false): [ErrorStats | null, ErrorStats | null] {
    const none: [null, null] = [null, null];
    const depthRef = this.state.errorRef === 'depth';
    if (!depthRef && this.reference.image?.length !== this.pipeline.width * this.pipeline.height) return none;
    // the once-a-second measure runs after the reference's step: one started over (the camera
    // moving) has no rays yet, and a frame drawn and read back for it is wasted (0.45 s at 1280x720)
    if (periodic && !depthRef && this.reference.samples === 0) return none;
    let read = this.measured;
    if (!periodic || this.dirty || read?.drawn !== this.drawn || read.ks.length !== sides.length) {
      this.measured = null;
      const method = this.renderNow(true);
      const kMethod = redOf(this.pipeline.read(method, 'ao'));
      // the split view's right side: the compared method's own K (it was the method's, there),
      // which is the method's only when both sides show the same (then read once)
      const compare = this.pipeline.compareAO;
      read = this.measured = {
        drawn: this.drawn,
        depth: redOf(this.pipeline.read(this.pipeline.gbuffer.depth, 'raw')),
        ks: sides.map((_, side) => (side === 1 && compare ? redOf(this.pipeline.read(compare, 'ao')) : kMethod)),
      };
    }
    const samples = depthRef ? this.pipeline.depthReference.samples : this.reference.samples;
    // a reference started over (a new camera, radius or scene) has no rays yet: its image is another view's
    if (samples === 0) return none;
    const ref = depthRef ? redOf(this.pipeline.read(this.pipeline.depthReference.texture, 'ao')) : this.reference.image!;
    const { depth, ks } = read;
    const stats = sides.map(([x0, x1], side): ErrorStats | null => {
      const k = ks[side];
      let se = 0, sum = 0, n = 0;
      for (let i = 0; i < ref.length; i++) {
        // compare where the G-buffer sees geometry; both images have row 0 at the top
        const x = i % this.pipeline.width;
        if (depth[i] <= 0 || x < x0 || x >= x1) continue;
        const e = k[i] - ref[i];
        se += e * e; sum += e; n++;
      }
      return n ? { rmse: Math.sqrt(se / n), bias: sum / n, samples } : null;
    });
    return [stats[0], stats[1] ?? null];
  }

  /** Draws one frame now; returns K as the lighting uses it. */
  renderNow(forceAO = false): THREE.Texture {
    // readAO, bench and measureError draw with no tick before them: take direct edits and a new size here too
    this.followSize();
    this.followDirectEdits();
    // a mesh added, moved or given another look through window.demo changes the depth buffer it marches
    if (this.geometry !== this.drawnGeometry || this.appearance !== this.drawnAppearance) this.pipeline.depthReference.restart();
    this.drawnGeometry = this.geometry;
    this.drawnAppearance = this.appearance;
    const depthMax = this.fitClipPlanes();
    this.camera.updateMatrixWorld();
    const ao = this.pipeline.render(this.state, this.scene, this.camera, depthMax, forceAO);
    this.frames++;
    this.drawn++;
    return ao;
  }

  /** Blocks until the GPU has finished the frame (a 1-pixel read of the canvas). */
  syncGpu(): void {
    const gl = this.renderer.getContext();
    this.renderer.setRenderTarget(null);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, this.syncPixel);
  }

  private tick = (now: number) => {
    requestAnimationFrame(this.tick);
    // until this tick draws (a lost context, bench's frames: none of the loop's)
    this.drawing = false;
    // a frame drawn into a lost context draws nothing, yet would resolve the promises
    // waiting for it: they wait for the restored context's first frame instead
    if (this.contextLost) return;
    // a frame of the loop's among bench's timed ones would be timed with them (a setState's
    // passes mixed into another method's); what changed meanwhile is drawn after
    if (this.benching) return;
    this.followSize();
    const dt = (now - this.lastTime) / 1000;
    this.lastTime = now;
    if (this.controls.update(dt)) this.onCameraMoved();
    // a drawn frame looks anyway (renderNow); a big scene's hash takes milliseconds (7 for 10,000 meshes)
    if (!this.dirty && now - this.editCheck >= 200) {
      this.editCheck = now;
      if (this.followDirectEdits()) this.dirty = true;
    }
    this.pipeline.timer.poll();
    const reference = this.stepReference();
    if (reference === 'frame') this.dirty = true;
    this.drawing = this.dirty || this.continuous || reference === 'view';
    if (!this.drawing) return;
    // nothing but the ray-traced reference's rays changed: the view is drawn again over the
    // last frame's G-buffer and AO, which the same state, scene and camera would redraw alike
    const viewOnly = !this.dirty && !this.continuous;
    this.dirty = false;
    const t0 = performance.now();
    try {
      if (viewOnly && this.pipeline.redisplay()) this.frames++; else this.renderNow();
    } catch (e) {
      // something in the scene three or a pass cannot draw: say so on the page, and fail
      // the promises waiting for this frame rather than leave them waiting for ever
      const msg = `Drawing failed: ${(e as Error).message ?? e}`;
      if (msg !== this.drawError) { console.error(e); this.hideDrawError(); this.hideDrawError = this.ui.error(msg); }
      this.drawError = msg;
      const waiting = this.afterDraw;
      this.afterDraw = [];
      for (const w of waiting) w.reject(e);
      return;
    }
    // the cause is gone: so is its message
    if (this.drawError) { this.hideDrawError(); this.drawError = ''; }
    this.frameMs = performance.now() - t0;
    this.fpsFrames++;
    if (now - this.fpsStart >= 1000) {
      this.fps = (this.fpsFrames * 1000) / (now - this.fpsStart);
      this.fpsFrames = 0;
      this.fpsStart = now;
    }
    const done = this.afterDraw;
    this.afterDraw = [];
    for (const w of done) w.resolve();
  };
}
