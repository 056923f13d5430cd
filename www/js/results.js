// Result tables: the per-output summary of a run, the mean vehicle's modes,
// mean squares and the matrices of eq. (8). Every number is the core's, only
// formatted here.

import { h, replace, symbol, rich, setText, labelCells } from './dom.js';
import { sig, int, compact } from './format.js';

const TWO_PI = 2 * Math.PI; // rad/s -> Hz, a unit conversion for display

export const GROUPS = [
  ['frequency', 'Natural frequencies (undamped)'],
  ['damping', 'Modal damping ratios (eq. 14)'],
  ['mean_square', 'Mean-square responses over the band'],
  ['rms', 'The same as r.m.s. (root mean square), in the responses’ own units'],
  ['damped_mode', 'Exact damped modes (method = exact)'],
];

/** An output's statistics in a summary: an r.m.s. (`of` a mean square) from `summary.rms`, the rest from `outputs`. */
export function statsOf(summary, o) {
  return o.of ? summary.rms && summary.rms[o.of] : summary.outputs[o.key];
}

/**
 * The groups of `outputs` in table order: the known groups first, then any
 * other group the core lists (its own title, or its name), so that an output
 * the core adds (a root mean square beside each mean square) gets its row
 * without a change here. Within a group the rows keep the core's order.
 * @returns [[group, title, outputs]]
 */
export function groupedOutputs(outputs) {
  const known = new Map(GROUPS);
  const order = [...GROUPS.map(([g]) => g)];
  for (const o of outputs) if (!order.includes(o.group)) order.push(o.group);
  return order
    .map((g) => [g, known.get(g) || (outputs.find((o) => o.group === g) || {}).group_title || String(g).replace(/_/g, ' '), outputs.filter((o) => o.group === g)])
    .filter(([, , rows]) => rows.length);
}

/** The statistics of the summary table: [stat, header, column group (for the column toggles), tooltip]. */
export const COLUMNS = [
  ['mean', 'mean', null, 'mean over the samples'],
  ['std', 'std', null, 'standard deviation (N − 1 divisor)'],
  ['cov', 'CoV', 'cov', 'coefficient of variation std/|mean|'],
  ['p05', '5 %', 'quantiles', '5 % quantile: 5 % of the vehicles lie below'],
  ['p50', '50 %', 'quantiles', 'median'],
  ['p95', '95 %', 'quantiles', '95 % quantile: 95 % of the vehicles lie below'],
  ['se_mean', 'SE', 'se_mean', 'SE of mean: the standard error of the mean, its Monte-Carlo error'],
];

/** The row header of an output: its name (with subscripts) and, small under it, its code name and unit. */
export function outputHeader(o) {
  // The "?" beside the name (not on a line of its own under the unit: the table stays compact).
  return h('th', { scope: 'row' }, h('span', { class: 'out-label' }, rich(shortLabel(o))),
    explainLink({ 'data-explain-key': o.key }, o.key),
    h('span', { class: 'out-key' }, h('code', {}, o.key), o.unit && o.unit !== '–' ? ` · ${o.unit}` : ' · no unit'));
}

/**
 * A "how is this computed?" button that opens its step of the Explain tab
 * (explain.js listens for clicks on data-explain-step / data-explain-key).
 * Its "?" is drawn by CSS, so the header's text stays the output's. In a
 * table only one of them is a Tab stop (explain.js: the arrow keys move
 * between them), so that a table of 40 outputs adds one stop, not 40.
 */
export function explainLink(attrs, what) {
  return h('button', { type: 'button', class: 'explain-link', tabindex: '-1', ...attrs, 'aria-label': `How is ${what} computed? (Explain tab)`, title: 'How is this computed? (arrow keys: the other rows)' });
}

/** A table body per group of `outputs`, each row from `row(o)` (its cells after the header). */
export function groupBodies(outputs, columns, row) {
  return groupedOutputs(outputs).map(([group, title, rows]) => h('tbody', { 'data-group': group },
    h('tr', { class: 'group' }, h('th', { scope: 'rowgroup', colspan: columns + 1 }, h('span', {}, title))),
    rows.map((o) => h('tr', { 'data-key': o.key }, outputHeader(o), row(o)))));
}

