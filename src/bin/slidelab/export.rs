//! CSV export of every series of a run pair.

use slidelab::dynamics::RunOutput;
use slidelab::study::PairOutput;
use std::fmt::Write as _;
use std::path::Path;

fn columns(header: &[&str], cols: &[&[f64]]) -> String {
    let mut s = header.join(",");
    s.push('\n');
    let rows = cols.iter().map(|c| c.len()).max().unwrap_or(0);
    for r in 0..rows {
        for (k, c) in cols.iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            if let Some(v) = c.get(r) {
                let _ = write!(s, "{v}");
            }
        }
        s.push('\n');
    }
    s
}

fn write_run(dir: &Path, tag: &str, run: &RunOutput) -> std::io::Result<()> {
    std::fs::write(
        dir.join(format!("hook_load_{tag}.csv")),
        columns(
            &["time_s", "hook_load_n", "wob_n"],
            &[&run.time_s, &run.hook_load_n, &run.wob_n],
        ),
    )?;
    for p in &run.probes {
        std::fs::write(
            dir.join(format!("probe_{:.0}m_{tag}.csv", p.md_m)),
            columns(
                &[
                    "time_s",
                    "displacement_m",
                    "velocity_m_s",
                    "friction_coefficient",
                    "axial_force_n",
                ],
                &[
                    &run.time_s,
                    &p.displacement_m,
                    &p.velocity_m_s,
                    &p.friction_coefficient,
                    &p.axial_force_n,
                ],
            ),
        )?;
    }
    for s in &run.snapshots {
        std::fs::write(
            dir.join(format!("snapshot_{:.3}s_{tag}.csv", s.time_s)),
            columns(
                &[
                    "md_m",
                    "axial_force_n",
                    "contact_force_n_per_m",
                    "displacement_m",
                    "velocity_m_s",
                    "friction_coefficient",
                ],
                &[
                    &run.md_m,
                    &s.axial_force_n,
                    &s.contact_force_n_per_m,
                    &s.displacement_m,
                    &s.velocity_m_s,
                    &s.friction_coefficient,
                ],
            ),
        )?;
    }
    std::fs::write(
        dir.join(format!("along_md_{tag}.csv")),
        columns(
            &[
                "md_m",
                "mean_friction_n_per_m",
                "mean_contact_n_per_m",
                "avg_friction_coefficient",
                "axial_force_min_n",
                "axial_force_max_n",
                "static_axial_force_n",
                "static_contact_n_per_m",
            ],
            &[
                &run.md_m,
                &run.mean_friction_n_per_m,
                &run.mean_contact_n_per_m,
                &run.avg_friction_coefficient,
                &run.axial_force_min_n,
                &run.axial_force_max_n,
                &run.static_axial_force_n,
                &run.static_contact_n_per_m,
            ],
        ),
    )
}

pub fn write_csv_dir(dir: &Path, pair: &PairOutput) -> std::io::Result<()> {
    write_run(dir, "with_osc", &pair.with)?;
    write_run(dir, "no_osc", &pair.without)?;
    std::fs::write(
        dir.join("summary.json"),
        serde_json::to_string_pretty(&pair.summary).unwrap_or_default(),
    )
}

pub fn write_sweep(
    dir: &Path,
    result: &slidelab::study::sweep::StudyResult,
) -> std::io::Result<()> {
    let mut s = String::new();
    for p in &result.parameters {
        let _ = write!(s, "{p},");
    }
    s.push_str("label,mean_hook_load_n,hook_load_swing_n,string_friction_n,friction_reduction,string_avg_friction_coefficient,peak_alternating_stress_pa,hook_load_cycle_swing_n,peak_cycle_stress_pa,settled,settled_no_osc\n");
    for p in &result.points {
        for c in &p.coordinates {
            let _ = write!(s, "{c},");
        }
        let _ = writeln!(
            s,
            "\"{}\",{},{},{},{},{},{},{},{},{},{}",
            p.label.replace('"', "'"),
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
    std::fs::write(dir.join("sweep.csv"), s)
}

pub fn write_design(
    dir: &Path,
    result: &slidelab::study::design::DesignResult,
) -> std::io::Result<()> {
    let mut s = String::from("count,spacing_m,friction_reduction,mean_hook_load_n,pressure_pa,fatigue_utilisation,fatigue_md_m,within_pressure,within_fatigue\n");
    for c in &result.candidates {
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
    std::fs::write(dir.join("designs.csv"), s)
}

pub fn write_limit(dir: &Path, r: &slidelab::study::limit::LimitResult) -> std::io::Result<()> {
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| v.to_string());
    let name = |v: &dyn erased::Name| v.name();
    let mut s = String::from(
        "criterion,selected,limit_md_m,limit_md_no_osc_m,binds_at_md_m,binds_at_md_no_osc_m,first_fails_md_m,first_fails_md_no_osc_m,bound,bound_no_osc\n",
    );
    for (c, l) in &r.criteria {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{}",
            name(c),
            l.selected,
            opt(l.limit_md_m),
            opt(l.limit_md_no_osc_m),
            opt(l.binds_at_md_m),
            opt(l.binds_at_md_no_osc_m),
            opt(l.first_fails_md_m),
            opt(l.first_fails_md_no_osc_m),
            l.bound.as_ref().map_or(String::new(), |b| name(b)),
            l.bound_no_osc.as_ref().map_or(String::new(), |b| name(b)),
        );
    }
    let _ = writeln!(
        s,
        "governing,true,{},{},{},{},,,{},{}",
        opt(r.limit_md_m),
        opt(r.limit_md_no_osc_m),
        opt(r.governing_md_m),
        opt(r.governing_md_no_osc_m),
        r.governing.as_ref().map_or("none".into(), |g| name(g)),
        r.governing_no_osc
            .as_ref()
            .map_or("none".into(), |g| name(g)),
    );
    std::fs::write(dir.join("limit.csv"), s)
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

pub fn write_grid_check(
    dir: &Path,
    r: &slidelab::study::grid_check::GridCheck,
) -> std::io::Result<()> {
    let mut s = String::from("name,value,refined,relative_change,flagged,extreme\n");
    for row in &r.rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{}",
            row.name, row.value, row.refined, row.relative_change, row.flagged, row.extreme
        );
    }
    std::fs::write(dir.join("grid_check.csv"), s)
}
