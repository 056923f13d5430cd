// Results that describe the inputs they were computed with, or say they do
// not: the Calculator's "Inputs changed since this run" and the same mark in
// the Paper study, Sensitivity, Speed sweep and Ride views. A view tells its
// mark the inputs of the results it shows (a key: the inputs its results
// depend on, as JSON); after every edit the mark compares them with the
// current inputs and, while they differ, dims the results (class `outdated`,
// style.css) and shows the view's note (a .stale-banner, text inside a live
// region, so it is read and announced, not only seen). Nothing is cleared:
// the results stay, with the settings line of the inputs they are of.

/** The key of some inputs: their JSON; null (or undefined) for no valid inputs. */
export function inputsKey(value) {
  return value === null || value === undefined ? null : JSON.stringify(value);
}

/**
 * @param o.root     the element that dims (its class `outdated`)
 * @param o.banner   the note shown while the results are not of the current inputs
 * @param o.current  () => the key of the current inputs (inputsKey), null while they are not valid
 */
export function createStaleMark({ root, banner, current }) {
  let of = null; // the key of the inputs of the results shown; null: no results shown
  let stale = false;

  /** Compare the results' inputs with the current ones; returns whether the results are stale. */
  function check() {
    stale = of !== null && current() !== of;
    root.classList.toggle('outdated', stale);
    if (banner.hidden === stale) banner.hidden = !stale;
    return stale;
  }

  return {
    /** The results shown are of the inputs `key` (null: no results shown, nothing is stale); then check. */
    set(key) {
      of = key;
      return check();
    },
    check,
    /** Whether results are shown (whose settings line is then theirs, not the current inputs'). */
    get showing() { return of !== null; },
    get stale() { return stale; },
  };
}
