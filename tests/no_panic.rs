//! No input reaches a panic (issue 15).
//!
//! Every numeric leaf of every preset, and of one case that uses every variant of the schema
//! (survey stations, tables, per-section friction, two string and hole sections, the analysis
//! window), is set one at a time and in sampled pairs to values that break careless
//! arithmetic: 0, −0, ±1e-300, 5e-324, ±1e300, ±∞, NaN, 2^53, 2^64, and the values just past
//! each validation limit. Each case is decoded and validated (native and page limits); a valid
//! one is run (shortened to a few dozen steps). For the paper preset each field is also swept,
//! searched for its sliding limit and optimised; the settings of the sweep, the limit search and
//! the design search get the same values. Every command must return a result or errors that
//! name a field: never a panic, never a hang (a watchdog ends the test), never a non-finite
//! figure in what it reports.
//!
//! ±∞ and NaN: JSON cannot carry them (serde_json writes them as null and cannot read them), so
//! they cannot go through the case's JSON form as the finite values do. They are written into
//! the decoded `Case` through `f64_slots`, which lists every f64 of the schema with its field
//! path. `the_f64_list_matches_the_json_form` checks that this list names exactly the number
//! leaves of the JSON form, so that a field added to the schema but not to the list fails a
//! test instead of going untried.

use serde::Serialize;
use serde_json::Value;
use slidelab::case::*;
use slidelab::study::design::{self, Design};
use slidelab::study::limit::{self, Basis, LimitResult, LimitSettings};
use slidelab::study::sweep::{self, Form, Parameter, Study};
use slidelab::study::{self, StudyError};
use slidelab::{validate, validate_with_limits, PAGE_LIMITS};
use std::fmt::Write as _;
use std::panic::{self, AssertUnwindSafe};
use std::sync::{Mutex, Once};
use std::time::{Duration, Instant};

const TWO_53: f64 = 9_007_199_254_740_992.0;
const TWO_64: f64 = 18_446_744_073_709_551_616.0;

/// The odd values every numeric field gets.
const ODD: [f64; 12] = [
    0.0,
    -0.0,
    1e-300,
    -1e-300,
    5e-324,
    1e300,
    -1e300,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
    TWO_53,
    TWO_64,
];

/// Simulated time of the runs made of valid cases: 50 steps of the presets' 0.4 ms, enough to
/// reach every part of the run (window, recording, snapshots) and cheap enough for thousands.
const SHORT_RUN_S: f64 = 0.02;

/// Longest any one command may take before it counts as a hang.
const HANG_S: u64 = 20;

// ------------------------------------------------------------------ the fields of a case

