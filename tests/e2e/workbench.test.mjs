// The Calculator as a workbench: two designs compared (the numbers checked
// against two CLI runs, the report against `halfcar report --baseline`),
// results restored from files, results that never look current when they
// are not, errors in the form's words, the keyboard, the print, the paper
// study's reasons, and screenshots of every view at 1280×720, 1440×900 and
// 390×844 (tests/e2e/artifacts/workbench-*.png).
//
//   make build && cargo build --release && node --test tests/e2e/workbench.test.mjs

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { useServerAndBrowser, openPage, launchBrowser, cliRun, cliPaper, ensureCli, artifact, matchesDisplay, showResults } from './helpers.mjs';

let server;
let browser;

useServerAndBrowser((s, b) => {
  server = s;
  browser = b;
});

const done = (page, timeout = 90000) =>
  page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout });

/** The config in the address bar. */
const hashConfig = (page) => page.evaluate(() => JSON.parse(decodeURIComponent(location.hash.slice('#config='.length))));

/** A signed compact number as the comparison shows it ("+1.234e-4", "−0.5", "0") as a number. */
const shownNumber = (t) => Number(t.replace('−', '-').replace('+', '').replace(/\s*%$/, ''));

function tmpFile(name, text) {
  const dir = mkdtempSync(join(tmpdir(), 'halfcar-wb-'));
  const file = join(dir, name);
  writeFileSync(file, text);
  return { file, cleanup: () => rmSync(dir, { recursive: true, force: true }) };
}

/** `halfcar report` of `config` with `extra` arguments, the file's text. */
function cliReport(config, name, extra = []) {
  const cfg = tmpFile('config.json', JSON.stringify(config));
  try {
    const out = artifact(`${name}.html`);
    execFileSync(ensureCli(), ['report', '--config', cfg.file, '--out', out, '--date', 'd', ...extra], { encoding: 'utf8' });
    return readFileSync(out, 'utf8');
  } finally {
    cfg.cleanup();
  }
}

function embedded(html) {
  const m = /<script type="application\/json" id="halfcar-data">([\s\S]*?)<\/script>/.exec(html);
  assert.ok(m, 'the report embeds its data');
  return JSON.parse(m[1]);
}

async function download(page, selector) {
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
  return { name: dl.suggestedFilename(), text: readFileSync(await dl.path(), 'utf8') };
}

