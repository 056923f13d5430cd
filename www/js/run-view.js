// The Calculator's Monte-Carlo run: launched on the pool, drawn while it
// runs (progress line, summary and FOSM tables, histograms, at most every
// PLOT_INTERVAL_MS), then finished, cancelled or failed; the PSDs of a
// finished run, the interval-bound whiskers on the histograms, and the
// enabled state of the exports of the last complete run.
//
// The main thread never works through every output's kept samples in one
// task: while a run goes on, each frame brings a few outputs' quantiles and
// histograms up to date (Accumulator.refresh, REFRESH_SLICE_MS), and the
// tables and charts show them as last refreshed (progressSummary,
// progressHistogram); when the run ends, the outputs are refreshed one per
// task before the exact summary is read, which then costs only the moments.

import { byId, h, framePainter } from './dom.js';
import { int, sig, duration, message as messageOf } from './format.js';
import { createHistogramGrid, createPsdPlot, createConvergenceView, yieldToPage } from './plots.js';
import { createSummaryTable, runNotes, renderWarnings, renderComfort, rideNote } from './results.js';
import { createFosmTable, fosmContainer } from './fosm.js';
import { createRunControls, progressLine } from './run-controls.js';
import { workersText } from './workers.js';
import { mergeBatch } from './batch-loop.js';

const PLOT_INTERVAL_MS = 200; // redraw the plots at most this often during a run
const TABLE_INTERVAL_MS = 1000; // and the tables (their layout is the costlier part of a frame)
const REFRESH_SLICE_MS = 4; // main-thread time per frame for bringing outputs' quantiles and histograms up to date
const BINS = 40; // histogram bins (the grid's default)
const PSD_POINTS = 160;
const PSD_SAMPLES = 500;

