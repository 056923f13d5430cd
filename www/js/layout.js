// The Calculator's layout (issue 29): the inputs in four groups and the
// results in six, each group a tab panel (tabs.js), so that no view is longer
// than a few screens; wide screens (≥ 1100 px) show the inputs and the
// results side by side, narrower ones one of the two ("Inputs" / "Results",
// one tap apart; Run shows the results). The model diagram is one element:
// in the vehicle inputs it leads to their rows, in the Modes view it names
// the coordinates of the mode shapes; it moves to the view shown.
// Hidden groups stay in the DOM (the exports, the report and window.halfcar
// read them); print shows them all (style.css).

import { byId } from './dom.js';
import { createTabs } from './tabs.js';

const INPUT_TABS = ['it-vehicle', 'it-road', 'it-sim', 'it-io'];
export const RESULT_TABS = ['rt-stats', 'rt-dist', 'rt-comfort', 'rt-psd', 'rt-conv', 'rt-fosm', 'rt-compare'];
/**
 * The histograms shown together (a screen's worth each): [id, words, output keys]; an output of none of
 * them (a new one of the core) joins the group of its core group's title.
 */
const HIST_GROUPS = [
  ['frequency', 'natural frequencies', null],
  ['damping', 'modal damping ratios', null],
  ['motion', 'body and wheel motion', ['body', 'pitch', 'front_wheel', 'rear_wheel']],
  ['suspension', 'suspension deflections and tyres', ['front_suspension', 'rear_suspension', 'front_tyre', 'rear_tyre', 'front_tyre_load', 'rear_tyre_load']],
  ['accel', 'accelerations and comfort', ['body_accel', 'pitch_accel', 'seat_accel', 'seat_accel_wk', 'pitch_accel_we', 'ride_av_sq']],
];
/** Below this width the Calculator shows one pane at a time (the same number as style.css's media query). */
const WIDE = '(min-width: 1100px)';

/**
 * @param o.views     the page's view tabs (createTabs of the header's tabs)
 * @param o.bindings  the wasm bindings (outputInfo: the outputs' groups)
 * @returns {{showResults(o?): void, showInputs(): void, reveal(el: Element): boolean, inputs, results}}
 */
export function createLayout({ views, bindings }) {
  const inputs = createTabs(INPUT_TABS);
  const results = createTabs(RESULT_TABS);
  const layout = byId('calc-layout');
  const form = byId('config-form');
  const outputs = byId('outputs');
  const paneButtons = { inputs: byId('pane-inputs'), results: byId('pane-results') };
  const wide = typeof matchMedia === 'function' ? matchMedia(WIDE) : { matches: true, addEventListener() {} };

  /** One column: only `which` of the two panes is shown (the other is inert until it is chosen). */
  function setPane(which) {
    layout.dataset.pane = which;
    for (const [name, b] of Object.entries(paneButtons)) b.setAttribute('aria-pressed', String(name === which));
    syncInert();
  }
  function syncInert() {
    const one = !wide.matches;
    form.inert = one && layout.dataset.pane !== 'inputs';
    outputs.inert = one && layout.dataset.pane !== 'results';
  }
  wide.addEventListener('change', syncInert);

  /** Scroll so that `el`'s top is at the top of the window if it is not in view (no jump when it is). */
  function bringTop(el) {
    const top = el.getBoundingClientRect().top;
    if (top < 0 || top > innerHeight * 0.5) window.scrollTo({ top: Math.max(0, scrollY + top - 4), behavior: 'instant' });
  }

  /** The results in view: their pane on one column, their head in the window. */
  function showResults({ tab } = {}) {
    if (tab) results.select(tab);
    if (!wide.matches) {
      setPane('results');
      bringTop(byId('view-calc'));
    } else {
      bringTop(byId('results'));
    }
  }
  function showInputs({ tab } = {}) {
    if (tab) inputs.select(tab);
    setPane('inputs');
    if (!wide.matches) bringTop(byId('view-calc'));
  }
  paneButtons.inputs.addEventListener('click', () => showInputs());
  paneButtons.results.addEventListener('click', () => showResults());

  // The inputs' links to the results they feed ("see Comfort", "PSDs", …).
  for (const b of form.querySelectorAll('button.goto-results')) {
    b.addEventListener('click', () => {
      showResults({ tab: b.dataset.results });
      byId(b.dataset.results).focus({ preventScroll: true });
    });
  }

  /**
   * Make `el` (anything in the Calculator) shown: the group and the pane it is in. Not another view's
   * element (a hidden view stays hidden). Returns whether `el` is in the Calculator.
   */
  function reveal(el) {
    if (el && el.closest && el.closest('#view-modes') && !byId('view-modes').hidden) {
      const part = el.closest('.subview');
      if (part) modes.select(part.getAttribute('aria-labelledby'));
      return true;
    }
    if (!el || !el.closest || !el.closest('#view-calc') || byId('view-calc').hidden) return false;
    const group = el.closest('.subview');
    if (group) {
      const tab = group.getAttribute('aria-labelledby');
      if (INPUT_TABS.includes(tab)) inputs.select(tab);
      else if (RESULT_TABS.includes(tab)) results.select(tab);
    }
    if (form.contains(el)) setPane('inputs');
    else if (outputs.contains(el)) setPane('results');
    // A row of the responses the "Responses as" choice hides (a threshold of an r.m.s. output): both shown.
    const rows = el.closest('[data-rows]');
    const body = el.closest('tbody[data-group]');
    if (rows && body && rows.dataset.rows !== 'both' && ['rms', 'mean_square'].includes(body.dataset.group)) {
      const both = document.querySelector('input[name="summary-rows"][value="both"]');
      both.checked = true;
      both.dispatchEvent(new Event('change', { bubbles: true }));
    }
    return true;
  }

  // Each view opens where it was left (a view not seen yet: at its top), not at the scroll position
  // of the view before, which in a shorter view could be below its end (the Modes view's animation out of sight).
  const scrolled = new Map();
  let view = views.selected;
  window.addEventListener('scroll', () => scrolled.set(view, scrollY), { passive: true });
  // The diagram goes with the view shown: the vehicle inputs, or the Modes view.
  const diagram = byId('model-diagram');
  const home = byId('diagram-home');
  const away = byId('diagram-away');
  document.addEventListener('tabchange', (ev) => {
    if (ev.target.closest('.site-header') === null) return;
    view = ev.detail.tab;
    if (ev.detail.panel === 'view-modes') away.append(diagram);
    else if (ev.detail.panel === 'view-calc') home.append(diagram);
    window.scrollTo({ top: scrolled.get(view) || 0, behavior: 'instant' });
  });
  // In the Modes view a symbol still leads to its input row: the Calculator's vehicle inputs are shown first
  // (capture: before diagram.js's own click and Enter focus the row's field).
  const toRow = (ev) => {
    if (!away.contains(diagram) || !ev.target.closest('.dg-sym')) return;
    if (ev.type === 'keydown' && ev.key !== 'Enter' && ev.key !== ' ') return;
    views.select('tab-calc');
    showInputs({ tab: 'it-vehicle' });
  };
  diagram.addEventListener('click', toRow, true);
  diagram.addEventListener('keydown', toRow, true);

  const modes = createTabs(['mt-motion', 'mt-tables']);
  wireSummaryRows();
  wireHistogramGroups(bindings);
  // The reading notes above the statistics: open where there is room, one tap away on a phone; printed open.
  const reading = byId('stats-reading');
  const narrow = matchMedia('(max-width: 700px)');
  reading.open = !narrow.matches;
  narrow.addEventListener('change', () => { reading.open = !narrow.matches; });
  window.addEventListener('beforeprint', () => { reading.open = true; });
  setPane(layout.dataset.pane || 'inputs');
  return { showResults, showInputs, reveal, inputs, results, modes };
}

