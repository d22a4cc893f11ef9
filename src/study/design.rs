//! Oscillator design: the number and spacing of tools that give the most friction reduction
//! within a pump-pressure budget and a fatigue limit (the paper's Conclusion 3).
//!
//! Tools are placed from the bit up: the lowest `lowest_tool_above_bit_m` above the bit, the
//! others every `spacing` above it. Fatigue uses the alternating and mean axial stress of
//! each node over the analysis window, σ_a = (max − min)/2/A and σ_m = (max + min)/2/A, times
//! a stress concentration factor, in the Goodman relation σ_a/S_e + max(σ_m, 0)/S_u ≤ 1.

use super::{parallel, sweep};
use crate::case::{validate, Case, FieldError, Oscillator};
use crate::dynamics::{RunOutput, Simulation};
use serde::{Deserialize, Serialize};

#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Design {
    pub schema_version: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case: Option<serde_json::Value>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// Pressure the pumps can spare for the tools (Pa).
    pub pressure_budget_pa: f64,
    /// Pressure drop of one tool (Pa); 2–4 MPa for the tools in the paper.
    pub pressure_drop_per_tool_pa: f64,
    /// Fatigue endurance limit of the pipe body (Pa).
    pub endurance_limit_pa: f64,
    /// Ultimate tensile strength for the Goodman correction (Pa).
    pub ultimate_strength_pa: f64,
    #[serde(default = "one")]
    pub stress_concentration_factor: f64,
    /// Tool counts to try (default 1 to 8).
    #[serde(default = "default_counts")]
    pub counts: Vec<usize>,
    /// Spacings to try (m).
    #[serde(default = "default_spacings")]
    pub spacings_m: Vec<f64>,
    #[serde(default = "default_lowest")]
    pub lowest_tool_above_bit_m: f64,
}