/** ", target met at N = …" (or not met) for the run's closing line. */
function targetText(t, max) {
  if (!t) return '';
  return t.met ? ` — target met at N = ${int(t.samples)} of at most ${int(max)}` : ` — target not met within N = ${int(max)}`;
}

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
  /** The r.m.s. of the mean squares (rows of the summary table, not columns of a run). */
  const rmsInfo = bindings.rmsInfo();
  /** The summary table's rows for a run's outputs: with each mean square's r.m.s. */
  const tableOutputs = (outputs) => (outputs.some((o) => o.group === 'mean_square') ? [...outputs, ...rmsInfo] : outputs);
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
    home: byId('run'),
  });

  /** The job whose results are on screen: {cfg, acc, table, grid, ...}. */
  let shown = null;
  /** The last job that completed (its accumulator is kept for the exports). */
  let lastComplete = null;
  let jobSeq = 0;
  const psdPlot = createPsdPlot(byId('psd-plot'));
  const convergence = createConvergenceView({ bindings, select: byId('trace-output'), container: byId('trace-plot'), note: byId('trace-note') });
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

  /**
   * The FOSM estimates of a config (they depend on the model, not on N or
   * the seed), computed on a worker and kept for the last few models;
   * resolves to {value} or {value: null, error}. The form's edits ask for
   * them ahead (prefetch), so a run usually finds them ready.
   */
  const fosmCache = new Map(); // model key -> {value, error} once known
  const fosmPending = new Map(); // model key -> Promise of it
  const modelKey = (cfg) => JSON.stringify([cfg.parameters, cfg.road, cfg.band_rad_s, cfg.method]);
  function fosmFor(cfg) {
    const key = modelKey(cfg);
    if (fosmCache.has(key)) return Promise.resolve(fosmCache.get(key));
    if (!fosmPending.has(key)) {
      fosmPending.set(key, pool.call('fosm', cfg).then((value) => ({ value }), (e) => ({ value: null, error: messageOf(e) })).then((f) => {
        fosmPending.delete(key);
        fosmCache.set(key, f);
        while (fosmCache.size > 4) fosmCache.delete(fosmCache.keys().next().value);
        return f;
      }));
    }
    return fosmPending.get(key);
  }

  /** Start a run on the pool; the caller owns (and frees) the returned accumulator. */
  function launch(config, { workers, onProgress }) {
    const cfg = bindings.normalizeConfig(config);
    const acc = new bindings.Accumulator(cfg);
    const nBatches = acc.nBatches;
    const promise = pool.run(cfg, {
      nBatches,
      size: workers,
      // The accumulator says when the run is done (the batches merged in
      // order met its target, or reached a stop: a sample outside the
      // supported range): the pool stops there, as the CLI's run does.
      ordered: true,
      onBatch: (b) => {
        mergeBatch(acc, b.index, b);
        if (onProgress) onProgress(acc);
        return acc.isComplete;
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
      if (shown !== lastComplete) release(shown);
    }
    shown = job;
    if (kept) {
      job.grid = kept.grid;
      job.table = kept.table;
      job.fosm = kept.fosm;
      job.table.reset();
      job.fosm.reset();
    } else {
      job.table = createSummaryTable(byId('summary-wrap'), tableOutputs(job.outputs));
      job.fosm = createFosmTable(fosmContainer(byId('compare-section')), job.outputs);
      job.grid = newGrid(job);
    }
    if (baselineShown) job.grid.setBaseline(baselineShown.hists);
    job.grid.setThresholds(job.cfg ? bindings.histogramThresholds(job.cfg) : null);
    convergence.start(job.cfg);
    // There while the Monte Carlo runs: at once when known, else when the worker answers.
    const known = fosmCache.get(modelKey(job.cfg));
    if (known) job.fosm.setFosm(known.value, known.error);
    job.fosmReady = fosmFor(job.cfg).then((f) => {
      if (shown === job && !known) job.fosm.setFosm(f.value, f.error);
    });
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
    renderWarnings(byId('run-warnings'), null);
    showRide(job.cfg, null);
    resultsStatus.textContent = `Running: N = ${int(job.cfg.samples)}, seed ${job.cfg.seed}, ${job.cfg.method} method, ${workersText(job.size)}${pool.info.mainThread ? ' (main thread)' : ''}…`;
  }

  /**
   * Draw what `job` has merged: as last refreshed while it runs, exactly
   * (`final`, after refreshAll) when it has ended. Returns the summary drawn.
   */
  function drawJob(job, { final = false } = {}) {
    if (job !== shown || job.acc.mergedSamples === 0) return undefined;
    const acc = job.acc;
    const summary = final ? acc.summary() : acc.progressSummary();
    const now = performance.now();
    if (final || now - (job.lastTables || 0) >= TABLE_INTERVAL_MS) {
      job.lastTables = now;
      job.table.update(summary);
      if (job.fosm) job.fosm.update(summary);
    }
    const histograms = { histogram: (key, bins) => (final ? acc.histogram(key, bins) : acc.progressHistogram(key, bins)) };
    job.grid.update(histograms, summary, BINS, { all: final });
    convergence.update(acc, summary);
    byId('run-notes').textContent = runNotes(summary, keepCap);
    renderWarnings(byId('run-warnings'), summary);
    return summary;
  }

  /**
   * The ride-comfort parts of what is shown: the note on the weighted rows
   * (their band) and the ISO 2631-1 verdict of a complete summary; hidden
   * while a run goes on and when there is none.
   */
  function showRide(cfg, summary) {
    const note = byId('ride-note');
    note.hidden = !cfg;
    note.textContent = cfg ? rideNote(cfg) : '';
    byId('comfort-section').hidden = !renderComfort(byId('comfort-scale'), byId('comfort-verdict'), summary && summary.comfort);
  }

  /** Refresh `job`'s outputs in turn for about REFRESH_SLICE_MS (at least one). */
  function refreshSome(job) {
    const t0 = performance.now();
    const n = job.outputs.length;
    for (let i = 0; i < n; i += 1) {
      job.acc.refresh(job.outputs[job.nextRefresh].key, BINS);
      job.nextRefresh = (job.nextRefresh + 1) % n;
      if (performance.now() - t0 >= REFRESH_SLICE_MS) break;
    }
  }

  /** Every output of `job` refreshed, one per task; stops early if the job is released. */
  async function refreshAll(job) {
    for (const o of job.outputs) {
      if (job.released) return;
      job.acc.refresh(o.key, BINS);
      await yieldToPage();
    }
  }

  /** Free `job`'s accumulator, or, while it is being finished, once that is done. */
  function release(job) {
    if (!job || !job.acc || job.released) return;
    if (job.finishing) {
      job.releaseLater = true;
      return;
    }
    job.released = true;
    job.acc.free();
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
      refreshSome(job);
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
    const job = { id: ++jobSeq, ...launched, t0, lastDraw: t0, drawCost: 0, finished: false, nextRefresh: 0 };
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
      // The exact summary, read after every output is refreshed (one per task),
      // with the FOSM estimates beside it.
      job.finishing = true;
      try {
        await refreshAll(job);
        await job.fosmReady;
      } finally {
        job.finishing = false;
      }
      const summary = drawJob(job, { final: true }) || job.acc.summary();
      job.summary = summary;
      // Complete: it is the run the exports use (even if a new run started
      // while it was finished, as if it had ended a moment earlier).
      job.releaseLater = false;
      if (lastComplete && lastComplete !== job) release(lastComplete);
      lastComplete = job;
      if (shown !== job) return summary;
      const secs = (performance.now() - job.t0) / 1000;
      const used = summary.samples;
      const st = summary.stopped;
      controls.finish(st
        ? `Stopped at sample ${int(st.sample)} of ${int(job.cfg.samples)} (outside the supported range, see the notes): the results are those of the ${int(used)} samples before it.`
        : `Done: ${int(used)} samples in ${duration(secs)} (${int(used / Math.max(secs, 1e-3))} samples/s)${targetText(summary.target, job.cfg.samples)}.`);
      resultsStatus.textContent = `N = ${int(used)}${st ? ` (stopped at sample ${int(st.sample)} of ${int(job.cfg.samples)})` : ''}${summary.target ? ` (target ${summary.target.met ? 'met' : 'not met'}; at most ${int(job.cfg.samples)})` : ''}, seed ${job.cfg.seed}, ${job.cfg.method} method, band ${job.cfg.band_rad_s.map((x) => Number(x.toPrecision(6))).join('–')} rad/s.`;
      setExports(true);
      showRide(job.cfg, summary);
      if (shown === job) setBusy(false);
      computePsd(job);
      showBandEffect(job);
      if (shown === job) tell(job, { complete: true });
      return summary;
    } catch (e) {
      job.finished = true;
      if (shown === job) {
        setBusy(false);
        hidePsd();
        // The partial results exactly (quantiles of every sample merged).
        job.finishing = true;
        try {
          await refreshAll(job);
        } finally {
          job.finishing = false;
        }
        if (job.releaseLater) {
          release(job);
          throw e instanceof Error ? e : new Error(String(e));
        }
        const partial = drawJob(job, { final: true });
        const done = job.acc.mergedSamples;
        if (!done && job.grid) {
          // Nothing of this run to show: no dimmed plots of the previous one either.
          job.grid.destroy();
          job.grid = newGrid(job);
        }
        // The bar as the line states it (it is repainted at most every 100 ms, so it can lag a few batches).
        progress.value = done;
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
      // After the histograms: when the PSDs appear, every chart of the run is drawn.
      await job.grid.settled();
      if (shown !== job) return;
      psdData = psd;
      byId('psd-section').hidden = false;
      byId('psd-plot').hidden = false;
      byId('psd-plot').classList.remove('stale');
      byId('psd-note').textContent = `Two-sided PSDs per rad/s at ${psd.omega_rad_s.length} log-spaced frequencies; shaded: 5–95 % over the first ${int(psd.samples)} samples, dashed: their median, black: the mean vehicle.`
        + (job.cfg.road.rear_input === 'delayed'
          ? ' Rear input delayed: the notches are the wheelbase filter — the rear wheel repeats the front\'s input τ = L/v later, so bounce gets no road input where ωτ is an odd multiple of π, pitch none where it is an even one.'
          : '');
      drawPsd();
    } catch (e) {
      if (shown !== job) return;
      hidePsd();
      byId('psd-section').hidden = false;
      byId('psd-note').textContent = `PSDs: ${messageOf(e)}`;
    }
  }
  /**
   * Why the band matters, in numbers of the run's own mean vehicle: each
   * mean square with the band's lower edge halved, over its value (the
   * core's meanVehicle band_effect, computed on a worker).
   */
  async function showBandEffect(job) {
    const el = byId('band-effect');
    let mv;
    try {
      mv = await pool.call('meanVehicle', job.cfg);
    } catch (_) {
      mv = null;
    }
    if (shown !== job) return;
    const b = mv && mv.band_effect;
    el.hidden = !b;
    if (!b) return;
    const hz = (rad) => sig(rad / (2 * Math.PI), 3); // a unit conversion for display
    const x = (key) => `×${sig(b.ratio[key], 4)}`;
    el.textContent = `Why the band matters: with its lower edge halved (${hz(b.lo_rad_s)} → ${hz(b.halved_lo_rad_s)} Hz), `
      + `the mean vehicle's mean squares become ${x('body')} (body bounce), ${x('pitch')} (pitch) and ${x('front_wheel')} (front wheel), `
      + `but ${x('front_suspension')} (front suspension deflection), ${x('front_tyre_load')} (front tyre load) and ${x('body_accel')} (body acceleration): `
      + 'with S ∝ 1/ω² the displacements grow without limit as the edge goes to 0, while deflections, tyre loads and accelerations converge. '
      + 'A mean square means little without its band.';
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

  /**
   * The results area before any run: the tables and the histogram cards of
   * `method`'s outputs, empty. Built at start-up, so that the first run only
   * fills in numbers (building and first laying out these elements is the
   * costliest single step of a run's start).
   */
  function showEmpty(method) {
    const outputs = bindings.outputInfo(method);
    shown = {
      id: ++jobSeq,
      outputs,
      cfg: null,
      acc: null,
      table: createSummaryTable(byId('summary-wrap'), tableOutputs(outputs)),
      fosm: createFosmTable(fosmContainer(byId('run-notes')), outputs),
      grid: createHistogramGrid(byId('histograms'), outputs),
      finished: true,
    };
    shown.grid.setFreqUnit(freqUnit());
    byId('hist-section').hidden = false;
    byId('hist-note').textContent = 'No run yet: press Run to fill the tables and histograms.';
  }
  showEmpty('modal');

  /** Whiskers on the histograms of `job` when bounds were computed for its inputs. */
  function applyBounds(job) {
    if (!job || !job.grid || !job.cfg) return;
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
    convergence.clear('The running estimates need the samples: Run computes them.');
    byId('run-notes').textContent = runNotes(runOutput, keepCap);
    renderWarnings(byId('run-warnings'), runOutput);
    showRide(cfg, runOutput);
    if (lastComplete && lastComplete !== job && lastComplete.acc) lastComplete.acc.free();
    lastComplete = job;
    progress.max = 1;
    progress.value = 0;
    controls.say('Ready.');
    resultsStatus.textContent = `Restored from ${from} (not computed again): N = ${int(runOutput.samples)}, seed ${cfg.seed}, ${cfg.method} method, band ${cfg.band_rad_s.map((x) => Number(x.toPrecision(6))).join('–')} rad/s. Histograms and the samples CSV need the samples: Run computes them (the same numbers, same seed).`;
    setExports(false);
    byId('export-json').disabled = false;
    computePsd(job);
    showBandEffect(job);
    tell(job, { complete: true, restored: true });
  }

  return {
    run,
    restore,
    /** Compute ahead what a run of `config` shows at its start (the FOSM estimates). */
    prefetch: (config) => { fosmFor(config); },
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
