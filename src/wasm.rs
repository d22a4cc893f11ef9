//! The browser binding: the only file that knows about JavaScript.
//!
//! Solver side (used in the Web Worker): `presetCase`, `validateCase`, `Run` with
//! `advance(steps)` for progress and cancel between chunks, `summarise`.
//! Drawing side (used on the main thread, since plotters measures text through `window()`):
//! `LineChartJs` and the `ChartView` it returns for hover read-outs.

use crate::case::{self, Case, FieldError};
use crate::dynamics::{RunDigest, RunOutput, Simulation};
use crate::plot::{self, LineChart, Marker};
use js_sys::{Array, Float64Array, Object, Reflect};
use plotters::prelude::IntoDrawingArea;
use plotters_canvas::CanvasBackend;
use wasm_bindgen::prelude::*;

/// Report panics to the console and as an error value, so a page never goes silent.
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        web_sys::console::error_1(&JsValue::from_str(&format!("SlideLab panicked: {info}")));
    }));
}

fn to_js<T: serde::Serialize>(value: &T) -> JsValue {
    let ser = serde_wasm_bindgen::Serializer::json_compatible();
    value.serialize(&ser).unwrap_or(JsValue::NULL)
}

fn errors_to_js(errors: &[FieldError]) -> JsValue {
    to_js(&errors)
}

/// Decode a case object coming from JavaScript (older schema versions are migrated).
fn case_from_js(value: JsValue) -> Result<Case, Vec<FieldError>> {
    let json: serde_json::Value = serde_wasm_bindgen::from_value(value)
        .map_err(|e| vec![FieldError::new("", format!("not a case object: {e}"))])?;
    case::from_value(json)
}

/// Exists only to test the page's failure path: panics, so the wasm instance traps with a real
/// `RuntimeError: unreachable` (the worker calls it when a test asks for `?fault=panic`).
/// Nothing reachable from a valid case calls it.
#[wasm_bindgen(js_name = debugPanic)]
pub fn debug_panic() {
    panic!("debugPanic: a deliberate panic to test the failure path");
}

/// Survey stations from CSV text as `[{md_m, inclination_deg, azimuth_deg}]`; throws the list
/// of `{field, message}` problems (each names the row and column).
#[wasm_bindgen(js_name = parseSurveyCsv)]
pub fn parse_survey_csv(text: &str) -> Result<JsValue, JsValue> {
    case::parse_survey_csv(text)
        .map(|s| to_js(&s))
        .map_err(|e| errors_to_js(&e))
}

/// A preset case by name ("paper", "no_oscillators", "one_tool_near_bit", "long_lateral").
#[wasm_bindgen(js_name = presetCase)]
pub fn preset_case(name: &str) -> Result<JsValue, JsValue> {
    case::preset(name)
        .map(|c| to_js(&c))
        .ok_or_else(|| JsValue::from_str(&format!("no preset named {name}")))
}

/// The presets as `[[id, label], …]`.
#[wasm_bindgen(js_name = presetList)]
pub fn preset_list() -> JsValue {
    to_js(&case::preset_names())
}

/// Every problem of a case as `[{field, message}]`; empty when the case will run.
#[wasm_bindgen(js_name = validateCase)]
pub fn validate_case(value: JsValue) -> JsValue {
    match case_from_js(value) {
        Ok(c) => errors_to_js(&case::validate_with_limits(&c, &case::PAGE_LIMITS)),
        Err(errors) => errors_to_js(&errors),
    }
}

/// The case decoded (older schema versions migrated, defaults filled in) and written back in the
/// current schema, for the editor to show; throws the `[{field, message}]` list when the object
/// is not a case at all (missing or unknown fields, wrong types).
#[wasm_bindgen(js_name = normalizeCase)]
pub fn normalize_case(value: JsValue) -> Result<JsValue, JsValue> {
    case_from_js(value)
        .map(|c| to_js(&c))
        .map_err(|e| errors_to_js(&e))
}

