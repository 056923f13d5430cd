// The inputs in the URL hash (#config=…): the address bar always holds the
// valid inputs (replaced, no history entry), a link with a config fills the
// form, at start and when the hash changes. Reading and writing the hash
// itself is state.js's (hashOf, configFromHash).

import { configFromHash, hashOf, recoverLink, HASH_PREFIX } from './state.js';

const CALC = { view: 'view-calc' };

/**
 * @param o.bindings  the wasm bindings (configFromHash validates through the core)
 * @param o.form      the form controller (createForm)
 * @param o.notice    (level, text, o) => void (notices.js; these concern the Calculator's inputs, whichever view is shown)
 * @returns {{show(config): void, start(): void}}
 */
export function createHashLink({ bindings, form, notice }) {
  function load() {
    // A fragment naming an element of the page (the skip link's #main) is
    // in-page navigation, not a configuration.
    if (location.hash.length > 1 && document.getElementById(location.hash.slice(1))) return false;
    const r = configFromHash(location.hash, bindings);
    if (!r) return false;
    if (r.error) {
      const back = recoverLink(r, bindings);
      if (back) {
        form.write(back.config);
        // Every value the link gave is at a field; were none of its errors shown there, the notice says it.
        const { errors } = form.putInvalid(back.invalid);
        notice('warn', errors.length
          ? 'Inputs loaded from the link, with errors: see the messages at their fields.'
          : `Inputs loaded from the link, but its error is at no field: ${r.error}.`, CALC);
        return true;
      }
      notice('error', `The link was not loaded: ${r.error}. The inputs keep their values.`, CALC);
      return false;
    }
    form.write(r.config);
    notice('info', 'Inputs loaded from the link. Press Run to reproduce the run.', CALC);
    return true;
  }

  window.addEventListener('hashchange', () => {
    if (form.current.config && location.hash === hashOf(form.current.config)) return;
    if (location.hash.startsWith(HASH_PREFIX) || location.hash.length > 1) load();
  });

  return {
    /** The address bar reproduces `config` (a valid config; replaced, no history entry). */
    show(config) {
      const hash = hashOf(config);
      if (location.hash !== hash) history.replaceState(null, '', hash);
    },
    /** Fill the form: the defaults, then the config of the link the page was opened with, if any. */
    start() {
      const initial = location.hash; // read before the form writes its own
      form.write(form.defaults);
      if (initial) {
        history.replaceState(null, '', initial);
        load();
      }
    },
  };
}
