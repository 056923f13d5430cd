// Drawing: histograms and PSDs with uPlot (canvas), the mode shapes as SVG.
// Numbers come from the wasm API (histogram edges and counts, PSD curves,
// mode shapes); this file only maps them to pixels.

import uPlotBase from '../vendor/uplot/uPlot.esm.js';
import { h, s, replace, rich } from './dom.js';
import { sig, int } from './format.js';

/** Okabe–Ito colour-blind-safe palette. */
export const OKABE_ITO = {
  black: '#000000',
  orange: '#E69F00',
  sky: '#56B4E9',
  green: '#009E73',
  yellow: '#F0E442',
  blue: '#0072B2',
  vermillion: '#D55E00',
  purple: '#CC79A7',
};

const TWO_PI = 2 * Math.PI; // rad/s -> Hz, a unit conversion for display

// ---- line-width factor (projector mode, present.js) --------------------------------------
// Every chart of this file is made through `uPlot` below, which records its
// series' and axes' widths as given and draws them times the factor; changing
// the factor redraws the live charts. Nothing else of the charts changes.
let lineFactor = 1;
const liveCharts = new Set();

function applyLineFactor(u) {
  const base = u.hcBaseWidths;
  u.series.forEach((sr, i) => { if (base.series[i] !== undefined) sr.width = base.series[i] * lineFactor; });
  u.axes.forEach((ax, i) => {
    const [grid, ticks] = base.axes[i];
    if (ax.grid && grid !== undefined) ax.grid.width = grid * lineFactor;
    if (ax.ticks && ticks !== undefined) ax.ticks.width = ticks * lineFactor;
  });
}

/** uPlot, with the line-width factor and the page's text size (the same statics: paths, join, rangeNum, …); ride.js makes its charts with it too. */
export function uPlot(opts, data, then) {
  const base = axesBase(opts);
  const px = chartFontPx();
  const u = new uPlotBase({ ...opts, axes: base.map((b, i) => ({ ...((opts.axes || [])[i] || {}), ...axisText(b, px) })) }, data, then);
  u.hcBaseWidths = {
    series: u.series.map((sr) => sr.width),
    axes: u.axes.map((ax) => [ax.grid && ax.grid.width, ax.ticks && ax.ticks.width]),
  };
  u.hcBaseText = base;
  markText(u, px);
  liveCharts.add(u);
  if (screenWatch) screenWatch.observe(u.root);
  const destroy = u.destroy;
  u.destroy = (...args) => {
    liveCharts.delete(u);
    redrawSoon.delete(u);
    if (screenWatch) {
      screenWatch.unobserve(u.root);
      onScreen.delete(u.root);
    }
    return destroy(...args);
  };
  // The first draw is still queued (uPlot commits in a microtask), so it
  // takes the widths as they are set here. A redraw that rebuilds paths would
  // set the x scale to its min/max, still unset now, and leave the chart empty.
  if (lineFactor !== 1) applyLineFactor(u);
  return u;
}
Object.assign(uPlot, uPlotBase);

/** The factor of setLineWidthFactor (the Ride view's canvas drawing scales its strokes by it). */
export function lineWidthFactor() {
  return lineFactor;
}

/**
 * Draw every chart's lines and axes `factor` times their width (1: as designed); the text follows the
 * page's size too. The charts are redrawn one per task after a frame, those on screen first; the others
 * when they come into view (issue 29: redrawing every chart of the page in the toggle's task froze it
 * for up to a second).
 */
export function setLineWidthFactor(factor) {
  if (!(factor > 0) || factor === lineFactor) return;
  lineFactor = factor;
  const px = chartFontPx();
  for (const u of liveCharts) {
    applyLineFactor(u);
    const text = applyText(u, px);
    if (u.status === 1) queueRedraw(u, text); // else its first draw is still to come (see uPlot above)
  }
  redrawNext();
}

// ---- chart text (projector mode, phones) -------------------------------------------------
// Canvas text does not follow the page's CSS: every chart made through
// `uPlot` above gets its axes' fonts, and the room for them (size,
// labelSize, gap, space), scaled to chartFontPx(); refreshChartText() sets
// the live charts' text anew when the page's text size changed (projector
// mode toggled: present.js calls setLineWidthFactor, which does it, and the
// resize it dispatches calls refreshChartText; a window resize across a
// media query does the same).

/** The tick labels of the charts as designed, at the 16 px page text, CSS px. */
const BASE_FONT_PX = 15;
/** uPlot's defaults of what the text size scales (x axis first, then y axes). */
const UPLOT_AXIS = { font: '12px system-ui, -apple-system, "Segoe UI", Roboto, sans-serif', size: 50, labelSize: 30, gap: 5, space: [50, 30] };
const PX = /(\d+(?:\.\d+)?)px/;

/** The charts' text size, CSS px: 0.9 of the page's body text, never below the charts' designed 15 px. */
export function chartFontPx() {
  const body = typeof document !== 'undefined' && document.body ? parseFloat(getComputedStyle(document.body).fontSize) : NaN;
  return Math.max(BASE_FONT_PX, Math.round(0.9 * (body > 0 ? body : 16)));
}

/** What of each axis of `opts` the text size scales, as given (or uPlot's default). */
function axesBase(opts) {
  const axes = opts.axes || [];
  const n = Math.max(axes.length, (opts.series || []).length ? 2 : 0);
  return Array.from({ length: n }, (_, i) => {
    const a = axes[i] || {};
    const font = a.font || UPLOT_AXIS.font;
    const labelFont = a.labelFont || `bold ${UPLOT_AXIS.font}`;
    return {
      font,
      labelFont,
      fontPx: Number(PX.exec(font)[1]),
      labelPx: Number(PX.exec(labelFont)[1]),
      size: a.size === undefined ? UPLOT_AXIS.size : a.size,
      labelSize: a.labelSize === undefined ? UPLOT_AXIS.labelSize : a.labelSize,
      gap: a.gap === undefined ? UPLOT_AXIS.gap : a.gap,
      space: a.space === undefined ? UPLOT_AXIS.space[i === 0 ? 0 : 1] : a.space,
    };
  });
}