/**
 * The summary table: built for a set of outputs, updated in place, and kept
 * for the next run with the same outputs (reset to '—'; rebuilding it and the
 * FOSM table took about 5 ms of a 10 000-sample run's ~65 ms on the page).
 * Numbers in the compact format (four significant digits; the full value in
 * the cell's tooltip). Cells carry data-key (output) and data-stat
 * (statistic) for the tests, data-col for the column toggles.
 */
export function createSummaryTable(container, outputs) {
  const cells = new Map();
  /** The exceedance cells: output key -> td of P(> threshold) [95 % interval]. */
  const exceed = new Map();
  const table = h('table', { class: 'summary stack-narrow', id: 'summary-table' },
    h('caption', { class: 'visually-hidden' }, 'Statistics of each output over the samples (quantiles over the kept samples)'),
    h('thead', {}, h('tr', {},
      h('th', { scope: 'col' }, 'Output (unit)'),
      COLUMNS.map(([stat, label, col, title]) => h('th', { scope: 'col', class: 'num', 'data-col': col, 'data-stat': stat, title }, label)),
      h('th', { scope: 'col', 'data-col': 'limits', title: 'a limit: the run reports the probability that the output exceeds it (a config input; Run to update)' }, 'threshold'),
      h('th', { scope: 'col', class: 'num', 'data-col': 'limits', title: 'P(output > threshold) over every sample, with its Wilson 95 % interval' }, 'P(> threshold) [95 %]'))),
    groupBodies(outputs, COLUMNS.length + 2, (o) => [
      ...COLUMNS.map(([stat, , col]) => {
        const td = h('td', { class: 'num', 'data-key': o.key, 'data-stat': stat, 'data-col': col }, '—');
        cells.set(`${o.key}/${stat}`, td);
        return td;
      }),
      h('td', { class: 'limit', 'data-col': 'limits' },
        h('input', { id: `limit-${o.key}`, class: 'limit-input', type: 'text', inputmode: 'decimal', size: 8, 'data-key': o.key,
          'data-field': `limits.${o.key}`, 'aria-label': `threshold of ${o.key}${o.unit && o.unit !== '–' ? `, ${o.unit}` : ''}`, 'aria-describedby': `limit-${o.key}-err` }),
        h('span', { id: `limit-${o.key}-err`, class: 'field-error', hidden: true })),
      (() => {
        const td = h('td', { class: 'num', 'data-exceedance': o.key, 'data-col': 'limits' }, '');
        exceed.set(o.key, td);
        return td;
      })(),
    ]));
  replace(container, table);
  labelCells(table); // the stacked layout of a narrow screen
  applyColumns(table);
  // The form (state.js) fills the threshold fields it holds.
  document.dispatchEvent(new CustomEvent('halfcar:limit-inputs'));
  return {
    table,
    /** Back to '—' everywhere, for a new run. */
    reset() {
      for (const td of cells.values()) {
        td.textContent = '—';
        td.removeAttribute('title');
      }
      for (const td of exceed.values()) {
        td.textContent = '';
        td.removeAttribute('title');
      }
    },
    update(summary) {
      const ex = summary.exceedance || {};
      for (const [key, td] of exceed) {
        const e = ex[key];
        const interval = e && e.ci95 ? ` [${compact(e.ci95[0])}, ${compact(e.ci95[1])}]` : '';
        setText(td, e ? `${compact(e.probability)}${interval}` : '');
        const why = e && e.ci95 ? `Wilson 95 % interval [${sig(e.ci95[0], 9)}, ${sig(e.ci95[1], 9)}]`
          : 'no interval: the samples of an LHS or Sobol\' design are not independent draws';
        const full = e ? `${int(e.count)} of ${int(summary.samples)} samples above ${sig(e.threshold, 9)}: P = ${sig(e.probability, 9)}, ${why}` : '';
        if (td.title !== full) td.title = full;
      }
      for (const o of outputs) {
        const stats = statsOf(summary, o);
        if (!stats) continue;
        for (const [stat] of COLUMNS) {
          const td = cells.get(`${o.key}/${stat}`);
          if (!td) continue;
          // Only what changed: an unchanged cell is not laid out again.
          const na = stats[stat] === null && stat.startsWith('se_');
          setText(td, na ? 'n/a' : compact(stats[stat]));
          const full = na ? seMissing(summary) : sig(stats[stat], 9);
          if (td.title !== full) td.title = full;
        }
      }
    },
  };
}

