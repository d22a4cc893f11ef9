//! What users ask of a case: the run with oscillators beside its zero-amplitude twin, and the
//! summary numbers defined in docs/paper-case.md.

pub mod broomstick;
pub mod calibrate;
pub mod design;
pub mod figures;
pub mod grid_check;
pub mod limit;
pub mod limit_fit;
pub mod limit_settings_check;
pub mod measured;
pub mod odds;
pub mod parallel;
pub mod sweep;
pub mod trip;

use crate::case::{Case, FieldError};
use crate::dynamics::{RunDigest, RunError, RunOutput, Simulation};
use crate::validate;
use serde::Serialize;

/// The numbers the page and the command line report for a case and its twin.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct Summary {
    pub friction_reduction: f64,
    pub mean_hook_load_n: f64,
    pub mean_hook_load_no_osc_n: f64,
    /// Standard errors of the mean hook loads and of the friction reduction (batch means,
    /// `dynamics::batch_means`; the two runs taken as independent).
    pub mean_hook_load_se_n: f64,
    pub mean_hook_load_no_osc_se_n: f64,
    pub friction_reduction_se: f64,
    /// Whether each run's mean hook load is known within the settling tolerance (its 95 %
    /// interval).
    pub means_within_tolerance: bool,
    pub means_within_tolerance_no_osc: bool,
    /// Breaking out from rest, a question apart from sliding: the hook load at the verge of
    /// sliding down from rest at μ_s (Eq. 8) with the case's WOB. Negative: the hook would have
    /// to push to start the string from rest. None: that state locks up.
    pub breakout_hook_load_n: Option<f64>,
    /// Which static state each run started from.
    pub start: crate::dynamics::Start,
    pub start_no_osc: crate::dynamics::Start,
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
    /// Largest alternating axial force amplitude over the window, and where it is (the
    /// window's extremes: they grow as the grid is refined).
    pub peak_alternating_force_n: f64,
    pub peak_alternating_md_m: f64,
    /// The same, and the hook-load swing, of the mean cycle at the tools' frequency: the
    /// figures that converge with the grid, and the ones the fatigue check uses.
    pub peak_cycle_force_n: f64,
    pub peak_cycle_md_m: f64,
    pub peak_cycle_stress_pa: f64,
    pub hook_load_cycle_swing_n: f64,
    pub dt_s: f64,
    /// The space step the grid came out at (TD over a whole number of segments).
    pub ds_m: f64,
    pub n_steps: u64,
    pub n_nodes: usize,
    pub analysis_window_s: (f64, f64),
    /// Whether each run settled (`case::Settle`: the halves of the window agree and the bit
    /// follows the hook), when it did if it went on to settle, and how long it lasted.
    pub settled: bool,
    pub settled_no_osc: bool,
    pub settled_at_s: Option<f64>,
    pub settled_at_no_osc_s: Option<f64>,
    pub duration_s: f64,
    pub duration_no_osc_s: f64,
    /// Net friction pushes the string down (friction reduction above 100 % or a negative
    /// average friction coefficient): the oscillators ratchet the string, and the friction
    /// reduction is not a reduction.
    pub ratchet: bool,
    /// The margin to every sliding-limit criterion at this TD, with and without the tools
    /// (window means, no minimum hook load): positive while it holds.
    pub margins: CriteriaMargins,
    pub margins_no_osc: CriteriaMargins,
    pub warnings: Vec<String>,
    /// The same warnings with their numbers apart, for a page to show in its own units.
    #[serde(default)]
    pub warning_parts: Vec<Warning>,
}

/// A warning as words with `{0}`, `{1}`, … where its quantities go, and the quantities in SI.
/// `message` is the warning with the quantities written in SI, as `Summary::warnings` has it.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct Warning {
    pub template: String,
    pub quantities: Vec<Quantity>,
    pub message: String,
}

/// A number in a warning: its SI value and unit, and how the SI message writes it.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct Quantity {
    pub value: f64,
    pub unit: String,
    pub si_text: String,
}

impl Quantity {
    /// A force, written in kN with `decimals` decimals.
    fn force_n(value: f64, decimals: usize) -> Quantity {
        Quantity {
            value,
            unit: "N".into(),
            si_text: format!("{:.decimals$} kN", value / 1e3),
        }
    }
    /// A measured depth, written in whole metres.
    fn md_m(value: f64) -> Quantity {
        Quantity {
            value,
            unit: "m".into(),
            si_text: format!("{value:.0} m"),
        }
    }
    /// A plain number, with `decimals` decimals.
    fn number(value: f64, decimals: usize) -> Quantity {
        Quantity {
            value,
            unit: String::new(),
            si_text: if value.is_finite() {
                format!("{value:.decimals$}")
            } else {
                "many".into()
            },
        }
    }
    /// Words in a warning, with no number.
    fn text(words: &str) -> Quantity {
        Quantity {
            value: f64::NAN,
            unit: String::new(),
            si_text: words.into(),
        }
    }
    /// A time, written in whole seconds.
    fn time_s(value: f64) -> Quantity {
        Quantity {
            value,
            unit: "s".into(),
            si_text: format!("{value:.0} s"),
        }
    }
}

