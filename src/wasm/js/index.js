// The package's browser entry (and any platform without a Node-specific one): `await init()`
// fetches the WebAssembly; each sliding-limit search runs in a module Web Worker where the
// platform has them; the charts draw on a canvas (main thread: plotters measures text through
// `window`).

import { SlideLabError, setSearchRunner, wrapClass } from './core.js';
import * as glue from './slidelab.js';

/** One search in a module worker of its own; an abort terminates the worker. */
function searchInWorker(caseValue, settings, signal) {
  return new Promise((resolve, reject) => {
    if (signal?.aborted) return reject(signal.reason);
    const worker = new Worker(new URL('./search-worker-web.js', import.meta.url), { type: 'module' });
    const finish = (fn, value) => {
      signal?.removeEventListener('abort', onAbort);
      worker.terminate();
      fn(value);
    };
    const onAbort = () => finish(reject, signal.reason);
    signal?.addEventListener('abort', onAbort, { once: true });
    worker.onmessage = ({ data }) => finish(data.ok ? resolve : reject, data.ok ? data.search : new SlideLabError(data.error));
    worker.onerror = (e) => finish(reject, new SlideLabError({ kind: 'crash', message: `the search's worker failed: ${e.message}` }));
    worker.postMessage({ caseValue, settings });
  });
}
if (typeof Worker === 'function') setSearchRunner(searchInWorker);

export * from './api.js';
export { default } from './api.js';
export const LineChart = wrapClass(glue.LineChart, 'LineChart');
export const HeatMap = wrapClass(glue.HeatMap, 'HeatMap');
