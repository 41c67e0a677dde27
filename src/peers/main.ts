// peers.html: the benchmark's peers (three.js SSAOPass / GTAOPass, N8AO's N8AOPass) on the
// demo's scenes, each exposing its AO buffer as ambient visibility K, for bench/run.ts.
//
//   peers.html#scene=bunny&cam=px,py,pz,tx,ty,tz&fov=50&peer=ssao16&radius=0.8[&near=..&far=..][&<param>=<value>..]
//
// window.peer: { ready, params, spec, set(partial), readAO(), bench(frames) }. A frame is the
// peer as an application uses it: the lit scene (three's forward MeshStandardMaterial, the
// scene's point light and an ambient light), the peer's pass composited onto it, OutputPass,
// to the canvas. K is the peer's AO buffer after its own denoise / blur, as it is applied.
import * as THREE from 'three';
import { EffectComposer } from 'three/examples/jsm/postprocessing/EffectComposer.js';
import { RenderPass } from 'three/examples/jsm/postprocessing/RenderPass.js';
import { OutputPass } from 'three/examples/jsm/postprocessing/OutputPass.js';
import { FullScreenQuad, type Pass } from 'three/examples/jsm/postprocessing/Pass.js';
import { SSAOPass } from 'three/examples/jsm/postprocessing/SSAOPass.js';
import { GTAOPass } from 'three/examples/jsm/postprocessing/GTAOPass.js';
import { N8AOPass } from 'n8ao';
import { buildScene, disposeTree } from '../scenes';
import { SCENES, type SceneId } from '../state';
import { GpuTimer, nextFrame, serially, timeFrames } from '../GpuTimer';
import { boxesSphere, clipPlanes, drawnBoxes } from '../screenBounds';
import { isPeerId, PEERS, type PeerId, type PeerParams, type PeerSpec } from './peers';

export interface PeerView {
  scene: SceneId;
  cam: [number, number, number, number, number, number];
  fov: number;
  radius: number;
  /** Clip planes; NaN = as the demo fits them (from the scene's bounding sphere). */
  near: number;
  far: number;
}

export interface PeerSettings extends PeerView { peer: PeerId; params: PeerParams }

export interface PeerFloatImage { width: number; height: number; data: Float32Array }
export interface PeerBench { msPerFrame: number; frames: number; passes: { name: string; ms: number }[]; timer: boolean; width: number; height: number }

// ---------------------------------------------------------------- hash

