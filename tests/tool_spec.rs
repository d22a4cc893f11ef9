//! Tools given by their spec: the force amplitude is ΔP × pump-open area and the frequency
//! follows the fluid's flow rate (proportionally or by a table); the solver, the studies and
//! the design's pressure budget all use those numbers.

use serde_json::{json, Value};
use slidelab::case::{self, Case, FrequencyLaw, ToolSpec};
use slidelab::dynamics::{RunDigest, Simulation};
use slidelab::study::design::{self, Design, Envelope};
use slidelab::study::sweep::{self, Parameter, Study};

/// The paper's case, short, with its flow rate set and its four tools as `tools` gives them.
fn case_json(flow_m3_s: f64, tools: Value) -> Value {
    let mut c = case::paper_case();
    c.fluid.flow_rate_m3_per_s = flow_m3_s;
    c.numerics.duration_s = 1.0;
    c.numerics.snapshot_times_s = vec![0.5];
    let mut v = serde_json::to_value(c).unwrap();
    v["oscillators"] = tools;
    v
}

/// Four tools at the paper's depths, each `tool` plus its MD.
fn four(tool: Value) -> Value {
    Value::Array(
        [800.0, 1430.0, 2070.0, 2700.0]
            .iter()
            .map(|md| {
                let mut t = tool.clone();
                t["md_m"] = json!(md);
                t
            })
            .collect(),
    )
}

fn spec_tool(frequency: Value) -> Value {
    json!({
        "name": "by spec",
        "waveform": {"kind": "sine"},
        "spec": {"pressure_pulse_pa": 3.8e6, "pump_open_area_m2": 0.0097, "frequency": frequency}
    })
}

fn decode(v: Value) -> Case {
    case::from_value(v).unwrap_or_else(|e| panic!("{e:?}"))
}

fn run(c: &Case) -> (RunDigest, Vec<f64>) {
    assert!(
        slidelab::validate(c).is_empty(),
        "{:?}",
        slidelab::validate(c)
    );
    let out = Simulation::new(c).run().unwrap();
    (out.digest, out.hook_load_n)
}

#[test]
fn pressure_times_area_and_the_linear_law_give_the_force_and_frequency() {
    let c = decode(case_json(
        0.030,
        four(spec_tool(
            json!({"kind": "linear", "hz_per_m3_per_s": 450.0}),
        )),
    ));
    for o in &c.oscillators {
        assert_eq!(o.amplitude_n, 3.8e6 * 0.0097);
        assert_eq!(o.frequency_hz, 450.0 * 0.030);
    }
    assert!((c.oscillators[0].amplitude_n - 36_860.0).abs() < 1e-6);
    assert!((c.oscillators[0].frequency_hz - 13.5).abs() < 1e-12);
}

#[test]
fn a_table_law_interpolates_and_holds_beyond_its_ends() {
    let table = json!({"kind": "table", "flow_rate_m3_per_s": [0.02, 0.03, 0.04], "frequency_hz": [8.0, 12.0, 18.0]});
    let at =
        |q: f64| decode(case_json(q, four(spec_tool(table.clone())))).oscillators[0].frequency_hz;
    assert_eq!(at(0.02), 8.0);
    assert_eq!(at(0.03), 12.0);
    assert!((at(0.025) - 10.0).abs() < 1e-12);
    assert!((at(0.035) - 15.0).abs() < 1e-12);
    // Beyond the table the end values hold: no extrapolation to a frequency the tool never makes.
    assert_eq!(at(0.01), 8.0);
    assert_eq!(at(0.06), 18.0);
}

