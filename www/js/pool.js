// Worker pool: hands out the batch indices of one run to a set of executors
// as they free up, and delivers every batch of the current run exactly once.
//
// No URL and no wasm import: the host injects how to make a worker
// (`createWorker`) and how to make the main-thread fallback
// (`createFallback`), so the same file serves the ES-module page and the
// single-file build (classic workers from Blob URLs).
//
// Guarantees:
//  - a run id on every message; results of any other run are ignored, so no
//    stale batch is ever merged (cancel = forget the run; the few batches
//    still in flight finish and are dropped);
//  - a new run cancels the current one;
//  - each batch index is delivered once (duplicates are ignored);
//  - a worker that crashes (error event, wasm trap, failed start) is reported
//    through `onNotice`, replaced, and its batches are retried once; a second
//    failure of the same batch fails the run with the message;
//  - when workers cannot start at all (`new Worker` throws, or they fail to
//    start twice), the pool switches to one main-thread executor that runs a
//    batch per task, between frames, and says so through `onNotice`.

import { workerCount } from './workers.js';

/** Error with `cancelled = true`, used to reject runs that were cancelled. */
export class CancelledError extends Error {
  constructor(reason = 'cancelled') {
    super(reason);
    this.name = 'CancelledError';
    this.cancelled = true;
  }
}

/**
 * An executor with a Worker's interface (postMessage, onmessage, onerror,
 * terminate) that runs the batch server on the main thread, one message per
 * task (setTimeout), so that rendering and input get their turn in between.
 *
 * @param bindings           the initialised wasm bindings
 * @param createBatchServer  from batch-loop.js
 */
export function createMainThreadExecutor(bindings, createBatchServer) {
  const queue = [];
  let scheduled = false;
  let busy = false; // a study row is running (it yields between its batches)
  let terminated = false;
  const exec = {
    onmessage: null,
    onerror: null,
    onmessageerror: null,
    mainThread: true,
    postMessage(msg) {
      if (terminated) return;
      // The main thread already has an instance; a module in 'init' is not needed.
      queue.push(msg && msg.type === 'init' ? { type: 'init' } : msg);
      schedule();
    },
    terminate() {
      terminated = true;
      queue.length = 0;
    },
  };
  const server = createBatchServer(
    bindings,
    (data) => {
      if (!terminated && exec.onmessage) exec.onmessage({ data });
    },
    {
      crash: (message) => setTimeout(() => !terminated && exec.onerror && exec.onerror({ message }), 0),
      // Between a study row's batches: let the page render; true once terminated (the row stops).
      pause: () => new Promise((resolve) => setTimeout(() => resolve(terminated), 0)),
    },
  );
  function schedule() {
    if (scheduled || busy || terminated) return;
    scheduled = true;
    setTimeout(step, 0);
  }
  function step() {
    scheduled = false;
    if (terminated) return;
    const msg = queue.shift();
    const pending = msg ? server.handle(msg) : undefined;
    if (pending && typeof pending.then === 'function') {
      // Messages wait until the row is done, as they would in a worker.
      busy = true;
      pending.then(() => {
        busy = false;
        if (queue.length) schedule();
      });
      return;
    }
    if (queue.length) schedule();
  }
  return exec;
}

/**
 * @param {object} o
 * @param {() => Worker} o.createWorker      makes one worker (may throw)
 * @param {() => object} o.createFallback    makes the main-thread executor
 * @param {WebAssembly.Module} o.module      compiled once, posted to each worker
 * @param {(n: {level: string, text: string}) => void} [o.onNotice]
 * @param {number} [o.depth=4]               batches in flight per worker
 * @param {number} [o.startTimeoutMs=20000]  a worker that is not ready by then has failed
 */
