import * as THREE from 'three';
import type { App } from './App';
import { redOf } from './passes/ReadbackPass';
import type { DemoState } from './state';
import { serially, timeFrames } from './GpuTimer';

export interface PassTime { name: string; ms: number }
export interface BenchResult { msPerFrame: number; frames: number; passes: PassTime[]; timer: boolean; width: number; height: number }
export interface FloatImage { width: number; height: number; data: Float32Array }

/** Buffers readBuffer can return, as the pipeline holds them. */
const BUFFERS = ['ao', 'depth', 'normal', 'albedo'] as const;
export type Buffer = (typeof BUFFERS)[number];


/**
 * Waits for the scene and a drawn frame; rejects at once while the WebGL context is lost,
 * where a read gave zeros (K 0 on the background too) and bench timed nothing.
 */
async function drawn(app: App): Promise<void> {
  if (app.contextLost) throw new Error('The WebGL context is lost: nothing can be drawn or read until the browser restores it');
  await app.ready;
}

/** The documented automation contract, installed as window.demo. */
export function createDemoApi(app: App) {
  return {
    /** Resolves after the scene is loaded and a frame is drawn. */
    get ready(): Promise<void> { return app.ready; },
    scene: app.scene,
    camera: app.camera,
    /** The three.js module the page renders with, to build meshes for `scene` (its classes, not another copy's). */
    THREE,
    getState: (): DemoState => { app.takeHash(); return structuredClone(app.state); },
    /** Resolves once the change is drawn. */
    setState: (partial: Partial<DemoState>): Promise<void> => app.setState(partial),
    /** K after blur at canvas resolution, row 0 at the top, background 1; in the split view the current method's over the whole width. */
    readAO: async (): Promise<FloatImage> => {
      await drawn(app);
      const tex = app.renderNow(true);
      const { width, height } = app.pipeline;
      return { width, height, data: redOf(app.pipeline.read(tex, 'ao')) };
    },
    /** RGBA floats of a G-buffer target as stored (or K before blur as 'ao'), row 0 at the top; 'normal' is the view-space normal in xyz (decoded from the packed format), w = 0. */
    readBuffer: async (which: Buffer): Promise<FloatImage> => {
      if (!BUFFERS.includes(which)) throw new Error(`readBuffer: no buffer ${JSON.stringify(which)}; one of ${BUFFERS.join(', ')}`);
      await drawn(app);
      app.renderNow(true);
      const g = app.pipeline.gbuffer;
      const tex = which === 'depth' ? g.depth : which === 'normal' ? g.normal : which === 'albedo' ? g.albedo : app.pipeline.rawAO;
      const { width, height } = app.pipeline;
      return { width, height, data: app.pipeline.read(tex, which === 'normal' ? 'normal' : 'raw') };
    },
    /**
     * Times `frames` frames, each synchronised with the GPU; per-pass GPU ms where the timer
     * exists. Calls made together run one after the other (at once, the first to end let the
     * loop draw among the other's timed frames).
     */
    bench: serially(async (frames: number = 10): Promise<BenchResult> => {
      // a median needs a frame: at least one, a whole number
      frames = Number.isFinite(frames) ? Math.max(1, Math.round(frames)) : 10;
      await drawn(app);
      const timer = app.pipeline.timer;
      app.benching = true;
      try {
        const t = await timeFrames(timer, frames, () => app.renderNow(), () => app.syncGpu());
        return { ...t, frames, timer: timer.available, width: app.pipeline.width, height: app.pipeline.height };
      } finally {
        app.benching = false;
      }
    }),
    /** Progress of the ray-traced reference (method 'reference', or view 'error' and the split view with errorRef 'scene'), and how many workers trace it (0: the page's thread). */
    reference: () => ({ samples: app.reference.samples, done: app.reference.done, threads: app.reference.threads }),
    /** Progress of the depth-buffer reference (method 'reference-depth', or view 'error' and the split view with errorRef 'depth'). */
    depthReference: () => ({ samples: app.pipeline.depthReference.samples, done: app.pipeline.depthReference.done }),
    /** RMSE and mean bias of the current method's K against the reference so far (null before it ran). */
    measureError: async (): Promise<{ rmse: number; bias: number; samples: number } | null> => { await drawn(app); return app.measureError(); },
    /** GPU resources three.js holds: { geometries, textures } (render targets count as textures). */
    memory: () => ({ ...app.renderer.info.memory }),
    /** Size of the AO and blur targets, [width, height]: the render size, or half of it (aoRes). */
    aoSize: (): [number, number] => app.pipeline.aoSize,
    /** The screen rectangle the last frame shaded, [x0, y0, x1, y1] in 0..1 (y up): the meshes' projected bounds; null with `bounds` off. */
    screenBounds: () => app.pipeline.screenBounds,
    /** Whether the last frame's AO stage (SSAO, or SAAO's passes) ran its rays and taps as straight-line code: `unroll` on and no pixel taking fewer than the full taps. */
    aoUnrolled: (): boolean => app.pipeline.unrolled,
    /** The passes the last frame ran, in order. */
    passes: (): string[] => [...app.pipeline.ran],
    /** Draw continuously (for FPS) instead of on demand. */
    setContinuous: (on: boolean) => { app.continuous = on; },
    /** Frames drawn since the page loaded. */
    get frames() { return app.frames; },
  };
}

export type DemoApi = ReturnType<typeof createDemoApi>;
