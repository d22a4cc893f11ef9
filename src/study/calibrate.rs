//! Friction factors backed out of the hook loads the rig measured: least squares on the
//! soft-string statics (`trip`), per operation and jointly, cased and open hole apart where the
//! data can tell them apart.
//!
//! Each fit is Gauss–Newton on the factors (the hook load is smooth and nearly linear in them),
//! with the 95 % interval of each from the residual variance and the Jacobian,
//! σ²·(JᵀJ)⁻¹ and Student's t (Bates & Watts, *Nonlinear Regression Analysis*, §2.3). Points
//! whose residual lies more than 3 robust standard deviations (1.4826·MAD) from the median are
//! flagged as outliers and kept in the fit, for the engineer to judge. Pick-up and slack-off on
//! one trip often need factors far apart; when the per-operation fits disagree beyond their
//! intervals the result says so and marks the joint fit as hiding it.

use super::limit_fit::student_t_95;
use super::measured::MeasuredPoint;
use super::trip::{FrictionFactors, StringAtDepth, TripOperation};
use crate::case::{Case, FieldError};
use crate::validate;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct CalibrationSettings {
    /// Block weight in every reading that does not give its own, N.
    pub block_weight_n: f64,
}

impl Default for CalibrationSettings {
    fn default() -> Self {
        CalibrationSettings {
            block_weight_n: 0.0,
        }
    }
}

/// Which factors a fit could determine.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Fitted {
    /// Cased and open hole apart.
    Both,
    /// Only the cased hole's (the points' strings hardly reach open hole).
    Cased,
    /// Only the open hole's.
    Open,
    /// One factor for both: the data cannot tell them apart.
    Common,
}

/// One least-squares fit.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct FrictionFit {
    /// The operations whose points it used.
    pub operations: Vec<TripOperation>,
    pub fitted: Fitted,
    /// The fitted factors (one not fitted keeps the case's value).
    pub factors: FrictionFactors,
    /// Half-widths of their 95 % intervals (None where not fitted or no degrees of freedom).
    pub cased_half_width: Option<f64>,
    pub open_half_width: Option<f64>,
    pub points: usize,
    pub rms_n: f64,
    /// The per-operation fits disagree beyond their intervals; this joint value hides it.
    pub hides_disagreement: bool,
}

/// One measured point against the joint fit.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Residual {
    pub line: usize,
    pub bit_md_m: f64,
    pub operation: TripOperation,
    pub measured_n: f64,
    /// The model's hook load with the fit of its own operation's set (the joint fit for
    /// pick-up, slack-off and sliding; the statics without friction for rotating), block
    /// included; None where the string locks up.
    pub model_n: Option<f64>,
    pub residual_n: Option<f64>,
    pub outlier: bool,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Calibration {
    /// Fits of each operation with friction that has enough points, in operation order.
    pub per_operation: Vec<FrictionFit>,
    /// All points with friction together.
    pub joint: Option<FrictionFit>,
    pub residuals: Vec<Residual>,
    /// Rotating points check the weights: their mean residual, N (None without any).
    pub rotating_mean_residual_n: Option<f64>,
    /// What the fits say, in words (disagreement, identifiability, outliers).
    pub findings: Vec<String>,
    /// The case's factors before the fit.
    pub case_factors: FrictionFactors,
}

/// Fewest points a fit of p factors needs to have an interval (n − p ≥ 1).
const MIN_EXTRA_POINTS: usize = 1;
/// Fewest points of one fit: one factor and one degree of freedom.
const MIN_FIT_POINTS: usize = 1 + MIN_EXTRA_POINTS;
/// Columns of the Jacobian more correlated than this cannot be told apart.
const MAX_CORRELATION: f64 = 0.995;
/// Outliers lie this many robust standard deviations from the median residual.
const OUTLIER_SIGMAS: f64 = 3.0;
/// Step of the factors' finite differences (the hook load is smooth in them).
const FD_STEP: f64 = 1e-4;
/// Friction factors are searched within this range.
const MAX_FACTOR: f64 = 1.5;

/// A reading this far past TD is taken at TD: depths written in feet to the foot, or tallied
/// to the tenth, land a little past the well's own TD.
const TD_SLACK_M: f64 = 1.0;

