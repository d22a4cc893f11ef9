//! The case: everything a user sets up, as a versioned serde schema.
//!
//! All quantities are SI, with the unit in the field name. Angles in the schema are in degrees
//! (the drilling convention); everything inside the solver is in radians.

mod presets;
mod survey;
mod validate;

pub use presets::{
    example_tools, paper_case, preset, preset_names, turning_survey_case, ExampleTool,
};
pub use survey::{parse_survey_csv, MAX_SURVEY_BYTES, MAX_SURVEY_ROWS};
/// CSV helpers the other file readers share.
pub(crate) use survey::{separator as csv_separator, truncate as quoted_cell};
pub use validate::{validate_fields, FieldError, MAX_OSCILLATORS};

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The schema version written into every case. Bump it with a migration in `migrate`.
pub const SCHEMA_VERSION: u32 = 1;

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// The case file's format version; this SlideLab reads 1.
    pub schema_version: u32,
    /// A short name for the case.
    #[serde(default)]
    pub name: String,
    /// Free text about the case (Markdown on the page).
    #[serde(default)]
    pub notes: String,
    /// The well's depth and trajectory.
    pub well: Well,
    /// Hole sections from the surface down; the last one extends to TD.
    pub hole: Vec<HoleSection>,
    /// String sections from the bit up; the last (top) one fills to surface, its length is ignored.
    pub string: Vec<StringSection>,
    /// The drilling fluid.
    pub fluid: Fluid,
    /// Friction between string and wall.
    pub friction: Friction,
    /// How the hook moves and the weight on bit.
    pub operation: Operation,
    /// The axial oscillators (drag reduction tools) on the string.
    #[serde(default)]
    pub oscillators: Vec<Oscillator>,
    /// Grid, time step, duration and what to record.
    pub numerics: Numerics,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Well {
    /// Total depth: the bit's measured depth, m.
    pub td_md_m: f64,
    /// The well's path: build-and-hold or survey stations.
    pub trajectory: Trajectory,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Trajectory {
    /// Vertical to the kick-off point, a constant build, then a tangent at the final inclination.
    BuildAndHold {
        /// Measured depth of the kick-off point, m.
        kop_md_m: f64,
        /// Build rate, degrees per metre.
        build_rate_deg_per_m: f64,
        /// Inclination of the tangent, degrees from vertical.
        final_inclination_deg: f64,
        /// Azimuth of the well, degrees.
        #[serde(default)]
        azimuth_deg: f64,
    },
    /// Survey stations, interpolated by minimum curvature; straight beyond the last one.
    Survey {
        /// The stations from the surface down.
        stations: Vec<SurveyStation>,
    },
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Copy, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SurveyStation {
    /// Measured depth of the station, m.
    pub md_m: f64,
    /// Inclination, degrees from vertical.
    pub inclination_deg: f64,
    /// Azimuth, degrees.
    pub azimuth_deg: f64,
}

impl SurveyStation {
    /// The angle between this station's direction and `next`'s, in radians (the dogleg of the
    /// arc between them): 2·asin(|t₂ − t₁|/2) with t the unit tangents, as in minimum curvature.
    pub fn dogleg_to_rad(&self, next: &SurveyStation) -> f64 {
        let tangent = |s: &SurveyStation| {
            let (i, a) = (s.inclination_deg.to_radians(), s.azimuth_deg.to_radians());
            [
                libm::sin(i) * libm::cos(a),
                libm::sin(i) * libm::sin(a),
                libm::cos(i),
            ]
        };
        let (t1, t2) = (tangent(self), tangent(next));
        let chord = (0..3).map(|k| (t2[k] - t1[k]).powi(2)).sum::<f64>().sqrt();
        2.0 * libm::asin((0.5 * chord).min(1.0))
    }
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HoleSection {
    /// A label for the section.
    #[serde(default)]
    pub name: String,
    /// Measured depth of the section's bottom, m (the last section's bottom is TD whatever is
    /// set).
    pub bottom_md_m: f64,
    /// Hole (or casing inner) diameter, m.
    pub diameter_m: f64,
    /// Whether the section is cased.
    #[serde(default)]
    pub cased: bool,
    /// Static friction coefficient of this section; absent takes the case's `friction` value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_static: Option<f64>,
    /// Dynamic friction coefficient of this section; absent takes the case's `friction` value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_dynamic: Option<f64>,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StringSection {
    /// A label for the section.
    #[serde(default)]
    pub name: String,
    /// Outer diameter, m.
    pub outer_diameter_m: f64,
    /// Inner diameter, m.
    pub inner_diameter_m: f64,
    /// Nominal (adjusted) mass per metre in air, kg/m, tool joints included as the field gives
    /// it: the string's mass and weight, and with the steel density the volume of steel the
    /// mud buoys.
    pub linear_mass_kg_per_m: f64,
    /// Plain-end mass per metre of the pipe body, kg/m (without tool joints or upsets): with the
    /// steel density the body's cross-section, which carries the axial stiffness and the
    /// stress. Absent: the nominal mass is all pipe body (plain pipe, collars, the paper's
    /// string).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plain_end_mass_kg_per_m: Option<f64>,
    /// Young's modulus of the steel, Pa.
    pub youngs_modulus_pa: f64,
    /// Density of the steel, kg/m³.
    pub density_kg_m3: f64,
    /// Length of the section, m (ignored for the top section, which fills to surface).
    pub length_m: f64,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Fluid {
    /// Density of the drilling fluid, kg/m³.
    pub density_kg_m3: f64,
    /// Dynamic (plastic) viscosity ζ of Eq. 6, Pa·s.
    pub viscosity_pa_s: f64,
    /// Drag increase coefficient λ of Eq. 6 (eccentricity), dimensionless.
    pub eccentricity_coefficient: f64,
    /// Circulation rate, m³/s; the annular return flow drags the string upward.
    pub flow_rate_m3_per_s: f64,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Friction {
    /// Static friction coefficient, dimensionless.
    pub mu_static: f64,
    /// Dynamic (sliding) friction coefficient, dimensionless.
    pub mu_dynamic: f64,
    /// How friction goes from static to dynamic with the sliding speed.
    pub transition: FrictionTransition,
    /// Iwan slip displacement x_s, m: the elastic travel before the contact slides.
    pub slip_displacement_m: f64,
    /// The model of the wall's contact force.
    #[serde(default)]
    pub normal_force: NormalForceModel,
    /// Where compression exceeds the helical buckling load, add the helix's wall contact
    /// r·F²/(4EI) per metre (Mitchell) to the contact force, so that lock-up comes out of the
    /// dynamics. On in the presets built for teaching, off in the paper's own case (its model
    /// has no buckling) and in files that do not set it.
    #[serde(default)]
    pub buckling_contact: bool,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Copy, Debug, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FrictionTransition {
    /// μ = μ_d + (μ_s − μ_d)(1 − |v|/v_c)² below v_c, μ_d above.
    Parabolic {
        /// Critical sliding speed v_c, m/s.
        critical_velocity_m_s: f64,
    },
    /// Stribeck: μ = μ_d + (μ_s − μ_d)·exp(−|v|/v_c).
    Exponential {
        /// Critical sliding speed v_c, m/s.
        critical_velocity_m_s: f64,
    },
}

impl FrictionTransition {
    pub fn critical_velocity_m_s(&self) -> f64 {
        match *self {
            FrictionTransition::Parabolic {
                critical_velocity_m_s,
            }
            | FrictionTransition::Exponential {
                critical_velocity_m_s,
            } => critical_velocity_m_s,
        }
    }
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Copy, Debug, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum NormalForceModel {
    /// Soft-string (Johancsik) contact force with buoyed weight and the tension × curvature term.
    #[default]
    SoftString,
    /// The paper's Eq. 1 term: N = ρ_s·A_s·g·sin θ (weight in air, no tension term).
    Paper,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Operation {
    /// How the hook moves.
    pub hook: HookMotion,
    /// Weight on bit against time.
    pub wob: WobSchedule,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum HookMotion {
    /// The hook moves down at a constant speed (the rate of penetration while sliding).
    ConstantSpeed {
        /// Hook speed, m/s, positive down.
        speed_m_per_s: f64,
    },
    /// Hook position (positive down, from its start) against time, linear between points.
    Table {
        /// Times, s, increasing.
        time_s: Vec<f64>,
        /// Hook positions at those times, m, positive down.
        position_m: Vec<f64>,
    },
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum WobSchedule {
    /// A constant weight on bit.
    Constant {
        /// Weight on bit, N.
        force_n: f64,
    },
    /// Weight on bit against time, linear between points.
    Table {
        /// Times, s, increasing.
        time_s: Vec<f64>,
        /// Weight on bit at those times, N.
        force_n: Vec<f64>,
    },
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
#[schemars(extend("anyOf" = [
    { "required": ["amplitude_n", "frequency_hz"] },
    { "required": ["spec"] }
]))]
pub struct Oscillator {
    /// A label for the tool.
    #[serde(default)]
    pub name: String,
    /// Measured depth of the tool, m.
    pub md_m: f64,
    /// Force amplitude, N. For a tool given by its `spec` this is what the spec gives (ΔP ×
    /// pump-open area), and a file may leave it out.
    #[serde(default)]
    pub amplitude_n: f64,
    /// Frequency, Hz. For a tool given by its `spec` this is what the spec's law gives at the
    /// fluid's flow rate, and a file may leave it out.
    #[serde(default)]
    pub frequency_hz: f64,
    /// When the tool starts, s.
    #[serde(default)]
    pub start_time_s: f64,
    /// The shape of the force over one period.
    pub waveform: Waveform,
    /// The tool by its spec (pressure pulse, pump-open area, frequency against flow rate)
    /// instead of by force and frequency: when given, it sets `amplitude_n` and `frequency_hz`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spec: Option<ToolSpec>,
}

/// An oscillator as its maker states it: a valve that adds a pressure pulse ΔP at a frequency
/// set by the flow through it, and a shock sub whose pump-open area turns that pulse into an
/// axial force. The force amplitude is ΔP × area; the frequency follows the fluid's flow rate.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ToolSpec {
    /// Pressure pulse ΔP of the tool, Pa: also the pressure drop the pumps pay for it.
    pub pressure_pulse_pa: f64,
    /// Pump-open area of the shock sub, m².
    pub pump_open_area_m2: f64,
    /// The frequency against the flow rate through the tool.
    pub frequency: FrequencyLaw,
}

/// How a tool's frequency follows the flow rate through it.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FrequencyLaw {
    /// Frequency proportional to the flow rate: f = k·Q.
    Linear {
        /// k: frequency per unit of flow rate, Hz per m³/s (1 Hz per L/s is 1000).
        hz_per_m3_per_s: f64,
    },
    /// Frequency against flow rate, linear between points, held beyond the ends.
    Table {
        /// Flow rates, m³/s, increasing.
        flow_rate_m3_per_s: Vec<f64>,
        /// Frequencies at those flow rates, Hz.
        frequency_hz: Vec<f64>,
    },
}

impl ToolSpec {
    /// The force amplitude, N: the pressure pulse on the pump-open area.
    pub fn amplitude_n(&self) -> f64 {
        self.pressure_pulse_pa * self.pump_open_area_m2
    }

    /// The frequency at a flow rate through the tool, Hz.
    pub fn frequency_hz(&self, flow_rate_m3_per_s: f64) -> f64 {
        match &self.frequency {
            FrequencyLaw::Linear { hz_per_m3_per_s } => hz_per_m3_per_s * flow_rate_m3_per_s,
            FrequencyLaw::Table {
                flow_rate_m3_per_s: q,
                frequency_hz,
            } => table_value(q, frequency_hz, flow_rate_m3_per_s),
        }
    }
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Waveform {
    /// A sine.
    Sine,
    /// A train of positive half-sine pulses, each lasting `duty` of the period.
    HalfSinePulse {
        /// Fraction of the period that a pulse lasts, dimensionless.
        duty: f64,
    },
    /// Plus the amplitude for the first half of the period, minus it for the second.
    Square,
    /// Force as a fraction of the amplitude against the phase in [0, 1), linear and periodic.
    Table {
        /// Phases in [0, 1), increasing.
        phase: Vec<f64>,
        /// Force at those phases as a fraction of the amplitude.
        force_fraction: Vec<f64>,
    },
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    /// Element length of the string's grid, m.
    pub ds_m: f64,
    /// Time step: seconds, or "auto" for the stability limit times `dt_safety`.
    pub dt: TimeStep,
    /// Fraction of the stability limit used when `dt` is "auto", dimensionless.
    #[serde(default = "default_dt_safety")]
    pub dt_safety: f64,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Start of the analysis window, s; by default half the duration.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis_start_s: Option<f64>,
    /// End of the analysis window, s; by default the duration.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis_end_s: Option<f64>,
    /// Measured depths where time series are recorded, m.
    #[serde(default)]
    pub probe_md_m: Vec<f64>,
    /// Times of the along-string snapshots, s.
    #[serde(default)]
    pub snapshot_times_s: Vec<f64>,
    /// Interval between recorded samples, s.
    pub record_interval_s: f64,
    /// Run on past `duration_s` until the analysis window has settled (see `Settle`); without
    /// it the run lasts exactly `duration_s`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle: Option<Settle>,
}

/// When a run has settled: the mean hook loads of the two halves of its analysis window agree
/// within `tolerance` of the larger of the mean hook load and the string's mean friction, and
/// over the window the bit moves at the hook's speed (least-squares speeds, within 10 % of the
/// hook's, or 0.1 mm/s when the hook is still). Until then the run goes on by half a window at
/// a time, the window moving with it, up to `max_duration_s`.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Copy, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Settle {
    /// Agreement of the two halves' mean hook loads, as a fraction, dimensionless.
    #[serde(default = "default_settle_tolerance")]
    pub tolerance: f64,
    /// The longest the run may go on, s.
    pub max_duration_s: f64,
}

/// The bit's speed over the window may differ from the hook's by this fraction of it
/// (plus `SETTLE_STILL_SPEED_M_S`).
pub const SETTLE_BIT_FOLLOW_FRACTION: f64 = 0.1;
pub const SETTLE_STILL_SPEED_M_S: f64 = 1e-4;

pub fn default_settle_tolerance() -> f64 {
    0.02
}

impl Settle {
    /// What the studies use when the case sets none: up to four times the case's duration,
    /// at most 600 s.
    pub fn for_studies(duration_s: f64) -> Settle {
        Settle {
            tolerance: default_settle_tolerance(),
            max_duration_s: (4.0 * duration_s).min(600.0).max(duration_s),
        }
    }
}

/// The one keyword a time step may be.
fn auto_keyword(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
    schemars::json_schema!({ "type": "string", "const": "auto" })
}

fn default_dt_safety() -> f64 {
    0.8
}

/// A time step in seconds, or the word "auto" for the stability limit times `dt_safety`.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(untagged)]
pub enum TimeStep {
    /// A time step, s.
    Seconds(f64),
    /// The word "auto".
    Keyword(
        #[schemars(schema_with = "auto_keyword")]
        #[cfg_attr(target_arch = "wasm32", tsify(type = "\"auto\""))]
        String,
    ),
}

impl Case {
    /// The case with every oscillator's amplitude set to zero: the "without oscillators" twin.
    pub fn without_oscillators(&self) -> Case {
        let mut twin = self.clone();
        for tool in &mut twin.oscillators {
            // A spec would give the force back; the twin keeps the frequency it gave.
            tool.spec = None;
            tool.amplitude_n = 0.0;
        }
        twin
    }

    /// Set every spec-form tool's `amplitude_n` and `frequency_hz` to what its spec gives at
    /// the fluid's flow rate. This is the one place a spec becomes a force and a frequency:
    /// decoding a case ends with it, so the command line, the page and the studies (which
    /// decode every case they change) run the same numbers.
    pub fn resolve_tool_specs(&mut self) {
        let flow = self.fluid.flow_rate_m3_per_s;
        for tool in &mut self.oscillators {
            if let Some(spec) = &tool.spec {
                tool.amplitude_n = spec.amplitude_n();
                tool.frequency_hz = spec.frequency_hz(flow);
            }
        }
    }

    /// The case as the studies run it: settling on, unless the case already sets it.
    pub fn settling(&self) -> Case {
        let mut c = self.clone();
        if c.numerics.settle.is_none() {
            c.numerics.settle = Some(Settle::for_studies(c.numerics.duration_s));
        }
        c
    }

    /// The longest the run can last: `duration_s`, or the settling rule's maximum.
    pub fn max_duration_s(&self) -> f64 {
        let n = &self.numerics;
        n.settle
            .map_or(n.duration_s, |s| s.max_duration_s.max(n.duration_s))
    }

    /// Analysis window in seconds, resolved against the duration.
    pub fn analysis_window_s(&self) -> (f64, f64) {
        let n = &self.numerics;
        let start = n.analysis_start_s.unwrap_or(0.5 * n.duration_s);
        let end = n.analysis_end_s.unwrap_or(n.duration_s);
        (start, end)
    }
}

impl Waveform {
    /// Force as a fraction of the amplitude at a phase in [0, 1).
    pub fn fraction_at(&self, phase: f64) -> f64 {
        use std::f64::consts::PI;
        match self {
            Waveform::Sine => libm::sin(2.0 * PI * phase),
            Waveform::HalfSinePulse { duty } => {
                if phase < *duty {
                    libm::sin(PI * phase / duty)
                } else {
                    0.0
                }
            }
            Waveform::Square => {
                if phase < 0.5 {
                    1.0
                } else {
                    -1.0
                }
            }
            Waveform::Table {
                phase: ph,
                force_fraction,
            } => periodic_table_value(ph, force_fraction, phase),
        }
    }

    /// Impulse per cycle of the positive (pushing) part, as a multiple of amplitude / frequency.
    /// Sine: 1/π; half-sine pulses of duty d: 2d/π; square: 1/2. Integrated numerically for tables.
    pub fn positive_impulse_factor(&self) -> f64 {
        use std::f64::consts::PI;
        match self {
            Waveform::Sine => 1.0 / PI,
            Waveform::HalfSinePulse { duty } => 2.0 * duty / PI,
            Waveform::Square => 0.5,
            Waveform::Table { .. } => {
                let n = 4096;
                (0..n)
                    .map(|k| self.fraction_at((k as f64 + 0.5) / n as f64).max(0.0))
                    .sum::<f64>()
                    / n as f64
            }
        }
    }
}

/// Linear interpolation in a periodic table over [0, 1); wraps from the last point to the first.
fn periodic_table_value(phase: &[f64], value: &[f64], x: f64) -> f64 {
    let n = phase.len().min(value.len());
    if n == 0 {
        return 0.0;
    }
    if n == 1 {
        return value[0];
    }
    let x = x - x.floor();
    let k = phase[..n].partition_point(|&p| p <= x);
    let (x0, y0, x1, y1) = if k == 0 {
        (phase[n - 1] - 1.0, value[n - 1], phase[0], value[0])
    } else if k == n {
        (phase[n - 1], value[n - 1], phase[0] + 1.0, value[0])
    } else {
        (phase[k - 1], value[k - 1], phase[k], value[k])
    };
    if x1 - x0 <= 0.0 {
        return y1;
    }
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// Linear interpolation in a table, held constant beyond its ends.
pub fn table_value(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len().min(ys.len());
    if n == 0 {
        return 0.0;
    }
    // A NaN argument (a NaN flow rate, say) has no place in the table: its value is NaN, for
    // validation to report.
    if x.is_nan() {
        return f64::NAN;
    }
    if n == 1 || x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    // Clamped: a table validation refuses (NaN or unordered points) must not index out of it.
    let k = xs[..n].partition_point(|&p| p <= x).clamp(1, n - 1);
    let (x0, x1, y0, y1) = (xs[k - 1], xs[k], ys[k - 1], ys[k]);
    if x1 - x0 <= 0.0 {
        return y1;
    }
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

impl HookMotion {
    /// Hook displacement (positive down) at time t.
    pub fn position_m(&self, t_s: f64) -> f64 {
        match self {
            HookMotion::ConstantSpeed { speed_m_per_s } => speed_m_per_s * t_s,
            HookMotion::Table { time_s, position_m } => table_value(time_s, position_m, t_s),
        }
    }
}

impl WobSchedule {
    pub fn force_n(&self, t_s: f64) -> f64 {
        match self {
            WobSchedule::Constant { force_n } => *force_n,
            WobSchedule::Table { time_s, force_n } => table_value(time_s, force_n, t_s),
        }
    }
}

/// Decode a case from JSON, with the path of the field at fault on failure.
pub fn from_json(text: &str) -> Result<Case, Vec<FieldError>> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value: serde_json::Value =
        serde_path_to_error::deserialize(&mut de).map_err(|e| vec![FieldError::from_serde(e)])?;
    from_value(value)
}

/// The name under which a case file points at its JSON Schema with a `"$schema"` key.
pub const SCHEMA_FILE: &str = "slidelab-case.schema.json";

/// The schema's `$id`: a URN rather than an address, since no address serves the schema; it
/// names the case's schema version, so that a version that changes the file changes the id.
pub fn schema_id() -> String {
    format!("urn:slidelab:case-schema:{SCHEMA_VERSION}")
}

/// The JSON Schema (draft 2020-12) of a case file, made from the types above: their fields,
/// types, defaults and descriptions. Ranges and the checks between fields are `validate`'s.
pub fn json_schema() -> serde_json::Value {
    let mut schema = schemars::schema_for!(Case);
    schema.insert("$id".into(), schema_id().into());
    schema.insert("title".into(), "SlideLab case".into());
    if let Some(props) = schema.get_mut("properties").and_then(|p| p.as_object_mut()) {
        props.insert(
            "$schema".into(),
            serde_json::json!({
                "description": "The JSON Schema of this file, for editors; ignored by SlideLab.",
                "type": "string"
            }),
        );
    }
    schema.to_value()
}

/// Decode a case from a JSON value, migrating older schema versions first.
pub fn from_value(mut value: serde_json::Value) -> Result<Case, Vec<FieldError>> {
    // An editor's pointer at the schema: checked for its type and dropped.
    if let Some(obj) = value.as_object_mut() {
        if let Some(s) = obj.remove("$schema") {
            if !s.is_string() {
                return Err(vec![FieldError::new("$schema", "must be a string")]);
            }
        }
    }
    migrate(&mut value)?;
    require_force_or_spec(&value)?;
    let mut case: Case =
        serde_path_to_error::deserialize(value).map_err(|e| vec![FieldError::from_serde(e)])?;
    case.resolve_tool_specs();
    Ok(case)
}

/// A tool needs its force and frequency or its spec: serde's defaults for `amplitude_n` and
/// `frequency_hz` are there for spec-form tools only, so a tool with neither is refused here
/// with serde's own words for a missing field.
fn require_force_or_spec(value: &serde_json::Value) -> Result<(), Vec<FieldError>> {
    let Some(tools) = value.get("oscillators").and_then(|t| t.as_array()) else {
        return Ok(());
    };
    let mut errors = Vec::new();
    for (k, tool) in tools.iter().enumerate() {
        let Some(tool) = tool.as_object() else {
            continue;
        };
        if tool.contains_key("spec") {
            continue;
        }
        for key in ["amplitude_n", "frequency_hz"] {
            if !tool.contains_key(key) {
                errors.push(FieldError::new(
                    format!("oscillators[{k}]"),
                    format!("missing field `{key}` (give it, or the tool's `spec`)"),
                ));
            }
        }
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors)
    }
}

/// Bring an older case up to `SCHEMA_VERSION`. Version 1 is the first; each later version adds
/// one numbered step here so that old share links and files keep opening.
fn migrate(value: &mut serde_json::Value) -> Result<(), Vec<FieldError>> {
    let version = value
        .get("schema_version")
        .and_then(|v| v.as_u64())
        .ok_or_else(|| {
            vec![FieldError::new(
                "schema_version",
                "missing or not a whole number",
            )]
        })?;
    if version == 0 || version > SCHEMA_VERSION as u64 {
        return Err(vec![FieldError::new(
            "schema_version",
            format!("version {version} is not known (this SlideLab reads 1 to {SCHEMA_VERSION})"),
        )]);
    }
    Ok(())
}
