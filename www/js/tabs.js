// ARIA tabs: the page's views (Calculator, Modes, Paper study, …) and the
// Calculator's groups of inputs and of results. Each tab's panel is the
// element its aria-controls names; a click, the arrow keys, Home or End
// select one (roving tabindex). A selection fires `tabchange` on the tab
// list ({detail: {tab, panel}}, bubbling), so that other parts of the page
// (the notices, the diagram's place) follow the view shown.

import { byId } from './dom.js';

/**
 * @param ids  the tab buttons' ids, in order
 * @returns {{select(id: string, o?: {focus?: boolean}): void, readonly selected: string}}
 */
export function createTabs(ids) {
  const tabs = ids.map(byId);
  let current = tabs.find((t) => t.getAttribute('aria-selected') === 'true') || tabs[0];

  function select(tab) {
    const changed = tab !== current;
    current = tab;
    for (const t of tabs) {
      const on = t === tab;
      t.setAttribute('aria-selected', String(on));
      t.tabIndex = on ? 0 : -1;
      byId(t.getAttribute('aria-controls')).hidden = !on;
    }
    if (changed) {
      const panel = byId(tab.getAttribute('aria-controls'));
      tab.dispatchEvent(new CustomEvent('tabchange', { bubbles: true, detail: { tab: tab.id, panel: panel.id } }));
    }
  }

  tabs.forEach((t) => {
    t.addEventListener('click', () => select(t));
    t.addEventListener('keydown', (ev) => {
      // Among the tabs shown (projector mode hides the groups it empties).
      const shown = tabs.filter((x) => x === t || x.getClientRects().length > 0);
      const k = shown.indexOf(t);
      const to = { ArrowRight: (k + 1) % shown.length, ArrowLeft: (k + shown.length - 1) % shown.length, Home: 0, End: shown.length - 1 }[ev.key];
      if (to === undefined) return;
      ev.preventDefault(); // Home and End would scroll the page
      const next = shown[to];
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
    /** The selected tab's id. */
    get selected() { return current.id; },
  };
}
