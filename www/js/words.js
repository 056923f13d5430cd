// Errors in the user's words: the field's label as the form shows it, the
// value as it was typed (in Hz where the form asks for Hz), and the core's
// rule in plain words. The core's own message stays the CLI's; the page
// composes its text from the error's parts ({kind, field, value, rule}),
// never by reading the message back.

import { int } from './format.js';

const TWO_PI = 2 * Math.PI; // rad/s -> Hz, a unit conversion for display

const capital = (t) => t.charAt(0).toUpperCase() + t.slice(1);

/**
 * The label of a config field path, as the form names it: "Body mass, mean",
 * "Rear suspension damping, CoV n", "Speed v", "Band", "Samples N".
 * @param params  parameterInfo() of the core
 */
export function fieldLabel(field, params) {
  const m = /^parameters\.(\w+)(?:\.(mean|cov|distribution))?$/.exec(field);
  if (m) {
    const p = params.find((q) => q.key === m[1]);
    const name = p ? capital(p.label) : m[1];
    return m[2] === 'cov' ? `${name}, CoV n` : m[2] === 'mean' ? `${name}, mean` : m[2] === 'distribution' ? `${name}, distribution` : name;
  }
  const corr = /^correlation\[(\d+)\](?:\.(a|b|rho))?$/.exec(field);
  if (corr) return `Correlation ${Number(corr[1]) + 1}${corr[2] === 'rho' ? ', ρ' : corr[2] ? `, parameter ${corr[2]}` : ''}`;
  if (field === 'correlation') return 'Correlations';
  if (field.startsWith('geometry')) return 'Fixed wheelbase';
  if (field === 'sampling') return 'Sampling';
  if (field === 'road.a_b') return 'Roughness A_b';
  if (field === 'road.speed') return 'Speed v';
  if (field === 'road.class') return 'Road class';
  if (field === 'road.rear_input') return 'Rear wheel input';
  if (field === 'road') return 'Road';
  if (field === 'seat.x' || field === 'seat') return 'Seat position x';
  if (field.startsWith('band_rad_s')) return 'Band';
  if (field === 'samples') return 'Samples N';
  if (field === 'seed') return 'Seed';
  if (field === 'method') return 'Response method';
  if (field === 'n for all') return 'n for all';
  if (field === 'duration') return 'Duration'; // the Ride view's
  // A threshold is per output; one for an unknown output has no field on the form, its name says which.
  const lim = /^limits\.(.+)$/.exec(field);
  if (lim) return `Threshold ${lim[1]}`;
  if (field === 'limits') return 'Thresholds';
  if (field === 'target.output') return 'Target output';
  if (field === 'target.statistic') return 'Target statistic';
  if (field === 'target.relative_se') return 'Target relative SE';
  if (field === 'target') return 'Target';
  return 'Inputs';
}

/** A number of a core rule ("1e2", "1.0e-12") as the page writes numbers: 100, 1e-12. */
function plain(text) {
  const x = Number(text);
  if (!Number.isFinite(x)) return text;
  if (Number.isInteger(x) && Math.abs(x) >= 1000 && Math.abs(x) < 1e15) return int(x);
  return String(x);
}

/** A rad/s figure of a rule in Hz, for the band (two significant digits: 1.6e-7, 0.5, 1.6e6). */
function hz(rad) {
  const x = Number((Number(rad) / TWO_PI).toPrecision(2));
  if (x !== 0 && (Math.abs(x) >= 1e4 || Math.abs(x) < 1e-3)) {
    const [m, e] = x.toExponential().split('e');
    return `${m}e${Number(e)}`;
  }
  return String(x);
}

/** The core's rule for `field`, in plain words (the rules the core states; any other as it is). */
export function ruleWords(field, rule) {
  const r = String(rule || '');
  if (r === 'must be in [0, 1)') return 'must be at least 0 and below 1 (0.1 is 10 %)';
  if (r === 'must be finite and > 0') return 'must be a number above 0';
  let m = /^must lie within \[(\S+), (\S+)\] (.+?)( \(supported range\))?$/.exec(r);
  if (m) return `must be between ${plain(m[1])} and ${plain(m[2])} ${m[3]}${m[4] ? ' (the range halfcar supports)' : ''}`;
  m = /^must be an integer from (\d+) to (\d+)/.exec(r);
  if (m) return `must be a whole number from ${int(Number(m[1]))} to ${int(Number(m[2]))}`;
  m = /^must lie within the mean vehicle's wheelbase, \[−l2, l1\] = \[(\S+), (\S+)\] m$/.exec(r);
  if (m) return `must lie on the mean vehicle's wheelbase, from ${m[1].replace('-', '−')} m (the rear axle, −l2) to ${m[2]} m (the front axle, l1)`;
  m = /^unknown variant `([^`]*)`, expected (.+)$/.exec(r);
  if (m) return `must be ${m[2].replace(/`/g, '')}`;
  // The parser's complaint about a whole-number field (samples, seed): a negative or a fractional number.
  if (/^invalid value: integer `-\d+`, expected u64$/.test(r)) return field === 'samples' ? 'must be a whole number ≥ 1' : 'must be a whole number ≥ 0';
  m = /^invalid type: floating point `([^`]*)`, expected u64$/.exec(r);
  if (m) return Number.isInteger(Number(m[1])) ? 'is out of range' : 'must be a whole number';
  if (field.startsWith('band_rad_s')) {
    if (/^the lower edge must be > 0/.test(r)) return 'the lower edge must be above 0 Hz (the displacement mean squares grow without limit towards 0)';
    if (r === 'both edges must be finite numbers') return 'both edges must be numbers';
    m = /^edges must lie within \[(\S+), (\S+)\] rad\/s$/.exec(r);
    if (m) return `the edges must lie between ${hz(m[1])} and ${hz(m[2])} Hz`;
  }
  return r;
}

/**
 * The text of an error at its field.
 * @param e       {kind, field, value, rule, message} (a core error's parts), or a form error
 *                {field, local: 'empty' | 'number' | 'whole' | 'comma', text}
 * @param o.params  parameterInfo()
 * @param o.typed   (field) => what the form shows for it ("100 Hz to 80 Hz", "1.5", "12abc"), or undefined
 */
export function errorText(e, { params, typed = () => undefined }) {
  const label = fieldLabel(e.field || '', params);
  if (e.local) {
    const t = String(e.text);
    const shown = t.length > 40 ? `${t.slice(0, 40)}…` : t;
    if (e.local === 'empty') return `${label}: empty — enter a number`;
    if (e.local === 'comma') return `${label}: “${shown}” is not a number — write decimals with a point (${t.replace(',', '.')})`;
    return `${label}: “${shown}” is not ${e.local === 'whole' ? 'a whole number' : 'a number'}`;
  }
  if (e.kind === 'invalid') {
    const value = typed(e.field);
    const v = value === undefined ? e.value : value;
    return `${label}${v === undefined || v === null || v === '' ? '' : `: ${v}`} — ${ruleWords(e.field || '', e.rule)}`;
  }
  if (e.kind === 'parse' && /^(road\.class|road\.rear_input|samples|seed)$/.test(e.field || '')) {
    // A value that is not one of the choices (from a link), or not a whole number ≥ 0: the value as
    // typed, what the field takes.
    const value = typed(e.field);
    return `${label}${value ? `: ${value}` : ''} — ${ruleWords(e.field, e.rule)}`;
  }
  // A parse error of the form's own document, a numerical or an internal failure: the core's words.
  return e.message || String(e.rule || '');
}
