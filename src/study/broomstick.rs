//! The broomstick chart: hook load against bit depth for a fan of friction factors, for pick-up,
//! slack-off, rotating off bottom and sliding on bottom, the way torque-and-drag tools draw it,
//! with sliding with the case's oscillators beside them.
//!
//! Every curve but one comes from the soft-string statics (`trip`), the string following the
//! bit from a start depth to TD. Sliding with the tools comes from the dynamics at a few depths
//! (settled runs, their means with standard errors); between them the statics are run at the
//! friction coefficient those runs mobilised, interpolated in depth, and the result says so.

use super::limit::{self, LimitSettings};
use super::parallel;
use super::trip::{FrictionFactors, StringAtDepth, TripOperation, ALL_OPERATIONS};
use crate::case::{Case, FieldError};
use crate::validate;
use serde::{Deserialize, Serialize};

/// What to draw.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct BroomstickSettings {
    /// Shallowest bit depth, m; absent: a fifth of TD, rounded down to the step.
    pub start_md_m: Option<f64>,
    /// Bit depth step, m (a stand is about 28 m).
    pub step_m: f64,
    /// Friction factors in open hole, one curve each.
    pub open_hole_factors: Vec<f64>,
    /// Friction factors in cased hole: one for every curve, or as many as the open-hole ones.
    pub cased_hole_factors: Vec<f64>,
    /// Travelling block and top drive, N: added to every hook load, as the rig's weight
    /// indicator reads it.
    pub block_weight_n: f64,
    /// The operations drawn.
    pub operations: Vec<TripOperation>,
    /// Depths at which sliding with the tools is run in the dynamics (0: not drawn).
    pub dynamics_depths: usize,
}

impl Default for BroomstickSettings {
    fn default() -> Self {
        BroomstickSettings {
            start_md_m: None,
            step_m: 30.0,
            open_hole_factors: default_fan(),
            cased_hole_factors: default_fan(),
            block_weight_n: 0.0,
            operations: ALL_OPERATIONS.to_vec(),
            dynamics_depths: 4,
        }
    }
}

/// 0.10 to 0.40 by 0.05.
fn default_fan() -> Vec<f64> {
    (0..7).map(|k| (10.0 + 5.0 * k as f64) / 100.0).collect()
}

/// Most bit depths a chart has (a 10 km well at 10 m).
pub const MAX_DEPTHS: usize = 1000;
/// Most curves of one operation.
pub const MAX_FACTORS: usize = 20;
/// Most depths run in the dynamics.
pub const MAX_DYNAMICS_DEPTHS: usize = 12;

/// Problems with the settings, by field.
pub fn check_settings(case: &Case, s: &BroomstickSettings) -> Vec<FieldError> {
    let mut errors = Vec::new();
    let td = case.well.td_md_m;
    let mut bad = |field: &str, message: String| errors.push(FieldError::new(field, message));
    if !(s.step_m.is_finite() && s.step_m > 0.0) {
        bad(
            "step_m",
            format!("must be a positive length, got {}", s.step_m),
        );
    } else if td / s.step_m > MAX_DEPTHS as f64 {
        bad(
            "step_m",
            format!(
                "{} m gives more than {MAX_DEPTHS} depths over the well's {td} m",
                s.step_m
            ),
        );
    }
    if let Some(start) = s.start_md_m {
        if !(start.is_finite() && start > 0.0 && start < td) {
            bad(
                "start_md_m",
                format!("must lie between 0 and TD ({td} m), got {start}"),
            );
        }
    }
    for (field, list) in [
        ("open_hole_factors", &s.open_hole_factors),
        ("cased_hole_factors", &s.cased_hole_factors),
    ] {
        if list.is_empty() || list.len() > MAX_FACTORS {
            bad(
                field,
                format!("needs 1 to {MAX_FACTORS} factors, got {}", list.len()),
            );
        }
        for (k, &mu) in list.iter().enumerate() {
            if !(mu.is_finite() && (0.0..=1.5).contains(&mu)) {
                bad(
                    &format!("{field}[{k}]"),
                    format!("a friction factor lies between 0 and 1.5, got {mu}"),
                );
            }
        }
    }
    let (n_open, n_cased) = (s.open_hole_factors.len(), s.cased_hole_factors.len());
    if n_cased != 1 && n_cased != n_open {
        bad(
            "cased_hole_factors",
            format!("give one factor for every curve or {n_open} (one per open-hole factor), got {n_cased}"),
        );
    }
    if !(s.block_weight_n.is_finite() && s.block_weight_n >= 0.0) {
        bad(
            "block_weight_n",
            format!("must be zero or a positive force, got {}", s.block_weight_n),
        );
    }
    if s.operations.is_empty() && s.dynamics_depths == 0 {
        bad("operations", "choose at least one operation to draw".into());
    }
    if s.dynamics_depths > MAX_DYNAMICS_DEPTHS {
        bad(
            "dynamics_depths",
            format!("at most {MAX_DYNAMICS_DEPTHS}, got {}", s.dynamics_depths),
        );
    }
    errors
}

