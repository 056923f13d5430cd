// The Calculator's labelled model diagram: the half car drawn from the
// parameter means as typed (SVG), each of its twelve parameter symbols linked
// to its input row (hover or focus highlights both, a click or Enter on the
// symbol focuses the input). Geometry is to scale in l1 and l2 only; every
// other element is a symbol of fixed size. No numbers are computed here: the
// typed means are mapped to pixels (a scale factor and positions), nothing else.
//
// Conventions (src/model.rs, the paper's eqs. 1-6): z = [x_s, θ, x_u1, x_u2];
// x_s, x_u1, x_u2 and the road inputs x_r1, x_r2 positive upward; θ positive
// nose up (x_s1 = x_s + l1·θ), so counter-clockwise here with the front on the
// right, as in the mode shapes; wheel 1 is the front one.

import { s, byId, replace } from './dom.js';
import { numberOf } from './state.js';

const H = 300; // drawing height, px (the width follows the figure's)
const MIN_W = 300;
const MAX_W = 900;
const SIDE = 82; // room beside each axle for the wheel's coordinate and labels, px
const SIDE_NARROW = 62; // the same on a phone (drawings narrower than NARROW_W)
const NARROW_W = 420;
const DIM_LABEL_PX = 118; // room a length's label "l₁ = 1.271 m" needs (where it cannot be measured)
const DIM_GAP_PX = 10; // least gap between the two lengths' labels
const PRESENT_ZOOM = 1.3; // projector mode: everything of the drawing this much larger
/** Wheelbases up to this are drawn at one scale, so that cars of different length look it; longer ones shrink to fit. */
const REF_WHEELBASE_M = 3.2;
const Y = {
  dimText: 16, dim: 26, body: 70, bodyH: 26, wheel: 166, wheelH: 26, road: 252,
};
const NUMBER = new Intl.NumberFormat('en-US', { maximumSignificantDigits: 6 });
/** 28 000, 1.271, 0.05: for the labels (thin-space digit groups, as format.js's int). */
const shown = (v) => NUMBER.format(v).replace(/,/g, '\u202f');

/** The page's body text size, CSS px. */
const pageTextPx = () => parseFloat(getComputedStyle(document.body).fontSize) || 16;

/** What each symbol stands for in the drawing (its role; the meaning and unit come from parameterInfo). */
const COORDINATES = [
  ['x_s', 'x_s, body bounce at the centre of gravity, positive upward'],
  ['θ', 'θ, body pitch about the centre of gravity, positive nose up (counter-clockwise in this view, front on the right)'],
  ['x_u1', 'x_u1, front wheel displacement, positive upward'],
  ['x_u2', 'x_u2, rear wheel displacement, positive upward'],
  ['x_r1', 'x_r1, road displacement under the front wheel, positive upward'],
  ['x_r2', 'x_r2, road displacement under the rear wheel, positive upward'],
];

/** A symbol such as "k_s1" as SVG text with its subscript; `extra` follows it ("= 1.27 m"). */
function label(x, y, sym, { anchor = 'start', extra = '', cls = 'dg-label' } = {}) {
  const i = sym.indexOf('_');
  const t = s('text', { x, y, 'text-anchor': anchor, class: cls });
  if (i < 0) t.append(sym);
  else t.append(sym.slice(0, i), s('tspan', { class: 'dg-sub', dy: 4 }, sym.slice(i + 1)), s('tspan', { dy: -4 }, ''));
  if (extra) t.append(extra);
  return t;
}

/** A zigzag spring from (x, y0) down to (x, y1). */
function spring(x, y0, y1, turns = 4, half = 8) {
  const lead = (y1 - y0) * 0.18;
  const pts = [[x, y0], [x, y0 + lead]];
  const step = (y1 - y0 - 2 * lead) / (2 * turns);
  for (let i = 0; i < 2 * turns; i += 1) pts.push([x + (i % 2 === 0 ? half : -half), y0 + lead + step * (i + 0.5)]);
  pts.push([x, y1 - lead], [x, y1]);
  return s('polyline', { points: pts.map(([a, b]) => `${a.toFixed(1)},${b.toFixed(1)}`).join(' '), class: 'dg-spring' });
}

