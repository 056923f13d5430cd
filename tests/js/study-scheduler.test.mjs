// The paper study's scheduler (www/js/study-scheduler.js) without a browser:
// the real pool over fake workers that run the real batch loop on fake
// bindings, and a scripted pool for a fixed order of arrival. Checks that
// every row reaches onRow once, in row order, with its own summary; that the
// last rows, handed out batch by batch, merge in batch order on the main
// thread; and what a failure, a throwing onRow and a cancel do.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { accumulateStudy } from '../../www/js/study-scheduler.js';
import { createPool, CancelledError } from '../../www/js/pool.js';
import { studyUnit } from '../../www/js/batch-loop.js';
import { fakeWorker, sleep } from './fake-worker.mjs';

const PER_BATCH = 10; // samples of every fake batch

/**
 * Bindings whose batch `i` of a row is the values [row tag, i]. A worker's
 * Accumulator computes whole rows; the main thread's merges the batches it
 * is given in batch order, whatever their order of arrival (as the core's
 * does), and refuses a batch of another row or one it already has.
 */
function fakeBindings() {
  const b = {
    live: 0, // Accumulators not freed
    added: [], // [row tag, batch] in the order addBatch got them
    computed: 0, // batches computed (Runner.runBatch, Accumulator.computeBatch)
    initSync() {},
    version: () => 'fake',
    Runner: class {
      constructor(config) { this.config = config; }
      runBatch(batch) {
        b.computed += 1;
        if (batch === this.config.failAt) throw new Error(`sample ${batch * PER_BATCH} (eigen): not finite`);
        return { index: batch, count: PER_BATCH, values: new Float64Array([this.config.tag, batch]), redraws: new Float64Array(12), quadratureFallbacks: 0, modalCoupled: 0, free() {} };
      }
      free() {}
    },
    Accumulator: class {
      constructor(config) {
        this.config = config;
        this.next = 0;
        this.pending = new Map();
        this.order = [];
        this.samples = 0;
        b.live += 1;
      }
      get nBatches() { return this.config.batches; }
      get mergedSamples() { return this.samples; }
      get isComplete() { return this.next === this.config.batches; }
      computeBatch(batch) {
        b.computed += 1;
        if (batch === this.config.failAt) throw new Error(`sample ${batch * PER_BATCH} (eigen): not finite`);
        const until = Date.now() + (this.config.ms || 0);
        while (Date.now() < until) { /* busy, as the wasm is */ }
        this.merge(batch, PER_BATCH);
      }
      addBatch(batch, count, values) {
        if (values[0] !== this.config.tag || values[1] !== batch) {
          throw new Error(`row ${this.config.tag} was given batch ${values[1]} of row ${values[0]} as its batch ${batch}`);
        }
        b.added.push([this.config.tag, batch]);
        this.merge(batch, count);
      }
      merge(batch, count) {
        if (batch < this.next || this.pending.has(batch)) throw new Error(`batch ${batch} of row ${this.config.tag} added twice`);
        this.pending.set(batch, count);
        while (this.pending.has(this.next)) {
          this.samples += this.pending.get(this.next);
          this.pending.delete(this.next);
          this.order.push(this.next);
          this.next += 1;
        }
      }
      studyRow(varied) {
        return { comparison: { varied }, summary: { tag: this.config.tag, samples: this.samples, merged: [...this.order] } };
      }
      free() { b.live -= 1; }
    },
  };
  return b;
}

/** A pool over fake workers and the bindings those use. */
function fakePool() {
  const inWorkers = fakeBindings();
  const pool = createPool({ module: {}, createWorker: () => fakeWorker(inWorkers, { yields: true }), createFallback: () => assert.fail('no fallback') });
  return { pool, inWorkers };
}

/** Rows tagged 100, 101, …, with `batches[i]` batches of `ms` each. */
function studyRows(batches, { ms = 0, failAt = {} } = {}) {
  return batches.map((n, i) => ({ varied: `row${i}`, config: { tag: 100 + i, batches: n, ms, failAt: failAt[i] } }));
}