#[test]
fn a_spec_form_case_runs_bit_for_bit_as_its_force_and_frequency() {
    for frequency in [
        json!({"kind": "linear", "hz_per_m3_per_s": 450.0}),
        json!({"kind": "table", "flow_rate_m3_per_s": [0.02, 0.04], "frequency_hz": [9.0, 17.0]}),
    ] {
        let by_spec = decode(case_json(0.030, four(spec_tool(frequency))));
        let (amplitude, hz) = (
            by_spec.oscillators[0].amplitude_n,
            by_spec.oscillators[0].frequency_hz,
        );
        let by_force = decode(case_json(
            0.030,
            four(
                json!({"name": "by spec", "amplitude_n": amplitude, "frequency_hz": hz, "waveform": {"kind": "sine"}}),
            ),
        ));
        let (a, a_hook) = run(&by_spec);
        let (b, b_hook) = run(&by_force);
        assert_eq!(a, b);
        assert_eq!(
            a_hook.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            b_hook.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
    }
}

#[test]
fn the_file_keeps_the_spec_form_and_decodes_to_the_same_case() {
    let c = decode(case_json(
        0.030,
        four(spec_tool(
            json!({"kind": "linear", "hz_per_m3_per_s": 450.0}),
        )),
    ));
    let text = serde_json::to_string(&c).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        v["oscillators"][0]["spec"]["pressure_pulse_pa"],
        json!(3.8e6)
    );
    assert_eq!(case::from_json(&text).unwrap(), c);
    // A file whose derived numbers are stale (the spec edited by hand) gets the spec's.
    let mut stale = v.clone();
    stale["oscillators"][0]["amplitude_n"] = json!(1.0);
    stale["fluid"]["flow_rate_m3_per_s"] = json!(0.02);
    let again = decode(stale);
    assert_eq!(again.oscillators[0].amplitude_n, 3.8e6 * 0.0097);
    assert_eq!(again.oscillators[0].frequency_hz, 450.0 * 0.02);
}

#[test]
fn a_tool_needs_its_force_and_frequency_or_its_spec() {
    let errors = case::from_value(case_json(
        0.0,
        four(json!({"frequency_hz": 5.0, "waveform": {"kind": "sine"}})),
    ))
    .unwrap_err();
    assert_eq!(errors[0].field, "oscillators[0]");
    assert!(
        errors[0].message.contains("missing field `amplitude_n`"),
        "{errors:?}"
    );
    // The schema refuses it too.
    let schema = jsonschema::validator_for(&case::json_schema()).unwrap();
    assert!(!schema.is_valid(&case_json(
        0.0,
        four(json!({"frequency_hz": 5.0, "waveform": {"kind": "sine"}}))
    )));
    assert!(schema.is_valid(&case_json(
        0.03,
        four(spec_tool(
            json!({"kind": "linear", "hz_per_m3_per_s": 450.0})
        ))
    )));
}

#[test]
fn validation_names_the_spec_field_and_the_flow_rate_that_leaves_no_frequency() {
    // No flow: the linear law gives 0 Hz, which no tool runs at.
    let c = decode(case_json(
        0.0,
        four(spec_tool(
            json!({"kind": "linear", "hz_per_m3_per_s": 450.0}),
        )),
    ));
    let errors = slidelab::validate(&c);
    let e = errors
        .iter()
        .find(|e| e.field == "oscillators[0].frequency_hz")
        .unwrap_or_else(|| panic!("{errors:?}"));
    assert_eq!(
        (e.value, e.limit, e.unit.as_deref()),
        (Some(0.0), Some(0.01), Some("Hz"))
    );
    assert!(e.message.contains("flow rate"), "{}", e.message);

    let mut bad = spec_tool(
        json!({"kind": "table", "flow_rate_m3_per_s": [0.03, 0.02], "frequency_hz": [9.0, 17.0]}),
    );
    bad["spec"]["pump_open_area_m2"] = json!(-0.01);
    let errors = slidelab::validate(&decode(case_json(0.03, four(bad))));
    let fields: Vec<&str> = errors.iter().map(|e| e.field.as_str()).collect();
    assert!(
        fields.contains(&"oscillators[0].spec.pump_open_area_m2"),
        "{fields:?}"
    );
    assert!(
        fields.contains(&"oscillators[0].spec.frequency.flow_rate_m3_per_s[1]"),
        "{fields:?}"
    );
    let area = errors
        .iter()
        .find(|e| e.field == "oscillators[0].spec.pump_open_area_m2")
        .unwrap();
    assert_eq!(
        (area.value, area.unit.as_deref()),
        (Some(-0.01), Some("m²"))
    );

    // A NaN flow rate (which no file can carry, but code can set) is refused, not interpolated.
    let mut c = decode(case_json(
        0.03,
        four(spec_tool(
            json!({"kind": "table", "flow_rate_m3_per_s": [0.02, 0.04], "frequency_hz": [9.0, 17.0]}),
        )),
    ));
    c.fluid.flow_rate_m3_per_s = f64::NAN;
    c.resolve_tool_specs();
    assert!(c.oscillators[0].frequency_hz.is_nan());
    let fields: Vec<String> = slidelab::validate(&c)
        .into_iter()
        .map(|e| e.field)
        .collect();
    assert!(
        fields.contains(&"fluid.flow_rate_m3_per_s".to_string()),
        "{fields:?}"
    );
    assert!(
        fields.contains(&"oscillators[0].frequency_hz".to_string()),
        "{fields:?}"
    );

    // A case changed in code and not resolved again is refused rather than run on stale numbers.
    let mut c = decode(case_json(
        0.03,
        four(spec_tool(
            json!({"kind": "linear", "hz_per_m3_per_s": 450.0}),
        )),
    ));
    c.fluid.flow_rate_m3_per_s = 0.02;
    assert!(slidelab::validate(&c)
        .iter()
        .any(|e| e.field == "oscillators[0]"));
    c.resolve_tool_specs();
    assert!(slidelab::validate(&c).is_empty());
}