/// Problems with the points, by field.
pub fn check_points(case: &Case, points: &[MeasuredPoint]) -> Vec<FieldError> {
    let mut errors = Vec::new();
    if points.is_empty() {
        errors.push(FieldError::new("measured", "no measured points to fit"));
    }
    let td = case.well.td_md_m;
    for p in points {
        if !(p.bit_md_m > 0.0 && p.bit_md_m <= td + TD_SLACK_M) {
            errors.push(FieldError::new(
                format!("measured.line {}", p.line),
                format!(
                    "bit MD {:.1} m lies outside the well (0 to TD {td:.1} m, a metre past it allowed); lengthen the well or drop the line",
                    p.bit_md_m
                ),
            ));
        }
    }
    errors
}

/// The case's own factors: the dynamic coefficients of its first cased and first open section.
pub fn case_factors(case: &Case) -> FrictionFactors {
    let of = |cased: bool| {
        case.hole
            .iter()
            .find(|h| h.cased == cased)
            .and_then(|h| h.mu_dynamic)
            .unwrap_or(case.friction.mu_dynamic)
    };
    FrictionFactors {
        cased: of(true),
        open: of(false),
    }
}

/// A point ready to fit: its string, and the reading less its block weight.
struct Prepared<'a> {
    point: &'a MeasuredPoint,
    string: &'a StringAtDepth,
    string_load_n: f64,
}

