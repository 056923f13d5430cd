// Result tables: the per-output summary of a run, the mean vehicle's modes,
// mean squares and the matrices of eq. (8). Every number is the core's, only
// formatted here.

import { h, replace, symbol, rich, setText } from './dom.js';
import { sig, int } from './format.js';

export const GROUPS = [
  ['frequency', 'Natural frequencies (undamped)'],
  ['damping', 'Modal damping ratios (eq. 14)'],
  ['mean_square', 'Mean-square responses over the band'],
  ['damped_mode', 'Exact damped modes (method = exact)'],
];

const COLUMNS = [
  ['mean', 'mean'],
  ['std', 'std'],
  ['cov', 'CoV'],
  ['p05', '5 %'],
  ['p50', '50 %'],
  ['p95', '95 %'],
  ['se_mean', 'SE of mean'],
];

/**
 * The summary table: built for a set of outputs, updated in place, and kept
 * for the next run with the same outputs (reset to '—'; rebuilding it and the
 * FOSM table took about 5 ms of a 10 000-sample run's ~65 ms on the page).
 * Cells carry data-key (output) and data-stat (statistic) for the tests.
 */
export function createSummaryTable(container, outputs) {
  const cells = new Map();
  const table = h('table', { class: 'summary', id: 'summary-table' },
    h('caption', {}, 'Statistics of each output over the samples (quantiles over the kept samples)'),
    h('thead', {}, h('tr', {},
      h('th', { scope: 'col' }, 'Output (unit)'),
      COLUMNS.map(([, label]) => h('th', { scope: 'col', class: 'num' }, label)))));
  for (const [group, title] of GROUPS) {
    const rows = outputs.filter((o) => o.group === group);
    if (!rows.length) continue;
    const tb = h('tbody', { 'data-group': group }, h('tr', { class: 'group' }, h('th', { scope: 'rowgroup', colspan: COLUMNS.length + 1 }, title)));
    for (const o of rows) {
      const tds = COLUMNS.map(([stat]) => {
        const td = h('td', { class: 'num', 'data-key': o.key, 'data-stat': stat }, '—');
        cells.set(`${o.key}/${stat}`, td);
        return td;
      });
      tb.append(h('tr', { 'data-key': o.key },
        h('th', { scope: 'row' }, h('span', { class: 'out-label' }, rich(shortLabel(o))),
          h('span', { class: 'out-key' }, h('code', {}, o.key), o.unit && o.unit !== '–' ? ` · ${o.unit}` : ' · no unit')),
        tds));
    }
    table.append(tb);
  }
  replace(container, table);
  return {
    /** Back to '—' everywhere, for a new run. */
    reset() {
      for (const td of cells.values()) td.textContent = '—';
    },
    update(summary) {
      for (const [key, stats] of Object.entries(summary.outputs)) {
        for (const [stat] of COLUMNS) {
          const td = cells.get(`${key}/${stat}`);
          if (td) setText(td, sig(stats[stat], 5));
        }
      }
    },
  };
}

/** The label without what its group heading already says. */
export function shortLabel(o) {
  return o.label.replace(/^(mean square of |natural frequency |modal damping ratio )/, '');
}

/** The line under the table: samples, kept samples, redraws, fallbacks, coupled close modes. */
export function runNotes(summary, keepCap) {
  const parts = [`${int(summary.samples)} samples, seed ${summary.seed}`];
  if (summary.quantile_samples < summary.samples) {
    parts.push(`quantiles and histograms over the first ${int(summary.quantile_samples)} (keep cap ${int(keepCap)})`);
  }
  const redrawn = Object.entries(summary.redraws).filter(([, n]) => n > 0);
  parts.push(redrawn.length
    ? `normal draws ≤ 0 redrawn: ${redrawn.map(([k, n]) => `${k} ${int(n)}`).join(', ')}`
    : 'no normal draw needed redrawing (all > 0)');
  if (summary.quadrature_fallbacks > 0) parts.push(`${int(summary.quadrature_fallbacks)} samples used the quadrature fallback`);
  if (summary.modal_coupled > 0) {
    parts.push(`${int(summary.modal_coupled)} samples had natural frequencies so close that the modal method kept them coupled `
      + '(their ζ are the cluster\'s true damping ratios, ascending; see Validation)');
  }
  return `${parts.join(' · ')}.`;
}

