// Wiring: load the wasm once, the form, the worker pool, the runs, the
// views and window.halfcar. Numbers come from the wasm API only; this file
// does DOM, state and scheduling.

import init, * as wasm from '../pkg/halfcar.js';
import { createBatchServer, studyUnit } from './batch-loop.js';
import { createPool, createMainThreadExecutor } from './pool.js';
import { createForm, configFromHash, configFromText, hashOf, HASH_PREFIX } from './state.js';
import { createHistogramGrid, createPsdPlot, drawModeShapes } from './plots.js';
import { createSummaryTable, runNotes, renderMatrices, renderMeanTables } from './results.js';
import { exportSamplesCsv, exportResultsJson, exportConfigJson, reportAvailable, exportReport } from './report.js';
import { createStudyView } from './study.js';
import { createSensitivityView, sameModel } from './sensitivity.js';
import { createFosmTable, fosmContainer } from './fosm.js';
import { h, byId, framePainter } from './dom.js';
import { int, duration, message as messageOf } from './format.js';

const PLOT_INTERVAL_MS = 200; // redraw tables and plots at most this often during a run
const PSD_POINTS = 160;
const PSD_SAMPLES = 500;

// window.halfcar exists from the start, so tests can wait for `ready`.
let resolveReady;
let rejectReady;
const ready = new Promise((res, rej) => { resolveReady = res; rejectReady = rej; });
const api = {
  ready,
  /** Run a config; resolves to exactly what `halfcar run --config FILE` prints. */
  run: (config, opts) => ready.then(() => app.runAndShow(config, opts || {})),
  /** The paper study; resolves to [{varied, comparison, summary}]. */
  study: (config, opts) => ready.then(() => app.study(config, opts || {})),
  /** Sobol indices of a config on the pool; resolves to SobolCollector.finish() (= `halfcar sensitivity --json` outputs). */
  sensitivity: (config, opts) => ready.then(() => app.sensitivity(config, opts || {})),
  /** Interval bounds over mean ± k·σ; resolves to intervalBounds(config, k) (= `halfcar interval --json` result). */
  interval: (config, k) => ready.then(() => app.interval(config, k)),
  /** Cancel whatever runs. */
  cancel: () => app && app.cancel(),
  _test: {
    crashNextBatch: () => app.pool.crashNextBatch(),
    poolInfo: () => app.pool.info,
  },
};
window.halfcar = api;
let app = null;

// ---- notices ---------------------------------------------------------------------------

const notices = byId('notices');
function notice(level, text, { sticky = false } = {}) {
  const p = h('p', { class: `notice notice-${level}`, role: level === 'error' ? 'alert' : 'status' }, h('span', {}, text));
  if (!sticky) {
    p.append(h('button', { type: 'button', class: 'dismiss', 'aria-label': 'dismiss this notice', onclick: () => p.remove() }, '×'));
  }
  notices.append(p);
  while (notices.children.length > 6) notices.firstElementChild.remove();
  return p;
}

// ---- loading the wasm ---------------------------------------------------------------------

// The single-file build (scripts/build_dist.py -> dist/halfcar.html) defines
// HALFCAR_EMBED before this code runs: {wasmBytes(), createWorker()} with the
// wasm inlined and classic workers from a Blob URL. The served page has none.
const EMBED = globalThis.HALFCAR_EMBED || null;

async function compileWasm() {
  if (EMBED) return WebAssembly.compile(EMBED.wasmBytes());
  const url = new URL('../pkg/halfcar_bg.wasm', import.meta.url);
  if (typeof WebAssembly.compileStreaming === 'function') {
    try {
      return await WebAssembly.compileStreaming(fetch(url));
    } catch (_) {
      // Wrong MIME type or no streaming: compile from the bytes below.
    }
  }
  const resp = await fetch(url);
  if (!resp.ok) throw new Error(`cannot load ${url.pathname}: HTTP ${resp.status} (run \`make build\`)`);
  return WebAssembly.compile(await resp.arrayBuffer());
}

// ---- the app ---------------------------------------------------------------------------------

