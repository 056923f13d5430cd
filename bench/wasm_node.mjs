#!/usr/bin/env node
// The wasm build in Node, single-threaded: the paper study (14 rows × N,
// default 10 000) through Runner batches and an Accumulator, modal then
// exact. Same work as `halfcar paper --threads 1` natively (bench/run.py
// compares the two and checks that the results are identical).
//
//   node bench/wasm_node.mjs [--samples N] [--methods modal,exact] [--repeat R] [--pkg DIR] [--json]
//
// Loads www/pkg/halfcar_bg.wasm + halfcar.js (`make build`) with initSync.
// Prints per method: seconds, samples/s, µs per sample, split into compute
// (Runner.runBatch) and merge (Accumulator.addBatch + summary).

import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import path from 'node:path';
import { performance } from 'node:perf_hooks';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

function arg(name, dflt) {
  const i = process.argv.indexOf(name);
  return i >= 0 ? process.argv[i + 1] : dflt;
}
const SAMPLES = Number(arg('--samples', 10000));
const METHODS = String(arg('--methods', 'modal,exact')).split(',');
const REPEAT = Math.max(1, Number(arg('--repeat', 1)));
const JSON_OUT = process.argv.includes('--json');
// --pkg DIR: another wasm-pack --target web output (experiments).
const PKG = path.resolve(arg('--pkg', path.join(ROOT, 'www', 'pkg')));

let wasm;
try {
  wasm = await import(path.join(PKG, 'halfcar.js'));
  wasm.initSync({ module: readFileSync(path.join(PKG, 'halfcar_bg.wasm')) });
} catch (e) {
  console.error(`wasm_node: cannot load ${PKG}/halfcar.js + halfcar_bg.wasm (run \`make build\`): ${e.message}`);
  process.exit(2);
}

/** One pass over the 14 rows; returns timings and the row summaries' means. */
function study(method) {
  const rows = wasm.paperStudyRows({ samples: SAMPLES, seed: 1, method });
  let compute = 0;
  let merge = 0;
  let samples = 0;
  let batches = 0;
  const means = {};
  const t0 = performance.now();
  const c0 = process.cpuUsage();
  for (const { varied, config } of rows) {
    const runner = new wasm.Runner(config);
    const acc = new wasm.Accumulator(config);
    const n = runner.nBatches;
    for (let i = 0; i < n; i++) {
      const a = performance.now();
      const b = runner.runBatch(i);
      const c = performance.now();
      acc.addBatch(b.index, b.count, b.values, b.redraws, b.quadratureFallbacks, b.modalCoupled, b.moments, b.exceedances);
      b.free();
      merge += performance.now() - c;
      compute += c - a;
    }
    const a = performance.now();
    const s = acc.summary();
    merge += performance.now() - a;
    samples += s.samples;
    batches += n;
    means[varied] = Object.fromEntries(Object.entries(s.outputs).map(([k, v]) => [k, v.mean]));
    runner.free();
    acc.free();
  }
  const total = performance.now() - t0;
  const cpu = process.cpuUsage(c0);
  return { method, cpu_seconds: (cpu.user + cpu.system) / 1e6, rows: rows.length, samples, batches, seconds: total / 1000, compute_seconds: compute / 1000, merge_seconds: merge / 1000, means };
}

const results = { version: wasm.version(), node: process.version, samples_per_row: SAMPLES, methods: {} };
for (const method of METHODS) {
  study(method); // warm-up pass (JIT tiers, allocator): not timed
  let best = null;
  for (let r = 0; r < REPEAT; r++) {
    const s = study(method);
    if (!best || s.seconds < best.seconds) best = s;
  }
  best.samples_per_s = best.samples / best.seconds;
  best.us_per_sample = (1e6 * best.seconds) / best.samples;
  best.compute_us_per_sample = (1e6 * best.compute_seconds) / best.samples;
  best.merge_fraction = best.merge_seconds / best.seconds;
  results.methods[method] = best;
  console.error(
    `[wasm-node] ${method}: ${best.rows} rows × ${SAMPLES} = ${best.samples} samples in ${best.seconds.toFixed(3)} s: ` +
      `${Math.round(best.samples_per_s)} samples/s, ${best.us_per_sample.toFixed(2)} µs/sample ` +
      `(compute ${best.compute_us_per_sample.toFixed(2)}, merge+summary ${(100 * best.merge_fraction).toFixed(1)} %)`,
  );
}
if (JSON_OUT) {
  process.stdout.write(JSON.stringify(results) + '\n');
} else {
  for (const [m, r] of Object.entries(results.methods)) {
    console.log(`${m}\t${r.seconds.toFixed(3)} s\t${Math.round(r.samples_per_s)} samples/s\t${r.us_per_sample.toFixed(2)} µs/sample`);
  }
}