/** An axis's text options for text of `px` CSS px: its fonts never smaller than designed, its room scaled alike. */
function axisText(b, px) {
  const fontPx = Math.max(b.fontPx, px);
  const k = fontPx / b.fontPx;
  const scale = (v) => (typeof v === 'function' ? (...args) => v(...args) * k : v * k);
  return {
    font: b.font.replace(PX, `${fontPx}px`),
    labelFont: b.labelFont.replace(PX, `${Math.max(b.labelPx, Math.round(b.labelPx * k))}px`),
    size: scale(b.size),
    labelSize: b.labelSize * k,
    gap: b.gap * k,
    space: scale(b.space),
  };
}

/** The text size a chart was given, on its element (data-font-px: the smallest of its axes' fonts, CSS px, read from the instance; the e2e tests read it). */
function markText(u, px) {
  u.hcTextPx = px;
  const sizes = u.axes.filter((ax) => ax.show !== false && ax.font).flatMap((ax) => [ax.font[2], ax.labelFont[2]]);
  if (u.root && sizes.length) u.root.dataset.fontPx = String(Math.min(...sizes));
}

/** Set a live chart's axes' text for `px`; whether it changed (then its axes need laying out again). */
function applyText(u, px) {
  if (u.hcTextPx === px) return false;
  const dpr = uPlotBase.pxRatio || (typeof devicePixelRatio === 'number' ? devicePixelRatio : 1);
  u.axes.forEach((ax, i) => {
    const b = u.hcBaseText[i];
    if (!b || !ax.font) return;
    const t = axisText(b, px);
    // uPlot keeps a font as [font at device pixels, device px, CSS px] (pxRatioFont).
    const fontOf = (f) => {
      const css = Number(PX.exec(f)[1]);
      return [f.replace(PX, `${Math.round(css * dpr)}px`), Math.round(css * dpr), css];
    };
    ax.font = fontOf(t.font);
    ax.labelFont = fontOf(t.labelFont);
    ax.size = typeof t.size === 'function' ? t.size : () => t.size;
    ax.space = typeof t.space === 'function' ? t.space : () => t.space;
    ax.labelSize = t.labelSize;
    ax.gap = t.gap;
  });
  markText(u, px);
  return true;
}

/** Give the live charts the page's text size (after it changed: projector mode, a resize across a media query). */
export function refreshChartText() {
  const px = chartFontPx();
  for (const u of liveCharts) {
    if (applyText(u, px) && u.status === 1) queueRedraw(u, true);
  }
  redrawNext();
}
if (typeof window !== 'undefined') window.addEventListener('resize', refreshChartText);

// ---- redraws after a line-width change, one chart per task ------------------------------
const redrawSoon = new Map(); // chart -> whether its axes need laying out again (new text size)
const onScreen = new Set(); // charts' roots in the viewport (IntersectionObserver)
const screenWatch = typeof IntersectionObserver === 'function'
  ? new IntersectionObserver((entries) => {
    for (const e of entries) {
      if (e.isIntersecting) onScreen.add(e.target);
      else onScreen.delete(e.target);
    }
    redrawNext();
  })
  : null;
let redrawQueued = false;

/** Redraw `u` soon (one chart per task, on-screen ones first); `axes`: its axes need laying out again. */
function queueRedraw(u, axes) {
  redrawSoon.set(u, Boolean(redrawSoon.get(u)) || axes);
}

function redrawNext() {
  if (redrawQueued) return;
  const u = [...redrawSoon.keys()].find((c) => !screenWatch || onScreen.has(c.root));
  if (!u) return;
  redrawQueued = true;
  requestAnimationFrame(() => setTimeout(() => {
    redrawQueued = false;
    const axes = redrawSoon.get(u);
    if (redrawSoon.delete(u) && liveCharts.has(u)) u.redraw(true, axes);
    redrawNext();
  }, 0));
}

const FONT = '15px system-ui, -apple-system, "Segoe UI", Roboto, sans-serif';
const LABEL_FONT = 'bold 15px system-ui, -apple-system, "Segoe UI", Roboto, sans-serif';

function axis(label, extra = {}) {
  return {
    label,
    font: FONT,
    labelFont: LABEL_FONT,
    labelSize: 24,
    stroke: '#222',
    grid: { stroke: '#e3e3e3', width: 1 },
    ticks: { stroke: '#999', width: 1 },
    ...extra,
  };
}

/** "0.50" -> "0.5", "2.50e-3" -> "2.5e-3", "100" stays. */
const trim = (t) => t.replace(/(\.\d*?)0+(?=e|$)/, '$1').replace(/\.(?=e|$)/, '');

/** Tick labels with the fewest significant digits that keep neighbours distinct. */
const tickValues = (u, splits) => {
  for (let digits = 2; digits <= 9; digits += 1) {
    const labels = splits.map((v) => (v === null || v === undefined ? '' : trim(sig(v, digits))));
    if (new Set(labels).size === labels.length) return labels;
  }
  return splits.map((v) => sig(v, 10));
};

/** Tick labels of a log axis: 1e-3, 0.01, 10, 1e4. */
const logTickValues = (u, splits) => splits.map((v) => {
  if (v === null || v === undefined) return '';
  if (v >= 0.01 && v < 1e4) return String(Number(v.toPrecision(2)));
  const [m, e] = v.toExponential(1).split('e');
  return `${m.replace(/\.0$/, '')}e${Number(e)}`;
});

