// The "Sensitivity" view: which parameter matters?
//  - Sobol indices: SobolRunner batches on the worker pool (job kind 'sobol'),
//    merged by a SobolCollector on the main thread in any order, so the
//    result is the same for any number of workers; rendered as a heat-map of
//    the total indices (outputs × parameters), a bar chart per output (first
//    order and total, 95 % delta-method intervals) and a sentence per output.
//  - Interval bounds: intervalBounds(config, k) on a worker (pool.call), as a
//    table with the corners and the vertex-exact flag; the bounds are handed
//    to the app (onBounds) for the whiskers on the Calculator's histograms.
// Every number is the core's; this file ranks and thresholds them only to
// choose words and colours.

import { h, s, byId, replace, symbol, rich } from './dom.js';
import { sig, int, duration, message as messageOf, settingsText } from './format.js';
import { OKABE_ITO } from './plots.js';
import { shortLabel as outputName, watchOverflow, renderWarnings } from './results.js';
import { createRunControls, USER_CANCEL } from './run-controls.js';
import { workersText } from './workers.js';
import { numberOf } from './state.js';
import { createStaleMark, inputsKey, withRunSettingsOf } from './stale.js';

/** ColorBrewer "Blues" (sequential, colour-blind safe, prints in grey). */
const BLUES = ['#f7fbff', '#deebf7', '#c6dbef', '#9ecae1', '#6baed6', '#4292c6', '#2171b5', '#08519c', '#08306b'];
/** Heat-map classes: [0, 0.1), [0.1, 0.2), … [0.9, ∞). */
const STEPS = 10;

/** Colour of step `i` of `STEPS` (interpolated in BLUES; a drawing choice). */
function stepColour(i) {
  const t = (i / (STEPS - 1)) * (BLUES.length - 1);
  const a = Math.floor(t);
  const b = Math.min(BLUES.length - 1, a + 1);
  const f = t - a;
  const hex = (c) => [1, 3, 5].map((k) => parseInt(c.slice(k, k + 2), 16));
  const [ca, cb] = [hex(BLUES[a]), hex(BLUES[b])];
  return `rgb(${ca.map((x, k) => Math.round(x + f * (cb[k] - x))).join(',')})`;
}
const COLOURS = Array.from({ length: STEPS }, (_, i) => stepColour(i));

/** Heat-map step of an index value (values below 0 and above 1 are clamped for the colour only). */
function stepOf(v) {
  if (!(v > 0)) return 0;
  return Math.min(STEPS - 1, Math.floor(v * STEPS));
}

/** Two decimals for an index: "0.44", "−0.01". */
function idx(v) {
  if (v === null || v === undefined || Number.isNaN(v)) return '—';
  const t = v.toFixed(2);
  return t === '-0.00' ? '0.00' : t.replace('-', '−');
}

/** A parameter symbol for SVG text: m<tspan sub>s</tspan>. */
function svgSymbol(text, attrs = {}) {
  const str = String(text);
  const i = str.indexOf('_');
  if (i < 0) return s('text', attrs, str);
  return s('text', attrs, str.slice(0, i), s('tspan', { 'baseline-shift': 'sub', 'font-size': '0.75em' }, str.slice(i + 1)));
}

/** Configs that define the same interval box and model (N does not matter; the seed only moves the interior check). */
export function sameModel(a, b) {
  if (!a || !b) return false;
  const strip = (c) => JSON.stringify({ ...c, samples: 0, seed: 0 });
  return strip(a) === strip(b);
}

/**
 * @param o.bindings    wasm bindings (SobolRunner, SobolCollector, parameterInfo, outputInfo, normalizeConfig)
 * @param o.pool        the worker pool (run with kind 'sobol', call)
 * @param o.baseConfig  () => the form's valid config, or null
 * @param o.workers     () => the worker count of a Sobol run started by its button
 * @param o.onBounds    ({cfg, k, result}) => void, after bounds are computed
 * @param o.showStudy   () => void: select the Paper study tab
 * @param o.putInputs   (merge) => void: the Calculator's form gets merge(its config, null while not valid)
 */
