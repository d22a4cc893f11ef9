//! The case: everything a user sets up, as a versioned serde schema.
//!
//! All quantities are SI, with the unit in the field name. Angles in the schema are in degrees
//! (the drilling convention); everything inside the solver is in radians.

mod presets;
mod survey;
mod validate;

pub use presets::{paper_case, preset, preset_names};
pub use survey::{parse_survey_csv, MAX_SURVEY_BYTES, MAX_SURVEY_ROWS};
pub use validate::{validate_fields, FieldError, MAX_OSCILLATORS};

use serde::{Deserialize, Serialize};

/// The schema version written into every case. Bump it with a migration in `migrate`.
pub const SCHEMA_VERSION: u32 = 1;

#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub schema_version: u32,
    #[serde(default)]
    pub name: String,
    #[serde(default)]
    pub notes: String,
    pub well: Well,
    /// Hole sections from the surface down; the last one extends to TD.
    pub hole: Vec<HoleSection>,
    /// String sections from the bit up; the last (top) one fills to surface, its length is ignored.
    pub string: Vec<StringSection>,
    pub fluid: Fluid,
    pub friction: Friction,
    pub operation: Operation,
    #[serde(default)]
    pub oscillators: Vec<Oscillator>,
    pub numerics: Numerics,
}

#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Well {
    /// Total depth: the bit's measured depth.
    pub td_md_m: f64,
    pub trajectory: Trajectory,
}

#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Trajectory {
    /// Vertical to the kick-off point, a constant build, then a tangent at the final inclination.
    BuildAndHold {
        kop_md_m: f64,
        build_rate_deg_per_m: f64,
        final_inclination_deg: f64,
        #[serde(default)]
        azimuth_deg: f64,
    },
    /// Survey stations, interpolated by minimum curvature; straight beyond the last one.
    Survey { stations: Vec<SurveyStation> },
}

#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SurveyStation {
    pub md_m: f64,
    pub inclination_deg: f64,
    pub azimuth_deg: f64,
}

impl SurveyStation {
    /// The angle between this station's direction and `next`'s, in radians (the dogleg of the
    /// arc between them): 2·asin(|t₂ − t₁|/2) with t the unit tangents, as in minimum curvature.
    pub fn dogleg_to_rad(&self, next: &SurveyStation) -> f64 {
        let tangent = |s: &SurveyStation| {
            let (i, a) = (s.inclination_deg.to_radians(), s.azimuth_deg.to_radians());
            [i.sin() * a.cos(), i.sin() * a.sin(), i.cos()]
        };
        let (t1, t2) = (tangent(self), tangent(next));
        let chord = (0..3).map(|k| (t2[k] - t1[k]).powi(2)).sum::<f64>().sqrt();
        2.0 * (0.5 * chord).min(1.0).asin()
    }
}

#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HoleSection {
    #[serde(default)]
    pub name: String,
    /// Measured depth of the section's bottom (the last section's bottom is TD whatever is set).
    pub bottom_md_m: f64,
    pub diameter_m: f64,
    #[serde(default)]
    pub cased: bool,
    /// Friction coefficients of this section; `None` takes the case's `friction` values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_static: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_dynamic: Option<f64>,
}

#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StringSection {
    #[serde(default)]
    pub name: String,
    pub outer_diameter_m: f64,
    pub inner_diameter_m: f64,
    /// Mass per metre in air; with the steel density it gives the steel cross-section.
    pub linear_mass_kg_per_m: f64,
    pub youngs_modulus_pa: f64,
    pub density_kg_m3: f64,
    pub length_m: f64,
}

#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Fluid {
    pub density_kg_m3: f64,
    /// Dynamic (plastic) viscosity ζ of Eq. 6.
    pub viscosity_pa_s: f64,
    /// Drag increase coefficient λ of Eq. 6 (eccentricity).
    pub eccentricity_coefficient: f64,
    /// Circulation rate; the annular return flow drags the string upward.
    pub flow_rate_m3_per_s: f64,
}