test('keep as baseline, a stiffer rear damper: the comparison is the difference of two CLI runs, the report the CLI\'s', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.fill('#samples', '2000');
  await page.click('#run');
  await done(page);
  const base = await hashConfig(page);
  assert.equal(await page.isDisabled('#pin-baseline'), false);
  await page.click('#pin-baseline');
  assert.equal(await page.isVisible('#compare-section'), true);
  assert.match(await page.textContent('#compare-is-baseline'), /The results shown are the baseline/);

  // An edit: the results say they no longer describe the inputs; the link and Config JSON keep the run's.
  await page.fill('#p-cs2-mean', '1500');
  assert.equal(await page.isVisible('#stale-banner'), true);
  assert.match(await page.textContent('#stale-banner'), /Inputs changed since this run — Run to update/);
  assert.equal(await page.evaluate(() => document.querySelector('#results').classList.contains('outdated')), true);
  const conf = await download(page, '#export-config');
  assert.deepStrictEqual(JSON.parse(conf.text), base, 'Config JSON carries the run shown');
  assert.equal(conf.name, 'halfcar-N2000-seed1-config.json');
  assert.match(await page.textContent('#mean-status'), /follows the inputs as you type/);
  const stiffer = await hashConfig(page);
  assert.equal(stiffer.parameters.cs2.mean, 1500, 'the address bar holds the inputs as typed');

  await page.click('#run');
  await done(page);
  assert.equal(await page.isVisible('#stale-banner'), false, 'the results describe the inputs again');
  await page.waitForSelector('#compare-table');
  assert.equal(await page.textContent('#compare-changed-list'), 'Rear suspension damping, mean: 1000 N s/m → 1500 N s/m');
  // Every cell against the two CLI runs (the differences recomputed here, independently of the core).
  const [a, b] = [cliRun(base), cliRun(stiffer)];
  for (const stat of ['mean', 'std', 'p95']) {
    await page.check(`input[name="compare-stat"][value="${stat}"]`);
    const rows = await page.$$eval('#compare-table tr[data-key]', (trs) => trs.map((tr) => [tr.dataset.key,
      Object.fromEntries([...tr.querySelectorAll('td[data-cmp]')].map((td) => [td.dataset.cmp, td.textContent]))]));
    // Every output, and the r.m.s. of every mean square under its r.m.s. key (`body_rms`, …, `ride_av`).
    const rmsOf = (key) => (key === 'ride_av' ? 'ride_av_sq' : key.replace(/_rms$/, ''));
    const summaryOf = (run, key) => (key in run.outputs ? run.outputs[key] : run.rms[rmsOf(key)]);
    const value = (run, key) => summaryOf(run, key)[stat];
    assert.equal(rows.length, Object.keys(a.outputs).length + Object.keys(a.rms).length);
    for (const [key, cells] of rows) {
      const x = value(a, key);
      const y = value(b, key);
      const ok = (text, want, what) => assert.ok(matchesDisplay(text, want, 4), `${stat} ${key} ${what}: shown ${text}, expected ${want}`);
      ok(cells.baseline, x, 'baseline');
      ok(cells.current, y, 'this run');
      ok(cells.difference, y - x, 'Δ');
      if (x !== 0) {
        // Per cent with three significant digits (two below 1 %, none after the point from 100 %).
        const p = 100 * (y - x) / Math.abs(x);
        const tol = Math.abs(p) >= 100 ? 0.5 : Math.abs(p) >= 1 ? 0.006 * Math.abs(p) : 0.05 * Math.abs(p) + 1e-12;
        assert.ok(Math.abs(shownNumber(cells.percent) - p) <= tol, `${stat} ${key} %: shown ${cells.percent}, expected ${p}`);
      }
      if (x !== 0) ok(cells.ratio, y / x, 'ratio');
      const se = stat === 'mean' ? ['se_mean', 'se_mean'] : stat === 'std' ? ['se_std', 'se_std'] : null;
      const [sa, sb] = [summaryOf(a, key), summaryOf(b, key)];
      if (se && sa[se[0]] !== null && sb[se[1]] !== null && (sa[se[0]] > 0 || sb[se[1]] > 0)) {
        const z = (y - x) / Math.hypot(sa[se[0]], sb[se[1]]);
        const shown = Number(cells.z.replace('●', '').trim().replace('−', '-'));
        assert.ok(Math.abs(shown - z) <= 0.051, `${stat} ${key} Δ/SE: shown ${cells.z}, expected ${z}`);
        assert.equal(cells.z.includes('●'), Math.abs(z) > 2, `${stat} ${key}: marked when |Δ/SE| > 2`);
      } else {
        assert.equal(cells.z, '—', `${stat} ${key}: no standard error, no Δ/SE`);
      }
    }
  }
  // The same seed: the page says what that means for Δ/SE.
  assert.match(await page.textContent('#compare-crn'), /common random numbers/);
  // The baseline dashed on the plots.
  await page.waitForSelector('#psd-section:not([hidden]) canvas', { timeout: 30000 });
  assert.match(await page.textContent('#hist-baseline-note'), /Dashed: the baseline's histogram \(N = 2\u202f000\)/);
  assert.ok(await page.locator('#psd-plot .u-legend').textContent().then((t) => /baseline: mean vehicle/.test(t)), 'the PSD legend has the baseline');

  // The report of the comparison: both columns, named after what differs; the CLI writes the same file.
  const rep = await download(page, '#export-report');
  assert.equal(rep.name, 'halfcar-cs2=1500-N2000-seed1-vs-default-report.html');
  assert.match(rep.text, /Compared with a baseline/);
  assert.deepStrictEqual(embedded(rep.text).baseline, a, 'the baseline in the report is the first run');
  const aFile = tmpFile('a.json', JSON.stringify(a));
  try {
    const cli = cliReport(stiffer, 'workbench-compare-cli', ['--baseline', aFile.file]);
    const strip = (html) => html.replace(/Generated .*? by halfcar/, 'Generated by halfcar').replace(/"generated":"[^"]*"/, '');
    assert.equal(strip(rep.text), strip(cli), 'the page and `halfcar report --baseline` write the same report');
  } finally {
    aFile.cleanup();
  }
  writeFileSync(artifact('workbench-compare-page.html'), rep.text);
  const json = await download(page, '#export-json');
  assert.equal(json.name, 'halfcar-cs2=1500-N2000-seed1-results.json');
  assert.deepStrictEqual(JSON.parse(json.text), b);

  await page.click('#drop-baseline');
  assert.equal(await page.isVisible('#compare-section'), false);
  assert.equal(await page.textContent('#hist-baseline-note'), '');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a results JSON and a report restore their results without a run; a comparison report its baseline; results that do not belong are refused', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const cfgA = { parameters: { ms: { cov: 0.1 }, cs2: { cov: 0.1 } }, samples: 1200, seed: 3 };
  const cfgB = { parameters: { ms: { cov: 0.1 }, cs2: { mean: 1500, cov: 0.1 } }, samples: 1200, seed: 4 };
  const a = cliRun(cfgA);
  await page.setInputFiles('#import-file', { name: 'a-results.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(a, null, 2)) });
  await page.waitForFunction(() => /Restored from a-results\.json/.test(document.querySelector('#results-status').textContent));
  assert.deepStrictEqual(await hashConfig(page), a.config, 'the inputs are the file\'s');
  const cells = await page.$$eval('#summary-table tbody:not([data-group="rms"]) td[data-key]', (tds) => tds.map((td) => [td.dataset.key, td.dataset.stat, td.textContent]));
  assert.equal(cells.length, Object.keys(a.outputs).length * 7);
  for (const [key, stat, text] of cells) assert.ok(matchesDisplay(text, a.outputs[key][stat], 4), `${key}.${stat}: ${text}`);
  assert.equal(await page.isVisible('#stale-banner'), false);
  assert.equal(await page.isVisible('#hist-section'), false, 'no histograms without the samples');
  assert.equal(await page.isDisabled('#export-csv'), true);
  assert.equal(await page.isDisabled('#export-report'), true);
  assert.deepStrictEqual(JSON.parse((await download(page, '#export-json')).text), a, 'the results as they were read');
  assert.match(await page.textContent('#notices'), /Its results are shown as they are in the file/);
  // Pinned as the baseline, then a comparison report of the CLI: its run and its baseline are restored.
  await page.click('#pin-baseline');
  const aFile = tmpFile('a.json', JSON.stringify(a));
  let report;
  try {
    report = cliReport(cfgB, 'workbench-import-cli', ['--baseline', aFile.file]);
  } finally {
    aFile.cleanup();
  }
  await page.click('#drop-baseline');
  await page.setInputFiles('#import-file', { name: 'b-report.html', mimeType: 'text/html', buffer: Buffer.from(report) });
  await page.waitForFunction(() => /Restored from b-report\.html/.test(document.querySelector('#results-status').textContent));
  await page.waitForSelector('#compare-table');
  assert.match(await page.textContent('#compare-baseline'), /Baseline \(the baseline of b-report\.html\): N = 1\u202f200, seed 3/);
  assert.match(await page.textContent('#compare-changed-list'), /Rear suspension damping, mean: 1000 N s\/m → 1500 N s\/m/);
  assert.match(await page.textContent('#compare-changed-list'), /Seed: 3 → 4/);
  assert.equal(await page.isVisible('#compare-crn'), false, 'other seeds: no note on common random numbers');
  const b = cliRun(cfgB);
  const mean = await page.textContent('#compare-table td[data-key="body"][data-cmp="current"]');
  assert.ok(matchesDisplay(mean, b.outputs.body.mean, 4), `restored run: ${mean}`);
  // A results file whose numbers are not its config's: the inputs load, the results do not, and the notice says why.
  const tampered = { ...a, samples: 1100 };
  await page.setInputFiles('#import-file', { name: 'tampered.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(tampered)) });
  await page.waitForFunction(() => /tampered\.json/.test(document.querySelector('#notices').textContent));
  assert.match(await page.textContent('#notices'), /Its results were not restored \(samples = 1100: must be the config's N = 1200/);
  assert.equal(await page.isVisible('#stale-banner'), true, 'the results shown (the report\'s) are not these inputs');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a comparison names every input that differs in words (sampling, correlation, target, limits) and claims common random numbers only for the same draws; tampered comfort is refused', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const cfgA = { parameters: { ks1: { cov: 0.1 }, ks2: { cov: 0.1 } }, target: { output: 'body', statistic: 'mean', relative_se: 0.5 }, samples: 256, seed: 3 };
  const cfgB = { parameters: { ks1: { cov: 0.1 }, ks2: { cov: 0.1 } }, correlation: [{ a: 'ks1', b: 'ks2', rho: 0.5 }], sampling: 'sobol', limits: { body: 0.05 }, samples: 256, seed: 3 };
  const a = cliRun(cfgA);
  const aFile = tmpFile('a.json', JSON.stringify(a));
  let report;
  try {
    report = cliReport(cfgB, 'workbench-compare-words', ['--baseline', aFile.file]);
  } finally {
    aFile.cleanup();
  }
  await page.setInputFiles('#import-file', { name: 'words-report.html', mimeType: 'text/html', buffer: Buffer.from(report) });
  await page.waitForSelector('#compare-changed-list');
  const items = await page.$$eval('#compare-changed-list li', (lis) => lis.map((li) => li.textContent));
  assert.deepStrictEqual(items, [
    'Correlations: none → ks1–ks2 ρ = 0.5',
    'Sampling: random → sobol',
    'Target: output: body → no target',
    'Target: statistic: mean → no target',
    'Target: relative standard error: 0.5 → no target',
    'Limit on mean square of body bounce xs at the CG: no limit → 0.05 m²',
  ]);
  assert.equal(await page.isVisible('#compare-crn'), false, 'Sobol\' against random with the same seed: other numbers');
  // The same draws (seed, scheme, no redraws): the note on common random numbers.
  const stiffer = { ...cfgA, parameters: { ks1: { cov: 0.1 }, ks2: { cov: 0.1 }, cs2: { mean: 1500 } } };
  const again = tmpFile('a.json', JSON.stringify(a));
  try {
    report = cliReport(stiffer, 'workbench-compare-crn', ['--baseline', again.file]);
  } finally {
    again.cleanup();
  }
  await page.setInputFiles('#import-file', { name: 'crn-report.html', mimeType: 'text/html', buffer: Buffer.from(report) });
  await page.waitForFunction(() => /crn-report\.html/.test(document.querySelector('#results-status').textContent));
  await page.waitForSelector('#compare-changed-list');
  assert.equal(await page.textContent('#compare-changed-list'), 'Rear suspension damping, mean: 1000 N s/m → 1500 N s/m');
  assert.match(await page.textContent('#compare-crn'), /same random numbers/);
  // Results whose comfort share is 7.5 ("750 %") are not restored, and the notice says why.
  const tampered = structuredClone(a);
  tampered.comfort.ride_av.bands[2].share = 7.5;
  await page.setInputFiles('#import-file', { name: 'comfort.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(tampered)) });
  await page.waitForFunction(() => /comfort\.json/.test(document.querySelector('#notices').textContent));
  assert.match(await page.textContent('#notices'), /Its results were not restored \(comfort\.ride_av\.bands\[2\]\.share = 7\.5: must be a share in \[0, 1\]/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('never stale: inputs locked during a run, results dimmed after an edit, the run\'s inputs put back', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.fill('#samples', '400000');
  await page.click('#run');
  await page.waitForFunction(() => Number(document.querySelector('#progress').value) >= 2000, null, { timeout: 30000 });
  assert.equal(await page.evaluate(() => document.querySelector('#p-ms-mean').readOnly), true, 'locked while running');
  assert.equal(await page.isDisabled('#reset-params'), true);
  assert.equal(await page.isDisabled('input[name="method"][value="exact"]'), true);
  assert.equal(await page.isVisible('#lock-note'), true);
  await assert.rejects(page.fill('#p-ms-mean', '1700', { timeout: 500 }), 'a locked input cannot be typed in');
  assert.equal(await page.inputValue('#p-ms-mean'), '1794.4');
  await page.click('#cancel');
  await page.waitForFunction(() => /^Cancelled/.test(document.querySelector('#progress-text').textContent));
  assert.equal(await page.evaluate(() => document.querySelector('#p-ms-mean').readOnly), false, 'unlocked when the run ends');
  assert.equal(await page.isVisible('#lock-note'), false);
  await page.fill('#samples', '1500');
  assert.equal(await page.isVisible('#stale-banner'), true, 'partial results of other inputs: stale');
  await page.click('#run');
  await done(page);
  await page.fill('#p-ms-mean', '1700');
  await page.check('input[name="method"][value="exact"]');
  assert.equal(await page.isVisible('#stale-banner'), true);
  await page.click('#restore-run-inputs');
  assert.equal(await page.inputValue('#p-ms-mean'), '1794.4');
  assert.equal(await page.isChecked('input[name="method"][value="modal"]'), true);
  assert.equal(await page.isVisible('#stale-banner'), false);
  // An API run shows its inputs in the form: the results describe the inputs shown.
  const cfg = { samples: 700, seed: 9, parameters: { ms: { mean: 1600, cov: 0.2 } } };
  await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  assert.equal(await page.inputValue('#p-ms-mean'), '1600');
  assert.equal(await page.inputValue('#samples'), '700');
  assert.equal(await page.isVisible('#stale-banner'), false);
  assert.deepEqual(errors, []);
  await page.close();
});

/**
 * The mark of a view's results (stale.js): whether its note shows, whether they are dimmed,
 * the note's text, and whether the note is inside a live region (read out, not only seen).
 */
const markOf = (page, note, results) => page.evaluate(([n, r]) => {
  const el = document.getElementById(n);
  return {
    note: !el.hidden && el.offsetParent !== null,
    dimmed: document.getElementById(r).classList.contains('outdated'),
    text: el.textContent.replace(/\s+/g, ' ').trim(),
    live: Boolean(el.closest('[role="status"]')),
  };
}, [note, results]);

/** Type `value` into the Calculator's field `selector` and come back to the view of tab `tab`. */
async function edit(page, selector, value, tab) {
  await page.click('#tab-calc');
  await page.fill(selector, value);
  await page.click(tab);
}

test('the paper study keeps the settings of its tables and marks them while the inputs differ', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.fill('#samples', '60');
  await page.click('#tab-study');
  await page.click('#study-run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#study-progress-text').textContent), null, { timeout: 60000 });
  const settings = await page.textContent('#study-settings');
  assert.match(settings, /^N = 60, seed 1, modal, band 3\.1416–502\.65 rad\/s$/);
  let m = await markOf(page, 'study-stale', 'study-results');
  assert.equal(m.note, false);
  assert.equal(m.dimmed, false);
  // The band's lower edge at 0.1 Hz: the tables stay, dimmed under the note; the line is still theirs.
  await edit(page, '#band-lo', '0.1', '#tab-study');
  m = await markOf(page, 'study-stale', 'study-results');
  assert.equal(m.note, true);
  assert.equal(m.dimmed, true);
  assert.equal(m.live, true);
  assert.match(m.text, /^Inputs changed since this study: run it again for the current inputs\./);
  assert.equal(await page.textContent('#study-settings'), settings, 'the settings line describes the tables, not the edited inputs');
  assert.equal(await page.locator('#table2-table tbody tr').count(), 12, 'nothing is lost');
  // Inputs that are not valid are not these either.
  await edit(page, '#samples', 'x', '#tab-study');
  assert.equal((await markOf(page, 'study-stale', 'study-results')).note, true);
  await edit(page, '#samples', '60', '#tab-study');
  // Back to the study's band: the mark goes.
  await edit(page, '#band-lo', '0.5', '#tab-study');
  m = await markOf(page, 'study-stale', 'study-results');
  assert.equal(m.note, false);
  assert.equal(m.dimmed, false);
  // A parameter's mean is not an input of the study (Table 1's means): no mark.
  await edit(page, '#p-ks1-mean', '70000', '#tab-study');
  assert.equal((await markOf(page, 'study-stale', 'study-results')).note, false);
  // Run again with the new band: the line is the new study's and nothing is marked.
  await edit(page, '#band-lo', '0.1', '#tab-study');
  assert.equal((await markOf(page, 'study-stale', 'study-results')).note, true);
  await page.click('#study-run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#study-progress-text').textContent), null, { timeout: 60000 });
  m = await markOf(page, 'study-stale', 'study-results');
  assert.equal(m.note, false);
  assert.equal(m.dimmed, false);
  assert.match(await page.textContent('#study-settings'), /band 0\.62832–502\.65 rad\/s$/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the Sobol indices and the interval bounds keep their settings and are marked while the inputs differ', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.fill('#samples', '100'); // the Sobol N: 1400 model runs
  await page.click('#tab-sens');
  await page.click('#sobol-run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#sobol-progress-text').textContent), null, { timeout: 60000 });
  const settings = await page.textContent('#sens-settings');
  assert.match(settings, /^N = 100, seed 1, /);
  assert.equal((await markOf(page, 'sobol-stale', 'sobol-results')).note, false);
  // ks1's mean changed: the heat-map and the bars stay, dimmed under the note.
  const ks1 = await page.inputValue('#p-ks1-mean');
  await edit(page, '#p-ks1-mean', '80000', '#tab-sens');
  let m = await markOf(page, 'sobol-stale', 'sobol-results');
  assert.equal(m.note, true);
  assert.equal(m.dimmed, true);
  assert.equal(m.live, true);
  assert.match(m.text, /^Inputs changed since these indices: run Sobol again for the current inputs\./);
  assert.equal(await page.locator('#sobol-heatmap-table').count(), 1, 'nothing is lost');
  assert.match(await page.textContent('#sobol-progress-text'), /^Done/);
  await edit(page, '#p-ks1-mean', ks1, '#tab-sens');
  assert.equal((await markOf(page, 'sobol-stale', 'sobol-results')).note, false);
  assert.equal((await markOf(page, 'sobol-stale', 'sobol-results')).dimmed, false);
  // Another N: the line keeps the indices' N until they are run again.
  await edit(page, '#samples', '120', '#tab-sens');
  assert.equal((await markOf(page, 'sobol-stale', 'sobol-results')).note, true);
  assert.equal(await page.textContent('#sens-settings'), settings);
  assert.match(await page.textContent('#sobol-cost'), /N = 120 \(the Calculator's N\)/, 'the cost is of the next run');
  await page.click('#sobol-run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#sobol-progress-text').textContent), null, { timeout: 60000 });
  assert.equal((await markOf(page, 'sobol-stale', 'sobol-results')).note, false);
  assert.match(await page.textContent('#sens-settings'), /^N = 120, seed 1, /);
  // The bounds: marked for another k or other inputs, not after they are computed again.
  await page.click('#interval-run');
  await page.waitForSelector('#interval-bounds-table');
  assert.equal((await markOf(page, 'interval-stale', 'interval-table')).note, false);
  await page.fill('#interval-k', '2');
  m = await markOf(page, 'interval-stale', 'interval-table');
  assert.equal(m.note, true);
  assert.equal(m.dimmed, true);
  assert.match(m.text, /^Inputs changed since these bounds: compute them again for the current inputs\./);
  await page.fill('#interval-k', '1');
  assert.equal((await markOf(page, 'interval-stale', 'interval-table')).note, false);
  await edit(page, '#p-ks1-mean', '80000', '#tab-sens');
  assert.equal((await markOf(page, 'interval-stale', 'interval-table')).note, true);
  await page.click('#interval-run');
  await page.waitForFunction(() => !document.querySelector('#interval-table').classList.contains('outdated'), null, { timeout: 30000 });
  assert.equal((await markOf(page, 'interval-stale', 'interval-table')).note, false);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the speed sweep keeps the settings of its curves and marks them while the inputs or its speeds differ', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.fill('#samples', '100');
  await page.click('#tab-sweep');
  await page.fill('#sweep-n', '3');
  await page.click('#sweep-run');
  await page.waitForFunction(() => /^Done: 3 speeds/.test(document.querySelector('#sweep-progress-text').textContent), null, { timeout: 60000 });
  const settings = await page.textContent('#sweep-settings');
  assert.match(settings, /^N = 100, seed 1, /);
  assert.equal((await markOf(page, 'sweep-stale', 'sweep-results')).note, false);
  // cs1's mean changed: the curves stay, dimmed under the note.
  const cs1 = await page.inputValue('#p-cs1-mean');
  await edit(page, '#p-cs1-mean', '1500', '#tab-sweep');
  let m = await markOf(page, 'sweep-stale', 'sweep-results');
  assert.equal(m.note, true);
  assert.equal(m.dimmed, true);
  assert.equal(m.live, true);
  assert.match(m.text, /^Inputs changed since this sweep: run it again for the current inputs\./);
  assert.equal(await page.locator('#sweep-table-el tbody tr').count(), 3, 'nothing is lost');
  await edit(page, '#p-cs1-mean', cs1, '#tab-sweep');
  assert.equal((await markOf(page, 'sweep-stale', 'sweep-results')).note, false);
  // The Calculator's speed is not an input of a sweep (each run has its own).
  await edit(page, '#road-speed', '20', '#tab-sweep');
  assert.equal((await markOf(page, 'sweep-stale', 'sweep-results')).note, false);
  // Its own speeds are.
  await page.fill('#sweep-n', '4');
  assert.equal((await markOf(page, 'sweep-stale', 'sweep-results')).note, true);
  await page.fill('#sweep-n', '3');
  assert.equal((await markOf(page, 'sweep-stale', 'sweep-results')).note, false);
  // Another N: the line keeps the sweep's until it is run again.
  await edit(page, '#samples', '120', '#tab-sweep');
  assert.equal((await markOf(page, 'sweep-stale', 'sweep-results')).note, true);
  assert.equal(await page.textContent('#sweep-settings'), settings);
  await page.click('#sweep-run');
  await page.waitForFunction(() => /^Done: 3 speeds/.test(document.querySelector('#sweep-progress-text').textContent), null, { timeout: 60000 });
  m = await markOf(page, 'sweep-stale', 'sweep-results');
  assert.equal(m.note, false);
  assert.equal(m.dimmed, false);
  assert.match(await page.textContent('#sweep-settings'), /^N = 120, seed 1, /);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the ride keeps the settings it was simulated with and is marked while the inputs differ', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.fill('#samples', '100');
  await page.click('#tab-ride');
  await page.fill('#ride-duration', '8');
  await page.click('#ride-run');
  await page.waitForSelector('#ride-rms-table');
  assert.match(await page.textContent('#ride-settings'), / at 50 m\/s/);
  assert.match(await page.textContent('#ride-caption'), /the road moves past at 50\.00 m\/s/);
  assert.equal((await markOf(page, 'ride-stale', 'ride-results')).note, false);
  // Speed v at 20: the ride stays, dimmed under the note, and its line still says 50 m/s.
  await edit(page, '#road-speed', '20', '#tab-ride');
  let m = await markOf(page, 'ride-stale', 'ride-results');
  assert.equal(m.note, true);
  assert.equal(m.dimmed, true);
  assert.equal(m.live, true);
  assert.match(m.text, /^Inputs changed since this ride: simulate it again for the current inputs\./);
  assert.match(await page.textContent('#ride-settings'), / at 50 m\/s/);
  assert.match(await page.textContent('#ride-caption'), /at 50\.00 m\/s/);
  await edit(page, '#road-speed', '50', '#tab-ride');
  m = await markOf(page, 'ride-stale', 'ride-results');
  assert.equal(m.note, false);
  assert.equal(m.dimmed, false);
  // The ride's own duration is one of its inputs.
  await page.fill('#ride-duration', '9');
  assert.equal((await markOf(page, 'ride-stale', 'ride-results')).note, true);
  await page.fill('#ride-duration', '8');
  assert.equal((await markOf(page, 'ride-stale', 'ride-results')).note, false);
  // Simulated again at 20 m/s: the line and the caption are the new ride's, nothing is marked.
  await edit(page, '#road-speed', '20', '#tab-ride');
  await page.click('#ride-run');
  await page.waitForFunction(() => /at 20\.00 m\/s/.test(document.querySelector('#ride-caption').textContent));
  m = await markOf(page, 'ride-stale', 'ride-results');
  assert.equal(m.note, false);
  assert.equal(m.dimmed, false);
  assert.match(await page.textContent('#ride-settings'), / at 20 m\/s/);
  assert.deepEqual(errors, []);
  await page.close();
});

/** The id of the focused element. */
const focusedId = (page) => page.evaluate(() => document.activeElement && document.activeElement.id);

test('each view\'s note puts back the inputs its results depend on, and only those', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.fill('#samples', '100');
  // A target: a run setting of the Calculator none of these views uses; it stays through every put-back.
  await page.selectOption('#target-output', 'rear_suspension_rms');
  await page.fill('#target-rse', '0.01');
  const target = (await hashConfig(page)).target;
  assert.equal(target && target.output, 'rear_suspension_rms');
  const targetKept = async (what) => {
    assert.equal(await page.inputValue('#target-output'), 'rear_suspension_rms', `${what}: the target stays`);
    assert.deepEqual((await hashConfig(page)).target, target, `${what}: the link keeps the target`);
  };

  // The study: its band back; a mean (not one of its inputs) stays as edited.
  await page.click('#tab-study');
  await page.click('#study-run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#study-progress-text').textContent), null, { timeout: 60000 });
  await edit(page, '#band-lo', '0.1', '#tab-study');
  await edit(page, '#p-ks1-mean', '70000', '#tab-study');
  assert.equal((await markOf(page, 'study-stale', 'study-results')).note, true);
  assert.match(await page.textContent('#study-stale'), /Put this study's inputs back/);
  await page.click('#study-restore');
  let m = await markOf(page, 'study-stale', 'study-results');
  assert.equal(m.note, false);
  assert.equal(m.dimmed, false);
  assert.equal(await page.inputValue('#band-lo'), '0.5');
  assert.equal(await page.inputValue('#p-ks1-mean'), '70000', 'not an input of the study: as edited');
  assert.ok(Math.abs((await hashConfig(page)).band_rad_s[0] - Math.PI) < 1e-9, 'the link follows');
  assert.equal(await focusedId(page), 'study-run');
  await targetKept('study');

  // Sobol (with ks1 at 70000), then the bounds; ks1 edited and k changed: each button puts its own back.
  await page.click('#tab-sens');
  await page.click('#sobol-run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#sobol-progress-text').textContent), null, { timeout: 60000 });
  await page.click('#interval-run');
  await page.waitForSelector('#interval-bounds-table');
  await edit(page, '#p-ks1-mean', '80000', '#tab-sens');
  assert.equal((await markOf(page, 'sobol-stale', 'sobol-results')).note, true);
  await page.click('#sobol-restore');
  m = await markOf(page, 'sobol-stale', 'sobol-results');
  assert.equal(m.note, false);
  assert.equal(m.dimmed, false);
  assert.equal(await page.inputValue('#p-ks1-mean'), '70000');
  assert.equal((await hashConfig(page)).parameters.ks1.mean, 70000);
  assert.equal(await focusedId(page), 'sobol-run');
  await targetKept('Sobol');
  assert.equal((await markOf(page, 'interval-stale', 'interval-table')).note, false, 'the same inputs as the bounds too');
  await edit(page, '#p-ks1-mean', '80000', '#tab-sens');
  await page.fill('#interval-k', '2');
  assert.equal((await markOf(page, 'interval-stale', 'interval-table')).note, true);
  await page.click('#interval-restore');
  m = await markOf(page, 'interval-stale', 'interval-table');
  assert.equal(m.note, false);
  assert.equal(m.dimmed, false);
  assert.equal(await page.inputValue('#interval-k'), '1');
  assert.equal(await page.inputValue('#p-ks1-mean'), '70000');
  assert.equal(await focusedId(page), 'interval-run');
  await targetKept('bounds');

  // The sweep: cs1's mean and its own N back; the Calculator's speed (not an input of a sweep) stays.
  await page.click('#tab-sweep');
  await page.fill('#sweep-n', '3');
  await page.click('#sweep-run');
  await page.waitForFunction(() => /^Done: 3 speeds/.test(document.querySelector('#sweep-progress-text').textContent), null, { timeout: 60000 });
  const cs1 = await page.inputValue('#p-cs1-mean');
  await edit(page, '#p-cs1-mean', '1500', '#tab-sweep');
  await edit(page, '#road-speed', '20', '#tab-sweep');
  await page.fill('#sweep-n', '4');
  assert.equal((await markOf(page, 'sweep-stale', 'sweep-results')).note, true);
  await page.click('#sweep-restore');
  m = await markOf(page, 'sweep-stale', 'sweep-results');
  assert.equal(m.note, false);
  assert.equal(m.dimmed, false);
  assert.equal(await page.inputValue('#p-cs1-mean'), cs1);
  assert.equal(await page.inputValue('#sweep-n'), '3');
  assert.equal(await page.inputValue('#road-speed'), '20', 'the Calculator\'s speed stays');
  assert.equal(await focusedId(page), 'sweep-run');
  assert.match(await page.textContent('#sweep-cost'), /^3 runs of 100 samples/);
  await targetKept('sweep');

  // The ride: its duration and the speed back.
  await page.click('#tab-ride');
  await page.fill('#ride-duration', '8');
  await page.click('#ride-run');
  await page.waitForSelector('#ride-rms-table');
  await edit(page, '#road-speed', '30', '#tab-ride');
  await page.fill('#ride-duration', '9');
  assert.equal((await markOf(page, 'ride-stale', 'ride-results')).note, true);
  await page.click('#ride-restore');
  m = await markOf(page, 'ride-stale', 'ride-results');
  assert.equal(m.note, false);
  assert.equal(m.dimmed, false);
  assert.equal(await page.inputValue('#ride-duration'), '8');
  assert.equal(await page.inputValue('#road-speed'), '20');
  assert.equal(await focusedId(page), 'ride-run');
  await targetKept('ride');
  assert.deepEqual(errors, []);
  await page.close();
});

test('errors in the form\'s words, summarised beside Run; a refused Run moves the focus; Ctrl+Enter and the skip link', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.setViewportSize({ width: 1280, height: 720 });
  // "Skip to Run" is the second stop of the page, and keeps the address.
  const hash = await page.evaluate(() => location.hash);
  await page.keyboard.press('Tab');
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'skip-run');
  await page.keyboard.press('Enter');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'run');
  assert.equal(await page.evaluate(() => location.hash), hash);
  await page.fill('#p-cs2-mean', 'abc');
  assert.equal(await page.textContent('#p-cs2-mean-err'), 'Rear suspension damping, mean: “abc” is not a number');
  await page.fill('#p-cs2-mean', '1e9');
  assert.equal(await page.textContent('#p-cs2-mean-err'), 'Rear suspension damping, mean: 1e9 N s/m — must be between 10 and 1\u202f000\u202f000 N s/m (the range halfcar supports)');
  await page.fill('#band-lo', '100');
  assert.equal(await page.textContent('#band-err'), 'Band: from 100 Hz to 80 Hz — the lower edge must be below the upper edge');
  // A decimal comma in an English page: a hint, not a silent refusal.
  await page.fill('#p-kt1-cov', '0,2');
  assert.equal(await page.textContent('#p-kt1-cov-err'), 'Front tyre stiffness, CoV n: “0,2” is not a number — write decimals with a point (0.2)');
  assert.equal(await page.textContent('#error-summary'), 'Run needs 3 inputs fixed:Rear suspension damping, meanFront tyre stiffness, CoV nBand');
  assert.equal(await page.getAttribute('#run', 'aria-disabled'), 'true');
  // The first bad field is scrolled away; Run (in the dock, always in view) refuses and focuses it.
  await page.evaluate(() => { document.querySelector('.inputs').scrollTop = 1e6; });
  const box = await page.locator('#run').boundingBox();
  assert.ok(box && box.y + box.height <= 720 && box.y >= 0, `Run is in view: ${JSON.stringify(box)}`);
  await page.click('#run', { force: true });
  assert.equal(await page.evaluate(() => document.activeElement.id), 'p-cs2-mean');
  assert.match(await page.textContent('#progress-text'), /^Not run: some inputs need fixing/);
  await page.screenshot({ path: artifact('workbench-errors-1280x720.png') });
  // Enter in a field: the same.
  await page.focus('#seed');
  await page.keyboard.press('Enter');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'p-cs2-mean');
  // The summary's links focus their fields.
  await page.click('#error-summary button[data-field="band_rad_s"]');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'band-lo');
  await page.fill('#p-cs2-mean', '1000');
  await page.fill('#p-kt1-cov', '0.1');
  await page.fill('#band-lo', '0.5');
  assert.equal(await page.isVisible('#error-summary'), false);
  await page.fill('#samples', '800');
  // Ctrl+Enter from anywhere in the Calculator.
  await page.focus('#p-l2-cov');
  await page.keyboard.press('Control+Enter');
  await done(page);
  assert.match(await page.textContent('#results-status'), /N = 800/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a decimal comma where the language writes one', async () => {
  const de = await launchBrowser({ locale: 'de-DE' });
  try {
    const { page, errors } = await openPage(de.context, server.url);
    await page.fill('#p-kt1-cov', '0,2');
    await page.fill('#road-speed', '42,5');
    assert.equal(await page.isVisible('#p-kt1-cov-err'), false);
    const cfg = await hashConfig(page);
    assert.equal(cfg.parameters.kt1.cov, 0.2);
    assert.equal(cfg.road.speed, 42.5);
    assert.equal(await page.inputValue('#p-kt1-cov'), '0,2', 'what was typed stays');
    // The Ride view's duration reads numbers as the Calculator does.
    await page.click('#tab-ride');
    await page.fill('#ride-duration', '8,5');
    await page.click('#ride-run');
    await page.waitForSelector('#ride-rms-table');
    assert.match(await page.textContent('#ride-status'), /^8\.50* s in /);
    assert.equal(await page.isVisible('#ride-err'), false);
    assert.deepEqual(errors, []);
    await page.close();
  } finally {
    await de.close();
  }
});

