// SlideLab page: the case being edited, its validation and the Run button, and the wiring of the
// page's parts (editor.js, runs.js, results.js, sharing.js, studies.js; what the embed shows is
// mode.js). The wasm package is loaded here too,
// through solver.js (presets, validation, summaries and the charts, drawn on the main thread).
//
// State: `state.case` is the case being edited (SI, as the Rust schema has it). A run works on a
// copy taken when Run is pressed, so an edit during a run is never lost; the results say which
// case they belong to.
import { CHART_ORDER } from './charts.js';
import { Editor } from './editor.js';
import { fullPageUrl } from './embed.js';
import { watchFrameSize } from './framesize.js';
import { initLive } from './live.js';
import { renderMarkdown } from './markdown.js';
import { FAULT, LIVE_MODE, MODE, UNKNOWN_CHARTS, URL_UNITS } from './mode.js';
import { PaperView } from './paper.js';
import { buildChartFrames, drawCharts, initResults, postEmbedSize, renderChartControls, renderResults } from './results.js';
import { cancelRun, checkGrid, initRuns, runCase } from './runs.js';
import { diff, LinkError } from './share.js';
import { caseFromHash, initSharing, isOwnHash, noteShownHash, replaceCaseWithHistory, setupExport, writeUrlSoon } from './sharing.js';
import * as solver from './solver.js';
import { Studies } from './studies.js';
import './offline.js';

const $ = (id) => document.getElementById(id);
let pendingFault = FAULT.run;
let validateFault = FAULT.validate;

/** The test fault of the first run (?fault=throw or panic), once. */
function takeFault() {
  const fault = pendingFault;
  pendingFault = null;
  return fault;
}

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
  // The units a link asks for (?units=…), else the ones chosen last on this browser.
  system: URL_UNITS || (storage.get('slidelab.units') === 'oilfield' ? 'oilfield' : 'si'),
  errors: [],
  results: null,
  // The last twin run ({key: its case's JSON, result}), for a run whose twin is the same.
  lastTwin: null,
  // The last grid check of `results` ({results, check, refinedSummary, ms}), or null.
  grid: null,
  run: null,
  editVersion: 0,
  hover: {},
  probe: 0,
  snapshot: 0,
  embedCharts: new Set(['hook', 'friction']),
  /** The embed code shows live mode (?mode=live) instead of charts. */
  embedLive: false,
  // The editor's label of a schema path (for the solver's texts that name one).
  labelOf: (path) => editor?.labelOf(path),
  // Notes under the fields whose values the last run moved (probes to nodes, snapshots to steps).
  showPlacement: (notes) => {
    for (const [path, text] of Object.entries(notes)) editor?.setNote(path, text);
  },
};
let editor;
let studies;
let paper;
/** The case the Paper tab put in the editor last, as JSON (see useCase below). */
let paperCase = null;
/** Live mode (live.js): the Live tab, or the whole page with ?mode=live. */
let live;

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
  // The same words beside the results (the footer is far below them on a narrow screen).
  const near = $('results-status');
  if (near) near.textContent = text;
}

/** Scroll to a part of the page and put the keyboard there. */
function jumpTo(id) {
  const target = $(id);
  target.scrollIntoView({ block: 'start' });
  target.focus({ preventScroll: true });
}

const debounce = (fn, ms) => {
  let t;
  return (...a) => {
    clearTimeout(t);
    t = setTimeout(() => fn(...a), ms);
  };
};

// ------------------------------------------------------------------ validation and the Run button

// The input edited last: a check that fails outright is reported on it.
let lastEditPath = '';

function validateNow() {
  try {
    if (validateFault && lastEditPath) {
      validateFault = false;
      solver.debugPanic();
    }
    state.errors = solver.validateCase(state.case);
  } catch (e) {
    // validateCase returns the case's problems as a list; a throw is the solver itself failing
    // (a wasm trap says only "unreachable", which tells a user nothing). Say it in words, on
    // the input edited last, so that Run stays off and says which value to change.
    console.error('SlideLab validation failed:', e);
    state.errors = [
      {
        field: lastEditPath,
        message: 'SlideLab could not check this value (the solver stopped with an internal error): try another value',
      },
    ];
  }
  editor?.showErrors(state.errors);
  updateRunButton();
  studies?.updateButtons();
}
const validateSoon = debounce(validateNow, 120);

