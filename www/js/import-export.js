// The Calculator's files and link: the downloads (samples CSV, results JSON,
// config JSON, HTML report), "Copy link", and the import of a config, a
// results file or a report. The files themselves are report.js's; the
// exports' enabled state is the run view's.

import { byId } from './dom.js';
import { int, message as messageOf } from './format.js';
import { configFromText } from './state.js';
import { exportSamplesCsv, exportResultsJson, exportConfigJson, reportAvailable, exportReport } from './report.js';

/**
 * @param o.bindings     the wasm bindings
 * @param o.form         the form controller (createForm)
 * @param o.notice       (level, text) => void
 * @param o.completed    () => the last complete run {cfg, acc, summary}, or null
 * @param o.boundsFor    (cfg) => {k, ...} of the interval bounds computed for these inputs, or null
 * @param o.comparisons  () => studyRow().comparison of each row of the last complete study, or null
 */
export function wireImportExport({ bindings, form, notice, completed, boundsFor, comparisons }) {
  const reportBtn = byId('export-report');
  reportBtn.hidden = !reportAvailable(bindings);

  byId('export-csv').addEventListener('click', () => {
    const done = completed();
    if (done) exportSamplesCsv(done.acc, done.cfg);
  });
  byId('export-json').addEventListener('click', () => {
    const done = completed();
    if (done) exportResultsJson(done.summary);
  });
  byId('export-config').addEventListener('click', () => form.current.config && exportConfigJson(form.current.config));
  reportBtn.addEventListener('click', () => {
    try {
      const done = completed();
      if (done) {
        // Bounds computed in the Sensitivity view for these inputs go into the report too.
        const b = boundsFor(done.cfg);
        exportReport(bindings, done.acc, { config: done.cfg, study: comparisons(), intervalK: b ? b.k : undefined });
      }
    } catch (e) {
      notice('error', messageOf(e));
    }
  });

  byId('copy-link').addEventListener('click', async () => {
    try {
      await navigator.clipboard.writeText(location.href);
      notice('info', 'Link copied: it reproduces these inputs.');
    } catch (_) {
      notice('info', 'Copy the address from the address bar: it holds the inputs.');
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
        // The core decodes the bytes (UTF-8, or UTF-16 with its byte-order mark), as the CLI does.
        result = configFromText(bindings.decodeDocument(new Uint8Array(await file.arrayBuffer())), bindings);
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
    form.write(result.config);
    notice('info', `Inputs loaded from ${file.name}${result.fromResults ? ' (the config of a results file)' : result.fromReport ? ' (the config of a report)' : ''}.`);
  });
}
