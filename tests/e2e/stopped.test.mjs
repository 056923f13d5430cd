// Issue 28, item 18: a valid config whose run reaches a sample outside the
// supported range keeps the whole batches before it and says where and why
// it stopped. The page gives the CLI's document bit for bit (1 and 2
// workers), shows those results with the note, and its report carries it.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile, writeFile, mkdtemp, rm } from 'node:fs/promises';
import { spawnSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { useServerAndBrowser, openPage, ensureCli } from './helpers.mjs';

let server;
let browser;

useServerAndBrowser((s, b) => {
  server = s;
  browser = b;
});

// The config of tests/stopped.rs: sample 3335 (in batch 3) draws ks1 = 0.0139 N/m,
// overdamped beyond ζ = 50; the first 3000 samples are kept.
const cfg = { parameters: { ks1: { mean: 1000, cov: 0.99 } }, samples: 5000, seed: 1 };

/** `halfcar run` of `config`: {status, doc, stderr} (the run stops with status 3 and still prints). */
async function cli(config) {
  const dir = await mkdtemp(join(tmpdir(), 'halfcar-stop-'));
  try {
    const file = join(dir, 'config.json');
    await writeFile(file, JSON.stringify(config));
    const r = spawnSync(ensureCli(), ['run', '--config', file], { encoding: 'utf8', maxBuffer: 64 << 20 });
    return { status: r.status, doc: JSON.parse(r.stdout), stderr: r.stderr };
  } finally {
    await rm(dir, { recursive: true, force: true });
  }
}

test('a run stopped at a sample outside the supported range: the page keeps the CLI\'s samples and says why', async () => {
  const want = await cli(cfg);
  assert.equal(want.status, 3, want.stderr);
  assert.equal(want.doc.samples, 3000);
  assert.equal(want.doc.stopped.sample, 3335);
  assert.match(want.doc.stopped.reason, /^sample 3335 \(mean squares\): mode 1 is overdamped/);

  const { page, errors } = await openPage(browser.context, server.url);
  const one = await page.evaluate((c) => window.halfcar.run(c, { workers: 1 }), cfg);
  assert.deepStrictEqual(one, want.doc, '1 worker');
  const two = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  assert.deepStrictEqual(two, want.doc, '2 workers');

  // The results are shown (the table has the kept samples' means), with the note where the run's notes are.
  const note = page.locator('#run-warnings li.stopped');
  assert.equal(await note.count(), 1);
  assert.equal(await page.isVisible('#run-warnings'), true);
  const text = await note.textContent();
  assert.ok(text.startsWith('Stopped at sample 3'), text);
  assert.ok(text.includes(`: ${want.doc.stopped.reason}. The results are those of the 3`), text);
  assert.match(await page.textContent('#progress-text'), /^Stopped at sample 3.?335 of 5.?000/);
  assert.match(await page.textContent('#results-status'), /^N = 3.?000 \(stopped at sample 3.?335 of 5.?000\)/);
  assert.match(await page.textContent('#run-notes'), /^3.?000 samples, seed 1/);
  assert.equal(await page.locator('td[data-key="omega_1"][data-stat="mean"]').count(), 1);

  // The report says so at its head, as `halfcar report` does.
  assert.equal(await page.isDisabled('#export-report'), false);
  const [rep] = await Promise.all([page.waitForEvent('download'), page.click('#export-report')]);
  const html = await readFile(await rep.path(), 'utf8');
  assert.ok(html.includes('Stopped at sample 3335 of 5000: sample 3335 (mean squares)'), 'no note in the report');

  // A config that runs to its N afterwards leaves no note behind.
  await page.evaluate((c) => window.halfcar.run(c, { workers: 1 }), { ...cfg, samples: 3000 });
  assert.equal(await note.count(), 0);
  assert.deepEqual(errors, []);
  await page.close();
});
