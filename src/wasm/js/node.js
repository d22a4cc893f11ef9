// The package's Node entry: loads the WebAssembly synchronously on import (no fetch, no
// `await init()` needed; `init()` resolves at once), runs each sliding-limit search in a
// worker_threads worker, and has no charts (plotters measures text through a browser window).

import { readFileSync } from 'node:fs';
import { Worker } from 'node:worker_threads';
import { loaded, SlideLabError, setSearchRunner } from './core.js';
import { initSync } from './slidelab.js';

loaded(initSync({ module: readFileSync(new URL('./slidelab_bg.wasm', import.meta.url)) }));

/** One search in a worker of its own; an abort terminates the worker. */
function searchInWorker(caseValue, settings, signal) {
  return new Promise((resolve, reject) => {
    if (signal?.aborted) return reject(signal.reason);
    const worker = new Worker(new URL('./search-worker.js', import.meta.url), {
      workerData: { caseValue, settings },
    });
    const onAbort = () => {
      worker.terminate();
      reject(signal.reason);
    };
    signal?.addEventListener('abort', onAbort, { once: true });
    const settle = (fn, value) => {
      signal?.removeEventListener('abort', onAbort);
      fn(value);
    };
    worker.once('message', (m) => {
      settle(m.ok ? resolve : reject, m.ok ? m.search : new SlideLabError(m.error));
      worker.terminate();
    });
    worker.once('error', (e) => settle(reject, e));
    worker.once('exit', (code) =>
      settle(reject, new SlideLabError({ kind: 'crash', message: `the search's worker stopped (exit code ${code})` })),
    );
  });
}
setSearchRunner(searchInWorker);

export * from './api.js';
export { default } from './api.js';

function noCharts(name) {
  return class {
    constructor() {
      throw new SlideLabError({
        kind: 'unsupported',
        message: `slidelab: ${name} is not in the Node entry: plotters measures chart text through a browser window. Draw in a browser (import 'slidelab' there), or take the numbers as CSV (timeSeriesCsv, alongStringCsv) to plot elsewhere`,
      });
    }
  };
}
export const LineChart = noCharts('LineChart');
export const HeatMap = noCharts('HeatMap');
