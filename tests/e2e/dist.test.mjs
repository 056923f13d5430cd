// The single-file calculator (dist/halfcar.html, `make dist`) opened from
// file:// with every network request blocked, against the command line; the
// main-thread fallback there; single-file reports (page and CLI carry the same
// numbers, render with JavaScript off, print to PDF with the charts on the
// pages); and neither file references anything outside itself.
//
//   make dist && node --test tests/e2e/dist.test.mjs     (`make test` does both)

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { ROOT, launchBrowser, cliRun, cliPaper, ensureCli, artifact, smallConfig, revealFirst } from './helpers.mjs';

const DIST = join(ROOT, 'dist', 'halfcar.html');
const DIST_URL = pathToFileURL(DIST).href;

let browser;
const requests = []; // every request the browser made, with the page it came from
const blocked = []; // requests the route refused (anything but file:)
const refusedByCsp = new Set(); // requests the page's policy refused before they were made (Chromium reports them, failed with 'csp')
let tmp;

before(async () => {
  if (!existsSync(DIST)) {
    throw new Error(`${DIST} is missing: run \`make dist\` first (\`make test\` builds it before the e2e tests)`);
  }
  tmp = mkdtempSync(join(tmpdir(), 'halfcar-dist-'));
  browser = await launchBrowser();
  const { context } = browser;
  await context.setOffline(true);
  await context.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file:')) return route.continue();
    blocked.push(url);
    return route.abort('blockedbyclient');
  });
  context.on('request', (r) => requests.push(r.url()));
  context.on('requestfailed', (r) => { if (r.failure() && r.failure().errorText === 'csp') refusedByCsp.add(r.url()); });
});

after(async () => {
  if (browser) await browser.close();
  if (tmp) rmSync(tmp, { recursive: true, force: true });
});

/**
 * Open the single file (as helpers.openPage does, plus: a recorder of CSP
 * violations, the workers' URLs and their console errors, and an optional
 * init script run before the page's own).
 */
async function openDist({ init } = {}) {
  const page = revealFirst(await browser.context.newPage());
  const errors = [];
  const workers = [];
  page.on('console', (msg) => { if (msg.type() === 'error') errors.push(`console: ${msg.text()}`); });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`requestfailed: ${r.url()} ${r.failure() && r.failure().errorText}`));
  page.on('worker', (w) => {
    workers.push(w.url());
    w.on('console', (m) => { if (m.type() === 'error') errors.push(`worker console: ${m.text()}`); });
  });
  await page.addInitScript(() => {
    window.__csp = [];
    document.addEventListener('securitypolicyviolation', (e) => window.__csp.push(`${e.violatedDirective} ${e.blockedURI}`));
  });
  if (init) await page.addInitScript(init);
  await page.goto(DIST_URL);
  await page.waitForFunction(() => window.halfcar && window.halfcar.ready);
  await page.evaluate(() => window.halfcar.ready);
  return { page, errors, workers };
}

async function cspViolations(page) {
  return page.evaluate(() => window.__csp);
}

const done = (page, timeout = 120000) =>
  page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout });

// ---- the calculator -------------------------------------------------------------------

