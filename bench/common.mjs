// What the browser benchmarks (browser.mjs, sobol_browser.mjs,
// persample_browser.mjs) share: their command-line options, the site they
// serve (www/, another copy of it, or www/ with another wasm build),
// headless Chromium with the benchmarks' window size and flags, the page's
// frame-gap watch, and their ending (close everything, then report the
// failure or print the results).

import { createRequire } from 'node:module';
import { mkdtempSync, rmSync, existsSync, cpSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

/** The repository's root. */
export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

/** The value after `name` on the command line, or `dflt`. */
export function arg(name, dflt) {
  const i = process.argv.indexOf(name);
  return i >= 0 ? process.argv[i + 1] : dflt;
}

/** Whether `name` is on the command line. */
export const flag = (name) => process.argv.includes(name);

/**
 * The site to serve: `--root DIR` (another copy of the site, for experiments
 * on a patched www/), else www/; with `--pkg DIR`, that site copied to a
 * temporary directory with DIR (another wasm-pack output) as its pkg/.
 * Exits (status 2) when the site has no wasm build. `cleanup()` removes the
 * temporary copy.
 * @param script  the benchmark's file name, for the message
 */
export function benchSite(script) {
  let site = arg('--root', path.join(ROOT, 'www'));
  let temp = null;
  if (arg('--pkg')) {
    temp = mkdtempSync(path.join(tmpdir(), 'halfcar-site-'));
    const from = site;
    cpSync(from, temp, { recursive: true, filter: (src) => !src.startsWith(path.join(from, 'pkg')) });
    cpSync(path.resolve(arg('--pkg')), path.join(temp, 'pkg'), { recursive: true });
    site = temp;
  }
  if (!existsSync(path.join(site, 'pkg', 'halfcar_bg.wasm'))) {
    console.error(`${script}: ${site}/pkg/halfcar_bg.wasm is missing (run \`make build\`)`);
    if (temp) rmSync(temp, { recursive: true, force: true });
    process.exit(2);
  }
  return { site, cleanup: () => { if (temp) rmSync(temp, { recursive: true, force: true }); } };
}

/**
 * Headless Chromium (CHROMIUM_PATH, else /usr/bin/chromium) through the
 * repository's playwright-core, in a fresh user-data directory, at
 * 1400 × 900; `extraArgs` are added to the common flags. Resolves to
 * `{context, version, close()}`.
 */
export async function launchBench(extraArgs = []) {
  const require = createRequire(path.join(ROOT, 'package.json'));
  let chromium;
  try {
    ({ chromium } = require('playwright-core'));
  } catch (e) {
    throw new Error(`cannot load playwright-core from node_modules (run \`make setup\`): ${e.message}`, { cause: e });
  }
  const userDataDir = mkdtempSync(path.join(tmpdir(), 'halfcar-bench-'));
  let context;
  try {
    // Playwright refuses --user-data-dir among the args: the fresh directory is
    // given to launchPersistentContext, which passes it to Chromium.
    context = await chromium.launchPersistentContext(userDataDir, {
      executablePath: process.env.CHROMIUM_PATH || '/usr/bin/chromium',
      headless: true,
      viewport: { width: 1400, height: 900 },
      args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
        '--no-first-run', '--disable-quic', '--disable-sync', ...extraArgs],
    });
  } catch (e) {
    rmSync(userDataDir, { recursive: true, force: true });
    throw e;
  }
  return {
    context,
    version: context.browser() ? context.browser().version() : null,
    async close() {
      await context.close().catch(() => {});
      rmSync(userDataDir, { recursive: true, force: true });
    },
  };
}

/**
 * An init script for `page.addInitScript`: `window.__watchFrameGaps()` starts
 * counting the gaps between animation frames and returns a function that
 * stops and returns the longest, in ms (how the main thread's freezes show).
 */
export function frameGapWatch() {
  window.__watchFrameGaps = () => {
    let last = performance.now();
    let maxGap = 0;
    let on = true;
    const tick = (t) => {
      maxGap = Math.max(maxGap, t - last);
      last = t;
      if (on) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
    return () => {
      on = false;
      return maxGap;
    };
  };
}

/**
 * A new page of the site at `url`, with the frame-gap watch and `inits`
 * (more init scripts) installed, once `window.halfcar.ready` has resolved.
 */
export async function openBenchPage(browser, url, ...inits) {
  const page = await browser.context.newPage();
  for (const init of [frameGapWatch, ...inits]) await page.addInitScript(init);
  await page.goto(url);
  await page.waitForFunction(() => (window.halfcar && window.halfcar.ready ? true : null), null, { timeout: 20000 });
  await page.evaluate(() => window.halfcar.ready);
  return page;
}

/**
 * A benchmark's ending: close the browser (if it started) and the server,
 * remove the temporary site, then report `failure` and exit with status 2,
 * or print `results` (one JSON line with --json, indented otherwise).
 * @param script    the benchmark's file name, for the message
 * @param describe  the failure's message (default: its stack)
 */
export async function finish(script, { browser, server, cleanup, failure, results, describe = (e) => e.stack || e }) {
  if (browser) await browser.close();
  await server.stop();
  cleanup();
  if (failure) {
    console.error(`${script}: ${describe(failure)}`);
    process.exit(2);
  }
  if (flag('--json')) process.stdout.write(JSON.stringify(results) + '\n');
  else console.log(JSON.stringify(results, null, 1));
}