function parseHash(hash: string): PeerSettings {
  const q = new URLSearchParams(hash.replace(/^#/, ''));
  const scene = (q.get('scene') ?? 'bunny') as SceneId;
  if (!(SCENES as readonly string[]).includes(scene)) throw new Error(`unknown scene ${scene}`);
  const info = buildScene(scene);
  const camList = q.get('cam')?.split(',').map(Number);
  const cam = camList && camList.length === 6 && camList.every(Number.isFinite) ? (camList as PeerView['cam']) : info.cam;
  disposeTree(info.root);
  const num = (k: string, d: number) => { const v = q.get(k); return v !== null && Number.isFinite(Number(v)) ? Number(v) : d; };
  const peer = q.get('peer') ?? 'ssao16';
  if (!isPeerId(peer)) throw new Error(`unknown peer ${peer}`);
  const params: PeerParams = {};
  for (const [k, v] of q) if (!['scene', 'cam', 'fov', 'peer', 'radius', 'near', 'far'].includes(k) && Number.isFinite(Number(v))) params[k] = Number(v);
  return { scene, cam, fov: num('fov', 50), radius: num('radius', info.radius), near: num('near', NaN), far: num('far', NaN), peer, params };
}

// ---------------------------------------------------------------- the page

/** Math.random replaced by a fixed LCG while `f` runs: the peers' kernels and noise are the same on every load. */
function seeded<T>(f: () => T): T {
  const orig = Math.random;
  let s = 12345;
  Math.random = () => ((s = (Math.imul(s, 1664525) + 1013904223) >>> 0) / 2 ** 32);
  try { return f(); } finally { Math.random = orig; }
}

interface Built {
  spec: PeerSpec;
  composer: EffectComposer;
  /** The AO pass (for its timer and its buffers). */
  pass: Pass;
  apply(p: PeerParams): void;
  /** Renders K into `target` (after a frame was rendered). */
  writeK(target: THREE.WebGLRenderTarget): void;
  dispose(): void;
}

class PeerPage {
  readonly canvas = document.getElementById('canvas') as HTMLCanvasElement;
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(50, 1, 0.01, 100);
  readonly timer: GpuTimer;
  private content: THREE.Group | null = null;
  /** The peers built for the current view (kept: switching between them must not recompile). */
  private readonly built = new Map<PeerId, Built>();
  settings: PeerSettings;
  width = 1;
  height = 1;
  private readonly kTarget: THREE.WebGLRenderTarget;
  private readonly maskTarget: THREE.WebGLRenderTarget;
  private readonly maskMaterial = new THREE.MeshBasicMaterial({ color: 0xffffff, side: THREE.DoubleSide });
  private readonly copy: FullScreenQuad;
  private readonly copyMaterial: THREE.ShaderMaterial;
  private readonly syncPixel = new Uint8Array(4);

  constructor(settings: PeerSettings) {
    const gl = this.canvas.getContext('webgl2', { antialias: false, alpha: false, powerPreference: 'high-performance' });
    if (!gl) throw new Error('WebGL2 is not available');
    if (!gl.getExtension('EXT_color_buffer_float')) throw new Error('EXT_color_buffer_float is not available');
    this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, context: gl });
    this.timer = new GpuTimer(gl);
    this.renderer.setPixelRatio(1);
    this.kTarget = new THREE.WebGLRenderTarget(1, 1, { type: THREE.FloatType, depthBuffer: false, minFilter: THREE.NearestFilter, magFilter: THREE.NearestFilter });
    this.maskTarget = new THREE.WebGLRenderTarget(1, 1, { type: THREE.UnsignedByteType });
    this.fitCanvas();
    this.copyMaterial = new THREE.ShaderMaterial({
      uniforms: { tex: { value: null } },
      vertexShader: 'varying vec2 vUv; void main() { vUv = uv; gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0); }',
      fragmentShader: 'uniform sampler2D tex; varying vec2 vUv; void main() { gl_FragColor = vec4(texture2D(tex, vUv).r, 0.0, 0.0, 1.0); }',
      depthTest: false, depthWrite: false, blending: THREE.NoBlending,
    });
    this.copy = new FullScreenQuad(this.copyMaterial);
    this.scene.background = new THREE.Color(0x0d0e11);
    this.scene.add(this.camera);
    this.settings = settings;
    this.setView(settings);
  }

  /** The canvas's size from the window's: the drawing buffer, K's targets and the camera's aspect. */
  private fitCanvas(): void {
    this.width = Math.max(1, this.canvas.clientWidth || window.innerWidth);
    this.height = Math.max(1, this.canvas.clientHeight || window.innerHeight);
    this.renderer.setSize(this.width, this.height, false);
    this.kTarget.setSize(this.width, this.height);
    this.maskTarget.setSize(this.width, this.height);
    this.camera.aspect = this.width / this.height;
    this.camera.updateProjectionMatrix();
  }

  /**
   * Follows a window resize: the new size, and the peers built again, since their passes
   * take the size and the camera when they are made. Once, K stayed at the first size.
   */
  resize(): void {
    const w = this.width, h = this.height;
    this.fitCanvas();
    if (this.width === w && this.height === h) return;
    for (const b of this.built.values()) b.dispose();
    this.built.clear();
    this.frame();
  }

  /** Scene, camera, clip planes; rebuilds the peer (its constructors read the camera). */
  private setView(v: PeerView): void {
    if (this.content) { this.scene.remove(this.content); disposeTree(this.content); }
    for (const o of [...this.scene.children]) if ((o as THREE.Light).isLight) this.scene.remove(o);
    const info = buildScene(v.scene);
    this.content = info.root;
    this.scene.add(info.root);
    const point = new THREE.PointLight(0xffffff, 8, 0, 2);
    point.position.set(...info.light);
    this.scene.add(point, new THREE.AmbientLight(0xffffff, 0.6));
    const c = this.camera;
    c.fov = v.fov;
    c.position.set(v.cam[0], v.cam[1], v.cam[2]);
    c.lookAt(new THREE.Vector3(v.cam[3], v.cam[4], v.cam[5]));
    let { near, far } = v;
    if (!(near > 0 && far > near)) {
      // as the demo's App.fitClipPlanes
      const boxes = drawnBoxes(info.root, c.layers);
      ({ near, far } = clipPlanes(c.position, boxes, boxesSphere(boxes, new THREE.Sphere())));
    }
    c.near = near;
    c.far = far;
    c.updateProjectionMatrix();
    c.updateMatrixWorld(true);
    for (const b of this.built.values()) b.dispose();
    this.built.clear();
  }

  private build(spec: PeerSpec): Built {
    const { renderer, scene, camera, width: W, height: H } = this;
    const composer = new EffectComposer(renderer);
    composer.setPixelRatio(1);
    composer.setSize(W, H);
    const output = new OutputPass();
    if (spec.kind === 'ssao') {
      const pass = seeded(() => new SSAOPass(scene, camera, W, H, spec.samples));
      // the demo's room is a BackSide box: the pass's normal pre-pass must see it from inside
      pass.normalMaterial.side = THREE.DoubleSide;
      pass.output = SSAOPass.OUTPUT.Default;
      composer.addPass(new RenderPass(scene, camera));
      composer.addPass(pass);
      composer.addPass(output);
      return {
        spec, composer, pass,
        apply: (p) => {
          if (p.kernelRadius !== undefined) pass.kernelRadius = p.kernelRadius;
          if (p.minDistance !== undefined) pass.minDistance = p.minDistance;
          if (p.maxDistance !== undefined) pass.maxDistance = p.maxDistance;
        },
        // OUTPUT.Blur: the blurred buffer the default output multiplies onto the image; it stores visibility
        writeK: (t) => this.copyTo(pass.blurRenderTarget.texture, t),
        dispose: () => { pass.dispose(); composer.dispose(); },
      };
    }
    if (spec.kind === 'gtao') {
      const pass = seeded(() => new GTAOPass(scene, camera, W, H));
      pass.updateGtaoMaterial({ samples: spec.samples });
      pass.normalMaterial.side = THREE.DoubleSide;
      pass.output = GTAOPass.OUTPUT.Default;
      pass.blendIntensity = 1;
      composer.addPass(new RenderPass(scene, camera));
      composer.addPass(pass);
      composer.addPass(output);
      return {
        spec, composer, pass,
        apply: (p) => {
          const ao: Record<string, number> = {};
          for (const k of ['radius', 'thickness', 'distanceFallOff', 'scale']) if (p[k] !== undefined) ao[k] = p[k];
          pass.updateGtaoMaterial(ao);
        },
        // OUTPUT.Denoise: the Poisson-denoised buffer (gtaoMap) the default output blends in; it stores visibility
        writeK: (t) => this.copyTo(pass.pdRenderTarget.texture, t),
        dispose: () => { pass.dispose(); composer.dispose(); },
      };
    }
    const pass = seeded(() => new N8AOPass(scene, camera, W, H));
    const cfg = pass.configuration;
    cfg.aoSamples = spec.samples;
    cfg.halfRes = spec.halfRes;
    cfg.gammaCorrection = false; // OutputPass does the output transfer
    pass.setSize(W, H);
    pass.setDisplayMode('Combined');
    composer.addPass(pass);
    composer.addPass(output);
    return {
      spec, composer, pass,
      apply: (p) => {
        if (p.aoRadius !== undefined) cfg.aoRadius = p.aoRadius;
        if (p.distanceFalloff !== undefined) cfg.distanceFalloff = p.distanceFalloff;
        if (p.intensity !== undefined) cfg.intensity = p.intensity;
      },
      // display mode AO with a black colour and no colour multiply writes exactly
      // finalAo = denoised (and, at half resolution, depth-aware upsampled) AO ^ intensity:
      // the factor the image is darkened by
      writeK: (t) => {
        const { renderMode, color, colorMultiply, renderToScreen } = { renderMode: cfg.renderMode, color: cfg.color.clone(), colorMultiply: cfg.colorMultiply, renderToScreen: pass.renderToScreen };
        pass.setDisplayMode('AO');
        cfg.color = new THREE.Color(0, 0, 0);
        cfg.colorMultiply = false;
        pass.renderToScreen = false;
        pass.render(this.renderer, t, null);
        cfg.renderMode = renderMode;
        cfg.color = color;
        cfg.colorMultiply = colorMultiply;
        pass.renderToScreen = renderToScreen;
      },
      dispose: () => { pass.dispose(); composer.dispose(); },
    };
  }

  private copyTo(tex: THREE.Texture, t: THREE.WebGLRenderTarget): void {
    this.copyMaterial.uniforms.tex.value = tex;
    this.renderer.setRenderTarget(t);
    this.copy.render(this.renderer);
    this.renderer.setRenderTarget(null);
  }

  private peer(): Built {
    let b = this.built.get(this.settings.peer);
    if (!b) {
      b = this.build(PEERS[this.settings.peer]);
      this.wrapTimer(b);
      this.built.set(this.settings.peer, b);
    }
    b.apply(this.settings.params);
    return b;
  }

  /** GPU timer queries around the scene render, the peer's pass and the output pass. */
  private wrapTimer(b: Built): void {
    const names = new Map<Pass, string>();
    for (const p of b.composer.passes) names.set(p, p === b.pass ? 'peer' : p instanceof RenderPass ? 'scene' : 'output');
    for (const [p, name] of names) {
      const render = p.render.bind(p);
      p.render = (...args: Parameters<Pass['render']>) => {
        this.timer.begin(name);
        render(...args);
        this.timer.end();
      };
    }
  }

  async set(partial: Partial<PeerSettings>): Promise<void> {
    const s = { ...this.settings, ...partial, params: { ...this.settings.params, ...(partial.params ?? {}) } };
    if (partial.params && partial.peer && partial.peer !== this.settings.peer) s.params = { ...partial.params };
    const viewChanged = (['scene', 'fov', 'radius', 'near', 'far'] as const).some((k) => s[k] !== this.settings[k] && !(Number.isNaN(s[k]) && Number.isNaN(this.settings[k])))
      || s.cam.some((v, i) => v !== this.settings.cam[i]);
    this.settings = s;
    if (viewChanged) this.setView(s);
    this.frame();
  }

  /** One frame of the peer, to the canvas. */
  frame(): void {
    this.timer.beginFrame();
    this.peer().composer.render();
  }

  sync(): void {
    const gl = this.renderer.getContext();
    this.renderer.setRenderTarget(null);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, this.syncPixel);
  }

  /** K at canvas resolution, row 0 at the top, background 1. */
  readAO(): PeerFloatImage {
    const b = this.peer();
    this.frame();
    b.writeK(this.kTarget);
    const W = this.width, H = this.height;
    const rgba = new Float32Array(W * H * 4);
    this.renderer.readRenderTargetPixels(this.kTarget, 0, 0, W, H, rgba);
    // background: where the scene covers no pixel
    const prevBg = this.scene.background;
    this.scene.background = null;
    this.scene.overrideMaterial = this.maskMaterial;
    this.renderer.setRenderTarget(this.maskTarget);
    this.renderer.setClearColor(0x000000, 0);
    this.renderer.clear();
    this.renderer.render(this.scene, this.camera);
    this.scene.overrideMaterial = null;
    this.scene.background = prevBg;
    const mask = new Uint8Array(W * H * 4);
    this.renderer.readRenderTargetPixels(this.maskTarget, 0, 0, W, H, mask);
    this.renderer.setRenderTarget(null);
    const data = new Float32Array(W * H);
    for (let y = 0; y < H; y++) {
      for (let x = 0; x < W; x++) {
        const src = (H - 1 - y) * W + x; // GL rows are bottom-up
        data[y * W + x] = mask[src * 4] > 127 ? rgba[src * 4] : 1;
      }
    }
    return { width: W, height: H, data };
  }
}

