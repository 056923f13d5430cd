// The Explain tab and the animated mode shapes (issue 19): every step of the
// tab carries the numbers of `halfcar explain --json` for the inputs shown,
// bit for bit (data-value holds each number as the core gave it); a result
// cell's "how is this computed?" link opens its step with the focus on it;
// the mode animation runs (frames advance), pauses (they stop), steps one
// frame, and starts still under prefers-reduced-motion. Screenshots
// tests/e2e/artifacts/explain.png and modes.png.
//
//   make build && cargo build --release && node --test tests/e2e/explain.test.mjs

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

/** `halfcar explain --config FILE --json` for `config`. */
function cliExplain(config) {
  const dir = mkdtempSync(join(tmpdir(), 'halfcar-explain-'));
  const file = join(dir, 'config.json');
  writeFileSync(file, JSON.stringify(config));
  try {
    return JSON.parse(execFileSync(ensureCli(), ['explain', '--config', file, '--json'], { encoding: 'utf8', maxBuffer: 64 << 20 }));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

const CONFIG = { ...smallConfig({ samples: 200, seed: 9, method: 'exact' }), road: { class: 'C', speed: 25, rear_input: 'delayed' } };

/** The steps as the page shows them: per step its equations, meaning, facts and tables, numbers from data-value. */
const shownSteps = (page) => page.$$eval('#explain-steps .explain-step', (els) => els.map((el) => ({
  id: el.id,
  equations: [...el.querySelectorAll('.equation-line')].map((e) => e.textContent),
  meaning: el.querySelector('.meaning').textContent,
  facts: [...el.querySelectorAll('dd[data-fact]')].map((d) => [d.dataset.fact, Number(d.dataset.value)]),
  tables: [...el.querySelectorAll('table[data-table]')].map((t) => ({
    key: t.dataset.table,
    rows: [...t.querySelectorAll('tbody tr')].map((tr) => [...tr.querySelectorAll('td')].map((td) => (td.dataset.value === 'inf' ? null : Number(td.dataset.value)))),
  })),
})));

test('the Explain tab shows every step with the numbers of `halfcar explain --json`, bit for bit', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.evaluate((c) => window.halfcar.run(c, { workers: 1 }), CONFIG);
  const want = cliExplain(CONFIG);
  await page.click('#tab-explain');
  await page.waitForSelector('#explain-step-mean-squares');
  assert.equal(await page.isVisible('#view-explain'), true);
  assert.equal(await page.getAttribute('#tab-explain', 'aria-selected'), 'true');
  assert.match(await page.textContent('#explain-inputs'), /ISO 8608 class C .* v = 25\.00 m\/s with the rear wheel on the front's track/);
  const shown = await shownSteps(page);
  assert.deepStrictEqual(shown.map((s) => s.id), ['explain-step-matrices', 'explain-step-modes', 'explain-step-damping',
    'explain-step-transfer', 'explain-step-road', 'explain-step-mean-squares']);
  assert.deepStrictEqual(shown, want.steps.map((s) => ({
    id: s.id,
    equations: s.equations,
    meaning: s.meaning,
    facts: s.facts.map((f) => [f.key, f.value]),
    tables: s.tables.map((t) => ({ key: t.key, rows: t.rows.map((r) => r.values) })),
  })), 'every number, equation and sentence of the CLI document');
  // A number as shown: six significant digits of its value.
  const w1 = await page.textContent('#explain-step-modes table[data-table="modes"] tbody tr:first-child td:nth-of-type(1)');
  assert.equal(w1, want.steps[1].tables[0].rows[0].values[0].toPrecision(6));
  // The inputs change while the tab is shown: it follows them.
  await page.click('#tab-calc');
  await page.fill('#road-speed', '30');
  await page.click('#tab-explain');
  await page.waitForFunction(() => /v = 30\.00 m\/s/.test(document.querySelector('#explain-inputs').textContent));
  await page.setViewportSize({ width: 1280, height: 900 });
  await page.screenshot({ path: artifact('explain.png'), fullPage: false });
  assert.deepStrictEqual(errors, []);
  await page.close();
});

test('a result cell\'s "how is this computed?" link opens its step of the Explain tab, with the focus on it', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.evaluate((c) => window.halfcar.run(c, { workers: 1 }), CONFIG);
  for (const [key, step] of [['omega_2', 'explain-step-modes'], ['zeta_3', 'explain-step-damping'], ['omega_damped_1', 'explain-step-damping'],
    ['seat_accel', 'explain-step-mean-squares'], ['front_tyre_rms', 'explain-step-mean-squares']]) {
    await page.click('#tab-calc');
    // The r.m.s. rows are shown with "Responses as: both" (the table shows the mean squares first).
    if (key.endsWith('_rms')) await page.check('input[name="summary-rows"][value="both"]');
    const link = page.locator(`#summary-table tr[data-key="${key}"] .explain-link`);
    assert.equal(await link.getAttribute('aria-label'), `How is ${key} computed? (Explain tab)`);
    // The header's text is still the output's (the "?" is CSS).
    assert.equal(await link.textContent(), '');
    await link.click();
    assert.equal(await page.getAttribute('#tab-explain', 'aria-selected'), 'true', key);
    assert.equal(await page.evaluate(() => document.activeElement && document.activeElement.id), step, key);
  }
  // One Tab stop per table: the arrow keys move along its "?" buttons, the stop follows.
  await page.click('#tab-calc');
  assert.equal(await page.locator('#summary-table .explain-link[tabindex="0"]').count(), 1);
  await page.focus('#summary-table .explain-link[tabindex="0"]');
  const first = await page.evaluate(() => document.activeElement.dataset.explainKey);
  await page.keyboard.press('ArrowDown');
  const second = await page.evaluate(() => ({ key: document.activeElement.dataset.explainKey, tab: document.activeElement.tabIndex }));
  assert.notEqual(second.key, first);
  assert.equal(second.tab, 0);
  assert.equal(await page.locator('#summary-table .explain-link[tabindex="0"]').count(), 1);
  // From the mean-vehicle tables (the Modes tab's second part) too, and by keyboard.
  await page.click('#tab-modes');
  await page.click('#mt-tables');
  await page.focus('#mean-tables .explain-link[data-explain-step="explain-step-mean-squares"]');
  await page.keyboard.press('Enter');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'explain-step-mean-squares');
  assert.deepStrictEqual(errors, []);
  await page.close();
});

