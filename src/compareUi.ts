// The split view's divider (drag it) and the two side labels with GPU ms and error.
import type { App } from './App';
import type { PassTime } from './demoApi';

/** Which timer passes belong to a method. */
const PASSES: Record<string, string[]> = {
  ssao: ['ssao', 'blur'], saao: ['saao-x', 'saao-y', 'blur-h', 'blur-v'], 'reference-depth': ['reference-depth'], reference: [], off: [],
};

function label(method: string, passes: PassTime[], e: { rmse: number; bias: number } | null): string {
  const ms = passes.filter((p) => PASSES[method]?.includes(p.name)).reduce((s, p) => s + p.ms, 0);
  return `${method} · ${ms.toFixed(1)} GPU ms${e ? ` · RMSE ${e.rmse.toFixed(3)}` : ''}`;
}

export function compareUi(app: App, divider: HTMLElement, left: HTMLElement, right: HTMLElement): void {
  const place = () => {
    const s = app.state;
    const on = s.compare !== '';
    for (const el of [divider, left, right]) el.hidden = !on;
    if (!on) return;
    divider.style.left = `${s.split * 100}%`;
    left.style.right = `${(1 - s.split) * 100}%`;
    right.style.left = `${s.split * 100}%`;
    const passes = app.pipeline.timer.last;
    left.textContent = label(s.method, passes, app.error);
    right.textContent = label(s.compare, passes, app.compareError);
  };
  let dragging = false;
  divider.addEventListener('pointerdown', (e) => { dragging = true; divider.setPointerCapture(e.pointerId); });
  divider.addEventListener('pointerup', () => { dragging = false; });
  divider.addEventListener('pointermove', (e) => {
    if (dragging) void app.setState({ split: e.clientX / window.innerWidth });
  });
  app.listeners.push(place);
  window.setInterval(place, 500);
  place();
}
