//! The study and design files' JSON Schemas (`slidelab schema study`, `slidelab schema design`):
//! they carry their `$id`s, every example study (the README's, the fuzz seeds') and a design and
//! a study of every preset pass them, and a file the decoder refuses (unknown field or kind,
//! missing field, wrong type) is refused by the schema too.

use serde_json::{json, Value};
use slidelab::case;
use slidelab::study::{design, sweep};
use std::path::Path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn validator(schema: &Value) -> jsonschema::Validator {
    jsonschema::validator_for(schema).expect("the schema is a valid JSON Schema")
}

fn errors(v: &jsonschema::Validator, instance: &Value) -> Vec<String> {
    v.iter_errors(instance)
        .map(|e| format!("{}: {e}", e.instance_path))
        .collect()
}

/// The studies the repository shows: the README's example and the fuzz seeds.
fn example_studies() -> Vec<(String, Value)> {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let at = readme
        .find("A study file names a case")
        .expect("the README's study example");
    let block = &readme[at..];
    let start = block.find("```\n").unwrap() + 4;
    let end = start + block[start..].find("```").unwrap();
    let mut out = vec![(
        "README".to_string(),
        serde_json::from_str(&block[start..end]).expect("the README's study is JSON"),
    )];
    let seeds = root().join("fuzz/seeds/study_json");
    let mut files: Vec<_> = std::fs::read_dir(&seeds)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        out.push((
            f.display().to_string(),
            serde_json::from_str(&text).unwrap(),
        ));
    }
    assert!(out.len() >= 4, "{} studies", out.len());
    out
}

fn a_design(base: Value) -> Value {
    json!({"schema_version": 1, "case": base, "pressure_budget_pa": 6e6,
           "pressure_drop_per_tool_pa": 2.5e6, "endurance_limit_pa": 2.4e8,
           "ultimate_strength_pa": 6.9e8, "counts": [1, 2], "spacings_m": [300]})
}

#[test]
fn the_schemas_name_themselves() {
    for (schema, id, title) in [
        (
            sweep::json_schema(),
            sweep::SCHEMA_ID,
            "SlideLab sweep study",
        ),
        (
            design::json_schema(),
            design::SCHEMA_ID,
            "SlideLab oscillator design",
        ),
    ] {
        assert_eq!(schema["$id"], id);
        assert_eq!(schema["title"], title);
        assert_eq!(
            schema["$schema"],
            "https://json-schema.org/draft/2020-12/schema"
        );
        assert_ne!(schema["$id"], case::schema_id());
    }
}

#[test]
fn every_example_study_and_every_preset_pass_the_schemas_and_the_decoder() {
    let studies = validator(&sweep::json_schema());
    for (name, study) in example_studies() {
        assert!(sweep::from_json(&study.to_string()).is_ok(), "{name}");
        assert_eq!(errors(&studies, &study), Vec::<String>::new(), "{name}");
    }
    let designs = validator(&design::json_schema());
    for (name, _) in case::preset_names() {
        let base = serde_json::to_value(case::preset(name).unwrap()).unwrap();
        let study = json!({"schema_version": 1, "case": base.clone(),
            "parameters": [{"kind": "field", "path": "friction.mu_static", "values": [0.2, 0.3]}]});
        assert!(sweep::from_json(&study.to_string()).is_ok(), "{name}");
        assert_eq!(
            errors(&studies, &study),
            Vec::<String>::new(),
            "study of {name}"
        );
        let d = a_design(base);
        assert!(design::from_json(&d.to_string()).is_ok(), "{name}");
        assert_eq!(
            errors(&designs, &d),
            Vec::<String>::new(),
            "design of {name}"
        );
        let by_name = json!({"schema_version": 1, "preset": name, "pressure_budget_pa": 6e6,
            "endurance_limit_pa": 2.4e8, "ultimate_strength_pa": 6.9e8});
        assert_eq!(errors(&designs, &by_name), Vec::<String>::new(), "{name}");
    }
}

/// What an edit does, the edit, and the JSON pointer the schema's error must be under.
type Edit = (&'static str, fn(&mut Value), &'static str);

/// Each change makes a file the decoder refuses; the schema must refuse it too, at that field.
#[test]
fn what_the_decoder_refuses_the_schemas_refuse() {
    let studies = validator(&sweep::json_schema());
    let base = example_studies().remove(0).1;
    let edits: [Edit; 6] = [
        ("an unknown field", |s| s["colour"] = json!("red"), ""),
        (
            "an unknown parameter kind",
            |s| s["parameters"][0]["kind"] = json!("spiral"),
            "/parameters/0",
        ),
        (
            "a parameter's unknown field",
            |s| s["parameters"][0]["step"] = json!(2),
            "/parameters/0",
        ),
        (
            "no parameters",
            |s| {
                s.as_object_mut().unwrap().remove("parameters");
            },
            "",
        ),
        (
            "values that are not numbers",
            |s| s["parameters"][0]["values"] = json!(["a"]),
            "/parameters/0",
        ),
        (
            "a base case with a wrong type",
            |s| {
                s.as_object_mut().unwrap().remove("preset");
                s["case"] = serde_json::to_value(case::preset("paper").unwrap()).unwrap();
                s["case"]["well"]["td_md_m"] = json!("deep");
            },
            "/case",
        ),
    ];
    for (what, edit, at) in edits {
        let mut s = base.clone();
        edit(&mut s);
        let decoded = sweep::from_json(&s.to_string()).and_then(|s| sweep::plan(&s).map(|_| ()));
        assert!(decoded.is_err(), "the decoder takes {what}");
        let found = errors(&studies, &s);
        assert!(
            found.iter().any(|e| e.starts_with(at)),
            "the schema takes {what} (at {at:?}): {found:?}"
        );
    }
    let designs = validator(&design::json_schema());
    let d = a_design(serde_json::to_value(case::preset("paper").unwrap()).unwrap());
    for missing in [
        "pressure_budget_pa",
        "endurance_limit_pa",
        "ultimate_strength_pa",
    ] {
        let mut d = d.clone();
        d.as_object_mut().unwrap().remove(missing);
        assert!(design::from_json(&d.to_string()).is_err(), "{missing}");
        let found = errors(&designs, &d);
        assert!(
            found.iter().any(|e| e.contains(missing)),
            "{missing}: {found:?}"
        );
    }
}
