#!/usr/bin/env node
// Issue 29's lecture flow on the served page: what a lecturer does in front
// of a class, step by step, with the longest main-thread task of each step
// (Chromium's PerformanceObserver 'longtask': tasks over 50 ms; target
// ≤ 100 ms), and the page's loading: requests per load and the time until it
// is usable (window.halfcar.ready: the wasm compiled, every view wired, the
// version shown), the median of --loads fresh loads.
//
//   node bench/lecture.mjs [--loads 3] [--samples 1000000] [--workers 2] [--root DIR] [--only-load] [--json]
//
// --root dist/site measures the served site (`make serve`, the bundles of
// scripts/build.py); the default, www/, is the unbundled sources.
// --only-load: the loads only, no lecture flow.
// Steps: open the page, load a vehicle preset, switch through the views' tabs, toggle
// projector mode on and off, Run (the form's inputs), switch through the result groups, open Ride and simulate,
// and a 10⁶-sample window.halfcar.run with every CoV 0.1. A step's window
// starts before its action and ends 500 ms after its work is done (the last
// frames it causes included). Needs `make build`.

import { arg, flag, benchSite, launchBench, finish } from './common.mjs';
import { startServer } from '../tests/e2e/helpers.mjs';

const LOADS = Math.max(1, Number(arg('--loads', 3)));
const SAMPLES = Number(arg('--samples', 1_000_000));
const WORKERS = Number(arg('--workers', 2));
const { site: SITE, cleanup } = benchSite('lecture.mjs');
const log = (m) => console.error(`[lecture] ${m}`);

/** Init script: every long task into window.__longTasks, and when the page became usable. */
function watch() {
  window.__longTasks = [];
  try {
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__longTasks.push({ start: e.startTime, ms: e.duration });
    }).observe({ type: 'longtask', buffered: true });
  } catch (_) { /* no long-task API: the steps report none */ }
  const poll = setInterval(() => {
    if (window.halfcar && window.halfcar.ready) {
      clearInterval(poll);
      window.halfcar.ready.then(() => { window.__usableAt = performance.now(); });
    }
  }, 5);
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  const m = s.length >> 1;
  return Math.round(s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2);
};

/** One fresh load of `url`: its requests (the page's and its workers') and the ms until usable. */
async function load(context, url) {
  const page = await context.newPage();
  let requests = 0;
  const count = () => { requests += 1; };
  context.on('request', count);
  await page.goto(url);
  await page.waitForFunction(() => window.__usableAt !== undefined, null, { timeout: 60000 });
  await page.waitForTimeout(1000); // the workers' start and what the page fetches after it is usable
  context.off('request', count);
  const usableMs = await page.evaluate(() => window.__usableAt);
  const longest = await page.evaluate(() => Math.max(0, ...window.__longTasks.map((t) => t.ms)));
  return { page, requests, usableMs, longest };
}

/** The longest task (ms) that started at or after `since` (page time), and how many over 100 ms. */
async function tasksSince(page, since) {
  return page.evaluate((t0) => {
    const mine = window.__longTasks.filter((t) => t.start + t.ms >= t0);
    return { longest: Math.round(Math.max(0, ...mine.map((t) => t.ms))), over100: mine.filter((t) => t.ms > 100).length };
  }, since);
}

/** Run `action` on `page` as one step: its longest main-thread task and its wall time. */
async function step(page, name, action) {
  const t0 = await page.evaluate(() => performance.now());
  await action();
  const t1 = await page.evaluate(() => performance.now());
  await page.waitForTimeout(500);
  const r = await tasksSince(page, t0);
  log(`${name}: longest task ${r.longest} ms (${r.over100} over 100 ms), ${Math.round(t1 - t0)} ms`);
  return { step: name, longest_task_ms: r.longest, tasks_over_100ms: r.over100, wall_ms: Math.round(t1 - t0) };
}

const allCov = (samples) => {
  const keys = ['ms', 'Is', 'mu1', 'mu2', 'cs1', 'cs2', 'ks1', 'ks2', 'kt1', 'kt2', 'l1', 'l2'];
  return { parameters: Object.fromEntries(keys.map((k) => [k, { cov: 0.1 }])), samples, seed: 1, method: 'modal' };
};

