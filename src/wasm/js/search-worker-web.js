// One sliding-limit search, in a module Web Worker of the browser entry.

import init, { searchSlidingLimit } from './index.js';

self.onmessage = async ({ data }) => {
  try {
    await init();
    self.postMessage({ ok: true, search: searchSlidingLimit(data.caseValue, data.settings ?? null) });
  } catch (e) {
    self.postMessage({ ok: false, error: { kind: e.kind, message: e.message, fields: e.fields, td_m: e.td_m } });
  }
};
