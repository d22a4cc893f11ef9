//! The sliding limit with its odds: friction given as P10/P50/P90 (a range an engineer backs
//! out of offset wells, or a calibration's interval) gives the limit with and without the tools
//! as P10/P50/P90, and the extension the tools buy.
//!
//! Quantiles are percentiles: a P10 lies above one outcome in ten. So the P10 limit is the
//! cautious one (the well can be slid deeper nine times in ten) and the P90 friction the high
//! one. The limit falls as friction rises, so where one friction input varies its quantiles map
//! to the limit's exactly: the P10 limit is the limit at the P90 friction. Where cased and open hole both vary (independently), the limit is searched on the
//! 3 × 3 grid of their P10/P50/P90, interpolated (quadratic in each input's normal score), and
//! sampled; the quantiles then carry a sampling error, stated beside them. Each quantile also
//! carries the limit search's own uncertainty (`LimitResult::limit_uncertainty_m`).
//!
//! A P10/P50/P90 triple is read as a two-piece normal (a normal of one spread below the median
//! and another above), which meets all three exactly; factors below zero are taken as zero.

use super::calibrate::{apply, Fitted};
use super::limit::{LimitResult, LimitSettings};
use super::trip::FrictionFactors;
use crate::case::{Case, FieldError};
use serde::{Deserialize, Serialize};

/// The normal score of the 90th percentile, Φ⁻¹(0.9).
pub const Z90: f64 = 1.281_551_565_544_600_5;

/// A friction factor's P10, P50 and P90.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Quantiles {
    pub p10: f64,
    pub p50: f64,
    pub p90: f64,
}

impl Quantiles {
    /// The value at normal score `z` of the two-piece normal through the three.
    pub fn at_score(&self, z: f64) -> f64 {
        let spread = if z < 0.0 {
            self.p50 - self.p10
        } else {
            self.p90 - self.p50
        };
        (self.p50 + z * spread / Z90).max(0.0)
    }
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OddsSettings {
    /// The open hole's dynamic friction factor (absent: the case's, fixed).
    pub open_hole: Option<Quantiles>,
    /// The cased hole's (absent: the case's, fixed).
    pub cased_hole: Option<Quantiles>,
    /// The limit search each friction is run with.
    pub limit: LimitSettings,
    /// Samples of the interpolated limit where both vary.
    pub samples: usize,
    pub seed: u64,
    /// Sample even where one input varies (where the exact answer is known: a check of the
    /// sampling).
    pub force_sampling: bool,
}

impl Default for OddsSettings {
    fn default() -> Self {
        OddsSettings {
            open_hole: None,
            cased_hole: None,
            limit: LimitSettings::default(),
            samples: 20_000,
            seed: 1,
            force_sampling: false,
        }
    }
}

/// Problems with the settings, by field.
pub fn check_settings(case: &Case, s: &OddsSettings) -> Vec<FieldError> {
    let mut errors = super::limit::check_settings(&s.limit);
    for e in &mut errors {
        e.field = format!("limit.{}", e.field);
    }
    for (name, q) in [("open_hole", s.open_hole), ("cased_hole", s.cased_hole)] {
        let Some(q) = q else { continue };
        for (k, x) in [("p10", q.p10), ("p50", q.p50), ("p90", q.p90)] {
            if !(x.is_finite() && (0.0..=1.5).contains(&x)) {
                errors.push(FieldError::new(
                    format!("{name}.{k}"),
                    format!("a friction factor lies between 0 and 1.5, got {x}"),
                ));
            }
        }
        if !(q.p10 <= q.p50 && q.p50 <= q.p90) {
            errors.push(FieldError::new(
                name,
                format!(
                    "P10 ≤ P50 ≤ P90 is needed, got {} / {} / {}",
                    q.p10, q.p50, q.p90
                ),
            ));
        }
        let has_type = case.hole.iter().any(|h| h.cased == (name == "cased_hole"));
        if !has_type {
            errors.push(FieldError::new(
                name,
                format!("the case has no {} section", name.replace('_', " ")),
            ));
        }
    }
    if s.open_hole.is_none() && s.cased_hole.is_none() {
        errors.push(FieldError::new(
            "open_hole",
            "give the open or the cased hole's friction as P10/P50/P90",
        ));
    }
    if !(100..=1_000_000).contains(&s.samples) {
        errors.push(FieldError::new(
            "samples",
            format!("between 100 and 1000000, got {}", s.samples),
        ));
    }
    errors
}

/// How the quantiles are found.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum OddsMethod {
    /// One input varies: its quantiles map to the limit's.
    Exact,
    /// Both vary: the limit on a 3 × 3 grid, interpolated and sampled.
    Sampled,
}

