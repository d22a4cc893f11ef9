// @ts-check
// The solver worker's protocol: message kinds, a constructor for each message, the result fields.
// worker.js and jobs.js build and read messages only through this module.
//
// Page → worker:  run     {type, id, case, fault?, digestOnly?}   fault: FAULTS.THROW (a JS
//                                                     error) or FAULTS.PANIC (a real wasm trap),
//                                                     for tests; digestOnly: the result is only
//                                                     {digest} (a sweep's run)
//                 limit   {type, id, case, settings}  one sliding-limit search (blocks until done)
//                 broomstick_point {type, id, case, bitMdM, blockWeightN}
//                                                     sliding with the tools at one bit depth (a
//                                                     settled run, blocks until done)
// Worker → page:  progress {type, id, fraction, stepsDone, totalSteps, elapsedMs}
//                 result   {type, id, result}         result.total_steps, result.elapsed_ms added
//                 error    {type, id, kind, message, fields, td_m?}   (ErrorInfo of errors.js)
// Cancel is not a message: the page terminates the worker and starts a fresh one.

/** @typedef {import('./errors.js').ErrorInfo} ErrorInfo */

export const MSG = Object.freeze({
  RUN: 'run',
  LIMIT: 'limit',
  BROOMSTICK_POINT: 'broomstick_point',
  PROGRESS: 'progress',
  RESULT: 'result',
  ERROR: 'error',
});

/** Test faults a run can be asked for. */
export const FAULTS = Object.freeze({ THROW: 'throw', PANIC: 'panic' });

/**
 * @typedef {{type: 'run', id: number, case: object, fault?: string | null, digestOnly?: boolean}} RunMessage
 * @typedef {{type: 'limit', id: number, case: object, settings: object}} LimitMessage
 * @typedef {{type: 'broomstick_point', id: number, case: object, bitMdM: number, blockWeightN: number}} BroomstickPointMessage
 * @typedef {{type: 'progress', id: number, fraction: number, stepsDone: number, totalSteps: number, elapsedMs: number}} ProgressMessage
 * @typedef {{type: 'result', id: number, result: any}} ResultMessage
 * @typedef {{type: 'error', id: number} & ErrorInfo} ErrorMessage
 * @typedef {RunMessage | LimitMessage | BroomstickPointMessage} Request
 * @typedef {ProgressMessage | ResultMessage | ErrorMessage} Reply
 */

/** @returns {RunMessage} */
export const runMessage = (id, caseObj, fault = null, digestOnly = false) =>
  digestOnly ? { type: MSG.RUN, id, case: caseObj, fault, digestOnly } : { type: MSG.RUN, id, case: caseObj, fault };

/** @returns {LimitMessage} */
export const limitMessage = (id, caseObj, settings) => ({ type: MSG.LIMIT, id, case: caseObj, settings });

/** @returns {BroomstickPointMessage} */
export const broomstickPointMessage = (id, caseObj, bitMdM, blockWeightN) => ({
  type: MSG.BROOMSTICK_POINT,
  id,
  case: caseObj,
  bitMdM,
  blockWeightN,
});

/** @returns {ProgressMessage} */
export const progressMessage = (id, { fraction, stepsDone, totalSteps, elapsedMs }) => ({
  type: MSG.PROGRESS,
  id,
  fraction,
  stepsDone,
  totalSteps,
  elapsedMs,
});

/**
 * The result of a job, with the fields the page reads beside the solver's own: `elapsed_ms`
 * (the time the job took in the worker) and, for a run, `total_steps`. Added here and nowhere else.
 * @param {number} id
 * @param {any} result
 * @param {{elapsedMs: number, totalSteps?: number}} extra
 * @returns {ResultMessage}
 */
export function resultMessage(id, result, { elapsedMs, totalSteps }) {
  if (totalSteps !== undefined) result.total_steps = totalSteps;
  result.elapsed_ms = elapsedMs;
  return { type: MSG.RESULT, id, result };
}

/**
 * @param {number} id
 * @param {ErrorInfo} info
 * @returns {ErrorMessage}
 */
export function errorMessage(id, { kind, message, fields = [], td_m }) {
  /** @type {ErrorMessage} */
  const msg = { type: MSG.ERROR, id, kind, message, fields };
  if (Number.isFinite(td_m)) msg.td_m = td_m;
  return msg;
}
