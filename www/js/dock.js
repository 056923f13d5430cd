// The Calculator's run dock (Run, Cancel, the progress, always in view at
// the bottom of the window): what blocks a run, summarised beside Run with a
// link to each field; a refused Run moves the focus to the first bad field;
// Ctrl+Enter (⌘+Enter) runs from anywhere in the Calculator; "Skip to Run".

import { h, byId, replace, rich } from './dom.js';
import { fieldLabel } from './words.js';

/**
 * @param o.params     parameterInfo()
 * @param o.isCalc     () => whether the Calculator view is shown
 * @param o.reveal     (el) => show the group of inputs holding `el` (layout.js)
 * @returns {{show(errors): void, refuse(errors): void}}
 */
export function createDock({ params, isCalc, reveal = () => {} }) {
  const box = byId('error-summary');
  const run = byId('run');
  const formEl = byId('config-form');
  const dock = byId('run-dock');
  // The dock's height, for the inputs pane above it (it scrolls within the window less the dock).
  if (typeof ResizeObserver !== 'undefined') {
    new ResizeObserver(() => {
      if (dock.offsetHeight > 0) document.documentElement.style.setProperty('--dock-h', `${dock.offsetHeight}px`);
    }).observe(dock);
  }

  /** The errors in the order of their fields on the page (the first one is the first to fix). */
  function inPageOrder(errors) {
    const at = (e) => (e.input && document.getElementById(e.input)) || byId('form-error');
    return [...errors].sort((a, b) => (at(a) === at(b) ? 0 : at(a).compareDocumentPosition(at(b)) & Node.DOCUMENT_POSITION_FOLLOWING ? -1 : 1));
  }

  /** Focus (and bring into view) the input of an error. */
  function focusField(e) {
    const el = e.input ? document.getElementById(e.input) : null;
    const target = el || (e.field === 'method' ? document.querySelector('input[name="method"]:checked') : null) || byId('form-error');
    if (target.tabIndex < 0 && !/^(INPUT|SELECT|BUTTON|TEXTAREA)$/.test(target.tagName)) target.tabIndex = -1;
    reveal(target); // its group of inputs (and, on a phone, the inputs pane) first
    target.scrollIntoView({ block: 'center' });
    target.focus({ preventScroll: true });
  }

  /** The errors of the form, one entry per field, beside Run. */
  function show(errors) {
    run.setAttribute('aria-disabled', String(errors.length > 0));
    if (!errors.length) {
      box.hidden = true;
      replace(box);
      return;
    }
    const seen = new Map();
    for (const e of inPageOrder(errors)) if (!seen.has(e.field)) seen.set(e.field, e);
    const list = [...seen.values()];
    replace(box,
      h('strong', {}, list.length === 1 ? 'Run needs one input fixed:' : `Run needs ${list.length} inputs fixed:`),
      list.map((e) => h('button', { type: 'button', class: 'link', 'data-field': e.field, title: e.message, onclick: () => focusField(e) }, rich(fieldLabel(e.field, params)))));
    box.hidden = false;
  }

  /** Run was pressed with errors: say so beside Run and move the focus to the first one. */
  function refuse(errors) {
    show(errors);
    byId('progress-text').textContent = `Not run: ${errors.length === 1 ? 'an input needs' : 'some inputs need'} fixing (listed below; the first one has the focus).`;
    if (errors.length) focusField(inPageOrder(errors)[0]);
  }

  // Ctrl+Enter or ⌘+Enter anywhere in the Calculator: Run (the form's submit, with its checks).
  document.addEventListener('keydown', (ev) => {
    if (ev.key !== 'Enter' || !(ev.ctrlKey || ev.metaKey) || ev.altKey || !isCalc()) return;
    ev.preventDefault();
    formEl.requestSubmit(run);
  });
  // "Skip to Run": the focus on Run, the address bar left as it is (it holds the inputs).
  byId('skip-run').addEventListener('click', (ev) => {
    ev.preventDefault();
    run.focus();
  });
  return { show, refuse };
}