test('dist/halfcar.html from file://, offline: the CLI numbers with 1 and 2 classic Blob workers, and the paper study', async () => {
  const { page, errors, workers } = await openDist();
  assert.equal(await page.textContent('#version'), execFileSync(ensureCli(), ['--version'], { encoding: 'utf8' }).trim().split(/\s+/).pop());
  assert.equal(await page.locator('#param-rows tr[data-key]').count(), 12);
  await page.waitForSelector('#mode-shapes svg', { state: 'attached' }); // in the Modes tab, not shown
  // The licence of the data compiled into the wasm (the Sobol' direction numbers) travels with it.
  assert.match(await page.textContent('#halfcar-wasm-licences'), /Copyright \(c\) 2008, Frances Y\. Kuo and Stephen Joe/);
  // The time-domain ride works offline too.
  const ride = await page.evaluate((c) => window.halfcar.simulate(c, { duration: 10, vehicle: 'mean' }), smallConfig({ samples: 10, seed: 3 }));
  assert.ok(ride.outputs.seat_accel.rms > 0 && ride.steps === 16384, JSON.stringify(ride).slice(0, 200));

  const cfg = smallConfig({ samples: 1700, seed: 7 });
  const cli = cliRun(cfg);
  const one = await page.evaluate((c) => window.halfcar.run(c, { workers: 1 }), cfg);
  assert.deepStrictEqual(one, cli, 'the whole `halfcar run` JSON, 1 worker');
  const two = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  assert.deepStrictEqual(two, cli, '2 workers');
  const info = await page.evaluate(() => window.halfcar._test.poolInfo());
  assert.equal(info.mainThread, false, 'workers, not the main-thread fallback');
  assert.equal(info.size, 2);
  assert.ok(workers.length >= 2 && workers.every((u) => u.startsWith('blob:')), `workers from Blob URLs: ${workers}`);

  const exact = { ...smallConfig({ samples: 600, seed: 11, method: 'exact' }), band_rad_s: [2, 400], road: { a_b: 2e-5, speed: 30 } };
  assert.deepStrictEqual(await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), exact), cliRun(exact), 'exact method');

  // The paper study, small N.
  const rows = await page.evaluate(() => window.halfcar.study({ samples: 300, seed: 3 }, { workers: 2 }));
  const paper = cliPaper(['--samples', '300', '--seed', '3']);
  assert.deepEqual(rows.map((r) => r.varied), paper.rows.map((r) => r.varied));
  for (let i = 0; i < rows.length; i += 1) assert.deepStrictEqual(rows[i].summary.outputs, paper.rows[i].outputs, `row ${rows[i].varied}`);

  // The Sensitivity view's computations (Sobol batches on the workers, the
  // interval bounds as a worker call), where the page has them.
  if (await page.evaluate(() => typeof window.halfcar.sensitivity === 'function')) {
    const sc = smallConfig({ samples: 100, seed: 7 });
    const sobol = await page.evaluate((c) => window.halfcar.sensitivity(c, { workers: 2 }), sc);
    const want = cliJson('sensitivity', sc);
    assert.deepStrictEqual(sobol.outputs, want.outputs, 'Sobol indices = `halfcar sensitivity --json`');
    assert.deepStrictEqual(await page.evaluate((c) => window.halfcar.interval(c, 1.5), sc), cliJson('interval', sc, ['--k', '1.5']).result,
      'interval bounds = `halfcar interval --json`');
  }

  // A run through the form, a screenshot, and the PSD band (a worker call).
  await page.fill('#samples', '4000');
  await page.click('#run');
  await done(page);
  await page.waitForSelector('#psd-section:not([hidden]) canvas', { timeout: 30000 });
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: artifact('dist.png') });
  await page.click('#tab-study');
  if (existsSync(join(ROOT, 'www', 'validation.html'))) {
    // The served page's validation notes (pages that `make build` renders
    // into www/) are in the file too, collapsed after the paragraph that cites them.
    const notes = page.locator('details.offline-doc[data-page="validation.html"]');
    assert.equal(await notes.count(), 1);
    await notes.locator('summary').first().click();
    assert.equal(await notes.evaluate((d) => d.open), true);
    assert.match(await notes.textContent(), /Table 2/);
  }
  await page.screenshot({ path: artifact('dist-study.png') });

  assert.equal(await page.locator('#notices .notice').count(), 0, 'no notice: workers started');
  assert.deepEqual(await cspViolations(page), [], 'no CSP violation');
  assert.deepEqual(errors, []);
  await page.close();
});

test('the Content-Security-Policy is a rule: a request from the page is refused before it is made', async () => {
  const { page, errors } = await openDist();
  const nBlocked = blocked.length;
  const outcome = await page.evaluate(async () => {
    const tries = {};
    for (const url of ['https://example.com/', 'http://127.0.0.1:9/', 'data:text/plain,x']) {
      try {
        await fetch(url);
        tries[url] = 'fetched';
      } catch (_) {
        tries[url] = 'refused';
      }
    }
    const img = new Image();
    const loaded = new Promise((res) => { img.onload = () => res('loaded'); img.onerror = () => res('refused'); });
    img.src = 'https://example.com/x.png';
    tries.img = await loaded;
    await new Promise((r) => setTimeout(r, 100));
    return tries;
  });
  assert.deepEqual(Object.values(outcome), ['refused', 'refused', 'refused', 'refused'], JSON.stringify(outcome));
  const violations = await cspViolations(page);
  assert.ok(violations.some((v) => v.startsWith('connect-src')), `connect-src violations: ${violations}`);
  assert.ok(violations.some((v) => v.startsWith('img-src')), `img-src violation: ${violations}`);
  assert.deepEqual(blocked.slice(nBlocked), [], 'the policy stopped them before the network (the route saw none)');
  assert.ok(refusedByCsp.has('https://example.com/x.png'));
  assert.ok(errors.every((e) => /Content Security Policy|Failed to fetch| csp$/.test(e)), errors.join('\n'));
  await page.close();
});

