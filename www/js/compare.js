// Two designs side by side: "Keep as baseline" pins the run shown (its
// inputs, its summary, its histograms and PSDs); every later run (or results
// loaded from a file) is then compared with it: the inputs that differ, a
// table of the core's differences, per cent, ratios and differences in
// standard errors (compareRuns), and the baseline drawn dashed on the
// histograms and PSDs. The numbers are the core's; this file picks words
// and marks |Δ/SE| > 2.

import { h, byId, replace, rich, labelCells } from './dom.js';
import { compact, signedCompact, percentText, precision, int, message as messageOf } from './format.js';
import { groupedOutputs, outputHeader, applyColumns } from './results.js';

/** |Δ/SE| above which a difference is marked as unlikely to be sampling noise (a presentation threshold). */
export const SIGNIFICANT = 2;
const PSD_POINTS = 160; // as the run view's PSDs
const PSD_SAMPLES = 500;

const STAT_WORDS = { mean: 'mean', std: 'standard deviation', cov: 'CoV', p05: '5 % quantile', p50: 'median', p95: '95 % quantile' };

/**
 * @param o.bindings  wasm bindings (compareRuns, outputInfo, rmsInfo)
 * @param o.pool      the worker pool (the PSDs of a baseline read from a file)
 * @param o.runView   the Calculator's run view (shown, histograms(), psd, setBaseline)
 * @param o.notice    (level, text) => void
 * @param o.onChange  (baseline|null) => void after the baseline is pinned or dropped
 */
