// @ts-check
// The Studies tab's rig data: the broomstick chart (hook load against bit depth for a fan of
// friction factors), the hook loads the rig measured on it, the friction factors fitted to them,
// and the sliding limit's P10/P50/P90 from a friction range. The statics and the fit run in the
// page's wasm (milliseconds); the dynamic runs and the limit searches run on the Studies pool.
import { explain, fitCanvas, PALETTE } from '../charts.js';
import { el } from '../dom.js';
import { download, fileStem } from '../exporter.js';
import { withUnits } from '../numbers.js';
import {
  applyCalibration,
  assembleBroomstick,
  broomstickCsv,
  calibrateFriction,
  calibrationCsv,
  combineOdds,
  combineSlidingLimit,
  drawPlot,
  oddsCsv,
  Plot,
  parseMeasured,
  planBroomstick,
  planLimit,
  planOdds,
  problemsText,
} from '../solver.js';
import { formatReadout, seriesToDisplay, withInterval, withUnit } from '../units.js';

/** Each operation's words and colour (colour-blind safe palette). */
export const OPERATIONS = {
  pick_up: { label: 'pick-up', color: PALETTE.with },
  slack_off: { label: 'slack-off', color: PALETTE.without },
  rotating: { label: 'rotating off bottom', color: PALETTE.black },
  sliding: { label: 'sliding on bottom', color: PALETTE.grey },
};
const TOOLS_COLOR = PALETTE.green;
const OUTLIER_COLOR = PALETTE.pink;
/** Φ⁻¹(0.9)/Φ⁻¹(0.975): a 95 % half-width scaled to the P10–P50 spread of a normal. */
const P10_OF_95 = 1.2815515655446004 / 1.959963984540054;

/** A factor as the tables print it. */
const factor = (x) => (x === null || x === undefined ? '–' : x.toFixed(3));

export class RigStudy {
  /** @param {any} tab the Studies tab (studies.js): inputs, pool, progress and status */
  constructor(tab) {
    this.tab = tab;
    this.values = {
      step_m: 30,
      open: [0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4],
      cased: [0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4],
      block_weight_n: 0,
      dynamics_depths: 4,
      odds_which: 'open',
      odds_open: [0.15, 0.2, 0.3],
      odds_cased: [0.15, 0.2, 0.3],
    };
    /** The last broomstick: {broomstick, case, settings, ms}, or null. */
    this.current = null;
    /** The measured file as read: {points, problems, units}, or null. */
    this.measured = null;
    /** The last calibration: {result, case}, or null. */
    this.calibration = null;
    /** The last odds: {odds, case, ms}, or null. */
    this.odds = null;
    const $ = tab.$;
    $('rig-run').addEventListener('click', () => this.run());
    $('rig-calibrate').addEventListener('click', () => this.calibrate());
    $('rig-apply').addEventListener('click', () => this.apply());
    $('rig-csv').addEventListener('click', () => this.exportCsv());
    $('rig-cal-csv').addEventListener('click', () => this.exportCalibration());
    $('odds-run').addEventListener('click', () => this.runOdds());
    $('odds-csv').addEventListener('click', () => this.exportOdds());
    let timer = 0;
    $('rig-measured').addEventListener('input', () => {
      clearTimeout(timer);
      timer = window.setTimeout(() => this.readMeasured(), 300);
    });
    $('rig-measured-units').addEventListener('change', () => this.readMeasured());
    $('rig-measured-file').addEventListener('change', async (/** @type {Event} */ ev) => {
      const input = /** @type {HTMLInputElement} */ (ev.target);
      const file = input.files?.[0];
      if (!file) return;
      const text = await file.text();
      /** @type {HTMLTextAreaElement} */ ($('rig-measured')).value = text;
      input.value = '';
      this.readMeasured();
    });
  }

  get system() {
    return this.tab.system;
  }