#[test]
fn the_twin_of_a_spec_form_case_has_no_force() {
    let c = decode(case_json(
        0.03,
        four(spec_tool(
            json!({"kind": "linear", "hz_per_m3_per_s": 450.0}),
        )),
    ));
    let twin = c.without_oscillators();
    assert!(twin
        .oscillators
        .iter()
        .all(|o| o.amplitude_n == 0.0 && o.spec.is_none()));
    assert!(slidelab::validate(&twin).is_empty());
    // Decoding the twin again (as the page and the workers do) keeps it without force.
    let again = case::from_value(serde_json::to_value(&twin).unwrap()).unwrap();
    assert_eq!(again, twin);
}

fn study(parameters: Vec<Parameter>) -> Study {
    Study {
        schema_version: 1,
        case: Some(case_json(
            0.03,
            four(spec_tool(
                json!({"kind": "linear", "hz_per_m3_per_s": 450.0}),
            )),
        )),
        preset: None,
        parameters,
    }
}

#[test]
fn a_sweep_of_the_flow_rate_moves_a_spec_form_tools_frequency() {
    let points = sweep::expand(&study(vec![Parameter::Field {
        path: "fluid.flow_rate_m3_per_s".into(),
        values: vec![0.02, 0.04],
    }]))
    .unwrap();
    let hz: Vec<f64> = points
        .iter()
        .map(|p| p.case.oscillators[3].frequency_hz)
        .collect();
    assert_eq!(hz, vec![450.0 * 0.02, 450.0 * 0.04]);
    assert!(points.iter().all(|p| p.case.oscillators[3].spec.is_some()));
}

#[test]
fn a_sweep_of_the_pressure_pulse_moves_the_force() {
    let points = sweep::expand(&study(vec![Parameter::Field {
        path: "oscillators[*].spec.pressure_pulse_pa".into(),
        values: vec![2e6, 4e6],
    }]))
    .unwrap();
    let force: Vec<f64> = points
        .iter()
        .map(|p| p.case.oscillators[0].amplitude_n)
        .collect();
    assert_eq!(force, vec![2e6 * 0.0097, 4e6 * 0.0097]);
}

