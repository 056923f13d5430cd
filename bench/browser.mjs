#!/usr/bin/env node
// The calculator page in headless Chromium: the paper study through
// window.halfcar.run with 1 and 2 workers, modal and exact; the page's own
// study path (window.halfcar.study); the same wasm on the page's main thread
// without workers (to split compute from per-batch overhead); and one run of
// 10⁶ samples with the main thread's responsiveness and the memory watched.
//
//   node bench/browser.mjs [--samples N] [--big N] [--repeat R] [--skip-big] [--root DIR | --pkg DIR] [--only main,run,study,big] [--json]
//
// Needs `make build` (www/pkg) and the page's window.halfcar API
// ({ready, run(config, {workers}), study(config, {workers})}). Starts
// scripts/serve.py on a free port and /usr/bin/chromium (CHROMIUM_PATH) via
// playwright-core from the repository's node_modules, with a fresh user-data dir.

import { readFileSync, readdirSync } from 'node:fs';
import { arg, flag, benchSite, launchBench, finish } from './common.mjs';
// The e2e tests' static server (scripts/serve.py on a free port), serving SITE.
import { startServer } from '../tests/e2e/helpers.mjs';

const SAMPLES = Number(arg('--samples', 10000));
const BIG = Number(arg('--big', 1_000_000));
const REPEAT = Math.max(1, Number(arg('--repeat', 2)));
const SKIP_BIG = flag('--skip-big');
// --only main,run,study,big: run only these phases (experiments).
const ONLY = arg('--only') ? new Set(arg('--only').split(',')) : null;
const phase = (name) => !ONLY || ONLY.has(name);
// --root DIR: serve another copy of the site (experiments on a patched www/ copy).
// --pkg DIR: serve www/ with this wasm-pack output instead of www/pkg (copied to a temp site).
const { site: SITE, cleanup } = benchSite('browser.mjs');
const log = (m) => console.error(`[browser] ${m}`);

class BenchError extends Error {}
/** Before the browser starts: exit at once. Inside the run: throw, so that the browser and server are closed first. */
function fail(msg) {
  if (started) throw new BenchError(msg);
  console.error(`browser.mjs: ${msg}`);
  process.exit(2);
}
let started = false;

// ---- memory of the browser's processes (Linux /proc) ----------------------------------------
function childrenOf() {
  const kids = new Map();
  for (const d of readdirSync('/proc')) {
    if (!/^\d+$/.test(d)) continue;
    try {
      const stat = readFileSync(`/proc/${d}/stat`, 'utf8');
      const ppid = Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]);
      if (!kids.has(ppid)) kids.set(ppid, []);
      kids.get(ppid).push(Number(d));
    } catch (_) { /* gone */ }
  }
  return kids;
}
/** Total RSS (MB) of the chromium processes below this node process. */
function browserRssMb(excludePid) {
  const kids = childrenOf();
  const stack = [...(kids.get(process.pid) || [])].filter((p) => p !== excludePid);
  let kb = 0;
  while (stack.length) {
    const p = stack.pop();
    try {
      const m = /VmRSS:\s+(\d+)/.exec(readFileSync(`/proc/${p}/status`, 'utf8'));
      if (m) kb += Number(m[1]);
    } catch (_) { /* gone */ }
    stack.push(...(kids.get(p) || []));
  }
  return kb / 1024;
}

// ---- in-page helpers (serialised into the page) ----------------------------------------------
async function pageRows(samples) {
  const wasm = await import(new URL('pkg/halfcar.js', location.href).href);
  return {
    modal: wasm.paperStudyRows({ samples, seed: 1, method: 'modal' }),
    exact: wasm.paperStudyRows({ samples, seed: 1, method: 'exact' }),
  };
}

/** The study's batches on the main thread, no workers: compute only, and compute + merge. */
async function pageMainThread({ samples, method }) {
  const wasm = await import(new URL('pkg/halfcar.js', location.href).href);
  const rows = wasm.paperStudyRows({ samples, seed: 1, method });
  let compute = 0;
  let total = 0;
  for (const { config } of rows) {
    const runner = new wasm.Runner(config);
    const acc = new wasm.Accumulator(config);
    const t0 = performance.now();
    for (let i = 0; i < runner.nBatches; i++) {
      const a = performance.now();
      const b = runner.runBatch(i);
      compute += performance.now() - a;
      acc.addBatch(b.index, b.count, b.values, b.redraws, b.quadratureFallbacks, b.modalCoupled, b.moments, b.exceedances);
      b.free();
    }
    acc.summary();
    total += performance.now() - t0;
    runner.free();
    acc.free();
  }
  return { compute_seconds: compute / 1000, seconds: total / 1000 };
}

