// One job scheduler for the paper study and the speed sweep: a list of rows
// (a study's 14 configs, a sweep's one config per speed) computed as ONE
// pool job (batch-loop.js, kind 'study' or 'sweep'), each row delivered as
// soon as it and every row before it are complete, in row order. No DOM: the
// pool and the bindings are arguments (tests/js/job-scheduler.test.mjs runs
// both uses over fake ones).
//
// What the two share is here once (runInRowOrder): the worker count's check,
// the delivery in row order, a throwing callback cancelling the job (which
// then rejects with that callback's error), and the main thread's
// Accumulators freed however the job ends. What differs is how a pool
// message becomes part of a row:
// - the study: each worker runs and summarises whole rows, so the main
//   thread receives one small summary per row; the last `workers − 1` rows
//   are handed out batch by batch and merged here, so that the workers end
//   together;
// - the sweep: every speed has the same number of batches, all handed out
//   batch by batch and merged here, each speed's Accumulator summarised and
//   freed once complete. One job rather than a pool run per speed: a run
//   per speed ends with its last batches on some workers while the others
//   wait, where as one job the next speed's batches fill that tail.
//   Measured on the page (2 workers, 2 cores shared with other work at
//   load ≈ 5, four alternating repeats each): 8 speeds × 3000 samples
//   8.5–9.1 s as one job, 8.2–9.2 s speed by speed; 10 × 2000 8.2–9.4 s and
//   8.0–9.8 s; 20 × 1000 9.2–10.0 s and 8.1–10.2 s: no difference beyond the
//   noise on that machine, the results bit-identical. It is kept for the
//   tail it removes where the cores are free (3 batches on 2 workers: 2
//   rounds a speed instead of 1.5).

import { studyUnit, sweepUnit, mergeBatch } from './batch-loop.js';

function checkWorkers(name, workers) {
  if (!(Number.isInteger(workers) && workers >= 1)) throw new TypeError(`${name}: workers must be a worker count, not ${workers}`);
}

/**
 * The shared part of both jobs. `run(complete)` starts the pool job and
 * resolves when it is done; it calls `complete(row, value)` once a row is
 * complete. `onRow(i, value)` is called once per row, in row order, as soon
 * as row i and all rows before it are complete; if it throws, the job is
 * cancelled (`pool.cancel(why)`) and the promise rejects with its error.
 * The Accumulators left in `accs` are freed at the end, however it ends.
 * @returns {Promise<Array>} the rows' values, in row order
 */
async function runInRowOrder({ count, pool, why, onRow, accs, run }) {
  const done = new Array(count).fill(null);
  let next = 0; // the next row to hand to onRow
  let failed = null;
  let closed = false;
  const emitReady = () => {
    while (!closed && !failed && next < count && done[next]) {
      const i = next;
      next += 1;
      try {
        onRow(i, done[i]);
      } catch (e) {
        failed = e;
        pool.cancel(why);
      }
    }
  };
  const complete = (row, value) => {
    done[row] = value;
    // After the pool has handed out the next unit (it does so when its message handler returns).
    if (row === next) queueMicrotask(emitReady);
  };
  try {
    await run(complete);
    emitReady();
  } catch (e) {
    throw failed || e;
  } finally {
    closed = true;
    for (const a of accs.values()) a.free();
    accs.clear();
  }
  if (failed) throw failed;
  return done;
}

/**
 * The paper study: its rows as one pool run (kind 'study'). Calls
 * `onRow(i, {comparison, summary})` once per row, in row order.
 * @param rows        [{varied, config}] (paperStudyRows)
 * @param o.pool      the worker pool (createPool)
 * @param o.bindings  the wasm bindings (Accumulator)
 * @param o.workers   the worker count (workerCount)
 * @param o.onMerged  (samples done over all rows) => void
 * @param o.onRow     (i, {comparison, summary}) => void; if it throws, the study is cancelled and rejects with its error
 * @returns {Promise<void>}  rejects with CancelledError when cancelled, or with onRow's error
 */
