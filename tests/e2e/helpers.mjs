// Shared helpers of the e2e tests: a static server on a free port, Debian's
// Chromium through playwright-core, the CLI as the reference.

import { spawn, execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync, existsSync, mkdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { before, after } from 'node:test';

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
export const ARTIFACTS = join(ROOT, 'tests', 'e2e', 'artifacts');
const CLI = join(ROOT, 'target', 'release', 'halfcar');

/**
 * The suite fixture of the page tests: before the tests, start the static
 * server and a browser and hand both to `set(server, browser)`; after them,
 * close both.
 */
export function useServerAndBrowser(set) {
  let server;
  let browser;
  before(async () => {
    server = await startServer();
    browser = await launchBrowser();
    set(server, browser);
  });
  after(async () => {
    if (browser) await browser.close();
    if (server) await server.stop();
  });
}

/** Start scripts/serve.py on a free port (serving `root`, default www/); resolves to {url, pid, stop()}. */
export function startServer({ root } = {}) {
  return new Promise((resolve, reject) => {
    const args = [join(ROOT, 'scripts', 'serve.py'), '0', '--quiet', ...(root ? ['--root', root] : [])];
    const proc = spawn('python3', args, { cwd: ROOT, stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    let err = '';
    const timer = setTimeout(() => { proc.kill(); reject(new Error(`serve.py did not start: ${err}`)); }, 15000);
    proc.stdout.on('data', (d) => {
      out += d;
      const m = /halfcar: open (http:\/\/127\.0\.0\.1:\d+\/)/.exec(out);
      if (m) {
        clearTimeout(timer);
        resolve({
          url: m[1],
          pid: proc.pid,
          stop: () => new Promise((res) => {
            if (proc.exitCode !== null) return res();
            proc.once('exit', () => res());
            proc.kill('SIGTERM');
          }),
        });
      }
    });
    proc.stderr.on('data', (d) => { err += d; });
    proc.on('exit', (code) => { clearTimeout(timer); if (!/halfcar: open/.test(out)) reject(new Error(`serve.py exited ${code}: ${err}`)); });
  });
}

/**
 * Launch Chromium with a fresh user-data directory. Playwright does not
 * accept --user-data-dir among the arguments, so the fresh temp directory is
 * given to launchPersistentContext instead. Resolves to {context, close()}.
 * `options` are more context options (e.g. {javaScriptEnabled: false}).
 */
export async function launchBrowser(options = {}) {
  const userDataDir = mkdtempSync(join(tmpdir(), 'halfcar-e2e-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: process.env.CHROMIUM_PATH || '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1600, height: 1000 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
      '--no-first-run', '--disable-quic', '--disable-sync'],
    ...options,
  });
  return {
    context,
    async close() {
      await context.close();
      rmSync(userDataDir, { recursive: true, force: true });
    },
  };
}

/** The page's actions on a selector that first show the Calculator's group holding it (revealFirst). */
const REVEALING = ['fill', 'click', 'dblclick', 'check', 'uncheck', 'setChecked', 'selectOption', 'press', 'type', 'focus', 'hover', 'setInputFiles',
  'inputValue', 'isVisible', 'isHidden'];

/**
 * The Calculator shows one group of inputs and one of results at a time (issue 29: Vehicle, Road…,
 * Statistics, PSDs…), as a user would pick its tab before typing in a field: after this, `page.fill('#samples')`
 * and the other actions of REVEALING first select the group (and, on a phone, the pane) that holds the
 * element (window.halfcar._test.reveal, the layout's own path); waitForSelector (visible, its default) waits
 * for the element to exist, shows its group, then waits for it to be visible. Another view is not switched
 * to: a test still clicks the view's tab. tests/e2e/layout.test.mjs uses the tabs themselves.
 */
export function revealFirst(page) {
  const reveal = (selector) => page.evaluate((sel) => {
    try {
      const t = window.halfcar && window.halfcar._test;
      if (t && t.reveal) t.reveal(sel);
    } catch (_) { /* not a CSS selector (text=…), or before the app: nothing to show */ }
  }, selector).catch(() => {});
  for (const name of REVEALING) {
    const act = page[name].bind(page);
    page[name] = async (selector, ...rest) => {
      if (typeof selector === 'string') await reveal(selector);
      return act(selector, ...rest);
    };
  }
  const wait = page.waitForSelector.bind(page);
  page.waitForSelector = async (selector, options = {}) => {
    if (typeof selector !== 'string' || (options.state && options.state !== 'visible')) return wait(selector, options);
    await wait(selector, { ...options, state: 'attached' });
    await reveal(selector);
    return wait(selector, options);
  };
  return page;
}

/** Show the Calculator's results group `tab` ('rt-stats', 'rt-dist', 'rt-psd', …) by its tab, as a user does. */
export async function showResults(page, tab) {
  await page.evaluate((id) => document.getElementById(id).click(), tab);
}

/**
 * A new page that records console errors and page errors in `errors`.
 * Waits for window.halfcar.ready. `reveal: false`: the page's actions as they are (see revealFirst).
 */
export async function openPage(context, url, { init, reveal = true } = {}) {
  const page = await context.newPage();
  if (reveal) revealFirst(page);
  const errors = [];
  page.on('console', (msg) => { if (msg.type() === 'error') errors.push(`console: ${msg.text()}`); });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`requestfailed: ${r.url()} ${r.failure() && r.failure().errorText}`));
  if (init) await page.addInitScript(init);
  await page.goto(url);
  await page.waitForFunction(() => window.halfcar && window.halfcar.ready);
  await page.evaluate(() => window.halfcar.ready);
  return { page, errors };
}

