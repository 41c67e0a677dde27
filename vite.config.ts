import { defineConfig } from 'vite';

// Relative base: the built site works from any static host and sub-path.
export default defineConfig({
  base: './',
  build: { outDir: 'dist', target: 'es2022', chunkSizeWarningLimit: 1500 },
  optimizeDeps: { include: ['three', 'lil-gui', 'bunny'] },
  server: { port: 5173 },
  preview: { port: 4173 },
});
