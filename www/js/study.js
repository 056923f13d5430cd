// The "Paper study" view: the 14 rows of the paper (paperStudyRows) run as
// one job on the pool, each row rendered as soon as it is merged, as Tables 2
// and 3 beside the printed values with the core's deviation Δ (Accumulator.studyRow).

import { h, byId, replace, symbol } from './dom.js';
import { sig, paperStyle, signed, int, duration, settingsText } from './format.js';
import { createRunControls } from './run-controls.js';
import { accumulateStudy } from './job-scheduler.js';
import { createStaleMark, inputsKey } from './stale.js';

/** CSS class of a deviation: |Δ| ≤ 2 ok, ≤ 3 warn, > 3 bad; null: no Δ. */
export function deviationClass(d) {
  if (d === null || d === undefined) return 'unknown';
  const a = Math.abs(d);
  return a <= 2 ? 'ok' : a <= 3 ? 'warn' : 'bad';
}

const MARK = { ok: '✓', warn: '!', bad: '✗', unknown: '?' };

/** Where the validation notes say why (the paragraph's anchor in validation.html). */
const NOTES_PAGE = 'validation.html';

/**
 * The entries of Table 2 that do not reproduce, and why (docs/validation.md §3):
 * [rows, output, statistics, short note, longer reason, anchor].
 */
const KNOWN_GAPS = [
  [['ms', 'Is', 'l1', 'l2', 'all'], 'omega_1', ['mean', 'std'], 'the paper\'s ω₁ is not reproducible',
    'The paper\'s ω₁ in this row cannot come from the model as printed: its standard deviation is 7–58 times the one a normal CoV of 0.1 gives, and an independent NumPy Monte Carlo agrees with halfcar. Seven other readings of the model were tried; none reproduces it.',
    'v-table2-omega1'],
  [['all'], 'omega_3', ['std'], 'marginal: the paper\'s value is 3 % high',
    'The paper\'s std of ω₃ with all twelve parameters varied is 3.2 % above the converged value (4 of its own standard errors): whether it passes 3 combined standard errors depends on the random stream.',
    'v-table2-omega3'],
];

/** The known gap of a cell, or null. */
export function knownGap(varied, output, statistic) {
  const g = KNOWN_GAPS.find(([rows, o, stats]) => rows.includes(varied) && o === output && stats.includes(statistic));
  return g ? { note: g[3], reason: g[4], anchor: g[5] } : null;
}

/**
 * A link to a paragraph of the validation notes that keeps this page (and
 * its study and run): a new tab on the served page; in the single file, the
 * notes are embedded below the study's introduction: opened and scrolled to.
 */
export function notesLink(anchor, text) {
  const embedded = document.querySelector(`details.offline-doc[data-page="${NOTES_PAGE}"]`);
  if (embedded) {
    return h('button', {
      type: 'button',
      class: 'link',
      onclick: () => {
        embedded.open = true;
        const target = document.getElementById(anchor) || embedded;
        target.scrollIntoView({ block: 'start' });
      },
    }, text);
  }
  return h('a', { href: `${NOTES_PAGE}#${anchor}`, target: '_blank', rel: 'noopener' }, text);
}

/** What a study depends on of a config (its settings line says it): the band, method, N and seed; null for none. */
export function studyKey(cfg) {
  return cfg ? inputsKey([cfg.band_rad_s, cfg.method, cfg.samples, cfg.seed]) : null;
}

/**
 * @param o.bindings    wasm bindings
 * @param o.pool        the worker pool (the rows run on it as one job, job-scheduler.js)
 * @param o.baseConfig  () => a valid config (band, method, N, seed) or null
 * @param o.workers     () => the worker count of a study started by its button
 * @param o.putInputs   (merge) => void: the Calculator's form gets merge(its config, null while not valid)
 */
