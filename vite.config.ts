import { defineConfig, type Plugin } from 'vite';
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';

// three's Draco decoder (wasm and its wrapper), served at ./draco/ next to the page:
// from node_modules in dev, copied into the build, so no vendored copy is committed.
const DRACO_DIR = resolve(import.meta.dirname, 'node_modules/three/examples/jsm/libs/draco/gltf');
const DRACO_FILES = ['draco_decoder.wasm', 'draco_wasm_wrapper.js'];

function dracoDecoder(): Plugin {
  return {
    name: 'draco-decoder',
    configureServer(server) {
      server.middlewares.use((req, res, next) => {
        const file = DRACO_FILES.find((f) => req.url?.split('?')[0].endsWith(`/draco/${f}`));
        if (!file) return next();
        res.setHeader('Content-Type', file.endsWith('.wasm') ? 'application/wasm' : 'text/javascript');
        res.end(readFileSync(resolve(DRACO_DIR, file)));
      });
    },
    generateBundle() {
      for (const f of DRACO_FILES) this.emitFile({ type: 'asset', fileName: `draco/${f}`, source: readFileSync(resolve(DRACO_DIR, f)) });
    },
  };
}

// Relative base: the built site works from any static host and sub-path.
// Two pages: the demo (index.html) and the benchmark's peers (peers.html, src/peers/).
export default defineConfig({
  base: './',
  plugins: [dracoDecoder()],
  build: {
    outDir: 'dist', target: 'es2022', chunkSizeWarningLimit: 1500,
    rolldownOptions: { input: { main: resolve(import.meta.dirname, 'index.html'), peers: resolve(import.meta.dirname, 'peers.html') } },
  },
  optimizeDeps: { include: ['three', 'lil-gui', 'bunny'] },
  server: { port: 5173 },
  preview: { port: 4173 },
});
