import { startServer, launchBrowser, openPage } from './helpers.mjs';
const server = await startServer();
const browser = await launchBrowser({ viewport: { width: 390, height: 844 } });
try {
  const { page } = await openPage(browser.context, server.url);
  await page.click('#tab-explain');
  await page.waitForSelector('#explain-steps section');
  const ex = await page.evaluate(() => {
    const v = document.querySelector('#view-explain');
    const inScroll = (e) => { for (let p = e.parentElement; p; p = p.parentElement) if (getComputedStyle(p).overflowX !== 'visible') return true; return false; };
    const wide = [...document.body.querySelectorAll('*')].filter((e) => e.getBoundingClientRect().right > innerWidth + 0.5 && !inScroll(e)).map((e) => `${e.tagName}.${e.className}#${e.id} r=${Math.round(e.getBoundingClientRect().right)} sw=${e.scrollWidth} cw=${e.clientWidth} ${e.textContent.slice(0, 40)}`).slice(0, 30);
    return { doc: document.documentElement.scrollWidth, body: document.body.scrollWidth, view: v.scrollWidth, inner: innerWidth, ox: getComputedStyle(document.body).overflowX, wide };
  });
  console.log('explain', JSON.stringify(ex, null, 1));
  await page.screenshot({ path: '/tmp/phone/explain-before.png', fullPage: true });
} finally { await browser.close(); await server.stop(); }
