// Probe at 390x844: compare table, summary, field error, explain.
import { startServer, launchBrowser, openPage, smallConfig } from './helpers.mjs';
const server = await startServer();
const browser = await launchBrowser({ viewport: { width: 390, height: 844 } });
try {
  const { page, errors } = await openPage(browser.context, server.url + `#config=${encodeURIComponent(JSON.stringify(smallConfig({ samples: 1000 })))}`);
  await page.waitForFunction(() => document.querySelector('#samples').value === '1000');
  await page.click('#run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout: 60000 });
  await page.click('#pin-baseline');
  await page.fill('#samples', '1200');
  await page.click('#run');
  await page.waitForFunction(() => document.querySelector('#compare-table'), null, { timeout: 60000 });
  const r = await page.evaluate(() => {
    const t = document.querySelector('#compare-table'); const w = document.querySelector('#compare-wrap');
    const s = document.querySelector('#summary-table'); const sw = document.querySelector('#summary-wrap');
    const vis = (sel) => [...document.querySelectorAll(sel)].slice(0, 1).map((e) => { const b = e.getBoundingClientRect(); return [Math.round(b.left), Math.round(b.right)]; });
    return { inner: innerWidth, doc: document.documentElement.scrollWidth, compareTable: t.scrollWidth, compareWrap: w.clientWidth, summaryTable: s && s.scrollWidth, summaryWrap: sw.clientWidth,
      hint: !document.querySelector('#summary-scroll-hint').hidden, pct: vis('#compare-table td[data-cmp="percent"]'), z: vis('#compare-table td[data-cmp="z"]') };
  });
  console.log('compare', JSON.stringify(r));
  await page.screenshot({ path: '/tmp/phone/compare-before.png', fullPage: false, clip: undefined });
  await page.evaluate(() => document.querySelector('#compare-table').scrollIntoView()); await page.screenshot({ path: '/tmp/phone/compare-after.png' }); await page.evaluate(() => document.querySelector('#summary-table').scrollIntoView()); await page.screenshot({ path: '/tmp/phone/summary-after.png' });
  // field error
  const first = await page.$('#param-rows input');
  const id = await first.getAttribute('id');
  await page.fill(`#${id}`, '-5');
  await page.waitForTimeout(300);
  const err = await page.evaluate(() => [...document.querySelectorAll('#param-rows .field-error, #param-rows [class*=error]')].filter((e) => e.textContent.trim()).map((e) => { const b = e.getBoundingClientRect(); return { cls: e.className, text: e.textContent, left: b.left, right: b.right, h: b.height, sw: e.scrollWidth, cw: e.clientWidth }; }));
  console.log('field', id, JSON.stringify(err), await page.evaluate(() => { const t = document.querySelector('.param-table'); return [t.scrollWidth, t.parentElement.clientWidth]; }));
  await page.locator('.param-table').screenshot({ path: '/tmp/phone/param-after.png' });
  await page.click('#tab-explain');
  await page.waitForTimeout(1500);
  const ex = await page.evaluate(() => {
    const v = document.querySelector('#view-explain');
    const wide = [...v.querySelectorAll('*')].filter((e) => e.getBoundingClientRect().right > innerWidth + 0.5).map((e) => `${e.tagName}.${e.className}#${e.id} ${Math.round(e.getBoundingClientRect().right)}`).slice(0, 15);
    return { doc: document.documentElement.scrollWidth, inner: innerWidth, wide };
  });
  console.log('explain', JSON.stringify(ex, null, 1));
  console.log('errors', errors);
} finally { await browser.close(); await server.stop(); }
