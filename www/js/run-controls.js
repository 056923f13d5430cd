// The Run and Cancel buttons, the progress bar and the progress line of a
// view while its job runs: one busy state for the Calculator, the Paper study
// and the Sensitivity view, the same progress line, the same words for a
// failure.

import { framePainter } from './dom.js';
import { int, duration, message as messageOf } from './format.js';

/** The reason a job stopped by its Cancel button gives (CancelledError's message). */
export const USER_CANCEL = 'cancelled by the user';

/** "1 200 / 10 000 samples · 8 000 samples/s · 1.1 s left", `seconds` into the job. */
export function progressLine(done, total, seconds, { unit = 'samples', perSecond = 'samples/s' } = {}) {
  const rate = seconds > 0 ? done / seconds : 0;
  const left = rate > 0 ? duration((total - done) / rate) : '—';
  return `${int(done)} / ${int(total)} ${unit} · ${rate > 0 ? int(rate) : '—'} ${perSecond} · ${left} left`;
}

/**
 * @param o.runBtn     the view's Run button, disabled while busy (null: not managed here)
 * @param o.cancelBtn  its Cancel button, enabled while busy; a click calls `onCancel(USER_CANCEL)`
 * @param o.progress   its <progress>
 * @param o.text       its progress line (a live region: aria-busy while busy)
 * @param o.onCancel   (reason) => void
 * @param o.home       where the focus goes when the job ends with it on Cancel (default runBtn): a
 *                     disabled Cancel would drop it to the page's start
 */
export function createRunControls({ runBtn = null, cancelBtn, progress, text, onCancel, home = runBtn }) {
  let busy = false;
  let t0 = 0; // when the job started
  let phaseT0 = 0; // when its current phase started (the bar and the time left are the phase's)

  function setBusy(on) {
    busy = on;
    const focused = document.activeElement === cancelBtn;
    if (runBtn) runBtn.disabled = on;
    cancelBtn.disabled = !on;
    if (!on && focused && home) home.focus();
    // Screen readers hold a busy live region's updates and read the final state.
    text.setAttribute('aria-busy', String(on));
  }

  const seconds = () => (performance.now() - t0) / 1000;
  const failed = (e) => `Failed: ${messageOf(e)}`;

  /** The line of a job that was cancelled (`cancelled(e)`: the view's words) or failed. */
  function ended(e, cancelled) {
    text.textContent = e && e.cancelled ? cancelled(e) : failed(e);
  }

  cancelBtn.addEventListener('click', () => onCancel(USER_CANCEL));

  return {
    get busy() { return busy; },
    setBusy,
    ended,
    /** Set the progress line. */
    say(line) { text.textContent = line; },
    /** The bar full and the line `line` (the job is done). */
    finish(line) {
      progress.value = progress.max;
      text.textContent = line;
    },
    /** Seconds since the job of `run` started. */
    seconds,
    /**
     * A new phase of the job (a job with several counts its work phase by
     * phase, so the bar and the time left never claim an end that is not
     * there): the bar at 0 of `max`, the rate measured from now.
     */
    phase(max) {
      progress.max = max;
      progress.value = 0;
      phaseT0 = performance.now();
    },
    /** The bar at `done` and the progress line of the current phase (`label: ` first, if given). */
    show(done, total, { label, ...units } = {}) {
      progress.value = done;
      const line = progressLine(done, total, (performance.now() - phaseT0) / 1000, units);
      text.textContent = label ? `${label}: ${line}` : line;
    },
    /** A frame painter (dom.js) of `paint` that paints only while busy. */
    painter(paint) {
      return framePainter(() => { if (busy) paint(); });
    },
    /**
     * The view's job: busy (Run disabled, Cancel enabled), the bar at 0 of
     * `max` and the clock started, until `body()` settles. Resolves to its
     * result; when it rejects, the line says so (`cancelled(e)` for a cancel),
     * the bar is put at `reached()` if given (the count the line states: the
     * painter paints only while busy, so the bar can be a few batches behind),
     * and the promise rejects with the error (an Error).
     */
    async run(max, body, { cancelled = (e) => `Cancelled (${e.message}).`, reached = null } = {}) {
      setBusy(true);
      t0 = performance.now();
      phaseT0 = t0;
      progress.max = max;
      progress.value = 0;
      try {
        return await body();
      } catch (e) {
        if (reached) progress.value = reached();
        ended(e, cancelled);
        throw e instanceof Error ? e : new Error(String(e));
      } finally {
        setBusy(false);
      }
    },
    /**
     * The Run button: `start(base)` with `baseConfig()`, or `missing` on the
     * line when the inputs have errors; a failure (not a cancel) is said on
     * the line, whether it came before or during the job.
     */
    onRun(baseConfig, missing, start) {
      runBtn.addEventListener('click', () => {
        const base = baseConfig();
        if (!base) {
          text.textContent = missing;
          return;
        }
        start(base).catch((e) => {
          if (!(e && e.cancelled)) text.textContent = failed(e);
        });
      });
    },
  };
}