async function boot() {
  const module = await compileWasm();
  await init({ module_or_path: module });
  byId('version').textContent = wasm.version();

  const keepCap = wasm.keepCap();
  const responses = wasm.responseInfo();

  const pool = createPool({
    module,
    createWorker: EMBED ? () => EMBED.createWorker() : () => new Worker(new URL('./worker.js', import.meta.url), { type: 'module' }),
    createFallback: () => createMainThreadExecutor(wasm, createBatchServer),
    onNotice: ({ level, text }) => notice(level, text, { sticky: /main thread/.test(text) }),
  });

  // ---- UI elements ----
  const runBtn = byId('run');
  const cancelBtn = byId('cancel');
  const progress = byId('progress');
  const progressText = byId('progress-text');
  const resultsStatus = byId('results-status');
  const csvBtn = byId('export-csv');
  const jsonBtn = byId('export-json');
  const configBtn = byId('export-config');
  const reportBtn = byId('export-report');
  reportBtn.hidden = !reportAvailable(wasm);

  // ---- the form ----
  let meanTimer = null;
  const form = createForm(wasm, {
    onChange: ({ config }) => {
      runBtn.disabled = !config;
      configBtn.disabled = !config;
      if (config) {
        const hash = hashOf(config);
        if (location.hash !== hash) history.replaceState(null, '', hash);
        clearTimeout(meanTimer);
        meanTimer = setTimeout(() => showMeanVehicle(config), 120);
        if (study) study.showSettings(config);
        if (sens) sens.showSettings(config);
      } else {
        byId('mean-status').textContent = 'The inputs have errors: fix them to see the mean vehicle.';
      }
    },
  });
  let study = null;
  let sens = null;
  let lastBounds = null; // {cfg, k, result} of the last interval bounds, for the histogram whiskers
  let lastStudy = null; // studyRow().comparison of each row of the last complete study, for the report

  function showMeanVehicle(config) {
    try {
      const mv = wasm.meanVehicle(config);
      drawModeShapes(byId('mode-shapes'), mv);
      renderMeanTables(byId('mean-tables'), mv, responses);
      renderMatrices(byId('matrices'), mv);
      byId('mean-status').textContent = 'Deterministic analysis of the mean values (no sampling).';
    } catch (e) {
      byId('mean-status').textContent = `Mean vehicle: ${messageOf(e)}`;
    }
  }

  // ---- runs ----
  /** Start a run on the pool; the caller owns (and frees) the returned accumulator. */
  function launch(config, { workers, onProgress }) {
    const cfg = wasm.normalizeConfig(config);
    const acc = new wasm.Accumulator(cfg);
    const nBatches = acc.nBatches;
    const size = Math.max(1, Math.min(8, Number(workers) || form.workers()));
    const promise = pool.run(cfg, {
      nBatches,
      size,
      onBatch: (b) => {
        acc.addBatch(b.index, b.count, b.values, b.redraws, b.quadratureFallbacks);
        if (onProgress) onProgress(acc);
      },
    });
    return { cfg, acc, promise, size };
  }

  /**
   * The paper study's rows as one pool run (kind 'study', batch-loop.js).
   * Each worker runs and summarises whole rows, so the main thread receives
   * one small summary per row; the last `size − 1` rows are handed out batch
   * by batch and merged here, so that the workers end together. Calls
   * `onRow(i, {comparison, summary})` once per row, in row order, as soon as
   * row i and all rows before it are done.
   * @param rows        [{varied, config}] (paperStudyRows)
   * @param o.onMerged  (samples done over all rows) => void
   * @returns {Promise<void>}  rejects with CancelledError when cancelled, or with onRow's error
   */
  async function accumulateStudy(rows, { onMerged, onRow, workers } = {}) {
    const size = Math.max(1, Math.min(8, Number(workers) || form.workers()));
    const head = rows.length - Math.min(size - 1, rows.length - 1);
    const done = rows.map(() => null); // {comparison, summary} of each finished row
    const partial = rows.map(() => 0); // samples of each row done so far
    const accs = new Map(); // row -> Accumulator of the rows merged here
    let next = 0;
    let failed = null;
    let closed = false;
    const report = () => {
      if (onMerged) onMerged(partial.reduce((a, b) => a + b, 0));
    };
    const emitReady = () => {
      while (!closed && !failed && next < rows.length && done[next]) {
        const i = next;
        next += 1;
        try {
          onRow(i, done[i]);
        } catch (e) {
          failed = e;
          pool.cancel('a study row could not be shown');
        }
      }
    };
    try {
      const tailStarts = [];
      let units = head;
      for (let r = head; r < rows.length; r += 1) {
        // paperStudyRows gives complete configs (the Accumulator validates it).
        const acc = new wasm.Accumulator(rows[r].config);
        accs.set(r, acc);
        tailStarts.push(units - head);
        units += acc.nBatches;
      }
      const config = { rows: rows.map((r) => r.config), varied: rows.map((r) => r.varied), head, tailStarts };
      await pool.run(config, {
        nBatches: units,
        size,
        kind: 'study',
        // One unit per worker at a time: the rows end together, and a
        // cancelled study restarts the workers busy with a row (longTasks).
        depth: 1,
        longTasks: true,
        onProgress: (m) => {
          partial[m.index] = m.samples;
          report();
        },
        onBatch: (b) => {
          let row;
          if (b.row) {
            row = b.index;
            done[row] = b.row;
            partial[row] = b.count;
          } else {
            const u = studyUnit(config, b.index);
            row = u.row;
            const acc = accs.get(row);
            acc.addBatch(u.batch, b.count, b.values, b.redraws, b.quadratureFallbacks);
            partial[row] += b.count;
            if (acc.isComplete) done[row] = acc.studyRow(rows[row].varied);
          }
          report();
          // After the pool has handed out the next unit (it does so when this
          // message handler returns).
          if (done[row] && row === next) queueMicrotask(emitReady);
        },
      });
      emitReady();
    } catch (e) {
      throw failed || e;
    } finally {
      closed = true;
      for (const a of accs.values()) a.free();
    }
    if (failed) throw failed;
  }

  /** The job whose results are on screen: {cfg, acc, table, grid, ...}. */
  let shown = null;
  let lastComplete = null;
  let jobSeq = 0;
  const psdPlot = createPsdPlot(byId('psd-plot'));
  let psdData = null;
  const psdSelect = byId('psd-response');
  for (const r of responses) psdSelect.append(h('option', { value: r.key }, r.label));

  function freqUnit() {
    const r = document.querySelector('input[name="freq-unit"]:checked');
    return r ? r.value : 'rad';
  }

  /** An empty histogram grid for the outputs of `job`'s method. */
  function newGrid(job) {
    const grid = createHistogramGrid(byId('histograms'), job.outputs);
    grid.setFreqUnit(freqUnit());
    return grid;
  }

  /** The same output columns in the same order (what a job's plots and tables were built for). */
  const sameOutputs = (a, b) => a.length === b.length && a.every((o, i) => o.key === b[i].key);

  function showJob(job) {
    job.outputs = wasm.outputInfo(job.cfg.method);
    // Same outputs (same method): keep the histogram plots and the tables, emptied, for the new data.
    const kept = shown && sameOutputs(shown.outputs, job.outputs) ? shown : null;
    if (shown) {
      if (kept) kept.grid.reset(); // before the old accumulator is freed: the grid must not redraw from it
      else shown.grid.destroy();
      if (shown.acc && shown !== lastComplete) shown.acc.free();
    }
    shown = job;
    if (kept) {
      job.grid = kept.grid;
      job.table = kept.table;
      job.fosm = kept.fosm;
      job.table.reset();
      job.fosm.reset();
    } else {
      job.table = createSummaryTable(byId('summary-wrap'), job.outputs);
      job.fosm = createFosmTable(fosmContainer(byId('run-notes')), job.outputs);
      job.grid = newGrid(job);
    }
    try {
      job.fosm.setFosm(wasm.fosm(job.cfg)); // instant: there while the Monte Carlo runs
    } catch (e) {
      job.fosm.setFosm(null, messageOf(e));
    }
    byId('hist-section').hidden = false;
    byId('hist-note').textContent = 'Bars: counts per bin over the kept samples; curve: the fitted normal distribution (mean and std of all samples).';
    applyBounds(job);
    if (psdData) {
      // The previous run's PSDs stay, dimmed, until this run's arrive:
      // hiding the section would shift everything below it twice per run.
      byId('psd-plot').classList.add('stale');
      byId('psd-note').textContent = 'PSDs of the previous run (dimmed) until this run is done.';
    }
    byId('run-notes').textContent = '';
    resultsStatus.textContent = `Running: N = ${int(job.cfg.samples)}, seed ${job.cfg.seed}, ${job.cfg.method} method, ${job.size} worker${job.size > 1 ? 's' : ''}${pool.info.mainThread ? ' (main thread)' : ''}…`;
  }

  function drawJob(job) {
    if (job !== shown || job.acc.mergedSamples === 0) return;
    const summary = job.acc.summary();
    job.table.update(summary);
    if (job.fosm) job.fosm.update(summary);
    job.grid.update(job.acc, summary);
    byId('run-notes').textContent = runNotes(summary, keepCap);
    return summary;
  }

  function progressLine(job) {
    const done = job.acc.mergedSamples;
    const N = job.cfg.samples;
    const secs = (performance.now() - job.t0) / 1000;
    const rate = secs > 0 ? done / secs : 0;
    const left = rate > 0 ? duration((N - done) / rate) : '—';
    return `${int(done)} / ${int(N)} samples · ${rate > 0 ? int(rate) : '—'} samples/s · ${left} left`;
  }

  function onFrame() {
    const job = shown;
    if (!job || job.finished) return;
    progress.max = job.cfg.samples;
    progress.value = job.acc.mergedSamples;
    progressText.textContent = progressLine(job);
    const now = performance.now();
    // Tables and plots: at most every PLOT_INTERVAL_MS, and less often if drawing is slow.
    if (now - job.lastDraw >= Math.max(PLOT_INTERVAL_MS, 4 * job.drawCost)) {
      drawJob(job);
      job.lastDraw = performance.now();
      job.drawCost = job.lastDraw - now;
    }
  }
  const scheduleFrame = framePainter(onFrame);

  function setRunning(on) {
    cancelBtn.disabled = !on;
    // Screen readers hold a busy live region's updates and read the final state.
    progressText.setAttribute('aria-busy', String(on));
  }

  async function runAndShow(config, { workers } = {}) {
    let launched;
    try {
      launched = launch(config, { workers, onProgress: scheduleFrame });
    } catch (e) {
      throw new Error(messageOf(e), { cause: e });
    }
    // lastDraw = t0: the first partial draw comes PLOT_INTERVAL_MS into the run,
    // so a run shorter than that is drawn once, when it completes.
    const t0 = performance.now();
    const job = { id: ++jobSeq, ...launched, t0, lastDraw: t0, drawCost: 0, finished: false };
    showJob(job);
    setRunning(true);
    csvBtn.disabled = true;
    jsonBtn.disabled = true;
    reportBtn.disabled = true;
    progress.max = job.cfg.samples;
    progress.value = 0;
    progressText.textContent = `Starting ${int(job.cfg.samples)} samples…`;
    try {
      await job.promise;
      job.finished = true;
      const summary = drawJob(job) || job.acc.summary();
      job.summary = summary;
      if (lastComplete && lastComplete !== job) lastComplete.acc.free();
      lastComplete = job;
      const secs = (performance.now() - job.t0) / 1000;
      progress.value = job.cfg.samples;
      progressText.textContent = `Done: ${int(job.cfg.samples)} samples in ${duration(secs)} (${int(job.cfg.samples / Math.max(secs, 1e-3))} samples/s).`;
      resultsStatus.textContent = `N = ${int(job.cfg.samples)}, seed ${job.cfg.seed}, ${job.cfg.method} method, band ${job.cfg.band_rad_s.map((x) => Number(x.toPrecision(6))).join('–')} rad/s.`;
      csvBtn.disabled = false;
      jsonBtn.disabled = false;
      reportBtn.disabled = false;
      if (shown === job) setRunning(false);
      computePsd(job);
      return summary;
    } catch (e) {
      job.finished = true;
      if (shown === job) {
        setRunning(false);
        hidePsd();
        drawJob(job);
        const done = job.acc.mergedSamples;
        if (!done && job.grid) {
          // Nothing of this run to show: no dimmed plots of the previous one either.
          job.grid.destroy();
          job.grid = newGrid(job);
        }
        if (e && e.cancelled) {
          progressText.textContent = `Cancelled (${e.message}) at ${int(done)} / ${int(job.cfg.samples)} samples.`;
          resultsStatus.textContent = done ? `Partial results: the first ${int(done)} samples of a cancelled run (not exported).` : 'Cancelled before any batch finished.';
        } else {
          progressText.textContent = `Failed: ${messageOf(e)}`;
          resultsStatus.textContent = 'The run failed; see the message above.';
          notice('error', `The run failed: ${messageOf(e)}`);
        }
      }
      throw e instanceof Error ? e : new Error(String(e));
    }
  }

  async function computePsd(job) {
    try {
      const psd = await pool.call('psdBand', job.cfg, PSD_POINTS, Math.min(PSD_SAMPLES, job.cfg.samples));
      if (shown !== job) return;
      psdData = psd;
      byId('psd-section').hidden = false;
      byId('psd-plot').hidden = false;
      byId('psd-plot').classList.remove('stale');
      byId('psd-note').textContent = `Two-sided PSDs per rad/s at ${psd.omega_rad_s.length} log-spaced frequencies; shaded: 5–95 % over the first ${int(psd.samples)} samples, dashed: their median, black: the mean vehicle.`;
      drawPsd();
    } catch (e) {
      if (shown !== job) return;
      hidePsd();
      byId('psd-section').hidden = false;
      byId('psd-note').textContent = `PSDs: ${messageOf(e)}`;
    }
  }
  /** No PSDs for what is shown (a run cancelled or failed, or their computation failed). */
  function hidePsd() {
    psdData = null;
    byId('psd-section').hidden = true;
    byId('psd-plot').hidden = true;
    byId('psd-plot').classList.remove('stale');
  }
  function drawPsd() {
    if (!psdData) return;
    const key = psdSelect.value;
    psdPlot.show(psdData, key, responses.find((r) => r.key === key));
  }
  psdSelect.addEventListener('change', drawPsd);

  for (const r of document.querySelectorAll('input[name="freq-unit"]')) {
    r.addEventListener('change', () => shown && shown.grid && shown.grid.setFreqUnit(freqUnit()));
  }

  // ---- the study ----
  study = createStudyView({
    bindings: wasm,
    baseConfig: () => form.current.config,
    cancel: () => pool.cancel('cancelled by the user'),
    onDone: (rows) => { lastStudy = rows.map((r) => r.comparison); },
    accumulateStudy,
  });

  // ---- the sensitivity view ----
  /** Whiskers on the histograms of `job` when the last bounds are for its inputs. */
  function applyBounds(job) {
    if (!job || !job.grid) return;
    const b = lastBounds && sameModel(job.cfg, lastBounds.cfg) ? lastBounds : null;
    job.grid.setBounds(b ? b.result.outputs : null);
    let note = document.getElementById('hist-bounds-note');
    if (!note) {
      note = h('p', { id: 'hist-bounds-note', class: 'help' });
      byId('hist-note').after(note);
    }
    note.textContent = b ? `Whisker at the top: interval bounds over mean ± ${b.k}·σ (vertex method, Sensitivity view; dashed where the vertex method is not exact).` : '';
  }
  sens = createSensitivityView({
    bindings: wasm,
    pool,
    baseConfig: () => form.current.config,
    workers: () => form.workers(),
    onBounds: (b) => { lastBounds = b; applyBounds(shown); },
    showStudy: () => { selectTab(byId('tab-study')); byId('tab-study').focus(); },
  });

  async function runStudy(base) {
    const rows = await study.run(base);
    lastStudy = rows.map((r) => r.comparison);
    return rows;
  }

  // ---- form events ----
  const formEl = byId('config-form');
  formEl.addEventListener('input', (ev) => {
    if (ev.target && ev.target.id === 'n-all') return;
    if (ev.target && ev.target.id === 'import-file') return;
    if (ev.target && ev.target.id === 'workers') return;
    form.validate();
  });
  formEl.addEventListener('change', (ev) => {
    if (ev.target && ev.target.name === 'method') form.validate();
  });
  formEl.addEventListener('submit', (ev) => {
    ev.preventDefault();
    const { config } = form.validate();
    if (!config) return;
    runAndShow(config, {}).catch(() => { /* shown in the page */ });
  });
  cancelBtn.addEventListener('click', () => pool.cancel('cancelled by the user'));
  byId('new-seed').addEventListener('click', () => {
    byId('seed').value = String(wasm.newSeed());
    form.validate();
  });
  byId('reset-params').addEventListener('click', () => form.resetParameters());
  byId('n-all-apply').addEventListener('click', () => form.applyCovToAll());
  byId('n-all').addEventListener('keydown', (ev) => {
    if (ev.key === 'Enter') {
      ev.preventDefault();
      form.applyCovToAll();
    }
  });

  // ---- exports / imports ----
  csvBtn.addEventListener('click', () => lastComplete && exportSamplesCsv(lastComplete.acc, lastComplete.cfg));
  jsonBtn.addEventListener('click', () => lastComplete && exportResultsJson(lastComplete.summary));
  configBtn.addEventListener('click', () => form.current.config && exportConfigJson(form.current.config));
  reportBtn.addEventListener('click', () => {
    try {
      if (lastComplete) {
        // Bounds computed in the Sensitivity view for these inputs go into the report too.
        const b = lastBounds && sameModel(lastComplete.cfg, lastBounds.cfg) ? lastBounds : null;
        exportReport(wasm, lastComplete.acc, { config: lastComplete.cfg, study: lastStudy, intervalK: b ? b.k : undefined });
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
    if (file.size > (16 << 20)) result = { error: 'the file is larger than 16 MiB' };
    else result = configFromText(await file.text(), wasm);
    ev.target.value = '';
    if (result.error) {
      importErr.textContent = `${file.name}: ${result.error}`;
      importErr.hidden = false;
      return;
    }
    form.write(result.config);
    notice('info', `Inputs loaded from ${file.name}${result.fromResults ? ' (the config of a results file)' : result.fromReport ? ' (the config of a report)' : ''}.`);
  });

  // ---- the URL hash ----
  function loadHash() {
    // A fragment naming an element of the page (the skip link's #main) is
    // in-page navigation, not a configuration.
    if (location.hash.length > 1 && document.getElementById(location.hash.slice(1))) return false;
    const r = configFromHash(location.hash, wasm);
    if (!r) return false;
    if (r.error) {
      notice('error', `The link was not loaded: ${r.error}. The inputs keep their values.`);
      return false;
    }
    form.write(r.config);
    notice('info', 'Inputs loaded from the link. Press Run to reproduce the run.');
    return true;
  }
  window.addEventListener('hashchange', () => {
    if (form.current.config && location.hash === hashOf(form.current.config)) return;
    if (location.hash.startsWith(HASH_PREFIX) || location.hash.length > 1) loadHash();
  });

  // ---- tabs ----
  const tabs = [byId('tab-calc'), byId('tab-study'), byId('tab-sens')];
  function selectTab(tab) {
    for (const t of tabs) {
      const on = t === tab;
      t.setAttribute('aria-selected', String(on));
      t.tabIndex = on ? 0 : -1;
      byId(t.getAttribute('aria-controls')).hidden = !on;
    }
  }
  tabs.forEach((t, i) => {
    t.addEventListener('click', () => selectTab(t));
    t.addEventListener('keydown', (ev) => {
      if (ev.key !== 'ArrowRight' && ev.key !== 'ArrowLeft') return;
      const next = tabs[(i + (ev.key === 'ArrowRight' ? 1 : tabs.length - 1)) % tabs.length];
      selectTab(next);
      next.focus();
    });
  });

  // ---- start ----
  const initialHash = location.hash; // read before the form writes its own
  form.write(form.defaults);
  if (initialHash) {
    history.replaceState(null, '', initialHash);
    loadHash();
  }
  pool.prepare(form.workers());

  return {
    pool,
    runAndShow,
    async study(config, { workers } = {}) {
      const base = wasm.normalizeConfig(config || form.current.config || form.defaults);
      const prev = byId('workers').value;
      if (workers) byId('workers').value = String(workers);
      try {
        return await runStudy(base);
      } finally {
        byId('workers').value = prev;
      }
    },
    sensitivity: (config, { workers } = {}) => sens.runSobol(config || form.current.config || form.defaults, { workers }),
    interval: (config, k = 1) => sens.interval(config || form.current.config || form.defaults, k),
    cancel: () => {
      sens.cancel('cancelled');
      pool.cancel('cancelled');
    },
  };
}

boot()
  .then((a) => {
    app = a;
    resolveReady({ version: wasm.version() });
  })
  .catch((e) => {
    notice('error', `halfcar could not start: ${messageOf(e)}`, { sticky: true });
    byId('progress-text').textContent = 'Not available.';
    byId('run').disabled = true;
    rejectReady(e);
  });

