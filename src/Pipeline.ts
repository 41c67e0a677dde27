import * as THREE from 'three';
import { aoHalf, backLayer, measuresError, type DemoState } from './state';
import { GeometryPass } from './passes/GeometryPass';
import { Noise } from './passes/Noise';
import { SSAOPass } from './passes/SSAOPass';
import { SAAOPass } from './passes/SAAOPass';
import { BlurPass } from './passes/BlurPass';
import { LightingPass } from './passes/LightingPass';
import { OverlayPass } from './passes/OverlayPass';
import { ReadbackPass, type ReadMode } from './passes/ReadbackPass';
import { DepthReferencePass } from './passes/DepthReferencePass';
import { DepthDownsamplePass } from './passes/DepthDownsamplePass';
import { GpuTimer } from './GpuTimer';
import { coversPixels, screenBounds } from './screenBounds';
import { updateWorldAsDrawn } from './signature';

/**
 * The error measured against the depth buffer (the error view, the split view: App's
 * measuresError): the depth-buffer reference runs beside the method. The error view alone
 * left the split view's measure without its reference, and the page waiting for it to
 * finish, drawing every frame.
 */
const depthRefMeasured = (s: DemoState): boolean => measuresError(s) && s.errorRef === 'depth';

/**
 * The seed's four stages: geometry -> AO (SSAO, or SAAO x then y) -> blur (box or
 * Gaussian, h then v) -> lighting. Only the passes the view needs run.
 */
export class Pipeline {
  readonly gbuffer = new GeometryPass();
  private readonly noise = new Noise();
  private readonly ssao: SSAOPass;
  private readonly saao: SAAOPass;
  private readonly blur: BlurPass;
  private readonly gaussian: BlurPass;
  private readonly lighting: LightingPass;
  private readonly overlay = new OverlayPass();
  private readonly depthHalf: DepthDownsamplePass;
  /** The depth the AO taps read this frame: the G-buffer's, or depthHalf's once drawn. */
  private aoDepth: THREE.Texture | null = null;
  /** This frame's screen rectangle with geometry (screenBounds), null: the whole screen. */
  private bounds: THREE.Vector4 | null = null;
  /** This frame's rectangle holds no pixel (coversPixels): the AO stages have nothing to shade. */
  private noGeometry = false;
  /** This frame's bound on the depth of any visible point (the far side of the scene's bounds). */
  private depthMax = Infinity;
  private readonly readback: ReadbackPass;
  readonly depthReference: DepthReferencePass;
  /** K 1 and no surface, as aoPackBackground writes the sky: the AO where no AO pass ran. */
  private readonly open: THREE.DataTexture;
  readonly timer: GpuTimer;
  width = 1;
  height = 1;
  private readonly screenRect = new THREE.Vector4();
  /** The passes the last frame ran, in order. */
  ran: string[] = [];
  /**
   * The last frame's view pass (render), each of its draws run by `pass` (timed in render,
   * untimed in redisplay, which draws it again); null after a resize.
   */
  private view: ((pass: (name: string, draw: () => void) => void) => void) | null = null;
  /** The last render's `unrolled`. */
  private viewUnrolled = false;
  /** The ray-traced K (method reference, error view); K 1 (`open`) until set. */
  reference: THREE.Texture;
  /** Per part of `reference`'s pixels, how many in its order have rays; null when all have (ReferenceRunner.known). */
  referenceKnown: readonly number[] | null = [0];
  /** The split view's compared method's K after blur in the last frame (null: no split), as render returns the method's. */
  compareAO: THREE.Texture | null = null;
  /** The state of the split view's right side: the state with the compared method. */
  private readonly compareState = {} as DemoState;
  /** The AO targets are at half the render size (aoHalf); set in render. */
  private halfSize = false;
  /** The AO stages the last frame used, to free the targets of the others on a change. */
  private inUse = '';
  /** The last frame's state measures its error (measuresError): reads keep their target. */
  private keepReadback = false;
  /** K before blur of the last frame that ran AO. */
  rawAO: THREE.Texture;
  /** This frame draws the back layer for the AO stages' thickness test (backLayer). */
  private backLayer = false;

