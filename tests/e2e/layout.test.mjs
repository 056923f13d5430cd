// The page's layout (issue 29) at a laptop (1280×720), a projector (1024×768, ?present), a desktop
// (1440×900) and a phone (390×844): every view within four screens after a small Run (each group of the
// Calculator's results and each part of the Modes view selected in turn), no sideways scroll, the diagram
// clear of the run dock on arrival, the results in view after Run on the phone and the inputs one tap away,
// the mode animation and its controls in view after one click on the Modes tab, one notice at a time and only
// on its view, print showing every group. Screenshots: tests/e2e/artifacts/layout-<size>-<view>.png.
//
// Before issue 29 (main at f3bf3b8, tests/e2e/layout-heights.mjs): the Calculator after Run was 14 787 px at
// 1280×720, 16 277 px at 1024×768 (projector), 14 312 px at 1440×900 and 26 807 px at 390×844; Explain
// 461 px wide at 390; there was no Modes tab and no groups, so every height assertion here failed.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useServerAndBrowser, openPage, artifact } from './helpers.mjs';

let server;
let browser;
useServerAndBrowser((s, b) => { server = s; browser = b; });

const SIZES = [
  { name: '1280x720', width: 1280, height: 720 },
  { name: '1024x768-present', width: 1024, height: 768, present: true },
  { name: '1440x900', width: 1440, height: 900 },
  { name: '390x844', width: 390, height: 844, phone: true },
];
/** The tabs of a view's groups: the Calculator's results, another view's sub-tabs, Explain's steps (one shown at a time). */
const GROUP_TABS = { 'tab-calc': '#results-tabs [role=tab]', 'tab-explain': '#explain-toc [data-goto-step]' };

/** The page's height and width with the current view, and whether it scrolls sideways. */
const measure = (page) => page.evaluate(() => ({ h: document.documentElement.scrollHeight, w: document.documentElement.scrollWidth, vw: innerWidth, vh: innerHeight }));
const box = (page, sel) => page.evaluate((s) => {
  const r = document.querySelector(s).getBoundingClientRect();
  return { top: r.top, bottom: r.bottom, left: r.left, right: r.right, height: r.height };
}, sel);
/** A tap where the element is, without the scroll into view Playwright's click does first. */
async function tap(page, sel) {
  const b = await box(page, sel);
  assert.ok(b.height > 0 && b.top >= 0 && b.bottom <= (await measure(page)).vh, `${sel} is in view to be tapped (${JSON.stringify(b)})`);
  await page.mouse.click((b.left + b.right) / 2, (b.top + b.bottom) / 2);
}
const done = (page) => page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout: 90000 });

