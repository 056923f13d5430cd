// The batch-running loop, shared by
//   - the module worker (worker.js),
//   - the main-thread fallback executor (pool.js, createMainThreadExecutor),
//   - the single-file build's classic Blob workers (scripts/build_dist.py),
//     which inline this file with wasm-bindgen's `--target no-modules` glue.
// It therefore imports nothing, uses no URL and no `import.meta`: the wasm
// bindings object is a parameter (the ES-module namespace of
// www/pkg/halfcar.js here, the `wasm_bindgen` global of the no-modules glue
// there). It computes nothing itself: every number comes from `Runner`,
// `SobolRunner` or (the study's whole rows) `Accumulator`.
//
// Protocol (every message carries `type`; run-scoped ones carry `runId`):
//   in  {type:'init', module?}            instantiate the compiled module (if given)
//   out {type:'ready', version} | {type:'error', kind:'crash', message}
//   in  {type:'run', runId, config, kind?} make the Runner of a run (replaces the old one);
//                                         kind 'sobol': a SobolRunner (values: the batch reduced to each
//                                         output's estimator moments, no redraws);
//                                         kind 'study': config {rows: [config], varied: [key], head,
//                                         tailStarts}, the paper study's rows: units below `head` are
//                                         whole rows, computed and summarised here
//                                         (Accumulator.computeBatch, studyRow); the units after them
//                                         are the batches of the other rows (studyUnit);
//                                         kind 'sweep': config {rows: [config], starts}, a speed sweep's
//                                         runs as one job: unit u is batch u − starts[k] of row k, the
//                                         last k with starts[k] ≤ u (sweepUnit)
//   in  {type:'batch', runId, index}      compute one batch of that run
//   out {type:'batch', runId, index, count, values, redraws, quadratureFallbacks, modalCoupled,
//        moments, exceedances, stoppedSample, stoppedReason}
//       (stoppedSample and stoppedReason: a stop, count 0, where a sample of the batch is outside
//       the supported range: the run ends after the batches before it; undefined otherwise)
//       (Float64Arrays, their buffers transferred; values are empty for a batch past the
//       run's kept samples, whose moments carry it: the main thread only merges them)
//   out {type:'batch', runId, index, count, row}   (kind 'study', a whole row: row = studyRow's
//       {comparison, summary}, count = the row's samples)
//   out {type:'progress', runId, index, samples}  (kind 'study': samples of row `index` done
//       so far, at most every PROGRESS_MS while a whole row runs)
//   out {type:'stale', runId, index}      the batch belongs to a run that is no longer current here
//   out {type:'error', kind, runId, index, message, detail}
//       kind 'compute': the core rejected the work (deterministic, e.g. a sample
//       outside the supported range); kind 'crash': the instance is unusable
//       (wasm trap, out of memory), the host should replace the worker.
//       detail: the core error's own parts {kind, field, value, rule, context, check}
//       (null for an error that is not the core's), so that the host rethrows
//       an error as structured as the one thrown here
//   in  {type:'call', callId, fn, args}   one whitelisted binding call (CALLABLE below)
//   out {type:'result', callId, value}   (its typed arrays' buffers transferred)
//       | {type:'call-error', callId, message, kind, detail}
//   in  {type:'end'}                      free the Runner

const CALLABLE = ['psdBand', 'meanVehicle', 'fosm', 'intervalBounds', 'simulateRide'];

/** The buffers of the typed arrays in `value` down to `depth` levels (a ride's traces: moved, not copied). */
function buffersOf(value, depth = 3, out = []) {
  if (ArrayBuffer.isView(value)) {
    if (!out.includes(value.buffer)) out.push(value.buffer);
  } else if (value && typeof value === 'object' && depth > 0) {
    for (const v of Object.values(value)) buffersOf(v, depth - 1, out);
  }
  return out;
}

/**
 * Merge a batch message (or a Runner's batch) into an Accumulator as batch
 * `index`: the one place that knows addBatch's field order.
 */
export function mergeBatch(acc, index, b) {
  acc.addBatch(index, b.count, b.values, b.redraws, b.quadratureFallbacks, b.modalCoupled, b.moments, b.exceedances,
    b.stoppedSample, b.stoppedReason);
}

/** A Runner's batch as unit `index` of a job of several runs (the same fields). */
function asUnit(index, b) {
  return {
    index, count: b.count, values: b.values, redraws: b.redraws, moments: b.moments, exceedances: b.exceedances,
    quadratureFallbacks: b.quadratureFallbacks, modalCoupled: b.modalCoupled,
    stoppedSample: b.stoppedSample, stoppedReason: b.stoppedReason,
    free: () => b.free(),
  };
}

