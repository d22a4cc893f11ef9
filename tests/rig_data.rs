//! Trip hook loads (pick-up, slack-off, rotating, sliding) against closed forms and an
//! independent station-by-station soft-string code; friction calibration on synthetic rig data.

// Closed forms with tolerances: the platform's transcendental functions are fine here.
#![allow(clippy::disallowed_methods)]

mod common;
use common::*;
use slidelab::case::{paper_case, Case, HoleSection, NormalForceModel, SurveyStation, Trajectory};
use slidelab::string::buoyed_weight_n_per_m;
use slidelab::study::calibrate::{apply, calibrate, CalibrationSettings, Fitted};
use slidelab::study::measured::MeasuredPoint;
use slidelab::study::trip::{FrictionFactors, StringAtDepth, TripOperation};

fn uniform(mu: f64) -> FrictionFactors {
    FrictionFactors {
        cased: mu,
        open: mu,
    }
}

fn soft_string(mut c: Case) -> Case {
    c.friction.normal_force = NormalForceModel::SoftString;
    c.friction.buckling_contact = false;
    c.fluid.flow_rate_m3_per_s = 0.0;
    c
}

fn q_e(case: &Case) -> f64 {
    let d = case.fluid.density_kg_m3;
    buoyed_weight_n_per_m(&case.string[0], d, d)
}

/// Vertical hole has no contact: every operation reads the buoyed weight (less the WOB on
/// bottom), whatever the friction.
#[test]
fn in_vertical_hole_friction_moves_nothing() {
    let case = soft_string(simple_case(2000.0, vec![(0.0, 0.0)], 0.3, 2.0));
    let s = StringAtDepth::new(&case, 2000.0);
    let weight = q_e(&case) * 2000.0;
    for op in [
        TripOperation::PickUp,
        TripOperation::SlackOff,
        TripOperation::Rotating,
    ] {
        let h = s.hook_load_n(op, uniform(0.3)).unwrap();
        assert!(rel(h, weight) < 1e-9, "{op:?}: {h} vs {weight}");
    }
    let wob = case.operation.wob.force_n(0.0);
    let slide = s.hook_load_n(TripOperation::Sliding, uniform(0.3)).unwrap();
    assert!(rel(slide, weight - wob) < 1e-9);
}

/// A straight hole at 40° from surface: T = q·L·(cos θ ± μ sin θ) (the inclined plane).
#[test]
fn a_straight_inclined_hole_is_the_inclined_plane() {
    let theta = 40f64.to_radians();
    let case = soft_string(simple_case(
        2500.0,
        vec![(0.0, 40.0), (2500.0, 40.0)],
        0.0,
        2.0,
    ));
    let s = StringAtDepth::new(&case, 2500.0);
    let q = q_e(&case) * 2500.0;
    let mu = 0.25;
    let cases = [
        (TripOperation::PickUp, q * (theta.cos() + mu * theta.sin())),
        (
            TripOperation::SlackOff,
            q * (theta.cos() - mu * theta.sin()),
        ),
        (TripOperation::Rotating, q * theta.cos()),
    ];
    for (op, expected) in cases {
        let h = s.hook_load_n(op, uniform(mu)).unwrap();
        assert!(rel(h, expected) < 1e-9, "{op:?}: {h} vs {expected}");
    }
}

