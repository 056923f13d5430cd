#!/usr/bin/env node
// Where the page's time goes: a Chromium trace of the paper study (or of a
// few single runs) on the calculator page, summarised per thread as wall
// time and CPU time of its tasks, with the main thread's largest event kinds.
// On 2 cores the main thread's CPU time competes with the workers', so it is
// the figure that bounds the 2-worker speed-up (docs/performance.md).
//
//   node bench/trace.mjs [--what study|run|big] [--workers W] [--samples N] [--out trace.json] [--root DIR]
//
// --what big: one run of the all-parameters row (N = --samples, default 10^6), as the
// 10^6-sample row of bench/browser.mjs.
//
// --root DIR serves another copy of the site (experiments on a patched www/ copy).
//
// Needs `make build` and `make setup` (Chromium, playwright-core). The page
// is warmed up with three untraced passes first.

import { writeFileSync } from 'node:fs';
import { launchBrowser, openPage, startServer } from '../tests/e2e/helpers.mjs';

function arg(name, dflt) {
  const i = process.argv.indexOf(name);
  return i >= 0 ? process.argv[i + 1] : dflt;
}
const WHAT = arg('--what', 'study');
const WORKERS = Number(arg('--workers', 2));
const SAMPLES = Number(arg('--samples', WHAT === 'big' ? 1_000_000 : 10000));
const OUT = arg('--out', null);
const ROOT_DIR = arg('--root', undefined);
if (!['study', 'run', 'big'].includes(WHAT)) {
  console.error('trace.mjs: --what must be study, run or big');
  process.exit(2);
}

/** In the page: the study, the last four study rows as single runs, or one big run; returns ms. */
async function pass({ what, workers, samples, mark }) {
  if (mark) performance.mark('halfcar-trace-start');
  const t0 = performance.now();
  if (what === 'study') {
    await window.halfcar.study({ samples, seed: 1, method: 'modal' }, { workers });
  } else {
    const wasm = await import(new URL('pkg/halfcar.js', location.href).href);
    const rows = wasm.paperStudyRows({ samples, seed: 1, method: 'modal' });
    if (what === 'big') await window.halfcar.run(rows[13].config, { workers });
    else for (const r of rows.slice(-4)) await window.halfcar.run(r.config, { workers });
  }
  const ms = performance.now() - t0;
  if (mark) performance.mark('halfcar-trace-end');
  return ms;
}

const server = await startServer({ root: ROOT_DIR });
const browser = await launchBrowser();
try {
  const { page } = await openPage(browser.context, server.url);
  const opts = { what: WHAT, workers: WORKERS, samples: SAMPLES };
  for (let i = 0; i < (WHAT === 'big' ? 1 : 3); i++) await page.evaluate(pass, opts);
  await page.waitForTimeout(500); // the last run's PSD
  const cdp = await browser.context.newCDPSession(page);
  const events = [];
  cdp.on('Tracing.dataCollected', (e) => events.push(...e.value));
  const complete = new Promise((resolve) => cdp.once('Tracing.tracingComplete', resolve));
  await cdp.send('Tracing.start', {
    categories: 'devtools.timeline,disabled-by-default-devtools.timeline,v8.execute,toplevel,blink.user_timing',
    transferMode: 'ReportEvents',
  });
  const ms = await page.evaluate(pass, { ...opts, mark: true });
  await cdp.send('Tracing.end');
  await complete;
  if (OUT) writeFileSync(OUT, JSON.stringify(events));
  summarise(events, ms);
} finally {
  await browser.close();
  await server.stop();
}

function summarise(ev, ms) {
  const names = new Map();
  for (const e of ev) if (e.ph === 'M' && e.name === 'thread_name') names.set(`${e.pid}:${e.tid}`, e.args.name);
  const marks = ev.filter((e) => e.name === 'halfcar-trace-start' || e.name === 'halfcar-trace-end').map((e) => e.ts).sort((a, b) => a - b);
  const [t0, t1] = [marks[0], marks[marks.length - 1]];
  const per = new Map(); // thread -> {wall, cpu, kinds}
  for (const e of ev) {
    if (e.ph !== 'X' || e.dur === undefined || e.ts < t0 || e.ts > t1) continue;
    const key = `${e.pid}:${e.tid}`;
    if (!per.has(key)) per.set(key, { wall: 0, cpu: 0, kinds: new Map() });
    const p = per.get(key);
    if (e.name === 'ThreadControllerImpl::RunTask') {
      p.wall += e.dur;
      p.cpu += e.tdur || 0;
    }
    const k = p.kinds.get(e.name) || { wall: 0, cpu: 0 };
    k.wall += e.dur;
    k.cpu += e.tdur || 0;
    p.kinds.set(e.name, k);
  }
  console.log(`${WHAT}, ${WORKERS} worker(s), ${SAMPLES} samples per row: ${ms.toFixed(1)} ms in the page, ${((t1 - t0) / 1000).toFixed(1)} ms traced`);
  console.log('thread                    tasks wall ms   tasks CPU ms');
  const rows = [...per.entries()].filter(([, p]) => p.wall > 0).sort((a, b) => b[1].cpu - a[1].cpu);
  for (const [key, p] of rows.slice(0, 8)) {
    console.log(`${(names.get(key) || key).padEnd(24)} ${(p.wall / 1000).toFixed(1).padStart(12)} ${(p.cpu / 1000).toFixed(1).padStart(14)}`);
  }
  const main = rows.find(([key]) => names.get(key) === 'CrRendererMain');
  if (main) {
    console.log('\nmain thread, largest event kinds (nested events overlap):');
    const kinds = [...main[1].kinds.entries()].filter(([n]) => !/RunTask/.test(n)).sort((a, b) => b[1].cpu - a[1].cpu);
    for (const [n, k] of kinds.slice(0, 12)) console.log(`  ${(k.cpu / 1000).toFixed(1).padStart(7)} ms CPU  ${n}`);
  }
}
