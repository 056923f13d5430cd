#!/usr/bin/env node
// Issue 20's browser target for the per-sample cost: a run of 10⁶ samples on
// the page (window.halfcar.run, W workers) against 10⁶ × the wasm build's
// per-sample cost ÷ W, both measured in the same browser session. The cost
// per sample is the compute of Runner.runBatch on the page's main thread (no
// merge, no drawing) for the same config: the all-parameters row of the paper
// study (CoV 0.1, modal), the configuration of bench/browser.mjs's big run.
// The two are interleaved: a probe, then each of R rounds (--repeat R) a run
// and a probe, and each round's ratio is its run against the mean of the
// probes either side of it (this machine's speed drifts by a third over
// minutes, so a best run against a best probe taken minutes apart can land
// anywhere); `ratio` is the median of the rounds' ratios.
//
//   node bench/persample_browser.mjs [--samples 1000000] [--workers 2] [--probe-batches 50] [--repeat 2] [--root DIR | --pkg DIR] [--json]
//
// Needs `make build` (www/pkg). Starts scripts/serve.py and /usr/bin/chromium
// (CHROMIUM_PATH) through playwright-core, as bench/browser.mjs does.

import { arg, benchSite, launchBench, openBenchPage, finish } from './common.mjs';
import { startServer } from '../tests/e2e/helpers.mjs';

const SAMPLES = Number(arg('--samples', 1_000_000));
const WORKERS = Number(arg('--workers', 2));
const PROBE_BATCHES = Number(arg('--probe-batches', 50));
const REPEAT = Math.max(1, Number(arg('--repeat', 2)));
const { site: SITE, cleanup } = benchSite('persample_browser.mjs');
const log = (m) => console.error(`[persample-browser] ${m}`);

/** In the page: the all-parameters row's config (the paper study's last row). */
async function pageConfig() {
  const wasm = await import(new URL('pkg/halfcar.js', location.href).href);
  const rows = wasm.paperStudyRows({ samples: 1000, seed: 1, method: 'modal' });
  return rows[rows.length - 1].config;
}

/** In the page: `batches` batches of `config` by Runner.runBatch on the main thread, compute only. */
async function pageProbe({ config, batches }) {
  const wasm = await import(new URL('pkg/halfcar.js', location.href).href);
  const runner = new wasm.Runner({ ...config, samples: 1000 * batches });
  let compute = 0;
  let samples = 0;
  for (let i = 0; i < runner.nBatches; i++) {
    const a = performance.now();
    const b = runner.runBatch(i);
    compute += performance.now() - a;
    samples += b.count;
    b.free();
  }
  runner.free();
  return { seconds: compute / 1000, samples, us_per_sample: (compute * 1000) / samples };
}

/** In the page: one run through the page's run path, timed, with the longest gap between animation frames. */
async function pageRun({ config, workers }) {
  const stopWatch = window.__watchFrameGaps();
  const t0 = performance.now();
  const s = await window.halfcar.run(config, { workers });
  const t1 = performance.now();
  const maxGap = stopWatch();
  // The time after the last worker message (the final refresh of every output and the last draw).
  const tail = window.__halfcarLastWorkerMessage ? (t1 - window.__halfcarLastWorkerMessage) / 1000 : null;
  return { seconds: (t1 - t0) / 1000, tail_seconds: tail, samples: s.samples, max_frame_gap_ms: maxGap };
}

const server = await startServer({ root: SITE });
let browser;
const results = { workers: WORKERS, samples: SAMPLES, probe: null, run: null };
let failure = null;
try {
  browser = await launchBench();
  results.chromium = browser.version;
  // Every worker's messages time-stamped as they arrive (for the run's tail after the last batch).
  const page = await openBenchPage(browser, server.url, () => {
    const Native = window.Worker;
    window.Worker = class extends Native {
      constructor(...a) {
        super(...a);
        this.addEventListener('message', () => { window.__halfcarLastWorkerMessage = performance.now(); });
      }
    };
  });
  const config = await page.evaluate(pageConfig);
  // Warm-up: the workers started and compiled, the main thread's wasm compiled.
  await page.evaluate(pageRun, { config: { ...config, samples: 20000 }, workers: WORKERS });
  await page.evaluate(pageProbe, { config, batches: 5 });
  const probe = async () => {
    const p = await page.evaluate(pageProbe, { config, batches: PROBE_BATCHES });
    log(`wasm per sample (main thread, ${p.samples} samples): ${p.us_per_sample.toFixed(3)} µs`);
    return p;
  };
  const probes = [await probe()];
  const runs = [];
  const ratios = [];
  for (let rep = 0; rep < REPEAT; rep += 1) {
    const r = await page.evaluate(pageRun, { config: { ...config, samples: SAMPLES }, workers: WORKERS });
    runs.push(r);
    log(`${SAMPLES} samples, ${WORKERS} workers: ${r.seconds.toFixed(3)} s (of which ${r.tail_seconds === null ? '?' : r.tail_seconds.toFixed(3)} s after the last worker message), longest frame gap ${r.max_frame_gap_ms.toFixed(0)} ms`);
    await new Promise((res) => setTimeout(res, 300));
    probes.push(await probe());
    const around = (probes[rep].us_per_sample + probes[rep + 1].us_per_sample) / 2;
    ratios.push(r.seconds / ((SAMPLES * around * 1e-6) / WORKERS));
    log(`round ${rep + 1}: ratio ${ratios[rep].toFixed(3)} (against ${around.toFixed(3)} µs, the probes either side)`);
  }
  const best = (xs, key) => xs.reduce((a, b) => (b[key] < a[key] ? b : a));
  const median = (xs) => {
    const v = [...xs].sort((a, b) => a - b);
    return v.length % 2 ? v[(v.length - 1) / 2] : (v[v.length / 2 - 1] + v[v.length / 2]) / 2;
  };
  results.probe = { ...best(probes, 'us_per_sample'), all_us_per_sample: probes.map((p) => p.us_per_sample) };
  results.run = { ...best(runs, 'seconds'), all_seconds: runs.map((r) => r.seconds) };
  results.round_ratios = ratios;
  results.ratio = median(ratios);
  // The ideal of the median round's probes, for the table's "s against s".
  results.ideal_seconds = (SAMPLES * median(probes.map((p) => p.us_per_sample)) * 1e-6) / WORKERS;
  log(`rounds' ratios ${ratios.map((x) => x.toFixed(3)).join(', ')}: median ${results.ratio.toFixed(3)}`);
} catch (e) {
  failure = e;
}
await finish('persample_browser.mjs', { browser, server, cleanup, failure, results });