  constructor(private readonly renderer: THREE.WebGLRenderer) {
    // fp32 textures filter only with OES_texture_float_linear, else they stay nearest
    const floatLinear = renderer.extensions.has('OES_texture_float_linear');
    // where SSAO's K can be filtered, its box blur is one draw of four fetches (BlurPass)
    this.ssao = new SSAOPass(this.gbuffer, this.noise, floatLinear);
    // and SAAO's Gaussian blurs moments in two draws, fitted once
    this.saao = new SAAOPass(this.gbuffer, this.noise, floatLinear);
    this.blur = new BlurPass(this.gbuffer, 'box', false, floatLinear);
    // the Gaussian pairs its taps where its input, SAAO's raw K, is filtered: one fetch per pair
    this.gaussian = new BlurPass(this.gbuffer, 'gaussian', floatLinear, floatLinear);
    // bilinear-filtered: the blurred K, whose moments the upsample reads in one fetch,
    // SAAO's raw K, whose Gaussian reads its taps in pairs, and SSAO's moments, which its
    // blur reads in 2x2 blocks
    const filtered = floatLinear ? THREE.LinearFilter : THREE.NearestFilter;
    for (const t of [this.blur.target.texture, this.gaussian.target.texture, this.ssao.target.texture, this.saao.target.texture]) {
      t.minFilter = t.magFilter = filtered;
    }
    this.lighting = new LightingPass(this.gbuffer);
    this.depthHalf = new DepthDownsamplePass(this.gbuffer);
    this.readback = new ReadbackPass(this.gbuffer);
    this.depthReference = new DepthReferencePass(this.gbuffer);
    // (1, 0, 0, 0): readBuffer('ao') reads the sky the same whether an AO pass ran or not
    this.open = new THREE.DataTexture(new Uint8Array([255, 0, 0, 0]), 1, 1);
    this.open.needsUpdate = true;
    this.rawAO = this.open;
    this.reference = this.open;
    this.timer = new GpuTimer(renderer.getContext() as WebGL2RenderingContext);
  }

  setSize(w: number, h: number): void {
    this.view = null;
    this.width = w;
    this.height = h;
    this.gbuffer.setSize(w, h);
    this.depthReference.setSize(w, h);
    this.lighting.setSize(w, h);
    this.setAOSize();
  }

  /** The AO and blur targets' size: the render size, or half of it (rounded up) where aoHalf says so. */
  get aoSize(): [number, number] {
    return this.halfSize ? [Math.ceil(this.width / 2), Math.ceil(this.height / 2)] : [this.width, this.height];
  }

  /** The last frame's screen rectangle with geometry, [x0, y0, x1, y1] in 0..1 (y up); null with `bounds` off. */
  get screenBounds(): [number, number, number, number] | null {
    return this.bounds ? [this.bounds.x, this.bounds.y, this.bounds.z, this.bounds.w] : null;
  }

  /**
   * Whether the last frame's AO stage (SSAO, or SAAO's two passes) ran its rays and taps as
   * straight-line code (state `unroll`); a frame that only drew the view again (redisplay)
   * keeps the frame's before it.
   */
  get unrolled(): boolean {
    return this.viewUnrolled;
  }

  /** Whether the last frame's AO ran at half the render size. */
  get half(): boolean {
    return this.halfSize;
  }

  private setAOSize(): void {
    const [w, h] = this.aoSize;
    this.noise.setSize(w, h);
    this.ssao.setSize(w, h);
    this.saao.setSize(w, h);
    this.blur.setSize(w, h);
    this.gaussian.setSize(w, h);
    if (this.halfSize) this.depthHalf.setSize(w, h); else this.depthHalf.release();
    // the AO stages shade only geometry: the mask at their size
    const mask = this.halfSize ? this.depthHalf.mask : this.gbuffer.mask;
    this.ssao.setMask(mask);
    this.saao.setMask(mask);
  }

  private timed(name: string, draw: () => void): void {
    this.timer.begin(name);
    draw();
    this.timer.end();
    this.ran.push(name);
  }

