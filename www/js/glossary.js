// Plain definitions of the page's terms (mean square, r.m.s., CoV, PSD, the
// band) where they first appear: an element marked data-term="KEY" (several
// keys space-separated) gets a "?" button per term that shows or hides the
// core's definition beside it (a toggletip: aria-expanded on the button, the
// text in a live region so a screen reader reads it when it opens). The
// words are the core's glossary(), the same the reports' "Terms" define.

import { h, rich } from './dom.js';

/** Elements that hold their buttons after them rather than inside (inline words, not containers). */
const AFTER = new Set(['ABBR', 'CODE', 'SPAN', 'SUB']);

/**
 * @param bindings  wasm bindings (glossary)
 * @param root      where to look for data-term marks
 * @returns {{terms: Map, open(key): void}}
 */
export function attachGlossary(bindings, root = document) {
  const terms = new Map(bindings.glossary().map((t) => [t.key, t]));
  let n = 0;
  const buttons = [];
  function show(btn, tip, on) {
    btn.setAttribute('aria-expanded', String(on));
    tip.hidden = !on;
    // Filled when shown, so that the live region announces it.
    if (on) tip.replaceChildren(h('strong', {}, `${btn.dataset.termName}: `), rich(terms.get(btn.dataset.termKey).definition));
    else tip.replaceChildren();
  }
  for (const el of root.querySelectorAll('[data-term]')) {
    if (el.dataset.termAttached) continue;
    el.dataset.termAttached = 'true';
    const made = [];
    for (const key of el.dataset.term.split(/\s+/)) {
      const t = terms.get(key);
      if (!t) continue;
      const id = `term-tip-${key}-${n++}`;
      const tip = h('span', { id, class: 'term-tip', role: 'status', hidden: true });
      const btn = h('button', {
        type: 'button', class: 'term-link', 'aria-expanded': 'false', 'aria-controls': id,
        'aria-label': `What is “${t.term}”?`, title: `What is “${t.term}”?`, 'data-term-key': key, 'data-term-name': t.term,
      }, '?');
      btn.addEventListener('click', (ev) => {
        ev.preventDefault(); // a button inside a legend or a label must not act on its field
        ev.stopPropagation();
        show(btn, tip, btn.getAttribute('aria-expanded') !== 'true');
      });
      btn.addEventListener('keydown', (ev) => {
        if (ev.key === 'Escape' && btn.getAttribute('aria-expanded') === 'true') {
          ev.stopPropagation();
          show(btn, tip, false);
        }
      });
      buttons.push(btn);
      made.push(' ', btn, tip);
    }
    if (AFTER.has(el.tagName)) el.after(...made);
    else el.append(...made);
  }
  return {
    terms,
    /** Open the first "?" of term `key` (for links from elsewhere). */
    open(key) {
      const b = buttons.find((x) => x.dataset.termKey === key);
      if (b) show(b, document.getElementById(b.getAttribute('aria-controls')), true);
    },
  };
}
