// The one job scheduler (www/js/job-scheduler.js) of the paper study and the
// speed sweep, without a browser: the real pool over fake workers that run the
// real batch loop on fake bindings, and a scripted pool for a fixed order of
// arrival. For both uses: every row (a study's row, a sweep's speed) reaches
// its callback once, in row order, with its own batches merged in order; the
// study's last rows, handed out batch by batch, merge in batch order on the
// main thread; only the sweep's speeds in flight hold an accumulator; and
// what a failure, a throwing callback and a cancel do.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { accumulateStudy, accumulateSweep } from '../../www/js/job-scheduler.js';
import { createPool, CancelledError } from '../../www/js/pool.js';
import { studyUnit, sweepUnit } from '../../www/js/batch-loop.js';
import { fakeWorker, sleep } from './fake-worker.mjs';

const PER_BATCH = 10; // samples of every fake batch

test('one scheduler: study.js and sweep.js both take theirs from job-scheduler.js; the twins are gone', () => {
  const js = new URL('../../www/js/', import.meta.url);
  for (const f of ['study.js', 'sweep.js']) {
    const text = readFileSync(new URL(f, js), 'utf8');
    assert.match(text, /from '\.\/job-scheduler\.js'/, f);
    assert.doesNotMatch(text, /(study|sweep)-scheduler\.js'/, f);
  }
  assert.equal(existsSync(new URL('study-scheduler.js', js)), false);
  assert.equal(existsSync(new URL('sweep-scheduler.js', js)), false);
});

// ---- the paper study ----------------------------------------------------------------

/**
 * Bindings whose batch `i` of a row is the values [row tag, i]. A worker's
 * Accumulator computes whole rows; the main thread's merges the batches it
 * is given in batch order, whatever their order of arrival (as the core's
 * does), and refuses a batch of another row or one it already has.
 */
function studyBindings() {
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
function studyPool() {
  const inWorkers = studyBindings();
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

test('study: every row reaches onRow once, in row order, with its own summary, for 1, 2 and 4 workers', async () => {
  const rows = studyRows(BATCHES, { ms: 1 });
  const total = BATCHES.reduce((a, b) => a + b, 0) * PER_BATCH;
  for (const workers of [1, 2, 4]) {
    const { pool, inWorkers } = studyPool();
    const main = studyBindings();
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

test('study: the rows handed out batch by batch merge in batch order whatever the order they arrive in', async () => {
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
  const main = studyBindings();
  const { seen } = await study(rows, { pool, bindings: main, workers: 3 });
  assert.deepEqual(runs.map(({ nBatches, size, kind }) => ({ nBatches, size, kind })), [{ nBatches: 2 + 4 + 5, size: 3, kind: 'study' }]);
  assert.equal(runs[0].config.head, 2, 'rows 2 and 3 handed out by batch');
  assert.deepEqual(main.added, [[103, 4], [103, 3], [103, 2], [103, 1], [103, 0], [102, 3], [102, 2], [102, 1], [102, 0]], 'the batches arrived last first');
  assert.deepEqual(seen.map((r) => r.i), [0, 1, 2, 3]);
  for (const r of seen) assert.deepEqual(r.summary, expected(rows[r.i]), `row ${r.i}`);
  assert.equal(main.live, 0);
});

test('study: a row that fails fails the study with the core\'s message; so does a batch of a row merged here', async () => {
  for (const [what, failAt, message] of [['a whole row', { 1: 1 }, /: sample 10 \(eigen\): not finite$/], ['a row handed out by batch', { 6: 2 }, /: sample 20 \(eigen\): not finite$/]]) {
    const { pool } = studyPool();
    const main = studyBindings();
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

test('study: onRow throwing cancels the study, which rejects with that error; no row after it', async () => {
  const { pool, inWorkers } = studyPool();
  const main = studyBindings();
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

test('study: cancel: the study rejects with the pool\'s CancelledError and frees its accumulators', async () => {
  const { pool } = studyPool();
  const main = studyBindings();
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

test('study: the worker count is an argument', async () => {
  const { pool } = studyPool();
  await assert.rejects(study(studyRows([1]), { pool, bindings: studyBindings() }), /workers must be a worker count/);
  pool.terminate();
});

// ---- the speed sweep -----------------------------------------------------------------

/**
 * Bindings whose batch `i` of the run at speed v is the values [v, i]. The
 * Accumulator merges in batch order whatever the order of arrival (as the
 * core's does) and refuses a batch of another speed or one it already has.
 */
function sweepBindings() {
  const b = {
    live: 0, // Accumulators not freed
    liveMost: 0, // the most alive at once
    runners: 0, // Runners not freed
    runnersMost: 0,
    computed: 0,
    initSync() {},
    version: () => 'fake',
    Runner: class {
      constructor(config) {
        this.config = config;
        b.runners += 1;
        b.runnersMost = Math.max(b.runnersMost, b.runners);
      }
      runBatch(batch) {
        b.computed += 1;
        if (this.config.failAt && this.config.failAt[0] === this.config.road.speed && this.config.failAt[1] === batch) {
          throw new Error(`sample ${batch * PER_BATCH} (eigen): not finite`);
        }
        const until = Date.now() + (this.config.ms || 0);
        while (Date.now() < until) { /* busy, as the wasm is */ }
        return { index: batch, count: PER_BATCH, values: new Float64Array([this.config.road.speed, batch]), redraws: new Float64Array(12), quadratureFallbacks: 0, modalCoupled: 0, free() {} };
      }
      free() { b.runners -= 1; }
    },
    Accumulator: class {
      constructor(config) {
        this.config = config;
        this.next = 0;
        this.pending = new Set();
        this.order = [];
        b.live += 1;
        b.liveMost = Math.max(b.liveMost, b.live);
      }
      get nBatches() { return this.config.batches; }
      get isComplete() { return this.next === this.config.batches; }
      addBatch(batch, count, values) {
        if (values[0] !== this.config.road.speed || values[1] !== batch) {
          throw new Error(`speed ${this.config.road.speed} was given batch ${values[1]} of speed ${values[0]} as its batch ${batch}`);
        }
        if (batch < this.next || this.pending.has(batch)) throw new Error(`batch ${batch} added twice`);
        this.pending.add(batch);
        while (this.pending.has(this.next)) {
          this.pending.delete(this.next);
          this.order.push(this.next);
          this.next += 1;
        }
      }
      summary() { return { speed: this.config.road.speed, merged: [...this.order] }; }
      free() { b.live -= 1; }
    },
  };
  return b;
}

function sweepPool(workerBindings) {
  return createPool({ module: {}, createWorker: () => fakeWorker(workerBindings), createFallback: () => assert.fail('no fallback') });
}

/** Configs at speeds 10, 12, …, each with `batches` batches of `ms`. */
function speeds(n, batches, { ms = 0, failAt } = {}) {
  return Array.from({ length: n }, (_, i) => ({ road: { speed: 10 + 2 * i }, batches, ms, failAt }));
}

test('sweep: every speed reaches onSpeed once, in speed order, its batches merged in order, for 1, 2 and 4 workers', async () => {
  const configs = speeds(9, 5, { ms: 1 });
  for (const workers of [1, 2, 4]) {
    const inWorkers = sweepBindings();
    const pool = sweepPool(inWorkers);
    const main = sweepBindings();
    const seen = [];
    const merged = [];
    const out = await accumulateSweep(configs, {
      pool, bindings: main, workers, onMerged: (n) => merged.push(n), onSpeed: (i, s) => seen.push([i, s]),
    });
    assert.deepEqual(seen.map(([i]) => i), configs.map((_, i) => i), `${workers} worker(s): each speed once, in order`);
    const want = configs.map((c) => ({ speed: c.road.speed, merged: [0, 1, 2, 3, 4] }));
    assert.deepEqual(out, want, `${workers} worker(s): the summaries, in speed order`);
    assert.deepEqual(seen.map(([, s]) => s), want);
    assert.equal(merged.at(-1), 9 * 5 * PER_BATCH);
    assert.ok(merged.every((n, k) => k === 0 || n > merged[k - 1]), 'samples merged only grow');
    assert.equal(main.live, 0, 'every accumulator freed');
    // Units are handed out in order, so only the speeds in flight (depth 4 per worker) are open at once.
    assert.ok(main.liveMost <= Math.ceil((4 * workers) / 5) + 1, `${workers} worker(s): at most ${main.liveMost} accumulators at once`);
    assert.ok(inWorkers.runnersMost <= 3 * workers, `${workers} worker(s): a worker keeps at most 3 runners (${inWorkers.runnersMost})`);
    pool.terminate();
  }
});

test('sweep: the sweep\'s units: row after row, each its batches', () => {
  const job = { starts: [0, 3, 6] };
  assert.deepEqual([0, 2, 3, 5, 6, 8].map((u) => sweepUnit(job, u)),
    [{ row: 0, batch: 0 }, { row: 0, batch: 2 }, { row: 1, batch: 0 }, { row: 1, batch: 2 }, { row: 2, batch: 0 }, { row: 2, batch: 2 }]);
});

test('sweep: a failing batch fails the sweep with the core\'s message; the pool runs the next one', async () => {
  const inWorkers = sweepBindings();
  const pool = sweepPool(inWorkers);
  const main = sweepBindings();
  const shown = [];
  await assert.rejects(accumulateSweep(speeds(6, 4, { failAt: [14, 2] }), { pool, bindings: main, workers: 2, onSpeed: (i) => shown.push(i) }),
    /: sample 20 \(eigen\): not finite$/);
  assert.ok(!shown.includes(2), 'the failed speed is not shown');
  assert.equal(main.live, 0);
  const out = await accumulateSweep(speeds(2, 3), { pool, bindings: main, workers: 2 });
  assert.deepEqual(out.map((s) => s.speed), [10, 12]);
  pool.terminate();
});

test('sweep: onSpeed throwing cancels the sweep, which rejects with that error', async () => {
  const inWorkers = sweepBindings();
  const pool = sweepPool(inWorkers);
  const main = sweepBindings();
  const boom = new Error('cannot draw speed 1');
  const configs = speeds(30, 4, { ms: 2 });
  const shown = [];
  await assert.rejects(accumulateSweep(configs, { pool, bindings: main, workers: 2, onSpeed: (i) => { shown.push(i); if (i === 1) throw boom; } }), (e) => e === boom);
  assert.deepEqual(shown, [0, 1]);
  assert.equal(pool.running, false);
  assert.equal(main.live, 0);
  await sleep(50);
  assert.deepEqual(shown, [0, 1], 'nothing shown after the error');
  assert.ok(inWorkers.computed < 30 * 4 / 2, `the rest was not computed: ${inWorkers.computed} batches`);
  pool.terminate();
});

test('sweep: cancel: the sweep rejects with the pool\'s CancelledError and frees its accumulators', async () => {
  const inWorkers = sweepBindings();
  const pool = sweepPool(inWorkers);
  const main = sweepBindings();
  const p = accumulateSweep(speeds(40, 4, { ms: 2 }), { pool, bindings: main, workers: 2 });
  await sleep(40);
  pool.cancel('by the test');
  await assert.rejects(p, (e) => e instanceof CancelledError && e.message === 'by the test');
  assert.equal(main.live, 0);
  pool.terminate();
});

test('sweep: the worker count is an argument', async () => {
  const pool = sweepPool(sweepBindings());
  await assert.rejects(accumulateSweep(speeds(2, 1), { pool, bindings: sweepBindings() }), /workers must be a worker count/);
  pool.terminate();
});

test('both uses refuse a missing worker count alike', async () => {
  const pool = { run: () => assert.fail('not run'), cancel: () => assert.fail('nothing to cancel') };
  await assert.rejects(accumulateStudy(studyRows([1]), { pool, bindings: studyBindings(), workers: 0 }), /^TypeError: accumulateStudy: workers must be a worker count, not 0$/);
  await assert.rejects(accumulateSweep(speeds(2, 1), { pool, bindings: sweepBindings(), workers: 1.5 }), /^TypeError: accumulateSweep: workers must be a worker count, not 1.5$/);
});
