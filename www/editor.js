// The case editor: groups of fields generated from the case object and the descriptions below.
// Values are kept in SI in the case; each input shows its value in the chosen unit system and
// converts what is typed back to SI. Validation messages from the Rust side are placed next to
// the field their `field` path names (or the nearest enclosing one). Case text is only ever
// set with textContent / value, never as HTML.
import { getPath, setPath, ancestors } from './casepath.js';
import { toDisplay, fromDisplay, unitLabel, formatNumber } from './units.js';
import { el } from './dom.js';
import { MAX_PHYSICAL_SI, parseList, readNumber, shownText } from './numbers.js';

// ------------------------------------------------------------------ descriptions

export { MAX_PHYSICAL_SI };

/** The largest survey file read (the solver's parseSurveyCsv refuses more than 2 MiB). */
export const MAX_SURVEY_FILE_BYTES = 2 * 1024 * 1024;

const TRAJECTORY_DEFAULTS = {
  build_and_hold: () => ({ kind: 'build_and_hold', kop_md_m: 500, build_rate_deg_per_m: 0.1, final_inclination_deg: 90, azimuth_deg: 0 }),
  survey: (c) => ({ kind: 'survey', stations: stationsFromTrajectory(c) }),
};

/** Survey stations equivalent to a build-and-hold trajectory (every 100 m and at the bends). */
export function stationsFromTrajectory(c) {
  const t = c.well.trajectory;
  const td = c.well.td_md_m;
  if (t.kind === 'survey') return t.stations.map((s) => ({ ...s }));
  const end = t.kop_md_m + t.final_inclination_deg / Math.max(t.build_rate_deg_per_m, 1e-9);
  const mds = new Set([0, t.kop_md_m, Math.min(end, td), td]);
  for (let md = 0; md <= td; md += 100) mds.add(md);
  return [...mds]
    .filter((md) => md >= 0 && md <= td)
    .sort((a, b) => a - b)
    .map((md) => ({
      md_m: md,
      inclination_deg: Math.min(t.final_inclination_deg, Math.max(0, (md - t.kop_md_m) * t.build_rate_deg_per_m)),
      azimuth_deg: t.azimuth_deg || 0,
    }));
}

const HOOK_DEFAULTS = {
  constant_speed: () => ({ kind: 'constant_speed', speed_m_per_s: 15 / 3600 }),
  table: (c) => {
    const d = c.numerics.duration_s;
    const v = c.operation.hook.speed_m_per_s ?? 15 / 3600;
    return { kind: 'table', time_s: [0, d], position_m: [0, v * d] };
  },
};
const WOB_DEFAULTS = {
  constant: (c) => ({ kind: 'constant', force_n: c.operation.wob.force_n?.[0] ?? c.operation.wob.force_n ?? 40e3 }),
  table: (c) => {
    const f = c.operation.wob.force_n ?? 40e3;
    return { kind: 'table', time_s: [0, c.numerics.duration_s], force_n: [f, f] };
  },
};
const TRANSITION_DEFAULTS = {
  parabolic: (c) => ({ kind: 'parabolic', critical_velocity_m_s: c.friction.transition.critical_velocity_m_s ?? 0.05 }),
  exponential: (c) => ({ kind: 'exponential', critical_velocity_m_s: c.friction.transition.critical_velocity_m_s ?? 0.05 }),
};
export const WAVEFORMS = {
  sine: { label: 'sine', make: () => ({ kind: 'sine' }) },
  half_sine_pulse: { label: 'half-sine pulses', make: () => ({ kind: 'half_sine_pulse', duty: 0.5 }) },
  square: { label: 'square', make: () => ({ kind: 'square' }) },
  table: { label: 'table', make: () => ({ kind: 'table', phase: [0, 0.25, 0.5, 0.75], force_fraction: [0, 1, 0, -1] }) },
};

const F = {
  num: (path, label, kind, tip, extra = {}) => ({ type: 'num', path, label, kind, tip, ...extra }),
  opt: (path, label, kind, tip, extra = {}) => ({ type: 'num', optional: true, path, label, kind, tip, ...extra }),
  text: (path, label, tip) => ({ type: 'text', path, label, tip }),
  list: (path, label, kind, tip) => ({ type: 'list', path, label, kind, tip }),
};

