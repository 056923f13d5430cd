// The "Vehicle preset" menu: the presets are complete configs from the core
// (wasm presets(): presets/*.json, compiled in). Choosing one fills the form
// as an imported config does (form.write: the URL hash, the link and the
// exports follow); it asks first only when the form holds inputs that are
// neither the page's defaults nor a preset, and "Undo preset" writes back the
// inputs it replaced, as long as the form still holds the preset (the hash
// is replaced, not pushed, so the browser's Back does not undo it).

import { h, byId, replace, rich } from './dom.js';

/**
 * @param o.bindings the wasm bindings (presets)
 * @param o.form     the form controller (createForm)
 * @param o.notice   (level, text) => void
 * @param o.confirm  (text) => boolean, asked before replacing edited inputs (window.confirm)
 * @returns {{sync(config): void, list: Array}}
 */
export function createPresets({ bindings, form, notice, confirm = (t) => window.confirm(t) }) {
  const list = bindings.presets();
  const select = byId('preset-select');
  const undo = byId('preset-undo');
  const summary = byId('preset-summary');
  const text = (cfg) => (cfg ? JSON.stringify(cfg) : '');
  const byText = new Map(list.map((p) => [text(p.config), p]));
  const defaultText = text(form.defaults);
  for (const p of list) select.append(h('option', { value: p.key }, p.title));
  byId('preset-row').hidden = false;
  /** The inputs a preset replaced (a valid config), for Undo; null when there is nothing to undo. */
  let previous = null;
  let loadedKey = '';
  let shownKey = '';

  function say(p) {
    replace(summary, p ? rich(p.summary) : '');
  }

  // The fieldset's legend names where the means come from: Table 1, the preset whose means they are, or
  // "as typed" once they are neither (it said "Table 1 of the paper" with the bus loaded).
  const legend = select.closest('fieldset') ? select.closest('fieldset').querySelector('legend') : null;
  const meansOf = (cfg) => (cfg && cfg.parameters ? JSON.stringify(Object.keys(cfg.parameters).sort().map((k) => [k, cfg.parameters[k].mean])) : '');
  const table1 = meansOf(form.defaults);
  function nameMeans(config) {
    if (!legend) return;
    const m = meansOf(config);
    const p = m && m !== table1 ? list.find((q) => q.key === loadedKey && meansOf(q.config) === m) || list.find((q) => meansOf(q.config) === m) : null;
    const source = m && m === table1 ? 'Table 1 of the paper' : p ? `the preset “${p.title}”` : 'as typed';
    legend.textContent = `Vehicle parameters (means: ${source})`;
    legend.dataset.means = m === table1 ? 'table1' : p ? p.key : 'typed';
  }

  /** The form's inputs changed (every validation): show the preset they are, if any. */
  function sync(config) {
    const p = config ? byText.get(text(config)) : null;
    shownKey = p ? p.key : '';
    select.value = shownKey;
    say(p);
    nameMeans(config);
    // Undo is offered while the form still holds the preset loaded: an edit after it keeps the edit.
    if (previous && shownKey !== loadedKey) {
      previous = null;
      undo.hidden = true;
    }
  }

  // The choice is read at its `input` event, before the form's own input listener validates and
  // sync() puts back the key the inputs still are.
  let picked = null;
  select.addEventListener('input', () => { picked = select.value; });
  select.addEventListener('change', () => {
    const key = picked !== null ? picked : select.value;
    picked = null;
    const p = list.find((q) => q.key === key);
    if (!p) {
      select.value = shownKey; // "your inputs" is not a choice: it is what the form holds
      return;
    }
    const current = form.current.config;
    const curText = text(current);
    const untouched = curText === defaultText || byText.has(curText);
    if (!untouched) {
      const q = current
        ? `Replace your inputs with the preset “${p.title}”? Undo preset brings them back.`
        : `Replace your inputs with the preset “${p.title}”? They have errors, so Undo preset cannot bring them back.`;
      if (!confirm(q)) {
        select.value = shownKey;
        return;
      }
    }
    previous = current;
    loadedKey = p.key;
    form.write(p.config);
    undo.hidden = !previous;
    notice('info', `Preset “${p.title}” loaded (${p.summary}). Press Run to sample it${previous ? '; Undo preset puts the previous inputs back' : ''}.`);
  });

  // The form's lock during a run disables the menu (a .lockable select); Undo follows it.
  new MutationObserver(() => { undo.disabled = select.disabled; }).observe(select, { attributes: true, attributeFilter: ['disabled'] });
  undo.addEventListener('click', () => {
    if (!previous || form.locked) return;
    form.write(previous);
    previous = null;
    undo.hidden = true;
    notice('info', 'The inputs before the preset are back.');
  });

  return { sync, list };
}