/// Vertical to 2500 m, a build of radius R to 90°, then 3000 m of horizontal hole. In the
/// horizontal the tension is ∓μ·q·L_h. Through the build, in the regime where tension lifts the
/// pipe on pick-up (T/R > q sin θ) and compression presses it on slack-off, both obey
/// dT/dθ + μT = qR(μ sin θ − cos θ), whose solution from θ₂ up to θ₁ is
/// T₁ = (T₂ − A sin θ₂ − B cos θ₂)·e^{μ(θ₂−θ₁)} + A sin θ₁ + B cos θ₁ with
/// A = qR(μ² − 1)/(1 + μ²), B = −2μqR/(1 + μ²) (Aadnøy, Fazaelizadeh & Hareland, "A 3D analytical
/// model for wellbore friction", JCPT 49(10), 2010, Eq. 7 for the build). The vertical adds q·K.
#[test]
fn a_constant_curvature_build_matches_the_analytical_model() {
    let kop = 2500.0;
    let radius = 573.0;
    let build_len = radius * std::f64::consts::FRAC_PI_2;
    let heel = kop + build_len;
    let td = heel + 3000.0;
    let case = soft_string(simple_case(
        td,
        vec![(0.0, 0.0), (kop, 0.0), (heel, 90.0), (td, 90.0)],
        0.0,
        1.0,
    ));
    let s = StringAtDepth::new(&case, td);
    let q = q_e(&case);
    let mu: f64 = 0.4;
    let a = q * radius * (mu * mu - 1.0) / (1.0 + mu * mu);
    let b = -2.0 * mu * q * radius / (1.0 + mu * mu);
    let through_build = |t_heel: f64| {
        let th2 = std::f64::consts::FRAC_PI_2;
        (t_heel - a * th2.sin() - b * th2.cos()) * (mu * th2).exp() + b
    };
    let pick_up = through_build(mu * q * 3000.0) + q * kop;
    let slack_off = through_build(-mu * q * 3000.0) + q * kop;
    let h_pu = s.hook_load_n(TripOperation::PickUp, uniform(mu)).unwrap();
    let h_so = s.hook_load_n(TripOperation::SlackOff, uniform(mu)).unwrap();
    // The grid resolves the arc at 1 m in 900: its error is far below the 0.5 % asked.
    assert!(rel(h_pu, pick_up) < 5e-3, "pick-up {h_pu} vs {pick_up}");
    assert!(
        rel(h_so, slack_off) < 5e-3,
        "slack-off {h_so} vs {slack_off}"
    );
    println!(
        "build: pick-up {h_pu:.0} vs {pick_up:.0} N ({:.2e}), slack-off {h_so:.0} vs {slack_off:.0} N ({:.2e})",
        rel(h_pu, pick_up),
        rel(h_so, slack_off)
    );
}

/// An independent soft-string code: Johancsik, Friesen & Dawson (SPE 11380, 1984), station by
/// station on a survey resampled every metre by its own minimum-curvature arcs, with
/// N = √((T·Δφ·sin θ̄)² + (W·sin θ̄ − T·Δθ)²) and ΔT = W·cos θ̄ ± μ·N per interval.
fn johancsik(stations: &[(f64, f64, f64)], q: f64, mu: f64, direction: f64) -> f64 {
    // Resample: positions of tangents along each minimum-curvature arc (slerp of the tangent).
    let tangent = |inc: f64, azi: f64| {
        let (i, a) = (inc.to_radians(), azi.to_radians());
        [i.sin() * a.cos(), i.sin() * a.sin(), i.cos()]
    };
    let mut samples: Vec<(f64, f64, f64)> = Vec::new(); // (md, inc rad, azi rad)
    for w in stations.windows(2) {
        let (md1, i1, a1) = w[0];
        let (md2, i2, a2) = w[1];
        let (t1, t2) = (tangent(i1, a1), tangent(i2, a2));
        let dot: f64 = (0..3).map(|k| t1[k] * t2[k]).sum::<f64>().clamp(-1.0, 1.0);
        let dogleg = dot.acos();
        let n = ((md2 - md1) / 1.0).round().max(1.0) as usize;
        for j in 0..n {
            let f = j as f64 / n as f64;
            let t = if dogleg < 1e-12 {
                t1
            } else {
                let (wa, wb) = (
                    ((1.0 - f) * dogleg).sin() / dogleg.sin(),
                    (f * dogleg).sin() / dogleg.sin(),
                );
                [
                    wa * t1[0] + wb * t2[0],
                    wa * t1[1] + wb * t2[1],
                    wa * t1[2] + wb * t2[2],
                ]
            };
            let inc = t[2].clamp(-1.0, 1.0).acos();
            let azi = t[1].atan2(t[0]);
            samples.push((md1 + f * (md2 - md1), inc, azi));
        }
    }
    let (md, i, a) = *stations.last().unwrap();
    samples.push((md, i.to_radians(), a.to_radians()));
    let mut tension = 0.0;
    for w in samples.windows(2).rev() {
        let (md1, i1, a1) = w[0];
        let (md2, i2, a2) = w[1];
        let weight = q * (md2 - md1);
        let mean_inc = 0.5 * (i1 + i2);
        let mut d_azi = a2 - a1;
        if d_azi > std::f64::consts::PI {
            d_azi -= 2.0 * std::f64::consts::PI;
        } else if d_azi < -std::f64::consts::PI {
            d_azi += 2.0 * std::f64::consts::PI;
        }
        let n = ((tension * d_azi * mean_inc.sin()).powi(2)
            + (weight * mean_inc.sin() - tension * (i2 - i1)).powi(2))
        .sqrt();
        tension += weight * mean_inc.cos() + direction * mu * n;
    }
    tension
}

