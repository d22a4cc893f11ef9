//! CSV text of every result, in one layout for the command line (which writes it to files)
//! and the page (which offers it as downloads). SI throughout, the unit in each column's name;
//! full resolution (nothing decimated). A run and its twin without oscillators share one file,
//! their columns tagged `with_osc` and `no_osc`.

use crate::dynamics::RunOutput;
use crate::study::design::Candidate;
use crate::study::grid_check::GridCheck;
use crate::study::limit::LimitResult;
use crate::study::sweep::StudyPoint;
use std::fmt::Write as _;

const TAGS: [&str; 2] = ["with_osc", "no_osc"];

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn quoted(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// CSV from column names and columns (a shorter column leaves its cells empty; a non-finite
/// value is an empty cell).
fn columns(header: &[String], cols: &[&[f64]]) -> String {
    let names: Vec<String> = header.iter().map(|h| quoted(h)).collect();
    let mut s = names.join(",");
    s.push('\n');
    let rows = cols.iter().map(|c| c.len()).max().unwrap_or(0);
    for r in 0..rows {
        for (k, c) in cols.iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            if let Some(v) = c.get(r).filter(|v| v.is_finite()) {
                let _ = write!(s, "{v}");
            }
        }
        s.push('\n');
    }
    s
}

/// Time series of a run and its twin: hook load, WOB and every probe against time.
pub fn time_series_csv(with: &RunOutput, without: &RunOutput) -> String {
    let mut header = vec!["time_s".to_string()];
    let mut cols: Vec<&[f64]> = vec![&with.time_s];
    for (run, tag) in [with, without].into_iter().zip(TAGS) {
        header.push(format!("hook_load_n_{tag}"));
        header.push(format!("wob_n_{tag}"));
        cols.push(&run.hook_load_n);
        cols.push(&run.wob_n);
        for p in &run.probes {
            let at = format!("at_{}m_{tag}", p.md_m);
            for (name, col) in [
                ("displacement_m", &p.displacement_m),
                ("velocity_m_s", &p.velocity_m_s),
                ("friction_coefficient", &p.friction_coefficient),
                ("axial_force_n", &p.axial_force_n),
            ] {
                header.push(format!("{name}_{at}"));
                cols.push(col);
            }
        }
    }
    columns(&header, &cols)
}

/// The space-time map of a run and its twin (`dynamics::space_time`): one row per time sample,
/// one column per MD bin and run, named by the bin's middle MD (`with_osc_at_<md>m`), holding
/// `what` of the cells: the state (0 stuck, 1 sliding down, −1 sliding up) or the mean
/// velocity in m/s.
pub fn space_time_csv(with: &RunOutput, without: &RunOutput, what: SpaceTimeField) -> String {
    let mut header = vec!["time_s".to_string()];
    for (run, tag) in [with, without].into_iter().zip(TAGS) {
        for md in &run.space_time.md_m {
            header.push(format!("{tag}_at_{md:.1}m"));
        }
    }
    let names: Vec<String> = header.iter().map(|h| quoted(h)).collect();
    let mut s = names.join(",");
    s.push('\n');
    let rows = with
        .space_time
        .time_s
        .len()
        .max(without.space_time.time_s.len());
    for r in 0..rows {
        let time = with
            .space_time
            .time_s
            .get(r)
            .or(without.space_time.time_s.get(r));
        if let Some(t) = time {
            let _ = write!(s, "{t}");
        }
        for run in [with, without] {
            let m = &run.space_time;
            let bins = m.md_m.len();
            for b in 0..bins {
                s.push(',');
                match what {
                    SpaceTimeField::State => {
                        if let Some(x) = m.state.get(r * bins + b) {
                            let _ = write!(s, "{x}");
                        }
                    }
                    SpaceTimeField::Velocity => {
                        if let Some(x) = m.velocity_m_s.get(r * bins + b) {
                            let _ = write!(s, "{x}");
                        }
                    }
                }
            }
        }
        s.push('\n');
    }
    s
}

/// Which of a space-time map's two fields a CSV holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpaceTimeField {
    State,
    Velocity,
}

