// The package's public API over the wasm-bindgen glue (./slidelab.js): every export checks that
// the WebAssembly is loaded, turns the plain error objects the solver throws into SlideLabError,
// and frees what it allocates. The one-call studies (runPair, sweep, limit) are here too.
// The browser entry (index.js) and the Node entry (node.js) re-export this module; the glue
// itself is not exported, so its test hook (debugPanic) and its raw init stay private.

import { ensureLoaded, getSearchRunner, instance, loaded, SlideLabError, toSlideLabError, wrapClass, wrapFunction } from './core.js';
import * as glue from './slidelab.js';

export { SlideLabError };

/**
 * Load the WebAssembly: in a browser it fetches `slidelab_bg.wasm` beside this file (or what
 * `input` gives: a URL, a Response, bytes or a WebAssembly.Module); in Node it is already loaded
 * on import and this resolves at once. Calling it again does nothing.
 */
export default async function init(input) {
  if (instance()) return;
  const exports = await glue.default(input === undefined ? undefined : { module_or_path: input });
  loaded(exports);
}

/** Bytes of WebAssembly memory the solver holds now: flat over many runs when each is freed. */
export function memoryBytes() {
  ensureLoaded('memoryBytes');
  return instance().memory.buffer.byteLength;
}

export const Run = wrapClass(glue.Run, 'Run');
export const LiveRun = wrapClass(glue.LiveRun, 'LiveRun');

export const alongStringCsv = wrapFunction('alongStringCsv', glue.alongStringCsv);
export const bucklingLimits = wrapFunction('bucklingLimits', glue.bucklingLimits);
export const combineSlidingLimit = wrapFunction('combineSlidingLimit', glue.combineSlidingLimit);
export const compareGrids = wrapFunction('compareGrids', glue.compareGrids);
export const designCsv = wrapFunction('designCsv', glue.designCsv);
export const evaluateDesign = wrapFunction('evaluateDesign', glue.evaluateDesign);
export const exampleTools = wrapFunction('exampleTools', glue.exampleTools);
export const figures = wrapFunction('figures', glue.figures);
export const limitCsv = wrapFunction('limitCsv', glue.limitCsv);
export const normalizeCase = wrapFunction('normalizeCase', glue.normalizeCase);
export const parseSurveyCsv = wrapFunction('parseSurveyCsv', glue.parseSurveyCsv);
export const planDesign = wrapFunction('planDesign', glue.planDesign);
export const planLimit = wrapFunction('planLimit', glue.planLimit);
export const planSweep = wrapFunction('planSweep', glue.planSweep);
export const presetCase = wrapFunction('presetCase', glue.presetCase);
export const presetList = wrapFunction('presetList', glue.presetList);
export const refinedCase = wrapFunction('refinedCase', glue.refinedCase);
export const searchSlidingLimit = wrapFunction('searchSlidingLimit', glue.searchSlidingLimit);
export const selectDesign = wrapFunction('selectDesign', glue.selectDesign);
export const spaceTimeCsv = wrapFunction('spaceTimeCsv', glue.spaceTimeCsv);
export const studyPoint = wrapFunction('studyPoint', glue.studyPoint);
export const summarise = wrapFunction('summarise', glue.summarise);
export const sweepCsv = wrapFunction('sweepCsv', glue.sweepCsv);
export const timeSeriesCsv = wrapFunction('timeSeriesCsv', glue.timeSeriesCsv);
export const twinCase = wrapFunction('twinCase', glue.twinCase);
export const validateCase = wrapFunction('validateCase', glue.validateCase);
export const wellProfile = wrapFunction('wellProfile', glue.wellProfile);

// Rig data: the broomstick in parts, measured hook loads, friction calibration, the limit's odds.
export const applyCalibration = wrapFunction('applyCalibration', glue.applyCalibration);
export const assembleBroomstick = wrapFunction('assembleBroomstick', glue.assembleBroomstick);
export const broomstickCsv = wrapFunction('broomstickCsv', glue.broomstickCsv);
export const broomstickPoint = wrapFunction('broomstickPoint', glue.broomstickPoint);
export const calibrateFriction = wrapFunction('calibrateFriction', glue.calibrateFriction);
export const calibrationCsv = wrapFunction('calibrationCsv', glue.calibrationCsv);
export const combineOdds = wrapFunction('combineOdds', glue.combineOdds);
export const oddsCsv = wrapFunction('oddsCsv', glue.oddsCsv);
export const parseMeasured = wrapFunction('parseMeasured', glue.parseMeasured);
export const planBroomstick = wrapFunction('planBroomstick', glue.planBroomstick);
export const planOdds = wrapFunction('planOdds', glue.planOdds);

// ---------------------------------------------------------------- one-call studies

/** Time steps per slice of a run between looks at the signal and progress reports. */
const SLICE_STEPS = 20_000;

/** Let the event loop run (timers, I/O, an abort) between slices. */
const yieldToEventLoop = () => new Promise((resolve) => setTimeout(resolve, 0));

function throwIfAborted(signal) {
  if (signal?.aborted) throw signal.reason ?? new DOMException('This operation was aborted', 'AbortError');
}

/**
 * Drive one run to its end in slices, freeing it whatever happens; `take` reads what is kept
 * (the result or the digest) before the run's memory goes. `report(stepsDone)` after each slice.
 */