/** Build the CLI if it is missing (the Makefile's test-native stage normally did). */
export function ensureCli() {
  if (!existsSync(CLI)) execFileSync('cargo', ['build', '--release'], { cwd: ROOT, stdio: 'inherit' });
  return CLI;
}

/** `halfcar run --config FILE` for `config`; resolves to its parsed JSON. */
export function cliRun(config) {
  const cli = ensureCli();
  const dir = mkdtempSync(join(tmpdir(), 'halfcar-cfg-'));
  const file = join(dir, 'config.json');
  writeFileSync(file, JSON.stringify(config));
  try {
    return JSON.parse(execFileSync(cli, ['run', '--config', file], { encoding: 'utf8', maxBuffer: 64 << 20 }));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

/** `halfcar mean --config FILE` for `config`. */
export function cliMean(config) {
  const cli = ensureCli();
  const dir = mkdtempSync(join(tmpdir(), 'halfcar-cfg-'));
  const file = join(dir, 'config.json');
  writeFileSync(file, JSON.stringify(config));
  try {
    return JSON.parse(execFileSync(cli, ['mean', '--config', file], { encoding: 'utf8', maxBuffer: 64 << 20 }));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

/** `halfcar paper --json …`. */
export function cliPaper(args) {
  const cli = ensureCli();
  return JSON.parse(execFileSync(cli, ['paper', '--json', ...args], { encoding: 'utf8', maxBuffer: 64 << 20 }));
}

export function artifact(name) {
  mkdirSync(ARTIFACTS, { recursive: true });
  return join(ARTIFACTS, name);
}

/**
 * Whether `shown` (text displayed with `digits` significant digits) is `value`
 * within display rounding.
 */
export function matchesDisplay(shown, value, digits = 5) {
  if (value === null || value === undefined) return shown === '—';
  if (value === 0) return Number(shown) === 0;
  const x = Number(shown.replace('−', '-'));
  if (!Number.isFinite(x)) return false;
  const ulp = 10 ** (Math.floor(Math.log10(Math.abs(value))) - (digits - 1));
  return Math.abs(x - value) <= 0.5 * ulp * (1 + 1e-9) + Math.abs(value) * 1e-15;
}

/** A small config: CoV 0.1 for all, N samples, seed, method. */
export function smallConfig({ samples = 1500, seed = 7, method = 'modal' } = {}) {
  const keys = ['ms', 'Is', 'mu1', 'mu2', 'cs1', 'cs2', 'ks1', 'ks2', 'kt1', 'kt2', 'l1', 'l2'];
  return { parameters: Object.fromEntries(keys.map((k) => [k, { cov: 0.1 }])), samples, seed, method };
}
