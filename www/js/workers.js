// How many workers a run uses: the one rule, for the form's "auto", the
// window.halfcar API's {workers} (checked by the core's callOptions,
// config::options, whose MAX_WORKERS is this one) and the pool's size.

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

/** "1 worker", "4 workers". */
export function workersText(n) {
  return `${n} worker${n > 1 ? 's' : ''}`;
}
