// @ts-check
// The one door to the wasm solver (page and workers): every export's call and every .free().
// Whatever an export throws leaves as a SolverError (errors.js).

import { toSolverError } from './errors.js';
import init, * as wasm from './pkg/slidelab.js';

export { ERROR_KINDS, problemsText, SolverError, setFieldWords } from './errors.js';

/**
 * A case as the Rust schema has it (SI units); see src/case.rs for every field.
 * @typedef {{
 *   schema_version: number, name?: string,
 *   well: {td_md_m: number, trajectory: object},
 *   string: object[], hole: object[], fluid: object, friction: object,
 *   oscillators: {name?: string, md_m: number, amplitude_n: number, frequency_hz: number, start_time_s?: number, waveform: object}[],
 *   operation: object, numerics: object,
 * }} Case
 */

/**
 * The summary of a run and its twin without oscillators (`summarise`).
 * @typedef {{
 *   friction_reduction: number, ratchet: boolean, mean_hook_load_n: number, mean_hook_load_no_osc_n: number,
 *   settled: boolean, settled_no_osc: boolean, ds_m: number, dt_s: number, n_nodes: number, n_steps: number,
 *   margins?: object, margins_no_osc?: object, warnings?: string[], [figure: string]: any,
 * }} Summary
 */

/**
 * One run's result (`Run.result()`), with the fields the worker protocol adds.
 * @typedef {{
 *   time_s: Float64Array, hook_load_n: Float64Array, wob_n: Float64Array, md_m: Float64Array,
 *   probes: {md_m: number, displacement_m: Float64Array, velocity_m_s: Float64Array, friction_coefficient: Float64Array, axial_force_n: Float64Array}[],
 *   snapshots: {time_s: number, axial_force_n: Float64Array, contact_force_n_per_m: Float64Array}[],
 *   digest: object, total_steps: number, elapsed_ms: number, [series: string]: any,
 * }} RunResult
 */

/** @typedef {import('./errors.js').FieldError} FieldError */

let loading = null;
/** @type {Map<string, {key: string, label: string, unit: string, kind: string, convergence: string, definition: string}> | null} */
let figureRegistry = null;
/**
 * A reported figure's label from the solver's one registry (`study::figures`), so that every
 * surface names a figure alike; the key itself before the module has loaded.
 * @param {string} key
 */
export function figureLabel(key) {
  if (!figureRegistry) {
    try {
      figureRegistry = new Map(call(() => wasm.figures()).map((f) => [f.key, f]));
    } catch {
      return key;
    }
  }
  return figureRegistry.get(key)?.label ?? key;
}

/** Load the wasm module (once). */
export function ready() {
  if (!loading) loading = init();
  return loading;
}

/**
 * Call an export, turning whatever it throws into a SolverError.
 * @template T
 * @param {() => T} fn
 * @returns {T}
 */
function call(fn) {
  try {
    return fn();
  } catch (e) {
    throw toSolverError(e);
  }
}

// ------------------------------------------------------------------ cases

/** @returns {[string, string][]} [id, label] of every preset */
export const presetList = () => call(() => wasm.presetList());
/** @returns {Case} */
export const presetCase = (id) => call(() => wasm.presetCase(id));
/** The case with every default filled in; throws an 'invalid' SolverError. @returns {Case} */
export const normalizeCase = (obj) => call(() => wasm.normalizeCase(obj));
/** The generic example tools by their spec ([{id, label, outer_diameter_m, typical_flow_rate_m3_per_s, spec}]). */
let examples = null;
export const exampleTools = () => (examples ??= call(() => wasm.exampleTools()));
/** The case's problems (an empty list when it can run). @returns {FieldError[]} */
export const validateCase = (c) => call(() => wasm.validateCase(c) || []);
/** Survey stations from CSV text; throws an 'invalid' SolverError naming the bad cells. */
export const parseSurveyCsv = (text) => call(() => wasm.parseSurveyCsv(text));
/** The case on the refined grid (Δs and Δt halved). @returns {Case} */
export const refinedCase = (c) => call(() => wasm.refinedCase(c));
/** The well's path sampled every `stepM` (MD, TVD, departure). */
export const wellProfile = (c, stepM) => call(() => wasm.wellProfile(c, stepM));
/** Sinusoidal and helical buckling loads along the string. */
export const bucklingLimits = (c) => call(() => wasm.bucklingLimits(c));
/** The case with every oscillator's amplitude zero: its twin without oscillators. @param {Case} c @returns {Case} */
export const twinCase = (c) => call(() => wasm.twinCase(c));
/** Panics inside the wasm (a real trap), for tests. */
export const debugPanic = () => call(() => wasm.debugPanic());

