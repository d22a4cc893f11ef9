// The Paper tab: the paper's Figs. 4-21, each with its own words and SlideLab's version. One
// click sets up the case in the editor (or the paper's case and a sweep on the Studies tab) and
// runs it with the page's own machinery (runs.js, studies/sweep.js); every figure that run draws
// is then drawn here and judged against the paper's words (paper/figures.js). The judgement is
// computed from the results each time it is shown, in the chosen units.
import { buildChart, fitCanvas, PALETTE } from './charts.js';
import { el } from './dom.js';
import { show, withUnits } from './numbers.js';
import { FIGURES, keyOf, labelOf, RUNS, toolForce } from './paper/figures.js';
import * as solver from './solver.js';
import { drawPlot, Plot, problemsText } from './solver.js';
import { seriesToDisplay } from './units.js';

const VERDICT_WORDS = { agrees: 'SlideLab agrees', partly: 'SlideLab partly agrees', disagrees: 'SlideLab disagrees' };
const SWEEP_OUTPUTS = {
  mean_hook_load_n: ['mean hook load', 'force'],
  hook_load_cycle_swing_n: ['hook-load swing (mean cycle)', 'force'],
  string_avg_friction_coefficient: ['avg. friction coefficient', 'ratio'],
  friction_reduction: ['friction reduction', 'percent'],
};
/** The swept value of each sweep, its kind and its name on the chart. */
const SWEEP_AXES = {
  forms: ['force', 'sine amplitude at equal impulse (2.5–20 Hz)'],
  amplitude: ['force', 'amplitude of every tool'],
  count: ['count', 'number of tools'],
  frequency: ['frequency', 'frequency of every tool'],
};
const CURVE_COLORS = [PALETTE.with, PALETTE.without, PALETTE.green, PALETTE.pink, '#e69f00', '#56b4e9'];
const named = (name, kind, sys) => withUnits(name, kind, sys);

/** The figures and claims a run serves, in words: "Figs. 4–14", "Figs. 20–21 and Conclusion 3". */
function whichOf(key) {
  const served = FIGURES.filter((f) => f.run === key);
  const figs = served.filter((f) => f.n).map((f) => f.n);
  const parts = figs.length ? [figs.length > 1 ? `Figs. ${figs[0]}–${figs[figs.length - 1]}` : `Fig. ${figs[0]}`] : [];
  for (const f of served) if (!f.n) parts.push(labelOf(f));
  return parts.join(' and ');
}

export class PaperView {
  /**
   * @param app {{getResults(): any, getSystem(): string, studies: any,
   *   useCase(c: object, words: string): Promise<void>, runCase(): Promise<void>,
   *   busy(): string, cancel(what: 'run' | 'study'): void, showTab(id: string): void}}
   */
  constructor(app) {
    this.app = app;
    this.$ = (id) => document.getElementById(id);
    /** Per run key: the facts the figures are judged on, or null before it has run. */
    this.data = Object.fromEntries(Object.keys(RUNS).map((k) => [k, null]));
    /** Per run key: 'idle', 'running', 'done' or 'failed', and the failure's words. */
    this.runState = Object.fromEntries(Object.keys(RUNS).map((k) => [k, 'idle']));
    this.failure = {};
    this.running = null;
    this.entries = new Map();
    this.build();
    this.$('paper-run-all').addEventListener('click', () => this.runAll());
    this.$('paper-cancel').addEventListener('click', () => this.cancel());
  }

  get system() {
    return this.app.getSystem();
  }

  // -------------------------------------------------------------- the list

  build() {
    const list = this.$('paper-figures');
    for (const fig of FIGURES) {
      const key = keyOf(fig);
      const label = labelOf(fig);
      const button = el('button', { type: 'button', class: 'paper-run', text: `Run ${label}` });
      button.addEventListener('click', () => this.runKey(fig.run));
      const open = el('button', {
        type: 'button',
        class: 'linkish paper-open',
        text:
          fig.run === 'case'
            ? 'See it on the Calculator tab'
            : RUNS[fig.run].limit
              ? 'See the search on the Studies tab'
              : 'See the sweep on the Studies tab',
        hidden: true,
      });
      open.addEventListener('click', () => this.app.showTab(fig.run === 'case' ? 'tab-calc' : 'tab-studies'));
      const canvas = el('canvas', { width: '560', height: '300', role: 'img', 'aria-label': `SlideLab's version of ${label}` });
      const figure = el('figure', { class: 'chart paper-chart', hidden: true }, canvas);
      const verdict = el('p', { class: 'paper-verdict', 'aria-live': 'polite' });
      const reason = el('p', { class: 'paper-reason', hidden: true });
      const li = el(
        'li',
        { class: 'paper-fig', id: `paper-fig-${key}`, 'data-fig': key, 'data-run': fig.run },
        el(
          'div',
          { class: 'paper-text' },
          el('h3', { text: fig.n ? `Fig. ${fig.n}. ${fig.caption}` : `${label}: ${fig.caption}` }),
          el(
            'blockquote',
            { class: 'paper-quote' },
            el('p', { text: `“${fig.quote}”` }),
            el('cite', { text: `The paper, Section ${fig.section}` }),
          ),
          el('p', { class: 'paper-runs' }),
          el('div', { class: 'share-row' }, button, open),
          verdict,
          reason,
        ),
        figure,
      );
      list.append(li);
      this.entries.set(key, { fig, label, li, button, open, canvas, figure, verdict, reason, runs: li.querySelector('.paper-runs') });
    }
    this.render();
  }