/// Every f64 of a case, with its field path in validation's spelling (`oscillators[2].md_m`).
fn f64_slots(c: &mut Case) -> Vec<(String, &mut f64)> {
    let mut s: Vec<(String, &mut f64)> = Vec::new();
    s.push(("well.td_md_m".into(), &mut c.well.td_md_m));
    match &mut c.well.trajectory {
        Trajectory::BuildAndHold {
            kop_md_m,
            build_rate_deg_per_m,
            final_inclination_deg,
            azimuth_deg,
        } => {
            s.push(("well.trajectory.kop_md_m".into(), kop_md_m));
            s.push((
                "well.trajectory.build_rate_deg_per_m".into(),
                build_rate_deg_per_m,
            ));
            s.push((
                "well.trajectory.final_inclination_deg".into(),
                final_inclination_deg,
            ));
            s.push(("well.trajectory.azimuth_deg".into(), azimuth_deg));
        }
        Trajectory::Survey { stations } => {
            for (k, st) in stations.iter_mut().enumerate() {
                let f = format!("well.trajectory.stations[{k}]");
                s.push((format!("{f}.md_m"), &mut st.md_m));
                s.push((format!("{f}.inclination_deg"), &mut st.inclination_deg));
                s.push((format!("{f}.azimuth_deg"), &mut st.azimuth_deg));
            }
        }
    }
    for (k, h) in c.hole.iter_mut().enumerate() {
        let f = format!("hole[{k}]");
        s.push((format!("{f}.bottom_md_m"), &mut h.bottom_md_m));
        s.push((format!("{f}.diameter_m"), &mut h.diameter_m));
        if let Some(m) = &mut h.mu_static {
            s.push((format!("{f}.mu_static"), m));
        }
        if let Some(m) = &mut h.mu_dynamic {
            s.push((format!("{f}.mu_dynamic"), m));
        }
    }
    for (k, st) in c.string.iter_mut().enumerate() {
        let f = format!("string[{k}]");
        s.push((format!("{f}.outer_diameter_m"), &mut st.outer_diameter_m));
        s.push((format!("{f}.inner_diameter_m"), &mut st.inner_diameter_m));
        s.push((
            format!("{f}.linear_mass_kg_per_m"),
            &mut st.linear_mass_kg_per_m,
        ));
        s.push((format!("{f}.youngs_modulus_pa"), &mut st.youngs_modulus_pa));
        s.push((format!("{f}.density_kg_m3"), &mut st.density_kg_m3));
        s.push((format!("{f}.length_m"), &mut st.length_m));
    }
    let fl = &mut c.fluid;
    s.push(("fluid.density_kg_m3".into(), &mut fl.density_kg_m3));
    s.push(("fluid.viscosity_pa_s".into(), &mut fl.viscosity_pa_s));
    s.push((
        "fluid.eccentricity_coefficient".into(),
        &mut fl.eccentricity_coefficient,
    ));
    s.push((
        "fluid.flow_rate_m3_per_s".into(),
        &mut fl.flow_rate_m3_per_s,
    ));
    let fr = &mut c.friction;
    s.push(("friction.mu_static".into(), &mut fr.mu_static));
    s.push(("friction.mu_dynamic".into(), &mut fr.mu_dynamic));
    match &mut fr.transition {
        FrictionTransition::Parabolic {
            critical_velocity_m_s,
        }
        | FrictionTransition::Exponential {
            critical_velocity_m_s,
        } => s.push((
            "friction.transition.critical_velocity_m_s".into(),
            critical_velocity_m_s,
        )),
    }
    s.push((
        "friction.slip_displacement_m".into(),
        &mut fr.slip_displacement_m,
    ));
    match &mut c.operation.hook {
        HookMotion::ConstantSpeed { speed_m_per_s } => {
            s.push(("operation.hook.speed_m_per_s".into(), speed_m_per_s))
        }
        HookMotion::Table { time_s, position_m } => {
            push_list(&mut s, "operation.hook.time_s", time_s);
            push_list(&mut s, "operation.hook.position_m", position_m);
        }
    }
    match &mut c.operation.wob {
        WobSchedule::Constant { force_n } => s.push(("operation.wob.force_n".into(), force_n)),
        WobSchedule::Table { time_s, force_n } => {
            push_list(&mut s, "operation.wob.time_s", time_s);
            push_list(&mut s, "operation.wob.force_n", force_n);
        }
    }
    for (k, o) in c.oscillators.iter_mut().enumerate() {
        let f = format!("oscillators[{k}]");
        s.push((format!("{f}.md_m"), &mut o.md_m));
        match &mut o.spec {
            // A spec-form tool's force and frequency are derived: its inputs are the spec's.
            Some(spec) => {
                s.push((
                    format!("{f}.spec.pressure_pulse_pa"),
                    &mut spec.pressure_pulse_pa,
                ));
                s.push((
                    format!("{f}.spec.pump_open_area_m2"),
                    &mut spec.pump_open_area_m2,
                ));
                match &mut spec.frequency {
                    FrequencyLaw::Linear { hz_per_m3_per_s } => s.push((
                        format!("{f}.spec.frequency.hz_per_m3_per_s"),
                        hz_per_m3_per_s,
                    )),
                    FrequencyLaw::Table {
                        flow_rate_m3_per_s,
                        frequency_hz,
                    } => {
                        let lf = format!("{f}.spec.frequency");
                        push_list(
                            &mut s,
                            &format!("{lf}.flow_rate_m3_per_s"),
                            flow_rate_m3_per_s,
                        );
                        push_list(&mut s, &format!("{lf}.frequency_hz"), frequency_hz);
                    }
                }
            }
            None => {
                s.push((format!("{f}.amplitude_n"), &mut o.amplitude_n));
                s.push((format!("{f}.frequency_hz"), &mut o.frequency_hz));
            }
        }
        s.push((format!("{f}.start_time_s"), &mut o.start_time_s));
        match &mut o.waveform {
            Waveform::HalfSinePulse { duty } => s.push((format!("{f}.waveform.duty"), duty)),
            Waveform::Table {
                phase,
                force_fraction,
            } => {
                push_list(&mut s, &format!("{f}.waveform.phase"), phase);
                push_list(
                    &mut s,
                    &format!("{f}.waveform.force_fraction"),
                    force_fraction,
                );
            }
            Waveform::Sine | Waveform::Square => {}
        }
    }
    let n = &mut c.numerics;
    s.push(("numerics.ds_m".into(), &mut n.ds_m));
    if let TimeStep::Seconds(dt) = &mut n.dt {
        s.push(("numerics.dt".into(), dt));
    }
    s.push(("numerics.dt_safety".into(), &mut n.dt_safety));
    s.push(("numerics.duration_s".into(), &mut n.duration_s));
    if let Some(t) = &mut n.analysis_start_s {
        s.push(("numerics.analysis_start_s".into(), t));
    }
    if let Some(t) = &mut n.analysis_end_s {
        s.push(("numerics.analysis_end_s".into(), t));
    }
    push_list(&mut s, "numerics.probe_md_m", &mut n.probe_md_m);
    push_list(&mut s, "numerics.snapshot_times_s", &mut n.snapshot_times_s);
    s.push((
        "numerics.record_interval_s".into(),
        &mut n.record_interval_s,
    ));
    s
}

fn push_list<'a>(s: &mut Vec<(String, &'a mut f64)>, field: &str, xs: &'a mut [f64]) {
    for (k, x) in xs.iter_mut().enumerate() {
        s.push((format!("{field}[{k}]"), x));
    }
}

/// The paths of every number in a JSON value.
fn number_paths(v: &Value, prefix: &str, out: &mut Vec<String>) {
    match v {
        Value::Number(_) => out.push(prefix.to_string()),
        Value::Array(a) => {
            for (k, x) in a.iter().enumerate() {
                number_paths(x, &format!("{prefix}[{k}]"), out);
            }
        }
        Value::Object(m) => {
            for (key, x) in m {
                let p = if prefix.is_empty() {
                    key.clone()
                } else {
                    format!("{prefix}.{key}")
                };
                number_paths(x, &p, out);
            }
        }
        _ => {}
    }
}

fn numeric_fields(c: &Case) -> Vec<String> {
    let mut out = Vec::new();
    number_paths(&serde_json::to_value(c).unwrap(), "", &mut out);
    // A spec-form tool's force and frequency are written out but derived on reading: not inputs.
    for (k, o) in c.oscillators.iter().enumerate() {
        if o.spec.is_some() {
            let derived = [
                format!("oscillators[{k}].amplitude_n"),
                format!("oscillators[{k}].frequency_hz"),
            ];
            out.retain(|p| !derived.contains(p));
        }
    }
    out
}

