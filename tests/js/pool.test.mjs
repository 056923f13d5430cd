// The worker pool's scheduling without a browser: fake workers (random
// delays, crashes) running the real batch loop (www/js/batch-loop.js) over
// fake bindings. Checks exactly-once delivery, cancel, retry and fallback.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createPool, createMainThreadExecutor } from '../../www/js/pool.js';
import { createBatchServer, studyUnit } from '../../www/js/batch-loop.js';
import { fakeWorker, sleep } from './fake-worker.mjs';

/** Bindings whose Runner makes a batch [runTag, index] per sample. */
function fakeBindings() {
  const b = {
    initSync() {},
    version: () => 'fake',
    Runner: class {
      constructor(config) {
        if (config.bad) throw new Error('samples = 0: must be an integer from 1 to 10000000');
        this.tag = config.tag;
        this.failAt = config.failAt;
      }
      runBatch(index) {
        if (index === this.failAt) throw new Error(`sample ${index * 10} (eigen): not finite (outside the supported range)`);
        return { index, count: 1, values: new Float64Array([this.tag, index]), redraws: new Float64Array(12), quadratureFallbacks: 0, modalCoupled: 0, free() {} };
      }
      free() {}
    },
    // A study row: `config.batches` batches of `config.ms` milliseconds of busy work each.
    Accumulator: class {
      constructor(config) {
        this.config = config;
        this.merged = 0;
        bindings.live += 1;
      }
      get nBatches() { return this.config.batches; }
      get mergedSamples() { return this.merged * 10; }
      computeBatch(b) {
        if (b !== this.merged) throw new Error(`batch ${b} out of order`);
        if (b === this.config.failAt) throw new Error(`sample ${b * 10} (eigen): not finite`);
        const until = Date.now() + this.config.ms;
        while (Date.now() < until) { /* busy, as the wasm is */ }
        this.merged += 1;
        bindings.computed.push([this.config.tag, b]);
      }
      studyRow(varied) { return { comparison: { varied }, summary: { tag: this.config.tag, samples: this.merged * 10 } }; }
      free() { bindings.live -= 1; }
    },
    live: 0,
    computed: [],
  };
  const bindings = b;
  return b;
}

function collector(tag) {
  const seen = new Map();
  return {
    seen,
    onBatch: (b) => {
      assert.equal(b.values[0], tag, `batch ${b.index} belongs to run ${tag}`);
      assert.ok(!seen.has(b.index), `batch ${b.index} delivered twice`);
      seen.set(b.index, b);
    },
  };
}

test('every batch is delivered exactly once, whatever the worker count and timing', async () => {
  const bindings = fakeBindings();
  for (const size of [1, 3, 8]) {
    const pool = createPool({ module: {}, createWorker: () => fakeWorker(bindings), createFallback: () => assert.fail('no fallback') });
    const c = collector(size);
    await pool.run({ tag: size }, { nBatches: 157, size, onBatch: c.onBatch });
    assert.equal(c.seen.size, 157);
    assert.equal(pool.info.size, size);
    pool.terminate();
  }
});

test('cancel and a new run: no stale batch reaches the new run', async () => {
  const bindings = fakeBindings();
  const pool = createPool({ module: {}, createWorker: () => fakeWorker(bindings, { maxDelay: 6 }), createFallback: () => assert.fail('no fallback') });
  const old = collector(1);
  let cancelledCalls = 0;
  const first = pool.run({ tag: 1 }, { nBatches: 10000, size: 4, onBatch: (b) => { old.onBatch(b); if (cancelled) cancelledCalls += 1; } });
  let cancelled = false;
  await sleep(30);
  assert.equal(pool.cancel('by the test'), true);
  cancelled = true;
  await assert.rejects(first, (e) => e.cancelled === true && /by the test/.test(e.message));
  const fresh = collector(2);
  await pool.run({ tag: 2 }, { nBatches: 300, size: 4, onBatch: fresh.onBatch });
  assert.equal(fresh.seen.size, 300);
  assert.equal(cancelledCalls, 0, 'nothing of the cancelled run after cancel');
  // A new run supersedes a running one.
  const a = pool.run({ tag: 3 }, { nBatches: 10000, size: 2, onBatch: collector(3).onBatch });
  await sleep(10);
  const b = collector(4);
  const second = pool.run({ tag: 4 }, { nBatches: 200, size: 2, onBatch: b.onBatch });
  await assert.rejects(a, (e) => e.cancelled && /superseded/.test(e.message));
  await second;
  assert.equal(b.seen.size, 200);
  pool.terminate();
});

