//! Rig data's bindings: the broomstick in parts (statics here, the dynamic runs in the page's
//! workers), measured hook loads read, friction calibrated, and the limit's odds planned and
//! combined (the page runs each plan's limit searches on its workers).

use super::{case_from_js, decode, decode_input, runnable_case_from_js, throw, to_js};
use crate::study::broomstick::{self, BroomstickCurve, BroomstickSettings, DynamicPoint};
use crate::study::calibrate::{self, CalibrationSettings, Fitted};
use crate::study::limit::LimitResult;
use crate::study::measured::{self, MeasuredPoint, UnitSystem};
use crate::study::odds::{self, OddsPlan, OddsSettings};
use crate::study::trip::FrictionFactors;
use wasm_bindgen::prelude::*;

fn settings_or_default<T: serde::de::DeserializeOwned + Default>(
    value: JsValue,
    what: &str,
) -> Result<T, JsValue> {
    if value.is_undefined() || value.is_null() {
        Ok(T::default())
    } else {
        decode_input(value, what)
    }
}

/// The broomstick's statics and the runs it needs: `{bit_md_m, curves, dynamics: [{bit_md_m,
/// case}]}`; each dynamics case is the case drilled to that depth, for `broomstickPoint` in a
/// worker. Throws "invalid" naming the case's or the settings' problems.
#[wasm_bindgen(
    js_name = planBroomstick,
    unchecked_return_type = "{ bit_md_m: number[]; curves: BroomstickCurve[]; dynamics_md_m: number[] }"
)]
pub fn plan_broomstick(
    #[wasm_bindgen(unchecked_param_type = "Case")] case_value: JsValue,
    #[wasm_bindgen(unchecked_param_type = "BroomstickSettings | null | undefined")]
    settings: JsValue,
) -> Result<JsValue, JsValue> {
    let c = runnable_case_from_js(case_value)?;
    let s: BroomstickSettings = settings_or_default(settings, "settings")?;
    let errors = broomstick::check_settings(&c, &s);
    if !errors.is_empty() {
        return Err(throw(errors));
    }
    let bit_md_m = broomstick::depths(&c, &s);
    let curves = broomstick::statics_curves(&c, &s, &bit_md_m);
    let dynamics = if c.oscillators.is_empty() {
        Vec::new()
    } else {
        broomstick::dynamics_depths(&bit_md_m, s.dynamics_depths)
    };
    #[derive(serde::Serialize)]
    struct Plan {
        bit_md_m: Vec<f64>,
        curves: Vec<BroomstickCurve>,
        dynamics_md_m: Vec<f64>,
    }
    Ok(to_js(&Plan {
        bit_md_m,
        curves,
        dynamics_md_m: dynamics,
    }))
}

/// Sliding with the tools at one bit depth (a settled run; blocks its worker).
#[wasm_bindgen(js_name = broomstickPoint, unchecked_return_type = "DynamicPoint")]
pub fn broomstick_point(
    #[wasm_bindgen(unchecked_param_type = "Case")] case_value: JsValue,
    bit_md_m: f64,
    block_weight_n: f64,
) -> Result<JsValue, JsValue> {
    let c = case_from_js(case_value)?;
    broomstick::dynamic_point(&c, bit_md_m, block_weight_n)
        .map(|p| to_js(&p))
        .map_err(throw)
}

/// The broomstick from its parts: the plan's depths and curves and the finished points.
#[wasm_bindgen(js_name = assembleBroomstick, unchecked_return_type = "Broomstick")]
pub fn assemble_broomstick(
    #[wasm_bindgen(unchecked_param_type = "Case")] case_value: JsValue,
    #[wasm_bindgen(unchecked_param_type = "BroomstickSettings | null | undefined")]
    settings: JsValue,
    bit_md_m: Vec<f64>,
    #[wasm_bindgen(unchecked_param_type = "BroomstickCurve[]")] curves: JsValue,
    #[wasm_bindgen(unchecked_param_type = "DynamicPoint[]")] points: JsValue,
) -> Result<JsValue, JsValue> {
    let c = case_from_js(case_value)?;
    let s: BroomstickSettings = settings_or_default(settings, "settings")?;
    let curves: Vec<BroomstickCurve> = decode(curves, "broomstick curves")?;
    let points: Vec<DynamicPoint> = decode(points, "broomstick points")?;
    let with_tools = (!points.is_empty())
        .then(|| broomstick::tool_curve(&c, &bit_md_m, points, s.block_weight_n));
    Ok(to_js(&broomstick::assemble(
        &c, &s, bit_md_m, curves, with_tools,
    )))
}

