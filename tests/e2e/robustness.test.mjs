// Cancelling, bad input, hostile links, worker crashes and the main-thread
// fallback.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { writeFileSync } from 'node:fs';
import { useServerAndBrowser, openPage, cliRun, cliPaper, smallConfig, artifact } from './helpers.mjs';

let server;
let browser;

useServerAndBrowser((s, b) => {
  server = s;
  browser = b;
});

const done = (page, timeout = 60000) =>
  page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout });

test('Cancel stops a long run, no stale batch is merged, the next runs complete', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.fill('#samples', '1000000');
  await page.click('#run');
  await page.waitForFunction(() => Number(document.querySelector('#progress').value) >= 2000, null, { timeout: 30000 });
  assert.equal(await page.locator('#cancel').isDisabled(), false);
  // From the keyboard: the focus goes back to Run (the disabled Cancel would drop it to the page).
  await page.focus('#cancel');
  await page.keyboard.press('Space');
  await page.waitForFunction(() => /^Cancelled/.test(document.querySelector('#progress-text').textContent));
  assert.equal(await page.evaluate(() => document.activeElement.id), 'run');
  const at = await page.evaluate(() => Number(document.querySelector('#progress').value));
  assert.ok(at < 1000000, `cancelled at ${at}`);
  // The bar stops at the count the line states.
  const line = await page.textContent('#progress-text');
  assert.equal(Number(/ at ([\d\u202f\u00a0 ]+) \//.exec(line)[1].replace(/\D/g, '')), at, line);
  assert.equal(await page.locator('#cancel').isDisabled(), true);
  assert.equal(await page.locator('#run').isDisabled(), false);
  // The page stays responsive and nothing more is merged.
  await page.waitForTimeout(400);
  assert.equal(await page.evaluate(() => Number(document.querySelector('#progress').value)), at);

  // A second run right away is exact (stale batches of the long run are ignored).
  const cfg = smallConfig({ samples: 1250, seed: 5 });
  const first = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  assert.deepStrictEqual(first.outputs, cliRun(cfg).outputs);

  // A new run during a run cancels the old one.
  await page.fill('#samples', '1000000');
  await page.click('#run');
  await page.waitForFunction(() => Number(document.querySelector('#progress').value) >= 500, null, { timeout: 30000 });
  const cfg2 = smallConfig({ samples: 900, seed: 8 });
  const second = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg2);
  assert.deepStrictEqual(second.outputs, cliRun(cfg2).outputs);

  // And the form runs again to completion.
  await page.fill('#samples', '3000');
  await page.click('#run');
  await done(page);
  assert.equal(await page.evaluate(() => window.halfcar._test.poolInfo().mainThread), false);
  assert.deepEqual(errors, []);
  await page.close();
});

