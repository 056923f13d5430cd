// Errors in the user's words: the field's label as the form shows it, the
// value as it was typed (in Hz where the form asks for Hz), and the core's
// rule in plain words. The core's own message stays the CLI's; the page
// composes its text from the error's parts ({kind, field, value, rule,
// check}: the rule as data), never by reading the message or the rule back.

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

/** A number of a core rule as the page writes numbers: 100, 1 000 000, 1e-12. */
function plain(text) {
  const x = Number(text);
  if (!Number.isFinite(x)) return text;
  if (Number.isInteger(x) && Math.abs(x) >= 1000 && Math.abs(x) < 1e15) return int(x);
  return String(x);
}

/** `x` as `write` puts it, with a minus sign (−) rather than a hyphen before a negative number. */
function signed(x, write = plain) {
  return x < 0 ? `−${write(-x)}` : write(x);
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

/** The names of a choice as a sentence: "a", "a or b", "one of a, b, c". */
function choices(names) {
  if (names.length <= 2) return names.join(' or ');
  return `one of ${names.join(', ')}`;
}

/**
 * The core's rule for `field`, in plain words, built from the rule as data (`check`, the core's
 * {code, …}: range, integer, positive, finite, ordered, wheelbase, one_of, type, duplicate_key,
 * unknown_field); a rule without data, or of a code this page does not word, as the core states it.
 * The rule's text is never read for its numbers.
 */
export function ruleWords(field, rule, check) {
  const r = String(rule || '');
  const c = check || {};
  const band = field.startsWith('band_rad_s');
  switch (c.code) {
    case 'range': {
      if (band) return `the edges must lie between ${hz(c.lo)} and ${hz(c.hi)} Hz`;
      // A CoV's range (a parameter's, or "n for all" of the form).
      if (c.lo === 0 && c.hi === 1 && !c.lo_open && c.hi_open && !c.unit) return 'must be at least 0 and below 1 (0.1 is 10 %)';
      const unit = c.unit ? ` ${c.unit}` : '';
      const supported = c.supported ? ' (the range halfcar supports)' : '';
      const lo = signed(c.lo);
      const hi = signed(c.hi);
      if (!c.lo_open && !c.hi_open) return `must be between ${lo} and ${hi}${unit}${supported}`;
      // An open end as the core writes it: "must be in (−1, 1)".
      return `must be in ${c.lo_open ? '(' : '['}${lo}, ${hi}${c.hi_open ? ')' : ']'}${unit}${supported}`;
    }
    case 'integer':
      // No upper limit but the type's: the parser's refusal of a negative number; samples start at 1.
      if (c.hi === null || c.hi === undefined) return `must be a whole number ≥ ${field === 'samples' ? 1 : int(c.lo)}`;
      return `must be a whole number from ${int(c.lo)} to ${int(c.hi)}`;
    case 'positive':
      return band ? 'the lower edge must be above 0 Hz (the displacement mean squares grow without limit towards 0)' : 'must be a number above 0';
    case 'finite':
      return band ? 'both edges must be numbers' : 'must be a number';
    case 'ordered':
      return 'the lower edge must be below the upper edge';
    case 'wheelbase':
      return `must lie on the mean vehicle's wheelbase, from ${signed(c.lo, String)} m (the rear axle, −l2) to ${c.hi} m (the front axle, l1)`;
    case 'one_of':
      return `must be ${choices(c.allowed)}`;
    case 'unknown_field':
      return `is not a field here (${choices(c.allowed)})`;
    case 'duplicate_key':
      return 'may be given only once';
    case 'type':
      // A number with a fraction (or beyond the integers) where a whole number goes.
      if (c.expected === 'u64' && c.found === 'floating point') return Number.isInteger(Number(c.value)) ? 'is out of range' : 'must be a whole number';
      if (c.expected === 'u64') return 'must be a whole number';
      return r;
    default:
      return r;
  }
}

/**
 * The text of an error at its field.
 * @param e       {kind, field, value, rule, check, message} (a core error's parts), or a form error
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
    return `${label}${v === undefined || v === null || v === '' ? '' : `: ${v}`} — ${ruleWords(e.field || '', e.rule, e.check)}`;
  }
  if (e.kind === 'parse' && /^(road\.class|road\.rear_input|samples|seed)$/.test(e.field || '')) {
    // A value that is not one of the choices (from a link), or not a whole number ≥ 0: the value as
    // typed, what the field takes.
    const value = typed(e.field);
    return `${label}${value ? `: ${value}` : ''} — ${ruleWords(e.field, e.rule, e.check)}`;
  }
  // A parse error of the form's own document, a numerical or an internal failure: the core's words.
  return e.message || String(e.rule || '');
}
