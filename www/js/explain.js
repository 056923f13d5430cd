// The Explain tab: the paper's chain for the Calculator's mean vehicle with
// the numbers filled in (explain(config) in wasm = `halfcar explain --json`).
// This file only lays the document out: every number, equation and sentence
// comes from the core. It is rebuilt when the tab is shown and when the
// inputs change while it is shown; "how is this computed?" buttons
// (data-explain-step or data-explain-key) anywhere on the page open a step.

import { byId, h, replace, rich, labelCells } from './dom.js';
import { sig, message as messageOf } from './format.js';
import { attachGlossary } from './glossary.js';

/** A number as shown: six significant digits, the full value in the tooltip and in data-value. */
function num(v) {
  if (v === null || v === undefined) return h('td', { class: 'num', 'data-value': 'inf', title: 'infinite' }, '∞');
  return h('td', { class: 'num', 'data-value': String(v), title: String(v) }, sig(v, 6));
}

function renderTable(t) {
  // stack-narrow, labelCells: one card per row in a narrow column (a phone; style.css, dom.js).
  // A matrix or a short table stays a table (small type on a phone); a wide one becomes cards there.
  const narrowAs = t.columns.length > 5 ? 'stack-narrow' : 'small-narrow';
  const table = h('table', { class: `summary compact explain-table ${narrowAs}`, 'data-table': t.key },
    h('caption', {}, rich(t.caption)),
    h('thead', {}, h('tr', {}, t.columns.map((c) => h('th', { scope: 'col' }, rich(c))))),
    h('tbody', {}, t.rows.map((r) => h('tr', { 'data-key': r.key }, h('th', { scope: 'row' }, rich(r.label)), r.values.map(num)))));
  labelCells(table);
  return h('div', { class: 'table-scroll' }, table);
}

function renderStep(step, i, steps) {
  // One step at a time (issue 29: the six steps were 7 000 px at 1280x720); print shows them all.
  const prev = steps[i - 1];
  const next = steps[i + 1];
  const stepButton = (st, j, text) => h('button', { type: 'button', class: 'link', 'data-goto-step': st.id }, text(`${String.fromCharCode(97 + j)}. ${st.title}`));
  return h('section', { id: step.id, class: 'explain-step', tabindex: '-1', 'aria-labelledby': `${step.id}-h` },
    h('h3', { id: `${step.id}-h` }, `${String.fromCharCode(97 + i)}. ${step.title}`),
    h('div', { class: 'equation', role: 'math', 'aria-label': step.equations.join('; ') },
      step.equations.map((e) => h('div', { class: 'equation-line' }, e))),
    h('p', { class: 'meaning' }, step.meaning),
    step.facts.length ? h('dl', { class: 'explain-facts' }, step.facts.map((f) => [
      h('dt', {}, rich(f.label)),
      h('dd', { 'data-fact': f.key, 'data-value': String(f.value), title: String(f.value) }, `${sig(f.value, 6)}${f.unit ? ` ${f.unit}` : ''}`),
    ])) : null,
    step.tables.length ? h('div', { class: 'explain-tables' }, step.tables.map(renderTable)) : null,
    h('nav', { class: 'explain-step-nav', 'aria-label': 'Steps before and after' },
      prev ? stepButton(prev, i - 1, (t) => `← ${t}`) : h('span'),
      next ? stepButton(next, i + 1, (t) => `${t} →`) : h('span')));
}

/**
 * @param o.bindings    wasm bindings (explain, explainStepOf)
 * @param o.baseConfig  () => the Calculator's valid config, or null
 * @param o.tabs        createTabs(...) (select)
 */