/**
 * Ticks, grid lines and labels of a log axis at powers of ten only, and at
 * every k-th of them when there are more than `most` (a drawing choice).
 */
const decadesOnly = (most, mantissas = ['1']) => (u, splits) => {
  const decades = splits.filter((v) => v !== null && mantissas.includes(v.toExponential().split('e')[0]));
  const k = Math.ceil(decades.length / most);
  return splits.map((v) => {
    const i = decades.indexOf(v);
    return i >= 0 && i % k === 0 ? v : null;
  });
};

/** Resize every chart of `charts` (Map el -> uPlot) to its container's width. */
function observeWidth(container, getCharts, height) {
  if (typeof ResizeObserver === 'undefined') return null;
  const ro = new ResizeObserver(() => {
    for (const [el, u] of getCharts()) {
      const w = Math.floor(el.clientWidth);
      if (w > 0 && Math.abs(w - u.width) > 2) u.setSize({ width: w, height: typeof height === 'function' ? height(el) : height });
    }
  });
  ro.observe(container);
  return ro;
}

// ---- histograms -------------------------------------------------------------------

/** Main-thread time a background pass of chart drawing may take before it yields, ms. */
const DRAW_SLICE_MS = 8;

/** Give the main thread back (input, paint) before going on. */
export const yieldToPage = () => (globalThis.scheduler && typeof globalThis.scheduler.yield === 'function'
  ? globalThis.scheduler.yield()
  : new Promise((resolve) => setTimeout(resolve, 0)));

/**
 * A grid of histograms, one per output. Only the charts on screen are
 * redrawn when new data comes; the others are redrawn when they scroll into
 * view or, after a complete run (`update(…, {all: true})`), in slices of at
 * most DRAW_SLICE_MS between which the page stays responsive.
 * @param container   element to fill
 * @param outputs     outputInfo(method) entries to show
 */