  /** Words, states and buttons of every entry from what has run (charts only when shown). */
  render() {
    const sys = this.system;
    for (const { fig, label, li, button, open, verdict, reason, runs } of this.entries.values()) {
      const state = this.runState[fig.run];
      runs.replaceChildren(el('strong', { text: 'SlideLab runs ' }), `${RUNS[fig.run].what(sys)}. It compares ${fig.compares}.`);
      li.dataset.state = state;
      button.disabled = !!this.running;
      button.textContent = state === 'done' ? `Run ${label} again` : `Run ${label}`;
      open.hidden = state !== 'done';
      const data = this.data[fig.run];
      delete verdict.dataset.verdict;
      reason.hidden = true;
      if (state === 'running') verdict.textContent = 'Running…';
      else if (state === 'failed') verdict.textContent = `The run failed: ${this.failure[fig.run]}`;
      else if (!data) verdict.textContent = "Not run yet: press Run to compute SlideLab's version and compare it with the paper's words.";
      if (!data || state === 'running') continue;
      try {
        const j = fig.judge(data, sys);
        verdict.dataset.verdict = j.verdict;
        verdict.replaceChildren(el('strong', { text: `${VERDICT_WORDS[j.verdict]}: ` }), `${j.text}.`);
        if (j.reason) {
          reason.replaceChildren(el('strong', { text: 'Why they differ: ' }), j.reason);
          reason.hidden = false;
        }
      } catch (e) {
        console.error(`${label}: judging failed:`, e);
        verdict.textContent = `SlideLab could not judge this figure from the results (${e.message}).`;
      }
    }
    this.$('paper-run-all').disabled = !!this.running;
    this.$('paper-cancel').disabled = !this.running;
    if (!this.$('view-paper').hidden) this.draw();
  }

  /** Called when the tab is shown or the window resized: draw what has run. */
  shown() {
    this.render();
  }

  // -------------------------------------------------------------- running

  /** Run what a figure needs (and so every figure of that run). */
  async runKey(key) {
    if (this.running) return false;
    const busy = this.app.busy();
    if (busy) {
      this.setStatus(`${busy} Wait for it to finish, or cancel it, then press Run again.`);
      return false;
    }
    this.running = key;
    if (!this.inRunAll) this.cancelled = false;
    this.runState[key] = 'running';
    document.body.dataset.paperState = 'running';
    this.render();
    const which = whichOf(key);
    try {
      this.data[key] =
        key === 'case' ? await this.runCase(which) : RUNS[key].limit ? await this.runLimit(key, which) : await this.runSweep(key, which);
      this.runState[key] = 'done';
      this.setStatus(`Done: ${which} drawn and compared with the paper.`);
    } catch (e) {
      this.data[key] = null;
      if (this.cancelled) {
        this.runState[key] = 'idle';
        this.setStatus(`Cancelled: ${which} did not run.`);
      } else {
        this.runState[key] = 'failed';
        this.failure[key] = e?.message || problemsText(e);
        this.setStatus(`The run for ${which} failed: ${this.failure[key]}`);
      }
    } finally {
      this.running = null;
      document.body.dataset.paperState = this.cancelled ? 'cancelled' : Object.values(this.runState).includes('failed') ? 'failed' : 'done';
      this.render();
    }
    return this.runState[key] === 'done';
  }

  async runAll() {
    this.cancelled = false;
    this.inRunAll = true;
    try {
      for (const key of Object.keys(RUNS)) {
        if (this.cancelled || !(await this.runKey(key))) return;
      }
    } finally {
      this.inRunAll = false;
    }
    this.setStatus(
      "Every figure and claim has run: Figs. 4–21 and the title's, abstract's and conclusions' claims drawn and compared with the paper.",
    );
  }

