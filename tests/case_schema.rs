//! The case file's JSON Schema (`slidelab schema`, shipped as docs/slidelab-case.schema.json):
//! it is the one the types make, every field has a description, every preset and every valid
//! seed passes it, and a file the decoder refuses (wrong type, unknown field, missing field,
//! unknown kind) is refused by the schema for the same field.

use jsonschema::error::ValidationErrorKind;
use jsonschema::ValidationError;
use serde_json::{json, Value};
use slidelab::case;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn validator() -> jsonschema::Validator {
    jsonschema::validator_for(&case::json_schema()).expect("the schema is a valid JSON Schema")
}

/// `oscillators[2].md_m` as a JSON pointer, `/oscillators/2/md_m`.
fn pointer(serde_path: &str) -> String {
    let mut out = String::new();
    for part in serde_path.split('.').filter(|p| !p.is_empty()) {
        let mut rest = part;
        let name_end = rest.find('[').unwrap_or(rest.len());
        if name_end > 0 {
            out.push('/');
            out.push_str(&rest[..name_end]);
        }
        rest = &rest[name_end..];
        while let Some(close) = rest.find(']') {
            out.push('/');
            out.push_str(&rest[1..close]);
            rest = &rest[close + 1..];
        }
    }
    out
}

/// The field a decoding error is about: its path, and for a missing or unknown field that
/// field's name under it.
fn decoder_field(e: &case::FieldError) -> String {
    let mut p = pointer(&e.field);
    for what in ["missing field `", "unknown field `"] {
        if let Some(k) = e.message.find(what) {
            let name = &e.message[k + what.len()..];
            let name = &name[..name.find('`').unwrap()];
            // An unknown field's path already ends with it, except inside a tagged enum.
            if !p.ends_with(&format!("/{name}")) {
                p.push('/');
                p.push_str(name);
            }
        }
    }
    p
}

/// The fields the schema's errors are about, looking inside a tagged enum's `oneOf` at the
/// variant whose `kind` matched (or naming `kind` when none did).
fn schema_fields(errors: &[ValidationError], out: &mut Vec<String>) {
    for e in errors {
        let at = e.instance_path.to_string();
        match &e.kind {
            ValidationErrorKind::Required { property } => {
                out.push(format!("{at}/{}", property.as_str().unwrap_or("?")))
            }
            ValidationErrorKind::AdditionalProperties { unexpected } => {
                out.extend(unexpected.iter().map(|u| format!("{at}/{u}")))
            }
            ValidationErrorKind::OneOfNotValid { context }
            | ValidationErrorKind::AnyOf { context } => {
                // The branches that got past their type and their tag: the value's real shape.
                let tag = format!("{at}/kind");
                let here = |b: &ValidationError| {
                    let p = b.instance_path.to_string();
                    p == tag
                        || (p == at
                            && matches!(
                                b.kind,
                                ValidationErrorKind::Type { .. }
                                    | ValidationErrorKind::Constant { .. }
                                    | ValidationErrorKind::Enum { .. }
                            ))
                };
                let matched: Vec<_> = context
                    .iter()
                    .filter(|branch| !branch.iter().any(&here))
                    .collect();
                if matched.is_empty() {
                    let tagged = context
                        .iter()
                        .flatten()
                        .any(|b| b.instance_path.to_string() == tag);
                    out.push(if tagged { tag } else { at });
                } else {
                    for branch in matched {
                        schema_fields(branch, out);
                    }
                }
            }
            _ => out.push(at),
        }
    }
}

fn schema_errors(v: &jsonschema::Validator, instance: &Value) -> Vec<String> {
    let errors: Vec<ValidationError> = v.iter_errors(instance).collect();
    let mut out = vec![];
    schema_fields(&errors, &mut out);
    out
}

/// A refusal by the decoder is matched by the schema when the schema names the same field, or,
/// where the decoder stops at a tagged object (`kind`), a field inside it.
fn same_field(decoder: &str, schema: &[String]) -> bool {
    schema
        .iter()
        .any(|s| s == decoder || (!decoder.is_empty() && s.starts_with(&format!("{decoder}/"))))
}

