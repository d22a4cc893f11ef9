//! Oscillator design: the number and spacing of tools that give the most friction reduction
//! within a pump-pressure budget and a fatigue limit (the paper's Conclusion 3).
//!
//! Tools are placed from the bit up: the lowest `lowest_tool_above_bit_m` above the bit, the
//! others every `spacing` above it. Fatigue uses the alternating and mean axial stress of
//! each node over the analysis window, σ_a = (max − min)/2/A and σ_m = (max + min)/2/A, times
//! a stress concentration factor, in the Goodman relation σ_a/S_e + max(σ_m, 0)/S_u ≤ 1.

use super::{parallel, sweep};
use crate::case::{Case, FieldError, Oscillator};
use crate::dynamics::{RunDigest, Simulation};
use crate::validate;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
/// An oscillator design search: a base case (`case` or `preset`), the pressure budget and the
/// fatigue limits, and the counts and spacings to try (`slidelab optimize`).
pub struct Design {
    /// The design file's format version: 1.
    pub schema_version: u32,
    /// The base case, as a case file holds it; its first tool is the one every design copies.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[cfg_attr(target_arch = "wasm32", tsify(type = "Case"))]
    #[schemars(with = "Option<Case>")]
    pub case: Option<serde_json::Value>,
    /// Or the name of a preset as the base case.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// Pressure the pumps can spare for the tools (Pa).
    pub pressure_budget_pa: f64,
    /// Pressure drop of one tool (Pa); 2–4 MPa for the tools in the paper. Left out when the
    /// case's first tool (the one every design copies) is given by its spec: its ΔP is then
    /// the pressure drop of each tool.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_drop_per_tool_pa: Option<f64>,
    /// Fatigue endurance limit of the pipe body (Pa).
    pub endurance_limit_pa: f64,
    /// Ultimate tensile strength for the Goodman correction (Pa).
    pub ultimate_strength_pa: f64,
    /// Stress concentration factor on the alternating and mean stress.
    #[serde(default = "one")]
    pub stress_concentration_factor: f64,
    /// Tool counts to try (default 1 to 8).
    #[serde(default = "default_counts")]
    pub counts: Vec<usize>,
    /// Spacings to try (m).
    #[serde(default = "default_spacings")]
    pub spacings_m: Vec<f64>,
    /// Height of the lowest tool above the bit (m).
    #[serde(default = "default_lowest")]
    pub lowest_tool_above_bit_m: f64,
}

/// The design schema's `$id`, named like the case schema's (`case::schema_id`).
pub const SCHEMA_ID: &str = "urn:slidelab:design-schema:1";

/// The JSON Schema (draft 2020-12) of a design file, made from the type above; the base case
/// is the case file's schema, inlined under `$defs`.
pub fn json_schema() -> serde_json::Value {
    let mut schema = schemars::schema_for!(Design);
    schema.insert("$id".into(), SCHEMA_ID.into());
    schema.insert("title".into(), "SlideLab oscillator design".into());
    schema.to_value()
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

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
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
    /// The design's run settled before its maximum duration (its figures are steady ones).
    pub settled: bool,
}

