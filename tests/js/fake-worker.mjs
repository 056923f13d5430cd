// A Worker-like object for the tests of the pool and what runs on it: the
// real batch loop (www/js/batch-loop.js) over fake bindings, on the test's
// own thread. Messages go both ways after random delays, in the order they
// were sent (a worker's message channel is FIFO); a message waits while a
// study row runs, as in a worker.

import { createBatchServer } from '../../www/js/batch-loop.js';

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/**
 * Deliveries after random delays of up to `maxDelay` ms each, in the order
 * they were sent. Timers alone would reorder them: those set during one long
 * synchronous task (a study row on this shared thread) all start at the event
 * loop's cached time, so their random delays, not their order, would decide
 * which fires first.
 */
export function fifo(maxDelay) {
  const queue = [];
  return (deliver) => {
    const item = { deliver, ready: false };
    queue.push(item);
    setTimeout(() => {
      item.ready = true;
      while (queue.length && queue[0].ready) queue.shift().deliver();
    }, Math.random() * maxDelay);
  };
}

/**
 * @param bindings     fake bindings (Runner, SobolRunner, Accumulator, … as the test needs)
 * @param o.crashOn    (msg) => true to die on that message instead (an `error` event, no reply)
 * @param o.maxDelay   largest delay of a message, ms
 * @param o.yields     a study row gives the thread back between its batches (these fake
 *                     workers share the test's thread, where real ones run beside it)
 */
export function fakeWorker(bindings, { crashOn = () => false, maxDelay = 3, yields = false } = {}) {
  let dead = false;
  let queue = Promise.resolve();
  const receive = fifo(maxDelay);
  const reply = fifo(maxDelay);
  const w = {
    onmessage: null,
    onerror: null,
    postMessage(msg) {
      receive(() => {
        queue = queue.then(() => {
          if (dead) return undefined;
          if (crashOn(msg)) {
            dead = true;
            if (w.onerror) w.onerror({ message: `crash on batch ${msg.index}` });
            return undefined;
          }
          return server.handle(msg);
        });
      });
    },
    terminate() { dead = true; },
  };
  const hooks = yields ? { pause: () => sleep(0).then(() => dead) } : {};
  const server = createBatchServer(bindings, (data) => reply(() => !dead && w.onmessage && w.onmessage({ data })), hooks);
  return w;
}