// ------------------------------------------------------------------ results

/** @returns {Summary} */
export const summarise = (c, withDigest, withoutDigest) => call(() => wasm.summarise(c, withDigest, withoutDigest));
/** Every summary figure of two grids side by side. */
export const compareGrids = (summary, refined) => call(() => wasm.compareGrids(summary, refined));

// ------------------------------------------------------------------ studies

/**
 * A sweep's runs: {parameters, points: [{coordinates, label, case, run, twin_run}], runs: [case]};
 * every distinct case is in `runs` once, `run` and `twin_run` index it.
 * @returns {{parameters: string[], points: {coordinates: number[], label: string, case: Case, run: number, twin_run: number}[], runs: Case[]}}
 */
export const planSweep = (study) => call(() => wasm.planSweep(study));
/** One sweep row from a point and the digests of its two runs. */
export const studyPoint = (coordinates, label, c, withDigest, withoutDigest) =>
  call(() => wasm.studyPoint(coordinates, label, c, withDigest, withoutDigest));
/** The sweep's table as CSV text, as the command line writes it; `rows`: the studyPoint rows. */
export const sweepCsv = (parameters, rows) => call(() => wasm.sweepCsv(parameters, rows));
/**
 * A design search's runs: {base, runs: [case], twin_run, designs: [{count, spacing_m, case, run}]};
 * `runs[twin_run]` is the base case's twin.
 * @returns {{base: Case, runs: Case[], twin_run: number, designs: {count: number, spacing_m: number, case: Case, run: number}[]}}
 */
export const planDesign = (design) => call(() => wasm.planDesign(design));
export const evaluateDesign = (design, candidate, run, twinDigest) => call(() => wasm.evaluateDesign(design, candidate, run, twinDigest));
export const selectDesign = (design, candidates) => call(() => wasm.selectDesign(design, candidates));
/** Every evaluated design as CSV text. */
export const designCsv = (candidates) => call(() => wasm.designCsv(candidates));
/** The two searches of a sliding limit: {runs: [case, twin]}. @returns {{runs: [Case, Case]}} */
export const planLimit = (c) => call(() => wasm.planLimit(c));
/** One sliding-limit search (blocks until done: run it in a worker). */
export const searchSlidingLimit = (c, settings) => call(() => wasm.searchSlidingLimit(c, settings));
export const combineSlidingLimit = (withSearch, withoutSearch, settings) =>
  call(() => wasm.combineSlidingLimit(withSearch, withoutSearch, settings));
/** The combined sliding limit's table as CSV text. */
export const limitCsv = (combined) => call(() => wasm.limitCsv(combined));

// ------------------------------------------------------------------ rig data

export const planBroomstick = (c, settings) => call(() => wasm.planBroomstick(c, settings));
export const broomstickPoint = (c, bitMdM, blockWeightN) => call(() => wasm.broomstickPoint(c, bitMdM, blockWeightN));
export const assembleBroomstick = (c, settings, bitMdM, curves, points) =>
  call(() => wasm.assembleBroomstick(c, settings, Float64Array.from(bitMdM), curves, points));
export const broomstickCsv = (b) => call(() => wasm.broomstickCsv(b));
export const parseMeasured = (text, oilfield) => call(() => wasm.parseMeasured(text, oilfield));
export const calibrateFriction = (c, points, settings) => call(() => wasm.calibrateFriction(c, points, settings));
export const applyCalibration = (c, factors, fitted) => call(() => wasm.applyCalibration(c, factors, fitted));
export const calibrationCsv = (cal) => call(() => wasm.calibrationCsv(cal));
export const planOdds = (c, settings) => call(() => wasm.planOdds(c, settings));
export const combineOdds = (plan, results, settings) => call(() => wasm.combineOdds(plan, results, settings));
export const oddsCsv = (odds) => call(() => wasm.oddsCsv(odds));