/// One friction of the plan: the normal scores of each input (0 where fixed) and the factors.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct OddsNode {
    pub z_cased: f64,
    pub z_open: f64,
    pub factors: FrictionFactors,
}

/// The limit searches to run: one per node, on the case with that friction.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OddsPlan {
    pub method: OddsMethod,
    pub nodes: Vec<OddsNode>,
    pub cases: Vec<Case>,
}

const SCORES: [f64; 3] = [-Z90, 0.0, Z90];

/// The searches the odds need.
pub fn plan(case: &Case, s: &OddsSettings) -> Result<OddsPlan, Vec<FieldError>> {
    let mut errors = crate::validate(case);
    errors.extend(check_settings(case, s));
    if !errors.is_empty() {
        return Err(errors);
    }
    let base = super::calibrate::case_factors(case);
    let scores = |q: Option<Quantiles>| -> Vec<f64> {
        if q.is_some() {
            SCORES.to_vec()
        } else {
            vec![0.0]
        }
    };
    let mut nodes = Vec::new();
    for &z_cased in &scores(s.cased_hole) {
        for &z_open in &scores(s.open_hole) {
            nodes.push(OddsNode {
                z_cased,
                z_open,
                factors: FrictionFactors {
                    cased: s.cased_hole.map_or(base.cased, |q| q.at_score(z_cased)),
                    open: s.open_hole.map_or(base.open, |q| q.at_score(z_open)),
                },
            });
        }
    }
    let fitted = match (s.cased_hole.is_some(), s.open_hole.is_some()) {
        (true, true) => Fitted::Both,
        (true, false) => Fitted::Cased,
        _ => Fitted::Open,
    };
    let cases = nodes
        .iter()
        .map(|n| apply(case, n.factors, fitted))
        .collect();
    Ok(OddsPlan {
        method: if nodes.len() == 3 && !s.force_sampling {
            OddsMethod::Exact
        } else {
            OddsMethod::Sampled
        },
        nodes,
        cases,
    })
}

/// A depth's P10/P50/P90 (P10: deeper nine times in ten), with the errors beside them.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct LimitQuantiles {
    /// None where the limit is not found at some friction (it fails at the shallowest depth
    /// searched, or holds to the deepest).
    pub p10_m: Option<f64>,
    pub p50_m: Option<f64>,
    pub p90_m: Option<f64>,
    /// Half-width of each one's 95 % sampling interval (zero when exact).
    pub sampling_m: [f64; 3],
    /// The largest 95 % half-width of the limit searches it rests on.
    pub search_m: Option<f64>,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Odds {
    pub method: OddsMethod,
    pub with_tools: LimitQuantiles,
    pub without_tools: LimitQuantiles,
    /// The extension the tools buy: with exact odds, at the friction of each quantile of the
    /// limit with the tools; sampled, its own quantiles.
    pub extension: LimitQuantiles,
    pub nodes: Vec<OddsNode>,
    pub limits_m: Vec<Option<f64>>,
    pub limits_no_osc_m: Vec<Option<f64>>,
    pub samples: usize,
    pub notes: Vec<String>,
}

