// Exports: the kept samples as CSV, the results (= `halfcar run`'s JSON:
// version, complete config, statistics) and the config alone as JSON.

import { download } from './dom.js';

function stamp(config) {
  return `halfcar-N${config.samples}-seed${config.seed}-${config.method}`;
}

/** CSV of the kept samples (Accumulator.samplesCsv). */
export function exportSamplesCsv(acc, config) {
  download(`${stamp(config)}-samples.csv`, acc.samplesCsv(), 'text/csv');
}

/** The results exactly as `halfcar run --config FILE` prints them (config + summary). */
export function exportResultsJson(summary) {
  download(`${stamp(summary.config)}-results.json`, `${JSON.stringify(summary, null, 2)}\n`);
}

/** The config alone: `halfcar run --config` and the page's import read it. */
export function exportConfigJson(config) {
  download(`${stamp(config)}-config.json`, `${JSON.stringify(config, null, 2)}\n`);
}

// ---------------------------------------------------------------------------
// "Download report".
// The core renders the report: `Accumulator.renderReport(generated, study, intervalK)`
// returns a single-file HTML report of the run (the same renderer as
// `halfcar report`); `study` is optionally the array of studyRow().comparison
// results of a paper-study run, to include Tables 2 and 3. The button is
// shown only when the loaded wasm has the method (feature detection), so
// the page also works with an older build. `importDocument(text)` reads the
// config back from a report (used by the import in state.js).
// ---------------------------------------------------------------------------

/** True when the wasm bindings can render a report. */
export function reportAvailable(bindings) {
  return Boolean(bindings.Accumulator && typeof bindings.Accumulator.prototype.renderReport === 'function');
}

/**
 * Download the HTML report of a completed run.
 * @param acc      the run's Accumulator
 * @param o.config the run's config
 * @param o.study  studyRow().comparison of each row of a paper study, or null
 * @param o.intervalK k of interval bounds mean ± k·σ to include, or undefined
 */
export function exportReport(bindings, acc, { config, study = null, intervalK = undefined }) {
  if (!reportAvailable(bindings)) throw new Error('Download report: this wasm build has no renderReport');
  const generated = new Date().toISOString().replace('T', ' ').replace(/\.\d+Z$/, ' UTC');
  const html = acc.renderReport(generated, study && study.length ? study : null, intervalK);
  download(`${stamp(config)}-report.html`, html, 'text/html');
}
