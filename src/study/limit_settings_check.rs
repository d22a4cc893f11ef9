//! Checks of the sliding-limit search's settings, each refusal naming its field.
//!
//! The search trusts its settings: a resolution of 0 never closes its bracket (a hang), a
//! resolution above `MAX_TOLERANCE_M` makes its first step bounds cross (a panic in `clamp`),
//! and a NaN minimum hook load passes every depth, so the search walks to `max_md_m` and
//! reports NaN. Every caller of `limit::search` or `limit::sliding_limit` checks here first.

use super::limit::LimitSettings;
use crate::case::FieldError;

/// Finest resolution: a millimetre, far below any grid, and still well above the spacing of
/// f64 near 20 km (4e-12 m), so that every bisection shrinks the bracket.
pub const MIN_TOLERANCE_M: f64 = 1e-3;
/// Coarsest resolution: the search first brackets to eight times it, with steps of at least
/// that and at most eight times its first step of 500 m, so 8 × 500 m = 4000 m must be the
/// larger.
pub const MAX_TOLERANCE_M: f64 = 500.0;
/// Deepest TD searched: the case's own limit on TD.
pub const MAX_MD_M: f64 = 20_000.0;
/// Largest minimum hook load, either sign: far beyond any rig (10 000 t).
pub const MAX_MIN_HOOK_LOAD_N: f64 = 1e8;

/// Every problem of the settings; empty when the search can run with them.
pub fn validate_settings(s: &LimitSettings) -> Vec<FieldError> {
    let mut errors = Vec::new();
    let x = s.min_hook_load_n;
    if !(x.is_finite() && x.abs() <= MAX_MIN_HOOK_LOAD_N) {
        errors.push(FieldError::new(
            "min_hook_load_n",
            format!(
                "must be a finite number between -{MAX_MIN_HOOK_LOAD_N:e} and {MAX_MIN_HOOK_LOAD_N:e} N, got {x}"
            ),
        ));
    }
    let x = s.tolerance_m;
    if !(x.is_finite() && (MIN_TOLERANCE_M..=MAX_TOLERANCE_M).contains(&x)) {
        errors.push(FieldError::new(
            "tolerance_m",
            format!("must be between {MIN_TOLERANCE_M} and {MAX_TOLERANCE_M} m, got {x}"),
        ));
    }
    let x = s.max_md_m;
    if !(x.is_finite() && x > 0.0 && x <= MAX_MD_M) {
        errors.push(FieldError::new(
            "max_md_m",
            format!("must be greater than 0 and at most {MAX_MD_M} m, got {x}"),
        ));
    }
    let x = s.min_bit_speed_fraction;
    if !(x.is_finite() && (0.0..=1.0).contains(&x)) {
        errors.push(FieldError::new(
            "min_bit_speed_fraction",
            format!("must be between 0 and 1, got {x}"),
        ));
    }
    if s.criteria.is_empty() {
        errors.push(FieldError::new("criteria", "select at least one criterion"));
    }
    errors
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_pass_and_each_bad_setting_is_named() {
        assert_eq!(validate_settings(&LimitSettings::default()), vec![]);
        let bad = [
            ("min_hook_load_n", f64::NAN),
            ("min_hook_load_n", -1.1e8),
            ("tolerance_m", 0.0),
            ("tolerance_m", 5e-324),
            ("tolerance_m", 500.0f64.next_up()),
            ("max_md_m", -0.0),
            ("max_md_m", f64::INFINITY),
            ("max_md_m", 20_000.0f64.next_up()),
        ];
        for (field, x) in bad {
            let mut s = LimitSettings::default();
            match field {
                "min_hook_load_n" => s.min_hook_load_n = x,
                "tolerance_m" => s.tolerance_m = x,
                _ => s.max_md_m = x,
            }
            let errors = validate_settings(&s);
            assert_eq!(errors.len(), 1, "{field} = {x}: {errors:?}");
            assert_eq!(errors[0].field, field);
        }
        let edges = LimitSettings {
            min_hook_load_n: -1e8,
            tolerance_m: 500.0,
            max_md_m: 20_000.0,
            ..LimitSettings::default()
        };
        assert_eq!(validate_settings(&edges), vec![]);
    }
}