/// The odds from the plan's limit results (one per node, in order).
pub fn combine(plan: &OddsPlan, results: &[LimitResult], s: &OddsSettings) -> Odds {
    let with: Vec<Option<f64>> = results.iter().map(|r| r.limit_md_m).collect();
    let without: Vec<Option<f64>> = results.iter().map(|r| r.limit_md_no_osc_m).collect();
    let max_of = |v: Vec<Option<f64>>| {
        v.into_iter()
            .flatten()
            .fold(None, |a: Option<f64>, b| Some(a.map_or(b, |a| a.max(b))))
    };
    let search_with = max_of(results.iter().map(|r| r.limit_uncertainty_m).collect());
    let search_without = max_of(
        results
            .iter()
            .map(|r| r.limit_uncertainty_no_osc_m)
            .collect(),
    );
    let search_ext = max_of(results.iter().map(|r| r.extension_uncertainty_m).collect());
    let mut notes = Vec::new();
    let (with_tools, without_tools, extension) = match plan.method {
        OddsMethod::Exact => {
            // Nodes run P10, P50, P90 of friction: the limit's P10 (the shallow one) is at
            // the P90 friction.
            let q = |v: &[Option<f64>], search_m| LimitQuantiles {
                p10_m: v[2],
                p50_m: v[1],
                p90_m: v[0],
                sampling_m: [0.0; 3],
                search_m,
            };
            let ext: Vec<Option<f64>> = with
                .iter()
                .zip(&without)
                .map(|(a, b)| a.zip(*b).map(|(a, b)| a - b))
                .collect();
            notes.push(
                "One friction input varies: the limit falls as friction rises, so the limit's P10 \
                 is the limit at the friction's P90, and so on; no sampling error."
                    .into(),
            );
            notes.push("The extension is given at the friction of each quantile of the limit with the tools.".into());
            (
                q(&with, search_with),
                q(&without, search_without),
                q(&ext, search_ext),
            )
        }
        OddsMethod::Sampled => {
            let sampled = sample(plan, &with, &without, s);
            notes.push(format!(
                "The limit was searched at the P10/P50/P90 of each friction input ({} searches), interpolated quadratically in each one's normal score and sampled {} times; each quantile carries its 95 % sampling interval.",
                plan.nodes.len(),
                s.samples
            ));
            match sampled {
                Some((w, wo, e)) => (
                    with_search(w, search_with),
                    with_search(wo, search_without),
                    with_search(e, search_ext),
                ),
                None => {
                    notes.push("Some frictions of the grid found no limit (it fails at the shallowest depth searched or holds to the deepest): the quantiles are not given.".into());
                    let none = LimitQuantiles {
                        p10_m: None,
                        p50_m: None,
                        p90_m: None,
                        sampling_m: [0.0; 3],
                        search_m: None,
                    };
                    (none, none, none)
                }
            }
        }
    };
    if with.iter().chain(&without).any(Option::is_none) {
        notes.push("At some frictions the search found no limit within its depths: those quantiles are blank.".into());
    }
    Odds {
        method: plan.method,
        with_tools,
        without_tools,
        extension,
        nodes: plan.nodes.clone(),
        limits_m: with,
        limits_no_osc_m: without,
        samples: if plan.method == OddsMethod::Sampled {
            s.samples
        } else {
            0
        },
        notes,
    }
}

fn with_search(mut q: LimitQuantiles, search_m: Option<f64>) -> LimitQuantiles {
    q.search_m = search_m;
    q
}

/// Quadratic through (−Z90, a), (0, b), (Z90, c), carried on linearly beyond the outer nodes
/// (a parabola turning over past them would make the limit rise with friction).
fn interpolate3(values: [f64; 3], z: f64) -> f64 {
    let [a, b, c] = values;
    let h = Z90;
    if z < -h {
        // The parabola's slope at −h, continued.
        let slope = (-3.0 * a + 4.0 * b - c) / (2.0 * h);
        return a + slope * (z + h);
    }
    if z > h {
        let slope = (a - 4.0 * b + 3.0 * c) / (2.0 * h);
        return c + slope * (z - h);
    }
    let t = z / h;
    b + 0.5 * t * (c - a) + 0.5 * t * t * (a - 2.0 * b + c)
}

/// Sampled quantiles of the interpolated limits (None if a node has no limit). The plan's
/// nodes run over cased-hole scores (rows) and open-hole scores (columns), one or three each.
fn sample(
    plan: &OddsPlan,
    with: &[Option<f64>],
    without: &[Option<f64>],
    s: &OddsSettings,
) -> Option<(LimitQuantiles, LimitQuantiles, LimitQuantiles)> {
    let cols = if s.open_hole.is_some() { 3 } else { 1 };
    let rows = plan.nodes.len() / cols;
    if rows * cols != plan.nodes.len() || !(rows == 1 || rows == 3) {
        return None;
    }
    let grid = |v: &[Option<f64>]| -> Option<Vec<Vec<f64>>> {
        (0..rows)
            .map(|r| {
                (0..cols)
                    .map(|c| v[r * cols + c])
                    .collect::<Option<Vec<f64>>>()
            })
            .collect()
    };
    let (gw, gwo) = (grid(with)?, grid(without)?);
    let along = |values: &[f64], z: f64| match values {
        [a, b, c] => interpolate3([*a, *b, *c], z),
        _ => values[0],
    };
    let surface = |g: &[Vec<f64>], zc: f64, zo: f64| {
        let across: Vec<f64> = g.iter().map(|row| along(row, zo)).collect();
        along(&across, zc)
    };
    let mut rng = Lcg(s
        .seed
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1));
    let (mut a, mut b, mut e) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..s.samples {
        let zc = if rows == 3 {
            normal_quantile(rng.unit())
        } else {
            0.0
        };
        let zo = if cols == 3 {
            normal_quantile(rng.unit())
        } else {
            0.0
        };
        let (lw, lwo) = (surface(&gw, zc, zo), surface(&gwo, zc, zo));
        a.push(lw);
        b.push(lwo);
        e.push(lw - lwo);
    }
    Some((quantiles_of(a), quantiles_of(b), quantiles_of(e)))
}

