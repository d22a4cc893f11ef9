//! What users ask of a case: the run with oscillators beside its zero-amplitude twin, and the
//! summary numbers defined in paper-case.md.

pub mod design;
pub mod limit;
pub mod limit_settings_check;
pub mod parallel;
pub mod sweep;

use crate::case::{validate, Case, FieldError};
use crate::dynamics::{RunDigest, RunError, RunOutput, Simulation};
use serde::Serialize;

/// The numbers the page and the command line report for a case and its twin.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Summary {
    pub friction_reduction: f64,
    pub mean_hook_load_n: f64,
    pub mean_hook_load_no_osc_n: f64,
    pub min_hook_load_n: f64,
    pub max_hook_load_n: f64,
    pub hook_load_swing_n: f64,
    pub static_hook_load_n: f64,
    pub string_friction_n: f64,
    pub string_friction_no_osc_n: f64,
    pub string_avg_friction_coefficient: f64,
    pub string_avg_friction_coefficient_no_osc: f64,
    pub wob_n: f64,
    pub bit_advance_m: f64,
    pub bit_advance_no_osc_m: f64,
    pub oscillator_work_j: f64,
    pub friction_work_j: f64,
    pub oscillator_impulse_per_cycle_n_s: Vec<f64>,
    /// Largest alternating axial force amplitude over the window, and where it is.
    pub peak_alternating_force_n: f64,
    pub peak_alternating_md_m: f64,
    pub dt_s: f64,
    pub n_steps: u64,
    pub n_nodes: usize,
    pub analysis_window_s: (f64, f64),
    pub warnings: Vec<String>,
}

/// Both runs of a comparison.
pub struct PairOutput {
    pub with: RunOutput,
    pub without: RunOutput,
    pub summary: Summary,
}

#[derive(Debug)]
pub enum StudyError {
    Invalid(Vec<FieldError>),
    Run(RunError),
    /// A search stopped on a depth or design that could not run.
    Search(String),
}

impl std::fmt::Display for StudyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StudyError::Invalid(errors) => {
                for e in errors {
                    writeln!(f, "{e}")?;
                }
                Ok(())
            }
            StudyError::Run(e) => write!(f, "{e}"),
            StudyError::Search(e) => write!(f, "{e}"),
        }
    }
}

/// Run a validated case alone.
pub fn run_case(case: &Case) -> Result<RunOutput, StudyError> {
    let errors = validate(case);
    if !errors.is_empty() {
        return Err(StudyError::Invalid(errors));
    }
    Simulation::new(case).run().map_err(StudyError::Run)
}

/// Run a case and its twin with every amplitude at zero (native: on two threads).
pub fn run_pair(case: &Case) -> Result<PairOutput, StudyError> {
    let errors = validate(case);
    if !errors.is_empty() {
        return Err(StudyError::Invalid(errors));
    }
    let twin = case.without_oscillators();
    let (with, without) = run_two(case, &twin);
    let with = with.map_err(StudyError::Run)?;
    let without = without.map_err(StudyError::Run)?;
    let summary = summarise(case, &with.digest, &without.digest);
    Ok(PairOutput {
        with,
        without,
        summary,
    })
}

#[cfg(not(target_arch = "wasm32"))]
fn run_two(a: &Case, b: &Case) -> (Result<RunOutput, RunError>, Result<RunOutput, RunError>) {
    std::thread::scope(|s| {
        let hb = s.spawn(|| Simulation::new(b).run());
        let ra = Simulation::new(a).run();
        (ra, hb.join().expect("twin run panicked"))
    })
}

#[cfg(target_arch = "wasm32")]
fn run_two(a: &Case, b: &Case) -> (Result<RunOutput, RunError>, Result<RunOutput, RunError>) {
    (Simulation::new(a).run(), Simulation::new(b).run())
}

/// 1 − friction with / friction without; 0 when the twin has no friction to reduce (a
/// vertical well, μ = 0), where the ratio would be 0/0.
pub fn friction_reduction(with_n: f64, without_n: f64) -> f64 {
    if without_n.abs() > 1e-9 {
        1.0 - with_n / without_n
    } else {
        0.0
    }
}