export function createSensitivityView({ bindings, pool, baseConfig, workers, onBounds = () => {}, showStudy = () => {}, putInputs = () => {} }) {
  const params = bindings.parameterInfo();
  const controls = createRunControls({
    runBtn: byId('sobol-run'),
    cancelBtn: byId('sobol-cancel'),
    progress: byId('sobol-progress'),
    text: byId('sobol-progress-text'),
    onCancel: (reason) => cancel(reason),
  });
  const cost = byId('sobol-cost');
  // The blockers' list and its button, after the cost line (built here: the view's markup stays as it was).
  const blockList = h('ul', { id: 'sobol-blockers', class: 'sobol-blockers' });
  const supportedBtn = h('button', { type: 'button', id: 'sobol-supported' }, 'Run with what Sobol supports');
  const blockBox = h('div', { id: 'sobol-blocked', hidden: true }, blockList, supportedBtn);
  const changed = h('p', { id: 'sobol-changed', class: 'help', role: 'status', hidden: true });
  cost.after(blockBox, changed);
  let blockers = [];
  const heat = byId('sobol-heatmap');
  const bars = byId('sobol-bars');
  const kInput = byId('interval-k');
  const kErr = byId('interval-k-err');
  const intervalBtn = byId('interval-run');
  const intervalStatus = byId('interval-status');
  const intervalTable = byId('interval-table');
  const maxBase = 100000; // SOBOL_MAX_BASE of the core; the core checks it (SobolRunner throws)
  let intervalBusy = false;
  let lastBounds = null; // {cfg, k, result} of the last interval bounds
  let lastSobol = null; // {cfg, result} of the last Sobol run, for the Calculator's report
  // The indices and the bounds shown are of the inputs they were computed with (the settings line, the
  // interval's line and caption), marked while the current inputs (and k) differ.
  // Their buttons put those inputs back, but the Calculator's target and limits (which neither uses).
  const sobolMark = createStaleMark({
    root: byId('sobol-results'),
    banner: byId('sobol-stale'),
    current: () => inputsKey(baseConfig()),
    putBack: { button: byId('sobol-restore'), focus: byId('sobol-run'), put: (cfg) => putInputs((cur) => withRunSettingsOf(cfg, cur)) },
  });
  const intervalKey = (cfg, k) => (cfg && k !== undefined ? inputsKey([cfg, k]) : null);
  const intervalMark = createStaleMark({
    root: intervalTable,
    banner: byId('interval-stale'),
    current: () => intervalKey(baseConfig(), numberOf(kInput.value)),
    putBack: {
      button: byId('interval-restore'),
      focus: intervalBtn,
      put: ({ cfg, k }) => {
        kInput.value = String(k);
        kErr.hidden = true;
        kInput.removeAttribute('aria-invalid');
        putInputs((cur) => withRunSettingsOf(cfg, cur));
      },
    },
  });

  /**
   * The Calculator's inputs changed (`cfg`, null while not valid): the settings line follows them
   * while no indices are shown (else it stays theirs), the cost line while no run goes on.
   */
  function showSettings(cfg) {
    sobolMark.check();
    intervalMark.check();
    if (!cfg) return;
    if (!sobolMark.showing) replace(byId('sens-settings'), rich(settingsText(cfg, { road: 'speed' })));
    if (controls.busy) return;
    // Every reason at once, in the form's words (the core's sobolBlockers), and one button that lifts them.
    blockers = bindings.sobolBlockers(cfg);
    if (blockers.length) {
      cost.classList.add('field-error');
      cost.textContent = blockers.length === 1
        ? 'Sobol cannot run with these inputs:'
        : `Sobol cannot run with these inputs, for ${blockers.length} reasons:`;
      replace(blockList, blockers.map((b) => h('li', { 'data-field': b.field }, b.text)));
      // Only where N is the reason: where to change it.
      if (blockers.some((b) => b.field === 'samples')) {
        blockList.append(h('li', { class: 'help' }, `Change N in the Calculator view (at most ${int(maxBase)} for Sobol).`));
      }
      blockBox.hidden = false;
      return;
    }
    blockBox.hidden = true;
    let runs;
    try {
      const r = new bindings.SobolRunner(cfg);
      runs = r.evaluations;
      r.free();
    } catch (e) {
      cost.textContent = `Sobol with these inputs: ${messageOf(e)}.`;
      cost.classList.add('field-error');
      return;
    }
    cost.classList.remove('field-error');
    cost.textContent = `Base sample size N = ${int(cfg.samples)} (the Calculator's N): N·14 = ${int(runs)} model runs (two sample matrices and one per parameter; N is at most ${int(maxBase)} here). ` +
      'Saltelli (2010) first-order and Jansen (1999) total estimators with asymptotic 95 % intervals (delta method); deterministic from the seed, the same for any number of workers.';
  }

  /** Sobol on the nearest config it supports (the core's sobolSupported), saying what it changed. */
  function runSupported() {
    const base = baseConfig();
    if (!base || controls.busy) return Promise.resolve(null);
    const sup = bindings.sobolSupported(base);
    const run = runSobol(sup.config);
    changed.textContent = sup.text;
    changed.hidden = !sup.text;
    return run;
  }

  // ---- rendering --------------------------------------------------------------

  function outputsOf(cfg) {
    return bindings.outputInfo(cfg.method);
  }

  function legend() {
    return h('div', { class: 'heat-legend', 'aria-hidden': 'true' },
      h('span', {}, 'S', h('sub', {}, 'T'), ' 0'),
      COLOURS.map((c) => h('span', { class: 'swatch', style: `background:${c}` })),
      h('span', {}, '≥ 0.9'));
  }

  function renderHeatmap(result, cfg) {
    const outputs = outputsOf(cfg);
    const table = h('table', { class: 'heatmap', id: 'sobol-heatmap-table' },
      h('caption', {}, 'Total Sobol indices S', h('sub', {}, 'T'),
        ' (share of the output variance in which the parameter takes part, alone or through interactions); 95\u00a0% intervals in the cell tooltips and the bar charts below.'),
      h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Output'),
        params.map((p) => h('th', { scope: 'col', class: 'sym', title: `${p.label} (${p.key})` }, symbol(p.symbol))))),
      h('tbody', {}, outputs.map((o) => {
        const r = result.outputs[o.key];
        if (!r) return null;
        const best = Math.max(...params.map((p) => r.total[p.key]));
        return h('tr', { 'data-key': o.key },
          h('th', { scope: 'row' }, rich(outputName(o)), ' ', h('span', { class: 'out-key' }, h('code', {}, o.key))),
          params.map((p) => {
            const v = r.total[p.key];
            const ci = r.total_ci[p.key];
            const st = stepOf(v);
            return h('td', {
              class: `num heat${st >= 5 ? ' dark' : ''}${v === best && v >= 0.1 ? ' top' : ''}`,
              style: `background:${COLOURS[st]}`,
              'data-param': p.key,
              title: `${o.key}, ${p.key}: S_T = ${sig(v, 4)} [${sig(ci[0], 3)}, ${sig(ci[1], 3)}], S = ${sig(r.first_order[p.key], 4)}`,
            }, idx(v));
          }));
      })));
    const box = h('div', { class: 'table-scroll', tabindex: '0', role: 'region', 'aria-label': 'heat-map of the total Sobol indices (scrollable)' }, table);
    const hint = h('p', { class: 'scroll-hint', hidden: true }, 'Scroll the table sideways for more columns →');
    // The core's notes on the result (an N below the one its intervals were checked at).
    const notes = h('ul', { class: 'run-warnings' });
    renderWarnings(notes, result);
    replace(heat,
      notes,
      legend(),
      hint,
      box,
      h('p', { class: 'help' }, `N = ${int(result.base_samples)} base samples, ${int(result.evaluations)} model runs. Bold: the largest S`, h('sub', {}, 'T'),
        ' of the row (when ≥ 0.1). Indices are estimates: with small N they can be slightly negative or above 1. ' +
        'The 95 % intervals hold the true index about 95 % of the time for indices of 0.1 or more; for total indices below about 0.01, ' +
        'and for ω₃, ω₄ and the damping ratios, they can be far too narrow (a rare vehicle whose wheel-hop modes swap order carries much of such an index): ' +
        'read those as “small”, not as bounds (docs/validation.md §10).'));
    watchOverflow(box, hint);
  }

  /** The sentence of one output: its dominant parameters, from ranking the core's indices. */
  function sentence(o, r) {
    const name = rich(outputName(o));
    if (!(r.variance > 0)) return [name, ' does not vary: every parameter it depends on has CoV 0.'];
    const sym = (p) => symbol(p.symbol);
    const ranked = [...params].sort((a, b) => r.total[b.key] - r.total[a.key]);
    let top = ranked.filter((p) => r.total[p.key] >= 0.1).slice(0, 4);
    if (!top.length) top = ranked.slice(0, 1);
    const parts = [name, ' '];
    const list = (ps) => ps.flatMap((p, i) => [i === 0 ? '' : i === ps.length - 1 ? ' and ' : ', ', sym(p), ` (${idx(r.total[p.key])})`]);
    const t0 = r.total[top[0].key];
    if (t0 >= 0.5 && (top.length === 1 || r.total[top[1].key] < 0.25)) {
      parts.push('is dominated by ', sym(top[0]), ` (S`, h('sub', {}, 'T'), ` = ${idx(t0)})`);
      if (top.length > 1) parts.push(', then ', list(top.slice(1)));
    } else {
      parts.push('depends mainly on ', list(top), ' (S', h('sub', {}, 'T'), ')');
    }
    const inter = top.filter((p) => r.total[p.key] - r.first_order[p.key] >= 0.1);
    if (inter.length) {
      parts.push('; ', inter.flatMap((p, i) => [i === 0 ? '' : i === inter.length - 1 ? ' and ' : ', ', sym(p)]), inter.length > 1 ? ' act' : ' acts',
        ' partly through interactions (S', h('sub', {}, 'T'), ' well above S)');
    }
    const none = ranked.filter((p) => r.total[p.key] < 0.01).length;
    if (none) parts.push(`; ${none === 12 ? 'no' : none} parameter${none === 1 ? ' has' : 's have'} no noticeable influence (S`, h('sub', {}, 'T'), ' < 0.01)');
    parts.push('.');
    return parts;
  }

  /** Bar chart (SVG) of S_i and S_Ti with their intervals, for one output. */
  function barChart(o, r) {
    const W = 360;
    const H = 190;
    const L = 34;
    const R = 6;
    const T = 8;
    const B = 28;
    const vals = params.flatMap((p) => [r.first_order[p.key], r.total[p.key], ...r.first_order_ci[p.key], ...r.total_ci[p.key]]).filter(Number.isFinite);
    const lo = Math.max(-0.3, Math.floor(Math.min(0, ...vals) * 10) / 10);
    const hi = Math.min(1.5, Math.max(1, Math.ceil(Math.max(...vals) * 10) / 10));
    const y = (v) => T + (H - T - B) * (hi - Math.min(hi, Math.max(lo, v))) / (hi - lo);
    const gw = (W - L - R) / params.length;
    const bw = gw * 0.34;
    const g = [];
    for (let t = Math.ceil(lo * 4) / 4; t <= hi + 1e-9; t += 0.25) {
      const yy = y(t);
      g.push(s('line', { x1: L, x2: W - R, y1: yy, y2: yy, class: t === 0 ? 'axis' : 'grid' }));
      if (Math.abs(t * 2 - Math.round(t * 2)) < 1e-9) g.push(s('text', { x: L - 4, y: yy + 4, 'text-anchor': 'end', class: 'tick' }, String(t).replace('-', '−')));
    }
    params.forEach((p, i) => {
      const x0 = L + i * gw + gw / 2;
      const pair = [['first_order', 'first_order_ci', OKABE_ITO.orange, x0 - bw - 0.5], ['total', 'total_ci', OKABE_ITO.blue, x0 + 0.5]];
      for (const [k, kci, colour, x] of pair) {
        const v = r[k][p.key];
        const [c0, c1] = r[kci][p.key];
        const y0 = y(0);
        const yv = y(v);
        const label = `${p.key}: ${k === 'total' ? 'S_T' : 'S'} = ${sig(v, 3)} [${sig(c0, 3)}, ${sig(c1, 3)}]`;
        g.push(s('rect', { x, y: Math.min(y0, yv), width: bw, height: Math.max(0.5, Math.abs(y0 - yv)), fill: colour, class: `bar ${k}` }, s('title', {}, label)));
        const xc = x + bw / 2;
        g.push(s('path', { d: `M${xc},${y(c0)}V${y(c1)}M${xc - 2.5},${y(c0)}h5M${xc - 2.5},${y(c1)}h5`, class: 'whisker' }));
      }
      g.push(svgSymbol(p.symbol, { x: x0, y: H - B + 16, 'text-anchor': 'middle', class: 'plabel' }));
    });
    const top = [...params].sort((a, b) => r.total[b.key] - r.total[a.key]).slice(0, 3);
    const desc = `Sobol indices of ${o.key}: largest total indices ${top.map((p) => `${p.key} ${sig(r.total[p.key], 2)}`).join(', ')}`;
    return s('svg', { viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': desc, class: 'sobol-bars' }, s('title', {}, desc), ...g);
  }

  function renderBars(result, cfg) {
    const outputs = outputsOf(cfg);
    const cards = outputs.filter((o) => result.outputs[o.key]).map((o) => {
      const r = result.outputs[o.key];
      return h('figure', { class: 'plot-card sobol-card', 'data-key': o.key },
        h('figcaption', {}, rich(o.label)),
        r.variance > 0 ? barChart(o, r) : null,
        h('p', { class: 'sobol-sentence', 'data-key': o.key }, sentence(o, r)));
    });
    replace(bars,
      h('h4', {}, 'First-order and total index per output'),
      h('p', { class: 'help bar-legend' },
        h('span', { class: 'key-swatch', style: `background:${OKABE_ITO.orange}` }), ' first-order S', h('sub', {}, 'i'), ' (the parameter alone)  ',
        h('span', { class: 'key-swatch', style: `background:${OKABE_ITO.blue}` }), ' total S', h('sub', {}, 'Ti'), ' (with its interactions)  ',
        '│ whiskers: 95 % intervals (delta method). A total well above the first-order index means the parameter acts through interactions.'),
      h('div', { class: 'plot-grid sobol-grid' }, cards));
  }

  /** No indices shown, `note` in their place: the settings line is the current inputs' again. */
  function clearSobol(note) {
    replace(heat, h('p', { class: 'help' }, note));
    replace(bars);
    sobolMark.set(null);
    const cfg = baseConfig();
    if (cfg) replace(byId('sens-settings'), rich(settingsText(cfg, { road: 'speed' })));
  }
  clearSobol('Run Sobol to fill the heat-map and the charts.');

  // ---- Sobol on the pool ------------------------------------------------------

  /**
   * Run the Sobol analysis of `config` on `workers` workers; resolves to SobolCollector.finish()'s numbers.
   * The workers reduce each batch to its estimator moments (a few kB per output); the collector merges
   * them in batch order as they arrive, so the progress counts the whole computation and finish() only
   * evaluates the closed-form indices and intervals (instant). Cancel stops the batches at any point.
   */
  async function runSobol(config, { workers: size = workers() } = {}) {
    const cfg = bindings.normalizeConfig(config);
    const runner = new bindings.SobolRunner(cfg); // throws with the field named (N above the cap)
    const nBatches = runner.nBatches;
    const evaluations = runner.evaluations;
    runner.free();
    const collector = new bindings.SobolCollector(cfg);
    const perRow = evaluations / cfg.samples;
    let rows = 0;
    clearSobol('Running…');
    replace(byId('sens-settings'), rich(settingsText(cfg, { road: 'speed' })));
    sobolMark.set(inputsKey(cfg), cfg);
    return controls.run(evaluations, async () => {
      controls.say(`Starting ${int(evaluations)} model runs on ${workersText(size)}…`);
      const requestPaint = controls.painter(() => {
        controls.show(rows * perRow, evaluations, { label: 'Model runs', unit: 'model runs', perSecond: 'runs/s' });
      });
      try {
        await pool.run(cfg, {
          kind: 'sobol',
          nBatches,
          size,
          onBatch: (b) => {
            collector.add(b.index, b.count, b.values);
            rows += b.count;
            requestPaint();
          },
        });
        const result = collector.finish();
        controls.finish(`Done: ${int(evaluations)} model runs (N = ${int(cfg.samples)}) in ${duration(controls.seconds())}.`);
        renderHeatmap(result, cfg);
        renderBars(result, cfg);
        lastSobol = { cfg, result };
        return result;
      } catch (e) {
        clearSobol(e && e.cancelled ? 'Cancelled: no indices (they need every batch).' : 'The run failed; see the message above.');
        throw e;
      } finally {
        collector.free();
      }
    }, {
      cancelled: (e) => `Cancelled (${e.message}) after ${int(rows * perRow)} of ${int(evaluations)} model runs.`,
      // The bar at the count the line gives (the batches merged since its last paint included).
      reached: () => rows * perRow,
    }).finally(() => showSettings(baseConfig())); // the cost line of the inputs now (they may have changed meanwhile)
  }

  controls.onRun(baseConfig, 'Fix the inputs in the Calculator view first (they set the parameters, road, band, method, N and seed).', (cfg) => {
    if (blockers.length) {
      controls.say(`Not run: ${blockers.length === 1 ? 'one reason' : `${blockers.length} reasons`} above. “Run with what Sobol supports” runs it without them.`);
      supportedBtn.focus();
      return Promise.resolve(null);
    }
    changed.hidden = true;
    return runSobol(cfg);
  });
  supportedBtn.addEventListener('click', () => {
    runSupported().catch((e) => {
      if (!(e && e.cancelled)) controls.say(`The run failed: ${messageOf(e)}`);
    });
  });
  /** Cancel a Sobol run (its batches; the indices follow from them at once). */
  function cancel(reason = USER_CANCEL) {
    if (!controls.busy) return;
    pool.cancel(reason);
  }
  byId('sens-study-link').addEventListener('click', () => showStudy());

  // ---- interval bounds ----------------------------------------------------------

  function corner(c) {
    const hiP = params.filter((p) => c[p.key] === 'hi');
    const loP = params.filter((p) => c[p.key] === 'lo');
    const names = (ps) => ps.flatMap((p, i) => [i ? ', ' : '', symbol(p.symbol)]);
    if (!hiP.length) return 'all low';
    if (!loP.length) return 'all high';
    return hiP.length <= loP.length
      ? [h('span', { class: 'hi' }, '▲ high: '), names(hiP), h('span', { class: 'rest' }, ' (others low)')]
      : [h('span', { class: 'lo' }, '▼ low: '), names(loP), h('span', { class: 'rest' }, ' (others high)')];
  }

  function renderInterval(res, cfg, k) {
    const outputs = outputsOf(cfg);
    const notExact = outputs.filter((o) => res.outputs[o.key] && !res.outputs[o.key].vertex_exact).length;
    const table = h('table', { class: 'summary interval', id: 'interval-bounds-table' },
      h('caption', {}, `Bounds of every output for each parameter in mean ± ${k}·σ (${int(res.corners)} corners, ${int(res.interior_samples)} interior checks). `,
        'A corner lists the parameters at their upper (▲) or lower (▼) edge; a parameter the output does not depend on (the dampers for ω) sits at whichever edge was found first.'),
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col' }, 'Output (unit)'),
        h('th', { scope: 'col', class: 'num' }, 'lower bound'),
        h('th', { scope: 'col', class: 'num' }, 'upper bound'),
        h('th', { scope: 'col' }, 'corner of the lower bound'),
        h('th', { scope: 'col' }, 'corner of the upper bound'),
        h('th', { scope: 'col' }, 'vertex method exact?'))),
      h('tbody', {}, outputs.map((o) => {
        const b = res.outputs[o.key];
        if (!b) return null;
        const exact = b.vertex_exact;
        return h('tr', { 'data-key': o.key, class: exact ? '' : 'not-exact' },
          h('th', { scope: 'row' }, rich(outputName(o)), h('span', { class: 'out-key' }, h('code', {}, o.key), o.unit && o.unit !== '–' ? ` · ${o.unit}` : '')),
          h('td', { class: 'num', 'data-field': 'bound_lower' }, sig(b.bound_lower, 5)),
          h('td', { class: 'num', 'data-field': 'bound_upper' }, sig(b.bound_upper, 5)),
          h('td', { class: 'corner', 'data-field': 'lower_corner' }, corner(b.lower_corner)),
          h('td', { class: 'corner', 'data-field': 'upper_corner' }, corner(b.upper_corner)),
          h('td', { 'data-field': 'vertex_exact', 'data-exact': String(exact) }, exact
            ? h('span', { class: 'badge ok' }, '✓ yes')
            : [h('span', { class: 'badge bad' }, '✗ no'),
              h('span', { class: 'inexact-note' }, ` corners give [${sig(b.lower, 5)}, ${sig(b.upper, 5)}]; interior points reach [${sig(b.sampled_min, 5)}, ${sig(b.sampled_max, 5)}]`)]));
      })));
    replace(intervalTable, table);
    intervalStatus.textContent = `Mean ± ${k}·σ, ${settingsText(cfg)}: ${notExact ? `the vertex method is not exact for ${notExact} output${notExact > 1 ? 's' : ''} (marked ✗; bounds widened to the interior points)` : 'the vertex method is exact for every output (no interior point beyond the corners)'}. The bounds are drawn as whiskers on the Calculator's histograms for runs with these inputs.`;
  }

  /** Interval bounds of `config` at `k`; resolves to intervalBounds(config, k). */
  async function interval(config, k) {
    const cfg = bindings.normalizeConfig(config);
    intervalBusy = true;
    intervalBtn.disabled = true;
    intervalStatus.textContent = `Computing the bounds over mean ± ${k}·σ…`;
    try {
      const res = await pool.call('intervalBounds', cfg, k);
      renderInterval(res, cfg, k);
      intervalMark.set(intervalKey(cfg, k), { cfg, k });
      lastBounds = { cfg, k, result: res };
      try { onBounds(lastBounds); } catch (_) { /* drawing the whiskers must not fail the bounds */ }
      return res;
    } catch (e) {
      intervalStatus.textContent = `Bounds: ${messageOf(e)}`;
      throw e instanceof Error ? e : new Error(String(e));
    } finally {
      intervalBusy = false;
      intervalBtn.disabled = false;
    }
  }

  function intervalFromForm() {
    kErr.hidden = true;
    kInput.removeAttribute('aria-invalid');
    const base = baseConfig();
    if (!base) {
      intervalStatus.textContent = 'Fix the inputs in the Calculator view first.';
      return;
    }
    const t = kInput.value.trim();
    const k = numberOf(t);
    if (k === undefined) {
      // What was typed, not NaN.
      kErr.textContent = t === '' ? 'k is empty — enter a number' : `k: “${t.length > 40 ? `${t.slice(0, 40)}…` : t}” is not a number`;
      kErr.hidden = false;
      kInput.setAttribute('aria-invalid', 'true');
      return;
    }
    interval(base, k).catch((e) => {
      // The core names the field (k, or the parameter whose lower edge is ≤ 0).
      kErr.textContent = messageOf(e);
      kErr.hidden = false;
      kInput.setAttribute('aria-invalid', 'true');
    });
  }
  intervalBtn.addEventListener('click', intervalFromForm);
  kInput.addEventListener('input', () => intervalMark.check());
  kInput.addEventListener('keydown', (ev) => {
    if (ev.key === 'Enter') {
      ev.preventDefault();
      if (!intervalBusy) intervalFromForm();
    }
  });

  return {
    runSobol,
    runSupported,
    cancel,
    interval,
    showSettings,
    /** The last Sobol result when it was computed for exactly the inputs of `cfg` (N and seed too), else null. */
    sobolFor: (cfg) => (lastSobol && JSON.stringify(lastSobol.cfg) === JSON.stringify(cfg) ? lastSobol.result : null),
    /** The last interval bounds {cfg, k, result} when they were computed for the inputs of `cfg`, else null. */
    boundsFor: (cfg) => (lastBounds && sameModel(cfg, lastBounds.cfg) ? lastBounds : null),
    get running() { return controls.busy; },
  };
}
