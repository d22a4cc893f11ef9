// The Studies tab: parameter sweeps, the sliding drilling limit with its buckling check, and
// the oscillator design search. Every study starts from the case in the editor (a copy taken
// when its button is pressed) and spreads its runs over a pool of solver workers (as many as the
// machine has cores, 2 to 8) with one progress bar and one Cancel. Charts are drawn here on the
// main thread (plotters measures text through window()). Text from the case is only ever set
// with textContent.
import { WorkerPool, twinWithoutOscillators } from './jobs.js';
import { fitCanvas } from './charts.js';
import { toDisplay, fromDisplay, unitLabel, formatNumber, formatReadout, withUnit, seriesToDisplay } from './units.js';
import { download, fileStem } from './exporter.js';
import { el } from './dom.js';

const COLOR_A = '#0072b2';
const COLOR_B = '#d55e00';
const COLOR_C = '#009e73';
const COLOR_D = '#cc79a7';

/** The sliding-limit criteria, in the solver's order (`ALL_CRITERIA` of src/study/limit.rs). */
export const CRITERIA = {
  hook_load: { label: 'hook load above the minimum', short: 'Hook load' },
  sliding_to_bottom: { label: 'the bit follows the hook (sliding to bottom)', short: 'Sliding to bottom' },
  lockup: { label: 'no helical buckling in inclined hole (lock-up)', short: 'Lock-up' },
  vertical_buckling: { label: 'no helical buckling in near-vertical hole', short: 'Vertical buckling' },
};
export const ALL_CRITERIA = Object.keys(CRITERIA);
export const DEFAULT_CRITERIA = ['hook_load', 'sliding_to_bottom', 'lockup'];


/** "field: message; …" from a thrown [{field, message}] list (or anything else thrown). */
function problemsText(p) {
  if (Array.isArray(p)) return p.map((e) => (e.field ? `${e.field}: ${e.message}` : e.message)).join('; ');
  return String(p?.message || p);
}

// ------------------------------------------------------------------ what can be swept

/** Sweep parameters: each gives the study file's parameter object from the setup values. */
export const SWEEP_PARAMS = {
  amplitude: { label: 'Oscillator amplitude (all tools)', kind: 'force', path: 'oscillators[*].amplitude_n', range: [10e3, 50e3, 5] },
  frequency: { label: 'Oscillator frequency (all tools)', kind: 'frequency', path: 'oscillators[*].frequency_hz', range: [3, 20, 5] },
  count: { label: 'Number of oscillators (spread over an MD range)', kind: 'count', type: 'count', list: [1, 2, 3, 4, 5, 6] },
  tool_md: { label: "One tool's MD", kind: 'depth', type: 'tool', range: [1500, 2800, 5] },
  mu_static: { label: 'Static friction μs', kind: 'ratio', path: 'friction.mu_static', range: [0.2, 0.35, 4] },
  mu_dynamic: { label: 'Dynamic friction μd', kind: 'ratio', path: 'friction.mu_dynamic', range: [0.15, 0.25, 3] },
  wob: { label: 'WOB (constant)', kind: 'force', path: 'operation.wob.force_n', range: [20e3, 60e3, 5] },
  slip: { label: 'Iwan slip displacement x_s', kind: 'small_length', path: 'friction.slip_displacement_m', range: [0.05e-3, 0.5e-3, 4] },
  ds: { label: 'Space step Δs (convergence)', kind: 'depth', path: 'numerics.ds_m', list: [6, 4, 3, 2] },
  equal_impulse: { label: 'Waveforms of equal impulse per cycle (Fig. 15)', kind: 'count', type: 'forms' },
};

export const FORMS = {
  sine: { label: 'sine', waveform: { kind: 'sine' } },
  square: { label: 'square', waveform: { kind: 'square' } },
  half_sine_50: { label: 'half-sine pulses, duty 0.5', waveform: { kind: 'half_sine_pulse', duty: 0.5 } },
  half_sine_25: { label: 'half-sine pulses, duty 0.25', waveform: { kind: 'half_sine_pulse', duty: 0.25 } },
};

/** Outputs of a sweep point (Figs. 16-21). */
export const OUTPUTS = [
  { key: 'mean_hook_load_n', label: 'Mean hook load', kind: 'force' },
  { key: 'hook_load_swing_n', label: 'Hook-load swing', kind: 'force' },
  { key: 'string_friction_n', label: 'String friction', kind: 'force' },
  { key: 'friction_reduction', label: 'Friction reduction', kind: 'percent' },
  { key: 'string_avg_friction_coefficient', label: 'String avg. friction coefficient', kind: 'ratio' },
  { key: 'peak_alternating_stress_pa', label: 'Peak alternating axial stress', kind: 'stress' },
];

// 'count' and 'percent' are not unit kinds of units.js: plain numbers (percent × 100).
const show = (kind, system, si) => (kind === 'count' ? si : kind === 'percent' ? si * 100 : toDisplay(kind, system, si));
const unshow = (kind, system, x) => (kind === 'count' ? x : kind === 'percent' ? x / 100 : fromDisplay(kind, system, x));
const unitOf = (kind, system) => (kind === 'count' ? '' : kind === 'percent' ? '%' : unitLabel(kind, system));
const withUnits = (name, kind, system) => (unitOf(kind, system) ? `${name} (${unitOf(kind, system)})` : name);

/** Values start..stop in `count` steps (count 1 gives start). */
export function linspace(start, stop, count) {
  const n = Math.max(1, Math.round(count));
  if (n === 1) return [start];
  return Array.from({ length: n }, (_, i) => start + ((stop - start) * i) / (n - 1));
}

/** Numbers from "1, 2; 3 4" text; throws with the offending piece. */
export function parseList(text) {
  const parts = String(text).split(/[,;\s]+/).filter(Boolean);
  const nums = parts.map(Number);
  const bad = parts.find((p, i) => !Number.isFinite(nums[i]));
  if (bad !== undefined) throw new Error(`"${bad}" is not a number`);
  return nums;
}

// ------------------------------------------------------------------ the tab

