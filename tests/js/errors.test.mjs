// A core error keeps its structure across the worker boundary: the bindings
// throw Errors carrying {kind, field, value, rule, context}; the batch server
// posts those parts beside the message and the pool rethrows an Error with
// them, for batches and for calls, through a worker and on the main thread.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createPool, createMainThreadExecutor, errorOf } from '../../www/js/pool.js';
import { createBatchServer } from '../../www/js/batch-loop.js';
import { fakeWorker } from './fake-worker.mjs';

/** A core error as src/wasm.rs throws it. */
function coreError(message, parts) {
  return Object.assign(new Error(message), parts);
}

const NUMERICAL = { kind: 'numerical', field: '', value: null, rule: 'result is not finite', context: 'sample 3 (output body)' };
const INVALID = { kind: 'invalid', field: 'k', value: '11', rule: 'must be a number from 0 to 10', context: null };

function fakeBindings() {
  return {
    initSync() {},
    version: () => 'fake',
    Runner: class {
      runBatch(index) {
        if (index === 2) throw coreError('sample 3 (output body): result is not finite (outside the supported range)', NUMERICAL);
        return { index, count: 1, values: new Float64Array([index]), redraws: new Float64Array(12), quadratureFallbacks: 0, modalCoupled: 0, free() {} };
      }
      free() {}
    },
    intervalBounds() { throw coreError('k = 11: must be a number from 0 to 10', INVALID); },
  };
}

const sameParts = (e, parts) => Object.entries(parts).every(([k, v]) => e[k] === v);

for (const where of ['worker', 'main thread']) {
  test(`a core error keeps its parts (${where})`, async () => {
    const bindings = fakeBindings();
    const pool = createPool({
      module: {},
      createWorker: where === 'worker' ? () => fakeWorker(bindings) : () => { throw new Error('no workers here'); },
      createFallback: () => createMainThreadExecutor(bindings, createBatchServer),
    });
    await assert.rejects(pool.run({}, { nBatches: 5, size: 1, onBatch: () => {} }), (e) => {
      assert.match(e.message, /result is not finite/);
      assert.ok(sameParts(e, NUMERICAL), JSON.stringify(e));
      return true;
    });
    await assert.rejects(pool.call('intervalBounds', {}, 11), (e) => {
      assert.equal(e.message, 'k = 11: must be a number from 0 to 10');
      assert.ok(sameParts(e, INVALID), JSON.stringify(e));
      return true;
    });
    pool.terminate();
  });
}

test('errorOf: a message without parts is a plain Error', () => {
  const e = errorOf({ message: 'worker crashed' });
  assert.equal(e.message, 'worker crashed');
  assert.equal(e.kind, undefined);
  assert.equal(e.field, undefined);
});