impl Warning {
    fn new(template: impl Into<String>, quantities: Vec<Quantity>) -> Warning {
        let template = template.into();
        let mut message = template.clone();
        for (k, q) in quantities.iter().enumerate() {
            message = message.replace(&format!("{{{k}}}"), &q.si_text);
        }
        Warning {
            template,
            quantities,
            message,
        }
    }
}

/// The margins of `limit::margins` by name (None where a criterion does not apply).
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct CriteriaMargins {
    pub hook_load: Option<limit::Margin>,
    pub sliding_to_bottom: Option<limit::Margin>,
    pub lockup: Option<limit::Margin>,
    pub vertical_buckling: Option<limit::Margin>,
}

impl CriteriaMargins {
    pub fn of(digest: &RunDigest) -> CriteriaMargins {
        let [hook_load, sliding_to_bottom, lockup, vertical_buckling] =
            limit::margins(digest, &limit::LimitSettings::default());
        CriteriaMargins {
            hook_load,
            sliding_to_bottom,
            lockup,
            vertical_buckling,
        }
    }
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
    /// The limit search stopped on a depth that could not be judged.
    Limit(limit::CheckError),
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
            StudyError::Limit(e) => write!(f, "{e}"),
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

/// Standard error of the friction reduction 1 − F/F₀ from those of the two runs' string
/// friction (independent runs: first-order error propagation of a ratio).
pub fn friction_reduction_se(with: &RunDigest, without: &RunDigest) -> f64 {
    let (f, f0) = (with.string_friction_n, without.string_friction_n);
    if f0.abs() <= 1e-9 {
        return 0.0;
    }
    let ratio = f / f0;
    let rel_f = if f.abs() > 1e-9 {
        with.string_friction_se_n / f
    } else {
        0.0
    };
    let rel_f0 = without.string_friction_se_n / f0;
    let se = ratio.abs() * libm::hypot(rel_f, rel_f0);
    if se.is_finite() {
        se
    } else {
        f64::INFINITY
    }
}

/// The summary of a case run (`with`) against its zero-amplitude twin (`without`).
pub fn summarise(case: &Case, with: &RunDigest, without: &RunDigest) -> Summary {
    let reduction = friction_reduction(with.string_friction_n, without.string_friction_n);
    let parts = warnings(case, with, without);
    Summary {
        friction_reduction: reduction,
        mean_hook_load_n: with.mean_hook_load_n,
        mean_hook_load_no_osc_n: without.mean_hook_load_n,
        mean_hook_load_se_n: with.mean_hook_load_se_n,
        mean_hook_load_no_osc_se_n: without.mean_hook_load_se_n,
        friction_reduction_se: friction_reduction_se(with, without),
        means_within_tolerance: with.means_within_tolerance,
        means_within_tolerance_no_osc: without.means_within_tolerance,
        breakout_hook_load_n: without.breakout_hook_load_n,
        start: with.start,
        start_no_osc: without.start,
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
        peak_cycle_force_n: with.peak_cycle_force_n,
        peak_cycle_md_m: with.peak_cycle_md_m,
        peak_cycle_stress_pa: with.peak_cycle_stress_pa,
        hook_load_cycle_swing_n: with.hook_load_cycle_swing_n,
        dt_s: with.dt_s,
        ds_m: case.well.td_md_m / (with.n_nodes.max(2) - 1) as f64,
        n_steps: with.n_steps,
        n_nodes: with.n_nodes,
        analysis_window_s: with.analysis_window_s,
        settled: with.settled,
        settled_no_osc: without.settled,
        settled_at_s: with.settled_at_s,
        settled_at_no_osc_s: without.settled_at_s,
        duration_s: with.duration_s,
        duration_no_osc_s: without.duration_s,
        ratchet: is_ratchet(case, with, without),
        margins: CriteriaMargins::of(with),
        margins_no_osc: CriteriaMargins::of(without),
        warnings: parts.iter().map(|w| w.message.clone()).collect(),
        warning_parts: parts,
    }
}

/// Net friction acts down: more than all the twin's friction removed, or a negative average
/// friction coefficient.
pub fn is_ratchet(case: &Case, with: &RunDigest, without: &RunDigest) -> bool {
    let reduction = if without.string_friction_n.abs() > 1e-9 {
        1.0 - with.string_friction_n / without.string_friction_n
    } else {
        0.0
    };
    !case.oscillators.is_empty() && (reduction > 1.0 || with.string_avg_friction_coefficient < 0.0)
}

/// Plain-words warnings for an engineer.
pub fn warnings(case: &Case, with: &RunDigest, without: &RunDigest) -> Vec<Warning> {
    let mut w = Vec::new();
    let wob_n = case.operation.wob.force_n(0.0);
    let force = Quantity::force_n;
    // Breaking out from rest is its own question: the static state at μs, not the sliding
    // string the margins judge, so it never says the string cannot slide.
    match without.breakout_hook_load_n {
        Some(breakout) if breakout < 0.0 => w.push(Warning::new(
            "Breaking out from rest: to start the string sliding from rest at {0} WOB, the hook load at static friction (μs) would be {1}, below zero: the hook would have to push. This is the start, not the slide: once the string is moving (rotated first, or started with less WOB), whether it keeps sliding is what the margins say.",
            vec![force(wob_n, 0), force(breakout, 0)],
        )),
        None => w.push(Warning::new(
            "Breaking out from rest: at static friction (μs) the string locks up at {0} WOB (the helix's wall contact makes the compression run away), so it cannot be started from rest; the runs start {1}, and whether the string keeps sliding is what the margins say.",
            vec![force(wob_n, 0), Quantity::text(without.start.words())],
        )),
        _ => {}
    }
    if without.min_hook_load_n < 0.0 {
        w.push(Warning::new(
            "Without oscillators the hook load goes negative (down to {0}): the hook would have to push the string.",
            vec![force(without.min_hook_load_n, 0)],
        ));
    }
    if with.min_hook_load_n < 0.0 && !case.oscillators.is_empty() {
        w.push(Warning::new(
            "With oscillators the hook load still dips below zero (to {0}).",
            vec![force(with.min_hook_load_n, 0)],
        ));
    }
    if let Some((md, f)) = with.build_compression {
        w.push(Warning::new(
            "The string is in compression in the curved hole (up to {0} at {1} MD): the push presses it into the low side and adds contact force.",
            vec![force(-f, 0), Quantity::md_m(md)],
        ));
    }
    for (label, d) in [("with", with), ("without", without)] {
        if label == "with" && case.oscillators.is_empty() {
            continue;
        }
        if !d.settled {
            // A case without tools has one run to speak of, not a "run without oscillators".
            let run = if case.oscillators.is_empty() {
                "The run".to_string()
            } else {
                format!("The run {label} oscillators")
            };
            let sigmas = d.hook_load_drift_n.abs() / d.hook_load_drift_se_n.max(1e-9);
            w.push(Warning::new(
                format!("{run} has not settled by {{0}}: its mean hook load changed by {{1}} between the two halves of the analysis window ({{2}} times the change stick-slip alone would make by chance), or the bit fell behind the hook by more than its bursts explain. Its means are not yet the steady sliding values: simulate longer (Duration) or let the run go on until it settles (Run until settled)."),
                vec![
                    Quantity::time_s(d.duration_s),
                    force(d.hook_load_drift_n.abs(), 1),
                    Quantity::number(sigmas, 1),
                ],
            ));
        }
    }
    if is_ratchet(case, with, without) {
        w.push(Warning::new("Net friction pushes the string down (the friction reduction is above 100 % or the average friction coefficient is negative): the tools ratchet the string along the hole like a Coulomb ratchet, so the friction reduction is not a reduction and the hook load gains more than friction can explain. The model allows this; treat the figure as a sign that the pulses are too strong for the string, not as a result.", vec![]));
    }
    // The sliding-limit criteria at this TD, so that the calculator and the limit study agree.
    let defaults = limit::LimitSettings::default();
    for (label, d) in [("with", with), ("without", without)] {
        if label == "with" && case.oscillators.is_empty() {
            continue;
        }
        let m = limit::margins(d, &defaults);
        for c in limit::DEFAULT_CRITERIA {
            // Whether the bit keeps the hook's pace is judged on settled runs only: while the
            // string still relaxes from its static state the bit may lag or lead the hook.
            if c == limit::Criterion::SlidingToBottom && !d.settled {
                continue;
            }
            // Past the limit only beyond doubt: stick-slip leaves a window's means uncertain.
            if let Some(x) = m[c as usize].filter(|x| x.clearly_fails()) {
                let words = format!(
                    "This TD is past the sliding limit {label} oscillators: {}",
                    c.words()
                );
                w.push(if x.md_m > 0.0 {
                    Warning::new(
                        format!("{words} at {{0}} MD."),
                        vec![Quantity::md_m(x.md_m)],
                    )
                } else {
                    Warning::new(format!("{words}."), vec![])
                });
            }
        }
        if let Some(x) = m[limit::Criterion::VerticalBuckling as usize].filter(|x| x.margin < 0.0) {
            w.push(Warning::new(
                format!("{} oscillators the pipe in the near-vertical hole is helically buckled at {{0}} MD ({{1}} past the helical load). It does not stop sliding (the helix adds little wall contact there), but it wears the pipe: heavier pipe above the kick-off point or less WOB avoids it.",
                    if label == "with" { "With" } else { "Without" }),
                vec![Quantity::md_m(x.md_m), force(-x.margin, 0)],
            ));
        }
    }
    if case.oscillators.is_empty() {
        w.push(Warning::new(
            "This case has no oscillators: both runs are the same.",
            vec![],
        ));
    }
    w
}
