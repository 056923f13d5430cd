// The page's entry: load the wasm once, make the worker pool, wire the form
// and the views (each its own module) together, and window.halfcar. Numbers
// come from the wasm API only; no module of the page computes them.

import init, * as wasm from '../pkg/halfcar.js';
import { createBatchServer } from './batch-loop.js';
import { createPool, createMainThreadExecutor } from './pool.js';
import { createForm } from './state.js';
import { createHashLink } from './hash.js';
import { createMeanVehicleView } from './mean-vehicle.js';
import { createRunView } from './run-view.js';
import { createStudyView } from './study.js';
import { createSensitivityView } from './sensitivity.js';
import { createSweepView } from './sweep.js';
import { createRideView } from './ride.js';
import { createTabs } from './tabs.js';
import { createLayout } from './layout.js';
import { createExplainView } from './explain.js';
import { wireImportExport } from './import-export.js';
import { createNotices } from './notices.js';
import { workerCount } from './workers.js';
import { byId } from './dom.js';
import { message as messageOf } from './format.js';
import { createCompareView } from './compare.js';
import { createDock } from './dock.js';
import { renderPrintInputs } from './print-inputs.js';
import { wireColumnToggles, watchOverflow } from './results.js';
import { createDiagram } from './diagram.js';
import { createPresets } from './presets.js';
import { createPresent } from './present.js';
import { createStaleMark, inputsKey } from './stale.js';
import { yieldToPage } from './plots.js';

// window.halfcar exists from the start, so tests can wait for `ready`.
let resolveReady;
let rejectReady;
const ready = new Promise((res, rej) => { resolveReady = res; rejectReady = rej; });
/** A call's options read by the core, as strictly as a config (callOptions): an unknown name or a wrong type throws, naming it. */
const optionsOf = (call, opts) => wasm.callOptions(call, opts);
const api = {
  ready,
  /** Run a config; resolves to exactly what `halfcar run --config FILE` prints. */
  run: (config, opts) => ready.then(() => app.runAndShow(config, optionsOf('run', opts))),
  /**
   * The paper study of `config` (or the form's): only its band_rad_s, method, samples and seed (the core's
   * studyConfig refuses any other field by name); resolves to [{varied, comparison, summary}].
   */
  study: (config, opts) => ready.then(() => app.study(config, optionsOf('study', opts))),
  /** Sobol indices of a config on the pool; resolves to SobolCollector.finish() (= `halfcar sensitivity --json` outputs). */
  sensitivity: (config, opts) => ready.then(() => app.sensitivity(config, optionsOf('sensitivity', opts))),
  /**
   * A speed sweep: `config` (or the form's) at the speeds {lo, hi, n} (m/s); resolves to exactly what
   * `halfcar sweep --config FILE --speeds LO:HI:N --json` prints.
   */
  sweep: (config, opts) => ready.then(() => app.sweep(config, optionsOf('sweep', opts))),
  /**
   * A ride in the time domain of `config` (or the form's), {duration (s), dt (s), vehicle ("mean" or a sample
   * index)}; resolves to exactly what `halfcar simulate --config FILE --duration S --dt S --vehicle V --json` prints.
   */
  simulate: (config, opts) => ready.then(() => app.simulate(config, optionsOf('simulate', opts))),
  /** Interval bounds over mean ± k·σ; resolves to intervalBounds(config, k) (= `halfcar interval --json` result). */
  interval: (config, k) => ready.then(() => app.interval(config, k)),
  /** Cancel whatever runs. */
  cancel: () => app && app.cancel(),
  _test: {
    crashNextBatch: () => app.pool.crashNextBatch(),
    poolInfo: () => app.pool.info,
    rideFrames: () => app.rideView.frameStats(),
    ridePlay: (on) => app.rideView.setPlaying(on),
    modeState: () => app.meanVehicle.animation.state(),
    modePlay: (on) => app.meanVehicle.animation.setPlaying(on),
    explainDocument: () => app.explainView.document,
    /** The wasm modeMotion of a config's mean vehicle (the animation's frames), for a comparison with `halfcar modes`. */
    modeMotion: (config, mode, kind, frames, periods) => wasm.modeMotion(config, mode, kind, frames, periods),
    /** Show the Calculator's group (and pane) holding the element of `selector`, as its tab would (layout.js). */
    reveal: (selector) => {
      const el = document.querySelector(selector);
      return app.explainView.reveal(el) || app.layout.reveal(el);
    },
  },
};
window.halfcar = api;
let app = null;

const notice = createNotices(byId('notices'));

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

// ---- the form's own controls ------------------------------------------------------------------

/**
 * Validate on every edit, submit runs `onSubmit(config)` (or `onRefused(errors)`
 * when the inputs have errors), and the buttons beside the inputs.
 */