/** Why a standard error is null (n/a), for its tooltip: a design's samples are not independent, or too few samples. */
export function seMissing(summary) {
  const scheme = summary.config && summary.config.sampling;
  if (scheme === 'lhs' || scheme === 'sobol') {
    return `n/a: a ${scheme === 'lhs' ? 'Latin hypercube' : 'Sobol′'} design's samples are not independent, so the standard error of independent samples does not apply (repeat the run with other seeds to measure its error)`;
  }
  return 'n/a: a standard error needs at least 2 samples (of the std, 4) and an output that varies';
}

/** The run's warnings (the core's `warnings`) as list items, or none. */
export function renderWarnings(list, summary) {
  const w = (summary && summary.warnings) || [];
  const st = summary && summary.stopped;
  replace(list,
    st ? h('li', { class: 'stopped' }, `Stopped at sample ${int(st.sample)}: ${st.reason}. The results are those of the ${int(summary.samples)} samples before it.`) : null,
    w.map((t) => h('li', {}, `Note: ${t}.`)));
  list.hidden = w.length === 0 && !st;
}

// ---- column toggles and the scroll hint ------------------------------------------------------------

// The threshold columns start hidden (their toggle is off until the config has limits).
const hidden = new Set(['limits']);

/** The optional columns hidden by the toggles, on `table` (the summary and the comparison tables). */
export function applyColumns(table) {
  for (const col of ['cov', 'quantiles', 'se_mean', 'limits']) table.classList.toggle(`hide-${col}`, hidden.has(col));
}

/**
 * The column toggles (checkboxes with data-col) of `group`: they show and
 * hide the optional columns of the tables `tables()` returns.
 */
export function wireColumnToggles(group, tables) {
  for (const box of group.querySelectorAll('input[data-col]')) {
    if (box.checked) hidden.delete(box.dataset.col);
    else hidden.add(box.dataset.col);
    box.addEventListener('change', () => {
      if (box.checked) hidden.delete(box.dataset.col);
      else hidden.add(box.dataset.col);
      for (const t of tables()) if (t) applyColumns(t);
    });
  }
  for (const t of tables()) if (t) applyColumns(t);
}

/**
 * Show `hint` while the content of the scroll box `box` is wider than the
 * box (the table scrolls sideways), on a phone or with a narrow window.
 */
export function watchOverflow(box, hint) {
  const check = () => { hint.hidden = !(box.scrollWidth > box.clientWidth + 1); };
  if (typeof ResizeObserver !== 'undefined') {
    const ro = new ResizeObserver(check);
    ro.observe(box);
    new MutationObserver(() => {
      for (const c of box.children) ro.observe(c);
      check();
    }).observe(box, { childList: true });
  }
  check();
  return check;
}

/** The label without what its group heading already says. */
export function shortLabel(o) {
  return o.label.replace(/^(mean square of |natural frequency |modal damping ratio |r\.m\.s\. of )/, '');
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
        h('th', { scope: 'row' }, String(j + 1), explainLink({ 'data-explain-step': 'explain-step-modes' }, `mode ${j + 1}`)),
        [w, mv.frequency_hz[j], mv.zeta[j], d.omega_n_rad_s, d.omega_d_rad_s, d.zeta].map((v) => h('td', { class: 'num' }, sig(v, 5))));
    })));
  const ms = h('table', { class: 'summary compact' },
    h('caption', {}, `Mean squares of the mean vehicle over ${sig(mv.band_rad_s[0], 5)}–${sig(mv.band_rad_s[1], 5)} rad/s`),
    h('thead', {}, h('tr', {}, ['response', 'unit', 'modal', 'exact'].map((t) => h('th', { scope: 'col' }, t)))),
    h('tbody', {}, responses.map((r) => h('tr', {},
      h('th', { scope: 'row' }, rich(r.label), explainLink({ 'data-explain-step': 'explain-step-mean-squares' }, r.key)),
      h('td', { class: 'unit' }, r.unit),
      h('td', { class: 'num' }, sig(mv.mean_square_modal[r.key], 5)),
      h('td', { class: 'num' }, sig(mv.mean_square_exact[r.key], 5))))));
  const checks = h('p', { class: 'help' },
    `Eigen residual ${sig(mv.eigen_residual, 2)}, mass-orthonormality error ${sig(mv.orthonormality_error, 2)}. `
    + closeModes(mv.modal_coupling));
  // Each in its own scroll box: the modal table is wider than the results column on a laptop.
  replace(container, h('div', { class: 'two-tables' }, h('div', { class: 'table-scroll' }, modes), h('div', { class: 'table-scroll' }, ms)), checks);
}