/// A case that uses every variant of the schema the presets leave out.
fn every_variant_case() -> Case {
    let mut c = paper_case();
    c.name = "Every variant".into();
    let station = |md_m: f64, inclination_deg: f64| SurveyStation {
        md_m,
        inclination_deg,
        azimuth_deg: 10.0,
    };
    c.well.trajectory = Trajectory::Survey {
        stations: vec![
            station(0.0, 0.0),
            station(500.0, 0.0),
            station(1400.0, 90.0),
            station(3000.0, 90.0),
        ],
    };
    c.hole = vec![
        HoleSection {
            name: "Casing".into(),
            bottom_md_m: 1200.0,
            diameter_m: 0.2245,
            cased: true,
            mu_static: Some(0.2),
            mu_dynamic: Some(0.15),
        },
        c.hole[0].clone(),
    ];
    let pipe = c.string[0].clone();
    c.string = vec![
        StringSection {
            name: "Collars".into(),
            outer_diameter_m: 0.1651,
            inner_diameter_m: 0.0714,
            linear_mass_kg_per_m: 136.0,
            length_m: 150.0,
            ..pipe.clone()
        },
        pipe,
    ];
    c.friction.transition = FrictionTransition::Exponential {
        critical_velocity_m_s: 0.05,
    };
    c.operation.hook = HookMotion::Table {
        time_s: vec![0.0, 10.0, 30.0],
        position_m: vec![0.0, 0.04, 0.125],
    };
    c.operation.wob = WobSchedule::Table {
        time_s: vec![0.0, 30.0],
        force_n: vec![40e3, 35e3],
    };
    c.oscillators[0].waveform = Waveform::HalfSinePulse { duty: 0.5 };
    c.oscillators[1].waveform = Waveform::Table {
        phase: vec![0.0, 0.25, 0.5, 0.75],
        force_fraction: vec![0.0, 1.0, 0.0, -1.0],
    };
    c.oscillators[2].waveform = Waveform::Square;
    c.oscillators[3].start_time_s = 0.01;
    // A tool by its spec, its frequency from a table of flow rates.
    c.fluid.flow_rate_m3_per_s = 0.03;
    c.oscillators[3].spec = Some(ToolSpec {
        pressure_pulse_pa: 3e6,
        pump_open_area_m2: 0.01,
        frequency: FrequencyLaw::Table {
            flow_rate_m3_per_s: vec![0.01, 0.04],
            frequency_hz: vec![4.0, 16.0],
        },
    });
    c.resolve_tool_specs();
    c.numerics.dt = TimeStep::Keyword("auto".into());
    c.numerics.analysis_start_s = Some(10.0);
    c.numerics.analysis_end_s = Some(30.0);
    c
}

/// The cases whose fields are tried: the presets and the case with every variant.
fn bases() -> Vec<(String, Case)> {
    let mut v: Vec<(String, Case)> = preset_names()
        .iter()
        .map(|(name, _)| (name.to_string(), preset(name).unwrap()))
        .collect();
    v.push(("every_variant".into(), every_variant_case()));
    v
}

/// The case shortened to `SHORT_RUN_S` (its analysis window, if set, moved into it).
fn shortened(c: &Case) -> Case {
    let mut c = c.clone();
    let n = &mut c.numerics;
    n.duration_s = SHORT_RUN_S;
    if n.analysis_start_s.is_some() {
        n.analysis_start_s = Some(0.5 * SHORT_RUN_S);
    }
    if n.analysis_end_s.is_some() {
        n.analysis_end_s = Some(SHORT_RUN_S);
    }
    c
}

/// `base` with `changes` applied. Finite values go through the case's JSON form, so decoding
/// is tried too (2^64 reaches the integer `schema_version` that way); ±∞ and NaN, which JSON
/// cannot carry, are written into the decoded case.
fn mutated(base: &Case, changes: &[(&str, f64)]) -> Result<Case, Vec<FieldError>> {
    let mut v = serde_json::to_value(base).unwrap();
    for &(path, x) in changes.iter().filter(|(_, x)| x.is_finite()) {
        let hits = sweep::set_path(&mut v, path, x).unwrap();
        assert_eq!(hits, 1, "{path} is not one number of the case");
    }
    let mut c = from_value(v)?;
    for &(path, x) in changes.iter().filter(|(_, x)| !x.is_finite()) {
        let mut slots = f64_slots(&mut c);
        let (_, slot) = slots
            .iter_mut()
            .find(|(p, _)| p == path)
            .unwrap_or_else(|| panic!("{path} is not an f64 of the case"));
        **slot = x;
    }
    Ok(c)
}

/// ±∞ and NaN can only go into f64 fields; `schema_version` is the one integer.
fn applicable(path: &str, x: f64) -> bool {
    x.is_finite() || path != "schema_version"
}