/** The 14 rows through window.halfcar.run, one after the other. */
async function pageRunRows({ configs, workers }) {
  const t0 = performance.now();
  const perRow = [];
  let samples = 0;
  for (const config of configs) {
    const a = performance.now();
    const s = await window.halfcar.run(config, { workers });
    perRow.push((performance.now() - a) / 1000);
    samples += s.samples;
  }
  return { seconds: (performance.now() - t0) / 1000, samples, per_row: perRow };
}

async function pageStudy({ samples, method, workers }) {
  const t0 = performance.now();
  const rows = await window.halfcar.study({ samples, seed: 1, method }, { workers });
  return { seconds: (performance.now() - t0) / 1000, rows: rows.length };
}

/** Waits until the page is idle (PSDs etc. of the previous run done): no long task for `quiet` ms. */
async function pageSettle(quiet) {
  await new Promise((r) => setTimeout(r, quiet));
}

/** One big run with rAF gaps, long tasks and JS heap watched. */
async function pageBig({ config, workers }) {
  const gaps = [];
  let last = performance.now();
  let running = true;
  let heapMax = 0;
  const heap0 = performance.memory ? performance.memory.usedJSHeapSize : null;
  const longTasks = [];
  let obs = null;
  try {
    obs = new PerformanceObserver((l) => { for (const e of l.getEntries()) longTasks.push(e.duration); });
    obs.observe({ entryTypes: ['longtask'] });
  } catch (_) { /* not supported */ }
  const frame = (t) => {
    gaps.push(t - last);
    last = t;
    if (performance.memory) heapMax = Math.max(heapMax, performance.memory.usedJSHeapSize);
    if (running) requestAnimationFrame(frame);
  };
  requestAnimationFrame((t) => { last = t; requestAnimationFrame(frame); });
  // A click-like probe: time from a posted task to its execution, every 100 ms.
  const lat = [];
  const probe = setInterval(() => { const a = performance.now(); setTimeout(() => lat.push(performance.now() - a), 0); }, 100);
  const wasm = await import(new URL('pkg/halfcar.js', location.href).href);
  const exportsObj = await wasm.default();
  const wasmMem0 = exportsObj.memory.buffer.byteLength;
  const t0 = performance.now();
  const s = await window.halfcar.run(config, { workers });
  const seconds = (performance.now() - t0) / 1000;
  running = false;
  clearInterval(probe);
  if (obs) obs.disconnect();
  gaps.sort((a, b) => a - b);
  const q = (p) => gaps[Math.min(gaps.length - 1, Math.floor(p * gaps.length))];
  lat.sort((a, b) => a - b);
  return {
    seconds,
    samples: s.samples,
    frames: gaps.length,
    max_frame_gap_ms: gaps[gaps.length - 1],
    p99_frame_gap_ms: q(0.99),
    median_frame_gap_ms: q(0.5),
    long_tasks: longTasks.length,
    longest_task_ms: longTasks.length ? Math.max(...longTasks) : 0,
    max_task_latency_ms: lat.length ? lat[lat.length - 1] : null,
    js_heap_start_mb: heap0 === null ? null : heap0 / 2 ** 20,
    js_heap_max_mb: performance.memory ? heapMax / 2 ** 20 : null,
    main_wasm_memory_start_mb: wasmMem0 / 2 ** 20,
    main_wasm_memory_end_mb: exportsObj.memory.buffer.byteLength / 2 ** 20,
    performance_memory: Boolean(performance.memory),
  };
}