test('bad input: the message is at the field, Run is disabled, the text stays', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.fill('#p-ms-cov', '1.5');
  await page.fill('#p-Is-mean', '');
  await page.fill('#samples', '12abc');

  // In the form's words: the field's label, the value as typed, the rule (the core's message is the CLI's).
  assert.equal(await page.getAttribute('#p-ms-cov', 'aria-invalid'), 'true');
  assert.equal(await page.textContent('#p-ms-cov-err'), 'Body mass, CoV n: 1.5 — must be at least 0 and below 1 (0.1 is 10 %)');
  assert.equal(await page.isVisible('#p-ms-cov-err'), true);
  assert.equal(await page.getAttribute('#p-Is-mean', 'aria-invalid'), 'true');
  assert.equal(await page.textContent('#p-Is-mean-err'), 'Body pitch inertia, mean: empty — enter a number');
  assert.equal(await page.textContent('#samples-err'), 'Samples N: “12abc” is not a whole number');
  // Numbers the parser refuses for a whole-number field, in the same words.
  await page.fill('#samples', '2.5');
  assert.equal(await page.textContent('#samples-err'), 'Samples N: 2.5 — must be a whole number');
  await page.fill('#samples', '500');
  await page.fill('#seed', '-1');
  assert.equal(await page.textContent('#seed-err'), 'Seed: -1 — must be a whole number ≥ 0');
  await page.fill('#seed', '1');
  await page.fill('#samples', '12abc');
  assert.equal(await page.locator('#run').isDisabled(), true);
  // The error is tied to its input for assistive technology.
  assert.match(await page.getAttribute('#p-ms-cov', 'aria-describedby'), /p-ms-cov-err/);
  // What was typed is still there.
  assert.equal(await page.inputValue('#p-ms-cov'), '1.5');
  assert.equal(await page.inputValue('#p-Is-mean'), '');
  assert.equal(await page.inputValue('#samples'), '12abc');

  // Errors the core finds beyond the first (range checks) are shown too.
  await page.fill('#road-speed', '0');
  assert.equal(await page.textContent('#road-speed-err'), 'Speed v: 0 m/s — must be a number above 0');
  await page.fill('#band-lo', '90');
  // The band in Hz, as typed, not the rad/s the core checks.
  assert.equal(await page.textContent('#band-err'), 'Band: from 90 Hz to 80 Hz — the lower edge must be below the upper edge');
  assert.equal(await page.isVisible('#p-ms-cov-err'), true, 'earlier errors stay');

  // Fixing every field enables Run again.
  await page.fill('#p-ms-cov', '0.1');
  await page.fill('#p-Is-mean', '3443.05');
  await page.fill('#samples', '500');
  await page.fill('#road-speed', '50');
  await page.fill('#band-lo', '0.5');
  assert.equal(await page.locator('#run').isDisabled(), false);
  assert.equal(await page.isVisible('#p-ms-cov-err'), false);
  assert.equal(await page.getAttribute('#p-ms-cov', 'aria-invalid'), null);
  await page.click('#run');
  await done(page);

  // "n for all" with a bad value: message at that control, CoVs untouched.
  await page.fill('#n-all', 'x');
  await page.click('#n-all-apply');
  assert.match(await page.textContent('#n-all-err'), /not a number/);
  assert.equal(await page.inputValue('#p-l1-cov'), '0.1');
  // A number that is no CoV: a CoV field's rule and words, and nothing copied.
  await page.fill('#n-all', '5');
  await page.click('#n-all-apply');
  assert.equal(await page.textContent('#n-all-err'), 'n for all: 5 — must be at least 0 and below 1 (0.1 is 10 %)');
  assert.equal(await page.getAttribute('#n-all', 'aria-invalid'), 'true');
  assert.equal(await page.inputValue('#p-l1-cov'), '0.1');
  assert.deepEqual(errors, []);
  await page.close();
});

