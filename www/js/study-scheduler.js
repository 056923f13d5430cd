// The paper study's scheduling: its 14 rows as one pool run (kind 'study',
// batch-loop.js), the rows delivered in order. No DOM: the pool and the
// bindings are arguments (tests/js/study-scheduler.test.mjs runs it over fake
// ones).

import { studyUnit, mergeBatch } from './batch-loop.js';

/**
 * Each worker runs and summarises whole rows, so the main thread receives
 * one small summary per row; the last `workers − 1` rows are handed out batch
 * by batch and merged here, so that the workers end together. Calls
 * `onRow(i, {comparison, summary})` once per row, in row order, as soon as
 * row i and all rows before it are done.
 * @param rows        [{varied, config}] (paperStudyRows)
 * @param o.pool      the worker pool (createPool)
 * @param o.bindings  the wasm bindings (Accumulator)
 * @param o.workers   the worker count (workerCount)
 * @param o.onMerged  (samples done over all rows) => void
 * @param o.onRow     (i, {comparison, summary}) => void; if it throws, the study is cancelled and rejects with its error
 * @returns {Promise<void>}  rejects with CancelledError when cancelled, or with onRow's error
 */
export async function accumulateStudy(rows, { pool, bindings, workers, onMerged, onRow }) {
  if (!(Number.isInteger(workers) && workers >= 1)) throw new TypeError(`accumulateStudy: workers must be a worker count, not ${workers}`);
  const size = workers;
  const head = rows.length - Math.min(size - 1, rows.length - 1);
  const done = rows.map(() => null); // {comparison, summary} of each finished row
  const partial = rows.map(() => 0); // samples of each row done so far
  const accs = new Map(); // row -> Accumulator of the rows merged here
  let next = 0;
  let failed = null;
  let closed = false;
  const report = () => {
    if (onMerged) onMerged(partial.reduce((a, b) => a + b, 0));
  };
  const emitReady = () => {
    while (!closed && !failed && next < rows.length && done[next]) {
      const i = next;
      next += 1;
      try {
        onRow(i, done[i]);
      } catch (e) {
        failed = e;
        pool.cancel('a study row could not be shown');
      }
    }
  };
  try {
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
        let row;
        if (b.row) {
          row = b.index;
          done[row] = b.row;
          partial[row] = b.count;
        } else {
          const u = studyUnit(config, b.index);
          row = u.row;
          const acc = accs.get(row);
          mergeBatch(acc, u.batch, b);
          partial[row] += b.count;
          if (acc.isComplete) done[row] = acc.studyRow(rows[row].varied);
        }
        report();
        // After the pool has handed out the next unit (it does so when this
        // message handler returns).
        if (done[row] && row === next) queueMicrotask(emitReady);
      },
    });
    emitReady();
  } catch (e) {
    throw failed || e;
  } finally {
    closed = true;
    for (const a of accs.values()) a.free();
  }
  if (failed) throw failed;
}
