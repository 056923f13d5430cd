// Notices: short messages above the views (a link loaded, a worker
// restarted, a failure), the newest at the bottom, at most MAX_NOTICES.

import { h } from './dom.js';

const MAX_NOTICES = 6;

/**
 * @param container  the element the notices go in (#notices)
 * @returns {(level: 'info'|'warn'|'error', text: string, o?: {sticky?: boolean}) => HTMLElement}
 *          shows a notice; a sticky one has no dismiss button
 */
export function createNotices(container) {
  return function notice(level, text, { sticky = false } = {}) {
    const p = h('p', { class: `notice notice-${level}`, role: level === 'error' ? 'alert' : 'status' }, h('span', {}, text));
    if (!sticky) {
      p.append(h('button', { type: 'button', class: 'dismiss', 'aria-label': 'dismiss this notice', onclick: () => p.remove() }, '×'));
    }
    container.append(p);
    while (container.children.length > MAX_NOTICES) container.firstElementChild.remove();
    return p;
  };
}
