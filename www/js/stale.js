// Results that describe the inputs they were computed with, or say they do
// not: the Calculator's "Inputs changed since this run" and the same mark in
// the Paper study, Sensitivity, Speed sweep and Ride views. A view tells its
// mark the inputs of the results it shows (a key: the inputs its results
// depend on, as JSON); after every edit the mark compares them with the
// current inputs and, while they differ, dims the results (class `outdated`,
// style.css) and shows the view's note (a .stale-banner, text inside a live
// region, so it is read and announced, not only seen). Nothing is cleared:
// the results stay, with the settings line of the inputs they are of.
// A note may carry a button that puts the results' inputs back (as the
// Calculator's "Put this run's inputs back"): the view tells the mark, with
// the key, what to write back; only the inputs the results depend on change.

/** The key of some inputs: their JSON; null (or undefined) for no valid inputs. */
export function inputsKey(value) {
  return value === null || value === undefined ? null : JSON.stringify(value);
}

/**
 * `cfg` (the inputs a view's results were computed with) with the Calculator's run settings
 * `target` and `limits` of `current` (the form's config, null while not valid): the views that
 * ignore those put their inputs back without losing them. Without `current`, `cfg` as it is.
 */
export function withRunSettingsOf(cfg, current) {
  if (!current) return cfg;
  const { target: _t, limits: _l, ...rest } = cfg;
  return {
    ...rest,
    ...(current.target ? { target: current.target } : {}),
    ...(current.limits ? { limits: current.limits } : {}),
  };
}

/**
 * @param o.root     the element that dims (its class `outdated`)
 * @param o.banner   the note shown while the results are not of the current inputs
 * @param o.current  () => the key of the current inputs (inputsKey), null while they are not valid
 * @param o.putBack  optional {button, put, focus}: the note's button that puts the results' inputs
 *                   back; put(inputs) writes what set() was given with the key (the view's fields,
 *                   then the Calculator's form, whose validation updates the link and the views);
 *                   then the mark checks again and the focus goes to `focus` (the view's run button:
 *                   the button hides with its note)
 */
export function createStaleMark({ root, banner, current, putBack = null }) {
  let of = null; // the key of the inputs of the results shown; null: no results shown
  let inputs = null; // what putBack.put writes back for them
  let stale = false;

  if (putBack) {
    putBack.button.addEventListener('click', () => {
      if (of === null || inputs === null) return;
      putBack.put(inputs);
      if (!check() && putBack.focus) putBack.focus.focus();
    });
  }

  /** Compare the results' inputs with the current ones; returns whether the results are stale. */
  function check() {
    stale = of !== null && current() !== of;
    root.classList.toggle('outdated', stale);
    if (banner.hidden === stale) banner.hidden = !stale;
    return stale;
  }

  return {
    /**
     * The results shown are of the inputs `key` (null: no results shown, nothing is stale); `restore`:
     * what the note's button puts back (putBack.put's argument). Then check.
     */
    set(key, restore = null) {
      of = key;
      inputs = key === null ? null : restore;
      return check();
    },
    check,
    /** Whether results are shown (whose settings line is then theirs, not the current inputs'). */
    get showing() { return of !== null; },
    get stale() { return stale; },
  };
}
