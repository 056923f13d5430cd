#!/usr/bin/env node
// Issue 20's browser target for the per-sample cost: a run of 10⁶ samples on
// the page (window.halfcar.run, W workers) against 10⁶ × the wasm build's
// per-sample cost ÷ W, both measured in the same browser session. The cost
// per sample is the compute of Runner.runBatch on the page's main thread (no
// merge, no drawing) for the same config: the all-parameters row of the paper
// study (CoV 0.1, modal), the configuration of bench/browser.mjs's big run.
// The two are interleaved (--repeat R rounds) and the best of each is kept.
//
//   node bench/persample_browser.mjs [--samples 1000000] [--workers 2] [--probe-batches 50] [--repeat 2] [--root DIR | --pkg DIR] [--json]
//
// Needs `make build` (www/pkg). Starts scripts/serve.py and /usr/bin/chromium
// (CHROMIUM_PATH) through playwright-core, as bench/browser.mjs does.

import { createRequire } from 'node:module';
import { mkdtempSync, rmSync, existsSync, cpSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const require = createRequire(path.join(ROOT, 'package.json'));

function arg(name, dflt) {
  const i = process.argv.indexOf(name);
  return i >= 0 ? process.argv[i + 1] : dflt;
}
const SAMPLES = Number(arg('--samples', 1_000_000));
const WORKERS = Number(arg('--workers', 2));
const PROBE_BATCHES = Number(arg('--probe-batches', 50));
const REPEAT = Math.max(1, Number(arg('--repeat', 2)));
const JSON_OUT = process.argv.includes('--json');
// --root DIR: serve another copy of the site (experiments on a patched www/ copy).
let SITE = arg('--root', path.join(ROOT, 'www'));
let tempSite = null;
if (arg('--pkg')) {
  tempSite = mkdtempSync(path.join(tmpdir(), 'halfcar-site-'));
  cpSync(SITE, tempSite, { recursive: true, filter: (src) => !src.startsWith(path.join(SITE, 'pkg')) });
  cpSync(path.resolve(arg('--pkg')), path.join(tempSite, 'pkg'), { recursive: true });
  SITE = tempSite;
}
const log = (m) => console.error(`[persample-browser] ${m}`);
if (!existsSync(path.join(SITE, 'pkg', 'halfcar_bg.wasm'))) {
  console.error(`persample_browser.mjs: ${SITE}/pkg/halfcar_bg.wasm is missing (run \`make build\`)`);
  process.exit(2);
}
const { chromium } = require('playwright-core');
const { startServer } = await import('../tests/e2e/helpers.mjs');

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
  let last = performance.now();
  let maxGap = 0;
  let on = true;
  const tick = (t) => {
    maxGap = Math.max(maxGap, t - last);
    last = t;
    if (on) requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
  const t0 = performance.now();
  const s = await window.halfcar.run(config, { workers });
  const t1 = performance.now();
  on = false;
  // The time after the last worker message (the final refresh of every output and the last draw).
  const tail = window.__halfcarLastWorkerMessage ? (t1 - window.__halfcarLastWorkerMessage) / 1000 : null;
  return { seconds: (t1 - t0) / 1000, tail_seconds: tail, samples: s.samples, max_frame_gap_ms: maxGap };
}

const server = await startServer({ root: SITE });
const userDataDir = mkdtempSync(path.join(tmpdir(), 'halfcar-persample-'));
let context;
const results = { workers: WORKERS, samples: SAMPLES, probe: null, run: null };
let failure = null;
try {
  context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: process.env.CHROMIUM_PATH || '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1400, height: 900 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
      '--no-first-run', '--disable-quic', '--disable-sync'],
  });
  results.chromium = context.browser() ? context.browser().version() : null;
  const page = await context.newPage();
  // Every worker's messages time-stamped as they arrive (for the run's tail after the last batch).
  await page.addInitScript(() => {
    const Native = window.Worker;
    window.Worker = class extends Native {
      constructor(...a) {
        super(...a);
        this.addEventListener('message', () => { window.__halfcarLastWorkerMessage = performance.now(); });
      }
    };
  });
  await page.goto(server.url);
  await page.waitForFunction(() => (window.halfcar && window.halfcar.ready ? true : null), null, { timeout: 20000 });
  await page.evaluate(() => window.halfcar.ready);
  const config = await page.evaluate(pageConfig);
  // Warm-up: the workers started and compiled, the main thread's wasm compiled.
  await page.evaluate(pageRun, { config: { ...config, samples: 20000 }, workers: WORKERS });
  await page.evaluate(pageProbe, { config, batches: 5 });
  const probes = [];
  const runs = [];
  for (let rep = 0; rep < REPEAT; rep += 1) {
    const p = await page.evaluate(pageProbe, { config, batches: PROBE_BATCHES });
    probes.push(p);
    log(`wasm per sample (main thread, ${p.samples} samples): ${p.us_per_sample.toFixed(3)} µs`);
    const r = await page.evaluate(pageRun, { config: { ...config, samples: SAMPLES }, workers: WORKERS });
    runs.push(r);
    log(`${SAMPLES} samples, ${WORKERS} workers: ${r.seconds.toFixed(3)} s (of which ${r.tail_seconds === null ? '?' : r.tail_seconds.toFixed(3)} s after the last worker message), longest frame gap ${r.max_frame_gap_ms.toFixed(0)} ms`);
    await new Promise((res) => setTimeout(res, 300));
  }
  const best = (xs, key) => xs.reduce((a, b) => (b[key] < a[key] ? b : a));
  results.probe = { ...best(probes, 'us_per_sample'), all_us_per_sample: probes.map((p) => p.us_per_sample) };
  results.run = { ...best(runs, 'seconds'), all_seconds: runs.map((r) => r.seconds) };
  results.ideal_seconds = (SAMPLES * results.probe.us_per_sample * 1e-6) / WORKERS;
  results.ratio = results.run.seconds / results.ideal_seconds;
  log(`ideal ${results.ideal_seconds.toFixed(3)} s (10⁶ × per-sample ÷ ${WORKERS}); measured ${results.run.seconds.toFixed(3)} s; ratio ${results.ratio.toFixed(3)}`);
} catch (e) {
  failure = e;
} finally {
  if (context) await context.close().catch(() => {});
  await server.stop();
  rmSync(userDataDir, { recursive: true, force: true });
  if (tempSite) rmSync(tempSite, { recursive: true, force: true });
}
if (failure) {
  console.error(`persample_browser.mjs: ${failure.stack || failure}`);
  process.exit(2);
}
if (JSON_OUT) process.stdout.write(JSON.stringify(results) + '\n');
else console.log(JSON.stringify(results, null, 1));
