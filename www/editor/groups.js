// What the case editor shows: every group of fields described once, with their defaults.
// Each field has a path, a label, a unit kind and a tip; a variant or a new table row takes its
// defaults from here.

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
            fields: [
              {
                type: 'survey',
                path: 'stations',
                label: 'Survey stations',
                tip: 'MD, inclination and azimuth of each station; minimum curvature between them.',
              },
            ],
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
        newRow: (_c, rows) => ({ ...(rows[rows.length - 1] || {}), name: `Section ${rows.length + 1}` }),
        columns: [
          { key: 'name', label: 'Name', type: 'text', tip: 'A name for the section.' },
          { key: 'outer_diameter_m', label: 'OD', kind: 'diameter', tip: 'Outer diameter of the pipe body.' },
          { key: 'inner_diameter_m', label: 'ID', kind: 'diameter', tip: 'Inner diameter of the pipe body.' },
          {
            key: 'linear_mass_kg_per_m',
            label: 'Weight',
            kind: 'linear_mass',
            tip: 'Nominal (adjusted) mass per length in air, tool joints included: the string’s weight, and the steel the mud buoys.',
          },
          {
            key: 'plain_end_mass_kg_per_m',
            label: 'Plain-end weight',
            kind: 'linear_mass',
            optional: true,
            tip: 'Mass per length of the pipe body alone (no tool joints): its steel area gives the stiffness and the stress. Empty: the weight is all pipe body.',
          },
          { key: 'youngs_modulus_pa', label: 'E', kind: 'modulus', tip: "Young's modulus of the pipe material (steel: 206 GPa)." },
          {
            key: 'density_kg_m3',
            label: 'Density',
            kind: 'steel_density',
            tip: 'Density of the pipe material (steel: 7850 kg/m³); with the weight it gives the steel area.',
          },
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
        newRow: (c, rows) => ({
          name: `Hole ${rows.length + 1}`,
          bottom_md_m: c.well.td_md_m,
          diameter_m: rows[rows.length - 1]?.diameter_m ?? 0.2159,
          cased: false,
        }),
        columns: [
          { key: 'name', label: 'Name', type: 'text', tip: 'A name for the hole section.' },
          {
            key: 'bottom_md_m',
            label: 'Bottom MD',
            kind: 'depth',
            tip: 'Measured depth of the bottom of the section (the last section ends at TD).',
          },
          { key: 'diameter_m', label: 'Diameter', kind: 'diameter', tip: 'Hole or casing inner diameter.' },
          {
            key: 'cased',
            label: 'Cased',
            type: 'check',
            tip: 'Cased hole: the broomstick and the friction fit (Studies tab) give cased and open hole their own factors.',
          },
          {
            key: 'mu_static',
            label: 'μs',
            kind: 'ratio',
            optional: true,
            tip: 'Static friction coefficient of this section; empty takes the Friction group value.',
          },
          {
            key: 'mu_dynamic',
            label: 'μd',
            kind: 'ratio',
            optional: true,
            tip: 'Dynamic friction coefficient of this section; empty takes the Friction group value.',
          },
        ],
      },
      F.num('fluid.density_kg_m3', 'Mud density', 'density', 'Drilling fluid density; gives buoyancy.'),
      F.num(
        'fluid.viscosity_pa_s',
        'Mud viscosity',
        'viscosity',
        'Plastic viscosity ζ of the Bingham mud (viscous drag on the moving string, Eq. 6).',
      ),
      F.num(
        'fluid.eccentricity_coefficient',
        'Drag increase λ',
        'ratio',
        'Drag increase coefficient of an eccentric string (Eq. 6); 3 in the paper.',
      ),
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
          parabolic: {
            label: 'parabolic',
            make: TRANSITION_DEFAULTS.parabolic,
            fields: [
              F.num(
                'critical_velocity_m_s',
                'Critical velocity',
                'velocity',
                'Speed at which μ reaches μd: μ = μd + (μs − μd)(1 − |v|/vc)².',
              ),
            ],
          },
          exponential: {
            label: 'exponential (Stribeck)',
            make: TRANSITION_DEFAULTS.exponential,
            fields: [F.num('critical_velocity_m_s', 'Critical velocity', 'velocity', 'Decay speed: μ = μd + (μs − μd)·exp(−|v|/vc).')],
          },
        },
      },
      F.num(
        'friction.slip_displacement_m',
        'Iwan slip displacement',
        'small_length',
        'Elastic travel of the contact before it slides (x_s of Eq. 7).',
      ),
      {
        type: 'select',
        path: 'friction.normal_force',
        label: 'Contact force model',
        tip: "Soft-string contact force (weight and tension × curvature), or the paper's Eq. 1 term (weight in air only).",
        options: [
          ['soft_string', 'soft-string (Johancsik)'],
          ['paper', "paper's Eq. 1"],
        ],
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
          return {
            name: `Oscillator ${rows.length + 1}`,
            md_m: md,
            amplitude_n: last?.amplitude_n ?? 30e3,
            frequency_hz: last?.frequency_hz ?? 5,
            start_time_s: 0,
            waveform: { kind: 'sine' },
          };
        },
        columns: [
          { key: 'name', label: 'Name', type: 'text', tip: 'A name for the tool.' },
          { key: 'md_m', label: 'MD', kind: 'depth', tip: 'Measured depth of the tool.' },
          {
            key: 'spec',
            label: 'Given by',
            type: 'tool-source',
            tip: 'Force and frequency, or the tool’s spec: a pressure pulse ΔP on the shock sub’s pump-open area (force = ΔP × area) and a frequency that follows the flow rate (Hole and fluid). The generic example tools carry typical figures for their size, not any maker’s data.',
          },
          {
            key: 'amplitude_n',
            label: 'Amplitude',
            kind: 'force',
            specCell: 'amplitude',
            tip: 'Peak axial force of the tool: pressure pulse × pump-open area (given, or from the spec).',
          },
          {
            key: 'frequency_hz',
            label: 'Frequency',
            kind: 'frequency',
            specCell: 'frequency',
            tip: 'Oscillation frequency (tools run at about 3 to 26 Hz): given, or from the spec at the flow rate.',
          },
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
          constant_speed: {
            label: 'constant speed',
            make: HOOK_DEFAULTS.constant_speed,
            fields: [
              F.num(
                'speed_m_per_s',
                'Hook speed (ROP)',
                'hook_speed',
                'The hook moves down at this speed: the rate of penetration while sliding.',
              ),
            ],
          },
          table: {
            label: 'position table',
            make: HOOK_DEFAULTS.table,
            fields: [
              {
                type: 'pairs',
                x: 'time_s',
                y: 'position_m',
                xKind: 'time',
                yKind: 'depth',
                label: 'Hook position (down) against time',
                tip: 'One "time, position" pair per line, linear between points.',
              },
            ],
          },
        },
      },
      {
        type: 'variant',
        path: 'operation.wob',
        label: 'Weight on bit',
        tip: 'The force the bit pushes on the rock.',
        variants: {
          constant: {
            label: 'constant',
            make: WOB_DEFAULTS.constant,
            fields: [F.num('force_n', 'WOB', 'force', 'Weight on bit, constant over the run.')],
          },
          table: {
            label: 'table',
            make: WOB_DEFAULTS.table,
            fields: [
              {
                type: 'pairs',
                x: 'time_s',
                y: 'force_n',
                xKind: 'time',
                yKind: 'force',
                label: 'WOB against time',
                tip: 'One "time, WOB" pair per line, linear between points.',
              },
            ],
          },
        },
      },
    ],
  },
  {
    id: 'numerics',
    title: 'Numerics',
    fields: [
      F.num('numerics.ds_m', 'Space step Δs', 'depth', 'Length of one finite-difference segment of the string.'),
      {
        type: 'dt',
        path: 'numerics.dt',
        label: 'Time step Δt',
        kind: 'time',
        tip: 'Explicit time step; it must stay below Δs/c (c ≈ 5123 m/s in steel). "auto" takes the limit × the safety factor.',
      },
      F.num('numerics.dt_safety', 'Safety factor (auto Δt)', 'ratio', 'Fraction of the stability limit used when Δt is "auto".'),
      F.num('numerics.duration_s', 'Simulated time', 'time', 'Length of the simulated interval.'),
      {
        type: 'settle',
        path: 'numerics.settle',
        label: 'Run length',
        tip: 'The simulated time, or until settled: the run goes on past it until it is past its start-up transient and its mean hook load is known within the tolerance (95 %), up to the longest run.',
      },
      F.opt('numerics.analysis_start_s', 'Analysis window start', 'time', 'Start of the averaging window; empty: half the simulated time.'),
      F.opt('numerics.analysis_end_s', 'Analysis window end', 'time', 'End of the averaging window; empty: the end of the run.'),
      F.list(
        'numerics.probe_md_m',
        'Probe depths',
        'depth',
        'Depths where displacement, velocity and friction are recorded against time; separate by commas.',
      ),
      F.list(
        'numerics.snapshot_times_s',
        'Snapshot times',
        'time',
        'Times at which the force along the string is recorded; separate by commas.',
      ),
      F.num('numerics.record_interval_s', 'Record interval', 'time', 'Time between recorded samples of the time series.'),
    ],
  },
];
