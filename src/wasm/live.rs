//! Live mode's binding (used in the live Web Worker): a run that never ends, advanced in
//! chunks, whose tools, hook speed and WOB change between chunks without a restart.

use super::{runnable_case_from_js, throw, to_js};
use crate::dynamics::live::{self, LiveSamples};
use crate::Error;
use js_sys::{Float64Array, Object, Reflect};
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TS_LIVE: &str = r#"
/** A live run's samples since the last `takeSamples()`, one per sample interval, SI. */
export interface LiveSamples {
    time_s: Float64Array;
    hook_load_min_n: Float64Array;
    hook_load_max_n: Float64Array;
    hook_load_mean_n: Float64Array;
    wob_set_n: Float64Array;
    wob_bit_min_n: Float64Array;
    wob_bit_max_n: Float64Array;
    string_friction_n: Float64Array;
    friction_coefficient: Float64Array;
    bit_position_m: Float64Array;
    hook_position_m: Float64Array;
}

/** What a live run is set to, and its fixed figures. */
export interface LiveInfo {
    time_s: number;
    dt_s: number;
    sample_interval_s: number;
    n_nodes: number;
    td_m: number;
    travel_time_s: number | null;
    tools_on: boolean;
    hook_speed_m_s: number;
    wob_n: number;
    tools: { md_m: number; amplitude_n: number; frequency_hz: number }[];
}
"#;

/// A live run of one case: `advance` it, read `takeSamples()`, change it with the setters.
#[wasm_bindgen(js_name = LiveRun)]
pub struct LiveRunJs {
    run: live::LiveRun,
}

fn set(obj: &Object, key: &str, value: &JsValue) -> Result<(), JsValue> {
    Reflect::set(obj, &JsValue::from_str(key), value).map(|_| ())
}

fn refused(e: Vec<crate::case::FieldError>) -> JsValue {
    throw(Error::from(e))
}

#[wasm_bindgen(js_class = LiveRun)]
impl LiveRunJs {
    /// Set up a live run; throws an "invalid" error naming every problem if the case will not run.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "Case")] value: JsValue,
    ) -> Result<LiveRunJs, JsValue> {
        let c = runnable_case_from_js(value)?;
        Ok(LiveRunJs {
            run: live::LiveRun::new(&c),
        })
    }

    /// Run `steps` more steps; throws a "diverged" error if the solution became non-finite.
    pub fn advance(&mut self, steps: u32) -> Result<(), JsValue> {
        self.run.advance(steps as u64).map_err(throw)
    }

    /// Simulated time, s.
    #[wasm_bindgen(js_name = timeS)]
    pub fn time_s(&self) -> f64 {
        self.run.time_s()
    }

    /// The time step, s.
    #[wasm_bindgen(js_name = dtS)]
    pub fn dt_s(&self) -> f64 {
        self.run.dt_s()
    }

    /// The samples since the last call, each series a fresh Float64Array (transferable).
    #[wasm_bindgen(js_name = takeSamples, unchecked_return_type = "LiveSamples")]
    pub fn take_samples(&mut self) -> Result<JsValue, JsValue> {
        let s: LiveSamples = self.run.take_samples();
        let o = Object::new();
        let arr = |v: &[f64]| -> JsValue { Float64Array::from(v).into() };
        set(&o, "time_s", &arr(&s.time_s))?;
        set(&o, "hook_load_min_n", &arr(&s.hook_load_min_n))?;
        set(&o, "hook_load_max_n", &arr(&s.hook_load_max_n))?;
        set(&o, "hook_load_mean_n", &arr(&s.hook_load_mean_n))?;
        set(&o, "wob_set_n", &arr(&s.wob_set_n))?;
        set(&o, "wob_bit_min_n", &arr(&s.wob_bit_min_n))?;
        set(&o, "wob_bit_max_n", &arr(&s.wob_bit_max_n))?;
        set(&o, "string_friction_n", &arr(&s.string_friction_n))?;
        set(&o, "friction_coefficient", &arr(&s.friction_coefficient))?;
        set(&o, "bit_position_m", &arr(&s.bit_position_m))?;
        set(&o, "hook_position_m", &arr(&s.hook_position_m))?;
        Ok(o.into())
    }

    /// The friction coefficient along the string averaged over about the last second, in at
    /// most `bins` MD bins: `{md_m, mu}` as Float64Arrays.
    #[wasm_bindgen(
        js_name = frictionProfile,
        unchecked_return_type = "{ md_m: Float64Array; mu: Float64Array }"
    )]
    pub fn friction_profile(&self, bins: u32) -> Result<JsValue, JsValue> {
        let (md, mu) = self.run.friction_profile(bins as usize);
        let o = Object::new();
        set(&o, "md_m", &Float64Array::from(&md[..]).into())?;
        set(&o, "mu", &Float64Array::from(&mu[..]).into())?;
        Ok(o.into())
    }

    /// What the run is set to now, and its fixed figures (time step, travel time, …).
    #[wasm_bindgen(unchecked_return_type = "LiveInfo")]
    pub fn info(&self) -> JsValue {
        let r = &self.run;
        let m = r.model();
        let tools: Vec<_> = r
            .tools()
            .iter()
            .map(|t| {
                serde_json::json!({
                    "md_m": t.md_m, "amplitude_n": t.amplitude_n, "frequency_hz": t.frequency_hz
                })
            })
            .collect();
        to_js(&serde_json::json!({
            "time_s": r.time_s(),
            "dt_s": r.dt_s(),
            "sample_interval_s": r.sample_every() as f64 * r.dt_s(),
            "n_nodes": m.n_nodes(),
            "td_m": m.md_m.last().copied().unwrap_or(0.0),
            "travel_time_s": r.hook_travel_time_s(),
            "tools_on": r.tools_on(),
            "hook_speed_m_s": r.hook_speed_m_s(),
            "wob_n": r.wob_n(),
            "tools": tools,
        }))
    }

    /// Every tool (or tool `index` when given) to an amplitude (N) and frequency (Hz), from
    /// the next step; the phase runs on. Throws an "invalid" error for a value out of range.
    #[wasm_bindgen(js_name = setTools)]
    pub fn set_tools(
        &mut self,
        amplitude_n: f64,
        frequency_hz: f64,
        index: Option<u32>,
    ) -> Result<(), JsValue> {
        self.run
            .set_tool(index.map(|i| i as usize), amplitude_n, frequency_hz)
            .map_err(refused)
    }

    /// Every tool on (at its set amplitude) or off.
    #[wasm_bindgen(js_name = setToolsOn)]
    pub fn set_tools_on(&mut self, on: bool) {
        self.run.set_tools_on(on);
    }

    /// The hook goes on from where it is at this speed, m/s (positive down).
    #[wasm_bindgen(js_name = setHookSpeed)]
    pub fn set_hook_speed(&mut self, speed_m_s: f64) -> Result<(), JsValue> {
        self.run.set_hook_speed(speed_m_s).map_err(refused)
    }

    /// The rock's force on the bit, N, from the next step.
    #[wasm_bindgen(js_name = setWob)]
    pub fn set_wob(&mut self, wob_n: f64) -> Result<(), JsValue> {
        self.run.set_wob(wob_n).map_err(refused)
    }
}
