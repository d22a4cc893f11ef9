// The Studies tab's sliding-limit search: criteria, settings, the two searches, result, buckling.
// The search runs with and without oscillators in two workers; the result is shown in words and a
// table, with the buckling check along the string.
import { explain, fitCanvas, PALETTE } from '../charts.js';
import { el } from '../dom.js';
import { download, fileStem } from '../exporter.js';
import { withUnits } from '../numbers.js';
import { bucklingLimits, combineSlidingLimit, drawPlot, limitCsv, Plot, planLimit, problemsText } from '../solver.js';
import { formatReadout, fromDisplay, seriesToDisplay, toDisplay, withInterval, withUnit } from '../units.js';

/** The sliding-limit criteria, in the solver's order (`ALL_CRITERIA` of src/study/limit.rs). */
export const CRITERIA = {
  hook_load: { label: 'hook load above the minimum', short: 'Hook load' },
  sliding_to_bottom: { label: 'the bit follows the hook (sliding to bottom)', short: 'Sliding to bottom' },
  lockup: { label: 'no helical buckling in inclined hole (lock-up)', short: 'Lock-up' },
  vertical_buckling: { label: 'no helical buckling in near-vertical hole', short: 'Vertical buckling' },
};
export const ALL_CRITERIA = Object.keys(CRITERIA);
export const DEFAULT_CRITERIA = ['hook_load', 'sliding_to_bottom', 'lockup'];

export class LimitStudy {
  /** @param tab the Studies tab (studies.js): inputs, pool, progress and status */
  constructor(tab) {
    this.tab = tab;
    this.values = {
      limit_min_hook_load_n: 0,
      limit_tolerance_m: 10,
      limit_max_md_m: 12000,
      limit_basis: 'mean',
      limit_min_bit_speed_fraction: 0.9,
      limit_criteria: new Set(DEFAULT_CRITERIA),
    };
    /** The last search: {result, with, without, settings, case, ms}, or null. */
    this.current = null;
    tab.$('limit-run').addEventListener('click', () => this.run());
    tab.$('limit-csv').addEventListener('click', () => this.exportCsv());
  }

  get system() {
    return this.tab.system;
  }

  /** Set some of the search's settings (the Paper tab's), shown in the setup as if typed. */
  configure(values) {
    Object.assign(this.values, values);
    this.renderSetup();
  }

  renderSetup() {
    const v = this.values;
    this.tab.$('limit-setup').replaceChildren(
      this.tab.inputs.num(
        'limit-min-hook',
        'Minimum hook load',
        'force',
        () => v.limit_min_hook_load_n,
        (x) => (v.limit_min_hook_load_n = x),
        { title: 'The string slides while the hook load stays at or above this.' },
      ),
      this.tab.inputs.select(
        'limit-basis',
        'Judged on',
        [
          ['mean', 'window means (slides on average)'],
          ['envelope', 'extremes of the vibration'],
        ],
        v.limit_basis,
        (b) => (v.limit_basis = b),
      ),
      this.tab.inputs.num(
        'limit-tolerance',
        'Resolution',
        'depth',
        () => v.limit_tolerance_m,
        (x) => (v.limit_tolerance_m = x),
        { min: 0.001 },
      ),
      this.tab.inputs.num(
        'limit-max-md',
        'Deepest TD searched',
        'depth',
        () => v.limit_max_md_m,
        (x) => (v.limit_max_md_m = x),
        { min: 0 },
      ),
      this.tab.inputs.num(
        'limit-bit-speed',
        'Bit speed at least',
        'percent',
        () => v.limit_min_bit_speed_fraction,
        (x) => (v.limit_min_bit_speed_fraction = x),
        {
          min: 0,
          max: 100,
          title: "Sliding to bottom: the bit must advance at least this share of the hook's advance over the analysis window.",
        },
      ),
      this.criteriaInput(),
    );
  }

  /** Checkboxes: which criteria decide the limit (the others are searched as advice). */
  criteriaInput() {
    const v = this.values;
    const box = el(
      'fieldset',
      { class: 'limit-criteria-choice', id: 'study-limit-criteria' },
      el('legend', { text: 'Criteria that govern (the others are reported as advice)' }),
    );
    const error = el('span', { class: 'field-error', id: 'study-limit-criteria-err', 'aria-live': 'polite' });
    box.setAttribute('aria-describedby', error.id);
    const check = () =>
      this.tab.inputs.setError('limit-criteria', box, error, v.limit_criteria.size ? '' : 'select at least one criterion');
    for (const name of ALL_CRITERIA) {
      const cb = el('input', { type: 'checkbox', value: name, id: `study-limit-criterion-${name}` });
      cb.checked = v.limit_criteria.has(name);
      cb.addEventListener('change', () => {
        if (cb.checked) v.limit_criteria.add(name);
        else v.limit_criteria.delete(name);
        check();
      });
      box.append(el('label', { class: 'inline', for: cb.id }, cb, ` ${CRITERIA[name].label}`));
    }
    box.append(error);
    if (!v.limit_criteria.size) check();
    return box;
  }

