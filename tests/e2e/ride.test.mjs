// The ride on a real road (issue 17), the page against the command line:
// a run on an ISO 8608 class with the rear wheel on the front's track and
// the seat ahead of the CG, bit for bit; the speed sweep (window.halfcar.sweep
// and the view's Run, its JSON and its report) against `halfcar sweep` and
// `halfcar report --speeds`; the class selector and the A_b it means; bad
// input at its field; the comfort verdict; the single file's sweep; and
// screenshots at 1280×720 and 390 px.
//
//   make build && cargo build --release && node --test tests/e2e/ride.test.mjs
//   (the single-file test needs `make dist`)

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { ROOT, useServerAndBrowser, openPage, cliRun, ensureCli, artifact, matchesDisplay, smallConfig } from './helpers.mjs';

let server;
let browser;

useServerAndBrowser((s, b) => {
  server = s;
  browser = b;
});

/** The ride config of the issue: class C, the rear wheel on the front's track, 20 m/s, the seat 0.5 m ahead of the CG. */
const rideConfig = (o = {}) => ({ ...smallConfig({ samples: 1300, seed: 17, ...o }), road: { class: 'C', rear_input: 'delayed', speed: 20 }, seat: { x: 0.5 } });

/** `halfcar ARGS… --config FILE` for `config` (FILE a temporary file); the output as text. */
function cli(config, args) {
  const dir = mkdtempSync(join(tmpdir(), 'halfcar-ride-'));
  const file = join(dir, 'config.json');
  writeFileSync(file, JSON.stringify(config));
  try {
    return execFileSync(ensureCli(), [...args.slice(0, 1), '--config', file, ...args.slice(1)], { encoding: 'utf8', maxBuffer: 256 << 20, cwd: dir });
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}
const cliSweep = (config, speeds) => JSON.parse(cli(config, ['sweep', '--speeds', speeds, '--json']));

/** `halfcar report --speeds … --date DATE`: the sweep report as the CLI writes it. */
function cliSweepReport(config, speeds, date) {
  const dir = mkdtempSync(join(tmpdir(), 'halfcar-ride-'));
  const file = join(dir, 'config.json');
  const out = join(dir, 'sweep.html');
  writeFileSync(file, JSON.stringify(config));
  try {
    execFileSync(ensureCli(), ['report', '--config', file, '--speeds', speeds, '--date', date, '--out', out], { encoding: 'utf8' });
    return readFileSync(out, 'utf8');
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

/** The page has no horizontal scroll: everything fits the viewport's width. */
async function fitsWidth(page) {
  return page.evaluate(() => document.scrollingElement.scrollWidth <= window.innerWidth + 1);
}

test('a run on class C, rear wheel delayed, seat 0.5 m ahead: the page gives the CLI\'s JSON bit for bit, with its comfort verdict', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const cfg = rideConfig();
  const want = cliRun(cfg);
  assert.ok(want.comfort && want.comfort.ride_av, 'the CLI prints the comfort object');
  const one = await page.evaluate((c) => window.halfcar.run(c, { workers: 1 }), cfg);
  assert.deepStrictEqual(one, want, 'the whole `halfcar run` JSON, 1 worker');
  const two = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  assert.deepStrictEqual(two, want, '2 workers');
  const exact = rideConfig({ samples: 600, seed: 5, method: 'exact' });
  assert.deepStrictEqual(await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), exact), cliRun(exact), 'exact method');

  // The form shows the run's inputs: class C chosen, its A_b, delayed, the seat.
  await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  assert.equal(await page.inputValue('#road-class'), 'C');
  assert.equal(await page.isChecked('input[name="rear_input"][value="delayed"]'), true);
  assert.equal(await page.inputValue('#seat-x'), '0.5');

  // The verdict as the core wrote it, each band's share as the CLI's (display rounding of a per cent).
  await page.waitForSelector('#comfort-section:not([hidden])');
  assert.equal(await page.textContent('#comfort-verdict'), want.comfort.ride_av.verdict);
  const rows = await page.$$eval('#comfort-table tbody tr', (trs) => trs.map((tr) => ({
    reaction: tr.querySelector('th').textContent, share: Number(tr.querySelector('.share-text').dataset.share), text: tr.querySelector('.share-text').textContent,
  })));
  assert.deepEqual(rows.map((r) => r.reaction), want.comfort.ride_av.bands.map((b) => b.reaction));
  rows.forEach((r, i) => {
    const share = want.comfort.ride_av.bands[i].share;
    assert.equal(r.share, share, `${r.reaction}: the core's share`);
    const pct = Number(r.text.replace(/[<\s%]/g, ''));
    assert.ok(r.text.startsWith('<') ? share * 100 < 0.1 : Math.abs(pct - share * 100) <= 0.05 * Math.max(1, share * 100), `${r.reaction}: ${r.text} for ${share}`);
  });
  // The weighted rows say their band.
  assert.match(await page.textContent('#ride-note'), /integrated over this run's band, 0\.5–80 Hz/);
  assert.match(await page.textContent('#ride-note'), /0\.5 m ahead of the CG/);
  // The ride rows are in the table with the CLI's numbers (display rounding).
  for (const [key, stats] of [['seat_accel_wk_rms', want.rms.seat_accel_wk], ['ride_av', want.rms.ride_av_sq], ['pitch_accel_we_rms', want.rms.pitch_accel_we], ['seat_accel_wk', want.outputs.seat_accel_wk]]) {
    const text = await page.textContent(`#summary-table td[data-key="${key}"][data-stat="mean"]`);
    assert.ok(matchesDisplay(text, stats.mean, 4), `${key}: shown ${text}, CLI ${stats.mean}`);
  }
  // The PSD note explains the wheelbase filter's notches.
  await page.waitForFunction(() => /wheelbase filter/.test(document.querySelector('#psd-note').textContent), null, { timeout: 30000 });
  assert.deepEqual(errors, []);
  await page.close();
});

test('window.halfcar.sweep gives `halfcar sweep --json` bit for bit; the view\'s Run, its JSON and its report are the CLI\'s', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const cfg = rideConfig({ samples: 1100 });
  const want = cliSweep(cfg, '10:30:3');
  assert.deepEqual(want.speeds, [10, 20, 30]);
  const one = await page.evaluate((c) => window.halfcar.sweep(c, { speeds: { lo: 10, hi: 30, n: 3 }, workers: 1 }), cfg);
  assert.deepStrictEqual(one, want, 'the whole `halfcar sweep --json` document, 1 worker');
  const two = await page.evaluate((c) => window.halfcar.sweep(c, { speeds: { lo: 10, hi: 30, n: 3 }, workers: 2 }), cfg);
  assert.deepStrictEqual(two, want, '2 workers');
  // Each run is the run at its speed.
  assert.deepStrictEqual(want.runs[1].rms, cliRun({ ...cfg, road: { ...cfg.road, speed: 20 } }).rms);

  // Refused as the CLI refuses, nothing coerced.
  const bad = await page.evaluate((c) => Promise.all([
    window.halfcar.sweep(c, { speeds: { lo: 0, hi: 30, n: 3 } }).then(() => 'resolved', (e) => `${e.field}: ${e.message}`),
    window.halfcar.sweep(c, { speeds: { lo: 10, hi: 30, n: 201 } }).then(() => 'resolved', (e) => `${e.field}: ${e.message}`),
    window.halfcar.sweep(c, { speeds: { lo: '10', hi: 30, n: 3 } }).then(() => 'resolved', (e) => e.message),
    window.halfcar.sweep({ ...c, seat: { x: 9 } }, { speeds: { lo: 10, hi: 30, n: 3 } }).then(() => 'resolved', (e) => `${e.field}: ${e.message}`),
  ]), cfg);
  assert.match(bad[0], /^speeds: .*LO must be a number > 0/);
  assert.match(bad[1], /^speeds: .*from 2 to 200/);
  // The core's options reader (callOptions), as for every call's options.
  assert.match(bad[2], /^speeds\.lo = "10" \(text\): must be a number$/);
  assert.match(bad[3], /^seat\.x: /);

  // The view: the form's inputs at 10, 15, …, 30 m/s through the Run button.
  const viewCfg = rideConfig({ samples: 900, seed: 4 });
  await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), viewCfg);
  await page.click('#tab-sweep');
  await page.fill('#sweep-lo', '10');
  await page.fill('#sweep-hi', '30');
  await page.fill('#sweep-n', '5');
  assert.match(await page.textContent('#sweep-cost'), /5 runs of 900 samples: 4\u202f500 samples in all/);
  await page.click('#sweep-run');
  await page.waitForFunction(() => /^Done: 5 speeds/.test(document.querySelector('#sweep-progress-text').textContent), null, { timeout: 120000 });
  const viewWant = cliSweep(viewCfg, '10:30:5');
  assert.equal(await page.locator('#sweep-plots canvas').count() >= 2, true, 'the two default charts');
  assert.deepEqual(await page.$$eval('#sweep-plots figure', (fs) => fs.map((f) => f.dataset.key)), ['seat_accel_wk_rms', 'ride_av']);
  const cells = await page.$$eval('#sweep-table-el tbody tr', (trs) => trs.map((tr) => [tr.dataset.speed, tr.querySelector('td[data-key="ride_av"]').firstChild.textContent, tr.querySelector('.verdict-cell').textContent]));
  assert.equal(cells.length, 5);
  cells.forEach(([speed, mean, verdict], i) => {
    assert.equal(Number(speed), viewWant.speeds[i]);
    assert.ok(matchesDisplay(mean, viewWant.runs[i].rms.ride_av_sq.mean, 4), `ride_av at ${speed}: ${mean}`);
    assert.equal(verdict, viewWant.runs[i].comfort.ride_av.verdict);
  });
  // The verdicts across speeds in one sentence, the CLI's (issue 29).
  assert.match(viewWant.comfort_reading, /^The comfort verdict (is|goes from) “/);
  assert.equal(await page.textContent('#sweep-reading'), viewWant.comfort_reading);
  assert.equal(await page.isVisible('#sweep-reading'), true);
  // Another output, chosen after the run, is drawn from the same summaries.
  await page.check('#sweep-outputs input[value="body_accel_rms"]');
  assert.equal(await page.locator('#sweep-plots figure[data-key="body_accel_rms"] canvas').count(), 1);

  const [json] = await Promise.all([page.waitForEvent('download'), page.click('#sweep-json')]);
  assert.deepStrictEqual(JSON.parse(readFileSync(await json.path(), 'utf8')), viewWant, 'the downloaded JSON is the CLI\'s');
  assert.match(json.suggestedFilename(), /^halfcar-sweep-10-30-5speeds-N900-seed4\.json$/);
  const [rep] = await Promise.all([page.waitForEvent('download'), page.click('#sweep-report')]);
  const html = readFileSync(await rep.path(), 'utf8');
  const date = /\d{4}-\d\d-\d\d \d\d:\d\d:\d\d UTC/.exec(html);
  assert.ok(date, 'the report carries its date');
  assert.equal(html, cliSweepReport(viewCfg, '10:30:5', date[0]), 'the sweep report is `halfcar report --speeds`, byte for byte');
  assert.match(html, /<svg/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the class selector: a class gives road.class and shows its A_b; a free A_b shows its class', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  // The paper's A_b: Gd(n0) = A_b/(π n0²) = 1.4e-5/(π·0.01) = 445.6e-6 m³, in class C (128–512e-6).
  assert.match(await page.textContent('#road-class-info'), /A_?b = 1\.4e-5 m lies in ISO 8608 class C \(Gd\(n₀\) = 446·10⁻⁶ m³\)/);
  await page.selectOption('#road-class', 'C');
  // Class C: Gd(n0) = 256e-6 m³ (the geometric mean), A_b = π·0.1²·256e-6 = 8.0425e-6 m.
  const aB = Math.PI * 0.01 * 256e-6;
  const shown = await page.textContent('#road-a_b-class');
  assert.ok(matchesDisplay(shown, aB, 4), `class C's A_b: ${shown}, want ${aB}`);
  assert.equal(await page.isVisible('#road-a_b'), false, 'the free A_b field is hidden');
  assert.match(await page.textContent('#road-class-info'), /class C \(Gd\(n₀\) = 256·10⁻⁶ m³\): the class's geometric mean \(w = 2; the class spans 128·10⁻⁶ m³ to 512·10⁻⁶ m³\)/);
  const hash = JSON.parse(decodeURIComponent(await page.evaluate(() => location.hash.slice('#config='.length))));
  assert.equal(hash.road.class, 'C');
  assert.equal('a_b' in hash.road, false, 'no road.a_b with a class');
  // Class A starts at 0; H has no upper limit.
  await page.selectOption('#road-class', 'A');
  assert.match(await page.textContent('#road-class-info'), /spans up to 32·10⁻⁶ m³/);
  await page.selectOption('#road-class', 'H');
  assert.match(await page.textContent('#road-class-info'), /spans from 131072·10⁻⁶ m³ up/);
  // Back to free: the field is back with the value it had.
  await page.selectOption('#road-class', '');
  assert.equal(await page.isVisible('#road-a_b'), true);
  assert.equal(await page.inputValue('#road-a_b'), '1.4e-5');
  await page.fill('#road-a_b', '1e-4'); // Gd(n0) = 1e-4/(π·0.01) = 3183e-6 m³: class E (2048–8192e-6)
  assert.match(await page.textContent('#road-class-info'), /lies in ISO 8608 class E \(Gd\(n₀\) = 3183·10⁻⁶ m³\)/);
  // The rear input goes into the config.
  await page.check('input[name="rear_input"][value="delayed"]');
  const h2 = JSON.parse(decodeURIComponent(await page.evaluate(() => location.hash.slice('#config='.length))));
  assert.equal(h2.road.rear_input, 'delayed');
  assert.equal(h2.road.a_b, 1e-4);
  assert.deepEqual(errors, []);
  await page.close();
});

