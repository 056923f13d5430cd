// The Calculator's Monte-Carlo run: launched on the pool, drawn while it
// runs (progress line, summary and FOSM tables, histograms, at most every
// PLOT_INTERVAL_MS), then finished, cancelled or failed; the PSDs of a
// finished run, the interval-bound whiskers on the histograms, and the
// enabled state of the exports of the last complete run.

import { byId, h, framePainter } from './dom.js';
import { int, duration, message as messageOf } from './format.js';
import { createHistogramGrid, createPsdPlot } from './plots.js';
import { createSummaryTable, runNotes } from './results.js';
import { createFosmTable, fosmContainer } from './fosm.js';
import { createRunControls, progressLine } from './run-controls.js';
import { workersText } from './workers.js';

const PLOT_INTERVAL_MS = 200; // redraw tables and plots at most this often during a run
const PSD_POINTS = 160;
const PSD_SAMPLES = 500;

/** The same output columns in the same order (what a job's plots and tables were built for). */
const sameOutputs = (a, b) => a.length === b.length && a.every((o, i) => o.key === b[i].key);

/**
 * @param o.bindings   the wasm bindings
 * @param o.pool       the worker pool
 * @param o.notice     (level, text) => void
 * @param o.boundsFor  (cfg) => {k, result} of the interval bounds computed for these inputs, or null
 * @param o.onShown    ({cfg, summary, running, complete, restored}) => void: what the results show changed
 *                     (a run started, completed, ended early, or results were restored)
 * @param o.onBusy     (busy) => void: a run started (true) or ended (false)
 * @returns {{run(config, {workers}): Promise, restore(run, {from}): void, showBounds(): void,
 *            completed: object|null, shown: object|null, histograms(): Map, psd: object|null}}
 */
