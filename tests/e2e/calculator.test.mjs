// The page against the command line: loading, window.halfcar.run, the form,
// worker counts, the paper study, and a screenshot of the results.
//
//   node --test tests/e2e/        (after `make build`; `make test-e2e`)

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { useServerAndBrowser, openPage, cliRun, cliMean, cliPaper, artifact, matchesDisplay, smallConfig } from './helpers.mjs';

let server;
let browser;

useServerAndBrowser((s, b) => {
  server = s;
  browser = b;
});

test('the page loads with no console errors', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  assert.equal(await page.locator('#param-rows tr[data-key]').count(), 12);
  await page.waitForSelector('#mode-shapes svg', { state: 'attached' }); // in the Modes tab, not shown
  assert.equal(await page.locator('#mode-shapes svg').count(), 4);
  assert.equal(await page.locator('#run').isDisabled(), false);
  // The page default: Table 1 means, CoV 0.1 for all, N = 10 000, seed 1, modal, 0.5–80 Hz.
  assert.equal(await page.inputValue('#p-ms-mean'), '1794.4');
  assert.equal(await page.inputValue('#p-l2-cov'), '0.1');
  assert.equal(await page.inputValue('#samples'), '10000');
  assert.equal(await page.inputValue('#seed'), '1');
  assert.equal(await page.inputValue('#band-lo'), '0.5');
  assert.equal(await page.inputValue('#band-hi'), '80');
  assert.equal(await page.isChecked('input[name="method"][value="modal"]'), true);
  assert.match(await page.textContent('#band-lo-rad'), /3\.14159 rad\/s/);
  assert.equal(await page.locator('#notices .notice').count(), 0, 'no notice on a plain load');
  await page.waitForTimeout(300);
  assert.deepEqual(errors, []);
  await page.close();
});

test('window.halfcar.run gives exactly the CLI output, for 1 and 4 workers and both methods', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const modal = smallConfig({ samples: 1700, seed: 7 });
  const cliModal = cliRun(modal);
  const one = await page.evaluate((c) => window.halfcar.run(c, { workers: 1 }), modal);
  const four = await page.evaluate((c) => window.halfcar.run(c, { workers: 4 }), modal);
  assert.deepStrictEqual(one.outputs, cliModal.outputs);
  assert.deepStrictEqual(one, cliModal, 'the whole `halfcar run` JSON');
  assert.deepStrictEqual(four, one, '1 and 4 workers');

  const exact = { ...smallConfig({ samples: 700, seed: 11, method: 'exact' }), band_rad_s: [2, 400], road: { a_b: 2e-5, speed: 30 } };
  const cliExact = cliRun(exact);
  const two = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), exact);
  assert.deepStrictEqual(two, cliExact);

  // A rejected config rejects the promise with the core's message.
  const msg = await page.evaluate(() => window.halfcar.run({ parameters: { ms: { cov: 1.5 } } }).then(() => 'resolved', (e) => e.message));
  assert.match(msg, /parameters\.ms\.cov/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a run through the form shows the CLI numbers (within display rounding)', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.fill('#n-all', '0.05');
  await page.click('#n-all-apply');
  await page.fill('#p-ms-mean', '1700');
  await page.fill('#p-kt2-cov', '0.15');
  await page.fill('#road-speed', '40');
  await page.fill('#band-lo', '1');
  await page.fill('#band-hi', '50');
  await page.check('input[name="method"][value="exact"]');
  await page.fill('#samples', '2000');
  await page.fill('#seed', '42');
  await page.selectOption('#workers', '2');

  // The config the form describes, as the link carries it.
  const hash = await page.evaluate(() => location.hash);
  const shown = JSON.parse(decodeURIComponent(hash.slice('#config='.length)));
  assert.equal(shown.parameters.ms.mean, 1700);
  assert.equal(shown.parameters.kt2.cov, 0.15);
  assert.equal(shown.parameters.l1.cov, 0.05);
  assert.equal(shown.road.speed, 40);
  assert.deepEqual(shown.band_rad_s, [1 * 2 * Math.PI, 50 * 2 * Math.PI]);
  assert.equal(shown.method, 'exact');
  assert.equal(shown.samples, 2000);
  assert.equal(shown.seed, 42);

  await page.click('#run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout: 60000 });
  const cli = cliRun(shown);
  const cells = await page.$$eval('#summary-table tbody:not([data-group="rms"]) td[data-key]', (tds) => tds.map((td) => [td.dataset.key, td.dataset.stat, td.textContent]));
  assert.equal(cells.length, Object.keys(cli.outputs).length * 7, 'every output of the exact method is in the table');
  for (const [key, stat, text] of cells) {
    const want = cli.outputs[key][stat];
    assert.ok(matchesDisplay(text, want, 4), `${key}.${stat}: shown ${text}, CLI ${want}`);
    // One exponent style (8.901e6, 3.037e4, 1.842e-3), whatever the size (front_tyre_load's SE is 3.037e4 here).
    assert.doesNotMatch(text, /e\+/, `${key}.${stat}: ${text}`);
  }
  assert.equal(await page.locator('#summary-table tbody[data-group="damped_mode"]').count(), 1);
  assert.deepEqual(errors, []);
  await page.close();
});