/// Validation's bounds: the values just outside each are tried, and must be refused by name.
/// Indices are written `[]`; a bound given as None is relative to the case (see `bounds`).
const LIMITS: &[(&str, Option<f64>, Option<f64>)] = &[
    ("well.td_md_m", None, Some(20_000.0)),
    (
        "well.trajectory.final_inclination_deg",
        Some(0.0),
        Some(120.0),
    ),
    (
        "well.trajectory.build_rate_deg_per_m",
        Some(1e-4),
        Some(1.0),
    ),
    ("well.trajectory.kop_md_m", Some(0.0), None),
    (
        "well.trajectory.stations[].inclination_deg",
        Some(0.0),
        Some(180.0),
    ),
    (
        "well.trajectory.stations[].azimuth_deg",
        Some(-360.0),
        Some(360.0),
    ),
    ("well.trajectory.stations[].md_m", Some(0.0), None),
    ("hole[].diameter_m", None, Some(2.0)),
    ("hole[].mu_static", Some(0.0), Some(1.5)),
    ("hole[].mu_dynamic", Some(0.0), None),
    ("string[].youngs_modulus_pa", Some(1e9), Some(1e12)),
    ("string[].density_kg_m3", Some(500.0), Some(25_000.0)),
    ("string[].inner_diameter_m", Some(0.0), None),
    ("fluid.density_kg_m3", Some(0.0), Some(3000.0)),
    ("fluid.viscosity_pa_s", Some(0.0), Some(10.0)),
    ("fluid.eccentricity_coefficient", Some(0.0), Some(100.0)),
    ("fluid.flow_rate_m3_per_s", Some(0.0), Some(0.2)),
    ("friction.mu_static", Some(0.0), Some(1.5)),
    ("friction.mu_dynamic", Some(0.0), None),
    (
        "friction.transition.critical_velocity_m_s",
        Some(1e-6),
        Some(10.0),
    ),
    ("friction.slip_displacement_m", Some(1e-7), Some(0.1)),
    ("operation.hook.speed_m_per_s", Some(-1.0), Some(1.0)),
    ("operation.wob.force_n", Some(0.0), Some(1e6)),
    ("operation.wob.force_n[]", Some(0.0), Some(1e6)),
    ("oscillators[].amplitude_n", Some(0.0), Some(1e6)),
    ("oscillators[].frequency_hz", Some(0.01), Some(200.0)),
    ("oscillators[].start_time_s", Some(0.0), None),
    ("oscillators[].spec.pressure_pulse_pa", Some(0.0), Some(1e9)),
    ("oscillators[].spec.pump_open_area_m2", Some(0.0), Some(1.0)),
    (
        "oscillators[].spec.frequency.hz_per_m3_per_s",
        Some(0.0),
        Some(1e5),
    ),
    (
        "oscillators[].spec.frequency.flow_rate_m3_per_s[]",
        Some(0.0),
        None,
    ),
    ("oscillators[].waveform.duty", Some(0.01), Some(1.0)),
    ("oscillators[].waveform.phase[]", Some(0.0), None),
    (
        "oscillators[].waveform.force_fraction[]",
        Some(-10.0),
        Some(10.0),
    ),
    ("numerics.duration_s", None, Some(3600.0)),
    ("numerics.dt_safety", Some(0.05), Some(1.0)),
    ("numerics.snapshot_times_s[]", Some(0.0), None),
];

fn without_indices(path: &str) -> String {
    let mut out = String::new();
    let mut in_index = false;
    for ch in path.chars() {
        match ch {
            '[' => {
                in_index = true;
                out.push('[');
            }
            ']' => {
                in_index = false;
                out.push(']');
            }
            _ if in_index => {}
            _ => out.push(ch),
        }
    }
    out
}

/// The values just outside validation's bounds for one field of `case`.
fn past_limits(case: &Case, path: &str) -> Vec<f64> {
    let generic = without_indices(path);
    let td = case.well.td_md_m;
    let n = &case.numerics;
    let mut out = Vec::new();
    for &(p, lo, hi) in LIMITS {
        if p == generic {
            out.extend(lo.map(f64::next_down));
            out.extend(hi.map(f64::next_up));
        }
    }
    // Bounds that depend on the case.
    match generic.as_str() {
        "numerics.ds_m" => out.push((0.5 * td).next_up()),
        "oscillators[].md_m" => out.extend([td.next_up(), 0.0]),
        "numerics.probe_md_m[]" => out.extend([td.next_up(), (0.0f64).next_down()]),
        "well.trajectory.kop_md_m" => out.push(td),
        "numerics.record_interval_s" => out.push(n.duration_s.next_up()),
        "oscillators[].waveform.phase[]" => out.push(1.0),
        "numerics.analysis_end_s" => out.push(n.duration_s.next_up()),
        // Past the end, and a window too short to hold one time step.
        "numerics.analysis_start_s" => out.extend([
            n.duration_s.next_up(),
            case.analysis_window_s().1.next_down(),
        ]),
        _ => {}
    }
    out
}

// ------------------------------------------------------------------ the harness

static CURRENT: Mutex<Option<(Instant, String)>> = Mutex::new(None);
static LAST_PANIC: Mutex<Option<String>> = Mutex::new(None);

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// A thread that ends the test process when one command runs longer than `HANG_S`, naming it.
fn start_watchdog() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let hook = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            // The first panic is the one to report (a scoped thread's re-panic follows it).
            lock(&LAST_PANIC).get_or_insert_with(|| info.to_string().replace('\n', " "));
            hook(info);
        }));
        std::thread::spawn(|| loop {
            std::thread::sleep(Duration::from_millis(200));
            if let Some((t, what)) = &*lock(&CURRENT) {
                if t.elapsed() > Duration::from_secs(HANG_S) {
                    eprintln!("HANG: {what} has run for {:.0?}", t.elapsed());
                    std::process::exit(3);
                }
            }
        });
    });
}

#[derive(Default)]
struct Report {
    problems: Vec<String>,
    /// Searches that stopped on a depth that could not run (their message says why).
    search_stops: usize,
    commands: std::collections::BTreeMap<&'static str, usize>,
    /// Commands that returned a result (not errors).
    results: std::collections::BTreeMap<&'static str, usize>,
    /// Inputs valid once shortened, each of which was run.
    valid: usize,
}

impl Report {
    fn result(&mut self, command: &'static str) {
        *self.results.entry(command).or_default() += 1;
    }

    fn problem(&mut self, text: String) {
        eprintln!("FOUND: {text}");
        self.problems.push(text);
    }

