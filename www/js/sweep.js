// The "Speed sweep" view: the Calculator's inputs run at N speeds from LO to
// HI (sweepSpeeds: the CLI's speeds) as one job on the pool
// (job-scheduler.js), each speed's summary plotted as it completes (the
// mean and the 5–95 % band of the chosen outputs against speed; the ISO
// 2631-1 comfort bands behind ride_av) and listed in a table, then the CLI's
// sweep JSON (sweepDocument) and its report (renderSweepReport). Every
// number is the core's; this file picks what to draw.

import { h, byId, replace, rich, download } from './dom.js';
import { int, compact, duration, settingsText, message as messageOf } from './format.js';
import { createRunControls, USER_CANCEL } from './run-controls.js';
import { accumulateSweep } from './job-scheduler.js';
import { createSweepPlots } from './plots.js';
import { groupedOutputs, shortLabel, statsOf } from './results.js';
import { parseNumber } from './state.js';
import { createStaleMark, inputsKey, withRunSettingsOf } from './stale.js';

/** The outputs plotted until the user chooses others. */
export const DEFAULT_SWEEP_OUTPUTS = ['seat_accel_wk_rms', 'ride_av'];
/** The ride's r.m.s. outputs, offered first. */
const RIDE_OUTPUTS = ['ride_av', 'seat_accel_wk_rms', 'pitch_accel_we_rms', 'seat_accel_rms'];

/** A speed for display: at most six significant digits (10, 12.5, 33.3333). */
const speedText = (v) => String(Number(v.toPrecision(6)));

/**
 * What a sweep depends on: the config but its speed (each run has its own) and the speeds; null
 * without a config (speeds null: not valid).
 */
export function sweepKey(cfg, speeds) {
  if (!cfg) return null;
  const { speed: _speed, ...road } = cfg.road;
  return inputsKey([{ ...cfg, road }, speeds]);
}

/**
 * @param o.bindings    wasm bindings (sweepSpeeds, sweepDocument, renderSweepReport, normalizeConfig, outputInfo, rmsInfo)
 * @param o.pool        the worker pool
 * @param o.baseConfig  () => the Calculator's valid config, or null
 * @param o.workers     () => the worker count of a sweep started by its button
 * @param o.notice      (level, text) => void
 * @param o.putInputs   (merge) => void: the Calculator's form gets merge(its config, null while not valid)
 */
