// SlideLab page. The wasm package is loaded here too (presets, validation, summaries and the
// plotters charts, which must be drawn on the main thread); the case and its no-oscillator twin
// run in two solver workers.
//
// State: `state.case` is the case being edited (SI, as the Rust schema has it). A run works on a
// copy taken when Run is pressed, so an edit during a run is never lost; the results say which
// case they belong to.
import init, * as sl from './pkg/slidelab.js';
import { SolverWorker, twinWithoutOscillators } from './jobs.js';
import { CHART_ORDER, CHART_SPECS, available, drawChart, chartSvg, readout } from './charts.js';
import { Editor } from './editor.js';
import { encodeFragment, decodeFragment, patch, throttle, fingerprint, LinkError } from './share.js';
import { embedSnippet, fullPageUrl } from './embed.js';
import { timeSeriesCsv, alongStringCsv, download, fileStem } from './exporter.js';
import { withUnit, formatReadout, toDisplay, unitLabel } from './units.js';
import { renderMarkdown } from './markdown.js';
import { Studies, CRITERIA, ALL_CRITERIA } from './studies.js';
import { el } from './dom.js';
import './offline.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const EMBED = params.get('embed') === '1';
const EMBED_CHARTS = (params.get('charts') || 'hook,friction').split(',').map((s) => s.trim()).filter((id) => CHART_SPECS[id]);
// Test hooks: ?fault=throw makes the solver worker throw part-way through the first run;
// ?fault=panic makes the wasm inside it panic (a real trap, through the debugPanic export);
// ?fault=validate makes the page's own wasm panic in the first check after an edit.
let pendingFault = params.get('fault');
let validateFault = pendingFault === 'validate';
if (validateFault) pendingFault = null;

const CHART_TITLES = {
  hook: 'Hook load',
  friction: 'Average friction coefficient along MD',
  displacement: 'Displacement at the probe',
  velocity: 'Velocity at the probe',
  probefriction: 'Friction coefficient at the probe',
  axial: 'Axial force along MD',
  contact: 'Contact force along MD',
  section: 'Vertical section',
};

// Storage can be refused (a third-party iframe, privacy settings): the page works without it.
const storage = {
  get(key) {
    try {
      return window.localStorage.getItem(key);
    } catch {
      return null;
    }
  },
  set(key, value) {
    try {
      window.localStorage.setItem(key, value);
    } catch {
      // not remembered; nothing else depends on it
    }
  },
};

const state = {
  presetId: 'paper',
  presetCase: null,
  case: null,
  system: storage.get('slidelab.units') === 'oilfield' ? 'oilfield' : 'si',
  errors: [],
  results: null,
  // The last grid check of `results` ({results, check, refinedSummary, ms}), or null.
  grid: null,
  run: null,
  editVersion: 0,
  hover: {},
  probe: 0,
  snapshot: 0,
  embedCharts: new Set(['hook', 'friction']),
};
const workers = [new SolverWorker(), new SolverWorker()];
let editor;
let studies;

// ------------------------------------------------------------------ small helpers

// One message box; `kind` says what put the text there ('run' or 'link' / 'file'), so that a
// new run clears its own old error but not the note about a link that could not be opened.
let messageKind = '';
function showMessage(text, kind = 'run') {
  const box = $('message');
  box.textContent = text || '';
  box.hidden = !text;
  messageKind = text ? kind : '';
}
function clearMessage(kind) {
  if (!kind || messageKind === kind) showMessage('');
}

function setStatus(text) {
  $('status').textContent = text;
}

function formatSeconds(s) {
  if (!Number.isFinite(s)) return '';
  if (s < 1) return '<1 s';
  if (s < 90) return `${Math.round(s)} s`;
  return `${Math.round(s / 60)} min`;
}

const debounce = (fn, ms) => {
  let t;
  return (...a) => {
    clearTimeout(t);
    t = setTimeout(() => fn(...a), ms);
  };
};

/** "field: message; …" from a thrown [{field, message}] list (or anything else thrown). */
function describeProblems(problems) {
  if (!Array.isArray(problems)) return String(problems?.message || problems);
  return problems.map((p) => (p.field ? `${p.field}: ${p.message}` : p.message)).join('; ');
}

// ------------------------------------------------------------------ validation and the Run button

// The input edited last: a check that fails outright is reported on it.
let lastEditPath = '';

function validateNow() {
  try {
    if (validateFault && lastEditPath) {
      validateFault = false;
      sl.debugPanic();
    }
    state.errors = sl.validateCase(state.case) || [];
  } catch (e) {
    // validateCase returns the case's problems as a list; a throw is the solver itself failing
    // (a wasm trap says only "unreachable", which tells a user nothing). Say it in words, on
    // the input edited last, so that Run stays off and says which value to change.
    console.error('SlideLab validation failed:', e);
    state.errors = [{ field: lastEditPath, message: 'SlideLab could not check this value (the solver stopped with an internal error): try another value' }];
  }
  editor?.showErrors(state.errors);
  updateRunButton();
  studies?.updateButtons();
}
const validateSoon = debounce(validateNow, 120);

function runBlockReason() {
  const local = editor?.hasLocalErrors() ? editor.localErrors.size : 0;
  const n = state.errors.length + local;
  if (!n) return '';
  const first = state.errors[0] || { field: [...editor.localErrors.keys()][0], message: [...editor.localErrors.values()][0] };
  return `Run is off: ${n} input${n > 1 ? 's need' : ' needs'} fixing (first: ${first.field ? `${first.field}: ` : ''}${first.message}).`;
}

