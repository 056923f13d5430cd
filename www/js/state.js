// UI state: the input form <-> the config object, validation through the
// core (validateConfig: every field's error at once, each with its field
// path), the errors shown at their fields in the user's words (words.js),
// the inputs locked while a run goes on, and the config in the URL hash.
// What the user typed is never rewritten here: inputs change only on an
// explicit load (default, reset, "n for all", import, link).

import { h, s as svgEl, byId, symbol, replace, rich } from './dom.js';
import { int, exact, sig, message as messageOf } from './format.js';
import { workerCount } from './workers.js';
import { errorText } from './words.js';

const TWO_PI = 2 * Math.PI; // Hz <-> rad/s, a unit conversion for display and input only
const NUMBER_RE = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;
const COMMA_RE = /^[+-]?(\d+,\d*|,\d+)([eE][+-]?\d+)?$/;
export const HASH_PREFIX = '#config=';
/** The families of `parameters.P.distribution` (the core's keys) and their names in the table. */
export const DISTRIBUTIONS = [['normal', 'normal'], ['lognormal', 'lognormal'], ['uniform', 'uniform'], ['triangular', 'triangular'], ['fixed', 'fixed']];
/** The choices of `sampling` (the core's keys). */
export const SAMPLING = [['random', 'random'], ['lhs', 'Latin hypercube'], ['sobol', 'Sobol′']];
/** Points of a density sketch (the core's marginalDensity). */
const SKETCH_POINTS = 41;
const SKETCH_W = 80;
const SKETCH_H = 24;
const SKETCH_DEBOUNCE_MS = 150;
/** Largest config document accepted from a link or a file (the core's own limit is 1 MiB). */
export const MAX_CONFIG_CHARS = 1 << 20;

/** Whether the browser's language writes decimals with a comma (de, fr, …): then "1,5" is 1.5. */
export function localeDecimalComma(language = globalThis.navigator && globalThis.navigator.language) {
  try {
    const parts = new Intl.NumberFormat(language || undefined).formatToParts(1.5);
    return parts.some((p) => p.type === 'decimal' && p.value === ',');
  } catch (_) {
    return false;
  }
}
const DECIMAL_COMMA = localeDecimalComma();

/**
 * What a text field holds: {value} (any JS number syntax but hex, Infinity
 * and NaN; a decimal comma, "1,5", where the language writes decimals so),
 * or {error: 'empty' | 'number' | 'comma'} ('comma': a decimal comma where
 * the language writes a point, which gets a hint).
 */
export function parseNumber(text, { comma = DECIMAL_COMMA } = {}) {
  const t = String(text).trim();
  if (t === '') return { error: 'empty' };
  if (NUMBER_RE.test(t)) return { value: Number(t) };
  if (COMMA_RE.test(t)) return comma ? { value: Number(t.replace(',', '.')) } : { error: 'comma' };
  return { error: 'number' };
}

/** The number a text field holds (parseNumber), or undefined. */
export function numberOf(text, options) {
  return parseNumber(text, options).value;
}

/** The page's default: the core's default config (Table 1, 0.5–80 Hz, modal, N = 10 000, seed 1) with CoV 0.1 for all. */
export function pageDefaultConfig(bindings) {
  const cfg = bindings.defaultConfig();
  for (const key of Object.keys(cfg.parameters)) cfg.parameters[key].cov = 0.1;
  return bindings.normalizeConfig(cfg);
}

/** G_d(n0) in the page's words: "256·10⁻⁶ m³" (m³ scaled by 10⁶ for display, as ISO 8608 tabulates it). */
export function gdText(gdM3) {
  const v = gdM3 * 1e6;
  // Whole numbers from 100 on (ISO 8608 tabulates 131072), else three significant digits.
  return `${v >= 100 ? String(Math.round(v)) : String(Number(v.toPrecision(3)))}·10⁻⁶ m³`;
}

/** A class as its option and its info line say it: "class C (Gd(n₀) = 256·10⁻⁶ m³)". */
export function classText(c) {
  return `class ${c.class} (Gd(n₀) = ${gdText(c.gd_n0_m3)})`;
}

/**
 * Put `value` into a <select>: the one rule by which the form writes a choice
 * of a config. A value that is none of its options (a link's road class
 * "Z", a target output "body_rsm") gets an option of its own, marked
 * (`note`), so that the form's config keeps it, the core's message is shown
 * at the select, and nothing of the link is dropped silently.
 */
