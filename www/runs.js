// The Calculator tab's runs: the case and its twin in two workers, progress, Cancel, the grid check.
import { SolverWorker } from './jobs.js';
import { clearGrid, renderGrid, renderResults, updateGridButton } from './results.js';
import * as solver from './solver.js';
import { problemsText } from './solver.js';
import { formatReadout, toDisplay, withUnit } from './units.js';

const $ = (id) => document.getElementById(id);

/** The two workers of a run: the case in one, its twin in the other. */
const workers = [new SolverWorker(), new SolverWorker()];

/**
 * The page (main.js): its state, editor and studies, its messages, and the test fault a run
 * may take once.
 * @type {{state: any, editor: () => any, studies: () => any, runBlockReason: () => string,
 *   takeFault: () => string | null, showMessage: (text: string, kind?: string) => void,
 *   clearMessage: (kind?: string) => void, setStatus: (text: string) => void}}
 */
let page;
let state;

/** Hand over the page, and start the workers now so that they load their wasm while the page loads its own. */
export function initRuns(pageApi) {
  page = pageApi;
  state = pageApi.state;
  for (const w of workers) w.ensure();
}

function formatSeconds(s) {
  if (!Number.isFinite(s)) return '';
  if (s < 1) return '<1 s';
  if (s < 90) return `${Math.round(s)} s`;
  return `${Math.round(s / 60)} min`;
}

function setRunning(running) {
  $('cancel').disabled = !running;
  $('progress').hidden = !running;
  document.body.classList.toggle('running', running);
  updateGridButton();
}

/** Start a job of the two solver workers (`kind`: 'run' or 'grid'); a job already going is stopped. */
function beginJob(kind) {
  if (state.run) state.run.controller.abort();
  const runState = { controller: new AbortController(), kind };
  state.run = runState;
  setRunning(true);
  page.clearMessage('run');
  $('progress-bar').value = 0;
  $('progress-text').textContent = '0 %';
  return runState;
}

function endJob(runState) {
  if (state.run === runState) {
    state.run = null;
    setRunning(false);
  }
}

/**
 * Run a case and its twin without oscillators in the two workers, with progress (`label` goes in
 * front of it). Resolves with {withRun, withoutRun, twinReused, summary}; rejects as
 * SolverWorker.run does.
 */
async function runPair(caseObj, runState, { fault = null, label = '' } = {}) {
  // The twin has every tool's force zero, so a run that changes only the tools' forces (the
  // amplitudes, a spec's pressure drop) has the same twin, to the bit: it takes the last one
  // (`state.lastTwin`, by its case's JSON) instead of running it again, and the case alone
  // then has a core to itself.
  const twin = solver.twinCase(caseObj);
  const twinKey = JSON.stringify(twin);
  const known = state.lastTwin?.key === twinKey ? state.lastTwin.result : null;
  const fractions = [0, known ? 1 : 0];
  const t0 = performance.now();
  const onProgress = (k) => (p) => {
    if (state.run !== runState) return;
    fractions[k] = p.fraction;
    const f = (fractions[0] + fractions[1]) / 2;
    const elapsed = (performance.now() - t0) / 1000;
    const left = f > 0.02 ? (elapsed * (1 - f)) / f : NaN;
    $('progress-bar').value = f;
    $('progress-text').textContent = `${label}${Math.floor(f * 100)} %${Number.isFinite(left) ? ` · ${formatSeconds(left)} left` : ''}`;
  };
  const { signal } = runState.controller;
  const [withRun, withoutRun] = await Promise.all([
    workers[0].run(caseObj, { signal, onProgress: onProgress(0), fault }),
    known ?? workers[1].run(twin, { signal, onProgress: onProgress(1) }),
  ]);
  state.lastTwin = { key: twinKey, result: withoutRun };
  return {
    withRun,
    withoutRun,
    twinReused: !!known,
    summary: solver.summarise(caseObj, withRun.digest, withoutRun.digest),
  };
}

/** "friction reduction 95.0 %", or the ratchet in words where net friction pushes the string down. */
function reductionWords(s) {
  return s.ratchet
    ? 'net friction pushes the string down (ratchet): not a reduction'
    : `friction reduction ${(s.friction_reduction * 100).toFixed(1)} %`;
}

// Marks of a run's progress (performance.getEntriesByName; the page benchmark reads them):
// the run started, both results are in, what is in view is on screen, everything is drawn.
const MARKS = ['slidelab:run', 'slidelab:results', 'slidelab:shown', 'slidelab:drawn'];

/** Runs started so far: a run's late drawing must not mark a newer run done. */
let runsStarted = 0;