export class Studies {
  /**
   * @param app {sl, getCase(), getSystem(), getResults(), runBlockReason(), showMessage(text)}
   */
  constructor(app) {
    this.app = app;
    this.sl = app.sl;
    this.pool = new WorkerPool(); // its workers start when first used
    this.job = null; // {controller, what}
    this.params = [this.defaultParam('amplitude'), { id: 'none' }];
    this.heatOutput = 'friction_reduction';
    this.sweep = null;
    this.limit = null;
    this.design = null;
    this.values = {
      limit_min_hook_load_n: 0,
      limit_tolerance_m: 10,
      limit_max_md_m: 12000,
      limit_basis: 'mean',
      limit_min_bit_speed_fraction: 0.9,
      limit_criteria: new Set(DEFAULT_CRITERIA),
      design_pressure_budget_pa: 10e6,
      design_pressure_drop_per_tool_pa: 2.5e6,
      design_endurance_limit_pa: 200e6,
      design_ultimate_strength_pa: 931e6,
      design_stress_concentration_factor: 1,
      design_counts: [1, 2, 3, 4, 5, 6],
      design_spacings_m: [300, 600],
      design_lowest_tool_above_bit_m: 300,
    };
    this.inputErrors = new Map();
    this.$ = (id) => document.getElementById(id);
    this.$('study-cancel').addEventListener('click', () => this.cancel());
    this.$('sweep-run').addEventListener('click', () => this.runSweep());
    this.$('sweep-csv').addEventListener('click', () => this.exportSweep());
    this.$('limit-run').addEventListener('click', () => this.runLimit());
    const save = (obj, what) => download(new Blob([JSON.stringify(obj, null, 2) + '\n'], { type: 'application/json' }), `${fileStem(obj.case.name)}-${what}.json`);
    this.$('sweep-save').addEventListener('click', () => save(this.studyFile(), 'study'));
    this.$('design-save').addEventListener('click', () => save(this.designFile(), 'design'));
    this.$('design-run').addEventListener('click', () => this.runDesign());
    this.$('sweep-heat-output').addEventListener('change', (ev) => {
      this.heatOutput = ev.target.value;
      this.renderSweep();
    });
    for (const o of OUTPUTS) this.$('sweep-heat-output').append(el('option', { value: o.key, text: o.label }));
    this.$('sweep-heat-output').value = this.heatOutput;
    this.render();
  }

  get system() {
    return this.app.getSystem();
  }

  defaultParam(id) {
    const spec = SWEEP_PARAMS[id];
    const p = { id, mode: spec.range ? 'range' : 'list', tool: 1 };
    if (spec.range) [p.start, p.stop, p.count] = spec.range;
    p.list = spec.list ? [...spec.list] : spec.range ? linspace(...spec.range) : [];
    if (spec.type === 'count') {
      const td = this.app.getCase()?.well?.td_md_m ?? 3000;
      p.fromMd = Math.round(td * 0.25);
      p.toMd = Math.round(td * 0.9);
    }
    if (spec.type === 'tool') {
      const td = this.app.getCase()?.well?.td_md_m ?? 3000;
      [p.start, p.stop] = [Math.round(td * 0.5), Math.round(td * 0.95)];
      p.list = linspace(p.start, p.stop, p.count);
    }
    if (spec.type === 'forms') {
      p.forms = new Set(Object.keys(FORMS));
      p.frequency = this.app.getCase()?.oscillators?.[0]?.frequency_hz ?? 5;
    }
    return p;
  }

  // -------------------------------------------------------------- setup inputs

  /** A labelled number input bound to `get`/`set` in SI; a bad value shows its message. */
  numInput(key, label, kind, get, set, { integer = false, min = null, max = null, title = '' } = {}) {
    const id = `study-${key}`;
    const input = el('input', { type: 'text', id, class: 'num', inputmode: 'decimal', autocomplete: 'off', title, value: formatNumber(show(kind, this.system, get())) });
    const error = el('span', { class: 'field-error', id: `${id}-err`, 'aria-live': 'polite' });
    input.setAttribute('aria-describedby', error.id);
    input.addEventListener('input', () => {
      const text = input.value.trim().replace(',', '.');
      const x = Number(text);
      let msg = '';
      if (text === '') msg = 'a value is needed';
      else if (!Number.isFinite(x)) msg = `"${input.value}" is not a number`;
      else if (integer && !Number.isInteger(x)) msg = 'a whole number is needed';
      else if (min !== null && x < min) msg = `must be at least ${min}`;
      else if (max !== null && x > max) msg = `must be at most ${max}`;
      this.setInputError(key, input, error, msg);
      if (!msg) set(unshow(kind, this.system, x));
    });
    const u = unitOf(kind, this.system);
    return el('div', { class: 'field' }, el('label', { for: id, title, text: label }), el('div', { class: 'input-wrap' }, input, u ? el('span', { class: 'unit', text: u }) : null), error);
  }

  /** A labelled list input ("a, b, c") bound in SI. */
  listInput(key, label, kind, get, set, { integer = false, title = '' } = {}) {
    const id = `study-${key}`;
    const input = el('input', { type: 'text', id, autocomplete: 'off', title, value: get().map((v) => formatNumber(show(kind, this.system, v), 8)).join(', ') });
    const error = el('span', { class: 'field-error', id: `${id}-err`, 'aria-live': 'polite' });
    input.setAttribute('aria-describedby', error.id);
    input.addEventListener('input', () => {
      let msg = '';
      let nums = [];
      try {
        nums = parseList(input.value);
        if (!nums.length) msg = 'at least one value is needed';
        else if (integer && nums.some((x) => !Number.isInteger(x) || x < 0)) msg = 'whole numbers are needed';
      } catch (e) {
        msg = e.message;
      }
      this.setInputError(key, input, error, msg);
      if (!msg) set(nums.map((x) => unshow(kind, this.system, x)));
    });
    const u = unitOf(kind, this.system);
    return el('div', { class: 'field' }, el('label', { for: id, title, text: label }), el('div', { class: 'input-wrap' }, input, u ? el('span', { class: 'unit', text: u }) : null), error);
  }

  selectInput(key, label, options, value, onChange) {
    const id = `study-${key}`;
    const select = el('select', { id });
    for (const [v, text] of options) select.append(el('option', { value: v, text }));
    select.value = value;
    select.addEventListener('change', () => onChange(select.value));
    return el('div', { class: 'field' }, el('label', { for: id, text: label }), el('div', { class: 'input-wrap' }, select), el('span', { class: 'field-error' }));
  }

  setInputError(key, input, error, msg) {
    error.textContent = msg;
    if (msg) {
      this.inputErrors.set(key, msg);
      input.setAttribute('aria-invalid', 'true');
      input.classList.add('invalid');
    } else {
      this.inputErrors.delete(key);
      input.removeAttribute('aria-invalid');
      input.classList.remove('invalid');
    }
    this.updateButtons();
  }

  /** Rebuild the setup inputs (after a unit switch); values are kept in SI. */
  render() {
    this.inputErrors.clear();
    this.renderSweepSetup();
    this.renderLimitSetup();
    this.renderDesignSetup();
    this.updateButtons();
    this.renderSweep();
    this.renderLimit();
    this.drawBuckling();
    this.renderDesign();
  }

