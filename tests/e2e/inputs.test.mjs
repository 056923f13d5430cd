// Issue 18's input models on the page: per-parameter distributions, the
// Gaussian copula, the fixed wheelbase and the sampling scheme. A config
// using every new key run by window.halfcar.run equals `halfcar run` bit for
// bit (1 and 2 workers); the form, a link and an exported/imported config
// carry every key; bad input shows the core's message at its field; the
// density sketches are there with their labels; the null standard errors of
// a Sobol' run read "n/a" and its warnings are shown; screenshots at 1280×720.
//
//   make build && cargo build --release && node --test tests/e2e/inputs.test.mjs

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { useServerAndBrowser, openPage, cliRun, artifact } from './helpers.mjs';

let server;
let browser;

useServerAndBrowser((s, b) => {
  server = s;
  browser = b;
});

/** Every new key: four families and a fixed parameter, two correlations, the fixed wheelbase, Sobol' sampling (README's example, N = 2048). */
const modelsConfig = () => ({
  parameters: {
    ms: { cov: 0.1, distribution: 'lognormal' },
    ks1: { cov: 0.1 }, ks2: { cov: 0.1, distribution: 'lognormal' },
    cs1: { cov: 0.2, distribution: 'uniform' },
    cs2: { cov: 0.2, distribution: 'triangular' },
    kt1: { distribution: 'fixed' },
    l1: { cov: 0.05 },
  },
  correlation: [{ a: 'ks1', b: 'ks2', rho: 0.5 }, { a: 'cs1', b: 'cs2', rho: -0.3 }],
  geometry: { wheelbase: 'fixed' },
  sampling: 'sobol',
  samples: 2048,
  seed: 11,
});

/** A screenshot at 1280×720 with `selector` scrolled into view. */
async function shot(page, name, selector) {
  await page.setViewportSize({ width: 1280, height: 720 });
  if (selector) await page.locator(selector).first().scrollIntoViewIfNeeded();
  await page.screenshot({ path: artifact(name) });
}

const hashConfig = (page) => page.evaluate(() => JSON.parse(decodeURIComponent(location.hash.slice('#config='.length))));

/** What the form shows of the input models: distributions, correlation rows, wheelbase, sampling. */
const formModels = (page) => page.evaluate(() => ({
  dist: Object.fromEntries([...document.querySelectorAll('#param-rows select[id$="-dist"]')].map((s) => [s.id.slice(2, -5), s.value])),
  corr: [...document.querySelectorAll('#corr-rows li')].map((li) => [li.querySelector('.corr-a').value, li.querySelector('.corr-b').value, li.querySelector('.corr-rho').value]),
  fixed: document.querySelector('#wheelbase-fixed').checked,
  sampling: document.querySelector('#sampling').value,
}));

function assertFormShowsModels(m) {
  assert.deepEqual(m.dist, { ms: 'lognormal', Is: 'normal', mu1: 'normal', mu2: 'normal', cs1: 'uniform', cs2: 'triangular', ks1: 'normal', ks2: 'lognormal', kt1: 'fixed', kt2: 'normal', l1: 'normal', l2: 'normal' });
  assert.deepEqual(m.corr, [['ks1', 'ks2', '0.5'], ['cs1', 'cs2', '-0.3']]);
  assert.equal(m.fixed, true);
  assert.equal(m.sampling, 'sobol');
}

