//! Helpers for the physics tests: small cases built from the paper preset.
#![allow(dead_code)]

use slidelab::case::*;

/// The paper's pipe and mud in a well given by survey stations, with friction μ (static =
/// dynamic), no viscosity, no oscillators, the hook still and no WOB.
pub fn simple_case(td_m: f64, stations: Vec<(f64, f64)>, mu: f64, ds_m: f64) -> Case {
    let mut c = paper_case();
    c.name = "test".into();
    c.well = Well {
        td_md_m: td_m,
        trajectory: Trajectory::Survey {
            stations: stations
                .into_iter()
                .map(|(md_m, inclination_deg)| SurveyStation {
                    md_m,
                    inclination_deg,
                    azimuth_deg: 0.0,
                })
                .collect(),
        },
    };
    c.hole[0].bottom_md_m = td_m;
    c.string[0].length_m = td_m;
    c.friction.mu_static = mu;
    c.friction.mu_dynamic = mu;
    c.fluid.viscosity_pa_s = 0.0;
    c.oscillators.clear();
    c.operation.hook = HookMotion::ConstantSpeed { speed_m_per_s: 0.0 };
    c.operation.wob = WobSchedule::Constant { force_n: 0.0 };
    c.numerics.ds_m = ds_m;
    c.numerics.dt = TimeStep::Keyword("auto".into());
    c.numerics.probe_md_m = vec![td_m];
    c.numerics.snapshot_times_s = vec![];
    c
}

pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}