export function createCompareView({ bindings, pool, runView, notice, onChange = () => {} }) {
  const pinBtn = byId('pin-baseline');
  const dropBtn = byId('drop-baseline');
  const section = byId('compare-section');
  const about = byId('compare-baseline');
  const changedBox = byId('compare-changed');
  const wrap = byId('compare-wrap');
  const crn = byId('compare-crn');
  /** {run (RunOutput), hists (Map|null), psd (psdBand|null), from (text)} */
  let baseline = null;
  let comparison = null;
  let lastState = null;

  const stat = () => {
    const r = document.querySelector('input[name="compare-stat"]:checked');
    return r ? r.value : 'mean';
  };

  function describe(b) {
    const c = b.run.config;
    return `Baseline (${b.from}): N = ${int(c.samples)}, seed ${c.seed}, ${c.method} method.`;
  }

  function renderChanged(changed) {
    if (!changed.length) {
      replace(changedBox, h('p', { class: 'help' }, 'The inputs are the baseline\'s: change one (a stiffer rear damper: c', h('sub', {}, 's2'), ') and Run to compare.'));
      return;
    }
    replace(changedBox, h('p', { class: 'help' }, 'Inputs that differ from the baseline:'),
      h('ul', { class: 'changed-list', id: 'compare-changed-list' }, changed.map((c) => h('li', { 'data-field': c.field },
        rich(c.label), ': ', c.baseline_text, ' → ', h('strong', {}, c.current_text)))));
  }

  function renderTable(state) {
    const s = stat();
    const outputs = [...bindings.outputInfo(state.cfg.method), ...bindings.rmsInfo()].filter((o) => comparison.outputs[o.key]);
    const rows = groupedOutputs(outputs);
    const table = h('table', { class: 'summary stack-narrow', id: 'compare-table' },
      h('caption', { class: 'visually-hidden' }, `The ${STAT_WORDS[s]} of each output: baseline, this run and their differences`),
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col' }, 'Output (unit)'),
        ['baseline', 'this run', 'Δ', 'Δ %', 'ratio', 'Δ/SE'].map((t) => h('th', { scope: 'col', class: 'num' }, t)))),
      rows.map(([group, title, outs]) => h('tbody', { 'data-group': group },
        h('tr', { class: 'group' }, h('th', { scope: 'rowgroup', colspan: 7 }, h('span', {}, title))),
        outs.map((o) => {
          const c = comparison.outputs[o.key][s];
          if (!c) {
            return h('tr', { 'data-key': o.key }, outputHeader(o), h('td', { class: 'num', colspan: 6 }, `no ${STAT_WORDS[s]} in one of the runs`));
          }
          const sig = c.z !== null && c.z !== undefined && Math.abs(c.z) > SIGNIFICANT;
          const cell = (field, text) => h('td', { class: 'num', 'data-key': o.key, 'data-cmp': field }, text);
          return h('tr', { 'data-key': o.key, class: sig ? 'significant' : null },
            outputHeader(o),
            cell('baseline', compact(c.baseline)),
            cell('current', compact(c.current)),
            cell('difference', signedCompact(c.difference)),
            cell('percent', percentText(c.percent)),
            cell('ratio', c.ratio === null || c.ratio === undefined ? '—' : precision(c.ratio, 4)),
            h('td', { class: `num${sig ? ' sig' : ''}`, 'data-key': o.key, 'data-cmp': 'z', title: c.se === null ? 'no standard error for this statistic' : `SE of Δ = ${compact(c.se)}` },
              c.z === null || c.z === undefined ? '—' : [sig ? h('span', { class: 'sig-mark', 'aria-label': 'unlikely to be sampling noise' }, '● ') : null, (c.z >= 0 ? '+' : '−') + Math.abs(c.z).toFixed(1)]));
        }))));
    replace(wrap, table);
    labelCells(table);
    applyColumns(table);
    const only = [...comparison.only_baseline.map((k) => `${k} (baseline only)`), ...comparison.only_current.map((k) => `${k} (this run only)`)];
    if (only.length) wrap.append(h('p', { class: 'help' }, `Not compared (outputs of one method only): ${only.join(', ')}.`));
  }

  function render() {
    const state = lastState;
    section.hidden = !baseline;
    dropBtn.hidden = !baseline;
    const isBase = Boolean(baseline && state && state.summary === baseline.run);
    pinBtn.textContent = isBase ? 'This run is the baseline' : baseline ? 'Keep this run as the baseline instead' : 'Keep as baseline';
    if (!baseline) return;
    about.textContent = describe(baseline);
    crn.hidden = true;
    comparison = null;
    if (!state || !state.summary || state.running || !state.complete) {
      replace(changedBox);
      replace(wrap, h('p', { class: 'help' }, state && state.running ? 'Running: the comparison follows when the run is done.' : 'Run to compare this design with the baseline.'));
      return;
    }
    if (state.summary === baseline.run) {
      replace(changedBox);
      replace(wrap, h('p', { class: 'help', id: 'compare-is-baseline' }, 'The results shown are the baseline. Change an input and Run: the next run is shown beside it.'));
      return;
    }
    try {
      comparison = bindings.compareRuns(baseline.run, state.summary);
    } catch (e) {
      replace(wrap, h('p', { class: 'field-error' }, `The runs cannot be compared: ${messageOf(e)}`));
      return;
    }
    renderChanged(comparison.changed);
    if (comparison.common_random_numbers) {
      crn.hidden = false;
      crn.textContent = `Both runs take the same random numbers (seed ${state.cfg.seed}, the same sampling, no redraws): sample i of one is sample i of the other with the inputs changed (common random numbers), so the true standard error of Δ is smaller than √(SE_b² + SE²) and Δ/SE understates how clear a difference is. A ● difference is real all the more; to compare with independent samples, give this run another seed.`;
    }
    renderTable(state);
  }

  /** The baseline drawn dashed on the plots of what is shown. */
  function overlay() {
    runView.setBaseline(baseline ? { hists: baseline.hists, psd: baseline.psd } : null);
    const note = document.getElementById('hist-baseline-note');
    const text = !baseline ? '' : baseline.hists
      ? `Dashed: the baseline's histogram (N = ${int(baseline.run.config.samples)}${lastState && lastState.cfg && lastState.cfg.samples !== baseline.run.config.samples ? '; a different N: compare the shapes, not the heights' : ''}). PSDs: the baseline's mean vehicle dashed.`
      : 'The baseline was read from a file: it has no histograms (they need the samples); its mean vehicle\'s PSD is dashed.';
    if (note) note.textContent = text;
    else if (text) byId('hist-note').after(h('p', { id: 'hist-baseline-note', class: 'help' }, text));
  }

  async function psdOf(b) {
    if (b.psd) return;
    try {
      const cfg = b.run.config;
      const psd = await pool.call('psdBand', cfg, PSD_POINTS, Math.min(PSD_SAMPLES, cfg.samples));
      if (baseline === b) {
        b.psd = psd;
        overlay();
      }
    } catch (_) {
      // No dashed PSD for it; the comparison table does not need it.
    }
  }

  /** Pin `run` (a RunOutput) as the baseline, with its histograms and PSDs when known. */
  function setBaseline(run, { hists = null, psd = null, from }) {
    baseline = { run, hists, psd, from };
    pinBtn.disabled = Boolean(lastState && lastState.summary === run);
    render();
    overlay();
    psdOf(baseline);
    onChange(baseline);
  }

  function pin() {
    const s = runView.shown;
    if (!s || !s.complete || !s.summary) return;
    const time = new Date().toLocaleTimeString([], { hour: '2-digit', minute: '2-digit' });
    setBaseline(s.summary, { hists: runView.histograms(), psd: runView.psd, from: s.restored ? 'results read from a file' : `the run kept at ${time}` });
    notice('info', 'Kept as the baseline: change an input and Run, the next run is shown beside it.');
  }

  function drop() {
    baseline = null;
    comparison = null;
    render();
    overlay();
    onChange(null);
  }

  pinBtn.addEventListener('click', pin);
  dropBtn.addEventListener('click', drop);
  for (const r of document.querySelectorAll('input[name="compare-stat"]')) r.addEventListener('change', () => { if (comparison && lastState) renderTable(lastState); });

  return {
    /** What the results show changed (the run view's onShown). */
    update(state) {
      lastState = state;
      pinBtn.disabled = !(state && state.complete && state.summary) || Boolean(baseline && state.summary === baseline.run);
      render();
      overlay();
    },
    setBaseline,
    drop,
    /** The baseline {run, hists, psd, from}, or null. */
    get baseline() { return baseline; },
    /** The last comparison of the run shown with the baseline (compareRuns), or null. */
    get comparison() { return comparison; },
  };
}