    /// Run one command, catching a panic and timing it for the watchdog.
    fn guarded<T>(
        &mut self,
        command: &'static str,
        input: &str,
        f: impl FnOnce() -> T,
    ) -> Option<T> {
        *self.commands.entry(command).or_default() += 1;
        *lock(&CURRENT) = Some((Instant::now(), format!("{command} of {input}")));
        *lock(&LAST_PANIC) = None;
        let r = panic::catch_unwind(AssertUnwindSafe(f));
        *lock(&CURRENT) = None;
        match r {
            Ok(v) => Some(v),
            Err(payload) => {
                let msg = lock(&LAST_PANIC).take().unwrap_or_else(|| {
                    payload
                        .downcast_ref::<&str>()
                        .map(|s| s.to_string())
                        .or_else(|| payload.downcast_ref::<String>().cloned())
                        .unwrap_or_default()
                });
                self.problem(format!("{command} panicked on {input}: {msg}"));
                None
            }
        }
    }

    fn named(&mut self, command: &str, input: &str, errors: &[FieldError]) {
        if errors.is_empty() {
            self.problem(format!(
                "{command} of {input} failed with an empty error list"
            ));
        }
        for e in errors {
            if e.field.is_empty() || e.message.is_empty() {
                self.problem(format!(
                    "{command} of {input}: an error without a field: {e:?}"
                ));
            }
        }
    }

    fn finite(&mut self, command: &str, input: &str, value: &impl Serialize) {
        // serde_json writes ±∞ and NaN as null; the outputs checked here have no Option but
        // these (a time a run settled, a criterion that does not apply), whose numbers inside
        // are still checked.
        const OPTIONAL: [&str; 6] = [
            ".settled_at_s",
            ".settled_at_no_osc_s",
            ".hook_load",
            ".sliding_to_bottom",
            ".lockup",
            ".vertical_buckling",
        ];
        let mut nulls = Vec::new();
        null_paths(&serde_json::to_value(value).unwrap(), "", &mut nulls);
        nulls.retain(|p| !OPTIONAL.iter().any(|o| p.ends_with(o)));
        if !nulls.is_empty() {
            self.problem(format!("{command} of {input}: non-finite {nulls:?}"));
        }
    }

    fn study_error(&mut self, command: &str, input: &str, e: StudyError) {
        match e {
            StudyError::Invalid(errors) => self.named(command, input, &errors),
            // Validation promises a stable run: a valid case that diverges is a gap in it.
            StudyError::Run(e) => self.problem(format!("{command} of {input} diverged: {e}")),
            // A depth past the case's own that does not validate names its fields.
            StudyError::Limit(slidelab::study::limit::CheckError::Invalid { errors, .. }) => {
                self.search_stops += 1;
                self.named(command, input, &errors)
            }
            StudyError::Limit(e) => {
                self.search_stops += 1;
                if e.to_string().is_empty() {
                    self.problem(format!(
                        "{command} of {input}: a search error without words"
                    ));
                }
            }
        }
    }
}

fn null_paths(v: &Value, prefix: &str, out: &mut Vec<String>) {
    match v {
        Value::Null => out.push(prefix.to_string()),
        Value::Array(a) => {
            for (k, x) in a.iter().enumerate() {
                null_paths(x, &format!("{prefix}[{k}]"), out);
            }
        }
        Value::Object(m) => {
            for (key, x) in m {
                null_paths(x, &format!("{prefix}.{key}"), out);
            }
        }
        _ => {}
    }
}

fn limit_figures(r: &LimitResult) -> Vec<f64> {
    let mut v = vec![r.tolerance_m, r.min_hook_load_n];
    v.extend(r.governing_md_m);
    v.extend(r.governing_md_no_osc_m);
    for c in r.criteria.values() {
        v.extend(c.limit_md_m);
        v.extend(c.limit_md_no_osc_m);
        v.extend(c.binds_at_md_m);
        v.extend(c.binds_at_md_no_osc_m);
    }
    v.extend(r.limit_md_m);
    v.extend(r.limit_md_no_osc_m);
    v.extend(r.extension_m);
    v
}

fn describe(name: &str, changes: &[(&str, f64)]) -> String {
    let mut s = format!("{name}:");
    for (p, x) in changes {
        let _ = write!(s, " {p} = {x:?}");
    }
    s
}

// ------------------------------------------------------------------ the commands

/// Decode and validate `base` with `changes`: each refusal must name its field. Returns the
/// case when it is valid natively.
fn validate_mutation(
    r: &mut Report,
    base: &Case,
    input: &str,
    changes: &[(&str, f64)],
) -> Option<Case> {
    let decoded = r.guarded("decode", input, || mutated(base, changes))?;
    let c = match decoded {
        Ok(c) => c,
        Err(errors) => {
            r.named("decode", input, &errors);
            return None;
        }
    };
    let page = r.guarded("validate (page)", input, || {
        validate_with_limits(&c, &PAGE_LIMITS)
    })?;
    if !page.is_empty() {
        r.named("validate (page)", input, &page);
    }
    let native = r.guarded("validate", input, || validate(&c))?;
    if native.is_empty() {
        Some(c)
    } else {
        r.named("validate", input, &native);
        None
    }
}

/// Validate the case with `changes`; then, if the shortened case with the same changes is
/// valid, run it and its twin. Returns the shortened case when it ran.
fn try_case(r: &mut Report, name: &str, base: &Case, changes: &[(&str, f64)]) -> Option<Case> {
    let input = describe(name, changes);
    validate_mutation(r, base, &input, changes);
    let short_input = format!("{input} (shortened)");
    let short = validate_mutation(r, &shortened(base), &short_input, changes)?;
    r.valid += 1;
    match r.guarded("run", &short_input, || study::run_pair(&short))? {
        Ok(pair) => {
            r.result("run");
            r.finite("run", &short_input, &pair.summary);
        }
        Err(e) => r.study_error("run", &short_input, e),
    }
    Some(short)
}