/// The broomstick as CSV text (`export::broomstick_csv`).
#[wasm_bindgen(js_name = broomstickCsv)]
pub fn broomstick_csv(
    #[wasm_bindgen(unchecked_param_type = "Broomstick")] b: JsValue,
) -> Result<String, JsValue> {
    let b: broomstick::Broomstick = decode(b, "a broomstick")?;
    Ok(crate::export::broomstick_csv(&b))
}

/// Read measured hook loads: `{points, problems: [{line, message}], units}`. Never throws for
/// the file's content: each bad line is a problem and the good ones are kept.
#[wasm_bindgen(js_name = parseMeasured, unchecked_return_type = "MeasuredFile")]
pub fn parse_measured(text: &str, oilfield: bool) -> JsValue {
    let units = if oilfield {
        UnitSystem::Oilfield
    } else {
        UnitSystem::Si
    };
    to_js(&measured::parse_measured_csv(text, units))
}

/// Fit the friction factors to measured points. Throws "invalid" naming bad points or case.
#[wasm_bindgen(js_name = calibrateFriction, unchecked_return_type = "Calibration")]
pub fn calibrate_friction(
    #[wasm_bindgen(unchecked_param_type = "Case")] case_value: JsValue,
    #[wasm_bindgen(unchecked_param_type = "MeasuredPoint[]")] points: JsValue,
    #[wasm_bindgen(unchecked_param_type = "CalibrationSettings | null | undefined")]
    settings: JsValue,
) -> Result<JsValue, JsValue> {
    let c = case_from_js(case_value)?;
    let points: Vec<MeasuredPoint> = decode_input(points, "measured")?;
    let s: CalibrationSettings = settings_or_default(settings, "settings")?;
    calibrate::calibrate(&c, &points, &s)
        .map(|r| to_js(&r))
        .map_err(throw)
}

/// The case with fitted factors put in (each section's μs/μd ratio kept).
#[wasm_bindgen(js_name = applyCalibration, unchecked_return_type = "Case")]
pub fn apply_calibration(
    #[wasm_bindgen(unchecked_param_type = "Case")] case_value: JsValue,
    #[wasm_bindgen(unchecked_param_type = "FrictionFactors")] factors: JsValue,
    #[wasm_bindgen(unchecked_param_type = "Fitted")] fitted: JsValue,
) -> Result<JsValue, JsValue> {
    let c = case_from_js(case_value)?;
    let f: FrictionFactors = decode(factors, "friction factors")?;
    let fitted: Fitted = decode(fitted, "which factors were fitted")?;
    Ok(to_js(&calibrate::apply(&c, f, fitted)))
}

/// A calibration as CSV text (`export::calibration_csv`).
#[wasm_bindgen(js_name = calibrationCsv)]
pub fn calibration_csv(
    #[wasm_bindgen(unchecked_param_type = "Calibration")] c: JsValue,
) -> Result<String, JsValue> {
    let c: calibrate::Calibration = decode(c, "a calibration")?;
    Ok(crate::export::calibration_csv(&c))
}

/// The limit searches the odds need: `{method, nodes, cases}`, one case per node, each for the
/// page's sliding-limit job (`planLimit`, two `searchSlidingLimit`, `combineSlidingLimit`).
#[wasm_bindgen(js_name = planOdds, unchecked_return_type = "OddsPlan")]
pub fn plan_odds(
    #[wasm_bindgen(unchecked_param_type = "Case")] case_value: JsValue,
    #[wasm_bindgen(unchecked_param_type = "OddsSettings")] settings: JsValue,
) -> Result<JsValue, JsValue> {
    let c = case_from_js(case_value)?;
    let s: OddsSettings = decode_input(settings, "settings")?;
    odds::plan(&c, &s).map(|p| to_js(&p)).map_err(throw)
}

/// The odds from the plan and one `LimitResult` per node, in order.
#[wasm_bindgen(js_name = combineOdds, unchecked_return_type = "Odds")]
pub fn combine_odds(
    #[wasm_bindgen(unchecked_param_type = "OddsPlan")] plan: JsValue,
    #[wasm_bindgen(unchecked_param_type = "LimitResult[]")] results: JsValue,
    #[wasm_bindgen(unchecked_param_type = "OddsSettings")] settings: JsValue,
) -> Result<JsValue, JsValue> {
    let plan: OddsPlan = decode(plan, "an odds plan")?;
    let results: Vec<LimitResult> = decode(results, "limit results")?;
    let s: OddsSettings = decode_input(settings, "settings")?;
    Ok(to_js(&odds::combine(&plan, &results, &s)))
}

/// The odds as CSV text (`export::odds_csv`).
#[wasm_bindgen(js_name = oddsCsv)]
pub fn odds_csv(
    #[wasm_bindgen(unchecked_param_type = "Odds")] o: JsValue,
) -> Result<String, JsValue> {
    let o: odds::Odds = decode(o, "odds")?;
    Ok(crate::export::odds_csv(&o))
}