/// Fit the friction factors to the measured points.
pub fn calibrate(
    case: &Case,
    points: &[MeasuredPoint],
    settings: &CalibrationSettings,
) -> Result<Calibration, Vec<FieldError>> {
    let mut errors = validate(case);
    errors.extend(check_points(case, points));
    if !(settings.block_weight_n.is_finite() && settings.block_weight_n >= 0.0) {
        errors.push(FieldError::new(
            "block_weight_n",
            format!(
                "must be zero or a positive force, got {}",
                settings.block_weight_n
            ),
        ));
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    // One string per depth: trips read many points at the same bit depth.
    let mut strings: BTreeMap<u64, usize> = BTreeMap::new();
    let mut unique: Vec<f64> = Vec::new();
    for p in points {
        strings.entry(p.bit_md_m.to_bits()).or_insert_with(|| {
            unique.push(p.bit_md_m.min(case.well.td_md_m));
            unique.len() - 1
        });
    }
    let built = super::parallel::map(&unique, |&d| StringAtDepth::new(case, d));
    let prepared: Vec<Prepared> = points
        .iter()
        .map(|p| Prepared {
            point: p,
            string: &built[strings[&p.bit_md_m.to_bits()]],
            string_load_n: p.hook_load_n - p.block_weight_n.unwrap_or(settings.block_weight_n),
        })
        .collect();

    let start = case_factors(case);
    let mut findings = Vec::new();
    let mut per_operation = Vec::new();
    for op in [
        TripOperation::PickUp,
        TripOperation::SlackOff,
        TripOperation::Sliding,
    ] {
        let set: Vec<&Prepared> = prepared
            .iter()
            .filter(|p| p.point.operation == op)
            .collect();
        if set.len() >= MIN_FIT_POINTS {
            if let Some(fit) = fit(&set, start, &[op]) {
                per_operation.push(fit);
            }
        } else if !set.is_empty() {
            findings.push(format!(
                "{}: {} point, too few for a fit with an interval.",
                op.words(),
                set.len()
            ));
        }
    }
    let friction_points: Vec<&Prepared> = prepared
        .iter()
        .filter(|p| p.point.operation.has_friction())
        .collect();
    let ops: Vec<TripOperation> = [
        TripOperation::PickUp,
        TripOperation::SlackOff,
        TripOperation::Sliding,
    ]
    .into_iter()
    .filter(|op| friction_points.iter().any(|p| p.point.operation == *op))
    .collect();
    let mut joint = if friction_points.len() >= MIN_FIT_POINTS && ops.len() > 1 {
        fit(&friction_points, start, &ops)
    } else {
        None
    };
    // Disagreement between directions: beyond the combined interval of the two fits.
    let mut disagree = false;
    for (i, a) in per_operation.iter().enumerate() {
        for b in &per_operation[i + 1..] {
            for (name, fa, fb, ha, hb) in [
                (
                    "open hole",
                    a.factors.open,
                    b.factors.open,
                    a.open_half_width,
                    b.open_half_width,
                ),
                (
                    "cased hole",
                    a.factors.cased,
                    b.factors.cased,
                    a.cased_half_width,
                    b.cased_half_width,
                ),
            ] {
                if let (Some(ha), Some(hb)) = (ha, hb) {
                    if (fa - fb).abs() > libm::hypot(ha, hb) {
                        disagree = true;
                        findings.push(format!(
                            "In {name}, {} needs {fa:.3} ± {ha:.3} and {} {fb:.3} ± {hb:.3}: they disagree beyond their intervals, so no one factor describes both; the joint value hides it. Check the weights (block, mud, string) and whether the hole or the string changed between the readings.",
                            a.operations[0].words(),
                            b.operations[0].words(),
                        ));
                    }
                }
            }
        }
    }
    if let Some(j) = joint.as_mut() {
        j.hides_disagreement = disagree;
    }
    let best_for = |op: TripOperation| -> Option<FrictionFactors> {
        joint
            .as_ref()
            .or_else(|| per_operation.iter().find(|f| f.operations.contains(&op)))
            .map(|f| f.factors)
    };
    let zero = FrictionFactors {
        cased: 0.0,
        open: 0.0,
    };
    let mut residuals: Vec<Residual> = prepared
        .iter()
        .map(|p| {
            let op = p.point.operation;
            let factors = if op.has_friction() {
                best_for(op)
            } else {
                Some(zero)
            };
            let block = p.point.hook_load_n - p.string_load_n;
            let model = factors
                .and_then(|f| p.string.hook_load_n(op, f))
                .map(|h| h + block);
            Residual {
                line: p.point.line,
                bit_md_m: p.point.bit_md_m,
                operation: op,
                measured_n: p.point.hook_load_n,
                model_n: model,
                residual_n: model.map(|m| p.point.hook_load_n - m),
                outlier: false,
            }
        })
        .collect();
    let flagged = flag_outliers(&mut residuals);
    if flagged > 0 {
        findings.push(format!(
            "{flagged} point(s) lie more than {OUTLIER_SIGMAS:.0} robust standard deviations from the fit: flagged, kept in the fit; look at them before trusting it."
        ));
    }
    let rotating: Vec<f64> = residuals
        .iter()
        .filter(|r| r.operation == TripOperation::Rotating)
        .filter_map(|r| r.residual_n)
        .collect();
    let rotating_mean_residual_n =
        (!rotating.is_empty()).then(|| rotating.iter().sum::<f64>() / rotating.len() as f64);
    for f in per_operation.iter().chain(joint.iter()) {
        if f.fitted == Fitted::Common {
            findings.push(format!(
                "{}: the points cannot tell cased from open hole apart; one factor fitted for both.",
                ops_words(&f.operations)
            ));
        }
    }
    Ok(Calibration {
        per_operation,
        joint,
        residuals,
        rotating_mean_residual_n,
        findings,
        case_factors: start,
    })
}

fn ops_words(ops: &[TripOperation]) -> String {
    let w: Vec<&str> = ops.iter().map(|o| o.words()).collect();
    w.join(" and ")
}

/// How the parameters map to the two factors.
#[derive(Clone, Copy)]
enum Params {
    Both,
    Cased,
    Open,
    Common,
}

impl Params {
    fn count(self) -> usize {
        match self {
            Params::Both => 2,
            _ => 1,
        }
    }
    fn factors(self, theta: &[f64], base: FrictionFactors) -> FrictionFactors {
        match self {
            Params::Both => FrictionFactors {
                cased: theta[0],
                open: theta[1],
            },
            Params::Cased => FrictionFactors {
                cased: theta[0],
                open: base.open,
            },
            Params::Open => FrictionFactors {
                cased: base.cased,
                open: theta[0],
            },
            Params::Common => FrictionFactors {
                cased: theta[0],
                open: theta[0],
            },
        }
    }
    fn start(self, base: FrictionFactors) -> Vec<f64> {
        match self {
            Params::Both => vec![base.cased, base.open],
            Params::Cased | Params::Common => vec![base.cased],
            Params::Open => vec![base.open],
        }
    }
}

/// The model's string hook loads of a set at some factors (None if any locks up).
fn model_loads(set: &[&Prepared], f: FrictionFactors) -> Option<Vec<f64>> {
    set.iter()
        .map(|p| p.string.hook_load_n(p.point.operation, f))
        .collect()
}

/// Sensitivities of the set's hook loads to the cased and open factors at `f`.
fn sensitivities(set: &[&Prepared], f: FrictionFactors) -> Option<(Vec<f64>, Vec<f64>)> {
    let shifted = |dc: f64, dopen: f64| {
        model_loads(
            set,
            FrictionFactors {
                cased: f.cased + dc,
                open: f.open + dopen,
            },
        )
    };
    let base = model_loads(set, f)?;
    let c = shifted(FD_STEP, 0.0)?;
    let o = shifted(0.0, FD_STEP)?;
    Some((
        c.iter()
            .zip(&base)
            .map(|(a, b)| (a - b) / FD_STEP)
            .collect(),
        o.iter()
            .zip(&base)
            .map(|(a, b)| (a - b) / FD_STEP)
            .collect(),
    ))
}

/// Choose the parameters the set can determine.
fn identifiable(set: &[&Prepared], base: FrictionFactors) -> Params {
    let Some((c, o)) = sensitivities(set, base) else {
        return Params::Common;
    };
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let (nc, no) = (norm(&c), norm(&o));
    let scale = nc.max(no);
    if scale == 0.0 {
        return Params::Common;
    }
    // A factor whose hook loads move less than a thousandth of the other's is not in the data.
    if nc < 1e-3 * scale {
        return Params::Open;
    }
    if no < 1e-3 * scale {
        return Params::Cased;
    }
    let dot: f64 = c.iter().zip(&o).map(|(a, b)| a * b).sum();
    if (dot / (nc * no)).abs() > MAX_CORRELATION || set.len() < 2 + MIN_EXTRA_POINTS {
        Params::Common
    } else {
        Params::Both
    }
}

/// Gauss–Newton fit of one set.
fn fit(set: &[&Prepared], base: FrictionFactors, ops: &[TripOperation]) -> Option<FrictionFit> {
    let params = identifiable(set, base);
    let p = params.count();
    let n = set.len();
    let measured: Vec<f64> = set.iter().map(|s| s.string_load_n).collect();
    let residuals = |theta: &[f64]| -> Option<Vec<f64>> {
        let m = model_loads(set, params.factors(theta, base))?;
        Some(measured.iter().zip(&m).map(|(y, m)| y - m).collect())
    };
    let jacobian = |theta: &[f64]| -> Option<Vec<Vec<f64>>> {
        let r0 = residuals(theta)?;
        (0..p)
            .map(|j| {
                let mut t = theta.to_vec();
                t[j] += FD_STEP;
                let r = residuals(&t)?;
                // The model's derivative: minus the residual's.
                Some(r0.iter().zip(&r).map(|(a, b)| (a - b) / FD_STEP).collect())
            })
            .collect()
    };
    let rss = |r: &[f64]| r.iter().map(|x| x * x).sum::<f64>();
    let mut theta = params.start(base);
    let mut r = residuals(&theta)?;
    for _ in 0..40 {
        let jac = jacobian(&theta)?;
        let (jtj, jtr) = normal_equations(&jac, &r);
        let delta = solve(&jtj, &jtr)?;
        let mut step = 1.0;
        let mut accepted = false;
        for _ in 0..12 {
            let trial: Vec<f64> = theta
                .iter()
                .zip(&delta)
                .map(|(t, d)| (t + step * d).clamp(0.0, MAX_FACTOR))
                .collect();
            if let Some(rt) = residuals(&trial) {
                if rss(&rt) <= rss(&r) {
                    let moved = trial
                        .iter()
                        .zip(&theta)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max);
                    theta = trial;
                    r = rt;
                    accepted = true;
                    if moved < 1e-9 {
                        step = 0.0;
                    }
                    break;
                }
            }
            step *= 0.5;
        }
        if !accepted || step == 0.0 {
            break;
        }
    }
    let jac = jacobian(&theta)?;
    let (jtj, _) = normal_equations(&jac, &r);
    let dof = n.saturating_sub(p);
    let half_widths: Vec<Option<f64>> = match (dof, invert(&jtj)) {
        (d, Some(inv)) if d >= MIN_EXTRA_POINTS => {
            let sigma2 = rss(&r) / d as f64;
            let t = student_t_95(d);
            (0..p)
                .map(|j| Some(t * (sigma2 * inv[j][j]).max(0.0).sqrt()))
                .collect()
        }
        _ => vec![None; p],
    };
    let factors = params.factors(&theta, base);
    let (cased_half_width, open_half_width) = match params {
        Params::Both => (half_widths[0], half_widths[1]),
        Params::Cased => (half_widths[0], None),
        Params::Open => (None, half_widths[0]),
        Params::Common => (half_widths[0], half_widths[0]),
    };
    Some(FrictionFit {
        operations: ops.to_vec(),
        fitted: match params {
            Params::Both => Fitted::Both,
            Params::Cased => Fitted::Cased,
            Params::Open => Fitted::Open,
            Params::Common => Fitted::Common,
        },
        factors,
        cased_half_width,
        open_half_width,
        points: n,
        rms_n: (rss(&r) / n as f64).sqrt(),
        hides_disagreement: false,
    })
}

