// One sliding-limit search, in a worker_threads worker of the Node entry: the search is one
// long call into the WebAssembly, so it runs here rather than on the caller's thread.

import { parentPort, workerData } from 'node:worker_threads';
import { searchSlidingLimit } from './node.js';

try {
  const search = searchSlidingLimit(workerData.caseValue, workerData.settings ?? null);
  parentPort.postMessage({ ok: true, search });
} catch (e) {
  parentPort.postMessage({ ok: false, error: { kind: e.kind, message: e.message, fields: e.fields, td_m: e.td_m } });
}
