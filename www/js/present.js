// Projector mode: a `present` class on the page (style.css: larger type, high
// contrast, thicker lines, only the essential controls) and a line-width
// factor for the charts (plots.js). Toggled by the header's "Projector" button
// (aria-pressed) and by `?present` in the address (the query, not the hash);
// the button keeps the address in step, so a reload (or a copied link) keeps
// the choice through `?present` and nothing else (nothing is stored).

import { byId } from './dom.js';
import { setLineWidthFactor } from './plots.js';

/** Chart lines and axes are this much wider in projector mode. */
const LINE_FACTOR = 2;

/** Whether a query string ("?a=1&present") asks for projector mode. */
export function presentIn(search) {
  return String(search || '').replace(/^\?/, '').split('&').some((part) => part.split('=')[0] === 'present');
}

/** The query string `search` with `present` set or removed, the other parameters kept in order. */
export function withPresent(search, on) {
  const parts = String(search || '').replace(/^\?/, '').split('&').filter((part) => part && part.split('=')[0] !== 'present');
  if (on) parts.push('present');
  return parts.length ? `?${parts.join('&')}` : '';
}

/** @returns {{set(on): void, get on(): boolean}} */
export function createPresent() {
  const button = byId('present-toggle');
  let on = false;
  let first = true;

  function set(value, { keepUrl = false } = {}) {
    on = Boolean(value);
    document.documentElement.classList.toggle('present', on);
    button.setAttribute('aria-pressed', String(on));
    if (!keepUrl) {
      const search = withPresent(location.search, on);
      if (search !== location.search) {
        try {
          history.replaceState(history.state, '', `${location.pathname}${search}${location.hash}`);
        } catch (_) {
          // A browser that refuses to rewrite a file:// address: the mode still applies, only the address does not say it.
        }
      }
    }
    // The new type's style and layout are this task's work; the charts' new line widths (plots.js:
    // those on screen, one per task) and the diagram's redraw (on 'resize', for its new width) come
    // after the frame that shows it. The first call (?present) sets the widths before any chart exists.
    if (first) {
      setLineWidthFactor(on ? LINE_FACTOR : 1);
      return;
    }
    requestAnimationFrame(() => setTimeout(() => {
      setLineWidthFactor(on ? LINE_FACTOR : 1);
      window.dispatchEvent(new Event('resize'));
    }, 0));
  }

  button.addEventListener('click', () => set(!on));
  set(presentIn(location.search), { keepUrl: true });
  first = false;
  return {
    set,
    get on() { return on; },
  };
}