export const GROUPS = [
  {
    id: 'well',
    title: 'Well',
    fields: [
      F.num('well.td_md_m', 'Total depth (MD)', 'depth', 'Measured depth of the bit: the length of the string in the hole.'),
      {
        type: 'variant',
        path: 'well.trajectory',
        label: 'Trajectory',
        tip: 'How the well path is described: a vertical-build-hold shape, or survey stations.',
        variants: {
          build_and_hold: {
            label: 'vertical, build, hold',
            make: TRAJECTORY_DEFAULTS.build_and_hold,
            fields: [
              F.num('kop_md_m', 'Kick-off point (MD)', 'depth', 'Measured depth where the well starts to build angle.'),
              F.num('build_rate_deg_per_m', 'Build rate', 'build_rate', 'Constant rate of inclination change in the build section.'),
              F.num('final_inclination_deg', 'Final inclination', 'angle', 'Inclination of the tangent (hold) section; 90° is horizontal.'),
              F.num('azimuth_deg', 'Azimuth', 'angle', 'Direction of the well in plan; it does not change the forces of a planar well.'),
            ],
          },
          survey: {
            label: 'survey stations',
            make: TRAJECTORY_DEFAULTS.survey,
            fields: [{ type: 'survey', path: 'stations', label: 'Survey stations', tip: 'MD, inclination and azimuth of each station; minimum curvature between them.' }],
          },
        },
      },
    ],
  },
  {
    id: 'string',
    title: 'String',
    fields: [
      {
        type: 'table',
        path: 'string',
        label: 'String sections, from the bit up',
        rowName: 'Section',
        tip: 'The string from the bit upward; the top section fills to surface, its length is ignored.',
        min: 1,
        newRow: (c, rows) => ({ ...(rows[rows.length - 1] || {}), name: `Section ${rows.length + 1}` }),
        columns: [
          { key: 'name', label: 'Name', type: 'text', tip: 'A name for the section.' },
          { key: 'outer_diameter_m', label: 'OD', kind: 'diameter', tip: 'Outer diameter of the pipe body.' },
          { key: 'inner_diameter_m', label: 'ID', kind: 'diameter', tip: 'Inner diameter of the pipe body.' },
          { key: 'linear_mass_kg_per_m', label: 'Weight', kind: 'linear_mass', tip: 'Mass per length in air (nominal weight).' },
          { key: 'youngs_modulus_pa', label: 'E', kind: 'modulus', tip: "Young's modulus of the pipe material (steel: 206 GPa)." },
          { key: 'density_kg_m3', label: 'Density', kind: 'density', tip: 'Density of the pipe material (steel: 7850 kg/m³); with the weight it gives the steel area.' },
          { key: 'length_m', label: 'Length', kind: 'depth', tip: 'Length of the section (ignored for the top section).' },
        ],
      },
    ],
  },
  {
    id: 'hole',
    title: 'Hole and fluid',
    fields: [
      {
        type: 'table',
        path: 'hole',
        label: 'Hole sections, from the surface down',
        rowName: 'Hole section',
        tip: 'Casing and open-hole sections; the last one extends to TD.',
        min: 1,
        newRow: (c, rows) => ({ name: `Hole ${rows.length + 1}`, bottom_md_m: c.well.td_md_m, diameter_m: rows[rows.length - 1]?.diameter_m ?? 0.2159, cased: false }),
        columns: [
          { key: 'name', label: 'Name', type: 'text', tip: 'A name for the hole section.' },
          { key: 'bottom_md_m', label: 'Bottom MD', kind: 'depth', tip: 'Measured depth of the bottom of the section (the last section ends at TD).' },
          { key: 'diameter_m', label: 'Diameter', kind: 'diameter', tip: 'Hole or casing inner diameter.' },
          { key: 'cased', label: 'Cased', type: 'check', tip: 'Cased hole (for your records; friction is set per section below).' },
          { key: 'mu_static', label: 'μs', kind: 'ratio', optional: true, tip: 'Static friction coefficient of this section; empty takes the Friction group value.' },
          { key: 'mu_dynamic', label: 'μd', kind: 'ratio', optional: true, tip: 'Dynamic friction coefficient of this section; empty takes the Friction group value.' },
        ],
      },
      F.num('fluid.density_kg_m3', 'Mud density', 'density', 'Drilling fluid density; gives buoyancy.'),
      F.num('fluid.viscosity_pa_s', 'Mud viscosity', 'viscosity', 'Plastic viscosity ζ of the Bingham mud (viscous drag on the moving string, Eq. 6).'),
      F.num('fluid.eccentricity_coefficient', 'Drag increase λ', 'ratio', 'Drag increase coefficient of an eccentric string (Eq. 6); 3 in the paper.'),
      F.num('fluid.flow_rate_m3_per_s', 'Flow rate', 'flow_rate', 'Circulation rate; the annular return flow drags the string upward.'),
    ],
  },
  {
    id: 'friction',
    title: 'Friction',
    fields: [
      F.num('friction.mu_static', 'Static friction μs', 'ratio', 'Friction coefficient at rest (and the peak of the transition).'),
      F.num('friction.mu_dynamic', 'Dynamic friction μd', 'ratio', 'Friction coefficient when sliding faster than the critical velocity.'),
      {
        type: 'variant',
        path: 'friction.transition',
        label: 'Static-to-dynamic transition',
        tip: 'How μ falls from μs to μd as the sliding speed grows.',
        variants: {
          parabolic: { label: 'parabolic', make: TRANSITION_DEFAULTS.parabolic, fields: [F.num('critical_velocity_m_s', 'Critical velocity', 'velocity', 'Speed at which μ reaches μd: μ = μd + (μs − μd)(1 − |v|/vc)².')] },
          exponential: { label: 'exponential (Stribeck)', make: TRANSITION_DEFAULTS.exponential, fields: [F.num('critical_velocity_m_s', 'Critical velocity', 'velocity', 'Decay speed: μ = μd + (μs − μd)·exp(−|v|/vc).')] },
        },
      },
      F.num('friction.slip_displacement_m', 'Iwan slip displacement', 'small_length', 'Elastic travel of the contact before it slides (x_s of Eq. 7).'),
      {
        type: 'select',
        path: 'friction.normal_force',
        label: 'Contact force model',
        tip: 'Soft-string contact force (weight and tension × curvature), or the paper\'s Eq. 1 term (weight in air only).',
        options: [['soft_string', 'soft-string (Johancsik)'], ['paper', "paper's Eq. 1"]],
        default: 'soft_string',
      },
    ],
  },
  {
    id: 'oscillators',
    title: 'Oscillators',
    fields: [
      {
        type: 'table',
        path: 'oscillators',
        label: 'Oscillator tools',
        rowName: 'Oscillator',
        tip: 'Each tool is a point force FF(t) at its depth.',
        min: 0,
        newRow: (c, rows) => {
          const td = c.well.td_md_m;
          const last = rows[rows.length - 1];
          const md = last ? Math.min(td - 30, last.md_m + 300) : Math.round(td * 0.8);
          return { name: `Oscillator ${rows.length + 1}`, md_m: md, amplitude_n: last?.amplitude_n ?? 30e3, frequency_hz: last?.frequency_hz ?? 5, start_time_s: 0, waveform: { kind: 'sine' } };
        },
        columns: [
          { key: 'name', label: 'Name', type: 'text', tip: 'A name for the tool.' },
          { key: 'md_m', label: 'MD', kind: 'depth', tip: 'Measured depth of the tool.' },
          { key: 'amplitude_n', label: 'Amplitude', kind: 'force', tip: 'Peak axial force of the tool (pressure pulse × pump-open area).' },
          { key: 'frequency_hz', label: 'Frequency', kind: 'frequency', tip: 'Oscillation frequency (tools run at about 3 to 26 Hz).' },
          { key: 'start_time_s', label: 'Start', kind: 'time', tip: 'Time at which the tool starts.' },
          { key: 'waveform', label: 'Waveform', type: 'waveform', tip: 'Shape of the force over one cycle.' },
        ],
      },
    ],
  },
  {
    id: 'operation',
    title: 'Operation',
    fields: [
      {
        type: 'variant',
        path: 'operation.hook',
        label: 'Hook motion',
        tip: 'How the top of the string moves.',
        variants: {
          constant_speed: { label: 'constant speed', make: HOOK_DEFAULTS.constant_speed, fields: [F.num('speed_m_per_s', 'Hook speed (ROP)', 'hook_speed', 'The hook moves down at this speed: the rate of penetration while sliding.')] },
          table: { label: 'position table', make: HOOK_DEFAULTS.table, fields: [{ type: 'pairs', x: 'time_s', y: 'position_m', xKind: 'time', yKind: 'depth', label: 'Hook position (down) against time', tip: 'One "time, position" pair per line, linear between points.' }] },
        },
      },
      {
        type: 'variant',
        path: 'operation.wob',
        label: 'Weight on bit',
        tip: 'The force the bit pushes on the rock.',
        variants: {
          constant: { label: 'constant', make: WOB_DEFAULTS.constant, fields: [F.num('force_n', 'WOB', 'force', 'Weight on bit, constant over the run.')] },
          table: { label: 'table', make: WOB_DEFAULTS.table, fields: [{ type: 'pairs', x: 'time_s', y: 'force_n', xKind: 'time', yKind: 'force', label: 'WOB against time', tip: 'One "time, WOB" pair per line, linear between points.' }] },
        },
      },
    ],
  },
  {
    id: 'numerics',
    title: 'Numerics',
    fields: [
      F.num('numerics.ds_m', 'Space step Δs', 'depth', 'Length of one finite-difference segment of the string.'),
      { type: 'dt', path: 'numerics.dt', label: 'Time step Δt', kind: 'time', tip: 'Explicit time step; it must stay below Δs/c (c ≈ 5123 m/s in steel). "auto" takes the limit × the safety factor.' },
      F.num('numerics.dt_safety', 'Safety factor (auto Δt)', 'ratio', 'Fraction of the stability limit used when Δt is "auto".'),
      F.num('numerics.duration_s', 'Simulated time', 'time', 'Length of the simulated interval.'),
      F.opt('numerics.analysis_start_s', 'Analysis window start', 'time', 'Start of the averaging window; empty: half the simulated time.'),
      F.opt('numerics.analysis_end_s', 'Analysis window end', 'time', 'End of the averaging window; empty: the end of the run.'),
      F.list('numerics.probe_md_m', 'Probe depths', 'depth', 'Depths where displacement, velocity and friction are recorded against time; separate by commas.'),
      F.list('numerics.snapshot_times_s', 'Snapshot times', 'time', 'Times at which the force along the string is recorded; separate by commas.'),
      F.num('numerics.record_interval_s', 'Record interval', 'time', 'Time between recorded samples of the time series.'),
    ],
  },
];