fn sweep_study(base: &Case, parameters: Vec<Parameter>) -> Study {
    Study {
        schema_version: 1,
        case: Some(serde_json::to_value(base).unwrap()),
        preset: None,
        parameters,
    }
}

fn try_sweep(r: &mut Report, input: &str, study: &Study) {
    match r.guarded("sweep", input, || sweep::run(study)) {
        Some(Ok(result)) => {
            r.result("sweep");
            r.finite("sweep", input, &result.points)
        }
        Some(Err(e)) => r.study_error("sweep", input, e),
        None => {}
    }
}

fn quick_limit_settings() -> LimitSettings {
    LimitSettings {
        tolerance_m: 100.0,
        max_md_m: 5000.0,
        ..LimitSettings::default()
    }
}

fn try_limit(r: &mut Report, input: &str, case: &Case, settings: &LimitSettings) {
    match r.guarded("limit", input, || limit::sliding_limit(case, settings)) {
        Some(Ok(result)) => {
            r.result("limit");
            if limit_figures(&result).iter().any(|x| !x.is_finite()) {
                r.problem(format!(
                    "limit of {input}: non-finite figures in {result:?}"
                ));
            }
        }
        Some(Err(e)) => r.study_error("limit", input, e),
        None => {}
    }
}

fn quick_design(base: &Case) -> Design {
    Design {
        schema_version: 1,
        case: Some(serde_json::to_value(base).unwrap()),
        preset: None,
        pressure_budget_pa: 6e6,
        pressure_drop_per_tool_pa: Some(3e6),
        endurance_limit_pa: 200e6,
        ultimate_strength_pa: 931e6,
        stress_concentration_factor: 2.0,
        counts: vec![1, 2],
        spacings_m: vec![600.0],
        lowest_tool_above_bit_m: 300.0,
    }
}

fn try_design(r: &mut Report, input: &str, d: &Design) {
    match r.guarded("optimize", input, || design::optimise(d)) {
        Some(Ok(result)) => {
            r.result("optimize");
            r.finite("optimize", input, &result.candidates);
            r.finite("optimize", input, &result.curve);
        }
        Some(Err(e)) => r.study_error("optimize", input, e),
        None => {}
    }
}

/// A small deterministic generator for the sample of pairs.
struct Lcg(u64);
impl Lcg {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 33) % n as u64) as usize
    }
}

/// Fields that size a run: their pairs are all tried (on the paper case).
const SIZE_FIELDS: &[&str] = &[
    "well.td_md_m",
    "numerics.ds_m",
    "numerics.dt",
    "numerics.dt_safety",
    "numerics.duration_s",
    "numerics.record_interval_s",
    "friction.slip_displacement_m",
    "string[0].youngs_modulus_pa",
    "string[0].density_kg_m3",
    "string[0].linear_mass_kg_per_m",
];
const SIZE_VALUES: [f64; 6] = [1e-300, 5e-324, 1e300, f64::INFINITY, f64::NAN, TWO_64];

// ------------------------------------------------------------------ the tests

#[test]
fn the_f64_list_matches_the_json_form() {
    for (name, mut c) in bases() {
        assert_eq!(validate(&c), vec![], "{name} must be valid to start from");
        let mut json: Vec<String> = numeric_fields(&c);
        json.retain(|p| p != "schema_version");
        json.sort();
        let mut listed: Vec<String> = f64_slots(&mut c).into_iter().map(|(p, _)| p).collect();
        listed.sort();
        assert_eq!(listed, json, "{name}: f64_slots and the JSON form disagree");
    }
    // The non-finite route really writes the value.
    let c = mutated(&paper_case(), &[("oscillators[3].frequency_hz", f64::NAN)]).unwrap();
    assert!(c.oscillators[3].frequency_hz.is_nan());
    let c = mutated(
        &paper_case(),
        &[("numerics.dt", f64::INFINITY), ("well.td_md_m", 5e-324)],
    )
    .unwrap();
    assert_eq!(c.numerics.dt, TimeStep::Seconds(f64::INFINITY));
    assert_eq!(c.well.td_md_m, 5e-324);
}

