// The Calculator's "Mean vehicle" section: the deterministic analysis of the
// current inputs' mean values (meanVehicle: modes, mode shapes, mean squares,
// the matrices of eq. 8), redrawn shortly after the inputs change.

import { byId } from './dom.js';
import { message as messageOf } from './format.js';
import { drawModeShapes } from './plots.js';
import { renderMatrices, renderMeanTables } from './results.js';
import { createModeAnimation } from './modes.js';

const DELAY_MS = 120; // after the last change of the inputs

/** @param bindings  the wasm bindings (meanVehicle, responseInfo) */
export function createMeanVehicleView(bindings) {
  const responses = bindings.responseInfo();
  const status = byId('mean-status');
  const animation = createModeAnimation(bindings);
  let timer = null;
  let drawn = null; // the config (as JSON) of the last drawing
  let said = 'Deterministic analysis of the mean values (no sampling).';
  let extra = '';
  const say = (text) => {
    said = text;
    status.textContent = extra ? `${text} ${extra}` : text;
  };

  function draw(config) {
    try {
      const mv = bindings.meanVehicle(config);
      drawModeShapes(byId('mode-shapes'), mv);
      renderMeanTables(byId('mean-tables'), mv, responses);
      renderMatrices(byId('matrices'), mv);
      animation.show(config);
      say('Deterministic analysis of the mean values (no sampling).');
    } catch (e) {
      say(`Mean vehicle: ${messageOf(e)}`);
    }
  }

  return {
    animation,
    /** The mean vehicle of `config` (a valid config), drawn DELAY_MS after the last call. */
    show(config) {
      // The same inputs as drawn (a Run, a re-validation): nothing to redo, and nothing to put in the
      // frame that starts a run (the drawing and the mode animation's frames cost tens of ms).
      // N, seed, sampling, target and limits do not change the mean vehicle.
      const { samples, seed, sampling, target, limits, ...vehicle } = config; // eslint-disable-line no-unused-vars
      const key = JSON.stringify(vehicle);
      clearTimeout(timer);
      if (key === drawn) return;
      timer = setTimeout(() => {
        drawn = key;
        draw(config);
      }, DELAY_MS);
    },
    /** The inputs have errors: say so (the last drawing stays). */
    invalid() {
      clearTimeout(timer);
      drawn = null; // the next valid inputs are drawn again (and the status with them)
      say('The inputs have errors: fix them to see the mean vehicle.');
    },
    /** A second sentence after the status (how the section relates to the Monte-Carlo results), or ''. */
    note(text) {
      extra = text;
      say(said);
    },
  };
}