test('close modes: a nearly symmetric car counts its coupled samples as the CLI does, and the page says so', async () => {
  // Two identical quarter cars (I_s = m_s l1 l2, equal axles but for the dampers): bounce and
  // pitch share one frequency, and so do the wheel hops; l1 and m_u2 vary, so some samples
  // are coupled, some blended, some not.
  const mean = { l1: 1.5, l2: 1.5, ms: 1500, Is: 3375, mu1: 100, mu2: 100, ks1: 30000, ks2: 30000, kt1: 200000, kt2: 200000, cs1: 500, cs2: 3000 };
  const cov = { l1: 0.05, mu2: 0.05 };
  const cfg = { parameters: Object.fromEntries(Object.entries(mean).map(([k, v]) => [k, { mean: v, cov: cov[k] || 0 }])), samples: 1200, seed: 5 };
  const cli = cliRun(cfg);
  assert.ok(cli.modal_coupled > 0 && cli.modal_coupled < Math.min(cfg.samples, 1000), `coupled ${cli.modal_coupled}`);
  const { page, errors } = await openPage(browser.context, `${server.url}#config=${encodeURIComponent(JSON.stringify(cfg))}`);
  assert.deepStrictEqual(await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg), cli);
  await page.waitForFunction(() => /Close modes: the modal method keeps modes 1 and 2/.test(document.querySelector('#mean-tables').textContent));
  await page.click('#run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout: 60000 });
  const notes = await page.textContent('#run-notes');
  assert.ok(notes.includes(`${cli.modal_coupled} samples had natural frequencies so close that the modal method kept them coupled`), notes);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the paper study: 14 rows equal `halfcar paper`, Tables 2 and 3 rendered', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.click('#tab-study');
  const rows = await page.evaluate(() => window.halfcar.study({ samples: 400, seed: 3 }, { workers: 2 }));
  const cli = cliPaper(['--samples', '400', '--seed', '3']);
  assert.equal(rows.length, 14);
  assert.deepEqual(rows.map((r) => r.varied), cli.rows.map((r) => r.varied));
  for (let i = 0; i < rows.length; i += 1) {
    assert.deepStrictEqual(rows[i].summary.outputs, cli.rows[i].outputs, `row ${rows[i].varied}`);
  }
  assert.equal(await page.locator('#table2-table tbody tr').count(), 12, 'Table 2 has no c_s rows');
  assert.equal(await page.locator('#table3-table tbody tr').count(), 14);
  assert.equal(await page.locator('#table3-table .badge.unknown').count(), 14 * 8, 'Table 3 cells: units unknown');
  const t2cells = await page.locator('#table2-table td.cell').count();
  const coloured = await page.locator('#table2-table td.cell.ok, #table2-table td.cell.warn, #table2-table td.cell.bad').count();
  assert.equal(t2cells, 12 * 8);
  assert.equal(coloured, t2cells, 'every Table 2 cell has a Δ class');
  assert.equal(await page.getAttribute('a:has-text("validation notes")', 'href'), 'validation.html');
  // With 1 worker every row is a whole unit; with 4 the last 3 rows are handed out batch by batch
  // and merged on the main thread: the same numbers either way.
  for (const workers of [1, 4]) {
    const again = await page.evaluate((w) => window.halfcar.study({ samples: 400, seed: 3 }, { workers: w }), workers);
    for (let i = 0; i < again.length; i += 1) {
      assert.deepStrictEqual(again[i].summary.outputs, cli.rows[i].outputs, `${workers} worker(s), row ${again[i].varied}`);
    }
  }
  assert.equal(await page.locator('#table3-table tbody tr').count(), 14, 'the tables hold the last study only');
  assert.deepEqual(errors, []);
  await page.close();
});

