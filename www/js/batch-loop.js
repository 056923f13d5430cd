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
//                                         kind 'study': config {rows: [config], varied: [key]}, the
//                                         paper study's rows; a "batch" is then a whole row,
//                                         computed and summarised here (Accumulator.computeBatch,
//                                         studyRow), so no sample crosses to the main thread
//   in  {type:'batch', runId, index}      compute one batch of that run
//   out {type:'batch', runId, index, count, values, redraws, quadratureFallbacks}
//       (values and redraws are Float64Arrays whose buffers are transferred)
//   out {type:'batch', runId, index, count, row}   (kind 'study': row = studyRow's
//       {comparison, summary}, count = the row's samples)
//   out {type:'progress', runId, index, samples}  (kind 'study': samples of row `index` done
//       so far, at most every PROGRESS_MS while a row runs)
//   out {type:'stale', runId, index}      the batch belongs to a run that is no longer current here
//   out {type:'error', kind, runId, index, message}
//       kind 'compute': the core rejected the work (deterministic, e.g. a sample
//       outside the supported range); kind 'crash': the instance is unusable
//       (wasm trap, out of memory), the host should replace the worker.
//   in  {type:'call', callId, fn, args}   one whitelisted binding call (CALLABLE below)
//   out {type:'result', callId, value} | {type:'call-error', callId, message, kind}
//   in  {type:'end'}                      free the Runner

const CALLABLE = ['psdBand', 'meanVehicle', 'fosm', 'intervalBounds'];

/** Milliseconds between progress messages while a study row runs. */
const PROGRESS_MS = 100;

/**
 * The paper study's rows (kind 'study'): "batch" i is the whole row i, run
 * into an Accumulator and summarised here. A row is one unit so that its
 * batches merge in order in one place whatever the number of workers (the
 * numbers stay those of `halfcar paper`), and so that the main thread only
 * receives 14 small summaries instead of every sample.
 */
function studyRunner(bindings, { rows, varied }, post, hooks) {
  return {
    async runRow(runId, index) {
      const acc = new bindings.Accumulator(rows[index]);
      try {
        const n = acc.nBatches;
        let last = Date.now();
        for (let b = 0; b < n; b += 1) {
          acc.computeBatch(b);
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
    free() {},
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
        if (runner.runRow) {
          // Resolves when the row is posted (the main-thread executor waits for it).
          const id = runId;
          return runner.runRow(id, msg.index).then(
            (r) => { if (r) post({ type: 'batch', runId: id, index: msg.index, count: r.count, row: r.row }); },
            (e) => post({ type: 'error', kind: kindOf(e), runId: id, index: msg.index, message: text(e) }),
          );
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