export function createPool({ createWorker, createFallback, module, onNotice = () => {}, depth = 4, startTimeoutMs = 20000 }) {
  let slots = [];
  let fallbackMode = false;
  let fallbackReason = '';
  let runSeq = 0;
  let current = null;
  let callSeq = 0;
  const calls = new Map(); // callId -> {fn, args, resolve, reject, slot}
  const callQueue = [];
  let crashNext = false;
  let slotSeq = 0;

  function notice(level, text) {
    try { onNotice({ level, text }); } catch (_) { /* a notice must never break the pool */ }
  }

  // ---- executors ----------------------------------------------------------

  function emptySlot() {
    return { id: ++slotSeq, exec: null, ready: false, configured: null, inflight: [], startFailures: 0, timer: null };
  }

  function spawn(slot) {
    let exec;
    if (!fallbackMode) {
      try {
        exec = createWorker();
      } catch (e) {
        enterFallback(`a web worker cannot be created: ${text(e)}`);
        return;
      }
    } else {
      exec = createFallback();
    }
    slot.exec = exec;
    slot.ready = false;
    slot.configured = null;
    slot.inflight = [];
    exec.onmessage = (ev) => slot.exec === exec && onMessage(slot, ev.data);
    exec.onerror = (ev) => {
      if (ev && typeof ev.preventDefault === 'function') ev.preventDefault();
      if (slot.exec === exec) onCrash(slot, (ev && ev.message) || 'the worker stopped with an error (no message)');
    };
    exec.onmessageerror = () => slot.exec === exec && onCrash(slot, 'a message from the worker could not be read');
    clearTimeout(slot.timer);
    slot.timer = setTimeout(() => {
      if (slot.exec === exec && !slot.ready) onCrash(slot, `the worker did not start within ${startTimeoutMs / 1000} s`);
    }, startTimeoutMs);
    try {
      exec.postMessage({ type: 'init', module });
    } catch (e) {
      // e.g. the module cannot be cloned to a worker in this browser.
      onCrash(slot, `cannot send the wasm module to a worker: ${text(e)}`);
    }
  }

  function kill(slot) {
    clearTimeout(slot.timer);
    if (slot.exec) {
      try { slot.exec.terminate(); } catch (_) { /* already dead */ }
    }
    slot.exec = null;
    slot.ready = false;
  }

  /** Batches of the current run held by `slot`, taken back from it. */
  function takeBack(slot) {
    const mine = current ? slot.inflight.filter((f) => f.runId === current.runId).map((f) => f.index) : [];
    slot.inflight = [];
    return mine;
  }

  /** Calls sent to `slot` and not answered yet. */
  function callsOn(slot) {
    let n = 0;
    for (const c of calls.values()) if (c.slot === slot) n += 1;
    return n;
  }

  function failCalls(slot, message) {
    for (const [id, c] of calls) {
      if (c.slot === slot) {
        calls.delete(id);
        c.reject(new Error(message));
      }
    }
  }

  function enterFallback(reason) {
    if (fallbackMode) return;
    fallbackMode = true;
    fallbackReason = reason;
    const back = [];
    for (const slot of slots) {
      back.push(...takeBack(slot));
      failCalls(slot, `worker stopped: ${reason}`);
      kill(slot);
    }
    if (current) current.retry.unshift(...back.sort((a, b) => a - b));
    notice('warn', `Web workers are not available (${reason}). Computing on the main thread between frames instead: results are the same, the page may respond more slowly.`);
    const slot = emptySlot();
    slots = [slot];
    spawn(slot);
  }

  function onCrash(slot, message) {
    const wasReady = slot.ready;
    const lost = takeBack(slot);
    failCalls(slot, `worker failed: ${message}`);
    kill(slot);
    if (!wasReady) {
      slot.startFailures += 1;
      if (!fallbackMode && slot.startFailures >= 2) {
        if (current) current.retry.unshift(...lost);
        enterFallback(`workers fail to start: ${message}`);
        pump();
        return;
      }
    }
    if (current && lost.length) {
      for (const index of lost) {
        if (current.retried.has(index)) {
          fail(new Error(`batch ${index} failed twice (${message}); the run is stopped`));
          break;
        }
        current.retried.add(index);
      }
      if (current) current.retry.unshift(...lost);
    }
    const where = fallbackMode ? 'The main-thread executor' : `Worker ${slot.id}`;
    notice('warn', `${where} failed (${message}); it was restarted${lost.length && current ? ` and batch${lost.length > 1 ? 'es' : ''} ${lost.join(', ')} retried` : ''}.`);
    spawn(slot);
    pump();
  }

  // ---- messages -------------------------------------------------------------

  function removeInflight(slot, runId, index) {
    const k = slot.inflight.findIndex((f) => f.runId === runId && f.index === index);
    if (k >= 0) slot.inflight.splice(k, 1);
  }

  function onMessage(slot, m) {
    if (!m || typeof m !== 'object') return;
    switch (m.type) {
      case 'ready':
        slot.ready = true;
        slot.startFailures = 0;
        clearTimeout(slot.timer);
        break;
      case 'batch':
        removeInflight(slot, m.runId, m.index);
        if (current && m.runId === current.runId && !current.delivered[m.index]) {
          current.delivered[m.index] = 1;
          let stop;
          try {
            stop = current.onBatch(m);
          } catch (e) {
            fail(e);
            break;
          }
          current.done += 1;
          if (current.done === current.nBatches || (current.ordered && stop === true)) {
            // Complete, or (ordered) the caller's accumulator says the run is done:
            // batches still in flight finish in the workers and are dropped.
            const run = current;
            current = null;
            end();
            run.resolve({ batches: run.done, stopped: run.done < run.nBatches });
          } else if (current.ordered) {
            settleFailure(current);
          }
        }
        break;
      case 'progress':
        if (current && m.runId === current.runId && current.onProgress) {
          try {
            current.onProgress(m);
          } catch (e) {
            fail(e);
          }
        }
        return; // nothing changed for the scheduling
      case 'stale':
        removeInflight(slot, m.runId, m.index);
        if (current && m.runId === current.runId && !current.delivered[m.index]) {
          // The worker did not have this run's Runner (cannot happen with a
          // FIFO message channel, but never lose a batch): configure it again
          // and hand the batch out again.
          slot.configured = null;
          current.retry.push(m.index);
        }
        break;
      case 'error':
        if (m.kind === 'crash') {
          onCrash(slot, m.message);
          return;
        }
        removeInflight(slot, m.runId, m.index);
        if (current && m.runId === current.runId) {
          if (!current.ordered) {
            fail(errorOf(m));
          } else {
            // As the batches in order would: the first failure counts only if the
            // run has not stopped before it, which the earlier batches decide.
            if (!current.failure || m.index < current.failure.index) current.failure = { index: m.index, error: errorOf(m) };
            settleFailure(current);
          }
        }
        break;
      case 'result':
      case 'call-error': {
        const c = calls.get(m.callId);
        if (!c) break;
        calls.delete(m.callId);
        if (m.type === 'result') c.resolve(m.value);
        else c.reject(errorOf(m));
        if (m.kind === 'crash') {
          onCrash(slot, m.message);
          return;
        }
        break;
      }
      default:
        break;
    }
    pump();
  }

  // ---- scheduling -----------------------------------------------------------

  function nextIndex(run) {
    // An ordered run hands out nothing beyond its first failure.
    const limit = run.failure ? run.failure.index : run.nBatches;
    while (run.retry.length) {
      const i = run.retry.shift();
      if (i < limit) return i;
    }
    while (run.next < limit && run.delivered[run.next]) run.next += 1;
    return run.next < limit ? run.next++ : undefined;
  }

  /** An ordered run fails once every batch before its first failure is delivered (and none stopped it). */
  function settleFailure(run) {
    if (!run.failure || run !== current) return;
    for (let i = 0; i < run.failure.index; i += 1) if (!run.delivered[i]) return;
    fail(run.failure.error);
  }

  function pump() {
    for (const slot of slots) {
      if (!slot.ready || !slot.exec) continue;
      // One call at a time per worker, so that several calls made together
      // spread over the workers instead of queueing on the first.
      while (callQueue.length && slot.inflight.length < depth + 1 && !callsOn(slot)) {
        const c = callQueue.shift();
        c.slot = slot;
        slot.exec.postMessage({ type: 'call', callId: c.id, fn: c.fn, args: c.args });
      }
      while (current && slot.inflight.length < (current.depth || depth)) {
        const run = current;
        const mine = slot.inflight.filter((f) => f.runId === run.runId);
        // A batch retried after a crash runs alone on its worker, so that a
        // second crash is pinned on it and not on a batch that ran beside it.
        if (mine.some((f) => run.retried.has(f.index))) break;
        if (run.retry.length && run.retried.has(run.retry[0]) && mine.length > 0) break;
        const index = nextIndex(run);
        if (index === undefined) break;
        if (slot.configured !== current.runId) {
          slot.exec.postMessage({ type: 'run', runId: current.runId, config: current.config, kind: current.kind });
          slot.configured = current.runId;
        }
        const msg = { type: 'batch', runId: current.runId, index };
        if (crashNext && !fallbackMode) {
          msg.crash = true;
          crashNext = false;
        }
        slot.exec.postMessage(msg);
        slot.inflight.push({ runId: current.runId, index });
      }
    }
  }

  function end() {
    for (const slot of slots) {
      if (slot.exec && slot.ready && slot.inflight.length === 0) {
        slot.exec.postMessage({ type: 'end' });
        slot.configured = null;
      }
    }
  }

  /**
   * A run whose units take long (`longTasks`, the study's rows) is not left to
   * finish in the workers once it is cancelled or failed: the workers still
   * busy with it are restarted, so the next run does not queue behind it.
   */
  function stop(run) {
    if (!run.longTasks) return;
    for (const slot of slots) {
      if (slot.exec && slot.inflight.some((f) => f.runId === run.runId)) {
        // Calls waiting behind the row are sent again to the new worker.
        for (const c of [...calls.values()].filter((x) => x.slot === slot).reverse()) {
          c.slot = null;
          callQueue.unshift(c);
        }
        kill(slot);
        spawn(slot);
      }
    }
  }

  function fail(err) {
    if (!current) return;
    const run = current;
    current = null;
    stop(run);
    run.reject(err);
  }

  function resize(n) {
    const want = fallbackMode ? 1 : workerCount(n);
    while (slots.length < want && !fallbackMode) {
      // Pushed before spawning: if the worker cannot be created, enterFallback
      // replaces the whole slot list (this one included) and the loop ends.
      const slot = emptySlot();
      slots.push(slot);
      spawn(slot);
    }
    while (slots.length > want) {
      const slot = slots.pop();
      if (current) current.retry.unshift(...takeBack(slot));
      failCalls(slot, 'worker removed');
      kill(slot);
    }
  }

  // ---- public -----------------------------------------------------------------

  /**
   * Run every batch of `config` once.
   * @param config    a normalised config (sent to each worker's Runner)
   * @param o.nBatches number of batches
   * @param o.onBatch  (batch) => void, called once per index, in arrival order;
   *                   if it throws the run fails with that error
   * @param o.onProgress ({index, samples}) => void: a long unit's progress (kind 'study')
   * @param o.size     workers to use (a worker count: workerCount)
   * @param o.kind     'mc' (default: Runner batches), 'sobol' (SobolRunner
   *                   batches) or 'study' (one unit per row of several configs, see batch-loop.js)
   * @param o.depth    batches in flight per worker for this run (default: the pool's)
   * @param o.longTasks units take long (the study's rows): on cancel or failure the
   *                   workers busy with them are restarted instead of waited for
   * @param o.ordered  the run may stop early (a convergence target): when `onBatch`
   *                   returns true the run resolves ({batches, stopped: true}) and no
   *                   more batches are handed out; a failed batch fails the run only
   *                   once every earlier batch is delivered without such a stop, so
   *                   the outcome is that of the batches taken in order
   * @returns {Promise<{batches, stopped}>}  rejects with CancelledError when cancelled
   */
  function run(config, { nBatches, onBatch, onProgress, size, kind = 'mc', depth: runDepth, longTasks = false, ordered = false }) {
    cancel('superseded by a new run');
    resize(size);
    return new Promise((resolve, reject) => {
      if (!(nBatches > 0)) {
        resolve({ batches: 0, stopped: false });
        return;
      }
      current = {
        runId: ++runSeq,
        config,
        kind,
        depth: runDepth,
        longTasks,
        ordered,
        failure: null,
        nBatches,
        next: 0,
        retry: [],
        retried: new Set(),
        delivered: new Uint8Array(nBatches),
        done: 0,
        onBatch,
        onProgress,
        resolve,
        reject,
      };
      pump();
    });
  }

  /** Cancel the current run (its promise rejects with CancelledError). */
  function cancel(reason = 'cancelled') {
    if (!current) return false;
    const run = current;
    current = null;
    stop(run);
    run.reject(new CancelledError(reason));
    return true;
  }

  /** Call a whitelisted binding (psdBand, meanVehicle, fosm, intervalBounds, simulateRide) on a worker. */
  function call(fn, ...args) {
    if (slots.length === 0) resize(1);
    return new Promise((resolve, reject) => {
      const c = { id: ++callSeq, fn, args, resolve, reject, slot: null };
      calls.set(c.id, c);
      callQueue.push(c);
      pump();
    });
  }

  /** Stop every worker (the pool can be used again: workers are recreated). */
  function terminate() {
    cancel('pool terminated');
    for (const slot of slots) {
      failCalls(slot, 'pool terminated');
      kill(slot);
    }
    slots = [];
  }

  return {
    run,
    cancel,
    call,
    /** Start `size` executors now (they are also started on demand by run). */
    prepare(size) { if (!current) resize(size); },
    terminate,
    /** Test hook: the next batch handed out makes its worker crash. */
    crashNextBatch() { crashNext = true; },
    get running() { return current !== null; },
    get info() {
      return {
        size: slots.length,
        ready: slots.filter((s) => s.ready).length,
        mainThread: fallbackMode,
        fallbackReason,
        inflight: slots.reduce((n, s) => n + s.inflight.length, 0),
      };
    },
  };
}

/**
 * The Error a worker's error message stands for: its message, and the core
 * error's parts (kind, field, value, rule, context) as properties, as the
 * bindings throw them.
 */
export function errorOf(m) {
  const e = new Error(m.message);
  if (m.detail) Object.assign(e, m.detail);
  return e;
}

function text(e) {
  return e && e.message ? String(e.message) : String(e);
}
