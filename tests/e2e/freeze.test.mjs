// Issue 29: nothing freezes. A guard against the two main-thread blocks the
// issue measured (the Ride view's "Simulate the ride" 1.0 s, the projector
// toggle 0.95 s): Chromium's long tasks (PerformanceObserver 'longtask')
// while each runs, none over 250 ms. The target is 100 ms (`make bench`,
// bench/lecture.mjs, reports every step of the lecture flow); 250 ms leaves
// room for a loaded CI machine and still fails the old page, whose ride of
// 120 s built its charts (and redrew them on the toggle) in one task of
// ~0.5-1 s.
//
//   make build && node --test tests/e2e/freeze.test.mjs

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useServerAndBrowser, openPage, smallConfig } from './helpers.mjs';

let server;
let browser;
useServerAndBrowser((s, b) => {
  server = s;
  browser = b;
});

/** Init script: the page's long tasks in window.__longTasks. */
function watchLongTasks() {
  window.__longTasks = [];
  new PerformanceObserver((list) => {
    for (const e of list.getEntries()) window.__longTasks.push({ start: e.startTime, ms: e.duration });
  }).observe({ type: 'longtask', buffered: true });
}

/** The longest main-thread task (ms) while `action` runs and for 500 ms after it. */
async function longestDuring(page, action) {
  const t0 = await page.evaluate(() => performance.now());
  await action();
  await page.waitForTimeout(500);
  return page.evaluate((since) => Math.max(0, ...window.__longTasks.filter((t) => t.start + t.ms >= since).map((t) => t.ms)), t0);
}

const BOUND_MS = 250;

test('Simulate the ride and the projector toggle make no main-thread task over 250 ms (500 ms for the Calculator\'s whole layout)', async () => {
  const { page, errors } = await openPage(browser.context, server.url, { init: watchLongTasks });
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), smallConfig({ samples: 2000 }));
  await page.click('#tab-ride');
  await page.fill('#ride-duration', '120');
  const ride = await longestDuring(page, async () => {
    await page.click('#ride-run');
    await page.waitForFunction(() => /steps of/.test(document.querySelector('#ride-status').textContent), null, { timeout: 60000 });
    await page.waitForFunction(() => document.querySelectorAll('#ride-plots .plot-card canvas').length === 5, null, { timeout: 30000 });
  });
  // The charts draw the ride: strokes on the first chart's canvas.
  const inked = await page.$eval('#ride-plots .plot-card canvas', (c) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0 && Math.max(d[i], d[i + 1], d[i + 2]) - Math.min(d[i], d[i + 1], d[i + 2]) > 60) n += 1;
    return n;
  });
  assert.ok(inked > 500, `the body-and-wheels chart is drawn (${inked} coloured pixels)`);
  await page.evaluate(() => window.halfcar._test.ridePlay(false));
  const on = await longestDuring(page, () => page.click('#present-toggle'));
  const off = await longestDuring(page, () => page.click('#present-toggle'));
  await page.click('#tab-calc');
  const onCalc = await longestDuring(page, () => page.click('#present-toggle'));
  const offCalc = await longestDuring(page, () => page.click('#present-toggle'));
  console.log(`longest main-thread task: ride ${ride} ms; projector on/off with the ride shown ${on}/${off} ms, on the Calculator ${onCalc}/${offCalc} ms`);
  assert.ok(ride <= BOUND_MS, `Simulate the ride: a ${ride} ms task`);
  for (const [what, ms] of [['on (Ride)', on], ['off (Ride)', off]]) assert.ok(ms <= BOUND_MS, `projector ${what}: a ${ms} ms task`);
  // On the Calculator after a run the toggle's task is the style and layout of the whole view in the
  // new type (74 ms at load 1.5, ~150-240 ms at load 8 on 2 cores): a looser bound, which the old
  // page's redraw of every chart in that task (0.8-1.1 s) still fails.
  for (const [what, ms] of [['on (Calculator)', onCalc], ['off (Calculator)', offCalc]]) assert.ok(ms <= 2 * BOUND_MS, `projector ${what}: a ${ms} ms task`);
  assert.deepEqual(errors, []);
  await page.close();
});