test('the study as one pool job: cancel mid-way, a crashing worker during it, then the CLI numbers', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.click('#tab-study');
  // Rows long enough (~0.3 s each per worker) for the progress inside a row to show before any
  // row is done; cancel then: the text says how many rows were done, nothing is thrown at the
  // page, and the workers busy with a row are restarted instead of finishing it.
  const cancelled = await page.evaluate(async () => {
    const p = window.halfcar.study({ samples: 100000, seed: 5 }, { workers: 2 });
    const started = performance.now();
    let progress = 0;
    while (performance.now() - started < 5000 && progress === 0) {
      await new Promise((r) => setTimeout(r, 20));
      progress = document.querySelector('#study-progress').value;
    }
    const rowsShown = document.querySelectorAll('#table3-table tbody tr').length;
    window.halfcar.cancel();
    let outcome;
    try { await p; outcome = 'finished'; } catch (e) { outcome = e && e.cancelled ? 'cancelled' : String(e); }
    return { outcome, progress, rowsShown, pool: window.halfcar._test.poolInfo() };
  });
  assert.equal(cancelled.outcome, 'cancelled');
  assert.ok(cancelled.progress > 0 && cancelled.progress < 200000, `progress within the first rows: ${cancelled.progress}`);
  assert.equal(cancelled.rowsShown, 0, 'no row was done when the progress first moved');
  assert.equal(cancelled.pool.inflight, 0, 'the busy workers were restarted, nothing left in flight');
  assert.match(await page.textContent('#study-progress-text'), /^Cancelled after \d+ of 14 rows\.$/);
  // A worker that crashes during the study: replaced, its batch retried, rows still exact and in order.
  const rows = await page.evaluate(() => {
    window.halfcar._test.crashNextBatch();
    return window.halfcar.study({ samples: 700, seed: 9 }, { workers: 2 });
  });
  const cli = cliPaper(['--samples', '700', '--seed', '9']);
  assert.deepEqual(rows.map((r) => r.varied), cli.rows.map((r) => r.varied));
  for (let i = 0; i < rows.length; i += 1) {
    assert.deepStrictEqual(rows[i].summary.outputs, cli.rows[i].outputs, `row ${rows[i].varied}`);
  }
  assert.match(await page.textContent('#notices'), /simulated worker crash/);
  assert.equal(await page.locator('#table3-table tbody tr').count(), 14);
  assert.deepEqual(errors.filter((e) => !/simulated worker crash/.test(e)), []);
  await page.close();
});