/// JᵀJ and Jᵀr of a Jacobian stored by parameter (one column per row of `jac`).
fn normal_equations(jac: &[Vec<f64>], r: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>) {
    let p = jac.len();
    let mut jtj = vec![vec![0.0; p]; p];
    let mut jtr = vec![0.0; p];
    for a in 0..p {
        jtr[a] = jac[a].iter().zip(r).map(|(x, y)| x * y).sum();
        for b in 0..p {
            jtj[a][b] = jac[a].iter().zip(&jac[b]).map(|(x, y)| x * y).sum();
        }
    }
    (jtj, jtr)
}

/// Inverse of a 1×1 or 2×2 matrix (None if singular).
fn invert(m: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    match m.len() {
        1 => (m[0][0] != 0.0).then(|| vec![vec![1.0 / m[0][0]]]),
        2 => {
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            (det.abs() > 1e-300).then(|| {
                vec![
                    vec![m[1][1] / det, -m[0][1] / det],
                    vec![-m[1][0] / det, m[0][0] / det],
                ]
            })
        }
        _ => None,
    }
}

fn solve(m: &[Vec<f64>], v: &[f64]) -> Option<Vec<f64>> {
    let inv = invert(m)?;
    Some(
        inv.iter()
            .map(|row| row.iter().zip(v).map(|(a, b)| a * b).sum())
            .collect(),
    )
}