/// The summary of a case run (`with`) against its zero-amplitude twin (`without`).
pub fn summarise(case: &Case, with: &RunDigest, without: &RunDigest) -> Summary {
    let reduction = friction_reduction(with.string_friction_n, without.string_friction_n);
    Summary {
        friction_reduction: reduction,
        mean_hook_load_n: with.mean_hook_load_n,
        mean_hook_load_no_osc_n: without.mean_hook_load_n,
        min_hook_load_n: with.min_hook_load_n,
        max_hook_load_n: with.max_hook_load_n,
        hook_load_swing_n: with.max_hook_load_n - with.min_hook_load_n,
        static_hook_load_n: with.static_hook_load_n,
        string_friction_n: with.string_friction_n,
        string_friction_no_osc_n: without.string_friction_n,
        string_avg_friction_coefficient: with.string_avg_friction_coefficient,
        string_avg_friction_coefficient_no_osc: without.string_avg_friction_coefficient,
        wob_n: case.operation.wob.force_n(0.0),
        bit_advance_m: with.bit_advance_m,
        bit_advance_no_osc_m: without.bit_advance_m,
        oscillator_work_j: with.oscillator_work_j,
        friction_work_j: with.friction_work_j,
        oscillator_impulse_per_cycle_n_s: case
            .oscillators
            .iter()
            .map(|o| o.amplitude_n / o.frequency_hz * o.waveform.positive_impulse_factor())
            .collect(),
        peak_alternating_force_n: with.peak_alternating_force_n,
        peak_alternating_md_m: with.peak_alternating_md_m,
        dt_s: with.dt_s,
        n_steps: with.n_steps,
        n_nodes: with.n_nodes,
        analysis_window_s: with.analysis_window_s,
        warnings: warnings(case, with, without),
    }
}

/// Plain-words warnings for an engineer.
pub fn warnings(case: &Case, with: &RunDigest, without: &RunDigest) -> Vec<String> {
    let mut w = Vec::new();
    let wob_kn = case.operation.wob.force_n(0.0) / 1e3;
    if with.static_hook_load_n < 0.0 {
        w.push(format!(
            "The string cannot slide at {wob_kn:.0} kN WOB without oscillators: the static hook load would be {:.0} kN (negative), beyond the sliding limit.",
            with.static_hook_load_n / 1e3
        ));
    }
    if without.min_hook_load_n < 0.0 {
        w.push(format!(
            "Without oscillators the hook load goes negative (down to {:.0} kN): the hook would have to push the string.",
            without.min_hook_load_n / 1e3
        ));
    }
    if with.min_hook_load_n < 0.0 && !case.oscillators.is_empty() {
        w.push(format!(
            "With oscillators the hook load still dips below zero (to {:.0} kN).",
            with.min_hook_load_n / 1e3
        ));
    }
    if let Some((md, f)) = with.build_compression {
        w.push(format!(
            "The string is in compression in the curved hole (up to {:.0} kN at {md:.0} m MD): the push presses it into the low side and adds contact force.",
            -f / 1e3
        ));
    }
    let (w0, w1) = with.analysis_window_s;
    let hook_advance = case.operation.hook.position_m(w1) - case.operation.hook.position_m(w0);
    if hook_advance > 1e-4 {
        for (label, d) in [("With", with), ("Without", without)] {
            if label == "With" && case.oscillators.is_empty() {
                continue;
            }
            if d.bit_advance_m < 0.5 * hook_advance {
                w.push(format!(
                    "{label} oscillators the bit moved {:.1} mm in the analysis window while the hook moved {:.1} mm: the string is not sliding to bottom.",
                    1e3 * d.bit_advance_m,
                    1e3 * hook_advance
                ));
            }
        }
    }
    for (label, d) in [("with", with), ("without", without)] {
        let swing = (d.max_hook_load_n - d.min_hook_load_n).max(1e3);
        if d.hook_load_drift_n.abs() > 0.25 * swing
            && d.hook_load_drift_n.abs() > 0.02 * d.mean_hook_load_n.abs()
        {
            w.push(format!(
                "The run {label} oscillators has not settled: its mean hook load changed by {:.0} kN between the two halves of the analysis window. Simulate longer (numerics.duration_s).",
                d.hook_load_drift_n / 1e3
            ));
        }
    }
    if case.oscillators.is_empty() {
        w.push("This case has no oscillators: both runs are the same.".into());
    }
    w
}