test('a crashing worker is replaced and its batches retried once; twice fails the run', async () => {
  const bindings = fakeBindings();
  const notices = [];
  let crashes = 0;
  const onceAt17 = (msg) => msg.type === 'batch' && msg.index === 17 && crashes++ === 0;
  let pool = createPool({ module: {}, createWorker: () => fakeWorker(bindings, { crashOn: onceAt17 }), createFallback: () => assert.fail('no fallback'), onNotice: (n) => notices.push(n.text) });
  const c = collector(5);
  await pool.run({ tag: 5 }, { nBatches: 60, size: 3, onBatch: c.onBatch });
  assert.equal(c.seen.size, 60);
  assert.ok(notices.some((t) => /failed \(crash on batch 17\); it was restarted and batch.*17/.test(t)), notices.join('\n'));
  // The pool is usable afterwards.
  const d = collector(6);
  await pool.run({ tag: 6 }, { nBatches: 40, size: 3, onBatch: d.onBatch });
  assert.equal(d.seen.size, 40);
  pool.terminate();

  const always = (msg) => msg.type === 'batch' && msg.index === 9;
  pool = createPool({ module: {}, createWorker: () => fakeWorker(bindings, { crashOn: always }), createFallback: () => assert.fail('no fallback') });
  await assert.rejects(pool.run({ tag: 7 }, { nBatches: 30, size: 2, onBatch: () => {} }), /batch 9 failed twice/);
  pool.terminate();
});

test('an error of the core fails the run with its message; a bad config too', async () => {
  const bindings = fakeBindings();
  const pool = createPool({ module: {}, createWorker: () => fakeWorker(bindings), createFallback: () => assert.fail('no fallback') });
  await assert.rejects(pool.run({ tag: 8, failAt: 12 }, { nBatches: 30, size: 2, onBatch: () => {} }), /sample 120 \(eigen\)/);
  await assert.rejects(pool.run({ bad: true }, { nBatches: 5, size: 2, onBatch: () => {} }), /samples = 0/);
  const c = collector(9);
  await pool.run({ tag: 9 }, { nBatches: 20, size: 2, onBatch: c.onBatch });
  assert.equal(c.seen.size, 20);
  pool.terminate();
});

test('when workers cannot be created the main-thread executor runs the batches', async () => {
  const bindings = fakeBindings();
  const notices = [];
  const pool = createPool({
    module: {},
    createWorker: () => { throw new Error('SecurityError: no workers here'); },
    createFallback: () => createMainThreadExecutor(bindings, createBatchServer),
    onNotice: (n) => notices.push(n.text),
  });
  const c = collector(10);
  await pool.run({ tag: 10 }, { nBatches: 50, size: 4, onBatch: c.onBatch });
  assert.equal(c.seen.size, 50);
  assert.equal(pool.info.mainThread, true);
  assert.equal(pool.info.size, 1);
  assert.ok(notices.some((t) => /no workers here.*main thread/.test(t)));
  // Cancel works there too.
  const run = pool.run({ tag: 11 }, { nBatches: 5000, size: 4, onBatch: () => {} });
  await sleep(5);
  pool.cancel();
  await assert.rejects(run, (e) => e.cancelled);
  const d = collector(12);
  await pool.run({ tag: 12 }, { nBatches: 10, size: 4, onBatch: d.onBatch });
  assert.equal(d.seen.size, 10);
  pool.terminate();
});

test('workers that never start (2 failures) switch the pool to the main thread', async () => {
  const bindings = fakeBindings();
  const pool = createPool({
    module: {},
    createWorker: () => fakeWorker(bindings, { crashOn: (msg) => msg.type === 'init' }),
    createFallback: () => createMainThreadExecutor(bindings, createBatchServer),
  });
  const c = collector(13);
  await pool.run({ tag: 13 }, { nBatches: 25, size: 2, onBatch: c.onBatch });
  assert.equal(c.seen.size, 25);
  assert.equal(pool.info.mainThread, true);
  pool.terminate();
});

test('pool.call runs a whitelisted binding on a worker', async () => {
  const bindings = { ...fakeBindings(), psdBand: (cfg, points) => ({ points, tag: cfg.tag }) };
  const pool = createPool({ module: {}, createWorker: () => fakeWorker(bindings), createFallback: () => assert.fail('no fallback') });
  assert.deepEqual(await pool.call('psdBand', { tag: 3 }, 7), { points: 7, tag: 3 });
  await assert.rejects(pool.call('defaultConfig'), /not callable/);
  pool.terminate();
});