export function choose(sel, value, note) {
  for (const o of sel.querySelectorAll('option[data-unknown]')) o.remove();
  const v = value === undefined || value === null ? '' : String(value);
  if (v !== '' && ![...sel.options].some((o) => o.value === v)) {
    sel.append(h('option', { value: v, 'data-unknown': true }, `“${v.length > 20 ? `${v.slice(0, 20)}…` : v}” (${note})`));
  }
  sel.value = v;
}

/**
 * The form controller.
 * @param bindings the wasm bindings
 * @param onChange ({config, errors}) => void after every validation
 */
export function createForm(bindings, { onChange = () => {} } = {}) {
  const params = bindings.parameterInfo();
  const defaults = pageDefaultConfig(bindings);
  const maxSamples = bindings.maxSamples();
  /** ISO 8608 classes A … H: {class, gd_n0_m3, lower_m3, upper_m3, a_b_m} (the core's). */
  const roadClasses = bindings.roadClasses();
  // The band as last written to the form: its exact rad/s values are kept
  // while the Hz text is untouched, so no Hz -> rad/s round trip alters them.
  const bandWritten = { lo: { text: '', rad: NaN }, hi: { text: '', rad: NaN } };
  let last = { config: null, errors: [] };
  let marked = [];
  let locked = false;

  // ---- build the parameter table -----------------------------------------------
  const tbody = byId('param-rows');
  for (const p of params) {
    const meanId = `p-${p.key}-mean`;
    const covId = `p-${p.key}-cov`;
    const name = `${p.symbol} (${p.label})`;
    tbody.append(
      h('tr', { 'data-key': p.key },
        // The meaning under the symbol (one column less: the table fits the form's column at 1280 px).
        h('th', { scope: 'row', class: 'sym' }, symbol(p.symbol), h('span', { class: 'meaning' }, p.label)),
        h('td', {}, h('input', { id: meanId, type: 'text', inputmode: 'decimal', size: 9, 'aria-label': `mean of ${name}, ${p.unit}`,
          'aria-describedby': `${meanId}-err`, 'data-field': `parameters.${p.key}.mean` })),
        h('td', {}, h('input', { id: covId, type: 'text', inputmode: 'decimal', size: 5, 'aria-label': `coefficient of variation of ${name}`,
          'aria-describedby': `${covId}-err`, 'data-field': `parameters.${p.key}.cov` })),
        h('td', { class: 'unit' }, p.unit),
        // The family and, under it, its density sketch (one cell: the table fits the form's column).
        h('td', { class: 'dist' }, h('select', { id: `p-${p.key}-dist`, 'aria-label': `distribution of ${name}`, 'aria-describedby': `p-${p.key}-dist-err`,
          'data-field': `parameters.${p.key}.distribution` }, DISTRIBUTIONS.map(([v, t]) => h('option', { value: v }, t))),
        h('span', { id: `p-${p.key}-sketch`, class: 'density-sketch' }))),
      h('tr', { class: 'err-row', id: `p-${p.key}-err-row`, hidden: true },
        h('td', { colspan: 5 },
          h('span', { id: `${meanId}-err`, class: 'field-error', hidden: true }),
          h('span', { id: `${covId}-err`, class: 'field-error', hidden: true }),
          h('span', { id: `p-${p.key}-dist-err`, class: 'field-error', hidden: true }))),
    );
  }
  byId('samples-help').textContent =
    `1 to ${int(maxSamples)}. Means and standard deviations use all samples; quantiles, histograms and the CSV use the first ${int(bindings.keepCap())}.`;

  // ---- convergence target and exceedance limits ---------------------------------------
  // The target's controls are in the Simulation fieldset; a limit's threshold
  // field is in the results table (results.js), one per output, so its text is
  // kept here (limitText) across the table's rebuilds and read with the form.
  const targetSel = byId('target-output');
  for (const o of [...bindings.outputInfo('exact'), ...bindings.rmsInfo()]) targetSel.append(h('option', { value: o.key }, o.key));
  const statSel = byId('target-statistic');
  for (const st of bindings.targetStatistics()) statSel.append(h('option', { value: st }, st));
  const limitText = new Map(); // output key -> threshold as typed
  const limitInputs = () => document.querySelectorAll('input.limit-input');
  function fillLimits() {
    for (const el of limitInputs()) {
      el.value = limitText.get(el.dataset.key) || '';
      el.readOnly = locked;
    }
  }
  // A results table built (a run of another method, the first one): its threshold fields from here.
  document.addEventListener('halfcar:limit-inputs', fillLimits);
  document.addEventListener('input', (ev) => {
    const el = ev.target;
    if (!el || !el.classList || !el.classList.contains('limit-input')) return;
    limitText.set(el.dataset.key, el.value);
    validate();
  });

  // ---- road classes ---------------------------------------------------------------
  const classSel = byId('road-class');
  for (const c of roadClasses) classSel.append(h('option', { value: c.class }, `${c.class} · Gd(n₀) = ${gdText(c.gd_n0_m3)}`));
  /** Put `value` (a class from a config) into the road class's select (choose). */
  function selectClass(value) {
    choose(classSel, value, 'not a class');
  }

  // ---- workers --------------------------------------------------------------------
  const hc = workerCount(navigator.hardwareConcurrency);
  const sel = byId('workers');
  sel.append(h('option', { value: 'auto' }, `auto (${hc})`));
  for (const n of [1, 2, 4, 8]) sel.append(h('option', { value: String(n) }, String(n)));
  byId('workers-help').textContent = 'results do not depend on it';

  // ---- form <-> config ------------------------------------------------------------

  function input(id) {
    return byId(id);
  }

  function setBand(which, rad) {
    const text = String(Number((rad / TWO_PI).toPrecision(12)));
    bandWritten[which] = { text, rad };
    input(`band-${which}`).value = text;
  }

  /** Fill every input from a (normalised) config. */
  function write(config) {
    for (const p of params) {
      const e = config.parameters[p.key];
      input(`p-${p.key}-mean`).value = exact(e.mean);
      input(`p-${p.key}-cov`).value = exact(e.cov);
      input(`p-${p.key}-dist`).value = e.distribution || 'normal';
    }
    writeModels(config);
    const cls = roadClasses.find((c) => c.class === config.road.class);
    // With a class, the free field starts from the class's A_b (if the user switches to free).
    const aB = config.road.a_b !== undefined ? config.road.a_b : cls ? cls.a_b_m : undefined;
    if (aB !== undefined) input('road-a_b').value = exact(aB);
    selectClass(config.road.class);
    input('road-speed').value = exact(config.road.speed);
    for (const r of document.querySelectorAll('input[name="rear_input"]')) r.checked = r.value === (config.road.rear_input || 'independent');
    input('seat-x').value = exact(config.seat ? config.seat.x : 0);
    setBand('lo', config.band_rad_s[0]);
    setBand('hi', config.band_rad_s[1]);
    for (const r of document.querySelectorAll('input[name="method"]')) r.checked = r.value === config.method;
    input('samples').value = String(config.samples);
    input('seed').value = String(config.seed);
    writeControls(config);
    return validate();
  }

  // ---- input models: correlation, wheelbase, sampling ---------------------------------
  const corrRows = byId('corr-rows');
  const samplingSel = byId('sampling');
  for (const [v, t] of SAMPLING) samplingSel.append(h('option', { value: v }, t));
  const paramOptions = (selected) => params.map((p) => h('option', { value: p.key, selected: p.key === selected }, `${p.key} (${p.label})`));

  /** Append a correlation row (a, b, rho as text); its fields are numbered by position at each read. */
  function addCorrelation(a = params[0].key, b = params[1].key, rhoText = '0') {
    const row = h('li', { class: 'corr-row' },
      h('select', { class: 'corr-a', 'aria-label': 'first parameter of the correlation' }, paramOptions(a)),
      h('select', { class: 'corr-b', 'aria-label': 'second parameter of the correlation' }, paramOptions(b)),
      h('label', { class: 'inline' }, 'ρ = ', h('input', { class: 'corr-rho', type: 'text', inputmode: 'decimal', size: 6, value: rhoText, 'aria-label': 'correlation ρ of the pair' })),
      h('button', { type: 'button', class: 'corr-remove', 'aria-label': 'remove this correlation', disabled: locked, onclick: () => { row.remove(); numberCorrelations(); validate(); } }, 'Remove'),
      h('span', { class: 'field-error corr-err', hidden: true }));
    row.querySelector('select.corr-a').value = a;
    row.querySelector('select.corr-b').value = b;
    corrRows.append(row);
    numberCorrelations();
    return row;
  }
  /** Ids and field paths by position (correlation[i]), so an error of the core lands at its row. */
  function numberCorrelations() {
    [...corrRows.children].forEach((row, i) => {
      const err = `corr-${i}-err`;
      row.id = `corr-${i}`;
      row.querySelector('.corr-a').id = `corr-${i}-a`;
      row.querySelector('.corr-b').id = `corr-${i}-b`;
      const rho = row.querySelector('.corr-rho');
      rho.id = `corr-${i}-rho`;
      rho.dataset.field = `correlation[${i}].rho`;
      row.querySelector('.corr-err').id = err;
      for (const el of row.querySelectorAll('select, input')) el.setAttribute('aria-describedby', `${err} corr-err`);
    });
  }
  byId('corr-add').addEventListener('click', () => {
    const row = addCorrelation();
    validate();
    row.querySelector('select').focus();
  });
  // Edits in the rows validate through the form's own input listener (app.js).

  /** The correlation list, the wheelbase and the sampling of a config (defaults: none, free, random). */
  function writeModels(config) {
    replace(corrRows);
    for (const c of config.correlation || []) addCorrelation(c.a, c.b, exact(c.rho));
    byId('wheelbase-fixed').checked = Boolean(config.geometry && config.geometry.wheelbase === 'fixed');
    samplingSel.value = config.sampling || 'random';
  }

  /** What the form says of the input models: {correlation?, geometry?, sampling?} (defaults left out). */
  function readModels(errors) {
    const out = {};
    const rows = [...corrRows.children];
    if (rows.length) {
      out.correlation = rows.map((row, i) => ({
        a: row.querySelector('.corr-a').value,
        b: row.querySelector('.corr-b').value,
        // Not a number: its error is the form's; 0 stands in so the core checks the rest (no run follows).
        rho: num(row.querySelector('.corr-rho').value, `correlation[${i}].rho`, errors) ?? 0,
      }));
    }
    if (byId('wheelbase-fixed').checked) out.geometry = { wheelbase: 'fixed' };
    if (samplingSel.value && samplingSel.value !== 'random') out.sampling = samplingSel.value;
    return out;
  }

  // ---- density sketches -------------------------------------------------------------
  // Each row's marginal drawn from the core's marginalDensity (x, f(x)): here
  // only the mapping to the sketch's pixels. Redrawn as the user types, debounced.
  let sketchTimer = null;
  function scheduleSketches() {
    clearTimeout(sketchTimer);
    sketchTimer = setTimeout(drawSketches, SKETCH_DEBOUNCE_MS);
  }
  function drawSketches() {
    for (const p of params) {
      const mean = numberOf(input(`p-${p.key}-mean`).value);
      const cov = numberOf(input(`p-${p.key}-cov`).value);
      const distribution = input(`p-${p.key}-dist`).value;
      const holder = byId(`p-${p.key}-sketch`);
      // The same row as drawn (a Run, an edit elsewhere): its sketch stands.
      const drawnAs = `${mean} ${cov} ${distribution}`;
      if (holder.dataset.drawnAs === drawnAs) continue;
      holder.dataset.drawnAs = drawnAs;
      let d = null;
      if (mean !== undefined && cov !== undefined) {
        try {
          d = bindings.marginalDensity({ parameters: { [p.key]: { mean, cov, distribution } } }, p.key, SKETCH_POINTS);
        } catch (_) {
          d = null; // the row's own error is shown at its field
        }
      }
      replace(holder, d ? sketchSvg(d, p) : '');
      holder.setAttribute('role', 'img');
      holder.setAttribute('aria-label', d
        ? `density of ${p.label}: ${d.distribution}, mean ${sig(d.mean, 4)} ${p.unit}, std ${sig(d.std, 4)} ${p.unit}`
        : `density of ${p.label}: none (see the row's inputs)`);
      holder.dataset.distribution = d ? d.distribution : '';
    }
  }
  function sketchSvg(d, p) {
    const x0 = d.x[0];
    const x1 = d.x[d.x.length - 1];
    const top = Math.max(...d.pdf);
    // Pixel positions only (display scaling): a fixed value (one x, f = 0) is a vertical line.
    const px = (x) => (x1 > x0 ? 1 + ((x - x0) / (x1 - x0)) * (SKETCH_W - 2) : SKETCH_W / 2);
    const py = (f) => SKETCH_H - 1 - (f / top) * (SKETCH_H - 3);
    const line = top > 0
      ? d.x.map((x, i) => `${i ? 'L' : 'M'}${px(x).toFixed(2)} ${py(d.pdf[i]).toFixed(2)}`).join(' ')
      : `M${SKETCH_W / 2} ${SKETCH_H - 1} L${SKETCH_W / 2} 2`;
    return svgEl('svg', { width: SKETCH_W, height: SKETCH_H, viewBox: `0 0 ${SKETCH_W} ${SKETCH_H}`, 'aria-hidden': 'true' },
      svgEl('title', {}, `${d.distribution}: mean ${sig(d.mean, 6)} ${p.unit}, std ${sig(d.std, 6)} ${p.unit}`),
      svgEl('path', { d: line, class: 'sketch-line' }));
  }

  /** The target's controls and the thresholds from a config (none: cleared). */
  function writeControls(config) {
    const t = config.target;
    choose(targetSel, t ? t.output : '', 'not an output');
    if (t) choose(statSel, t.statistic, 'not a statistic');
    input('target-rse').value = t ? exact(t.relative_se) : input('target-rse').value || '0.005';
    limitText.clear();
    for (const [k, x] of Object.entries(config.limits || {})) limitText.set(k, exact(x));
    fillLimits();
    // The threshold columns are optional (the table fits a laptop without them): shown when there are limits.
    const box = document.getElementById('show-limits');
    if (limitText.size && box && !box.checked) {
      box.checked = true;
      box.dispatchEvent(new Event('change'));
    }
  }

  /** What the form shows for a field, with its unit, for a message ("1.5e9 kg", "from 100 Hz to 80 Hz"). */
  function typed(field) {
    const m = /^parameters\.(\w+)\.(mean|cov)$/.exec(field);
    const text = (id) => input(id).value.trim();
    if (m) {
      const p = params.find((q) => q.key === m[1]);
      return m[2] === 'mean' ? `${text(`p-${m[1]}-mean`)} ${p ? p.unit : ''}`.trim() : text(`p-${m[1]}-cov`);
    }
    if (field === 'road.a_b') return `${text('road-a_b')} m`;
    if (field === 'road.speed') return `${text('road-speed')} m/s`;
    if (field === 'road.class') return classSel.value ? `“${classSel.value}”` : undefined;
    if (field === 'seat.x') return `${text('seat-x')} m`;
    if (field.startsWith('band_rad_s')) return `from ${text('band-lo')} Hz to ${text('band-hi')} Hz`;
    if (field === 'samples' || field === 'seed') return text(field);
    if (field.startsWith('target.relative_se')) return text('target-rse');
    if (field === 'n for all') return text('n-all');
    const rho = /^correlation\[(\d+)\]\.rho$/.exec(field);
    if (rho && document.getElementById(`corr-${rho[1]}-rho`)) return text(`corr-${rho[1]}-rho`);
    if (field === 'sampling') return samplingSel.value ? `“${samplingSel.value}”` : undefined;
    if (field.startsWith('target.output')) return targetSel.value;
    // limits.NAME: the core's value, never the typed threshold: it is the threshold in the
    // output's own unit when that is refused, but the name when the output is unknown.
    return undefined;
  }

  /** An error as the form shows it: its text in the user's words, and the input to focus. */
  function shown(e) {
    const t = targets(e.field || '.');
    return { ...e, message: errorText(e, { params, typed }), input: t.inputs[0] || null };
  }

  /** Number from text, or a local error naming the field. */
  function num(text, field, errors, integer = false) {
    const t = String(text).trim();
    // Any number syntax; whether it must be a whole number is the core's rule.
    const r = parseNumber(t);
    if (r.error) {
      errors.push(shown({ field, local: r.error === 'number' && integer ? 'whole' : r.error, text: t }));
      return undefined;
    }
    // A whole number as typed, digit for digit (a JS number would round one beyond 2^53,
    // and the core's message would show the rounded value).
    if (integer && /^[+-]?\d+$/.test(t)) return BigInt(t);
    return r.value;
  }

  function bandEdge(which, errors) {
    const text = input(`band-${which}`).value;
    if (text === bandWritten[which].text) return bandWritten[which].rad;
    const hz = num(text, 'band_rad_s', errors);
    return hz === undefined ? undefined : hz * TWO_PI;
  }

  /** The config the inputs describe, plus the errors found without the core (empty, not a number). */
  function read() {
    const errors = [];
    const parameters = {};
    for (const p of params) {
      parameters[p.key] = {
        mean: num(input(`p-${p.key}-mean`).value, `parameters.${p.key}.mean`, errors),
        cov: num(input(`p-${p.key}-cov`).value, `parameters.${p.key}.cov`, errors),
        distribution: input(`p-${p.key}-dist`).value,
      };
    }
    const models = readModels(errors);
    // A class (road.class) or a free A_b (road.a_b), never both.
    const road = classSel.value
      ? { class: classSel.value, speed: num(input('road-speed').value, 'road.speed', errors) }
      : { a_b: num(input('road-a_b').value, 'road.a_b', errors), speed: num(input('road-speed').value, 'road.speed', errors) };
    const rear = document.querySelector('input[name="rear_input"]:checked');
    road.rear_input = rear ? rear.value : undefined;
    const seatX = num(input('seat-x').value, 'seat.x', errors);
    const band = [bandEdge('lo', errors), bandEdge('hi', errors)];
    const checked = document.querySelector('input[name="method"]:checked');
    const config = {
      parameters,
      ...models,
      road,
      band_rad_s: band,
      method: checked ? checked.value : undefined,
      samples: num(input('samples').value, 'samples', errors, true),
      seed: num(input('seed').value, 'seed', errors, true),
    };
    if (seatX !== undefined) config.seat = { x: seatX };
    if (targetSel.value) {
      config.target = { output: targetSel.value, statistic: statSel.value, relative_se: num(input('target-rse').value, 'target.relative_se', errors) };
    }
    const limits = {};
    for (const [k, text] of limitText) {
      if (String(text).trim() !== '') limits[k] = num(text, `limits.${k}`, errors);
    }
    if (Object.keys(limits).length) config.limits = limits;
    return { config, errors };
  }

  /**
   * Validate the inputs with the core. A field that is empty or not a number
   * is reported here and left out of what the core checks (so the core sees
   * its default); the core reports every other bad field at once, each with
   * its field path.
   */
  function validate() {
    const { config, errors } = read();
    if (config.band_rad_s.some((x) => x === undefined)) delete config.band_rad_s;
    let normalized = null;
    try {
      const v = bindings.validateConfig(config);
      for (const e of v.errors) errors.push(shown(e));
      normalized = v.config;
    } catch (err) {
      errors.push(shown({ kind: err && err.kind, field: (err && err.field) || '.', value: err && err.value, rule: err && err.rule, check: err && err.check, message: messageOf(err) }));
    }
    last = { config: errors.length ? null : normalized, errors };
    show(errors);
    scheduleSketches();
    onChange(last);
    return last;
  }

  // ---- errors at their fields -------------------------------------------------------

  /** Inputs and the error element of a field path (an error's `field`). */
  function targets(field) {
    const m = /^parameters\.(\w+)(?:\.(mean|cov|distribution))?$/.exec(field);
    if (m && params.some((p) => p.key === m[1])) {
      const id = `p-${m[1]}-${m[2] === 'cov' ? 'cov' : m[2] === 'distribution' ? 'dist' : 'mean'}`;
      return { inputs: [id], err: `${id}-err`, row: `p-${m[1]}-err-row` };
    }
    const corr = /^correlation\[(\d+)\](?:\.(a|b|rho))?$/.exec(field);
    if (corr && document.getElementById(`corr-${corr[1]}`)) {
      const i = corr[1];
      return { inputs: corr[2] ? [`corr-${i}-${corr[2]}`] : [`corr-${i}-a`, `corr-${i}-b`], err: `corr-${i}-err` };
    }
    if (field.startsWith('correlation')) return { inputs: [], err: 'corr-err' };
    if (field.startsWith('geometry')) return { inputs: ['wheelbase-fixed'], err: 'wheelbase-err' };
    if (field === 'sampling') return { inputs: ['sampling'], err: 'sampling-err' };
    if (field === 'road.a_b' || field === 'road.speed') return { inputs: [`road-${field.slice(5)}`], err: `road-${field.slice(5)}-err` };
    if (field === 'road.class') return { inputs: ['road-class'], err: 'road-class-err' };
    if (field === 'road.rear_input') return { inputs: [], err: 'rear-input-err' };
    if (field === 'seat.x' || field === 'seat') return { inputs: ['seat-x'], err: 'seat-x-err' };
    if (field === 'road') return { inputs: ['road-a_b', 'road-speed'], err: 'road-err' };
    if (field.startsWith('band_rad_s')) return { inputs: ['band-lo', 'band-hi'], err: 'band-err' };
    if (field === 'samples' || field === 'seed') return { inputs: [field], err: `${field}-err` };
    if (field === 'method') return { inputs: [], err: 'method-err' };
    if (field.startsWith('target')) {
      const id = field === 'target.relative_se' ? 'target-rse' : field === 'target.statistic' ? 'target-statistic' : 'target-output';
      return { inputs: [id], err: 'target-err' };
    }
    const lim = /^limits\.(\w+)$/.exec(field);
    if (lim && document.getElementById(`limit-${lim[1]}`)) return { inputs: [`limit-${lim[1]}`], err: `limit-${lim[1]}-err` };
    return { inputs: [], err: 'form-error' };
  }

  function show(errors) {
    for (const id of marked) {
      const el = document.getElementById(id);
      if (!el) continue;
      if (el.tagName === 'INPUT' || el.tagName === 'SELECT') el.removeAttribute('aria-invalid');
      else if (el.tagName === 'TR') el.hidden = true;
      else { el.textContent = ''; el.hidden = true; }
    }
    marked = [];
    const texts = new Map();
    for (const e of errors) {
      const t = targets(e.field);
      for (const id of t.inputs) {
        input(id).setAttribute('aria-invalid', 'true');
        marked.push(id);
      }
      const list = texts.get(t.err) || [];
      if (!list.includes(e.message)) list.push(e.message);
      texts.set(t.err, list);
      if (t.row) {
        byId(t.row).hidden = false;
        marked.push(t.row);
      }
    }
    for (const [id, list] of texts) {
      const el = byId(id);
      el.textContent = list.join(' · ');
      el.hidden = false;
      marked.push(id);
    }
    showRoadClass();
    // The rad/s equivalents of the band, for display.
    for (const which of ['lo', 'hi']) {
      const text = input(`band-${which}`).value.trim();
      const hz = numberOf(text);
      const rad = text === bandWritten[which].text ? bandWritten[which].rad : hz !== undefined ? hz * TWO_PI : NaN;
      byId(`band-${which}-rad`).textContent = Number.isFinite(rad) ? `= ${Number(rad.toPrecision(6))} rad/s` : '';
    }
  }

  /**
   * The road's ISO 8608 class beside its A_b: with a class chosen, the A_b
   * it means (the free field hidden); with a free A_b, the class it falls in.
   */
  function showRoadClass() {
    const info = byId('road-class-info');
    const out = byId('road-a_b-class');
    const aB = input('road-a_b');
    const cls = roadClasses.find((c) => c.class === classSel.value);
    aB.hidden = Boolean(classSel.value);
    out.hidden = !classSel.value;
    byId('road-a_b-label').setAttribute('for', classSel.value ? 'road-class' : 'road-a_b');
    if (cls) {
      out.textContent = sig(cls.a_b_m, 4);
      out.title = `${exact(cls.a_b_m)} m`;
      const range = cls.upper_m3 === null ? `from ${gdText(cls.lower_m3)} up` : !cls.lower_m3 ? `up to ${gdText(cls.upper_m3)}` : `${gdText(cls.lower_m3)} to ${gdText(cls.upper_m3)}`;
      replace(info, rich(`ISO 8608 ${classText(cls)}: the class's geometric mean (w = 2; the class spans ${range}), so A_b = π·n₀²·Gd(n₀) = ${sig(cls.a_b_m, 4)} m.`));
      return;
    }
    if (classSel.value) {
      out.textContent = '—';
      replace(info);
      return;
    }
    const v = numberOf(aB.value);
    let text = '';
    if (v !== undefined && v > 0 && Number.isFinite(v)) {
      try {
        text = `A_b = ${aB.value.trim()} m lies in ISO 8608 ${classText(bindings.roadClassOf(v))}.`;
      } catch (_) {
        text = '';
      }
    }
    replace(info, rich(text));
  }

  // ---- explicit loads ---------------------------------------------------------------

  /** Table 1 means, each with CoV 0.1 (the page default). */
  function resetParameters() {
    for (const p of params) {
      input(`p-${p.key}-mean`).value = exact(defaults.parameters[p.key].mean);
      input(`p-${p.key}-cov`).value = exact(defaults.parameters[p.key].cov);
      input(`p-${p.key}-dist`).value = defaults.parameters[p.key].distribution || 'normal';
    }
    return validate();
  }

  /** Set every CoV to the text of the "n for all" input. */
  function applyCovToAll() {
    const text = input('n-all').value;
    const errors = [];
    const cov = num(text, 'n for all', errors);
    if (cov !== undefined) {
      // The core's rule of a CoV, and a CoV field's words: checked on a config with only this CoV.
      const key = params[0].key;
      const e = bindings.validateConfig({ parameters: { [key]: { cov } } }).errors.find((x) => x.field === `parameters.${key}.cov`);
      if (e) errors.push(shown({ ...e, field: 'n for all' }));
    }
    const err = byId('n-all-err');
    if (errors.length) {
      input('n-all').setAttribute('aria-invalid', 'true');
      err.textContent = errors[0].message;
      err.hidden = false;
      return { error: errors[0].message };
    }
    input('n-all').removeAttribute('aria-invalid');
    err.textContent = '';
    err.hidden = true;
    for (const p of params) input(`p-${p.key}-cov`).value = text.trim();
    return validate();
  }

  /**
   * Lock the inputs while a run goes on (text read-only, choices and the
   * loading buttons disabled), so that they cannot diverge from the run
   * shown; unlock when it ends. The worker count stays free (results do not
   * depend on it).
   */
  function lock(on) {
    locked = Boolean(on);
    const form = byId('config-form');
    form.classList.toggle('locked', locked);
    for (const el of form.querySelectorAll('.lockable input, .lockable select, .io input[type="file"], #n-all')) {
      if (el.type === 'text') el.readOnly = locked;
      else el.disabled = locked;
    }
    for (const id of ['n-all-apply', 'reset-params', 'new-seed', 'corr-add']) byId(id).disabled = locked;
    for (const el of corrRows.querySelectorAll('button')) el.disabled = locked;
    for (const el of limitInputs()) el.readOnly = locked;
  }

  return {
    params,
    defaults,
    write,
    validate,
    resetParameters,
    applyCovToAll,
    lock,
    get locked() { return locked; },
    /** The last validation: {config (normalised) | null, errors}. */
    get current() { return last; },
    /**
     * Put values a link gave but the core refused back at their fields ({'road.class': 'Z', 'seat.x': 5}),
     * and validate: their errors show there.
     */
    putInvalid(values) {
      if ('road.class' in values) selectClass(values['road.class']);
      if ('seat.x' in values) {
        const v = values['seat.x'];
        input('seat-x').value = typeof v === 'number' ? exact(v) : String(v);
      }
      return validate();
    },
    /** The ISO 8608 classes (roadClasses()). */
    roadClasses,
    /** Workers chosen: a number. */
    workers() {
      return sel.value === 'auto' ? hc : Number(sel.value);
    },
    autoWorkers: hc,
  };
}

