// The single-file build's seam (inlined by scripts/build_dist.py into
// dist/halfcar.html, before the app bundle): defines window.HALFCAR_EMBED,
// which www/js/app.js uses instead of fetching the wasm and starting module
// workers from URLs.
//
//   wasmBytes()     the wasm, decoded once from the base64 in #halfcar-wasm
//                   (app.js compiles it once and posts the Module to workers)
//   createWorker()  a classic worker from a Blob URL whose source is the
//                   no-modules glue (#halfcar-glue, the same text the page
//                   runs) followed by the worker bundle (#halfcar-worker:
//                   www/js/worker.js with batch-loop.js inlined). Classic,
//                   not a module worker: a module worker from a Blob URL
//                   cannot import other modules from file://. If this throws
//                   or the worker fails to start, pool.js falls back to the
//                   main thread and says so.
(function () {
  'use strict';
  const text = (id) => {
    const el = document.getElementById(id);
    if (!el) throw new Error(`single-file build: #${id} is missing`);
    return el.textContent;
  };
  let workerUrl = null;
  window.HALFCAR_EMBED = Object.freeze({
    build: 'single-file',
    wasmBytes() {
      const bin = atob(text('halfcar-wasm').replace(/\s+/g, ''));
      const bytes = new Uint8Array(bin.length);
      for (let i = 0; i < bin.length; i += 1) bytes[i] = bin.charCodeAt(i);
      return bytes;
    },
    createWorker() {
      if (workerUrl === null) {
        const source = `${text('halfcar-glue')}\n;\n${text('halfcar-worker')}`;
        workerUrl = URL.createObjectURL(new Blob([source], { type: 'text/javascript' }));
      }
      return new Worker(workerUrl, { name: 'halfcar' });
    },
  });
})();