test('every control is reachable with the keyboard, with a visible focus', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.focus('body');
  const seen = new Set();
  let outline = null;
  const walk = async (n) => {
    for (let i = 0; i < n; i += 1) {
      await page.keyboard.press('Tab');
      const info = await page.evaluate(() => {
        const el = document.activeElement;
        const cs = getComputedStyle(el);
        return { id: el.id || el.name || el.tagName, outline: cs.outlineStyle !== 'none' && cs.outlineWidth !== '0px' };
      });
      seen.add(info.id);
      if (info.id === 'run') outline = info.outline;
    }
  };
  await walk(90);
  // The inputs come in groups (ARIA tabs, issue 29): the arrow keys on the groups' tab bar pick one, Tab goes into it.
  const groups = ['it-vehicle', 'it-road', 'it-sim', 'it-io'];
  for (let g = 1; g < groups.length; g += 1) {
    await page.evaluate(() => document.getElementById('it-vehicle').focus());
    for (let k = 0; k < g; k += 1) await page.keyboard.press('ArrowRight');
    assert.equal(await page.evaluate(() => document.activeElement.id), groups[g]);
    await walk(30);
  }
  for (const id of ['tab-calc', 'p-ms-mean', 'p-ms-cov', 'p-l2-cov', 'n-all', 'n-all-apply', 'reset-params', 'road-a_b', 'road-speed',
    'band-lo', 'band-hi', 'method', 'samples', 'seed', 'new-seed', 'workers', 'run', 'export-config', 'copy-link', 'import-file']) {
    assert.ok(seen.has(id), `${id} is reachable with Tab`);
  }
  assert.equal(outline, true, 'the focused Run button shows an outline');
  // The tabs switch with the arrow keys, Home and End.
  await page.focus('#tab-calc');
  await page.keyboard.press('ArrowRight');
  assert.equal(await page.getAttribute('#tab-modes', 'aria-selected'), 'true');
  assert.equal(await page.isVisible('#mode-play'), true);
  await page.keyboard.press('ArrowRight');
  assert.equal(await page.getAttribute('#tab-study', 'aria-selected'), 'true');
  assert.equal(await page.isVisible('#study-run'), true);
  await page.keyboard.press('End');
  assert.equal(await page.getAttribute('#tab-explain', 'aria-selected'), 'true');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'tab-explain');
  await page.keyboard.press('Home');
  assert.equal(await page.getAttribute('#tab-calc', 'aria-selected'), 'true');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'tab-calc');
  assert.deepEqual(errors, []);
  await page.close();
});

test('at 1280×720 a field reached with Tab is scrolled into view above the run dock, not under it', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.focus('body');
  const hidden = [];
  for (let i = 0; i < 70; i += 1) {
    await page.keyboard.press('Tab');
    const at = await page.evaluate(() => {
      const el = document.activeElement;
      if (!el.closest('#config-form')) return null;
      return { id: el.id || el.name, bottom: el.getBoundingClientRect().bottom, dock: document.querySelector('#run-dock').getBoundingClientRect().top };
    });
    if (at && at.bottom > at.dock + 0.5) hidden.push(`${at.id} (bottom ${Math.round(at.bottom)}, dock at ${Math.round(at.dock)})`);
  }
  assert.deepEqual(hidden, [], 'no focused field under the dock');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a phone, a laptop and a projector: no view is wider than the window (wide tables scroll in their box)', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const cfg = smallConfig({ samples: 600, seed: 5 });
  await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  await page.evaluate(() => window.halfcar.study({ samples: 200, seed: 5 }, { workers: 2 }));
  for (const [width, height] of [[390, 844], [800, 600], [1280, 720]]) {
    await page.setViewportSize({ width, height });
    for (const tab of ['#tab-calc', '#tab-study', '#tab-sens']) {
      await page.click(tab);
      const { scroll, client } = await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r({
        scroll: document.documentElement.scrollWidth, client: document.documentElement.clientWidth,
      }))));
      assert.ok(scroll <= client, `${width}×${height}, ${tab}: the page is ${scroll} px wide in a ${client} px window`);
    }
  }
  await page.setViewportSize({ width: 1600, height: 1000 });
  assert.deepEqual(errors, []);
  await page.close();
});

