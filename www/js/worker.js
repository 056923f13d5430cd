// Module worker: receives the compiled WebAssembly.Module from the main
// thread (compiled once there), instantiates it, then runs batches with
// Runner and posts them back with their Float64Array buffers transferred
// (the paper study's whole rows: their summaries). All the logic is in
// batch-loop.js, which is shared with the main-thread fallback and the
// single-file build's workers.
import * as bindings from '../pkg/halfcar.js';
import { createBatchServer } from './batch-loop.js';

const server = createBatchServer(bindings, (msg, transfer) => self.postMessage(msg, transfer || []), {
  // An uncaught exception reaches the main thread as the Worker's `error` event.
  crash: (message) => setTimeout(() => { throw new Error(message); }, 0),
});

self.onmessage = (ev) => server.handle(ev.data);