export function createStudyView({ bindings, pool, baseConfig, workers, putInputs = () => {} }) {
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
  // The tables are of the settings of the study that filled them (its line), marked when the inputs differ.
  // Its button puts back only what the study depends on: the Calculator's other inputs stay.
  const mark = createStaleMark({
    root: byId('study-results'),
    banner: byId('study-stale'),
    current: () => studyKey(baseConfig()),
    putBack: {
      button: byId('study-restore'),
      focus: byId('study-run'),
      put: (of) => putInputs((cur) => (cur ? { ...cur, band_rad_s: of.band_rad_s, method: of.method, samples: of.samples, seed: of.seed } : of)),
    },
  });

  /** The settings line: the study's shown, else what Run would compute (`cfg`, the current inputs). */
  function showSettings(cfg) {
    if (cfg && !mark.showing) byId('study-settings').textContent = settingsText(cfg);
    mark.check();
  }

  function rowTitle(varied) {
    if (varied === 'none') {
      return ['n = 0 ', h('span', { class: 'help' }, '(mean vehicle)'),
        h('span', { class: 'row-note' }, 'no sampling: Δ counts only the paper\'s rounding (|Δ| ≤ 1.7: its printed digits)')];
    }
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

  /** Why a red cell is red: a known gap of the paper (with its note), or not one. */
  function why(varied, c) {
    const gap = knownGap(varied, c.output, c.statistic);
    if (gap) {
      return h('span', { class: 'why', title: gap.reason, 'data-gap': gap.anchor }, `${gap.note} · `, notesLink(gap.anchor, 'why'));
    }
    return h('span', { class: 'why', 'data-gap': 'none' },
      'not a known gap: |Δ| > 3 by chance is rare (about 1 cell in 370); try another seed or a larger N · ', notesLink('v-table2', 'notes'));
  }

  function cell(c, varied) {
    const cls = deviationClass(c.deviation);
    const title = varied === 'none'
      ? 'no sampling in this row: Δ = (computed − printed)/u, u the paper\'s rounding; |Δ| ≤ 1.7 means the computed value has the printed digits'
      : 'Δ = (computed − printed)/√(2·SE² + u²): the deviation in combined standard uncertainties';
    const td = h('td', { class: `cell ${cls}`, 'data-output': c.output, 'data-stat': c.statistic },
      h('span', { class: 'computed' }, sig(c.computed, 5)),
      h('span', { class: 'se' }, c.se === null || c.se === undefined ? '' : `± ${sig(c.se, 2)}`),
      h('span', { class: 'paper' }, `paper ${paperStyle(c.printed)}`),
      c.deviation === null || c.deviation === undefined
        ? (c.paper_si === null || c.paper_si === undefined
          ? h('span', { class: 'badge unknown', title: 'the paper\'s units for this column are garbled; no deviation is computed' }, 'units unknown')
          : h('span', { class: 'badge unknown', title: 'a standard error needs N ≥ 2 (of a std, N ≥ 4): no deviation is computed' }, 'no Δ (N too small)'))
        : h('span', { class: `badge ${cls}`, title }, `${MARK[cls]} Δ ${signed(c.deviation)}`),
      cls === 'bad' ? why(varied, c) : null);
    return { td, cls };
  }

  function addRow(table, cmp, cells) {
    const tr = h('tr', { 'data-varied': cmp.varied }, h('th', { scope: 'row' }, rowTitle(cmp.varied)));
    for (const c of cells) {
      const { td, cls } = cell(c, cmp.varied);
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
    mark.set(studyKey(base), base);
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
    }, { cancelled: () => `Cancelled after ${results.length} of ${rows.length} rows.` }).catch((e) => {
      // The rows done stay (of `base`); with none, the view is back to what Run would compute.
      if (!results.length) {
        mark.set(null);
        showSettings(baseConfig());
      }
      throw e;
    });
  }

  controls.onRun(baseConfig, 'Fix the inputs in the Calculator view first (they set band, method, N and seed).', run);

  return {
    run,
    get running() { return controls.busy; },
    /** studyRow().comparison of each row of the last complete study, or null. */
    get comparisons() { return lastComparisons; },
    /** The Calculator's inputs changed (`cfg`, null while not valid). */
    showSettings,
  };
}
