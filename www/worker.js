// The solver's Web Worker (a module worker). It loads the same wasm package as the page,
// runs one case at a time with Run.advance in chunks, posts progress, and transfers the
// result's Float64Arrays back without copying.
//
// Messages in:  {type: 'run', id, case, fault?}   fault: 'throw' (a JS error) or 'panic' (a real
//                                                  wasm trap through debugPanic), for tests
//               {type: 'limit', id, case, settings} one sliding-limit search (blocks until done)
// Messages out: {type: 'progress', id, fraction, stepsDone, totalSteps, elapsedMs}
//               {type: 'result', id, result, elapsedMs}
//               {type: 'error', id, kind: 'invalid'|'diverged'|'crash'|'fault', message, fields?, td_m?}
//                 td_m: a sliding-limit search's depth that could not be judged
// Cancel is not a message: the page terminates this worker and starts a fresh one.
import init, { Run, searchSlidingLimit, debugPanic } from './pkg/slidelab.js';

const ready = init();
const CHUNK_TARGET_MS = 40;

/** Every ArrayBuffer inside a result, for the transfer list. */
function buffersOf(value, out = []) {
  if (ArrayBuffer.isView(value)) {
    if (!out.includes(value.buffer)) out.push(value.buffer);
  } else if (Array.isArray(value)) {
    for (const v of value) buffersOf(v, out);
  } else if (value && typeof value === 'object') {
    for (const v of Object.values(value)) buffersOf(v, out);
  }
  return out;
}

const fieldList = (list) => list.map((e) => ({ field: String(e?.field ?? ''), message: String(e?.message ?? e) }));
const fieldText = (f) => (f.field ? `${f.field}: ${f.message}` : f.message);

/**
 * Turn whatever was thrown (a JS Error, a wasm trap, a Rust string, a field list, a search's
 * depth error) into a message. `strings`: the kind of a plain Rust string, which only
 * Run.advance throws for a run that became non-finite ('diverged'); elsewhere a string is not
 * a divergence.
 */
export function describeError(err, { strings = 'diverged' } = {}) {
  if (Array.isArray(err)) {
    const fields = fieldList(err);
    const first = fields[0];
    return {
      kind: 'invalid',
      fields,
      message: `The case is not valid${first ? `: ${fieldText(first)}` : ''}`,
    };
  }
  // searchSlidingLimit: {kind, td_m, message, fields} for a depth that could not be judged.
  if (err && typeof err === 'object' && (err.kind === 'invalid' || err.kind === 'diverged') && Number.isFinite(err.td_m)) {
    const fields = Array.isArray(err.fields) ? fieldList(err.fields) : [];
    const td = `at TD ${err.td_m.toFixed(1)} m`;
    const message = err.kind === 'invalid'
      ? `${td} the case is not valid: ${fields.length ? fields.map(fieldText).join('; ') : String(err.message ?? '')}`
      : String(err.message || `${td} the run became non-finite`);
    return { kind: err.kind, td_m: err.td_m, fields, message };
  }
  if (typeof err === 'string') {
    return strings === 'diverged' ? { kind: 'diverged', message: err } : { kind: strings, message: `The solver failed: ${err}` };
  }
  if (err instanceof WebAssembly.RuntimeError) {
    return { kind: 'crash', message: `The solver stopped with an internal error (${err.message})` };
  }
  if (err && err.slidelabFault) return { kind: 'fault', message: err.message };
  return { kind: 'crash', message: `The solver failed: ${err && err.message ? err.message : String(err)}` };
}

async function runCase(msg) {
  const { id } = msg;
  const t0 = performance.now();
  let run;
  try {
    await ready;
    run = new Run(msg.case);
    const total = run.totalSteps();
    let chunk = 200;
    let done = false;
    while (!done) {
      const c0 = performance.now();
      done = run.advance(chunk);
      const dt = performance.now() - c0;
      if (dt > 0) chunk = Math.max(50, Math.min(200000, Math.round((chunk * CHUNK_TARGET_MS) / dt)));
      const stepsDone = run.stepsDone();
      const fraction = total > 0 ? Math.min(1, stepsDone / total) : 1;
      if (msg.fault === 'throw' && fraction >= 0.1) {
        const e = new Error('Test fault: the solver worker was asked to throw part-way through the run');
        e.slidelabFault = true;
        throw e;
      }
      if (msg.fault === 'panic' && fraction >= 0.1) debugPanic(); // traps: RuntimeError: unreachable
      if (!done) {
        self.postMessage({ type: 'progress', id, fraction, stepsDone, totalSteps: total, elapsedMs: performance.now() - t0 });
      }
    }
    const result = run.result();
    result.total_steps = total;
    self.postMessage({ type: 'result', id, result, elapsedMs: performance.now() - t0 }, buffersOf(result));
  } catch (err) {
    self.postMessage({ type: 'error', id, ...describeError(err) });
  } finally {
    try {
      run?.free();
    } catch {
      // after a trap the instance may refuse even this; the page replaces this worker anyway
    }
  }
}

async function searchLimit(msg) {
  const t0 = performance.now();
  try {
    await ready;
    const result = searchSlidingLimit(msg.case, msg.settings);
    self.postMessage({ type: 'result', id: msg.id, result, elapsedMs: performance.now() - t0 });
  } catch (err) {
    // The search throws field lists and depth errors; a bare string there is no divergence.
    self.postMessage({ type: 'error', id: msg.id, ...describeError(err, { strings: 'crash' }) });
  }
}

self.onmessage = (event) => {
  const msg = event.data;
  if (msg && msg.type === 'run') runCase(msg);
  else if (msg && msg.type === 'limit') searchLimit(msg);
};
