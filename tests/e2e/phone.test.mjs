// Phones (390×844) and projector mode (1024×768, ?present), issue 29: the
// comparison and the summary readable without sideways scroll (one card per
// output in a narrow column, a table on a wide screen), a field error that
// wraps inside the screen, Explain and its tables without sideways scroll, and the charts'
// and drawings' text at least 0.8 of the page's text.
//
//   make build && node --test tests/e2e/phone.test.mjs
//
// HALFCAR_WWW=DIR serves DIR instead of www/ (to run these against another
// build, e.g. today's main, to see them fail there).

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launchBrowser, openPage, smallConfig, artifact } from './helpers.mjs';

let server;
let browser;
before(async () => {
  server = await startServer(process.env.HALFCAR_WWW ? { root: process.env.HALFCAR_WWW } : {});
  browser = await launchBrowser();
});
after(async () => {
  if (browser) await browser.close();
  if (server) await server.stop();
});

const READABLE = 0.8; // drawn text at least this fraction of the page's body text

const withConfig = (cfg, query = '') => `${server.url}${query}#config=${encodeURIComponent(JSON.stringify(cfg))}`;

async function runDone(page) {
  await page.click('#run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout: 90000 });
}

/** A page at `width`×`height` with a baseline kept and a second run (c_s2 1500) compared with it. */
async function comparing(width, height) {
  const { page, errors } = await openPage(browser.context, withConfig(smallConfig({ samples: 1000 })));
  await page.setViewportSize({ width, height });
  await page.waitForFunction(() => document.querySelector('#samples').value === '1000');
  await runDone(page);
  await page.click('#pin-baseline');
  await page.fill('#p-cs2-mean', '1500');
  await runDone(page);
  await page.waitForSelector('#compare-table');
  return { page, errors };
}

test('390 px: the comparison and the summary fit the screen, Δ %, ratio and Δ/SE in view without sideways scroll', async () => {
  const { page, errors } = await comparing(390, 844);
  const m = await page.evaluate(() => {
    const vw = window.innerWidth;
    // The header rows are kept for screen readers, clipped to a 1 px box (their cells' boxes are not drawn).
    const hidden = (e) => { const head = e.closest('thead'); return head && head !== e && head.getBoundingClientRect().width <= 1; };
    const wide = [...document.querySelectorAll('#compare-section *, #summary-wrap *')]
      .filter((e) => !hidden(e))
      .map((e) => [e, e.getBoundingClientRect()])
      .filter(([, r]) => r.width > 0 && (r.width > vw || r.right > vw + 0.5 || r.left < -0.5))
      .map(([e, r]) => `${e.tagName}${e.id ? `#${e.id}` : ''}.${e.getAttribute('class') || ''} ${Math.round(r.left)}–${Math.round(r.right)}`);
    const wrap = (id) => { const el = document.getElementById(id); return [el.scrollWidth, el.clientWidth]; };
    return { vw, wide: wide.slice(0, 8), compare: wrap('compare-wrap'), summary: wrap('summary-wrap'), page: document.documentElement.scrollWidth };
  });
  assert.deepEqual(m.wide, [], `elements beyond the ${m.vw} px screen`);
  assert.ok(m.compare[0] <= m.compare[1], `the comparison is ${m.compare[0]} px in ${m.compare[1]} px`);
  assert.ok(m.summary[0] <= m.summary[1], `the summary is ${m.summary[0]} px in ${m.summary[1]} px`);
  assert.ok(m.page <= m.vw, `the page is ${m.page} px wide`);
  assert.equal(await page.isVisible('#summary-scroll-hint'), false, 'no scroll hint: nothing to scroll');
  // Every output's Δ %, ratio and Δ/SE lie on the screen, each named by its column's header.
  const key = 'rear_suspension'; // a mean square: the r.m.s. rows are hidden by "Responses as: mean square" (the default)
  await page.locator(`#compare-table tr[data-key="${key}"]`).scrollIntoViewIfNeeded();
  for (const [cmp, label] of [['percent', 'Δ %'], ['ratio', 'ratio'], ['z', 'Δ/SE']]) {
    const cell = page.locator(`#compare-table td[data-key="${key}"][data-cmp="${cmp}"]`);
    const box = await cell.boundingBox();
    assert.ok(box && box.width > 0 && box.x >= 0 && box.x + box.width <= 390, `${cmp}: ${JSON.stringify(box)}`);
    assert.equal(await cell.getAttribute('data-label'), label);
    const shown = await cell.evaluate((el) => getComputedStyle(el, '::before').content);
    assert.equal(shown, `"${label}"`, `${cmp}: its column named above it`);
  }
  assert.equal(await page.evaluate(() => window.scrollX), 0);
  await page.screenshot({ path: artifact('phone-compare-390.png') });
  await page.locator('#summary-table').scrollIntoViewIfNeeded();
  await page.screenshot({ path: artifact('phone-summary-390.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('1280 px: the comparison stays a table with its header row (for screen readers and a wide screen)', async () => {
  const { page, errors } = await comparing(1280, 720);
  const m = await page.evaluate(() => {
    const t = document.querySelector('#compare-table');
    const th = t.querySelector('thead th:last-child').getBoundingClientRect();
    return { display: getComputedStyle(t).display, row: getComputedStyle(t.querySelector('tbody tr[data-key]')).display, th: [th.width, th.height], fits: t.parentElement.scrollWidth <= t.parentElement.clientWidth };
  });
  assert.equal(m.display, 'table');
  assert.equal(m.row, 'table-row');
  assert.ok(m.th[0] > 10 && m.th[1] > 10, `the header cells are shown: ${m.th}`);
  assert.ok(m.fits, 'the table fits its column at 1280 px');
  assert.deepEqual(errors, []);
  await page.close();
});

test('390 px: a field error wraps inside the screen; Explain does not scroll sideways', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.setViewportSize({ width: 390, height: 844 });
  await page.fill('#p-ms-mean', '-5');
  const err = page.locator('#p-ms-mean-err');
  await err.waitFor({ state: 'visible' });
  const e = await err.evaluate((el) => {
    const r = el.getBoundingClientRect();
    return { left: r.left, right: r.right, height: r.height, line: parseFloat(getComputedStyle(el).lineHeight) || 1.2 * parseFloat(getComputedStyle(el).fontSize), text: el.textContent, vw: window.innerWidth, table: document.querySelector('.param-table').getBoundingClientRect().right };
  });
  assert.match(e.text, /must be a number above 0/);
  assert.ok(e.left >= 0 && e.right <= e.vw, `the error lies ${e.left}–${e.right} in ${e.vw} px`);
  assert.ok(e.height >= 1.8 * e.line, `it wraps: ${e.height} px high, lines of ${e.line} px`);
  assert.ok(e.table <= e.vw, `the parameter table ends at ${e.table} px`);
  await err.scrollIntoViewIfNeeded();
  await page.screenshot({ path: artifact('phone-field-error-390.png') });
  await page.fill('#p-ms-mean', '1794.4');
  await page.click('#tab-explain');
  await page.waitForSelector('#explain-steps .explain-step');
  const w = await page.evaluate(() => [document.documentElement.scrollWidth, window.innerWidth]);
  assert.ok(w[0] <= w[1], `Explain is ${w[0]} px wide in ${w[1]} px`);
  // Its tables do not scroll sideways inside either: one card per row, each number under its column's name.
  const inner = await page.$$eval('#view-explain .table-scroll', (els) => els.filter((e) => e.scrollWidth > e.clientWidth).map((e) => `${e.querySelector('table').dataset.table} ${e.scrollWidth}/${e.clientWidth}`));
  assert.deepEqual(inner, [], 'Explain tables wider than their column');
  assert.equal(await page.getAttribute('.explain-table[data-table="paper_mass"] tbody tr td:nth-of-type(1)', 'data-label'), 'xₛ₁', 'a header\'s subscript kept in its cells\' label');
  await page.screenshot({ path: artifact('phone-explain-390.png'), fullPage: false });
  assert.deepEqual(errors, []);
  await page.close();
});

/** Every chart's axis text and every drawing's text, in CSS px as drawn, against the body's text. */
async function textSizes(page) {
  return page.evaluate(() => {
    const body = parseFloat(getComputedStyle(document.body).fontSize);
    const charts = [...document.querySelectorAll('.uplot')].map((el) => Number(el.dataset.fontPx));
    const drawn = (sel) => [...document.querySelectorAll(sel)].filter((t) => t.getBoundingClientRect().width > 0 && t.textContent.trim()).map((t) => {
      const svg = t.ownerSVGElement;
      const vb = svg.viewBox.baseVal;
      const scale = vb && vb.width ? svg.getBoundingClientRect().width / vb.width : 1;
      return { what: `${t.getAttribute('class')} "${t.textContent}"`, px: parseFloat(getComputedStyle(t).fontSize) * scale };
    });
    const legends = [...document.querySelectorAll('.u-legend')].filter((e) => e.getBoundingClientRect().width > 0).map((e) => parseFloat(getComputedStyle(e).fontSize));
    return { body, charts, legends, diagram: drawn('#model-diagram text, #model-diagram tspan'), modes: drawn('#mode-shapes .mode-svg text') };
  });
}

function assertReadable(t, where) {
  const least = READABLE * t.body;
  assert.ok(t.charts.length > 0, `${where}: charts drawn`);
  for (const px of t.charts) assert.ok(px >= least, `${where}: a chart's axis text ${px} px < ${least} px (body ${t.body} px)`);
  for (const px of t.legends) assert.ok(px >= least, `${where}: a chart legend's text ${px} px < ${least} px`);
  assert.ok(t.diagram.length > 10, `${where}: the diagram's labels`);
  for (const d of t.diagram) assert.ok(d.px >= least - 0.05, `${where}: diagram ${d.what} ${d.px.toFixed(1)} px < ${least} px`);
  for (const d of t.modes) assert.ok(d.px >= least - 0.05, `${where}: mode shape ${d.what} ${d.px.toFixed(1)} px < ${least} px`);
}

test('projector mode at 1024×768: chart axes, the diagram and the mode shapes at ≥ 0.8 of the page text, also after the toggle', async () => {
  const { page, errors } = await openPage(browser.context, withConfig(smallConfig({ samples: 1000 }), '?present'));
  await page.setViewportSize({ width: 1024, height: 768 });
  await page.waitForFunction(() => document.querySelector('#samples').value === '1000');
  await runDone(page);
  await page.locator('#mode-shapes .mode-svg').first().scrollIntoViewIfNeeded();
  await page.waitForTimeout(300);
  const on = await textSizes(page);
  assert.equal(on.body, 22, 'projector mode: 22 px text');
  assert.ok(on.modes.length > 0, 'the mode shapes drawn');
  assertReadable(on, 'projector');
  await page.screenshot({ path: artifact('phone-projector-modes-1024.png') });
  await page.locator('#histograms .plot-card').first().scrollIntoViewIfNeeded();
  await page.screenshot({ path: artifact('phone-projector-charts-1024.png') });
  await page.evaluate(() => { document.querySelector('.inputs').scrollTop = 0; window.scrollTo(0, 0); });
  await page.screenshot({ path: artifact('phone-projector-diagram-1024.png') });
  // Off and on again: the live charts follow the page's text each time.
  await page.click('#present-toggle');
  await page.waitForTimeout(300);
  const off = await textSizes(page);
  assert.ok(off.body < 22);
  assertReadable(off, 'projector off');
  await page.click('#present-toggle');
  await page.waitForTimeout(300);
  const again = await textSizes(page);
  assertReadable(again, 'projector on again');
  assert.ok(Math.min(...again.charts) > Math.min(...off.charts), `the charts' text grew with the page's: ${Math.min(...off.charts)} → ${Math.min(...again.charts)} px`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('390 px: chart axes, the diagram and the mode shapes at ≥ 0.8 of the page text', async () => {
  const { page, errors } = await openPage(browser.context, withConfig(smallConfig({ samples: 1000 })));
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForFunction(() => document.querySelector('#samples').value === '1000');
  await runDone(page);
  await page.locator('#mode-shapes .mode-svg').first().scrollIntoViewIfNeeded();
  await page.waitForTimeout(300);
  const t = await textSizes(page);
  assertReadable(t, '390 px');
  await page.screenshot({ path: artifact('phone-modes-390.png') });
  assert.deepEqual(errors, []);
  await page.close();
});