/// A 3-D well: vertical, a build and turn, a tangent, a drop-and-turn, a lateral.
#[test]
fn a_3d_survey_matches_an_independent_station_by_station_code() {
    let stations = vec![
        (0.0, 0.0, 0.0),
        (800.0, 0.0, 0.0),
        (1400.0, 35.0, 60.0),
        (2200.0, 35.0, 60.0),
        (2700.0, 88.0, 110.0),
        (3300.0, 91.0, 95.0),
        (4200.0, 90.0, 95.0),
    ];
    let mut case = soft_string(simple_case(4200.0, vec![(0.0, 0.0)], 0.0, 2.0));
    case.well.trajectory = Trajectory::Survey {
        stations: stations
            .iter()
            .map(|&(md_m, inclination_deg, azimuth_deg)| SurveyStation {
                md_m,
                inclination_deg,
                azimuth_deg,
            })
            .collect(),
    };
    assert_eq!(slidelab::validate(&case), vec![]);
    let s = StringAtDepth::new(&case, 4200.0);
    let q = q_e(&case);
    for (op, direction) in [
        (TripOperation::PickUp, 1.0),
        (TripOperation::SlackOff, -1.0),
    ] {
        for mu in [0.15, 0.3] {
            let h = s.hook_load_n(op, uniform(mu)).unwrap();
            let reference = johancsik(&stations, q, mu, direction);
            assert!(
                rel(h, reference) < 5e-3,
                "{op:?} μ {mu}: {h} vs the station code's {reference}"
            );
        }
    }
}

/// A paper-well case with 9⅝ in casing to 1500 m (μ 0.2) and open hole below (μ 0.3).
fn cased_case() -> Case {
    let mut case = soft_string(paper_case());
    let open = case.hole[0].clone();
    case.hole = vec![
        HoleSection {
            name: "casing".into(),
            bottom_md_m: 1500.0,
            diameter_m: 0.2245,
            cased: true,
            mu_static: None,
            mu_dynamic: None,
        },
        open,
    ];
    case
}

/// Synthetic trip sheets: pick-up and slack-off every 30 m from 1200 m to TD, made by the model
/// at known factors with Gaussian noise of `sigma_n`.
fn synthetic(case: &Case, truth: FrictionFactors, sigma_n: f64, seed: u64) -> Vec<MeasuredPoint> {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut uniform01 = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut gauss = || {
        // Box–Muller.
        let (u, v) = (uniform01(), uniform01());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    };
    let mut points = Vec::new();
    let mut line = 1;
    let mut d = 1200.0;
    while d <= case.well.td_md_m {
        let s = StringAtDepth::new(case, d);
        for op in [TripOperation::PickUp, TripOperation::SlackOff] {
            let h = s.hook_load_n(op, truth).unwrap();
            line += 1;
            points.push(MeasuredPoint {
                bit_md_m: d,
                hook_load_n: h + sigma_n * gauss(),
                operation: op,
                time: None,
                block_weight_n: None,
                wob_n: None,
                line,
            });
        }
        d += 30.0;
    }
    points
}

#[test]
fn calibration_recovers_known_factors_within_its_intervals() {
    let case = cased_case();
    let truth = FrictionFactors {
        cased: 0.22,
        open: 0.31,
    };
    let sigma_n = 2000.0;
    let seeds = 40;
    let (mut covered_open, mut covered_cased, mut false_alarms) = (0, 0, 0);
    for seed in 0..seeds {
        let points = synthetic(&case, truth, sigma_n, seed);
        let c = calibrate(&case, &points, &CalibrationSettings::default()).unwrap();
        let joint = c.joint.as_ref().expect("a joint fit");
        assert_eq!(
            joint.fitted,
            Fitted::Both,
            "casing and open hole both in the data"
        );
        let (ho, hc) = (
            joint.open_half_width.unwrap(),
            joint.cased_half_width.unwrap(),
        );
        covered_open += ((joint.factors.open - truth.open).abs() <= ho) as usize;
        covered_cased += ((joint.factors.cased - truth.cased).abs() <= hc) as usize;
        // The residuals' RMS is the noise's (n − 2 of n degrees of freedom).
        assert!(
            (0.7..1.3).contains(&(joint.rms_n / sigma_n)),
            "seed {seed}: RMS {} for σ {sigma_n}",
            joint.rms_n
        );
        false_alarms += joint.hides_disagreement as usize;
    }
    // The per-operation fits are told apart at the 95 % level for each of two factors: about
    // one seed in ten flags a disagreement that is not there (3.9 of 40 expected; 9 or fewer
    // holds with probability 0.98).
    assert!(
        false_alarms <= 9,
        "{false_alarms} of 40 identical trips flagged as disagreeing"
    );
    // 95 % intervals over 40 seeds: 38 expected; 34 or more holds with probability 0.99.
    assert!(
        covered_open >= 34,
        "open-hole interval covered {covered_open}/40"
    );
    assert!(
        covered_cased >= 34,
        "cased-hole interval covered {covered_cased}/40"
    );
}

