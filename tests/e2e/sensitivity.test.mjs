// The Sensitivity view against the command line: Sobol indices through the
// worker pool (1, 2 and 3 workers) equal `halfcar sensitivity --json`, the FOSM
// table of the Calculator equals its `fosm`, the interval table equals
// `halfcar interval --json`, Cancel stops a Sobol run, and a screenshot of
// the view. (The pool's 'sobol' job kind without a browser:
// tests/js/sobol-pool.test.mjs.)
//
//   node --test tests/e2e/        (after `make build` and `cargo build --release`)

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { useServerAndBrowser, openPage, ensureCli, artifact, matchesDisplay, smallConfig } from './helpers.mjs';

/** `halfcar CMD --config FILE ARGS --json` for `config`. */
function cli(cmd, config, args = []) {
  const bin = ensureCli();
  const dir = mkdtempSync(join(tmpdir(), 'halfcar-cfg-'));
  const file = join(dir, 'config.json');
  writeFileSync(file, JSON.stringify(config));
  try {
    return JSON.parse(execFileSync(bin, [cmd, '--config', file, ...args, '--json'], { encoding: 'utf8', maxBuffer: 64 << 20 }));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

/** The modal method's outputs (24 with the ride outputs): a row, a chart or a sentence each. */
const N_OUTPUTS = Object.keys(cli('run', smallConfig({ samples: 1, seed: 1 })).outputs).length;

let server;
let browser;

useServerAndBrowser((s, b) => {
  server = s;
  browser = b;
});

test('Sobol through the pool equals `halfcar sensitivity --json`, for 1, 2 and 3 workers', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.click('#tab-sens');
  // 330 base rows: 7 batches, the last one short, arriving in any order from 2 or 3 workers.
  const config = smallConfig({ samples: 330, seed: 7 });
  const want = cli('sensitivity', config);
  const wantThreads = cli('sensitivity', config, ['--threads', '1']);
  assert.deepStrictEqual(wantThreads.outputs, want.outputs, '`halfcar sensitivity` with 1 and 2 threads');
  const one = await page.evaluate((c) => window.halfcar.sensitivity(c, { workers: 1 }), config);
  const three = await page.evaluate((c) => window.halfcar.sensitivity(c, { workers: 3 }), config);
  const two = await page.evaluate((c) => window.halfcar.sensitivity(c, { workers: 2 }), config);
  assert.deepStrictEqual(one.outputs, want.outputs, 'the indices and their intervals, bit for bit');
  assert.equal(one.base_samples, want.base_samples);
  assert.equal(one.evaluations, want.evaluations);
  assert.equal(one.evaluations, 330 * 14);
  assert.deepStrictEqual(two, one, '1 and 2 workers');
  assert.deepStrictEqual(three, one, '1 and 3 workers');

  // The heat-map: an output per row (24 with the ride outputs) × 12 parameters, the numbers in the cells.
  const nOut = Object.keys(want.outputs).length;
  assert.equal(await page.locator('#sobol-heatmap-table tbody tr').count(), nOut);
  assert.equal(await page.locator('#sobol-heatmap-table thead th').count(), 13);
  const cells = await page.$$eval('#sobol-heatmap-table td.heat', (tds) => tds.map((td) => [td.closest('tr').dataset.key, td.dataset.param, td.textContent]));
  assert.equal(cells.length, nOut * 12);
  for (const [key, p, text] of cells) {
    assert.equal(text, want.outputs[key].total[p].toFixed(2).replace('-0.00', '0.00').replace('-', '−'), `${key}/${p}`);
  }
  // A bar chart and a sentence per output; the sentence names the parameter with the largest total index.
  assert.equal(await page.locator('#sobol-bars svg.sobol-bars').count(), N_OUTPUTS);
  const sentences = await page.$$eval('.sobol-sentence', (ps) => ps.map((p) => [p.dataset.key, p.textContent]));
  assert.equal(sentences.length, N_OUTPUTS);
  const info = await page.evaluate(() => import('./pkg/halfcar.js').then((m) => m.parameterInfo()));
  const sym = Object.fromEntries(info.map((p) => [p.key, p.symbol.replace('_', '')]));
  for (const [key, textContent] of sentences) {
    const t = want.outputs[key].total;
    const best = Object.keys(t).reduce((a, b) => (t[b] > t[a] ? b : a));
    assert.ok(textContent.includes(sym[best]), `${key}: "${textContent}" names ${best}`);
  }
  assert.match(await page.textContent('#sobol-progress-text'), /^Done: 4\u202f620 model runs/);
  // N = 330 is below the N the intervals' coverage was checked at: the core's note, above the heat-map.
  assert.deepStrictEqual(one.warnings, want.warnings);
  assert.match(want.warnings[0], /^with N = 330 the 95 % intervals may be much too narrow/);
  assert.equal(await page.textContent('#sobol-heatmap .run-warnings'), `Note: ${want.warnings[0]}.`);
  // Above the cap the core's message names the field.
  const msg = await page.evaluate((c) => window.halfcar.sensitivity({ ...c, samples: 100001 }).then(() => 'resolved', (e) => e.message), config);
  assert.match(msg, /samples/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the FOSM table of the Calculator equals the core\'s fosm, beside the Monte Carlo', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const config = smallConfig({ samples: 1000, seed: 5 });
  const want = cli('sensitivity', { ...config, samples: 50 }).fosm; // fosm does not depend on N
  const summary = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), config);
  const cells = await page.$$eval('#fosm-table td[data-fosm-key]', (tds) => tds.map((td) => [td.dataset.fosmKey, td.dataset.fosmStat,
    td.querySelector('.fosm-value').textContent, td.querySelector('.fosm-diff').textContent]));
  assert.equal(cells.length, N_OUTPUTS * 3, 'FOSM mean, second-order mean and std of every output');
  for (const [key, stat, value, diff] of cells) {
    assert.ok(matchesDisplay(value, want[key][stat]), `${key}.${stat}: shown ${value}, CLI ${want[key][stat]}`);
    assert.match(diff, /^Δ [+−]\d/, `${key}.${stat} has a difference`);
    const mc = summary.outputs[key][stat === 'std' ? 'std' : 'mean'];
    const r = (want[key][stat] - mc) / Math.abs(mc);
    assert.equal(diff.endsWith('⚠'), Math.abs(r) > 0.1, `${key}.${stat}: flag for Δ = ${r}`);
  }
  const mcCells = await page.$$eval('#fosm-table td[data-mc-key]', (tds) => tds.map((td) => [td.dataset.mcKey, td.dataset.mcStat, td.textContent]));
  assert.equal(mcCells.length, N_OUTPUTS * 2);
  for (const [key, stat, text] of mcCells) assert.ok(matchesDisplay(text, summary.outputs[key][stat]), `MC ${key}.${stat}`);
  // The summary table is unchanged (7 cells per output).
  assert.equal(await page.locator('#summary-table tbody:not([data-group="rms"]) td[data-key]').count(), N_OUTPUTS * 7);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the interval table equals `halfcar interval --json`; whiskers on the histograms', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const config = smallConfig({ samples: 500, seed: 9 });
  const want = cli('interval', config, ['--k', '1.5']).result;
  await page.click('#tab-sens');
  const got = await page.evaluate((c) => window.halfcar.interval(c, 1.5), config);
  assert.deepStrictEqual(got, want);
  const rows = await page.$$eval('#interval-bounds-table tbody tr', (trs) => trs.map((tr) => ({
    key: tr.dataset.key,
    lower: tr.querySelector('[data-field="bound_lower"]').textContent,
    upper: tr.querySelector('[data-field="bound_upper"]').textContent,
    exact: tr.querySelector('[data-field="vertex_exact"]').dataset.exact,
    lowerCorner: tr.querySelector('[data-field="lower_corner"]').textContent,
  })));
  assert.equal(rows.length, N_OUTPUTS);
  for (const r of rows) {
    const b = want.outputs[r.key];
    assert.ok(matchesDisplay(r.lower, b.bound_lower), `${r.key} lower ${r.lower} vs ${b.bound_lower}`);
    assert.ok(matchesDisplay(r.upper, b.bound_upper), `${r.key} upper ${r.upper} vs ${b.bound_upper}`);
    assert.equal(r.exact, String(b.vertex_exact));
    const his = Object.values(b.lower_corner).filter((v) => v === 'hi').length;
    assert.match(r.lowerCorner, his === 0 ? /all low/ : his === 12 ? /all high/ : his <= 6 ? /high: / : /low: /);
  }
  // The form: k out of range gives the core's message.
  await page.fill('#interval-k', '11');
  await page.click('#interval-run');
  await page.waitForSelector('#interval-k-err:not([hidden])');
  assert.match(await page.textContent('#interval-k-err'), /k = 11/);

  // The same inputs in the Calculator: the histograms get the bounds (and N does not matter).
  await page.evaluate((c) => window.halfcar.run({ ...c, samples: 800 }), config);
  assert.match(await page.textContent('#hist-bounds-note'), /mean ± 1\.5·σ/);
  // Other inputs: no whiskers.
  await page.evaluate((c) => window.halfcar.run({ ...c, seed: 10, road: { speed: 20 } }), config);
  assert.equal(await page.textContent('#hist-bounds-note'), '');
  assert.deepEqual(errors, []);
  await page.close();
});