/** The summary a row must arrive with: its own tag, all its samples, its batches merged in order. */
function expected(row) {
  const n = row.config.batches;
  return { tag: row.config.tag, samples: n * PER_BATCH, merged: Array.from({ length: n }, (_, k) => k) };
}

/** Run the study; resolves to what onRow and onMerged saw. */
async function study(rows, { pool, bindings, workers, onRow = () => {} }) {
  const seen = [];
  const merged = [];
  await accumulateStudy(rows, {
    pool,
    bindings,
    workers,
    onMerged: (n) => merged.push(n),
    onRow: (i, r) => {
      seen.push({ i, ...r });
      onRow(i, r);
    },
  });
  return { seen, merged };
}

const BATCHES = [6, 2, 9, 1, 5, 8, 3];

test('every row reaches onRow once, in row order, with its own summary, for 1, 2 and 4 workers', async () => {
  const rows = studyRows(BATCHES, { ms: 1 });
  const total = BATCHES.reduce((a, b) => a + b, 0) * PER_BATCH;
  for (const workers of [1, 2, 4]) {
    const { pool, inWorkers } = fakePool();
    const main = fakeBindings();
    const { seen, merged } = await study(rows, { pool, bindings: main, workers });
    assert.deepEqual(seen.map((r) => r.i), rows.map((_, i) => i), `${workers} worker(s): each row once, in order`);
    for (const r of seen) {
      assert.deepEqual(r.comparison, { varied: rows[r.i].varied }, `${workers} worker(s), row ${r.i}`);
      assert.deepEqual(r.summary, expected(rows[r.i]), `${workers} worker(s), row ${r.i}`);
    }
    // The last `workers − 1` rows are merged here, batch by batch; the others come whole from the workers.
    const byBatch = new Set(main.added.map(([tag]) => tag));
    assert.deepEqual([...byBatch].sort(), rows.slice(rows.length - (workers - 1)).map((r) => r.config.tag), `${workers} worker(s): rows merged here`);
    assert.equal(main.added.length, rows.slice(rows.length - (workers - 1)).reduce((n, r) => n + r.config.batches, 0));
    assert.equal(pool.info.size, workers);
    assert.ok(merged.every((n, k) => k === 0 || n >= merged[k - 1]), 'samples done never go back');
    assert.equal(merged.at(-1), total);
    assert.equal(main.live, 0, 'the main thread\'s accumulators freed');
    assert.equal(inWorkers.live, 0, 'the workers\' accumulators freed');
    pool.terminate();
  }
});

test('the rows handed out batch by batch merge in batch order whatever the order they arrive in', async () => {
  // A scripted pool: every unit arrives in reverse order (the tail's last batch first, row 0 last).
  const rows = studyRows([3, 2, 4, 5]);
  const runs = [];
  const pool = {
    cancel: () => assert.fail('nothing to cancel'),
    run(config, { nBatches, size, kind, onBatch }) {
      runs.push({ config, nBatches, size, kind });
      const units = Array.from({ length: nBatches }, (_, u) => u).reverse();
      return new Promise((resolve, reject) => {
        const step = () => {
          const u = units.shift();
          if (u === undefined) return resolve({ batches: nBatches });
          const { row, batch } = studyUnit(config, u);
          const tag = config.rows[row].tag;
          const msg = batch === undefined
            ? { index: u, count: config.rows[row].batches * PER_BATCH, row: { comparison: { varied: config.varied[row] }, summary: expected(rows[row]) } }
            : { index: u, count: PER_BATCH, values: new Float64Array([tag, batch]), redraws: new Float64Array(12), quadratureFallbacks: 0, modalCoupled: 0 };
          try {
            onBatch(msg);
          } catch (e) {
            return reject(e);
          }
          setTimeout(step, 0);
          return undefined;
        };
        setTimeout(step, 0);
      });
    },
  };
  const main = fakeBindings();
  const { seen } = await study(rows, { pool, bindings: main, workers: 3 });
  assert.deepEqual(runs.map(({ nBatches, size, kind }) => ({ nBatches, size, kind })), [{ nBatches: 2 + 4 + 5, size: 3, kind: 'study' }]);
  assert.equal(runs[0].config.head, 2, 'rows 2 and 3 handed out by batch');
  assert.deepEqual(main.added, [[103, 4], [103, 3], [103, 2], [103, 1], [103, 0], [102, 3], [102, 2], [102, 1], [102, 0]], 'the batches arrived last first');
  assert.deepEqual(seen.map((r) => r.i), [0, 1, 2, 3]);
  for (const r of seen) assert.deepEqual(r.summary, expected(rows[r.i]), `row ${r.i}`);
  assert.equal(main.live, 0);
});