test('links: a valid #config loads, hostile or malformed ones are rejected as text', async () => {
  const cfg = { samples: 1234, seed: 99, method: 'exact', parameters: { ms: { mean: 1500, cov: 0.2 } } };
  let { page, errors } = await openPage(browser.context, `${server.url}#config=${encodeURIComponent(JSON.stringify(cfg))}`);
  assert.equal(await page.inputValue('#samples'), '1234');
  assert.equal(await page.inputValue('#seed'), '99');
  assert.equal(await page.inputValue('#p-ms-mean'), '1500');
  assert.equal(await page.inputValue('#p-ms-cov'), '0.2');
  assert.equal(await page.inputValue('#p-Is-cov'), '0', 'a link gives the complete config (CoV 0 where absent)');
  assert.equal(await page.isChecked('input[name="method"][value="exact"]'), true);
  assert.deepEqual(errors, []);
  await page.close();

  const hostile = [
    `#config=${encodeURIComponent('<img src=x onerror="window.__pwned=1">')}`,
    `#config=${encodeURIComponent('{"parameters":{"ms":{"mean":"<b>x</b>"}}}')}`,
    `#config=${encodeURIComponent('{"samples": 5, "evil": "<script>window.__pwned=1</script>"}')}`,
    '#config=%E0%A4%A',
    '#<svg onload=alert(1)>',
  ];
  for (const hash of hostile) {
    ({ page, errors } = await openPage(browser.context, `${server.url}${hash}`));
    const note = page.locator('#notices .notice-error');
    await note.waitFor();
    assert.match(await note.textContent(), /The link was not loaded/);
    assert.equal(await page.evaluate(() => window.__pwned), undefined);
    assert.equal(await page.locator('#notices img, #notices script, #notices b, #notices svg').count(), 0);
    assert.equal(await page.inputValue('#samples'), '10000', 'the form keeps the default');
    assert.equal(await page.locator('#run').isDisabled(), false);
    assert.deepEqual(errors, []);
    await page.close();
  }
});

test('importing a config file: errors are shown, a good file fills the form', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.setInputFiles('#import-file', { name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from('{"parameters":{"ms":{"cov":2}}}') });
  await page.waitForSelector('#import-err:not([hidden])');
  assert.match(await page.textContent('#import-err'), /bad\.json: parameters\.ms\.cov = 2: must be in \[0, 1\)/);
  await page.setInputFiles('#import-file', { name: 'good.json', mimeType: 'application/json', buffer: Buffer.from('{"samples": 321, "seed": 4}') });
  await page.waitForFunction(() => document.querySelector('#samples').value === '321');
  assert.equal(await page.isVisible('#import-err'), false);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a crashing worker is reported, replaced, its batch retried; the result is still exact', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const cfg = smallConfig({ samples: 2000, seed: 21 });
  const got = await page.evaluate(async (c) => {
    window.halfcar._test.crashNextBatch();
    return window.halfcar.run(c, { workers: 2 });
  }, cfg);
  assert.deepStrictEqual(got.outputs, cliRun(cfg).outputs);
  assert.match(await page.textContent('#notices'), /failed \(.*simulated worker crash.*\); it was restarted and batch/);
  // The pool is usable for the next run.
  const again = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  assert.deepStrictEqual(again, got);
  // The crash is reported by the page, not an unhandled error.
  assert.deepEqual(errors.filter((e) => !/simulated worker crash/.test(e)), []);
  await page.close();
});

test('without workers the page computes on the main thread, with a notice', async () => {
  const { page, errors } = await openPage(browser.context, server.url, {
    init: () => {
      window.Worker = class { constructor() { throw new Error('workers are blocked by the test'); } };
    },
  });
  const cfg = smallConfig({ samples: 1000, seed: 2 });
  const got = await page.evaluate((c) => window.halfcar.run(c, { workers: 4 }), cfg);
  assert.deepStrictEqual(got.outputs, cliRun(cfg).outputs);
  assert.match(await page.textContent('#notices'), /Web workers are not available .*workers are blocked by the test.*main thread/);
  assert.equal(await page.evaluate(() => window.halfcar._test.poolInfo().mainThread), true);
  // The paper study too: its rows run on the main thread between frames, with the CLI numbers.
  const rows = await page.evaluate(() => window.halfcar.study({ samples: 1500, seed: 4 }, { workers: 2 }));
  const paper = cliPaper(['--samples', '1500', '--seed', '4']);
  assert.equal(rows.length, 14);
  for (let i = 0; i < rows.length; i += 1) {
    assert.deepStrictEqual(rows[i].summary.outputs, paper.rows[i].outputs, `row ${rows[i].varied}`);
  }
  // The UI run and Cancel work there too.
  await page.fill('#samples', '200000');
  await page.click('#run');
  await page.waitForFunction(() => Number(document.querySelector('#progress').value) >= 500, null, { timeout: 30000 });
  await page.click('#cancel');
  await page.waitForFunction(() => /^Cancelled/.test(document.querySelector('#progress-text').textContent));
  await page.fill('#samples', '750');
  await page.click('#run');
  await done(page);
  assert.deepEqual(errors, []);
  await page.close();
});