#[test]
fn no_input_reaches_a_panic() {
    start_watchdog();
    let t0 = Instant::now();
    let mut r = Report::default();
    let mut fields_tried = 0;
    let mut singles = 0;
    let mut pairs = 0;
    let mut past = 0;

    // 1. Each field alone: every odd value and the values just past its limits.
    // The odd values each case accepts, to be combined in pairs below.
    let mut accepted: Vec<Vec<(String, f64)>> = Vec::new();
    for (name, base) in bases() {
        let fields = numeric_fields(&base);
        fields_tried += fields.len();
        accepted.push(Vec::new());
        for path in &fields {
            for &x in ODD.iter().filter(|&&x| applicable(path, x)) {
                singles += 1;
                if try_case(&mut r, &name, &base, &[(path, x)]).is_some() {
                    accepted.last_mut().unwrap().push((path.clone(), x));
                }
            }
            for x in past_limits(&base, path) {
                past += 1;
                let input = describe(&name, &[(path, x)]);
                try_case(&mut r, &name, &base, &[(path, x)]);
                if let Ok(c) = mutated(&base, &[(path, x)]) {
                    // The window's two ends are judged together, on the end's field.
                    let names = |e: &FieldError| {
                        e.field == *path
                            || (path.starts_with("numerics.analysis_")
                                && e.field.starts_with("numerics.analysis_"))
                    };
                    if !validate(&c).iter().any(names) {
                        r.problem(format!("{input} is past a limit but no error names {path}"));
                    }
                }
            }
        }
    }
    let t_single = t0.elapsed();

    // 2. Pairs: every pair of the fields that size a run (paper case), a sample of pairs of
    // any two fields of every case, and a sample of pairs of values each accepted alone (the
    // ones that reach the solver together).
    let paper = paper_case();
    for (i, a) in SIZE_FIELDS.iter().enumerate() {
        for b in &SIZE_FIELDS[i + 1..] {
            for &x in &SIZE_VALUES {
                for &y in &SIZE_VALUES {
                    pairs += 1;
                    try_case(&mut r, "paper", &paper, &[(a, x), (b, y)]);
                }
            }
        }
    }
    let mut rng = Lcg(15);
    for (name, base) in bases() {
        let fields: Vec<String> = numeric_fields(&base);
        for _ in 0..600 {
            let (i, j) = (rng.below(fields.len()), rng.below(fields.len()));
            let (x, y) = (ODD[rng.below(ODD.len())], ODD[rng.below(ODD.len())]);
            if i == j || !applicable(&fields[i], x) || !applicable(&fields[j], y) {
                continue;
            }
            pairs += 1;
            try_case(&mut r, &name, &base, &[(&fields[i], x), (&fields[j], y)]);
        }
    }
    for ((name, base), ok) in bases().iter().zip(&accepted) {
        for _ in 0..300 {
            let ((a, x), (b, y)) = (&ok[rng.below(ok.len())], &ok[rng.below(ok.len())]);
            if a == b {
                continue;
            }
            pairs += 1;
            try_case(&mut r, name, base, &[(a, *x), (b, *y)]);
        }
    }
    let t_pairs = t0.elapsed();

    // 3. Sweep, limit and optimize of the paper case with each field set to each odd value:
    // the sweep sets it through its own path (one point), the other two start from the case.
    let short_paper = shortened(&paper);
    for path in numeric_fields(&paper) {
        for &x in ODD.iter().filter(|&&x| applicable(&path, x)) {
            let input = describe("paper (shortened)", &[(&path, x)]);
            let study = sweep_study(
                &short_paper,
                vec![Parameter::Field {
                    path: path.clone(),
                    values: vec![x],
                }],
            );
            try_sweep(&mut r, &input, &study);
            let Ok(c) = mutated(&short_paper, &[(&path, x)]) else {
                continue;
            };
            try_limit(&mut r, &input, &c, &quick_limit_settings());
            try_design(&mut r, &input, &quick_design(&c));
        }
    }
    let t_studies = t0.elapsed();

    // 4. The studies' own settings.
    let studies_of = |f: &dyn Fn(f64) -> Vec<Parameter>| -> Vec<(String, Study)> {
        ODD.iter()
            .map(|&x| (format!("{x:?}"), sweep_study(&short_paper, f(x))))
            .collect()
    };
    let mut studies: Vec<(String, Study)> = Vec::new();
    for (v, s) in studies_of(&|x| {
        vec![Parameter::OscillatorCount {
            values: vec![2],
            from_md_m: x,
            to_md_m: 2700.0,
        }]
    }) {
        studies.push((format!("oscillator_count from_md_m = {v}"), s));
    }
    for (v, s) in studies_of(&|x| {
        vec![Parameter::OscillatorCount {
            values: vec![2],
            from_md_m: 800.0,
            to_md_m: x,
        }]
    }) {
        studies.push((format!("oscillator_count to_md_m = {v}"), s));
    }
    for count in [0, 1, 100, 101, 1_000_000_000_000, usize::MAX] {
        studies.push((
            format!("oscillator_count values = [{count}]"),
            sweep_study(
                &short_paper,
                vec![Parameter::OscillatorCount {
                    values: vec![count],
                    from_md_m: 800.0,
                    to_md_m: 2700.0,
                }],
            ),
        ));
    }
    for (v, s) in studies_of(&|x| {
        vec![Parameter::EqualImpulse {
            forms: vec![Form {
                waveform: Waveform::Sine,
                frequency_hz: x,
            }],
        }]
    }) {
        studies.push((format!("equal_impulse frequency_hz = {v}"), s));
    }
    for (v, s) in studies_of(&|x| {
        vec![Parameter::EqualImpulse {
            forms: vec![Form {
                waveform: Waveform::HalfSinePulse { duty: x },
                frequency_hz: 5.0,
            }],
        }]
    }) {
        studies.push((format!("equal_impulse duty = {v}"), s));
    }
    for (v, s) in studies_of(&|x| {
        vec![Parameter::EqualImpulse {
            forms: vec![Form {
                waveform: Waveform::Table {
                    phase: vec![0.0, x],
                    force_fraction: vec![1.0, x],
                },
                frequency_hz: 5.0,
            }],
        }]
    }) {
        studies.push((format!("equal_impulse table = {v}"), s));
    }
    let many = || Parameter::Field {
        path: "friction.mu_static".into(),
        values: vec![0.25; 21],
    };
    studies.push((
        "two parameters of 21 values (441 points)".into(),
        sweep_study(&short_paper, vec![many(), many()]),
    ));
    studies.push(("no parameters".into(), sweep_study(&short_paper, vec![])));
    studies.push((
        "a path that matches nothing".into(),
        sweep_study(
            &short_paper,
            vec![Parameter::Field {
                path: "oscillators[99].md_m".into(),
                values: vec![1.0],
            }],
        ),
    ));
    for (input, study) in &studies {
        try_sweep(&mut r, input, study);
    }

    let settings_with = |f: &dyn Fn(&mut LimitSettings)| {
        let mut s = quick_limit_settings();
        f(&mut s);
        s
    };
    for &x in &ODD {
        for (field, s) in [
            ("min_hook_load_n", settings_with(&|s| s.min_hook_load_n = x)),
            ("tolerance_m", settings_with(&|s| s.tolerance_m = x)),
            ("max_md_m", settings_with(&|s| s.max_md_m = x)),
        ] {
            try_limit(
                &mut r,
                &format!("limit settings {field} = {x:?}"),
                &short_paper,
                &s,
            );
        }
    }
    // The resolution at both ends of its range, and the envelope basis.
    for tolerance_m in [1e-3, 500.0, 500.0f64.next_up(), 1000.0] {
        let s = settings_with(&|s| {
            s.tolerance_m = tolerance_m;
            s.basis = Basis::Envelope;
        });
        try_limit(
            &mut r,
            &format!("limit settings tolerance_m = {tolerance_m:?}, envelope"),
            &short_paper,
            &s,
        );
    }

    let design_with = |f: &dyn Fn(&mut Design)| {
        let mut d = quick_design(&short_paper);
        f(&mut d);
        d
    };
    for &x in &ODD {
        let designs: [(&str, Design); 7] = [
            (
                "pressure_budget_pa",
                design_with(&|d| d.pressure_budget_pa = x),
            ),
            (
                "pressure_drop_per_tool_pa",
                design_with(&|d| d.pressure_drop_per_tool_pa = Some(x)),
            ),
            (
                "endurance_limit_pa",
                design_with(&|d| d.endurance_limit_pa = x),
            ),
            (
                "ultimate_strength_pa",
                design_with(&|d| d.ultimate_strength_pa = x),
            ),
            (
                "stress_concentration_factor",
                design_with(&|d| d.stress_concentration_factor = x),
            ),
            (
                "lowest_tool_above_bit_m",
                design_with(&|d| d.lowest_tool_above_bit_m = x),
            ),
            ("spacings_m", design_with(&|d| d.spacings_m = vec![x])),
        ];
        for (field, d) in &designs {
            try_design(&mut r, &format!("design {field} = {x:?}"), d);
        }
    }
    for counts in [
        vec![],
        vec![0],
        vec![31],
        vec![usize::MAX],
        (1..=30).collect::<Vec<_>>(),
    ] {
        let d = design_with(&|d| {
            d.counts = counts.clone();
            d.spacings_m = vec![300.0, 400.0, 500.0, 600.0, 700.0, 800.0, 900.0];
        });
        try_design(
            &mut r,
            &format!("design counts = {counts:?} × 7 spacings"),
            &d,
        );
    }
    let t_total = t0.elapsed();

    let values = ODD.len();
    eprintln!(
        "no_panic: {fields_tried} numeric fields in {} cases × {values} odd values ({singles} single inputs) \
         + {past} values just past a limit + {pairs} pairs; {} inputs valid (each run); \
         commands: {:?}, of which returned a result: {:?} ({} limit searches stopped on a depth \
         that could not run); {:.1} s (single {:.1} s, pairs {:.1} s, studies {:.1} s)",
        bases().len(),
        r.valid,
        r.commands,
        r.results,
        r.search_stops,
        t_total.as_secs_f64(),
        t_single.as_secs_f64(),
        (t_pairs - t_single).as_secs_f64(),
        (t_studies - t_pairs).as_secs_f64(),
    );
    assert!(singles > 1000 && pairs > 1000, "too few inputs tried");
    assert!(
        r.results.get("run").copied().unwrap_or(0) > 100,
        "too few valid runs: the harness is not reaching the solver"
    );
    assert!(
        r.problems.is_empty(),
        "{} problems:\n{}",
        r.problems.len(),
        r.problems.join("\n")
    );
}

