// Writes the sample models served with the demo (public/models/), so a link can show the
// `model` key on the demo's own host:
//   npx tsx scripts/models.ts
// colonnade.glb: eight square pillars 0.16 thick and 2 high, a beam over them, on a slab
// before a wall 0.6 behind, in metres. Its pillars are thinner than the default R (0.1 of
// the model's radius, 0.45 here), the case the `thickness` key is for.
import { mkdirSync, writeFileSync } from 'node:fs';
import { boxes, glb } from '../tests/e2e/glb';

type Box = [number, number, number, number, number, number];
const list: Box[] = [
  [-4, -0.1, -1.5, 4, 0, 1.5],     // slab
  [-4, 0, -1.1, 4, 2.4, -1.0],     // wall
  [-3.8, 2, -0.58, 3.8, 2.2, -0.22], // beam
];
for (let i = 0; i < 8; i++) {
  const x = -3.5 + i;
  list.push([x - 0.08, 0, -0.48, x + 0.08, 2, -0.32]);
}
const { positions, indices } = boxes(list);
const dir = new URL('../public/models/', import.meta.url).pathname;
mkdirSync(dir, { recursive: true });
writeFileSync(dir + 'colonnade.glb', glb(positions, indices));
console.log(`${dir}colonnade.glb: ${list.length} boxes, ${indices.length / 3} triangles`);
