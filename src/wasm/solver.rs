//! The solver's bindings (used in the Web Worker and for the editor): presets, validation,
//! a run in chunks, the summary of a run and its twin, the grid check, the well's profile, and
//! the CSV text of a run pair.

use super::{case_from_js, decode, f64_field, f64_prop, runnable_case_from_js, throw, to_js};
use crate::case;
use crate::dynamics::{ProbeSeries, RunDigest, RunOutput, Simulation, Snapshot};
use crate::study::Summary;
use crate::Error;
use js_sys::{Array, Float64Array, Object, Reflect};
use wasm_bindgen::prelude::*;

/// Survey stations from CSV text as `[{md_m, inclination_deg, azimuth_deg}]`; throws an
/// "invalid" error whose fields name each bad row and column.
#[wasm_bindgen(js_name = parseSurveyCsv, unchecked_return_type = "SurveyStation[]")]
pub fn parse_survey_csv(text: &str) -> Result<JsValue, JsValue> {
    case::parse_survey_csv(text)
        .map(|s| to_js(&s))
        .map_err(throw)
}

/// A preset case by name ("paper", "no_oscillators", "one_tool_near_bit", "long_lateral",
/// "tools_by_spec").
#[wasm_bindgen(js_name = presetCase, unchecked_return_type = "Case")]
pub fn preset_case(name: &str) -> Result<JsValue, JsValue> {
    case::preset(name)
        .map(|c| to_js(&c))
        .ok_or_else(|| throw(Error::field("preset", format!("no preset named {name}"))))
}

/// The presets as `[[id, label], …]`.
#[wasm_bindgen(js_name = presetList, unchecked_return_type = "[string, string][]")]
pub fn preset_list() -> JsValue {
    to_js(&case::preset_names())
}

/// The generic example tools by their spec, for the editor's oscillator table.
#[wasm_bindgen(js_name = exampleTools, unchecked_return_type = "ExampleTool[]")]
pub fn example_tools() -> JsValue {
    to_js(&case::example_tools())
}

/// Every problem of a case as `[{field, message, value?, limit?, unit?}]` (returned, not
/// thrown); empty when the case will run in the page.
#[wasm_bindgen(js_name = validateCase, unchecked_return_type = "FieldError[]")]
pub fn validate_case(#[wasm_bindgen(unchecked_param_type = "Case")] value: JsValue) -> JsValue {
    let errors = match case_from_js(value) {
        Ok(c) => crate::validate_with_limits(&c, &crate::PAGE_LIMITS),
        Err(thrown) => return Reflect::get(&thrown, &"fields".into()).unwrap_or(thrown),
    };
    to_js(&errors)
}

/// The case decoded (older schema versions migrated, defaults filled in) and written back in the
/// current schema, for the editor to show; throws an "invalid" error when the object is not a
/// case at all (missing or unknown fields, wrong types).
#[wasm_bindgen(js_name = normalizeCase, unchecked_return_type = "Case")]
pub fn normalize_case(
    #[wasm_bindgen(unchecked_param_type = "Case")] value: JsValue,
) -> Result<JsValue, JsValue> {
    case_from_js(value).map(|c| to_js(&c))
}

/// The case with every oscillator's amplitude set to zero: the twin each run is compared with.
#[wasm_bindgen(js_name = twinCase, unchecked_return_type = "Case")]
pub fn twin_case(
    #[wasm_bindgen(unchecked_param_type = "Case")] value: JsValue,
) -> Result<JsValue, JsValue> {
    Ok(to_js(&case_from_js(value)?.without_oscillators()))
}

/// A run of one case. Drive it with `advance` until it returns true, then take `result()`.
#[wasm_bindgen]
pub struct Run {
    sim: Option<Simulation>,
    output: Option<RunOutput>,
    /// Set up by `forDigest`: `result` is refused.
    digest_only: bool,
    /// The steps the run took, once it is complete.
    steps_taken: u64,
}