let server;
let browser;
let failure = null;
let results = null;
try {
  server = await startServer({ root: SITE });
  browser = await launchBench();
  const { context } = browser;
  await context.addInitScript(watch);
  const loads = [];
  let page = null;
  for (let i = 0; i < LOADS; i += 1) {
    if (page) await page.close();
    const l = await load(context, server.url);
    page = l.page;
    loads.push({ requests: l.requests, usable_ms: Math.round(l.usableMs), longest_task_ms: Math.round(l.longest) });
    log(`load ${i + 1}: ${l.requests} requests, usable after ${Math.round(l.usableMs)} ms, longest task ${Math.round(l.longest)} ms`);
  }
  const summary = {
    chromium: browser.version,
    requests: median(loads.map((l) => l.requests)),
    usable_ms: median(loads.map((l) => l.usable_ms)),
    loads,
  };
  if (flag('--only-load')) throw Object.assign(new Error('done'), { results: summary });
  await page.setViewportSize({ width: 1280, height: 720 });
  const steps = [{ step: 'open the page', longest_task_ms: median(loads.map((l) => l.longest_task_ms)), wall_ms: median(loads.map((l) => l.usable_ms)) }];
  const presets = await page.$$eval('#preset-select option', (os) => os.map((o) => o.value).filter(Boolean));
  if (presets.length) {
    steps.push(await step(page, 'load a preset', async () => {
      await page.selectOption('#preset-select', presets[0]);
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    }));
  }
  const tabs = await page.$$eval('.site-header [role="tab"]', (ts) => ts.map((t) => t.id)); // the views' tabs
  steps.push(await step(page, 'switch through the tabs', async () => {
    for (const id of [...tabs.slice(1), tabs[0]]) {
      await page.click(`#${id}`);
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    }
  }));
  const frames2 = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  steps.push(await step(page, 'projector on (before Run)', async () => { await page.click('#present-toggle'); await frames2(); }));
  steps.push(await step(page, 'projector off (before Run)', async () => { await page.click('#present-toggle'); await frames2(); }));
  steps.push(await step(page, 'Run (the form\'s inputs)', async () => {
    await page.click('#run');
    await page.waitForFunction(() => !document.querySelector('#run').disabled && document.querySelector('#summary-table td[data-stat="mean"]'), null, { timeout: 120000 });
    await page.waitForFunction(() => !(window.halfcar._test.poolInfo().inflight > 0), null, { timeout: 120000 });
  }));
  const groups = await page.$$eval('#results-tabs [role="tab"]', (ts) => ts.filter((t) => t.getClientRects().length > 0).map((t) => t.id));
  steps.push(await step(page, 'switch through the result groups', async () => {
    for (const id of [...groups.slice(1), groups[0]]) {
      await page.click(`#${id}`);
      await frames2();
    }
  }));
  steps.push(await step(page, 'projector on (after Run)', async () => { await page.click('#present-toggle'); await frames2(); }));
  steps.push(await step(page, 'projector off (after Run)', async () => { await page.click('#present-toggle'); await frames2(); }));
  steps.push(await step(page, 'open Ride and simulate', async () => {
    await page.click('#tab-ride');
    await page.click('#ride-run');
    await page.waitForFunction(() => /steps of/.test(document.querySelector('#ride-status').textContent), null, { timeout: 120000 });
    await frames2();
  }));
  await page.evaluate(() => window.halfcar._test.ridePlay(false));
  steps.push(await step(page, 'projector on (Ride shown)', async () => { await page.click('#present-toggle'); await frames2(); }));
  steps.push(await step(page, 'projector off (Ride shown)', async () => { await page.click('#present-toggle'); await frames2(); }));
  await page.click('#tab-calc');
  steps.push(await step(page, `${SAMPLES.toLocaleString('en')}-sample run, all CoVs 0.1`, async () => {
    await page.evaluate(([c, w]) => window.halfcar.run(c, { workers: w }).then(() => null), [allCov(SAMPLES), WORKERS]);
  }));
  results = {
    ...summary,
    steps,
    worst_step: steps.reduce((a, b) => (b.longest_task_ms > a.longest_task_ms ? b : a)),
  };
} catch (e) {
  if (e.results) results = e.results;
  else failure = e;
}
await finish('lecture.mjs', { browser, server, cleanup, failure, results });