  renderSetup() {
    const v = this.values;
    const inputs = this.tab.inputs;
    this.tab.$('rig-setup').replaceChildren(
      inputs.num(
        'rig-step',
        'Bit depth step',
        'depth',
        () => v.step_m,
        (x) => (v.step_m = x),
        { min: 1, title: 'The chart has a point every step from a fifth of TD to TD (a stand is about 28 m).' },
      ),
      inputs.list(
        'rig-open',
        'Open-hole factors',
        'ratio',
        () => v.open,
        (x) => (v.open = x),
        { title: 'One curve of each operation per factor.' },
      ),
      inputs.list(
        'rig-cased',
        'Cased-hole factors',
        'ratio',
        () => v.cased,
        (x) => (v.cased = x),
        { title: 'One factor for every curve, or as many as the open-hole factors (paired in order).' },
      ),
      inputs.num(
        'rig-block',
        'Block weight',
        'force',
        () => v.block_weight_n,
        (x) => (v.block_weight_n = x),
        { min: 0, title: 'Travelling block and top drive: added to every hook load, as the weight indicator reads it.' },
      ),
      inputs.num(
        'rig-dynamics',
        'Dynamic runs with the tools',
        'ratio',
        () => v.dynamics_depths,
        (x) => (v.dynamics_depths = x),
        {
          integer: true,
          min: 0,
          max: 12,
          title: 'Depths at which sliding with the oscillators is run in the dynamics (0: not drawn).',
        },
      ),
    );
    this.tab.$('odds-setup').replaceChildren(
      inputs.select(
        'odds-which',
        'Uncertain friction',
        [
          ['open', 'open hole'],
          ['cased', 'cased hole'],
          ['both', 'both, independently'],
        ],
        v.odds_which,
        (w) => (v.odds_which = w),
      ),
      inputs.list(
        'odds-open',
        'Open hole P10, P50, P90',
        'ratio',
        () => v.odds_open,
        (x) => (v.odds_open = x),
      ),
      inputs.list(
        'odds-cased',
        'Cased hole P10, P50, P90',
        'ratio',
        () => v.odds_cased,
        (x) => (v.odds_cased = x),
      ),
      this.fromCalibrationButton(),
    );
  }

  /** A button that fills the P10/P50/P90 from the last calibration's joint fit and interval. */
  fromCalibrationButton() {
    const button = el('button', { type: 'button', id: 'odds-from-fit', text: 'From the calibration' });
    button.title = 'P50 the fitted factor, P10 and P90 from its 95 % interval (as a normal).';
    button.disabled = !this.bestFit();
    button.addEventListener('click', () => {
      const fit = this.bestFit();
      if (!fit) return;
      const q = (x, hw) => [Math.max(0, x - hw * P10_OF_95), x, x + hw * P10_OF_95];
      if (fit.open_half_width !== null && fit.open_half_width !== undefined)
        this.values.odds_open = q(fit.factors.open, fit.open_half_width);
      if (fit.cased_half_width !== null && fit.cased_half_width !== undefined && fit.fitted !== 'common')
        this.values.odds_cased = q(fit.factors.cased, fit.cased_half_width);
      this.values.odds_which = fit.fitted === 'both' ? 'both' : fit.fitted === 'cased' ? 'cased' : 'open';
      this.renderSetup();
    });
    return el('div', { class: 'field' }, el('span', { class: 'label-spacer' }), button);
  }

  /** The broomstick's settings as the solver takes them. */
  settings() {
    const v = this.values;
    return {
      step_m: v.step_m,
      open_hole_factors: v.open,
      cased_hole_factors: v.cased,
      block_weight_n: v.block_weight_n,
      dynamics_depths: v.dynamics_depths,
    };
  }

  // -------------------------------------------------------------- measured

  /** Read the measured text: every bad line listed, the good ones kept; the chart redrawn. */
  readMeasured() {
    const text = /** @type {HTMLTextAreaElement} */ (this.tab.$('rig-measured')).value;
    const oilfield = /** @type {HTMLSelectElement} */ (this.tab.$('rig-measured-units')).value === 'oilfield';
    const list = this.tab.$('rig-measured-problems');
    if (!text.trim()) {
      this.measured = null;
      list.replaceChildren();
    } else {
      try {
        this.measured = parseMeasured(text, oilfield);
      } catch (e) {
        this.measured = { points: [], problems: [{ line: 0, message: problemsText(e) }], units: '' };
      }
      const m = this.measured;
      const items = m.problems.map((p) => el('li', { class: 'field-error', text: p.line ? `Line ${p.line}: ${p.message}` : p.message }));
      items.unshift(el('li', { class: 'note', text: `${m.points.length} points read (${m.units}).` }));
      list.replaceChildren(...items);
    }
    this.calibration = null;
    this.render();
  }

  // -------------------------------------------------------------- broomstick

