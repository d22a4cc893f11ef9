//! The sliding drilling limit: the deepest TD (extending the last hole section and the top
//! string section) at which the string still slides with the set WOB.
//!
//! A depth "slides" when, over the analysis window, the hook load stays at or above the
//! user's minimum and the compressive axial force nowhere exceeds the helical buckling load
//! (`statics::buckling`), judged on the window means or on the vibration's extremes. The string's layout is kept relative to the bit, so oscillators
//! and the BHA move down with it as the well gets deeper.

use super::parallel;
use crate::case::{validate, Case, FieldError};
use crate::dynamics::Simulation;
use crate::statics::buckling;
use serde::Serialize;

#[derive(Clone, Debug, Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LimitSettings {
    /// The hook load must stay at or above this (N).
    pub min_hook_load_n: f64,
    /// Resolution of the search (m).
    pub tolerance_m: f64,
    /// Deepest TD searched (m).
    pub max_md_m: f64,
    /// Judge the window means (default) or the extremes of the vibration.
    pub basis: Basis,
}

/// Which forces the criteria are applied to.
#[derive(Clone, Copy, Debug, Serialize, serde::Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum Basis {
    /// Mean hook load and mean axial force over the analysis window: whether the string
    /// slides on average. Stick-slip spikes without oscillators do not make the limit jump.
    #[default]
    Mean,
    /// Lowest hook load and highest compression reached during the window.
    Envelope,
}

impl Default for LimitSettings {
    fn default() -> Self {
        LimitSettings {
            min_hook_load_n: 0.0,
            tolerance_m: 10.0,
            max_md_m: 12_000.0,
            basis: Basis::Mean,
        }
    }
}

/// What stops the string sliding.
#[derive(Clone, Copy, Debug, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    HookLoad,
    HelicalBuckling,
    /// The search reached its deepest or shallowest bound first.
    None,
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Failure {
    pub criterion: Criterion,
    /// Where it binds: 0 for the hook load, the node's MD for buckling.
    pub md_m: f64,
    /// How far past the criterion: hook load below the minimum (N), or compression over the
    /// helical load (N).
    pub excess_n: f64,
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct LimitResult {
    /// Deepest TD that slides, or None if even the shallowest searched depth does not.
    pub limit_md_m: Option<f64>,
    pub limit_md_no_osc_m: Option<f64>,
    pub governing: Criterion,
    pub governing_md_m: f64,
    pub governing_no_osc: Criterion,
    pub governing_md_no_osc_m: f64,
    /// How much deeper the oscillators let the well be slid.
    pub extension_m: Option<f64>,
    pub evaluations: usize,
    pub tolerance_m: f64,
    pub min_hook_load_n: f64,
    pub basis: Basis,
}

/// The case drilled on (or pulled back) to `td_m`, its string layout kept from the bit.
pub fn at_depth(case: &Case, td_m: f64) -> Case {
    let mut c = case.clone();
    let delta = td_m - case.well.td_md_m;
    c.well.td_md_m = td_m;
    // Hole sections: the one that reaches TD becomes the last and ends there.
    if let Some(k) = c.hole.iter().position(|h| h.bottom_md_m >= td_m) {
        c.hole.truncate(k + 1);
    }
    if let Some(last) = c.hole.last_mut() {
        last.bottom_md_m = td_m;
    }
    if let Some(top) = c.string.last_mut() {
        top.length_m += delta;
    }
    for o in &mut c.oscillators {
        o.md_m += delta;
    }
    c.oscillators.retain(|o| o.md_m > 0.0);
    for p in &mut c.numerics.probe_md_m {
        *p = p.clamp(0.0, td_m);
    }
    c
}

/// How one depth fares: the smallest margin over both criteria (N; negative when it fails)
/// and, when it fails, what binds.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    pub margin_n: f64,
    pub failure: Option<Failure>,
}

