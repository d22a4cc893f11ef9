//! The crate's layering: the modules under `src/` form a graph without circles, with the case
//! schema at the bottom (it knows nothing of the solver). Read from the source itself, so a
//! new `use` that closes a circle fails here rather than in a newcomer's head.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The crate's top-level modules, and what the crate root re-exports from which of them.
const MODULES: &[&str] = &[
    "case", "well", "string", "statics", "dynamics", "study", "plot", "error", "export", "wasm",
];
const ROOT_REEXPORTS: &[(&str, &str)] = &[
    ("validate", "dynamics"),
    ("validate_with_limits", "dynamics"),
    ("NATIVE_LIMITS", "dynamics"),
    ("PAGE_LIMITS", "dynamics"),
    ("Error", "error"),
];

fn source_files(path: &Path, out: &mut Vec<String>) {
    if path.is_dir() {
        for entry in std::fs::read_dir(path).unwrap() {
            source_files(&entry.unwrap().path(), out);
        }
    } else if path.is_file() && path.extension().is_some_and(|e| e == "rs") {
        out.push(std::fs::read_to_string(path).unwrap());
    }
}

/// The modules each module's code (comments aside) names through `crate::`.
fn dependencies() -> BTreeMap<&'static str, BTreeSet<&'static str>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut graph = BTreeMap::new();
    for &m in MODULES {
        let mut texts = Vec::new();
        source_files(&src.join(m), &mut texts);
        source_files(&src.join(format!("{m}.rs")), &mut texts);
        assert!(!texts.is_empty(), "no source for module {m}");
        let mut deps = BTreeSet::new();
        for text in &texts {
            for line in text.lines() {
                let code = line.split("//").next().unwrap_or("");
                for (k, _) in code.match_indices("crate::") {
                    let rest = &code[k + "crate::".len()..];
                    let name: String = rest
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    let target = MODULES.iter().copied().find(|x| *x == name).or_else(|| {
                        ROOT_REEXPORTS
                            .iter()
                            .find(|(n, _)| *n == name)
                            .map(|(_, m)| *m)
                    });
                    match target {
                        Some(t) if t != m => {
                            deps.insert(t);
                        }
                        Some(_) => {}
                        None => panic!("{m} names crate::{name}, which this test does not know"),
                    }
                }
            }
        }
        graph.insert(m, deps);
    }
    graph
}

#[test]
fn the_case_schema_knows_nothing_of_the_solver() {
    let graph = dependencies();
    assert_eq!(
        graph["case"],
        BTreeSet::new(),
        "case uses {:?}",
        graph["case"]
    );
    assert!(graph["plot"].is_empty(), "plot uses {:?}", graph["plot"]);
}

#[test]
fn the_modules_form_no_circle() {
    let graph = dependencies();
    // Depth-first search; a module met again while on the stack closes a circle.
    fn visit<'a>(
        m: &'a str,
        graph: &BTreeMap<&'a str, BTreeSet<&'a str>>,
        stack: &mut Vec<&'a str>,
        done: &mut BTreeSet<&'a str>,
    ) {
        if done.contains(m) {
            return;
        }
        if let Some(k) = stack.iter().position(|x| *x == m) {
            panic!("circle: {} -> {m}", stack[k..].join(" -> "));
        }
        stack.push(m);
        for d in &graph[m] {
            visit(d, graph, stack, done);
        }
        stack.pop();
        done.insert(m);
    }
    let mut done = BTreeSet::new();
    for m in graph.keys() {
        visit(m, &graph, &mut Vec::new(), &mut done);
    }
    // The solver sits below the studies, and nothing but the binding and the error's
    // conversions sits above the studies.
    assert!(graph["dynamics"].contains("case") && !graph["dynamics"].contains("study"));
}