test('workers that fail to start (script not loadable) lead to the main-thread fallback', async () => {
  const page = await browser.context.newPage();
  await page.route('**/js/worker.js', (route) => route.fulfill({ status: 404, body: 'not here' }));
  await page.goto(server.url);
  await page.evaluate(() => window.halfcar.ready);
  const cfg = smallConfig({ samples: 600, seed: 13 });
  const got = await page.evaluate((c) => window.halfcar.run(c, { workers: 2 }), cfg);
  assert.deepStrictEqual(got.outputs, cliRun(cfg).outputs);
  assert.match(await page.textContent('#notices'), /Web workers are not available \(workers fail to start/);
  assert.equal(await page.evaluate(() => window.halfcar._test.poolInfo().mainThread), true);
  await page.close();
});

test('the skip link moves focus to the calculator without being taken for a config link', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.keyboard.press('Tab');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => location.hash === '#main');
  assert.equal(await page.locator('#notices .notice-error').count(), 0);
  assert.deepEqual(errors, []);
  await page.close();
});

/** `refusal(fn, ...args)`: what `window.halfcar[fn](...args)` rejects with on `page` ({message, kind, field}), or null if it resolves. */
const refusalOf = (page) => (fn, ...args) => page.evaluate(async ([name, a]) => {
  try {
    await window.halfcar[name](...a);
    return null;
  } catch (e) {
    return { message: e.message, kind: e.kind, field: e.field };
  }
}, [fn, args]);