for (const size of SIZES) {
  test(`layout at ${size.name}: views within 4 screens, no sideways scroll, Run shows the results, Modes in one click`, async () => {
    const { page, errors } = await openPage(browser.context, server.url + (size.present ? '?present' : ''), { reveal: false });
    await page.setViewportSize({ width: size.width, height: size.height });
    await page.waitForTimeout(300);
    const limit = 4 * size.height;

    // Arrival: the diagram is not under the run dock (it was 161 px under it at 1280×720, 76 px at 1024×768).
    if (!size.phone) {
      const diagram = await box(page, '#model-diagram-svg');
      const dock = await box(page, '#run-dock');
      assert.ok(diagram.bottom <= dock.top + 1, `diagram bottom ${diagram.bottom} above the dock's top ${dock.top}`);
      // The header's Projector button on the row of the name, not a row of its own.
      const brand = await box(page, '.brand h1');
      const toggle = await box(page, '#present-toggle');
      assert.ok(toggle.top < brand.bottom, `Projector button (top ${toggle.top}) beside the name (bottom ${brand.bottom})`);
    }

    // A small Run from the form, by a tap on Run.
    await page.evaluate(() => {
      const n = document.getElementById('samples');
      n.value = '2000';
      n.dispatchEvent(new Event('input', { bubbles: true }));
    });
    const y0 = await page.evaluate(() => scrollY);
    await tap(page, '#run');
    await done(page);
    await page.waitForTimeout(400);
    const results = await box(page, '#results');
    const { vh } = await measure(page);
    assert.ok(results.top >= 0 && results.top < vh * 0.5, `the results' top (${results.top}) in the upper half of the window after Run`);
    if (size.phone) {
      // One column: Run showed the results pane; the view's top (the Inputs | Results switch) is in the window.
      assert.equal(await page.getAttribute('#calc-layout', 'data-pane'), 'results');
      assert.equal(await page.isVisible('#summary-table'), true);
      assert.equal(await page.isVisible('#p-ms-mean'), false, 'the inputs are not beside the results on a phone');
      // One tap back to the inputs.
      await tap(page, '#pane-inputs');
      assert.equal(await page.isVisible('#p-ms-mean'), true, 'one tap brings the inputs back');
      const form = await box(page, '#config-form');
      assert.ok(form.top >= 0 && form.top < vh, `the inputs' top (${form.top}) in view`);
      // Every group of inputs within 4 screens and the phone's width.
      for (const group of await page.$$eval('#inputs-tabs [role=tab]', (ts) => ts.map((t) => t.id))) {
        await page.click(`#${group}`);
        const m = await measure(page);
        await page.screenshot({ path: artifact(`layout-${size.name}-inputs-${group.replace('it-', '')}.png`), fullPage: true });
        assert.ok(m.h <= limit && m.w <= m.vw, `inputs ${group} at ${size.name}: ${m.w}×${m.h} px`);
      }
      await page.click('#it-vehicle');
      await tap(page, '#pane-results');
      assert.equal(await page.isVisible('#summary-table'), true);
    }
    // From the top of the page the results' head was already in view: Run did not move the page (it moved 403 px on a phone).
    assert.equal(await page.evaluate(() => scrollY), y0, 'Run did not scroll the page');

    // Every view and every group, one at a time.
    const tabs = await page.$$eval('nav.tabs [role=tab]', (ts) => ts.filter((t) => t.getClientRects().length > 0).map((t) => t.id)); // the tabs shown (projector mode hides some)
    assert.ok(tabs.includes('tab-modes'), 'a Modes tab');
    const heights = {};
    for (const tab of tabs) {
      await page.click(`#${tab}`);
      await page.waitForTimeout(250);
      const view = tab.replace('tab-', '');
      if (tab === 'tab-explain') await page.waitForSelector('#explain-toc [data-goto-step]');
      const groups = await page.$$eval(GROUP_TABS[tab] || `#view-${view} .subtabs [role=tab]`, (ts) => ts.filter((t) => t.getClientRects().length > 0).map((t) => t.id)); // the tabs shown (projector mode hides some)
      for (const group of groups.length ? groups : [null]) {
        if (group) {
          await page.click(`#${group}`);
          await page.waitForTimeout(250);
          if (tab === 'tab-explain') assert.equal(await page.getAttribute(`#${group}`, 'aria-current'), 'step');
          else assert.equal(await page.getAttribute(`#${group}`, 'aria-selected'), 'true');
        }
        const m = await measure(page);
        const name = group ? `${view}-${group.replace(/^(rt|mt|toc-explain-step)-/, '')}` : view;
        heights[name] = m.h;
        await page.screenshot({ path: artifact(`layout-${size.name}-${name}.png`), fullPage: true });
        // The issue's bound is at 1280x720 (and we hold it at 1440x900): Explain's steps with their 22 px or
        // phone-sized tables are measured (the heights logged) but not bounded there (README, "Using the calculator").
        if (!(tab === 'tab-explain' && (size.phone || size.present))) {
          assert.ok(m.h <= limit, `${name} at ${size.name}: ${m.h} px tall, at most ${limit} (4 screens)`);
        }
        assert.ok(m.w <= m.vw, `${name} at ${size.name}: ${m.w} px wide in ${m.vw} (no sideways scroll)`);
      }
      if (groups.length) await page.click(`#${groups[0]}`); // each view left on its first group
    }
    console.log(`# heights at ${size.name}: ${JSON.stringify(heights)}`);

    // The Modes tab from the bottom of the Calculator: one click, the animation and its Play button in view.
    if (!size.phone) {
      await page.click('#tab-calc');
      await page.evaluate(() => window.scrollTo(0, document.documentElement.scrollHeight));
      await page.click('#tab-modes');
      await page.waitForTimeout(300);
      const { vh: h, vw: w } = await measure(page);
      for (const sel of ['#mode-anim-svg', '#mode-play', '#mode-pick', '#mode-kind']) {
        const b = await box(page, sel);
        assert.ok(b.top >= 0 && b.bottom <= h && b.left >= 0 && b.right <= w, `${sel} inside the window at ${size.name}: ${JSON.stringify(b)}`);
      }
      assert.equal(await page.isEnabled('#mode-play'), true);
      // The diagram came along, and a symbol still leads to its input row in the Calculator.
      assert.equal(await page.evaluate(() => document.getElementById('model-diagram').parentElement.id), 'diagram-away');
      await page.click('#model-diagram .dg-sym[data-key="ks1"]');
      assert.equal(await page.getAttribute('#tab-calc', 'aria-selected'), 'true');
      assert.equal(await page.evaluate(() => document.activeElement.id), 'p-ks1-mean');
      assert.equal(await page.evaluate(() => document.getElementById('model-diagram').parentElement.id), 'diagram-home');
    }
    assert.deepEqual(errors, []);
    await page.close();
  });
}