export function createHistogramGrid(container, outputs) {
  const cards = new Map(); // key -> {el, plotEl, note, u, info}
  const isFrequency = (info) => info.unit === 'rad/s';
  let freqUnit = 'rad';
  let lastData = null;
  const onScreen = new Set(); // keys of the cards in (or near) the viewport
  const dirty = new Set(); // keys whose chart does not show lastData yet
  let drainAll = false; // the background pass draws the cards off screen too
  let draining = null; // the background pass drawing the dirty cards, while it runs
  const io = typeof IntersectionObserver === 'undefined' ? null : new IntersectionObserver((entries) => {
    let shown = false;
    for (const e of entries) {
      const key = e.target.dataset.key;
      if (!e.isIntersecting) {
        onScreen.delete(key);
      } else {
        onScreen.add(key);
        shown = shown || dirty.has(key);
      }
    }
    // Cards coming into view (a scroll, the Calculator tab shown again) are
    // drawn in slices, not all in this callback.
    if (shown) drain();
  }, { rootMargin: '300px' });
  let bounds = null; // {KEY: {bound_lower, bound_upper, vertex_exact}} from intervalBounds, or null
  let thresholds = null; // {KEY: threshold} on the histograms (histogramThresholds of the config), or null
  const drawn = new Map(); // key -> {edges, counts}: the last histogram drawn (rad/s), for a baseline
  let baseline = null; // Map key -> {edges, counts} of a pinned run, drawn dashed; or null
  replace(container);
  for (const o of outputs) {
    const title = h('figcaption', {});
    const plotEl = h('div', { class: 'plot', role: 'img', 'aria-label': `histogram of ${o.label}` });
    const note = h('p', { class: 'plot-note' });
    const el = h('figure', { class: 'plot-card', 'data-key': o.key }, title, plotEl, note);
    container.append(el);
    cards.set(o.key, { el, plotEl, note, u: null, info: o, title });
    if (io) io.observe(el);
  }
  const captions = () => {
    for (const c of cards.values()) {
      const unit = isFrequency(c.info) && freqUnit === 'hz' ? 'Hz' : c.info.unit;
      replace(c.title, rich(c.info.label), unit && unit !== '–' ? `, ${unit}` : '');
    }
  };
  captions();
  const ro = observeWidth(container, () => [...cards.values()].filter((c) => c.u).map((c) => [c.plotEl, c.u]), 220);

  function xLabel(info) {
    if (isFrequency(info)) return `${info.key} (${freqUnit === 'hz' ? 'Hz' : 'rad/s'})`;
    return info.unit && info.unit !== '–' ? `${info.key} (${info.unit})` : info.key;
  }

  function draw(card, hist, curve) {
    const { info } = card;
    const scale = isFrequency(info) && freqUnit === 'hz' ? 1 / TWO_PI : 1;
    const edges = Array.from(hist.edges, (e) => e * scale);
    const counts = Array.from(hist.counts);
    drawn.set(info.key, { edges: Array.from(hist.edges), counts: Array.from(hist.counts) });
    const base = baseline && baseline.get(info.key);
    if (edges.length === 2 && edges[0] === edges[1]) {
      // No spread (CoV 0 for everything this output depends on).
      if (card.u) { card.u.destroy(); card.u = null; }
      replace(card.plotEl, h('p', { class: 'degenerate' }, `all ${int(counts[0])} samples equal ${sig(edges[0], 6)}`));
      card.plotEl.dataset.degenerate = '1';
      return;
    }
    const stepY = [...counts, counts[counts.length - 1]];
    const tables = [[edges, stepY]];
    // The baseline's histogram, dashed (its own bins; a zero-width one is not drawn).
    const baseEdges = base && base.edges.length > 2 ? base.edges.map((e) => e * scale) : null;
    if (baseEdges) tables.push([baseEdges, [...base.counts, base.counts[base.counts.length - 1]]]);
    if (curve) tables.push([Array.from(curve.x, (x) => x * scale), Array.from(curve.y)]);
    const data = tables.length > 1 ? uPlot.join(tables) : tables[0];
    const wantSeries = 1 + tables.length;
    if (card.u && (card.u.series.length !== wantSeries || card.u.axes[0].label !== xLabel(info))) {
      card.u.destroy();
      card.u = null;
    }
    if (!card.u) {
      if (card.plotEl.dataset.degenerate) { replace(card.plotEl); delete card.plotEl.dataset.degenerate; }
      const series = [
        { label: xLabel(info) },
        { label: 'count', stroke: OKABE_ITO.blue, fill: 'rgba(0,114,178,0.28)', width: 1.5, paths: uPlot.paths.stepped({ align: 1 }), points: { show: false }, spanGaps: true },
      ];
      if (baseEdges) series.push({ label: 'baseline', stroke: '#333', width: 2, dash: [6, 4], paths: uPlot.paths.stepped({ align: 1 }), points: { show: false }, spanGaps: true });
      if (curve) series.push({ label: 'normal fit', stroke: OKABE_ITO.vermillion, width: 2.5, spanGaps: true, points: { show: false } });
      card.u = new uPlot({
        width: Math.max(200, Math.floor(card.plotEl.clientWidth) || 320),
        height: 220,
        legend: { show: false },
        cursor: { drag: { x: false, y: false }, points: { show: false } },
        scales: { x: { time: false, range: (u, min, max) => boundsRange(bounds && bounds[info.key], isFrequency(info) && freqUnit === 'hz' ? 1 / TWO_PI : 1, min, max) }, y: { range: (u, min, max) => uPlot.rangeNum(0, max * (bounds && bounds[info.key] ? 1.2 : 1), 0.1, true) } },
        hooks: {
          draw: [(u) => {
            const scale = isFrequency(info) && freqUnit === 'hz' ? 1 / TWO_PI : 1;
            drawBounds(u, bounds && bounds[info.key], scale);
            drawThreshold(u, thresholds && thresholds[info.key], scale);
          }],
        },
        series,
        axes: [axis(xLabel(info), { values: tickValues, space: 70 }), axis('count', { size: 56, values: tickValues })],
      }, data, card.plotEl);
    } else {
      card.u.setData(data);
    }
  }

  /** Draw output `key` from lastData. */
  function drawKey(key) {
    dirty.delete(key);
    const card = cards.get(key);
    if (!card || !lastData) return;
    let hist;
    try {
      hist = lastData.acc.histogram(key, lastData.bins);
    } catch (_) {
      return;
    }
    const stats = lastData.summary.outputs[key];
    // The core fits the normal (mean and std of all samples) in counts per bin.
    const curve = stats && stats.std > 0 ? hist.normal || null : null;
    draw(card, hist, curve);
  }

  /** The dirty cards the background pass draws next: those on screen first, then (drainAll) the rest. */
  function pending() {
    const near = [...dirty].filter((key) => !io || onScreen.has(key));
    return near.length || !drainAll ? near : [...dirty];
  }

  /** Draw the pending cards, a slice at a time; resolves when none is left. */
  function drain() {
    if (!draining) {
      draining = (async () => {
        // Not before `draining` is assigned: with nothing pending the pass would end synchronously,
        // its `draining = null` overwritten by the assignment, and no later update ever drawn.
        await null;
        for (let next = pending(); next.length; next = pending()) {
          const t0 = performance.now();
          for (const key of next) {
            drawKey(key);
            if (performance.now() - t0 >= DRAW_SLICE_MS) break;
          }
          await yieldToPage();
        }
        drainAll = false;
        draining = null;
      })();
    }
    return draining;
  }

  /** Redraw with `lastData`: the cards on screen first, the others (all) later or when they come into view. */
  function redraw({ all = false } = {}) {
    for (const key of cards.keys()) dirty.add(key);
    drainAll = drainAll || all;
    drain();
  }

  return {
    /**
     * Keep the plots for a new run instead of rebuilding them (20 uPlot
     * instances per run): forget the old data, show the old curves dimmed
     * until the new run's first update.
     */
    reset() {
      lastData = null;
      dirty.clear();
      container.classList.add('stale');
    },
    /**
     * Redraw from `acc` (anything with `histogram(key, bins)`) and the
     * summary: the charts on screen at once; with `all`, the others too, in
     * slices (`settled()` says when they are done).
     */
    update(acc, summary, bins = 40, { all = false } = {}) {
      lastData = { acc, summary, bins };
      container.classList.remove('stale');
      redraw({ all });
    },
    /** Resolves when every chart shows the last data drawn with `all`. */
    settled() {
      return draining || Promise.resolve();
    },
    /** The histograms last drawn, {edges, counts} per output (rad/s): what a pinned baseline keeps. */
    snapshot() {
      return new Map([...drawn].map(([k, v]) => [k, { edges: [...v.edges], counts: [...v.counts] }]));
    },
    /** A baseline's histograms (snapshot() of its run) drawn dashed on each plot; null: none. */
    setBaseline(hists) {
      baseline = hists || null;
      if (lastData) this.update(lastData.acc, lastData.summary, lastData.bins);
    },
    /** Exceedance thresholds ({KEY: value}, the core's histogramThresholds) drawn as a dashed line; null: none. */
    setThresholds(t) {
      thresholds = t && Object.keys(t).length ? t : null;
      for (const [key, c] of cards) {
        if (thresholds && key in thresholds) c.el.dataset.threshold = String(thresholds[key]);
        else delete c.el.dataset.threshold;
      }
      if (lastData) redraw({ all: true });
    },
    /** Interval bounds to draw as a whisker on each histogram (null: none). */
    setBounds(b) {
      bounds = b || null;
      if (lastData) redraw({ all: true });
    },
    setFreqUnit(unit) {
      freqUnit = unit;
      captions();
      if (lastData) redraw({ all: true });
    },
    destroy() {
      container.classList.remove('stale');
      if (io) io.disconnect();
      dirty.clear();
      lastData = null;
      if (ro) ro.disconnect();
      for (const c of cards.values()) if (c.u) c.u.destroy();
      cards.clear();
      replace(container);
    },
  };
}