// ------------------------------------------------------------------ the editor

let uid = 0;
const nextId = (p) => `f${++uid}-${p.replace(/[^a-z0-9]+/gi, '-')}`;


export class Editor {
  /**
   * @param root   the element to fill
   * @param app    {getCase(), getSystem(), onEdit(structural: boolean, path: string)}
   */
  constructor(root, app) {
    this.root = root;
    this.app = app;
    this.fields = new Map(); // path → {input, error}
    this.localErrors = new Map(); // path → message (text that does not parse)
    this.openGroups = new Set(GROUPS.map((g) => g.id));
  }

  get case() {
    return this.app.getCase();
  }
  get system() {
    return this.app.getSystem();
  }

  /** Rebuild every field from the case (after a preset, a load, a row change, a unit switch). */
  render() {
    const focusedPath = document.activeElement?.dataset?.path;
    for (const d of this.root.querySelectorAll('details.group')) {
      if (d.open) this.openGroups.add(d.dataset.group);
      else this.openGroups.delete(d.dataset.group);
    }
    this.fields.clear();
    this.localErrors.clear();
    const frag = document.createDocumentFragment();
    frag.append(this.renderHeader());
    this.general = el('ul', { class: 'general-errors', id: 'general-errors', 'aria-live': 'polite' });
    frag.append(this.general);
    for (const g of GROUPS) {
      const body = el('div', { class: 'group-body' });
      for (const f of g.fields) body.append(this.renderField(f, ''));
      const det = el('details', { class: 'group', 'data-group': g.id, open: this.openGroups.has(g.id) }, el('summary', { text: g.title }), body);
      frag.append(det);
    }
    this.root.replaceChildren(frag);
    if (focusedPath) {
      const again = this.root.querySelector(`[data-path="${CSS.escape(focusedPath)}"]`);
      again?.focus();
    }
  }

