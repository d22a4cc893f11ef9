//! The command line on rig data: `broomstick`, `calibrate` and `odds`.

use std::process::Command;

fn slidelab() -> Command {
    Command::new(env!("CARGO_BIN_EXE_slidelab"))
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("slidelab-cli-rig-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn paper_file() -> std::path::PathBuf {
    let out = slidelab().args(["preset", "paper"]).output().unwrap();
    let path = temp("paper.json");
    std::fs::write(&path, out.stdout).unwrap();
    path
}

/// The broomstick's JSON and CSV say the same; and pick-up lies above slack-off at every depth.
#[test]
fn broomstick_writes_its_chart_as_json_and_csv() {
    let case = paper_file();
    let settings = temp("bs-settings.json");
    std::fs::write(&settings, r#"{"step_m": 100, "dynamics_depths": 0}"#).unwrap();
    let dir = temp("bs-out");
    let out = slidelab()
        .args(["broomstick", case.to_str().unwrap(), "--settings"])
        .arg(&settings)
        .args(["--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let b = &v["broomstick"];
    let depths = b["bit_md_m"].as_array().unwrap();
    assert_eq!(depths.first().unwrap().as_f64(), Some(600.0));
    assert_eq!(depths.last().unwrap().as_f64(), Some(3000.0));
    let curve = |op: &str, mu: f64| {
        b["curves"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["operation"] == op && c["factors"]["open"].as_f64() == Some(mu))
            .unwrap()["hook_load_n"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect::<Vec<f64>>()
    };
    let (pu, so) = (curve("pick_up", 0.25), curve("slack_off", 0.25));
    assert!(pu.iter().zip(&so).all(|(a, b)| a > b));
    let csv = std::fs::read_to_string(dir.join("broomstick.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == "pick_up_cased_0.25_open_0.25_n")
        .expect("a column per curve, named by its factors");
    let last: Vec<&str> = csv.lines().nth(depths.len()).unwrap().split(',').collect();
    assert_eq!(last[0].parse::<f64>().unwrap(), 3000.0);
    assert_eq!(last[k].parse::<f64>().unwrap(), *pu.last().unwrap());
}

/// A measured file with bad lines: each named on stderr, the good ones fitted, and the case
/// written with the fit put in.
#[test]
fn calibrate_names_bad_lines_fits_the_rest_and_writes_the_case() {
    let case = paper_file();
    // Readings made by the statics at μ 0.3 (through `broomstick`), in klbf and ft.
    let settings = temp("cal-settings.json");
    std::fs::write(
        &settings,
        r#"{"step_m": 150, "start_md_m": 1200, "open_hole_factors": [0.3], "cased_hole_factors": [0.3], "operations": ["pick_up", "slack_off"], "dynamics_depths": 0}"#,
    )
    .unwrap();
    let out = slidelab()
        .args(["broomstick", case.to_str().unwrap(), "--settings"])
        .arg(&settings)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let b = &v["broomstick"];
    let mut text = String::from("Bit depth (ft);Hook load (klbf);Operation\n");
    for curve in b["curves"].as_array().unwrap() {
        let op = if curve["operation"] == "pick_up" {
            "PU"
        } else {
            "SO"
        };
        for (d, h) in b["bit_md_m"]
            .as_array()
            .unwrap()
            .iter()
            .zip(curve["hook_load_n"].as_array().unwrap())
        {
            let ft = d.as_f64().unwrap() / 0.3048;
            let klbf = h.as_f64().unwrap() / 4_448.221_615_260_5;
            text += &format!("{ft};{klbf};{op}\n");
        }
    }
    text += "5000;abc;PU\n6000;100;tripping\n";
    let measured = temp("measured.csv");
    std::fs::write(&measured, text).unwrap();
    let fitted_case = temp("fitted.json");
    let out = slidelab()
        .args(["calibrate", case.to_str().unwrap()])
        .arg(&measured)
        .arg("--case-out")
        .arg(&fitted_case)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let bad: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains("line skipped"))
        .collect();
    assert_eq!(bad.len(), 2, "{stderr}");
    assert!(bad[0].contains("\"abc\" is not a number"));
    assert!(bad[1].contains("\"tripping\" is not an operation"));
    let cal: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let joint = &cal["joint"];
    let mu = joint["factors"]["open"].as_f64().unwrap();
    assert!((mu - 0.3).abs() < 1e-4, "fitted {mu}");
    let fitted: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&fitted_case).unwrap()).unwrap();
    let set = fitted["hole"][0]["mu_dynamic"].as_f64().unwrap();
    assert_eq!(set, mu);
    // A file with nothing good in it is invalid input.
    std::fs::write(&measured, "md,hook load,operation\nx,y,z\n").unwrap();
    let out = slidelab()
        .args(["calibrate", case.to_str().unwrap()])
        .arg(&measured)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn odds_refuses_a_range_out_of_order_by_its_field() {
    let case = paper_file();
    let out = slidelab()
        .args(["odds", case.to_str().unwrap(), "--open-hole", "0.3,0.2,0.4"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("open_hole") && stderr.contains("P10 ≤ P50 ≤ P90"),
        "{stderr}"
    );
    let out = slidelab()
        .args(["odds", case.to_str().unwrap(), "--open-hole", "0.3,0.2"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(64),
        "a malformed value is a usage error"
    );
}