/** The x range of a histogram, widened to show the interval bounds `b` (if any). */
function boundsRange(b, scale, min, max) {
  if (!b || !Number.isFinite(b.bound_lower) || !Number.isFinite(b.bound_upper)) return [min, max];
  const lo = Math.min(min, b.bound_lower * scale);
  const hi = Math.max(max, b.bound_upper * scale);
  const pad = (hi - lo) * 0.02;
  return [lo < min ? lo - pad : lo, hi > max ? hi + pad : hi];
}

/** An exceedance threshold as a dashed vertical line across the plot (when it lies within the x range). */
function drawThreshold(u, t, scale) {
  if (typeof t !== 'number' || !Number.isFinite(t)) return;
  const x = t * scale;
  if (x < u.scales.x.min || x > u.scales.x.max) return;
  const { ctx } = u;
  const px = u.valToPos(x, 'x', true);
  ctx.save();
  ctx.strokeStyle = OKABE_ITO.green || '#009E73';
  ctx.lineWidth = 2 * devicePixelRatio;
  ctx.setLineDash([5 * devicePixelRatio, 3 * devicePixelRatio]);
  ctx.beginPath();
  ctx.moveTo(px, u.bbox.top);
  ctx.lineTo(px, u.bbox.top + u.bbox.height);
  ctx.stroke();
  ctx.restore();
}

/** Interval bounds as a whisker near the top of the plot: |—————| from bound_lower to bound_upper. */
function drawBounds(u, b, scale) {
  if (!b) return;
  const { ctx } = u;
  const x0 = u.valToPos(b.bound_lower * scale, 'x', true);
  const x1 = u.valToPos(b.bound_upper * scale, 'x', true);
  const top = u.bbox.top;
  const y = top + 10 * devicePixelRatio;
  const cap = 7 * devicePixelRatio;
  ctx.save();
  ctx.strokeStyle = OKABE_ITO.black;
  ctx.lineWidth = 2 * devicePixelRatio;
  if (!b.vertex_exact) ctx.setLineDash([6 * devicePixelRatio, 4 * devicePixelRatio]);
  ctx.beginPath();
  ctx.moveTo(x0, y);
  ctx.lineTo(x1, y);
  ctx.stroke();
  ctx.setLineDash([]);
  ctx.beginPath();
  ctx.moveTo(x0, y - cap);
  ctx.lineTo(x0, y + cap);
  ctx.moveTo(x1, y - cap);
  ctx.lineTo(x1, y + cap);
  ctx.stroke();
  ctx.restore();
}

// ---- convergence ----------------------------------------------------------------------

/**
 * The running mean and std of one output against N with their 95 % intervals
 * (the core's Accumulator.trace, after each merged batch), live while a run
 * goes on: two charts, the output chosen in `select` (any output or r.m.s.;
 * by default the target's, else the first limit's, else body).
 */
export function createConvergenceView({ bindings, select, container, note }) {
  const all = [...bindings.outputInfo('exact'), ...bindings.rmsInfo()];
  for (const o of all) select.append(h('option', { value: o.key }, `${o.key}${o.unit && o.unit !== '–' ? ` (${o.unit})` : ''}`));
  select.value = 'body';
  let acc = null;
  let charts = [];
  let keyShown = null;
  function destroy() {
    for (const c of charts) c.u.destroy();
    charts = [];
    replace(container);
  }
  function build(key) {
    destroy();
    keyShown = key;
    const info = all.find((o) => o.key === key) || { key, unit: '' };
    const unit = info.unit && info.unit !== '–' ? ` (${info.unit})` : '';
    for (const what of ['mean', 'std']) {
      const el = h('div', { class: 'plot', role: 'img', 'aria-label': `running ${what} of ${key} against N`, 'data-stat': what });
      container.append(h('figure', { class: 'plot-card', 'data-key': key, 'data-stat': what }, h('figcaption', {}, `running ${what} of ${key}${unit}`), el));
      const u = new uPlot({
        width: Math.max(220, Math.floor(el.clientWidth) || 320),
        height: 200,
        legend: { show: false },
        cursor: { drag: { x: false, y: false } },
        scales: { x: { time: false } },
        series: [
          { label: 'N' },
          { label: `${what} − 1.96 se`, stroke: 'rgba(0,114,178,0.5)', width: 1, points: { show: false } },
          { label: `${what} + 1.96 se`, stroke: 'rgba(0,114,178,0.5)', width: 1, points: { show: false } },
          { label: what, stroke: OKABE_ITO.black, width: 2, points: { show: false } },
        ],
        bands: [{ series: [2, 1], fill: 'rgba(86,180,233,0.35)' }],
        axes: [axis('N (samples merged)', { values: tickValues, space: 70 }), axis(`${what}${unit}`, { size: 64, values: tickValues })],
      }, [[], [], [], []], el);
      charts.push({ what, u });
    }
  }
  function draw() {
    if (!acc) return;
    const key = select.value;
    let t;
    try {
      t = acc.trace(key);
    } catch (e) {
      // An accumulator freed since (a later run's): keep what is drawn.
      if (!(e && e.kind)) return;
      t = null;
    }
    if (!t) {
      note.textContent = `${key} is not an output of this run.`;
      destroy();
      keyShown = null;
      return;
    }
    if (keyShown !== key) build(key);
    for (const { what, u } of charts) {
      const nulls = (v) => v.map((x) => (x === null || x === undefined ? null : x));
      u.setData([t.samples, nulls(t[`${what}_lo`]), nulls(t[`${what}_hi`]), t[what]]);
    }
    container.dataset.points = String(t.samples.length);
    note.textContent = t.samples.length
      ? `After each batch of 1000 merged in order: the estimate (black) and its 95 % interval (shaded, ± 1.96 standard errors; the std's from the fourth moment). ${t.samples.length} point${t.samples.length === 1 ? '' : 's'}.`
      : '';
  }
  select.addEventListener('change', draw);
  return {
    /** A new run of `cfg`: its default output chosen, the charts emptied. */
    start(cfg) {
      acc = null;
      if (!cfg) return;
      const pick = cfg.target ? cfg.target.output : Object.keys(cfg.limits || {})[0] || (select.value || 'body');
      if (all.some((o) => o.key === pick)) select.value = pick;
      for (const { u } of charts) u.setData([[], [], [], []]);
      note.textContent = '';
    },
    /** Redraw from the accumulator (anything with `trace(key)`). */
    update(a) {
      acc = a;
      draw();
    },
    /** No running estimate (results restored from a file): say why. */
    clear(text) {
      acc = null;
      destroy();
      keyShown = null;
      note.textContent = text;
    },
  };
}

