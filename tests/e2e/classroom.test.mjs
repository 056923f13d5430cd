// The classroom pieces of the Calculator (issue 19): the labelled model
// diagram linked to the parameter rows, the vehicle presets (against
// `halfcar run --config presets/KEY.json`), and projector mode (?present).
//
//   make build && node --test tests/e2e/classroom.test.mjs

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { useServerAndBrowser, openPage, cliRun, artifact, ROOT, showResults } from './helpers.mjs';

let server;
let browser;

useServerAndBrowser((s, b) => {
  server = s;
  browser = b;
});

const PRESETS = ['paper', 'compact', 'suv', 'bus', 'race'];
const presetFile = (key) => JSON.parse(readFileSync(join(ROOT, 'presets', `${key}.json`), 'utf8'));
const KEYS = ['ms', 'Is', 'mu1', 'mu2', 'cs1', 'cs2', 'ks1', 'ks2', 'kt1', 'kt2', 'l1', 'l2'];

/** The attributes of the drawing that place the body: the CG's x and the two length spans (px). */
const geometry = (page) => page.evaluate(() => {
  const line = (key) => document.querySelector(`.dg-sym[data-key="${key}"] line`);
  const span = (key) => Math.abs(Number(line(key).getAttribute('x2')) - Number(line(key).getAttribute('x1')));
  return {
    cg: Number(document.querySelector('.dg-cg-ring').getAttribute('cx')),
    l1: span('l1'),
    l2: span('l2'),
    rearAxle: Number(line('l2').getAttribute('x1')),
  };
});

/** A frame later (the diagram redraws in the next animation frame). */
const nextFrames = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