fn check_refused_alike(v: &jsonschema::Validator, what: &str, instance: &Value) {
    let decoded = case::from_value(instance.clone());
    let errors = decoded.expect_err(&format!("{what}: the decoder accepts it"));
    let field = decoder_field(&errors[0]);
    let schema = schema_errors(v, instance);
    assert!(
        same_field(&field, &schema),
        "{what}: the decoder names {field} ({}), the schema {schema:?}",
        errors[0].message
    );
}

/// A case's file as `slidelab preset` writes it, with its `"$schema"`.
fn as_file(c: &case::Case) -> Value {
    let mut v = serde_json::to_value(c).unwrap();
    v.as_object_mut()
        .unwrap()
        .insert("$schema".into(), json!(case::SCHEMA_FILE));
    v
}

#[test]
fn the_shipped_schema_is_the_one_the_types_make() {
    let path = root().join("docs").join(case::SCHEMA_FILE);
    let shipped = std::fs::read_to_string(&path).unwrap_or_default();
    let made = serde_json::to_string_pretty(&case::json_schema()).unwrap() + "\n";
    assert!(
        shipped == made,
        "{} is stale: write it again with `cargo run --release -- schema > docs/{}`",
        path.display(),
        case::SCHEMA_FILE
    );
}

#[test]
fn every_field_has_a_description() {
    fn walk(at: &str, v: &Value, missing: &mut Vec<String>) {
        match v {
            Value::Object(m) => {
                if let Some(Value::Object(props)) = m.get("properties") {
                    for (k, p) in props {
                        // A variant's tag says only which variant; its variant's text says more.
                        if k != "kind" && p.get("description").is_none() {
                            missing.push(format!("{at}/{k}"));
                        }
                    }
                }
                for (k, x) in m {
                    walk(&format!("{at}/{k}"), x, missing);
                }
            }
            Value::Array(a) => {
                for (k, x) in a.iter().enumerate() {
                    walk(&format!("{at}/{k}"), x, missing);
                }
            }
            _ => {}
        }
    }
    let mut missing = vec![];
    walk("", &case::json_schema(), &mut missing);
    assert_eq!(missing, Vec::<String>::new());
}

#[test]
fn every_preset_passes_with_its_schema_key() {
    let v = validator();
    for &(name, _) in case::preset_names() {
        let file = as_file(&case::preset(name).unwrap());
        assert_eq!(schema_errors(&v, &file), Vec::<String>::new(), "{name}");
        let back = case::from_value(file).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        assert_eq!(back, case::preset(name).unwrap(), "{name}");
    }
}

/// Valid seeds pass; a seed the decoder refuses fails for the same field; where `validate`
/// finds range problems, the schema finds none that `validate` does not name.
#[test]
fn every_case_seed_is_judged_as_the_decoder_and_validate_judge_it() {
    let v = validator();
    let mut seen = 0;
    for dir in ["fuzz/seeds/case_json", "tests/fuzz-links-seeds/presets"] {
        for entry in std::fs::read_dir(root().join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_none_or(|e| e != "json") {
                continue;
            }
            let what = path.display().to_string();
            let text = std::fs::read_to_string(&path).unwrap();
            let instance: Value = serde_json::from_str(&text).unwrap();
            let schema = schema_errors(&v, &instance);
            match case::from_json(&text) {
                Err(_) => check_refused_alike(&v, &what, &instance),
                Ok(c) => {
                    let problems: Vec<String> = slidelab::validate(&c)
                        .iter()
                        .map(|p| pointer(&p.field))
                        .collect();
                    for s in &schema {
                        assert!(
                            problems.contains(s),
                            "{what}: schema {s}, validate {problems:?}"
                        );
                    }
                }
            }
            seen += 1;
        }
    }
    assert!(seen >= 10, "{seen} seeds");
}

