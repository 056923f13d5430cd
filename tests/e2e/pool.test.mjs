// The worker pool's scheduling without a browser: fake workers (random
// delays, crashes) running the real batch loop (www/js/batch-loop.js) over
// fake bindings. Checks exactly-once delivery, cancel, retry and fallback.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createPool, createMainThreadExecutor } from '../../www/js/pool.js';
import { createBatchServer } from '../../www/js/batch-loop.js';

/** Bindings whose Runner makes a batch [runTag, index] per sample. */
function fakeBindings() {
  return {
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
        return { index, count: 1, values: new Float64Array([this.tag, index]), redraws: new Float64Array(12), quadratureFallbacks: 0, free() {} };
      }
      free() {}
    },
  };
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** A Worker-like object: messages handled after a random delay; `crashOn(msg)` decides to die instead. */
function fakeWorker(bindings, { crashOn = () => false, maxDelay = 3 } = {}) {
  let dead = false;
  const w = {
    onmessage: null,
    onerror: null,
    postMessage(msg) {
      setTimeout(() => {
        if (dead) return;
        if (crashOn(msg)) {
          dead = true;
          if (w.onerror) w.onerror({ message: `crash on batch ${msg.index}` });
          return;
        }
        server.handle(msg);
      }, Math.random() * maxDelay);
    },
    terminate() { dead = true; },
  };
  const server = createBatchServer(bindings, (data) => setTimeout(() => !dead && w.onmessage && w.onmessage({ data }), Math.random() * maxDelay));
  return w;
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