test('the diagram: twelve labelled parameter symbols, the coordinates, a title and a description', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.setViewportSize({ width: 1280, height: 720 });
  const svg = page.locator('#model-diagram svg');
  await svg.waitFor();
  assert.equal(await page.locator('#model-diagram svg > title').count(), 1);
  assert.match(await page.textContent('#model-diagram svg > desc'), /front on the right/);
  const syms = await page.$$eval('.dg-sym', (els) => els.map((g) => ({
    key: g.dataset.key, role: g.getAttribute('role'), tab: g.getAttribute('tabindex'), name: g.getAttribute('aria-label'),
  })));
  assert.equal(syms.length, 12);
  assert.deepEqual(syms.map((x) => x.key).sort(), [...KEYS].sort());
  for (const x of syms) assert.equal(x.role, 'button');
  // One Tab stop for the drawing (roving tabindex): the body mass holds it first.
  assert.deepEqual(syms.filter((x) => x.tab === '0').map((x) => x.key), ['ms']);
  assert.equal(syms.filter((x) => x.tab === '-1').length, 11);
  // Named by symbol, meaning, value and unit (the Table 1 values of the page default).
  const name = (k) => syms.find((x) => x.key === k).name;
  assert.equal(name('ks1'), 'k_s1, front suspension stiffness, 66\u202f824.4 N/m');
  assert.equal(name('l2'), 'l_2, CG to rear axle, 1.716 m');
  assert.equal(name('Is'), 'I_s, body pitch inertia, 3\u202f443.05 kg m²');
  // The coordinates with their positive senses.
  const coords = await page.$$eval('.dg-coord[role="img"]', (els) => els.map((g) => g.getAttribute('aria-label')));
  for (const c of ['x_s,', 'θ,', 'x_u1,', 'x_u2,', 'x_r1,', 'x_r2,']) assert.ok(coords.some((t) => t.startsWith(c)), `${c} in ${coords}`);
  assert.match(coords.find((t) => t.startsWith('θ')), /nose up/);
  // Each length's label centred on its span, the two apart (not both crowding the CG's tick).
  const dims = await page.evaluate(() => Object.fromEntries(['l1', 'l2'].map((k) => {
    const t = document.querySelector(`.dg-sym[data-key="${k}"] text`).getBoundingClientRect();
    const line = document.querySelector(`.dg-sym[data-key="${k}"] line`).getBoundingClientRect();
    return [k, { text: [t.left, t.right], span: [line.left, line.right] }];
  })));
  for (const { text, span } of Object.values(dims)) assert.ok(Math.abs((text[0] + text[1]) / 2 - (span[0] + span[1]) / 2) < 1, JSON.stringify(dims));
  assert.ok(dims.l1.text[0] - dims.l2.text[1] >= 8, JSON.stringify(dims));
  // It fits the form's column at 1280×720.
  const box = await svg.boundingBox();
  const col = await page.locator('.inputs').boundingBox();
  assert.ok(box.width <= col.width && box.height < 720, JSON.stringify({ box, col }));
  await page.locator('#model-diagram').screenshot({ path: artifact('diagram.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('typing l1 moves the CG, to scale; a bad value keeps the drawing and shows the inline message', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const before = await geometry(page);
  // To scale: the spans are as l2 : l1 = 1.716 : 1.271.
  assert.ok(Math.abs(before.l2 / before.l1 - 1.716 / 1.271) < 1e-9, JSON.stringify(before));
  await page.fill('#p-l1-mean', '2.2');
  await nextFrames(page);
  const after = await geometry(page);
  assert.notEqual(after.cg, before.cg, 'the CG moved');
  assert.ok(Math.abs(after.l2 / after.l1 - 1.716 / 2.2) < 1e-9, JSON.stringify(after));
  assert.ok(Math.abs(after.cg - after.rearAxle - after.l2) < 1e-9, 'the CG is l2 from the rear axle');
  assert.match(await page.getAttribute('.dg-sym[data-key="l1"]', 'aria-label'), /2\.2 m/);

  // Not a number, then a value the core refuses: the last good drawing stays, the symbol is marked,
  // the field's message is the form's as before.
  for (const bad of ['abc', '-1']) {
    await page.fill('#p-l1-mean', bad);
    await nextFrames(page);
    assert.deepEqual(await geometry(page), after, `${bad}: the drawing is kept`);
    assert.equal(await page.locator('.dg-sym[data-key="l1"].dg-invalid').count(), 1, bad);
    assert.match(await page.getAttribute('.dg-sym[data-key="l1"]', 'aria-label'), /invalid value/);
    assert.equal(await page.isVisible('#p-l1-mean-err'), true);
    assert.ok((await page.textContent('#p-l1-mean-err')).length > 5);
    assert.equal(await page.getAttribute('#p-l1-mean', 'aria-invalid'), 'true');
    assert.equal(await page.inputValue('#p-l1-mean'), bad, 'nothing typed is lost');
  }
  await page.fill('#p-l1-mean', '1.271');
  await nextFrames(page);
  assert.equal(await page.locator('.dg-sym.dg-invalid').count(), 0);
  assert.deepEqual(await geometry(page), before);
  assert.deepEqual(errors, []);
  await page.close();
});

test('symbols and input rows are linked: hover, focus, click and the keyboard', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.setViewportSize({ width: 1280, height: 720 });
  const linked = () => page.$$eval('#param-rows tr.dg-linked', (els) => els.map((e) => e.dataset.key));
  const active = () => page.$$eval('.dg-sym.dg-active', (els) => els.map((e) => e.dataset.key));
  // Hovering a symbol highlights its row (and itself).
  await page.hover('.dg-sym[data-key="ks1"] .dg-label');
  assert.deepEqual(await linked(), ['ks1']);
  assert.deepEqual(await active(), ['ks1']);
  await page.mouse.move(5, 5);
  assert.deepEqual(await linked(), []);
  // Focusing an input highlights its symbol; hovering a row does too.
  await page.focus('#p-cs2-mean');
  assert.deepEqual(await active(), ['cs2']);
  assert.deepEqual(await linked(), ['cs2']);
  await page.focus('#p-cs2-cov');
  assert.deepEqual(await active(), ['cs2'], 'any field of the row');
  await page.evaluate(() => document.activeElement.blur());
  await page.hover('#param-rows tr[data-key="kt2"] .meaning');
  assert.deepEqual(await active(), ['kt2']);
  await page.mouse.move(5, 5);
  // Clicking a symbol focuses its input.
  await page.click('.dg-sym[data-key="mu1"]');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'p-mu1-mean');
  assert.deepEqual(await active(), ['mu1']);
  // The pointer off the drawing: the focused input scrolled the symbol away from under it, and
  // the browser's own pointer update after a scroll comes when it comes (the hover then raced the Tab below).
  await page.mouse.move(5, 5);
  // The keyboard: the drawing follows the preset menu in the tab order as one stop; the arrow
  // keys move between its symbols (and the stop with them); Enter goes to the input.
  await page.focus('#preset-select');
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.dataset.key), 'ms');
  assert.deepEqual(await linked(), ['ms'], 'focusing a symbol highlights its row');
  await page.keyboard.press('ArrowRight');
  const second = await page.evaluate(() => document.activeElement.dataset.key);
  assert.ok(KEYS.includes(second) && second !== 'ms', second);
  assert.deepEqual(await page.$$eval('.dg-sym[tabindex="0"]', (els) => els.map((e) => e.dataset.key)), [second]);
  await page.keyboard.press('ArrowLeft');
  assert.equal(await page.evaluate(() => document.activeElement.dataset.key), 'ms');
  await page.keyboard.press('End');
  await page.keyboard.press('Home');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.closest('.dg-sym')), null, 'Tab leaves the drawing');
  await page.keyboard.press('Shift+Tab');
  assert.equal(await page.evaluate(() => document.activeElement.dataset.key), second, 'back to the symbol last moved to');
  await page.keyboard.press('Enter');
  assert.equal(await page.evaluate(() => document.activeElement.id), `p-${second}-mean`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('each preset loads and validates, the hash follows, and Run gives the CLI numbers of presets/KEY.json', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const options = await page.$$eval('#preset-select option', (els) => els.map((o) => o.value));
  assert.deepEqual(options, ['', ...PRESETS]);
  // The page default is the paper's vehicle.
  assert.equal(await page.inputValue('#preset-select'), 'paper');
  // After the first, N is edited (600): each next preset asks, and is accepted.
  page.on('dialog', (d) => d.accept());
  for (const key of [...PRESETS.slice(1), 'paper']) {
    const file = presetFile(key);
    await page.selectOption('#preset-select', key);
    await page.waitForFunction((k) => document.querySelector('#preset-select').value === k, key);
    for (const p of KEYS) assert.equal(Number(await page.inputValue(`#p-${p}-mean`)), file.parameters[p].mean, `${key}.${p}`);
    assert.equal(await page.locator('#config-form [aria-invalid="true"]').count(), 0, `${key} validates`);
    assert.equal(await page.isDisabled('#run'), false);
    const hashCfg = await page.evaluate(() => JSON.parse(decodeURIComponent(location.hash.slice('#config='.length))));
    assert.deepStrictEqual(hashCfg, file, `${key}: the address holds the preset`);
    assert.ok((await page.textContent('#preset-summary')).includes('body modes'));
    // A small N, in the form and in the CLI's copy of the file.
    await page.fill('#samples', '600');
    const cfg = { ...file, samples: 600 };
    await page.click('#run');
    await page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout: 60000 });
    const [json] = await Promise.all([page.waitForEvent('download'), page.click('#export-json')]);
    const shown = JSON.parse(await readFile(await json.path(), 'utf8'));
    assert.deepStrictEqual(shown, cliRun(cfg), `${key}: the page's run is the CLI's`);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('a preset asks before replacing edited inputs, and Undo preset puts them back', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  // From the defaults (a preset): no question; Undo goes back to the paper's vehicle.
  let asked = 0;
  page.on('dialog', (d) => { asked += 1; d.dismiss(); });
  const hash0 = await page.evaluate(() => location.hash);
  await page.selectOption('#preset-select', 'compact');
  assert.equal(asked, 0);
  assert.equal(await page.inputValue('#p-ms-mean'), '1100');
  assert.notEqual(await page.evaluate(() => location.hash), hash0);
  assert.equal(await page.isVisible('#preset-undo'), true);
  await page.click('#preset-undo');
  assert.equal(await page.inputValue('#p-ms-mean'), '1794.4');
  assert.equal(await page.inputValue('#preset-select'), 'paper');
  assert.equal(await page.evaluate(() => location.hash), hash0);
  assert.equal(await page.isVisible('#preset-undo'), false);

  // Edited inputs: the question; dismissed, nothing changes.
  await page.fill('#p-ms-mean', '1800');
  assert.equal(await page.inputValue('#preset-select'), '', 'edited inputs are no preset');
  await page.selectOption('#preset-select', 'suv');
  assert.equal(asked, 1);
  assert.equal(await page.inputValue('#p-ms-mean'), '1800');
  assert.equal(await page.inputValue('#preset-select'), '');
  // Accepted: the preset, and Undo brings the edit back.
  page.removeAllListeners('dialog');
  page.once('dialog', (d) => { asked += 1; d.accept(); });
  await page.selectOption('#preset-select', 'suv');
  assert.equal(asked, 2);
  assert.equal(await page.inputValue('#p-ms-mean'), '1950');
  await page.click('#preset-undo');
  assert.equal(await page.inputValue('#p-ms-mean'), '1800');
  assert.equal(await page.inputValue('#p-l1-mean'), '1.271');
  // An edit after a preset drops the Undo (it would lose the edit).
  page.once('dialog', (d) => d.accept());
  await page.selectOption('#preset-select', 'bus');
  await page.waitForFunction(() => document.querySelector('#p-ms-mean').value === '12000');
  await page.fill('#p-ks1-mean', '230000');
  assert.equal(await page.isVisible('#preset-undo'), false);
  assert.deepEqual(errors, []);
  await page.close();
});