/** A dashpot from (x, y0) down to (x, y1): a cylinder open at the top and a piston rod from above. */
function damper(x, y0, y1, half = 8) {
  const mid = (y0 + y1) / 2;
  return s('g', { class: 'dg-damper' },
    s('line', { x1: x, y1: y0, x2: x, y2: mid - 6 }),
    s('line', { x1: x - half + 2, y1: mid - 6, x2: x + half - 2, y2: mid - 6 }),
    s('polyline', { points: `${x - half},${mid - 14} ${x - half},${mid + 10} ${x + half},${mid + 10} ${x + half},${mid - 14}` }),
    s('line', { x1: x, y1: mid + 10, x2: x, y2: y1 }));
}

/** A vertical arrow from y0 to y1 (the head at y1). */
function arrow(x, y0, y1, cls = 'dg-arrow') {
  const d = y1 < y0 ? 7 : -7;
  return s('g', { class: cls },
    s('line', { x1: x, y1: y0, x2: x, y2: y1 }),
    s('path', { d: `M${x - 4.5},${y1 + d} L${x},${y1} L${x + 4.5},${y1 + d} Z` }));
}

/**
 * The lengths' labels of `svg` (drawn centred on their spans, l2's left of l1's) moved apart
 * from the CG alike where they would overlap, just enough, then alike into the drawing's
 * width `W`: centred on its span when there is room, never over the other.
 */
function separateLengthLabels(svg, W) {
  const texts = ['l2', 'l1'].map((k) => svg.querySelector(`.dg-sym[data-key="${k}"] text`));
  let [x2, x1] = texts.map((t) => Number(t.getAttribute('x')));
  let [w2, w1] = texts.map((t) => t.getComputedTextLength());
  if (!(w2 > 0 && w1 > 0)) [w2, w1] = [DIM_LABEL_PX - DIM_GAP_PX, DIM_LABEL_PX - DIM_GAP_PX]; // not laid out
  const push = Math.max(0, ((w2 + w1) / 2 + DIM_GAP_PX - (x1 - x2)) / 2);
  [x2, x1] = [x2 - push, x1 + push];
  const left = Math.max(0, w2 / 2 - x2);
  const right = Math.max(0, x1 + w1 / 2 - W);
  [x2, x1] = [x2 + left - right, x1 + left - right];
  texts[0].setAttribute('x', x2.toFixed(1));
  texts[1].setAttribute('x', x1.toFixed(1));
}

/**
 * @param o.params   parameterInfo() (key, symbol, label, unit)
 * @param o.defaults the page's default config (the first drawing before any input is read)
 * @returns {{update(errors): void, redraw(): void, element: SVGElement}}
 */