// ---- ride comfort ---------------------------------------------------------------------------

/** Output keys of the frequency-weighted results (ISO 2631-1 Wk, We and a_v), mean squares and r.m.s. */
export const WEIGHTED = ['seat_accel_wk', 'pitch_accel_we', 'ride_av_sq', 'seat_accel_wk_rms', 'pitch_accel_we_rms', 'ride_av'];

/** The sentence near the weighted rows: they are integrated over the run's band, which it states. */
export function rideNote(cfg) {
  const hz = (rad) => Number((rad / TWO_PI).toPrecision(6));
  const [lo, hi] = cfg.band_rad_s;
  const x = cfg.seat ? cfg.seat.x : 0;
  return `Seat and comfort rows: the seat is ${x === 0 ? 'at the CG' : `${Math.abs(x)} m ${x > 0 ? 'ahead of' : 'behind'} the CG`}; `
    + `Wk (vertical) and We (pitch) are the ISO 2631-1 frequency weightings, and the weighted values and a_v are integrated over this run's band, ${hz(lo)}–${hz(hi)} Hz `
    + '(ISO 2631-1 evaluates comfort over 0.5–80 Hz, the default band). '
    + 'a_v = √(a_wz² + (0.40 m/rad · a_wθ)²): the seat\'s Wk-weighted vertical r.m.s. and the We-weighted pitch r.m.s. with the comfort factor 0.40 m/rad.';
}

/** A band's a_v range as the standard writes it: "< 0.315", "0.315–0.63", "> 2" (m/s²). */
function bandRange(b) {
  if (b.hi === null || b.hi === undefined) return `> ${b.lo}`;
  if (!b.lo) return `< ${b.hi}`;
  return `${b.lo}–${b.hi}`;
}

/** A share (0…1) as a per cent for display: "42 %", "0.3 %", "0 %". */
export function shareText(share) {
  if (share === null || share === undefined) return '—';
  const p = share * 100; // a fraction shown in per cent
  if (p === 0) return '0 %';
  if (p === 100) return '100 %';
  return `${p >= 10 ? p.toFixed(0) : p >= 1 ? p.toFixed(1) : p < 0.1 ? '< 0.1' : p.toFixed(1)} %`;
}

/**
 * The comfort verdict of a summary (its `comfort.ride_av`: the bands with
 * their shares and the verdict sentence, both the core's) as a table of
 * horizontal bars, into `container`; the sentence into `verdictEl`.
 * Returns whether there was one to show.
 */
export function renderComfort(container, verdictEl, comfort) {
  const c = comfort && comfort.ride_av;
  if (!c || !Array.isArray(c.bands)) {
    replace(container);
    verdictEl.textContent = '';
    return false;
  }
  verdictEl.textContent = c.verdict || '';
  const table = h('table', { class: 'summary comfort-table', id: 'comfort-table' },
    h('caption', { class: 'visually-hidden' }, 'Share of the vehicles in each comfort band of ISO 2631-1 Annex C'),
    h('thead', {}, h('tr', {},
      h('th', { scope: 'col' }, 'reaction (ISO 2631-1 Annex C)'),
      h('th', { scope: 'col', class: 'num' }, 'a', h('sub', {}, 'v'), ' (m/s²)'),
      h('th', { scope: 'col' }, 'share of the vehicles'))),
    h('tbody', {}, c.bands.map((b, i) => h('tr', { 'data-band': String(i) },
      h('th', { scope: 'row' }, b.reaction),
      h('td', { class: 'num' }, bandRange(b)),
      h('td', { class: 'share' }, h('div', { class: 'share-wrap' },
        h('span', { class: 'share-bar', 'aria-hidden': 'true' }, h('span', { class: `share-fill band-${i}`, style: `width: ${Math.max(0, Math.min(1, b.share)) * 100}%` })),
        h('span', { class: 'share-text', 'data-share': String(b.share) }, shareText(b.share))))))));
  replace(container, table);
  return true;
}