// ------------------------------------------------------------------ exports

/** The time series of a run and its twin (their Run.result() objects) as CSV text, as the command line writes it. */
export const timeSeriesCsv = (withResult, withoutResult) => call(() => wasm.timeSeriesCsv(withResult, withoutResult));
/** The results along the string of a run and its twin as CSV text, as the command line writes it. */
export const alongStringCsv = (withResult, withoutResult) => call(() => wasm.alongStringCsv(withResult, withoutResult));

// ------------------------------------------------------------------ runs

const CHUNK_TARGET_MS = 40;

/**
 * Run a case to its end in chunks of about 40 ms. `onChunk(stepsDone, totalSteps, done)` is
 * called after every chunk, the last one too (it may throw, which stops the run before its result
 * is taken); `totalSteps` is what the run plans now: one that goes on until it settles plans more
 * each time it goes on, so its progress steps back instead of waiting at 100 %. `digestOnly`:
 * the result is only `{digest}` (a study's run). Blocks: run it in a worker.
 * @param {Case} c
 * @param {(stepsDone: number, totalSteps: number, done: boolean) => void} [onChunk]
 * @param {{digestOnly?: boolean}} [options]
 * @returns {{result: RunResult, totalSteps: number}}
 */
export function simulate(c, onChunk, { digestOnly = false } = {}) {
  let run;
  try {
    // A study's run skips the space-time map, the frames, series and snapshots (the same digest).
    run = digestOnly ? wasm.Run.forDigest(c) : new wasm.Run(c);
    let chunk = 200;
    let done = false;
    while (!done) {
      const c0 = performance.now();
      done = run.advance(chunk);
      const dt = performance.now() - c0;
      if (dt > 0) chunk = Math.max(50, Math.min(200000, Math.round((chunk * CHUNK_TARGET_MS) / dt)));
      onChunk?.(run.stepsDone(), run.totalSteps(), done);
    }
    // The steps taken: a run that goes on until it settles takes more than it planned.
    return { result: digestOnly ? run.digestOnly() : run.result(), totalSteps: run.stepsDone() };
  } catch (e) {
    throw toSolverError(e);
  } finally {
    try {
      run?.free();
    } catch {
      // after a trap the instance may refuse even this; the page replaces the worker anyway
    }
  }
}

// ------------------------------------------------------------------ charts

/**
 * A line chart described in JS, drawn by the solver's plotters code (drawPlot, plotSvg).
 */
export class Plot {
  constructor(title, xName, yName) {
    this.title = title;
    this.xName = xName;
    this.yName = yName;
    /** @type {{name: string, x: ArrayLike<number>, y: ArrayLike<number>, color: string, dashed: boolean, points?: boolean}[]} */
    this.series = [];
    /** @type {{x: number, label: string}[]} */
    this.markers = [];
    this.yReversed = false;
    this.equalAspect = false;
    /** The x axis counts things (tools): whole-number ticks. */
    this.xInteger = false;
    /** @type {[number, number] | null} show only this x range (a zoom) */
    this.xWindow = null;
  }

  addSeries(name, x, y, color, dashed = false) {
    this.series.push({ name, x, y, color, dashed });
  }

  /** Dots, not a line (measured readings). */
  addPoints(name, x, y, color) {
    this.series.push({ name, x, y, color, dashed: false, points: true });
  }

  addMarker(x, label) {
    this.markers.push({ x, label });
  }

  setYReversed(on) {
    this.yReversed = !!on;
  }

  setEqualAspect(on) {
    this.equalAspect = !!on;
  }

  setXInteger(on) {
    this.xInteger = !!on;
  }
}

const f64 = (a) => (a instanceof Float64Array ? a : Float64Array.from(a));

/** Device pixels per CSS pixel of a canvas's bitmap (its width over its width on screen). */
function canvasScale(canvas) {
  const css = canvas?.clientWidth;
  return css > 0 ? Math.min(4, Math.max(1, canvas.width / css)) : 1;
}