/// Run the case at its own TD and measure its margin to each criterion.
pub fn check(case: &Case, settings: &LimitSettings) -> Result<Evaluation, String> {
    let errors = validate(case);
    if !errors.is_empty() {
        return Err(errors
            .iter()
            .map(FieldError::to_string)
            .collect::<Vec<_>>()
            .join("; "));
    }
    let sim = Simulation::new(case);
    let model = sim.model().clone();
    let out = sim.run().map_err(|e| e.to_string())?;
    let (hook, axial) = match settings.basis {
        Basis::Mean => (out.digest.mean_hook_load_n, &out.axial_force_mean_n),
        Basis::Envelope => (out.digest.min_hook_load_n, &out.axial_force_min_n),
    };
    let mut margin = hook - settings.min_hook_load_n;
    let mut binding = (Criterion::HookLoad, 0.0);
    let limits = buckling::limits(case, &model);
    for i in 0..model.n_nodes() {
        let m = limits.helical_n[i] + axial[i];
        if m < margin {
            margin = m;
            binding = (Criterion::HelicalBuckling, model.md_m[i]);
        }
    }
    Ok(Evaluation {
        margin_n: margin,
        failure: (margin < 0.0).then_some(Failure {
            criterion: binding.0,
            md_m: binding.1,
            excess_n: -margin,
        }),
    })
}

/// One search: the deepest sliding TD and what stops the string just below it.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Search {
    pub limit: Option<f64>,
    pub failure: Option<Failure>,
    pub evaluations: usize,
}

/// Bracket the limit (a first step of 500 m, then aimed where the margin extrapolates to zero),
/// then close in with the Illinois variant of regula falsi on the margin, which is nearly
/// linear in depth, with a bisection after any step that does not halve the bracket.
pub fn search(case: &Case, settings: &LimitSettings) -> Result<Search, String> {
    // Settings out of range hang or panic below (see limit_settings_check).
    if let Some(e) = super::limit_settings_check::validate_settings(settings).first() {
        return Err(e.to_string());
    }
    // First on a grid twice as coarse in space and time (a quarter of the work; halving the
    // grid moves the paper case's mean hook load by 1e-5), to a bracket eight tolerances wide;
    // then on the case's own grid from there.
    let coarse_case = coarser(case);
    let coarse_settings = LimitSettings {
        tolerance_m: (8.0 * settings.tolerance_m).max(50.0),
        ..settings.clone()
    };
    let mut evaluations = 0;
    let base = case.well.td_md_m;
    let rough = search_from(
        &coarse_case,
        &coarse_settings,
        base,
        500.0,
        &mut evaluations,
    )?;
    let (start, step) = match rough.limit {
        Some(limit) => (limit, coarse_settings.tolerance_m),
        None => (base, 500.0),
    };
    let mut fine = search_from(case, settings, start, step, &mut evaluations)?;
    fine.evaluations = evaluations;
    Ok(fine)
}

/// The case on a grid twice as coarse, with a time step to match.
fn coarser(case: &Case) -> Case {
    let mut c = case.clone();
    let n = &mut c.numerics;
    n.ds_m *= 2.0;
    if let crate::case::TimeStep::Seconds(dt) = n.dt {
        n.dt = crate::case::TimeStep::Seconds(2.0 * dt);
    }
    n.record_interval_s *= 2.0;
    n.snapshot_times_s.clear();
    c
}

