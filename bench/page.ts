// Reading images from the demo's page (window.demo) and the peers' page (window.peer).
import type { Page } from '@playwright/test';

export async function readAO(page: Page): Promise<{ width: number; height: number; data: Float32Array }> {
  const r = await page.evaluate(async () => {
    const a = await window.demo.readAO();
    return { width: a.width, height: a.height, data: Array.from(a.data) };
  });
  return { ...r, data: Float32Array.from(r.data) };
}

/** Channels `channels` of a readBuffer target, interleaved. */
export async function readBuffer(page: Page, which: 'ao' | 'depth' | 'normal', channels: number): Promise<{ width: number; height: number; data: Float32Array }> {
  const r = await page.evaluate(async ([w, c]) => {
    const b = await window.demo.readBuffer(w);
    const n = b.width * b.height;
    const out = new Array<number>(n * c);
    for (let i = 0; i < n; i++) for (let k = 0; k < c; k++) out[i * c + k] = b.data[i * 4 + k];
    return { width: b.width, height: b.height, data: out };
  }, [which, channels] as const);
  return { ...r, data: Float32Array.from(r.data) };
}

export async function peerReadAO(pp: Page): Promise<Float32Array> {
  const r = await pp.evaluate(async () => Array.from((await window.peer.readAO()).data));
  return Float32Array.from(r);
}