  /** Runs the AO stage of the state's method; returns [K before blur, K after blur]. */
  private renderAO(s: DemoState, camera: THREE.Camera, blurred: boolean): [THREE.Texture, THREE.Texture] {
    const r = this.renderer;
    const screenAO = s.method === 'ssao' || s.method === 'saao';
    // no pixel has geometry (the sky, an empty scene): K is 1 everywhere, with no AO pass
    // (they ran over an empty rectangle, clearing their targets)
    if (this.noGeometry && screenAO) return [this.open, this.open];
    this.noise.setSeed(s.seed);
    if (screenAO && !this.aoDepth) {
      // the taps read the depth at the AO size, with the back layer in G if it is drawn:
      // a copy at half size or with the back layer, else the G-buffer's own
      const back = this.backLayer && backLayer(s) ? this.gbuffer.backDepth : null;
      if (this.halfSize || back) {
        this.depthHalf.setBack(back);
        const [w, h] = this.aoSize;
        this.depthHalf.setSize(w, h);
        this.timed(this.halfSize ? 'depth-half' : 'depth-copy', () => this.depthHalf.render(r, this.bounds));
        this.aoDepth = this.depthHalf.target.texture;
      } else {
        this.aoDepth = this.gbuffer.uniforms.tDepth.value;
      }
    }
    if (s.method === 'ssao') {
      this.ssao.setDepth(this.aoDepth!);
      this.ssao.update(s, this.depthMax);
      this.timed('ssao', () => this.ssao.render(r, this.bounds));
      if (!blurred) return [this.ssao.target.texture, this.ssao.target.texture];
      this.blur.update(s, this.depthMax);
      // both draws under one name: SAAO's blur-h and blur-v stay its own in the split view
      this.timed('blur', () => this.blur.renderBox(r, this.ssao.target.texture, this.bounds));
      return [this.ssao.target.texture, this.blur.target.texture];
    }
    if (s.method === 'saao') {
      this.saao.setDepth(this.aoDepth!);
      this.saao.update(s, this.depthMax);
      this.timed('saao-x', () => this.saao.x.render(r, this.bounds));
      this.timed('saao-y', () => this.saao.y.render(r, this.bounds));
      const raw = this.saao.target.texture;
      if (!blurred) return [raw, raw];
      this.gaussian.update(s, this.depthMax);
      this.timed('blur-h', () => this.gaussian.render(r, raw, 0, this.bounds));
      this.timed('blur-v', () => this.gaussian.render(r, raw, 1, this.bounds));
      return [raw, this.gaussian.target.texture];
    }
    if (s.method === 'reference') return [this.reference, this.reference];
    if (s.method === 'reference-depth') {
      this.depthReferenceFrame(s, camera);
      return [this.depthReference.texture, this.depthReference.texture];
    }
    return [this.open, this.open];
  }

  /**
   * A frame of the depth-buffer reference's rays, unless it is done or the view has no
   * geometry (then it is done at once); it reads the back layer if drawn this frame
   * (render) with backdepth on.
   */
  private depthReferenceFrame(s: DemoState, camera: THREE.Camera): void {
    const back = this.backLayer && s.backdepth ? this.gbuffer.backDepth : null;
    if (this.depthReference.prepare(this.renderer, s, camera, back, this.noGeometry)) this.timed('reference-depth', () => this.depthReference.render(this.renderer));
  }

  /** Frees the render targets of the AO stages that the state does not use. */
  private releaseUnused(s: DemoState): void {
    const uses = new Set<string>([s.method, s.compare]);
    if (depthRefMeasured(s)) uses.add('reference-depth');
    if (this.backLayer) uses.add('back');
    const key = [...uses].sort().join();
    if (key === this.inUse) return;
    this.inUse = key;
    if (!uses.has('ssao')) { this.ssao.release(); this.blur.release(); }
    if (!uses.has('saao')) { this.saao.release(); this.gaussian.release(); }
    if (!uses.has('reference-depth')) this.depthReference.release();
    if (!uses.has('back')) this.gbuffer.releaseBack();
    // at full size the copy is made for the back layer alone
    if ((!uses.has('ssao') && !uses.has('saao')) || (!this.halfSize && !uses.has('back'))) this.depthHalf.release();
  }

