//! Parameter sweeps over any numeric input of a case, one or two parameters at a time.
//!
//! A parameter is a field path into the case JSON (`oscillators[*].amplitude_n`,
//! `friction.mu_static`, `oscillators[0].md_m`, `operation.wob.force_n`, `numerics.ds_m`, …;
//! `[*]` sets every element), the number of oscillators spread evenly over an MD range, or a
//! family of waveforms of equal impulse per cycle (the paper's Fig. 15).

use super::{parallel, summarise, Summary};
use crate::case::{self, Case, FieldError, Oscillator, Waveform};
use crate::dynamics::{RunDigest, Simulation};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::Value;

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
/// A sweep study: a base case (`case` or `preset`, one of them) and one or two parameters
/// (`slidelab sweep`).
pub struct Study {
    /// The study file's format version: 1.
    pub schema_version: u32,
    /// The base case, as a case file holds it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[cfg_attr(target_arch = "wasm32", tsify(type = "Case"))]
    #[schemars(with = "Option<Case>")]
    pub case: Option<Value>,
    /// Or the name of a preset as the base case (`slidelab preset --help` lists them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// One or two parameters; two make a grid (a heat map).
    pub parameters: Vec<Parameter>,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
/// One parameter of a sweep and its values.
pub enum Parameter {
    /// Any numeric field of the case by its path (`friction.mu_static`,
    /// `oscillators[*].amplitude_n`: `[*]` sets every element), in the case's SI units.
    Field {
        /// The field's path in the case file.
        path: String,
        /// The values it takes, SI.
        values: Vec<f64>,
    },
    /// `values` oscillators, copies of the base case's first one, evenly spread from
    /// `from_md_m` to `to_md_m` (one tool sits midway).
    OscillatorCount {
        /// The numbers of tools.
        values: Vec<usize>,
        /// The shallowest tool's MD, m.
        from_md_m: f64,
        /// The deepest tool's MD, m.
        to_md_m: f64,
    },
    /// Each form replaces every oscillator's waveform and frequency, with the amplitude set so
    /// that the pushing impulse per cycle equals the base case's first oscillator's.
    EqualImpulse {
        /// The waveforms and frequencies.
        forms: Vec<Form>,
    },
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, JsonSchema, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
/// A waveform at a frequency, for an `equal_impulse` sweep.
pub struct Form {
    /// The tools' force waveform.
    pub waveform: Waveform,
    /// The tools' frequency, Hz.
    pub frequency_hz: f64,
}

impl Parameter {
    fn len(&self) -> usize {
        match self {
            Parameter::Field { values, .. } => values.len(),
            Parameter::OscillatorCount { values, .. } => values.len(),
            Parameter::EqualImpulse { forms } => forms.len(),
        }
    }

    /// Column name for tables.
    pub fn label(&self) -> String {
        match self {
            Parameter::Field { path, .. } => path.clone(),
            Parameter::OscillatorCount { .. } => "oscillator_count".into(),
            Parameter::EqualImpulse { .. } => "form".into(),
        }
    }