/** "Responses as: mean square | r.m.s. | both": the summary's and the comparison's rows of the responses. */
function wireSummaryRows() {
  const wraps = [byId('summary-wrap'), byId('compare-wrap')];
  const set = (v) => { for (const w of wraps) w.dataset.rows = v; };
  const boxes = document.querySelectorAll('input[name="summary-rows"]');
  for (const b of boxes) b.addEventListener('change', () => { if (b.checked) set(b.value); });
  set([...boxes].find((b) => b.checked).value);
}

/** The Distributions' "Show" menu: one group of histograms at a time (print shows them all). */
function wireHistogramGroups(bindings) {
  const grid = byId('histograms');
  const menu = byId('hist-group');
  const groupOf = new Map(); // output key -> [id, words]
  for (const method of ['modal', 'exact']) {
    for (const o of bindings.outputInfo(method)) {
      if (groupOf.has(o.key)) continue;
      const g = HIST_GROUPS.find(([id, , keys]) => (keys ? keys.includes(o.key) : id === o.group));
      groupOf.set(o.key, g ? [g[0], g[1]] : [`core-${o.group}`, o.group_title || String(o.group).replace(/_/g, ' ')]);
    }
  }
  const apply = () => {
    for (const card of grid.querySelectorAll('.plot-card')) card.classList.toggle('hist-off', menu.value !== 'all' && card.dataset.group !== menu.value);
  };
  const sync = () => {
    const present = new Map();
    for (const card of grid.querySelectorAll('.plot-card')) {
      const [id, words] = groupOf.get(card.dataset.key) || ['other', 'other outputs'];
      card.dataset.group = id;
      if (!present.has(id)) present.set(id, words);
    }
    const keep = menu.value;
    const options = [...present].map(([id, words]) => [id, `${words} (${grid.querySelectorAll(`.plot-card[data-group="${id}"]`).length})`]);
    options.push(['all', `all ${grid.querySelectorAll('.plot-card').length} outputs`]);
    menu.replaceChildren(...options.map(([id, words]) => new Option(words, id)));
    menu.value = options.some(([id]) => id === keep) ? keep : options[0][0];
    apply();
  };
  new MutationObserver(sync).observe(grid, { childList: true });
  menu.addEventListener('change', apply);
  sync(); // the cards made before this (the run view's first, empty grid)
}