test('consecutive runs reuse the histogram plots and tables (same outputs) and show the new data', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const a = smallConfig({ samples: 1200, seed: 31 });
  const b = smallConfig({ samples: 30000, seed: 32 }); // long enough to look at the tables before its first draw
  await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), a);
  await page.waitForSelector('#psd-section:not([hidden]) canvas', { timeout: 30000 });
  const firstCanvas = await page.evaluateHandle(() => document.querySelector('#histograms canvas'));
  const firstTables = await page.evaluateHandle(() => [document.querySelector('#summary-table'), document.querySelector('#fosm-table')]);
  // What the tables show as the next run starts (before its first draw), and when it is done.
  const { got, atStart } = await page.evaluate(async (c) => {
    const p = window.halfcar.run(c, { workers: 2 });
    await new Promise((r) => setTimeout(r, 0)); // the run has started (its tables are set up), no batch is back yet
    const text = (sel) => document.querySelector(sel).textContent;
    const atStart = {
      summary: text('#summary-table td[data-key="body"][data-stat="mean"]'),
      mc: text('#fosm-table td[data-mc-key="body"][data-mc-stat="mean"]'),
      fosm: text('#fosm-table td[data-fosm-key="body"][data-fosm-stat="mean"] .fosm-value'),
      // The previous PSDs stay in place, dimmed (hiding them would shift the page below).
      psdShown: !document.querySelector('#psd-section').hidden && !document.querySelector('#psd-plot').hidden,
      psdDimmed: document.querySelector('#psd-plot').classList.contains('stale'),
    };
    return { got: await p, atStart };
  }, b);
  const cli = cliRun(b);
  assert.deepStrictEqual(got, cli);
  assert.deepEqual({ summary: atStart.summary, mc: atStart.mc }, { summary: '—', mc: '—' }, 'the kept tables are emptied for the new run');
  assert.notEqual(atStart.fosm, '—', 'the FOSM estimates are there from the start');
  assert.deepEqual({ shown: atStart.psdShown, dimmed: atStart.psdDimmed }, { shown: true, dimmed: true }, 'the previous PSDs, dimmed');
  await page.waitForFunction(() => !document.querySelector('#psd-plot').classList.contains('stale'), null, { timeout: 30000 });
  assert.match(await page.textContent('#psd-note'), /over the first 500 samples/, 'this run\'s PSDs');
  assert.equal(await page.evaluate((el) => el.isConnected, firstCanvas), true, 'the same plot instances, not rebuilt');
  assert.deepEqual(await page.evaluate(([s, f]) => [s.isConnected, f.isConnected], firstTables), [true, true], 'the same tables');
  const cells = await page.$$eval('#summary-table tbody:not([data-group="rms"]) td[data-key]', (tds) => tds.map((td) => [td.dataset.key, td.dataset.stat, td.textContent]));
  assert.equal(cells.length, Object.keys(cli.outputs).length * 7);
  for (const [key, stat, text] of cells) assert.ok(matchesDisplay(text, cli.outputs[key][stat], 4), `${key}.${stat}: shown ${text}, CLI ${cli.outputs[key][stat]}`);
  const mc = await page.$$eval('#fosm-table td[data-mc-key]', (tds) => tds.map((td) => [td.dataset.mcKey, td.dataset.mcStat, td.textContent]));
  for (const [key, stat, text] of mc) assert.ok(matchesDisplay(text, cli.outputs[key][stat]), `FOSM table, MC ${key}.${stat}: shown ${text}`);
  assert.equal(await page.locator('#histograms canvas').count(), Object.keys(cli.outputs).length, 'a histogram per output');
  assert.equal(await page.evaluate(() => document.querySelector('#histograms').classList.contains('stale')), false, 'not dimmed once the new data is drawn');
  // A different method rebuilds the grid (8 more outputs: the exact damped modes).
  await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), smallConfig({ samples: 1000, seed: 33, method: 'exact' }));
  assert.equal(await page.evaluate((el) => el.isConnected, firstCanvas), false);
  assert.deepEqual(await page.evaluate(([s, f]) => [s.isConnected, f.isConnected], firstTables), [false, false], 'new tables for the new outputs');
  assert.equal(await page.locator('#summary-table tbody[data-group="damped_mode"]').count(), 1);
  assert.ok(await page.locator('#histograms canvas').count() > Object.keys(cli.outputs).length);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a screenshot of the results', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.click('#run'); // the page default: N = 10 000
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout: 90000 });
  await page.waitForSelector('#psd-section:not([hidden]) canvas', { timeout: 30000 });
  const nOutputs = Object.keys(cliRun(smallConfig({ samples: 1, seed: 1 })).outputs).length; // the modal method's outputs
  assert.equal(await page.locator('#histograms canvas').count(), nOutputs, 'a histogram per output');
  await page.evaluate(() => { document.querySelector('.inputs').scrollTop = 0; window.scrollTo(0, 0); });
  await page.screenshot({ path: artifact('results.png'), fullPage: true });

  // Exports: the results JSON is what window.halfcar.run gives; the CSV has every output.
  const cfg = await page.evaluate(() => JSON.parse(decodeURIComponent(location.hash.slice('#config='.length))));
  const [json] = await Promise.all([page.waitForEvent('download'), page.click('#export-json')]);
  const exported = JSON.parse(await readFile(await json.path(), 'utf8'));
  assert.deepStrictEqual(exported, cliRun(cfg));
  const [csv] = await Promise.all([page.waitForEvent('download'), page.click('#export-csv')]);
  const lines = (await readFile(await csv.path(), 'utf8')).trim().split('\n');
  assert.equal(lines.length, 10001);
  assert.equal(lines[0].split(',')[0], 'sample');
  assert.deepEqual(lines[0].split(',').slice(1).sort(), Object.keys(exported.outputs).sort());
  const [conf] = await Promise.all([page.waitForEvent('download'), page.click('#export-config')]);
  assert.deepStrictEqual(JSON.parse(await readFile(await conf.path(), 'utf8')), exported.config);

  // The HTML report (when the wasm build has renderReport) and its import.
  if (await page.isVisible('#export-report')) {
    const [rep] = await Promise.all([page.waitForEvent('download'), page.click('#export-report')]);
    const html = await readFile(await rep.path(), 'utf8');
    assert.match(html, /^\s*<!doctype html/i);
    await page.fill('#samples', '77');
    await page.setInputFiles('#import-file', { name: 'report.html', mimeType: 'text/html', buffer: Buffer.from(html) });
    await page.waitForFunction(() => document.querySelector('#samples').value === '10000');
    assert.match(await page.textContent('#notices'), /the config of a report/);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('every mean square also as r.m.s. (the CLI\'s rms), and the band\'s effect in numbers', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const cfg = smallConfig({ samples: 800, seed: 11 });
  const got = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  const cli = cliRun(cfg);
  assert.deepStrictEqual(got.rms, cli.rms);
  assert.equal(await page.locator('#summary-table tbody[data-group="rms"] tr[data-key]').count(), Object.keys(cli.rms).length);
  for (const [key, stats] of Object.entries(cli.rms)) {
    // The r.m.s. of a_v² is a_v (ride_av); the others are KEY_rms.
    const row = key === 'ride_av_sq' ? 'ride_av' : `${key}_rms`;
    for (const stat of ['mean', 'std', 'p50']) {
      const shown = await page.textContent(`#summary-table td[data-key="${row}"][data-stat="${stat}"]`);
      assert.ok(matchesDisplay(shown, stats[stat], 4), `${key} r.m.s. ${stat}: ${shown} vs ${stats[stat]}`);
    }
  }
  // The band's effect, from the core's mean vehicle of this run.
  await page.waitForSelector('#band-effect:not([hidden])');
  const text = await page.textContent('#band-effect');
  const mean = cliMean(cfg);
  const ratio = (key) => Number(mean.band_effect.ratio[key].toPrecision(4));
  assert.match(text, /lower edge halved \(0\.500 → 0\.250 Hz\)/);
  assert.ok(text.includes(`×${ratio('body').toPrecision(4)} (body bounce)`), text);
  assert.ok(mean.band_effect.ratio.body > 1.1 && Math.abs(mean.band_effect.ratio.front_tyre_load - 1) < 0.01);
  assert.deepEqual(errors, []);
  await page.close();
});