// Issue 28: a correlation with a parameter that is not drawn changes nothing; the run says so,
// and the page lists it with the run's other warnings, as the CLI's document does.
test('a correlation with a CoV-0 parameter is named in the run\'s warnings', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const cfg = { parameters: { ks1: { cov: 0.1 } }, correlation: [{ a: 'ks1', b: 'ks2', rho: 0.5 }], samples: 200, seed: 3 };
  const want = cliRun(cfg);
  const got = await page.evaluate((c) => window.halfcar.run(c, { workers: 1 }), cfg);
  assert.deepStrictEqual(got, want);
  assert.match(want.warnings[0], /^correlation\[0\]: the pair ks1–ks2 \(ρ = 0\.5\) has no effect: ks2 has CoV 0/);
  assert.equal(await page.locator('#run-warnings li').count(), want.warnings.length);
  assert.match(await page.textContent('#run-warnings'), /the pair ks1–ks2 \(ρ = 0\.5\) has no effect/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a config with every new key: the page gives the CLI\'s JSON bit for bit on 1 and 2 workers; the form, the link and Config JSON carry the keys', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const cfg = modelsConfig();
  const want = cliRun(cfg);
  assert.equal(want.config.sampling, 'sobol', 'the CLI echoes the keys');
  const one = await page.evaluate((c) => window.halfcar.run(c, { workers: 1 }), cfg);
  assert.deepStrictEqual(one, want, '1 worker');
  const two = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  assert.deepStrictEqual(two, want, '2 workers');

  // The form shows the keys, and reads back the same normalised config (the address bar holds what it reads).
  assertFormShowsModels(await formModels(page));
  assert.deepStrictEqual(await hashConfig(page), want.config, 'form -> config');

  // Sobol' with N = 2048: its standard errors are null, shown "n/a" with the reason; its warning under the table.
  assert.equal(want.outputs.omega_1.se_mean, null);
  const se = page.locator('td[data-key="omega_1"][data-stat="se_mean"]');
  assert.equal(await se.textContent(), 'n/a');
  assert.match(await se.getAttribute('title'), /Sobol′ design's samples are not independent/);
  assert.ok(want.warnings.length >= 1);
  assert.equal(await page.locator('#run-warnings li').count(), want.warnings.length);
  assert.match(await page.textContent('#run-warnings'), /standard errors are not available for a Sobol' design/);

  // Config JSON (the inputs of the run shown) is the run's config.
  const [conf] = await Promise.all([page.waitForEvent('download'), page.click('#export-config')]);
  const exported = JSON.parse(await readFile(await conf.path(), 'utf8'));
  assert.deepStrictEqual(exported, want.config);
  // The page's report (the core's, as `halfcar report`): the input models in its inputs section, FOSM's refusal in its place.
  assert.equal(await page.isVisible('#export-report'), true);
  const [rep] = await Promise.all([page.waitForEvent('download'), page.click('#export-report')]);
  const html = await readFile(await rep.path(), 'utf8');
  assert.match(html, /<p>Sampling: scrambled Sobol′ points\. Wheelbase: fixed: l<sub>2<\/sub> = L − l<sub>1<\/sub> with L = 2\.9870 m/);
  assert.match(html, /k<sub>s1<\/sub>–k<sub>s2<\/sub> ρ = 0\.5, c<sub>s1<\/sub>–c<sub>s2<\/sub> ρ = -0\.3\./, "ρ as typed (issue 29)");
  assert.match(html, /<td>lognormal \(σ<sub>ln<\/sub>²/);
  assert.match(html, /Not computed: FOSM estimates do not take correlated inputs/);
  await shot(page, 'inputs-results-1280.png', '#run-warnings');
  await shot(page, 'inputs-form-1280.png', '#corr-rows');
  assert.deepEqual(errors, []);
  await page.close();

  // Imported into a fresh page: the form shows every key, and reads it back the same.
  const fresh = await openPage(browser.context, server.url);
  await fresh.page.setInputFiles('#import-file', { name: 'config.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(exported)) });
  await fresh.page.waitForFunction(() => document.querySelector('#sampling').value === 'sobol');
  assertFormShowsModels(await formModels(fresh.page));
  assert.deepStrictEqual(await hashConfig(fresh.page), want.config, 'imported');
  assert.deepEqual(fresh.errors, []);
  await fresh.page.close();

  // A link: the same.
  const linked = await openPage(browser.context, `${server.url}#config=${encodeURIComponent(JSON.stringify(cfg))}`);
  assertFormShowsModels(await formModels(linked.page));
  assert.deepStrictEqual(await hashConfig(linked.page), want.config, 'from a link');
  assert.deepEqual(linked.errors, []);
  await linked.page.close();
});

// Issue 28: a matrix positive definite but too close to singular is called so, with the threshold,
// in the form's words (words.js passes the core's rule through).
test('a nearly singular correlation is refused as too close to singular, with its threshold', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.click('#corr-add');
  await page.selectOption('#corr-0-a', 'ks1');
  await page.selectOption('#corr-0-b', 'ks2');
  await page.fill('#corr-0-rho', '0.99999999999');
  await page.waitForSelector('#corr-err:not([hidden])');
  assert.equal(
    await page.textContent('#corr-err'),
    'Correlations: 1 pair(s) — the correlation matrix is too close to singular (smallest eigenvalue 1.000e-11, at most the 1e-10 the draws need): the pairs ks1–ks2 (0.99999999999) make it so; reduce their |rho|',
  );
  await page.fill('#corr-0-rho', '0.99999');
  await page.waitForFunction(() => document.querySelector('#corr-err').hidden);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the editors: a correlation added, a bad ρ and a matrix that is not positive definite at their fields, the wheelbase and sampling into the config', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  assert.equal(await page.locator('#corr-rows li').count(), 0);
  await page.click('#corr-add');
  await page.selectOption('#corr-0-a', 'ks1');
  await page.selectOption('#corr-0-b', 'ks2');
  await page.fill('#corr-0-rho', '0.4');
  assert.deepEqual((await hashConfig(page)).correlation, [{ a: 'ks1', b: 'ks2', rho: 0.4 }]);

  // |ρ| ≥ 1: the core's rule at the row, the field marked.
  await page.fill('#corr-0-rho', '1.5');
  await page.waitForSelector('#corr-0-err:not([hidden])');
  assert.match(await page.textContent('#corr-0-err'), /^Correlation 1, ρ: 1\.5 — must be in \(−1, 1\)$/);
  assert.equal(await page.getAttribute('#corr-0-rho', 'aria-invalid'), 'true');
  await page.fill('#corr-0-rho', 'abc');
  assert.match(await page.textContent('#corr-0-err'), /^Correlation 1, ρ: “abc” is not a number$/);

  // Three pairs that cannot hold together: ρ(ks1,ks2) = ρ(ks1,kt1) = 0.9, ρ(ks2,kt1) = −0.9 gives
  // det = 1 − 3·0.81 − 2·0.729 < 0; the message names the pairs and the smallest eigenvalue.
  // (numpy: np.linalg.eigvalsh([[1,.9,.9],[.9,1,-.9],[.9,-.9,1]]).min() = -0.8)
  await page.fill('#corr-0-rho', '0.9');
  await page.click('#corr-add');
  await page.selectOption('#corr-1-a', 'ks1');
  await page.selectOption('#corr-1-b', 'kt1');
  await page.fill('#corr-1-rho', '0.9');
  await page.click('#corr-add');
  await page.selectOption('#corr-2-a', 'ks2');
  await page.selectOption('#corr-2-b', 'kt1');
  await page.fill('#corr-2-rho', '-0.9');
  await page.waitForSelector('#corr-err:not([hidden])');
  const pd = await page.textContent('#corr-err');
  assert.match(pd, /not positive definite \(smallest eigenvalue -8\.000e-1\)/);
  assert.match(pd, /ks1–ks2 \(0\.9\), ks1–kt1 \(0\.9\), ks2–kt1 \(-0\.9\)/);
  await shot(page, 'inputs-correlation-error-1280.png', '#corr-err');
  // Removing one leaves two that still cannot hold (numpy: eigvalsh([[1,.9,.9],[.9,1,0],[.9,0,1]]).min() = -0.2728);
  // with ρ(ks1,kt1) = 0.3 they can (min 0.0513).
  await page.click('#corr-2 .corr-remove');
  assert.equal(await page.locator('#corr-rows li').count(), 2);
  await page.waitForFunction(() => /smallest eigenvalue -2\.728e-1/.test(document.querySelector('#corr-err').textContent));
  await page.fill('#corr-1-rho', '0.3');
  assert.equal(await page.isVisible('#corr-err'), false);
  assert.deepEqual((await hashConfig(page)).correlation, [{ a: 'ks1', b: 'ks2', rho: 0.9 }, { a: 'ks1', b: 'kt1', rho: 0.3 }]);

  // The fixed wheelbase with l2's CoV 0.1 (the page default): the core's message at l2's CoV.
  await page.check('#wheelbase-fixed');
  await page.waitForSelector('#p-l2-cov-err:not([hidden])');
  assert.match(await page.textContent('#p-l2-cov-err'), /l2 = L − l1 is not drawn: its cov must be 0/);
  await page.fill('#p-l2-cov', '0');
  assert.deepEqual((await hashConfig(page)).geometry, { wheelbase: 'fixed' });

  // A fixed parameter needs CoV 0; sampling into the config.
  await page.selectOption('#p-ms-dist', 'fixed');
  await page.waitForSelector('#p-ms-cov-err:not([hidden])');
  assert.match(await page.textContent('#p-ms-cov-err'), /a fixed parameter is its mean: its cov must be 0/);
  await page.selectOption('#p-ms-dist', 'uniform');
  await page.selectOption('#sampling', 'lhs');
  const h = await hashConfig(page);
  assert.equal(h.sampling, 'lhs');
  assert.equal(h.parameters.ms.distribution, 'uniform');
  assert.deepEqual(errors, []);
  await page.close();
});

test('the density sketches: one per row, from the core, labelled, redrawn as the user types', async () => {
  const { page, errors } = await openPage(browser.context, `${server.url}#config=${encodeURIComponent(JSON.stringify(modelsConfig()))}`);
  await page.waitForFunction(() => document.querySelectorAll('#param-rows .density-sketch svg path').length === 12);
  const label = (k) => page.getAttribute(`#p-${k}-sketch`, 'aria-label');
  // ms lognormal, mean 1794.4 kg, σ = 0.1·1794.4 = 179.44 kg (the family keeps the mean and σ).
  assert.match(await label('ms'), /^density of body mass: lognormal, mean 1794 kg, std 179\.4 kg$/);
  assert.match(await label('cs1'), /^density of .*: uniform, mean 1190 N s\/m, std 238\.0 N s\/m$/);
  assert.match(await label('kt1'), /^density of .*: fixed, mean .* std 0 N\/m$/);
  assert.equal(await page.getAttribute('#p-ms-sketch', 'role'), 'img');
  // Typed: the sketch follows (debounced); a bad CoV leaves none.
  await page.fill('#p-ms-cov', '0.2');
  await page.waitForFunction(() => /std 358\.9 kg/.test(document.querySelector('#p-ms-sketch').getAttribute('aria-label')));
  await page.fill('#p-ms-cov', '2');
  await page.waitForFunction(() => /none/.test(document.querySelector('#p-ms-sketch').getAttribute('aria-label')));
  assert.equal(await page.locator('#p-ms-sketch svg').count(), 0);
  await page.fill('#p-ms-cov', '0.1');
  await page.waitForFunction(() => document.querySelectorAll('#param-rows .density-sketch svg').length === 12);
  await shot(page, 'inputs-parameters-1280.png', '#p-ms-dist');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a link refused for its values loads whole: every value at its field with the core\'s message, nothing lost', async () => {
  const cfg = { ...modelsConfig(), correlation: [{ a: 'ks1', b: 'ks2', rho: 1.5 }] };
  cfg.parameters = { ...cfg.parameters, ms: { cov: 2, distribution: 'lognormal' } };
  const { page, errors } = await openPage(browser.context, `${server.url}#config=${encodeURIComponent(JSON.stringify(cfg))}`);
  await page.waitForSelector('#corr-0-err:not([hidden])');
  assert.match(await page.textContent('#corr-0-err'), /^Correlation 1, ρ: 1\.5 — must be in \(−1, 1\)$/);
  assert.equal(await page.inputValue('#corr-0-rho'), '1.5');
  assert.equal(await page.isVisible('#p-ms-cov-err'), true);
  assert.equal(await page.inputValue('#p-ms-cov'), '2');
  assert.match(await page.textContent('#notices'), /with errors/);
  // The rest of the link is in the form: families, wheelbase, sampling, N, seed.
  const m = await formModels(page);
  assert.equal(m.dist.ms, 'lognormal');
  assert.equal(m.dist.cs2, 'triangular');
  assert.equal(m.fixed, true);
  assert.equal(m.sampling, 'sobol');
  assert.equal(await page.inputValue('#samples'), '2048');
  assert.equal(await page.inputValue('#seed'), '11');
  // Mended at the fields, the link's config is the form's (and the address bar's).
  await page.fill('#corr-0-rho', '0.5');
  await page.fill('#p-ms-cov', '0.1');
  await page.waitForFunction(() => document.querySelector('#corr-0-err').hidden && document.querySelector('#p-ms-cov-err').hidden);
  const h = await hashConfig(page);
  assert.deepEqual(h.correlation, [{ a: 'ks1', b: 'ks2', rho: 0.5 }]);
  assert.deepEqual([h.sampling, h.samples, h.seed, h.parameters.ms.distribution], ['sobol', 2048, 11, 'lognormal']);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a link\'s values the form cannot hold are shown at their field, and a key given twice refuses the link whole', async () => {
  // An unknown target output: the select holds it (marked), the core's message is at the select, nothing is dropped.
  const cfg = { samples: 1234, target: { output: 'body_rsm', statistic: 'mean', relative_se: 0.01 } };
  let { page, errors } = await openPage(browser.context, `${server.url}#config=${encodeURIComponent(JSON.stringify(cfg))}`);
  await page.waitForSelector('#target-err:not([hidden])');
  assert.match(await page.textContent('#target-err'), /body_rsm/);
  assert.match(await page.textContent('#target-err'), /not an output/);
  assert.equal(await page.inputValue('#target-output'), 'body_rsm');
  assert.equal(await page.getAttribute('#target-output', 'aria-invalid'), 'true');
  assert.equal(await page.inputValue('#samples'), '1234');
  assert.match(await page.textContent('#notices'), /with errors: see the messages at their fields/);
  // Chosen another output, the error goes and the config carries it.
  await page.selectOption('#target-output', 'body');
  await page.waitForFunction(() => document.querySelector('#target-err').hidden);
  assert.equal((await hashConfig(page)).target.output, 'body');
  assert.deepEqual(errors, []);
  await page.close();

  // A key given twice is refused as the CLI and an import refuse it, at the two fields whose bad values a link
  // may otherwise give back (seat.x, road.class): the link does not load, the form keeps the defaults.
  for (const [text, field] of [['{"seed":77,"seat":{"x":5,"x":0.5}}', 'seat.x'], ['{"seed":77,"road":{"class":"Z","class":"C"}}', 'road.class']]) {
    ({ page, errors } = await openPage(browser.context, `${server.url}#config=${encodeURIComponent(text)}`));
    await page.waitForFunction(() => /not loaded/.test(document.querySelector('#notices').textContent));
    assert.match(await page.textContent('#notices'), new RegExp(`The link was not loaded: ${field.replace('.', '\\.')}: duplicate key`), text);
    assert.equal(await page.inputValue('#seed'), '1', text);
    assert.equal(await page.inputValue('#seat-x'), '0', text);
    assert.deepEqual(errors, []);
    await page.close();
  }
});
