// The "Paper study" view: the 14 rows of the paper (paperStudyRows) run as
// one job on the pool, each row rendered as soon as it is merged, as Tables 2
// and 3 beside the printed values with the core's deviation Δ (Accumulator.studyRow).

import { h, byId, replace, symbol } from './dom.js';
import { sig, paperStyle, signed, int, duration, settingsText } from './format.js';
import { createRunControls } from './run-controls.js';
import { accumulateStudy } from './study-scheduler.js';

/** CSS class of a deviation: |Δ| ≤ 2 ok, ≤ 3 warn, > 3 bad; null: no Δ. */
export function deviationClass(d) {
  if (d === null || d === undefined) return 'unknown';
  const a = Math.abs(d);
  return a <= 2 ? 'ok' : a <= 3 ? 'warn' : 'bad';
}

const MARK = { ok: '✓', warn: '!', bad: '✗', unknown: '?' };

/**
 * @param o.bindings    wasm bindings
 * @param o.pool        the worker pool (the rows run on it as one job, study-scheduler.js)
 * @param o.baseConfig  () => a valid config (band, method, N, seed) or null
 * @param o.workers     () => the worker count of a study started by its button
 */
export function createStudyView({ bindings, pool, baseConfig, workers }) {
  const params = new Map(bindings.parameterInfo().map((p) => [p.key, p]));
  const responses = new Map(bindings.responseInfo().map((r) => [r.key, r]));
  const outputs = new Map(bindings.outputInfo('modal').map((o) => [o.key, o]));
  const controls = createRunControls({
    runBtn: byId('study-run'),
    cancelBtn: byId('study-cancel'),
    progress: byId('study-progress'),
    text: byId('study-progress-text'),
    onCancel: (reason) => pool.cancel(reason),
  });
  const tally = byId('study-tally');
  const t2 = byId('table2');
  const t3 = byId('table3');
  let tables = null;
  let lastComparisons = null; // of the last complete study, for the report

  function rowTitle(varied) {
    if (varied === 'none') return ['n = 0 ', h('span', { class: 'help' }, '(mean vehicle)')];
    if (varied === 'all') return ['n = 0.1 ', h('span', { class: 'help' }, '(all twelve)')];
    const p = params.get(varied);
    return ['n', h('sub', {}, p ? symbol(p.symbol) : varied), ' = 0.1'];
  }

  function columnLabel(key) {
    const r = responses.get(key);
    if (r) return [r.label, h('br'), h('span', { class: 'unit' }, `(${r.unit})`)];
    const o = outputs.get(key);
    return o && o.group === 'frequency' ? ['ω', h('sub', {}, key.replace('omega_', ''))] : [key];
  }

  function newTable(container, cells, id) {
    const keys = [];
    for (const c of cells) if (!keys.includes(c.output)) keys.push(c.output);
    const stats = cells.filter((c) => c.output === keys[0]).map((c) => c.statistic);
    const body = h('tbody');
    const table = h('table', { class: 'study', id },
      h('thead', {},
        h('tr', {}, h('th', { scope: 'col', rowspan: 2 }, 'Row'),
          keys.map((k) => h('th', { scope: 'colgroup', colspan: stats.length }, columnLabel(k)))),
        h('tr', {}, keys.map(() => stats.map((st) => h('th', { scope: 'col' }, st === 'mean' ? 'mean m' : 'std S'))))),
      body);
    replace(container, table);
    return { body, counts: { ok: 0, warn: 0, bad: 0, unknown: 0 } };
  }

  function cell(c) {
    const cls = deviationClass(c.deviation);
    const td = h('td', { class: `cell ${cls}`, 'data-output': c.output, 'data-stat': c.statistic },
      h('span', { class: 'computed' }, sig(c.computed, 5)),
      h('span', { class: 'se' }, c.se === null || c.se === undefined ? '' : `± ${sig(c.se, 2)}`),
      h('span', { class: 'paper' }, `paper ${paperStyle(c.printed)}`),
      c.deviation === null || c.deviation === undefined
        ? h('span', { class: 'badge unknown', title: 'the paper\'s units for this column are garbled; no deviation is computed' }, 'units unknown')
        : h('span', { class: `badge ${cls}`, title: 'deviation in combined standard uncertainties' }, `${MARK[cls]} Δ ${signed(c.deviation)}`));
    return { td, cls };
  }

  function addRow(table, cmp, cells) {
    const tr = h('tr', { 'data-varied': cmp.varied }, h('th', { scope: 'row' }, rowTitle(cmp.varied)));
    for (const c of cells) {
      const { td, cls } = cell(c);
      table.counts[cls] += 1;
      tr.append(td);
    }
    table.body.append(tr);
  }

  function renderTally() {
    if (!tables) return;
    const parts = [];
    if (tables.t2) {
      const c = tables.t2.counts;
      parts.push(`Table 2: ${c.ok} cells with |Δ| ≤ 2, ${c.warn} with 2 < |Δ| ≤ 3, ${c.bad} with |Δ| > 3`);
    }
    if (tables.t3) {
      const c = tables.t3.counts;
      parts.push(`Table 3: ${c.unknown} cells printed in units the paper garbled (no Δ)${c.ok + c.warn + c.bad ? `, ${c.ok} ok, ${c.warn} warn, ${c.bad} bad` : ''}`);
    }
    tally.textContent = parts.join('. ') + (parts.length ? '.' : '');
  }

  function clear() {
    tables = { t2: null, t3: null };
    replace(t2, h('p', { class: 'help' }, 'Run the study to fill the table.'));
    replace(t3, h('p', { class: 'help' }, 'Run the study to fill the table.'));
    tally.textContent = '';
  }
  clear();

  /**
   * Run the 14 rows on `workers` workers; resolves to [{varied, comparison, summary}].
   * Rejects (CancelledError) when cancelled.
   */
  async function run(base, { workers: size = workers() } = {}) {
    const rows = bindings.paperStudyRows(base);
    clear();
    byId('study-settings').textContent = settingsText(base);
    const perRow = base.samples;
    const total = rows.length * perRow;
    const results = [];
    let rowsDone = 0;
    return controls.run(total, async () => {
      let latest = null;
      const requestPaint = controls.painter(() => {
        if (latest) controls.show(latest.done, total, { label: latest.label });
      });
      await accumulateStudy(rows, {
        pool,
        bindings,
        workers: size,
        onMerged: (merged) => {
          latest = { label: `${rowsDone} of ${rows.length} rows done`, done: merged };
          requestPaint();
        },
        onRow: (i, { comparison, summary }) => {
          const { varied } = rows[i];
          results.push({ varied, comparison, summary });
          rowsDone = i + 1;
          if (comparison.table2.length) {
            if (!tables.t2) tables.t2 = newTable(t2, comparison.table2, 'table2-table');
            addRow(tables.t2, comparison, comparison.table2);
          }
          if (comparison.table3.length) {
            if (!tables.t3) tables.t3 = newTable(t3, comparison.table3, 'table3-table');
            addRow(tables.t3, comparison, comparison.table3);
          }
          renderTally();
        },
      });
      controls.finish(`Done: ${rows.length} rows × ${int(perRow)} samples in ${duration(controls.seconds())}.`);
      lastComparisons = results.map((r) => r.comparison);
      return results;
    }, { cancelled: () => `Cancelled after ${results.length} of ${rows.length} rows.` });
  }

  controls.onRun(baseConfig, 'Fix the inputs in the Calculator view first (they set band, method, N and seed).', run);

  return {
    run,
    get running() { return controls.busy; },
    /** studyRow().comparison of each row of the last complete study, or null. */
    get comparisons() { return lastComparisons; },
    showSettings(cfg) { if (cfg && !controls.busy) byId('study-settings').textContent = settingsText(cfg); },
  };
}