// ---- main -----------------------------------------------------------------------------------
started = true;
const server = await startServer({ root: SITE });
let browser;
const results = { samples_per_row: SAMPLES };
let failure = null;
try {
  browser = await launchBench(['--enable-precise-memory-info']);
  results.chromium = browser.version;
  const page = await browser.context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(server.url);
  const api = await page.waitForFunction(() => (window.halfcar && typeof window.halfcar.run === 'function' && window.halfcar.ready ? true : null), null, { timeout: 20000 })
    .catch(() => null);
  if (!api) fail(`window.halfcar (ready, run) is not available on ${server.url} after 20 s: the page does not expose the benchmark API yet${errors.length ? ` (page errors: ${errors.join('; ')})` : ''}`);
  const ready = await page.evaluate(() => window.halfcar.ready.then((r) => r || true, (e) => ({ error: String(e && e.message || e) })));
  if (ready && ready.error) fail(`window.halfcar.ready rejected: ${ready.error}`);
  results.user_agent = await page.evaluate(() => navigator.userAgent);
  results.hardware_concurrency = await page.evaluate(() => navigator.hardwareConcurrency);

  const rows = await page.evaluate(pageRows, SAMPLES);
  results.rows = rows.modal.map((r) => r.varied);

  // Warm-up: workers started and compiled for both pool sizes.
  for (const workers of [1, 2]) {
    await page.evaluate(pageRunRows, { configs: [rows.modal[13].config, rows.exact[13].config].map((c) => ({ ...c, samples: 2000 })), workers });
  }
  await page.evaluate(pageSettle, 300);

  // Main thread, no workers: compute only (modal again below, interleaved with the study).
  results.main_thread = {};
  const mainThread = async (method) => {
    const r = await page.evaluate(pageMainThread, { samples: SAMPLES, method });
    const prev = results.main_thread[method];
    r.all_compute_seconds = [...(prev ? prev.all_compute_seconds : []), r.compute_seconds];
    results.main_thread[method] = prev && prev.compute_seconds < r.compute_seconds ? { ...prev, all_compute_seconds: r.all_compute_seconds } : r;
    log(`main thread, ${method}: compute ${r.compute_seconds.toFixed(3)} s, with merge ${r.seconds.toFixed(3)} s`);
  };
  for (const method of phase('main') ? ['modal', 'exact'] : []) await mainThread(method);

  // window.halfcar.run, 14 rows, 1 and 2 workers.
  results.run = {};
  for (const method of phase('run') ? ['modal', 'exact'] : []) {
    for (const workers of [1, 2]) {
      let best = null;
      const all = [];
      for (let k = 0; k < REPEAT; k++) {
        const r = await page.evaluate(pageRunRows, { configs: rows[method].map((x) => x.config), workers });
        await page.evaluate(pageSettle, 300);
        all.push(r.seconds);
        if (!best || r.seconds < best.seconds) best = r;
      }
      best.all_seconds = all;
      results.run[`${method}_${workers}`] = best;
      log(`halfcar.run ×14, ${method}, ${workers} worker(s): ${best.seconds.toFixed(3)} s (${all.map((x) => x.toFixed(3)).join(', ')})`);
    }
  }

  // The page's own study path, interleaved with the main-thread compute of
  // the same work (so that load from elsewhere hits both alike; minima kept).
  results.study = {};
  for (let k = 0; k < (phase('study') ? REPEAT + 1 : 0); k++) {
    if (phase('main')) await mainThread('modal');
    for (const [method, workers] of [['modal', 1], ['modal', 2], ...(k < REPEAT ? [['exact', 2]] : [])]) {
      const r = await page.evaluate(pageStudy, { samples: SAMPLES, method, workers });
      await page.evaluate(pageSettle, 300);
      const key = `${method}_${workers}`;
      const prev = results.study[key];
      r.all_seconds = [...(prev ? prev.all_seconds : []), r.seconds];
      results.study[key] = prev && prev.seconds < r.seconds ? { ...prev, all_seconds: r.all_seconds } : r;
      log(`halfcar.study, ${method}, ${workers} worker(s): ${r.seconds.toFixed(3)} s`);
    }
  }

  // 10⁶ samples of one configuration.
  if (!SKIP_BIG && phase('big')) {
    const config = { ...rows.modal[13].config, samples: BIG };
    const rss0 = browserRssMb(server.pid);
    let rssMax = rss0;
    const timer = setInterval(() => { rssMax = Math.max(rssMax, browserRssMb(server.pid)); }, 200);
    const r = await page.evaluate(pageBig, { config, workers: 2 });
    clearInterval(timer);
    r.browser_rss_start_mb = rss0;
    r.browser_rss_max_mb = rssMax;
    r.browser_rss_end_mb = browserRssMb(server.pid);
    results.big = r;
    log(`${BIG} samples (all parameters, modal, 2 workers): ${r.seconds.toFixed(2)} s; longest frame gap ${r.max_frame_gap_ms.toFixed(0)} ms, `
      + `${r.long_tasks} long tasks (longest ${r.longest_task_ms.toFixed(0)} ms); JS heap ${r.js_heap_max_mb === null ? 'n/a' : r.js_heap_max_mb.toFixed(1) + ' MB max'}; `
      + `browser RSS ${rss0.toFixed(0)} -> max ${rssMax.toFixed(0)} MB`);
  }
  results.page_errors = errors;
} catch (e) {
  failure = e;
}
await finish('browser.mjs', { browser, server, cleanup, failure, results, describe: (e) => (e instanceof BenchError ? e.message : e.stack || e) });