function matrix(title, rows, labels) {
  return h('figure', { class: 'matrix' },
    h('figcaption', {}, title),
    h('table', { class: 'matrix-table' },
      h('thead', {}, h('tr', {}, h('th', {}, ''), labels.map((l) => h('th', { scope: 'col' }, symbol(l))))),
      h('tbody', {}, rows.map((r, i) => h('tr', {}, h('th', { scope: 'row' }, symbol(labels[i])), r.map((v) => h('td', { class: 'num' }, sig(v, 6))))))));
}

/** M, C, K of eq. (8). */
export function renderMatrices(container, mv) {
  const labels = ['x_s1', 'x_u1', 'x_s2', 'x_u2'];
  const m = mv.paper_matrices;
  replace(container,
    matrix('[M] (kg)', m.mass, labels),
    matrix('[C] (N s/m)', m.damping, labels),
    matrix('[K] (N/m)', m.stiffness, labels));
}

/** What the modal method does with the mean vehicle's closest modes. */
export function closeModes(c) {
  const eps = (g) => (g.epsilon === null ? '∞' : sig(g.epsilon, 3));
  const coupled = c.gaps.filter((g) => g.weight > 0);
  if (coupled.length) {
    return `Close modes: the modal method keeps ${coupled.map((g) => `modes ${g.modes[0]} and ${g.modes[1]} `
      + `(ε = ${eps(g)}, weight ${sig(g.weight, 3)})`).join(', ')} coupled; their ζ are the cluster's true damping ratios, ascending.`;
  }
  const top = c.gaps.reduce((a, g) => (g.epsilon > a.epsilon ? g : a));
  return `Largest neglected modal coupling ε = ${eps(top)} (modes ${top.modes[0]} and ${top.modes[1]}); `
    + `modes are kept coupled from ε = ${c.onset}.`;
}

/** Modal table and the mean squares by both methods. */
export function renderMeanTables(container, mv, responses) {
  const modes = h('table', { class: 'summary compact' },
    h('caption', {}, 'Modes of the mean vehicle'),
    h('thead', {}, h('tr', {},
      ['mode', 'ω (rad/s)', 'f (Hz)', 'ζ (eq. 14)', '|λ| exact (rad/s)', 'damped ω exact (rad/s)', 'ζ exact'].map((t) => h('th', { scope: 'col', class: 'num' }, t)))),
    h('tbody', {}, mv.omega_rad_s.map((w, j) => {
      const d = mv.damped_modes[j] || {};
      return h('tr', {},
        h('th', { scope: 'row' }, String(j + 1)),
        [w, mv.frequency_hz[j], mv.zeta[j], d.omega_n_rad_s, d.omega_d_rad_s, d.zeta].map((v) => h('td', { class: 'num' }, sig(v, 5))));
    })));
  const ms = h('table', { class: 'summary compact' },
    h('caption', {}, `Mean squares of the mean vehicle over ${sig(mv.band_rad_s[0], 5)}–${sig(mv.band_rad_s[1], 5)} rad/s`),
    h('thead', {}, h('tr', {}, ['response', 'unit', 'modal', 'exact'].map((t) => h('th', { scope: 'col' }, t)))),
    h('tbody', {}, responses.map((r) => h('tr', {},
      h('th', { scope: 'row' }, rich(r.label)),
      h('td', { class: 'unit' }, r.unit),
      h('td', { class: 'num' }, sig(mv.mean_square_modal[r.key], 5)),
      h('td', { class: 'num' }, sig(mv.mean_square_exact[r.key], 5))))));
  const checks = h('p', { class: 'help' },
    `Eigen residual ${sig(mv.eigen_residual, 2)}, mass-orthonormality error ${sig(mv.orthonormality_error, 2)}. `
    + closeModes(mv.modal_coupling));
  // Each in its own scroll box: the modal table is wider than the results column on a laptop.
  replace(container, h('div', { class: 'two-tables' }, h('div', { class: 'table-scroll' }, modes), h('div', { class: 'table-scroll' }, ms)), checks);
}
