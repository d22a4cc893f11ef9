//! The `slidelab` command line contract.

use std::io::Write;
use std::process::{Command, Stdio};

fn slidelab() -> Command {
    Command::new(env!("CARGO_BIN_EXE_slidelab"))
}

#[test]
fn preset_then_run_from_stdin_prints_the_summary() {
    let preset = slidelab().args(["preset", "paper"]).output().unwrap();
    assert!(preset.status.success());
    let mut case: serde_json::Value = serde_json::from_slice(&preset.stdout).unwrap();
    // A shorter run keeps the test quick; the contract is the same.
    case["numerics"]["duration_s"] = serde_json::json!(4.0);
    let dir = std::env::temp_dir().join(format!("slidelab-cli-{}", std::process::id()));
    let out = run_with_stdin(
        &["run", "-", "--out", dir.to_str().unwrap()],
        case.to_string(),
    );
    assert!(out.status.success());
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "friction_reduction",
        "mean_hook_load_n",
        "mean_hook_load_no_osc_n",
        "string_friction_n",
        "string_friction_no_osc_n",
        "string_avg_friction_coefficient",
        "string_avg_friction_coefficient_no_osc",
        "min_hook_load_n",
        "max_hook_load_n",
    ] {
        assert!(s[key].is_f64(), "{key} missing: {s}");
    }
    assert!(s["warnings"].is_array());
    // The numbers are the library's for the same case, each under its own name (a swapped or
    // mislabelled field fails here), and friction reduction is its definition. To the last
    // bit but one: serde_json's default float parsing (no `float_roundtrip`) may round the
    // printed digits to the neighbouring double.
    let lib = slidelab::study::run_pair(&slidelab::case::from_json(&case.to_string()).unwrap())
        .unwrap()
        .summary;
    let lib = serde_json::to_value(&lib).unwrap();
    let mut compared = 0;
    for (key, value) in lib.as_object().unwrap() {
        if let Some(x) = value.as_f64() {
            let y = s[key].as_f64().unwrap_or(f64::NAN);
            assert!(
                (x - y).abs() <= 2.0 * f64::EPSILON * x.abs(),
                "{key}: {y} vs {x}"
            );
            compared += 1;
        }
    }
    assert!(compared >= 28, "{compared}");
    let reduction = 1.0
        - s["string_friction_n"].as_f64().unwrap()
            / s["string_friction_no_osc_n"].as_f64().unwrap();
    assert!((s["friction_reduction"].as_f64().unwrap() - reduction).abs() < 1e-12);
    assert!(s["mean_hook_load_n"].as_f64() > s["mean_hook_load_no_osc_n"].as_f64());
    assert!(s["min_hook_load_n"].as_f64() <= s["mean_hook_load_n"].as_f64());
    assert!(s["max_hook_load_n"].as_f64() >= s["mean_hook_load_n"].as_f64());
    let series = std::fs::read_to_string(dir.join("time_series.csv")).unwrap();
    assert!(
        series.starts_with("time_s,hook_load_n_with_osc,wob_n_with_osc,"),
        "{}",
        series.lines().next().unwrap_or("")
    );
    assert!(series.lines().count() > 1000);
    let map = std::fs::read_to_string(dir.join("space_time.csv")).unwrap();
    let header = map.lines().next().unwrap();
    assert!(header.starts_with("time_s,with_osc_at_"), "{header}");
    assert!(header.contains(",no_osc_at_"), "{header}");
    assert!(dir.join("space_time_velocity.csv").exists());
    let along = std::fs::read_to_string(dir.join("along_string.csv")).unwrap();
    assert!(along
        .lines()
        .next()
        .unwrap()
        .contains("mean_friction_n_per_m_no_osc"));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn an_invalid_case_exits_2_with_its_problems_on_stderr() {
    let preset = slidelab().args(["preset"]).output().unwrap();
    let mut case: serde_json::Value = serde_json::from_slice(&preset.stdout).unwrap();
    case["string"][0]["length_m"] = serde_json::json!(-10.0);
    case["string"][0]["inner_diameter_m"] = serde_json::json!(0.5);
    let out = run_with_stdin(&["run", "-"], case.to_string());
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("string[0].inner_diameter_m"), "{err}");
    assert!(out.stdout.is_empty());
}

