// A few forked worker processes (bench/worker.ts) taking jobs from one queue.
import { fork, type ChildProcess } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import type { Job, JobResult } from './jobs';

interface Pending { id: number; job: Job; resolve: (r: unknown) => void; reject: (e: Error) => void }

export class Pool {
  private readonly workers: ChildProcess[] = [];
  private readonly idle: ChildProcess[] = [];
  private readonly queue: Pending[] = [];
  private readonly running = new Map<ChildProcess, Pending>();
  private nextId = 1;
  private closed = false;

  constructor(size: number) {
    const file = fileURLToPath(new URL('./worker.ts', import.meta.url));
    for (let i = 0; i < size; i++) {
      // the tsx loader flags of this process come along in execArgv
      const w = fork(file, [], { execArgv: process.execArgv, serialization: 'advanced', stdio: ['ignore', 'inherit', 'inherit', 'ipc'] });
      w.on('message', (m: { id: number; result?: unknown; error?: string }) => {
        const p = this.running.get(w);
        this.running.delete(w);
        if (p && p.id === m.id) {
          if (m.error) p.reject(new Error(m.error)); else p.resolve(m.result);
        }
        this.idle.push(w);
        this.pump();
      });
      w.on('exit', (code) => {
        const p = this.running.get(w);
        this.running.delete(w);
        if (p) p.reject(new Error(`worker exited with code ${code}`));
        if (!this.closed) for (const q of this.queue.splice(0)) q.reject(new Error('worker pool lost a worker'));
      });
      this.workers.push(w);
      this.idle.push(w);
    }
  }

  get size(): number { return this.workers.length; }

  run<J extends Job>(job: J): Promise<JobResult<J>> {
    return new Promise((resolve, reject) => {
      this.queue.push({ id: this.nextId++, job, resolve: resolve as (r: unknown) => void, reject });
      this.pump();
    });
  }

  private pump(): void {
    while (this.idle.length && this.queue.length) {
      const w = this.idle.pop()!, p = this.queue.shift()!;
      this.running.set(w, p);
      w.send({ id: p.id, job: p.job });
    }
  }

  close(): void {
    this.closed = true;
    for (const w of this.workers) if (w.exitCode === null) w.kill();
  }
}