async function drive(run, take, signal, report) {
  // Read before the run ends: a finished run reports no planned steps.
  const totalSteps = run.totalSteps();
  try {
    for (;;) {
      throwIfAborted(signal);
      const done = run.advance(SLICE_STEPS);
      report(run.stepsDone(), totalSteps, done);
      if (done) return take(run);
      await yieldToEventLoop();
    }
  } finally {
    run.free();
  }
}

/** Progress over several runs, each counting alike (a run's planned steps are only known once
 * it is set up): the mean of their fractions done, which only grows. */
function progressOver(runCount, onProgress) {
  const fractions = new Array(runCount).fill(0);
  return (k) => (stepsDone, totalSteps, finished) => {
    // A run that goes on until it settles takes more than planned: it is done when it is done.
    fractions[k] = finished ? 1 : totalSteps > 0 ? Math.min(stepsDone / totalSteps, 1) : 0;
    if (!onProgress) return;
    const fraction = fractions.reduce((a, b) => a + b, 0) / runCount;
    onProgress({ fraction, runsDone: fractions.filter((f) => f === 1).length, runs: runCount });
  };
}

/**
 * Run a case and its twin without oscillators, and summarise them. The runs go in slices on
 * this thread, yielding to the event loop between slices, so that `signal` and timers are seen;
 * both are freed before this resolves. With `digestOnly`, the results are the runs' digests
 * alone (faster, no series).
 */
export async function runPair(caseValue, { onProgress, signal, digestOnly = false } = {}) {
  ensureLoaded('runPair()');
  throwIfAborted(signal);
  const twin = twinCase(caseValue);
  const progress = progressOver(2, onProgress);
  const make = (c) => (digestOnly ? Run.forDigest(c) : new Run(c));
  const take = (r) => (digestOnly ? r.digestOnly() : r.result());
  try {
    const withTools = await drive(make(caseValue), take, signal, progress(0));
    const withoutTools = await drive(make(twin), take, signal, progress(1));
    const summary = summarise(caseValue, withTools.digest, withoutTools.digest);
    return { withTools, withoutTools, summary };
  } catch (e) {
    throw signal?.aborted && e === signal.reason ? e : toSlideLabError(e);
  }
}

/**
 * Run a sweep study (`{schema_version, case|preset, parameters}`, as `slidelab sweep` reads it):
 * each distinct run once, digests only, then each point's row. Resolves to `{parameters,
 * points}`, the command line's result; `sweepCsv(result.parameters, result.points)` is its table.
 */
export async function sweep(study, { onProgress, signal } = {}) {
  ensureLoaded('sweep()');
  throwIfAborted(signal);
  const plan = planSweep(study);
  const progress = progressOver(plan.runs.length, onProgress);
  try {
    const digests = [];
    for (const [k, c] of plan.runs.entries()) {
      digests.push((await drive(Run.forDigest(c), (r) => r.digestOnly(), signal, progress(k))).digest);
    }
    const points = plan.points.map((p) => studyPoint(p.coordinates, p.label, p.case, digests[p.run], digests[p.twin_run]));
    return { parameters: plan.parameters, points };
  } catch (e) {
    throw signal?.aborted && e === signal.reason ? e : toSlideLabError(e);
  }
}

/** One search on this thread: blocks it for the search's whole length; the signal is only
 * looked at before it starts. */
async function searchHere(c, settings, signal) {
  throwIfAborted(signal);
  await yieldToEventLoop();
  throwIfAborted(signal);
  return searchSlidingLimit(c, settings ?? null);
}

/**
 * The sliding limit with and without the tools (`slidelab limit`): `settings` as the command
 * line's flags (`{min_hook_load_n, tolerance_m, max_md_m, basis, min_bit_speed_fraction,
 * criteria}`, all optional). `onProgress({fraction, searchesDone, searches: 2})` as each of the
 * two searches ends; `signal` stops them (terminating their workers).
 */
export async function limit(caseValue, { settings = null, onProgress, signal, inWorker = true } = {}) {
  ensureLoaded('limit()');
  throwIfAborted(signal);
  const [withCase, withoutCase] = planLimit(caseValue).runs;
  // One search failing, or the caller's abort, stops the other one too.
  const stop = new AbortController();
  const onAbort = () => stop.abort(signal.reason);
  signal?.addEventListener('abort', onAbort, { once: true });
  let searchesDone = 0;
  const search = async (c) => {
    const run = (inWorker && getSearchRunner()) || searchHere;
    const result = await run(c, settings, stop.signal);
    searchesDone += 1;
    onProgress?.({ fraction: searchesDone / 2, searchesDone, searches: 2 });
    return result;
  };
  try {
    onProgress?.({ fraction: 0, searchesDone: 0, searches: 2 });
    const [withTools, withoutTools] = await Promise.all([search(withCase), search(withoutCase)]);
    return combineSlidingLimit(withTools, withoutTools, settings ?? null);
  } catch (e) {
    if (!stop.signal.aborted) stop.abort(e);
    if (signal?.aborted) throw signal.reason;
    throw toSlideLabError(e);
  } finally {
    signal?.removeEventListener('abort', onAbort);
  }
}
