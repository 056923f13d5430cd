// The speed sweep's scheduler (www/js/sweep-scheduler.js) without a browser:
// the real pool over fake workers that run the real batch loop (kind
// 'sweep') on fake bindings. Checks that every speed reaches onSpeed once,
// in speed order, with its own batches merged in order; that only the
// speeds in flight hold an accumulator; that the workers keep few runners;
// and what a failing batch, a throwing onSpeed and a cancel do.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { accumulateSweep } from '../../www/js/sweep-scheduler.js';
import { createPool, CancelledError } from '../../www/js/pool.js';
import { sweepUnit } from '../../www/js/batch-loop.js';
import { fakeWorker, sleep } from './fake-worker.mjs';

const PER_BATCH = 10; // samples of every fake batch

/**
 * Bindings whose batch `i` of the run at speed v is the values [v, i]. The
 * Accumulator merges in batch order whatever the order of arrival (as the
 * core's does) and refuses a batch of another speed or one it already has.
 */
function fakeBindings() {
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

function fakePool(workerBindings) {
  return createPool({ module: {}, createWorker: () => fakeWorker(workerBindings), createFallback: () => assert.fail('no fallback') });
}

/** Configs at speeds 10, 12, …, each with `batches` batches of `ms`. */
function speeds(n, batches, { ms = 0, failAt } = {}) {
  return Array.from({ length: n }, (_, i) => ({ road: { speed: 10 + 2 * i }, batches, ms, failAt }));
}

test('every speed reaches onSpeed once, in speed order, its batches merged in order, for 1, 2 and 4 workers', async () => {
  const configs = speeds(9, 5, { ms: 1 });
  for (const workers of [1, 2, 4]) {
    const inWorkers = fakeBindings();
    const pool = fakePool(inWorkers);
    const main = fakeBindings();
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

test('the sweep\'s units: row after row, each its batches', () => {
  const job = { starts: [0, 3, 6] };
  assert.deepEqual([0, 2, 3, 5, 6, 8].map((u) => sweepUnit(job, u)),
    [{ row: 0, batch: 0 }, { row: 0, batch: 2 }, { row: 1, batch: 0 }, { row: 1, batch: 2 }, { row: 2, batch: 0 }, { row: 2, batch: 2 }]);
});

test('a failing batch fails the sweep with the core\'s message; the pool runs the next one', async () => {
  const inWorkers = fakeBindings();
  const pool = fakePool(inWorkers);
  const main = fakeBindings();
  const shown = [];
  await assert.rejects(accumulateSweep(speeds(6, 4, { failAt: [14, 2] }), { pool, bindings: main, workers: 2, onSpeed: (i) => shown.push(i) }),
    /: sample 20 \(eigen\): not finite$/);
  assert.ok(!shown.includes(2), 'the failed speed is not shown');
  assert.equal(main.live, 0);
  const out = await accumulateSweep(speeds(2, 3), { pool, bindings: main, workers: 2 });
  assert.deepEqual(out.map((s) => s.speed), [10, 12]);
  pool.terminate();
});

test('onSpeed throwing cancels the sweep, which rejects with that error', async () => {
  const inWorkers = fakeBindings();
  const pool = fakePool(inWorkers);
  const main = fakeBindings();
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

test('cancel: the sweep rejects with the pool\'s CancelledError and frees its accumulators', async () => {
  const inWorkers = fakeBindings();
  const pool = fakePool(inWorkers);
  const main = fakeBindings();
  const p = accumulateSweep(speeds(40, 4, { ms: 2 }), { pool, bindings: main, workers: 2 });
  await sleep(40);
  pool.cancel('by the test');
  await assert.rejects(p, (e) => e instanceof CancelledError && e.message === 'by the test');
  assert.equal(main.live, 0);
  pool.terminate();
});

test('the worker count is an argument', async () => {
  const pool = fakePool(fakeBindings());
  await assert.rejects(accumulateSweep(speeds(2, 1), { pool, bindings: fakeBindings() }), /workers must be a worker count/);
  pool.terminate();
});