/** Build the wasm chart of a plot, hand it to `use`, free it. */
function withLineChart(plot, use, scale = 1) {
  const chart = new wasm.LineChart(plot.title, plot.xName, plot.yName);
  try {
    if (scale !== 1) chart.setScale(scale);
    for (const s of plot.series) {
      if (s.points) chart.addPoints(s.name, f64(s.x), f64(s.y), s.color);
      else chart.addSeries(s.name, f64(s.x), f64(s.y), s.color, s.dashed);
    }
    for (const m of plot.markers) chart.addMarker(m.x, m.label);
    if (plot.yReversed) chart.setYReversed(true);
    if (plot.equalAspect) chart.setEqualAspect(true);
    if (plot.xInteger) chart.setXInteger(true);
    if (plot.xWindow) chart.setXWindow(plot.xWindow[0], plot.xWindow[1]);
    return use(chart);
  } finally {
    chart.free();
  }
}

// The picture of each canvas's last chart, to draw the hover crosshair over and take it off.
// Copied when the chart is first hovered (the canvas shows the bare chart until then), not when
// it is drawn: a copy makes the browser paint the canvas there and then, a few ms a chart.
const pictures = new WeakMap();

function pictureOf(canvas) {
  let copy = pictures.get(canvas);
  if (copy || typeof OffscreenCanvas === 'undefined' || !canvas.width || !canvas.height) return copy;
  copy = new OffscreenCanvas(canvas.width, canvas.height);
  copy.getContext('2d').drawImage(canvas, 0, 0);
  pictures.set(canvas, copy);
  return copy;
}

// The view (pixel ↔ data mapping) of the chart last drawn on each canvas.
const views = new WeakMap();

/** Forget the view of a canvas's last chart. @param {HTMLCanvasElement} canvas */
export function releasePlot(canvas) {
  views.get(canvas)?.free();
  views.delete(canvas);
  pictures.delete(canvas);
}

/**
 * Draw a plot on a canvas; its view is kept for plotAt. `scale` (device pixels per CSS pixel:
 * fonts and lines grow by it) defaults to the canvas's bitmap over its size on screen.
 * @param {Plot} plot @param {HTMLCanvasElement} canvas @param {number} [scale]
 */
export function drawPlot(plot, canvas, scale = canvasScale(canvas)) {
  releasePlot(canvas);
  const view = call(() => withLineChart(plot, (chart) => chart.draw(canvas), scale));
  views.set(canvas, view);
}

/** The canvas pixel [px, py] of a data point of a canvas's last chart, or null. */
export function plotPixel(canvas, x, y) {
  const view = views.get(canvas);
  if (!view) return null;
  const [left, top, width, height] = view.plotArea();
  const [x0, x1, y0, y1] = view.dataRange();
  // The section's TVD axis grows downward: the top of the plot reads the smaller value.
  const atTop = view.toData(left, top);
  const reversed = atTop ? atTop[1] < 0.5 * (y0 + y1) : false;
  const fy = (y - y0) / (y1 - y0);
  return [left + ((x - x0) / (x1 - x0)) * width, reversed ? top + fy * height : top + (1 - fy) * height];
}

/**
 * Draw the hover over a canvas's last chart: a crosshair at canvas column `px`, a dot on each
 * series at its value there ({px, py, color}), and a shaded band [from, to] while dragging to zoom.
 * Called with no column, it takes the hover off.
 * @param {HTMLCanvasElement} canvas
 * @param {{px?: number, points?: {px: number, py: number, color: string}[], band?: [number, number]}} [h]
 */