  async run() {
    if (this.tab.blockReason()) return;
    const c = structuredClone(this.tab.app.getCase());
    const settings = this.settings();
    const controller = this.tab.begin('broomstick', 'Broomstick: the statics at every depth…');
    const t0 = performance.now();
    try {
      const plan = planBroomstick(c, settings);
      const depths = plan.dynamics_md_m;
      const points = [];
      if (depths.length) {
        let done = 0;
        const errors = [];
        this.tab.setProgress(0, `Broomstick: sliding with the tools, 0 of ${depths.length} dynamic runs done…`);
        await this.tab.pool.map(depths, (w, d) => w.broomstickPoint(c, d, settings.block_weight_n, { signal: controller.signal }), {
          signal: controller.signal,
          onResult: (i, r) => {
            points[i] = r;
            done++;
            this.tab.setProgress(
              done / depths.length,
              `Broomstick: sliding with the tools, ${done} of ${depths.length} dynamic runs done…`,
            );
          },
          onError: (_i, e) => errors.push(e),
        });
        if (errors.length) throw errors[0];
      }
      const broomstick = assembleBroomstick(c, settings, plan.bit_md_m, plan.curves, points);
      const ms = performance.now() - t0;
      this.current = { broomstick, case: c, settings, ms };
      this.render();
      this.tab.end(
        'done',
        `Broomstick drawn in ${(ms / 1000).toFixed(2)} s (${plan.bit_md_m.length} depths, ${depths.length} dynamic runs).`,
      );
    } catch (e) {
      this.tab.failed(e, 'broomstick');
    }
  }

  exportCsv() {
    const B = this.current;
    if (B) download(new Blob([broomstickCsv(B.broomstick)], { type: 'text/csv' }), `${fileStem(B.case.name)}-broomstick.csv`);
  }

  // -------------------------------------------------------------- calibration

  calibrate() {
    if (this.tab.blockReason()) return;
    if (!this.measured) this.readMeasured();
    const m = this.measured;
    if (!m?.points.length) {
      this.tab.setStatus('Paste or load measured hook loads first (bit MD, hook load, operation).');
      return;
    }
    const c = structuredClone(this.tab.app.getCase());
    try {
      const t0 = performance.now();
      const result = calibrateFriction(c, m.points, { block_weight_n: this.values.block_weight_n });
      this.calibration = { result, case: c };
      this.render();
      this.renderSetup();
      this.tab.setStatus(`Friction fitted to ${m.points.length} points in ${formatReadout(performance.now() - t0, 3)} ms.`);
    } catch (e) {
      this.calibration = null;
      this.render();
      this.tab.setStatus(`The fit failed: ${problemsText(e)}`);
    }
  }

  /** The fit the case takes: the joint one, else the only one. */
  bestFit() {
    const r = this.calibration?.result;
    return r ? (r.joint ?? r.per_operation[0] ?? null) : null;
  }

  apply() {
    const fit = this.bestFit();
    if (!fit) return;
    const before = this.tab.app.getCase();
    const next = applyCalibration(before, fit.factors, fit.fitted);
    const what =
      fit.fitted === 'both'
        ? `cased hole ${factor(fit.factors.cased)}, open hole ${factor(fit.factors.open)}`
        : fit.fitted === 'cased'
          ? `cased hole ${factor(fit.factors.cased)}`
          : `${fit.fitted === 'common' ? 'every section' : 'open hole'} ${factor(fit.factors.open)}`;
    this.tab.app.applyEdit(next, `The fitted friction factors (μd: ${what}; each μs keeps its section's μs/μd) are in the case.`);
  }

  exportCalibration() {
    const C = this.calibration;
    if (C) download(new Blob([calibrationCsv(C.result)], { type: 'text/csv' }), `${fileStem(C.case.name)}-calibration.csv`);
  }

  // -------------------------------------------------------------- odds

  oddsSettings() {
    const v = this.values;
    const q = ([p10, p50, p90]) => ({ p10, p50, p90 });
    return {
      open_hole: v.odds_which !== 'cased' ? q(v.odds_open) : null,
      cased_hole: v.odds_which !== 'open' ? q(v.odds_cased) : null,
      limit: this.tab.limitStudy.settings(),
    };
  }