test('calls made together spread over the workers, one at a time each', async () => {
  let made = 0;
  const running = new Map(); // worker -> calls running on it now
  const pool = createPool({
    module: {},
    createWorker: () => {
      const id = ++made;
      const own = { ...fakeBindings(), fosm: () => {
        running.set(id, (running.get(id) || 0) + 1);
        assert.equal(running.get(id), 1, `worker ${id} runs one call at a time`);
        const until = Date.now() + 5;
        while (Date.now() < until) { /* busy */ }
        running.set(id, 0);
        return { worker: id };
      } };
      return fakeWorker(own);
    },
    createFallback: () => assert.fail('no fallback'),
  });
  pool.prepare(2);
  await sleep(20);
  const got = await Promise.all(Array.from({ length: 8 }, (_, c) => pool.call('fosm', { c })));
  const workers = new Set(got.map((r) => r.worker));
  assert.deepEqual([...workers].sort(), [1, 2], 'both workers answered');
  pool.terminate();
});

/** A study of `n` whole rows of `batches` × `ms`, rows tagged by `tag` (no rows handed out by batch). */
function studyConfig(tag, n, batches, ms, failAt) {
  const rows = Array.from({ length: n }, (_, i) => ({ tag: tag + i, batches, ms, failAt: i === 2 ? failAt : undefined }));
  return { rows, varied: rows.map((_, i) => `row${i}`), head: n, tailStarts: [] };
}

test('studyUnit: whole rows first, then the other rows batch by batch', () => {
  const cfg = { head: 3, tailStarts: [0, 4, 5] }; // rows 3, 4, 5 with 4, 1 and 2 batches
  const want = [{ row: 0 }, { row: 1 }, { row: 2 },
    { row: 3, batch: 0 }, { row: 3, batch: 1 }, { row: 3, batch: 2 }, { row: 3, batch: 3 },
    { row: 4, batch: 0 }, { row: 5, batch: 0 }, { row: 5, batch: 1 }];
  assert.deepEqual(want.map((_, u) => studyUnit(cfg, u)), want);
  assert.deepEqual(studyUnit({ head: 14, tailStarts: [] }, 13), { row: 13 });
});

test('the study: the last rows handed out by batch come back as batches of their row', async () => {
  const bindings = fakeBindings();
  const pool = createPool({ module: {}, createWorker: () => fakeWorker(bindings), createFallback: () => assert.fail('no fallback') });
  const cfg = { ...studyConfig(700, 4, 3, 1), head: 2, tailStarts: [0, 5] }; // rows 2 and 3 by batch: 5 and 2 batches
  const got = new Map();
  await pool.run(cfg, { nBatches: 2 + 7, size: 3, kind: 'study', depth: 1, longTasks: true, onBatch: (m) => got.set(m.index, m) });
  assert.deepEqual([...got.keys()].sort((a, b) => a - b), [0, 1, 2, 3, 4, 5, 6, 7, 8]);
  assert.equal(got.get(0).row.summary.tag, 700);
  assert.equal(got.get(1).row.summary.tag, 701);
  for (let u = 2; u < 9; u += 1) {
    const { row, batch } = studyUnit(cfg, u);
    assert.deepEqual([...got.get(u).values], [700 + row, batch], `unit ${u}: batch ${batch} of row ${row}`);
    assert.equal(got.get(u).row, undefined);
  }
  pool.terminate();
});