#[test]
fn a_sweep_of_the_amplitude_runs_spec_form_tools_at_the_swept_force() {
    let points = sweep::expand(&study(vec![Parameter::Field {
        path: "oscillators[*].amplitude_n".into(),
        values: vec![10e3, 20e3],
    }]))
    .unwrap();
    for (p, force) in points.iter().zip([10e3, 20e3]) {
        for o in &p.case.oscillators {
            assert_eq!(o.amplitude_n, force);
            // The frequency is still what the spec gave at the case's flow rate.
            assert_eq!(o.frequency_hz, 450.0 * 0.03);
            assert!(o.spec.is_none());
        }
    }
}

fn design_file(pressure_drop_per_tool_pa: Option<f64>) -> Design {
    Design {
        schema_version: 1,
        case: Some(case_json(
            0.03,
            four(spec_tool(
                json!({"kind": "linear", "hz_per_m3_per_s": 450.0}),
            )),
        )),
        preset: None,
        pressure_budget_pa: 12e6,
        pressure_drop_per_tool_pa,
        endurance_limit_pa: 200e6,
        ultimate_strength_pa: 931e6,
        stress_concentration_factor: 1.0,
        counts: vec![1, 3, 4],
        spacings_m: vec![600.0],
        lowest_tool_above_bit_m: 300.0,
    }
}

#[test]
fn the_design_budget_counts_each_spec_form_tools_pressure_pulse() {
    let d = design_file(None);
    let plan = design::plan(&d).unwrap();
    let empty: [f64; 0] = [];
    let env = Envelope {
        md_m: &empty,
        axial_force_mean_n: &empty,
        axial_force_cycle_amplitude_n: &empty,
        steel_area_m2: &empty,
    };
    let pressures: Vec<(usize, f64, bool)> = plan
        .designs
        .iter()
        .map(|pd| {
            let c = design::evaluate(&d, &pd.design, &RunDigest::default(), env, 1.0);
            (c.count, c.pressure_pa, c.within_pressure)
        })
        .collect();
    // 3.8 MPa a tool against a 12 MPa budget: three tools fit, four do not.
    assert_eq!(
        pressures,
        vec![
            (1, 3.8e6, true),
            (3, 3.8e6 * 3.0, true),
            (4, 3.8e6 * 4.0, false)
        ]
    );
}

#[test]
fn a_design_file_gives_no_second_pressure_drop_for_spec_form_tools() {
    let errors = design::plan(&design_file(Some(3e6))).unwrap_err();
    assert_eq!(errors[0].field, "pressure_drop_per_tool_pa");
    assert!(errors[0].message.contains("spec"), "{errors:?}");
    // A case by force still needs the design file's figure.
    let mut d = design_file(None);
    d.case = None;
    d.preset = Some("paper".into());
    let errors = design::plan(&d).unwrap_err();
    assert_eq!(errors[0].field, "pressure_drop_per_tool_pa");
}

#[test]
fn the_example_tools_are_generic_and_give_their_stated_figures() {
    let tools = case::example_tools();
    assert_eq!(tools.len(), 3);
    for t in &tools {
        assert!(
            t.label.contains("Generic") && t.label.contains("example"),
            "{}",
            t.label
        );
    }
    let six = tools.iter().find(|t| t.id == "generic_6_75_in").unwrap();
    let ToolSpec {
        pressure_pulse_pa,
        pump_open_area_m2,
        frequency: FrequencyLaw::Linear { hz_per_m3_per_s },
    } = six.spec
    else {
        panic!("the examples have linear laws")
    };
    assert_eq!(
        (pressure_pulse_pa, pump_open_area_m2, hz_per_m3_per_s),
        (3.8e6, 0.0097, 450.0)
    );
    // The preset built from it is valid, and keeps the spec form through a file.
    let preset = case::preset("tools_by_spec").unwrap();
    assert!(
        slidelab::validate(&preset).is_empty(),
        "{:?}",
        slidelab::validate(&preset)
    );
    assert!(preset
        .oscillators
        .iter()
        .all(|o| o.spec.as_ref() == Some(&six.spec)));
    assert_eq!(preset.oscillators[0].frequency_hz, 450.0 * 0.030);
    let back = case::from_json(&serde_json::to_string(&preset).unwrap()).unwrap();
    assert_eq!(back, preset);
}
