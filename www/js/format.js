// Number formatting for display (text only; no computation of results).

/** `x` with `digits` significant digits; exponent form outside [0.01, 1e6). */
export function sig(x, digits = 5) {
  if (x === null || x === undefined) return '—';
  if (typeof x !== 'number' || Number.isNaN(x)) return String(x);
  if (!Number.isFinite(x)) return x > 0 ? '∞' : '−∞';
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1e-2 && a < 1e6) return a >= 10 ** digits ? x.toFixed(0) : precision(x, digits);
  return expo(x, digits);
}

/**
 * `x.toPrecision(digits)`, with the exponent, where it takes one (54 840 to
 * four digits, or 9999.7 rounded up to 1.000e4), written as expo writes it:
 * 5.484e4, not 5.484e+4.
 */
export function precision(x, digits) {
  const t = x.toPrecision(digits);
  return t.includes('e') ? expo(x, digits) : t;
}

/** A number for an input field: exact (shortest round trip), exponent form below 1e-3. */
export function exact(x) {
  return x !== 0 && Math.abs(x) < 1e-3 ? x.toExponential() : String(x);
}

/** Exponent form with `digits` significant digits: 2.7531e-4. */
export function expo(x, digits = 5) {
  const [m, e] = x.toExponential(digits - 1).split('e');
  return `${m}e${Number(e)}`;
}

/** The paper's printing: four decimals, or five significant digits below 1e-3. */
export function paperStyle(x) {
  if (x === null || x === undefined) return '—';
  if (x === 0) return '0';
  return Math.abs(x) >= 1e-3 ? x.toFixed(4) : expo(x, 5);
}

const INT_FORMAT = new Intl.NumberFormat('en-US', { maximumFractionDigits: 0 }); // one, not one per call

/** An integer with thin-space digit groups: 10 000. */
export function int(n) {
  return INT_FORMAT.format(n).replace(/,/g, '\u202f');
}

/** A duration in seconds as "47 ms", "2.5 s", "12 s", "3 min 05 s". */
export function duration(seconds) {
  if (!Number.isFinite(seconds) || seconds < 0) return '—';
  // Below a second in milliseconds: a 10 000-sample run takes ~50 ms, which "0.0 s" hid.
  if (seconds < 1) return `${Math.round(seconds * 1000)} ms`;
  if (seconds < 10) return `${seconds.toFixed(1)} s`;
  if (seconds < 60) return `${Math.round(seconds)} s`;
  const m = Math.floor(seconds / 60);
  const r = Math.round(seconds - 60 * m);
  return `${m} min ${String(r).padStart(2, '0')} s`;
}

/** A deviation Δ: "+1.3". */
export function signed(x, decimals = 1) {
  if (x === null || x === undefined) return '—';
  return (x >= 0 ? '+' : '−') + Math.abs(x).toFixed(decimals);
}

/** Error message of anything thrown, on one line. */
export function message(e) {
  const text = e instanceof Error ? e.message : typeof e === 'string' ? e : (e && e.message) || String(e);
  return text.replace(/\s+/g, ' ').trim();
}

/**
 * The one settings sentence of the views that compute with the Calculator's
 * inputs (Paper study, Sensitivity, Speed sweep, Ride): its run settings and,
 * as the view needs, its road. Formatting only (A_b is for dom.js `rich`).
 * "N = 10 000, seed 1, modal, band 3.1416–502.65 rad/s" and then, by `road`:
 * - 'none' (the paper study: band, method, N and seed only): nothing more;
 * - 'speed' (Sensitivity, Ride): "; ISO 8608 class C at 20 m/s, independent wheel inputs";
 * - 'sweep' (every speed of a sweep): "; ISO 8608 class C, independent wheel inputs, seat at x = 0 m".
 */
export function settingsText(cfg, { road = 'none' } = {}) {
  const run = `N = ${int(cfg.samples)}, seed ${cfg.seed}, ${cfg.method}, band ${sig(cfg.band_rad_s[0], 5)}–${sig(cfg.band_rad_s[1], 5)} rad/s`;
  if (road === 'none') return run;
  const surface = cfg.road.class ? `ISO 8608 class ${cfg.road.class}` : `A_b = ${cfg.road.a_b} m`;
  const rear = cfg.road.rear_input === 'delayed' ? 'rear wheel on the front\'s track' : 'independent wheel inputs';
  if (road === 'speed') return `${run}; ${surface} at ${cfg.road.speed} m/s, ${rear}`;
  if (road === 'sweep') return `${run}; ${surface}, ${rear}, seat at x = ${cfg.seat ? cfg.seat.x : 0} m`;
  throw new TypeError(`settingsText: road must be 'none', 'speed' or 'sweep', not ${road}`);
}

/**
 * A number for the results tables: four significant digits, exponent form
 * outside [0.01, 1e4) ("1.842e-3", "5.484e4", "8.652e6", "0.07807", "4.643"),
 * so that seven statistics fit beside an output's name on a laptop.
 */
export function compact(x) {
  if (x === null || x === undefined) return '—';
  if (typeof x !== 'number' || Number.isNaN(x)) return String(x);
  if (!Number.isFinite(x)) return x > 0 ? '∞' : '−∞';
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1e-2 && a < 1e4) return precision(x, 4);
  return expo(x, 4);
}

/** "+1.23", "−0.5": a signed compact number (a difference). */
export function signedCompact(x) {
  if (x === null || x === undefined) return '—';
  if (x === 0) return '0';
  return (x > 0 ? '+' : '−') + compact(Math.abs(x));
}

/** A per-cent figure the core computed: "+25.0 %", "−3.04 %", "+0.0014 %". */
export function percentText(p) {
  if (p === null || p === undefined) return '—';
  if (p === 0) return '0 %';
  const a = Math.abs(p);
  const t = a >= 100 ? a.toFixed(0) : a >= 1 ? a.toPrecision(3) : a.toPrecision(2);
  return `${p > 0 ? '+' : '−'}${t} %`;
}