// ---- URL hash -------------------------------------------------------------------------

/** The hash that reproduces `config`. */
export function hashOf(config) {
  return HASH_PREFIX + encodeURIComponent(JSON.stringify(config));
}

/**
 * Read a config from a URL hash. Returns null when there is none, else
 * {config} (validated and complete) or {error} (a message; nothing of the
 * hash is ever inserted as markup).
 */
export function configFromHash(hash, bindings) {
  if (!hash || hash === '#') return null;
  if (!hash.startsWith(HASH_PREFIX)) {
    return { error: `the link's fragment is not a halfcar configuration (expected “${HASH_PREFIX}…”)` };
  }
  const encoded = hash.slice(HASH_PREFIX.length);
  if (encoded.length > 3 * MAX_CONFIG_CHARS) return { error: 'the configuration in the link is too long' };
  let text;
  try {
    text = decodeURIComponent(encoded);
  } catch (_) {
    return { error: 'the configuration in the link is not valid URL encoding' };
  }
  return configFromText(text, bindings, { allowReport: false });
}

/**
 * Parse a config document (a file or a link), as strictly as `halfcar run
 * --config` reads one (the core's importDocument / parseConfigJson). A file
 * may also be a results file of `halfcar run` or of this page ({version,
 * config, …}: its `config` is used) or a halfcar HTML report (its embedded
 * config). Returns {config, fromResults?, fromReport?} or {error}.
 */
export function configFromText(text, bindings, { allowReport = true } = {}) {
  try {
    if (!allowReport) return { config: bindings.parseConfigJson(text) };
    const r = bindings.importDocument(text);
    return { config: r.config, fromResults: r.source === 'results', fromReport: r.source === 'report' };
  } catch (err) {
    return { error: messageOf(err), field: err && err.field, kind: err && err.kind, text };
  }
}

/**
 * A link refused for what the form can hold as typed: the rest of it, and
 * the values to put back at their fields, so that the core's messages are
 * shown there and nothing of the link is lost. The core reads it
 * (recoverConfigJson, as strictly as every document: a key given twice is
 * refused whole): a document of the right shape refused for its values (a ρ
 * of 1.5, a CoV of 2, a seat off the wheelbase, a target output that is not
 * one) comes back whole with every value as given; one whose road class is
 * not a class, or whose seat position is not a number, comes back without it
 * and with the value for its field. Returns {config, invalid: {'road.class'?,
 * 'seat.x'?}} or null (the link is refused as a whole).
 */
export function recoverLink(refused, bindings) {
  if (!refused || typeof refused.text !== 'string') return null;
  try {
    return bindings.recoverConfigJson(refused.text);
  } catch (_) {
    return null;
  }
}