test('the page API, links and files are as strict as the CLI: unknown fields, duplicates, coercions, encodings', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const refusal = refusalOf(page);
  // Unknown fields and inherited properties are not ignored.
  const typo = await refusal('run', { method: 'modal', smaples: 5 });
  assert.match(typo.message, /unknown field `smaples`/);
  assert.equal(typo.kind, 'parse');
  const inherited = await page.evaluate(async () => {
    try { await window.halfcar.run(Object.create({ samples: 1234 })); return 'ran'; } catch (e) { return e.message; }
  });
  assert.match(inherited, /expected a plain object/);
  assert.match((await refusal('run', { parameters: { ms: null } })).message, /parameters\.ms: expected an object, found null/);
  // Options are checked, not coerced.
  const small = smallConfig({ samples: 100 });
  for (const w of [0, -1, 1e6, 2.5, 'abc']) {
    const r = await refusal('run', small, { workers: w });
    assert.match(r.message, /^workers = .*: must be a whole number from 1 to 8$/, String(w));
    assert.equal(r.field, 'workers');
  }
  assert.match((await refusal('interval', small, '2')).message, /^k = "2" \(text\): must be a number$/);
  assert.match((await refusal('interval', small, null)).message, /^k = null: must be a number$/);

  // A link or a file with a key given twice is refused, naming the key.
  await page.setInputFiles('#import-file', { name: 'dup.json', mimeType: 'application/json', buffer: Buffer.from('{"samples": 0, "samples": 1000}') });
  await page.waitForSelector('#import-err:not([hidden])');
  assert.match(await page.textContent('#import-err'), /dup\.json: samples: duplicate key/);
  // UTF-8 with a byte-order mark and UTF-16 are read as the CLI reads them.
  const doc = '{"samples": 432, "seed": 8}';
  const utf16 = Buffer.concat([Buffer.from([0xff, 0xfe]), Buffer.from(doc, 'utf16le')]);
  await page.setInputFiles('#import-file', { name: 'utf16.json', mimeType: 'application/json', buffer: utf16 });
  await page.waitForFunction(() => document.querySelector('#samples').value === '432');
  await page.setInputFiles('#import-file', { name: 'bom.json', mimeType: 'application/json', buffer: Buffer.concat([Buffer.from([0xef, 0xbb, 0xbf]), Buffer.from(doc.replace('432', '433'))]) });
  await page.waitForFunction(() => document.querySelector('#samples').value === '433');
  await page.setInputFiles('#import-file', { name: 'latin1.json', mimeType: 'application/json', buffer: Buffer.from('{"method": "mod\xe9l"}', 'latin1') });
  await page.waitForSelector('#import-err:not([hidden])');
  assert.match(await page.textContent('#import-err'), /latin1\.json: .*not UTF-8 text/);
  // A long unknown key is echoed as a short prefix with its length.
  await page.setInputFiles('#import-file', { name: 'long.json', mimeType: 'application/json', buffer: Buffer.from(`{"${'k'.repeat(900000)}": 1}`) });
  await page.waitForFunction(() => /900000 characters/.test(document.querySelector('#import-err').textContent));
  assert.ok((await page.textContent('#import-err')).length < 2048);

  // A seed typed beyond 2^53 − 1 is shown digit for digit in its message.
  await page.fill('#seed', '9007199254740993');
  assert.equal(await page.textContent('#seed-err'), 'Seed: 9007199254740993 — must be a whole number from 0 to 9\u202f007\u202f199\u202f254\u202f740\u202f991');
  await page.fill('#seed', '1');
  // "abc" in the interval's k box is reported as typed, not as NaN.
  await page.click('#tab-sens');
  await page.fill('#interval-k', 'abc');
  await page.click('#interval-run');
  assert.match(await page.textContent('#interval-k-err'), /k: “abc” is not a number/);
  assert.deepEqual(errors, []);
  await page.close();
  // The static server lists no directory.
  for (const dir of ['js/', 'pkg/', 'vendor/']) {
    assert.equal((await fetch(new URL(dir, server.url))).status, 404, dir);
  }
});