fn one() -> f64 {
    1.0
}
fn default_counts() -> Vec<usize> {
    (1..=8).collect()
}
fn default_spacings() -> Vec<f64> {
    vec![300.0, 450.0, 600.0, 750.0]
}
fn default_lowest() -> f64 {
    300.0
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Candidate {
    pub count: usize,
    pub spacing_m: f64,
    pub tool_md_m: Vec<f64>,
    pub friction_reduction: f64,
    pub mean_hook_load_n: f64,
    pub pressure_pa: f64,
    pub fatigue_utilisation: f64,
    pub fatigue_md_m: f64,
    pub within_pressure: bool,
    pub within_fatigue: bool,
}

impl Candidate {
    pub fn feasible(&self) -> bool {
        self.within_pressure && self.within_fatigue
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct DesignResult {
    /// The best feasible design, if any is.
    pub best: Option<Candidate>,
    /// For each count, its best spacing: the trade-off curve.
    pub curve: Vec<Candidate>,
    pub candidates: Vec<Candidate>,
}

pub fn from_json(text: &str) -> Result<Design, Vec<FieldError>> {
    let mut de = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(&mut de).map_err(|e| vec![FieldError::from_serde(e)])
}

fn check_inputs(d: &Design) -> Vec<FieldError> {
    let mut e = Vec::new();
    let mut positive = |field: &str, x: f64| {
        if !(x.is_finite() && x > 0.0) {
            e.push(FieldError::new(
                field,
                format!("must be a finite number greater than 0, got {x}"),
            ));
        }
    };
    positive("pressure_budget_pa", d.pressure_budget_pa);
    positive("pressure_drop_per_tool_pa", d.pressure_drop_per_tool_pa);
    positive("endurance_limit_pa", d.endurance_limit_pa);
    positive("ultimate_strength_pa", d.ultimate_strength_pa);
    positive("stress_concentration_factor", d.stress_concentration_factor);
    positive("lowest_tool_above_bit_m", d.lowest_tool_above_bit_m);
    for (k, s) in d.spacings_m.iter().enumerate() {
        positive(&format!("spacings_m[{k}]"), *s);
    }
    if d.counts.is_empty() || d.counts.contains(&0) || d.counts.iter().any(|&n| n > 30) {
        e.push(FieldError::new("counts", "give tool counts from 1 to 30"));
    }
    if d.spacings_m.is_empty() {
        e.push(FieldError::new("spacings_m", "give at least one spacing"));
    }
    if d.counts.len() * d.spacings_m.len() > 200 {
        e.push(FieldError::new(
            "spacings_m",
            "at most 200 designs (counts × spacings)",
        ));
    }
    e
}

/// Tools placed from the bit up, or None if they do not fit in the string.
fn placed(base: &Case, d: &Design, count: usize, spacing: f64) -> Option<Case> {
    let template = base.oscillators.first()?.clone();
    let td = base.well.td_md_m;
    let mds: Vec<f64> = (0..count)
        .map(|k| td - d.lowest_tool_above_bit_m - spacing * k as f64)
        .collect();
    if mds.iter().any(|&md| md <= 0.0) {
        return None;
    }
    let mut c = base.clone();
    c.oscillators = mds
        .iter()
        .rev()
        .enumerate()
        .map(|(k, &md_m)| Oscillator {
            name: format!("Oscillator {}", k + 1),
            md_m,
            ..template.clone()
        })
        .collect();
    Some(c)
}

/// Goodman utilisation of the worst node, and its MD.
pub fn fatigue_utilisation(out: &RunOutput, steel_area_m2: &[f64], d: &Design) -> (f64, f64) {
    let mut worst = (0.0, 0.0);
    for i in 0..out.md_m.len() {
        let (lo, hi) = (out.axial_force_min_n[i], out.axial_force_max_n[i]);
        if !(lo.is_finite() && hi.is_finite()) {
            continue;
        }
        let k = d.stress_concentration_factor / steel_area_m2[i];
        let sa = 0.5 * (hi - lo) * k;
        let sm = 0.5 * (hi + lo) * k;
        let u = sa / d.endurance_limit_pa + sm.max(0.0) / d.ultimate_strength_pa;
        if u > worst.0 {
            worst = (u, out.md_m[i]);
        }
    }
    worst
}

pub fn optimise(d: &Design) -> Result<DesignResult, super::StudyError> {
    let study_like = sweep::Study {
        schema_version: d.schema_version,
        case: d.case.clone(),
        preset: d.preset.clone(),
        parameters: vec![],
    };
    let base = sweep::base_case(&study_like).map_err(super::StudyError::Invalid)?;
    let mut errors = check_inputs(d);
    if base.oscillators.is_empty() {
        errors.push(FieldError::new(
            "case.oscillators",
            "the case needs one oscillator to copy",
        ));
    }
    errors.extend(
        validate(&base)
            .into_iter()
            .map(|e| FieldError::new(format!("case.{}", e.field), e.message)),
    );
    if !errors.is_empty() {
        return Err(super::StudyError::Invalid(errors));
    }
    let mut designs: Vec<(usize, f64, Case)> = Vec::new();
    for &n in &d.counts {
        for &s in &d.spacings_m {
            if let Some(c) = placed(&base, d, n, s) {
                designs.push((n, s, c));
            }
        }
    }
    let twin = base.without_oscillators();
    let mut cases: Vec<&Case> = designs.iter().map(|(_, _, c)| c).collect();
    cases.push(&twin);
    let outputs = parallel::map(&cases, |c| {
        let sim = Simulation::new(c);
        let area = sim.model().steel_area_m2.clone();
        sim.run().map(|o| (o, area))
    });
    let mut outputs: Vec<_> = outputs
        .into_iter()
        .collect::<Result<_, _>>()
        .map_err(super::StudyError::Run)?;
    let (twin_out, _) = outputs.pop().expect("twin ran");
    let mut candidates = Vec::with_capacity(designs.len());
    for ((n, s, c), (out, area)) in designs.iter().zip(&outputs) {
        let reduction = 1.0 - out.digest.string_friction_n / twin_out.digest.string_friction_n;
        let (u, u_md) = fatigue_utilisation(out, area, d);
        let pressure = *n as f64 * d.pressure_drop_per_tool_pa;
        candidates.push(Candidate {
            count: *n,
            spacing_m: *s,
            tool_md_m: c.oscillators.iter().map(|o| o.md_m).collect(),
            friction_reduction: reduction,
            mean_hook_load_n: out.digest.mean_hook_load_n,
            pressure_pa: pressure,
            fatigue_utilisation: u,
            fatigue_md_m: u_md,
            within_pressure: pressure <= d.pressure_budget_pa * (1.0 + 1e-12),
            within_fatigue: u <= 1.0,
        });
    }
    let better = |a: &Candidate, b: &Candidate| a.friction_reduction > b.friction_reduction;
    let mut best: Option<Candidate> = None;
    for c in candidates.iter().filter(|c| c.feasible()) {
        if best.as_ref().is_none_or(|b| better(c, b)) {
            best = Some(c.clone());
        }
    }
    let mut curve: Vec<Candidate> = Vec::new();
    for &n in &d.counts {
        let pick = candidates
            .iter()
            .filter(|c| c.count == n)
            .fold(None::<&Candidate>, |acc, c| match acc {
                // Prefer feasible spacings, then the larger reduction.
                Some(a)
                    if (a.within_fatigue, a.friction_reduction)
                        >= (c.within_fatigue, c.friction_reduction) =>
                {
                    Some(a)
                }
                _ => Some(c),
            });
        if let Some(p) = pick {
            curve.push(p.clone());
        }
    }
    Ok(DesignResult {
        best,
        curve,
        candidates,
    })
}
