// A speed sweep's scheduling: the run repeated at each speed, as one pool
// job (kind 'sweep', batch-loop.js), each speed's batches merged in its own
// Accumulator and summarised as soon as it is complete, in speed order. No
// DOM: the pool and the bindings are arguments (tests/js/sweep-scheduler.test.mjs
// runs it over fake ones).
//
// One job rather than one pool run per speed: a run per speed ends with its
// last batches on some workers while the others wait (for the main thread's
// summary, then the next speed's start), where as one job the next speed's
// batches fill that tail. Measured on the page (2 workers, 2 cores shared
// with other work at load ≈ 5, four alternating repeats each): 8 speeds ×
// 3000 samples 8.5–9.1 s as one job, 8.2–9.2 s speed by speed; 10 × 2000
// 8.2–9.4 s and 8.0–9.8 s; 20 × 1000 9.2–10.0 s and 8.1–10.2 s: no
// difference beyond the noise on that machine, the results bit-identical.
// It is kept for the tail it removes where the cores are free (3 batches on
// 2 workers: 2 rounds a speed instead of 1.5).

import { sweepUnit, mergeBatch } from './batch-loop.js';

/**
 * Run `configs` (one complete config per speed, in speed order; they differ
 * only in road.speed, so every row has the same number of batches) and
 * resolve to their summaries (Accumulator.summary(), = `halfcar run`'s JSON),
 * in the same order. Only the rows with batches in flight have an
 * Accumulator at a time: each is freed once its summary is taken.
 * @param configs    [config], normalised
 * @param o.pool     the worker pool (createPool)
 * @param o.bindings the wasm bindings (Accumulator)
 * @param o.workers  the worker count (workerCount)
 * @param o.onMerged (samples merged over all speeds) => void
 * @param o.onSpeed  (i, summary) => void, once per speed, in speed order, as
 *                   soon as speed i and those before it are complete; if it
 *                   throws, the sweep is cancelled and rejects with its error
 * @returns {Promise<object[]>}  rejects with CancelledError when cancelled
 */
export async function accumulateSweep(configs, { pool, bindings, workers, onMerged, onSpeed = () => {} }) {
  if (!(Number.isInteger(workers) && workers >= 1)) throw new TypeError(`accumulateSweep: workers must be a worker count, not ${workers}`);
  if (!configs.length) return [];
  const accs = new Map(); // row -> its Accumulator, while it is being merged
  const summaries = configs.map(() => null);
  let perRow;
  {
    // The batch count is the core's (samples / batch size, rounded up).
    const first = new bindings.Accumulator(configs[0]);
    perRow = first.nBatches;
    accs.set(0, first);
  }
  const starts = configs.map((_, k) => k * perRow);
  const job = { rows: configs, starts };
  let merged = 0;
  let next = 0; // the next speed to hand to onSpeed
  let failed = null;
  const emitReady = () => {
    while (!failed && next < configs.length && summaries[next]) {
      const i = next;
      next += 1;
      try {
        onSpeed(i, summaries[i]);
      } catch (e) {
        failed = e;
        pool.cancel('a speed of the sweep could not be shown');
      }
    }
  };
  const accOf = (row) => {
    let acc = accs.get(row);
    if (!acc) {
      acc = new bindings.Accumulator(configs[row]);
      if (acc.nBatches !== perRow) {
        acc.free();
        throw new Error(`internal: speed ${row + 1} of the sweep has ${acc.nBatches} batches, the first ${perRow}`);
      }
      accs.set(row, acc);
    }
    return acc;
  };
  try {
    await pool.run(job, {
      nBatches: perRow * configs.length,
      size: workers,
      kind: 'sweep',
      onBatch: (b) => {
        const { row, batch } = sweepUnit(job, b.index);
        const acc = accOf(row);
        mergeBatch(acc, batch, b);
        merged += b.count;
        if (acc.isComplete) {
          summaries[row] = acc.summary();
          accs.delete(row);
          acc.free();
          if (row === next) queueMicrotask(emitReady);
        }
        if (onMerged) onMerged(merged);
      },
    });
    emitReady();
  } catch (e) {
    throw failed || e;
  } finally {
    for (const a of accs.values()) a.free();
    accs.clear();
  }
  if (failed) throw failed;
  return summaries;
}