  renderHeader() {
    const wrap = el('div', { class: 'case-head' });
    wrap.append(this.textField({ path: 'name', label: 'Case name', tip: 'A name for this case (shown in exports).' }));
    return wrap;
  }

  register(path, input, error) {
    this.fields.set(path, { input, error });
  }

  /** Re-resolve a relative path inside a variant/table. */
  renderField(f, base) {
    const path = base ? `${base}.${f.path}` : f.path;
    switch (f.type) {
      case 'num':
        return this.numField({ ...f, path });
      case 'text':
        return this.textField({ ...f, path });
      case 'list':
        return this.listField({ ...f, path });
      case 'select':
        return this.selectField({ ...f, path });
      case 'variant':
        return this.variantField({ ...f, path });
      case 'table':
        return this.tableField({ ...f, path });
      case 'pairs':
        return this.pairsField({ ...f, path });
      case 'survey':
        return this.surveyField({ ...f, path });
      case 'dt':
        return this.dtField({ ...f, path });
      default:
        throw new Error(`unknown field type ${f.type}`);
    }
  }

  fieldShell(f, input, { unit } = {}) {
    const id = input.id || (input.id = nextId(f.path));
    const error = el('div', { class: 'field-error', id: `${id}-err`, 'aria-live': 'polite' });
    input.setAttribute('aria-describedby', error.id);
    input.dataset.path = f.path;
    if (f.tip) input.title = f.tip;
    const label = el('label', { for: id, title: f.tip }, el('span', { text: f.label }));
    const row = el('div', { class: 'field', 'data-field': f.path }, label, el('div', { class: 'input-wrap' }, input, unit ? el('span', { class: 'unit', text: unit }) : null), error);
    this.register(f.path, input, error);
    return row;
  }

