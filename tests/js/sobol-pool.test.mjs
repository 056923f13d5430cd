// The pool's 'sobol' job kind without a browser: SobolRunner batches for
// kind 'sobol', Runner batches otherwise.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createPool } from '../../www/js/pool.js';
import { fakeWorker } from './fake-worker.mjs';

test('the pool runs SobolRunner batches for kind "sobol" and Runner batches otherwise', async () => {
  const made = [];
  const bindings = {
    initSync() {},
    version: () => 'fake',
    Runner: class { constructor() { made.push('mc'); } runBatch(i) { return { index: i, count: 1, values: new Float64Array([0, i]), redraws: new Float64Array(12), quadratureFallbacks: 0, modalCoupled: 0, free() {} }; } free() {} },
    SobolRunner: class { constructor() { made.push('sobol'); } runBatch(i) { return { index: i, count: 2, values: new Float64Array([1, i]), free() {} }; } free() {} },
  };
  const worker = () => fakeWorker(bindings, { maxDelay: 2 });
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
