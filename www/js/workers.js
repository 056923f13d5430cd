// How many workers a run uses: the one rule, for the form's "auto", the
// window.halfcar API's {workers} and the pool's size.

/** The most workers a run uses (the form offers 1, 2, 4, 8 and auto). */
export const MAX_WORKERS = 8;

/**
 * A worker count: a whole number from 1 to MAX_WORKERS, `requested` when it
 * is a number (window.halfcar's {workers}, navigator.hardwareConcurrency),
 * else `fallback` (the form's choice).
 */
export function workerCount(requested, fallback = 1) {
  return Math.max(1, Math.min(MAX_WORKERS, Math.trunc(Number(requested) || Number(fallback) || 1)));
}

/**
 * The `workers` option of a window.halfcar call, checked, not coerced (as
 * the CLI's --threads): undefined (the form's choice) or a whole number from
 * 1 to MAX_WORKERS; anything else throws an Error naming it, with the parts
 * a core error carries.
 */
export function checkedWorkers(requested) {
  if (requested === undefined) return undefined;
  if (Number.isInteger(requested) && requested >= 1 && requested <= MAX_WORKERS) return requested;
  const value = typeof requested === 'string' ? `"${requested.slice(0, 40)}" (text)` : String(requested);
  const rule = `must be a whole number from 1 to ${MAX_WORKERS}`;
  throw Object.assign(new Error(`workers = ${value}: ${rule}`), { kind: 'invalid', field: 'workers', value, rule, context: null });
}

/** "1 worker", "4 workers". */
export function workersText(n) {
  return `${n} worker${n > 1 ? 's' : ''}`;
}