export function createRunView({ bindings, pool, notice, boundsFor, onShown = () => {}, onBusy = () => {} }) {
  const keepCap = bindings.keepCap();
  const responses = bindings.responseInfo();
  const progress = byId('progress');
  const resultsStatus = byId('results-status');
  const exportBtns = ['export-csv', 'export-json', 'export-report'].map(byId);
  const controls = createRunControls({
    cancelBtn: byId('cancel'),
    progress,
    text: byId('progress-text'),
    onCancel: (reason) => pool.cancel(reason),
  });

  /** The job whose results are on screen: {cfg, acc, table, grid, ...}. */
  let shown = null;
  /** The last job that completed (its accumulator is kept for the exports). */
  let lastComplete = null;
  let jobSeq = 0;
  const psdPlot = createPsdPlot(byId('psd-plot'));
  let psdData = null;
  let baselineShown = null; // the pinned baseline's {hists, psd}, drawn dashed
  const psdSelect = byId('psd-response');
  for (const r of responses) psdSelect.append(h('option', { value: r.key }, r.label));
  const setBusy = (on) => {
    controls.setBusy(on);
    onBusy(on);
  };
  /** What the results show, for the listeners (app.js: the stale banner, the comparison, the printed inputs). */
  const tell = (job, extra) => onShown({ cfg: job.cfg, summary: job.summary || null, running: false, complete: false, restored: false, ...extra });

  /** Start a run on the pool; the caller owns (and frees) the returned accumulator. */
  function launch(config, { workers, onProgress }) {
    const cfg = bindings.normalizeConfig(config);
    const acc = new bindings.Accumulator(cfg);
    const nBatches = acc.nBatches;
    const promise = pool.run(cfg, {
      nBatches,
      size: workers,
      onBatch: (b) => {
        acc.addBatch(b.index, b.count, b.values, b.redraws, b.quadratureFallbacks);
        if (onProgress) onProgress(acc);
      },
    });
    return { cfg, acc, promise, size: workers };
  }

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

  function showJob(job) {
    job.outputs = bindings.outputInfo(job.cfg.method);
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
      job.fosm = createFosmTable(fosmContainer(byId('compare-section')), job.outputs);
      job.grid = newGrid(job);
    }
    if (baselineShown) job.grid.setBaseline(baselineShown.hists);
    try {
      job.fosm.setFosm(bindings.fosm(job.cfg)); // instant: there while the Monte Carlo runs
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
    resultsStatus.textContent = `Running: N = ${int(job.cfg.samples)}, seed ${job.cfg.seed}, ${job.cfg.method} method, ${workersText(job.size)}${pool.info.mainThread ? ' (main thread)' : ''}…`;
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

  function onFrame() {
    const job = shown;
    if (!job || job.finished) return;
    progress.max = job.cfg.samples;
    progress.value = job.acc.mergedSamples;
    const now = performance.now();
    controls.say(progressLine(job.acc.mergedSamples, job.cfg.samples, (now - job.t0) / 1000));
    // Tables and plots: at most every PLOT_INTERVAL_MS, and less often if drawing is slow.
    if (now - job.lastDraw >= Math.max(PLOT_INTERVAL_MS, 4 * job.drawCost)) {
      drawJob(job);
      job.lastDraw = performance.now();
      job.drawCost = job.lastDraw - now;
    }
  }
  const scheduleFrame = framePainter(onFrame);

  function setExports(enabled) {
    for (const b of exportBtns) b.disabled = !enabled;
  }

  /** Run `config` on `workers` workers and show it; resolves to its summary (= `halfcar run`'s output). */
  async function run(config, { workers }) {
    let launched;
    try {
      launched = launch(config, { workers, onProgress: scheduleFrame });
    } catch (e) {
      // The core's Error as it is: its kind, field, value and rule stay on it.
      throw e instanceof Error ? e : new Error(messageOf(e));
    }
    // lastDraw = t0: the first partial draw comes PLOT_INTERVAL_MS into the run,
    // so a run shorter than that is drawn once, when it completes.
    const t0 = performance.now();
    const job = { id: ++jobSeq, ...launched, t0, lastDraw: t0, drawCost: 0, finished: false };
    showJob(job);
    setBusy(true);
    setExports(false);
    tell(job, { running: true });
    progress.max = job.cfg.samples;
    progress.value = 0;
    controls.say(`Starting ${int(job.cfg.samples)} samples…`);
    try {
      await job.promise;
      job.finished = true;
      const summary = drawJob(job) || job.acc.summary();
      job.summary = summary;
      if (lastComplete && lastComplete !== job && lastComplete.acc) lastComplete.acc.free();
      lastComplete = job;
      const secs = (performance.now() - job.t0) / 1000;
      controls.finish(`Done: ${int(job.cfg.samples)} samples in ${duration(secs)} (${int(job.cfg.samples / Math.max(secs, 1e-3))} samples/s).`);
      resultsStatus.textContent = `N = ${int(job.cfg.samples)}, seed ${job.cfg.seed}, ${job.cfg.method} method, band ${job.cfg.band_rad_s.map((x) => Number(x.toPrecision(6))).join('–')} rad/s.`;
      setExports(true);
      if (shown === job) setBusy(false);
      computePsd(job);
      if (shown === job) tell(job, { complete: true });
      return summary;
    } catch (e) {
      job.finished = true;
      if (shown === job) {
        setBusy(false);
        hidePsd();
        const partial = drawJob(job);
        const done = job.acc.mergedSamples;
        if (!done && job.grid) {
          // Nothing of this run to show: no dimmed plots of the previous one either.
          job.grid.destroy();
          job.grid = newGrid(job);
        }
        controls.ended(e, (c) => `Cancelled (${c.message}) at ${int(done)} / ${int(job.cfg.samples)} samples.`);
        if (e && e.cancelled) {
          resultsStatus.textContent = done ? `Partial results: the first ${int(done)} samples of a cancelled run (not exported).` : 'Cancelled before any batch finished.';
        } else {
          resultsStatus.textContent = 'The run failed; see the message above.';
          notice('error', `The run failed: ${messageOf(e)}`);
        }
        tell(job, { summary: partial || null });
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

  /** Whiskers on the histograms of `job` when bounds were computed for its inputs. */
  function applyBounds(job) {
    if (!job || !job.grid) return;
    const b = boundsFor(job.cfg);
    job.grid.setBounds(b ? b.result.outputs : null);
    let note = document.getElementById('hist-bounds-note');
    if (!note) {
      note = h('p', { id: 'hist-bounds-note', class: 'help' });
      byId('hist-note').after(note);
    }
    note.textContent = b ? `Whisker at the top: interval bounds over mean ± ${b.k}·σ (vertex method, Sensitivity view; dashed where the vertex method is not exact).` : '';
  }

  /**
   * Show results read back from a file (importRun: a results JSON or a
   * report) without computing them: the tables and the PSDs (computed from
   * the config); no histograms and no samples (they are not in the file).
   */
  function restore(runOutput, { from }) {
    const cfg = runOutput.config;
    const job = { id: ++jobSeq, cfg, acc: null, summary: runOutput, restored: true, finished: true, size: 0 };
    if (shown && shown.finished === false) pool.cancel('replaced by results loaded from a file');
    showJob(job);
    job.table.update(runOutput);
    job.fosm.update(runOutput);
    byId('hist-section').hidden = true;
    byId('run-notes').textContent = runNotes(runOutput, keepCap);
    if (lastComplete && lastComplete !== job && lastComplete.acc) lastComplete.acc.free();
    lastComplete = job;
    progress.max = 1;
    progress.value = 0;
    controls.say('Ready.');
    resultsStatus.textContent = `Restored from ${from} (not computed again): N = ${int(cfg.samples)}, seed ${cfg.seed}, ${cfg.method} method, band ${cfg.band_rad_s.map((x) => Number(x.toPrecision(6))).join('–')} rad/s. Histograms and the samples CSV need the samples: Run computes them (the same numbers, same seed).`;
    setExports(false);
    byId('export-json').disabled = false;
    computePsd(job);
    tell(job, { complete: true, restored: true });
  }

  return {
    run,
    restore,
    /** Redraw the whiskers of what is shown (new interval bounds). */
    showBounds: () => applyBounds(shown),
    /** The last complete run: {cfg, acc, summary} (acc null for restored results), or null. */
    get completed() { return lastComplete; },
    /** What the results show: {cfg, summary, complete, restored}, or null before any run. */
    get shown() {
      return shown && { cfg: shown.cfg, summary: shown.summary || null, complete: Boolean(shown.finished && shown.summary && shown === lastComplete), restored: Boolean(shown.restored) };
    },
    /** The histograms drawn for what is shown ({edges, counts} per output), for a baseline. */
    histograms: () => (shown && shown.grid && !shown.restored ? shown.grid.snapshot() : null),
    /** The PSDs of what is shown (psdBand), once computed. */
    get psd() { return psdData; },
    /** Draw a baseline's histograms and PSDs dashed beside what is shown (null: none). */
    setBaseline(base) {
      psdPlot.setBaseline(base ? base.psd : null);
      if (shown && shown.grid) shown.grid.setBaseline(base ? base.hists : null);
      baselineShown = base;
      drawPsd();
    },
  };
}