#[test]
fn garbage_input_is_a_message_not_a_crash() {
    let out = run_with_stdin(&["run", "-"], b"\x00\xffnot a case");
    assert_eq!(out.status.code(), Some(2));
    assert!(!out.stderr.is_empty());
}

fn run_with_stdin(args: &[&str], input: impl AsRef<[u8]>) -> std::process::Output {
    let mut child = slidelab()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // A command refused on its command line exits without reading its input: a closed pipe
    // here is that, not a failure.
    match child.stdin.take().unwrap().write_all(input.as_ref()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
        r => r.unwrap(),
    }
    child.wait_with_output().unwrap()
}

fn short_paper_case() -> serde_json::Value {
    let mut case: serde_json::Value =
        serde_json::from_slice(&slidelab().args(["preset"]).output().unwrap().stdout).unwrap();
    // 10 s: long enough past the start-up for a limit with the tools to stand on its runs.
    case["numerics"]["duration_s"] = serde_json::json!(10.0);
    case
}

#[test]
fn limit_sweep_and_optimize_print_their_json() {
    let case = short_paper_case();
    let out = run_with_stdin(&["limit", "-", "--tolerance-m", "50"], case.to_string());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        r["limit_md_m"].is_f64() && r["limit_md_no_osc_m"].is_f64(),
        "{r}"
    );
    assert!(r["governing"].is_string());
    // The library's search on the same case and settings gives the same limits and governor;
    // with the tools the string slides deeper.
    let settings = slidelab::study::limit::LimitSettings {
        tolerance_m: 50.0,
        ..Default::default()
    };
    let lib = slidelab::study::limit::sliding_limit(
        &slidelab::case::from_json(&case.to_string()).unwrap(),
        &settings,
    )
    .unwrap();
    let lib = serde_json::to_value(&lib).unwrap();
    for key in ["limit_md_m", "limit_md_no_osc_m", "governing"] {
        assert_eq!(r[key], lib[key], "{key}");
    }
    assert!(
        r["limit_md_m"].as_f64() > r["limit_md_no_osc_m"].as_f64(),
        "{r}"
    );

    let study = serde_json::json!({"schema_version": 1, "case": case,
        "parameters": [{"kind": "field", "path": "oscillators[*].amplitude_n", "values": [10000.0, 30000.0]}]});
    let out = run_with_stdin(&["sweep", "-"], study.to_string());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(r["points"].as_array().unwrap().len(), 2);

    let design = serde_json::json!({"schema_version": 1, "case": case, "pressure_budget_pa": 6e6,
        "pressure_drop_per_tool_pa": 3e6, "endurance_limit_pa": 200e6, "ultimate_strength_pa": 931e6,
        "counts": [1, 2, 3], "spacings_m": [630.0]});
    let out = run_with_stdin(&["optimize", "-"], design.to_string());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(r["best"]["count"], 2, "{r}");

    // A study with a bad path is refused with exit 2 and the field named.
    let bad = serde_json::json!({"schema_version": 1, "preset": "paper",
        "parameters": [{"kind": "field", "path": "nope.x", "values": [1.0]}]});
    let out = run_with_stdin(&["sweep", "-"], bad.to_string());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("parameters[0]"));
}

#[test]
fn a_tiny_space_step_is_refused_by_field_not_a_panic() {
    // Issue 15: `numerics.ds_m` = 1e-300 or 5e-324 exited 101 with a backtrace.
    for ds in ["1e-300", "5e-324"] {
        let mut case = short_paper_case();
        case["numerics"]["ds_m"] = serde_json::from_str(ds).unwrap();
        for cmd in ["validate", "run", "limit"] {
            let out = run_with_stdin(&[cmd, "-"], case.to_string());
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{cmd} with Δs = {ds}: {err}");
            assert!(
                err.contains("numerics.ds_m: ") && err.contains("nodes is more than"),
                "{err}"
            );
        }
        let study = serde_json::json!({"schema_version": 1, "case": short_paper_case(),
            "parameters": [{"kind": "field", "path": "numerics.ds_m", "values": [case["numerics"]["ds_m"]]}]});
        let out = run_with_stdin(&["sweep", "-"], study.to_string());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains("points[0].numerics.ds_m: "), "{err}");
    }
}

