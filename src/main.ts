// Wiring only: page elements, the app, the panel, window.demo.
import { App, type Ui } from './App';
import { buildGui } from './gui';
import { createDemoApi, type DemoApi } from './demoApi';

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

const help = $('help');
window.addEventListener('keydown', (e) => {
  if (e.code === 'KeyH' && !(e.target instanceof HTMLInputElement)) help.hidden = !help.hidden;
});

try {
  const app = new App($('canvas') as HTMLCanvasElement, ui);
  buildGui(app);
  window.demo = createDemoApi(app);
} catch (e) {
  $('canvas').hidden = true;
  ui.error((e as Error).message);
  console.error(e);
}