function updateRunButton() {
  const reason = runBlockReason();
  $('run').disabled = !!reason;
  $('run-reason').textContent = reason;
}

// ------------------------------------------------------------------ edits, URL

function onEdit(structural, path) {
  if (path) lastEditPath = path;
  state.editVersion++;
  if (structural) editor.render();
  validateSoon();
  writeUrlSoon();
  if (state.results) $('stale').hidden = state.results.editVersion === state.editVersion;
}

let urlSeq = 0;
let lastWrittenHash = '';
const writeUrlSoon = throttle(async () => {
  if (EMBED) return;
  const seq = ++urlSeq;
  try {
    const frag = await encodeFragment(state.presetId, state.presetCase, state.case);
    if (seq !== urlSeq) return;
    lastWrittenHash = frag;
    history.replaceState(null, '', `${location.pathname}${location.search}${frag}`);
    updateEmbedCode();
  } catch (e) {
    console.warn('could not update the link', e);
  }
}, 400);

async function caseFromHash(hash) {
  const decoded = await decodeFragment(hash);
  if (!decoded) return null;
  let preset;
  try {
    preset = sl.presetCase(decoded.presetId);
  } catch {
    throw new LinkError(`the link names a preset "${decoded.presetId}" that this SlideLab does not have`);
  }
  let caseObj;
  try {
    caseObj = sl.normalizeCase(patch(preset, decoded.delta));
  } catch (problems) {
    throw new LinkError(`the case in it cannot be read (${describeProblems(problems)})`);
  }
  const presetChanged = !!decoded.presetFingerprint && decoded.presetFingerprint !== fingerprint(preset);
  return { presetId: decoded.presetId, presetCase: preset, case: caseObj, presetChanged };
}

function loadCase(presetId, presetCase, caseObj) {
  state.presetId = presetId;
  state.presetCase = presetCase;
  state.case = caseObj;
  state.editVersion++;
  $('preset').value = presetId;
  editor.render();
  validateNow();
}

function loadPreset(id) {
  const c = sl.presetCase(id);
  loadCase(id, c, structuredClone(c));
}

// ------------------------------------------------------------------ runs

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
  clearMessage('run');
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
 * front of it). Resolves with {withRun, withoutRun, summary}; rejects as SolverWorker.run does.
 */
async function runPair(caseObj, runState, { fault = null, label = '' } = {}) {
  const fractions = [0, 0];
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
    workers[1].run(twinWithoutOscillators(caseObj), { signal, onProgress: onProgress(1) }),
  ]);
  return { withRun, withoutRun, summary: sl.summarise(caseObj, withRun.digest, withoutRun.digest) };
}

/** "friction reduction 95.0 %", or the ratchet in words where net friction pushes the string down. */
function reductionWords(s) {
  return s.ratchet
    ? 'net friction pushes the string down (ratchet): not a reduction'
    : `friction reduction ${(s.friction_reduction * 100).toFixed(1)} %`;
}