/// P10/P50/P90 of samples (the 10th, 50th and 90th percentiles), each with the 95 % interval
/// of an order statistic (the binomial's normal approximation, ±1.96·√(N·p·(1−p)) ranks).
fn quantiles_of(mut x: Vec<f64>) -> LimitQuantiles {
    x.sort_by(f64::total_cmp);
    let n = x.len() as f64;
    let at = |p: f64| {
        let rank = |r: f64| x[(r.round().max(0.0) as usize).min(x.len() - 1)];
        let spread = 1.96 * (n * p * (1.0 - p)).sqrt();
        let centre = n * p;
        (
            rank(centre),
            0.5 * (rank(centre + spread) - rank(centre - spread)),
        )
    };
    let (p10, e10) = at(0.1);
    let (p50, e50) = at(0.5);
    let (p90, e90) = at(0.9);
    LimitQuantiles {
        p10_m: Some(p10),
        p50_m: Some(p50),
        p90_m: Some(p90),
        sampling_m: [e10, e50, e90],
        search_m: None,
    }
}

/// A small deterministic generator (the same samples natively and in the page).
struct Lcg(u64);

impl Lcg {
    /// Uniform in (0, 1).
    fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
}

/// Φ⁻¹(p) by Acklam's rational approximation (relative error below 1.2e-9), enough for
/// sampling.
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    const LOW: f64 = 0.02425;
    let tail = |q: f64| {
        let q = libm::sqrt(-2.0 * libm::log(q));
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < LOW {
        tail(p)
    } else if p > 1.0 - LOW {
        -tail(1.0 - p)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// The odds natively: every node's limit search, in parallel.
pub fn odds(case: &Case, s: &OddsSettings) -> Result<Odds, super::StudyError> {
    let plan = plan(case, s).map_err(super::StudyError::Invalid)?;
    let found = super::parallel::map(&plan.cases, |c| super::limit::sliding_limit(c, &s.limit));
    let results: Result<Vec<LimitResult>, _> = found.into_iter().collect();
    Ok(combine(&plan, &results?, s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_two_piece_normal_meets_its_three_quantiles() {
        let q = Quantiles {
            p10: 0.15,
            p50: 0.25,
            p90: 0.40,
        };
        assert!((q.at_score(-Z90) - 0.15).abs() < 1e-15);
        assert_eq!(q.at_score(0.0), 0.25);
        assert!((q.at_score(Z90) - 0.40).abs() < 1e-15);
        assert_eq!(q.at_score(-10.0), 0.0);
    }

    #[test]
    fn normal_quantile_matches_tabulated_scores() {
        // Abramowitz & Stegun, Table 26.5.
        assert!((normal_quantile(0.9) - Z90).abs() < 1e-8);
        assert!((normal_quantile(0.975) - 1.959_963_985).abs() < 1e-8);
        assert!((normal_quantile(0.001) + 3.090_232_306).abs() < 1e-7);
        assert_eq!(normal_quantile(0.5), 0.0);
    }

    #[test]
    fn interpolation_passes_its_nodes_and_carries_on_linearly() {
        let v = [3000.0, 2800.0, 2500.0];
        assert!((interpolate3(v, -Z90) - 3000.0).abs() < 1e-9);
        assert!((interpolate3(v, 0.0) - 2800.0).abs() < 1e-9);
        assert!((interpolate3(v, Z90) - 2500.0).abs() < 1e-9);
        // Beyond the nodes: straight, so monotone where the nodes are.
        assert!(interpolate3(v, 3.0) < 2500.0 && interpolate3(v, -3.0) > 3000.0);
        let slope = interpolate3(v, 2.0) - interpolate3(v, 1.9);
        assert!(((interpolate3(v, 3.0) - interpolate3(v, 2.9)) - slope).abs() < 1e-9);
    }

    #[test]
    fn sampled_quantiles_of_a_known_normal() {
        let mut rng = Lcg(7);
        let x: Vec<f64> = (0..40_000)
            .map(|_| 100.0 + 10.0 * normal_quantile(rng.unit()))
            .collect();
        let q = quantiles_of(x);
        assert!((q.p50_m.unwrap() - 100.0).abs() < 3.0 * q.sampling_m[1]);
        assert!((q.p10_m.unwrap() - (100.0 - 10.0 * Z90)).abs() < 3.0 * q.sampling_m[0]);
        assert!((q.p90_m.unwrap() - (100.0 + 10.0 * Z90)).abs() < 3.0 * q.sampling_m[2]);
        assert!(q.sampling_m.iter().all(|&e| e > 0.0 && e < 0.5));
    }
}