  /** The limit settings of the setup, as `searchSlidingLimit` and `combineSlidingLimit` take them. */
  settings() {
    const v = this.values;
    return {
      min_hook_load_n: v.limit_min_hook_load_n,
      basis: v.limit_basis,
      tolerance_m: v.limit_tolerance_m,
      max_md_m: v.limit_max_md_m,
      min_bit_speed_fraction: v.limit_min_bit_speed_fraction,
      criteria: ALL_CRITERIA.filter((c) => v.limit_criteria.has(c)),
    };
  }

  async run() {
    if (this.tab.blockReason()) return;
    const c = structuredClone(this.tab.app.getCase());
    const settings = this.settings();
    const controller = this.tab.begin('limit', 'Sliding limit: searching with and without oscillators (each depth tried is a full run)…');
    this.tab.setProgress(null, 'Sliding limit: searching with and without oscillators…');
    const found = [null, null];
    const errors = [];
    const t0 = performance.now();
    try {
      // The case as it is and its twin without oscillators, one search in each of two workers.
      const { runs } = planLimit(c);
      await this.tab.pool.map(runs, (w, x) => w.limit(x, settings, { signal: controller.signal }), {
        signal: controller.signal,
        onResult: (i, r) => {
          found[i] = r;
          this.tab.setProgress(null, `Sliding limit: ${i === 0 ? 'with' : 'without'} oscillators found; searching the other…`);
        },
        onError: (i, e) => errors.push(new Error(this.errorText(e, i))),
      });
      if (errors.length) throw errors[0];
      const ms = performance.now() - t0;
      const result = combineSlidingLimit(found[0], found[1], settings);
      this.current = { result, with: found[0], without: found[1], settings, case: c, ms };
      this.render();
      this.tab.end(
        'done',
        `Sliding limit found in ${(ms / 1000).toFixed(2)} s (${result.tried.length} + ${result.tried_no_osc.length} depths tried).`,
      );
    } catch (e) {
      this.tab.failed(e, 'sliding-limit search');
    }
  }

  /** A search's failure in words: a depth that could not be judged says which and why. */
  errorText(e, i) {
    const which = i === 0 ? 'with oscillators' : 'without oscillators';
    if (e && (e.kind === 'invalid' || e.kind === 'diverged') && Number.isFinite(e.td_m)) {
      const at = `at TD ${withUnit('depth', this.system, e.td_m, 6)}`;
      if (e.kind === 'invalid') return `${which}, ${at} the case is not valid: ${e.fields?.length ? problemsText(e.fields) : e.message}`;
      return `${which}, ${at} ${String(e.message).replace(/^at TD \S+ m /, '')}`;
    }
    return `${which}: ${problemsText(e)}`;
  }

  /** What a criterion failing means, in plain words. */
  criterionFails(name, R) {
    const sys = this.system;
    const envelope = R.basis === 'envelope';
    const deg = formatReadout(R.lockup_min_inclination_deg, 3);
    switch (name) {
      case 'hook_load':
        return `the ${envelope ? 'lowest' : 'mean'} hook load falls below the minimum of ${withUnit('force', sys, R.min_hook_load_n)}`;
      case 'sliding_to_bottom':
        return `the bit advances less than ${formatReadout(R.min_bit_speed_fraction * 100, 3)} % of the hook's advance (the string no longer slides to bottom)`;
      case 'lockup':
        return `the ${envelope ? 'peak' : 'mean'} compression exceeds the helical buckling load in hole inclined more than ${deg}° (lock-up)`;
      case 'vertical_buckling':
        return `the ${envelope ? 'peak' : 'mean'} compression exceeds the helical buckling load in near-vertical hole (${deg}° or less)`;
      default:
        return String(name).replace(/_/g, ' ');
    }
  }

  /** Where along the string a criterion binds. */
  bindsWhere(name, md) {
    if (name === 'hook_load') return 'at the hook';
    if (name === 'sliding_to_bottom') return 'at the bit';
    // To the metre: a node's position, known to the grid's step.
    return md === null || md === undefined ? '' : `at ${withUnit('depth', this.system, md, 3)} MD`;
  }

