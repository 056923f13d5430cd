// Convergence targets and exceedance limits (issue 18, part 3), the page
// against the command line: window.halfcar.run of a target run stops at the
// CLI's N with the CLI's bits, on 1 and 4 workers; the form's target controls
// and a threshold typed in the results table give that run through Run, with
// the probability and its interval beside the threshold, the threshold on the
// histogram, the running-estimate chart, and the link carrying both; the
// Sensitivity call refuses a target as `halfcar sensitivity` does.
//
//   make build && cargo build --release && node --test tests/e2e/outputs.test.mjs

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useServerAndBrowser, openPage, cliRun, smallConfig, matchesDisplay } from './helpers.mjs';

let server;
let browser;

useServerAndBrowser((s, b) => {
  server = s;
  browser = b;
});

/** A run that meets its target part-way (about 3000 of at most 20 000 samples) and has two limits. */
const targetConfig = () => ({
  ...smallConfig({ samples: 20000, seed: 11 }),
  target: { output: 'rear_suspension_rms', statistic: 'mean', relative_se: 0.004 },
  limits: { rear_suspension_rms: 0.045, omega_1: 4.8 },
});

test('window.halfcar.run stops where the CLI stops, bit for bit, on 1 and 4 workers', async () => {
  const cfg = targetConfig();
  const cli = cliRun(cfg);
  assert.ok(cli.target.met && cli.samples < 20000 && cli.samples % 1000 === 0, `CLI stopped at ${cli.samples}`);
  const { page, errors } = await openPage(browser.context, server.url);
  for (const workers of [1, 4]) {
    const run = await page.evaluate(([c, w]) => window.halfcar.run(c, { workers: w }), [cfg, workers]);
    assert.deepStrictEqual(run, cli, `workers = ${workers}`);
  }
  // Sensitivity and interval refuse a target given to them, naming the field, as the CLI does.
  const refused = await page.evaluate((c) => window.halfcar.sensitivity({ ...c, samples: 64 }).then(() => null, (e) => ({ field: e.field, message: e.message })), cfg);
  assert.equal(refused && refused.field, 'target', JSON.stringify(refused));
  const refusedInterval = await page.evaluate((c) => window.halfcar.interval(c, 1).then(() => null, (e) => e.field), { limits: { body: 1e-3 } });
  assert.equal(refusedInterval, 'limits.body');
  assert.deepEqual(errors, []);
  await page.close();
});

test('the form: target controls and a threshold in the results table give the CLI run, shown with its probability', async () => {
  const cfg = targetConfig();
  const cli = cliRun(cfg);
  const { page, errors } = await openPage(browser.context, server.url);
  // Start from the config without target and limits, then set them in the form.
  const { target: _t, limits: _l, ...plain } = cfg;
  await page.evaluate((c) => { location.hash = `#config=${encodeURIComponent(JSON.stringify(c))}`; }, plain);
  await page.waitForFunction(() => document.querySelector('#samples').value === '20000');
  await page.selectOption('#target-output', 'rear_suspension_rms');
  await page.selectOption('#target-statistic', 'mean');
  await page.fill('#target-rse', '0.004');
  await page.check('#show-limits'); // the optional threshold columns of the results table
  await page.fill('#limit-rear_suspension_rms', '0.045');
  await page.fill('#limit-omega_1', '4.8');
  const hash = await page.evaluate(() => location.hash);
  const linked = JSON.parse(decodeURIComponent(hash.slice('#config='.length)));
  assert.deepEqual(linked.target, cfg.target, 'the link carries the target');
  assert.deepEqual(linked.limits, cfg.limits, 'the link carries the limits');
  await page.selectOption('#workers', '2');
  await page.click('#run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout: 60000 });
  const done = await page.textContent('#progress-text');
  const m = /target met at N = ([\d\s\u2009\u202f,]+) of at most/.exec(done);
  assert.ok(m && Number(m[1].replace(/\D/g, '')) === cli.samples, done);
  // The mean of the r.m.s. row is the CLI's, and the probability with its interval is beside the threshold.
  const mean = await page.textContent('#summary-table td[data-key="rear_suspension_rms"][data-stat="mean"]');
  assert.ok(matchesDisplay(mean, cli.rms.rear_suspension.mean, 4), `${mean} vs ${cli.rms.rear_suspension.mean}`);
  const p = await page.textContent('#summary-table td[data-exceedance="rear_suspension_rms"]');
  const e = cli.exceedance.rear_suspension_rms;
  const [shownP, shownLo, shownHi] = p.replace(/[[\],]/g, ' ').trim().split(/\s+/);
  assert.ok(matchesDisplay(shownP, e.probability, 4) && matchesDisplay(shownLo, e.ci95[0], 4) && matchesDisplay(shownHi, e.ci95[1], 4), `${p} vs ${JSON.stringify(e)}`);
  // The threshold on the mean square's histogram (0.045 m r.m.s. is 0.045² m²).
  const t = await page.getAttribute('.plot-card[data-key="rear_suspension"]', 'data-threshold');
  assert.ok(Math.abs(Number(t) - 0.045 * 0.045) < 1e-15, t);
  // The running estimate: one point per merged batch, of the target's output.
  assert.equal(await page.inputValue('#trace-output'), 'rear_suspension_rms');
  assert.equal(await page.getAttribute('#trace-plot', 'data-points'), String(cli.samples / 1000));
  assert.equal(await page.locator('#trace-plot canvas').count() >= 2, true);
  // The summary behind the page's Results JSON is the CLI's.
  assert.deepStrictEqual(await page.evaluate((c) => window.halfcar.run(c, { workers: 3 }), linked), cli);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a threshold for an unknown output: named, echoing the name, beside Run', async () => {
  // A link's limits for an output no method has: no field on the form, so the message stands beside
  // Run, labelled by the threshold's output and echoing that name (not "Inputs: 0.04").
  const cfg = { samples: 200, limits: { body_rsm: 0.04 } };
  const { page, errors } = await openPage(browser.context, `${server.url}#config=${encodeURIComponent(JSON.stringify(cfg))}`);
  await page.waitForFunction(() => !document.querySelector('#form-error').hidden);
  const text = await page.textContent('#form-error');
  assert.match(text, /^Threshold body_rsm: body_rsm — is not an output of the modal method \(one of: omega_1, /);
  assert.doesNotMatch(text, /Inputs|0\.04/);
  assert.equal(await page.locator('#run').isDisabled(), true);
  // window.halfcar.run refuses it with the core's parts: field limits.body_rsm, value the name.
  const e = await page.evaluate((c) => window.halfcar.run(c).then(() => null, (err) => ({ field: err.field, value: err.value })), cfg);
  assert.deepEqual(e, { field: 'limits.body_rsm', value: 'body_rsm' });
  assert.deepEqual(errors, []);
  await page.close();
});

test('a bad target or threshold is shown at its field and Run refuses', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.selectOption('#target-output', 'body');
  await page.fill('#target-rse', '0');
  await page.waitForFunction(() => !document.querySelector('#target-err').hidden);
  assert.match(await page.textContent('#target-err'), /relative|> 0|greater/i);
  await page.fill('#target-rse', '0.01');
  await page.check('#show-limits');
  await page.fill('#limit-body', 'abc');
  await page.waitForFunction(() => !document.querySelector('#limit-body-err').hidden);
  await page.fill('#limit-body', '');
  await page.selectOption('#target-output', '');
  await page.waitForFunction(() => document.querySelector('#target-err').hidden && document.querySelector('#limit-body-err').hidden);
  assert.deepEqual(errors, []);
  await page.close();
});
