// Perturbation (FOSM) beside the Monte Carlo, in the Calculator view: the
// core's first-order second-moment estimates of every output (fosm(config):
// instant, there from the start of a run) next to the Monte-Carlo mean and
// standard deviation, with the relative difference (FOSM − MC)/|MC| as a
// display ratio, flagged where it exceeds FLAG, so that a class sees where
// the linearisation at the mean holds and where it breaks.
//
// Its own table under the summary table (the summary is already as wide as
// the results column). Cells carry data-fosm-key / data-fosm-stat (mean,
// mean_second_order, std; data-mc-key / data-mc-stat for the Monte-Carlo
// cells), never data-key, which the summary table's cells use.

import { h, replace, rich, setText } from './dom.js';
import { sig } from './format.js';
import { groupedOutputs, shortLabel } from './results.js';

/** |FOSM − MC|/|MC| above which a cell is flagged (a presentation threshold). */
export const FLAG = 0.1;

function percent(r) {
  const a = Math.abs(r) * 100;
  const t = a >= 10 ? a.toFixed(0) : a >= 1 ? a.toFixed(1) : a.toFixed(2);
  return `${r >= 0 ? '+' : '−'}${t} %`;
}

/** The table's container, created once right after `after` (the summary table's wrapper). */
export function fosmContainer(after) {
  let el = document.getElementById('fosm-section');
  if (!el) {
    el = h('div', { id: 'fosm-section', class: 'fosm-section' });
    after.after(el);
  }
  return el;
}

/**
 * The FOSM table for `outputs` (outputInfo of the run's method), in `container`,
 * kept for the next run with the same outputs (`reset`).
 * @returns {{reset(), setFosm(fosm|null, error?), update(summary)}}
 */
export function createFosmTable(container, outputs) {
  const cells = []; // {key, stat, mcStat, value, diff, td}
  const mcCells = []; // {key, stat, td}
  const STATS = [['mean', 'mean'], ['mean_second_order', 'mean'], ['std', 'std']];
  const table = h('table', { class: 'summary fosm-table', id: 'fosm-table' },
    h('caption', {}, 'Perturbation: the output and its gradient at the mean vehicle (a few dozen model runs, no sampling) against the Monte-Carlo statistics of this run. ',
      `Δ = (FOSM − MC)/MC; ⚠ where |Δ| > ${FLAG * 100} %: there the linearisation at the mean breaks down (large CoV; outputs that depend strongly on the geometry l`, h('sub', {}, '1'), ', l', h('sub', {}, '2'), ').'),
    h('thead', {}, h('tr', {},
      h('th', { scope: 'col' }, 'Output (unit)'),
      h('th', { scope: 'col', class: 'num' }, 'MC mean'),
      h('th', { scope: 'col', class: 'num', title: 'first order: the output of the mean vehicle f(μ)' }, 'FOSM mean f(μ)'),
      h('th', { scope: 'col', class: 'num', title: 'f(μ) + ½ Σ ∂²f/∂x_i² σ_i²' }, 'with 2nd-order term'),
      h('th', { scope: 'col', class: 'num' }, 'MC std'),
      h('th', { scope: 'col', class: 'num', title: '√Σ (∂f/∂x_i · σ_i)², independent parameters' }, 'FOSM std'))));
  for (const [group, title, rows] of groupedOutputs(outputs)) {
    const tb = h('tbody', { 'data-group': group }, h('tr', { class: 'group' }, h('th', { scope: 'rowgroup', colspan: 6 }, title)));
    for (const o of rows) {
      const mc = (stat) => {
        const td = h('td', { class: 'num', 'data-mc-key': o.key, 'data-mc-stat': stat }, '—');
        mcCells.push({ key: o.key, stat, td });
        return td;
      };
      const fo = (stat, mcStat) => {
        const value = h('span', { class: 'fosm-value' }, '—');
        const diff = h('span', { class: 'fosm-diff' }, '');
        const td = h('td', { class: 'num fosm', 'data-fosm-key': o.key, 'data-fosm-stat': stat }, value, diff);
        cells.push({ key: o.key, stat, mcStat, value, diff, td });
        return td;
      };
      tb.append(h('tr', { 'data-fosm-row': o.key },
        h('th', { scope: 'row' }, h('span', { class: 'out-label' }, rich(shortLabel(o))),
          h('span', { class: 'out-key' }, h('code', {}, o.key), o.unit && o.unit !== '–' ? ` · ${o.unit}` : ' · no unit')),
        mc('mean'), fo(...STATS[0]), fo(...STATS[1]), mc('std'), fo(...STATS[2])));
    }
    table.append(tb);
  }
  const note = h('p', { class: 'help fosm-note' });
  replace(container, h('h3', {}, 'Perturbation (FOSM) beside the Monte Carlo'), h('div', { class: 'table-scroll' }, table), note);
  let fosm = null;
  let last = null;

  function render() {
    for (const m of mcCells) {
      const v = last && last.outputs[m.key] ? last.outputs[m.key][m.stat] : undefined;
      setText(m.td, v === undefined ? '—' : sig(v, 5));
    }
    let flagged = 0;
    for (const c of cells) {
      const fv = fosm && fosm[c.key] ? fosm[c.key][c.stat] : undefined;
      setText(c.value, fv === undefined ? '—' : sig(fv, 5));
      const mc = last && last.outputs[c.key] ? last.outputs[c.key][c.mcStat] : undefined;
      let flag = false;
      if (typeof fv === 'number' && typeof mc === 'number' && mc !== 0 && Number.isFinite(fv)) {
        const r = (fv - mc) / Math.abs(mc); // display ratio
        flag = Math.abs(r) > FLAG;
        setText(c.diff, `Δ ${percent(r)}${flag ? ' ⚠' : ''}`);
      } else {
        setText(c.diff, typeof fv === 'number' && mc === 0 && fv === 0 ? 'equal' : '');
      }
      if (flag) flagged += 1;
      c.td.classList.toggle('fosm-off', flag);
    }
    if (fosm && last) {
      note.textContent = flagged
        ? `${flagged} of ${cells.length} FOSM estimates differ from the Monte Carlo by more than ${FLAG * 100} % (⚠).`
        : `Every FOSM estimate is within ${FLAG * 100} % of the Monte Carlo.`;
    }
  }

  return {
    /** Empty again, for a new run: no estimates, no Monte-Carlo statistics. */
    reset() {
      fosm = null;
      last = null;
      note.textContent = '';
      render();
    },
    /** The core's fosm(config) result (or null with the core's message). */
    setFosm(value, error) {
      fosm = value;
      if (error) note.textContent = `FOSM: ${error}`;
      render();
    },
    /** The Monte-Carlo summary so far. */
    update(summary) {
      last = summary;
      render();
    },
  };
}
