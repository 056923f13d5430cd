// Measure the page's layout (issue 29): for each viewport, the document's
// height and width with each view selected (and each results sub-view of the
// Calculator), after a small run. Usage: node tests/e2e/layout-heights.mjs [url]
// (default: serve www/ on a free port). Prints a JSON line per size.
import { startServer, launchBrowser } from './helpers.mjs';

const SIZES = [
  { name: '1280x720', width: 1280, height: 720 },
  { name: '1024x768-present', width: 1024, height: 768, present: true },
  { name: '1440x900', width: 1440, height: 900 },
  { name: '390x844', width: 390, height: 844 },
];

const server = process.argv[2] ? null : await startServer();
const url = process.argv[2] || server.url;
const browser = await launchBrowser();
try {
  for (const size of SIZES) {
    const page = await browser.context.newPage();
    await page.setViewportSize({ width: size.width, height: size.height });
    await page.goto(url + (size.present ? '?present' : ''));
    await page.evaluate(() => window.halfcar.ready);
    const before = await page.evaluate(() => document.documentElement.scrollHeight);
    // The form's own inputs with N = 2000, run by its Run button (as a user does).
    // (projector mode hides the N field: set it and say so to the form)
    await page.evaluate(() => {
      const n = document.getElementById('samples');
      n.value = '2000';
      n.dispatchEvent(new Event('input', { bubbles: true }));
    });
    const y0 = await page.evaluate(() => scrollY);
    await page.click('#run');
    await page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout: 90000 });
    await page.waitForTimeout(800);
    const y1 = await page.evaluate(() => scrollY);
    const resultsTop = await page.evaluate(() => Math.round(document.querySelector('#results').getBoundingClientRect().top));
    const tabs = await page.$$eval('nav.tabs [role=tab]', (ts) => ts.filter((t) => t.getClientRects().length > 0).map((t) => t.id)); // the tabs shown (projector mode hides some)
    const out = { size: size.name, calcBeforeRun: before, runScroll: [y0, y1], resultsTop, views: {} };
    for (const id of tabs) {
      await page.click(`#${id}`);
      await page.waitForTimeout(300);
      // The Calculator's results groups (beside the vehicle inputs, the tallest group of inputs) and the Modes view's parts.
      const subs = await page.$$eval(id === 'tab-calc' ? '#results-tabs [role=tab]' : `#${id.replace('tab-', 'view-')} .subtabs [role=tab]`, (ts) => ts.filter((t) => t.getClientRects().length > 0).map((t) => t.id)); // the tabs shown (projector mode hides some)
      const measure = () => page.evaluate(() => ({ h: document.documentElement.scrollHeight, w: document.documentElement.scrollWidth, vw: innerWidth }));
      if (!subs.length) out.views[id] = await measure();
      for (const sub of subs) {
        await page.click(`#${sub}`);
        await page.waitForTimeout(300);
        out.views[`${id}/${sub}`] = await measure();
      }
    }
    console.log(JSON.stringify(out));
    await page.close();
  }
} finally {
  await browser.close();
  if (server) await server.stop();
}