test('the animation\'s frames are `halfcar modes --json` bit for bit (wasm = native), every mode and kind', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const dir = mkdtempSync(join(tmpdir(), 'halfcar-modes-'));
  const file = join(dir, 'config.json');
  writeFileSync(file, JSON.stringify(CONFIG));
  try {
    for (const mode of [1, 2, 3, 4]) {
      for (const kind of ['undamped', 'damped', 'exact']) {
        const want = JSON.parse(execFileSync(ensureCli(), ['modes', '--config', file, '--mode', String(mode), '--kind', kind, '--frames', '60', '--periods', '12'],
          { encoding: 'utf8', maxBuffer: 64 << 20 }));
        const got = await page.evaluate(([c, m, k]) => window.halfcar._test.modeMotion(c, m, k, 60, 12), [CONFIG, mode, kind]);
        assert.deepStrictEqual(got, want, `mode ${mode} ${kind}`);
      }
    }
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  // Arguments are not coerced: a fraction or text is refused with its field.
  const bad = await page.evaluate((c) => { try { window.halfcar._test.modeMotion(c, 1.5, 'exact', 60, 12); return null; } catch (e) { return [e.field, e.kind]; } }, CONFIG);
  assert.deepStrictEqual(bad, ['mode', 'invalid']);
  assert.deepStrictEqual(errors, []);
  await page.close();
});

/** The frame shown after `ms` milliseconds. */
async function frameAfter(page, ms) {
  await page.waitForTimeout(ms);
  return page.evaluate(() => window.halfcar._test.modeState().frame);
}

test('the mode animation runs, pauses, steps one frame, and shows the exact mode\'s phases', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.click('#tab-modes'); // the animation is the Modes tab's (issue 29)
  await page.locator('#mode-anim').scrollIntoViewIfNeeded();
  await page.waitForFunction(() => window.halfcar._test.modeState().frames > 0 && window.halfcar._test.modeState().playing);
  const a = await frameAfter(page, 0);
  const b = await frameAfter(page, 600);
  assert.notEqual(a, b, 'frames advance while playing');
  assert.match(await page.textContent('#mode-status'), /Mode 1, undamped.*f = 0\.7449 Hz.*(real time|slower).*Playing/);
  await page.click('#mode-play');
  assert.equal(await page.getAttribute('#mode-play', 'aria-pressed'), 'false');
  const c = await frameAfter(page, 100);
  assert.equal(await frameAfter(page, 500), c, 'paused: the frame stays');
  assert.match(await page.textContent('#mode-status'), /Paused/);
  await page.click('#mode-step');
  assert.equal(await frameAfter(page, 0), c + 1, 'Step: one frame on');
  assert.equal(await page.getAttribute('#mode-anim-svg', 'data-frame'), String(c + 1));
  // Mode 4 (front wheel hop, 7 Hz) is slowed: its period is shown for 1 to 2.5 s.
  await page.selectOption('#mode-pick', '4');
  await page.selectOption('#mode-kind', 'exact');
  const status = await page.textContent('#mode-status');
  assert.match(status, /Mode 4, the exact complex damped mode.*shown 10× slower.*one period takes 1\.4\d s.*ζ = 0\.16/, status);
  const phases = await page.$$eval('#mode-phase-table tbody td:nth-child(3)', (tds) => tds.map((td) => Number(td.dataset.value)));
  assert.equal(phases.length, 4);
  assert.ok(phases.includes(0), 'the largest point is the reference');
  assert.ok(phases.some((p) => Math.abs(p) > 1 && Math.abs(p) < 179), `the exact mode's points are not in phase: ${phases}`);
  await page.click('#mode-play');
  assert.notEqual(await frameAfter(page, 50), await frameAfter(page, 500), 'plays again');
  await page.click('#mode-play');
  await page.locator('#mode-anim').screenshot({ path: artifact('modes.png') });
  assert.deepStrictEqual(errors, []);
  await page.close();
});

