// The batch-running loop, shared by
//   - the module worker (worker.js),
//   - the main-thread fallback executor (pool.js, createMainThreadExecutor),
//   - later, the single-file build's classic Blob workers (issue 4), which
//     will inline this file with wasm-bindgen's `--target no-modules` glue.
// It therefore imports nothing, uses no URL and no `import.meta`: the wasm
// bindings object is a parameter (the ES-module namespace of
// www/pkg/halfcar.js here, the `wasm_bindgen` global of the no-modules glue
// there). It computes nothing itself: every number comes from `Runner`.
//
// Protocol (every message carries `type`; run-scoped ones carry `runId`):
//   in  {type:'init', module?}            instantiate the compiled module (if given)
//   out {type:'ready', version} | {type:'error', kind:'crash', message}
//   in  {type:'run', runId, config, kind?} make the Runner of a run (replaces the old one);
//                                         kind 'sobol': a SobolRunner (values only, no redraws);
//                                         kind 'study': config {rows: [config], offsets: [first
//                                         batch of each row]}, one Runner per row (made on the row's
//                                         first batch), batch indices
//                                         numbered across the rows (the paper study as one run,
//                                         so the workers never wait between rows)
//   in  {type:'batch', runId, index}      compute one batch of that run
//   out {type:'batch', runId, index, count, values, redraws, quadratureFallbacks}
//       (values and redraws are Float64Arrays whose buffers are transferred)
//   out {type:'stale', runId, index}      the batch belongs to a run that is no longer current here
//   out {type:'error', kind, runId, index, message}
//       kind 'compute': the core rejected the work (deterministic, e.g. a sample
//       outside the supported range); kind 'crash': the instance is unusable
//       (wasm trap, out of memory), the host should replace the worker.
//   in  {type:'call', callId, fn, args}   one whitelisted binding call (CALLABLE below)
//   out {type:'result', callId, value} | {type:'call-error', callId, message, kind}
//   in  {type:'end'}                      free the Runner

const CALLABLE = ['psdBand', 'meanVehicle', 'fosm', 'intervalBounds'];

/**
 * Row of a global batch index: the last row whose first batch is ≤ index.
 * @param offsets  first global batch index of each row, ascending, offsets[0] = 0
 */
export function rowOf(offsets, index) {
  let lo = 0;
  let hi = offsets.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (offsets[mid] <= index) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

/**
 * Runners of several configs behind one Runner interface (kind 'study').
 * Each row's Runner is made on its first batch, so the first batch starts
 * without waiting for all fourteen.
 */
function studyRunner(bindings, { rows, offsets }) {
  const runners = rows.map(() => null);
  return {
    runBatch(index) {
      const row = rowOf(offsets, index);
      if (!runners[row]) runners[row] = new bindings.Runner(rows[row]);
      const b = runners[row].runBatch(index - offsets[row]);
      // The same fields, with the index numbered across the rows.
      return {
        index, count: b.count, values: b.values, redraws: b.redraws, quadratureFallbacks: b.quadratureFallbacks,
        free: () => b.free(),
      };
    },
    free() { for (const r of runners) if (r) r.free(); },
  };
}

/**
 * @param bindings  the wasm bindings (Runner, initSync, psdBand, …)
 * @param post      (message, transferList) => void
 * @param hooks     {crash(message)}: how to die for the test hook (a worker
 *                  throws asynchronously; the main-thread executor reports).
 * @returns {{handle(msg): void}}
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
            : msg.kind === 'study' ? studyRunner(bindings, msg.config)
              : new bindings.Runner(msg.config);
          runId = msg.runId;
        } catch (e) {
          post({ type: 'error', kind: kindOf(e), runId: msg.runId, index: -1, message: text(e) });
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
        let b;
        try {
          b = runner.runBatch(msg.index);
          const values = b.values;
          const redraws = b.redraws;
          const out = { type: 'batch', runId, index: b.index, count: b.count, values, redraws, quadratureFallbacks: b.quadratureFallbacks };
          post(out, redraws ? [values.buffer, redraws.buffer] : [values.buffer]);
        } catch (e) {
          post({ type: 'error', kind: kindOf(e), runId: msg.runId, index: msg.index, message: text(e) });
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
          post({ type: 'result', callId: msg.callId, value: bindings[msg.fn](...msg.args) });
        } catch (e) {
          post({ type: 'call-error', callId: msg.callId, message: text(e), kind: kindOf(e) });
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
