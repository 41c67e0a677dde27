// The panel's and the keyboard's actions: share a link, export images and a benchmark.
import type { App, Ui } from './App';
import type { DemoApi } from './demoApi';

/** Saves a blob as a file through a temporary link. */
export function download(name: string, blob: Blob): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
}

const stamp = () => new Date().toISOString().replace(/[:.]/g, '-').slice(0, 19);

export async function copyLink(app: App, ui: Ui): Promise<string> {
  const link = app.link();
  if (app.state.model.startsWith('blob:')) ui.note('a model opened from a file is not part of the link');
  try {
    await navigator.clipboard.writeText(link);
    ui.note('link copied');
  } catch {
    // no clipboard permission (insecure origin, denied): show the link to copy by hand
    window.prompt('Copy this link:', link);
  }
  return link;
}

/** The canvas as the user sees it, drawn now so the drawing buffer is still there. */
export function savePNG(app: App): Promise<void> {
  app.renderNow();
  return new Promise((resolve) => app.renderer.domElement.toBlob((b) => { if (b) download(`ssao-${app.state.view}-${stamp()}.png`, b); resolve(); }, 'image/png'));
}

/** K after blur as an 8-bit grey PNG (K = 1 white). */
export async function saveAO(api: DemoApi): Promise<void> {
  const { width, height, data } = await api.readAO();
  const canvas = document.createElement('canvas');
  canvas.width = width;
  canvas.height = height;
  const ctx = canvas.getContext('2d')!;
  const img = ctx.createImageData(width, height);
  for (let i = 0; i < data.length; i++) {
    const g = Math.round(Math.min(1, Math.max(0, data[i])) * 255);
    img.data.set([g, g, g, 255], i * 4);
  }
  ctx.putImageData(img, 0, 0);
  await new Promise<void>((resolve) => canvas.toBlob((b) => { if (b) download(`ao-${stamp()}.png`, b); resolve(); }, 'image/png'));
}

/** Runs window.demo.bench in this browser and saves the result with the state and the GPU's name. */
export async function saveBench(app: App, api: DemoApi, frames = 20): Promise<void> {
  const result = await api.bench(frames);
  const gl = app.renderer.getContext();
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const gpu = info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
  const json = JSON.stringify({ date: new Date().toISOString(), userAgent: navigator.userAgent, gpu, state: api.getState(), ...result }, null, 2);
  download(`bench-${stamp()}.json`, new Blob([json], { type: 'application/json' }));
}