test('where workers cannot start, the single file runs on the main thread, says so, and gets the same numbers', async () => {
  const cfg = smallConfig({ samples: 1300, seed: 21 });
  const cli = cliRun(cfg);

  // 1. No Worker at all.
  {
    const { page, errors } = await openDist({ init: () => { window.Worker = undefined; } });
    const out = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
    assert.deepStrictEqual(out, cli);
    const info = await page.evaluate(() => window.halfcar._test.poolInfo());
    assert.equal(info.mainThread, true);
    assert.match(await page.textContent('#notices'), /Web workers are not available .*main thread/);
    // The PSD band is a worker call: it runs on the main thread too.
    await page.waitForSelector('#psd-section:not([hidden]) canvas', { timeout: 30000 });
    assert.deepEqual(await cspViolations(page), []);
    assert.deepEqual(errors, []);
    await page.close();
  }

  // 2. Workers are created but never start (their script fails, as when a
  //    browser refuses to run Blob workers): retried, then the fallback.
  {
    const { page, errors } = await openDist({
      init: () => {
        const Real = window.Worker;
        window.Worker = class extends Real {
          constructor(url, opts) {
            super(URL.createObjectURL(new Blob(['throw new Error("simulated start failure")'], { type: 'text/javascript' })), opts);
          }
        };
      },
    });
    const out = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
    assert.deepStrictEqual(out, cli);
    assert.equal((await page.evaluate(() => window.halfcar._test.poolInfo())).mainThread, true);
    assert.match(await page.textContent('#notices'), /workers fail to start.*main thread/);
    assert.deepEqual(await cspViolations(page), []);
    assert.deepEqual(errors.filter((e) => !/simulated start failure/.test(e)), []);
    await page.close();
  }
});

// ---- reports ------------------------------------------------------------------------------

function embedded(html) {
  const m = /<script type="application\/json" id="halfcar-data">([\s\S]*?)<\/script>/.exec(html);
  assert.ok(m, 'the report embeds its data');
  const data = JSON.parse(m[1]);
  assert.equal(data.format, 'halfcar-report-1');
  assert.equal(typeof data.generated, 'string');
  delete data.generated;
  return data;
}

/** `halfcar CMD --config FILE [args] --json` for `config`, parsed. */
function cliJson(cmd, config, args = []) {
  const file = join(tmp, `${cmd}-config.json`);
  writeFileSync(file, JSON.stringify(config));
  return JSON.parse(execFileSync(ensureCli(), [cmd, '--config', file, ...args, '--json'], { encoding: 'utf8', maxBuffer: 64 << 20 }));
}

function cliReport(config, name, extra = []) {
  const cfgFile = join(tmp, `${name}.json`);
  writeFileSync(cfgFile, JSON.stringify(config));
  const out = artifact(`${name}.html`);
  execFileSync(ensureCli(), ['report', '--config', cfgFile, '--out', out, '--date', '2026-01-01 00:00 UTC', ...extra], { encoding: 'utf8' });
  return readFileSync(out, 'utf8');
}

async function downloadReport(page, name) {
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#export-report')]);
  const path = artifact(`${name}.html`);
  await dl.saveAs(path);
  return { path, html: readFileSync(path, 'utf8') };
}