#[wasm_bindgen]
impl Run {
    /// Set up a run; throws an "invalid" error naming every problem if the case will not run.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "Case")] value: JsValue,
    ) -> Result<Run, JsValue> {
        let c = runnable_case_from_js(value)?;
        Ok(Run::of(Simulation::new(&c), false))
    }

    /// A run read only for its digest (a study's): without the space-time map, the
    /// animation's frames, the series and the snapshots, which take a tenth to a third of a
    /// run's time and megabytes of memory. The same digest as `new Run`'s; `result()` is
    /// refused, `digestOnly()` gives it.
    #[wasm_bindgen(js_name = forDigest)]
    pub fn for_digest(
        #[wasm_bindgen(unchecked_param_type = "Case")] value: JsValue,
    ) -> Result<Run, JsValue> {
        let c = runnable_case_from_js(value)?;
        Ok(Run::of(Simulation::new(&c).digest_only(), true))
    }

    fn of(sim: Simulation, digest_only: bool) -> Run {
        Run {
            sim: Some(sim),
            output: None,
            digest_only,
            steps_taken: 0,
        }
    }

    /// Total number of time steps of the run.
    #[wasm_bindgen(js_name = totalSteps)]
    pub fn total_steps(&self) -> f64 {
        self.sim.as_ref().map_or(0.0, |s| s.total_steps() as f64)
    }

    /// Steps done so far; once complete, all the run took (a run that goes on until it
    /// settles takes more than `totalSteps` planned).
    #[wasm_bindgen(js_name = stepsDone)]
    pub fn steps_done(&self) -> f64 {
        self.sim
            .as_ref()
            .map_or(self.steps_taken as f64, |s| s.steps_done() as f64)
    }

    /// Run up to `steps` more steps; true when the run is complete. Throws a "diverged" error if
    /// the solution became non-finite.
    pub fn advance(&mut self, steps: u32) -> Result<bool, JsValue> {
        let Some(sim) = self.sim.as_mut() else {
            return Ok(true);
        };
        if !sim.advance(steps as u64) {
            return Ok(false);
        }
        let sim = self.sim.take().expect("present");
        self.steps_taken = sim.steps_done();
        let out = sim.finish().map_err(throw)?;
        self.output = Some(out);
        Ok(true)
    }

    /// The output of a completed run.
    fn finished(&self) -> Result<&RunOutput, JsValue> {
        self.output
            .as_ref()
            .ok_or_else(|| throw(Error::internal("the run has not finished")))
    }

    /// Only the digest of a completed run, `{digest}`: what a sweep reads of each of its runs,
    /// without copying out the series, snapshots and space-time map (megabytes a run).
    #[wasm_bindgen(js_name = digestOnly, unchecked_return_type = "{ digest: RunDigest }")]
    pub fn digest_only(&self) -> Result<JsValue, JsValue> {
        let out = self.finished()?;
        let o = Object::new();
        Reflect::set(&o, &JsValue::from_str("digest"), &to_js(&out.digest))?;
        Ok(o.into())
    }

    /// The results of a completed run: `{digest, md_m, time_s, hook_load_n, …}` with every
    /// series as a fresh Float64Array (transferable), probes and snapshots as arrays of such
    /// objects. `axial_force_mean_n` is the window mean along the string (for the buckling chart).
    #[wasm_bindgen(unchecked_return_type = "RunResult")]
    pub fn result(&self) -> Result<JsValue, JsValue> {
        if self.digest_only {
            return Err(throw(Error::internal(
                "the run was set up for its digest only (Run.forDigest): take digestOnly()",
            )));
        }
        let out = self.finished()?;
        let o = Object::new();
        let set = |obj: &Object, k: &str, v: &JsValue| {
            Reflect::set(obj, &JsValue::from_str(k), v).map(|_| ())
        };
        let arr = |v: &[f64]| -> JsValue { Float64Array::from(v).into() };
        set(&o, "digest", &to_js(&out.digest))?;
        set(&o, "time_s", &arr(&out.time_s))?;
        set(&o, "hook_load_n", &arr(&out.hook_load_n))?;
        set(&o, "wob_n", &arr(&out.wob_n))?;
        set(&o, "md_m", &arr(&out.md_m))?;
        set(
            &o,
            "mean_friction_n_per_m",
            &arr(&out.mean_friction_n_per_m),
        )?;
        set(&o, "mean_contact_n_per_m", &arr(&out.mean_contact_n_per_m))?;
        set(
            &o,
            "avg_friction_coefficient",
            &arr(&out.avg_friction_coefficient),
        )?;
        set(&o, "axial_force_min_n", &arr(&out.axial_force_min_n))?;
        set(&o, "axial_force_max_n", &arr(&out.axial_force_max_n))?;
        set(&o, "axial_force_mean_n", &arr(&out.axial_force_mean_n))?;
        set(
            &o,
            "axial_force_cycle_amplitude_n",
            &arr(&out.axial_force_cycle_amplitude_n),
        )?;
        set(&o, "static_axial_force_n", &arr(&out.static_axial_force_n))?;
        set(
            &o,
            "static_contact_n_per_m",
            &arr(&out.static_contact_n_per_m),
        )?;
        let probes = Array::new();
        for p in &out.probes {
            let po = Object::new();
            set(&po, "md_m", &JsValue::from_f64(p.md_m))?;
            set(&po, "displacement_m", &arr(&p.displacement_m))?;
            set(&po, "velocity_m_s", &arr(&p.velocity_m_s))?;
            set(&po, "friction_coefficient", &arr(&p.friction_coefficient))?;
            set(&po, "axial_force_n", &arr(&p.axial_force_n))?;
            probes.push(&po);
        }
        set(&o, "probes", &probes)?;
        let snaps = Array::new();
        for s in &out.snapshots {
            let so = Object::new();
            set(&so, "time_s", &JsValue::from_f64(s.time_s))?;
            set(&so, "axial_force_n", &arr(&s.axial_force_n))?;
            set(&so, "contact_force_n_per_m", &arr(&s.contact_force_n_per_m))?;
            set(&so, "displacement_m", &arr(&s.displacement_m))?;
            set(&so, "velocity_m_s", &arr(&s.velocity_m_s))?;
            set(&so, "friction_coefficient", &arr(&s.friction_coefficient))?;
            snaps.push(&so);
        }
        set(&o, "snapshots", &snaps)?;
        let st = &out.space_time;
        let map = Object::new();
        set(&map, "md_m", &arr(&st.md_m))?;
        set(&map, "time_s", &arr(&st.time_s))?;
        set(
            &map,
            "state",
            &js_sys::Int8Array::from(&st.state[..]).into(),
        )?;
        set(&map, "velocity_m_s", &arr(&st.velocity_m_s))?;
        // The animation's fields (dynamics::space_time): the map's force and displacement, and
        // the high-rate window at the end of the run.
        let f32s = |x: &[f32]| -> JsValue { js_sys::Float32Array::from(x).into() };
        set(&map, "axial_force_n", &f32s(&st.axial_force_n))?;
        set(&map, "displacement_m", &f32s(&st.displacement_m))?;
        let w = &st.window;
        let window = Object::new();
        set(&window, "time_s", &arr(&w.time_s))?;
        set(
            &window,
            "state",
            &js_sys::Int8Array::from(&w.state[..]).into(),
        )?;
        set(&window, "velocity_m_s", &f32s(&w.velocity_m_s))?;
        set(&window, "axial_force_n", &f32s(&w.axial_force_n))?;
        set(&window, "displacement_m", &f32s(&w.displacement_m))?;
        set(&map, "window", &window)?;
        set(&o, "space_time", &map)?;
        Ok(o.into())
    }
}

