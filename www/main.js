// SlideLab page: loads the wasm package on the main thread (for charts, presets and summaries),
// runs the case and its no-oscillator twin in two solver workers, and draws the charts.
import init, * as sl from './pkg/slidelab.js';
import { SolverWorker, twinWithoutOscillators } from './jobs.js';
import { hookLoadChart, drawOn } from './charts.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
// Test hook: ?fault=throw makes the solver worker throw part-way through the first run.
let pendingFault = params.get('fault');

const state = {
  presetId: 'paper',
  case: null,
  results: null,
  run: null, // {controller}
};
const workers = [new SolverWorker(), new SolverWorker()];

function showMessage(text) {
  const box = $('message');
  box.textContent = text;
  box.hidden = !text;
}

function setStatus(text) {
  $('status').textContent = text;
}

function setRunning(running) {
  $('run').disabled = running;
  $('cancel').disabled = !running;
  $('progress').hidden = !running;
}

function formatSeconds(s) {
  if (!isFinite(s)) return '';
  return s < 1 ? '<1 s' : `${Math.round(s)} s`;
}

async function runCase() {
  if (state.run) state.run.controller.abort();
  const controller = new AbortController();
  const runState = { controller };
  state.run = runState;
  const caseObj = structuredClone(state.case);
  const fault = pendingFault;
  pendingFault = null;
  const fractions = [0, 0];
  const t0 = performance.now();
  const onProgress = (k) => (p) => {
    fractions[k] = p.fraction;
    const f = (fractions[0] + fractions[1]) / 2;
    const elapsed = (performance.now() - t0) / 1000;
    const left = f > 0.02 ? (elapsed * (1 - f)) / f : NaN;
    $('progress-bar').value = f;
    $('progress-text').textContent = `${Math.floor(f * 100)} %${isFinite(left) ? ` · ${formatSeconds(left)} left` : ''}`;
  };
  setRunning(true);
  document.body.dataset.runState = 'running';
  showMessage('');
  $('progress-bar').value = 0;
  $('progress-text').textContent = '0 %';
  setStatus('Running the case and its twin without oscillators…');
  try {
    const [withRun, withoutRun] = await Promise.all([
      workers[0].run(caseObj, { signal: controller.signal, onProgress: onProgress(0), fault }),
      workers[1].run(twinWithoutOscillators(caseObj), { signal: controller.signal, onProgress: onProgress(1) }),
    ]);
    const summary = sl.summarise(caseObj, withRun.digest, withoutRun.digest);
    state.results = { case: caseObj, withRun, withoutRun, summary };
    const ms = performance.now() - t0;
    drawCharts();
    setStatus(`Done in ${(ms / 1000).toFixed(2)} s · friction reduction ${(summary.friction_reduction * 100).toFixed(1)} %`);
    document.body.dataset.runState = 'done';
  } catch (err) {
    controller.abort();
    if (err.name === 'AbortError') {
      setStatus('Run cancelled.');
      document.body.dataset.runState = 'cancelled';
    } else {
      console.error('SlideLab run failed:', err.message);
      showMessage(err.message);
      setStatus('The run failed; the page is still usable.');
      document.body.dataset.runState = 'failed';
    }
  } finally {
    if (state.run === runState) {
      state.run = null;
      setRunning(false);
    }
  }
}

function drawCharts() {
  const r = state.results;
  if (!r) return;
  drawOn($('chart-hook'), hookLoadChart(r.withRun, r.withoutRun))?.free();
}

function loadPreset(id) {
  state.presetId = id;
  state.case = sl.presetCase(id);
}

async function main() {
  await init();
  const select = $('preset');
  for (const [id, label] of sl.presetList()) {
    const opt = document.createElement('option');
    opt.value = id;
    opt.textContent = label;
    select.append(opt);
  }
  select.value = state.presetId;
  loadPreset(state.presetId);
  select.addEventListener('change', () => {
    loadPreset(select.value);
    runCase();
  });
  $('run').addEventListener('click', runCase);
  $('cancel').addEventListener('click', () => state.run?.controller.abort());
  let resizeTimer;
  window.addEventListener('resize', () => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(drawCharts, 150);
  });
  setStatus('Ready.');
  runCase();
}

main().catch((err) => {
  console.error('SlideLab failed to start:', err);
  showMessage(`SlideLab could not start: ${err.message || err}`);
});
