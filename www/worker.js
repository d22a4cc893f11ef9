// The solver's Web Worker (a module worker). It loads the same wasm package as the page (through
// solver.js), runs one case at a time in chunks, posts progress, and transfers the result's
// Float64Arrays back without copying. The messages are those of protocol.js.

import { toSolverError } from './errors.js';
import { errorMessage, FAULTS, MSG, progressMessage, resultMessage } from './protocol.js';
import { broomstickPoint, debugPanic, ERROR_KINDS, ready, SolverError, searchSlidingLimit, simulate } from './solver.js';

const loaded = ready();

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

/** The test fault a run asked for, once it is a tenth done. */
function injectFault(fault, fraction) {
  if (!fault || fraction < 0.1) return;
  if (fault === FAULTS.THROW) {
    throw new SolverError({
      kind: ERROR_KINDS.FAULT,
      message: 'Test fault: the solver worker was asked to throw part-way through the run',
    });
  }
  if (fault === FAULTS.PANIC) debugPanic(); // traps: RuntimeError: unreachable
}

async function runCase(msg) {
  const { id } = msg;
  const t0 = performance.now();
  try {
    await loaded;
    const { result, totalSteps } = simulate(
      msg.case,
      (stepsDone, total, done) => {
        const fraction = total > 0 ? Math.min(1, stepsDone / total) : 1;
        injectFault(msg.fault, fraction);
        if (!done) self.postMessage(progressMessage(id, { fraction, stepsDone, totalSteps: total, elapsedMs: performance.now() - t0 }));
      },
      { digestOnly: !!msg.digestOnly },
    );
    self.postMessage(resultMessage(id, result, { totalSteps, elapsedMs: performance.now() - t0 }), buffersOf(result));
  } catch (err) {
    self.postMessage(errorMessage(id, toSolverError(err)));
  }
}

async function searchLimit(msg) {
  const t0 = performance.now();
  try {
    await loaded;
    const result = searchSlidingLimit(msg.case, msg.settings);
    self.postMessage(resultMessage(msg.id, result, { elapsedMs: performance.now() - t0 }));
  } catch (err) {
    self.postMessage(errorMessage(msg.id, toSolverError(err)));
  }
}

async function broomstickRun(msg) {
  const t0 = performance.now();
  try {
    await loaded;
    const result = broomstickPoint(msg.case, msg.bitMdM, msg.blockWeightN);
    self.postMessage(resultMessage(msg.id, result, { elapsedMs: performance.now() - t0 }));
  } catch (err) {
    self.postMessage(errorMessage(msg.id, toSolverError(err)));
  }
}

self.onmessage = (event) => {
  const msg = event.data;
  if (msg?.type === MSG.RUN) runCase(msg);
  else if (msg?.type === MSG.LIMIT) searchLimit(msg);
  else if (msg?.type === MSG.BROOMSTICK_POINT) broomstickRun(msg);
};