function wireFormEvents(form, onSubmit, onRefused) {
  const formEl = byId('config-form');
  formEl.addEventListener('input', (ev) => {
    if (ev.target && ev.target.id === 'n-all') return;
    if (ev.target && ev.target.id === 'import-file') return;
    if (ev.target && ev.target.id === 'workers') return;
    form.validate();
  });
  formEl.addEventListener('change', (ev) => {
    if (ev.target && (ev.target.name === 'method' || ev.target.name === 'rear_input' || ev.target.id === 'road-class')) form.validate();
  });
  formEl.addEventListener('submit', (ev) => {
    ev.preventDefault();
    const { config, errors } = form.validate();
    if (config) onSubmit(config);
    else onRefused(errors);
  });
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
}

// ---- the app ---------------------------------------------------------------------------------

async function boot() {
  createPresent(); // before anything is drawn: ?present applies from the first frame
  const module = await compileWasm();
  await init({ module_or_path: module });
  byId('version').textContent = wasm.version();
  // The views are made in a few tasks (a frame between them), not one that freezes the page at start.
  // An edit meanwhile is validated with everything else by link.start below (onChange waits for `wired`).
  let wired = false;
  await yieldToPage();

  const pool = createPool({
    module,
    createWorker: EMBED ? () => EMBED.createWorker() : () => new Worker(new URL('./worker.js', import.meta.url), { type: 'module' }),
    createFallback: () => createMainThreadExecutor(wasm, createBatchServer),
    // Computing on the main thread concerns every view; a restarted worker, the view of its run (the one shown).
    onNotice: ({ level, text }) => notice(level, text, /main thread/.test(text) ? { sticky: true, view: '*' } : {}),
  });

  // Every validation of the inputs updates Run and the errors beside it, the stale banner, the
  // link and the views (the first is link.start's form.write below, once they all exist).
  const form = createForm(wasm, {
    onChange: ({ config, errors }) => {
      if (!wired) return;
      diagram.update(errors);
      presetMenu.sync(config);
      dock.show(errors);
      markStale();
      if (!config) {
        settingsShown = null;
        meanVehicle.invalid();
        // The views' results are now of other inputs than the current ones (they mark it).
        showViewSettings(null);
        return;
      }
      link.show(config);
      // The same inputs validated again (Run re-validates before it starts): the views already show them.
      const key = JSON.stringify(config);
      if (key === settingsShown) return;
      settingsShown = key;
      meanVehicle.show(config);
      showViewSettings(config);
      explainView.showSettings();
      // What a run of these inputs shows at its start, computed in a quiet moment.
      clearTimeout(prefetchTimer);
      prefetchTimer = setTimeout(() => runView.prefetch(config), 300);
    },
  });
  /**
   * The result views follow the inputs (null: not valid): a view without results
   * shows what its Run would compute; one with results keeps their settings and
   * marks them while they are not of the current inputs.
   */
  function showViewSettings(cfg) {
    studyView.showSettings(cfg);
    sensView.showSettings(fixedN(cfg));
    sweepView.showSettings(fixedN(cfg));
    rideView.showSettings(cfg);
  }
  let prefetchTimer = null;
  let settingsShown = null; // the config (as JSON) the views' settings last showed
  const params = form.params;
  const calcMark = createStaleMark({ root: byId('results'), banner: byId('stale-banner'), current: () => inputsKey(form.current.config) });
  const dock = createDock({ params, isCalc: () => !byId('view-calc').hidden, reveal: (el) => layout && layout.reveal(el) });
  let layout = null;

  /**
   * The results describe the inputs shown, or say they do not: after an edit
   * (or a link, or a file) the results dim, with the banner; Copy link and
   * the exports keep carrying the run's inputs.
   */
  function markStale() {
    const s = runView && runView.shown;
    const formCfg = form.current.config;
    // Before any run (the empty tables, cfg null) nothing is stale.
    const stale = calcMark.set(s && s.cfg ? inputsKey(s.cfg) : null);
    byId('export-config').disabled = !(s || formCfg);
    meanVehicle.note(stale ? 'It follows the inputs as you type (it is instant): these are the edited inputs, not those of the Calculator\'s Monte-Carlo results.' : '');
  }
  /** Workers of a run: `requested` (window.halfcar's {workers}, already checked by the core's callOptions) if given, else the form's choice. */
  const workersFor = (requested) => workerCount(requested, form.workers());
  /**
   * The config of an API call: the one given (anything but undefined, for the core to read: `false` is
   * refused there, not taken for none), else the form's (if valid), else the defaults.
   */
  const configOr = (config) => (config !== undefined ? config : form.current.config || form.defaults);
  const baseConfig = () => form.current.config;
  /**
   * A config without the Calculator's run settings `target` and `limits`:
   * the study, the Sensitivity view and the sweep use a fixed N and report no
   * exceedance (the core refuses both there, as the CLI does, when they are
   * passed in explicitly to window.halfcar).
   */
  const fixedN = (cfg) => {
    if (!cfg || (!cfg.target && !cfg.limits)) return cfg;
    const { target: _t, limits: _l, ...rest } = cfg;
    return rest;
  };
  const fixedConfig = () => fixedN(form.current.config);
  const fixedOr = (config) => (config !== undefined ? config : fixedN(form.current.config) || form.defaults);
  /** The interval bounds computed in the Sensitivity view for the inputs of `cfg`, or null. */
  const boundsFor = (cfg) => sensView.boundsFor(fixedN(cfg));

  const link = createHashLink({ bindings: wasm, form, notice });
  const diagram = createDiagram({ params, defaults: form.defaults });
  const presetMenu = createPresets({ bindings: wasm, form, notice });
  const meanVehicle = createMeanVehicleView(wasm);
  await yieldToPage();
  let compare = null;
  const runView = createRunView({
    bindings: wasm,
    pool,
    notice,
    boundsFor,
    onBusy: (busy) => {
      form.lock(busy);
      byId('lock-note').hidden = !busy;
    },
    onShown: (state) => {
      markStale();
      renderPrintInputs(byId('print-inputs'), state.cfg, params);
      if (compare) compare.update(state);
    },
  });
  compare = createCompareView({ bindings: wasm, pool, runView, notice });
  byId('restore-run-inputs').addEventListener('click', () => {
    const s = runView.shown;
    if (s) form.write(s.cfg);
  });
  /**
   * The other views' "Put … inputs back" (stale.js putBack): the same path as the Calculator's
   * button (form.write: validation, the link, every view), with the current inputs merged with what
   * the view's results depend on (`merge`), so that the rest of the form stays. Not during a run.
   */
  const putInputs = (merge) => {
    if (!form.locked) form.write(merge(form.current.config));
  };
  wireColumnToggles(document.querySelector('.column-toggles'), () => [document.getElementById('summary-table'), document.getElementById('compare-table')]);
  watchOverflow(byId('summary-wrap'), byId('summary-scroll-hint'));
  await yieldToPage();
  const studyView = createStudyView({ bindings: wasm, pool, baseConfig, workers: workersFor, putInputs });
  const tabs = createTabs(['tab-calc', 'tab-modes', 'tab-study', 'tab-sens', 'tab-sweep', 'tab-ride', 'tab-explain']);
  layout = createLayout({ views: tabs, bindings: wasm });
  const explainView = createExplainView({ bindings: wasm, baseConfig, tabs });
  const sweepView = createSweepView({ bindings: wasm, pool, baseConfig: fixedConfig, workers: workersFor, notice, putInputs });
  const rideView = createRideView({ compute: (...args) => pool.call('simulateRide', ...args), baseConfig, putInputs });
  const sensView = createSensitivityView({
    bindings: wasm,
    pool,
    baseConfig: fixedConfig,
    workers: workersFor,
    onBounds: () => runView.showBounds(),
    showStudy: () => tabs.select('tab-study', { focus: true }),
    putInputs,
  });
  wireImportExport({
    bindings: wasm,
    form,
    notice,
    completed: () => runView.completed,
    shownConfig: () => (runView.shown ? runView.shown.cfg : null),
    boundsFor,
    sobolFor: (cfg) => sensView.sobolFor(cfg),
    comparisons: () => studyView.comparisons,
    compare,
    runView,
  });
  wireFormEvents(form, (config) => {
    runView.run(config, { workers: workersFor() }).catch(() => { /* shown in the page */ });
    layout.showResults(); // on one column (a phone) the results pane, on any screen the results' head in view
  }, (errors) => dock.refuse(errors));

  await yieldToPage();
  wired = true;
  link.start();
  pool.prepare(form.workers());

  return {
    pool,
    // The form shows the inputs of what runs (the results always describe the inputs shown).
    runAndShow: (config, { workers } = {}) => {
      const w = workersFor(workers);
      form.write(wasm.normalizeConfig(config));
      return runView.run(config, { workers: w });
    },
    study: async (config, { workers } = {}) => studyView.run(config !== undefined ? wasm.studyConfig(config) : configOr(config), { workers: workersFor(workers) }),
    sensitivity: (config, { workers } = {}) => sensView.runSobol(fixedOr(config), { workers: workersFor(workers) }),
    interval: (config, k = 1) => sensView.interval(fixedOr(config), k),
    sweep: (config, { speeds, workers } = {}) => sweepView.run(fixedOr(config), { speeds, workers: workersFor(workers) }),
    rideView,
    meanVehicle,
    explainView,
    layout,
    simulate: (config, { duration, dt, vehicle } = {}) => rideView.run(wasm.normalizeConfig(configOr(config)), { duration, dt, vehicle }),
    cancel: () => {
      sensView.cancel('cancelled');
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
    notice('error', `halfcar could not start: ${messageOf(e)}`, { sticky: true, view: '*' });
    byId('progress-text').textContent = 'Not available.';
    byId('run').disabled = true;
    rejectReady(e);
  });