#[test]
fn study_settings_out_of_range_are_refused_by_name() {
    let short = shortened(&paper_case());
    let field_of = |e: StudyError| match e {
        StudyError::Invalid(errors) => errors.into_iter().map(|e| e.field).collect::<Vec<_>>(),
        other => panic!("expected field errors, got {other}"),
    };
    // A sweep of 10^12 oscillators is refused before one tool is made.
    let study = sweep_study(
        &short,
        vec![Parameter::OscillatorCount {
            values: vec![3, 1_000_000_000_000],
            from_md_m: 800.0,
            to_md_m: f64::NAN,
        }],
    );
    let fields = field_of(sweep::run(&study).unwrap_err());
    assert_eq!(fields, ["parameters[0].to_md_m", "parameters[0].values[1]"]);
    // The limit search's resolution: 0 never closed its bracket, 1000 m crossed clamp's bounds.
    for tolerance_m in [0.0, 1000.0, f64::NAN] {
        let s = LimitSettings {
            tolerance_m,
            ..LimitSettings::default()
        };
        assert_eq!(
            field_of(limit::sliding_limit(&short, &s).unwrap_err()),
            ["tolerance_m"]
        );
        assert!(limit::search(&short, &s)
            .unwrap_err()
            .to_string()
            .contains("tolerance_m: "));
    }
    // The design's strengths bound the Goodman utilisation (5e-324 Pa made it infinite).
    let mut d = quick_design(&short);
    d.endurance_limit_pa = 5e-324;
    d.ultimate_strength_pa = f64::INFINITY;
    assert_eq!(
        field_of(design::optimise(&d).unwrap_err()),
        ["endurance_limit_pa", "ultimate_strength_pa"]
    );
    // A vertical well has no friction to reduce: the reduction is 0, not 0/0.
    let mut vertical = short.clone();
    vertical.well.trajectory = Trajectory::BuildAndHold {
        kop_md_m: 500.0,
        build_rate_deg_per_m: 0.1,
        final_inclination_deg: 0.0,
        azimuth_deg: 0.0,
    };
    let r = design::optimise(&quick_design(&vertical)).unwrap();
    assert!(!r.candidates.is_empty());
    for c in &r.candidates {
        assert_eq!(c.friction_reduction, 0.0, "{c:?}");
    }
}