  async runOdds() {
    if (this.tab.blockReason()) return;
    const c = structuredClone(this.tab.app.getCase());
    const settings = this.oddsSettings();
    for (const [name, q] of [
      ['Open hole', settings.open_hole],
      ['Cased hole', settings.cased_hole],
    ]) {
      if (q && !(Number.isFinite(q.p90) && Number.isFinite(q.p10))) {
        this.tab.setStatus(`${name} P10, P50, P90: give three factors.`);
        return;
      }
    }
    let plan;
    try {
      plan = planOdds(c, settings);
    } catch (e) {
      this.tab.setStatus(`The odds cannot start: ${problemsText(e)}`);
      return;
    }
    const searches = plan.cases.flatMap((nc) => planLimit(nc).runs);
    const controller = this.tab.begin('odds', `Limit odds: ${searches.length} sliding-limit searches…`);
    const t0 = performance.now();
    const found = new Array(searches.length);
    const errors = [];
    let done = 0;
    try {
      this.tab.setProgress(0, `Limit odds: 0 of ${searches.length} searches done…`);
      await this.tab.pool.map(searches, (w, x) => w.limit(x, settings.limit, { signal: controller.signal }), {
        signal: controller.signal,
        onResult: (i, r) => {
          found[i] = r;
          done++;
          this.tab.setProgress(done / searches.length, `Limit odds: ${done} of ${searches.length} searches done…`);
        },
        onError: (_i, e) => errors.push(e),
      });
      if (errors.length) throw errors[0];
      const results = plan.cases.map((_, k) => combineSlidingLimit(found[2 * k], found[2 * k + 1], settings.limit));
      const odds = combineOdds(plan, results, settings);
      const ms = performance.now() - t0;
      this.odds = { odds, case: c, ms };
      this.render();
      this.tab.end('done', `Limit odds found in ${(ms / 1000).toFixed(1)} s (${searches.length} searches).`);
    } catch (e) {
      this.tab.failed(e, 'limit odds');
    }
  }

  exportOdds() {
    const O = this.odds;
    if (O) download(new Blob([oddsCsv(O.odds)], { type: 'text/csv' }), `${fileStem(O.case.name)}-limit-odds.csv`);
  }

  // -------------------------------------------------------------- drawing

  render() {
    const $ = this.tab.$;
    $('rig-csv').disabled = !this.current;
    $('rig-cal-csv').disabled = !this.calibration;
    $('rig-apply').disabled = !this.bestFit();
    $('odds-csv').disabled = !this.odds;
    this.drawBroomstick();
    this.renderCalibration();
    this.renderOdds();
  }

  drawBroomstick() {
    const canvas = /** @type {HTMLCanvasElement} */ (this.tab.$('chart-broomstick'));
    const note = this.tab.$('broomstick-note');
    const B = this.current?.broomstick;
    if (!B || canvas.closest('[hidden]')) {
      if (!B) note.textContent = 'Draw the broomstick to see the case’s hook loads against bit depth.';
      return;
    }
    const sys = this.system;
    const depth = seriesToDisplay('depth', sys, B.bit_md_m);
    // A hook load far below zero is a string the hook would have to push in with a force no rig
    // has (compression growing towards lock-up): drawn down to a quarter of the heaviest
    // rotating weight below zero, and said so.
    const rotating = B.curves.find((c) => c.operation === 'rotating');
    const heaviest = Math.max(...B.curves.flatMap((c) => c.hook_load_n).filter((x) => x !== null), 0);
    const floor = -0.25 * Math.max(...(rotating?.hook_load_n ?? []).filter((x) => x !== null), heaviest / 2, 1);
    let clipped = false;
    const load = (/** @type {(number|null)[]} */ v) =>
      seriesToDisplay(
        'force',
        sys,
        Float64Array.from(v, (x) => {
          if (x === null) return Number.NaN;
          if (x < floor) {
            clipped = true;
            return Number.NaN;
          }
          return x;
        }),
      );
    const plot = new Plot(
      'Broomstick: hook load against bit depth',
      withUnits('hook load', 'force', sys),
      withUnits('bit MD', 'depth', sys),
    );
    plot.setYReversed(true);
    const named = new Set();
    for (const curve of B.curves) {
      const look = OPERATIONS[curve.operation];
      const fan = B.curves.filter((c) => c.operation === curve.operation && c.factors).map((c) => c.factors.open);
      let name = '';
      if (!named.has(curve.operation)) {
        named.add(curve.operation);
        name = fan.length > 1 ? `${look.label}, factors ${factor(Math.min(...fan))}–${factor(Math.max(...fan))}` : look.label;
      }
      plot.addSeries(name, load(curve.hook_load_n), depth, look.color, curve.operation === 'sliding');
    }
    if (B.with_tools) {
      plot.addSeries('sliding with the tools', load(B.with_tools.hook_load_n), depth, TOOLS_COLOR);
      const runs = B.with_tools.runs;
      plot.addPoints(
        'dynamic runs with the tools',
        load(runs.map((r) => r.hook_load_n)),
        seriesToDisplay(
          'depth',
          sys,
          runs.map((r) => r.bit_md_m),
        ),
        TOOLS_COLOR,
      );
    }
    const points = this.measured?.points ?? [];
    for (const [op, look] of Object.entries(OPERATIONS)) {
      const mine = points.filter((p) => p.operation === op);
      if (!mine.length) continue;
      // The chart's block weight in place of each reading's own.
      const shifted = mine.map((p) => p.hook_load_n - (p.block_weight_n ?? B.block_weight_n) + B.block_weight_n);
      plot.addPoints(
        `measured ${look.label}`,
        seriesToDisplay('force', sys, shifted),
        seriesToDisplay(
          'depth',
          sys,
          mine.map((p) => p.bit_md_m),
        ),
        look.color,
      );
    }
    fitCanvas(canvas);
    try {
      drawPlot(plot, canvas);
      explain(
        canvas,
        'each fan of curves runs from the lowest friction factor (nearest the rotating weight) to the highest; pick-up above rotating, slack-off and sliding on bottom below. Measured readings are dots in their operation’s colour: where they fall in the fan is the friction the well shows.',
      );
      /** @type {HTMLElement} */ (canvas.closest('figure')).dataset.drawn = 'true';
    } catch (e) {
      console.error('broomstick chart failed:', e);
    }
    const shoe = B.shoe_md_m === null || B.shoe_md_m === undefined ? '' : ` Casing to ${withUnit('depth', sys, B.shoe_md_m, 5)} MD.`;
    const cut = clipped
      ? ` Hook loads below ${withUnit('force', sys, floor, 3)} are not drawn: there the hook would have to push the string in, and it locks up as the compression grows.`
      : '';
    note.textContent = `${B.notes.join(' ')}${shoe}${cut}`;
  }