#[test]
fn pick_up_and_slack_off_that_need_different_factors_are_not_hidden_in_a_joint_one() {
    let case = cased_case();
    let mut points = synthetic(&case, uniform(0.18), 1000.0, 3);
    let slack = synthetic(&case, uniform(0.32), 1000.0, 4);
    points.retain(|p| p.operation == TripOperation::PickUp);
    points.extend(
        slack
            .into_iter()
            .filter(|p| p.operation == TripOperation::SlackOff),
    );
    let c = calibrate(&case, &points, &CalibrationSettings::default()).unwrap();
    let pu = &c.per_operation[0];
    let so = &c.per_operation[1];
    assert_eq!(pu.operations, vec![TripOperation::PickUp]);
    assert!((pu.factors.open - 0.18).abs() < 0.02, "{:?}", pu.factors);
    assert!((so.factors.open - 0.32).abs() < 0.02, "{:?}", so.factors);
    assert!(c.joint.as_ref().unwrap().hides_disagreement);
    assert!(
        c.findings
            .iter()
            .any(|f| f.contains("disagree beyond their intervals")),
        "{:?}",
        c.findings
    );
}

#[test]
fn an_outlier_is_flagged_and_kept() {
    let case = cased_case();
    let mut points = synthetic(&case, uniform(0.25), 1000.0, 9);
    let n = points.len();
    points[10].hook_load_n += 60e3;
    let c = calibrate(&case, &points, &CalibrationSettings::default()).unwrap();
    assert_eq!(c.residuals.len(), n, "nothing dropped");
    let flagged: Vec<usize> = c
        .residuals
        .iter()
        .filter(|r| r.outlier)
        .map(|r| r.line)
        .collect();
    assert_eq!(flagged, vec![points[10].line]);
}

#[test]
fn the_block_weight_comes_off_each_reading_before_the_fit() {
    let case = cased_case();
    let truth = uniform(0.25);
    let mut points = synthetic(&case, truth, 500.0, 5);
    for p in &mut points {
        p.hook_load_n += 350e3;
    }
    let c = calibrate(
        &case,
        &points,
        &CalibrationSettings {
            block_weight_n: 350e3,
        },
    )
    .unwrap();
    let j = c.joint.unwrap();
    assert!((j.factors.open - 0.25).abs() < 3.0 * j.open_half_width.unwrap());
    // Without the block the weights are 350 kN out and the fit is far off.
    let wrong = calibrate(&case, &points, &CalibrationSettings::default()).unwrap();
    assert!(wrong.joint.unwrap().rms_n > 50e3);
}

#[test]
fn fitted_factors_go_into_the_case_keeping_each_sections_static_ratio() {
    let case = cased_case();
    let f = FrictionFactors {
        cased: 0.21,
        open: 0.33,
    };
    let c = apply(&case, f, Fitted::Both);
    let ratio = case.friction.mu_static / case.friction.mu_dynamic;
    assert_eq!(c.hole[0].mu_dynamic, Some(0.21));
    assert_eq!(c.hole[1].mu_dynamic, Some(0.33));
    assert!(rel(c.hole[1].mu_static.unwrap(), 0.33 * ratio) < 1e-12);
    assert_eq!(slidelab::validate(&c), vec![]);
    // The statics at the case's own factors now give back the fit's hook loads.
    let s = StringAtDepth::new(&c, 3000.0);
    let own = slidelab::study::calibrate::case_factors(&c);
    assert_eq!(own, f);
    assert!(s.hook_load_n(TripOperation::PickUp, own).unwrap() > 0.0);
}