/// One curve: an operation at one pair of friction factors (None for rotating).
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct BroomstickCurve {
    pub operation: TripOperation,
    pub factors: Option<FrictionFactors>,
    /// Hook load at each bit depth, block included; None where the string locks up.
    pub hook_load_n: Vec<Option<f64>>,
}

/// Sliding with the tools, run in the dynamics at one bit depth.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct DynamicPoint {
    pub bit_md_m: f64,
    /// Mean hook load of the settled run, block included, and its standard error.
    pub hook_load_n: f64,
    pub hook_load_se_n: f64,
    /// The friction coefficient the run mobilised (string friction over string contact).
    pub mobilised_friction: f64,
    pub settled: bool,
}

/// Sliding on bottom with the tools.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ToolCurve {
    pub runs: Vec<DynamicPoint>,
    /// At every bit depth: the statics sliding on bottom at the mobilised friction, linear in
    /// depth between the runs (and held beyond them), block included.
    pub hook_load_n: Vec<Option<f64>>,
    pub mobilised_friction: Vec<f64>,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Broomstick {
    pub bit_md_m: Vec<f64>,
    pub curves: Vec<BroomstickCurve>,
    pub with_tools: Option<ToolCurve>,
    pub block_weight_n: f64,
    pub wob_n: f64,
    /// Where the casing ends (the deepest cased section's bottom), if any.
    pub shoe_md_m: Option<f64>,
    /// What the chart rests on, in words.
    pub notes: Vec<String>,
}

/// The bit depths of the chart: from the start down by `step_m`, TD last.
pub fn depths(case: &Case, s: &BroomstickSettings) -> Vec<f64> {
    let td = case.well.td_md_m;
    let start = s
        .start_md_m
        .unwrap_or_else(|| (0.2 * td / s.step_m).floor().max(1.0) * s.step_m)
        .min(td);
    let mut out = Vec::new();
    let mut k = 0usize;
    loop {
        let d = start + k as f64 * s.step_m;
        if d >= td - 1e-6 * s.step_m || out.len() + 1 >= MAX_DEPTHS {
            break;
        }
        out.push(d);
        k += 1;
    }
    out.push(td);
    out
}

/// The friction factors of each curve.
pub fn fan(s: &BroomstickSettings) -> Vec<FrictionFactors> {
    s.open_hole_factors
        .iter()
        .enumerate()
        .map(|(k, &open)| FrictionFactors {
            cased: if s.cased_hole_factors.len() == 1 {
                s.cased_hole_factors[0]
            } else {
                s.cased_hole_factors[k]
            },
            open,
        })
        .collect()
}

/// The statics part of the chart (everything but sliding with the tools).
pub fn statics_curves(
    case: &Case,
    s: &BroomstickSettings,
    bit_md_m: &[f64],
) -> Vec<BroomstickCurve> {
    let strings = parallel::map(bit_md_m, |&d| StringAtDepth::new(case, d));
    let factors = fan(s);
    let mut curves = Vec::new();
    for &operation in &s.operations {
        let fans: Vec<Option<FrictionFactors>> = if operation.has_friction() {
            factors.iter().copied().map(Some).collect()
        } else {
            vec![None]
        };
        for f in fans {
            let zero = FrictionFactors {
                cased: 0.0,
                open: 0.0,
            };
            let hook_load_n = strings
                .iter()
                .map(|st| {
                    st.hook_load_n(operation, f.unwrap_or(zero))
                        .map(|h| h + s.block_weight_n)
                })
                .collect();
            curves.push(BroomstickCurve {
                operation,
                factors: f,
                hook_load_n,
            });
        }
    }
    curves
}

