//! The fuzzing seed corpus, replayed as regression inputs on every test run: the valid seeds
//! decode and validate, the invalid ones are refused with messages.

use std::path::Path;

fn seeds(dir: &str) -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/seeds")
        .join(dir);
    let mut out: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| {
            let p = e.unwrap().path();
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    assert!(!out.is_empty());
    out
}

#[test]
fn case_seeds_decode_and_only_the_invalid_one_is_refused() {
    for (name, text) in seeds("case_json") {
        let case = slidelab::case::from_json(&text).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let problems = slidelab::validate(&case);
        if name.starts_with("invalid") {
            assert!(
                problems
                    .iter()
                    .any(|p| p.field == "string[0].inner_diameter_m"),
                "{name}: {problems:?}"
            );
        } else {
            assert_eq!(problems, vec![], "{name}");
        }
    }
}

#[test]
fn study_seeds_expand() {
    for (name, text) in seeds("study_json") {
        let study =
            slidelab::study::sweep::from_json(&text).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let cases =
            slidelab::study::sweep::expand(&study).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        assert!(!cases.is_empty());
    }
}

#[test]
fn survey_seeds_parse_or_name_the_bad_cell() {
    for (name, text) in seeds("survey_csv") {
        let r = slidelab::case::parse_survey_csv(&text);
        if name.starts_with("bad") {
            let e = r.unwrap_err();
            assert!(e[0].message.contains("row 4, column 2"), "{name}: {e:?}");
        } else {
            assert!(r.unwrap().len() >= 3, "{name}");
        }
    }
}