// ---- PSD ----------------------------------------------------------------------------

/**
 * The PSD axis's ticks: the powers of ten within [min, max] (the only ticks
 * its filter shows). uPlot's own log splits step through a table of powers
 * of ten found by float equality; below 1e-25 a step can miss it, the tick
 * rounds to 0 and the loop never ends ("Invalid array length"), and a
 * displacement PSD falls to ~1e-37 at 6000 rad/s (the body's as ω⁻¹⁰), so a
 * band that high drew no chart and threw on every redraw.
 */
const decadeSplits = (u2, axisIdx, min, max) => {
  if (!(min > 0 && max >= min)) return [];
  const out = [];
  for (let k = Math.ceil(Math.log10(min)); k <= Math.floor(Math.log10(max)); k += 1) out.push(Number(`1e${k}`));
  return out;
};

/** Log–log plot of one response's PSD: mean vehicle, median, 5–95 % band. */
export function createPsdPlot(container) {
  let u = null;
  let key = null;
  let withBase = false;
  let base = null; // a baseline's psdBand result: its mean vehicle drawn dashed
  const ro = observeWidth(container, () => (u ? [[container, u]] : []), 380);
  return {
    /** The PSDs of a pinned baseline (psdBand of its config), or null. Takes effect at the next show(). */
    setBaseline(psd) {
      base = psd || null;
    },
    show(psd, responseKey, info) {
      const r = psd.responses[responseKey];
      if (!r) return;
      const b = base && base.responses[responseKey];
      let data = [Array.from(psd.omega_rad_s), Array.from(r.p05), Array.from(r.p95), Array.from(r.p50), Array.from(r.mean_vehicle)];
      if (b) data = uPlot.join([data, [Array.from(base.omega_rad_s), Array.from(b.mean_vehicle)]]);
      if (u && key === responseKey && withBase === Boolean(b)) {
        u.setData(data);
        return;
      }
      if (u) u.destroy();
      key = responseKey;
      withBase = Boolean(b);
      const label = info ? info.label : responseKey;
      container.setAttribute('aria-label', `power spectral density of ${label}`);
      u = new uPlot({
        width: Math.max(300, Math.floor(container.clientWidth) || 640),
        height: 380,
        legend: { show: true, live: true },
        cursor: { drag: { x: true, y: false } },
        scales: { x: { time: false, distr: 3, log: 10, range: (u2, min, max) => [min, max] }, y: { distr: 3, log: 10 } },
        series: [
          { label: 'ω (rad/s)', value: (u2, v) => (v === null ? '—' : sig(v, 4)) },
          { label: '5 %', stroke: OKABE_ITO.sky, width: 1, spanGaps: true, points: { show: false }, value: (u2, v) => (v === null ? '—' : sig(v, 4)) },
          { label: '95 %', stroke: OKABE_ITO.sky, width: 1, spanGaps: true, points: { show: false }, value: (u2, v) => (v === null ? '—' : sig(v, 4)) },
          { label: 'median', stroke: OKABE_ITO.orange, width: 2, dash: [8, 5], spanGaps: true, points: { show: false }, value: (u2, v) => (v === null ? '—' : sig(v, 4)) },
          { label: 'mean vehicle', stroke: OKABE_ITO.black, width: 2.5, spanGaps: true, points: { show: false }, value: (u2, v) => (v === null ? '—' : sig(v, 4)) },
          ...(b ? [{ label: 'baseline: mean vehicle', stroke: OKABE_ITO.vermillion, width: 2.2, dash: [7, 5], spanGaps: true, points: { show: false }, value: (u2, v) => (v === null || v === undefined ? '—' : sig(v, 4)) }] : []),
        ],
        bands: [{ series: [2, 1], fill: 'rgba(86,180,233,0.30)' }],
        axes: [
          axis('ω (rad/s)', {
            values: logTickValues, space: 40, filter: decadesOnly(16, ['1', '2', '5']),
            grid: { stroke: '#e3e3e3', width: 1, filter: decadesOnly(100, ['1', '2', '5']) },
            ticks: { stroke: '#999', width: 1, filter: decadesOnly(100, ['1', '2', '5']) },
          }),
          axis(`PSD (${r.unit})`, {
            size: 70, values: logTickValues, space: 30, splits: decadeSplits, filter: decadesOnly(7),
            grid: { stroke: '#e3e3e3', width: 1, filter: decadesOnly(100) },
            ticks: { stroke: '#999', width: 1, filter: decadesOnly(100) },
          }),
        ],
      }, data, container);
    },
    destroy() {
      if (ro) ro.disconnect();
      if (u) u.destroy();
      u = null;
      replace(container);
    },
  };
}