/// The depths run in the dynamics: `n` spread evenly from the deepest quarter of the chart's
/// span up, TD always among them.
pub fn dynamics_depths(bit_md_m: &[f64], n: usize) -> Vec<f64> {
    let (Some(&first), Some(&td)) = (bit_md_m.first(), bit_md_m.last()) else {
        return Vec::new();
    };
    match n {
        0 => Vec::new(),
        1 => vec![td],
        _ => (0..n)
            .map(|k| first + (td - first) * (k as f64 + 1.0) / n as f64)
            .collect(),
    }
}

/// One dynamic run of sliding with the tools at `bit_md_m`: the limit search's own settled run.
pub fn dynamic_point(
    case: &Case,
    bit_md_m: f64,
    block_weight_n: f64,
) -> Result<DynamicPoint, limit::CheckError> {
    let at = limit::search_case(&limit::at_depth(case, bit_md_m));
    let (_, d) = limit::check(&at, &LimitSettings::default())?;
    Ok(DynamicPoint {
        bit_md_m,
        hook_load_n: d.mean_hook_load_n + block_weight_n,
        hook_load_se_n: d.mean_hook_load_se_n,
        mobilised_friction: d.string_avg_friction_coefficient,
        settled: d.settled,
    })
}

/// Sliding with the tools between the dynamic runs: the statics at the mobilised friction.
pub fn tool_curve(
    case: &Case,
    bit_md_m: &[f64],
    runs: Vec<DynamicPoint>,
    block_weight_n: f64,
) -> ToolCurve {
    let mobilised_friction: Vec<f64> = bit_md_m.iter().map(|&d| interpolate(&runs, d)).collect();
    let pairs: Vec<(f64, f64)> = bit_md_m
        .iter()
        .copied()
        .zip(mobilised_friction.iter().copied())
        .collect();
    let hook_load_n = parallel::map(&pairs, |&(d, mu)| {
        StringAtDepth::new(case, d)
            .hook_load_uniform_n(TripOperation::Sliding, mu)
            .map(|h| h + block_weight_n)
    });
    ToolCurve {
        runs,
        hook_load_n,
        mobilised_friction,
    }
}

/// The mobilised friction at depth `d`: linear between the runs, held beyond them.
fn interpolate(runs: &[DynamicPoint], d: f64) -> f64 {
    let k = runs.partition_point(|r| r.bit_md_m < d);
    match (k.checked_sub(1).and_then(|j| runs.get(j)), runs.get(k)) {
        (Some(a), Some(b)) if b.bit_md_m > a.bit_md_m => {
            let w = (d - a.bit_md_m) / (b.bit_md_m - a.bit_md_m);
            a.mobilised_friction + w * (b.mobilised_friction - a.mobilised_friction)
        }
        (Some(a), _) => a.mobilised_friction,
        (None, Some(b)) => b.mobilised_friction,
        (None, None) => 0.0,
    }
}

/// The whole chart (the dynamic runs in parallel natively).
pub fn broomstick(case: &Case, s: &BroomstickSettings) -> Result<Broomstick, super::StudyError> {
    let mut errors = validate(case);
    errors.extend(check_settings(case, s));
    if !errors.is_empty() {
        return Err(super::StudyError::Invalid(errors));
    }
    let bit_md_m = depths(case, s);
    let curves = statics_curves(case, s, &bit_md_m);
    let with_tools = if s.dynamics_depths > 0 && !case.oscillators.is_empty() {
        let at = dynamics_depths(&bit_md_m, s.dynamics_depths);
        let runs: Result<Vec<DynamicPoint>, _> =
            parallel::map(&at, |&d| dynamic_point(case, d, s.block_weight_n))
                .into_iter()
                .collect();
        Some(tool_curve(
            case,
            &bit_md_m,
            runs.map_err(super::StudyError::Limit)?,
            s.block_weight_n,
        ))
    } else {
        None
    };
    Ok(assemble(case, s, bit_md_m, curves, with_tools))
}