function runBlockReason() {
  // The page's own problems first: a solver's error about a field whose text does not parse
  // describes the value before that text.
  const problems = editor ? editor.problems(state.errors) : state.errors;
  const n = problems.length;
  if (!n) return '';
  return `Run is off: ${n} input${n > 1 ? 's need' : ' needs'} fixing (first: ${editor.problemText(problems[0])}).`;
}

function updateRunButton() {
  const reason = runBlockReason();
  $('run').disabled = !!reason;
  $('run-reason').textContent = reason;
}

// ------------------------------------------------------------------ edits, URL

function onEdit(structural, path) {
  if (path) lastEditPath = path;
  // Undo is offered only until the new case is edited (Back still brings the old one).
  if (undoCase) hideUndo();
  state.editVersion++;
  if (structural) editor.render();
  validateSoon();
  writeUrlSoon();
  if (state.results) $('stale').hidden = state.results.editVersion === state.editVersion;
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
  const c = solver.presetCase(id);
  loadCase(id, c, structuredClone(c));
}

// ------------------------------------------------------------------ replacing the case, and undo

/** The case before the last replacement ({presetId, presetCase, case}), while Undo is offered. */
let undoCase = null;

function hideUndo() {
  undoCase = null;
  $('undo-note').hidden = true;
}

/**
 * Put in another case (a preset, a loaded file) so that the user's work is never lost: the
 * browser's Back brings the previous case again, and when that case had edits an Undo is offered.
 * @param {{presetId: string, presetCase: object, case: object}} next
 * @param {string} what  the words for the new case ("the preset …")
 */
async function replaceCase(next, what) {
  const before = { presetId: state.presetId, presetCase: state.presetCase, case: structuredClone(state.case) };
  const edited = diff(before.presetCase, before.case) !== undefined;
  await replaceCaseWithHistory(next, () => loadCase(next.presetId, next.presetCase, next.case));
  if (edited) {
    undoCase = before;
    $('undo-text').textContent = `Your edited case "${before.case.name || 'case'}" was replaced by ${what}.`;
    $('undo-note').hidden = false;
  } else {
    hideUndo();
  }
}

/**
 * An edit that threw values away (the editor's `destructive`): Undo brings back the case as it
 * was before it, until the next edit.
 * @param {string} what
 * @param {object} caseBefore
 */
function offerUndo(what, caseBefore) {
  undoCase = { presetId: state.presetId, presetCase: state.presetCase, case: caseBefore, edit: true };
  $('undo-text').textContent = what;
  $('undo-note').hidden = false;
}

async function undoReplace() {
  const back = undoCase;
  if (!back) return;
  hideUndo();
  if (back.edit) {
    // An edit undone is an edit: the case as it was, not run (the results say they are stale).
    state.case = back.case;
    onEdit(true, '');
    setStatus('The edit is undone.');
    return;
  }
  await replaceCaseWithHistory(back, () => loadCase(back.presetId, back.presetCase, back.case));
  setStatus('The edited case is back.');
  runCase();
}

// ------------------------------------------------------------------ start

let modelLoaded = false;
/** The Model panel's main text is docs/model.md (copied into the build), read on first view. */
async function loadModelDoc() {
  if (modelLoaded) return;
  modelLoaded = true;
  const box = $('model-doc');
  try {
    const [res, math] = await Promise.all([
      fetch('model.md'),
      // The equations as MathML, typeset by the build; without them they show as TeX.
      fetch('model-math.json')
        .then((r) => (r.ok ? r.json() : {}))
        .catch(() => ({})),
    ]);
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    box.replaceChildren(renderMarkdown(await res.text(), 1, math));
  } catch (e) {
    modelLoaded = false;
    const p = document.createElement('p');
    p.className = 'note';
    p.textContent = `The model description could not be loaded (${e.message}); it is docs/model.md in the source.`;
    box.replaceChildren(p);
  }
}

