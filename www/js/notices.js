// Notices: short messages above the views (a link loaded, a worker
// restarted, a failure). One at a time: a new notice replaces the one shown.
// Each belongs to a view (given, or the view shown when it is raised) and is
// shown only there: leaving the view removes an info notice and hides a
// warning or an error until the view is back. An info notice also goes by
// itself after INFO_MS. A notice of every view (`view: '*'`) stays anywhere.

import { h } from './dom.js';

/** How long an info notice ("Link copied", "Preset loaded") stays, ms. */
export const INFO_MS = 15000;

/** The id of the view shown (the header's tab panels), or ''. */
function viewShown() {
  const v = document.querySelector('main > .view[role="tabpanel"]:not([hidden])');
  return v ? v.id : '';
}

/**
 * @param container  the element the notice goes in (#notices)
 * @returns {(level: 'info'|'warn'|'error', text: string, o?: {sticky?: boolean, view?: string}) => HTMLElement}
 *          shows a notice; a sticky one has no dismiss button and does not go by itself
 */
export function createNotices(container) {
  let timer = null;

  function clear() {
    clearTimeout(timer);
    container.replaceChildren();
  }

  // The view changed (tabs.js): the notice follows the rule above.
  let shown = viewShown();
  document.addEventListener('tabchange', (ev) => {
    if (!ev.target.closest || !ev.target.closest('.site-header')) return;
    const left = shown;
    shown = ev.detail.panel;
    const p = container.firstElementChild;
    if (!p || p.dataset.view === '*') return;
    if (p.dataset.view === left && p.dataset.level === 'info') clear();
    else p.hidden = p.dataset.view !== shown;
  });

  return function notice(level, text, { sticky = false, view = viewShown() } = {}) {
    const p = h('p', { class: `notice notice-${level}`, role: level === 'error' ? 'alert' : 'status', 'data-view': view || '*', 'data-level': level }, h('span', {}, text));
    if (!sticky) {
      p.append(h('button', { type: 'button', class: 'dismiss', 'aria-label': 'dismiss this notice', onclick: clear }, '×'));
    }
    p.hidden = p.dataset.view !== '*' && p.dataset.view !== viewShown();
    clear();
    container.append(p);
    if (level === 'info' && !sticky) timer = setTimeout(() => { if (p.isConnected) clear(); }, INFO_MS);
    return p;
  };
}