test('every window.halfcar call reads its options as strictly as a config: names, types, non-objects refused by name', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  const refusal = refusalOf(page);
  const small = smallConfig({ samples: 20 });
  const speeds = { lo: 10, hi: 20, n: 2 };
  for (const [fn, args, field, re] of [
    ['run', [small, { worker: 99 }], 'worker', /^worker = 99: is not an option of run \(its options: workers\)$/],
    ['run', [small, 'fast'], 'options', /^options = "fast" \(text\): must be an object/],
    ['run', [small, null], 'options', /must be an object/],
    ['sensitivity', [small, { workers: 1, samples: 5 }], 'samples', /is not an option of sensitivity/],
    ['sweep', [false, { speeds }], '.', /expected an object, found a boolean/],
    ['sweep', [small, { speeds: { ...speeds, n: '2' } }], 'speeds.n', /must be a number/],
    ['study', [{ samples: 20, correlation: [{ a: 'ms', b: 'Is', rho: 0.5 }] }], 'correlation', /the paper study does not use it/],
    ['study', [{ samples: 20, road: { speed: 10 } }], 'road', /the paper study does not use it/],
    ['simulate', [small, { duration: ' 0x10 ' }], 'duration', /^duration = " 0x10 " \(text\): must be a number$/],
    ['simulate', [small, { duration: '30' }], 'duration', /must be a number/],
    ['simulate', [small, { duration: [30] }], 'duration', /^duration = \[30\]: must be a number$/],
    ['simulate', [small, { vehicle: [3] }], 'vehicle', /must be "mean" or a sample index/],
    ['simulate', [small, { vehicle: '7' }], 'vehicle', /must be "mean" or a sample index/],
    ['simulate', [small, { duration: 10, dtt: 0.002 }], 'dtt', /is not an option of simulate \(its options: duration, dt, vehicle\)/],
    ['simulate', [small, { duration: 10, dt: 0.01 }], 'dt', /^dt = 0\.01: must be ≤ 0\.003125 s/],
  ]) {
    const r = await refusal(fn, ...args);
    assert.ok(r, `${fn} ${JSON.stringify(args[1] ?? args[0])} should be refused`);
    assert.equal(r.field, field, `${fn}: ${r.message}`);
    assert.match(r.message, re, fn);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

// The target is 100 ms for both, and `make bench` checks it (a benchmark, on
// its own machine time). This test shares the machine with whatever else runs
// and guards against a freeze: it fails beyond 400 ms, which the page's old
// stalls (a 663 ms task, a 1.4 s tab click) exceed and the machine's noise does
// not (on 2026-12-17 the task that starts the run measured 149-294 ms on the
// last landed build, 2b05693, as on this one; docs/reliability.md's 62-86 ms
// were measured on a quieter machine). Its figures are written as an artifact
// either way.
const STALL_MS = 400;

test('a 10^6-sample run: no main-thread task stalls the page, a tab switch is answered at once', async () => {
  const { page, errors } = await openPage(browser.context, server.url);
  await page.evaluate(() => {
    window.__long = [];
    window.__events = [];
    new PerformanceObserver((l) => { for (const e of l.getEntries()) window.__long.push(e.duration); }).observe({ type: 'longtask', buffered: false });
    new PerformanceObserver((l) => {
      // The tab buttons' clicks (from input to the next paint), not the Run button's.
      for (const e of l.getEntries()) {
        if (['click', 'pointerdown', 'pointerup'].includes(e.name) && e.target && e.target.getAttribute('role') === 'tab') window.__events.push([e.name, e.duration]);
      }
    }).observe({ type: 'event', durationThreshold: 16 });
  });
  await page.fill('#samples', '1000000');
  const t0 = Date.now();
  await page.click('#run');
  await page.waitForFunction(() => Number(document.querySelector('#progress').value) >= 100000, null, { timeout: 60000 });
  // Tab switches while the workers are busy; the click's handler runs and paints in the same task.
  const clicks = [];
  for (const id of ['#tab-sens', '#tab-study', '#tab-calc']) {
    const c0 = Date.now();
    await page.click(id);
    await page.waitForFunction((t) => document.querySelector(t).getAttribute('aria-selected') === 'true', id);
    clicks.push(Date.now() - c0);
  }
  await page.waitForFunction(() => /^Done/.test(document.querySelector('#progress-text').textContent), null, { timeout: 180000 });
  const runSeconds = (Date.now() - t0) / 1000;
  await page.waitForSelector('#psd-section:not([hidden]) canvas', { timeout: 60000 });
  await page.waitForTimeout(500);
  const { long, events } = await page.evaluate(() => ({ long: window.__long, events: window.__events }));
  const longest = long.length ? Math.max(...long) : 0;
  const slowestEvent = events.length ? Math.max(...events.map((e) => e[1])) : 0;
  const figures = { samples: 1e6, run_seconds: runSeconds, long_tasks: long.length, longest_task_ms: longest, slowest_tab_click_event_ms: slowestEvent, tab_click_to_selected_ms: clicks };
  writeFileSync(artifact('long-tasks-1e6.json'), `${JSON.stringify(figures, null, 2)}\n`);
  assert.ok(longest < STALL_MS, `longest main-thread task ${longest} ms (${long.length} over 50 ms): ${JSON.stringify(figures)}`);
  assert.ok(slowestEvent < STALL_MS, `a tab click took ${slowestEvent} ms to be answered: ${JSON.stringify(events)}`);
  assert.deepEqual(errors, []);
  await page.close();
});
