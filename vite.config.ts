import { defineConfig } from 'vite';
import { resolve } from 'node:path';

// Relative base: the built site works from any static host and sub-path.
// Two pages: the demo (index.html) and the benchmark's peers (peers.html, src/peers/).
export default defineConfig({
  base: './',
  build: {
    outDir: 'dist', target: 'es2022', chunkSizeWarningLimit: 1500,
    rolldownOptions: { input: { main: resolve(import.meta.dirname, 'index.html'), peers: resolve(import.meta.dirname, 'peers.html') } },
  },
  optimizeDeps: { include: ['three', 'lil-gui', 'bunny'] },
  server: { port: 5173 },
  preview: { port: 4173 },
});