// ---------------------------------------------------------------- window.peer


function createPeerApi(page: PeerPage, ready: Promise<void>) {
  return {
    ready,
    /** The active peer's parameters in its own units (see src/peers/peers.ts). */
    get params(): PeerParams { return { ...page.settings.params }; },
    get settings(): PeerSettings { return structuredClone(page.settings); },
    get spec(): PeerSpec { return PEERS[page.settings.peer]; },
    get camera() {
      const c = page.camera;
      return { near: c.near, far: c.far, fov: c.fov, aspect: c.aspect, projection: [...c.projectionMatrix.elements], world: [...c.matrixWorld.elements] };
    },
    /** Changes view, peer or parameters (params merge, unless the peer changes with them); resolves once drawn. */
    set: async (partial: Partial<PeerSettings>): Promise<void> => { await ready; await page.set(partial); await nextFrame(); },
    readAO: async (): Promise<PeerFloatImage> => { await ready; return page.readAO(); },
    /** As window.demo.bench: `frames` frames, each synchronised with the GPU; GPU ms of scene, peer and output passes. */
    bench: serially(async (frames: number = 10): Promise<PeerBench> => {
      await ready;
      const t = await timeFrames(page.timer, frames, () => page.frame(), () => page.sync());
      return { ...t, frames, timer: page.timer.available, width: page.width, height: page.height };
    }),
  };
}

export type PeerApi = ReturnType<typeof createPeerApi>;

declare global {
  interface Window { peer: PeerApi }
}

try {
  const page = new PeerPage(parseHash(location.hash));
  window.addEventListener('resize', () => page.resize());
  const ready = (async () => { page.frame(); page.sync(); await nextFrame(); })();
  window.peer = createPeerApi(page, ready);
} catch (e) {
  const el = document.getElementById('error')!;
  el.hidden = false;
  el.textContent = (e as Error).message;
  console.error(e);
}