// ---- mode shapes --------------------------------------------------------------------

const W = 340;
const H = 200;
const GROUND = 186;
const WHEEL_Y = 150;
const WHEEL_R = 15;
const BODY_Y = 70;
const AMP = 30; // pixels for the largest component of a mode

function zigzag(x, y0, y1, turns = 5, half = 7) {
  // A spring drawn between (x, y0) and (x, y1).
  const pts = [[x, y0]];
  const lead = (y1 - y0) * 0.15;
  pts.push([x, y0 + lead]);
  const step = (y1 - y0 - 2 * lead) / (2 * turns);
  for (let i = 0; i < 2 * turns; i += 1) pts.push([x + (i % 2 === 0 ? half : -half), y0 + lead + step * (i + 0.5)]);
  pts.push([x, y1 - lead], [x, y1]);
  return pts.map(([a, b]) => `${a.toFixed(1)},${b.toFixed(1)}`).join(' ');
}

function car(xr, xf, d, style) {
  // d: pixel offsets (down positive) of [body front, front wheel, body rear, rear wheel]
  const [bf, wf, br, wr] = d;
  const g = s('g', { class: style });
  g.append(
    s('line', { x1: xr, y1: BODY_Y + br, x2: xf, y2: BODY_Y + bf, class: 'body' }),
    s('polyline', { points: zigzag(xf, BODY_Y + bf + 5, WHEEL_Y + wf - WHEEL_R), class: 'spring' }),
    s('polyline', { points: zigzag(xr, BODY_Y + br + 5, WHEEL_Y + wr - WHEEL_R), class: 'spring' }),
    s('polyline', { points: zigzag(xf, WHEEL_Y + wf + WHEEL_R, GROUND, 3, 5), class: 'tyre' }),
    s('polyline', { points: zigzag(xr, WHEEL_Y + wr + WHEEL_R, GROUND, 3, 5), class: 'tyre' }),
    s('circle', { cx: xf, cy: WHEEL_Y + wf, r: WHEEL_R, class: 'wheel' }),
    s('circle', { cx: xr, cy: WHEEL_Y + wr, r: WHEEL_R, class: 'wheel' }),
  );
  return g;
}

/**
 * Draw the four mode shapes of the mean vehicle as half cars.
 * @param mv  meanVehicle(cfg): uses shapes_paper ([x_s1, x_u1, x_s2, x_u2] per
 *            mode), frequency_hz, omega_rad_s, zeta and parameters l1, l2.
 */
