//! Bad input: every problem at once, each naming its field and the reason.

use slidelab::case::*;
use slidelab::{validate, validate_with_limits, PAGE_LIMITS};

fn fields(errors: &[FieldError]) -> Vec<&str> {
    errors.iter().map(|e| e.field.as_str()).collect()
}

fn find<'a>(errors: &'a [FieldError], field: &str) -> &'a FieldError {
    errors
        .iter()
        .find(|e| e.field == field)
        .unwrap_or_else(|| panic!("no error for {field}: {errors:?}"))
}

#[test]
fn the_presets_are_valid() {
    for (name, _) in preset_names() {
        let c = preset(name).unwrap();
        assert_eq!(validate(&c), vec![], "preset {name}");
    }
}

#[test]
fn every_problem_is_reported_at_once_with_its_field() {
    let mut c = paper_case();
    c.string[0].inner_diameter_m = 0.2; // ID ≥ OD
    c.hole[0].diameter_m = 0.1; // OD ≥ hole
    c.friction.mu_dynamic = 0.3; // μ_d > μ_s
    c.oscillators[2].md_m = 3500.0; // outside the string
    c.well.td_md_m = -5.0;
    c.fluid.viscosity_pa_s = f64::NAN;
    let errors = validate(&c);
    let f = fields(&errors);
    for expected in [
        "string[0].inner_diameter_m",
        "string[0].outer_diameter_m",
        "friction.mu_dynamic",
        "oscillators[2].md_m",
        "well.td_md_m",
        "fluid.viscosity_pa_s",
    ] {
        assert!(f.contains(&expected), "{expected} missing from {f:?}");
    }
    assert!(find(&errors, "well.td_md_m")
        .message
        .contains("greater than 0"));
    assert!(find(&errors, "fluid.viscosity_pa_s")
        .message
        .contains("finite"));
    assert!(find(&errors, "oscillators[2].md_m")
        .message
        .contains("outside the string"));
}

#[test]
fn a_time_step_past_the_stability_limit_names_the_limit() {
    let mut c = paper_case();
    c.numerics.dt = TimeStep::Seconds(1e-3);
    let errors = validate(&c);
    let e = find(&errors, "numerics.dt");
    assert!(e.message.contains("stability limit"), "{}", e.message);
    // Δs/c = 3 m / 5123 m/s = 5.86e-4 s: the friction springs lower it a little.
    assert!(e.message.contains("5.8"), "{}", e.message);
    // "auto" takes a safe fraction of that limit and validates.
    c.numerics.dt = TimeStep::Keyword("auto".into());
    assert_eq!(validate(&c), vec![]);
    c.numerics.dt = TimeStep::Keyword("fast".into());
    assert!(find(&validate(&c), "numerics.dt").message.contains("auto"));
}

#[test]
fn a_run_too_large_says_its_size() {
    let mut c = paper_case();
    c.numerics.ds_m = 0.05;
    c.numerics.dt = TimeStep::Keyword("auto".into());
    c.numerics.duration_s = 3000.0;
    let errors = validate(&c);
    let e = find(&errors, "numerics.duration_s");
    assert!(e.message.contains("node-steps"), "{}", e.message);
    let mut c = paper_case();
    c.numerics.record_interval_s = 4e-4;
    c.numerics.snapshot_times_s = (0..200).map(|k| k as f64 * 0.15).collect();
    c.numerics.probe_md_m = (0..50).map(|k| k as f64 * 60.0).collect();
    c.numerics.duration_s = 3000.0;
    c.numerics.ds_m = 3.0;
    let errors = validate(&c);
    assert!(
        errors.iter().any(|e| e.message.contains("MB")),
        "{errors:?}"
    );
}