    fn value(&self, k: usize) -> f64 {
        match self {
            Parameter::Field { values, .. } => values[k],
            Parameter::OscillatorCount { values, .. } => values[k] as f64,
            Parameter::EqualImpulse { .. } => k as f64,
        }
    }
}

/// One point of a sweep: its coordinates and the case to run there.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize)]
pub struct StudyCase {
    pub coordinates: Vec<f64>,
    pub label: String,
    pub case: Case,
}

/// The outputs of one point (Figs. 16–21).
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct StudyPoint {
    pub coordinates: Vec<f64>,
    pub label: String,
    pub mean_hook_load_n: f64,
    pub hook_load_swing_n: f64,
    pub string_friction_n: f64,
    pub friction_reduction: f64,
    pub string_avg_friction_coefficient: f64,
    /// The window's extremes (Figs. 17 and 21 as the paper draws them; they grow as the grid
    /// is refined) and the mean cycle's, which converge.
    pub peak_alternating_stress_pa: f64,
    pub hook_load_cycle_swing_n: f64,
    pub peak_cycle_stress_pa: f64,
    /// Whether the run and its twin settled before their maximum duration.
    pub settled: bool,
    pub settled_no_osc: bool,
    /// Standard errors of the mean hook load and the friction reduction (batch means).
    #[serde(default)]
    pub mean_hook_load_se_n: f64,
    #[serde(default)]
    pub friction_reduction_se: f64,
    /// How long the run and its twin lasted (settling runs go on past the case's duration).
    #[serde(default)]
    pub duration_s: f64,
    #[serde(default)]
    pub duration_no_osc_s: f64,
}

impl StudyPoint {
    pub fn new(sc: &StudyCase, summary: &Summary, with: &RunDigest) -> StudyPoint {
        StudyPoint {
            coordinates: sc.coordinates.clone(),
            label: sc.label.clone(),
            mean_hook_load_n: summary.mean_hook_load_n,
            hook_load_swing_n: summary.hook_load_swing_n,
            string_friction_n: summary.string_friction_n,
            friction_reduction: summary.friction_reduction,
            string_avg_friction_coefficient: summary.string_avg_friction_coefficient,
            peak_alternating_stress_pa: with.peak_alternating_stress_pa,
            hook_load_cycle_swing_n: summary.hook_load_cycle_swing_n,
            peak_cycle_stress_pa: summary.peak_cycle_stress_pa,
            settled: summary.settled,
            settled_no_osc: summary.settled_no_osc,
            mean_hook_load_se_n: summary.mean_hook_load_se_n,
            friction_reduction_se: summary.friction_reduction_se,
            duration_s: summary.duration_s,
            duration_no_osc_s: summary.duration_no_osc_s,
        }
    }
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize)]
pub struct StudyResult {
    pub parameters: Vec<String>,
    pub points: Vec<StudyPoint>,
}

const MAX_POINTS: usize = 400;

/// The study schema's `$id`, named like the case schema's (`case::schema_id`).
pub const SCHEMA_ID: &str = "urn:slidelab:study-schema:1";

/// The JSON Schema (draft 2020-12) of a study file, made from the types above; the base case
/// is the case file's schema, inlined under `$defs`. Ranges and the checks between fields are
/// `expand`'s.
pub fn json_schema() -> Value {
    let mut schema = schemars::schema_for!(Study);
    schema.insert("$id".into(), SCHEMA_ID.into());
    schema.insert("title".into(), "SlideLab sweep study".into());
    schema.to_value()
}

/// Decode a study file, with field paths on failure.
pub fn from_json(text: &str) -> Result<Study, Vec<FieldError>> {
    let mut de = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(&mut de).map_err(|e| vec![FieldError::from_serde(e)])
}

/// The base case of a study.
pub fn base_case(study: &Study) -> Result<Case, Vec<FieldError>> {
    match (&study.case, &study.preset) {
        (Some(v), None) => case::from_value(v.clone()).map_err(|errs| {
            errs.into_iter()
                .map(|e| FieldError::new(join("case", &e.field), e.message))
                .collect()
        }),
        (None, Some(name)) => case::preset(name)
            .ok_or_else(|| vec![FieldError::new("preset", format!("no preset named {name}"))]),
        (None, None) => Err(vec![FieldError::new("case", "give a case or a preset")]),
        (Some(_), Some(_)) => Err(vec![FieldError::new(
            "preset",
            "give a case or a preset, not both",
        )]),
    }
}

fn join(prefix: &str, field: &str) -> String {
    if field.is_empty() {
        prefix.to_string()
    } else if field.starts_with('[') {
        format!("{prefix}{field}")
    } else {
        format!("{prefix}.{field}")
    }
}

/// Expand a study into the cases to run, validating each.
pub fn expand(study: &Study) -> Result<Vec<StudyCase>, Vec<FieldError>> {
    let base = base_case(study)?;
    let mut errors = Vec::new();
    if study.parameters.is_empty() || study.parameters.len() > 2 {
        errors.push(FieldError::new("parameters", "give one or two parameters"));
    }
    for (k, p) in study.parameters.iter().enumerate() {
        if p.len() == 0 {
            errors.push(FieldError::new(format!("parameters[{k}]"), "has no values"));
        }
        if let Parameter::OscillatorCount {
            values,
            from_md_m,
            to_md_m,
        } = p
        {
            if base.oscillators.is_empty() {
                errors.push(FieldError::new(
                    format!("parameters[{k}]"),
                    "the base case needs one oscillator to copy",
                ));
            }
            if !from_md_m.is_finite() {
                errors.push(FieldError::new(
                    format!("parameters[{k}].from_md_m"),
                    format!("must be a finite number, got {from_md_m}"),
                ));
            } else if !(to_md_m.is_finite() && from_md_m <= to_md_m) {
                errors.push(FieldError::new(
                    format!("parameters[{k}].to_md_m"),
                    format!("must be a finite number not less than from_md_m ({from_md_m} m), got {to_md_m}"),
                ));
            }
            // Checked before any tools are made: a count is a size.
            for (j, &n) in values.iter().enumerate() {
                if n > case::MAX_OSCILLATORS {
                    errors.push(FieldError::new(
                        format!("parameters[{k}].values[{j}]"),
                        format!(
                            "{n} oscillators is more than the {} a case may have",
                            case::MAX_OSCILLATORS
                        ),
                    ));
                }
            }
        }
        if let Parameter::EqualImpulse { .. } = p {
            if base.oscillators.is_empty() {
                errors.push(FieldError::new(
                    format!("parameters[{k}]"),
                    "the base case needs an oscillator to take the impulse from",
                ));
            }
        }
    }
    let total = study
        .parameters
        .iter()
        .map(Parameter::len)
        .fold(1usize, usize::saturating_mul);
    if total > MAX_POINTS {
        errors.push(FieldError::new(
            "parameters",
            format!("{total} points is more than the {MAX_POINTS} a study may have"),
        ));
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let shape: Vec<usize> = study.parameters.iter().map(Parameter::len).collect();
    let mut out = Vec::with_capacity(total);
    for flat in 0..total {
        let mut idx = Vec::with_capacity(shape.len());
        let mut rest = flat;
        for &n in shape.iter().rev() {
            idx.push(rest % n);
            rest /= n;
        }
        idx.reverse();
        let mut c = base.clone();
        let mut labels = Vec::new();
        let mut coordinates = Vec::new();
        for (k, (p, &i)) in study.parameters.iter().zip(&idx).enumerate() {
            apply(&mut c, p, i)
                .map_err(|m| vec![FieldError::new(format!("parameters[{k}]"), m)])?;
            coordinates.push(p.value(i));
            labels.push(match p {
                Parameter::EqualImpulse { forms } => format!(
                    "{} {} Hz",
                    waveform_name(&forms[i].waveform),
                    forms[i].frequency_hz
                ),
                _ => format!("{} = {}", p.label(), p.value(i)),
            });
        }
        // Every point is judged on a settled run (the case's own rule, or the studies').
        let c = c.settling();
        let problems = crate::validate(&c);
        if !problems.is_empty() {
            return Err(problems
                .into_iter()
                .map(|e| {
                    FieldError::new(
                        format!("points[{flat}].{}", e.field),
                        format!("{} (at {})", e.message, labels.join(", ")),
                    )
                })
                .collect());
        }
        out.push(StudyCase {
            coordinates,
            label: labels.join(", "),
            case: c,
        });
    }
    Ok(out)
}

fn waveform_name(w: &Waveform) -> &'static str {
    match w {
        Waveform::Sine => "sine",
        Waveform::HalfSinePulse { .. } => "half-sine pulses",
        Waveform::Square => "square",
        Waveform::Table { .. } => "table",
    }
}

fn apply(c: &mut Case, p: &Parameter, i: usize) -> Result<(), String> {
    match p {
        Parameter::Field { path, values } => {
            let mut v = serde_json::to_value(&*c).map_err(|e| e.to_string())?;
            let before = v.clone();
            let hits = set_path(&mut v, path, values[i])?;
            if hits == 0 {
                return Err(format!("{path} matches no field of the case"));
            }
            drop_overridden_specs(&before, &mut v);
            *c = case::from_value(v).map_err(|e| format!("{path}: {}", e[0].message))?;
        }
        Parameter::OscillatorCount {
            values,
            from_md_m,
            to_md_m,
        } => {
            let n = values[i];
            let template: Oscillator = c.oscillators[0].clone();
            c.oscillators = (0..n)
                .map(|k| {
                    let md = if n == 1 {
                        0.5 * (from_md_m + to_md_m)
                    } else {
                        from_md_m + (to_md_m - from_md_m) * k as f64 / (n - 1) as f64
                    };
                    Oscillator {
                        name: format!("Oscillator {}", k + 1),
                        md_m: md,
                        ..template.clone()
                    }
                })
                .collect();
        }
        Parameter::EqualImpulse { forms } => {
            let base = &c.oscillators[0];
            let impulse =
                base.amplitude_n / base.frequency_hz * base.waveform.positive_impulse_factor();
            let form = &forms[i];
            let factor = form.waveform.positive_impulse_factor();
            if factor <= 0.0 {
                return Err("a waveform with no pushing part has no impulse to match".into());
            }
            let amplitude = impulse * form.frequency_hz / factor;
            for o in &mut c.oscillators {
                // The form sets force and frequency: a spec would give its own back.
                o.spec = None;
                o.waveform = form.waveform.clone();
                o.frequency_hz = form.frequency_hz;
                o.amplitude_n = amplitude;
            }
        }
    }
    Ok(())
}

/// A swept force or frequency is what the tool runs at. A tool given by its spec whose
/// `amplitude_n` or `frequency_hz` the sweep set becomes a tool given by force and frequency:
/// the swept number, and for the other one what its spec gave at the case's flow rate (decoding
/// would otherwise put the spec's numbers back). Sweeping the spec's own fields or the fluid's
/// flow rate keeps the spec, and the force and frequency follow them.
fn drop_overridden_specs(before: &Value, after: &mut Value) {
    let Some(tools) = after.get_mut("oscillators").and_then(Value::as_array_mut) else {
        return;
    };
    for (k, tool) in tools.iter_mut().enumerate() {
        let was = &before["oscillators"][k];
        let swept = ["amplitude_n", "frequency_hz"]
            .iter()
            .any(|key| tool.get(key) != was.get(key));
        if swept {
            if let Some(obj) = tool.as_object_mut() {
                obj.remove("spec");
            }
        }
    }
}

/// Set every number at `path` (dots, `[k]` indices and `[*]` wildcards) to `x`; returns how
/// many were set. Only existing numeric fields are set.
pub fn set_path(v: &mut Value, path: &str, x: f64) -> Result<usize, String> {
    let mut steps: Vec<Step> = Vec::new();
    for part in path.split('.') {
        let (name, rest) = match part.find('[') {
            Some(k) => (&part[..k], &part[k..]),
            None => (part, ""),
        };
        if !name.is_empty() {
            steps.push(Step::Key(name.to_string()));
        }
        let mut rest = rest;
        while let Some(stripped) = rest.strip_prefix('[') {
            let end = stripped
                .find(']')
                .ok_or_else(|| format!("unclosed [ in {path}"))?;
            let idx = &stripped[..end];
            steps.push(if idx == "*" {
                Step::All
            } else {
                Step::Index(
                    idx.parse()
                        .map_err(|_| format!("bad index [{idx}] in {path}"))?,
                )
            });
            rest = &stripped[end + 1..];
        }
        if !rest.is_empty() {
            return Err(format!("cannot read {path}"));
        }
    }
    let num = serde_json::Number::from_f64(x).ok_or("values must be finite")?;
    Ok(set_steps(v, &steps, &Value::Number(num)))
}

enum Step {
    Key(String),
    Index(usize),
    All,
}

fn set_steps(v: &mut Value, steps: &[Step], x: &Value) -> usize {
    let Some((first, rest)) = steps.split_first() else {
        return if v.is_number() {
            *v = x.clone();
            1
        } else {
            0
        };
    };
    match first {
        Step::Key(k) => v.get_mut(k.as_str()).map_or(0, |c| set_steps(c, rest, x)),
        Step::Index(i) => v.get_mut(*i).map_or(0, |c| set_steps(c, rest, x)),
        Step::All => match v.as_array_mut() {
            Some(a) => a.iter_mut().map(|c| set_steps(c, rest, x)).sum(),
            None => 0,
        },
    }
}

/// The runs a sweep needs, planned once for every caller (the command line runs them on its
/// cores, the page spreads them over workers): each point's case and its zero-amplitude twin,
/// every distinct case once (an amplitude sweep runs its twin once; a point of zero amplitude
/// is its own twin).
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize)]
pub struct SweepPlan {
    /// The parameters' labels, the coordinates' column names.
    pub parameters: Vec<String>,
    pub points: Vec<PlannedPoint>,
    /// The distinct cases to run.
    pub runs: Vec<Case>,
}