/// One bracket-and-refine search from `start_md`, first stepping by `first_step_m`.
fn search_from(
    case: &Case,
    settings: &LimitSettings,
    start_md: f64,
    first_step_m: f64,
    evaluations: &mut usize,
) -> Result<Search, String> {
    let base = start_md;
    let bottom_sections: f64 = case.string[..case.string.len() - 1]
        .iter()
        .map(|s| s.length_m)
        .sum();
    let min_md = (bottom_sections + 4.0 * case.numerics.ds_m).max(10.0 * case.numerics.ds_m);
    let mut eval = |td: f64| -> Result<Evaluation, String> {
        *evaluations += 1;
        check(&at_depth(case, td), settings)
    };
    let first = eval(base)?;
    // (depth, margin) either side of the limit: lo slides, hi does not.
    let (mut lo, mut hi);
    let mut hi_failure;
    let mut step = first_step_m;
    if first.failure.is_none() {
        lo = (base, first.margin_n);
        loop {
            let next = (lo.0 + step).min(settings.max_md_m);
            if next <= lo.0 {
                return Ok(Search {
                    limit: Some(lo.0),
                    failure: None,
                    evaluations: *evaluations,
                });
            }
            let e = eval(next)?;
            match e.failure {
                None => {
                    // The margin is nearly linear in depth: aim the next step just past
                    // where the last two points say it crosses zero (at most 8 steps on).
                    let slope = (e.margin_n - lo.1) / (next - lo.0);
                    lo = (next, e.margin_n);
                    step = if slope < 0.0 {
                        (-e.margin_n / slope + settings.tolerance_m)
                            .clamp(settings.tolerance_m, 8.0 * step)
                    } else {
                        2.0 * step
                    };
                }
                Some(f) => {
                    hi = (next, e.margin_n);
                    hi_failure = f;
                    break;
                }
            }
        }
    } else {
        hi = (base, first.margin_n);
        hi_failure = first.failure.expect("failed");
        loop {
            let next = (hi.0 - step).max(min_md);
            if next >= hi.0 {
                return Ok(Search {
                    limit: None,
                    failure: Some(hi_failure),
                    evaluations: *evaluations,
                });
            }
            let e = eval(next)?;
            match e.failure {
                None => {
                    lo = (next, e.margin_n);
                    break;
                }
                Some(f) => {
                    let slope = (hi.1 - e.margin_n) / (hi.0 - next);
                    hi = (next, e.margin_n);
                    hi_failure = f;
                    step = if slope < 0.0 {
                        (e.margin_n / slope + settings.tolerance_m)
                            .clamp(settings.tolerance_m, 8.0 * step)
                    } else {
                        2.0 * step
                    };
                }
            }
        }
    }
    let tol = settings.tolerance_m;
    let (mut lo_weight, mut hi_weight) = (1.0, 1.0);
    while hi.0 - lo.0 > tol {
        let width = hi.0 - lo.0;
        let (ml, mh) = (lo.1 * lo_weight, hi.1 * hi_weight);
        let secant = if ml - mh > 0.0 {
            lo.0 + width * ml / (ml - mh)
        } else {
            lo.0 + 0.5 * width
        };
        // Stay a little inside the bracket so that every step shrinks it.
        let x = secant.clamp(lo.0 + 0.25 * tol, hi.0 - 0.25 * tol);
        let e = eval(x)?;
        match e.failure {
            None => {
                lo = (x, e.margin_n);
                hi_weight *= 0.5; // Illinois: the stale end counts half
                lo_weight = 1.0;
            }
            Some(f) => {
                hi = (x, e.margin_n);
                hi_failure = f;
                lo_weight *= 0.5;
                hi_weight = 1.0;
            }
        }
        // Safeguard: a secant step that did not halve the bracket is followed by a bisection.
        if hi.0 - lo.0 > tol && hi.0 - lo.0 > 0.5 * width {
            let mid = 0.5 * (lo.0 + hi.0);
            let e = eval(mid)?;
            match e.failure {
                None => lo = (mid, e.margin_n),
                Some(f) => {
                    hi = (mid, e.margin_n);
                    hi_failure = f;
                }
            }
        }
    }
    Ok(Search {
        limit: Some(lo.0),
        failure: Some(hi_failure),
        evaluations: *evaluations,
    })
}

/// The sliding limit with the case's oscillators and without them (searched in parallel).
pub fn sliding_limit(
    case: &Case,
    settings: &LimitSettings,
) -> Result<LimitResult, super::StudyError> {
    let mut errors = super::limit_settings_check::validate_settings(settings);
    errors.extend(validate(case));
    if !errors.is_empty() {
        return Err(super::StudyError::Invalid(errors));
    }
    let variants = [case.clone(), case.without_oscillators()];
    let found = parallel::map(&variants, |c| search(c, settings));
    let mut it = found.into_iter();
    let with = it.next().expect("two").map_err(super::StudyError::Search)?;
    let without = it.next().expect("two").map_err(super::StudyError::Search)?;
    let crit = |s: &Search| {
        s.failure
            .as_ref()
            .map_or((Criterion::None, 0.0), |f| (f.criterion, f.md_m))
    };
    let (governing, governing_md_m) = crit(&with);
    let (governing_no_osc, governing_md_no_osc_m) = crit(&without);
    Ok(LimitResult {
        limit_md_m: with.limit,
        limit_md_no_osc_m: without.limit,
        governing,
        governing_md_m,
        governing_no_osc,
        governing_md_no_osc_m,
        extension_m: match (with.limit, without.limit) {
            (Some(a), Some(b)) => Some(a - b),
            _ => None,
        },
        evaluations: with.evaluations + without.evaluations,
        tolerance_m: settings.tolerance_m,
        min_hook_load_n: settings.min_hook_load_n,
        basis: settings.basis,
    })
}
