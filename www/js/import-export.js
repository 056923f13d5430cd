// The Calculator's files and link: the downloads (samples CSV, results JSON,
// config JSON, HTML report), "Copy link", and the import of a config, a
// results file or a report (whose results are restored, and a comparison
// report's baseline pinned). The files themselves are report.js's; the
// exports' enabled state is the run view's. The exports and the link carry
// the inputs of the run shown, not an edited form.

import { byId } from './dom.js';
import { int, message as messageOf } from './format.js';
import { hashOf } from './state.js';
import { exportSamplesCsv, exportResultsJson, exportConfigJson, reportAvailable, exportReport, fileStem } from './report.js';

/**
 * @param o.bindings     the wasm bindings
 * @param o.form         the form controller (createForm)
 * @param o.notice       (level, text) => void
 * @param o.completed    () => the last complete run {cfg, acc, summary} (acc null for restored results), or null
 * @param o.shownConfig  () => the config of the results shown (a run, or results read from a file), or null
 * @param o.boundsFor    (cfg) => {k, ...} of the interval bounds computed for these inputs, or null
 * @param o.sobolFor     (cfg) => the Sobol result computed for these inputs, or null
 * @param o.comparisons  () => studyRow().comparison of each row of the last complete study, or null
 * @param o.compare      the comparison view (baseline, setBaseline)
 * @param o.runView      the run view (restore, psd)
 */
export function wireImportExport({ bindings, form, notice, completed, shownConfig, boundsFor, sobolFor, comparisons, compare, runView }) {
  const reportBtn = byId('export-report');
  reportBtn.hidden = !reportAvailable(bindings);
  const stem = (cfg, withBaseline = false) =>
    fileStem(bindings, form.defaults, cfg, withBaseline && compare.baseline ? compare.baseline.run.config : null);
  /** The config the link and Config JSON carry: the run shown's, else the form's. */
  const linkConfig = () => shownConfig() || form.current.config;

  byId('export-csv').addEventListener('click', () => {
    const done = completed();
    if (done && done.acc) exportSamplesCsv(done.acc, stem(done.cfg));
  });
  byId('export-json').addEventListener('click', () => {
    const done = completed();
    if (done) exportResultsJson(done.summary, stem(done.cfg));
  });
  byId('export-config').addEventListener('click', () => {
    const cfg = linkConfig();
    if (cfg) exportConfigJson(cfg, stem(cfg));
  });
  reportBtn.addEventListener('click', () => {
    try {
      const done = completed();
      if (!done || !done.acc) return;
      // Bounds and Sobol indices computed in the Sensitivity view for these inputs go into the report too.
      const b = boundsFor(done.cfg);
      const base = compare.baseline;
      exportReport(bindings, done.acc, {
        stem: stem(done.cfg, true),
        study: comparisons(),
        intervalK: b ? b.k : undefined,
        baseline: base && base.run !== done.summary ? base.run : null,
        psd: runView.psd && runView.shown && runView.shown.cfg === done.cfg ? runView.psd : null,
        sobol: sobolFor(done.cfg),
      });
    } catch (e) {
      notice('error', messageOf(e));
    }
  });

  byId('copy-link').addEventListener('click', async () => {
    const cfg = linkConfig();
    if (!cfg) return;
    const href = location.href.split('#')[0] + hashOf(cfg);
    const which = shownConfig() ? 'the inputs of the results shown' : 'these inputs';
    try {
      await navigator.clipboard.writeText(href);
      notice('info', `Link copied: it reproduces ${which}.`);
    } catch (_) {
      notice('info', `Copy this link: it reproduces ${which}. ${href.length > 300 ? 'The address bar holds the inputs as typed.' : href}`);
    }
  });

  const importErr = byId('import-err');
  byId('import-file').addEventListener('change', async (ev) => {
    const file = ev.target.files && ev.target.files[0];
    importErr.hidden = true;
    importErr.textContent = '';
    if (!file) return;
    let result;
    if (file.size > bindings.maxImportBytes()) {
      result = { error: `the file is larger than ${int(bindings.maxImportBytes())} bytes` };
    } else {
      try {
        // The core decodes the bytes (UTF-8, or UTF-16 with its byte-order mark), as the CLI does,
        // and reads the config and the results strictly.
        result = bindings.importRun(bindings.decodeDocument(new Uint8Array(await file.arrayBuffer())));
      } catch (err) {
        result = { error: messageOf(err) };
      }
    }
    ev.target.value = '';
    if (result.error) {
      importErr.textContent = `${file.name}: ${result.error}`;
      importErr.hidden = false;
      return;
    }
    const what = result.source === 'results' ? 'the config of a results file' : result.source === 'report' ? 'the config of a report' : null;
    if (result.baseline) compare.setBaseline(result.baseline, { from: `the baseline of ${file.name}` });
    form.write(result.config);
    if (result.run) runView.restore(result.run, { from: file.name });
    const parts = [`Inputs loaded from ${file.name}${what ? ` (${what})` : ''}.`];
    if (result.run) parts.push(`Its results are shown as they are in the file (N = ${int(result.run.config.samples)}, not computed again); Run recomputes them, with the histograms.`);
    if (result.baseline) parts.push('Its baseline is pinned: the comparison is shown.');
    if (result.run_error) parts.push(`Its results were not restored (${result.run_error.message}); Run computes them from these inputs.`);
    if (result.baseline_error) parts.push(`Its baseline was not restored (${result.baseline_error.message}).`);
    notice(result.run_error || result.baseline_error ? 'warn' : 'info', parts.join(' '));
  });
}