/// One point of a sweep: its case and the indices of its run and its twin's in `runs`.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize)]
pub struct PlannedPoint {
    pub coordinates: Vec<f64>,
    pub label: String,
    pub case: Case,
    pub run: usize,
    pub twin_run: usize,
}

/// Plan a study: expand it (every problem named by field) and list its distinct runs.
pub fn plan(study: &Study) -> Result<SweepPlan, Vec<FieldError>> {
    let cases = expand(study)?;
    let mut runs: Vec<Case> = Vec::new();
    let index_of = |c: Case, runs: &mut Vec<Case>| match runs.iter().position(|x| *x == c) {
        Some(k) => k,
        None => {
            runs.push(c);
            runs.len() - 1
        }
    };
    let mut points = Vec::with_capacity(cases.len());
    for sc in cases {
        let run = index_of(sc.case.clone(), &mut runs);
        let twin_run = index_of(sc.case.without_oscillators(), &mut runs);
        points.push(PlannedPoint {
            coordinates: sc.coordinates,
            label: sc.label,
            case: sc.case,
            run,
            twin_run,
        });
    }
    Ok(SweepPlan {
        parameters: study.parameters.iter().map(Parameter::label).collect(),
        points,
        runs,
    })
}

/// Run a study natively, as planned, on every core.
pub fn run(study: &Study) -> Result<StudyResult, super::StudyError> {
    let plan = plan(study).map_err(super::StudyError::Invalid)?;
    let all: Vec<&Case> = plan.runs.iter().collect();
    let digests = parallel::map(&all, |c| {
        Simulation::new(c).digest_only().run().map(|o| o.digest)
    });
    let mut points = Vec::with_capacity(plan.points.len());
    for p in plan.points {
        let with = digests[p.run].clone().map_err(super::StudyError::Run)?;
        let without = digests[p.twin_run]
            .clone()
            .map_err(super::StudyError::Run)?;
        let summary = summarise(&p.case, &with, &without);
        let sc = StudyCase {
            coordinates: p.coordinates,
            label: p.label,
            case: p.case,
        };
        points.push(StudyPoint::new(&sc, &summary, &with));
    }
    Ok(StudyResult {
        parameters: plan.parameters,
        points,
    })
}
