// Issue 29: the Ride drawing explained and readable. A legend names what the
// canvas draws (the solid and the dashed road, the body, the wheels, the
// springs and dampers, the orange seat dot), following the road's rear input;
// the canvas's text is the page's type in CSS pixels (a 390 px phone, and
// projector mode's 22 px) on a backing store of its displayed size ×
// devicePixelRatio; its button row wraps instead of pushing the page sideways
// at 390 px; and the shared player's keys work on the drawing (and on the mode
// animation's).
//
//   make build && node --test tests/e2e/ride-drawing.test.mjs

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useServerAndBrowser, openPage, smallConfig, artifact } from './helpers.mjs';

let server;
let browser;
useServerAndBrowser((s, b) => {
  server = s;
  browser = b;
});

const link = (cfg) => `${server.url}#config=${encodeURIComponent(JSON.stringify(cfg))}`;

async function simulate(page, duration = '10') {
  await page.click('#tab-ride');
  await page.fill('#ride-duration', duration);
  await page.click('#ride-run');
  await page.waitForSelector('#ride-rms-table');
  await page.waitForTimeout(300);
}

const canvasState = (page) => page.$eval('#ride-canvas', (c) => ({
  fontPx: Number(c.dataset.fontPx),
  backing: [c.width, c.height],
  shown: [c.clientWidth, c.clientHeight],
  dpr: window.devicePixelRatio,
}));

test('on a 390 px phone: the legend, readable canvas text, the button row wraps, no sideways scroll', async () => {
  const cfg = { ...smallConfig({ samples: 40, seed: 3 }), road: { class: 'B', rear_input: 'independent', speed: 20 }, seat: { x: -0.4 } };
  const { page, errors } = await openPage(browser.context, link(cfg));
  await page.setViewportSize({ width: 390, height: 844 });
  await simulate(page);
  const items = await page.$$eval('#ride-legend li', (lis) => lis.map((li) => li.textContent.trim()));
  assert.equal(items.length, 6, items.join(' | '));
  assert.match(items[0], /road profile under the front wheel/);
  assert.match(items[1], /dashed.*independent/, 'the dashed road is the rear wheel\'s own');
  assert.match(items.join(' '), /seat, 0\.4 m behind the CG/);
  assert.match(items.join(' '), /springs.*dampers/);
  const c = await canvasState(page);
  assert.ok(c.fontPx >= 14, `canvas text ${c.fontPx} CSS px`);
  assert.deepEqual(c.backing, c.shown.map((x) => Math.round(x * c.dpr)), 'the backing store is the displayed size');
  assert.ok(c.shown[1] >= 150, `the drawing is ${c.shown[1]} px tall`);
  const fits = await page.evaluate(() => ({
    page: document.scrollingElement.scrollWidth,
    width: innerWidth,
    buttons: Math.max(...[...document.querySelectorAll('#view-ride .run-bar button')].map((b) => b.getBoundingClientRect().right)),
  }));
  assert.ok(fits.page <= fits.width, `page ${fits.page} px wide in ${fits.width}`);
  assert.ok(fits.buttons <= fits.width, `the buttons end at ${fits.buttons} px`);
  await page.locator('#ride-canvas').scrollIntoViewIfNeeded();
  await page.screenshot({ path: artifact('ride-phone.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('projector mode: the canvas text is the page\'s 22 px; a delayed rear wheel has one road line; the keys play, pause and step', async () => {
  const cfg = { ...smallConfig({ samples: 40, seed: 3 }), road: { class: 'C', rear_input: 'delayed', speed: 20 } };
  const { page, errors } = await openPage(browser.context, `${server.url}?present#config=${encodeURIComponent(JSON.stringify(cfg))}`);
  await page.setViewportSize({ width: 1024, height: 768 });
  await simulate(page);
  const c = await canvasState(page);
  assert.equal(c.fontPx, 22, 'projector mode\'s page text');
  assert.deepEqual(c.backing, c.shown.map((x) => Math.round(x * c.dpr)));
  const items = await page.$$eval('#ride-legend li', (lis) => lis.map((li) => li.textContent.trim()));
  assert.equal(items.length, 5, items.join(' | '));
  assert.match(items[0], /rear wheel follows/);
  assert.doesNotMatch(items.join(' '), /dashed/);
  assert.match(items.join(' '), /seat, above the CG/);
  // The player's keys on the drawing.
  await page.focus('#ride-canvas');
  assert.equal(await page.getAttribute('#ride-play', 'aria-pressed'), 'true');
  await page.keyboard.press('Space');
  assert.equal(await page.getAttribute('#ride-play', 'aria-pressed'), 'false');
  // Paused: a step on, then one more and one back, come to the same picture (both drawn by a step; the
  // picture before the first step may be the ride's first frame, drawn before the page had settled).
  const picture = () => page.evaluate(() => document.getElementById('ride-canvas').toDataURL());
  await page.keyboard.press('ArrowRight');
  const still = await picture();
  await page.keyboard.press('ArrowRight');
  assert.notEqual(await picture(), still, '→ steps on');
  await page.keyboard.press('ArrowLeft');
  assert.equal(await picture(), still, '← steps back');
  await page.keyboard.press('k');
  assert.equal(await page.getAttribute('#ride-play', 'aria-pressed'), 'true');
  await page.locator('#ride-canvas').scrollIntoViewIfNeeded();
  await page.screenshot({ path: artifact('ride-present.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('the mode animation shares the player: its drawing takes the same keys', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.click('#tab-modes'); // the animation is the Modes tab's (issue 29); it plays only while on screen
  await page.waitForFunction(() => window.halfcar._test.modeState().frames > 0 && window.halfcar._test.modeState().playing);
  await page.focus('#mode-anim-svg');
  await page.keyboard.press('Space');
  assert.equal(await page.getAttribute('#mode-play', 'aria-pressed'), 'false');
  const frame = (await page.evaluate(() => window.halfcar._test.modeState())).frame;
  const frames = (await page.evaluate(() => window.halfcar._test.modeState())).frames;
  await page.keyboard.press('ArrowRight');
  assert.equal((await page.evaluate(() => window.halfcar._test.modeState())).frame, (frame + 1) % frames, '→ one frame on');
  await page.keyboard.press('ArrowLeft');
  await page.keyboard.press('ArrowLeft');
  assert.equal((await page.evaluate(() => window.halfcar._test.modeState())).frame, (frame - 1 + frames) % frames, '← one frame back, twice');
  assert.match(await page.textContent('#mode-status'), /Paused\. Stepped to frame/);
  await page.keyboard.press('K');
  assert.equal(await page.getAttribute('#mode-play', 'aria-pressed'), 'true');
  assert.deepEqual(errors, []);
  await page.close();
});