/// A run of one case. Drive it with `advance` until it returns true, then take `result()`.
#[wasm_bindgen]
pub struct Run {
    sim: Option<Simulation>,
    output: Option<RunOutput>,
}

#[wasm_bindgen]
impl Run {
    /// Set up a run; throws the list of `{field, message}` problems if the case is invalid.
    #[wasm_bindgen(constructor)]
    pub fn new(value: JsValue) -> Result<Run, JsValue> {
        let c = case_from_js(value).map_err(|e| errors_to_js(&e))?;
        let errors = case::validate_with_limits(&c, &case::PAGE_LIMITS);
        if !errors.is_empty() {
            return Err(errors_to_js(&errors));
        }
        Ok(Run {
            sim: Some(Simulation::new(&c)),
            output: None,
        })
    }

    /// Total number of time steps of the run.
    #[wasm_bindgen(js_name = totalSteps)]
    pub fn total_steps(&self) -> f64 {
        self.sim.as_ref().map_or(0.0, |s| s.total_steps() as f64)
    }

    /// Steps done so far.
    #[wasm_bindgen(js_name = stepsDone)]
    pub fn steps_done(&self) -> f64 {
        self.sim.as_ref().map_or(0.0, |s| s.steps_done() as f64)
    }

    /// Run up to `steps` more steps; true when the run is complete. Throws if it diverged.
    pub fn advance(&mut self, steps: u32) -> Result<bool, JsValue> {
        let Some(sim) = self.sim.as_mut() else {
            return Ok(true);
        };
        if !sim.advance(steps as u64) {
            return Ok(false);
        }
        let sim = self.sim.take().expect("present");
        let out = sim
            .finish()
            .map_err(|e| JsValue::from_str(&e.to_string()))?;
        self.output = Some(out);
        Ok(true)
    }

    /// The results of a completed run: `{digest, md_m, time_s, hook_load_n, …}` with every
    /// series as a fresh Float64Array (transferable), probes and snapshots as arrays of such
    /// objects. `axial_force_mean_n` is the window mean along the string (for the buckling chart).
    pub fn result(&self) -> Result<JsValue, JsValue> {
        let out = self
            .output
            .as_ref()
            .ok_or_else(|| JsValue::from_str("the run has not finished"))?;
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
        Ok(o.into())
    }
}

/// The summary of a case from the digests of its run and its zero-amplitude twin.
#[wasm_bindgen]
pub fn summarise(case_value: JsValue, with: JsValue, without: JsValue) -> Result<JsValue, JsValue> {
    let c = case_from_js(case_value).map_err(|e| errors_to_js(&e))?;
    let with: RunDigest = serde_wasm_bindgen::from_value(with)?;
    let without: RunDigest = serde_wasm_bindgen::from_value(without)?;
    Ok(to_js(&crate::study::summarise(&c, &with, &without)))
}

/// The case on the grid check's refined grid: Δs and Δt halved (`study::grid_check`).
#[wasm_bindgen(js_name = refinedCase)]
pub fn refined_case(case_value: JsValue) -> Result<JsValue, JsValue> {
    let c = case_from_js(case_value).map_err(|e| errors_to_js(&e))?;
    Ok(to_js(&crate::study::grid_check::refined(&c)))
}

/// Two summaries (from `summarise`) of the same case on its grid and on the refined one, every
/// number side by side with its relative change: `{rows: [{name, value, refined,
/// relative_change, flagged, extreme}], flagged, converged, ds_m, refined_ds_m, dt_s,
/// refined_dt_s}`.
#[wasm_bindgen(js_name = compareGrids)]
pub fn compare_grids(summary: JsValue, refined_summary: JsValue) -> Result<JsValue, JsValue> {
    let decode = |v: JsValue| -> Result<crate::study::Summary, JsValue> {
        serde_wasm_bindgen::from_value(v)
            .map_err(|e| JsValue::from_str(&format!("not a summary: {e}")))
    };
    Ok(to_js(&crate::study::grid_check::compare(
        &decode(summary)?,
        &decode(refined_summary)?,
    )))
}