  numInput(path, kind, optional, ariaLabel, tip) {
    const v = getPath(this.case, path);
    const input = el('input', {
      type: 'text',
      inputmode: 'decimal',
      autocomplete: 'off',
      spellcheck: 'false',
      class: 'num',
      value: shownText(kind, this.system, v),
      placeholder: optional ? 'default' : '',
      'aria-label': ariaLabel,
      title: tip,
    });
    input.dataset.path = path;
    input.dataset.kind = kind;
    input.addEventListener('input', () => {
      const { si, error } = readNumber(input.value, { kind, system: this.system, optional });
      if (error) {
        this.localErrors.set(path, error);
      } else {
        this.localErrors.delete(path);
        setPath(this.case, path, si);
      }
      this.app.onEdit(false, path);
    });
    return input;
  }

  numField(f) {
    const input = this.numInput(f.path, f.kind, f.optional, f.label, f.tip);
    return this.fieldShell(f, input, { unit: unitLabel(f.kind, this.system) });
  }

  textField(f) {
    const input = el('input', { type: 'text', value: getPath(this.case, f.path) ?? '', autocomplete: 'off' });
    input.addEventListener('input', () => {
      setPath(this.case, f.path, input.value);
      this.app.onEdit(false, f.path);
    });
    return this.fieldShell(f, input);
  }

  listField(f) {
    const values = getPath(this.case, f.path) || [];
    const input = el('input', {
      type: 'text',
      autocomplete: 'off',
      value: values.map((v) => formatNumber(toDisplay(f.kind, this.system, v), 8)).join(', '),
    });
    input.addEventListener('input', () => {
      try {
        const nums = parseList(input.value);
        this.localErrors.delete(f.path);
        setPath(this.case, f.path, nums.map((x) => fromDisplay(f.kind, this.system, x)));
      } catch (e) {
        this.localErrors.set(f.path, e.message);
      }
      this.app.onEdit(false, f.path);
    });
    return this.fieldShell(f, input, { unit: unitLabel(f.kind, this.system) });
  }

  selectField(f) {
    const select = el('select');
    for (const [value, label] of f.options) select.append(el('option', { value, text: label }));
    select.value = getPath(this.case, f.path) ?? f.default;
    select.addEventListener('change', () => {
      setPath(this.case, f.path, select.value);
      this.app.onEdit(false, f.path);
    });
    return this.fieldShell(f, select);
  }

  variantField(f) {
    const current = getPath(this.case, f.path) || {};
    const select = el('select');
    for (const [kind, v] of Object.entries(f.variants)) select.append(el('option', { value: kind, text: v.label }));
    select.value = current.kind;
    select.addEventListener('change', () => {
      setPath(this.case, f.path, f.variants[select.value].make(this.case));
      this.app.onEdit(true, f.path);
    });
    const shell = this.fieldShell({ ...f, path: `${f.path}.kind` }, select);
    // Errors about the whole variant object land on its selector too.
    this.register(f.path, select, shell.querySelector('.field-error'));
    const box = el('div', { class: 'variant' }, shell);
    const variant = f.variants[current.kind];
    if (variant) for (const sub of variant.fields) box.append(this.renderField(sub, f.path));
    return box;
  }

  dtField(f) {
    const v = getPath(this.case, f.path);
    const select = el('select', { 'aria-label': 'Time step mode' }, el('option', { value: 'seconds', text: 'fixed' }), el('option', { value: 'auto', text: 'auto' }));
    select.value = v === 'auto' ? 'auto' : 'seconds';
    select.title = f.tip;
    select.addEventListener('change', () => {
      setPath(this.case, f.path, select.value === 'auto' ? 'auto' : 4e-4);
      this.app.onEdit(true, f.path);
    });
    const wrap = el('div', { class: 'dt' }, select);
    let input = select;
    if (v !== 'auto') {
      input = this.numInput(f.path, f.kind, false, f.label, f.tip);
      wrap.append(input);
    }
    const shell = this.fieldShell(f, input, { unit: v === 'auto' ? '' : unitLabel(f.kind, this.system) });
    shell.querySelector('.input-wrap').prepend(select);
    return shell;
  }