test('the report carries the Sobol indices computed for its inputs: the page writes what `halfcar report --sobol` writes', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const cfg = { parameters: { ms: { cov: 0.1 }, cs2: { cov: 0.1 }, kt1: { cov: 0.1 }, l1: { cov: 0.05 } }, samples: 400, seed: 6 };
  await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  const plain = await download(page, '#export-report');
  assert.doesNotMatch(plain.text, /<h2>Sobol indices/, 'no indices before they are computed');
  await page.evaluate((c) => window.halfcar.sensitivity(c, { workers: 2 }), cfg);
  const rep = await download(page, '#export-report');
  // Named after what differs from the page's defaults (CoV 0.1 for all): the first three, then how many more.
  assert.equal(rep.name, 'halfcar-Is.cov=0-mu1.cov=0-mu2.cov=0-+6-N400-seed6-report.html');
  assert.match(rep.text, /<h2>Sobol indices<\/h2>/);
  const full = await hashConfig(page);
  const cli = cliReport(full, 'workbench-sobol-cli', ['--sobol']);
  const strip = (html) => html.replace(/Generated .*? by halfcar/, 'Generated by halfcar').replace(/"generated":"[^"]*"/, '');
  assert.equal(strip(rep.text), strip(cli), 'the page and `halfcar report --sobol` write the same report');
  assert.deepEqual(errors, []);
  await page.close();
});