/// Trajectory for the vertical-section chart: `{md_m, departure_m, tvd_m}` every `step_m`.
#[wasm_bindgen(js_name = wellProfile)]
pub fn well_profile(case_value: JsValue, step_m: f64) -> Result<JsValue, JsValue> {
    let c = case_from_js(case_value).map_err(|e| errors_to_js(&e))?;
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

fn study_errors(e: Vec<FieldError>) -> JsValue {
    errors_to_js(&e)
}

/// The cases of a sweep study as `[{coordinates, label, case}]`; throws `[{field, message}]`.
#[wasm_bindgen(js_name = expandStudy)]
pub fn expand_study(study: JsValue) -> Result<JsValue, JsValue> {
    let study: crate::study::sweep::Study = serde_wasm_bindgen::from_value(study)
        .map_err(|e| study_errors(vec![FieldError::new("", format!("not a study: {e}"))]))?;
    let cases = crate::study::sweep::expand(&study).map_err(study_errors)?;
    Ok(to_js(&cases))
}

/// One sweep point's outputs from the digests of its run and its zero-amplitude twin.
#[wasm_bindgen(js_name = studyPoint)]
pub fn study_point(
    coordinates: Vec<f64>,
    label: String,
    case_value: JsValue,
    with: JsValue,
    without: JsValue,
) -> Result<JsValue, JsValue> {
    let c = case_from_js(case_value).map_err(|e| errors_to_js(&e))?;
    let with: RunDigest = serde_wasm_bindgen::from_value(with)?;
    let without: RunDigest = serde_wasm_bindgen::from_value(without)?;
    let summary = crate::study::summarise(&c, &with, &without);
    let sc = crate::study::sweep::StudyCase {
        coordinates,
        label,
        case: c,
    };
    Ok(to_js(&crate::study::sweep::StudyPoint::new(
        &sc, &summary, &with,
    )))
}

/// Search the sliding limit of a case as it is (the page runs it once with and once without
/// oscillators, in two workers, and joins them with `combineSlidingLimit`). `settings`:
/// `{min_hook_load_n, tolerance_m, max_md_m, basis: "mean"|"envelope", min_bit_speed_fraction,
/// criteria}`, all optional. Blocks the worker for the whole search. Throws `[{field, message}]`
/// for bad inputs, and `{kind: "invalid"|"diverged", td_m, message, fields?}` for a depth that
/// could not be judged.
#[wasm_bindgen(js_name = searchSlidingLimit)]
pub fn search_sliding_limit(case_value: JsValue, settings: JsValue) -> Result<JsValue, JsValue> {
    let c = case_from_js(case_value).map_err(|e| errors_to_js(&e))?;
    let settings = limit_settings_from_js(settings)?;
    let mut errors = case::validate(&c);
    errors.extend(crate::study::limit::check_settings(&settings));
    if !errors.is_empty() {
        return Err(errors_to_js(&errors));
    }
    crate::study::limit::search(&c, &settings)
        .map(|s| to_js(&s))
        .map_err(|e| {
            use crate::study::limit::CheckError;
            #[derive(serde::Serialize)]
            struct DepthError<'a> {
                kind: &'static str,
                td_m: f64,
                message: String,
                fields: &'a [FieldError],
            }
            let message = e.to_string();
            match &e {
                CheckError::Invalid { td_m, errors } => to_js(&DepthError {
                    kind: "invalid",
                    td_m: *td_m,
                    message,
                    fields: errors,
                }),
                CheckError::Diverged { td_m, .. } => to_js(&DepthError {
                    kind: "diverged",
                    td_m: *td_m,
                    message,
                    fields: &[],
                }),
            }
        })
}

fn limit_settings_from_js(
    settings: JsValue,
) -> Result<crate::study::limit::LimitSettings, JsValue> {
    if settings.is_undefined() || settings.is_null() {
        Ok(Default::default())
    } else {
        serde_wasm_bindgen::from_value(settings).map_err(|e| {
            errors_to_js(&[FieldError::new(
                "settings",
                format!("not limit settings: {e}"),
            )])
        })
    }
}