test('a row that fails fails the study with the core\'s message; so does a batch of a row merged here', async () => {
  for (const [what, failAt, message] of [['a whole row', { 1: 1 }, /: sample 10 \(eigen\): not finite$/], ['a row handed out by batch', { 6: 2 }, /: sample 20 \(eigen\): not finite$/]]) {
    const { pool } = fakePool();
    const main = fakeBindings();
    const rows = studyRows(BATCHES, { ms: 1, failAt });
    const shown = [];
    await assert.rejects(study(rows, { pool, bindings: main, workers: 4, onRow: (i) => shown.push(i) }), message, what);
    assert.ok(!shown.includes(Number(Object.keys(failAt)[0])), `${what}: the failed row is not shown`);
    assert.equal(pool.running, false);
    assert.equal(main.live, 0, `${what}: the main thread's accumulators freed`);
    // The pool runs the next study.
    const again = await study(studyRows([2, 3]), { pool, bindings: main, workers: 2 });
    assert.deepEqual(again.seen.map((r) => r.i), [0, 1]);
    assert.equal(main.live, 0);
    pool.terminate();
  }
});

test('onRow throwing cancels the study, which rejects with that error; no row after it', async () => {
  const { pool, inWorkers } = fakePool();
  const main = fakeBindings();
  const boom = new Error('cannot render row 2');
  // Rows 0–2 are quick, the others take a while: the error comes long before the end.
  const rows = studyRows([1, 1, 1, 30, 30, 30, 30], { ms: 2 });
  const all = rows.reduce((n, r) => n + r.config.batches, 0);
  const shown = [];
  await assert.rejects(
    study(rows, { pool, bindings: main, workers: 4, onRow: (i) => { shown.push(i); if (i === 2) throw boom; } }),
    (e) => e === boom,
  );
  assert.deepEqual(shown, [0, 1, 2]);
  assert.equal(pool.running, false, 'the pool run was cancelled');
  assert.equal(main.live, 0, 'the main thread\'s accumulators freed');
  await sleep(50);
  assert.deepEqual(shown, [0, 1, 2], 'nothing shown after the error');
  assert.ok(inWorkers.computed < all / 2, `the rest of the study was not computed: ${inWorkers.computed} of ${all} batches`);
  pool.terminate();
});

test('cancel: the study rejects with the pool\'s CancelledError and frees its accumulators', async () => {
  const { pool } = fakePool();
  const main = fakeBindings();
  const rows = studyRows([40, 40, 40, 40, 40, 40], { ms: 2 });
  const shown = [];
  const p = study(rows, { pool, bindings: main, workers: 4, onRow: (i) => shown.push(i) });
  await sleep(40);
  assert.equal(main.live, 3, 'accumulators of the 3 rows merged here');
  pool.cancel('by the test');
  await assert.rejects(p, (e) => e instanceof CancelledError && e.cancelled === true && e.message === 'by the test');
  assert.equal(main.live, 0, 'freed');
  const before = shown.length;
  await sleep(50);
  assert.equal(shown.length, before, 'no row shown after the cancel');
  assert.ok(before < rows.length);
  pool.terminate();
});

test('the worker count is an argument', async () => {
  const { pool } = fakePool();
  await assert.rejects(study(studyRows([1]), { pool, bindings: fakeBindings() }), /workers must be a worker count/);
  pool.terminate();
});
