// Per-pass GPU time with EXT_disjoint_timer_query_webgl2. Results arrive a frame or
// more later (WebGL only makes a query available after the task that issued it ends).

interface Pending { frame: number; name: string; query: WebGLQuery }

export class GpuTimer {
  private ext: { TIME_ELAPSED_EXT: number; GPU_DISJOINT_EXT: number } | null;
  private readonly pool: WebGLQuery[] = [];
  private readonly pending: Pending[] = [];
  private active: Pending | null = null;
  private frame = 0;
  /** Pass times of the newest frame whose queries all came back, in milliseconds. */
  last: { name: string; ms: number }[] = [];
  private collecting: { frame: number; passes: { name: string; ms: number }[] } | null = null;
  /** Every completed frame while recordHistory is on, by its number (`frame`), for bench(); cleared by the caller. */
  readonly history: { frame: number; passes: { name: string; ms: number }[] }[] = [];
  recordHistory = false;

  constructor(private readonly gl: WebGL2RenderingContext) {
    this.ext = gl.getExtension('EXT_disjoint_timer_query_webgl2');
  }

  get available(): boolean { return this.ext !== null; }

  /** After a lost and restored context: the old extension and queries are dead. */
  reset(): void {
    this.ext = this.gl.getExtension('EXT_disjoint_timer_query_webgl2');
    this.pool.length = 0;
    this.pending.length = 0;
    this.active = null;
    this.collecting = null;
  }

  beginFrame(): void {
    this.frame++;
  }

  /** The number of the frame begun last (beginFrame). */
  get currentFrame(): number { return this.frame; }

  begin(name: string): void {
    if (!this.ext || this.active) return;
    const query = this.pool.pop() ?? this.gl.createQuery();
    if (!query) return;
    this.gl.beginQuery(this.ext.TIME_ELAPSED_EXT, query);
    this.active = { frame: this.frame, name, query };
  }

  end(): void {
    if (!this.ext || !this.active) return;
    this.gl.endQuery(this.ext.TIME_ELAPSED_EXT);
    this.pending.push(this.active);
    this.active = null;
  }

  /** Collects finished queries in order; returns true when a whole frame was completed. */
  poll(): boolean {
    if (!this.ext) return false;
    const gl = this.gl;
    // a disjoint event (clock change, context switch) makes every pending result meaningless
    const disjoint = gl.getParameter(this.ext.GPU_DISJOINT_EXT) as boolean;
    let completed = false;
    while (this.pending.length) {
      const p = this.pending[0];
      if (!disjoint && !gl.getQueryParameter(p.query, gl.QUERY_RESULT_AVAILABLE)) break;
      this.pending.shift();
      const ns = disjoint ? NaN : (gl.getQueryParameter(p.query, gl.QUERY_RESULT) as number);
      this.pool.push(p.query);
      if (this.collecting && this.collecting.frame !== p.frame) completed = this.finishFrame() || completed;
      if (!this.collecting) this.collecting = { frame: p.frame, passes: [] };
      this.collecting.passes.push({ name: p.name, ms: ns / 1e6 });
    }
    // the newest frame is complete once nothing of it is still pending
    if (this.collecting && !this.pending.some((p) => p.frame === this.collecting!.frame)) completed = this.finishFrame() || completed;
    return completed;
  }

  private finishFrame(): boolean {
    const c = this.collecting!;
    this.collecting = null;
    if (c.passes.some((p) => !Number.isFinite(p.ms))) return false;
    this.last = c.passes;
    if (this.recordHistory) this.history.push(c);
    return true;
  }

  /** Queries still waiting for the GPU. */
  get waiting(): number { return this.pending.length; }

  dispose(): void {
    for (const q of this.pool) this.gl.deleteQuery(q);
    for (const p of this.pending) this.gl.deleteQuery(p.query);
    this.pool.length = 0;
    this.pending.length = 0;
  }
}

export const nextFrame = () => new Promise<void>((r) => requestAnimationFrame(() => r()));

/**
 * `f` with its calls run one after another, each once the one before has settled: two
 * benches at once shared a timer's history and its recording (the first to end stopped
 * the other's) and timed each other's frames.
 */
export function serially<A extends unknown[], R>(f: (...args: A) => Promise<R>): (...args: A) => Promise<R> {
  let last: Promise<unknown> = Promise.resolve();
  return (...args) => {
    const run = () => f(...args);
    const result = last.then(run, run);
    last = result.catch(() => undefined);
    return result;
  };
}

export function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

/**
 * Times `frames` calls of `draw`, each followed by `sync` (which waits for the GPU), one
 * per animation frame so the timer queries can come back; returns the median CPU ms per
 * frame and the median GPU ms of each pass.
 */
export async function timeFrames(timer: GpuTimer, frames: number, draw: () => void, sync: () => void): Promise<{ msPerFrame: number; passes: { name: string; ms: number }[] }> {
  timer.recordHistory = true;
  timer.history.length = 0;
  const times: number[] = [];
  // the frames drawn here: a frame drawn before (a setState's, of another method) whose
  // queries come back meanwhile is not one of them (its passes were reported as timed)
  const timed = new Set<number>();
  for (let i = 0; i < frames; i++) {
    await nextFrame();
    timer.poll();
    // the frame before (a setState's, or the last timed one) may still be running on the
    // GPU: finish it first, or its remainder would be timed as part of this frame
    sync();
    const first = timer.currentFrame + 1;
    const t0 = performance.now();
    draw();
    sync();
    times.push(performance.now() - t0);
    for (let f = first; f <= timer.currentFrame; f++) timed.add(f);
  }
  for (let i = 0; i < 60 && timer.waiting > 0; i++) { await nextFrame(); timer.poll(); }
  timer.recordHistory = false;
  const history = timer.history.filter((f) => timed.has(f.frame)).map((f) => f.passes);
  const names = [...new Set(history.flat().map((p) => p.name))];
  const passes = names.map((name) => ({ name, ms: median(history.flatMap((f) => f.filter((p) => p.name === name).map((p) => p.ms))) }));
  return { msPerFrame: median(times), passes };
}