// A band up to 6000 rad/s (955 Hz) takes the displacement PSDs down to ~1e-29 m²/(rad/s):
// uPlot's own log-axis ticks never ended below 1e-25 ("Invalid array length" on every
// redraw, the PSD chart empty). The PSD axis now places its own decade ticks.
test('the PSD chart of a band up to 6000 rad/s draws, with decade ticks, and throws nothing', async () => {
  const cfg = { ...smallConfig({ samples: 200, seed: 3 }), band_rad_s: [3.14159, 6000] };
  const { page, errors } = await openPage(browser.context, `${server.url}#config=${encodeURIComponent(JSON.stringify(cfg))}`);
  await page.click('#run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout: 60000 });
  await page.locator('#psd-plot').scrollIntoViewIfNeeded();
  for (const tab of ['#tab-sens', '#tab-calc']) await page.click(tab);
  await page.locator('#psd-plot').scrollIntoViewIfNeeded();
  await page.waitForFunction(() => {
    const c = document.querySelector('#psd-plot canvas');
    if (!c || c.width === 0) return false;
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0 && d[i] < 60 && d[i + 1] < 60 && d[i + 2] < 60) return true; // the black mean-vehicle line
    return false;
  }, null, { timeout: 10000 });
  assert.deepEqual(errors, []);
  await page.close();
});