/// The summary of a case from the digests of its run and its zero-amplitude twin.
#[wasm_bindgen(unchecked_return_type = "Summary")]
pub fn summarise(
    #[wasm_bindgen(unchecked_param_type = "Case")] case_value: JsValue,
    #[wasm_bindgen(unchecked_param_type = "RunDigest")] with: JsValue,
    #[wasm_bindgen(unchecked_param_type = "RunDigest")] without: JsValue,
) -> Result<JsValue, JsValue> {
    let c = case_from_js(case_value)?;
    let with: RunDigest = decode(with, "a run digest")?;
    let without: RunDigest = decode(without, "a run digest")?;
    Ok(to_js(&crate::study::summarise(&c, &with, &without)))
}

/// The case on the grid check's refined grid: Δs and Δt halved (`study::grid_check`).
#[wasm_bindgen(js_name = refinedCase, unchecked_return_type = "Case")]
pub fn refined_case(
    #[wasm_bindgen(unchecked_param_type = "Case")] case_value: JsValue,
) -> Result<JsValue, JsValue> {
    let c = case_from_js(case_value)?;
    Ok(to_js(&crate::study::grid_check::refined(&c)))
}

/// Two summaries (from `summarise`) of the same case on its grid and on the refined one, every
/// number side by side with its relative change: `{rows: [{name, value, refined,
/// relative_change, flagged, extreme}], flagged, converged, ds_m, refined_ds_m, dt_s,
/// refined_dt_s}`.
#[wasm_bindgen(js_name = compareGrids, unchecked_return_type = "GridCheck")]
pub fn compare_grids(
    #[wasm_bindgen(unchecked_param_type = "Summary")] summary: JsValue,
    #[wasm_bindgen(unchecked_param_type = "Summary")] refined_summary: JsValue,
) -> Result<JsValue, JsValue> {
    let summary: Summary = decode(summary, "a summary")?;
    let refined: Summary = decode(refined_summary, "a summary")?;
    Ok(to_js(&crate::study::grid_check::compare(
        &summary, &refined,
    )))
}

