import { startServer, launchBrowser, openPage, smallConfig } from './helpers.mjs';
const server = await startServer();
const browser = await launchBrowser({ viewport: { width: 1024, height: 768 } });
try {
  const { page, errors } = await openPage(browser.context, server.url + `?present#config=${encodeURIComponent(JSON.stringify(smallConfig({ samples: 1000 })))}`);
  await page.waitForFunction(() => document.querySelector('#samples').value === '1000');
  await page.click('#run');
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout: 60000 });
  await page.waitForTimeout(500);
  const r = await page.evaluate(() => {
    const body = parseFloat(getComputedStyle(document.body).fontSize);
    const canv = [...document.querySelectorAll('.uplot')].length;
    const svgText = (sel) => [...document.querySelectorAll(sel)].filter((t) => t.getBoundingClientRect().width > 0).map((t) => {
      const svg = t.ownerSVGElement; const vb = svg.viewBox.baseVal; const scale = vb && vb.width ? svg.getBoundingClientRect().width / vb.width : 1;
      return `${t.getAttribute('class')}:${(parseFloat(getComputedStyle(t).fontSize) * scale).toFixed(1)}`;
    });
    const fonts = [...new Set([...document.querySelectorAll('.uplot')].map((e) => e.dataset.fontPx))]; const legend = [...document.querySelectorAll('.u-legend')].slice(0, 1).map((e) => getComputedStyle(e).fontSize);
    return { fonts, body, canv, diagram: [...new Set(svgText('#model-diagram text, #model-diagram tspan'))], modes: [...new Set(svgText('.mode-svg text'))], legend };
  });
  console.log(JSON.stringify(r));
  console.log(errors); await page.click('#present-toggle'); await page.waitForTimeout(800); console.log(await page.evaluate(() => [parseFloat(getComputedStyle(document.body).fontSize), [...new Set([...document.querySelectorAll('.uplot')].map((e) => e.dataset.fontPx))]])); await page.click('#present-toggle'); await page.waitForTimeout(800); console.log(await page.evaluate(() => [...new Set([...document.querySelectorAll('.uplot')].map((e) => e.dataset.fontPx))])); await page.evaluate(() => document.querySelector('.uplot').scrollIntoView()); await page.screenshot({ path: '/tmp/phone/present-chart.png' });
} finally { await browser.close(); await server.stop(); }