/** Pages of a PDF as P6 images: [{width, height, rgb}] (pdftoppm, poppler-utils). */
function pdfPages(pdf, dpi = 40) {
  const dir = mkdtempSync(join(tmpdir(), 'halfcar-ppm-'));
  try {
    execFileSync('pdftoppm', ['-r', String(dpi), pdf, join(dir, 'p')]);
    return readdirSync(dir).filter((f) => f.endsWith('.ppm')).sort().map((f) => {
      const buf = readFileSync(join(dir, f));
      const head = buf.subarray(0, 64).toString('latin1');
      const m = /^P6\s+(\d+)\s+(\d+)\s+(\d+)\s/.exec(head);
      assert.ok(m, `${f}: a binary PPM`);
      return { width: Number(m[1]), height: Number(m[2]), rgb: buf.subarray(m[0].length) };
    });
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

/** Share of non-white pixels, and pixels in the histogram bars' blue (#56B4E9). */
function inkOf({ width, height, rgb }) {
  let ink = 0;
  let bars = 0;
  for (let i = 0; i + 2 < rgb.length; i += 3) {
    const [r, g, b] = [rgb[i], rgb[i + 1], rgb[i + 2]];
    if (r < 235 || g < 235 || b < 235) ink += 1;
    if (Math.abs(r - 0x56) < 40 && Math.abs(g - 0xb4) < 40 && Math.abs(b - 0xe9) < 40) bars += 1;
  }
  return { ink: ink / (width * height), bars };
}

function checkPdf(pdf, { format, charts }) {
  const info = execFileSync('pdfinfo', [pdf], { encoding: 'utf8' });
  const pages = Number(/^Pages:\s+(\d+)/m.exec(info)[1]);
  assert.ok(pages >= 2, `${format}: ${pages} pages`);
  assert.match(info, format === 'A4' ? /Page size:\s+595\.\d+ x 841\.\d+|Page size:\s+595\.\d+ x 842\.\d+/ : /Page size:\s+612 x 792/, info);
  const images = pdfPages(pdf);
  assert.equal(images.length, pages);
  const ink = images.map(inkOf);
  ink.forEach((p, i) => assert.ok(p.ink > 0.01, `${format} page ${i + 1} is blank (${(100 * p.ink).toFixed(2)} % ink)`));
  const withCharts = ink.filter((p) => p.bars > 200).length;
  assert.ok(withCharts >= 2, `${format}: the histograms are drawn on ${withCharts} pages (${ink.map((p) => p.bars)})`);
  const text = execFileSync('pdftotext', ['-layout', pdf, '-'], { encoding: 'utf8' });
  assert.match(text, /Distributions/);
  // Captions give the output's name with its code name small beside it.
  for (const key of charts) assert.ok(text.includes(key), `${format}: the caption of ${key}`);
  return pages;
}

/** src/href/... of a document that point outside it; http(s) URLs in its markup. */
function outsideReferences(html) {
  const bad = [];
  // Script and style contents are not markup; their tags are checked below.
  const markup = html.replace(/(<script\b[^>]*>)[\s\S]*?<\/script>/gi, '$1</script>').replace(/(<style\b[^>]*>)([\s\S]*?)<\/style>/gi, (_, tag, css) => {
    for (const m of css.matchAll(/@import[^;]*|url\(\s*['"]?(?!data:|#)[^)]*\)/gi)) bad.push(`css: ${m[0]}`);
    return `${tag}</style>`;
  });
  for (const m of markup.matchAll(/(?<![\w-])(src|href|action|formaction|srcset|poster|data|xlink:href|background|manifest)\s*=\s*("[^"]*"|'[^']*'|[^\s>]+)/gi)) {
    const v = m[2].replace(/^["']|["']$/g, '');
    if (!(v === '' || v.startsWith('#') || v.startsWith('data:') || v.startsWith('blob:'))) bad.push(`${m[1]}=${m[2]}`);
  }
  for (const m of markup.matchAll(/\bhttps?:\/\/[^\s"'<>)]+/gi)) {
    if (m[0] !== 'http://www.w3.org/2000/svg') bad.push(`url in markup: ${m[0]}`);
  }
  for (const m of markup.matchAll(/<(link|iframe|object|embed|img|audio|video|source|base)\b[^>]*>/gi)) {
    if (!/^<link rel="icon" href="data:,">$/.test(m[0])) bad.push(`element: ${m[0]}`);
  }
  return bad;
}

test('single-file reports: page = CLI numbers, import reproduces, renders without JavaScript, prints with the charts, < 2 MB', async () => {
  const { page, errors } = await openDist();
  const cfg = smallConfig({ samples: 10000, seed: 5 });
  const run = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  assert.equal(await page.isVisible('#export-report'), true);
  assert.equal(await page.isDisabled('#export-report'), false);
  const fromPage = await downloadReport(page, 'report-page');
  const fromCli = cliReport(cfg, 'report-cli');
  const pageData = embedded(fromPage.html);
  assert.deepStrictEqual(pageData, embedded(fromCli), 'the page and `halfcar report` embed the same numbers');
  const { format: _format, ...runData } = pageData;
  assert.deepStrictEqual(runData, run, 'the embedded data is the run');
  assert.ok(fromPage.html.length < 2e6, `report of N = 10 000: ${fromPage.html.length} bytes`);
  assert.ok(statSync(fromPage.path).size < 2e6);
  // One renderer: apart from the date line and the date in the data the two files are the same.
  const strip = (html) => html.replace(/Generated .*? by halfcar/, 'Generated by halfcar').replace(/"generated":"[^"]*"/, '');
  assert.equal(strip(fromPage.html), strip(fromCli), 'the page and the CLI write the same report');

  // Importing the report reproduces the run exactly.
  await page.fill('#samples', '77');
  await page.setInputFiles('#import-file', fromPage.path);
  await page.waitForFunction(() => document.querySelector('#samples').value === '10000');
  assert.match(await page.textContent('#notices'), /the config of a report/);
  const imported = await page.evaluate(() => JSON.parse(decodeURIComponent(location.hash.slice('#config='.length))));
  assert.deepStrictEqual(imported, run.config);
  assert.deepStrictEqual(await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), imported), run);

  // With the paper study (run first, with the same config): its tables are in the report too.
  const small = smallConfig({ samples: 300, seed: 9 });
  // The study takes only what it uses of a config (its band, method, N and seed), as `report --study` does.
  await page.evaluate((c) => window.halfcar.study({ method: c.method, samples: c.samples, seed: c.seed }, { workers: 2 }), small);
  await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), small);
  const studyPage = await downloadReport(page, 'report-study-page');
  const studyCli = cliReport(small, 'report-study-cli', ['--study']);
  const studyData = embedded(studyPage.html);
  assert.equal(studyData.study.length, 14);
  assert.deepStrictEqual(studyData, embedded(studyCli), 'with the study: the same numbers');
  assert.match(studyPage.html, /Table 2 — natural frequencies/);
  assert.deepStrictEqual(await cspViolations(page), []);
  assert.deepEqual(errors, []);
  await page.close();

  // Reading it with JavaScript off: every chart is there as inline SVG.
  const nojs = await launchBrowser({ javaScriptEnabled: false });
  try {
    await nojs.context.setOffline(true);
    await nojs.context.route('**/*', (r) => {
      if (r.request().url().startsWith('file:')) return r.continue();
      blocked.push(r.request().url());
      return r.abort('blockedbyclient');
    });
    // JavaScript is really off here: the calculator shows its <noscript> message.
    const off = await nojs.context.newPage();
    await off.goto(DIST_URL);
    assert.equal(await off.locator('.notice-error', { hasText: 'needs JavaScript' }).isVisible(), true);
    await off.close();
    const charts = Object.keys(run.outputs);
    for (const [name, path, withStudy] of [['report', fromPage.path, false], ['report-study', studyPage.path, true]]) {
      const p = await nojs.context.newPage();
      const failed = [];
      p.on('requestfailed', (r) => failed.push(r.url()));
      p.on('console', (m) => { if (m.type() === 'error') failed.push(m.text()); });
      await p.goto(pathToFileURL(path).href);
      assert.equal(await p.locator('svg[aria-label^="histogram of"]').count(), charts.length, 'a histogram per output');
      assert.equal(await p.locator('svg[aria-label^="Mode "]').count(), 4, 'the mode shapes');
      assert.equal(await p.locator('svg[aria-label^="power spectral density of"]').count(), Object.keys(run.rms).length, 'a PSD per response (each mean square)');
      assert.equal(await p.locator('figure svg rect').count() > charts.length * 10, true, 'the bars are drawn');
      assert.match(await p.textContent('h1'), /Monte-Carlo report/);
      assert.equal(await p.locator('section h2', { hasText: 'Inputs' }).count(), 1);
      assert.equal(await p.locator('table.cmp').count(), withStudy ? 2 : 0);
      const box = await p.locator('figure svg').first().boundingBox();
      assert.ok(box && box.width > 200 && box.height > 100, `the first chart is laid out: ${JSON.stringify(box)}`);
      if (!withStudy) await p.screenshot({ path: artifact('report.png'), fullPage: true });
      // On a phone the wide tables scroll in their section; the page is no wider than the window.
      await p.setViewportSize({ width: 390, height: 844 });
      const narrow = await p.evaluate(() => [document.documentElement.scrollWidth, document.documentElement.clientWidth]);
      assert.ok(narrow[0] <= narrow[1], `${name} on a phone: ${narrow[0]} px wide in a ${narrow[1]} px window`);
      await p.setViewportSize({ width: 1600, height: 1000 });
      for (const fmt of ['A4', 'Letter']) {
        const pdf = artifact(`${name}-${fmt}.pdf`);
        await p.pdf({ path: pdf, format: fmt, printBackground: true });
        checkPdf(pdf, { format: fmt, charts });
      }
      assert.deepEqual(failed, []);
      await p.close();
    }
  } finally {
    await nojs.close();
  }

  // No script in a report but its data.
  for (const html of [fromPage.html, fromCli, studyPage.html]) {
    const scripts = [...html.matchAll(/<script\b[^>]*>/gi)].map((m) => m[0]);
    assert.deepEqual(scripts, ['<script type="application/json" id="halfcar-data">']);
  }
});

test('the single file as a workbench: two designs compared, results restored from a file, the validation notes opened in place', async () => {
  const { page, errors } = await openDist();
  const a = smallConfig({ samples: 1500, seed: 3 });
  const runA = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), a);
  await page.click('#pin-baseline');
  const b = { ...a, parameters: { ...a.parameters, cs2: { mean: 1500, cov: 0.1 } } };
  const runB = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), b);
  assert.deepStrictEqual(runB, cliRun(b));
  await page.waitForSelector('#compare-table');
  assert.match(await page.textContent('#compare-changed-list'), /Rear suspension damping, mean: 1000 N s\/m → 1500 N s\/m/);
  const diff = await page.textContent('#compare-table td[data-key="rear_wheel"][data-cmp="difference"]');
  assert.ok(Math.abs(Number(diff.replace('−', '-')) - (runB.outputs.rear_wheel.mean - runA.outputs.rear_wheel.mean)) <= 1e-3 * Math.abs(runA.outputs.rear_wheel.mean), diff);
  // A results file restores its results in the single file too.
  await page.click('#drop-baseline');
  await page.setInputFiles('#import-file', { name: 'a.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(runA)) });
  await page.waitForFunction(() => /Restored from a\.json/.test(document.querySelector('#results-status').textContent));
  assert.deepStrictEqual(JSON.parse(decodeURIComponent(await page.evaluate(() => location.hash.slice('#config='.length)))), runA.config);
  // The study's reasons link into the notes embedded in the file: opened, no navigation.
  await page.click('#tab-study');
  await page.evaluate(() => window.halfcar.study({ samples: 1000, seed: 1 }, { workers: 2 }));
  const url = page.url();
  await page.click('#table2-table tr[data-varied="ms"] td[data-output="omega_1"][data-stat="std"] .why button');
  assert.equal(await page.evaluate(() => document.querySelector('details.offline-doc[data-page="validation.html"]').open), true);
  assert.equal(page.url(), url, 'the page stays (its study and run with it)');
  assert.equal(await page.locator('#v-table2-omega1').count(), 1);
  assert.deepStrictEqual(await cspViolations(page), []);
  assert.deepEqual(errors, []);
  await page.close();
});

// ---- the classroom pieces (issue 19) ------------------------------------------------------------

test('the single file has the model diagram, the vehicle presets (from its wasm) and the projector toggle', async () => {
  const { page, errors } = await openDist();
  await page.waitForSelector('#model-diagram svg .dg-sym');
  assert.equal(await page.locator('#model-diagram .dg-sym[role="button"]').count(), 12);
  const options = await page.$$eval('#preset-select option', (els) => els.map((o) => o.value));
  assert.deepEqual(options, ['', 'paper', 'compact', 'suv', 'bus', 'race']);
  await page.selectOption('#preset-select', 'race');
  await page.waitForFunction(() => document.querySelector('#p-ms-mean').value === '1000');
  assert.match(await page.evaluate(() => decodeURIComponent(location.hash)), /"ks1":\{"mean":193000/);
  await page.click('#present-toggle');
  assert.equal(await page.getAttribute('#present-toggle', 'aria-pressed'), 'true');
  assert.equal(await page.evaluate(() => document.documentElement.classList.contains('present')), true);
  assert.deepEqual(await cspViolations(page), []);
  assert.deepEqual(errors, []);
  await page.close();
});

// ---- nothing outside the files ---------------------------------------------------------------

test('the single file has the Explain tab and the mode animation', async () => {
  const { page, errors } = await openDist();
  await page.click('#tab-explain');
  await page.waitForSelector('#explain-step-mean-squares');
  assert.equal(await page.locator('#explain-steps .explain-step').count(), 6);
  assert.ok(Number(await page.getAttribute('#explain-step-modes table[data-table="modes"] tbody td', 'data-value')) > 0);
  await page.click('#tab-modes');
  await page.locator('#mode-anim').scrollIntoViewIfNeeded();
  await page.waitForFunction(() => window.halfcar._test.modeState().frames > 0 && window.halfcar._test.modeState().playing);
  const a = await page.evaluate(() => window.halfcar._test.modeState().frame);
  await page.waitForTimeout(600);
  assert.notEqual(await page.evaluate(() => window.halfcar._test.modeState().frame), a, 'the mode animation runs');
  assert.deepStrictEqual(await cspViolations(page), []);
  assert.deepStrictEqual(errors, []);
  await page.close();
});

test('dist/halfcar.html and the reports reference nothing outside themselves', () => {
  const dist = readFileSync(DIST, 'utf8');
  assert.deepEqual(outsideReferences(dist), []);
  const csp = /<meta http-equiv="Content-Security-Policy" content="([^"]+)">/.exec(dist);
  assert.ok(csp, 'the single file carries a Content-Security-Policy');
  const policy = Object.fromEntries(csp[1].split(';').map((d) => d.trim().split(/\s+/)).map(([k, ...v]) => [k, v]));
  assert.deepEqual(policy['default-src'], ["'none'"]);
  assert.deepEqual(policy['connect-src'], ["'none'"]);
  assert.ok(!policy['script-src'].includes("'unsafe-inline'") && !policy['script-src'].includes("'unsafe-eval'"), csp[1]);
  assert.ok(dist.indexOf(csp[0]) < dist.indexOf('<script'), 'the policy comes before every script');
  // Everything the page needs is inside: the wasm (and the licence of the data compiled into it), the glue, the workers' code.
  assert.match(dist, /<script type="text\/plain" id="halfcar-wasm">\s*AGFzbQ/, 'the wasm, base64 ("\\0asm")');
  assert.equal((dist.match(/<script\b/g) || []).length, 5);

  for (const f of ['report-page.html', 'report-cli.html', 'report-study-page.html', 'report-study-cli.html']) {
    const path = artifact(f);
    if (!existsSync(path)) continue; // written by the report test above
    const html = readFileSync(path, 'utf8');
    assert.deepEqual(outsideReferences(html), [], f);
    assert.match(html, /<meta http-equiv="Content-Security-Policy" content="default-src 'none'/, f);
  }
});

test('no request left the single file', () => {
  assert.deepEqual(blocked, [], 'requests refused by the route');
  // What the browser asked for: the file itself, Blob and data: URLs, and
  // nothing else except what the policy refused (the CSP test's probes).
  const others = requests.filter((u) => !(u.split('#')[0] === DIST_URL || u.startsWith('blob:') || u.startsWith('data:') || refusedByCsp.has(u)));
  assert.deepEqual(others, []);
  assert.ok(requests.some((u) => u.split('#')[0] === DIST_URL));
});