/// Trajectory for the vertical-section chart: `{md_m, departure_m, tvd_m}` every `step_m`.
#[wasm_bindgen(
    js_name = wellProfile,
    unchecked_return_type = "{ md_m: Float64Array; departure_m: Float64Array; tvd_m: Float64Array }"
)]
pub fn well_profile(
    #[wasm_bindgen(unchecked_param_type = "Case")] case_value: JsValue,
    step_m: f64,
) -> Result<JsValue, JsValue> {
    let c = case_from_js(case_value)?;
    let path = crate::well::WellPath::from_well(&c.well);
    let step = if step_m > 0.0 { step_m } else { 10.0 };
    let n = ((c.well.td_md_m / step).ceil() as usize).clamp(1, 100_000);
    let (mut md, mut dep, mut tvd) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..=n {
        let s = (k as f64 * step).min(c.well.td_md_m);
        let (d, z) = path.vertical_section(s);
        md.push(s);
        dep.push(d);
        tvd.push(z);
    }
    let o = Object::new();
    Reflect::set(&o, &"md_m".into(), &Float64Array::from(&md[..]))?;
    Reflect::set(&o, &"departure_m".into(), &Float64Array::from(&dep[..]))?;
    Reflect::set(&o, &"tvd_m".into(), &Float64Array::from(&tvd[..]))?;
    Ok(o.into())
}