test('Cancel stops a Sobol run', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.fill('#samples', '100000'); // the Calculator's N is the Sobol N: 1.4 M model runs (about 4 s), long enough to cancel
  await page.click('#tab-sens');
  await page.click('#sobol-run');
  await page.waitForFunction(() => /model runs ·/.test(document.querySelector('#sobol-progress-text').textContent), null, { timeout: 30000 });
  assert.equal(await page.locator('#sobol-cancel').isDisabled(), false);
  await page.click('#sobol-cancel');
  await page.waitForFunction(() => /^Cancelled/.test(document.querySelector('#sobol-progress-text').textContent), null, { timeout: 10000 });
  assert.match(await page.textContent('#sobol-progress-text'), /cancelled by the user/);
  // The bar stops where the line says (the batches merged after its last paint counted too).
  const stopped = await page.evaluate(() => {
    const bar = document.querySelector('#sobol-progress');
    const m = /after ([\d\u202f]+) of ([\d\u202f]+) model runs/.exec(document.querySelector('#sobol-progress-text').textContent);
    return { value: bar.value, max: bar.max, done: m && Number(m[1].replace(/\u202f/g, '')), total: m && Number(m[2].replace(/\u202f/g, '')) };
  });
  assert.equal(stopped.total, 1400000);
  assert.equal(stopped.max, stopped.total);
  assert.ok(stopped.done > 0 && stopped.done < stopped.total, `cancelled after ${stopped.done}`);
  assert.equal(stopped.value, stopped.done, 'the bar shows the count of the line');
  assert.equal(await page.locator('#sobol-cancel').isDisabled(), true);
  assert.equal(await page.locator('#sobol-run').isDisabled(), false);
  assert.equal(await page.evaluate(() => window.halfcar._test.poolInfo().inflight >= 0), true);
  // The pool is usable right after: a Monte-Carlo run completes.
  const r = await page.evaluate(() => window.halfcar.run({ samples: 300, seed: 2 }, { workers: 2 }));
  assert.equal(r.samples, 300);
  // The page's API rejects with a cancelled error when cancelled.
  const msg = await page.evaluate(() => {
    const p = window.halfcar.sensitivity({ samples: 50000, seed: 1 }, { workers: 2 });
    setTimeout(() => window.halfcar.cancel(), 300);
    return p.then(() => 'resolved', (e) => `${e.cancelled ? 'cancelled' : 'error'}: ${e.message}`);
  });
  assert.match(msg, /^cancelled/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a Sobol run keeps the page drawing frames, and its progress reaches the end only when the indices are there', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.click('#tab-sens');
  // N = 10 000 (140 000 model runs): the batches are reduced in the workers; the main thread only merges
  // them and, at the end, evaluates the indices and intervals (the bootstrap that once took 2.4 s is gone).
  const r = await page.evaluate(async () => {
    const bar = document.querySelector('#sobol-progress');
    const text = document.querySelector('#sobol-progress-text');
    const gaps = [];
    let last = performance.now();
    let full = null; // when the bar first showed every model run
    let values = [];
    let on = true;
    const frame = (t) => {
      gaps.push(t - last);
      last = t;
      values.push(bar.value);
      if (full === null && bar.max > 0 && bar.value >= bar.max && !/^Done/.test(text.textContent)) full = t;
      if (on) requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
    const result = await window.halfcar.sensitivity({ samples: 10000, seed: 3 }, { workers: 2 });
    const done = performance.now();
    on = false;
    values = values.filter((v) => v > 0);
    return {
      outputs: Object.keys(result.outputs).length,
      frames: gaps.length,
      maxGap: Math.max(...gaps),
      monotone: values.every((v, k) => k === 0 || v >= values[k - 1]),
      tail: full === null ? 0 : done - full,
      line: text.textContent,
    };
  });
  assert.equal(r.outputs, N_OUTPUTS);
  assert.ok(r.frames >= 5, `frames drawn during the run: ${r.frames}`);
  assert.ok(r.maxGap < 500, `longest frame gap during the run: ${r.maxGap} ms`);
  assert.ok(r.monotone, 'the bar never goes back');
  assert.ok(r.tail < 300, `from a full bar to the result: ${r.tail} ms (no hidden phase after the model runs)`);
  assert.match(r.line, /^Done: 140\u202f000 model runs/);
  // Cancel near the end of the model runs: no indices, and the next run completes.
  await page.click('#tab-calc');
  await page.fill('#samples', '20000');
  await page.click('#tab-sens');
  await page.click('#sobol-run');
  // Cancel is pressed in the frame that sees 80 %: a separate page.click waits for the button
  // to be actionable, and on a busy machine the last 20 % could end the run (Cancel disabled)
  // before it clicks. If the run still ends first, the line says Done, handled below.
  await page.waitForFunction(() => {
    const bar = document.querySelector('#sobol-progress');
    if (!(bar.max > 0 && bar.value >= 0.8 * bar.max)) return false;
    document.querySelector('#sobol-cancel').click();
    return true;
  }, null, { timeout: 60000, polling: 'raf' });
  await page.waitForFunction(() => /^(Cancelled|Done)/.test(document.querySelector('#sobol-progress-text').textContent), null, { timeout: 10000 });
  const line = await page.textContent('#sobol-progress-text');
  if (/^Cancelled/.test(line)) {
    assert.match(line, /cancelled by the user\) after [\d\u202f]+ of 280\u202f000 model runs/);
    assert.match(await page.textContent('#sobol-heatmap'), /Cancelled: no indices/);
  }
  assert.equal(await page.locator('#sobol-run').isDisabled(), false);
  const again = await page.evaluate(() => window.halfcar.sensitivity({ samples: 100, seed: 4 }, { workers: 2 }));
  assert.equal(Object.keys(again.outputs).length, 24, 'the next run completes (4 ω, 4 ζ, 16 mean squares)');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a screenshot of the Sensitivity view', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.fill('#samples', '2000'); // the Calculator's N is the Sobol N
  await page.click('#tab-sens');
  await page.click('#sobol-run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#sobol-progress-text').textContent), null, { timeout: 120000 });
  await page.click('#interval-run');
  await page.waitForSelector('#interval-bounds-table');
  // The one-at-a-time table is one click away.
  await page.click('#sens-study-link');
  assert.equal(await page.isVisible('#view-study'), true);
  await page.click('#tab-sens');
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: artifact('sensitivity.png'), fullPage: true });

  // The heat map fits a laptop and a projector (the output names wrap), its caption wraps in its box;
  // on a phone it scrolls sideways, and says so as the results table does.
  const heat = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => {
    const box = document.querySelector('#sobol-heatmap .table-scroll');
    const caption = box.querySelector('caption').getBoundingClientRect();
    const b = box.getBoundingClientRect();
    r({ table: box.scrollWidth, box: box.clientWidth, caption: caption.left >= b.left - 0.5 && caption.right <= b.right + 0.5, hint: !document.querySelector('#sobol-heatmap .scroll-hint').hidden });
  })));
  for (const [w, h, present] of [[1024, 768, false], [1280, 720, true], [390, 844, false]]) {
    if (present) await page.click('#present-toggle');
    await page.setViewportSize({ width: w, height: h });
    const tag = `${w}x${h}${present ? '-present' : ''}`;
    const r = await heat();
    assert.equal(r.caption, true, `${tag}: the caption within the box`);
    if (w > 400) assert.ok(r.table <= r.box && !r.hint, `${tag}: ${JSON.stringify(r)}`);
    else assert.ok(r.table > r.box && r.hint, `${tag}: the hint is shown: ${JSON.stringify(r)}`);
    await page.evaluate(() => document.querySelector('#sobol-heatmap').scrollIntoView());
    await page.screenshot({ path: artifact(`sensitivity-heatmap-${tag}.png`) });
    if (present) await page.click('#present-toggle');
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('Sobol lists every blocker at once in the form\'s words, and one button runs it with what it supports', async () => {
  // The engineer's config (issue 29): correlation, fixed wheelbase and LHS sampling took three tries.
  const base = smallConfig({ samples: 60, seed: 3 });
  base.parameters.l2 = { cov: 0 };
  const cfg = { ...base, correlation: [{ a: 'ms', b: 'Is', rho: 0.3 }], geometry: { wheelbase: 'fixed' }, sampling: 'lhs' };
  const { page, errors } = await openPage(browser.context, `${server.url}#config=${encodeURIComponent(JSON.stringify(cfg))}`);
  await page.click('#tab-sens');
  await page.waitForSelector('#sobol-blockers li');
  const items = await page.$$eval('#sobol-blockers li', (lis) => lis.map((li) => [li.dataset.field, li.textContent]));
  assert.deepStrictEqual(items.map((x) => x[0]), ['correlation', 'geometry.wheelbase', 'sampling']);
  assert.match(items[0][1], /^Correlations is set to ms–Is ρ = 0\.3: Sobol needs uncorrelated parameters/);
  assert.match(items[1][1], /^Fixed wheelbase is set to on: Sobol needs it off/);
  assert.match(items[2][1], /^Sampling is set to Latin hypercube: Sobol needs random sampling/);
  const cost = await page.textContent('#sobol-cost');
  assert.equal(cost, 'Sobol cannot run with these inputs, for 3 reasons:');
  const view = await page.textContent('#view-sens');
  assert.doesNotMatch(view, /N in the Calculator|Lower N|sampling: lhs|`/, 'no N sentence when N is not the reason, no config-file words');
  // Run Sobol points at the list; the button runs on the supported config and says what it changed.
  await page.click('#sobol-run');
  assert.match(await page.textContent('#sobol-progress-text'), /^Not run: 3 reasons above/);
  await page.click('#sobol-supported');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#sobol-progress-text').textContent), null, { timeout: 60000 });
  const changed = await page.textContent('#sobol-changed');
  assert.equal(changed, 'Ran with what Sobol supports: Correlations ms–Is ρ = 0.3 → none; Wheelbase fixed → free; Sampling lhs → random.');
  // The indices are those of the config without the three, as `halfcar sensitivity` computes them (written here by hand).
  const want = cli('sensitivity', base);
  const cells = await page.$$eval('#sobol-heatmap-table tr[data-key="body"] td.heat', (tds) => tds.map((td) => td.textContent));
  const keys = ['ms', 'Is', 'mu1', 'mu2', 'cs1', 'cs2', 'ks1', 'ks2', 'kt1', 'kt2', 'l1', 'l2'];
  const idx = (v) => { const t = v.toFixed(2); return t === '-0.00' ? '0.00' : t.replace('-', '−'); };
  assert.deepStrictEqual(cells, keys.map((k) => idx(want.outputs.body.total[k])));
  // N alone: its own sentence, the one place it is shown.
  await page.click('#tab-calc');
  await page.fill('#samples', '200000');
  await page.click('#tab-sens');
  await page.waitForFunction(() => document.querySelector('#sobol-blockers li[data-field="samples"]'));
  assert.match(await page.textContent('#sobol-blockers'), /Change N in the Calculator view \(at most 100\u202f000 for Sobol\)/);
  assert.deepStrictEqual(errors, []);
  await page.close();
});