test('under prefers-reduced-motion the mode animation starts still; Play starts it', async () => {
  const page = await browser.context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.emulateMedia({ reducedMotion: 'reduce' });
  await page.goto(server.url);
  await page.waitForFunction(() => window.halfcar && window.halfcar.ready);
  await page.evaluate(() => window.halfcar.ready);
  await page.click('#tab-modes'); // the animation is the Modes tab's (issue 29)
  await page.locator('#mode-anim').scrollIntoViewIfNeeded();
  await page.waitForFunction(() => window.halfcar._test.modeState().frames > 0);
  assert.equal(await page.evaluate(() => window.halfcar._test.modeState().playing), false);
  assert.equal(await frameAfter(page, 600), 0, 'still');
  assert.equal(await page.textContent('#mode-play'), 'Play');
  await page.click('#mode-play');
  assert.ok(await frameAfter(page, 600) > 0, 'Play still works');
  assert.deepStrictEqual(errors, []);
  await page.close();
});

test('the terms are defined where they first appear ("?" toggletips with the core\'s glossary), and Explain names outputs in words', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const glossary = await page.evaluate(async () => {
    const m = await import('./pkg/halfcar.js');
    return m.glossary();
  }).catch(() => null);
  // One "?" per term: mean square, r.m.s., CoV, PSD and the band.
  const keys = await page.$$eval('button.term-link', (bs) => bs.map((b) => b.dataset.termKey));
  assert.deepEqual([...keys].sort(), ['band', 'cov', 'mean-square', 'psd', 'rms']);
  // The CoV's: closed, then open with its definition, then closed by Escape.
  const cov = page.locator('button.term-link[data-term-key="cov"]');
  assert.equal(await cov.getAttribute('aria-expanded'), 'false');
  await cov.click();
  assert.equal(await cov.getAttribute('aria-expanded'), 'true');
  const tip = page.locator(`#${await cov.getAttribute('aria-controls')}`);
  assert.equal(await tip.isVisible(), true);
  assert.match(await tip.textContent(), /^CoV: coefficient of variation n = σ\/mean: the standard deviation as a share of the mean/);
  if (glossary) assert.ok((await tip.textContent()).endsWith(glossary.find((t) => t.key === 'cov').definition));
  await cov.press('Escape');
  assert.equal(await tip.isVisible(), false);
  // The band's and the mean square's sit in the band's legend; opening one does not touch the band's fields.
  const before = await page.inputValue('#band-lo');
  await page.click('button.term-link[data-term-key="mean-square"]');
  assert.match(await page.textContent('fieldset legend[data-term] + *, fieldset legend[data-term]'), /mean square: the average of the square of a response over time/);
  assert.equal(await page.inputValue('#band-lo'), before);
  // Explain: the mean squares' rows in words (no code names as subscripts), "mean square" said in words.
  await page.evaluate((c) => window.halfcar.run(c, { workers: 1 }), CONFIG);
  await page.click('#tab-explain');
  await page.waitForSelector('#explain-step-mean-squares');
  const row = await page.$eval('#explain-step-mean-squares tr[data-key="front_wheel"] th', (th) => th.innerHTML);
  assert.equal(row, 'mean square of front wheel x<sub>u1</sub> (m²)');
  const html = await page.$eval('#explain-step-mean-squares', (el) => el.innerHTML);
  assert.doesNotMatch(html, /front<sub>wheel<\/sub>|ride<sub>av/);
  assert.match(await page.textContent('#explain-step-mean-squares .meaning'), /^The mean square of an output is the average of the square of a response over time/);
  assert.deepEqual(errors, []);
  await page.close();
});
