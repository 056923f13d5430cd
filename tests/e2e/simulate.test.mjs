// The time-domain ride (issue 19): window.halfcar.simulate gives exactly
// `halfcar simulate --json` for the same config, duration and vehicle; the
// Ride view runs it from its button, fills the r.m.s. table (ride against
// spectral), draws the charts and animates the car; the animation's frames
// are timed (dropped = an interval above 25 ms, 1.5 frames at 60 Hz); bad
// input is refused at its field; and the view holds still under
// prefers-reduced-motion.
//
//   make build && cargo build --release && node --test tests/e2e/simulate.test.mjs

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { useServerAndBrowser, openPage, ensureCli, artifact, smallConfig } from './helpers.mjs';

let server;
let browser;

useServerAndBrowser((s, b) => {
  server = s;
  browser = b;
});

const rideConfig = () => ({ ...smallConfig({ samples: 40, seed: 19 }), road: { class: 'C', rear_input: 'delayed', speed: 20 }, seat: { x: 0.3 } });

function cliSimulate(config, args) {
  const dir = mkdtempSync(join(tmpdir(), 'halfcar-sim-'));
  const file = join(dir, 'config.json');
  writeFileSync(file, JSON.stringify(config));
  try {
    return JSON.parse(execFileSync(ensureCli(), ['simulate', '--config', file, ...args, '--json'], { encoding: 'utf8' }));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

test('window.halfcar.simulate is `halfcar simulate --json` bit for bit (mean vehicle and a sample)', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const cfg = rideConfig();
  // A sample index is a number (nothing is coerced: "7" as text is refused, below).
  for (const vehicle of ['mean', 7]) {
    const want = cliSimulate(cfg, ['--duration', '20', '--vehicle', String(vehicle)]);
    const got = await page.evaluate(([c, v]) => window.halfcar.simulate(c, { duration: 20, vehicle: v }), [cfg, vehicle]);
    assert.deepStrictEqual(got, want, `vehicle ${vehicle}`);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('the Ride view follows any band: its own step above 250 Hz, a band no ride can follow names the edge to change; dt is honoured', async () => {
  // The bands come in by a link (the form's inputs, as typed ones would be): the Ride view runs on them.
  const link = (cfg) => `${server.url}#config=${encodeURIComponent(JSON.stringify(cfg))}`;
  // 6000 rad/s = 955 Hz: 1 ms cannot resolve it; without a step of its own the core takes 1/(4·955 Hz) = 2.618e-4 s.
  const high = { ...smallConfig({ samples: 10, seed: 3 }), band_rad_s: [3.14159, 6000] };
  let { page, errors } = await openPage(browser.context, link(high));
  assert.deepStrictEqual(await page.evaluate((c) => window.halfcar.simulate(c, { duration: 10 }), high), cliSimulate(high, ['--duration', '10']));
  await page.click('#tab-ride');
  await page.fill('#ride-duration', '10');
  await page.click('#ride-run');
  await page.waitForSelector('#ride-rms-table');
  assert.equal(await page.isVisible('#ride-err'), false);
  assert.match(await page.textContent('#ride-status'), /steps of 0\.\d+ ms/);
  // A lower edge of 0.005 rad/s needs 4·2π/0.005 = 5027 s of road, beyond the 3600 s cap: the band is named, with the
  // edge that would do (4·2π/3600 = 0.006982 rad/s), in short numbers.
  const low = { ...smallConfig({ samples: 10, seed: 3 }), band_rad_s: [0.005, 502.6548245743669] };
  assert.deepEqual(errors, []);
  await page.close();
  ({ page, errors } = await openPage(browser.context, link(low)));
  await page.click('#tab-ride');
  await page.fill('#ride-duration', '60');
  await page.click('#ride-run');
  await page.waitForSelector('#ride-err:not([hidden])');
  const text = await page.textContent('#ride-err');
  assert.match(text, /^band_rad_s = \[0\.005, .*lower edge.*at least 5027 s.*raise the lower edge to at least 0\.006982 rad\/s \(0\.001112 Hz\)$/);
  assert.doesNotMatch(text, /5026\.5|duration =/);
  // A step asked for is used, as `halfcar simulate --dt`.
  const cfg = rideConfig();
  assert.deepStrictEqual(await page.evaluate((c) => window.halfcar.simulate(c, { duration: 8, dt: 0.002, vehicle: 'mean' }), cfg), cliSimulate(cfg, ['--duration', '8', '--dt', '0.002']));
  assert.deepEqual(errors, []);
  await page.close();
});

// Issue 28: under LHS or Sobol' the simulated sample I is the run's sample I, not the random
// stream's. At N = 1 the exact method's run mean is sample 0's mean square (the CLI's).
test('window.halfcar.simulate under sobol drives the run\'s sample', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const cfg = { parameters: { ms: { cov: 0.2 }, ks1: { cov: 0.2 }, ks2: { cov: 0.2 } }, sampling: 'sobol', samples: 1, method: 'exact', seed: 5 };
  const dir = mkdtempSync(join(tmpdir(), 'halfcar-sim-'));
  const file = join(dir, 'config.json');
  writeFileSync(file, JSON.stringify(cfg));
  let run;
  try {
    run = JSON.parse(execFileSync(ensureCli(), ['run', '--config', file, '--threads', '1'], { encoding: 'utf8' }));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  const got = await page.evaluate((c) => window.halfcar.simulate(c, { duration: 8, vehicle: 0 }), cfg);
  for (const name of ['body', 'pitch', 'seat_accel', 'front_tyre']) {
    const want = Math.sqrt(run.outputs[name].mean);
    const spectral = got.outputs[name].spectral_rms;
    assert.ok(Math.abs(spectral - want) <= 1e-12 * want, `${name}: ${spectral} vs ${want}`);
  }
  assert.ok(Math.abs(got.outputs.body.spectral_rms - 0.0438974) < 1e-7, `${got.outputs.body.spectral_rms}`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the Ride view: Run fills the table and charts, the car moves at 60 frames/s, Pause holds it', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.evaluate((c) => window.halfcar.run(c, { workers: 1 }), rideConfig());
  await page.click('#tab-ride');
  await page.fill('#ride-duration', '60');
  const t0 = Date.now();
  await page.click('#ride-run');
  await page.waitForSelector('#ride-rms-table');
  const elapsed = Date.now() - t0;
  const rows = await page.$$eval('#ride-rms-table tbody tr', (trs) => trs.map((tr) => [...tr.querySelectorAll('th,td')].map((c) => c.textContent)));
  assert.equal(rows.length, 10);
  for (const r of rows) {
    const ratio = Number(r[3]);
    assert.ok(Math.abs(ratio - 1) < 0.01, `${r[0]}: ratio ${ratio}`);
  }
  // The page's table style: rules under the rows, numbers right-aligned, row labels plain and left.
  const style = await page.evaluate(() => {
    const cs = (sel) => getComputedStyle(document.querySelector(`#ride-rms-table ${sel}`));
    return { num: cs('tbody td').textAlign, rule: cs('tbody td').borderBottomStyle, th: [cs('tbody th').textAlign, cs('tbody th').fontWeight] };
  });
  assert.deepEqual(style, { num: 'right', rule: 'solid', th: ['left', '400'] });
  assert.equal(await page.locator('#ride-plots .plot-card').count(), 5);
  // Let it play: a second for the charts' first paint, then two seconds timed.
  await page.waitForTimeout(1000);
  const start = (await page.evaluate(() => window.halfcar._test.rideFrames())).frames;
  await page.waitForTimeout(2000);
  const timed = await page.evaluate(() => window.halfcar._test.rideFrames());
  const intervals = timed.intervals.slice(start);
  const dropped = intervals.filter((f) => f > 25).length;
  const share = dropped / intervals.length;
  console.log(`ride: 60 s at 1 kHz computed in ${timed.computeMs.toFixed(1)} ms (wasm on a worker, with its messages); animation ${intervals.length} frames in 2 s, `
    + `${dropped} over 25 ms (${(100 * share).toFixed(1)} %); click to table ${elapsed} ms`);
  // The target is 50 ms (34.3 ms measured at 2b05693, docs/performance.md). A timed
  // test on a shared machine only guards against a gross regression: on 2026-12-17, under
  // CPU steal that also doubled the last landed build's run-start task, the same code took
  // 88-111 ms, so the bound is 250 ms; the figure is printed for the record.
  assert.ok(timed.computeMs < 250, `computed in ${timed.computeMs} ms`);
  assert.ok(intervals.length >= 100, `${intervals.length} frames in 2 s`);
  assert.ok(share < 0.05, `${dropped} of ${intervals.length} frames dropped`);
  await page.click('#ride-play');
  assert.equal(await page.getAttribute('#ride-play', 'aria-pressed'), 'false');
  const before = await page.evaluate(() => document.getElementById('ride-canvas').toDataURL());
  await page.waitForTimeout(300);
  assert.equal(await page.evaluate(() => document.getElementById('ride-canvas').toDataURL()), before, 'paused: the picture holds');
  await page.click('#ride-step');
  assert.notEqual(await page.evaluate(() => document.getElementById('ride-canvas').toDataURL()), before, 'Step moves it on');
  await page.screenshot({ path: artifact('ride-view.png'), fullPage: false });

  // A second ride while one plays keeps one animation loop: about 60 frames a second, not 120.
  await page.click('#ride-play');
  await page.click('#ride-run');
  await page.waitForTimeout(500);
  const n0 = (await page.evaluate(() => window.halfcar._test.rideFrames())).frames;
  await page.waitForTimeout(1000);
  const perSecond = (await page.evaluate(() => window.halfcar._test.rideFrames())).frames - n0;
  assert.ok(perSecond <= 75, `${perSecond} frames in 1 s: two animation loops`);

  // Bad input: at its field, nothing else lost.
  await page.fill('#ride-duration', '2');
  await page.click('#ride-run');
  await page.waitForSelector('#ride-err:not([hidden])');
  assert.match(await page.textContent('#ride-err'), /duration/);
  assert.equal(await page.locator('#ride-rms-table').count(), 1, 'the last ride stays shown');
  // A decimal comma in an English page: the Calculator's hint, not a contradiction.
  await page.fill('#ride-duration', '6,5');
  await page.click('#ride-run');
  assert.equal(await page.textContent('#ride-err'), 'Duration: “6,5” is not a number — write decimals with a point (6.5)');
  await page.fill('#ride-duration', '20');
  await page.fill('#ride-vehicle', 'front');
  await page.click('#ride-run');
  // The core's refusal comes back from the worker.
  await page.waitForFunction(() => /vehicle/.test(document.querySelector('#ride-err').textContent));
  assert.deepEqual(errors, []);
  await page.close();
});

test('under prefers-reduced-motion the ride does not start by itself', async () => {
  const page = await browser.context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  await page.emulateMedia({ reducedMotion: 'reduce' });
  await page.goto(server.url);
  await page.waitForFunction(() => window.halfcar && window.halfcar.ready);
  await page.evaluate(() => window.halfcar.ready);
  await page.click('#tab-ride');
  await page.fill('#ride-duration', '10');
  await page.click('#ride-run');
  await page.waitForSelector('#ride-rms-table');
  assert.equal(await page.getAttribute('#ride-play', 'aria-pressed'), 'false');
  assert.match(await page.textContent('#ride-caption'), /reduced motion/);
  assert.deepEqual(errors, []);
  await page.close();
});
