#!/usr/bin/env node
// Sobol indices on the page (issue 20): window.halfcar.sensitivity(config,
// {workers}) in headless Chromium, all twelve parameters at CoV 0.1, for each
// base size N given, timed from the call to the result (the page's
// Sensitivity view: batches on the workers, merged on the main thread, the
// indices and intervals drawn), with the main thread's longest frame gap.
//
//   node bench/sobol_browser.mjs [--sizes 10000,40000] [--workers 2] [--repeat R] [--pkg DIR] [--json]
//
// Needs `make build` (www/pkg). Starts scripts/serve.py and /usr/bin/chromium
// (CHROMIUM_PATH) through playwright-core, as bench/browser.mjs does.

import { arg, benchSite, launchBench, openBenchPage, finish } from './common.mjs';
import { startServer } from '../tests/e2e/helpers.mjs';

const SIZES = arg('--sizes', '10000,40000').split(',').map(Number);
const WORKERS = Number(arg('--workers', 2));
const REPEAT = Math.max(1, Number(arg('--repeat', 1)));
const { site: SITE, cleanup } = benchSite('sobol_browser.mjs');
const log = (m) => console.error(`[sobol-browser] ${m}`);

const KEYS = ['ms', 'Is', 'mu1', 'mu2', 'cs1', 'cs2', 'ks1', 'ks2', 'kt1', 'kt2', 'l1', 'l2'];
const config = (n) => ({ parameters: Object.fromEntries(KEYS.map((k) => [k, { cov: 0.1 }])), samples: n, seed: 7 });

/** In the page: one Sobol run, timed, with the longest gap between animation frames. */
async function pageSobol({ cfg, workers }) {
  const stopWatch = window.__watchFrameGaps();
  const t0 = performance.now();
  const r = await window.halfcar.sensitivity(cfg, { workers });
  const seconds = (performance.now() - t0) / 1000;
  return { seconds, max_frame_gap_ms: stopWatch(), evaluations: r.evaluations, outputs: Object.keys(r.outputs).length };
}

const server = await startServer({ root: SITE });
let browser;
const results = { workers: WORKERS, runs: {} };
let failure = null;
try {
  browser = await launchBench();
  results.chromium = browser.version;
  const page = await openBenchPage(browser, server.url);
  // Warm-up (workers started, wasm compiled): a small run.
  await page.evaluate(pageSobol, { cfg: config(500), workers: WORKERS });
  for (let rep = 0; rep < REPEAT; rep += 1) {
    for (const n of SIZES) {
      const r = await page.evaluate(pageSobol, { cfg: config(n), workers: WORKERS });
      log(`N = ${n}: ${r.seconds.toFixed(2)} s (${r.evaluations} model runs, ${WORKERS} workers), longest frame gap ${r.max_frame_gap_ms.toFixed(0)} ms`);
      const best = results.runs[n];
      if (!best || r.seconds < best.seconds) results.runs[n] = { ...r, all_seconds: [...(best ? best.all_seconds : []), r.seconds] };
      else best.all_seconds.push(r.seconds);
    }
  }
} catch (e) {
  failure = e;
}
await finish('sobol_browser.mjs', { browser, server, cleanup, failure, results });