/// The chart from its parts (the page computes the parts in its workers).
pub fn assemble(
    case: &Case,
    s: &BroomstickSettings,
    bit_md_m: Vec<f64>,
    curves: Vec<BroomstickCurve>,
    with_tools: Option<ToolCurve>,
) -> Broomstick {
    let shoe_md_m = case
        .hole
        .iter()
        .filter(|h| h.cased)
        .map(|h| h.bottom_md_m.min(case.well.td_md_m))
        .fold(None, |a: Option<f64>, b| Some(a.map_or(b, |a| a.max(b))));
    let mut notes = vec![
        "Pick-up, slack-off, rotating and sliding on bottom: soft-string statics (Johancsik) \
         with one friction factor in cased hole and one in open hole, the string following \
         the bit."
            .to_string(),
    ];
    if let Some(t) = &with_tools {
        let depths: Vec<String> = t
            .runs
            .iter()
            .map(|r| format!("{:.0} m", r.bit_md_m))
            .collect();
        notes.push(format!(
            "Sliding with the tools: dynamic runs at {} (their means, ±2 standard errors); \
             between them the statics at the friction those runs mobilised, linear in depth.",
            depths.join(", ")
        ));
        if t.runs.iter().any(|r| !r.settled) {
            notes.push("Some dynamic runs reached their maximum duration unsettled: their means are less certain than the bars say.".into());
        }
    } else if s.dynamics_depths > 0 && case.oscillators.is_empty() {
        notes.push("The case has no oscillators: sliding with tools is not drawn.".into());
    }
    if s.block_weight_n > 0.0 {
        notes.push(format!(
            "Every hook load includes the block weight, {:.1} kN.",
            s.block_weight_n / 1e3
        ));
    }
    if curves
        .iter()
        .any(|c| c.hook_load_n.iter().any(Option::is_none))
    {
        notes.push("Gaps: where the string locks up, there is no static hook load.".into());
    }
    Broomstick {
        bit_md_m,
        curves,
        with_tools,
        block_weight_n: s.block_weight_n,
        wob_n: case.operation.wob.force_n(0.0),
        shoe_md_m,
        notes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::paper_case;

    #[test]
    fn depths_run_from_the_start_to_td() {
        let case = paper_case();
        let s = BroomstickSettings::default();
        let d = depths(&case, &s);
        assert_eq!(d[0], 600.0);
        assert_eq!(*d.last().unwrap(), 3000.0);
        assert!(d
            .windows(2)
            .all(|w| w[1] > w[0] && w[1] - w[0] <= 30.0 + 1e-9));
    }

    #[test]
    fn a_cased_fan_of_one_broadcasts_and_a_mismatch_is_named() {
        let case = paper_case();
        let mut s = BroomstickSettings {
            cased_hole_factors: vec![0.2],
            ..Default::default()
        };
        assert!(check_settings(&case, &s).is_empty());
        assert!(fan(&s).iter().all(|f| f.cased == 0.2));
        s.cased_hole_factors = vec![0.2, 0.3];
        let e = check_settings(&case, &s);
        assert_eq!(e[0].field, "cased_hole_factors");
        s.step_m = -1.0;
        assert!(check_settings(&case, &s)
            .iter()
            .any(|e| e.field == "step_m"));
    }

    #[test]
    fn interpolation_is_linear_between_runs_and_held_beyond() {
        let p = |d, mu| DynamicPoint {
            bit_md_m: d,
            hook_load_n: 0.0,
            hook_load_se_n: 0.0,
            mobilised_friction: mu,
            settled: true,
        };
        let runs = vec![p(1000.0, 0.1), p(2000.0, 0.3)];
        assert_eq!(interpolate(&runs, 500.0), 0.1);
        assert!((interpolate(&runs, 1500.0) - 0.2).abs() < 1e-15);
        assert_eq!(interpolate(&runs, 2500.0), 0.3);
    }
}
