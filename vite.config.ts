import { defineConfig, type Plugin } from 'vite';
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';

// three's Draco decoder (wasm and its wrapper) and Basis Universal transcoder (for KTX2
// textures), served at ./draco/ and ./basis/ next to the page: from node_modules in dev,
// copied into the build, so no vendored copy is committed.
const LIBS = resolve(import.meta.dirname, 'node_modules/three/examples/jsm/libs');
const DECODERS: { dir: string; from: string; files: string[] }[] = [
  { dir: 'draco', from: resolve(LIBS, 'draco/gltf'), files: ['draco_decoder.wasm', 'draco_wasm_wrapper.js'] },
  { dir: 'basis', from: resolve(LIBS, 'basis'), files: ['basis_transcoder.wasm', 'basis_transcoder.js'] },
];

function decoders(): Plugin {
  return {
    name: 'decoders',
    configureServer(server) {
      server.middlewares.use((req, res, next) => {
        const path = req.url?.split('?')[0] ?? '';
        for (const { dir, from, files } of DECODERS) {
          const file = files.find((f) => path.endsWith(`/${dir}/${f}`));
          if (!file) continue;
          res.setHeader('Content-Type', file.endsWith('.wasm') ? 'application/wasm' : 'text/javascript');
          res.end(readFileSync(resolve(from, file)));
          return;
        }
        next();
      });
    },
    generateBundle() {
      for (const { dir, from, files } of DECODERS) {
        for (const f of files) this.emitFile({ type: 'asset', fileName: `${dir}/${f}`, source: readFileSync(resolve(from, f)) });
      }
    },
  };
}

// Relative base: the built site works from any static host and sub-path.
// Two pages: the demo (index.html) and the benchmark's peers (peers.html, src/peers/).
export default defineConfig({
  base: './',
  plugins: [decoders()],
  build: {
    outDir: 'dist', target: 'es2022', chunkSizeWarningLimit: 1500,
    rolldownOptions: { input: { main: resolve(import.meta.dirname, 'index.html'), peers: resolve(import.meta.dirname, 'peers.html') } },
  },
  // the reference's tracers are module workers (src/referenceWorker.ts)
  worker: { format: 'es' },
  // three-mesh-bvh/worker too, so the first visit in dev does not reload when it is found
  optimizeDeps: { include: ['three', 'lil-gui', 'bunny', 'three-mesh-bvh', 'three-mesh-bvh/worker'] },
  server: { port: 5173 },
  preview: { port: 4173 },
});