  /**
   * Draws one frame to the canvas. G-buffer views skip AO and blur, `ao-raw` skips the
   * blur, method `off` skips both. `forceAO` runs AO and blur whatever the view (readAO).
   * Returns K as the lighting uses it.
   */
  render(s: DemoState, scene: THREE.Object3D, camera: THREE.Camera, depthMax: number, forceAO = false): THREE.Texture {
    const needsAO = forceAO || s.view === 'lit' || s.view === 'ao' || s.view === 'ao-raw' || s.view === 'error';
    const screenAO = [s.method, s.compare].some((m) => m === 'ssao' || m === 'saao');
    const depthRef = s.method === 'reference-depth' || depthRefMeasured(s);
    // the depth-buffer reference reads it whatever the AO stages' test (its own is the thickness test)
    this.backLayer = needsAO && ((screenAO && backLayer(s)) || (depthRef && s.backdepth));
    this.releaseUnused(s);
    // the readback's target is kept for the reads of a view that measures its error every
    // second, else freed after each read (ReadbackPass)
    this.keepReadback = measuresError(s);
    if (!this.keepReadback) this.readback.release();
    this.depthMax = depthMax;
    // the meshes' world matrices as three is about to draw them, once, for screenBounds and
    // the G-buffer's faces past the screen (reachesPastScreen)
    updateWorldAsDrawn(scene);
    this.bounds = s.bounds ? screenBounds(scene, camera, this.screenRect) : null;
    this.noGeometry = this.bounds !== null && !coversPixels(this.bounds, this.width, this.height);
    if (aoHalf(s, this.height) !== this.halfSize) {
      this.halfSize = !this.halfSize;
      this.setAOSize();
    }
    this.gbuffer.setPrecision(s.precision);
    this.ran = [];
    this.aoDepth = null;
    this.timer.beginFrame();
    this.timed('geometry', () => this.gbuffer.render(this.renderer, scene, camera));
    if (this.backLayer) this.timed('geometry-back', () => this.gbuffer.renderBack(this.renderer, scene, camera));
    const [raw, blurred] = needsAO ? this.renderAO(s, camera, forceAO || s.view !== 'ao-raw') : [this.open, this.open];
    // the error view against the depth buffer runs that reference beside the method, unless
    // a side shows it (it ran twice a frame with the split view's right side showing it)
    if (depthRefMeasured(s) && s.method !== 'reference-depth' && s.compare !== 'reference-depth') this.depthReferenceFrame(s, camera);
    this.rawAO = raw;
    // the split view: the same frame with the compared method, right of the divider
    let compare: THREE.Texture | null = null;
    this.compareAO = null;
    if (needsAO && s.compare && s.compare !== s.method) {
      Object.assign(this.compareState, s, { method: s.compare });
      const [cRaw, cBlurred] = this.renderAO(this.compareState, camera, forceAO || s.view !== 'ao-raw');
      compare = s.view === 'ao-raw' ? cRaw : cBlurred;
      this.compareAO = cBlurred;
    }
    // the scene's background (a colour, texture or cube map) is the sky
    this.lighting.update(s, camera, depthMax, scene);
    const againstDepth = s.errorRef === 'depth';
    const reference = againstDepth ? this.depthReference.texture : this.reference;
    // the scene's points, lines and sprites, which the G-buffer leaves out, over the lit
    // view (OverlayPass), depth-tested against the scene's depth, which the lighting writes
    const overlays = s.view === 'lit' && this.gbuffer.overlays > 0;
    const bounds = this.bounds;
    this.view = (pass) => {
      // the depth-buffer reference has rays at every pixel from its first frame
      const known = againstDepth ? null : this.referenceKnown;
      // the lit view's pass is the lighting; every other view's (K, a G-buffer target, the
      // error, the samples) only shows its buffer, with no lighting: named for that
      pass(s.view === 'lit' ? 'lighting' : 'display', () => this.lighting.render(this.renderer, camera, s.view === 'ao-raw' ? raw : blurred, reference, known, compare, s.split, bounds, overlays));
      if (overlays) pass('overlay', () => this.overlay.render(this.renderer, scene, camera));
    };
    this.view((name, draw) => this.timed(name, draw));
    this.viewUnrolled = (this.ran.includes('ssao') && this.ssao.unrolled) || (this.ran.includes('saao-x') && this.saao.x.unrolled);
    return blurred;
  }

  /**
   * Draws the last frame's view again (its lighting or display pass, and overlay) over
   * the G-buffer and AO that frame drew, with the ray-traced reference as it is now: for a
   * frame in which nothing else changed. False, drawing nothing, when there is no such
   * frame (none yet, or a new size). `ran` (passes()) then lists the view's passes alone.
   */
  redisplay(): boolean {
    if (!this.view) return false;
    this.ran = [];
    // untimed: the GPU times (the panel's, the split view's labels) stay those of the last
    // frame that drew everything, which is what a frame of this view costs
    this.view((name, draw) => { draw(); this.ran.push(name); });
    return true;
  }

  /**
   * A texture's texels, RGBA floats with rows as stored (GL's row 0 first), read back
   * through the GPU: how the reference reads a compressed map (KTX2), which only the GPU
   * decodes. At its own size up to 2048 x 2048 texels (a float copy of 64 MB); a larger
   * one is read at half its size until it fits, one texel of each 2 x 2 (or 4 x 4 ...).
   * Null for a texture of no size.
   */
  readTexels(map: THREE.Texture): { data: Float32Array; width: number; height: number } | null {
    let { width = 0, height = 0 } = (map.image ?? {}) as { width?: number; height?: number };
    if (!(width > 0 && height > 0)) return null;
    while (width * height > 2048 * 2048) { width = Math.max(1, width >> 1); height = Math.max(1, height >> 1); }
    return { data: this.readback.readRows(this.renderer, map, width, height, 'raw'), width, height };
  }

  /** Float RGBA of a texture at the pipeline size, row 0 at the top. */
  read(source: THREE.Texture, mode: ReadMode): Float32Array {
    return this.readback.read(this.renderer, source, this.width, this.height, mode, this.keepReadback);
  }

  dispose(): void {
    this.gbuffer.dispose();
    this.noise.dispose();
    this.ssao.dispose();
    this.saao.dispose();
    this.blur.dispose();
    this.gaussian.dispose();
    this.lighting.dispose();
    this.overlay.dispose();
    this.depthHalf.dispose();
    this.readback.dispose();
    this.depthReference.dispose();
    this.open.dispose();
    this.reference = this.open;
    this.referenceKnown = [0];
    this.view = null;
    this.timer.dispose();
  }
}