/// The two searches of `searchSlidingLimit` (with and without oscillators) as one result: the
/// limits, what governs, and every criterion with and without the tools, as the command line
/// prints them.
#[wasm_bindgen(js_name = combineSlidingLimit)]
pub fn combine_sliding_limit(
    with: JsValue,
    without: JsValue,
    settings: JsValue,
) -> Result<JsValue, JsValue> {
    let settings = limit_settings_from_js(settings)?;
    let decode = |v: JsValue| -> Result<crate::study::limit::Search, JsValue> {
        serde_wasm_bindgen::from_value(v)
            .map_err(|e| JsValue::from_str(&format!("not a limit search: {e}")))
    };
    Ok(to_js(&crate::study::limit::combine(
        &decode(with)?,
        &decode(without)?,
        &settings,
    )))
}

/// The designs of a design file to run, each `{count, spacing_m, case}`, and the base case
/// (whose zero-amplitude twin is the reference): `{base, designs}`. Throws `[{field, message}]`.
#[wasm_bindgen(js_name = expandDesign)]
pub fn expand_design(design: JsValue) -> Result<JsValue, JsValue> {
    let d: crate::study::design::Design = serde_wasm_bindgen::from_value(design)
        .map_err(|e| errors_to_js(&[FieldError::new("", format!("not a design: {e}"))]))?;
    let (base, designs) = crate::study::design::expand(&d).map_err(|e| errors_to_js(&e))?;
    let o = Object::new();
    Reflect::set(&o, &"base".into(), &to_js(&base))?;
    Reflect::set(&o, &"designs".into(), &to_js(&designs))?;
    Ok(o.into())
}

fn f64_field(obj: &JsValue, key: &str) -> Result<Vec<f64>, JsValue> {
    let v = Reflect::get(obj, &JsValue::from_str(key))?;
    if v.is_undefined() {
        return Err(JsValue::from_str(&format!("the run result has no {key}")));
    }
    Ok(Float64Array::new(&v).to_vec())
}

/// Judge one design from its run's result object (as `Run.result()` gives it) and the twin's
/// digest: friction reduction, pressure and Goodman fatigue utilisation.
#[wasm_bindgen(js_name = evaluateDesign)]
pub fn evaluate_design(
    design: JsValue,
    design_case: JsValue,
    result: JsValue,
    twin_digest: JsValue,
) -> Result<JsValue, JsValue> {
    let d: crate::study::design::Design = serde_wasm_bindgen::from_value(design)?;
    let count = Reflect::get(&design_case, &"count".into())?
        .as_f64()
        .unwrap_or(0.0) as usize;
    let spacing_m = Reflect::get(&design_case, &"spacing_m".into())?
        .as_f64()
        .unwrap_or(0.0);
    let c =
        case_from_js(Reflect::get(&design_case, &"case".into())?).map_err(|e| errors_to_js(&e))?;
    // The grid is built below: only for a case that fits in one.
    let errors = case::validate(&c);
    if !errors.is_empty() {
        return Err(errors_to_js(&errors));
    }
    let digest: RunDigest =
        serde_wasm_bindgen::from_value(Reflect::get(&result, &"digest".into())?)?;
    let twin: RunDigest = serde_wasm_bindgen::from_value(twin_digest)?;
    let model = crate::string::StringModel::new(&c);
    let (md, mean, amplitude) = (
        f64_field(&result, "md_m")?,
        f64_field(&result, "axial_force_mean_n")?,
        f64_field(&result, "axial_force_cycle_amplitude_n")?,
    );
    let env = crate::study::design::Envelope {
        md_m: &md,
        axial_force_mean_n: &mean,
        axial_force_cycle_amplitude_n: &amplitude,
        steel_area_m2: &model.steel_area_m2,
    };
    let dc = crate::study::design::DesignCase {
        count,
        spacing_m,
        case: c,
    };
    Ok(to_js(&crate::study::design::evaluate(
        &d,
        &dc,
        &digest,
        env,
        twin.string_friction_n,
    )))
}