/// A run's result object (as `Run.result()` gives it) back as a run output, for the CSV text.
fn run_output_from_js(result: &JsValue) -> Result<RunOutput, JsValue> {
    let list = |key: &str| -> Result<Vec<JsValue>, JsValue> {
        let v = Reflect::get(result, &JsValue::from_str(key))?;
        Ok(Array::from(&v).to_vec())
    };
    let probes = list("probes")?
        .iter()
        .map(|p| {
            Ok(ProbeSeries {
                md_m: f64_prop(p, "md_m")?,
                displacement_m: f64_field(p, "displacement_m")?,
                velocity_m_s: f64_field(p, "velocity_m_s")?,
                friction_coefficient: f64_field(p, "friction_coefficient")?,
                axial_force_n: f64_field(p, "axial_force_n")?,
            })
        })
        .collect::<Result<_, JsValue>>()?;
    let snapshots = list("snapshots")?
        .iter()
        .map(|s| {
            Ok(Snapshot {
                time_s: f64_prop(s, "time_s")?,
                axial_force_n: f64_field(s, "axial_force_n")?,
                contact_force_n_per_m: f64_field(s, "contact_force_n_per_m")?,
                displacement_m: f64_field(s, "displacement_m")?,
                velocity_m_s: f64_field(s, "velocity_m_s")?,
                friction_coefficient: f64_field(s, "friction_coefficient")?,
            })
        })
        .collect::<Result<_, JsValue>>()?;
    let space_time = {
        let map = Reflect::get(result, &"space_time".into())?;
        if map.is_undefined() {
            Default::default()
        } else {
            crate::dynamics::SpaceTime {
                md_m: f64_field(&map, "md_m")?,
                time_s: f64_field(&map, "time_s")?,
                state: js_sys::Int8Array::new(&Reflect::get(&map, &"state".into())?).to_vec(),
                velocity_m_s: f64_field(&map, "velocity_m_s")?,
                // The CSV files keep the map's state and velocity only.
                ..Default::default()
            }
        }
    };
    Ok(RunOutput {
        digest: RunDigest::default(),
        time_s: f64_field(result, "time_s")?,
        hook_load_n: f64_field(result, "hook_load_n")?,
        wob_n: f64_field(result, "wob_n")?,
        probes,
        snapshots,
        md_m: f64_field(result, "md_m")?,
        mean_friction_n_per_m: f64_field(result, "mean_friction_n_per_m")?,
        mean_contact_n_per_m: f64_field(result, "mean_contact_n_per_m")?,
        avg_friction_coefficient: f64_field(result, "avg_friction_coefficient")?,
        axial_force_mean_n: f64_field(result, "axial_force_mean_n")?,
        axial_force_min_n: f64_field(result, "axial_force_min_n")?,
        axial_force_max_n: f64_field(result, "axial_force_max_n")?,
        axial_force_cycle_amplitude_n: f64_field(result, "axial_force_cycle_amplitude_n")?,
        static_axial_force_n: f64_field(result, "static_axial_force_n")?,
        static_contact_n_per_m: f64_field(result, "static_contact_n_per_m")?,
        space_time,
    })
}

/// The time series of a run and its twin as CSV text, in the command line's layout
/// (`export::time_series_csv`).
#[wasm_bindgen(js_name = timeSeriesCsv)]
pub fn time_series_csv(
    #[wasm_bindgen(unchecked_param_type = "RunResult")] with: JsValue,
    #[wasm_bindgen(unchecked_param_type = "RunResult")] without: JsValue,
) -> Result<String, JsValue> {
    let (a, b) = (run_output_from_js(&with)?, run_output_from_js(&without)?);
    Ok(crate::export::time_series_csv(&a, &b))
}

/// The space-time maps of a run and its twin as CSV text (`export::space_time_csv`): `what`
/// is "state" (0 stuck, 1 sliding down, −1 sliding up) or "velocity" (m/s).
#[wasm_bindgen(js_name = spaceTimeCsv)]
pub fn space_time_csv(
    #[wasm_bindgen(unchecked_param_type = "RunResult")] with: JsValue,
    #[wasm_bindgen(unchecked_param_type = "RunResult")] without: JsValue,
    #[wasm_bindgen(unchecked_param_type = "\"state\" | \"velocity\"")] what: &str,
) -> Result<String, JsValue> {
    let field = match what {
        "state" => crate::export::SpaceTimeField::State,
        "velocity" => crate::export::SpaceTimeField::Velocity,
        _ => {
            return Err(throw(Error::internal(format!(
                "spaceTimeCsv: \"{what}\" is neither \"state\" nor \"velocity\""
            ))))
        }
    };
    let (a, b) = (run_output_from_js(&with)?, run_output_from_js(&without)?);
    Ok(crate::export::space_time_csv(&a, &b, field))
}

/// The results along the string of a run and its twin as CSV text
/// (`export::along_string_csv`).
#[wasm_bindgen(js_name = alongStringCsv)]
pub fn along_string_csv(
    #[wasm_bindgen(unchecked_param_type = "RunResult")] with: JsValue,
    #[wasm_bindgen(unchecked_param_type = "RunResult")] without: JsValue,
) -> Result<String, JsValue> {
    let (a, b) = (run_output_from_js(&with)?, run_output_from_js(&without)?);
    Ok(crate::export::along_string_csv(&a, &b))
}