  renderCalibration() {
    const table = this.tab.$('rig-fits');
    const words = this.tab.$('rig-words');
    const resFig = /** @type {HTMLElement} */ (this.tab.$('chart-residuals').closest('figure'));
    const C = this.calibration?.result;
    if (!C) {
      table.replaceChildren();
      words.textContent = '';
      resFig.hidden = true;
      return;
    }
    const sys = this.system;
    const ops = (list) => list.map((o) => OPERATIONS[o]?.label ?? o).join(' + ');
    const withHw = (x, hw) => (hw === null || hw === undefined ? factor(x) : `${factor(x)} ± ${factor(hw)}`);
    const head = el(
      'tr',
      {},
      ...['Fit', 'Factors fitted', 'Cased hole', 'Open hole', 'Points', 'RMS residual', ''].map((t) => el('th', { scope: 'col', text: t })),
    );
    const rows = [...C.per_operation, ...(C.joint ? [C.joint] : [])].map((f) =>
      el(
        'tr',
        { 'data-fit': f.operations.join('+') },
        el('th', { scope: 'row', text: f === C.joint ? `joint (${ops(f.operations)})` : ops(f.operations) }),
        el('td', {
          text: { both: 'cased and open', cased: 'cased only', open: 'open only', common: 'one for both' }[f.fitted] ?? f.fitted,
        }),
        el('td', { text: f.fitted === 'open' ? `${factor(f.factors.cased)} (case)` : withHw(f.factors.cased, f.cased_half_width) }),
        el('td', { text: f.fitted === 'cased' ? `${factor(f.factors.open)} (case)` : withHw(f.factors.open, f.open_half_width) }),
        el('td', { text: String(f.points) }),
        el('td', { text: withUnit('force', sys, f.rms_n, 3) }),
        el('td', { text: f.hides_disagreement ? 'hides a disagreement (see below)' : '' }),
      ),
    );
    table.replaceChildren(
      el('caption', {
        text: 'Friction factors fitted to the measured hook loads by least squares on the soft-string statics, each with its 95 % interval',
      }),
      el('thead', {}, head),
      el('tbody', {}, ...rows),
    );
    const outliers = C.residuals.filter((r) => r.outlier).map((r) => r.line);
    let text = C.findings.join(' ');
    if (C.rotating_mean_residual_n !== null && C.rotating_mean_residual_n !== undefined)
      text += ` Rotating readings (no friction) sit ${withUnit('force', sys, C.rotating_mean_residual_n, 3)} from the model on average: a check of the weights (block, mud, string).`;
    if (outliers.length) text += ` Outliers: lines ${outliers.join(', ')}.`;
    words.textContent = text.trim() || 'The fits agree within their intervals; no outliers.';
    this.drawResiduals(C);
  }