  tableField(f) {
    const rows = getPath(this.case, f.path) || [];
    const head = el('tr');
    for (const c of f.columns) {
      const unit = c.kind ? unitLabel(c.kind, this.system) : '';
      head.append(el('th', { scope: 'col', title: c.tip, class: `col-${c.key}`, text: unit ? `${c.label} (${unit})` : c.label }));
    }
    head.append(el('th', { scope: 'col', class: 'row-actions', text: '' }));
    const body = el('tbody');
    rows.forEach((row, i) => {
      const tr = el('tr');
      const rowPath = `${f.path}[${i}]`;
      for (const c of f.columns) {
        const path = `${rowPath}.${c.key}`;
        const aria = `${f.rowName} ${i + 1} ${c.label}${c.kind && unitLabel(c.kind, this.system) ? ` (${unitLabel(c.kind, this.system)})` : ''}`;
        const error = el('div', { class: 'field-error' });
        let input;
        if (c.type === 'text') {
          input = el('input', { type: 'text', value: row[c.key] ?? '', 'aria-label': aria, title: c.tip, autocomplete: 'off' });
          input.addEventListener('input', () => {
            setPath(this.case, path, input.value);
            this.app.onEdit(false, path);
          });
        } else if (c.type === 'check') {
          input = el('input', { type: 'checkbox', checked: !!row[c.key], 'aria-label': aria, title: c.tip });
          input.addEventListener('change', () => {
            setPath(this.case, path, input.checked);
            this.app.onEdit(false, path);
          });
        } else if (c.type === 'waveform') {
          input = this.waveformCell(path, row[c.key] || { kind: 'sine' }, aria, c.tip, error);
        } else {
          input = this.numInput(path, c.kind, c.optional, aria, c.tip);
        }
        if (input.dataset) input.dataset.path = path;
        const cellInput = input.querySelector?.('select') || input;
        const eid = nextId(path);
        error.id = `${eid}-err`;
        cellInput.setAttribute('aria-describedby', error.id);
        this.register(path, cellInput, error);
        tr.append(el('td', { 'data-field': path, class: `col-${c.key}` }, input, error));
      }
      const actions = el('td', { class: 'row-actions' });
      const btn = (label, text, disabled, fn) => {
        const b = el('button', { type: 'button', class: 'mini', 'aria-label': label, title: label, text, disabled });
        b.addEventListener('click', fn);
        return b;
      };
      actions.append(
        btn(`Move ${f.rowName.toLowerCase()} ${i + 1} up`, '↑', i === 0, () => this.moveRow(f.path, i, -1)),
        btn(`Move ${f.rowName.toLowerCase()} ${i + 1} down`, '↓', i === rows.length - 1, () => this.moveRow(f.path, i, 1)),
        btn(`Remove ${f.rowName.toLowerCase()} ${i + 1}`, '✕', rows.length <= (f.min ?? 0), () => this.removeRow(f.path, i)),
      );
      tr.append(actions);
      body.append(tr);
    });
    const table = el('table', { class: 'grid', 'data-table': f.path }, el('caption', { text: f.label, title: f.tip }), el('thead', {}, head), body);
    const add = el('button', { type: 'button', class: 'add-row', text: `Add ${f.rowName.toLowerCase()}` });
    add.addEventListener('click', () => {
      const list = getPath(this.case, f.path) || [];
      list.push(f.newRow(this.case, list));
      setPath(this.case, f.path, list);
      this.app.onEdit(true, f.path);
    });
    const error = el('div', { class: 'field-error', id: nextId(f.path) + '-err' });
    this.register(f.path, add, error);
    return el('div', { class: 'table-field', 'data-field': f.path }, el('div', { class: 'table-scroll' }, table), add, error);
  }