export async function runCase() {
  if (page.runBlockReason()) return;
  for (const m of MARKS) performance.clearMarks(m);
  performance.mark('slidelab:run');
  const runNumber = ++runsStarted;
  const runState = beginJob('run');
  const caseObj = structuredClone(state.case);
  const editVersion = state.editVersion;
  const fault = page.takeFault();
  const t0 = performance.now();
  document.body.dataset.runState = 'running';
  page.setStatus('Running the case and its twin without oscillators…');
  try {
    const { withRun, withoutRun, twinReused, summary } = await runPair(caseObj, runState, { fault });
    let profile = null;
    try {
      profile = solver.wellProfile(caseObj, Math.max(5, caseObj.well.td_md_m / 400));
    } catch (e) {
      console.warn('no well profile', e);
    }
    const results = { case: caseObj, editVersion, withRun, withoutRun, twinReused, summary, profile, runMs: performance.now() - t0 };
    performance.mark('slidelab:results');
    state.results = results;
    clearGrid();
    state.probe = Math.min(state.probe, Math.max(0, withRun.probes.length - 1));
    state.snapshot = Math.min(state.snapshot, Math.max(0, withRun.snapshots.length - 1));
    // The summary and what is in view now, the rest in the tasks after the next frame.
    const drawn = renderResults({ staged: true });
    page.studies()?.drawBuckling();
    const ms = performance.now() - t0;
    const reused = twinReused ? ' · the twin without oscillators is the last run’s (the tools’ forces do not change it)' : '';
    page.setStatus(`Done in ${(ms / 1000).toFixed(2)} s · ${reductionWords(summary)}${reused}`);
    endJob(runState);
    await drawn;
    // Done once every chart and view is drawn (the browser tests read them then).
    if (runNumber === runsStarted && state.results === results) document.body.dataset.runState = 'done';
  } catch (err) {
    runState.controller.abort();
    if (err.name === 'AbortError') {
      if (state.run === runState) {
        page.setStatus('Run cancelled.');
        document.body.dataset.runState = 'cancelled';
      }
    } else {
      console.error('SlideLab run failed:', err.message);
      // The solver's messages start in lower case, to follow a colon; this one stands alone.
      page.showMessage(err.message.charAt(0).toUpperCase() + err.message.slice(1));
      if (err.fields?.length) page.editor().showErrors(err.fields);
      page.setStatus('The run failed; the page is still usable.');
      document.body.dataset.runState = 'failed';
    }
  } finally {
    endJob(runState);
  }
}

/**
 * The grid check: the case of the results shown and its twin again on the refined grid (Δs and
 * Δt halved), in the same workers with the same progress and Cancel, then every summary number
 * of both grids side by side (compareGrids).
 */
export async function checkGrid() {
  const base = state.results;
  if (!base || state.run) return;
  const sys = state.system;
  const steps = `Δs ${formatReadout(toDisplay('depth', sys, base.summary.ds_m), 4)} → ${withUnit('depth', sys, base.summary.ds_m / 2, 4)}`;
  // The refined case can be past the solver's limits (the size of a run) where the case is not.
  let refined;
  let problems;
  try {
    refined = solver.refinedCase(base.case);
    problems = solver.validateCase(refined);
  } catch (e) {
    problems = e;
  }
  if (!Array.isArray(problems) || problems.length) {
    state.grid = null;
    renderGrid(`The grid check cannot run the refined grid (${steps}, Δt halved): ${problemsText(problems)}.`);
    page.setStatus('The grid check did not run; the results shown are unchanged.');
    document.body.dataset.gridState = 'refused';
    return;
  }
  const runState = beginJob('grid');
  state.grid = null;
  document.body.dataset.gridState = 'running';
  renderGrid(`Running the case and its twin with ${steps} and Δt halved…`);
  page.setStatus(`Checking the grid: the case and its twin again with ${steps} and Δt halved…`);
  const t0 = performance.now();
  try {
    const pair = await runPair(refined, runState, { label: 'Grid check: ' });
    const check = solver.compareGrids(base.summary, pair.summary);
    const ms = performance.now() - t0;
    state.grid = { results: base, check, refinedSummary: pair.summary, ms };
    renderGrid();
    const moved = check.flagged.length;
    page.setStatus(
      `Grid check done in ${(ms / 1000).toFixed(2)} s · ${moved ? `${moved} figure${moved > 1 ? 's' : ''} moved more than 2 %` : 'converged within 2 %'}`,
    );
    document.body.dataset.gridState = 'done';
  } catch (err) {
    runState.controller.abort();
    if (err.name === 'AbortError') {
      renderGrid('The grid check was cancelled.');
      if (state.run === runState) page.setStatus('Grid check cancelled.');
      document.body.dataset.gridState = 'cancelled';
    } else {
      const why = err?.message ?? String(err);
      console.error('SlideLab grid check failed:', why);
      page.showMessage(`The grid check failed on the refined grid: ${why}`);
      renderGrid('The grid check failed: see the message above.');
      page.setStatus('The grid check failed; the results shown are unchanged.');
      document.body.dataset.gridState = 'failed';
    }
  } finally {
    endJob(runState);
  }
}

export function cancelRun() {
  if (!state.run) return;
  const { kind } = state.run;
  state.run.controller.abort();
  state.run = null;
  setRunning(false);
  if (kind === 'grid') {
    page.setStatus('Grid check cancelled.');
    document.body.dataset.gridState = 'cancelled';
  } else {
    page.setStatus('Run cancelled.');
    document.body.dataset.runState = 'cancelled';
  }
}
