// A tracer of the ray-traced reference (src/tracer.ts), in a worker of the page's
// (ReferenceRunner): its part of each view's sweep order, off the page's thread.
import { serveTracer, type TracerPort } from './tracer';

serveTracer(self as unknown as TracerPort);