export function drawModeShapes(container, mv) {
  replace(container);
  const l1 = mv.parameters.l1;
  const l2 = mv.parameters.l2;
  const span = W - 90;
  const ppm = span / (l1 + l2);
  const xr = 45;
  const xf = xr + span;
  const xcg = xr + l2 * ppm;
  mv.shapes_paper.forEach((shape, j) => {
    const big = Math.max(...shape.map(Math.abs)) || 1;
    const k = AMP / big;
    const d = shape.map((v) => -v * k); // up is positive in the model, down in SVG
    const caption = h('figcaption', {},
      h('strong', {}, `Mode ${j + 1}`), ` · f = ${sig(mv.frequency_hz[j], 4)} Hz · ω = ${sig(mv.omega_rad_s[j], 5)} rad/s · ζ = ${sig(mv.zeta[j], 3)}`);
    const desc = `Mode ${j + 1} shape (x_s1, x_u1, x_s2, x_u2) = (${shape.map((v) => sig(v, 3)).join(', ')})`;
    const svg = s('svg', { viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': desc, class: 'mode-svg' },
      s('title', {}, desc),
      s('line', { x1: 10, y1: GROUND, x2: W - 10, y2: GROUND, class: 'ground' }),
      car(xr, xf, [0, 0, 0, 0], 'rest'),
      car(xr, xf, d, 'moved'),
      s('path', { d: `M${xcg - 6},${BODY_Y - 14} L${xcg + 6},${BODY_Y - 14} L${xcg},${BODY_Y - 6} Z`, class: 'cg' }),
      s('text', { x: xcg, y: BODY_Y - 18, 'text-anchor': 'middle', class: 'label' }, 'CG'),
      s('text', { x: xr, y: 24, 'text-anchor': 'middle', class: 'label' }, 'rear'),
      s('text', { x: xf, y: 24, 'text-anchor': 'middle', class: 'label' }, 'front'),
    );
    container.append(h('figure', { class: 'mode-card' }, caption, svg));
  });
  fitModeLabels(container);
  if (typeof ResizeObserver === 'function' && !modeLabelsWatched.has(container)) {
    modeLabelsWatched.add(container);
    new ResizeObserver(() => fitModeLabels(container)).observe(container);
  }
}

const modeLabelsWatched = new WeakSet();

/**
 * The mode shapes' labels (rear, front, CG) at 0.9 of the charts' text size
 * whatever width the drawings are shown at: their font size is in the
 * viewBox's units (W wide), so it is set from the drawn width (style.css
 * reads --mode-label), within what the drawing has room for.
 */
function fitModeLabels(container) {
  const svg = container.querySelector('.mode-svg');
  const w = svg ? svg.getBoundingClientRect().width : 0;
  if (!(w > 0)) return;
  const units = Math.min(30, Math.max(14, (0.9 * chartFontPx() * W) / w));
  container.style.setProperty('--mode-label', `${units.toFixed(1)}px`);
}



/** The mode cards' half car and its geometry, for the animated mode (modes.js). */
export const halfCarDrawing = { car, W, H, GROUND, BODY_Y, AMP };

// ---- speed sweep --------------------------------------------------------------------

/** The comfort bands' colours (as .band-0 … .band-5 in style.css), translucent behind the curves. */
const BAND_FILL = ['rgba(0,158,115,0.16)', 'rgba(86,180,233,0.18)', 'rgba(240,228,66,0.24)', 'rgba(230,159,0,0.18)', 'rgba(213,94,0,0.16)', 'rgba(204,121,167,0.18)'];

/** The ISO 2631-1 bands behind the curves: each from its lo to its hi (the top for the last), named at the left. */
function drawComfortBands(u, bands) {
  if (!bands) return;
  const { ctx } = u;
  const { left, top, width, height } = u.bbox;
  ctx.save();
  ctx.beginPath();
  ctx.rect(left, top, width, height);
  ctx.clip();
  ctx.font = `${Math.round(0.85 * chartFontPx() * devicePixelRatio)}px system-ui, sans-serif`;
  ctx.textBaseline = 'bottom';
  ctx.textAlign = 'left';
  bands.forEach((b, i) => {
    const y0 = u.valToPos(b.lo, 'y', true);
    const y1 = b.hi === null || b.hi === undefined ? top : u.valToPos(b.hi, 'y', true);
    ctx.fillStyle = BAND_FILL[i % BAND_FILL.length];
    ctx.fillRect(left, y1, width, y0 - y1);
    const yText = Math.min(y0, top + height) - 2 * devicePixelRatio;
    if (yText > top + 12 * devicePixelRatio && yText <= top + height) {
      ctx.fillStyle = '#444';
      ctx.fillText(b.reaction, left + 4 * devicePixelRatio, yText);
    }
  });
  ctx.restore();
}

/**
 * One chart per output of a speed sweep: its mean against speed with the
 * 5–95 % band of the vehicles, for `ride_av` the ISO 2631-1 comfort bands
 * behind. Charts are kept (setData) while their outputs stay.
 */
export function createSweepPlots(container) {
  const charts = new Map(); // key -> {el, plotEl, u, withBands}
  const ro = observeWidth(container, () => [...charts.values()].filter((c) => c.u).map((c) => [c.plotEl, c.u]), 260);
  const valueOf = (u, v) => (v === null || v === undefined ? '—' : sig(v, 4));
  return {
    /**
     * @param items [{key, label, unit, speeds, mean, p05, p95, bands}] in display order (bands: the
     *              comfort bands [{reaction, lo, hi}] of ride_av, or null)
     */
    show(items) {
      const keys = new Set(items.map((it) => it.key));
      for (const [key, c] of charts) {
        if (!keys.has(key)) {
          if (c.u) c.u.destroy();
          c.el.remove();
          charts.delete(key);
        }
      }
      for (const it of items) {
        let c = charts.get(it.key);
        const data = [it.speeds, it.p05, it.p95, it.mean];
        if (!c) {
          const plotEl = h('div', { class: 'plot', role: 'img', 'aria-label': `${it.label} against speed: mean and 5–95 % band` });
          const el = h('figure', { class: 'plot-card sweep-card', 'data-key': it.key },
            h('figcaption', {}, rich(it.label), it.unit && it.unit !== '–' ? `, ${it.unit}` : ''), plotEl);
          c = { el, plotEl, u: null, withBands: false };
          charts.set(it.key, c);
        }
        container.append(c.el); // in the order of `items`
        const withBands = Boolean(it.bands);
        if (c.u && c.withBands !== withBands) {
          c.u.destroy();
          c.u = null;
        }
        c.bands = it.bands;
        if (c.u) {
          c.u.setData(data);
          continue;
        }
        c.withBands = withBands;
        // The caption names the output; the axis gives its unit.
        const yLabel = it.unit && it.unit !== '–' ? it.unit : 'no unit';
        c.u = new uPlot({
          width: Math.max(260, Math.floor(c.plotEl.clientWidth) || 420),
          height: 260,
          legend: { show: true, live: true },
          cursor: { drag: { x: false, y: false } },
          scales: { x: { time: false }, y: { range: (u, min, max) => uPlot.rangeNum(min, max, 0.1, true) } },
          hooks: { drawClear: [(u) => drawComfortBands(u, c.bands)] },
          series: [
            { label: 'v (m/s)', value: valueOf },
            { label: '5 %', stroke: OKABE_ITO.sky, width: 1, points: { show: false }, value: valueOf },
            { label: '95 %', stroke: OKABE_ITO.sky, width: 1, points: { show: false }, value: valueOf },
            { label: 'mean', stroke: OKABE_ITO.black, width: 2.5, points: { show: true, size: 5 }, value: valueOf },
          ],
          bands: [{ series: [2, 1], fill: 'rgba(86,180,233,0.30)' }],
          axes: [axis('speed v (m/s)', { values: tickValues, space: 60 }), axis(yLabel, { size: 64, values: tickValues })],
        }, data, c.plotEl);
      }
    },
    clear() {
      for (const c of charts.values()) if (c.u) c.u.destroy();
      charts.clear();
      replace(container);
    },
    destroy() {
      if (ro) ro.disconnect();
      this.clear();
    },
  };
}
