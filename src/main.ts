// Wiring only: page elements, the app, the panel, keyboard shortcuts, file drops, window.demo.
import { App, type Ui } from './App';
import { buildGui } from './gui';
import { createDemoApi, type DemoApi } from './demoApi';
import { copyLink, saveAO, savePNG } from './actions';
import { METHODS, VIEWS } from './state';
import { compareUi } from './compareUi';

declare global {
  interface Window { demo: DemoApi }
}

const $ = (id: string) => document.getElementById(id) as HTMLElement;

const ui: Ui = {
  status: (text) => { $('status').textContent = text; $('status').hidden = !text; },
  error: (text) => {
    const e = $('error');
    e.hidden = false;
    const p = document.createElement('pre');
    p.textContent = text;
    e.append(p);
    return () => { p.remove(); e.hidden = !e.childElementCount; };
  },
  note: (text) => {
    const n = $('notes');
    n.hidden = false;
    const li = document.createElement('li');
    li.textContent = text;
    n.append(li);
    window.setTimeout(() => { li.remove(); n.hidden = !n.childElementCount; }, 8000);
  },
};

const next = <T>(list: readonly T[], v: T) => list[(list.indexOf(v) + 1) % list.length];

try {
  const app = new App($('canvas') as HTMLCanvasElement, ui);
  const api = createDemoApi(app);
  const file = $('file') as HTMLInputElement;
  // a local file is shown through a blob: URL, like any model URL
  const openModel = (f: File | undefined) => { if (f) void app.setState({ model: URL.createObjectURL(f) }); };
  file.addEventListener('change', () => { openModel(file.files?.[0]); file.value = ''; });
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => { e.preventDefault(); openModel(e.dataTransfer?.files[0]); });
  const gui = buildGui(app, api, ui, () => file.click());
  const shortcuts: Record<string, () => void> = {
    KeyH: () => { $('help').hidden = !$('help').hidden; },
    KeyG: () => gui.show(gui._hidden),
    KeyL: () => void copyLink(app, ui),
    KeyP: () => void savePNG(app),
    KeyO: () => void saveAO(api),
    KeyM: () => void app.setState({ method: next(METHODS.slice(0, 3), app.state.method) }),
    KeyV: () => void app.setState({ view: next(VIEWS, app.state.view) }),
  };
  window.addEventListener('keydown', (e) => {
    const t = e.target as HTMLElement;
    if (t.tagName === 'INPUT' || t.tagName === 'SELECT' || e.ctrlKey || e.metaKey || e.altKey) return;
    shortcuts[e.code]?.();
  });
  compareUi(app, $('divider'), $('label-left'), $('label-right'));
  window.demo = api;
} catch (e) {
  $('canvas').hidden = true;
  ui.error((e as Error).message);
  console.error(e);
}
