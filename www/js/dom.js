// DOM helpers. Every piece of data reaches the page as text (createTextNode /
// textContent), never as HTML, so nothing from a config, a URL or a file can
// inject markup.

/** Create an element: h('td', {class: 'num', 'data-key': k}, 'text', childNode). */
export function h(tag, attrs = {}, ...children) {
  const ns = attrs && attrs.ns;
  const el = ns ? document.createElementNS(ns, tag) : document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === 'ns' || v === undefined || v === null || v === false) continue;
    if (k === 'text') el.textContent = String(v);
    else if (k.startsWith('on') && typeof v === 'function') el.addEventListener(k.slice(2), v);
    else el.setAttribute(k, v === true ? '' : String(v));
  }
  append(el, children);
  return el;
}

function append(el, children) {
  for (const c of children) {
    if (c === undefined || c === null || c === false) continue;
    if (Array.isArray(c)) append(el, c);
    else el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
}

export const SVG_NS = 'http://www.w3.org/2000/svg';

/** An SVG element. */
export function s(tag, attrs = {}, ...children) {
  return h(tag, { ...attrs, ns: SVG_NS }, ...children);
}

/** Replace all children of `el`. */
export function replace(el, ...children) {
  el.replaceChildren();
  append(el, children);
}

/**
 * A symbol such as "m_s", "k_t1" or "x_s1" as a fragment with a subscript
 * (m<sub>s</sub>). Text only.
 */
export function symbol(text) {
  const str = String(text);
  const i = str.indexOf('_');
  const frag = document.createDocumentFragment();
  if (i < 0) {
    frag.append(str);
    return frag;
  }
  frag.append(str.slice(0, i));
  frag.append(h('sub', {}, str.slice(i + 1).replace(/[{}]/g, '')));
  return frag;
}

/**
 * Text in which identifiers such as x_s1, k_t1 or ω_d get their subscript
 * (x<sub>s1</sub>). Text only.
 */
export function rich(text) {
  const frag = document.createDocumentFragment();
  const re = /([A-Za-zωζθλ])_([A-Za-z0-9]+)/g;
  const str = String(text);
  let last = 0;
  for (let m = re.exec(str); m; m = re.exec(str)) {
    frag.append(str.slice(last, m.index) + m[1]);
    frag.append(h('sub', {}, m[2]));
    last = m.index + m[0].length;
  }
  frag.append(str.slice(last));
  return frag;
}

/** Element by id (throws if the page lacks it: a wiring bug, not user input). */
export function byId(id) {
  const el = document.getElementById(id);
  if (!el) throw new Error(`page element #${id} is missing`);
  return el;
}

/** Offer `text` as a file download. */
export function download(filename, text, type = 'application/json') {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = h('a', { href: url, download: filename, hidden: true });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** Progress is repainted at most this often during a run (ms). */
export const PROGRESS_INTERVAL_MS = 100;

/**
 * A request function that calls `paint()` in an animation frame, at most
 * every `intervalMs`, however often it is requested (once per batch). Each
 * repaint of a progress bar and its text cost about 4 ms of style, layout and
 * paint on the main thread (trace of a 10⁶-sample run), which on a 2-core
 * machine is taken from the workers; ten a second show progress as well.
 */
export function framePainter(paint, intervalMs = PROGRESS_INTERVAL_MS) {
  let queued = false;
  let last = -Infinity;
  const onFrame = () => {
    queued = false;
    last = performance.now();
    paint();
  };
  return function request() {
    if (queued) return;
    queued = true;
    const wait = last + intervalMs - performance.now();
    if (wait > 0) setTimeout(() => requestAnimationFrame(onFrame), wait);
    else requestAnimationFrame(onFrame);
  };
}

/** Set `el`'s text only if it differs: an element whose text is unchanged is not laid out again. */
export function setText(el, text) {
  if (el.textContent !== text) el.textContent = text;
}

/** Unicode subscripts, for a label that cannot hold a <sub> (an attribute, CSS generated content). */
const SUBSCRIPT = Object.fromEntries([...'0123456789aehijklmnoprstuvx+−-()'].map((c, i) => [c, [...'₀₁₂₃₄₅₆₇₈₉ₐₑₕᵢⱼₖₗₘₙₒₚᵣₛₜᵤᵥₓ₊₋₋₍₎'][i]]));

/** An element's text with its <sub> parts as Unicode subscripts where every character has one (x<sub>s1</sub> → xₛ₁). */
export function plainText(el) {
  let out = '';
  for (const n of el.childNodes) {
    if (n.nodeType === 3) out += n.nodeValue;
    else if (n.nodeType === 1 && n.tagName === 'SUB') {
      const t = n.textContent;
      out += [...t].every((c) => SUBSCRIPT[c]) ? [...t].map((c) => SUBSCRIPT[c]).join('') : t;
    } else if (n.nodeType === 1) out += plainText(n);
  }
  return out;
}

/**
 * Each data cell of `table` gets its column's header text as data-label:
 * where the table is stacked into one card per row (a narrow screen,
 * style.css), the label is shown above the value. The header row stays for
 * screen readers and wide screens.
 */
export function labelCells(table) {
  const head = table.tHead && table.tHead.rows[0];
  if (!head) return;
  const labels = [];
  for (const c of head.cells) for (let k = 0; k < c.colSpan; k += 1) labels.push(plainText(c).trim());
  for (const body of table.tBodies) {
    for (const row of body.rows) {
      let col = 0;
      for (const c of row.cells) {
        if (c.tagName === 'TD' && c.colSpan === 1 && labels[col]) c.dataset.label = labels[col];
        col += c.colSpan;
      }
    }
  }
}