/// Results along the string of a run and its twin: window means and extremes, the static
/// state, and every snapshot, against MD.
pub fn along_string_csv(with: &RunOutput, without: &RunOutput) -> String {
    let mut header = vec!["md_m".to_string()];
    let mut cols: Vec<&[f64]> = vec![&with.md_m];
    for (run, tag) in [with, without].into_iter().zip(TAGS) {
        for (name, col) in [
            ("mean_friction_n_per_m", &run.mean_friction_n_per_m),
            ("mean_contact_n_per_m", &run.mean_contact_n_per_m),
            ("avg_friction_coefficient", &run.avg_friction_coefficient),
            ("axial_force_mean_n", &run.axial_force_mean_n),
            ("axial_force_min_n", &run.axial_force_min_n),
            ("axial_force_max_n", &run.axial_force_max_n),
            ("static_axial_force_n", &run.static_axial_force_n),
            ("static_contact_n_per_m", &run.static_contact_n_per_m),
        ] {
            header.push(format!("{name}_{tag}"));
            cols.push(col);
        }
        for s in &run.snapshots {
            let at = format!("at_{}s_{tag}", s.time_s);
            for (name, col) in [
                ("axial_force_n", &s.axial_force_n),
                ("contact_force_n_per_m", &s.contact_force_n_per_m),
                ("displacement_m", &s.displacement_m),
                ("velocity_m_s", &s.velocity_m_s),
                ("friction_coefficient", &s.friction_coefficient),
            ] {
                header.push(format!("{name}_{at}"));
                cols.push(col);
            }
        }
    }
    columns(&header, &cols)
}

/// The sweep's table: one row per point, its coordinates (one column per parameter, named by
/// the parameter's label), its label and its outputs.
pub fn sweep_csv(parameters: &[String], points: &[StudyPoint]) -> String {
    let mut s = String::new();
    for p in parameters {
        let _ = write!(s, "{},", quoted(p));
    }
    s.push_str("label,mean_hook_load_n,hook_load_swing_n,string_friction_n,friction_reduction,string_avg_friction_coefficient,peak_alternating_stress_pa,hook_load_cycle_swing_n,peak_cycle_stress_pa,settled,settled_no_osc\n");
    for p in points {
        for c in &p.coordinates {
            let _ = write!(s, "{c},");
        }
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{}",
            quoted(&p.label),
            p.mean_hook_load_n,
            p.hook_load_swing_n,
            p.string_friction_n,
            p.friction_reduction,
            p.string_avg_friction_coefficient,
            p.peak_alternating_stress_pa,
            p.hook_load_cycle_swing_n,
            p.peak_cycle_stress_pa,
            p.settled,
            p.settled_no_osc
        );
    }
    s
}

/// Every design evaluated: tool count and spacing, friction reduction, pressure and fatigue.
pub fn design_csv(candidates: &[Candidate]) -> String {
    let mut s = String::from("count,spacing_m,friction_reduction,mean_hook_load_n,pressure_pa,fatigue_utilisation,fatigue_md_m,within_pressure,within_fatigue\n");
    for c in candidates {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{}",
            c.count,
            c.spacing_m,
            c.friction_reduction,
            c.mean_hook_load_n,
            c.pressure_pa,
            c.fatigue_utilisation,
            c.fatigue_md_m,
            c.within_pressure,
            c.within_fatigue
        );
    }
    s
}

/// The sliding limit: a row per criterion with and without the tools, then the governing one.
pub fn limit_csv(r: &LimitResult) -> String {
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| v.to_string());
    let name = |v: &dyn erased::Name| v.name();
    let mut s = String::from(
        "criterion,selected,limit_md_m,limit_uncertainty_m,limit_md_no_osc_m,limit_uncertainty_no_osc_m,binds_at_md_m,binds_at_md_no_osc_m,first_fails_md_m,first_fails_md_no_osc_m,bound,bound_no_osc,fit_runs,fit_runs_no_osc\n",
    );
    let runs = |f: &Option<crate::study::limit_fit::CrossingFit>| {
        f.as_ref().map_or(String::new(), |f| f.runs.to_string())
    };
    for (c, l) in &r.criteria {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            name(c),
            l.selected,
            opt(l.limit_md_m),
            opt(l.uncertainty_m),
            opt(l.limit_md_no_osc_m),
            opt(l.uncertainty_no_osc_m),
            opt(l.binds_at_md_m),
            opt(l.binds_at_md_no_osc_m),
            opt(l.first_fails_md_m),
            opt(l.first_fails_md_no_osc_m),
            l.bound.as_ref().map_or(String::new(), |b| name(b)),
            l.bound_no_osc.as_ref().map_or(String::new(), |b| name(b)),
            runs(&l.fit),
            runs(&l.fit_no_osc),
        );
    }
    let _ = writeln!(
        s,
        "governing,true,{},{},{},{},{},{},,,{},{},,",
        opt(r.limit_md_m),
        opt(r.limit_uncertainty_m),
        opt(r.limit_md_no_osc_m),
        opt(r.limit_uncertainty_no_osc_m),
        opt(r.governing_md_m),
        opt(r.governing_md_no_osc_m),
        r.governing.as_ref().map_or("none".into(), |g| name(g)),
        r.governing_no_osc
            .as_ref()
            .map_or("none".into(), |g| name(g)),
    );
    s
}