#[test]
fn limit_settings_out_of_range_are_refused_by_field() {
    // A NaN minimum hook load passed every depth; an infinite deepest TD had no end.
    let case = short_paper_case().to_string();
    for (flag, value, field) in [
        ("--min-hook-load-n", "NaN", "min_hook_load_n: "),
        ("--max-md-m", "inf", "max_md_m: "),
    ] {
        let out = run_with_stdin(&["limit", "-", flag, value], &case);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flag} {value}: {err}");
        assert!(err.contains(field), "{err}");
    }
}

#[test]
fn check_grid_prints_every_figure_on_both_grids() {
    let dir = std::env::temp_dir().join(format!("slidelab-grid-{}", std::process::id()));
    let mut case = slidelab::case::paper_case();
    case.numerics.ds_m = 12.0;
    case.numerics.dt = slidelab::case::TimeStep::Keyword("auto".into());
    case.numerics.duration_s = 10.0;
    case.numerics.snapshot_times_s.clear();
    let path = dir.with_extension("json");
    std::fs::write(&path, serde_json::to_string(&case).unwrap()).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_slidelab"))
        .args([
            "check-grid",
            path.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["refined_ds_m"].as_f64().unwrap(), 6.0);
    assert!(v["rows"].as_array().unwrap().len() > 20);
    let csv = std::fs::read_to_string(dir.join("grid_check.csv")).unwrap();
    assert!(csv.starts_with("name,value,refined,relative_change,flagged,extreme\n"));
    assert!(csv.contains("\nmean_hook_load_n,"));
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(&path);
}

/// Every row of the along-MD export is finite, the hook's (md = 0) too: its window sums are
/// kept like every other node's.
#[test]
fn the_along_string_export_has_no_infinite_row() {
    let dir = std::env::temp_dir().join(format!("slidelab-along-{}", std::process::id()));
    let mut case = slidelab::case::paper_case();
    case.numerics.ds_m = 12.0;
    case.numerics.dt = slidelab::case::TimeStep::Keyword("auto".into());
    case.numerics.duration_s = 4.0;
    case.numerics.snapshot_times_s.clear();
    let path = dir.with_extension("json");
    std::fs::write(&path, serde_json::to_string(&case).unwrap()).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_slidelab"))
        .args([
            "run",
            path.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("along_string.csv")).unwrap();
    let first = csv.lines().nth(1).unwrap();
    assert!(first.starts_with("0,"), "{first}");
    for line in csv.lines().skip(1) {
        for cell in line.split(',') {
            let x: f64 = cell.parse().unwrap();
            assert!(x.is_finite(), "{line}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(&path);
}

/// `bench --digests`: every check case gives one digest on every vector path this CPU has and
/// when advanced a few steps at a time, and the ten cases give ten different digests (a digest
/// of nothing, or of one case's output for all, would not).
#[test]
fn bench_digests_agree_across_paths_and_chunks_and_tell_cases_apart() {
    let out = slidelab().args(["bench", "--digests"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(!text.contains("DIFFERS"), "{text}");
    assert!(
        text.trim_end()
            .ends_with("every path and chunking gives the same bits"),
        "{text}"
    );
    let digests: std::collections::BTreeSet<&str> = text
        .lines()
        .filter_map(|l| l.split_whitespace().last())
        .filter(|d| d.len() == 16 && d.chars().all(|c| c.is_ascii_hexdigit()))
        .collect();
    assert_eq!(digests.len(), 10, "{text}");
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Help and the version are asked for, not errors: on stdout, exit 0, for the program and for
/// each command (`schema --help` is the command's help, not the schema).
#[test]
fn help_and_version_print_on_stdout_and_succeed() {
    for args in [
        &["--help"][..],
        &["-h"],
        &["help"],
        &["run", "--help"],
        &["schema", "--help"],
        &["help", "limit"],
        &["limit", "-h"],
        &["bench", "--help"],
    ] {
        let out = slidelab().args(args).output().unwrap();
        let stdout = text(&out.stdout);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{args:?}: {}",
            text(&out.stderr)
        );
        assert!(stdout.contains("Usage: slidelab"), "{args:?}: {stdout}");
        assert!(out.stderr.is_empty(), "{args:?}");
        assert!(!stdout.contains("$defs"), "{args:?} printed the schema");
    }
    let top = text(&slidelab().arg("--help").output().unwrap().stdout);
    for command in [
        "preset",
        "run",
        "validate",
        "schema",
        "sweep",
        "limit",
        "check-grid",
        "optimize",
        "bench",
        "completions",
    ] {
        assert!(top.contains(&format!("\n  {command} ")), "{command}: {top}");
    }
    for code in ["64", "66", "73"] {
        assert!(top.contains(&format!("\n  {code}  ")), "exit {code}: {top}");
    }
    let run = text(&slidelab().args(["run", "--help"]).output().unwrap().stdout);
    for file in [
        "time_series.csv",
        "along_string.csv",
        "space_time.csv",
        "space_time_velocity.csv",
        "summary.json",
    ] {
        assert!(run.contains(file), "{file}: {run}");
    }
    for args in [&["--version"][..], &["-V"]] {
        let out = slidelab().args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(0));
        assert_eq!(
            text(&out.stdout),
            format!("slidelab {}\n", env!("CARGO_PKG_VERSION"))
        );
    }
}

/// Every usage error exits 64 with the message on stderr and nothing on stdout; a misspelt
/// flag or value is refused with the nearest right one.
#[test]
fn usage_errors_exit_64_with_a_suggestion() {
    let case = short_paper_case().to_string();
    for (args, expected) in [
        (&[][..], "Usage: slidelab <COMMAND>"),
        (
            &["valdate", "-"],
            // "calibrate" is as near to clap's eye: it lists both.
            "similar subcommands exist: 'calibrate', 'validate'",
        ),
        (
            &["limit", "-", "--tolerence-m", "50"],
            "tip: a similar argument exists: '--tolerance-m'",
        ),
        (
            &["limit", "-", "--criteria", "hook_load,lockp"],
            "tip: a similar value exists: 'lockup'",
        ),
        (
            &["bench", "--path", "neon"],
            "[possible values: avx512, avx2, baseline]",
        ),
        (
            &["bench", "--case", "8000"],
            "[possible values: paper, 6000]",
        ),
        (&["bench", "--repeat", "0"], "'--repeat <N>'"),
        (&["bench", "--repeat", "2.5"], "'--repeat <N>'"),
        (
            &["bench", "--digests", "--repeat", "2"],
            "cannot be used with",
        ),
        (&["preset", "papr"], "tip: a similar value exists: 'paper'"),
        (
            &["limit", "-", "--tolerance-m", "fifty"],
            "'--tolerance-m <M>'",
        ),
        (&["limit", "-", "--tolerance-m"], "a value is required"),
        (
            &["run", "-", "--out"],
            "a value is required for '--out <DIR>'",
        ),
        (&["run"], "<CASE.json|->"),
        (&["run", "a.json", "b.json"], "unexpected argument 'b.json'"),
        (&["completions", "tcsh"], "[possible values: bash,"),
    ] {
        let out = run_with_stdin(args, &case);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(64), "{args:?}: {err}");
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}

/// The presets the command line offers are the library's, every one of them.
#[test]
fn the_preset_list_is_the_librarys() {
    let names: Vec<&str> = slidelab::case::preset_names()
        .iter()
        .map(|(name, _)| *name)
        .collect();
    assert!(names.contains(&"tools_by_spec"));
    let help = text(
        &slidelab()
            .args(["preset", "--help"])
            .output()
            .unwrap()
            .stdout,
    );
    let refused = slidelab().args(["preset", "nope"]).output().unwrap();
    assert_eq!(refused.status.code(), Some(64));
    let refused = text(&refused.stderr);
    assert!(
        refused.contains(&format!("[possible values: {}]", names.join(", "))),
        "{refused}"
    );
    for (name, about) in slidelab::case::preset_names() {
        assert!(
            help.contains(name) && help.contains(about),
            "{name}: {help}"
        );
        let out = slidelab().args(["preset", name]).output().unwrap();
        assert!(out.status.success(), "{name}");
        let printed = slidelab::case::from_json(&text(&out.stdout)).unwrap();
        assert_eq!(printed, slidelab::case::preset(name).unwrap(), "{name}");
    }
}

/// A limit setting outside its range is refused by field and flag, exit 2, never moved into
/// the range (a tolerance of 0 or 0.0001 m used to become 0.5 m).
#[test]
fn limit_settings_are_refused_not_raised() {
    let case = short_paper_case().to_string();
    for (flag, value, field) in [
        ("--tolerance-m", "0", "tolerance_m: "),
        ("--tolerance-m", "0.0001", "tolerance_m: "),
        ("--tolerance-m", "NaN", "tolerance_m: "),
        ("--tolerance-m", "500.5", "tolerance_m: "),
        ("--tolerance-m", "-5", "tolerance_m: "),
        ("--max-md-m", "0", "max_md_m: "),
        ("--max-md-m", "25000", "max_md_m: "),
        (
            "--min-bit-speed-fraction",
            "1.5",
            "min_bit_speed_fraction: ",
        ),
        ("--min-hook-load-n", "-1e9", "min_hook_load_n: "),
    ] {
        let out = run_with_stdin(&["limit", "-", flag, value], &case);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flag} {value}: {err}");
        assert!(err.contains(field), "{flag} {value}: {err}");
        assert!(err.contains(&format!("(set by {flag})")), "{err}");
        assert!(out.stdout.is_empty());
    }
}

/// Problems in a file are named by the file, with serde's line and column; an input that
/// cannot be read exits 66, one that is read but is not a case 2.
#[test]
fn input_problems_name_the_file() {
    let dir = std::env::temp_dir().join(format!("slidelab-inputs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let truncated = dir.join("case.json");
    std::fs::write(&truncated, "{\n").unwrap();
    let name = truncated.display().to_string();
    for cmd in [
        "validate",
        "run",
        "limit",
        "check-grid",
        "sweep",
        "optimize",
    ] {
        let out = slidelab().args([cmd, &name]).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{cmd}");
        assert_eq!(
            text(&out.stderr),
            format!("{name}: EOF while parsing an object at line 2 column 0\n"),
            "{cmd}"
        );
    }
    let out = run_with_stdin(&["validate", "-"], "{\n");
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr),
        "<stdin>: EOF while parsing an object at line 2 column 0\n"
    );
    let mut case = short_paper_case();
    case["string"][0]["length_m"] = serde_json::json!("long");
    let out = run_with_stdin(&["validate", "-"], case.to_string());
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(
        err.starts_with("<stdin>: string[0].length_m: invalid type: string \"long\""),
        "{err}"
    );
    let out = run_with_stdin(&["validate", "-"], b"{\"name\": \"\xff\"}");
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(text(&out.stderr), "<stdin>: not UTF-8 text (byte 10)\n");

    let missing = dir.join("missing.json");
    let missing_name = missing.display().to_string();
    for cmd in ["validate", "run", "sweep"] {
        let out = slidelab().args([cmd, &missing_name]).output().unwrap();
        assert_eq!(out.status.code(), Some(66), "{cmd}");
        let err = text(&out.stderr);
        assert!(
            err.starts_with(&format!("slidelab: cannot read {missing_name}: ")),
            "{err}"
        );
    }
    // A folder is not a file either.
    let out = slidelab()
        .args(["validate", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(66));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--out` names a folder: one that cannot be made is refused (exit 73) before the run.
#[test]
fn an_out_folder_that_cannot_be_made_exits_73_before_running() {
    let file = std::env::temp_dir().join(format!("slidelab-out-{}.txt", std::process::id()));
    std::fs::write(&file, "not a folder").unwrap();
    // A case that would take minutes: the refusal must come first.
    let mut case = short_paper_case();
    case["numerics"]["duration_s"] = serde_json::json!(600.0);
    let start = std::time::Instant::now();
    let out = run_with_stdin(
        &["run", "-", "--out", file.to_str().unwrap()],
        case.to_string(),
    );
    assert_eq!(out.status.code(), Some(73), "{}", text(&out.stderr));
    assert!(start.elapsed().as_secs() < 20);
    assert!(text(&out.stderr).starts_with(&format!(
        "slidelab: cannot write results to {}: ",
        file.display()
    )));
    assert!(out.stdout.is_empty());
    let _ = std::fs::remove_file(&file);
}

#[test]
fn completions_for_each_shell() {
    for (shell, marker) in [
        ("bash", "complete -F _slidelab"),
        ("zsh", "#compdef slidelab"),
        ("fish", "complete -c slidelab"),
    ] {
        let out = slidelab().args(["completions", shell]).output().unwrap();
        assert_eq!(out.status.code(), Some(0), "{shell}");
        let script = text(&out.stdout);
        assert!(script.contains(marker), "{shell}: {script}");
        for word in ["check-grid", "tolerance-m", "hook_load"] {
            assert!(script.contains(word), "{shell} lacks {word}");
        }
        // clap_complete's fish script completes no positional values: the preset names are in
        // bash's and zsh's only.
        if shell != "fish" {
            assert!(
                script.contains("tools_by_spec"),
                "{shell} lacks the presets"
            );
        }
    }
}

/// The schema names itself: a `$id` that carries the case's schema version.
#[test]
fn the_schema_has_its_id() {
    let out = slidelab().arg("schema").output().unwrap();
    assert!(out.status.success());
    let schema: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        schema["$id"],
        format!(
            "urn:slidelab:case-schema:{}",
            slidelab::case::SCHEMA_VERSION
        )
    );
    assert_eq!(
        schema["$schema"],
        "https://json-schema.org/draft/2020-12/schema"
    );
}

/// A case of `slidelab preset` cut to `duration_s` of run, as one JSON line.
fn case_line(duration_s: f64, edit: impl Fn(&mut serde_json::Value)) -> String {
    let mut case: serde_json::Value =
        serde_json::from_slice(&slidelab().args(["preset"]).output().unwrap().stdout).unwrap();
    case["numerics"]["duration_s"] = serde_json::json!(duration_s);
    edit(&mut case);
    case.to_string()
}

/// A temporary folder of this test process's own.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("slidelab-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A campaign split over shards and merged back is, byte for byte, the unsharded output; each
/// case's summary is `slidelab run`'s; a bad line gets its error line and the others still run.
#[test]
fn batch_shards_merge_into_the_unsharded_output() {
    let dir = scratch("batch");
    let first = case_line(1.0, |_| {});
    let mut lines = vec![first.clone()];
    for wob_n in [20e3, 60e3] {
        lines.push(case_line(1.0, |c| {
            c["operation"]["wob"]["force_n"] = serde_json::json!(wob_n)
        }));
    }
    // Sweep points, as `slidelab sweep --plan` prints them.
    let study = serde_json::json!({"schema_version": 1,
        "case": serde_json::from_str::<serde_json::Value>(&first).unwrap(),
        "parameters": [{"kind": "field", "path": "oscillators[*].amplitude_n", "values": [5e3, 15e3]}]});
    let plan = run_with_stdin(&["sweep", "-", "--plan"], study.to_string());
    assert!(
        plan.status.success(),
        "{}",
        String::from_utf8_lossy(&plan.stderr)
    );
    let points = String::from_utf8(plan.stdout).unwrap();
    assert_eq!(points.lines().count(), 2, "{points}");
    lines.extend(points.lines().map(str::to_string));
    lines.insert(2, String::new()); // a blank line: skipped, not numbered
    lines.push(case_line(1.0, |c| {
        c["well"]["td_md_m"] = serde_json::json!(-5.0)
    }));
    let jobs = dir.join("jobs.jsonl");
    std::fs::write(&jobs, lines.join("\n") + "\n").unwrap();
    let jobs = jobs.to_str().unwrap();

    let whole = slidelab().args(["batch", jobs]).output().unwrap();
    // The invalid last line makes the status 2; every other line has run.
    assert_eq!(whole.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&whole.stderr);
    assert!(stderr.contains("job 5: well.td_md_m"), "{stderr}");
    let whole_text = String::from_utf8(whole.stdout).unwrap();
    let outputs: Vec<serde_json::Value> = whole_text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(outputs.len(), 6);
    for (k, o) in outputs.iter().enumerate() {
        assert_eq!(o["index"], k, "{o}");
    }
    for o in &outputs[..3] {
        assert!(o["summary"].is_object(), "{o}");
    }
    for o in &outputs[3..5] {
        assert!(o["point"].is_object(), "{o}");
    }
    assert_eq!(outputs[3]["point"]["coordinates"], serde_json::json!([5e3]));
    assert_eq!(outputs[5]["error"]["kind"], "invalid");
    assert_eq!(outputs[5]["error"]["fields"][0]["field"], "well.td_md_m");
    // The summary is the one `slidelab run` prints for the same case.
    let run = run_with_stdin(&["run", "-"], &first);
    let run: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(outputs[0]["summary"], run);
    assert_ne!(outputs[0]["summary"], outputs[1]["summary"]);

    // Three shards, merged in a shuffled order.
    let mut shard_files = Vec::new();
    for i in [3, 1, 2] {
        let file = dir.join(format!("shard-{i}.jsonl"));
        let shard = format!("{i}/3");
        let out = slidelab()
            .args(["batch", jobs, "--shard", &shard, "--out"])
            .arg(&file)
            .output()
            .unwrap();
        // Shard 3 holds job 5, the invalid line.
        assert_eq!(
            out.status.code(),
            Some(if i == 3 { 2 } else { 0 }),
            "shard {i}"
        );
        assert!(out.stdout.is_empty());
        let text = std::fs::read_to_string(&file).unwrap();
        assert_eq!(text.lines().count(), 2, "shard {i}: {text}");
        shard_files.push(file);
    }
    let merged = slidelab()
        .arg("batch-merge")
        .args(&shard_files)
        .output()
        .unwrap();
    assert!(
        merged.status.success(),
        "{}",
        String::from_utf8_lossy(&merged.stderr)
    );
    assert_eq!(
        String::from_utf8(merged.stdout).unwrap(),
        whole_text,
        "merged shards differ from the unsharded run"
    );
    // The README's merge without slidelab: sort numerically on the index.
    let sorted = Command::new("sh")
        .arg("-c")
        .arg("cat shard-*.jsonl | sort -t: -k2,2n")
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(String::from_utf8(sorted.stdout).unwrap(), whole_text);

    // A shard missing, or given twice, is refused by name.
    let missing = slidelab()
        .arg("batch-merge")
        .args(&shard_files[..2])
        .output()
        .unwrap();
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("missing"));
    let twice = slidelab()
        .arg("batch-merge")
        .args([
            &shard_files[0],
            &shard_files[0],
            &shard_files[1],
            &shard_files[2],
        ])
        .output()
        .unwrap();
    assert_eq!(twice.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&twice.stderr).contains("appears twice"));
    // The last job missing leaves no gap in the indices: the lines' job count shows it.
    assert!(outputs.iter().all(|o| o["jobs"] == 6), "{whole_text}");
    let cut = dir.join("without-the-last.jsonl");
    let kept: Vec<&str> = whole_text.lines().take(5).collect();
    std::fs::write(&cut, kept.join("\n") + "\n").unwrap();
    let short = slidelab().arg("batch-merge").arg(&cut).output().unwrap();
    assert_eq!(short.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&short.stderr);
    assert!(
        stderr.contains("job 5, the last of 6, is missing"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn batch_refuses_a_bad_shard_as_a_usage_error() {
    for shard in ["0/3", "4/3", "1/0", "two/3", "3"] {
        let out = run_with_stdin(&["batch", "-", "--shard", shard], "");
        assert_eq!(out.status.code(), Some(64), "--shard {shard}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains("--shard"), "{shard}: {stderr}");
    }
}

#[test]
fn batch_names_the_job_and_the_problem_of_a_line_that_is_not_json() {
    let out = run_with_stdin(&["batch", "-"], "{\"schema_version\": 1,\n[1, 2]\n");
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("<stdin>: job 0: EOF while parsing"),
        "{stderr}"
    );
    assert!(
        stderr.contains("<stdin>: job 1: must be a JSON object"),
        "{stderr}"
    );
    let lines: Vec<serde_json::Value> = out
        .stdout
        .split(|&b| b == b'\n')
        .filter(|l| !l.is_empty())
        .map(|l| serde_json::from_slice(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    assert!(lines.iter().all(|l| l["error"]["kind"] == "invalid"));
}

/// The study and design files have schemas too, each with its `$id`, and the case's inside.
#[test]
fn study_and_design_schemas_have_their_ids() {
    for (file, id) in [
        ("study", "urn:slidelab:study-schema:1"),
        ("design", "urn:slidelab:design-schema:1"),
    ] {
        let out = slidelab().args(["schema", file]).output().unwrap();
        assert!(out.status.success());
        let schema: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(schema["$id"], id);
        assert!(schema["properties"]["case"].is_object(), "{file}");
        assert!(schema["required"]
            .as_array()
            .unwrap()
            .contains(&serde_json::json!("schema_version")));
    }
}