export function createExplainView({ bindings, baseConfig, tabs }) {
  const view = byId('view-explain');
  // The "?" definitions of the page's terms (data-term marks in index.html), the core's words.
  const glossary = attachGlossary(bindings);
  let shownFor = null; // JSON of the config shown
  let doc = null;

  function render() {
    const cfg = baseConfig();
    if (!cfg) {
      byId('explain-inputs').textContent = 'The Calculator\'s inputs have errors: mend them there to see their explanation (the last one stays below).';
      return;
    }
    const key = JSON.stringify(cfg);
    if (key === shownFor) return;
    try {
      doc = bindings.explain(cfg);
    } catch (e) {
      byId('explain-inputs').textContent = `Cannot explain these inputs: ${messageOf(e)}`;
      return;
    }
    shownFor = key;
    byId('explain-inputs').textContent = `${doc.inputs} It follows the Calculator's inputs as typed.`;
    replace(byId('explain-toc'), h('ol', {}, doc.steps.map((st) => h('li', {},
      h('button', { type: 'button', class: 'link', id: `toc-${st.id}`, 'data-goto-step': st.id, 'aria-controls': st.id }, st.title)))));
    replace(byId('explain-steps'), doc.steps.map(renderStep));
    showStep(doc.steps.some((st) => st.id === current) ? current : doc.steps[0].id);
  }

  /** Show step `id` alone (the others hidden; print shows all), marked in the list of steps. */
  let current = null;
  function showStep(id) {
    current = id;
    for (const el of byId('explain-steps').querySelectorAll('.explain-step')) el.hidden = el.id !== id;
    for (const b of byId('explain-toc').querySelectorAll('[data-goto-step]')) {
      if (b.dataset.gotoStep === id) b.setAttribute('aria-current', 'step');
      else b.removeAttribute('aria-current');
    }
  }

  // Rebuilt whenever the panel becomes visible (a click, the arrow keys, or a link below).
  new MutationObserver(() => { if (!view.hidden) render(); }).observe(view, { attributes: true, attributeFilter: ['hidden'] });

  /** Switch to the Explain tab and move the focus to step `id`. */
  function open(id) {
    tabs.select('tab-explain');
    render();
    const el = document.getElementById(id);
    if (!el) return;
    showStep(id);
    el.focus({ preventScroll: true });
    el.scrollIntoView({ block: 'start' });
  }

  // "How is this computed?" buttons anywhere: data-explain-step names the step, data-explain-key a run output.
  document.addEventListener('click', (ev) => {
    const b = ev.target instanceof Element ? ev.target.closest('[data-explain-step], [data-explain-key]') : null;
    if (!b) return;
    ev.preventDefault();
    open(b.dataset.explainStep || bindings.explainStepOf(b.dataset.explainKey));
  });
  // In each table the "?" buttons are one Tab stop (roving tabindex): the first is reachable,
  // ArrowDown/ArrowUp (Home/End) move along the column, the one left takes the stop.
  const linksOf = (table) => [...table.querySelectorAll('.explain-link')];
  const entry = (table) => {
    const links = linksOf(table);
    if (links.length && !links.some((l) => l.tabIndex === 0)) links[0].tabIndex = 0;
  };
  const watched = ['results', 'mean-vehicle'].map((id) => document.getElementById(id)).filter(Boolean);
  const observer = new MutationObserver((records) => {
    for (const r of records) {
      for (const n of r.addedNodes) {
        if (n.nodeType !== 1) continue; // text updates of the cells
        const tables = n.matches('table') ? [n] : [...n.querySelectorAll('table')];
        tables.forEach(entry);
        const t = n.closest('table');
        if (t && n.querySelector('.explain-link')) entry(t);
      }
    }
  });
  for (const el of watched) {
    observer.observe(el, { childList: true, subtree: true });
    el.querySelectorAll('table').forEach(entry);
  }
  document.addEventListener('keydown', (ev) => {
    const b = ev.target instanceof Element && ev.target.matches('table .explain-link') ? ev.target : null;
    if (!b || !['ArrowDown', 'ArrowUp', 'Home', 'End'].includes(ev.key)) return;
    const links = linksOf(b.closest('table'));
    const i = links.indexOf(b);
    const j = { ArrowDown: Math.min(i + 1, links.length - 1), ArrowUp: Math.max(i - 1, 0), Home: 0, End: links.length - 1 }[ev.key];
    ev.preventDefault();
    links.forEach((l, k) => { l.tabIndex = k === j ? 0 : -1; });
    links[j].focus();
  });

  // The list of steps and each step's previous/next buttons show that step and move the focus to it.
  view.addEventListener('click', (ev) => {
    const b = ev.target instanceof Element ? ev.target.closest('[data-goto-step]') : null;
    if (!b) return;
    ev.preventDefault();
    open(b.dataset.gotoStep);
  });

  return {
    /** The inputs changed: rebuild now if the tab is shown, else when it is next shown. */
    showSettings() {
      if (!view.hidden) render();
    },
    open,
    /** Show the step holding `el` (the tests' and the layout's reveal), if it is one of Explain's. */
    reveal(el) {
      const step = el && el.closest ? el.closest('.explain-step') : null;
      if (step && step.hidden) showStep(step.id);
      return Boolean(step);
    },
    glossary,
    /** The document shown (for the tests), or null. */
    get document() { return doc; },
  };
}