  waveformCell(path, wf, aria, tip, error) {
    const select = el('select', { 'aria-label': aria, title: tip });
    for (const [kind, w] of Object.entries(WAVEFORMS)) select.append(el('option', { value: kind, text: w.label }));
    select.value = wf.kind;
    select.dataset.path = path;
    select.addEventListener('change', () => {
      setPath(this.case, path, WAVEFORMS[select.value].make());
      this.app.onEdit(true, path);
    });
    const wrap = el('div', { class: 'waveform' }, select);
    if (wf.kind === 'half_sine_pulse') {
      const duty = this.numInput(`${path}.duty`, 'ratio', false, `${aria} duty`, 'Fraction of the period that each pulse lasts (0.01 to 1).');
      duty.classList.add('duty');
      this.register(`${path}.duty`, duty, error);
      wrap.append(el('label', { class: 'inline', text: 'duty ' }, duty));
    } else if (wf.kind === 'table') {
      wrap.append(this.pairsArea(path, 'phase', 'force_fraction', 'ratio', 'ratio', `${aria}: phase, force fraction per line`, 'One "phase, fraction of amplitude" pair per line, phase in [0, 1).'));
    }
    return wrap;
  }

  moveRow(path, i, d) {
    const list = getPath(this.case, path);
    const j = i + d;
    if (!list || j < 0 || j >= list.length) return;
    [list[i], list[j]] = [list[j], list[i]];
    this.app.onEdit(true, path);
    this.root.querySelector(`[aria-label$="${i + d + 1} ${d < 0 ? 'up' : 'down'}"]`)?.focus();
  }

  removeRow(path, i) {
    const list = getPath(this.case, path);
    list.splice(i, 1);
    this.app.onEdit(true, path);
  }

  /** A textarea of "x, y" lines bound to two parallel arrays. */
  pairsArea(base, xKey, yKey, xKind, yKind, aria, tip) {
    const xs = getPath(this.case, `${base}.${xKey}`) || [];
    const ys = getPath(this.case, `${base}.${yKey}`) || [];
    const lines = xs.map((x, i) => `${formatNumber(toDisplay(xKind, this.system, x), 8)}, ${formatNumber(toDisplay(yKind, this.system, ys[i]), 8)}`);
    const area = el('textarea', { rows: Math.min(8, Math.max(3, lines.length)), 'aria-label': aria, title: tip, spellcheck: 'false' });
    area.value = lines.join('\n');
    area.dataset.path = `${base}.${xKey}`;
    area.addEventListener('input', () => {
      const parsed = parseRows(area.value, 2);
      if (parsed.error) {
        this.localErrors.set(`${base}.${xKey}`, parsed.error);
      } else {
        this.localErrors.delete(`${base}.${xKey}`);
        setPath(this.case, `${base}.${xKey}`, parsed.rows.map((r) => fromDisplay(xKind, this.system, r[0])));
        setPath(this.case, `${base}.${yKey}`, parsed.rows.map((r) => fromDisplay(yKind, this.system, r[1])));
      }
      this.app.onEdit(false, `${base}.${xKey}`);
    });
    return area;
  }

  pairsField(f) {
    const xUnit = unitLabel(f.xKind, this.system);
    const yUnit = unitLabel(f.yKind, this.system);
    const label = `${f.label} (${xUnit}, ${yUnit})`;
    const area = this.pairsArea(f.path, f.x, f.y, f.xKind, f.yKind, label, f.tip);
    const shell = this.fieldShell({ ...f, path: `${f.path}.${f.x}`, label }, area);
    this.register(`${f.path}.${f.y}`, area, shell.querySelector('.field-error'));
    shell.classList.add('wide');
    return shell;
  }