#[test]
fn decoding_names_the_field_with_the_wrong_type() {
    let mut v = serde_json::to_value(paper_case()).unwrap();
    v["oscillators"][1]["frequency_hz"] = serde_json::json!("five");
    let errors = from_value(v).unwrap_err();
    assert_eq!(errors[0].field, "oscillators[1].frequency_hz");
    let mut v = serde_json::to_value(paper_case()).unwrap();
    v["fluid"]["densty_kg_m3"] = serde_json::json!(1200);
    let errors = from_value(v).unwrap_err();
    assert!(errors[0].message.contains("densty_kg_m3"), "{errors:?}");
    let errors = from_json("{ not json").unwrap_err();
    assert!(!errors[0].message.is_empty());
}

#[test]
fn unknown_schema_versions_are_refused_with_a_reason() {
    let mut v = serde_json::to_value(paper_case()).unwrap();
    v["schema_version"] = serde_json::json!(99);
    let errors = from_value(v).unwrap_err();
    assert_eq!(errors[0].field, "schema_version");
    assert!(errors[0].message.contains("99"));
}

#[test]
fn json_round_trip_is_exact() {
    for (name, _) in preset_names() {
        let c = preset(name).unwrap();
        let text = serde_json::to_string(&c).unwrap();
        assert_eq!(from_json(&text).unwrap(), c);
    }
}

#[test]
fn the_page_refuses_runs_that_would_keep_a_tab_busy_for_long() {
    // Ten times the paper case's node-steps runs natively but not in the page.
    let mut c = paper_case();
    c.numerics.duration_s = 300.0;
    assert_eq!(validate(&c), vec![]);
    let errors = validate_with_limits(&c, &PAGE_LIMITS);
    let e = find(&errors, "numerics.duration_s");
    assert!(e.message.contains("6e8"), "{}", e.message);
    assert_eq!(validate_with_limits(&paper_case(), &PAGE_LIMITS), vec![]);
}

#[test]
fn values_the_model_would_silently_ignore_are_refused() {
    let mut c = paper_case();
    c.operation.wob = WobSchedule::Constant { force_n: -10e3 };
    c.string[0].length_m = -5.0;
    c.oscillators[0].start_time_s = 45.0;
    c.numerics.record_interval_s = 31.0;
    let errors = validate(&c);
    for field in [
        "operation.wob.force_n",
        "string[0].length_m",
        "oscillators[0].start_time_s",
        "numerics.record_interval_s",
    ] {
        assert!(
            fields(&errors).contains(&field),
            "{field} missing: {errors:?}"
        );
    }
    assert!(find(&errors, "oscillators[0].start_time_s")
        .message
        .contains("never work"));
}

#[test]
fn a_space_step_too_small_to_count_nodes_is_refused_by_name() {
    // Issue 15: a mistyped exponent made the node count wrap around and the grid's allocation
    // panic inside validation.
    for ds in [1e-300, 5e-324, 1e-9] {
        let mut c = paper_case();
        c.numerics.ds_m = ds;
        for errors in [validate(&c), validate_with_limits(&c, &PAGE_LIMITS)] {
            let e = find(&errors, "numerics.ds_m");
            assert!(e.message.contains("nodes is more than"), "{}", e.message);
            assert_eq!(errors.len(), 1, "{errors:?}");
        }
    }
    let mut c = paper_case();
    c.numerics.ds_m = 1e-300;
    let e = validate_with_limits(&c, &PAGE_LIMITS).remove(0);
    assert!(e.message.starts_with("3.000e303 nodes"), "{}", e.message);
    // The smallest step the page takes for this well is named.
    assert!(e.message.contains("0.060 m"), "{}", e.message);
}

#[test]
fn a_time_step_too_small_to_count_steps_is_refused_by_name() {
    let mut c = paper_case();
    c.numerics.dt = TimeStep::Seconds(5e-324);
    c.numerics.record_interval_s = 5e-324;
    let errors = validate(&c);
    assert!(find(&errors, "numerics.duration_s")
        .message
        .contains("node-steps"));
}

#[test]
fn an_analysis_window_shorter_than_a_time_step_is_refused() {
    // The window's averages would be 0/0, and its extremes ±∞.
    let mut c = paper_case();
    c.numerics.analysis_start_s = Some(29.9999);
    let errors = validate(&c);
    let e = find(&errors, "numerics.analysis_end_s");
    assert!(
        e.message.contains("at least one time step"),
        "{}",
        e.message
    );
    c.numerics.analysis_start_s = Some(29.999);
    assert_eq!(validate(&c), vec![]);
}