/** Milliseconds between progress messages while a study row runs. */
const PROGRESS_MS = 100;

/**
 * Position of `t` among consecutive ranges: the last k with starts[k] ≤ t.
 * @param starts  first index of each range, ascending, starts[0] = 0
 */
export function rangeOf(starts, t) {
  let lo = 0;
  let hi = starts.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (starts[mid] <= t) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

/**
 * Which row (and batch) a unit of the study is: units 0 … head − 1 are the
 * whole rows 0 … head − 1; the units after them are the batches of the
 * remaining rows, row after row (`tailStarts`: first unit, counted from
 * `head`, of each remaining row).
 * @returns {{row: number, batch?: number}}
 */
export function studyUnit({ head, tailStarts }, unit) {
  if (unit < head) return { row: unit };
  const t = unit - head;
  const k = rangeOf(tailStarts, t);
  return { row: head + k, batch: t - tailStarts[k] };
}

/**
 * Which run (row) and batch a unit of a sweep is: the rows' batches one row
 * after another, `starts[k]` the first unit of row k.
 * @returns {{row: number, batch: number}}
 */
export function sweepUnit({ starts }, unit) {
  const row = rangeOf(starts, unit);
  return { row, batch: unit - starts[row] };
}

/** Runners a worker keeps for a sweep: its units come in row order, so only the last rows' are needed again. */
const SWEEP_RUNNERS = 3;

/**
 * A speed sweep's runs (kind 'sweep'): every unit is one batch of one row's
 * Runner, so the sweep flows through the workers as one run does, with no
 * pause between speeds; the main thread merges each row in its own
 * Accumulator (job-scheduler.js).
 */
function sweepRunner(bindings, config) {
  const runners = new Map(); // row -> Runner, the most recently used last
  return {
    runBatch(unit) {
      const { row, batch } = sweepUnit(config, unit);
      let runner = runners.get(row);
      if (runner) {
        runners.delete(row);
      } else {
        while (runners.size >= SWEEP_RUNNERS) {
          const [oldest, r] = runners.entries().next().value;
          runners.delete(oldest);
          r.free();
        }
        runner = new bindings.Runner(config.rows[row]);
      }
      runners.set(row, runner);
      return asUnit(unit, runner.runBatch(batch));
    },
    free() { for (const r of runners.values()) r.free(); },
  };
}

/**
 * The paper study's rows (kind 'study'). A whole row is one unit, run into
 * an Accumulator and summarised here: its batches merge in order in one
 * place whatever the number of workers (the numbers stay those of `halfcar
 * paper`), and the main thread receives a small summary instead of every
 * sample. The last rows (`head` onwards) are handed out batch by batch, like
 * a single run, and merged on the main thread: whole rows alone would leave a
 * worker idle for up to a row at the end.
 */
function studyRunner(bindings, config, post, hooks) {
  const { rows, varied } = config;
  const runners = new Map(); // Runners of the rows handed out by batch, made on their first batch
  return {
    isRow(unit) { return unit < config.head; },
    async runRow(runId, index) {
      const acc = new bindings.Accumulator(rows[index]);
      try {
        const n = acc.nBatches;
        let last = Date.now();
        for (let b = 0; b < n; b += 1) {
          acc.computeBatch(b);
          // A row that stopped (a sample outside the supported range) is done:
          // studyRow refuses it with the reason, so the rest would be wasted.
          if (acc.isComplete) break;
          // The main-thread executor yields between batches (a worker does not:
          // it would only delay the row); a terminated executor stops here.
          if (hooks.pause && b + 1 < n && await hooks.pause()) return null;
          const now = Date.now();
          if (now - last >= PROGRESS_MS && b + 1 < n) {
            last = now;
            post({ type: 'progress', runId, index, samples: acc.mergedSamples });
          }
        }
        return { count: acc.mergedSamples, row: acc.studyRow(varied[index]) };
      } finally {
        try { acc.free(); } catch (_) { /* a trapped instance: the error above is what counts */ }
      }
    },
    runBatch(unit) {
      const { row, batch } = studyUnit(config, unit);
      if (!runners.has(row)) runners.set(row, new bindings.Runner(rows[row]));
      return asUnit(unit, runners.get(row).runBatch(batch));
    },
    free() { for (const r of runners.values()) r.free(); },
  };
}

/**
 * @param bindings  the wasm bindings (Runner, initSync, psdBand, …)
 * @param post      (message, transferList) => void
 * @param hooks     {crash(message)}: how to die for the test hook (a worker
 *                  throws asynchronously; the main-thread executor reports);
 *                  {pause(): Promise<boolean>}: the main-thread executor's yield
 *                  between a study row's batches (true: terminated, stop).
 * @returns {{handle(msg): (void|Promise)}}  a promise while a study row runs
 */
export function createBatchServer(bindings, post, hooks = {}) {
  let runId = null;
  let runner = null;

  function kindOf(e) {
    const RuntimeError = typeof WebAssembly !== 'undefined' ? WebAssembly.RuntimeError : undefined;
    return (RuntimeError && e instanceof RuntimeError) || e instanceof RangeError ? 'crash' : 'compute';
  }
  function text(e) {
    return e && e.message ? String(e.message) : String(e);
  }
  /** The structured parts of a core error (the bindings throw Errors carrying them), or null. */
  function detail(e) {
    if (!e || typeof e.kind !== 'string') return null;
    const { kind, field, value, rule, context, check } = e;
    return { kind, field, value, rule, context, check };
  }
  function dropRunner() {
    if (runner) {
      try { runner.free(); } catch (_) { /* already gone */ }
    }
    runner = null;
    runId = null;
  }

  function handle(msg) {
    switch (msg && msg.type) {
      case 'init':
        try {
          if (msg.module) bindings.initSync({ module: msg.module });
          post({ type: 'ready', version: bindings.version() });
        } catch (e) {
          post({ type: 'error', kind: 'crash', message: `cannot start the wasm module: ${text(e)}` });
        }
        return;
      case 'run':
        dropRunner();
        try {
          runner = msg.kind === 'sobol' ? new bindings.SobolRunner(msg.config)
            : msg.kind === 'study' ? studyRunner(bindings, msg.config, post, hooks)
              : msg.kind === 'sweep' ? sweepRunner(bindings, msg.config)
              : new bindings.Runner(msg.config);
          runId = msg.runId;
        } catch (e) {
          post({ type: 'error', kind: kindOf(e), runId: msg.runId, index: -1, message: text(e), detail: detail(e) });
        }
        return;
      case 'batch': {
        if (msg.runId !== runId || !runner) {
          post({ type: 'stale', runId: msg.runId, index: msg.index });
          return;
        }
        if (msg.crash) {
          // Test hook (window.halfcar._test.crashNextBatch): die without answering.
          (hooks.crash || ((m) => { throw new Error(m); }))('simulated worker crash (test hook)');
          return;
        }
        if (runner.isRow && runner.isRow(msg.index)) {
          // Resolves when the row is posted (the main-thread executor waits for it).
          const id = runId;
          return runner.runRow(id, msg.index).then(
            (r) => { if (r) post({ type: 'batch', runId: id, index: msg.index, count: r.count, row: r.row }); },
            (e) => post({ type: 'error', kind: kindOf(e), runId: id, index: msg.index, message: text(e), detail: detail(e) }),
          );
        }
        let b;
        try {
          b = runner.runBatch(msg.index);
          // A Sobol batch has values only.
          const out = {
            type: 'batch', runId, index: b.index, count: b.count, values: b.values, redraws: b.redraws,
            moments: b.moments, exceedances: b.exceedances,
            quadratureFallbacks: b.quadratureFallbacks, modalCoupled: b.modalCoupled,
            stoppedSample: b.stoppedSample, stoppedReason: b.stoppedReason,
          };
          post(out, [out.values, out.redraws, out.moments, out.exceedances].filter(Boolean).map((a) => a.buffer));
        } catch (e) {
          post({ type: 'error', kind: kindOf(e), runId: msg.runId, index: msg.index, message: text(e), detail: detail(e) });
        } finally {
          if (b) {
            try { b.free(); } catch (_) { /* nothing to free */ }
          }
        }
        return;
      }
      case 'call':
        try {
          if (!CALLABLE.includes(msg.fn)) throw new Error(`${msg.fn}: not callable in a worker`);
          const value = bindings[msg.fn](...msg.args);
          post({ type: 'result', callId: msg.callId, value }, buffersOf(value));
        } catch (e) {
          post({ type: 'call-error', callId: msg.callId, message: text(e), kind: kindOf(e), detail: detail(e) });
        }
        return;
      case 'end':
        dropRunner();
        return;
      default:
        post({ type: 'error', kind: 'compute', message: `unknown message type ${String(msg && msg.type)}` });
    }
  }

  return { handle };
}