export function createDiagram({ params, defaults }) {
  const figure = byId('model-diagram');
  const holder = byId('model-diagram-svg');
  const info = new Map(params.map((p) => [p.key, p]));
  /** The last valid mean of each parameter (what is drawn while its field holds an invalid value). */
  const good = new Map(params.map((p) => [p.key, defaults.parameters[p.key].mean]));
  const invalid = new Set();
  let errorsSeen = [];
  let frame = 0;
  const linked = { hover: null, focus: null, rowHover: null, rowFocus: null };
  /** The symbol that holds the drawing's one Tab stop (the last one moved to). */
  let current = 'ms';
  /** What the drawing shows (size, values, marks), to skip redrawing the same. */
  let drawnKey = null;

  const svg = s('svg', { class: 'dg-svg', tabindex: -1, role: 'group', 'aria-labelledby': 'dg-title', 'aria-describedby': 'dg-desc' });
  holder.append(svg);

  // ---- reading the means ------------------------------------------------------------
  function read() {
    const bad = new Set();
    for (const e of errorsSeen) {
      const m = /^parameters\.(\w+)(?:\.mean)?$/.exec(e.field || '');
      if (m && info.has(m[1])) bad.add(m[1]);
    }
    invalid.clear();
    for (const p of params) {
      const v = numberOf(byId(`p-${p.key}-mean`).value);
      if (bad.has(p.key) || v === undefined || !(v > 0) || !Number.isFinite(v)) invalid.add(p.key);
      else good.set(p.key, v);
    }
  }

  // ---- drawing ------------------------------------------------------------------------
  /** A parameter's symbol: a focusable group that names the parameter, its value and unit. */
  function symbolGroup(key, ...children) {
    const p = info.get(key);
    const bad = invalid.has(key);
    const value = `${shown(good.get(key))} ${p.unit}`;
    const name = `${p.symbol}, ${p.label}, ${value}${bad ? ' (the field holds an invalid value: the last valid one is drawn)' : ''}`;
    const g = s('g', {
      // One Tab stop for the whole drawing (roving tabindex): the arrow keys move between the symbols.
      class: `dg-sym${bad ? ' dg-invalid' : ''}`, 'data-key': key, tabindex: key === current ? 0 : -1, role: 'button', 'aria-label': name,
    }, s('title', {}, `${name}. Click to edit.`), ...children);
    return g;
  }

  function draw() {
    frame = 0;
    read();
    // Projector mode draws the same layout larger: a narrower drawing shown at the holder's width,
    // at least as much larger as the page's text (its labels' 12–16 px are of a 16 px page).
    const zoom = document.documentElement.classList.contains('present') ? Math.max(PRESENT_ZOOM, pageTextPx() / 16) : 1;
    const shownW = Math.floor(holder.clientWidth) || 460;
    const W = Math.max(MIN_W, Math.min(MAX_W, Math.floor(shownW / zoom)));
    // Unchanged values, marks and size (a Run, an edit of another field): the drawing stands.
    const key = JSON.stringify([W, zoom, [...good], [...invalid]]);
    if (key === drawnKey) return;
    drawnKey = key;
    const l1 = good.get('l1');
    const l2 = good.get('l2');
    const L = l1 + l2;
    const side = W < NARROW_W ? SIDE_NARROW : SIDE;
    const ppm = (W - 2 * side) / Math.max(L, REF_WHEELBASE_M); // px per metre: the only scale of the drawing
    const xr = W / 2 - (L * ppm) / 2; // rear axle (left)
    const xf = xr + L * ppm; // front axle (right)
    const xcg = xr + l2 * ppm;
    const bodyMid = Y.body + Y.bodyH / 2;
    const wheelTop = Y.wheel;
    const wheelBottom = Y.wheel + Y.wheelH;

    const axle = (x, i, outward) => {
      // outward: -1 on the rear (left) side, +1 on the front (right) side
      const sym = (k) => `${k}${i}`;
      const xs = x - 13;
      const xd = x + 13;
      return [
        symbolGroup(sym('ks'), spring(xs, Y.body + Y.bodyH, wheelTop),
          label(xs - 12, (Y.body + Y.bodyH + wheelTop) / 2 + 5, `k_s${i}`, { anchor: 'end' })),
        symbolGroup(sym('cs'), damper(xd, Y.body + Y.bodyH, wheelTop),
          label(xd + 12, (Y.body + Y.bodyH + wheelTop) / 2 + 5, `c_s${i}`)),
        symbolGroup(sym('mu'), s('rect', { x: x - 24, y: wheelTop, width: 48, height: Y.wheelH, rx: 5, class: 'dg-mass dg-wheel' }),
          label(x, wheelTop + 18, `m_u${i}`, { anchor: 'middle', cls: 'dg-label dg-on-mass' })),
        symbolGroup(sym('kt'), spring(x, wheelBottom, Y.road, 3, 7),
          label(x - 12 * outward, (wheelBottom + Y.road) / 2 + 5, `k_t${i}`, { anchor: outward > 0 ? 'end' : 'start' })),
        // The wheel's coordinate beside it and the road input under it, outward.
        s('g', { role: 'img', 'aria-label': COORDINATES[1 + i][1], class: 'dg-coord' },
          arrow(x + outward * 34, wheelBottom, wheelTop - 6),
          label(x + outward * 40, wheelTop + 4, `x_u${i}`, { anchor: outward > 0 ? 'start' : 'end' })),
        s('g', { role: 'img', 'aria-label': COORDINATES[3 + i][1], class: 'dg-coord' },
          arrow(x + outward * 20, Y.road + 22, Y.road + 2),
          label(x + outward * 27, Y.road + 22, `x_r${i}`, { anchor: outward > 0 ? 'start' : 'end' })),
      ];
    };

    // The pitch arrow: an arc about the CG from below right to above left, counter-clockwise (nose up).
    // Its ends at −35° and 115° as unit vectors (drawing constants: cos, sin of those angles).
    const r = 19;
    const [p0x, p0y] = [xcg + r * 0.81915, bodyMid + r * 0.57358];
    const [p1x, p1y] = [xcg - r * 0.42262, bodyMid - r * 0.90631];
    // The head: a triangle along the arc's tangent at its end, (−0.906, 0.423) on the screen, with normal (0.423, 0.906).
    const head = `M${(p1x - 3 * 0.906).toFixed(1)},${(p1y + 3 * 0.423).toFixed(1)} L${(p1x + 5 * 0.906 + 4.5 * 0.423).toFixed(1)},${(p1y - 5 * 0.423 + 4.5 * 0.906).toFixed(1)} L${(p1x + 5 * 0.906 - 4.5 * 0.423).toFixed(1)},${(p1y - 5 * 0.423 - 4.5 * 0.906).toFixed(1)} Z`;

    // Each length's label centred on its span (moved apart where the two would overlap: separateLengthLabels).
    const dim = (x0, x1, key, sym) => symbolGroup(key,
      s('line', { x1: x0, y1: Y.dim, x2: x1, y2: Y.dim, class: 'dg-dim' }),
      s('line', { x1: x0, y1: Y.dim - 6, x2: x0, y2: Y.dim + 6, class: 'dg-dim' }),
      s('line', { x1: x1, y1: Y.dim - 6, x2: x1, y2: Y.dim + 6, class: 'dg-dim' }),
      label((x0 + x1) / 2, Y.dimText, sym, { anchor: 'middle', extra: ` = ${shown(good.get(key))} m` }));

    const scaleBar = ppm >= 10 ? s('g', { class: 'dg-scale', 'aria-hidden': 'true' },
      s('line', { x1: 10, y1: H - 8, x2: 10 + ppm, y2: H - 8 }),
      s('line', { x1: 10, y1: H - 12, x2: 10, y2: H - 4 }),
      s('line', { x1: 10 + ppm, y1: H - 12, x2: 10 + ppm, y2: H - 4 }),
      s('text', { x: 14 + ppm, y: H - 4, class: 'dg-small' }, '1 m')) : null;

    replace(svg,
      s('title', { id: 'dg-title' }, 'The half-car model, drawn from the parameter means'),
      s('desc', { id: 'dg-desc' },
        `Side view, front on the right, to scale in l1 = ${shown(l1)} m and l2 = ${shown(l2)} m. `
        + 'The body (mass m_s, pitch inertia I_s about the centre of gravity) rests on the front suspension (spring k_s1, damper c_s1) '
        + 'and the rear one (k_s2, c_s2), each on its wheel (m_u1, m_u2), each wheel on its tyre (k_t1, k_t2) on the road. '
        + 'Coordinates: x_s, x_u1, x_u2 and the road inputs x_r1, x_r2 positive upward; θ positive nose up. '
        + 'Each parameter symbol is a button that moves to its input.'),
      // Road.
      s('line', { x1: 8, y1: Y.road, x2: W - 8, y2: Y.road, class: 'dg-road' }),
      s('path', { d: Array.from({ length: Math.floor((W - 16) / 12) }, (_, i) => `M${14 + i * 12},${Y.road} l-8,8`).join(' '), class: 'dg-hatch', 'aria-hidden': 'true' }),
      // Body, CG, m_s and I_s.
      symbolGroup('ms', s('rect', { x: xr - 6, y: Y.body, width: L * ppm + 12, height: Y.bodyH, rx: 6, class: 'dg-mass dg-body' }),
        label(xcg - 16, bodyMid + 6, 'm_s', { anchor: 'end', cls: 'dg-label dg-on-mass' })),
      s('g', { class: 'dg-cg', 'aria-hidden': 'true' },
        s('circle', { cx: xcg, cy: bodyMid, r: 7, class: 'dg-cg-ring' }),
        s('path', { d: `M${xcg},${bodyMid} L${xcg + 7},${bodyMid} A7,7 0 0 0 ${xcg},${bodyMid - 7} Z M${xcg},${bodyMid} L${xcg - 7},${bodyMid} A7,7 0 0 0 ${xcg},${bodyMid + 7} Z`, class: 'dg-cg-fill' })),
      symbolGroup('Is',
        s('path', { d: `M${p0x.toFixed(1)},${p0y.toFixed(1)} A${r},${r} 0 0 0 ${p1x.toFixed(1)},${p1y.toFixed(1)}`, class: 'dg-pitch' }),
        s('path', { d: head, class: 'dg-pitch-head' }),
        label(xcg + 22, Y.body - 6, 'I_s')),
      s('g', { role: 'img', 'aria-label': COORDINATES[1][1], class: 'dg-coord' }, label(xcg - 22, Y.body - 8, 'θ', { anchor: 'end' })),
      s('g', { role: 'img', 'aria-label': COORDINATES[0][1], class: 'dg-coord' },
        arrow(xcg, bodyMid - 8, Y.dim + 12), label(xcg + 5, Y.dim + 24, 'x_s')),
      // Geometry to scale.
      dim(xr, xcg, 'l2', 'l_2'),
      dim(xcg, xf, 'l1', 'l_1'),
      s('text', { x: xr - 10, y: bodyMid + 5, 'text-anchor': 'end', class: 'dg-small' }, 'rear'),
      s('text', { x: xf + 10, y: bodyMid + 5, class: 'dg-small' }, 'front'),
      ...axle(xf, 1, 1),
      ...axle(xr, 2, -1),
      scaleBar,
    );
    svg.setAttribute('viewBox', `0 0 ${W} ${H}`);
    svg.setAttribute('width', Math.round(W * zoom));
    svg.setAttribute('height', Math.round(H * zoom));
    separateLengthLabels(svg, W);
    svg.dataset.cgX = xcg.toFixed(2);
    figure.classList.toggle('dg-has-invalid', invalid.size > 0);
    showLinks();
  }

  function schedule() {
    if (!frame) frame = requestAnimationFrame(draw);
  }

  // ---- the links between symbols and input rows -----------------------------------------
  function showLinks() {
    const keys = new Set(Object.values(linked).filter(Boolean));
    for (const g of svg.querySelectorAll('.dg-sym')) g.classList.toggle('dg-active', keys.has(g.dataset.key));
    for (const tr of document.querySelectorAll('#param-rows tr[data-key]')) tr.classList.toggle('dg-linked', keys.has(tr.dataset.key));
  }
  const link = (which, key) => {
    linked[which] = key;
    showLinks();
  };
  const keyOf = (ev) => {
    const g = ev.target && ev.target.closest ? ev.target.closest('.dg-sym') : null;
    return g ? g.dataset.key : null;
  };
  svg.addEventListener('mouseover', (ev) => link('hover', keyOf(ev)));
  svg.addEventListener('mouseleave', () => link('hover', null));
  svg.addEventListener('focusin', (ev) => link('focus', keyOf(ev)));
  svg.addEventListener('focusout', () => link('focus', null));
  const edit = (key) => {
    const el = byId(`p-${key}-mean`);
    el.focus();
    el.select();
  };
  svg.addEventListener('click', (ev) => {
    const key = keyOf(ev);
    if (key) edit(key);
  });
  svg.addEventListener('keydown', (ev) => {
    const key = keyOf(ev);
    if (!key) return;
    if (ev.key === 'Enter' || ev.key === ' ') {
      ev.preventDefault();
      edit(key);
      return;
    }
    const syms = [...svg.querySelectorAll('.dg-sym')];
    const i = syms.findIndex((g) => g.dataset.key === key);
    const step = { ArrowRight: 1, ArrowDown: 1, ArrowLeft: -1, ArrowUp: -1 }[ev.key];
    const to = ev.key === 'Home' ? 0 : ev.key === 'End' ? syms.length - 1 : step ? (i + step + syms.length) % syms.length : -1;
    if (to < 0) return;
    ev.preventDefault();
    syms[i].setAttribute('tabindex', '-1');
    syms[to].setAttribute('tabindex', '0');
    current = syms[to].dataset.key;
    syms[to].focus();
  });
  const rows = byId('param-rows');
  const rowKey = (ev) => {
    const tr = ev.target && ev.target.closest ? ev.target.closest('tr[data-key]') : null;
    return tr ? tr.dataset.key : null;
  };
  rows.addEventListener('mouseover', (ev) => link('rowHover', rowKey(ev)));
  rows.addEventListener('mouseleave', () => link('rowHover', null));
  rows.addEventListener('focusin', (ev) => link('rowFocus', rowKey(ev)));
  rows.addEventListener('focusout', () => link('rowFocus', null));

  window.addEventListener('resize', schedule); // also projector mode toggled (present.js)
  if (typeof ResizeObserver === 'function') {
    let lastW = 0;
    new ResizeObserver(() => {
      const w = Math.floor(holder.clientWidth);
      if (w !== lastW) {
        lastW = w;
        schedule();
      }
    }).observe(holder);
  }
  figure.hidden = false;
  draw();

  return {
    /** After a validation of the form ({errors}): redraw in the next frame from the means as typed. */
    update(errors) {
      errorsSeen = errors || [];
      schedule();
    },
    redraw: schedule,
    element: svg,
  };
}