  /** A criterion's limit cell: the depth, or its bound in words. */
  boundText(bound, limit, firstFails, uncertainty) {
    const sys = this.system;
    if (bound === 'deepest') return `holds to the deepest TD searched (${withUnit('depth', sys, this.current.settings.max_md_m, 5)})`;
    if (bound === 'shallowest')
      return `fails even at the shallowest TD${firstFails != null ? ` (${withUnit('depth', sys, firstFails, 3)})` : ''}`;
    if (bound === 'not_applicable') return 'does not apply';
    if (bound === 'unsteady')
      return `no limit: on the case grid its margin does not fall steadily near where it failed on a grid 4 times coarser${firstFails != null ? ` (TD ${withUnit('depth', sys, firstFails, 3)})` : ''}`;
    if (bound === 'past_limit')
      return firstFails != null
        ? `fails only past the governing limit (from TD ${withUnit('depth', sys, firstFails, 3)} on a grid 4 times coarser, not refined: the string no longer slides there)`
        : 'holds past the governing limit (not searched deeper)';
    return limit === null || limit === undefined ? '–' : withInterval('depth', sys, limit, uncertainty);
  }

  /** How a criterion's limit was found, in words. */
  foundText(fit, grid, bound) {
    if (!fit) return bound ? '–' : 'bracket on the case grid (the margin does not fall steadily)';
    const shift =
      grid === null || grid === undefined ? '' : `, ${withUnit('depth', this.system, Math.abs(grid), 2)} from the coarse grid's`;
    return `line through ${fit.runs} runs on the case grid${shift}`;
  }

  /** Where a criterion binds and from which TD it fails ('–' if it never does). */
  bindsText(name, bindsAt, firstFails) {
    if (firstFails === null || firstFails === undefined) return '–';
    return `${this.bindsWhere(name, bindsAt)}, from TD ${withUnit('depth', this.system, firstFails, 3)}`;
  }

  /** One search's outcome in words ("slides to …; just deeper …"). */
  outcomeWords(R, noOsc) {
    const sys = this.system;
    const limit = noOsc ? R.limit_md_no_osc_m : R.limit_md_m;
    const g = noOsc ? R.governing_no_osc : R.governing;
    const gmd = noOsc ? R.governing_md_no_osc_m : R.governing_md_m;
    if (!g) {
      return limit === null || limit === undefined
        ? 'no depth searched satisfies every selected criterion'
        : `slides to ${withUnit('depth', sys, limit, 5)} MD: no selected criterion fails down to the deepest TD searched`;
    }
    const where = this.bindsWhere(g, gmd);
    const cr = R.criteria[g];
    if (limit === null || limit === undefined) {
      const shallowest = noOsc ? cr.first_fails_md_no_osc_m : cr.first_fails_md_m;
      return `does not slide even at the shallowest TD searched (${withUnit('depth', sys, shallowest, 3)}): ${this.criterionFails(g, R)}${g === 'lockup' || g === 'vertical_buckling' ? ` ${where}` : ''}`;
    }
    const hw = noOsc ? R.limit_uncertainty_no_osc_m : R.limit_uncertainty_m;
    return `slides to ${withInterval('depth', sys, limit, hw)} MD (95 % interval); deeper, ${this.criterionFails(g, R)}${g === 'lockup' || g === 'vertical_buckling' ? ` ${where}` : ''}`;
  }

  /** The limit table as CSV (the command line's layout). */
  exportCsv() {
    const L = this.current;
    if (L) download(new Blob([limitCsv(L.result)], { type: 'text/csv' }), `${fileStem(L.case.name)}-sliding-limit.csv`);
  }