async function runCase() {
  if (runBlockReason()) return;
  const runState = beginJob('run');
  const caseObj = structuredClone(state.case);
  const editVersion = state.editVersion;
  const fault = pendingFault;
  pendingFault = null;
  const t0 = performance.now();
  document.body.dataset.runState = 'running';
  setStatus('Running the case and its twin without oscillators…');
  try {
    const { withRun, withoutRun, summary } = await runPair(caseObj, runState, { fault });
    let profile = null;
    try {
      profile = sl.wellProfile(caseObj, Math.max(5, caseObj.well.td_md_m / 400));
    } catch (e) {
      console.warn('no well profile', e);
    }
    state.results = { case: caseObj, editVersion, withRun, withoutRun, summary, profile, runMs: performance.now() - t0 };
    state.grid = null;
    gridMessage = '';
    delete document.body.dataset.gridState;
    state.probe = Math.min(state.probe, Math.max(0, withRun.probes.length - 1));
    state.snapshot = Math.min(state.snapshot, Math.max(0, withRun.snapshots.length - 1));
    renderResults();
    studies?.drawBuckling();
    const ms = performance.now() - t0;
    setStatus(`Done in ${(ms / 1000).toFixed(2)} s · ${reductionWords(summary)}`);
    document.body.dataset.runState = 'done';
  } catch (err) {
    runState.controller.abort();
    if (err.name === 'AbortError') {
      if (state.run === runState) {
        setStatus('Run cancelled.');
        document.body.dataset.runState = 'cancelled';
      }
    } else {
      console.error('SlideLab run failed:', err.message);
      showMessage(err.message);
      if (err.fields?.length) editor.showErrors(err.fields);
      setStatus('The run failed; the page is still usable.');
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
async function checkGrid() {
  const base = state.results;
  if (!base || state.run) return;
  const sys = state.system;
  const steps = `Δs ${formatReadout(toDisplay('depth', sys, base.summary.ds_m), 4)} → ${withUnit('depth', sys, base.summary.ds_m / 2, 4)}`;
  // The refined case can be past the solver's limits (the size of a run) where the case is not.
  let refined;
  let problems;
  try {
    refined = sl.refinedCase(base.case);
    problems = sl.validateCase(refined) || [];
  } catch (e) {
    problems = e;
  }
  if (!Array.isArray(problems) || problems.length) {
    state.grid = null;
    renderGrid(`The grid check cannot run the refined grid (${steps}, Δt halved): ${describeProblems(problems)}.`);
    setStatus('The grid check did not run; the results shown are unchanged.');
    document.body.dataset.gridState = 'refused';
    return;
  }
  const runState = beginJob('grid');
  state.grid = null;
  document.body.dataset.gridState = 'running';
  renderGrid(`Running the case and its twin with ${steps} and Δt halved…`);
  setStatus(`Checking the grid: the case and its twin again with ${steps} and Δt halved…`);
  const t0 = performance.now();
  try {
    const pair = await runPair(refined, runState, { label: 'Grid check: ' });
    const check = sl.compareGrids(base.summary, pair.summary);
    const ms = performance.now() - t0;
    state.grid = { results: base, check, refinedSummary: pair.summary, ms };
    renderGrid();
    const moved = check.flagged.length;
    setStatus(`Grid check done in ${(ms / 1000).toFixed(2)} s · ${moved ? `${moved} figure${moved > 1 ? 's' : ''} moved more than 2 %` : 'converged within 2 %'}`);
    document.body.dataset.gridState = 'done';
  } catch (err) {
    runState.controller.abort();
    if (err.name === 'AbortError') {
      renderGrid('The grid check was cancelled.');
      if (state.run === runState) setStatus('Grid check cancelled.');
      document.body.dataset.gridState = 'cancelled';
    } else {
      const why = err?.message ?? String(err);
      console.error('SlideLab grid check failed:', why);
      showMessage(`The grid check failed on the refined grid: ${why}`);
      renderGrid('The grid check failed: see the message above.');
      setStatus('The grid check failed; the results shown are unchanged.');
      document.body.dataset.gridState = 'failed';
    }
  } finally {
    endJob(runState);
  }
}

function cancelRun() {
  if (!state.run) return;
  const { kind } = state.run;
  state.run.controller.abort();
  state.run = null;
  setRunning(false);
  if (kind === 'grid') {
    setStatus('Grid check cancelled.');
    document.body.dataset.gridState = 'cancelled';
  } else {
    setStatus('Run cancelled.');
    document.body.dataset.runState = 'cancelled';
  }
}

// ------------------------------------------------------------------ results

function chartContext() {
  const r = state.results;
  return { ...r, system: state.system, probe: state.probe, snapshot: state.snapshot, case: r.case };
}

function buildChartFrames() {
  const box = $('charts');
  const ids = EMBED ? EMBED_CHARTS : CHART_ORDER;
  for (const id of ids) {
    const fig = document.createElement('figure');
    fig.className = 'chart';
    fig.dataset.chart = id;
    const canvas = document.createElement('canvas');
    canvas.id = `chart-${id}`;
    canvas.width = 640;
    canvas.height = 360;
    canvas.setAttribute('role', 'img');
    canvas.setAttribute('aria-label', CHART_TITLES[id]);
    const cap = document.createElement('figcaption');
    const read = document.createElement('span');
    read.className = 'readout';
    read.id = `readout-${id}`;
    read.setAttribute('aria-live', 'off');
    cap.append(read);
    if (!EMBED) {
      const tools = document.createElement('span');
      tools.className = 'chart-tools';
      for (const [fmt, label] of [['png', 'PNG'], ['svg', 'SVG']]) {
        const b = document.createElement('button');
        b.type = 'button';
        b.className = 'mini';
        b.textContent = label;
        b.dataset.export = fmt;
        b.dataset.chartId = id;
        b.setAttribute('aria-label', `Download the ${CHART_TITLES[id].toLowerCase()} chart as ${label}`);
        tools.append(b);
      }
      cap.append(tools);
    }
    fig.append(canvas, cap);
    box.append(fig);
    canvas.addEventListener('mousemove', (ev) => {
      const h = state.hover[id];
      if (!h) return;
      const px = (ev.offsetX * canvas.width) / canvas.clientWidth;
      const py = (ev.offsetY * canvas.height) / canvas.clientHeight;
      read.textContent = readout(h, px, py);
    });
    canvas.addEventListener('mouseleave', () => {
      read.textContent = '';
    });
  }
  box.addEventListener('click', (ev) => {
    const b = ev.target.closest('button[data-export]');
    if (b) exportChart(b.dataset.chartId, b.dataset.export);
  });
}

function drawCharts() {
  if (!state.results) return;
  const ctx = chartContext();
  for (const fig of $('charts').querySelectorAll('figure.chart')) {
    const id = fig.dataset.chart;
    state.hover[id]?.view.free();
    delete state.hover[id];
    const ok = available(id, ctx);
    fig.hidden = !ok;
    if (!ok) continue;
    try {
      state.hover[id] = drawChart(id, fig.querySelector('canvas'), ctx);
      fig.dataset.drawn = 'true';
    } catch (e) {
      console.error(`chart ${id} failed:`, e);
    }
  }
}

/** When a run settled: "settled by 30 s", "settled at 42 s", "not settled by 30 s: …". */
function settledWords(settled, at, duration) {
  if (!settled) return `not settled by ${formatReadout(duration, 4)} s: its means may still be drifting`;
  return Number.isFinite(at) ? `settled at ${formatReadout(at, 4)} s` : `settled by ${formatReadout(duration, 4)} s`;
}

// The bit's share of the hook's pace that the sliding-to-bottom criterion asks for
// (min_bit_speed_fraction of LimitSettings::default in src/study/limit.rs, which the summary's
// margins use).
const BIT_PACE_NEEDED = 0.9;

/** A criterion's margin at this TD in words, and whether it fails. */
function marginWords(name, m, settled, sys) {
  if (!m || !Number.isFinite(m.margin)) return { text: 'does not apply here', fails: false };
  const at = m.md_m > 0 ? ` at ${withUnit('depth', sys, m.md_m, 5)} MD` : '';
  const fails = m.margin < 0;
  switch (name) {
    case 'hook_load':
      return { text: `${withUnit('force', sys, Math.abs(m.margin))} ${fails ? 'below' : 'above'} the minimum (${withUnit('force', sys, 0)})`, fails };
    case 'sliding_to_bottom': {
      const pace = `the bit keeps ${formatReadout((m.margin + BIT_PACE_NEEDED) * 100, 3)} % of the hook's pace (needs ${formatReadout(BIT_PACE_NEEDED * 100, 3)} %)`;
      // Judged on settled runs only: while the string still relaxes the bit may lag or lead.
      if (!settled) return { text: `${pace}; not judged, the run has not settled`, fails: false, judged: false };
      return { text: pace, fails };
    }
    default:
      return { text: `compression ${withUnit('force', sys, Math.abs(m.margin))} ${fails ? 'past' : 'below'} the helical buckling load${at}`, fails };
  }
}

/** The "Margins at this TD" block: every criterion with and without the tools. */
function renderMargins(s, sys) {
  const box = $('margins');
  if (!s.margins || !s.margins_no_osc) {
    box.hidden = true;
    box.replaceChildren();
    return;
  }
  const body = el('tbody');
  for (const name of ALL_CRITERIA) {
    const cells = [[s.margins, s.settled], [s.margins_no_osc, s.settled_no_osc]].map(([m, settled]) => {
      const w = marginWords(name, m[name], settled, sys);
      return el('td', { text: w.text, 'data-fails': String(w.fails), 'data-judged': w.judged === false ? 'false' : null });
    });
    const label = `${CRITERIA[name]?.short ?? name}${name === 'vertical_buckling' ? ' (advice)' : ''}`;
    body.append(el('tr', { 'data-criterion': name }, el('th', { scope: 'row', text: label, title: `Fails when: ${CRITERIA[name]?.label ?? name} no longer holds.` }), ...cells));
  }
  const head = el('thead', {}, el('tr', {}, el('th', { scope: 'col', text: 'Criterion' }), el('th', { scope: 'col', text: 'With oscillators' }), el('th', { scope: 'col', text: 'Without' })));
  box.replaceChildren(
    el('h3', { id: 'margins-title', text: 'Margins at this TD', title: 'How far each sliding-limit criterion is from failing at this TD, on the window means (the Sliding limit study searches the depth where one fails).' }),
    el('div', { class: 'table-scroll' }, el('table', { class: 'margin-table', 'aria-labelledby': 'margins-title' }, head, body)),
  );
  box.hidden = false;
}

function renderSummary() {
  const r = state.results;
  const s = r.summary;
  const sys = state.system;
  const extremes = 'grow with a finer grid';
  const reduction = `${formatReadout(s.friction_reduction * 100, 3)} %`;
  // [label, value, tooltip, secondary text, class]
  const rows = [
    s.ratchet
      ? ['Friction reduction', 'net friction pushes the string down (ratchet): not a reduction', 'Net friction acts down the hole: the tools ratchet the string along, so 1 − friction with / friction without is not a reduction.', `1 − friction with / without = ${reduction}; avg. friction coefficient ${formatReadout(s.string_avg_friction_coefficient, 3)}`, 'ratchet']
      : ['Friction reduction', reduction, 'How much the oscillators cut the string friction: 1 − friction with / friction without.'],
    ['Mean hook load with oscillators', withUnit('force', sys, s.mean_hook_load_n), 'Time-average over the analysis window.'],
    ['Mean hook load without', withUnit('force', sys, s.mean_hook_load_no_osc_n), 'The same case with every amplitude set to zero.'],
    ['Hook-load swing (mean cycle)', withUnit('force', sys, s.hook_load_cycle_swing_n), "Peak-to-peak of the mean cycle of the hook load at the tools' frequency, with oscillators: it converges with the grid. The window extremes (largest minus smallest hook load) catch sharper shocks on a finer grid.", `window extremes: ${withUnit('force', sys, s.hook_load_swing_n)}, ${extremes}`],
    ['Peak alternating force (mean cycle)', `${withUnit('force', sys, s.peak_cycle_force_n)} (${withUnit('stress', sys, s.peak_cycle_stress_pa)}) at ${withUnit('depth', sys, s.peak_cycle_md_m, 5)} MD`, "The largest amplitude of the mean cycle of the axial force at the tools' frequency, its stress and where it is: it converges with the grid, and the fatigue check uses it.", `window extremes: ${withUnit('force', sys, s.peak_alternating_force_n)} at ${withUnit('depth', sys, s.peak_alternating_md_m, 5)} MD, ${extremes}`],
    ['String avg. friction coefficient', `${formatReadout(s.string_avg_friction_coefficient, 3)} with · ${formatReadout(s.string_avg_friction_coefficient_no_osc, 3)} without`, '∫F̄f ds / ∫N̄ ds over the window.'],
    ['WOB', withUnit('force', sys, s.wob_n), 'Weight on bit held at the bit.'],
    ['Bit advance', `${withUnit('displacement', sys, s.bit_advance_m)} with · ${withUnit('displacement', sys, s.bit_advance_no_osc_m)} without`, 'How far the bit moved over the run.'],
    ['Settled', [['with', s.settled, s.settled_at_s, s.duration_s], ['without', s.settled_no_osc, s.settled_at_no_osc_s, s.duration_no_osc_s]], "Whether each run's analysis window settled: its two halves agree within 2 % and the bit keeps the hook's pace.", '', 'wide'],
    ['Run', `${s.n_nodes} nodes × ${s.n_steps.toLocaleString('en-US')} steps, Δs ${withUnit('depth', sys, s.ds_m, 4)}, Δt ${formatReadout(s.dt_s, 3)} s, ${(r.runMs / 1000).toFixed(2)} s`, 'Size of the computation and the time it took here.', '', 'wide'],
  ];
  const dl = $('summary');
  dl.replaceChildren();
  for (const [k, v, tip, sub, cls] of rows) {
    const dt = el('dt', { text: k, title: tip });
    const dd = el('dd');
    if (Array.isArray(v)) {
      // Settled: one part per run, an unsettled one in the warning colour.
      v.forEach(([who, settled, at, duration], i) => {
        if (i) dd.append(' · ');
        dd.append(el('span', { class: settled ? 'settled' : 'unsettled', 'data-run': who, text: `${who}: ${settledWords(settled, at, duration)}` }));
      });
    } else {
      dd.append(v);
    }
    if (sub) dd.append(el('span', { class: 'sub', text: sub }));
    dl.append(el('div', { 'data-key': k, class: cls || null }, dt, dd));
  }
  renderMargins(s, sys);
  const ul = $('warnings');
  ul.replaceChildren(...(s.warnings || []).map((w) => el('li', { text: w })));
  $('stale').hidden = r.editVersion === state.editVersion;
}

// ------------------------------------------------------------------ grid check table

// Readable names of the summary's numbers, where the page has one; others show their field name.
const GRID_LABELS = {
  friction_reduction: 'Friction reduction',
  mean_hook_load_n: 'Mean hook load with oscillators',
  mean_hook_load_no_osc_n: 'Mean hook load without',
  hook_load_cycle_swing_n: 'Hook-load swing (mean cycle)',
  peak_cycle_force_n: 'Peak alternating force (mean cycle)',
  peak_cycle_md_m: 'Peak alternating force (mean cycle): MD',
  peak_cycle_stress_pa: 'Peak alternating axial stress (mean cycle)',
  string_friction_n: 'String friction with oscillators',
  string_friction_no_osc_n: 'String friction without',
  string_avg_friction_coefficient: 'String avg. friction coefficient with oscillators',
  string_avg_friction_coefficient_no_osc: 'String avg. friction coefficient without',
  wob_n: 'WOB',
  bit_advance_m: 'Bit advance with oscillators',
  bit_advance_no_osc_m: 'Bit advance without',
  hook_load_swing_n: 'Hook-load swing (window extremes)',
  peak_alternating_force_n: 'Peak alternating force (window extremes)',
  peak_alternating_md_m: 'Peak alternating force (window extremes): MD',
};
// The table's order: the summary's figures first, the margins, then what has no label; the
// window extremes last.
const GRID_ORDER = [
  'friction_reduction', 'mean_hook_load_n', 'mean_hook_load_no_osc_n', 'hook_load_cycle_swing_n',
  'peak_cycle_force_n', 'peak_cycle_md_m', 'peak_cycle_stress_pa', 'string_friction_n', 'string_friction_no_osc_n',
  'string_avg_friction_coefficient', 'string_avg_friction_coefficient_no_osc', 'wob_n', 'bit_advance_m', 'bit_advance_no_osc_m',
  ...['margins', 'margins_no_osc'].flatMap((m) => ALL_CRITERIA.flatMap((c) => [`${m}.${c}.margin`, `${m}.${c}.md_m`])),
];

/** The readable name of a grid-check row ("Margin without oscillators: Lock-up"). */
function gridLabel(name) {
  if (GRID_LABELS[name]) return GRID_LABELS[name];
  const m = /^(margins|margins_no_osc)\.(\w+)\.(margin|md_m)$/.exec(name);
  if (m && CRITERIA[m[2]]) {
    const who = m[1] === 'margins' ? 'with oscillators' : 'without oscillators';
    const what = m[3] === 'md_m' ? ': MD' : m[2] === 'sliding_to_bottom' ? ' (bit/hook pace − 0.9)' : '';
    return `Margin ${who}: ${CRITERIA[m[2]].short}${what}`;
  }
  return name;
}

/** The quantity kind of a summary number, from its field name (null: shown as it is). */
function gridKind(name) {
  if (/^bit_advance/.test(name)) return 'displacement';
  if (/\.(hook_load|lockup|vertical_buckling)\.margin$/.test(name)) return 'force';
  if (name.endsWith('_n')) return 'force';
  if (name.endsWith('_m')) return 'depth';
  if (name.endsWith('_pa')) return 'stress';
  return null;
}

function gridValue(name, x, sys) {
  const kind = gridKind(name);
  if (kind) return withUnit(kind, sys, x, kind === 'depth' ? 5 : 4);
  if (name.endsWith('_j')) return `${formatReadout(x, 4)} J`;
  return formatReadout(x, 4);
}

// compareGrids flags a figure that moved more than this (FLAG_FRACTION of src/study/grid_check.rs).
const FLAG_PERCENT = 2;

/** "+0.680 %", "−12.0 %", "<0.01 %": signed (refined against this grid), three digits. */
function changeText(r) {
  const pct = r.relative_change * 100;
  if (!Number.isFinite(pct)) return '–';
  if (pct === 0) return '0 %';
  const sign = r.refined < r.value ? '−' : '+';
  if (pct < 0.01) return '<0.01 %';
  // Enough digits that a flagged change does not read as exactly 2 %.
  let digits = 3;
  while (r.flagged && digits < 8 && Number(pct.toPrecision(digits)) <= FLAG_PERCENT) digits++;
  return `${sign}${pct.toPrecision(digits)} %`;
}

/** The hook and the bit-follow criterion bind at MD 0 on every grid: those rows say nothing. */
const gridRowShown = (name) => !/\.(hook_load|sliding_to_bottom)\.md_m$/.test(name);

function updateGridButton() {
  const b = $('grid-check');
  if (b) b.disabled = !state.results || !!state.run;
}

// What the grid check says while there is no check to show (running, cancelled, refused).
let gridMessage = '';

/** The grid check's sentence and table; `message` replaces the words shown without a check. */
function renderGrid(message) {
  if (message !== undefined) gridMessage = message;
  updateGridButton();
  const words = $('grid-words');
  const details = $('grid-details');
  const table = $('grid-table');
  const g = state.grid;
  delete words.dataset.converged;
  if (!g) {
    words.textContent = gridMessage;
    details.hidden = true;
    table.replaceChildren();
    return;
  }
  const sys = state.system;
  const c = g.check;
  const rank = (name) => {
    const i = GRID_ORDER.indexOf(name);
    return i >= 0 ? i : GRID_ORDER.length;
  };
  const ds = (x) => withUnit('depth', sys, x, 4);
  const steps = `Δs ${formatReadout(toDisplay('depth', sys, c.ds_m), 4)} → ${ds(c.refined_ds_m)}`;
  const dts = `Δt ${formatReadout(c.dt_s, 3)} → ${formatReadout(c.refined_dt_s, 3)} s`;
  const head = c.converged
    ? `Converged: every figure within 2 % with ${steps} (${dts}).`
    : `Moved more than 2 % with ${steps} (${dts}): ${[...c.flagged].sort((x, y) => rank(x) - rank(y)).map(gridLabel).join('; ')}.`;
  const more = [];
  const extremes = c.rows.filter((r) => r.extreme && r.flagged);
  more.push(`Window extremes are not counted${extremes.length ? `; ${extremes.length} of them moved more than 2 %, as they do on a finer grid` : ''}.`);
  // An unsettled run's means drift with time, which alone can move them between the grids.
  const a = g.results.summary;
  const b = g.refinedSummary;
  const where = (here, there) => (here && there ? '' : !here && !there ? 'on either grid' : !here ? 'on this grid' : 'on the refined grid');
  const unsettled = [['with', where(a.settled, b.settled)], ['without', where(a.settled_no_osc, b.settled_no_osc)]].filter(([, w]) => w);
  if (unsettled.length) {
    const runs = unsettled.map(([who, w]) => `the run ${who} oscillators did not settle ${w}`).join(' and ');
    more.push(`${runs[0].toUpperCase()}${runs.slice(1)}: ${unsettled.length > 1 ? 'their' : 'its'} means may still be drifting, which alone can move them between the grids (simulate longer, or let the runs go on until they settle: numerics.settle).`);
  }
  more.push(`The refined runs took ${(g.ms / 1000).toFixed(2)} s, ${formatReadout(g.ms / Math.max(1, g.results.runMs), 2)}× the ${(g.results.runMs / 1000).toFixed(2)} s of the run.`);
  words.replaceChildren(head, ' ', el('span', { class: 'more', text: more.join(' ') }));
  words.dataset.converged = String(c.converged);

  const rows = c.rows
    .filter((r) => gridRowShown(r.name))
    .map((r, i) => ({ ...r, i }))
    .sort((x, y) => Number(x.extreme) - Number(y.extreme) || rank(x.name) - rank(y.name) || x.i - y.i);
  const body = el('tbody');
  for (const r of rows) {
    const change = changeText(r);
    const mark = r.extreme ? 'window extreme — not expected to converge' : r.flagged ? '⚑ moved more than 2 %' : '';
    const label = r.name === 'friction_reduction' && (a.ratchet || b.ratchet) ? `${gridLabel(r.name)} (ratchet: not a reduction)` : gridLabel(r.name);
    body.append(el('tr', { 'data-name': r.name, 'data-flagged': String(r.flagged), 'data-extreme': String(r.extreme) },
      el('th', { scope: 'row', text: label, title: r.name }),
      el('td', { class: 'num', text: gridValue(r.name, r.value, sys) }),
      el('td', { class: 'num', text: gridValue(r.name, r.refined, sys) }),
      el('td', { class: 'num change', text: change, 'data-change': String(r.relative_change) }),
      el('td', { class: 'mark', text: mark })));
  }
  const th = (text, title, second) => el('th', { scope: 'col', title }, text, second && el('br'), second && el('span', { class: 'step', text: second }));
  table.replaceChildren(
    el('caption', { text: `Every summary figure on this grid and on the refined one; flagged when it moved more than 2 % (change relative to the larger of the two)` }),
    el('thead', {}, el('tr', {}, th('Figure'), th('This grid', '', `Δs ${ds(c.ds_m)}`), th('Refined', '', `Δs ${ds(c.refined_ds_m)}`), th('Change'), th('', 'Flagged figures and window extremes'))),
    body,
  );
  details.hidden = false;
}

function renderChartControls() {
  const r = state.results;
  const sel = $('probe');
  sel.replaceChildren(...r.withRun.probes.map((p, i) => {
    const o = document.createElement('option');
    o.value = String(i);
    o.textContent = `${formatReadout(toDisplay('depth', state.system, p.md_m), 5)} ${unitLabel('depth', state.system)} MD`;
    return o;
  }));
  sel.value = String(state.probe);
  sel.disabled = r.withRun.probes.length < 2;
  const slider = $('snapshot');
  slider.max = String(Math.max(0, r.withRun.snapshots.length - 1));
  slider.value = String(state.snapshot);
  slider.disabled = r.withRun.snapshots.length < 2;
  const snap = r.withRun.snapshots[state.snapshot];
  $('snapshot-time').textContent = snap ? `${formatReadout(snap.time_s, 4)} s` : '–';
}

function renderResults() {
  if (!state.results) return;
  if (!EMBED) {
    renderSummary();
    renderGrid();
    renderChartControls();
  }
  drawCharts();
}

// ------------------------------------------------------------------ export and share

function exportChart(id, fmt) {
  if (!state.results) return;
  const stem = `${fileStem(state.results.case.name)}-${id}`;
  if (fmt === 'png') {
    $(`chart-${id}`).toBlob((blob) => blob && download(blob, `${stem}.png`), 'image/png');
  } else {
    const svg = chartSvg(id, chartContext(), 960, 540);
    download(new Blob([svg], { type: 'image/svg+xml' }), `${stem}.svg`);
  }
}

function currentEmbedCode() {
  return embedSnippet({ pageUrl: location.href, fragment: location.hash, charts: [...state.embedCharts], title: `SlideLab: ${state.case?.name || 'case'}` });
}

function updateEmbedCode() {
  if (!EMBED) $('embed-code').value = currentEmbedCode();
}

async function copyText(text, what) {
  try {
    await navigator.clipboard.writeText(text);
    $('copy-note').textContent = `${what} copied.`;
  } catch {
    $('copy-note').textContent = `Could not reach the clipboard: select and copy the ${what.toLowerCase()} below.`;
  }
}

function setupExport() {
  $('csv-time').addEventListener('click', () => {
    const r = state.results;
    if (r) download(new Blob([timeSeriesCsv(r.withRun, r.withoutRun)], { type: 'text/csv' }), `${fileStem(r.case.name)}-time-series.csv`);
  });
  $('csv-md').addEventListener('click', () => {
    const r = state.results;
    if (r) download(new Blob([alongStringCsv(r.withRun, r.withoutRun)], { type: 'text/csv' }), `${fileStem(r.case.name)}-along-string.csv`);
  });
  $('case-save').addEventListener('click', () => {
    download(new Blob([JSON.stringify(state.case, null, 2) + '\n'], { type: 'application/json' }), `${fileStem(state.case.name)}.json`);
  });
  $('case-load').addEventListener('change', async (ev) => {
    const file = ev.target.files[0];
    ev.target.value = '';
    if (!file) return;
    try {
      if (file.size > 5e6) throw new Error('the file is larger than 5 MB');
      let obj;
      try {
        obj = JSON.parse(await file.text());
      } catch {
        throw new Error('it is not JSON');
      }
      if (!obj || typeof obj !== 'object' || Array.isArray(obj)) throw new Error('it is not a case object');
      try {
        obj = sl.normalizeCase(obj);
      } catch (problems) {
        throw new Error(`it is not a SlideLab case: ${describeProblems(problems)}`);
      }
      const problems = sl.validateCase(obj);
      loadCase('paper', sl.presetCase('paper'), obj);
      writeUrlSoon();
      clearMessage();
      setStatus(`Loaded ${file.name}${problems.length ? ' (fix the marked inputs before running)' : ''}.`);
    } catch (e) {
      showMessage(`Could not load ${file.name}: ${e.message}`, 'file');
    }
  });
  $('copy-link').addEventListener('click', () => copyText(location.href, 'Link'));
  $('copy-embed').addEventListener('click', () => {
    updateEmbedCode();
    copyText($('embed-code').value, 'Embed code');
  });
  const box = $('embed-charts');
  for (const id of CHART_ORDER) {
    const label = document.createElement('label');
    const cb = document.createElement('input');
    cb.type = 'checkbox';
    cb.value = id;
    cb.checked = state.embedCharts.has(id);
    cb.addEventListener('change', () => {
      if (cb.checked) state.embedCharts.add(id);
      else state.embedCharts.delete(id);
      updateEmbedCode();
    });
    label.append(cb, ` ${CHART_TITLES[id]}`);
    box.append(label);
  }
}

// ------------------------------------------------------------------ start

let modelLoaded = false;
/** The Model panel's main text is docs/model.md (copied into the build), read on first view. */
async function loadModelDoc() {
  if (modelLoaded) return;
  modelLoaded = true;
  const box = $('model-doc');
  try {
    const res = await fetch('model.md');
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    box.replaceChildren(renderMarkdown(await res.text(), 1));
  } catch (e) {
    modelLoaded = false;
    const p = document.createElement('p');
    p.className = 'note';
    p.textContent = `The model description could not be loaded (${e.message}); it is docs/model.md in the source.`;
    box.replaceChildren(p);
  }
}

function setupTabs() {
  const tabs = [['tab-calc', 'view-calc'], ['tab-studies', 'view-studies'], ['tab-model', 'view-model']];
  for (const [tab, view] of tabs) {
    $(tab).addEventListener('click', () => {
      for (const [t, v] of tabs) {
        $(t).setAttribute('aria-selected', String(t === tab));
        $(v).hidden = t !== tab;
      }
      if (view === 'view-calc') drawCharts();
      else if (view === 'view-studies') studies?.shown();
      else loadModelDoc();
    });
  }
}

async function main() {
  // Start the solver workers now, so that they load their wasm while the page loads its own.
  for (const w of workers) w.ensure();
  await init();
  if (EMBED) {
    document.body.classList.add('embed');
    const open = $('open-full');
    open.hidden = false;
    open.href = fullPageUrl(location.href);
  }
  const select = $('preset');
  for (const [id, label] of sl.presetList()) {
    const opt = document.createElement('option');
    opt.value = id;
    opt.textContent = label;
    select.append(opt);
  }
  for (const r of document.querySelectorAll('input[name="units"]')) r.checked = r.value === state.system;
  editor = new Editor($('editor'), {
    getCase: () => state.case,
    getSystem: () => state.system,
    onEdit,
    parseSurvey: (text) => sl.parseSurveyCsv(text),
  });
  buildChartFrames();

  let fromLink = null;
  try {
    fromLink = await caseFromHash(location.hash);
  } catch (e) {
    const why = e instanceof LinkError ? e.message : `it could not be read (${e.message})`;
    showMessage(`This link could not be opened: ${why}. Showing the paper's case instead.`, 'link');
    document.body.dataset.linkError = 'true';
  }
  if (fromLink) {
    loadCase(fromLink.presetId, fromLink.presetCase, fromLink.case);
    if (fromLink.presetChanged) {
      showMessage(`This link was made with an earlier version of the preset "${fromLink.presetId}". The values it changed are restored; the others are today's preset values.`, 'link');
    }
  } else {
    loadPreset('paper');
  }

  select.addEventListener('change', () => {
    loadPreset(select.value);
    writeUrlSoon();
    runCase();
  });
  $('run').addEventListener('click', runCase);
  $('editor').addEventListener('submit', (ev) => ev.preventDefault());
  // Ctrl+Enter (Cmd+Enter) runs from anywhere, so the editor can be used without the mouse.
  document.addEventListener('keydown', (ev) => {
    if (ev.key === 'Enter' && (ev.ctrlKey || ev.metaKey) && !EMBED) {
      ev.preventDefault();
      runCase();
    }
  });
  $('cancel').addEventListener('click', cancelRun);
  $('grid-check').addEventListener('click', checkGrid);
  for (const r of document.querySelectorAll('input[name="units"]')) {
    r.addEventListener('change', () => {
      if (!r.checked) return;
      state.system = r.value;
      storage.set('slidelab.units', r.value);
      editor.render();
      validateNow();
      if (state.results) renderResults();
      studies?.render();
    });
  }
  $('probe').addEventListener('change', () => {
    state.probe = Number($('probe').value);
    drawCharts();
  });
  $('snapshot').addEventListener('input', () => {
    state.snapshot = Number($('snapshot').value);
    renderChartControls();
    drawCharts();
  });
  window.addEventListener('hashchange', async () => {
    if (location.hash === lastWrittenHash) return;
    try {
      const c = await caseFromHash(location.hash);
      if (c) {
        loadCase(c.presetId, c.presetCase, c.case);
        clearMessage();
      }
    } catch (e) {
      showMessage(`This link could not be opened: ${e.message}. The case was left as it was.`, 'link');
    }
  });
  let resizeTimer;
  window.addEventListener('resize', () => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(() => {
      drawCharts();
      if (!$('view-studies').hidden) studies?.shown();
    }, 150);
  });
  if (!EMBED) {
    studies = new Studies({
      sl,
      getCase: () => state.case,
      getSystem: () => state.system,
      getResults: () => state.results,
      runBlockReason,
    });
    setupTabs();
    setupExport();
    writeUrlSoon();
  }
  // Read-only view of the current case for tests and the browser console.
  // validateNow runs the (otherwise debounced) validation at once, for quick input tests.
  window.slidelab = { case: () => JSON.parse(JSON.stringify(state.case)), state, validateNow, studies };
  setStatus('Ready.');
  if (!runBlockReason()) runCase();
  else setStatus('Fix the marked inputs, then press Run.');
}

main().catch((err) => {
  console.error('SlideLab failed to start:', err);
  showMessage(`SlideLab could not start: ${err.message || err}`);
});