/// The best feasible design and the trade-off curve from evaluated candidates.
#[wasm_bindgen(js_name = selectDesign)]
pub fn select_design(design: JsValue, candidates: JsValue) -> Result<JsValue, JsValue> {
    let d: crate::study::design::Design = serde_wasm_bindgen::from_value(design)?;
    let candidates: Vec<crate::study::design::Candidate> =
        serde_wasm_bindgen::from_value(candidates)?;
    Ok(to_js(&crate::study::design::select(&d, candidates)))
}

/// The oscillator design search in one go (number and spacing within pressure and fatigue
/// limits); the page spreads the designs over workers with the three functions above instead.
#[wasm_bindgen(js_name = optimiseDesign)]
pub fn optimise_design(design: JsValue) -> Result<JsValue, JsValue> {
    let d: crate::study::design::Design = serde_wasm_bindgen::from_value(design)?;
    crate::study::design::optimise(&d)
        .map(|r| to_js(&r))
        .map_err(|e| match e {
            crate::study::StudyError::Invalid(errors) => errors_to_js(&errors),
            e => JsValue::from_str(&e.to_string()),
        })
}

/// Sinusoidal and helical buckling loads along the string: `{md_m, sinusoidal_n, helical_n}`
/// (compressive force, positive).
#[wasm_bindgen(js_name = bucklingLimits)]
pub fn buckling_limits(case_value: JsValue) -> Result<JsValue, JsValue> {
    let c = case_from_js(case_value).map_err(|e| errors_to_js(&e))?;
    let errors = case::validate(&c);
    if !errors.is_empty() {
        return Err(errors_to_js(&errors));
    }
    let model = crate::string::StringModel::new(&c);
    let b = crate::statics::buckling::limits(&c, &model);
    let o = Object::new();
    Reflect::set(&o, &"md_m".into(), &Float64Array::from(&model.md_m[..]))?;
    Reflect::set(
        &o,
        &"sinusoidal_n".into(),
        &Float64Array::from(&b.sinusoidal_n[..]),
    )?;
    Reflect::set(
        &o,
        &"helical_n".into(),
        &Float64Array::from(&b.helical_n[..]),
    )?;
    Ok(o.into())
}

/// Draw a chart on a canvas element (main thread only) and keep its pixel/data mapping.
fn draw_on_canvas(
    canvas: web_sys::HtmlCanvasElement,
    draw: impl FnOnce(
        &plotters::drawing::DrawingArea<CanvasBackend, plotters::coord::Shift>,
    ) -> Result<plot::ChartView, String>,
) -> Result<ChartViewJs, JsValue> {
    let backend = CanvasBackend::with_canvas_object(canvas)
        .ok_or_else(|| JsValue::from_str("no 2D context on the canvas"))?;
    let root = backend.into_drawing_area();
    let view = draw(&root).map_err(|e| JsValue::from_str(&e))?;
    Ok(ChartViewJs { view })
}

/// A heat map of a two-parameter sweep.
#[wasm_bindgen(js_name = HeatMap)]
pub struct HeatMapJs {
    map: plot::HeatMap,
}

#[wasm_bindgen(js_class = HeatMap)]
impl HeatMapJs {
    /// `z` is row-major: `z[iy * xs.length + ix]`.
    #[wasm_bindgen(constructor)]
    pub fn new(
        title: &str,
        x_label: &str,
        y_label: &str,
        z_label: &str,
        xs: &[f64],
        ys: &[f64],
        z: &[f64],
    ) -> HeatMapJs {
        HeatMapJs {
            map: plot::HeatMap {
                title: title.into(),
                x_label: x_label.into(),
                y_label: y_label.into(),
                z_label: z_label.into(),
                xs: xs.to_vec(),
                ys: ys.to_vec(),
                z: z.to_vec(),
            },
        }
    }