  paramBlock(k) {
    const p = this.params[k];
    const options = Object.entries(SWEEP_PARAMS).map(([id, s]) => [id, s.label]);
    if (k === 1) options.unshift(['none', 'none (one-parameter sweep)']);
    const box = el('fieldset', { class: 'sweep-param', 'data-param': String(k) }, el('legend', { text: k === 0 ? 'Parameter' : 'Second parameter (heat map)' }));
    box.append(this.selectInput(`p${k}`, 'Swept input', options, p.id, (id) => {
      this.params[k] = id === 'none' ? { id: 'none' } : this.defaultParam(id);
      this.renderSweepSetup();
      this.updateButtons();
    }));
    if (p.id === 'none') return box;
    const spec = SWEEP_PARAMS[p.id];
    if (spec.type === 'forms') {
      const forms = el('div', { class: 'forms', role: 'group', 'aria-label': 'Waveforms' });
      for (const [id, f] of Object.entries(FORMS)) {
        const cb = el('input', { type: 'checkbox', value: id });
        cb.checked = p.forms.has(id);
        cb.addEventListener('change', () => {
          if (cb.checked) p.forms.add(id);
          else p.forms.delete(id);
          this.updateButtons();
        });
        forms.append(el('label', { class: 'inline' }, cb, ` ${f.label}`));
      }
      box.append(forms, this.numInput(`p${k}-freq`, 'Frequency', 'frequency', () => p.frequency, (v) => (p.frequency = v), { min: 0 }));
      return box;
    }
    if (spec.type === 'tool') {
      box.append(this.numInput(`p${k}-tool`, 'Tool number', 'count', () => p.tool, (v) => (p.tool = v), { integer: true, min: 1 }));
    }
    if (spec.type === 'count') {
      box.append(this.listInput(`p${k}-list`, 'Numbers of tools', 'count', () => p.list, (v) => (p.list = v), { integer: true }));
      box.append(this.numInput(`p${k}-from`, 'Spread from MD', 'depth', () => p.fromMd, (v) => (p.fromMd = v)));
      box.append(this.numInput(`p${k}-to`, 'to MD', 'depth', () => p.toMd, (v) => (p.toMd = v)));
      return box;
    }
    box.append(this.selectInput(`p${k}-mode`, 'Values', [['range', 'start, stop, count'], ['list', 'a list']], p.mode, (m) => {
      p.mode = m;
      this.renderSweepSetup();
    }));
    if (p.mode === 'range') {
      box.append(this.numInput(`p${k}-start`, 'Start', spec.kind, () => p.start, (v) => (p.start = v)));
      box.append(this.numInput(`p${k}-stop`, 'Stop', spec.kind, () => p.stop, (v) => (p.stop = v)));
      box.append(this.numInput(`p${k}-count`, 'Count', 'count', () => p.count, (v) => (p.count = v), { integer: true, min: 1 }));
    } else {
      box.append(this.listInput(`p${k}-list`, 'Values', spec.kind, () => p.list, (v) => (p.list = v)));
    }
    return box;
  }

  renderSweepSetup() {
    for (const key of [...this.inputErrors.keys()]) if (/^p\d/.test(key)) this.inputErrors.delete(key);
    this.$('sweep-setup').replaceChildren(this.paramBlock(0), this.paramBlock(1));
  }

  renderLimitSetup() {
    const v = this.values;
    this.$('limit-setup').replaceChildren(
      this.numInput('limit-min-hook', 'Minimum hook load', 'force', () => v.limit_min_hook_load_n, (x) => (v.limit_min_hook_load_n = x), { title: 'The string slides while the hook load stays at or above this.' }),
      this.selectInput('limit-basis', 'Judged on', [['mean', 'window means (slides on average)'], ['envelope', 'extremes of the vibration']], v.limit_basis, (b) => (v.limit_basis = b)),
      this.numInput('limit-tolerance', 'Resolution', 'depth', () => v.limit_tolerance_m, (x) => (v.limit_tolerance_m = x), { min: 0.001 }),
      this.numInput('limit-max-md', 'Deepest TD searched', 'depth', () => v.limit_max_md_m, (x) => (v.limit_max_md_m = x), { min: 0 }),
      this.numInput('limit-bit-speed', 'Bit speed at least', 'percent', () => v.limit_min_bit_speed_fraction, (x) => (v.limit_min_bit_speed_fraction = x), { min: 0, max: 100, title: 'Sliding to bottom: the bit must advance at least this share of the hook\'s advance over the analysis window.' }),
      this.criteriaInput(),
    );
  }