  render() {
    const dl = this.tab.$('limit-result');
    const words = this.tab.$('limit-words');
    const table = this.tab.$('limit-criteria');
    const L = this.current;
    this.tab.$('limit-csv').disabled = !L;
    if (!L) {
      dl.replaceChildren();
      words.textContent = '';
      table.replaceChildren();
      return;
    }
    const R = L.result;
    const sys = this.system;
    const md = (x, hw) =>
      x === null || x === undefined ? 'does not slide at the shallowest TD' : `${withInterval('depth', sys, x, hw)} MD`;
    const ext = R.extension_m;
    const governing = (g, gmd) => (g ? `${CRITERIA[g]?.short ?? g}, ${this.bindsWhere(g, gmd)}` : 'none within the search');
    const unsettled = R.unsettled_td_m.length + R.unsettled_td_no_osc_m.length;
    const tried = R.tried.length + R.tried_no_osc.length;
    const rows = [
      ['Limit with oscillators', md(R.limit_md_m, R.limit_uncertainty_m)],
      ['Limit without oscillators', md(R.limit_md_no_osc_m, R.limit_uncertainty_no_osc_m)],
      [
        'Extension the oscillators buy',
        ext === null || ext === undefined ? '–' : withInterval('depth', sys, ext, R.extension_uncertainty_m),
      ],
      ['Governing (with)', governing(R.governing, R.governing_md_m)],
      ['Governing (without)', governing(R.governing_no_osc, R.governing_md_no_osc_m)],
      [
        'Depths tried (with + without)',
        `${R.tried.length} + ${R.tried_no_osc.length}, the work of ${formatReadout(R.run_equivalents + R.run_equivalents_no_osc, 3)} runs of the case${unsettled ? ` (${unsettled} unsettled)` : ''}`,
      ],
    ];
    dl.replaceChildren(...rows.map(([k, v]) => el('div', { 'data-key': k }, el('dt', { text: k }), el('dd', { text: v }))));

    // One row per criterion, with and without the tools.
    const head = el(
      'tr',
      {},
      ...[
        'Criterion',
        'Role',
        'Limit with oscillators',
        'Limit without',
        'Binds with oscillators',
        'Binds without',
        'Found by (with / without)',
      ].map((t) => el('th', { scope: 'col', text: t })),
    );
    const body = el('tbody');
    for (const name of ALL_CRITERIA) {
      const c = R.criteria[name];
      if (!c) continue;
      const governs = [R.governing === name ? 'with' : null, R.governing_no_osc === name ? 'without' : null].filter(Boolean);
      const role = c.selected ? `selected${governs.length ? `: governs ${governs.join(' and ')}` : ''}` : 'advice';
      const found = `${this.foundText(c.fit, c.grid_shift_m, c.bound)} / ${this.foundText(c.fit_no_osc, c.grid_shift_no_osc_m, c.bound_no_osc)}`;
      body.append(
        el(
          'tr',
          { 'data-criterion': name, 'data-selected': String(c.selected), 'data-governs': String(governs.length > 0) },
          el('th', { scope: 'row', text: CRITERIA[name]?.label ?? name, title: `Fails when ${this.criterionFails(name, R)}.` }),
          el('td', { text: role }),
          el('td', { text: this.boundText(c.bound, c.limit_md_m, c.first_fails_md_m, c.uncertainty_m) }),
          el('td', { text: this.boundText(c.bound_no_osc, c.limit_md_no_osc_m, c.first_fails_md_no_osc_m, c.uncertainty_no_osc_m) }),
          el('td', { text: this.bindsText(name, c.binds_at_md_m, c.first_fails_md_m) }),
          el('td', { text: this.bindsText(name, c.binds_at_md_no_osc_m, c.first_fails_md_no_osc_m) }),
          el('td', { text: found }),
        ),
      );
    }
    const basis = R.basis === 'envelope' ? 'extremes of the vibration' : 'window means';
    table.replaceChildren(
      el('caption', {
        text: `Sliding limit by criterion, judged on the ${basis}: the TD where each criterion's margin crosses zero, from a straight line fitted through the runs around it on the case's own grid, with its 95 % interval (the runs' scatter, stick-slip included, and a third of the shift from a grid 4 times coarser); where it binds; and how it was found`,
      }),
      el('thead', {}, head),
      body,
    );

    // In words: what governs with and without, the extension, advice and unsettled runs.
    const name = L.case.name ? `"${L.case.name}"` : 'the case';
    let text = `With its oscillators, ${name} ${this.outcomeWords(R, false)}. Without them it ${this.outcomeWords(R, true)}.`;
    if (ext !== null && ext !== undefined) {
      const both = !R.governing && !R.governing_no_osc;
      if (both) text += ' Both reach the deepest TD searched: search deeper to see how far the oscillators extend the limit.';
      else if (ext > 0)
        text += ` The oscillators extend the slidable depth by ${withInterval('depth', sys, ext, R.extension_uncertainty_m)}.`;
      else if (ext < 0)
        text += ` With the oscillators the limit is ${withInterval('depth', sys, -ext, R.extension_uncertainty_m)} shallower.`;
      else text += ' The oscillators do not move the limit.';
    }
    // Advice: a criterion not selected to govern that fails shallower than the limit.
    for (const n of ALL_CRITERIA) {
      const c = R.criteria[n];
      if (!c || c.selected) continue;
      const where = (md) => (n === 'lockup' || n === 'vertical_buckling' ? ` (${this.bindsWhere(n, md)})` : '');
      const early = (fails, limit) => fails !== null && fails !== undefined && (limit === null || limit === undefined || fails <= limit);
      const parts = [];
      if (early(c.first_fails_md_m, R.limit_md_m))
        parts.push(`with the oscillators from TD ${withUnit('depth', sys, c.first_fails_md_m, 3)}${where(c.binds_at_md_m)}`);
      if (early(c.first_fails_md_no_osc_m, R.limit_md_no_osc_m))
        parts.push(
          `without the oscillators from TD ${withUnit('depth', sys, c.first_fails_md_no_osc_m, 3)}${where(c.binds_at_md_no_osc_m)}`,
        );
      if (parts.length)
        text += ` Advice (not selected to govern): ${this.criterionFails(n, R)} ${parts.join(', and ')}, shallower than the limit.`;
    }
    if (unsettled)
      text += ` ${unsettled} of ${tried} depths tried did not settle within their maximum duration; their means may still be drifting.`;
    words.textContent = text;
  }

