// The Studies tab's oscillator design search: setup, runs on the pool, best design, table, chart.
import { explain, fitCanvas, PALETTE } from '../charts.js';
import { el } from '../dom.js';
import { download, fileStem } from '../exporter.js';
import { withUnits } from '../numbers.js';
import { designCsv, drawPlot, evaluateDesign, Plot, planDesign, problemsText, selectDesign } from '../solver.js';
import { formatReadout, toDisplay, unitLabel, withUnit } from '../units.js';

export class DesignStudy {
  /** @param tab the Studies tab (studies.js): inputs, pool, progress and status */
  constructor(tab) {
    this.tab = tab;
    this.values = {
      design_pressure_budget_pa: 10e6,
      design_pressure_drop_per_tool_pa: 2.5e6,
      design_endurance_limit_pa: 200e6,
      design_ultimate_strength_pa: 931e6,
      design_stress_concentration_factor: 1,
      design_counts: [1, 2, 3, 4, 5, 6],
      design_spacings_m: [300, 600],
      design_lowest_tool_above_bit_m: 300,
    };
    /** The last search: {design, result, ms, failures, caseName}, or null. */
    this.current = null;
    tab.$('design-run').addEventListener('click', () => this.run());
    tab.$('design-csv').addEventListener('click', () => this.exportCsv());
  }

  get system() {
    return this.tab.system;
  }

  renderSetup() {
    const v = this.values;
    const n = (key, label, kind, opts) =>
      this.tab.inputs.num(
        `design-${key}`,
        label,
        kind,
        () => v[`design_${key}`],
        (x) => (v[`design_${key}`] = x),
        opts,
      );
    this.perToolInput = n('pressure_drop_per_tool_pa', 'Pressure drop per tool', 'pressure', { min: 0 });
    this.perToolNote = el('p', { class: 'note', id: 'design-per-tool-note' });
    this.tab.$('design-setup').replaceChildren(
      n('pressure_budget_pa', 'Pump-pressure budget for the tools', 'pressure', { min: 0 }),
      this.perToolInput,
      this.perToolNote,
      n('endurance_limit_pa', 'Endurance limit (pipe body)', 'stress', { min: 0 }),
      n('ultimate_strength_pa', 'Ultimate tensile strength (Goodman)', 'stress', { min: 0 }),
      n('stress_concentration_factor', 'Stress concentration factor', 'ratio', { min: 1 }),
      this.tab.inputs.list(
        'design-counts',
        'Tool counts to try',
        'count',
        () => v.design_counts,
        (x) => (v.design_counts = x),
        { integer: true },
      ),
      this.tab.inputs.list(
        'design-spacings',
        'Spacings to try',
        'depth',
        () => v.design_spacings_m,
        (x) => (v.design_spacings_m = x),
      ),
      n('lowest_tool_above_bit_m', 'Lowest tool above the bit', 'depth', { min: 0 }),
    );
    this.showPressureSource();
  }

  /**
   * Tools given by their spec bring their own ΔP (the search counts it for each tool); the
   * per-tool box is then not used, so it gives way to a line saying where the figure comes from.
   */
  showPressureSource() {
    if (!this.perToolInput) return;
    const spec = this.tab.app.getCase().oscillators?.[0]?.spec;
    this.perToolInput.hidden = !!spec;
    this.perToolNote.hidden = !spec;
    this.perToolNote.textContent = spec
      ? `Pressure drop per tool: ${withUnit('pressure', this.system, spec.pressure_pulse_pa)}, the ΔP of the tools' spec (Oscillators on the Calculator tab).`
      : '';
  }

  designFile() {
    const v = this.values;
    const c = structuredClone(this.tab.app.getCase());
    // Tools given by their spec bring their own ΔP: the search counts it for each tool.
    const bySpec = !!c.oscillators?.[0]?.spec;
    return {
      schema_version: 1,
      case: c,
      pressure_budget_pa: v.design_pressure_budget_pa,
      ...(bySpec ? {} : { pressure_drop_per_tool_pa: v.design_pressure_drop_per_tool_pa }),
      endurance_limit_pa: v.design_endurance_limit_pa,
      ultimate_strength_pa: v.design_ultimate_strength_pa,
      stress_concentration_factor: v.design_stress_concentration_factor,
      counts: v.design_counts.map((x) => Math.round(x)),
      spacings_m: v.design_spacings_m,
      lowest_tool_above_bit_m: v.design_lowest_tool_above_bit_m,
    };
  }

