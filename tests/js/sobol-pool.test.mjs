// The pool's 'sobol' job kind without a browser: SobolRunner batches for
// kind 'sobol', Runner batches otherwise (moved from
// tests/e2e/sensitivity.test.mjs, which tests the Sensitivity view).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createPool } from '../../www/js/pool.js';
import { createBatchServer } from '../../www/js/batch-loop.js';

test('the pool runs SobolRunner batches for kind "sobol" and Runner batches otherwise', async () => {
  const made = [];
  const bindings = {
    initSync() {},
    version: () => 'fake',
    Runner: class { constructor() { made.push('mc'); } runBatch(i) { return { index: i, count: 1, values: new Float64Array([0, i]), redraws: new Float64Array(12), quadratureFallbacks: 0, free() {} }; } free() {} },
    SobolRunner: class { constructor() { made.push('sobol'); } runBatch(i) { return { index: i, count: 2, values: new Float64Array([1, i]), free() {} }; } free() {} },
  };
  const worker = () => {
    const w = { onmessage: null, onerror: null, terminate() {} };
    const server = createBatchServer(bindings, (data) => setTimeout(() => w.onmessage && w.onmessage({ data }), Math.random() * 2));
    w.postMessage = (msg) => setTimeout(() => server.handle(msg), Math.random() * 2);
    return w;
  };
  const pool = createPool({ createWorker: worker, createFallback: worker, module: null });
  for (const kind of ['sobol', undefined]) {
    const seen = new Map();
    await pool.run({}, { kind, nBatches: 37, size: 3, onBatch: (b) => seen.set(b.index, b) });
    assert.equal(seen.size, 37);
    for (const [i, b] of seen) {
      assert.equal(b.values[0], kind === 'sobol' ? 1 : 0);
      assert.equal(b.values[1], i);
      assert.equal(b.redraws === undefined, kind === 'sobol');
    }
  }
  assert.ok(made.includes('sobol') && made.includes('mc'));
  pool.terminate();
});
