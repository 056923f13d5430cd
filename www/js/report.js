// Exports: the kept samples as CSV, the results (= `halfcar run`'s JSON:
// version, complete config, statistics), the config alone as JSON and the
// single-file HTML report; file names that say what differs from the
// page's defaults (`halfcar-cs2=1500-N10000-seed1-report.html`).

import { download } from './dom.js';
import { exact } from './format.js';

const TWO_PI = 2 * Math.PI; // rad/s -> Hz, a unit conversion for display
/** Changed inputs named in a file name before the rest is counted ("+2"). */
const NAMED = 3;

/** A changed input as a piece of a file name: cs2=1500, cs2.cov=0.2, speed=40, band=1-50Hz, exact. */
function piece(c) {
  const m = /^parameters\.(\w+)\.(mean|cov|distribution)$/.exec(c.field);
  if (m) return `${m[1]}${m[2] === 'mean' ? '' : `.${m[2]}`}=${typeof c.current === 'number' ? exact(c.current) : c.current}`;
  if (c.field === 'band_rad_s') return `band=${c.current.map((x) => Number((x / TWO_PI).toPrecision(6))).join('-')}Hz`;
  if (c.field === 'method') return c.current;
  // A number exactly; a class, a rear input or none (null) as written; a list (correlations) in the core's words.
  const v = typeof c.current === 'number' ? exact(c.current) : c.current === null || typeof c.current === 'string' ? String(c.current) : c.current_text;
  return `${c.field.replace(/^road\./, '')}=${v}`;
}

/** What differs in `config` from `reference`, as a file-name part ("cs2=1500-kt1=2e5-+1"), or ''. */
function changedPart(bindings, reference, config) {
  let changed;
  try {
    changed = bindings.configChanges(reference, config).filter((c) => c.field !== 'samples' && c.field !== 'seed');
  } catch (_) {
    return '';
  }
  const named = changed.slice(0, NAMED).map(piece);
  if (changed.length > NAMED) named.push(`+${changed.length - NAMED}`);
  return named.join('-').replace(/[^\w.=+-]/g, '_');
}

/**
 * The stem of a download's file name: what differs from the page's defaults,
 * N and seed (`halfcar-cs2=1500-N10000-seed1`); with a baseline, what the
 * baseline differs in too (`…-vs-cs2=1000`, `…-vs-default`).
 */
export function fileStem(bindings, defaults, config, baseline = null) {
  const part = (cfg) => changedPart(bindings, defaults, cfg);
  const own = part(config);
  let stem = `halfcar${own ? `-${own}` : ''}-N${config.samples}-seed${config.seed}`;
  if (baseline) stem += `-vs-${part(baseline) || 'default'}`;
  return stem;
}

/** CSV of the kept samples (Accumulator.samplesCsv). */
export function exportSamplesCsv(acc, stem) {
  download(`${stem}-samples.csv`, acc.samplesCsv(), 'text/csv');
}

/** The results exactly as `halfcar run --config FILE` prints them (config + summary). */
export function exportResultsJson(summary, stem) {
  download(`${stem}-results.json`, `${JSON.stringify(summary, null, 2)}\n`);
}

/** The config alone: `halfcar run --config` and the page's import read it. */
export function exportConfigJson(config, stem) {
  download(`${stem}-config.json`, `${JSON.stringify(config, null, 2)}\n`);
}

// ---------------------------------------------------------------------------
// "Download report".
// The core renders the report: `Accumulator.renderReportWith(generated,
// {study, intervalK, baseline, psd, sobol})` returns a single-file HTML
// report of the run (the same renderer as `halfcar report`): `study` the
// studyRow().comparison results of a paper-study run (Tables 2 and 3),
// `baseline` a pinned run's results (a comparison report), `psd` the PSDs
// the page computed (the report's figures), `sobol` the Sobol indices of
// these inputs. The button is shown only when the loaded wasm has the
// method (feature detection), so the page also works with an older build.
// ---------------------------------------------------------------------------

/** True when the wasm bindings can render a report. */
export function reportAvailable(bindings) {
  return Boolean(bindings.Accumulator && typeof bindings.Accumulator.prototype.renderReportWith === 'function');
}

/**
 * Download the HTML report of a completed run.
 * @param acc        the run's Accumulator
 * @param o.stem     the file name's stem (fileStem)
 * @param o.study    studyRow().comparison of each row of a paper study, or null
 * @param o.intervalK  k of interval bounds mean ± k·σ to include, or undefined
 * @param o.baseline   a baseline run's results (RunOutput), or null
 * @param o.psd      this run's psdBand, or null (the core computes it)
 * @param o.sobol    the Sobol result of this config, or null
 */
export function exportReport(bindings, acc, { stem, study = null, intervalK = undefined, baseline = null, psd = null, sobol = null }) {
  if (!reportAvailable(bindings)) throw new Error('Download report: this wasm build has no renderReportWith');
  const generated = new Date().toISOString().replace('T', ' ').replace(/\.\d+Z$/, ' UTC');
  const html = acc.renderReportWith(generated, {
    study: study && study.length ? study : null,
    intervalK,
    baseline,
    psd,
    sobol,
  });
  download(`${stem}-report.html`, html, 'text/html');
}