  async run() {
    if (this.tab.blockReason()) return;
    const design = this.designFile();
    let planned;
    try {
      planned = planDesign(design);
    } catch (problems) {
      this.tab.setStatus(`The design search cannot start: ${problemsText(problems)}`);
      document.body.dataset.studyState = 'invalid';
      return;
    }
    const { designs, runs, twin_run: twinRun } = planned;
    if (!designs.length) {
      this.tab.setStatus('No design fits in the string: try fewer tools, a smaller spacing or a smaller distance above the bit.');
      document.body.dataset.studyState = 'invalid';
      return;
    }
    // The twin first: every design is judged against its string friction.
    const order = [twinRun, ...[...runs.keys()].filter((k) => k !== twinRun)];
    const designsOf = (k) => designs.filter((d) => d.run === k);
    const what = (k) =>
      k === twinRun
        ? 'the twin'
        : designsOf(k)
            .map((d) => `${d.count} tools at ${d.spacing_m} m`)
            .join(', ');
    const controller = this.tab.begin('design', `Design: ${designs.length} designs and the twin on ${this.tab.pool.size} workers`);
    let twin = null;
    const waiting = [];
    const candidates = [];
    const failures = [];
    const evaluate = (k, r) => {
      for (const d of designsOf(k)) {
        try {
          candidates.push(evaluateDesign(design, d, r, twin));
        } catch (e) {
          failures.push(problemsText(e));
        }
      }
    };
    try {
      const ms = await this.tab.runCases(
        order.map((k) => runs[k]),
        controller,
        {
          label: 'Design',
          onResult: (i, r) => {
            const k = order[i];
            // Keep only what the evaluation reads: a run's full series are large.
            const slim = {
              digest: r.digest,
              md_m: r.md_m,
              axial_force_mean_n: r.axial_force_mean_n,
              axial_force_cycle_amplitude_n: r.axial_force_cycle_amplitude_n,
            };
            if (k === twinRun) {
              twin = r.digest;
              for (const [j, s] of waiting.splice(0)) evaluate(j, s);
            }
            // A design equal to the twin (no tool fits) is judged on the twin's own run.
            if (twin) evaluate(k, slim);
            else waiting.push([k, slim]);
          },
          onError: (i, e) => failures.push(`${what(order[i])}: ${e.message}`),
        },
      );
      if (!twin) throw new Error(`the twin without oscillators did not run (${failures[0] || 'unknown'})`);
      const result = selectDesign(design, candidates);
      this.current = { design, result, ms, failures, caseName: design.case.name };
      this.render();
      const unsettled = candidates.filter((c) => c.settled === false).length;
      const drift = unsettled
        ? ` ${unsettled} of ${candidates.length} designs did not settle within their maximum duration: their figures may still be drifting.`
        : '';
      this.tab.end(
        'done',
        `Design search done: ${candidates.length} designs in ${(ms / 1000).toFixed(2)} s${failures.length ? ` (${failures.length} failed: ${failures[0]})` : ''}.${drift}`,
      );
    } catch (e) {
      this.tab.failed(e, 'design search');
    }
  }

  /** Why the best design is the best, from the trade-off curve. */
  words() {
    const { design, result } = this.current;
    const sys = this.system;
    const b = result.best;
    if (!b) {
      const c = result.curve[0];
      return `No design stays inside both limits${c ? `: even ${c.count} tool${c.count > 1 ? 's' : ''} ${!c.within_pressure ? `need ${withUnit('pressure', sys, c.pressure_pa)} against a budget of ${withUnit('pressure', sys, design.pressure_budget_pa)}` : `reach a fatigue utilisation of ${formatReadout(c.fatigue_utilisation * 100, 3)} %`}` : ''}.`;
    }
    const where = b.tool_md_m.map((x) => formatReadout(toDisplay('depth', sys, x), 5)).join(', ');
    let text =
      `Best design: ${b.count} tool${b.count > 1 ? 's' : ''}, ${withUnit('depth', sys, b.spacing_m)} apart (at ${where} ${unitLabel('depth', sys)} MD): ` +
      `friction reduction ${formatReadout(b.friction_reduction * 100, 3)} %, pump pressure ${withUnit('pressure', sys, b.pressure_pa)} of a ${withUnit('pressure', sys, design.pressure_budget_pa)} budget, ` +
      `fatigue utilisation ${formatReadout(b.fatigue_utilisation * 100, 3)} % (highest at ${withUnit('depth', sys, b.fatigue_md_m)} MD).`;
    const more = result.curve.filter((c) => c.count > b.count).sort((x, y) => x.count - y.count)[0];
    if (more) {
      if (!more.within_pressure)
        text += ` ${more.count} tools would need ${withUnit('pressure', sys, more.pressure_pa)}, over the pressure budget.`;
      else if (!more.within_fatigue)
        text += ` ${more.count} tools would take the alternating stress past the Goodman-corrected endurance limit (utilisation ${formatReadout(more.fatigue_utilisation * 100, 3)} %).`;
      else if (more.friction_reduction <= b.friction_reduction)
        text += ` More tools do not reduce the friction further (${more.count} tools: ${formatReadout(more.friction_reduction * 100, 3)} %).`;
    } else {
      text += ' It is the largest count tried; try larger counts to see where a limit binds.';
    }
    return text;
  }