/// The snake_case name serde gives an enum value.
mod erased {
    pub trait Name {
        fn name(&self) -> String;
    }
    impl<T: serde::Serialize> Name for T {
        fn name(&self) -> String {
            serde_json::to_value(self)
                .ok()
                .and_then(|v| v.as_str().map(String::from))
                .unwrap_or_default()
        }
    }
}

/// The grid check: every summary number on both grids and its relative change.
pub fn grid_check_csv(r: &GridCheck) -> String {
    let mut s = String::from("name,value,refined,relative_change,flagged,extreme\n");
    for row in &r.rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{}",
            row.name, row.value, row.refined, row.relative_change, row.flagged, row.extreme
        );
    }
    s
}

/// The broomstick: one row per bit depth, a column per curve (`pick_up_cased_0.2_open_0.3_n`),
/// then sliding with the tools and the friction it mobilised.
pub fn broomstick_csv(b: &crate::study::broomstick::Broomstick) -> String {
    let mut header = vec!["bit_md_m".to_string()];
    let mut cols: Vec<Vec<f64>> = vec![b.bit_md_m.clone()];
    let unwrap = |v: &[Option<f64>]| v.iter().map(|x| x.unwrap_or(f64::NAN)).collect::<Vec<_>>();
    for c in &b.curves {
        header.push(match c.factors {
            Some(f) => format!("{}_cased_{}_open_{}_n", c.operation.key(), f.cased, f.open),
            None => format!("{}_n", c.operation.key()),
        });
        cols.push(unwrap(&c.hook_load_n));
    }
    if let Some(t) = &b.with_tools {
        header.push("sliding_with_tools_n".into());
        cols.push(unwrap(&t.hook_load_n));
        header.push("mobilised_friction".into());
        cols.push(t.mobilised_friction.clone());
    }
    let refs: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
    columns(&header, &refs)
}

/// A calibration's residuals, one row per measured point, then its fits.
pub fn calibration_csv(c: &crate::study::calibrate::Calibration) -> String {
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| v.to_string());
    let mut s = String::from("line,bit_md_m,operation,measured_n,model_n,residual_n,outlier\n");
    for r in &c.residuals {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            r.line,
            r.bit_md_m,
            r.operation.key(),
            r.measured_n,
            opt(r.model_n),
            opt(r.residual_n),
            r.outlier
        );
    }
    s.push_str("\nfit,fitted,cased,cased_half_width,open,open_half_width,points,rms_n,hides_disagreement\n");
    for f in c.per_operation.iter().chain(c.joint.iter()) {
        let ops: Vec<&str> = f.operations.iter().map(|o| o.key()).collect();
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{}",
            ops.join("+"),
            erased::Name::name(&f.fitted),
            f.factors.cased,
            opt(f.cased_half_width),
            f.factors.open,
            opt(f.open_half_width),
            f.points,
            f.rms_n,
            f.hides_disagreement
        );
    }
    s
}

/// The limit's odds: P10/P50/P90 with and without the tools and of the extension.
pub fn odds_csv(o: &crate::study::odds::Odds) -> String {
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| v.to_string());
    let mut s = String::from(
        "quantity,p10_m,p50_m,p90_m,p10_sampling_m,p50_sampling_m,p90_sampling_m,search_uncertainty_m\n",
    );
    for (name, q) in [
        ("limit_with_tools", &o.with_tools),
        ("limit_without_tools", &o.without_tools),
        ("extension", &o.extension),
    ] {
        let _ = writeln!(
            s,
            "{name},{},{},{},{},{},{},{}",
            opt(q.p10_m),
            opt(q.p50_m),
            opt(q.p90_m),
            q.sampling_m[0],
            q.sampling_m[1],
            q.sampling_m[2],
            opt(q.search_m)
        );
    }
    s
}
