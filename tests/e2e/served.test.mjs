// Issue 29: the served site (`make serve`: dist/site/, assembled by
// scripts/build.py from www/) loads the single file's bundle, not 46
// modules: the page, one stylesheet, one app bundle, the wasm and one worker
// bundle per worker. It works as the unbundled page does (a run is the
// CLI's, bit for bit, on real workers; the ride is simulated on a worker),
// under its Content-Security-Policy, with no error.
//
//   make build && cargo build --release && node --test tests/e2e/served.test.mjs

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, startServer, launchBrowser, cliRun, smallConfig } from './helpers.mjs';

const SITE = join(ROOT, 'dist', 'site');
let server;
let browser;

before(async () => {
  // The site of the current www/ (the wasm is the build's).
  execFileSync('python3', [join(ROOT, 'scripts', 'build.py'), '--site-only'], { cwd: ROOT, stdio: 'pipe' });
  server = await startServer({ root: SITE });
  browser = await launchBrowser();
});
after(async () => {
  if (browser) await browser.close();
  if (server) await server.stop();
});

test('the served site: a handful of requests, the bundles, the CLI\'s numbers on workers, no error', async () => {
  const html = readFileSync(join(SITE, 'index.html'), 'utf8');
  assert.match(html, /<script type="module" src="bundle\/app\.js"><\/script>/);
  assert.doesNotMatch(html, /src="js\//, 'no module of www/js is loaded');
  assert.ok(!existsSync(join(SITE, 'js')), 'the module sources are not in the served site');
  assert.match(html, /Content-Security-Policy" content="default-src 'self'; script-src 'self' 'wasm-unsafe-eval'/, 'the page\'s policy is kept');

  const page = await browser.context.newPage();
  const requests = [];
  const errors = [];
  const onRequest = (r) => requests.push(new URL(r.url()).pathname);
  browser.context.on('request', onRequest);
  page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') errors.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`requestfailed: ${r.url()}`));
  await page.goto(server.url);
  await page.waitForFunction(() => window.halfcar && window.halfcar.ready);
  const { version } = await page.evaluate(() => window.halfcar.ready);
  assert.equal(await page.textContent('#version'), version);
  const cfg = smallConfig({ samples: 900, seed: 29 });
  const got = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  browser.context.off('request', onRequest);
  assert.deepStrictEqual(got, cliRun(cfg), 'the whole `halfcar run` JSON');
  const info = await page.evaluate(() => window.halfcar._test.poolInfo());
  assert.equal(info.mainThread, false, 'real workers, from the worker bundle');
  const kinds = [...new Set(requests)].sort();
  assert.deepEqual(kinds, ['/', '/bundle/app.js', '/bundle/style.css', '/bundle/worker.js', '/pkg/halfcar_bg.wasm'], requests.join(' '));
  assert.ok(requests.length <= 4 + info.size, `${requests.length} requests: ${requests.join(' ')}`);
  // The ride on a worker of the bundle.
  await page.click('#tab-ride');
  await page.fill('#ride-duration', '10');
  await page.click('#ride-run');
  await page.waitForSelector('#ride-rms-table');
  assert.deepEqual(errors, []);
  await page.close();
});
