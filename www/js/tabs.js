// The view tabs (Calculator, Paper study, Sensitivity): ARIA tabs whose
// panels are the elements their aria-controls name; a click, the arrow
// keys, Home or End select one (roving tabindex).

import { byId } from './dom.js';

/**
 * @param ids  the tab buttons' ids, in order
 * @returns {{select(id: string, o?: {focus?: boolean}): void}}
 */
export function createTabs(ids) {
  const tabs = ids.map(byId);

  function select(tab) {
    for (const t of tabs) {
      const on = t === tab;
      t.setAttribute('aria-selected', String(on));
      t.tabIndex = on ? 0 : -1;
      byId(t.getAttribute('aria-controls')).hidden = !on;
    }
  }

  tabs.forEach((t, i) => {
    t.addEventListener('click', () => select(t));
    t.addEventListener('keydown', (ev) => {
      const to = { ArrowRight: (i + 1) % tabs.length, ArrowLeft: (i + tabs.length - 1) % tabs.length, Home: 0, End: tabs.length - 1 }[ev.key];
      if (to === undefined) return;
      ev.preventDefault(); // Home and End would scroll the page
      const next = tabs[to];
      select(next);
      next.focus();
    });
  });

  return {
    /** Show the panel of tab `id` (and move the focus to the tab). */
    select(id, { focus = false } = {}) {
      const tab = byId(id);
      select(tab);
      if (focus) tab.focus();
    },
  };
}