  /** Sinusoidal and helical thresholds against the compression of the current run. */
  drawBuckling() {
    const canvas = this.tab.$('chart-buckling');
    if (!canvas || canvas.closest('[hidden]')) return;
    const r = this.tab.app.getResults();
    const c = r?.case || this.tab.app.getCase();
    let limits;
    try {
      limits = bucklingLimits(c);
    } catch (e) {
      this.tab.$('buckling-note').textContent = `No buckling check: ${problemsText(e)}`;
      return;
    }
    const sys = this.system;
    const md = seriesToDisplay('depth', sys, limits.md_m);
    const compression = (values) =>
      seriesToDisplay(
        'force',
        sys,
        Float64Array.from(values, (f) => Math.max(0, -f)),
      );
    const series = [];
    let top = 0;
    if (r && r.withRun.md_m.length === limits.md_m.length) {
      const peak = compression(r.withRun.axial_force_min_n);
      series.push(['peak compression with oscillators', peak, PALETTE.with, false]);
      if (r.withRun.axial_force_mean_n)
        series.push(['mean compression with oscillators', compression(r.withRun.axial_force_mean_n), PALETTE.green, false]);
      if (r.withoutRun.axial_force_mean_n)
        series.push(['mean compression without', compression(r.withoutRun.axial_force_mean_n), PALETTE.without, false]);
      for (const [, y] of series) for (const v of y) top = Math.max(top, v);
    }
    // The thresholds grow without bound where the hole is near vertical; clip them to keep the
    // envelope readable.
    const hel = seriesToDisplay('force', sys, limits.helical_n);
    const sorted = Float64Array.from(hel).filter(Number.isFinite).sort();
    const median = sorted.length ? sorted[sorted.length >> 1] : 1;
    const cap = Math.max(3 * top, 2 * median, 1e-9);
    const clip = (y) => y.map((v) => (Number.isFinite(v) ? Math.min(v, cap) : cap));
    series.unshift(
      ['sinusoidal buckling load', clip(seriesToDisplay('force', sys, limits.sinusoidal_n)), PALETTE.pink, true],
      ['helical buckling load', clip(hel), PALETTE.black, true],
    );
    fitCanvas(canvas);
    const plot = new Plot('Buckling check along the string', withUnits('MD', 'depth', sys), withUnits('compressive force', 'force', sys));
    for (const [name, y, color, dashed] of series) plot.addSeries(name, md, y, color, dashed);
    for (const [i, o] of (c.oscillators || []).entries()) plot.addMarker(toDisplay('depth', sys, o.md_m), o.name || `Osc ${i + 1}`);
    try {
      drawPlot(plot, canvas);
      explain(
        canvas,
        'compression in the string (solid: peak and mean with oscillators, mean without) against the loads at which it buckles (dashed: sinusoidal and helical); where a solid curve crosses a dashed one the pipe buckles there.',
      );
      canvas.closest('figure').dataset.drawn = 'true';
    } catch (e) {
      console.error('buckling chart failed:', e);
    }
    this.tab.$('buckling-note').textContent = r
      ? `Compression (positive) from the last run of "${c.name}" against the sinusoidal and helical buckling loads (Chen–Cheatham in straight sections, a curved-hole criterion in the build); thresholds above ${withUnit('force', sys, fromDisplay('force', sys, cap))} are drawn at that value.`
      : 'Run the case (Calculator tab) to draw its compression against these thresholds.';
  }
}