test('printed, the Calculator carries the inputs of its results', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), { samples: 900, seed: 2, parameters: { cs2: { mean: 1500, cov: 0.1 } } });
  await page.emulateMedia({ media: 'print' });
  assert.equal(await page.isVisible('#print-inputs'), true);
  assert.equal(await page.isVisible('#config-form'), false);
  assert.equal(await page.isVisible('#run-dock'), false);
  const text = await page.textContent('#print-inputs');
  assert.match(text, /rear suspension damping1500/);
  assert.match(text, /Samples N900/);
  assert.match(text, /Band0\.5–80 Hz \(3\.141592653589793–502\.6548245743669 rad\/s/, 'the band as the config holds it');
  // Every mean as typed (issue 29: Table 1's I_s = 3443.05 read 3443.1 in the printout).
  const isRow = await page.$$eval('#print-inputs tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)).find((r) => r[1] === 'body pitch inertia'));
  assert.deepEqual(isRow.slice(2, 4), ['3443.05', '0']);
  await page.pdf({ path: artifact('workbench-calculator-print.pdf'), format: 'A4', printBackground: true });
  const pdfText = execFileSync('pdftotext', ['-layout', artifact('workbench-calculator-print.pdf'), '-'], { encoding: 'utf8' });
  assert.match(pdfText, /Inputs of the results shown/);
  assert.match(pdfText, /Monte-Carlo results/);
  await page.emulateMedia({ media: 'screen' });
  assert.equal(await page.isVisible('#print-inputs'), false);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the paper study: a reason beside every red cell, Δ explained, the validation notes open beside the page', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.click('#tab-study');
  await page.evaluate(() => window.halfcar.study({ samples: 2000, seed: 1 }, { workers: 2 }));
  const cli = cliPaper(['--samples', '2000', '--seed', '1']);
  assert.equal(cli.rows.length, 14);
  const bad = await page.$$eval('#table2-table td.cell.bad', (tds) => tds.map((td) => ({
    row: td.closest('tr').dataset.varied, output: td.dataset.output, stat: td.dataset.stat,
    why: td.querySelector('.why') && td.querySelector('.why').dataset.gap, link: td.querySelector('.why a') && td.querySelector('.why a').getAttribute('href'),
  })));
  assert.ok(bad.length >= 8, `red cells: ${bad.length}`);
  for (const c of bad) {
    assert.ok(c.why, `${c.row} ${c.output} ${c.stat}: a reason beside it`);
    if (c.output === 'omega_1' && ['ms', 'Is', 'l1', 'l2', 'all'].includes(c.row)) {
      assert.equal(c.why, 'v-table2-omega1');
      assert.equal(c.link, 'validation.html#v-table2-omega1');
    }
  }
  assert.match(await page.textContent('#table2-table tr[data-varied="ms"] td[data-output="omega_1"][data-stat="std"] .why'), /the paper's ω₁ is not reproducible/);
  assert.match(await page.textContent('#table2-table tr[data-varied="none"] th'), /Δ counts only the paper's rounding/);
  assert.match(await page.textContent('#delta-explained'), /Δ = \(computed − printed\) in combined standard uncertainties/);
  assert.equal(await page.getAttribute('#delta-explained a', 'target'), '_blank');
  // The notes open in a new tab at the paragraph; this page keeps its study.
  const [notes] = await Promise.all([
    browser.context.waitForEvent('page'),
    page.click('#table2-table tr[data-varied="ms"] td[data-output="omega_1"][data-stat="std"] .why a'),
  ]);
  await notes.waitForLoadState();
  assert.match(notes.url(), /validation\.html#v-table2-omega1$/);
  assert.equal(await notes.locator('#v-table2-omega1').count(), 1);
  await notes.close();
  assert.equal(await page.locator('#table2-table tbody tr').count(), 12, 'the study is still there');
  // Labels stay in view while a phone scrolls the table sideways.
  assert.equal(await page.evaluate(() => getComputedStyle(document.querySelector('#table2-table tbody th')).position), 'sticky');
  assert.deepEqual(errors, []);
  await page.close();
});

test('screens: 1280×720, 1440×900, 390×844 — Run in view, the results table fits, labels fixed; a screenshot of each view', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.fill('#samples', '3000');
  await page.click('#run');
  await done(page);
  await page.click('#pin-baseline');
  await page.fill('#p-cs2-mean', '1500');
  await page.click('#run');
  await done(page);
  await page.waitForSelector('#psd-section:not([hidden]) canvas', { timeout: 30000 });
  await page.evaluate(() => window.halfcar.study({ samples: 500, seed: 1 }, { workers: 2 }));
  await page.evaluate(() => window.halfcar.sensitivity({ samples: 300, seed: 1, parameters: { ms: { cov: 0.1 }, cs2: { cov: 0.1 }, kt1: { cov: 0.1 } } }, { workers: 2 }));
  for (const [width, height] of [[1280, 720], [1440, 900], [390, 844]]) {
    await page.setViewportSize({ width, height });
    await page.click('#tab-calc');
    await page.evaluate(() => { window.scrollTo(0, 0); document.querySelector('.inputs').scrollTop = 0; });
    await page.waitForTimeout(300);
    const size = `${width}x${height}`;
    // Run and the progress in view at the top and at the bottom of the page.
    for (const where of ['top', 'bottom']) {
      if (where === 'bottom') await page.evaluate(() => window.scrollTo(0, document.documentElement.scrollHeight));
      const run = await page.locator('#run').boundingBox();
      const text = await page.locator('#progress-text').boundingBox();
      assert.ok(run && run.y >= 0 && run.y + run.height <= height, `${size} ${where}: Run in view (${JSON.stringify(run)})`);
      assert.ok(text && text.y + text.height <= height + 1, `${size} ${where}: the progress in view`);
    }
    await page.evaluate(() => document.querySelector('#results-h').scrollIntoView());
    const fit = await page.evaluate(() => ['summary-wrap', 'compare-wrap'].map((id) => {
      const el = document.getElementById(id);
      return [el.scrollWidth, el.clientWidth];
    }));
    // Wide: a table with its output column fixed; a phone: one card per output (issue 29), nothing to scroll sideways.
    const sticky = await page.evaluate(() => getComputedStyle(document.querySelector('#summary-table tbody th[scope="row"]')).position);
    assert.equal(sticky, width >= 1280 ? 'sticky' : 'static', `${size}: the output column`);
    for (const [scroll, client] of fit) assert.ok(scroll <= client, `${size}: a results table is ${scroll} px in ${client} px`);
    assert.equal(await page.isVisible('#summary-scroll-hint'), false, `${size}: no scroll hint, nothing to scroll`);
    await page.screenshot({ path: artifact(`workbench-results-${size}.png`) });
    await showResults(page, 'rt-compare'); // each in its group of results (issue 29)
    await page.evaluate(() => document.querySelector('#compare-section').scrollIntoView());
    await page.screenshot({ path: artifact(`workbench-compare-${size}.png`) });
    await showResults(page, 'rt-dist');
    await page.evaluate(() => document.querySelector('#hist-section').scrollIntoView());
    await page.screenshot({ path: artifact(`workbench-histograms-${size}.png`) });
    await showResults(page, 'rt-stats');
    await page.evaluate(() => { window.scrollTo(0, 0); document.querySelector('.inputs').scrollTop = 0; });
    await page.screenshot({ path: artifact(`workbench-inputs-${size}.png`) });
    await page.click('#tab-study');
    await page.evaluate(() => document.querySelector('#table2').scrollIntoView());
    await page.screenshot({ path: artifact(`workbench-study-${size}.png`) });
    await page.click('#tab-sens');
    await page.evaluate(() => document.querySelector('#sobol-heatmap').scrollIntoView());
    assert.equal(await page.evaluate(() => getComputedStyle(document.querySelector('#sobol-heatmap-table tbody th')).position), 'sticky');
    await page.screenshot({ path: artifact(`workbench-sensitivity-${size}.png`) });
    const { scroll, client } = await page.evaluate(() => ({ scroll: document.documentElement.scrollWidth, client: document.documentElement.clientWidth }));
    assert.ok(scroll <= client, `${size}: the page is ${scroll} px wide in ${client} px`);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('the vehicle legend names where the means come from: Table 1, the preset loaded, or as typed', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const legend = () => page.$eval('#preset-row', (el) => el.closest('fieldset').querySelector('legend').textContent);
  assert.equal(await legend(), 'Vehicle parameters (means: Table 1 of the paper)');
  await page.selectOption('#preset-select', 'bus');
  await page.waitForFunction(() => document.querySelector('#preset-select').value === 'bus');
  // Issue 29: it said "Table 1 of the paper" with the bus loaded.
  assert.equal(await legend(), 'Vehicle parameters (means: the preset “City bus (two axles)”)');
  // N is not a mean: still the bus's means.
  await page.fill('#samples', '600');
  assert.equal(await legend(), 'Vehicle parameters (means: the preset “City bus (two axles)”)');
  await page.fill('#p-ms-mean', '12345');
  await page.waitForFunction(() => /as typed/.test(document.querySelector('#preset-row').closest('fieldset').querySelector('legend').textContent));
  assert.equal(await legend(), 'Vehicle parameters (means: as typed)');
  assert.deepEqual(errors, []);
  await page.close();
});
