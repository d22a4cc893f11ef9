//! The browser binding: the only code that knows about JavaScript. `solver.rs` binds a case's
//! run (used in the Web Worker), `study.rs` the studies' plans and judgements, `charts.rs` the
//! charts (main thread only: plotters measures text through `window()`).
//!
//! Every export that fails throws one shape, made here from the crate's [`Error`]:
//! `{kind: "invalid"|"diverged"|"internal", message, fields: [{field, message, value?, limit?,
//! unit?}], td_m?}`.

mod charts;
mod live;
mod rig;
mod solver;
mod study;

use crate::case::{self, Case};
use crate::Error;
use js_sys::{Float64Array, Reflect};
use serde::de::DeserializeOwned;
use wasm_bindgen::prelude::*;

// The shapes that the exports' declarations name and that no Rust type describes: the thrown
// error and a run's result object (series as Float64Arrays). The case, summary and digest types
// are declared from their Rust types (tsify).
#[wasm_bindgen(typescript_custom_section)]
const TS_SHAPES: &str = r#"
/** What every export throws. */
export interface SolverError {
    kind: "invalid" | "diverged" | "internal";
    message: string;
    fields: FieldError[];
    td_m?: number;
}

/** A recorded probe of a run: time series at one measured depth. */
export interface RunProbe {
    md_m: number;
    displacement_m: Float64Array;
    velocity_m_s: Float64Array;
    friction_coefficient: Float64Array;
    axial_force_n: Float64Array;
}

/** The state along the string at one time. */
export interface RunSnapshot {
    time_s: number;
    axial_force_n: Float64Array;
    contact_force_n_per_m: Float64Array;
    displacement_m: Float64Array;
    velocity_m_s: Float64Array;
    friction_coefficient: Float64Array;
}

/** The results of a completed run (`Run.result()`), SI throughout. */
export interface RunResult {
    digest: RunDigest;
    time_s: Float64Array;
    hook_load_n: Float64Array;
    wob_n: Float64Array;
    md_m: Float64Array;
    mean_friction_n_per_m: Float64Array;
    mean_contact_n_per_m: Float64Array;
    avg_friction_coefficient: Float64Array;
    axial_force_min_n: Float64Array;
    axial_force_max_n: Float64Array;
    axial_force_mean_n: Float64Array;
    axial_force_cycle_amplitude_n: Float64Array;
    static_axial_force_n: Float64Array;
    static_contact_n_per_m: Float64Array;
    probes: RunProbe[];
    snapshots: RunSnapshot[];
    /** Where the string sticks: `state[i * md_m.length + j]` at time i and MD bin j is 0 stuck,
     * 1 sliding down, -1 sliding up; `velocity_m_s`, `axial_force_n` and `displacement_m`
     * (since the first sample) the bin's means alike; `window` the same at a high rate over
     * the end of the run (the animation's slow motion). */
    space_time: {
        md_m: Float64Array;
        time_s: Float64Array;
        state: Int8Array;
        velocity_m_s: Float64Array;
        axial_force_n: Float32Array;
        displacement_m: Float32Array;
        window: {
            time_s: Float64Array;
            state: Int8Array;
            velocity_m_s: Float32Array;
            axial_force_n: Float32Array;
            displacement_m: Float32Array;
        };
    };
}
"#;

/// Report panics to the console, so a page never goes silent (the worker turns the trap that
/// follows into a "crash" message).
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        web_sys::console::error_1(&JsValue::from_str(&format!("SlideLab panicked: {info}")));
    }));
}

/// Exists only to test the page's failure path: panics, so the wasm instance traps with a real
/// `RuntimeError: unreachable` (the worker calls it when a test asks for `?fault=panic`).
/// Nothing reachable from a valid case calls it.
#[wasm_bindgen(js_name = debugPanic)]
pub fn debug_panic() {
    panic!("debugPanic: a deliberate panic to test the failure path");
}

/// A serde value as a plain JavaScript object (maps as objects, no `Map`s).
fn to_js<T: serde::Serialize>(value: &T) -> JsValue {
    let ser = serde_wasm_bindgen::Serializer::json_compatible();
    value.serialize(&ser).unwrap_or(JsValue::NULL)
}

/// The one conversion of an error into what JavaScript receives.
fn throw(e: impl Into<Error>) -> JsValue {
    to_js(&e.into().report())
}

/// Decode a case object coming from JavaScript (older schema versions are migrated); its
/// problems are field errors, since a case comes from the user (a file, a link, the editor).
fn case_from_js(value: JsValue) -> Result<Case, JsValue> {
    let json: serde_json::Value = serde_wasm_bindgen::from_value(value)
        .map_err(|e| throw(Error::field("", format!("not a case object: {e}"))))?;
    case::from_value(json).map_err(throw)
}

/// Decode a case and check that it will run in the page (the page's size limits): the cases
/// that go on to a run, a design's judgement or the buckling loads.
fn runnable_case_from_js(value: JsValue) -> Result<Case, JsValue> {
    let c = case_from_js(value)?;
    let errors = crate::validate_with_limits(&c, &crate::PAGE_LIMITS);
    if errors.is_empty() {
        Ok(c)
    } else {
        Err(throw(errors))
    }
}

/// Decode an object the page built (a digest, a summary, a search result); failing that is a
/// bug of the page's, not the user's.
fn decode<T: DeserializeOwned>(value: JsValue, what: &str) -> Result<T, JsValue> {
    serde_wasm_bindgen::from_value(value)
        .map_err(|e| throw(Error::internal(format!("not {what}: {e}"))))
}

/// Decode a settings or study object of the user's: its problems name the field `what`.
fn decode_input<T: DeserializeOwned>(value: JsValue, what: &str) -> Result<T, JsValue> {
    serde_wasm_bindgen::from_value(value)
        .map_err(|e| throw(Error::field(what, format!("not a {what}: {e}"))))
}

/// A Float64Array (or array of numbers) property of a result object.
fn f64_field(obj: &JsValue, key: &str) -> Result<Vec<f64>, JsValue> {
    let v = Reflect::get(obj, &JsValue::from_str(key))?;
    if v.is_undefined() {
        return Err(throw(Error::internal(format!(
            "the run result has no {key}"
        ))));
    }
    Ok(Float64Array::new(&v).to_vec())
}

/// A number property of an object (NaN when missing).
fn f64_prop(obj: &JsValue, key: &str) -> Result<f64, JsValue> {
    Ok(Reflect::get(obj, &JsValue::from_str(key))?
        .as_f64()
        .unwrap_or(f64::NAN))
}