function setupTabs() {
  const tabs = [
    ['tab-calc', 'view-calc'],
    ['tab-studies', 'view-studies'],
    ['tab-paper', 'view-paper'],
    ['tab-model', 'view-model'],
    ['tab-live', 'view-live'],
  ];
  // One tab stop for the row (the chosen tab); the arrow keys, Home and End move along it.
  const ids = tabs.map(([t]) => t);
  for (const t of ids) $(t).tabIndex = $(t).getAttribute('aria-selected') === 'true' ? 0 : -1;
  $('tab-calc').parentElement.addEventListener('keydown', (ev) => {
    const at = ids.indexOf(document.activeElement?.id ?? '');
    if (at < 0) return;
    const to = { ArrowRight: at + 1, ArrowLeft: at - 1, Home: 0, End: ids.length - 1 }[ev.key];
    if (to === undefined) return;
    ev.preventDefault();
    const next = $(ids[(to + ids.length) % ids.length]);
    next.focus();
    next.click();
  });
  for (const [tab, view] of tabs) {
    $(tab).addEventListener('click', () => {
      for (const [t, v] of tabs) {
        $(t).setAttribute('aria-selected', String(t === tab));
        $(t).tabIndex = t === tab ? 0 : -1;
        $(v).hidden = t !== tab;
      }
      if (view === 'view-live') live?.shown();
      else live?.hidden();
      if (view === 'view-calc') drawCharts();
      else if (view === 'view-studies') studies?.shown();
      else if (view === 'view-paper') paper?.shown();
      else if (view === 'view-model') loadModelDoc();
    });
  }
}

/**
 * The full page inside another site's frame (only the embed and live modes are made to be framed;
 * the server's frame-ancestors says so, a static host's headers cannot): a link instead of the
 * page, so that no site can dress the editor and its buttons up as its own (clickjacking).
 */
function framedFullPage() {
  if (MODE.embed || LIVE_MODE || window.top === window) return false;
  try {
    if (window.top?.location.origin === location.origin) return false;
  } catch {
    // another origin: its location cannot be read
  }
  const a = document.createElement('a');
  a.href = location.href;
  a.target = '_blank';
  a.rel = 'noopener';
  a.textContent = 'Open SlideLab in its own tab ↗';
  const p = document.createElement('p');
  p.className = 'framed-notice';
  p.append('The full SlideLab page is not shown inside another site (its embeds are). ', a);
  document.body.replaceChildren(p);
  return true;
}