/** WCAG 2 contrast ratio of two CSS rgb() colours. */
function contrast(a, b) {
  const lum = (c) => {
    const [r, g, bl] = c.match(/\d+(\.\d+)?/g).slice(0, 3).map(Number).map((v) => {
      const x = v / 255;
      return x <= 0.03928 ? x / 12.92 : ((x + 0.055) / 1.055) ** 2.4;
    });
    return 0.2126 * r + 0.7152 * g + 0.0722 * bl;
  };
  const [hi, lo] = [lum(a), lum(b)].sort((x, y) => y - x);
  return (hi + 0.05) / (lo + 0.05);
}

test('projector mode: ?present and the toggle, larger type, high contrast, the essentials, no sideways scroll at 1280×720', async () => {
  const { page, errors } = await openPage(browser.context, `${server.url}?present`);
  await page.setViewportSize({ width: 1280, height: 720 });
  assert.equal(await page.evaluate(() => document.documentElement.classList.contains('present')), true);
  assert.equal(await page.getAttribute('#present-toggle', 'aria-pressed'), 'true');
  assert.equal(await page.evaluate(() => getComputedStyle(document.documentElement).fontSize), '22px');
  // The essentials stay, the advanced controls go.
  for (const id of ['#p-ms-mean', '#p-l1-mean', '#road-class', '#road-speed', '#run', '#preset-select']) assert.equal(await page.isVisible(id), true, id);
  for (const id of ['#corr-add', '#samples', '#sampling', '#target-output', '#band-lo', '#seat-x', '#import-file', '#p-ms-dist', '#show-limits']) {
    assert.equal(await page.isVisible(id), false, id);
  }
  // High contrast (WCAG AA: 4.5:1 for text) for the text the class dims elsewhere.
  for (const sel of ['.help', 'label[for="road-speed"]', '.param-table .sym', '#present-toggle']) {
    const [fg, bg] = await page.$eval(sel, (el) => {
      let b = el;
      let bgc = 'rgba(0, 0, 0, 0)';
      while (b && /rgba\(0, 0, 0, 0\)|transparent/.test(bgc)) { bgc = getComputedStyle(b).backgroundColor; b = b.parentElement; }
      return [getComputedStyle(el).color, bgc];
    });
    assert.ok(contrast(fg, bg) >= 4.5, `${sel}: ${fg} on ${bg}`);
  }
  await page.click('#run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout: 90000 });
  await page.waitForTimeout(300);
  const scroll = await page.evaluate(() => [document.documentElement.scrollWidth, window.innerWidth]);
  assert.ok(scroll[0] <= scroll[1], `no horizontal scroll: ${scroll}`);
  // Charts made with the wider lines draw their data: coloured strokes on the canvas
  // (they were once left empty, a redraw at construction unsetting their x scale).
  for (const sel of ['#histograms .plot-card canvas', '#psd-plot canvas']) {
    await showResults(page, sel.startsWith('#hist') ? 'rt-dist' : 'rt-psd'); // each in its group of results
    await page.locator(sel).first().scrollIntoViewIfNeeded();
    await page.waitForFunction((q) => {
      const c = document.querySelector(q);
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (Math.max(d[i], d[i + 1], d[i + 2]) - Math.min(d[i], d[i + 1], d[i + 2]) > 60) n += 1;
      return n > 500;
    }, sel, { timeout: 10000 });
  }
  // The mode shapes' strokes are twice as wide too (2 px as designed).
  await page.waitForSelector('.mode-svg .ground', { state: 'attached' });
  assert.equal(await page.$eval('.mode-svg .ground', (el) => getComputedStyle(el).strokeWidth), '4px');
  await page.evaluate(() => { document.querySelector('.inputs').scrollTop = 0; window.scrollTo(0, 0); });
  await page.screenshot({ path: artifact('present.png') });

  // The toggle: off, the address without ?present; on again, with it (a reload keeps it only so).
  await page.click('#present-toggle');
  assert.equal(await page.evaluate(() => document.documentElement.classList.contains('present')), false);
  assert.equal(await page.getAttribute('#present-toggle', 'aria-pressed'), 'false');
  assert.equal(await page.evaluate(() => location.search), '');
  assert.ok(await page.evaluate(() => location.hash.startsWith('#config=')), 'the hash is kept');
  assert.equal(await page.isVisible('#samples'), true);
  await page.click('#present-toggle');
  assert.equal(await page.evaluate(() => location.search), '?present');
  await page.reload();
  await page.waitForFunction(() => window.halfcar && window.halfcar.ready);
  assert.equal(await page.evaluate(() => document.documentElement.classList.contains('present')), true);
  await page.click('#present-toggle');
  await page.reload();
  await page.waitForFunction(() => window.halfcar && window.halfcar.ready);
  assert.equal(await page.evaluate(() => document.documentElement.classList.contains('present')), false, 'nothing else keeps it');
  assert.deepEqual(errors, []);
  await page.close();
});

test('on a 390 px phone the diagram fits and the page does not scroll sideways', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.setViewportSize({ width: 390, height: 800 });
  await nextFrames(page);
  await page.waitForTimeout(200);
  const [svgW, holderW, scrollW, innerW] = await page.evaluate(() => [
    document.querySelector('#model-diagram svg').getBoundingClientRect().width,
    document.querySelector('#model-diagram-svg').getBoundingClientRect().width,
    document.documentElement.scrollWidth, window.innerWidth]);
  assert.ok(svgW <= holderW + 0.5, `${svgW} in ${holderW}`);
  assert.ok(scrollW <= innerW, `${scrollW} > ${innerW}`);
  // The two length labels do not overlap there.
  const [a, b] = await page.$$eval('.dg-sym[data-key="l2"] text, .dg-sym[data-key="l1"] text', (els) => els.map((e) => e.getBoundingClientRect().toJSON()));
  assert.ok(a.right <= b.left + 0.5, JSON.stringify([a, b]));
  assert.deepEqual(errors, []);
  await page.close();
});