  /** Checkboxes: which criteria decide the limit (the others are searched as advice). */
  criteriaInput() {
    const v = this.values;
    const box = el('fieldset', { class: 'limit-criteria-choice', id: 'study-limit-criteria' }, el('legend', { text: 'Criteria that govern (the others are reported as advice)' }));
    const error = el('span', { class: 'field-error', id: 'study-limit-criteria-err', 'aria-live': 'polite' });
    box.setAttribute('aria-describedby', error.id);
    const check = () => this.setInputError('limit-criteria', box, error, v.limit_criteria.size ? '' : 'select at least one criterion');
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

  renderDesignSetup() {
    const v = this.values;
    const n = (key, label, kind, opts) => this.numInput(`design-${key}`, label, kind, () => v[`design_${key}`], (x) => (v[`design_${key}`] = x), opts);
    this.$('design-setup').replaceChildren(
      n('pressure_budget_pa', 'Pump-pressure budget for the tools', 'pressure', { min: 0 }),
      n('pressure_drop_per_tool_pa', 'Pressure drop per tool', 'pressure', { min: 0 }),
      n('endurance_limit_pa', 'Endurance limit (pipe body)', 'stress', { min: 0 }),
      n('ultimate_strength_pa', 'Ultimate tensile strength (Goodman)', 'stress', { min: 0 }),
      n('stress_concentration_factor', 'Stress concentration factor', 'ratio', { min: 1 }),
      this.listInput('design-counts', 'Tool counts to try', 'count', () => v.design_counts, (x) => (v.design_counts = x), { integer: true }),
      this.listInput('design-spacings', 'Spacings to try', 'depth', () => v.design_spacings_m, (x) => (v.design_spacings_m = x)),
      n('lowest_tool_above_bit_m', 'Lowest tool above the bit', 'depth', { min: 0 }),
    );
  }

  /** Why the study buttons are off ('' when they are on). */
  blockReason() {
    if (this.job) return 'A study is running.';
    const caseReason = this.app.runBlockReason();
    if (caseReason) return `Fix the case first (Calculator tab): ${caseReason.replace(/^Run is off: /, '')}`;
    if (this.inputErrors.size) {
      const [k, m] = [...this.inputErrors][0];
      return `Fix the study inputs first (${k.replace(/^(p\d)-?/, 'parameter $1 ').trim()}: ${m}).`;
    }
    return '';
  }

  updateButtons() {
    const reason = this.blockReason();
    for (const id of ['sweep-run', 'limit-run', 'design-run']) this.$(id).disabled = !!reason;
    this.$('study-reason').textContent = this.job ? '' : reason;
  }

  // -------------------------------------------------------------- running

  begin(what, text) {
    const controller = new AbortController();
    this.job = { controller, what };
    document.body.dataset.studyState = 'running';
    document.body.dataset.study = what;
    this.$('study-cancel').disabled = false;
    this.$('study-progress-box').hidden = false;
    this.setProgress(0, text);
    this.setStatus(text);
    this.updateButtons();
    return controller;
  }

  end(state, text) {
    this.job = null;
    document.body.dataset.studyState = state;
    this.$('study-cancel').disabled = true;
    this.$('study-progress-box').hidden = true;
    this.setStatus(text);
    this.updateButtons();
  }

  /** fraction null: indeterminate (a search gives no progress). */
  setProgress(fraction, text) {
    const bar = this.$('study-progress');
    if (fraction === null) bar.removeAttribute('value');
    else bar.value = fraction;
    this.$('study-progress-text').textContent = text;
  }

  setStatus(text) {
    this.$('study-status').textContent = text;
  }

  cancel() {
    if (!this.job) return;
    this.job.controller.abort();
    this.pool?.terminate();
    this.end('cancelled', 'Study cancelled.');
  }

  /** Run cases on the pool; progress over all of them; onResult(i, result) as each finishes. */
  async runCases(cases, controller, { onResult, onError, label }) {
    const fractions = new Float64Array(cases.length);
    let done = 0;
    const t0 = performance.now();
    const update = () => {
      if (this.job?.controller !== controller) return;
      let sum = 0;
      for (const f of fractions) sum += f;
      const f = cases.length ? sum / cases.length : 1;
      const elapsed = (performance.now() - t0) / 1000;
      const left = f > 0.03 ? (elapsed * (1 - f)) / f : NaN;
      this.setProgress(f, `${label}: ${done} of ${cases.length} runs done · ${Math.floor(f * 100)} %${Number.isFinite(left) ? ` · ${left < 1 ? '<1' : Math.round(left)} s left` : ''}`);
    };
    await this.pool.map(cases, (w, c, i) => w.run(c, {
      signal: controller.signal,
      onProgress: (p) => {
        fractions[i] = p.fraction;
        update();
      },
    }), {
      signal: controller.signal,
      onResult: (i, r) => {
        fractions[i] = 1;
        done++;
        update();
        onResult(i, r);
      },
      onError: (i, e) => {
        fractions[i] = 1;
        done++;
        update();
        onError(i, e);
      },
    });
    return performance.now() - t0;
  }

  failed(e, what) {
    if (e?.name === 'AbortError') return;
    console.error(`SlideLab ${what} failed:`, e?.message || e);
    this.end('failed', `The ${what} failed: ${problemsText(e)}`);
  }

  // -------------------------------------------------------------- sweep

  parameterOf(p) {
    const spec = SWEEP_PARAMS[p.id];
    const values = p.mode === 'range' && spec.range ? linspace(p.start, p.stop, p.count) : p.list;
    if (spec.type === 'forms') {
      return { kind: 'equal_impulse', forms: [...p.forms].map((id) => ({ waveform: FORMS[id].waveform, frequency_hz: p.frequency })) };
    }
    if (spec.type === 'count') return { kind: 'oscillator_count', values: p.list.map((x) => Math.round(x)), from_md_m: p.fromMd, to_md_m: p.toMd };
    if (spec.type === 'tool') return { kind: 'field', path: `oscillators[${Math.round(p.tool) - 1}].md_m`, values };
    return { kind: 'field', path: spec.path, values };
  }

  /** The study file of the current setup (the current case inline). */
  studyFile() {
    const ps = this.params.filter((p) => p.id !== 'none');
    return { schema_version: 1, case: structuredClone(this.app.getCase()), parameters: ps.map((p) => this.parameterOf(p)) };
  }

  async runSweep() {
    if (this.blockReason()) return;
    const study = this.studyFile();
    let points;
    try {
      points = this.sl.expandStudy(study);
    } catch (problems) {
      this.setStatus(`The sweep cannot start: ${problemsText(problems)}`);
      document.body.dataset.studyState = 'invalid';
      return;
    }
    // Form names as the page offers them (the study's own labels do not tell duties apart).
    const dims = this.params.filter((p) => p.id !== 'none').map((p) => ({
      ...SWEEP_PARAMS[p.id],
      id: p.id,
      formLabels: p.forms ? [...p.forms].map((f) => `${FORMS[f].label}, ${formatReadout(p.frequency)} Hz`) : null,
    }));
    // Each point needs its twin without oscillators; equal cases (the twins of an amplitude
    // sweep, or a point that has no oscillators) run once.
    const runs = [];
    const index = new Map();
    const addRun = (c) => {
      const key = JSON.stringify(c);
      if (!index.has(key)) {
        index.set(key, runs.length);
        runs.push({ case: c, digest: null, error: null });
      }
      return index.get(key);
    };
    const plan = points.map((p) => ({ ...p, w: addRun(p.case), wo: addRun(twinWithoutOscillators(p.case)), row: null, error: null }));
    const controller = this.begin('sweep', `Sweep: ${points.length} points, ${runs.length} runs on ${this.pool.size} workers`);
    this.sweep = { study, dims, plan, runs, caseName: study.case.name, done: false };
    this.renderSweep();
    const settle = () => {
      for (const p of plan) {
        if (p.row || p.error) continue;
        const [a, b] = [runs[p.w], runs[p.wo]];
        if (a.error || b.error) p.error = a.error || b.error;
        else if (a.digest && b.digest) {
          try {
            p.row = this.sl.studyPoint(p.coordinates, p.label, p.case, a.digest, b.digest);
          } catch (e) {
            p.error = problemsText(e);
          }
        }
      }
      this.renderSweepSoon();
    };
    try {
      const ms = await this.runCases(runs.map((r) => r.case), controller, {
        label: 'Sweep',
        onResult: (i, r) => {
          runs[i].digest = r.digest;
          settle();
        },
        onError: (i, e) => {
          runs[i].error = e.message;
          settle();
        },
      });
      this.sweep.done = true;
      this.sweep.ms = ms;
      this.renderSweep();
      const bad = plan.filter((p) => p.error).length;
      // Every point runs until it settles; say how many reached their maximum duration first.
      const unsettled = plan.filter((p) => p.row && (!p.row.settled || !p.row.settled_no_osc)).length;
      const drift = unsettled ? ` ${unsettled} of ${plan.length} points did not settle within their maximum duration (with or without the tools): their means may still be drifting.` : '';
      this.end('done', `Sweep done: ${plan.length - bad} of ${plan.length} points in ${(ms / 1000).toFixed(2)} s on ${this.pool.size} workers${bad ? ` (${bad} failed: ${plan.find((p) => p.error).error})` : ''}.${drift}`);
    } catch (e) {
      this.failed(e, 'sweep');
    }
  }

  renderSweepSoon() {
    if (this.sweepFrame) return;
    this.sweepFrame = requestAnimationFrame(() => {
      this.sweepFrame = null;
      this.renderSweep();
    });
  }

  /** The x value shown for a point's coordinate k. */
  coordShown(dim, x) {
    return dim.type === 'forms' ? x : show(dim.kind, this.system, x);
  }

  renderSweep() {
    const s = this.sweep;
    const box = this.$('sweep-charts');
    const table = this.$('sweep-table');
    this.$('sweep-csv').disabled = !s || !s.plan.some((p) => p.row);
    this.$('sweep-heat-label').hidden = !s || s.dims.length < 2;
    if (!s) {
      box.replaceChildren();
      table.replaceChildren();
      return;
    }
    const sys = this.system;
    // Table: one row per point, outputs as they come in.
    const head = el('tr');
    for (const d of s.dims) head.append(el('th', { scope: 'col', text: withUnits(d.label, d.kind, sys) }));
    for (const o of OUTPUTS) head.append(el('th', { scope: 'col', text: withUnits(o.label, o.kind, sys) }));
    const body = el('tbody');
    for (const p of s.plan) {
      const tr = el('tr', { 'data-done': p.row ? 'true' : p.error ? 'error' : 'false' });
      const labels = String(p.label).split(/\s*[×,;]\s*/);
      s.dims.forEach((d, k) => {
        const text = d.type === 'forms' ? (d.formLabels?.[p.coordinates[k]] ?? labels[k] ?? String(p.coordinates[k])) : formatReadout(this.coordShown(d, p.coordinates[k]), 5);
        tr.append(el('td', { text }));
      });
      for (const o of OUTPUTS) {
        tr.append(el('td', { text: p.row ? formatReadout(show(o.kind, sys, p.row[o.key]), 4) : p.error ? 'failed' : '…' }));
      }
      if (p.error) tr.title = p.error;
      body.append(tr);
    }
    table.replaceChildren(el('caption', { text: `Sweep of ${s.caseName || 'the case'}: ${s.plan.filter((p) => p.row).length} of ${s.plan.length} points` }), el('thead', {}, head), body);
    const done = s.plan.filter((p) => p.row);
    if (s.dims.length === 1) this.drawSweepLines(box, s, done);
    else this.drawHeatMap(box, s, done);
  }

  canvasIn(box, id, label) {
    let fig = box.querySelector(`figure[data-chart="${id}"]`);
    if (!fig) {
      const canvas = el('canvas', { id: `chart-${id}`, width: '560', height: '320', role: 'img', 'aria-label': label });
      fig = el('figure', { class: 'chart', 'data-chart': id }, canvas);
      box.append(fig);
    }
    return fig.querySelector('canvas');
  }

  drawSweepLines(box, s, done) {
    for (const f of box.querySelectorAll('figure[data-chart="sweep-heat"]')) f.remove();
    const d = s.dims[0];
    const sys = this.system;
    const pts = done.map((p) => ({ x: this.coordShown(d, p.coordinates[0]), row: p.row })).sort((a, b) => a.x - b.x);
    const xs = new Float64Array(pts.map((p) => p.x));
    const xName = d.type === 'forms' ? `waveform (${d.formLabels.map((l, i) => `${i} = ${l}`).join('; ')})` : withUnits(d.label, d.kind, sys);
    for (const o of OUTPUTS) {
      const canvas = this.canvasIn(box, `sweep-${o.key}`, `${o.label} against ${d.label}`);
      fitCanvas(canvas);
      const chart = new this.sl.LineChart(`${o.label} against ${d.label.toLowerCase()}`, xName, withUnits(o.label, o.kind, sys));
      try {
        const ys = new Float64Array(pts.map((p) => show(o.kind, sys, p.row[o.key])));
        if (xs.length) chart.addSeries('with oscillators', xs, ys, COLOR_A, false);
        chart.draw(canvas).free();
        canvas.closest('figure').dataset.drawn = String(xs.length);
      } catch (e) {
        console.error(`sweep chart ${o.key} failed:`, e);
      } finally {
        chart.free();
      }
    }
  }

  drawHeatMap(box, s, done) {
    for (const f of box.querySelectorAll('figure.chart')) if (f.dataset.chart !== 'sweep-heat') f.remove();
    const [dx, dy] = s.dims;
    const sys = this.system;
    const o = OUTPUTS.find((x) => x.key === this.heatOutput) || OUTPUTS[0];
    const uniq = (k) => [...new Set(s.plan.map((p) => p.coordinates[k]))].sort((a, b) => a - b);
    const xs = uniq(0);
    const ys = uniq(1);
    const z = new Float64Array(xs.length * ys.length).fill(NaN);
    for (const p of done) z[ys.indexOf(p.coordinates[1]) * xs.length + xs.indexOf(p.coordinates[0])] = show(o.kind, sys, p.row[o.key]);
    const canvas = this.canvasIn(box, 'sweep-heat', `Heat map of ${o.label}`);
    fitCanvas(canvas);
    const map = new this.sl.HeatMap(`${o.label}: ${dx.label.toLowerCase()} × ${dy.label.toLowerCase()}`, withUnits(dx.label, dx.kind, sys), withUnits(dy.label, dy.kind, sys), withUnits(o.label, o.kind, sys),
      new Float64Array(xs.map((x) => this.coordShown(dx, x))), new Float64Array(ys.map((y) => this.coordShown(dy, y))), z);
    try {
      map.draw(canvas).free();
      canvas.closest('figure').dataset.drawn = String(done.length);
    } catch (e) {
      console.error('heat map failed:', e);
    } finally {
      map.free();
    }
  }

  /** CSV of the study table: parameters and outputs in SI (units in the headers). */
  sweepCsv() {
    const s = this.sweep;
    const q = (t) => (/[",\n]/.test(t) ? `"${t.replace(/"/g, '""')}"` : t);
    const names = s.study.parameters.map((p, k) => (p.kind === 'field' ? p.path : p.kind === 'oscillator_count' ? 'oscillator_count' : `equal_impulse_form_${k}`));
    const lines = [[...names, 'label', ...OUTPUTS.map((o) => o.key)].map(q).join(',')];
    for (const p of s.plan) {
      if (!p.row) continue;
      lines.push([...p.coordinates.map(String), q(String(p.label)), ...OUTPUTS.map((o) => (Number.isFinite(p.row[o.key]) ? String(p.row[o.key]) : ''))].join(','));
    }
    return lines.join('\n') + '\n';
  }

  exportSweep() {
    if (!this.sweep) return;
    download(new Blob([this.sweepCsv()], { type: 'text/csv' }), `${fileStem(this.sweep.caseName)}-sweep.csv`);
  }

  // -------------------------------------------------------------- sliding limit

  /** The limit settings of the setup, as `searchSlidingLimit` and `combineSlidingLimit` take them. */
  limitSettings() {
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

  async runLimit() {
    if (this.blockReason()) return;
    const c = structuredClone(this.app.getCase());
    const settings = this.limitSettings();
    const controller = this.begin('limit', 'Sliding limit: searching with and without oscillators (each depth tried is a full run)…');
    this.setProgress(null, 'Sliding limit: searching with and without oscillators…');
    const found = [null, null];
    const errors = [];
    const t0 = performance.now();
    try {
      await this.pool.map([c, twinWithoutOscillators(c)], (w, x) => w.limit(x, settings, { signal: controller.signal }), {
        signal: controller.signal,
        onResult: (i, r) => {
          found[i] = r;
          this.setProgress(null, `Sliding limit: ${i === 0 ? 'with' : 'without'} oscillators found; searching the other…`);
        },
        onError: (i, e) => errors.push(new Error(this.limitErrorText(e, i))),
      });
      if (errors.length) throw errors[0];
      const ms = performance.now() - t0;
      const result = this.sl.combineSlidingLimit(found[0], found[1], settings);
      this.limit = { result, with: found[0], without: found[1], settings, case: c, ms };
      this.renderLimit();
      this.end('done', `Sliding limit found in ${(ms / 1000).toFixed(2)} s (${result.tried.length} + ${result.tried_no_osc.length} depths tried).`);
    } catch (e) {
      this.failed(e, 'sliding-limit search');
    }
  }

  /** A search's failure in words: a depth that could not be judged says which and why. */
  limitErrorText(e, i) {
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
    return md === null || md === undefined ? '' : `at ${withUnit('depth', this.system, md, 5)} MD`;
  }

  /** A criterion's limit cell: the depth, or its bound in words. */
  boundText(bound, limit, firstFails) {
    const sys = this.system;
    if (bound === 'deepest') return `holds to the deepest TD searched (${withUnit('depth', sys, this.limit.settings.max_md_m, 5)})`;
    if (bound === 'shallowest') return `fails even at the shallowest TD${firstFails != null ? ` (${withUnit('depth', sys, firstFails, 5)})` : ''}`;
    if (bound === 'not_applicable') return 'does not apply';
    return limit === null || limit === undefined ? '–' : withUnit('depth', sys, limit, 5);
  }

  /** Where a criterion binds and from which TD it fails ('–' if it never does). */
  bindsText(name, bindsAt, firstFails) {
    if (firstFails === null || firstFails === undefined) return '–';
    return `${this.bindsWhere(name, bindsAt)}, from TD ${withUnit('depth', this.system, firstFails, 5)}`;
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
      return `does not slide even at the shallowest TD searched (${withUnit('depth', sys, shallowest, 5)}): ${this.criterionFails(g, R)}${g === 'lockup' || g === 'vertical_buckling' ? ` ${where}` : ''}`;
    }
    const res = noOsc ? cr.resolution_no_osc_m : cr.resolution_m;
    return `slides to ${withUnit('depth', sys, limit, 5)} MD (within ${withUnit('depth', sys, res, 3)}); just deeper, ${this.criterionFails(g, R)}${g === 'lockup' || g === 'vertical_buckling' ? ` ${where}` : ''}`;
  }

  renderLimit() {
    const dl = this.$('limit-result');
    const words = this.$('limit-words');
    const table = this.$('limit-criteria');
    const L = this.limit;
    if (!L) {
      dl.replaceChildren();
      words.textContent = '';
      table.replaceChildren();
      return;
    }
    const R = L.result;
    const sys = this.system;
    const md = (x) => (x === null || x === undefined ? 'does not slide at the shallowest TD' : `${withUnit('depth', sys, x, 5)} MD`);
    const ext = R.extension_m;
    const governing = (g, gmd) => (g ? `${CRITERIA[g]?.short ?? g}, ${this.bindsWhere(g, gmd)}` : 'none within the search');
    const unsettled = R.unsettled_td_m.length + R.unsettled_td_no_osc_m.length;
    const tried = R.tried.length + R.tried_no_osc.length;
    const rows = [
      ['Limit with oscillators', md(R.limit_md_m)],
      ['Limit without oscillators', md(R.limit_md_no_osc_m)],
      ['Extension the oscillators buy', ext === null || ext === undefined ? '–' : withUnit('depth', sys, ext, 4)],
      ['Governing (with)', governing(R.governing, R.governing_md_m)],
      ['Governing (without)', governing(R.governing_no_osc, R.governing_md_no_osc_m)],
      ['Depths tried (with + without)', `${R.tried.length} + ${R.tried_no_osc.length}${unsettled ? ` (${unsettled} unsettled)` : ''}`],
    ];
    dl.replaceChildren(...rows.map(([k, v]) => el('div', { 'data-key': k }, el('dt', { text: k }), el('dd', { text: v }))));

    // One row per criterion, with and without the tools.
    const head = el('tr', {}, ...['Criterion', 'Role', 'Limit with oscillators', 'Limit without', 'Binds with oscillators', 'Binds without', 'Resolution with / without'].map((t) => el('th', { scope: 'col', text: t })));
    const body = el('tbody');
    for (const name of ALL_CRITERIA) {
      const c = R.criteria[name];
      if (!c) continue;
      const governs = [R.governing === name ? 'with' : null, R.governing_no_osc === name ? 'without' : null].filter(Boolean);
      const role = c.selected ? `selected${governs.length ? `: governs ${governs.join(' and ')}` : ''}` : 'advice';
      // The final bracket's width; criteria that cannot govern stay on the coarse grid's.
      const res = (r, search) => (r === null || r === undefined ? '–' : `${withUnit('depth', sys, r, 3)}${search?.criteria?.[name]?.on_case_grid === false ? ' (coarse grid)' : ''}`);
      const resolution = `${res(c.resolution_m, L.with)} / ${res(c.resolution_no_osc_m, L.without)}`;
      body.append(el('tr', { 'data-criterion': name, 'data-selected': String(c.selected), 'data-governs': String(governs.length > 0) },
        el('th', { scope: 'row', text: CRITERIA[name]?.label ?? name, title: `Fails when ${this.criterionFails(name, R)}.` }),
        el('td', { text: role }),
        el('td', { text: this.boundText(c.bound, c.limit_md_m, c.first_fails_md_m) }),
        el('td', { text: this.boundText(c.bound_no_osc, c.limit_md_no_osc_m, c.first_fails_md_no_osc_m) }),
        el('td', { text: this.bindsText(name, c.binds_at_md_m, c.first_fails_md_m) }),
        el('td', { text: this.bindsText(name, c.binds_at_md_no_osc_m, c.first_fails_md_no_osc_m) }),
        el('td', { text: resolution })));
    }
    const basis = R.basis === 'envelope' ? 'extremes of the vibration' : 'window means';
    table.replaceChildren(el('caption', { text: `Sliding limit by criterion, judged on the ${basis}: the deepest TD at which each holds, where it binds just deeper, and the width of the final bracket` }), el('thead', {}, head), body);

    // In words: what governs with and without, the extension, advice and unsettled runs.
    const name = L.case.name ? `"${L.case.name}"` : 'the case';
    let text = `With its oscillators, ${name} ${this.outcomeWords(R, false)}. Without them it ${this.outcomeWords(R, true)}.`;
    if (ext !== null && ext !== undefined) {
      const both = !R.governing && !R.governing_no_osc;
      if (both) text += ' Both reach the deepest TD searched: search deeper to see how far the oscillators extend the limit.';
      else if (ext > 0) text += ` The oscillators extend the slidable depth by ${withUnit('depth', sys, ext, 4)}.`;
      else if (ext < 0) text += ` With the oscillators the limit is ${withUnit('depth', sys, -ext, 4)} shallower.`;
      else text += ' The oscillators do not move the limit.';
    }
    // Advice: a criterion not selected to govern that fails shallower than the limit.
    for (const n of ALL_CRITERIA) {
      const c = R.criteria[n];
      if (!c || c.selected) continue;
      const where = (md) => (n === 'lockup' || n === 'vertical_buckling' ? ` (${this.bindsWhere(n, md)})` : '');
      const early = (fails, limit) => fails !== null && fails !== undefined && (limit === null || limit === undefined || fails <= limit);
      const parts = [];
      if (early(c.first_fails_md_m, R.limit_md_m)) parts.push(`with the oscillators from TD ${withUnit('depth', sys, c.first_fails_md_m, 5)}${where(c.binds_at_md_m)}`);
      if (early(c.first_fails_md_no_osc_m, R.limit_md_no_osc_m)) parts.push(`without the oscillators from TD ${withUnit('depth', sys, c.first_fails_md_no_osc_m, 5)}${where(c.binds_at_md_no_osc_m)}`);
      if (parts.length) text += ` Advice (not selected to govern): ${this.criterionFails(n, R)} ${parts.join(', and ')}, shallower than the limit.`;
    }
    if (unsettled) text += ` ${unsettled} of ${tried} depths tried did not settle within their maximum duration; their means may still be drifting.`;
    words.textContent = text;
  }

  /** Sinusoidal and helical thresholds against the compression of the current run. */
  drawBuckling() {
    const canvas = this.$('chart-buckling');
    if (!canvas || canvas.closest('[hidden]')) return;
    const r = this.app.getResults();
    const c = r?.case || this.app.getCase();
    let limits;
    try {
      limits = this.sl.bucklingLimits(c);
    } catch (e) {
      this.$('buckling-note').textContent = `No buckling check: ${problemsText(e)}`;
      return;
    }
    const sys = this.system;
    const md = seriesToDisplay('depth', sys, limits.md_m);
    const compression = (values) => seriesToDisplay('force', sys, Float64Array.from(values, (f) => Math.max(0, -f)));
    const series = [];
    let top = 0;
    if (r && r.withRun.md_m.length === limits.md_m.length) {
      const peak = compression(r.withRun.axial_force_min_n);
      series.push(['peak compression with oscillators', peak, COLOR_A, false]);
      if (r.withRun.axial_force_mean_n) series.push(['mean compression with oscillators', compression(r.withRun.axial_force_mean_n), COLOR_C, false]);
      if (r.withoutRun.axial_force_mean_n) series.push(['mean compression without', compression(r.withoutRun.axial_force_mean_n), COLOR_B, true]);
      for (const [, y] of series) for (const v of y) top = Math.max(top, v);
    }
    // The thresholds grow without bound where the hole is near vertical; clip them to keep the
    // envelope readable.
    const hel = seriesToDisplay('force', sys, limits.helical_n);
    const sorted = Float64Array.from(hel).filter(Number.isFinite).sort();
    const median = sorted.length ? sorted[sorted.length >> 1] : 1;
    const cap = Math.max(3 * top, 2 * median, 1e-9);
    const clip = (y) => y.map((v) => (Number.isFinite(v) ? Math.min(v, cap) : cap));
    series.unshift(['sinusoidal buckling load', clip(seriesToDisplay('force', sys, limits.sinusoidal_n)), COLOR_D, true], ['helical buckling load', clip(hel), '#000000', true]);
    fitCanvas(canvas);
    const chart = new this.sl.LineChart('Buckling check along the string', withUnits('MD', 'depth', sys), withUnits('compressive force', 'force', sys));
    try {
      for (const [name, y, color, dashed] of series) chart.addSeries(name, md, y, color, dashed);
      for (const [i, o] of (c.oscillators || []).entries()) chart.addMarker(toDisplay('depth', sys, o.md_m), o.name || `Osc ${i + 1}`);
      chart.draw(canvas).free();
      canvas.closest('figure').dataset.drawn = 'true';
    } catch (e) {
      console.error('buckling chart failed:', e);
    } finally {
      chart.free();
    }
    this.$('buckling-note').textContent = r
      ? `Compression (positive) from the last run of "${c.name}" against the sinusoidal and helical buckling loads (Chen–Cheatham in straight sections, a curved-hole criterion in the build); thresholds above ${withUnit('force', sys, fromDisplay('force', sys, cap))} are drawn at that value.`
      : 'Run the case (Calculator tab) to draw its compression against these thresholds.';
  }

  // -------------------------------------------------------------- design

  designFile() {
    const v = this.values;
    return {
      schema_version: 1,
      case: structuredClone(this.app.getCase()),
      pressure_budget_pa: v.design_pressure_budget_pa,
      pressure_drop_per_tool_pa: v.design_pressure_drop_per_tool_pa,
      endurance_limit_pa: v.design_endurance_limit_pa,
      ultimate_strength_pa: v.design_ultimate_strength_pa,
      stress_concentration_factor: v.design_stress_concentration_factor,
      counts: v.design_counts.map((x) => Math.round(x)),
      spacings_m: v.design_spacings_m,
      lowest_tool_above_bit_m: v.design_lowest_tool_above_bit_m,
    };
  }

  async runDesign() {
    if (this.blockReason()) return;
    const design = this.designFile();
    let expanded;
    try {
      expanded = this.sl.expandDesign(design);
    } catch (problems) {
      this.setStatus(`The design search cannot start: ${problemsText(problems)}`);
      document.body.dataset.studyState = 'invalid';
      return;
    }
    const { base, designs } = expanded;
    if (!designs.length) {
      this.setStatus('No design fits in the string: try fewer tools, a smaller spacing or a smaller distance above the bit.');
      document.body.dataset.studyState = 'invalid';
      return;
    }
    // The twin first: every design is judged against its string friction.
    const cases = [twinWithoutOscillators(base), ...designs.map((d) => d.case)];
    const controller = this.begin('design', `Design: ${designs.length} designs and the twin on ${this.pool.size} workers`);
    let twin = null;
    const waiting = [];
    const candidates = [];
    const failures = [];
    const evaluate = (i, r) => {
      try {
        candidates.push(this.sl.evaluateDesign(design, designs[i - 1], r, twin));
      } catch (e) {
        failures.push(problemsText(e));
      }
    };
    try {
      const ms = await this.runCases(cases, controller, {
        label: 'Design',
        onResult: (i, r) => {
          // Keep only what the evaluation reads: a run's full series are large.
          const slim = { digest: r.digest, md_m: r.md_m, axial_force_mean_n: r.axial_force_mean_n, axial_force_cycle_amplitude_n: r.axial_force_cycle_amplitude_n };
          if (i === 0) {
            twin = r.digest;
            for (const [j, s] of waiting.splice(0)) evaluate(j, s);
          } else if (twin) evaluate(i, slim);
          else waiting.push([i, slim]);
        },
        onError: (i, e) => failures.push(`${i === 0 ? 'the twin' : `${designs[i - 1].count} tools at ${designs[i - 1].spacing_m} m`}: ${e.message}`),
      });
      if (!twin) throw new Error(`the twin without oscillators did not run (${failures[0] || 'unknown'})`);
      const result = this.sl.selectDesign(design, candidates);
      this.design = { design, result, ms, failures, caseName: design.case.name };
      this.renderDesign();
      const unsettled = candidates.filter((c) => c.settled === false).length;
      const drift = unsettled ? ` ${unsettled} of ${candidates.length} designs did not settle within their maximum duration: their figures may still be drifting.` : '';
      this.end('done', `Design search done: ${candidates.length} designs in ${(ms / 1000).toFixed(2)} s${failures.length ? ` (${failures.length} failed: ${failures[0]})` : ''}.${drift}`);
    } catch (e) {
      this.failed(e, 'design search');
    }
  }

  /** Why the best design is the best, from the trade-off curve. */
  designWords() {
    const { design, result } = this.design;
    const sys = this.system;
    const b = result.best;
    if (!b) {
      const c = result.curve[0];
      return `No design stays inside both limits${c ? `: even ${c.count} tool${c.count > 1 ? 's' : ''} ${!c.within_pressure ? `need ${withUnit('pressure', sys, c.pressure_pa)} against a budget of ${withUnit('pressure', sys, design.pressure_budget_pa)}` : `reach a fatigue utilisation of ${formatReadout(c.fatigue_utilisation * 100, 3)} %`}` : ''}.`;
    }
    const where = b.tool_md_m.map((x) => formatReadout(toDisplay('depth', sys, x), 5)).join(', ');
    let text = `Best design: ${b.count} tool${b.count > 1 ? 's' : ''}, ${withUnit('depth', sys, b.spacing_m)} apart (at ${where} ${unitLabel('depth', sys)} MD): `
      + `friction reduction ${formatReadout(b.friction_reduction * 100, 3)} %, pump pressure ${withUnit('pressure', sys, b.pressure_pa)} of a ${withUnit('pressure', sys, design.pressure_budget_pa)} budget, `
      + `fatigue utilisation ${formatReadout(b.fatigue_utilisation * 100, 3)} % (highest at ${withUnit('depth', sys, b.fatigue_md_m)} MD).`;
    const more = result.curve.filter((c) => c.count > b.count).sort((x, y) => x.count - y.count)[0];
    if (more) {
      if (!more.within_pressure) text += ` ${more.count} tools would need ${withUnit('pressure', sys, more.pressure_pa)}, over the pressure budget.`;
      else if (!more.within_fatigue) text += ` ${more.count} tools would take the alternating stress past the Goodman-corrected endurance limit (utilisation ${formatReadout(more.fatigue_utilisation * 100, 3)} %).`;
      else if (more.friction_reduction <= b.friction_reduction) text += ` More tools do not reduce the friction further (${more.count} tools: ${formatReadout(more.friction_reduction * 100, 3)} %).`;
    } else {
      text += ' It is the largest count tried; try larger counts to see where a limit binds.';
    }
    return text;
  }

  renderDesign() {
    const D = this.design;
    const words = this.$('design-words');
    const tbody = this.$('design-table');
    if (!D) {
      words.textContent = '';
      tbody.replaceChildren();
      return;
    }
    const sys = this.system;
    words.textContent = this.designWords();
    const head = el('tr', {}, ...['Tools', withUnits('Spacing', 'depth', sys), 'Friction reduction (%)', withUnits('Pressure', 'pressure', sys), 'Fatigue utilisation (%)', 'Inside both limits'].map((t) => el('th', { scope: 'col', text: t })));
    const rows = [...D.result.candidates].sort((a, b) => a.count - b.count || a.spacing_m - b.spacing_m).map((c) => el('tr', { 'data-best': String(!!D.result.best && c.count === D.result.best.count && c.spacing_m === D.result.best.spacing_m) },
      el('td', { text: String(c.count) }), el('td', { text: formatReadout(toDisplay('depth', sys, c.spacing_m), 5) }), el('td', { text: formatReadout(c.friction_reduction * 100, 3) }),
      el('td', { text: formatReadout(toDisplay('pressure', sys, c.pressure_pa), 4) }), el('td', { text: formatReadout(c.fatigue_utilisation * 100, 3) }),
      el('td', { text: c.within_pressure && c.within_fatigue ? 'yes' : !c.within_pressure ? 'no: pressure' : 'no: fatigue' })));
    tbody.replaceChildren(el('thead', {}, head), el('tbody', {}, ...rows));
    const canvas = this.$('chart-design');
    if (canvas.closest('[hidden]')) return;
    fitCanvas(canvas);
    const curve = [...D.result.curve].sort((a, b) => a.count - b.count);
    const xs = new Float64Array(curve.map((c) => c.count));
    const chart = new this.sl.LineChart('Trade-off: friction reduction and fatigue against the number of tools', 'number of tools (best spacing of each)', 'percent');
    try {
      if (xs.length) {
        chart.addSeries('friction reduction (%)', xs, new Float64Array(curve.map((c) => c.friction_reduction * 100)), COLOR_A, false);
        chart.addSeries('fatigue utilisation (%, 100 = limit)', xs, new Float64Array(curve.map((c) => c.fatigue_utilisation * 100)), COLOR_B, false);
        chart.addSeries('fatigue limit', new Float64Array([xs[0], xs[xs.length - 1]]), new Float64Array([100, 100]), '#999999', true);
      }
      const budgetTools = D.design.pressure_budget_pa / D.design.pressure_drop_per_tool_pa;
      chart.addMarker(budgetTools, `pressure budget: ${formatReadout(budgetTools, 3)} tools`);
      if (D.result.best) chart.addMarker(D.result.best.count, 'best');
      chart.draw(canvas).free();
      canvas.closest('figure').dataset.drawn = 'true';
    } catch (e) {
      console.error('design chart failed:', e);
    } finally {
      chart.free();
    }
  }

  /** Called when the tab is shown or the window resized: draw what is there. */
  shown() {
    this.updateButtons();
    this.renderSweep();
    this.drawBuckling();
    this.renderDesign();
  }
}