  surveyField(f) {
    const stations = getPath(this.case, f.path) || [];
    const du = unitLabel('depth', this.system);
    const lines = stations.map((s) => `${formatNumber(toDisplay('depth', this.system, s.md_m), 8)}, ${formatNumber(s.inclination_deg, 8)}, ${formatNumber(s.azimuth_deg, 8)}`);
    const area = el('textarea', { rows: 8, spellcheck: 'false', class: 'survey' });
    area.value = lines.join('\n');
    const apply = (text) => {
      const parsed = parseRows(text, 3);
      if (parsed.error) {
        this.localErrors.set(f.path, parsed.error);
      } else {
        this.localErrors.delete(f.path);
        setPath(this.case, f.path, parsed.rows.map((r) => ({ md_m: fromDisplay('depth', this.system, r[0]), inclination_deg: r[1], azimuth_deg: r[2] })));
      }
    };
    area.addEventListener('input', () => {
      apply(area.value);
      this.app.onEdit(false, f.path);
    });
    const file = el('input', { type: 'file', accept: '.csv,.txt,text/csv,text/plain', 'aria-label': 'Load survey stations from a CSV file' });
    file.addEventListener('change', async () => {
      const picked = file.files[0];
      file.value = '';
      if (!picked) return;
      // Survey files go through the solver's own CSV reader (parseSurveyCsv): it knows header
      // names and units, and names the row and column of a bad cell. Its size limit is checked
      // here first, so a huge file is never read into memory.
      if (picked.size > MAX_SURVEY_FILE_BYTES) {
        this.localErrors.set(f.path, `${picked.name} is ${(picked.size / 1048576).toFixed(1)} MB, more than the ${MAX_SURVEY_FILE_BYTES / 1048576} MB a survey file may have`);
        this.app.onEdit(false, f.path);
        return;
      }
      const text = await picked.text();
      if (!this.app.parseSurvey) {
        area.value = text.trim();
        apply(area.value);
        this.app.onEdit(true, f.path);
        return;
      }
      let stations;
      try {
        stations = this.app.parseSurvey(text);
      } catch (problems) {
        // A SolverError: its field errors name the row and column of each bad cell.
        const list = problems?.fields?.length ? problems.fields.map((p) => p.message) : [String(problems?.message || problems)];
        const more = list.length > 3 ? ` (and ${list.length - 3} more)` : '';
        this.localErrors.set(f.path, `${picked.name}: ${list.slice(0, 3).join('; ')}${more}`);
        this.app.onEdit(false, f.path);
        return;
      }
      this.localErrors.delete(f.path);
      setPath(this.case, f.path, stations);
      this.app.onEdit(true, f.path);
    });
    const label = `${f.label}: MD (${du}), inclination (°), azimuth (°) per line`;
    const shell = this.fieldShell({ ...f, label }, area);
    shell.classList.add('wide');
    shell.append(el('div', { class: 'hint' }, el('span', { text: 'Paste from a spreadsheet, or load a CSV: ' }), file));
    return shell;
  }

  /** Show the Rust side's messages next to their fields; returns those with no field. */
  showErrors(errors) {
    for (const { input, error } of this.fields.values()) {
      error.textContent = '';
      input.removeAttribute('aria-invalid');
      input.classList?.remove('invalid');
    }
    const all = [...errors, ...[...this.localErrors].map(([field, message]) => ({ field, message }))];
    const unplaced = [];
    for (const e of all) {
      const target = ancestors(e.field || '').map((p) => this.fields.get(p)).find(Boolean);
      if (!target) {
        unplaced.push(e);
        continue;
      }
      const exact = this.fields.get(e.field);
      const message = tidyMessage(e.message, this.system);
      const text = exact ? message : `${e.field}: ${message}`;
      target.error.textContent = target.error.textContent ? `${target.error.textContent}; ${text}` : text;
      target.input.setAttribute('aria-invalid', 'true');
      target.input.classList?.add('invalid');
    }
    this.general.replaceChildren(...unplaced.map((e) => el('li', { text: e.field ? `${e.field}: ${tidyMessage(e.message, this.system)}` : tidyMessage(e.message, this.system) })));
    return unplaced;
  }

  hasLocalErrors() {
    return this.localErrors.size > 0;
  }
}

/**
 * A validation message for the page: long floats rounded, and "<number> m" / "<number> N"
 * shown in the chosen unit system (the Rust side writes SI).
 */
export function tidyMessage(message, system) {
  const round = (x) => String(Number(Number(x).toPrecision(6)));
  return String(message).replace(/(-?\d+(?:\.\d+)?(?:e[-+]?\d+)?)( ?)(m|N)\b(?![/²³·])/g, (all, num, sp, unit) => {
    const kind = unit === 'm' ? 'depth' : 'force';
    const shown = toDisplay(kind, system, Number(num));
    return `${round(shown)} ${unitLabel(kind, system)}`;
  }).replace(/-?\d+\.\d{6,}(?:e[-+]?\d+)?/g, (x) => round(x));
}

/** Rows of numbers from pasted text (commas, semicolons, tabs or spaces); a header line is skipped. */
export function parseRows(text, width) {
  const rows = [];
  const lines = text.split(/\r?\n/);
  for (let i = 0; i < lines.length; i++) {
    const line = lines[i].trim();
    if (!line || line.startsWith('#')) continue;
    const cells = line.split(/[,;\t ]+/).filter(Boolean);
    const nums = cells.map(Number);
    if (nums.some((x) => !Number.isFinite(x))) {
      if (rows.length === 0 && i === lines.findIndex((l) => l.trim())) continue; // header
      return { error: `line ${i + 1}: "${line}" is not ${width} numbers` };
    }
    if (nums.length < width) return { error: `line ${i + 1}: needs ${width} numbers, has ${nums.length}` };
    rows.push(nums.slice(0, width));
  }
  return { rows };
}