test('the study: one unit per row, summarised in the worker, progress inside long rows', async () => {
  const bindings = fakeBindings();
  const pool = createPool({ module: {}, createWorker: () => fakeWorker(bindings), createFallback: () => assert.fail('no fallback') });
  const rows = new Map();
  const progress = [];
  await pool.run(studyConfig(100, 6, 40, 4), {
    nBatches: 6, size: 2, kind: 'study', depth: 1, longTasks: true,
    onBatch: (m) => {
      assert.ok(!rows.has(m.index), `row ${m.index} delivered twice`);
      assert.equal(m.values, undefined, 'no samples cross to the main thread');
      rows.set(m.index, m);
    },
    onProgress: (m) => progress.push(m),
  });
  assert.deepEqual([...rows.keys()].sort(), [0, 1, 2, 3, 4, 5]);
  for (const [i, m] of rows) {
    assert.deepEqual(m.row, { comparison: { varied: `row${i}` }, summary: { tag: 100 + i, samples: 400 } });
    assert.equal(m.count, 400);
  }
  // 40 batches of 4 ms: a row takes ~160 ms, so it reports once or twice (every 100 ms) before it is done.
  assert.ok(progress.length >= 6, `progress messages: ${progress.length}`);
  for (const m of progress) assert.ok(m.samples > 0 && m.samples < 400 && m.index >= 0 && m.index < 6);
  assert.equal(bindings.live, 0, 'every row accumulator freed');
  // A row that fails fails the study with the core's message.
  await assert.rejects(
    pool.run(studyConfig(200, 4, 5, 0, 3), { nBatches: 4, size: 2, kind: 'study', depth: 1, longTasks: true, onBatch: () => {} }),
    /sample 30 \(eigen\)/,
  );
  pool.terminate();
});

test('the study: cancel restarts the workers busy with a row; the next run gets only its own rows', async () => {
  const bindings = fakeBindings();
  bindings.psdBand = (cfg, points) => ({ points, tag: cfg.tag });
  let made = 0;
  const pool = createPool({ module: {}, createWorker: () => { made += 1; return fakeWorker(bindings, { yields: true }); }, createFallback: () => assert.fail('no fallback') });
  const first = pool.run(studyConfig(300, 4, 500, 1), { nBatches: 4, size: 2, kind: 'study', depth: 1, longTasks: true, onBatch: () => assert.fail('no row of the cancelled study') });
  await sleep(50); // both workers are in their first row (500 batches of 1 ms)
  assert.equal(made, 2);
  assert.ok(bindings.computed.length > 0, 'the rows have started');
  const call = pool.call('psdBand', { tag: 9 }, 5); // queued behind a row
  await sleep(10);
  const before = bindings.computed.length;
  pool.cancel('by the test');
  await assert.rejects(first, (e) => e.cancelled);
  assert.deepEqual(await call, { points: 5, tag: 9 }, 'a call waiting behind the row is answered by the new worker');
  assert.equal(made, 4, 'both busy workers replaced');
  assert.equal(pool.info.inflight, 0);
  await sleep(20);
  assert.ok(bindings.computed.length <= before + 2, 'the replaced workers\' rows stopped');
  const seen = [];
  await pool.run(studyConfig(400, 3, 2, 0), { nBatches: 3, size: 2, kind: 'study', depth: 1, longTasks: true, onBatch: (m) => seen.push(m.row.summary.tag) });
  assert.deepEqual(seen.sort(), [400, 401, 402]);
  pool.terminate();
});

test('the study on the main-thread executor: a row yields between its batches and stops when cancelled', async () => {
  const bindings = fakeBindings();
  const pool = createPool({
    module: {},
    createWorker: () => { throw new Error('no workers here'); },
    createFallback: () => createMainThreadExecutor(bindings, createBatchServer),
  });
  let ticks = 0;
  const ticker = setInterval(() => { ticks += 1; }, 5);
  const rows = [];
  await pool.run(studyConfig(500, 2, 30, 2), { nBatches: 2, size: 2, kind: 'study', depth: 1, longTasks: true, onBatch: (m) => rows.push(m.row.summary) });
  clearInterval(ticker);
  assert.deepEqual(rows.map((r) => r.samples), [300, 300]);
  // 60 batches of 2 ms: other tasks ran in between (a blocking row would let the ticker run ~once).
  assert.ok(ticks >= 10, `timer ticks during the rows: ${ticks}`);
  // Cancel mid-row: the row stops at its next batch, no more batches are computed.
  bindings.computed.length = 0;
  const run = pool.run(studyConfig(600, 2, 1000, 1), { nBatches: 2, size: 1, kind: 'study', depth: 1, longTasks: true, onBatch: () => assert.fail('cancelled') });
  await sleep(40);
  pool.cancel();
  await assert.rejects(run, (e) => e.cancelled);
  const atCancel = bindings.computed.length;
  assert.ok(atCancel > 0 && atCancel < 1000, `batches computed before the cancel: ${atCancel}`);
  await sleep(40);
  assert.ok(bindings.computed.length <= atCancel + 1, 'the cancelled row stopped');
  assert.equal(bindings.live, 0, 'its accumulator freed');
  pool.terminate();
});