export function createSweepView({ bindings, pool, baseConfig, workers, notice = () => {}, putInputs = () => {} }) {
  const rmsInfo = bindings.rmsInfo();
  const controls = createRunControls({
    runBtn: byId('sweep-run'),
    cancelBtn: byId('sweep-cancel'),
    progress: byId('sweep-progress'),
    text: byId('sweep-progress-text'),
    onCancel: (reason) => pool.cancel(reason),
  });
  const plots = createSweepPlots(byId('sweep-plots'));
  const jsonBtn = byId('sweep-json');
  const reportBtn = byId('sweep-report');
  const errEl = byId('sweep-speeds-err');
  // The core's one-sentence reading of the comfort verdicts across speeds (the document's comfort_reading),
  // above the table whose verdict column it sums up.
  const reading = h('p', { id: 'sweep-reading', class: 'sweep-reading', hidden: true });
  byId('sweep-table').before(reading);
  const showReading = (doc) => {
    reading.textContent = doc && doc.comfort_reading ? doc.comfort_reading : '';
    reading.hidden = !reading.textContent;
  };
  const inputs = ['sweep-lo', 'sweep-hi', 'sweep-n'].map(byId);
  const chosen = new Set(DEFAULT_SWEEP_OUTPUTS);
  let outputs = []; // the outputs of the method shown in the checkboxes (with the r.m.s. rows)
  let method = null;
  /** What is drawn: {cfg, speeds, summaries (so far, in speed order)}; the document once complete. */
  let shown = null;
  let lastDocument = null;
  // The curves are of the inputs and speeds of the sweep that drew them (its settings line), marked when those differ.
  // Its button puts back the sweep's speeds and inputs, but the Calculator's speed, target and limits (unused here).
  const mark = createStaleMark({
    root: byId('sweep-results'),
    banner: byId('sweep-stale'),
    current: () => sweepKey(baseConfig(), parseSpeeds().speeds),
    putBack: {
      button: byId('sweep-restore'),
      focus: byId('sweep-run'),
      put: ({ cfg, spec }) => {
        [inputs[0].value, inputs[1].value, inputs[2].value] = [String(spec.lo), String(spec.hi), String(spec.n)];
        readSpeeds();
        putInputs((cur) => {
          const c = withRunSettingsOf(cfg, cur);
          return cur ? { ...c, road: { ...c.road, speed: cur.road.speed } } : c;
        });
        showCost(baseConfig());
      },
    },
  });

  /** The settings line: the inputs of the sweep shown, else what Run sweeps (the Calculator's inputs). */
  function showSettingsOf(cfg) {
    replace(byId('sweep-settings'), rich(`${settingsText(cfg, { road: 'sweep' })}`));
  }

  // ---- the outputs to plot ---------------------------------------------------------------

  /** The plot choices of a method's outputs: the r.m.s. rows first (the ride's), then the rest, as the table groups them. */
  function buildChoices(m) {
    if (m === method) return;
    method = m;
    const own = bindings.outputInfo(m);
    outputs = [...rmsInfo, ...own];
    const ride = RIDE_OUTPUTS.map((k) => outputs.find((o) => o.key === k)).filter(Boolean);
    const groups = [['ride', 'Ride comfort (r.m.s.)', ride],
      ...groupedOutputs(outputs.filter((o) => !RIDE_OUTPUTS.includes(o.key))).sort(([a], [b]) => (a === 'rms' ? -1 : b === 'rms' ? 1 : 0))];
    replace(byId('sweep-outputs'), groups.map(([group, title, rows]) => h('div', { class: 'sweep-group', 'data-group': group },
      h('p', { class: 'sweep-group-title' }, title),
      rows.map((o) => h('label', { class: 'inline sweep-choice', title: o.label },
        h('input', { type: 'checkbox', value: o.key, checked: chosen.has(o.key), onchange: (ev) => {
          if (ev.target.checked) chosen.add(o.key);
          else chosen.delete(o.key);
          draw();
        } }),
        h('span', {}, rich(shortLabel(o))), h('code', { class: 'out-key' }, o.key))))));
  }

  /**
   * The Calculator's inputs changed (`cfg`, null while not valid): the settings line and the output
   * choices follow them while no sweep is shown (else they stay the sweep's), the cost while none runs.
   */
  function showSettings(cfg) {
    mark.check();
    if (!cfg || controls.busy) return;
    if (!mark.showing) {
      buildChoices(cfg.method);
      showSettingsOf(cfg);
    }
    showCost(cfg);
  }

  // ---- the speeds -------------------------------------------------------------------------

  /** The speeds the inputs ask for (the core's sweepSpeeds): {speeds, lo, hi, n}, or {error, bad} (per input). */
  function parseSpeeds() {
    const [lo, hi, n] = inputs.map((el) => parseNumber(el.value));
    let error = null;
    let speeds = null;
    const bad = [lo, hi, n].map((r) => Boolean(r.error));
    if (bad.some(Boolean)) {
      const names = ['From', 'To', 'Speeds N'].filter((_, i) => bad[i]);
      error = `${names.join(', ')}: not a number`;
    } else if (!Number.isInteger(n.value)) {
      bad[2] = true;
      error = `Speeds N: ${inputs[2].value.trim()} is not a whole number (2 to 200)`;
    } else {
      try {
        speeds = Array.from(bindings.sweepSpeeds(lo.value, hi.value, n.value));
      } catch (e) {
        // The core's rule, in the form's words (the inputs are named, not LO:HI:N; "above LO" says the value).
        const rule = e && e.rule ? e.rule.replace(/ above LO \(m\/s\)/, ` above ${lo.value} m/s, the lowest speed`).replace(/ (LO|HI|N)\b/g, '') : '';
        error = rule ? `Speeds ${lo.value} to ${hi.value} m/s, N = ${n.value}: ${rule}` : messageOf(e);
        bad.fill(true);
      }
    }
    return error ? { error, bad } : { speeds, lo: lo.value, hi: hi.value, n: n.value };
  }

  /** parseSpeeds, its error shown at the inputs. */
  function readSpeeds() {
    const r = parseSpeeds();
    inputs.forEach((el, i) => (r.error && r.bad[i] ? el.setAttribute('aria-invalid', 'true') : el.removeAttribute('aria-invalid')));
    errEl.hidden = !r.error;
    errEl.textContent = r.error || '';
    return r;
  }

  function showCost(cfg) {
    const r = readSpeeds();
    byId('sweep-cost').textContent = r.error || !cfg ? '' : `${r.speeds.length} runs of ${int(cfg.samples)} samples: ${int(r.speeds.length * cfg.samples)} samples in all.`;
  }
  for (const el of inputs) {
    el.addEventListener('input', () => {
      showCost(baseConfig());
      mark.check();
    });
  }

  // ---- drawing ----------------------------------------------------------------------------

  function draw() {
    if (!shown || !shown.summaries.length) {
      plots.clear();
      return;
    }
    const done = shown.summaries;
    const speeds = shown.speeds.slice(0, done.length);
    const items = outputs.filter((o) => chosen.has(o.key)).map((o) => {
      const stats = done.map((s) => statsOf(s, o));
      const comfort = o.key === 'ride_av' && done[0].comfort && done[0].comfort.ride_av ? done[0].comfort.ride_av.bands : null;
      return {
        key: o.key,
        label: shortLabel(o),
        unit: o.unit,
        speeds,
        mean: stats.map((st) => (st ? st.mean : null)),
        p05: stats.map((st) => (st ? st.p05 : null)),
        p95: stats.map((st) => (st ? st.p95 : null)),
        bands: comfort,
      };
    });
    plots.show(items);
    drawTable(speeds, done, outputs.filter((o) => chosen.has(o.key)));
  }

  /** The numbers of the charts: per speed, each chosen output's mean [5 %, 95 %], and the comfort verdict. */
  function drawTable(speeds, summaries, chosenOutputs) {
    const table = h('table', { class: 'summary compact', id: 'sweep-table-el' },
      h('caption', {}, 'Per speed: the mean and, small, the 5–95 % range of the vehicles'),
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col', class: 'num' }, 'v (m/s)'),
        chosenOutputs.map((o) => h('th', { scope: 'col', class: 'num', title: o.label }, h('code', {}, o.key), o.unit && o.unit !== '–' ? ` (${o.unit})` : '')),
        h('th', { scope: 'col' }, 'comfort (ISO 2631-1)'))),
      h('tbody', {}, summaries.map((s, i) => h('tr', { 'data-speed': String(speeds[i]) },
        h('th', { scope: 'row', class: 'num' }, speedText(speeds[i])),
        chosenOutputs.map((o) => {
          const st = statsOf(s, o);
          return h('td', { class: 'num', 'data-key': o.key }, st ? compact(st.mean) : '—',
            st ? h('span', { class: 'range' }, ` ${compact(st.p05)}–${compact(st.p95)}`) : null);
        }),
        h('td', { class: 'verdict-cell' }, s.comfort && s.comfort.ride_av ? s.comfort.ride_av.verdict : '—')))));
    replace(byId('sweep-table'), table);
  }

  // ---- the sweep --------------------------------------------------------------------------

  /**
   * Run `config` at the speeds {lo, hi, n}; resolves to the CLI's sweep
   * JSON (sweepDocument). Rejects with the core's error for bad speeds or a
   * bad config, CancelledError when cancelled.
   */
  async function run(config, { speeds: spec, workers: size = workers() } = {}) {
    // `spec` is numbers: window.halfcar.sweep's options are read by the core (callOptions), the view's from its
    // inputs (parseSpeeds); their rules are the core's (sweepSpeeds).
    const speeds = Array.from(bindings.sweepSpeeds(spec.lo, spec.hi, spec.n));
    const cfg = bindings.normalizeConfig(config);
    const configs = speeds.map((v) => bindings.normalizeConfig({ ...cfg, road: { ...cfg.road, speed: v } }));
    // The inputs show the speeds of the sweep shown.
    [inputs[0].value, inputs[1].value, inputs[2].value] = [String(spec.lo), String(spec.hi), String(spec.n)];
    readSpeeds();
    showCost(cfg);
    buildChoices(cfg.method);
    shown = { cfg, speeds, summaries: [] };
    lastDocument = null;
    showReading(null);
    jsonBtn.disabled = true;
    reportBtn.disabled = true;
    showSettingsOf(cfg);
    mark.set(sweepKey(cfg, speeds), { cfg, spec: { lo: spec.lo, hi: spec.hi, n: spec.n } });
    byId('sweep-note').textContent = '';
    draw();
    const total = speeds.length * cfg.samples;
    let merged = 0;
    const paint = controls.painter(() => controls.show(merged, total, { label: `${shown.summaries.length} of ${speeds.length} speeds done` }));
    const drawSoon = controls.painter(draw);
    for (const el of document.querySelectorAll('.sweep-lockable input')) el.disabled = true;
    try {
      return await controls.run(total, async () => {
        const summaries = await accumulateSweep(configs, {
          pool,
          bindings,
          workers: size,
          onMerged: (n) => { merged = n; paint(); },
          onSpeed: (i, summary) => {
            shown.summaries.push(summary);
            drawSoon();
          },
        });
        const doc = bindings.sweepDocument(summaries);
        lastDocument = doc;
        showReading(doc);
        draw();
        jsonBtn.disabled = false;
        reportBtn.disabled = false;
        controls.finish(`Done: ${speeds.length} speeds × ${int(cfg.samples)} samples in ${duration(controls.seconds())}.`);
        replace(byId('sweep-note'), rich(`Shown: ${settingsText(cfg, { road: 'sweep' })}; ${speeds.length} speeds from ${speedText(speeds[0])} to ${speedText(speeds[speeds.length - 1])} m/s. `
          + 'Mean (black) and the 5–95 % band of the vehicles (shaded) at each speed. '
          + 'Weighted values and a_v are integrated over the run\'s band; behind ride_av, the reaction bands of ISO 2631-1 Annex C (they overlap as published).'));
        return doc;
      }, { cancelled: (e) => `Cancelled (${e.message === USER_CANCEL ? 'by you' : e.message}) after ${shown.summaries.length} of ${speeds.length} speeds; the speeds done are drawn.` });
    } catch (e) {
      // The speeds done stay drawn (of `cfg`); with none, the view is back to what Run would sweep.
      if (!shown.summaries.length) {
        mark.set(null);
        showSettings(baseConfig());
      }
      throw e;
    } finally {
      for (const el of document.querySelectorAll('.sweep-lockable input')) el.disabled = false;
      draw();
    }
  }

  byId('sweep-run').addEventListener('click', () => {
    const base = baseConfig();
    if (!base) {
      byId('sweep-progress-text').textContent = 'Fix the inputs in the Calculator view first (the sweep runs them at each speed).';
      return;
    }
    const r = readSpeeds();
    if (r.error) {
      inputs[0].focus();
      return;
    }
    run(base, { speeds: { lo: r.lo, hi: r.hi, n: r.n } }).catch((e) => {
      if (!(e && e.cancelled)) byId('sweep-progress-text').textContent = `Failed: ${messageOf(e)}`;
    });
  });

  const stem = () => {
    const s = lastDocument.speeds;
    return `halfcar-sweep-${s[0]}-${s[s.length - 1]}-${s.length}speeds-N${shown.cfg.samples}-seed${shown.cfg.seed}`;
  };
  jsonBtn.addEventListener('click', () => {
    if (lastDocument) download(`${stem()}.json`, `${JSON.stringify(lastDocument, null, 2)}\n`);
  });
  reportBtn.addEventListener('click', () => {
    if (!lastDocument) return;
    try {
      const generated = new Date().toISOString().replace('T', ' ').replace(/\.\d+Z$/, ' UTC');
      download(`${stem()}-report.html`, bindings.renderSweepReport(lastDocument, generated), 'text/html');
    } catch (e) {
      notice('error', `The sweep report could not be made: ${messageOf(e)}`);
    }
  });

  return {
    run,
    get running() { return controls.busy; },
    /** The sweep JSON of the last complete sweep, or null. */
    get document() { return lastDocument; },
    showSettings,
  };
}
