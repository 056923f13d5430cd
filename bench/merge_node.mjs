#!/usr/bin/env node
// The main thread's merge of a 10⁶-sample run, alone: Accumulator.addBatch in
// Node for every batch of the all-parameters row (CoV 0.1, seed 7), the
// batches' contents replayed from 20 computed ones (merging does not depend on
// the values), split into the batches that still carry values for the kept
// samples (the first 200 000) and those past them, which carry only their
// moments. docs/performance.md, "Then done: batches reduced where they are
// computed".
//
//   node bench/merge_node.mjs [--samples N] [--pkg DIR]
//
// Loads www/pkg (`make build`) with initSync, as bench/wasm_node.mjs does.

import { readFileSync } from 'node:fs';
import path from 'node:path';
import { performance } from 'node:perf_hooks';
import { ROOT, arg } from './common.mjs';

const PKG = path.resolve(arg('--pkg', path.join(ROOT, 'www', 'pkg')));
const SAMPLES = Number(arg('--samples', 1_000_000));
const KEPT_BATCHES = 200; // KEEP_CAP / BATCH_SIZE in src/montecarlo.rs
const REPLAYED = 20;

const wasm = await import(path.join(PKG, 'halfcar.js'));
wasm.initSync({ module: readFileSync(path.join(PKG, 'halfcar_bg.wasm')) });
const KEYS = ['ms', 'Is', 'mu1', 'mu2', 'cs1', 'cs2', 'ks1', 'ks2', 'kt1', 'kt2', 'l1', 'l2'];
const cfg = wasm.normalizeConfig({ parameters: Object.fromEntries(KEYS.map((k) => [k, { cov: 0.1 }])), samples: SAMPLES, seed: 7 });
const runner = new wasm.Runner(cfg);
const batches = [];
for (let i = 0; i < REPLAYED; i++) {
  const b = runner.runBatch(i);
  batches.push({ count: b.count, values: b.values, redraws: b.redraws, moments: b.moments, exceedances: b.exceedances,
    quadratureFallbacks: b.quadratureFallbacks, modalCoupled: b.modalCoupled });
  b.free();
}
runner.free();
const acc = new wasm.Accumulator(cfg);
const none = new Float64Array(0);
const ms = { kept: 0, past: 0 };
const n = { kept: 0, past: 0 };
for (let i = 0; i < acc.nBatches; i++) {
  const b = batches[i % REPLAYED];
  const phase = i < KEPT_BATCHES ? 'kept' : 'past';
  const t = performance.now();
  acc.addBatch(i, b.count, phase === 'kept' ? b.values : none, b.redraws, b.quadratureFallbacks, b.modalCoupled, b.moments, b.exceedances);
  ms[phase] += performance.now() - t;
  n[phase] += 1;
}
acc.free();
console.log(`addBatch: ${(ms.kept / n.kept).toFixed(3)} ms a batch with values (${n.kept} batches), `
  + `${n.past ? (ms.past / n.past).toFixed(3) : '–'} ms past the kept samples (${n.past} batches)`);
