import { test, expect } from '@playwright/test';
import * as THREE from 'three';
import { appearanceSignature } from '../../src/signature';

test('appearanceSignature changes with what the G-buffer takes from a material, and only with that', () => {
  const root = new THREE.Group();
  const material = new THREE.MeshStandardMaterial({ color: 0x808080 });
  const mesh = new THREE.Mesh(new THREE.BoxGeometry(), material);
  root.add(mesh, new THREE.Mesh(new THREE.PlaneGeometry(), new THREE.MeshBasicMaterial()));
  const seen = new Set<string>();
  // each edit must give a signature not seen before
  const fresh = () => { const s = appearanceSignature(root); expect(seen.has(s)).toBe(false); seen.add(s); return s; };
  const first = fresh();
  // what the G-buffer does not read (a name, metalness, the position): the same
  material.name = 'grey';
  material.metalness = 0.7;
  mesh.position.x = 3;
  expect(appearanceSignature(root)).toBe(first);
  // a material of the same look: the same
  mesh.material = material.clone();
  expect(appearanceSignature(root)).toBe(first);
  const m = mesh.material as THREE.MeshStandardMaterial;
  m.color.setRGB(1, 0, 0);
  fresh();
  m.roughness = 0.2;
  fresh();
  const map = new THREE.DataTexture(new Uint8Array(4).fill(255), 1, 1);
  m.map = map;
  fresh();
  map.needsUpdate = true;
  fresh();
  map.offset.set(0.5, 0);
  fresh();
  map.channel = 1;
  fresh();
  m.alphaTest = 0.5;
  fresh();
  m.opacity = 0.5;
  fresh();
  m.vertexColors = true;
  fresh();
  m.flatShading = true;
  fresh();
  m.side = THREE.DoubleSide;
  const sided = fresh();
  m.visible = false;
  fresh();
  m.visible = true;
  expect(appearanceSignature(root)).toBe(sided);
  // instance colours, set and then changed
  const inst = new THREE.InstancedMesh(new THREE.BoxGeometry(), new THREE.MeshBasicMaterial(), 2);
  root.add(inst);
  fresh();
  inst.setColorAt(0, new THREE.Color(0, 1, 0));
  fresh();
  inst.instanceColor!.needsUpdate = true;
  fresh();
  root.remove(inst);
  expect(appearanceSignature(root)).toBe(sided);
});

test('appearanceSignature changes with the scene\'s background: its colour, or its texture (loaded, moved, mapped, blurred, dimmed, turned), the lit view\'s sky', () => {
  const scene = new THREE.Scene();
  scene.add(new THREE.Mesh(new THREE.BoxGeometry(), new THREE.MeshStandardMaterial()));
  const none = appearanceSignature(scene);
  const colour = new THREE.Color(1, 0, 0);
  scene.background = colour;
  const red = appearanceSignature(scene);
  expect(red).not.toBe(none);
  colour.setRGB(0, 1, 0);
  expect(appearanceSignature(scene)).not.toBe(red);
  expect(appearanceSignature(scene)).not.toBe(none);
  const texture = new THREE.Texture();
  scene.background = texture;
  const seen = new Set([none, red, appearanceSignature(scene)]);
  // each edit three draws differently gives a new signature
  const edits = [
    () => { texture.needsUpdate = true; },
    () => { texture.offset.x = 0.25; },
    () => { texture.mapping = THREE.EquirectangularReflectionMapping; },
    () => { scene.backgroundBlurriness = 0.3; },
    () => { scene.backgroundIntensity = 0.5; },
    () => { scene.backgroundRotation.y = 1; },
    () => { scene.background = new THREE.CubeTexture(); },
  ];
  for (const edit of edits) {
    edit();
    const sig = appearanceSignature(scene);
    expect(seen.has(sig), String(edit)).toBe(false);
    seen.add(sig);
  }
  // and with nothing edited, the same
  expect(appearanceSignature(scene)).toBe(appearanceSignature(scene));
});

test('appearanceSignature changes with the points, lines and sprites drawn over the lit view: added, moved, given new vertices, recoloured, hidden', () => {
  const root = new THREE.Scene();
  root.add(new THREE.Mesh(new THREE.BoxGeometry()));
  const seen = new Set<string>();
  const fresh = () => { root.updateMatrixWorld(); const s = appearanceSignature(root); expect(seen.has(s)).toBe(false); seen.add(s); return s; };
  fresh();
  const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3(1, 0, 0)]), new THREE.LineBasicMaterial());
  root.add(line);
  fresh();
  line.position.y = 1;
  fresh();
  line.geometry.getAttribute('position').setX(1, 2);
  line.geometry.getAttribute('position').needsUpdate = true;
  fresh();
  (line.material as THREE.LineBasicMaterial).color.set(0xff0000);
  fresh();
  const points = new THREE.Points(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3()]));
  root.add(points, new THREE.Sprite());
  fresh();
  points.visible = false;
  fresh();
  // the same look again: the same signature
  points.visible = true;
  root.updateMatrixWorld();
  expect(seen.has(appearanceSignature(root))).toBe(true);
});