  drawResiduals(C) {
    const canvas = /** @type {HTMLCanvasElement} */ (this.tab.$('chart-residuals'));
    const fig = /** @type {HTMLElement} */ (canvas.closest('figure'));
    fig.hidden = false;
    if (canvas.closest('[hidden]')) return;
    const sys = this.system;
    const plot = new Plot(
      'Residuals of the fit (measured − model)',
      withUnits('bit MD', 'depth', sys),
      withUnits('residual', 'force', sys),
    );
    for (const [op, look] of Object.entries(OPERATIONS)) {
      const mine = C.residuals.filter((r) => r.operation === op && r.residual_n !== null && !r.outlier);
      if (!mine.length) continue;
      plot.addPoints(
        look.label,
        seriesToDisplay(
          'depth',
          sys,
          mine.map((r) => r.bit_md_m),
        ),
        seriesToDisplay(
          'force',
          sys,
          mine.map((r) => r.residual_n),
        ),
        look.color,
      );
    }
    const out = C.residuals.filter((r) => r.outlier && r.residual_n !== null);
    if (out.length)
      plot.addPoints(
        'outliers (kept in the fit)',
        seriesToDisplay(
          'depth',
          sys,
          out.map((r) => r.bit_md_m),
        ),
        seriesToDisplay(
          'force',
          sys,
          out.map((r) => r.residual_n),
        ),
        OUTLIER_COLOR,
      );
    fitCanvas(canvas);
    try {
      drawPlot(plot, canvas);
      explain(
        canvas,
        'each measured reading less the model’s hook load at the fitted factors; a trend with depth means one factor does not describe the whole hole.',
      );
      fig.dataset.drawn = 'true';
    } catch (e) {
      console.error('residual chart failed:', e);
    }
  }

  renderOdds() {
    const table = this.tab.$('odds-table');
    const words = this.tab.$('odds-words');
    const O = this.odds?.odds;
    if (!O) {
      table.replaceChildren();
      words.textContent = '';
      return;
    }
    const sys = this.system;
    const cell = (x, sampling, search) => {
      if (x === null || x === undefined) return '–';
      const hw = Math.hypot(sampling || 0, search || 0);
      return withInterval('depth', sys, x, hw);
    };
    const head = el('tr', {}, ...['', 'P10 (deeper 9 times in 10)', 'P50', 'P90'].map((t) => el('th', { scope: 'col', text: t })));
    const row = (label, q, key) =>
      el(
        'tr',
        { 'data-odds': key },
        el('th', { scope: 'row', text: label }),
        el('td', { text: cell(q.p10_m, q.sampling_m[0], q.search_m) }),
        el('td', { text: cell(q.p50_m, q.sampling_m[1], q.search_m) }),
        el('td', { text: cell(q.p90_m, q.sampling_m[2], q.search_m) }),
      );
    table.replaceChildren(
      el('caption', {
        text: 'The sliding limit (MD) as P10/P50/P90 of the friction range; each ± the 95 % search interval of the limits it rests on, and the sampling interval where sampled',
      }),
      el('thead', {}, head),
      el(
        'tbody',
        {},
        row('Limit with oscillators', O.with_tools, 'with'),
        row('Limit without', O.without_tools, 'without'),
        row('Extension the oscillators buy', O.extension, 'extension'),
      ),
    );
    const frictions = O.nodes
      .map((n, k) => {
        const at = O.limits_m[k];
        const none = O.limits_no_osc_m[k];
        const f = `cased ${factor(n.factors.cased)}, open ${factor(n.factors.open)}`;
        const d = (x) => (x === null || x === undefined ? 'none found' : withUnit('depth', sys, x, 5));
        return `${f}: ${d(at)} with, ${d(none)} without`;
      })
      .join('; ');
    words.textContent = `${O.notes.join(' ')} Searched: ${frictions}.`;
  }

  /** Called when the tab is shown or the window resized. */
  shown() {
    this.drawBroomstick();
    if (this.calibration) this.drawResiduals(this.calibration.result);
  }
}