export function drawHover(canvas, h = {}) {
  const view = views.get(canvas);
  const picture = view && pictureOf(canvas);
  if (!picture) return;
  const g = canvas.getContext('2d');
  g.save();
  g.setTransform(1, 0, 0, 1, 0, 0);
  g.clearRect(0, 0, canvas.width, canvas.height);
  g.drawImage(picture, 0, 0);
  const [left, top, width, height] = view.plotArea();
  const s = canvasScale(canvas);
  if (h.band) {
    const [a, b] = [Math.max(left, Math.min(...h.band)), Math.min(left + width, Math.max(...h.band))];
    g.fillStyle = 'rgba(0, 114, 178, 0.15)';
    g.fillRect(a, top, b - a, height);
  }
  if (Number.isFinite(h.px) && h.px >= left && h.px <= left + width) {
    g.strokeStyle = 'rgba(40, 40, 40, 0.7)';
    g.lineWidth = Math.max(1, Math.round(s));
    g.setLineDash([4 * s, 3 * s]);
    g.beginPath();
    g.moveTo(Math.round(h.px) + 0.5, top);
    g.lineTo(Math.round(h.px) + 0.5, top + height);
    g.stroke();
    g.setLineDash([]);
    for (const p of h.points || []) {
      if (!(Number.isFinite(p.py) && p.py >= top - 1 && p.py <= top + height + 1)) continue;
      g.beginPath();
      g.arc(p.px, p.py, 4.5 * s, 0, 2 * Math.PI);
      g.fillStyle = p.color;
      g.fill();
      g.lineWidth = 1.5 * s;
      g.strokeStyle = '#ffffff';
      g.stroke();
    }
  }
  g.restore();
}

/** The data point at canvas pixel (px, py) of the last chart drawn there, or null outside it. */
export function plotAt(canvas, px, py) {
  const view = views.get(canvas);
  return view ? (view.toData(px, py) ?? null) : null;
}

/** `[left, top, width, height]` of the plot area of a canvas's last chart (canvas pixels), or null. */
export function plotArea(canvas) {
  const view = views.get(canvas);
  return view ? Array.from(view.plotArea()) : null;
}

/** `[x_min, x_max, y_min, y_max]` of the axes of a canvas's last chart, or null. */
export function plotRange(canvas) {
  const view = views.get(canvas);
  return view ? Array.from(view.dataRange()) : null;
}

/** The plot as an SVG document. @param {Plot} plot */
export const plotSvg = (plot, width, height) => call(() => withLineChart(plot, (chart) => chart.toSvg(width, height)));

/**
 * Draw a heat map on a canvas.
 * @param {HTMLCanvasElement} canvas
 * @param {{title: string, xName: string, yName: string, zName: string, xs: ArrayLike<number>, ys: ArrayLike<number>, z: ArrayLike<number>}} m
 */
export function drawHeatMap(canvas, m) {
  releasePlot(canvas);
  call(() => {
    const map = new wasm.HeatMap(m.title, m.xName, m.yName, m.zName, f64(m.xs), f64(m.ys), f64(m.z));
    try {
      if (m.xInteger || m.yInteger) map.setIntegerAxes(!!m.xInteger, !!m.yInteger);
      map.setScale(canvasScale(canvas));
      map.draw(canvas).free();
    } finally {
      map.free();
    }
  });
}

// ------------------------------------------------------------------ live mode

/**
 * A live run of a case (live-worker.js): it never ends; `advance` it in chunks, take its samples,
 * change its tools, hook speed and WOB between chunks. Every call throws a SolverError; `free()`
 * when done.
 */
export class LiveRun {
  /** @param {Case} c */
  constructor(c) {
    this.run = call(() => new wasm.LiveRun(c));
  }
  advance(steps) {
    call(() => this.run.advance(steps));
  }
  timeS() {
    return this.run.timeS();
  }
  takeSamples() {
    return call(() => this.run.takeSamples());
  }
  frictionProfile(bins) {
    return call(() => this.run.frictionProfile(bins));
  }
  info() {
    return call(() => this.run.info());
  }
  setTools(amplitudeN, frequencyHz) {
    call(() => this.run.setTools(amplitudeN, frequencyHz));
  }
  setToolsOn(on) {
    call(() => this.run.setToolsOn(on));
  }
  setHookSpeed(speedMs) {
    call(() => this.run.setHookSpeed(speedMs));
  }
  setWob(wobN) {
    call(() => this.run.setWob(wobN));
  }
  free() {
    try {
      this.run.free();
    } catch {
      // after a trap the instance may refuse even this; the page replaces the worker anyway
    }
  }
}
