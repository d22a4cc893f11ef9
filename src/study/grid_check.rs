//! The grid check: run a case and its twin again with Δs and Δt halved, and say for every
//! summary number how far it moved.
//!
//! A number is flagged when it moves by more than `FLAG_FRACTION` of its size. The means (hook
//! load, friction, friction reduction) and the mean-cycle figures (`peak_cycle_*`,
//! `hook_load_cycle_swing_n`) are the ones to act on: they converge. The window's extremes
//! (`min_hook_load_n`, `max_hook_load_n`, `hook_load_swing_n`, `peak_alternating_*`) are
//! listed as `extreme`: they catch sharper wave fronts and stick-slip shocks on a finer grid
//! and keep growing, so they are shown but not used for any limit.

use super::{run_pair, StudyError, Summary};
use crate::case::{Case, TimeStep};
use serde::Serialize;

/// Relative change above which a number is flagged.
pub const FLAG_FRACTION: f64 = 0.02;

/// Summary numbers that describe the grid or the run's length rather than its results.
const NOT_RESULTS: [&str; 10] = [
    "dt_s",
    "ds_m",
    "n_steps",
    "n_nodes",
    "analysis_window_s",
    "duration_s",
    "duration_no_osc_s",
    "settled_at_s",
    "settled_at_no_osc_s",
    "oscillator_impulse_per_cycle_n_s",
];

/// The window's extremes: reported, not expected to converge.
const EXTREMES: [&str; 5] = [
    "min_hook_load_n",
    "max_hook_load_n",
    "hook_load_swing_n",
    "peak_alternating_force_n",
    "peak_alternating_md_m",
];

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct GridRow {
    /// The summary field, as a dotted path (`margins.lockup.margin`).
    pub name: String,
    pub value: f64,
    pub refined: f64,
    /// |refined − value| / max(|value|, |refined|) (for the bit-follow margin, of the pace).
    pub relative_change: f64,
    pub flagged: bool,
    /// A window extreme: shown, not expected to converge.
    pub extreme: bool,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct GridCheck {
    pub ds_m: f64,
    pub refined_ds_m: f64,
    pub dt_s: f64,
    pub refined_dt_s: f64,
    pub rows: Vec<GridRow>,
    /// The flagged numbers that are not window extremes: empty when the answer has converged.
    pub flagged: Vec<String>,
    pub converged: bool,
}

/// The case on a grid with Δs and Δt halved (an "auto" Δt halves with the stability limit).
pub fn refined(case: &Case) -> Case {
    let mut c = case.clone();
    c.numerics.ds_m *= 0.5;
    if let TimeStep::Seconds(dt) = c.numerics.dt {
        c.numerics.dt = TimeStep::Seconds(0.5 * dt);
    }
    c
}

/// Every number of two summaries side by side.
pub fn compare(value: &Summary, refined: &Summary) -> GridCheck {
    let (a, b) = (
        serde_json::to_value(value).unwrap_or_default(),
        serde_json::to_value(refined).unwrap_or_default(),
    );
    let mut rows = Vec::new();
    walk(&a, &b, "", &mut rows);
    let flagged = rows
        .iter()
        .filter(|r| r.flagged && !r.extreme)
        .map(|r| r.name.clone())
        .collect::<Vec<_>>();
    GridCheck {
        ds_m: value.ds_m,
        refined_ds_m: refined.ds_m,
        dt_s: value.dt_s,
        refined_dt_s: refined.dt_s,
        converged: flagged.is_empty(),
        flagged,
        rows,
    }
}

fn walk(a: &serde_json::Value, b: &serde_json::Value, path: &str, rows: &mut Vec<GridRow>) {
    use serde_json::Value;
    let top = path.split('.').next().unwrap_or("");
    if NOT_RESULTS.contains(&top) {
        return;
    }
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (
                x.as_f64().unwrap_or(f64::NAN),
                y.as_f64().unwrap_or(f64::NAN),
            );
            // The bit-follow margin is the pace less the required fraction: its change is
            // judged on the pace itself, or a pace of 101 % → 99.5 % would read as 13 %.
            let offset = if path.ends_with("sliding_to_bottom.margin") {
                super::limit::LimitSettings::default().min_bit_speed_fraction
            } else {
                0.0
            };
            let size = (x + offset).abs().max((y + offset).abs());
            let relative_change = if size > 1e-12 {
                (y - x).abs() / size
            } else {
                0.0
            };
            rows.push(GridRow {
                name: path.to_string(),
                value: x,
                refined: y,
                relative_change,
                flagged: relative_change > FLAG_FRACTION,
                extreme: EXTREMES.contains(&top),
            });
        }
        (Value::Object(ma), Value::Object(mb)) => {
            for (k, va) in ma {
                if let Some(vb) = mb.get(k) {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    walk(va, vb, &p, rows);
                }
            }
        }
        _ => {}
    }
}

/// Run the case and its twin on its own grid and on the refined one, and compare.
pub fn check_grid(case: &Case) -> Result<GridCheck, StudyError> {
    let coarse = run_pair(case)?;
    let fine = run_pair(&refined(case))?;
    Ok(compare(&coarse.summary, &fine.summary))
}
