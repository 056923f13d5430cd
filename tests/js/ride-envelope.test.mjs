// The Ride charts' samples (issue 29): envelopeIndices picks, per pixel
// column, the first, the last and each trace's lowest and highest sample, so
// that a chart of 65 536 samples on 600 px draws the same picture from a few
// thousand points. Checked against a direct scan of each column.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { envelopeIndices } from '../../www/js/ride.js';

/** A reproducible pseudo-random trace (xorshift), with a spike at `spike`. */
function trace(n, seed, spike) {
  let x = seed >>> 0 || 1;
  return Float64Array.from({ length: n }, (_, i) => {
    x ^= x << 13; x >>>= 0; x ^= x >>> 17; x ^= x << 5; x >>>= 0;
    return (x / 2 ** 32 - 0.5) + (i === spike ? 40 : 0);
  });
}

test('every column keeps its first and last sample and each trace\'s extremes; the indices ascend without repeats', () => {
  const n = 65536;
  const columns = 600;
  const traces = [trace(n, 7, 12345), trace(n, 99, 40000), trace(n, 3, -1)];
  const pick = envelopeIndices(traces, n, columns);
  const set = new Set(pick);
  for (let k = 1; k < pick.length; k += 1) assert.ok(pick[k] > pick[k - 1], `ascending at ${k}`);
  assert.ok(pick.length <= columns * (2 + 2 * traces.length), `${pick.length} points`);
  assert.ok(pick.length < n / 10, `${pick.length} of ${n} samples`);
  assert.ok(set.has(12345) && set.has(40000), 'the spikes are kept');
  for (let c = 0; c < columns; c += 1) {
    const a = Math.floor((c * n) / columns);
    const b = Math.floor(((c + 1) * n) / columns);
    assert.ok(set.has(a) && set.has(b - 1), `column ${c}: its ends`);
    for (const tr of traces) {
      let lo = Infinity;
      let hi = -Infinity;
      let loPicked = Infinity;
      let hiPicked = -Infinity;
      for (let i = a; i < b; i += 1) {
        lo = Math.min(lo, tr[i]);
        hi = Math.max(hi, tr[i]);
        if (set.has(i)) {
          loPicked = Math.min(loPicked, tr[i]);
          hiPicked = Math.max(hiPicked, tr[i]);
        }
      }
      assert.equal(loPicked, lo, `column ${c}: the lowest value`);
      assert.equal(hiPicked, hi, `column ${c}: the highest value`);
    }
  }
});

test('a trace that fits the columns is kept whole', () => {
  const tr = trace(1000, 5, -1);
  assert.deepEqual([...envelopeIndices([tr], 1000, 400)], Array.from({ length: 1000 }, (_, i) => i));
});