test('bad input at its field: an unknown class or a seat off the wheelbase from a link, a seat typed outside, bad speeds', async () => {
  const link = (cfg) => `${server.url}#config=${encodeURIComponent(JSON.stringify(cfg))}`;
  let { page, errors } = await openPage(browser.context, link({ samples: 1234, road: { class: 'Z', speed: 20 } }));
  await page.waitForSelector('#road-class-err:not([hidden])');
  assert.match(await page.textContent('#road-class-err'), /^Road class: “Z” — must be one of A, B, C, D, E, F, G, H$/);
  assert.equal(await page.getAttribute('#road-class', 'aria-invalid'), 'true');
  assert.equal(await page.inputValue('#samples'), '1234', 'the rest of the link is loaded');
  assert.equal(await page.inputValue('#road-speed'), '20');
  assert.match(await page.textContent('#error-summary'), /Road class/);
  // Choosing a class clears it.
  await page.selectOption('#road-class', 'D');
  assert.equal(await page.isVisible('#road-class-err'), false);
  assert.equal(await page.locator('#road-class option[data-unknown]').count(), 1, 'the link\'s value stays a choice until another link');
  assert.deepEqual(errors, []);
  await page.close();

  ({ page, errors } = await openPage(browser.context, link({ seed: 77, seat: { x: 5 } })));
  await page.waitForSelector('#seat-x-err:not([hidden])');
  assert.equal(await page.inputValue('#seat-x'), '5');
  assert.equal(await page.inputValue('#seed'), '77');
  assert.match(await page.textContent('#seat-x-err'), /^Seat position x: 5 m — must lie on the mean vehicle's wheelbase, from −1\.716 m \(the rear axle, −l2\) to 1\.271 m \(the front axle, l1\)$/);
  // Typed: inside is fine, outside is refused at the field; Run refuses and focuses it.
  await page.fill('#seat-x', '-0.8');
  assert.equal(await page.isVisible('#seat-x-err'), false);
  await page.fill('#seat-x', '-1.8');
  assert.match(await page.textContent('#seat-x-err'), /^Seat position x: -1\.8 m — must lie on the mean vehicle's wheelbase/);
  await page.click('#run', { force: true }); // aria-disabled: Run refuses, and says why
  assert.equal(await page.evaluate(() => document.activeElement.id), 'seat-x');

  // Bad speeds in the sweep view: at the speed fields, and Run does not start.
  await page.fill('#seat-x', '0');
  await page.click('#tab-sweep');
  await page.fill('#sweep-lo', '0');
  await page.waitForSelector('#sweep-speeds-err:not([hidden])');
  assert.match(await page.textContent('#sweep-speeds-err'), /^Speeds 0 to 30 m\/s, N = 5: the lowest speed must be a number > 0 \(m\/s\)$/);
  await page.fill('#sweep-lo', '30');
  await page.fill('#sweep-hi', '10');
  assert.equal(await page.textContent('#sweep-speeds-err'), 'Speeds 30 to 10 m/s, N = 5: the highest speed must be a number above 30 m/s, the lowest speed');
  await page.fill('#sweep-hi', '30');
  await page.fill('#sweep-lo', '10');
  await page.fill('#sweep-n', '2.5');
  assert.match(await page.textContent('#sweep-speeds-err'), /Speeds N: 2\.5 is not a whole number/);
  await page.click('#sweep-run');
  assert.equal(await page.textContent('#sweep-progress-text'), 'Not run yet.');
  await page.fill('#sweep-n', '3');
  assert.equal(await page.isVisible('#sweep-speeds-err'), false);
  assert.deepEqual(errors, []);
  await page.close();
});

test('screenshots: the road and seat, the comfort verdict and the sweep fit 1280×720 and a 390 px phone', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const cfg = rideConfig({ samples: 800 });
  await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  for (const [w, h, tag] of [[1280, 720, 'projector'], [390, 844, 'phone']]) {
    await page.setViewportSize({ width: w, height: h });
    await page.click('#tab-calc');
    await page.locator('#road-class').scrollIntoViewIfNeeded();
    assert.ok(await fitsWidth(page), `${tag}: no sideways scroll on the calculator`);
    await page.screenshot({ path: artifact(`ride-road-${tag}.png`) });
    await page.locator('#comfort-section').scrollIntoViewIfNeeded();
    await page.screenshot({ path: artifact(`ride-comfort-${tag}.png`) });
  }
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.evaluate((c) => window.halfcar.sweep(c, { speeds: { lo: 5, hi: 35, n: 4 }, workers: 2 }), cfg);
  await page.click('#tab-sweep');
  for (const [w, h, tag] of [[1280, 720, 'projector'], [390, 844, 'phone']]) {
    await page.setViewportSize({ width: w, height: h });
    await page.waitForTimeout(300); // the charts follow the width
    assert.ok(await fitsWidth(page), `${tag}: no sideways scroll on the sweep view`);
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.screenshot({ path: artifact(`ride-sweep-${tag}.png`) });
    await page.locator('#sweep-plots').scrollIntoViewIfNeeded();
    await page.screenshot({ path: artifact(`ride-sweep-plots-${tag}.png`) });
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('the single file (dist/halfcar.html) from file://: the ride run and the sweep equal the CLI', { skip: !existsSync(join(ROOT, 'dist', 'halfcar.html')) && 'run `make dist` first' }, async () => {
  const { page, errors } = await openPage(browser.context, pathToFileURL(join(ROOT, 'dist', 'halfcar.html')).href);
  const cfg = rideConfig({ samples: 700 });
  assert.deepStrictEqual(await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg), cliRun(cfg));
  assert.deepStrictEqual(await page.evaluate((c) => window.halfcar.sweep(c, { speeds: { lo: 10, hi: 30, n: 3 }, workers: 2 }), cfg), cliSweep(cfg, '10:30:3'));
  const info = await page.evaluate(() => window.halfcar._test.poolInfo());
  assert.equal(info.mainThread, false, 'on its Blob workers');
  await page.click('#tab-sweep');
  await page.fill('#sweep-n', '4');
  await page.click('#sweep-run');
  await page.waitForFunction(() => /^Done: 4 speeds/.test(document.querySelector('#sweep-progress-text').textContent), null, { timeout: 120000 });
  assert.equal(await page.locator('#sweep-table-el tbody tr').count(), 4);
  assert.ok(await page.locator('#sweep-plots canvas').count() >= 2);
  assert.deepEqual(errors, []);
  await page.close();
});