/// Schema-level mistakes in a hand-edited file, at every level of the case.
#[test]
fn a_file_the_decoder_refuses_fails_the_schema_for_the_same_field() {
    let v = validator();
    let paper = as_file(&case::paper_case());
    let set = |p: &str, x: Value| {
        let mut c = paper.clone();
        let (parent, key) = p.rsplit_once('/').unwrap();
        match c.pointer_mut(parent).unwrap() {
            Value::Object(m) => {
                m.insert(key.to_string(), x);
            }
            Value::Array(a) => a[key.parse::<usize>().unwrap()] = x,
            _ => panic!("{p}"),
        }
        c
    };
    let remove = |p: &str| {
        let mut c = paper.clone();
        let (parent, key) = p.rsplit_once('/').unwrap();
        c.pointer_mut(parent)
            .unwrap()
            .as_object_mut()
            .unwrap()
            .remove(key)
            .unwrap_or_else(|| panic!("{p}"));
        c
    };
    let cases = [
        ("schema_version as text", set("/schema_version", json!("1"))),
        ("name as a number", set("/name", json!(3))),
        ("an unknown top-level field", set("/comment", json!("x"))),
        ("$schema as a number", set("/$schema", json!(5))),
        ("no fluid", remove("/fluid")),
        ("td as text", set("/well/td_md_m", json!("deep"))),
        ("no td", remove("/well/td_md_m")),
        (
            "an unknown trajectory",
            set("/well/trajectory/kind", json!("spiral")),
        ),
        (
            "an unknown trajectory field",
            set("/well/trajectory/extra", json!(1)),
        ),
        ("no kick-off", remove("/well/trajectory/kop_md_m")),
        ("hole as an object", set("/hole", json!({}))),
        ("a null diameter", set("/hole/0/diameter_m", json!(null))),
        ("an unknown hole field", set("/hole/0/colour", json!("red"))),
        ("a length as a list", set("/string/0/length_m", json!([1]))),
        ("no string OD", remove("/string/0/outer_diameter_m")),
        (
            "density as a boolean",
            set("/fluid/density_kg_m3", json!(true)),
        ),
        (
            "an unknown transition",
            set("/friction/transition/kind", json!("linear")),
        ),
        (
            "an unknown normal force model",
            set("/friction/normal_force", json!("hard")),
        ),
        (
            "buckling contact as text",
            set("/friction/buckling_contact", json!("yes")),
        ),
        (
            "hook speed as text",
            set("/operation/hook/speed_m_per_s", json!("fast")),
        ),
        (
            "a constant WOB without force",
            set("/operation/wob", json!({"kind": "constant"})),
        ),
        (
            "a pulse without duty",
            set(
                "/oscillators/0/waveform",
                json!({"kind": "half_sine_pulse"}),
            ),
        ),
        (
            "an unknown waveform",
            set("/oscillators/0/waveform/kind", json!("saw")),
        ),
        (
            "an unknown oscillator field",
            set("/oscillators/0/phase_deg", json!(0)),
        ),
        (
            "oscillator depth as text",
            set("/oscillators/0/md_m", json!("2500")),
        ),
        ("dt as a boolean", set("/numerics/dt", json!(true))),
        (
            "settle with a text maximum",
            set("/numerics/settle", json!({"max_duration_s": "x"})),
        ),
        ("a probe as text", set("/numerics/probe_md_m", json!(["a"]))),
        ("no record interval", remove("/numerics/record_interval_s")),
    ];
    for (what, instance) in &cases {
        check_refused_alike(&v, what, instance);
    }
}

#[test]
fn old_files_without_schema_key_and_the_auto_time_step_pass() {
    let v = validator();
    let mut c = serde_json::to_value(case::paper_case()).unwrap();
    assert_eq!(schema_errors(&v, &c), Vec::<String>::new());
    c["numerics"]["dt"] = json!("auto");
    assert_eq!(schema_errors(&v, &c), Vec::<String>::new());
    // Any other word decodes but is refused by both the schema and `validate`.
    c["numerics"]["dt"] = json!("fast");
    assert_eq!(schema_errors(&v, &c), vec!["/numerics/dt".to_string()]);
    let decoded = case::from_value(c).unwrap();
    assert!(slidelab::validate(&decoded)
        .iter()
        .any(|p| p.field == "numerics.dt"));
}

#[test]
fn the_command_line_prints_the_schema_and_names_it_in_presets() {
    let bin = env!("CARGO_BIN_EXE_slidelab");
    let out = std::process::Command::new(bin)
        .arg("schema")
        .output()
        .unwrap();
    assert!(out.status.success());
    let printed: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(printed, case::json_schema());
    let out = std::process::Command::new(bin)
        .args(["preset", "long_lateral"])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.starts_with(&format!("{{\n  \"$schema\": \"{}\",", case::SCHEMA_FILE)),
        "{}",
        &text[..80]
    );
    assert!(case::from_json(&text).is_ok());
}