impl Candidate {
    pub fn feasible(&self) -> bool {
        self.within_pressure && self.within_fatigue
    }
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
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

/// The deepest MD any length of a design may reach (validation's limit on TD).
const MAX_LENGTH_M: f64 = 20_000.0;

/// An error unless 0 < x ≤ hi.
fn positive(field: &str, x: f64, hi: f64, unit: &str) -> Option<FieldError> {
    (!(x.is_finite() && x > 0.0 && x <= hi)).then(|| {
        FieldError::new(
            field,
            format!("must be a finite number greater than 0 and at most {hi} {unit}, got {x}"),
        )
    })
}

/// An error unless lo ≤ x ≤ hi.
fn within(field: &str, x: f64, lo: f64, hi: f64, unit: &str) -> Option<FieldError> {
    (!(x.is_finite() && x >= lo && x <= hi)).then(|| {
        FieldError::new(
            field,
            format!("must be between {lo} and {hi} {unit}, got {x}"),
        )
    })
}

/// The pressure drop of one tool: its spec's ΔP when it is given by its spec, else the design
/// file's figure (checked by `check_inputs` to be there for such a tool).
pub fn tool_pressure_drop_pa(d: &Design, tool: &Oscillator) -> f64 {
    match &tool.spec {
        Some(spec) => spec.pressure_pulse_pa,
        None => d.pressure_drop_per_tool_pa.unwrap_or(f64::NAN),
    }
}

fn check_inputs(d: &Design, template: Option<&Oscillator>) -> Vec<FieldError> {
    let mut e = Vec::new();
    // The bounds keep the pressures and the Goodman utilisation finite and physical.
    e.extend(positive(
        "pressure_budget_pa",
        d.pressure_budget_pa,
        1e9,
        "Pa",
    ));
    let field = "pressure_drop_per_tool_pa";
    match (template.and_then(|t| t.spec.as_ref()), d.pressure_drop_per_tool_pa) {
        (Some(spec), Some(_)) => e.push(FieldError::new(
            field,
            format!(
                "the case's tools are given by their spec, whose ΔP ({} Pa) is each tool's pressure drop: leave this out",
                spec.pressure_pulse_pa
            ),
        )),
        (Some(spec), None) => e.extend(positive(
            "case.oscillators[0].spec.pressure_pulse_pa",
            spec.pressure_pulse_pa,
            1e9,
            "Pa",
        )),
        (None, Some(x)) => e.extend(positive(field, x, 1e9, "Pa")),
        (None, None) => e.push(FieldError::new(
            field,
            "needed: the case's tools are given by force, not by a spec with a ΔP",
        )),
    }
    e.extend(within(
        "endurance_limit_pa",
        d.endurance_limit_pa,
        1e6,
        1e10,
        "Pa",
    ));
    e.extend(within(
        "ultimate_strength_pa",
        d.ultimate_strength_pa,
        1e6,
        1e10,
        "Pa",
    ));
    e.extend(within(
        "stress_concentration_factor",
        d.stress_concentration_factor,
        1.0,
        20.0,
        "",
    ));
    e.extend(positive(
        "lowest_tool_above_bit_m",
        d.lowest_tool_above_bit_m,
        MAX_LENGTH_M,
        "m",
    ));
    for (k, s) in d.spacings_m.iter().enumerate() {
        e.extend(positive(&format!("spacings_m[{k}]"), *s, MAX_LENGTH_M, "m"));
    }
    if d.counts.is_empty() || d.counts.contains(&0) || d.counts.iter().any(|&n| n > 30) {
        e.push(FieldError::new("counts", "give tool counts from 1 to 30"));
    }
    if d.spacings_m.is_empty() {
        e.push(FieldError::new("spacings_m", "give at least one spacing"));
    }
    if d.counts.len().saturating_mul(d.spacings_m.len()) > 200 {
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

/// What the fatigue check needs of a run, node by node: the window-mean axial force and the
/// amplitude of the mean cycle at the tools' frequency. Both converge with the grid (halving
/// Δs and Δt moves the paper case's figures by well under 2 %); the window's extremes do not,
/// for they catch ever sharper wave fronts and stick-slip shocks as the grid is refined.
#[derive(Clone, Copy, Debug)]
pub struct Envelope<'a> {
    pub md_m: &'a [f64],
    pub axial_force_mean_n: &'a [f64],
    pub axial_force_cycle_amplitude_n: &'a [f64],
    pub steel_area_m2: &'a [f64],
}

/// Goodman utilisation of the worst node, and its MD: σ_a/S_e + max(σ_m, 0)/S_u with the
/// stress concentration factor on both.
pub fn fatigue_utilisation(env: Envelope, d: &Design) -> (f64, f64) {
    let mut worst = (0.0, 0.0);
    let n = env
        .md_m
        .len()
        .min(env.axial_force_mean_n.len())
        .min(env.axial_force_cycle_amplitude_n.len())
        .min(env.steel_area_m2.len());
    for i in 0..n {
        let (mean, amplitude) = (
            env.axial_force_mean_n[i],
            env.axial_force_cycle_amplitude_n[i],
        );
        if !(mean.is_finite() && amplitude.is_finite()) {
            continue;
        }
        let k = d.stress_concentration_factor / env.steel_area_m2[i];
        let sa = amplitude * k;
        let sm = mean * k;
        let u = sa / d.endurance_limit_pa + sm.max(0.0) / d.ultimate_strength_pa;
        if u > worst.0 {
            worst = (u, env.md_m[i]);
        }
    }
    worst
}

/// One design to run: its tool count, spacing and the case with the tools placed.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize)]
pub struct DesignCase {
    pub count: usize,
    pub spacing_m: f64,
    pub case: Case,
}

/// Check a design file and list the designs to run (those whose tools fit in the string).
/// The twin without oscillators is `base.without_oscillators()` of the returned base case.
pub fn expand(d: &Design) -> Result<(Case, Vec<DesignCase>), Vec<FieldError>> {
    let study_like = sweep::Study {
        schema_version: d.schema_version,
        case: d.case.clone(),
        preset: d.preset.clone(),
        parameters: vec![],
    };
    let base = sweep::base_case(&study_like)?;
    let mut errors = check_inputs(d, base.oscillators.first());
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
        return Err(errors);
    }
    // Every design is judged on a settled run (the case's own rule, or the studies').
    let base = base.settling();
    let mut designs = Vec::new();
    for &count in &d.counts {
        for &spacing_m in &d.spacings_m {
            if let Some(case) = placed(&base, d, count, spacing_m) {
                designs.push(DesignCase {
                    count,
                    spacing_m,
                    case,
                });
            }
        }
    }
    Ok((base, designs))
}

/// Judge one design from its run and the twin's string friction.
pub fn evaluate(
    d: &Design,
    dc: &DesignCase,
    digest: &RunDigest,
    envelope: Envelope,
    twin_string_friction_n: f64,
) -> Candidate {
    let reduction = super::friction_reduction(digest.string_friction_n, twin_string_friction_n);
    let (u, u_md) = fatigue_utilisation(envelope, d);
    // Each tool's own pressure drop: the same ΔP that gives a spec-form tool its force.
    let pressure: f64 = dc
        .case
        .oscillators
        .iter()
        .map(|o| tool_pressure_drop_pa(d, o))
        .sum();
    Candidate {
        count: dc.count,
        spacing_m: dc.spacing_m,
        tool_md_m: dc.case.oscillators.iter().map(|o| o.md_m).collect(),
        friction_reduction: reduction,
        mean_hook_load_n: digest.mean_hook_load_n,
        pressure_pa: pressure,
        fatigue_utilisation: u,
        fatigue_md_m: u_md,
        within_pressure: pressure <= d.pressure_budget_pa * (1.0 + 1e-12),
        within_fatigue: u <= 1.0,
        settled: digest.settled,
    }
}

/// The best feasible design and, for each count, its best spacing (the trade-off curve).
pub fn select(d: &Design, candidates: Vec<Candidate>) -> DesignResult {
    let mut best: Option<Candidate> = None;
    for c in candidates.iter().filter(|c| c.feasible()) {
        if best
            .as_ref()
            .is_none_or(|b| c.friction_reduction > b.friction_reduction)
        {
            best = Some(c.clone());
        }
    }
    let mut curve: Vec<Candidate> = Vec::new();
    for &n in &d.counts {
        // Prefer spacings within the fatigue limit, then the larger reduction.
        let pick = candidates
            .iter()
            .filter(|c| c.count == n)
            .fold(None::<&Candidate>, |acc, c| match acc {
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
    DesignResult {
        best,
        curve,
        candidates,
    }
}

/// The runs a design search needs, planned once for every caller: the base case's twin
/// without oscillators (the reference every design is judged against) and each design.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize)]
pub struct DesignPlan {
    pub base: Case,
    /// The cases to run; `runs[twin_run]` is the twin, `runs[designs[k].run]` design k.
    pub runs: Vec<Case>,
    pub twin_run: usize,
    pub designs: Vec<PlannedDesign>,
}

/// One design to run: `{count, spacing_m, case, run}`, `run` its index in `DesignPlan::runs`.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize)]
pub struct PlannedDesign {
    #[serde(flatten)]
    pub design: DesignCase,
    pub run: usize,
}

/// Plan a design search: check the design file (every problem named by field) and list the runs.
pub fn plan(d: &Design) -> Result<DesignPlan, Vec<FieldError>> {
    let (base, designs) = expand(d)?;
    let mut runs = vec![base.without_oscillators()];
    let designs = designs
        .into_iter()
        .map(|dc| {
            runs.push(dc.case.clone());
            PlannedDesign {
                design: dc,
                run: runs.len() - 1,
            }
        })
        .collect();
    Ok(DesignPlan {
        base,
        runs,
        twin_run: 0,
        designs,
    })
}

/// Run every design as planned (on every core) and select.
pub fn optimise(d: &Design) -> Result<DesignResult, super::StudyError> {
    let plan = plan(d).map_err(super::StudyError::Invalid)?;
    let cases: Vec<&Case> = plan.runs.iter().collect();
    let outputs = parallel::map(&cases, |c| {
        let sim = Simulation::new(c);
        let area = sim.model().steel_area_m2.clone();
        sim.run().map(|o| (o, area))
    });
    let outputs: Vec<_> = outputs
        .into_iter()
        .collect::<Result<_, _>>()
        .map_err(super::StudyError::Run)?;
    let twin_out = &outputs[plan.twin_run].0;
    let candidates = plan
        .designs
        .iter()
        .map(|pd| {
            let (out, area) = &outputs[pd.run];
            let env = Envelope {
                md_m: &out.md_m,
                axial_force_mean_n: &out.axial_force_mean_n,
                axial_force_cycle_amplitude_n: &out.axial_force_cycle_amplitude_n,
                steel_area_m2: area,
            };
            evaluate(
                d,
                &pd.design,
                &out.digest,
                env,
                twin_out.digest.string_friction_n,
            )
        })
        .collect();
    Ok(select(d, candidates))
}