  /** Every design evaluated, as CSV (the command line's layout). */
  exportCsv() {
    const D = this.current;
    if (D) download(new Blob([designCsv(D.result.candidates)], { type: 'text/csv' }), `${fileStem(D.caseName)}-designs.csv`);
  }

  render() {
    this.showPressureSource();
    const D = this.current;
    const words = this.tab.$('design-words');
    const tbody = this.tab.$('design-table');
    this.tab.$('design-csv').disabled = !D;
    if (!D) {
      words.textContent = '';
      tbody.replaceChildren();
      return;
    }
    const sys = this.system;
    words.textContent = this.words();
    const head = el(
      'tr',
      {},
      ...[
        'Tools',
        withUnits('Spacing', 'depth', sys),
        'Friction reduction (%)',
        withUnits('Pressure', 'pressure', sys),
        'Fatigue utilisation (%)',
        'Inside both limits',
      ].map((t) => el('th', { scope: 'col', text: t })),
    );
    const rows = [...D.result.candidates]
      .sort((a, b) => a.count - b.count || a.spacing_m - b.spacing_m)
      .map((c) =>
        el(
          'tr',
          { 'data-best': String(!!D.result.best && c.count === D.result.best.count && c.spacing_m === D.result.best.spacing_m) },
          el('td', { text: String(c.count) }),
          el('td', { text: formatReadout(toDisplay('depth', sys, c.spacing_m), 5) }),
          el('td', { text: formatReadout(c.friction_reduction * 100, 3) }),
          el('td', { text: formatReadout(toDisplay('pressure', sys, c.pressure_pa), 4) }),
          el('td', { text: formatReadout(c.fatigue_utilisation * 100, 3) }),
          el('td', { text: c.within_pressure && c.within_fatigue ? 'yes' : !c.within_pressure ? 'no: pressure' : 'no: fatigue' }),
        ),
      );
    tbody.replaceChildren(el('thead', {}, head), el('tbody', {}, ...rows));
    const canvas = this.tab.$('chart-design');
    if (canvas.closest('[hidden]')) return;
    fitCanvas(canvas);
    const curve = [...D.result.curve].sort((a, b) => a.count - b.count);
    const xs = new Float64Array(curve.map((c) => c.count));
    const plot = new Plot(
      'Trade-off: friction reduction and fatigue against the number of tools',
      'number of tools (best spacing of each)',
      'percent',
    );
    plot.setXInteger(true);
    if (xs.length) {
      plot.addSeries('friction reduction (%)', xs, new Float64Array(curve.map((c) => c.friction_reduction * 100)), PALETTE.with, false);
      plot.addSeries(
        'fatigue utilisation (%, 100 = limit)',
        xs,
        new Float64Array(curve.map((c) => c.fatigue_utilisation * 100)),
        PALETTE.without,
        false,
      );
      plot.addSeries('fatigue limit', new Float64Array([xs[0], xs[xs.length - 1]]), new Float64Array([100, 100]), PALETTE.grey, true);
    }
    const perTool = D.design.pressure_drop_per_tool_pa ?? D.design.case.oscillators[0].spec.pressure_pulse_pa;
    const budgetTools = D.design.pressure_budget_pa / perTool;
    plot.addMarker(budgetTools, `pressure budget: ${formatReadout(budgetTools, 3)} tools`);
    if (D.result.best) plot.addMarker(D.result.best.count, 'best');
    try {
      drawPlot(plot, canvas);
      explain(
        canvas,
        'for each number of tools (each at its best spacing), the friction reduction and the fatigue use; the best design reduces most within the pressure budget and below the fatigue limit (100 %).',
      );
      canvas.closest('figure').dataset.drawn = 'true';
    } catch (e) {
      console.error('design chart failed:', e);
    }
  }
}
