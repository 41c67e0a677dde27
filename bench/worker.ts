// A worker process of the benchmark (forked by bench/pool.ts): runs RefJob and
// DepthJob bands. Run through tsx (the fork inherits its loader flags).
import type { DepthResult, Job, RefResult } from './jobs';
import { runRef } from './trace';
import { runDepth } from './depth';

function run(job: Job): RefResult | DepthResult {
  return job.kind === 'ref' ? runRef(job) : runDepth(job);
}

if (process.send) {
  process.on('message', (msg: { id: number; job: Job }) => {
    try {
      process.send!({ id: msg.id, result: run(msg.job) });
    } catch (e) {
      process.send!({ id: msg.id, error: String((e as Error).stack ?? e) });
    }
  });
  process.on('disconnect', () => process.exit(0));
}