  /** Stop the run going (the Calculator's or the sweep's, as Cancel there would), and Run every figure with it. */
  cancel() {
    if (!this.running) return;
    this.cancelled = true;
    this.app.cancel(this.running === 'case' ? 'run' : 'study');
  }

  setStatus(text) {
    this.$('paper-status').textContent = text;
  }

  /** fraction null: no bar (the Calculator's run shows its own in the toolbar). */
  setProgress(fraction) {
    const bar = this.$('paper-progress');
    bar.hidden = fraction === null;
    if (fraction !== null) bar.value = fraction;
  }

  /** The paper's case and its twin on the Calculator tab; the facts of Figs. 4-14. */
  async runCase(which) {
    const c = RUNS.case.caseFrom(solver.presetCase('paper'));
    await this.app.useCase(c, "the paper's case (Paper tab)");
    this.setStatus(`Running the paper's case and its twin without oscillators for ${which}…`);
    await this.app.runCase();
    const r = this.app.getResults();
    if (document.body.dataset.runState !== 'done' || !r || JSON.stringify(r.case) !== JSON.stringify(c)) {
      throw new Error(`the run did not finish (${document.body.dataset.runState || 'not started'}): see the message at the top`);
    }
    return { case: r.case, withRun: r.withRun, withoutRun: r.withoutRun, summary: r.summary };
  }

  /** A sweep of the paper's case on the Studies tab; its finished points with their summaries. */
  async runSweep(key, which) {
    const studies = this.app.studies;
    const sweep = studies.sweepStudy;
    await this.app.useCase(solver.presetCase('paper'), "the paper's case (Paper tab)");
    sweep.configure(RUNS[key].sweep);
    const study = JSON.stringify(sweep.studyFile());
    this.setStatus(`Sweeping the paper's case for ${which}…`);
    studies.onProgress = (fraction, text) => {
      this.setProgress(fraction);
      this.setStatus(`${which}: ${text}`);
    };
    try {
      await sweep.run();
    } finally {
      studies.onProgress = null;
      this.setProgress(null);
    }
    const s = sweep.current;
    if (!s?.done || JSON.stringify(s.study) !== study) {
      throw new Error(`the sweep did not finish: ${this.$('study-status').textContent || 'it could not start'}`);
    }
    const points = s.plan.map((p) => ({
      x: p.coordinates[0],
      label: p.label,
      case: p.case,
      row: p.row,
      summary: p.row ? solver.summarise(p.case, s.runs[p.run].digest, s.runs[p.twin_run].digest) : null,
    }));
    if (!points.some((p) => p.row)) throw new Error('no point of the sweep finished');
    return { points, dims: s.dims };
  }

  /**
   * The Studies tab's sliding-limit search on the paper's case (with and without its tools, one
   * worker each), at the Paper tab's settings (RUNS.limit: a coarser resolution); its result.
   */
  async runLimit(key, which) {
    const studies = this.app.studies;
    const limit = studies.limitStudy;
    const c = solver.presetCase('paper');
    await this.app.useCase(c, "the paper's case (Paper tab)");
    const settings = RUNS[key].limit;
    limit.configure({ ...settings, limit_criteria: new Set(settings.limit_criteria) });
    const before = limit.current;
    this.setStatus(
      `Searching the paper's case for its sliding limits with and without tools for ${which} (each depth tried is a full run)…`,
    );
    studies.onProgress = (fraction, text) => {
      this.setProgress(fraction);
      this.setStatus(`${which}: ${text}`);
    };
    try {
      await limit.run();
    } finally {
      studies.onProgress = null;
      this.setProgress(null);
    }
    const L = limit.current;
    if (!L || L === before || JSON.stringify(L.case) !== JSON.stringify(c)) {
      throw new Error(`the search did not finish: ${this.$('study-status').textContent || 'it could not start'}`);
    }
    return { result: L.result, settings: L.settings, case: L.case };
  }

  // -------------------------------------------------------------- drawing

  draw() {
    for (const { fig, figure, canvas } of this.entries.values()) {
      const data = this.data[fig.run];
      figure.hidden = !data || this.runState[fig.run] !== 'done';
      if (figure.hidden) {
        delete figure.dataset.drawn;
        continue;
      }
      try {
        fitCanvas(canvas);
        drawPlot(this.plotOf(fig, data), canvas);
        figure.dataset.drawn = 'true';
      } catch (e) {
        console.error(`${labelOf(fig)}: drawing failed:`, e);
        figure.dataset.drawn = 'failed';
      }
    }
  }