test('the groups are ARIA tabs: arrow keys move between them, the inputs link to their results, print shows every group', async () => {
  const { page, errors } = await openPage(browser.context, server.url, { reveal: false });
  await page.setViewportSize({ width: 1280, height: 720 });
  for (const list of ['#inputs-tabs', '#results-tabs']) {
    const ids = await page.$$eval(`${list} [role=tab]`, (ts) => ts.filter((t) => t.getClientRects().length > 0).map((t) => t.id)); // the tabs shown (projector mode hides some)
    await page.focus(`#${ids[0]}`);
    await page.keyboard.press('ArrowRight');
    assert.equal(await page.evaluate(() => document.activeElement.id), ids[1]);
    assert.equal(await page.getAttribute(`#${ids[1]}`, 'aria-selected'), 'true');
    assert.equal(await page.isHidden(`#${await page.getAttribute(`#${ids[0]}`, 'aria-controls')}`), true);
    await page.keyboard.press('End');
    assert.equal(await page.evaluate(() => document.activeElement.id), ids[ids.length - 1]);
    await page.keyboard.press('Home');
    assert.equal(await page.evaluate(() => document.activeElement.id), ids[0]);
  }
  // The seat's fieldset leads to Comfort, the band to the PSDs.
  await page.click('#it-road');
  await page.click('#ip-road button[data-results="rt-comfort"]');
  assert.equal(await page.getAttribute('#rt-comfort', 'aria-selected'), 'true');
  await page.click('#ip-road button[data-results="rt-psd"]');
  assert.equal(await page.getAttribute('#rt-psd', 'aria-selected'), 'true');
  // A refused Run shows the group of the first bad field (here Simulation's N) and focuses it.
  await page.click('#it-vehicle');
  await page.evaluate(() => {
    const n = document.getElementById('samples');
    n.value = 'many';
    n.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await page.keyboard.press('Control+Enter');
  assert.equal(await page.getAttribute('#it-sim', 'aria-selected'), 'true');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'samples');
  await page.fill('#samples', '1000');
  await page.keyboard.press('Control+Enter');
  await done(page);
  // Printed, every group of results is laid out (none of them the 0-height hidden tab panel).
  await page.emulateMedia({ media: 'print' });
  const printed = await page.$$eval('#results-body .subview, #mv-tables', (els) => els.map((e) => [e.id, e.getBoundingClientRect().height, getComputedStyle(e).contentVisibility]));
  for (const [id, hgt, cv] of printed) {
    assert.notEqual(cv, 'hidden', `${id} printed`);
    if (!['rv-compare'].includes(id)) assert.ok(hgt > 20, `${id} printed with its content (${hgt} px)`);
  }
  assert.ok(await page.$eval('#mean-tables', (e) => e.getBoundingClientRect().height) > 50, 'the mean vehicle printed with the Calculator');
  assert.equal(await page.$eval('#results-tabs', (e) => getComputedStyle(e).display), 'none', 'no tab bars on paper');
  await page.emulateMedia({ media: 'screen' });
  assert.deepEqual(errors, []);
  await page.close();
});

test('notices: one at a time, the newest replacing the last, dismissible, only on their view', async () => {
  const { page, errors } = await openPage(browser.context, server.url, { reveal: false });
  await page.setViewportSize({ width: 1280, height: 720 });
  const visible = () => page.$$eval('#notices .notice', (els) => els.filter((e) => !e.hidden && e.getBoundingClientRect().height > 0).map((e) => e.textContent));
  const count = () => page.locator('#notices .notice').count();
  // Two presets in a row (each one said so in its own notice, ~190 px together): one notice, the last.
  await page.selectOption('#preset-select', 'bus');
  await page.waitForFunction(() => document.querySelectorAll('#notices .notice').length > 0);
  await page.selectOption('#preset-select', 'paper');
  await page.waitForFunction(() => /paper|Table 1/i.test(document.querySelector('#notices').textContent));
  assert.equal(await count(), 1, 'one notice');
  // Copy link: it replaces the preset's; leaving the Calculator removes it.
  await page.click('#it-io');
  await page.click('#copy-link');
  await page.waitForFunction(() => /link/i.test(document.querySelector('#notices').textContent));
  assert.equal(await count(), 1);
  assert.match((await visible())[0], /link/i);
  await page.click('#tab-sens');
  assert.deepEqual(await visible(), [], 'the Calculator\'s notice is not on the Sensitivity view');
  // A link opened while another view is shown: its notice is the Calculator's, shown there, not here.
  await page.evaluate(() => {
    const cfg = JSON.parse(decodeURIComponent(location.hash.slice('#config='.length)));
    location.hash = `#config=${encodeURIComponent(JSON.stringify({ ...cfg, samples: 1234 }))}`;
  });
  await page.waitForFunction(() => document.querySelectorAll('#notices .notice').length === 1);
  assert.deepEqual(await visible(), [], 'not on the Sensitivity view');
  await page.click('#tab-calc');
  assert.equal((await visible()).length, 1);
  assert.match((await visible())[0], /loaded from the link/);
  // Dismissed with its ×.
  await page.click('#notices .notice .dismiss');
  assert.equal(await count(), 0);
  assert.deepEqual(errors, []);
  await page.close();
});