#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Friction {
    pub mu_static: f64,
    pub mu_dynamic: f64,
    pub transition: FrictionTransition,
    /// Iwan slip displacement x_s: the elastic travel before the contact slides.
    pub slip_displacement_m: f64,
    #[serde(default)]
    pub normal_force: NormalForceModel,
    /// Where compression exceeds the helical buckling load, add the helix's wall contact
    /// r·F²/(4EI) per metre (Mitchell) to the contact force, so that lock-up comes out of the
    /// dynamics. On in the presets built for teaching, off in the paper's own case (its model
    /// has no buckling) and in files that do not set it.
    #[serde(default)]
    pub buckling_contact: bool,
}

#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FrictionTransition {
    /// μ = μ_d + (μ_s − μ_d)(1 − |v|/v_c)² below v_c, μ_d above.
    Parabolic { critical_velocity_m_s: f64 },
    /// Stribeck: μ = μ_d + (μ_s − μ_d)·exp(−|v|/v_c).
    Exponential { critical_velocity_m_s: f64 },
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

#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum NormalForceModel {
    /// Soft-string (Johancsik) contact force with buoyed weight and the tension × curvature term.
    #[default]
    SoftString,
    /// The paper's Eq. 1 term: N = ρ_s·A_s·g·sin θ (weight in air, no tension term).
    Paper,
}

#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Operation {
    pub hook: HookMotion,
    pub wob: WobSchedule,
}

#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum HookMotion {
    /// The hook moves down at a constant speed (the rate of penetration while sliding).
    ConstantSpeed { speed_m_per_s: f64 },
    /// Hook position (positive down, from its start) against time, linear between points.
    Table {
        time_s: Vec<f64>,
        position_m: Vec<f64>,
    },
}

#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum WobSchedule {
    Constant { force_n: f64 },
    Table { time_s: Vec<f64>, force_n: Vec<f64> },
}

#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Oscillator {
    #[serde(default)]
    pub name: String,
    pub md_m: f64,
    pub amplitude_n: f64,
    pub frequency_hz: f64,
    #[serde(default)]
    pub start_time_s: f64,
    pub waveform: Waveform,
}

#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Waveform {
    Sine,
    /// A train of positive half-sine pulses, each lasting `duty` of the period.
    HalfSinePulse {
        duty: f64,
    },
    Square,
    /// Force as a fraction of the amplitude against the phase in [0, 1), linear and periodic.
    Table {
        phase: Vec<f64>,
        force_fraction: Vec<f64>,
    },
}

#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    pub ds_m: f64,
    pub dt: TimeStep,
    /// Fraction of the stability limit used when `dt` is "auto".
    #[serde(default = "default_dt_safety")]
    pub dt_safety: f64,
    pub duration_s: f64,
    /// Analysis window; by default the second half of the run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis_start_s: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis_end_s: Option<f64>,
    #[serde(default)]
    pub probe_md_m: Vec<f64>,
    #[serde(default)]
    pub snapshot_times_s: Vec<f64>,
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
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Settle {
    #[serde(default = "default_settle_tolerance")]
    pub tolerance: f64,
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

fn default_dt_safety() -> f64 {
    0.8
}

/// A time step in seconds, or the word "auto" for the stability limit times `dt_safety`.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(untagged)]
pub enum TimeStep {
    Seconds(f64),
    Keyword(String),
}

impl Case {
    /// The case with every oscillator's amplitude set to zero: the "without oscillators" twin.
    pub fn without_oscillators(&self) -> Case {
        let mut twin = self.clone();
        for tool in &mut twin.oscillators {
            tool.amplitude_n = 0.0;
        }
        twin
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
            Waveform::Sine => (2.0 * PI * phase).sin(),
            Waveform::HalfSinePulse { duty } => {
                if phase < *duty {
                    (PI * phase / duty).sin()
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
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let k = xs[..n].partition_point(|&p| p <= x);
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

/// Decode a case from a JSON value, migrating older schema versions first.
pub fn from_value(mut value: serde_json::Value) -> Result<Case, Vec<FieldError>> {
    migrate(&mut value)?;
    serde_path_to_error::deserialize(value).map_err(|e| vec![FieldError::from_serde(e)])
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