/// Flag residuals more than `OUTLIER_SIGMAS` robust standard deviations from the median, per
/// operation (each has its own fit and scatter). Returns how many were flagged.
fn flag_outliers(residuals: &mut [Residual]) -> usize {
    let mut flagged = 0;
    for op in super::trip::ALL_OPERATIONS {
        let mut values: Vec<f64> = residuals
            .iter()
            .filter(|r| r.operation == op)
            .filter_map(|r| r.residual_n)
            .collect();
        if values.len() < 4 {
            continue;
        }
        let median = median_of(&mut values);
        let mut deviations: Vec<f64> = values.iter().map(|v| (v - median).abs()).collect();
        let mad = median_of(&mut deviations);
        let scale_floor = 1e-4
            * residuals
                .iter()
                .filter(|r| r.operation == op)
                .map(|r| r.measured_n.abs())
                .fold(0.0, f64::max);
        let sigma = (1.4826 * mad).max(scale_floor);
        for r in residuals.iter_mut().filter(|r| r.operation == op) {
            if let Some(v) = r.residual_n {
                if (v - median).abs() > OUTLIER_SIGMAS * sigma {
                    r.outlier = true;
                    flagged += 1;
                }
            }
        }
    }
    flagged
}

fn median_of(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// The case with fitted factors put in: each hole section of a fitted type gets the factor as
/// its dynamic coefficient, and its static one scaled to keep the section's ratio μs/μd.
pub fn apply(case: &Case, factors: FrictionFactors, fitted: Fitted) -> Case {
    let mut c = case.clone();
    for h in &mut c.hole {
        let fitted_here = match fitted {
            Fitted::Both | Fitted::Common => true,
            Fitted::Cased => h.cased,
            Fitted::Open => !h.cased,
        };
        if !fitted_here {
            continue;
        }
        let mu_d = h.mu_dynamic.unwrap_or(case.friction.mu_dynamic);
        let mu_s = h.mu_static.unwrap_or(case.friction.mu_static);
        let new_d = if h.cased { factors.cased } else { factors.open };
        let ratio = if mu_d > 0.0 { mu_s / mu_d } else { 1.0 };
        h.mu_dynamic = Some(new_d);
        h.mu_static = Some(new_d * ratio);
    }
    c
}