  plotOf(fig, data) {
    const sys = this.system;
    const ch = fig.chart;
    if (ch.kind === 'run') {
      const nearest = (xs, x) => xs.reduce((best, v, i) => (Math.abs(v - x) < Math.abs(xs[best] - x) ? i : best), 0);
      const ctx = {
        ...data,
        withoutRun: ch.twin ? data.withoutRun : null,
        system: sys,
        probe: ch.probeMd
          ? nearest(
              data.withRun.probes.map((p) => p.md_m),
              ch.probeMd,
            )
          : 0,
        snapshot: ch.snapshotTime
          ? nearest(
              data.withRun.snapshots.map((s) => s.time_s),
              ch.snapshotTime,
            )
          : 0,
        profile: null,
      };
      const { plot } = buildChart(ch.id, ctx);
      // The Calculator's zoom is its own: a figure shows the whole run, or its last cycles.
      const t = data.withRun.time_s;
      const f = data.case.oscillators[0]?.frequency_hz;
      plot.xWindow = ch.lastCycles && f ? [t[t.length - 1] - ch.lastCycles / f, t[t.length - 1]] : null;
      plot.title = `${labelOf(fig)} in SlideLab: ${plot.title}${ch.lastCycles ? ` (last ${ch.lastCycles} cycles)` : ''}`;
      return plot;
    }
    if (ch.kind === 'limit') return this.limitPlot(fig, data, sys);
    const pts = data.points.filter((p) => p.row);
    if (ch.kind === 'forms') return this.formsPlot(fig, pts, sys);
    const isForms = fig.run === 'forms';
    const [xKind, xLabel] = SWEEP_AXES[fig.run];
    const xOf = (p) => (isForms ? p.case.oscillators[0].amplitude_n : p.x);
    const sorted = [...pts].sort((a, b) => xOf(a) - xOf(b));
    const xs = Float64Array.from(sorted, (p) => show(xKind, sys, xOf(p)));
    const xName = named(xLabel, xKind, sys);
    const [, yKind] = SWEEP_OUTPUTS[ch.outputs[0]];
    const yName = ch.outputs.length > 1 ? named('hook load', yKind, sys) : named(SWEEP_OUTPUTS[ch.outputs[0]][0], yKind, sys);
    const plot = new Plot(`${labelOf(fig)} in SlideLab: ${ch.title}`, xName, yName);
    plot.setXInteger(xKind === 'count');
    ch.outputs.forEach((key, i) => {
      const [name, kind] = SWEEP_OUTPUTS[key];
      const ys = Float64Array.from(sorted, (p) => show(kind, sys, p.row[key]));
      plot.addSeries(ch.outputs.length > 1 ? name : '', xs, ys, CURVE_COLORS[i], false);
    });
    return plot;
  }

  /** The title's claim: the string's average friction coefficient at each TD the limit search
   * tried, with and without the tools, and the two limits marked. */
  limitPlot(fig, data, sys) {
    const R = data.result;
    const plot = new Plot(
      `${labelOf(fig)} in SlideLab: the depths the sliding-limit search tried`,
      named('TD tried', 'depth', sys),
      named('avg. friction coefficient', 'ratio', sys),
    );
    const curve = (tried) => {
      const t = [...tried].sort((a, b) => a.td_m - b.td_m);
      return [Float64Array.from(t, (e) => show('depth', sys, e.td_m)), Float64Array.from(t, (e) => e.friction_coefficient)];
    };
    plot.addSeries('with the tools', ...curve(R.tried), CURVE_COLORS[0], false);
    plot.addSeries('without', ...curve(R.tried_no_osc), CURVE_COLORS[1], false);
    if (Number.isFinite(R.limit_md_m)) plot.addMarker(show('depth', sys, R.limit_md_m), 'limit with');
    if (Number.isFinite(R.limit_md_no_osc_m)) plot.addMarker(show('depth', sys, R.limit_md_no_osc_m), 'limit without');
    return plot;
  }

  /** Fig. 15: each form's force over one cycle of the slowest form. */
  formsPlot(fig, pts, sys) {
    const period = 1 / Math.min(...pts.map((p) => p.case.oscillators[0].frequency_hz));
    const n = 400;
    const t = Float64Array.from({ length: n + 1 }, (_, i) => (i * period) / n);
    const plot = new Plot(`${labelOf(fig)} in SlideLab: forms of equal impulse per cycle`, 'time (s)', named('tool force', 'force', sys));
    pts.forEach((p, i) => {
      const o = p.case.oscillators[0];
      const f = seriesToDisplay(
        'force',
        sys,
        t.map((x) => toolForce(o, x)),
      );
      plot.addSeries(`sine ${o.frequency_hz} Hz`, t, f, CURVE_COLORS[i % CURVE_COLORS.length], false);
    });
    return plot;
  }
}