#[test]
fn more_oscillators_than_a_case_may_have_are_refused() {
    let mut c = paper_case();
    let tool = c.oscillators[0].clone();
    c.oscillators = vec![tool; MAX_OSCILLATORS + 1];
    let errors = validate(&c);
    let e = find(&errors, "oscillators");
    assert!(e.message.contains("101 oscillators"), "{}", e.message);
    c.oscillators.pop();
    assert_eq!(validate(&c), vec![]);
}

#[test]
fn tables_of_hook_position_and_wob_keep_the_constant_forms_limits() {
    // A WOB table of 2^53 N was accepted (the constant WOB stops at 1e6 N) and made a valid
    // run of two billion node-steps; a hook table may not move the hook faster than 1 m/s.
    let mut c = paper_case();
    c.operation.wob = WobSchedule::Table {
        time_s: vec![0.0, 30.0],
        force_n: vec![40e3, 9_007_199_254_740_992.0],
    };
    c.operation.hook = HookMotion::Table {
        time_s: vec![0.0, 10.0, 10.5],
        position_m: vec![0.0, 0.04, 1.0],
    };
    let errors = validate(&c);
    assert!(find(&errors, "operation.wob.force_n[1]")
        .message
        .contains("between 0 and 1000000 N"));
    let e = find(&errors, "operation.hook.position_m[2]");
    assert!(e.message.contains("at 1.920 m/s"), "{}", e.message);
    assert_eq!(errors.len(), 2, "{errors:?}");
    c.operation.wob = WobSchedule::Table {
        time_s: vec![0.0, 30.0],
        force_n: vec![40e3, 1e6],
    };
    c.operation.hook = HookMotion::Table {
        time_s: vec![0.0, 10.0, 11.0],
        position_m: vec![0.0, 0.04, -0.96],
    };
    assert_eq!(validate(&c), vec![]);
}

#[test]
fn numeric_problems_carry_the_value_the_limit_and_the_unit() {
    let mut c = paper_case();
    c.well.td_md_m = -5.0;
    c.friction.mu_static = 2.0;
    let errors = validate(&c);
    let td = find(&errors, "well.td_md_m");
    assert_eq!(
        (td.value, td.limit, td.unit.as_deref()),
        (Some(-5.0), Some(0.0), Some("m"))
    );
    let mu = find(&errors, "friction.mu_static");
    assert_eq!(
        (mu.value, mu.limit, mu.unit.as_deref()),
        (Some(2.0), Some(1.5), Some(""))
    );
    assert_eq!(mu.range, Some([0.0, 1.5]));
    assert_eq!(td.range, None);
}

#[test]
fn every_error_crosses_the_boundary_in_one_shape() {
    let mut c = paper_case();
    c.well.td_md_m = -5.0;
    let invalid = slidelab::Error::from(validate(&c));
    let v = serde_json::to_value(invalid.report()).unwrap();
    assert_eq!(v["kind"], "invalid");
    assert_eq!(v["fields"][0]["field"], "well.td_md_m");
    assert_eq!(v["fields"][0]["value"], -5.0);
    assert!(
        v["message"].as_str().unwrap().contains("well.td_md_m"),
        "{v}"
    );
    assert!(v.get("td_m").is_none());

    // A depth of a limit search keeps its TD, a divergence its kind.
    let at_depth = slidelab::Error::from(slidelab::study::limit::CheckError::Diverged {
        td_m: 4210.0,
        message: "the solution became non-finite".into(),
    });
    let v = serde_json::to_value(at_depth.report()).unwrap();
    assert_eq!(
        (v["kind"].as_str(), v["td_m"].as_f64()),
        (Some("diverged"), Some(4210.0))
    );
    assert_eq!(v["fields"], serde_json::json!([]));
    assert!(
        v["message"].as_str().unwrap().starts_with("at TD 4210.0 m"),
        "{v}"
    );
}