async function main() {
  if (framedFullPage()) return;
  // The run's workers start now, so that they load their wasm while the page loads its own.
  initRuns({
    state,
    editor: () => editor,
    studies: () => studies,
    runBlockReason,
    takeFault,
    showMessage,
    clearMessage,
    setStatus,
  });
  await solver.ready();
  // Framed (an embed, or live mode alone in training material): the host page is told the height.
  if (MODE.embed || LIVE_MODE) watchFrameSize();
  if (MODE.embed) {
    document.body.classList.add('embed');
    const open = $('open-full');
    open.hidden = false;
    open.href = fullPageUrl(location.href);
    if (UNKNOWN_CHARTS.length) {
      const n = UNKNOWN_CHARTS.length;
      showMessage(
        `This embed asks for ${n > 1 ? 'charts' : 'a chart'} SlideLab does not have: ${UNKNOWN_CHARTS.map((c) => `"${c}"`).join(', ')}. ` +
          `The charts are: ${CHART_ORDER.join(', ')} (charts=hook,friction in the address).`,
        'link',
      );
      document.body.dataset.unknownCharts = UNKNOWN_CHARTS.join(',');
    }
  }
  const select = $('preset');
  for (const [id, label] of solver.presetList()) {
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
    parseSurvey: (text) => solver.parseSurveyCsv(text),
    exampleTools: () => solver.exampleTools(),
    normalizeCase: (c) => solver.normalizeCase(c),
    offerUndo,
  });
  // Every field error the page prints names the field by its label, in the chosen units; a
  // study's case fields are "case.…", its own parameters "parameters[k]".
  solver.setFieldWords((f) => {
    const field = f.field.replace(/^case\./, '');
    const p = /^parameters\[(\d+)\](?:\.(\w+))?/.exec(field);
    if (p) return `Parameter ${Number(p[1]) + 1}${p[2] ? ` (${p[2].replace(/_md_m$/, ' MD').replace(/_/g, ' ')})` : ''}: ${f.message}`;
    return editor.problemText({ ...f, field });
  });
  initResults(state);
  initSharing({ state, loadCase, replaceCase, showMessage, clearMessage, setStatus });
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
      showMessage(
        `This link was made with an earlier version of the preset "${fromLink.presetId}". The values it changed are restored; the others are today's preset values.`,
        'link',
      );
    }
  } else {
    loadPreset('paper');
  }

  select.addEventListener('change', async () => {
    const id = select.value;
    const c = solver.presetCase(id);
    const label = select.selectedOptions[0]?.textContent || id;
    await replaceCase({ presetId: id, presetCase: c, case: structuredClone(c) }, `the preset "${label}"`);
    runCase();
  });
  $('undo').addEventListener('click', undoReplace);
  $('jump-editor').addEventListener('click', () => jumpTo('editor-pane'));
  $('jump-results').addEventListener('click', () => jumpTo('results'));
  // The skip link moves the keyboard to the results without touching the address's fragment (the case).
  $('skip-results').addEventListener('click', (ev) => {
    ev.preventDefault();
    jumpTo('results');
  });
  $('undo-dismiss').addEventListener('click', hideUndo);
  $('run').addEventListener('click', runCase);
  $('editor').addEventListener('submit', (ev) => ev.preventDefault());
  // Ctrl+Enter (Cmd+Enter) runs from anywhere, so the editor can be used without the mouse.
  document.addEventListener('keydown', (ev) => {
    if (ev.key === 'Enter' && (ev.ctrlKey || ev.metaKey) && MODE.shortcuts) {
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
      writeUrlSoon();
      editor.render();
      validateNow();
      if (state.results) renderResults();
      studies?.render();
      paper?.render();
      live?.render();
    });
  }
  // The probe and the snapshot change only the charts drawn from them.
  $('probe').addEventListener('change', () => {
    state.probe = Number($('probe').value);
    drawCharts(['displacement', 'velocity', 'probefriction']);
  });
  $('snapshot').addEventListener('input', () => {
    state.snapshot = Number($('snapshot').value);
    renderChartControls();
    drawCharts(['axial', 'contact']);
  });
  window.addEventListener('hashchange', async () => {
    if (isOwnHash(location.hash)) return;
    try {
      const c = await caseFromHash(location.hash);
      if (c) {
        noteShownHash(location.hash);
        loadCase(c.presetId, c.presetCase, c.case);
        hideUndo();
        clearMessage();
        runCase();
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
      postEmbedSize();
      if (!$('view-studies').hidden) studies?.shown();
      if (!$('view-paper').hidden) paper?.shown();
    }, 150);
  });
  if (MODE.tabs) {
    studies = new Studies({
      getCase: () => state.case,
      getSystem: () => state.system,
      getResults: () => state.results,
      runBlockReason,
      // A study's edit of the case (fitted friction): kept one Undo away, like any edit.
      applyEdit: (next, words) => {
        const before = structuredClone(state.case);
        state.case = next;
        onEdit(true, '');
        offerUndo(words, before);
      },
    });
    paper = new PaperView({
      getResults: () => state.results,
      getSystem: () => state.system,
      studies,
      // The paper's preset, changed or not, in the editor; the edited case stays one Undo away.
      // A case the Paper tab put in itself and nobody edited since is no one's work: it is
      // swapped without an Undo of its own, and the Undo of the user's case before it stays.
      useCase: async (c, what) => {
        const now = JSON.stringify(state.case);
        if (state.presetId === 'paper' && now === JSON.stringify(c)) return;
        const next = { presetId: 'paper', presetCase: solver.presetCase('paper'), case: structuredClone(c) };
        if (now === paperCase) await replaceCaseWithHistory(next, () => loadCase(next.presetId, next.presetCase, next.case));
        else await replaceCase(next, what);
        paperCase = JSON.stringify(state.case);
      },
      runCase,
      busy: () => (state.run ? 'A run is going on the Calculator tab.' : studies.job ? 'A study is running on the Studies tab.' : ''),
      cancel: (what) => (what === 'run' ? cancelRun() : studies.cancel()),
      showTab: (id) => $(id).click(),
    });
    setupTabs();
    setupExport();
    writeUrlSoon();
  }
  // Read-only view of the current case for tests and the browser console.
  // validateNow runs the (otherwise debounced) validation at once, for quick input tests.
  window.slidelab = { case: () => JSON.parse(JSON.stringify(state.case)), state, validateNow, studies, paper };
  live = initLive({ getCase: () => state.case, getSystem: () => state.system, alone: LIVE_MODE });
  if (LIVE_MODE) {
    // ?mode=live: the live display alone, on the case of the link (or the paper's); no static run.
    document.body.classList.add('live-mode');
    $('view-calc').hidden = true;
    $('view-live').hidden = false;
    // Embedded in training material, it links back to the full page on the same case.
    const open = $('open-full');
    open.hidden = false;
    open.href = fullPageUrl(location.href);
    live.shown();
    setStatus('Live.');
    return;
  }
  setStatus('Ready.');
  if (!runBlockReason()) runCase();
  else setStatus('Fix the marked inputs, then press Run.');
}

main().catch((err) => {
  console.error('SlideLab failed to start:', err);
  showMessage(`SlideLab could not start: ${err.message || err}`);
});