export async function accumulateStudy(rows, { pool, bindings, workers, onMerged, onRow }) {
  checkWorkers('accumulateStudy', workers);
  const size = workers;
  const head = rows.length - Math.min(size - 1, rows.length - 1);
  const partial = rows.map(() => 0); // samples of each row done so far
  const accs = new Map(); // row -> Accumulator of the rows merged here
  const report = () => {
    if (onMerged) onMerged(partial.reduce((a, b) => a + b, 0));
  };
  await runInRowOrder({
    count: rows.length,
    pool,
    why: 'a study row could not be shown',
    onRow,
    accs,
    run: async (complete) => {
      const tailStarts = [];
      let units = head;
      for (let r = head; r < rows.length; r += 1) {
        // paperStudyRows gives complete configs (the Accumulator validates it).
        const acc = new bindings.Accumulator(rows[r].config);
        accs.set(r, acc);
        tailStarts.push(units - head);
        units += acc.nBatches;
      }
      const config = { rows: rows.map((r) => r.config), varied: rows.map((r) => r.varied), head, tailStarts };
      await pool.run(config, {
        nBatches: units,
        size,
        kind: 'study',
        // One unit per worker at a time: the rows end together, and a
        // cancelled study restarts the workers busy with a row (longTasks).
        depth: 1,
        longTasks: true,
        onProgress: (m) => {
          partial[m.index] = m.samples;
          report();
        },
        onBatch: (b) => {
          if (b.row) {
            partial[b.index] = b.count;
            report();
            complete(b.index, b.row);
            return;
          }
          const { row, batch } = studyUnit(config, b.index);
          const acc = accs.get(row);
          mergeBatch(acc, batch, b);
          partial[row] += b.count;
          report();
          if (acc.isComplete) complete(row, acc.studyRow(rows[row].varied));
        },
      });
    },
  });
}

/**
 * A speed sweep: `configs` (one complete config per speed, in speed order;
 * they differ only in road.speed, so every row has the same number of
 * batches) as one pool job (kind 'sweep'), resolving to their summaries
 * (Accumulator.summary(), = `halfcar run`'s JSON) in the same order. Only the
 * speeds with batches in flight have an Accumulator at a time: each is freed
 * once its summary is taken.
 * @param configs    [config], normalised
 * @param o.pool     the worker pool (createPool)
 * @param o.bindings the wasm bindings (Accumulator)
 * @param o.workers  the worker count (workerCount)
 * @param o.onMerged (samples merged over all speeds) => void
 * @param o.onSpeed  (i, summary) => void, once per speed, in speed order; if
 *                   it throws, the sweep is cancelled and rejects with its error
 * @returns {Promise<object[]>}  rejects with CancelledError when cancelled
 */
export async function accumulateSweep(configs, { pool, bindings, workers, onMerged, onSpeed = () => {} }) {
  checkWorkers('accumulateSweep', workers);
  if (!configs.length) return [];
  const accs = new Map(); // row -> its Accumulator, while it is being merged
  // The batch count is the core's (samples / batch size, rounded up).
  const first = new bindings.Accumulator(configs[0]);
  const perRow = first.nBatches;
  accs.set(0, first);
  const job = { rows: configs, starts: configs.map((_, k) => k * perRow) };
  let merged = 0;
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
  return runInRowOrder({
    count: configs.length,
    pool,
    why: 'a speed of the sweep could not be shown',
    onRow: onSpeed,
    accs,
    run: (complete) => pool.run(job, {
      nBatches: perRow * configs.length,
      size: workers,
      kind: 'sweep',
      onBatch: (b) => {
        const { row, batch } = sweepUnit(job, b.index);
        const acc = accOf(row);
        mergeBatch(acc, batch, b);
        merged += b.count;
        if (acc.isComplete) {
          const summary = acc.summary();
          accs.delete(row);
          acc.free();
          complete(row, summary);
        }
        if (onMerged) onMerged(merged);
      },
    }),
  });
}