    pub fn draw(&self, canvas: web_sys::HtmlCanvasElement) -> Result<ChartViewJs, JsValue> {
        draw_on_canvas(canvas, |root| self.map.draw(root))
    }

    #[wasm_bindgen(js_name = toSvg)]
    pub fn to_svg(&self, width: u32, height: u32) -> Result<String, JsValue> {
        self.map
            .to_svg(width, height)
            .map_err(|e| JsValue::from_str(&e))
    }
}

/// A line chart to draw on a canvas (main thread) or export as SVG.
#[wasm_bindgen(js_name = LineChart)]
pub struct LineChartJs {
    chart: LineChart,
}

#[wasm_bindgen(js_class = LineChart)]
impl LineChartJs {
    #[wasm_bindgen(constructor)]
    pub fn new(title: &str, x_label: &str, y_label: &str) -> LineChartJs {
        LineChartJs {
            chart: LineChart::new(title, x_label, y_label),
        }
    }

    /// Add a series; `color` is "#rrggbb" (a palette colour if it does not parse).
    #[wasm_bindgen(js_name = addSeries)]
    pub fn add_series(&mut self, name: &str, x: &[f64], y: &[f64], color: &str, dashed: bool) {
        let c = plot::parse_color(color)
            .unwrap_or(plot::PALETTE[self.chart.series.len() % plot::PALETTE.len()]);
        self.chart
            .add_series(name, x.to_vec(), y.to_vec(), c, dashed);
    }

    /// A labelled vertical line at x.
    #[wasm_bindgen(js_name = addMarker)]
    pub fn add_marker(&mut self, x: f64, label: &str) {
        self.chart.markers.push(Marker {
            x,
            label: label.into(),
        });
    }

    #[wasm_bindgen(js_name = setYReversed)]
    pub fn set_y_reversed(&mut self, reversed: bool) {
        self.chart.y_reversed = reversed;
    }

    #[wasm_bindgen(js_name = setEqualAspect)]
    pub fn set_equal_aspect(&mut self, equal: bool) {
        self.chart.equal_aspect = equal;
    }

    /// Draw on a canvas element; returns the view for hover read-outs.
    pub fn draw(&self, canvas: web_sys::HtmlCanvasElement) -> Result<ChartViewJs, JsValue> {
        draw_on_canvas(canvas, |root| self.chart.draw(root))
    }

    /// The chart as an SVG document.
    #[wasm_bindgen(js_name = toSvg)]
    pub fn to_svg(&self, width: u32, height: u32) -> Result<String, JsValue> {
        self.chart
            .to_svg(width, height)
            .map_err(|e| JsValue::from_str(&e))
    }
}

/// Pixel ↔ data mapping of a drawn chart.
#[wasm_bindgen(js_name = ChartView)]
pub struct ChartViewJs {
    view: plot::ChartView,
}

#[wasm_bindgen(js_class = ChartView)]
impl ChartViewJs {
    /// `[x, y]` in data units under the canvas pixel (px, py), or undefined outside the plot.
    #[wasm_bindgen(js_name = toData)]
    pub fn to_data(&self, px: f64, py: f64) -> Option<Box<[f64]>> {
        self.view
            .to_data(px, py)
            .map(|(x, y)| vec![x, y].into_boxed_slice())
    }

    /// `[left, top, width, height]` of the plot area in canvas pixels.
    #[wasm_bindgen(js_name = plotArea)]
    pub fn plot_area(&self) -> Box<[f64]> {
        let v = &self.view;
        vec![
            v.plot_left_px,
            v.plot_top_px,
            v.plot_width_px,
            v.plot_height_px,
        ]
        .into_boxed_slice()
    }

    /// `[x_min, x_max, y_min, y_max]` of the axes.
    #[wasm_bindgen(js_name = dataRange)]
    pub fn data_range(&self) -> Box<[f64]> {
        let v = &self.view;
        vec![v.x_min, v.x_max, v.y_min, v.y_max].into_boxed_slice()
    }
}
