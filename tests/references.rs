//! The model's pieces against closed forms and worked examples from the literature, each
//! named where it is used: minimum curvature, the stick-slip element, viscous and return-flow
//! drag, the driven rod's peak stress and the Goodman check, the lock-up and sliding-to-bottom
//! criteria, and the oscillators' waveforms. Every expected value is computed here from its
//! source's formula (or copied from its worked example), never from the solver's own code.

// Closed forms with tolerances: the platform's sin, cos and friends are fine here (clippy.toml).
#![allow(clippy::disallowed_methods)]

mod common;
use common::*;
use slidelab::case::*;
use slidelab::dynamics::Simulation;
use slidelab::string::{StringModel, GRAVITY_M_S2};
use slidelab::study::run_case;
use slidelab::validate;
use slidelab::well::WellPath;
use std::f64::consts::PI;

fn station(md_m: f64, inclination_deg: f64, azimuth_deg: f64) -> SurveyStation {
    SurveyStation {
        md_m,
        inclination_deg,
        azimuth_deg,
    }
}

// ------------------------------------------------------------------ minimum curvature

/// The worked example of the minimum curvature method on drillingformulas.com ("Minimum
/// Curvature Method"), after N. J. Lapeyrouse, *Formulas and Calculations for Drilling,
/// Production and Workover* (2nd ed., Gulf Professional, 2002): survey 1 at 3500 ft, inclination 15°,
/// azimuth 20°; survey 2 at 3600 ft, 25°, 45°. It gives the dogleg β = 0.22605 rad
/// (12.95°) and the course North 27.22 ft, East 19.45 ft, TVD 94.01 ft. (It prints the ratio
/// factor as 1.00408, but its three displacements follow from 2/β·tan(β/2) = 1.00428 with its
/// β: with 1.00408 North would be 27.21 ft.) The method is linear in length, so feet or
/// metres make no difference. The pair changes inclination and azimuth at once, so a swapped
/// north/east, a wrong dogleg or a missing ratio factor each fail it.
#[test]
fn minimum_curvature_matches_the_textbook_worked_example() {
    let well = Well {
        td_md_m: 3700.0,
        trajectory: Trajectory::Survey {
            stations: vec![
                station(0.0, 0.0, 20.0),
                station(3500.0, 15.0, 20.0),
                station(3600.0, 25.0, 45.0),
            ],
        },
    };
    let path = WellPath::from_well(&well);
    let (a, b) = (path.at(3500.0), path.at(3600.0 - 1e-9));
    let d = |k: usize| b.position_m[k] - a.position_m[k];
    eprintln!(
        "minimum curvature: N {:.4} E {:.4} TVD {:.4}, dogleg {:.6} rad",
        d(0),
        d(1),
        d(2),
        a.curvature_rad_per_m * 100.0
    );
    // The example's figures are rounded to 0.01 ft and 0.00001 rad.
    assert!((d(0) - 27.22).abs() <= 0.006, "north {}", d(0));
    assert!((d(1) - 19.45).abs() <= 0.006, "east {}", d(1));
    assert!((d(2) - 94.01).abs() <= 0.006, "TVD {}", d(2));
    assert!(
        (a.curvature_rad_per_m * 100.0 - 0.22605).abs() <= 6e-6,
        "dogleg {}",
        a.curvature_rad_per_m * 100.0
    );
    // The arc arrives with survey 2's inclination and azimuth.
    assert!((b.inclination_rad.to_degrees() - 25.0).abs() < 1e-6);
    assert!((b.azimuth_rad.to_degrees() - 45.0).abs() < 1e-6);
}

/// The vertical section the page draws the well in: the departure along the last station's
/// azimuth and the TVD, against circular arcs and straight lines by hand. A build and hold at
/// azimuth 30° (KOP 500 m, 3°/30 m to 90°, radius R = 1/κ): straight down to the KOP; in the
/// build departure R(1 − cos θ), TVD KOP + R·sin θ; in the lateral R + (MD − end of build) at
/// TVD KOP + R. An S-well at azimuth 45° that builds to 30° over 300 m (R = 300 m over π/6),
/// holds 30° for 100 m and drops back to vertical over 300 m: the last tangent is vertical, so
/// the departure is the horizontal distance, 2R(1 − cos 30°) + 100·sin 30°, with TVD
/// KOP + 2R·sin 30° + 100·cos 30°; below, straight down. The straight parts between two stations
/// of one direction (the vertical above the KOP, the hold) take the interpolation for a zero
/// dogleg, the arcs the spherical one.
#[test]
fn the_vertical_section_follows_circular_arcs_by_hand() {
    let build_and_hold = Well {
        td_md_m: 3000.0,
        trajectory: Trajectory::BuildAndHold {
            kop_md_m: 500.0,
            build_rate_deg_per_m: 0.1,
            final_inclination_deg: 90.0,
            azimuth_deg: 30.0,
        },
    };
    let path = WellPath::from_well(&build_and_hold);
    let r = 1.0 / 0.1f64.to_radians();
    for md in [120.0, 250.0, 500.0, 650.0, 950.0, 1400.0, 2200.0, 3000.0] {
        let theta = ((md - 500.0) * 0.1f64.to_radians()).min(PI / 2.0);
        let (dep, tvd) = if md <= 500.0 {
            (0.0, md)
        } else if md <= 1400.0 {
            (r * (1.0 - theta.cos()), 500.0 + r * theta.sin())
        } else {
            (r + (md - 1400.0), 500.0 + r)
        };
        let (d, z) = path.vertical_section(md);
        assert!(
            (d - dep).abs() < 1e-6 && (z - tvd).abs() < 1e-6,
            "{md} m: ({d}, {z}) against ({dep}, {tvd})"
        );
        // The same point's position: north and east split the departure by the azimuth.
        let p = path.at(md).position_m;
        assert!(
            (p[0] - dep * 30f64.to_radians().cos()).abs() < 1e-6,
            "north at {md} m: {}",
            p[0]
        );
        assert!(
            (p[1] - dep * 30f64.to_radians().sin()).abs() < 1e-6,
            "east at {md} m: {}",
            p[1]
        );
    }
    let s_well = Well {
        td_md_m: 1500.0,
        trajectory: Trajectory::Survey {
            stations: vec![
                station(0.0, 0.0, 45.0),
                station(500.0, 0.0, 45.0),
                station(800.0, 30.0, 45.0),
                station(900.0, 30.0, 45.0),
                station(1200.0, 0.0, 45.0),
            ],
        },
    };
    let path = WellPath::from_well(&s_well);
    let r = 300.0 / (PI / 6.0);
    let (sin30, cos30) = ((PI / 6.0).sin(), (PI / 6.0).cos());
    // Along the hold: the end of the build plus the straight line at 30°.
    for md in [800.0, 840.0, 875.0, 900.0] {
        let (d, z) = path.vertical_section(md);
        let (dep, tvd) = (
            r * (1.0 - cos30) + (md - 800.0) * sin30,
            500.0 + r * sin30 + (md - 800.0) * cos30,
        );
        assert!(
            (d - dep).abs() < 1e-6 && (z - tvd).abs() < 1e-6,
            "hold, {md} m: ({d}, {z}) against ({dep}, {tvd})"
        );
    }
    let horizontal = 2.0 * r * (1.0 - cos30) + 100.0 * sin30;
    for md in [1200.0, 1300.0, 1500.0] {
        let (d, z) = path.vertical_section(md);
        let tvd = 500.0 + 2.0 * r * sin30 + 100.0 * cos30 + (md - 1200.0);
        assert!(
            (d - horizontal).abs() < 1e-6 && (z - tvd).abs() < 1e-6,
            "{md} m: ({d}, {z}) against ({horizontal}, {tvd})"
        );
    }
    // Horizontal holds due north and due east between two stations: the tangent's north (or
    // east) component is exactly 1 all along, and the path runs that way by the MD.
    for (azimuth_deg, k) in [(0.0, 0), (90.0, 1)] {
        let hold = Well {
            td_md_m: 2000.0,
            trajectory: Trajectory::Survey {
                stations: vec![
                    station(0.0, 90.0, azimuth_deg),
                    station(1000.0, 90.0, azimuth_deg),
                ],
            },
        };
        let path_hold = WellPath::from_well(&hold);
        for md in [250.0, 400.0, 1000.0, 1500.0] {
            let p = path_hold.at(md).position_m;
            assert!(
                (p[k] - md).abs() < 1e-9 && p[1 - k].abs() < 1e-9 && p[2].abs() < 1e-9,
                "azimuth {azimuth_deg}°, {md} m: {p:?}"
            );
        }
    }
    // A survey that starts below the surface is tied in by a vertical line from MD 0: at its
    // first station the path is straight below the rig, and its build of 30° over 300 m ends
    // R(1 − cos 30°) north, R·sin 30° deeper.
    let deep = Well {
        td_md_m: 1600.0,
        trajectory: Trajectory::Survey {
            stations: vec![station(1000.0, 0.0, 0.0), station(1300.0, 30.0, 0.0)],
        },
    };
    let path_deep = WellPath::from_well(&deep);
    let p = path_deep.at(1000.0).position_m;
    assert!(
        p[0].abs() < 1e-9 && p[1].abs() < 1e-9 && (p[2] - 1000.0).abs() < 1e-9,
        "{p:?}"
    );
    let p = path_deep.at(1300.0).position_m;
    assert!(
        (p[0] - r * (1.0 - cos30)).abs() < 1e-6 && (p[2] - (1000.0 + r * sin30)).abs() < 1e-6,
        "{p:?}"
    );
    // Half-way down the build the S-well is at 15°, R(1 − cos 15°) out.
    let (d, z) = path.vertical_section(650.0);
    let theta = PI / 12.0;
    assert!(
        (d - r * (1.0 - theta.cos())).abs() < 1e-6 && (z - (500.0 + r * theta.sin())).abs() < 1e-6,
        "({d}, {z})"
    );
}

/// On the same arc the build and walk parts of the curvature (which the contact force's
/// Johancsik root takes) are the derivatives of the inclination and azimuth: checked against
/// centred finite differences of θ(s) and φ(s), and against the total curvature through
/// κ² = (dθ/ds)² + (sin θ·dφ/ds)² (any curve on the unit sphere of tangents). The contact
/// force there is then N = ℓ·√((T sin θ φ')² + (q_e sin θ − T θ')²) by hand.
#[test]
fn the_build_and_walk_of_a_3d_arc_are_the_derivatives_of_its_angles() {
    let stations = vec![
        station(0.0, 0.0, 20.0),
        station(3500.0, 15.0, 20.0),
        station(3600.0, 25.0, 45.0),
    ];
    let well = Well {
        td_md_m: 3700.0,
        trajectory: Trajectory::Survey {
            stations: stations.clone(),
        },
    };
    let path = WellPath::from_well(&well);
    let kappa = 0.226_048_948_704_345_1 / 100.0; // β of the example over its 100 ft
    let h = 1e-3;
    for md in [3510.0, 3550.0, 3590.0] {
        let p = path.at(md);
        let (lo, hi) = (path.at(md - h), path.at(md + h));
        let build = (hi.inclination_rad - lo.inclination_rad) / (2.0 * h);
        let walk = p.inclination_rad.sin() * (hi.azimuth_rad - lo.azimuth_rad) / (2.0 * h);
        assert!(
            rel(p.build_rate_rad_per_m, build) < 1e-5,
            "{md}: build {} vs {build}",
            p.build_rate_rad_per_m
        );
        assert!(
            rel(p.walk_rate_rad_per_m, walk.abs()) < 1e-5,
            "{md}: walk {} vs {walk}",
            p.walk_rate_rad_per_m
        );
        assert!(rel(build.hypot(walk), kappa) < 1e-6);
        assert!(rel(p.curvature_rad_per_m, kappa) < 1e-12);
    }
    // The contact force at a node of that arc, by hand, in tension and in compression.
    let mut case = simple_case(3700.0, vec![(0.0, 0.0)], 0.2, 2.0);
    case.well = well;
    let model = StringModel::new(&case);
    let i = model.node_at(3550.0);
    let s = &case.string[0];
    // The buoyancy factor's weight, m·g·(1 − ρ_mud/ρ_steel).
    let q_e =
        s.linear_mass_kg_per_m * GRAVITY_M_S2 * (1.0 - case.fluid.density_kg_m3 / s.density_kg_m3);
    let md = model.md_m[i];
    let (lo, hi) = (path.at(md - h), path.at(md + h));
    let theta = path.at(md).inclination_rad;
    let build = (hi.inclination_rad - lo.inclination_rad) / (2.0 * h);
    let walk = theta.sin() * (hi.azimuth_rad - lo.azimuth_rad) / (2.0 * h);
    let ell = model.ds_m;
    for t in [300e3, -150e3] {
        let by_hand = ell * (t * walk).hypot(q_e * theta.sin() - t * build);
        assert!(
            rel(model.normal_force_n(i, t), by_hand) < 1e-5,
            "T = {t}: {} vs {by_hand}",
            model.normal_force_n(i, t)
        );
    }
}

// ------------------------------------------------------------------ the stick-slip element

/// A single mass on a spring, pulled: the string's top segment is the spring (36 m of a thin
/// tube: E = 1e9 Pa, 0.297 kg/m, so k = 1051 N/m), the two nodes below it the mass (36 m of
/// the paper's pipe with E = 1e12 Pa, 5 orders stiffer than the spring) in horizontal hole.
/// Only the upper of the two has friction (the hole under the lower half is frictionless), so
/// the mass has one friction element. The hook pushes at `speed`; `v_c` is the transition's
/// critical speed.
fn spring_and_mass(speed_m_s: f64, slip_m: f64, v_c: f64) -> Case {
    let mut c = simple_case(72.0, vec![(0.0, 90.0)], 0.25, 36.0);
    c.friction.mu_dynamic = 0.2;
    c.friction.slip_displacement_m = slip_m;
    c.friction.transition = FrictionTransition::Parabolic {
        critical_velocity_m_s: v_c,
    };
    let mut smooth = c.hole[0].clone();
    c.hole[0].bottom_md_m = 54.0;
    smooth.name = "frictionless".into();
    smooth.mu_static = Some(0.0);
    smooth.mu_dynamic = Some(0.0);
    c.hole.push(smooth);
    let mut body = c.string[0].clone();
    body.name = "mass".into();
    body.youngs_modulus_pa = 1e12;
    body.length_m = 36.0;
    let mut spring = c.string[0].clone();
    spring.name = "spring".into();
    spring.youngs_modulus_pa = 1e9;
    spring.linear_mass_kg_per_m = 0.297;
    // A thin wall: the spring displaces next to no mud.
    spring.inner_diameter_m = spring.outer_diameter_m - 1e-4;
    c.string = vec![body, spring];
    c.operation.hook = HookMotion::ConstantSpeed {
        speed_m_per_s: speed_m_s,
    };
    c.numerics.probe_md_m = vec![36.0, 72.0];
    // Every step recorded.
    c.numerics.record_interval_s = Simulation::new(&c).dt_s();
    c
}

/// The lumped system of `spring_and_mass` by hand: spring k, body k₁, mass m (both nodes
/// below the spring), the contact force N on the mass's element (half of each segment's
/// buoyed weight) and the hook node's; checked against the model's grid.
fn lumped(c: &Case) -> (f64, f64, f64, f64, f64) {
    // The buoyancy factor's weight, m·g·(1 − ρ_mud/ρ_steel) (one mud inside and out).
    let q_e = |s: &StringSection| {
        s.linear_mass_kg_per_m * GRAVITY_M_S2 * (1.0 - c.fluid.density_kg_m3 / s.density_kg_m3)
    };
    let (body, s) = (&c.string[0], &c.string[1]);
    let area = |s: &StringSection| s.linear_mass_kg_per_m / s.density_kg_m3;
    let (k, k1) = (
        s.youngs_modulus_pa * area(s) / 36.0,
        body.youngs_modulus_pa * area(body) / 36.0,
    );
    let m = 18.0 * s.linear_mass_kg_per_m + 36.0 * body.linear_mass_kg_per_m;
    let (n, n_hook) = (18.0 * (q_e(s) + q_e(body)), 18.0 * q_e(s));
    let model = StringModel::new(c);
    assert_eq!(model.n_nodes(), 3);
    assert!(rel(model.segment_stiffness_n_per_m[0], k) < 1e-12);
    assert!(rel(model.segment_stiffness_n_per_m[1], k1) < 1e-12);
    assert!(rel(model.mass_kg[1] + model.mass_kg[2], m) < 1e-12);
    assert!(rel(model.lateral_weight_n[1], n) < 1e-12);
    assert!(rel(model.lateral_weight_n[0], n_hook) < 1e-12);
    assert_eq!((model.mu_static[2], model.mu_dynamic[2]), (0.0, 0.0));
    (k, k1, m, n, n_hook)
}

/// The classic stick-slip cycle of a mass m dragged through a spring k at speed V against
/// Coulomb friction with static μ_s and kinetic μ_d (the spring-block model; e.g.
/// E. Rabinowicz, *Friction and Wear of Materials*, 2nd ed., Wiley 1995, on stick-slip):
/// sticking, the spring loads at k·V until it reaches μ_s·N (breakaway); slipping, the
/// spring's excess over μ_d·N, y, obeys ÿ = −ω²y with y(0) = y₀ = (μ_s − μ_d)N/k and
/// ẏ(0) = V, so y = y₀ cos ωt + (V/ω) sin ωt = A cos(ωt − φ), A = √(y₀² + (V/ω)²): the spring
/// force swings between μ_d·N ± k·A, the mass peaks at V + ω·A, and the slip ends when the
/// mass stops, at ωt = 2π − 2·atan(y₀ω/V); the stick then loads the spring back to μ_s·N.
///
/// The model's element is not quite that slider: its μ(v) falls to μ_d over v_c, here 3 mm/s
/// (1 % of the slip's peak speed), which delays the drop; and stuck, its spring (x_s = 0.1 µm,
/// 1e7 times stiffer than k) rings at about 0.2 mm/s, which lowers μ(v) at breakaway a little.
/// With v_c = 1 mm/s and 3 mm/s the cycle lands either side of the closed form, within 1.2 %.
/// Tolerances: 0.5 % on the breakaway and the peak force, 1 % on the lowest force, the period
/// and the peak speed, 2 % on the force drop. A wrong μ_s·N, a wrong friction direction or a
/// missing stick each move these by far more.
#[test]
fn a_mass_pulled_through_a_spring_follows_the_analytic_stick_slip_cycle() {
    let v = 0.1;
    let mut case = spring_and_mass(v, 1e-7, 3e-3);
    case.numerics.duration_s = 60.0;
    case.numerics.analysis_start_s = Some(12.0);
    assert!(validate(&case).is_empty(), "{:?}", validate(&case));
    let (k, _, m, n, n_hook) = lumped(&case);
    let (mu_s, mu_d) = (0.25, 0.2);
    let omega = (k / m).sqrt();
    let y0 = (mu_s - mu_d) * n / k;
    let amp = y0.hypot(v / omega);
    let t_slip = (2.0 * PI - 2.0 * (y0 * omega / v).atan()) / omega;
    let y_end = y0 * (omega * t_slip).cos() + v / omega * (omega * t_slip).sin();
    let t_stick = (mu_s * n - (mu_d * n + k * y_end)) / (k * v);
    let (breakaway, peak, trough, period, top_speed) = (
        mu_s * n,
        mu_d * n + k * amp,
        mu_d * n - k * amp,
        t_slip + t_stick,
        v + omega * amp,
    );

    let out = run_case(&case).unwrap();
    // The spring's compression from the hook load: the hook node slides at V with μ_d·N on it.
    let late: Vec<usize> = (0..out.time_s.len())
        .filter(|&j| out.time_s[j] >= 12.0)
        .collect();
    let spring: Vec<f64> = late
        .iter()
        .map(|&j| -out.hook_load_n[j] - mu_d * n_hook)
        .collect();
    let max = spring.iter().cloned().fold(f64::MIN, f64::max);
    let min = spring.iter().cloned().fold(f64::MAX, f64::min);
    let speed = &out.probes[1].velocity_m_s;
    let fastest = late.iter().map(|&j| speed[j]).fold(f64::MIN, f64::max);
    // Breakaways: the mass's speed rising through half of V (it creeps at 3e-5·V stuck).
    // Counted once per slip: the speed must have fallen below V/10 (stuck) in between. The
    // breakaway force is the spring's on the last step the mass was still (under 1e-3·V).
    let mut starts = Vec::new();
    let mut breakaways = Vec::new();
    let (mut stuck, mut still) = (false, 0.0);
    for (&j, &f) in late.iter().zip(&spring) {
        if speed[j] < 1e-3 * v {
            still = f;
        }
        if speed[j] < 0.1 * v {
            stuck = true;
        } else if stuck && speed[j] >= 0.5 * v {
            starts.push(out.time_s[j]);
            breakaways.push(still);
            stuck = false;
        }
    }
    let released = breakaways.iter().sum::<f64>() / breakaways.len() as f64;
    assert!(starts.len() >= 5, "only {} slips", starts.len());
    let measured_period = (starts.last().unwrap() - starts[0]) / (starts.len() - 1) as f64;
    eprintln!(
        "stick-slip: breakaway {released:.1} N (μs·N {breakaway:.1}), spring force {min:.1} to {max:.1} N ({trough:.1} to {peak:.1}), period {measured_period:.4} s ({period:.4}), peak speed {fastest:.5} m/s ({top_speed:.5})"
    );
    assert!(
        rel(released, breakaway) < 0.005,
        "breakaway {released} N, μs·N = {breakaway} N"
    );
    assert!(rel(max, peak) < 0.005, "peak {max} N, closed form {peak} N");
    assert!(
        rel(min, trough) < 0.01,
        "lowest {min} N, closed form {trough} N"
    );
    assert!(
        rel(max - min, peak - trough) < 0.02,
        "force drop {} N, closed form {} N",
        max - min,
        peak - trough
    );
    assert!(
        rel(measured_period, period) < 0.01,
        "period {measured_period} s, closed form {period} s"
    );
    assert!(
        rel(fastest, top_speed) < 0.01,
        "peak speed {fastest}, closed form {top_speed}"
    );
}

/// Below breakaway the Iwan element is a spring of stiffness k_s = μ_s·N/x_s (Eq. 7, with
/// F_s = μ_s·N as docs/paper-case.md states it): a slow push of ΔF up on the bit of the
/// spring-and-mass string, held still, moves node 1 by ΔF/(k₀ + k_s) (its element and the
/// spring hold it side by side) and the bit by ΔF/k₁ more (the body between them), by hand.
/// ΔF = μ_s·N takes the element from +μ_s·N to about zero, never past −μ_s·N, so nothing
/// slips. Coulomb friction here (μ_d = μ_s): with μ_d < μ_s the state at the verge of sliding
/// is unstable and the least motion lets go. A factor 2 in k_s moves the answer by 50 %; the
/// quasi-static ramp (1 s against periods of tens of milliseconds) leaves 1e-4.
#[test]
fn below_breakaway_the_friction_element_is_a_spring_of_mu_n_over_x_s() {
    let x_s = 1e-4;
    let mut case = spring_and_mass(0.0, x_s, 0.05);
    case.friction.mu_dynamic = 0.25;
    let (k0, k1, _, n, _) = lumped(&case);
    let push = 0.25 * n;
    case.operation.wob = WobSchedule::Table {
        time_s: vec![0.0, 1.0],
        force_n: vec![0.0, push],
    };
    case.numerics.duration_s = 3.0;
    assert!(validate(&case).is_empty(), "{:?}", validate(&case));
    let ks = 0.25 * n / x_s;
    let d1 = -push / (k0 + ks);
    let d2 = d1 - push / k1;
    let out = run_case(&case).unwrap();
    let held = |p: &slidelab::dynamics::ProbeSeries| {
        let (sum, count) = out
            .time_s
            .iter()
            .zip(&p.displacement_m)
            .filter(|(t, _)| **t >= 2.0)
            .fold((0.0, 0), |(s, c), (_, u)| (s + u, c + 1));
        sum / count as f64 - p.displacement_m[0]
    };
    let (m1, m2) = (held(&out.probes[0]), held(&out.probes[1]));
    eprintln!("pre-slip: node 1 {m1:.5e} m ({d1:.5e}), bit {m2:.5e} m ({d2:.5e})");
    assert!(rel(m1, d1) < 1e-3, "node 1 moved {m1} m, by hand {d1} m");
    assert!(rel(m2, d2) < 1e-3, "bit moved {m2} m, by hand {d2} m");
}

// ------------------------------------------------------------------ viscous and return-flow drag

/// Eq. 6 of the paper by hand: drag per metre π·D_o·C·(u̇ + v_a), C = 2ζλ/(D_o·ln(D_w/D_o)),
/// v_a = Q/A_annulus. For the paper's pipe and mud (D_o 0.1397 m, D_w 0.2159 m, ζ 0.2 Pa·s,
/// λ 3): C = 19.73 Pa·s/m², per metre π·D_o·C = 8.660 N·s/m². A vertical, frictionless 2000 m string:
/// (a) held still with 30 L/s returning up the annulus (v_a = 1.410 m/s), its static hook
/// load is the buoyed weight less 24.42 kN; (b) lowered at 0.2 m/s without flow, its mean
/// hook load once the start's waves have died out is the weight less 3.46 kN.
#[test]
fn viscous_and_return_flow_drag_match_the_hand_calculation() {
    let mut case = simple_case(2000.0, vec![(0.0, 0.0)], 0.0, 4.0);
    case.fluid.viscosity_pa_s = 0.2;
    let (d_o, d_w) = (0.1397, 0.2159);
    assert_eq!(case.string[0].outer_diameter_m, d_o);
    assert_eq!(case.hole[0].diameter_m, d_w);
    assert_eq!(case.fluid.eccentricity_coefficient, 3.0);
    let c = 2.0 * 0.2 * 3.0 / (d_o * (d_w / d_o).ln());
    let per_m = PI * d_o * c;
    assert!((per_m - 8.660).abs() < 5e-4, "{per_m}");
    let s = &case.string[0];
    let q_e = (s.linear_mass_kg_per_m
        + case.fluid.density_kg_m3 * PI / 4.0 * (s.inner_diameter_m.powi(2) - d_o * d_o))
        * GRAVITY_M_S2;
    let weight = q_e * 2000.0;

    // (a) Return flow on a string at rest.
    case.fluid.flow_rate_m3_per_s = 0.03;
    let v_a = 0.03 / (PI / 4.0 * (d_w * d_w - d_o * d_o));
    let drag = per_m * v_a * 2000.0;
    assert!((drag - 24.42e3).abs() < 10.0, "{drag}");
    let model = StringModel::new(&case);
    let st = slidelab::statics::solve(
        &model,
        0.0,
        &model.mu_static,
        slidelab::statics::Motion::None,
    );
    assert!(
        rel(weight - st.hook_load_n, drag) < 1e-9,
        "drag {} N, by hand {drag} N",
        weight - st.hook_load_n
    );

    // (b) Lowered at 0.2 m/s in still mud.
    case.fluid.flow_rate_m3_per_s = 0.0;
    case.operation.hook = HookMotion::ConstantSpeed { speed_m_per_s: 0.2 };
    case.numerics.duration_s = 30.0;
    case.numerics.analysis_start_s = Some(20.0);
    let drag = per_m * 0.2 * 2000.0;
    let out = run_case(&case).unwrap();
    let measured = weight - out.digest.mean_hook_load_n;
    eprintln!("viscous drag lowering at 0.2 m/s: {measured:.1} N, by hand {drag:.1} N");
    // The start's waves decay as exp(−c·t/m) (c/m = 0.31/s): after 20 s, 0.2 % of the drag.
    assert!(
        rel(measured, drag) < 0.01,
        "drag {measured} N, by hand {drag} N"
    );
}

// ------------------------------------------------------------------ peak stress and Goodman

/// A uniform rod fixed at x = 0 and driven at its free end x = L by F·sin ωt carries, in the
/// steady state, the axial force F·cos(kx)/cos(kL), k = ω/c (e.g. S. S. Rao, *Mechanical
/// Vibrations*, forced longitudinal vibration of a bar); with viscous damping γ per unit mass,
/// k² = (ω² − iωγ)/c² and the force is the imaginary part of F·e^{iωt}·cos(kx)/cos(kL). At the
/// fixed end its amplitude F/|cos(kL)| is the largest along the rod. Here 300 m of the
/// paper's pipe hangs from a fixed hook in vertical, frictionless hole in the paper's mud,
/// with a 20 kN sine tool at 299 m, at 2 Hz against the rod's first mode at 4.27 Hz: kL =
/// 0.734, an amplification of 1.35. The mean cycle (docs/model.md) averages the recorded
/// samples in 16 phase bins of the tool's period and takes half its peak-to-peak: that is
/// done here to the closed form at the run's own sample times. The start's free vibration is
/// damped by e^-7.7 by the window; the grid's dispersion, (kΔs)²/24, is 3e-7. Tolerance 0.5 %.
/// The peak stress is that force over the steel area.
#[test]
fn the_peak_cycle_stress_of_a_driven_rod_matches_the_closed_form() {
    let mut case = simple_case(300.0, vec![(0.0, 0.0)], 0.0, 1.0);
    case.fluid.viscosity_pa_s = 0.2;
    let (amp, f) = (20e3, 2.0);
    case.oscillators = vec![Oscillator {
        name: "tool".into(),
        md_m: 299.0,
        amplitude_n: amp,
        frequency_hz: f,
        spec: None,
        start_time_s: 0.0,
        waveform: Waveform::Sine,
    }];
    case.numerics.duration_s = 100.0;
    case.numerics.analysis_start_s = Some(50.0);
    case.numerics.record_interval_s = 0.005;
    assert!(validate(&case).is_empty(), "{:?}", validate(&case));
    let s = &case.string[0];
    let c = (s.youngs_modulus_pa / s.density_kg_m3).sqrt();
    let model = StringModel::new(&case);
    let gamma = model.viscous_n_s_per_m[1] / model.mass_kg[1];
    let omega = 2.0 * PI * f;
    // k = √(ω² − iωγ)/c as (re, im), and cos of a complex number.
    let (k_re, k_im) = {
        let (a, b) = (omega * omega, -omega * gamma);
        let r = a.hypot(b).sqrt();
        let half = 0.5 * b.atan2(a);
        (r * half.cos() / c, r * half.sin() / c)
    };
    let cos_c = |x: f64| {
        (
            (k_re * x).cos() * (k_im * x).cosh(),
            -(k_re * x).sin() * (k_im * x).sinh(),
        )
    };
    let div = |(a, b): (f64, f64), (c, d): (f64, f64)| {
        let q = c * c + d * d;
        ((a * c + b * d) / q, (b * c - a * d) / q)
    };
    let out = run_case(&case).unwrap();
    let window: Vec<f64> = out.time_s.iter().cloned().filter(|&t| t >= 50.0).collect();
    // The closed form's force at x (from the hook) folded as the mean cycle folds the run's.
    let mean_cycle = |x: f64| {
        let (re, im) = div(cos_c(x), cos_c(299.0));
        let (mut sum, mut count) = ([0.0; 16], [0usize; 16]);
        for &t in &window {
            let phase = (t * f).fract();
            let bin = ((phase * 16.0) as usize).min(15);
            // Im((re + i·im)·F·e^{iωt})
            sum[bin] += amp * (re * (omega * t).sin() + im * (omega * t).cos());
            count[bin] += 1;
        }
        let means: Vec<f64> = (0..16).map(|b| sum[b] / count[b] as f64).collect();
        let hi = means.iter().cloned().fold(f64::MIN, f64::max);
        let lo = means.iter().cloned().fold(f64::MAX, f64::min);
        0.5 * (hi - lo)
    };
    let d = &out.digest;
    let (re, im) = div((1.0, 0.0), cos_c(299.0));
    let expected = mean_cycle(0.5);
    eprintln!(
        "driven rod: peak cycle force {:.1} N at {} m, closed form {expected:.1} N (amplitude {:.1} N before the bins)",
        d.peak_cycle_force_n,
        d.peak_cycle_md_m,
        amp * re.hypot(im)
    );
    assert!(rel(amp * re.hypot(im), amp / (k_re * 299.0).cos()) < 1e-3);
    assert!(
        rel(d.peak_cycle_force_n, expected) < 0.005,
        "{} vs {expected}",
        d.peak_cycle_force_n
    );
    assert!(
        d.peak_cycle_md_m < 2.0,
        "the peak is at the fixed end, not {} m",
        d.peak_cycle_md_m
    );
    let area = s.linear_mass_kg_per_m / s.density_kg_m3;
    assert!(rel(d.peak_cycle_stress_pa, d.peak_cycle_force_n / area) < 1e-12);
    // Along the rod the amplitude follows |cos(kx)/cos(kL)|: at mid-length.
    let mid = out.md_m.iter().position(|&x| x == 150.0).unwrap();
    let shape = mean_cycle(150.0);
    assert!(
        rel(out.axial_force_cycle_amplitude_n[mid], shape) < 0.005,
        "mid-length amplitude {} vs {shape}",
        out.axial_force_cycle_amplitude_n[mid]
    );
}

/// The Goodman relation by hand (J. E. Shigley & C. R. Mischke, *Mechanical Engineering
/// Design*, the modified Goodman line σ_a/S_e + σ_m/S_u = 1/n): two nodes of 5-1/2" pipe,
/// steel area 3.571e-3 m², stress concentration 1.5, S_e = 200 MPa, S_u = 931 MPa. Node A:
/// mean tension 150 kN, alternating 30 kN: σ_m = 63.01 MPa, σ_a = 12.60 MPa, utilisation
/// 0.06301 + 0.06768 = 0.1307. Node B: mean compression 100 kN, alternating 60 kN: the
/// compressive mean does not count, σ_a = 25.20 MPa, 0.1260. A governs, at its MD.
#[test]
fn the_goodman_utilisation_matches_the_hand_calculation() {
    use slidelab::study::design::{fatigue_utilisation, Design, Envelope};
    let area = 28.03 / 7850.0;
    let d = Design {
        schema_version: 1,
        case: None,
        preset: Some("paper".into()),
        pressure_budget_pa: 10e6,
        pressure_drop_per_tool_pa: Some(3e6),
        endurance_limit_pa: 200e6,
        ultimate_strength_pa: 931e6,
        stress_concentration_factor: 1.5,
        counts: vec![1],
        spacings_m: vec![500.0],
        lowest_tool_above_bit_m: 300.0,
    };
    let env = Envelope {
        md_m: &[100.0, 2000.0],
        axial_force_mean_n: &[150e3, -100e3],
        axial_force_cycle_amplitude_n: &[30e3, 60e3],
        steel_area_m2: &[area, area],
    };
    let (u, md) = fatigue_utilisation(env, &d);
    let a = 30e3 * 1.5 / area / 200e6 + 150e3 * 1.5 / area / 931e6;
    assert!((a - 0.1307).abs() < 5e-5, "{a}");
    assert!(rel(u, a) < 1e-12, "{u} vs {a}");
    assert_eq!(md, 100.0);
    // With B's alternating force doubled, B governs on its amplitude alone.
    let env = Envelope {
        axial_force_cycle_amplitude_n: &[30e3, 120e3],
        ..env
    };
    let (u, md) = fatigue_utilisation(env, &d);
    assert!(rel(u, 120e3 * 1.5 / area / 200e6) < 1e-12, "{u}");
    assert_eq!(md, 2000.0);
}

// ------------------------------------------------------------------ lock-up and sliding to bottom

fn criterion_index(c: slidelab::study::limit::Criterion) -> usize {
    slidelab::study::limit::ALL_CRITERIA
        .iter()
        .position(|&x| x == c)
        .unwrap()
}

/// The lock-up criterion against Chen, Lin & Cheatham (*Helical buckling of pipes in
/// horizontal wells*, SPE Drilling Engineering 1990): in straight horizontal hole a pipe
/// buckles helically at F_hel = 2√2·√(EI·w/r). A string lying horizontal from the hook,
/// sliding steadily with Coulomb friction μ and a WOB, carries T(s) = −WOB − μ·w·(L − s) by
/// hand (no inertia at steady speed, no viscous drag): the most compressed node is at the top,
/// and the margin is F_hel − (WOB + μ·w·L) there. Two lengths either side of the onset: the
/// margin's sign flips where the hand calculation says.
#[test]
fn the_lockup_margin_is_the_helical_load_less_the_compression() {
    use slidelab::study::limit::{margins, Criterion, LimitSettings};
    let mu = 0.2;
    let margin_at = |length: f64| {
        let mut c = simple_case(length, vec![(0.0, 90.0)], mu, 10.0);
        c.operation.hook = HookMotion::ConstantSpeed {
            speed_m_per_s: 15.0 / 3600.0,
        };
        c.operation.wob = WobSchedule::Constant { force_n: 20e3 };
        c.numerics.duration_s = 10.0;
        assert!(validate(&c).is_empty(), "{:?}", validate(&c));
        let s = &c.string[0];
        let q_e = (s.linear_mass_kg_per_m
            + c.fluid.density_kg_m3 * PI / 4.0
                * (s.inner_diameter_m.powi(2) - s.outer_diameter_m.powi(2)))
            * GRAVITY_M_S2;
        let ei = s.youngs_modulus_pa * PI / 64.0
            * (s.outer_diameter_m.powi(4) - s.inner_diameter_m.powi(4));
        let r = 0.5 * (c.hole[0].diameter_m - s.outer_diameter_m);
        let helical = 2.0 * 2f64.sqrt() * (ei * q_e / r).sqrt();
        // The top node's force is the mean of the hook's reaction and the segment below it.
        let compression = 20e3 + mu * q_e * (length - 0.5 * 10.0);
        let out = run_case(&c).unwrap();
        let m = margins(&out.digest, &LimitSettings::default())[criterion_index(Criterion::Lockup)]
            .unwrap();
        (m, helical - compression, helical)
    };
    for length in [5000.0, 6500.0] {
        let (m, by_hand, helical) = margin_at(length);
        eprintln!("lock-up margin at {length} m: {:.0} N at {} m, by hand {by_hand:.0} N (F_hel {helical:.0} N)", m.margin, m.md_m);
        assert!(
            (m.margin - by_hand).abs() < 0.01 * helical,
            "{length} m: margin {} N, by hand {by_hand} N",
            m.margin
        );
        assert!(m.md_m <= 10.0, "binds at {} m", m.md_m);
    }
    // 5000 m holds by about 25 kN, 6500 m is past the onset by about 45 kN.
    let (held, locked) = (margin_at(5000.0), margin_at(6500.0));
    assert!(held.1 > 0.0 && held.0.margin > 0.0, "{held:?}");
    assert!(locked.1 < 0.0 && locked.0.margin < 0.0, "{locked:?}");
}

/// The sliding-to-bottom criterion against the string's elastic shortening: a frictionless
/// horizontal string of length L and axial stiffness EA, its hook lowered at V while the WOB
/// on the bit grows at ṙ N/s, shortens by ṙ·L/EA per second, so the bit advances at
/// V − ṙ·L/EA (uniform compression: no friction; the mud's drag adds a constant gradient,
/// which does not move the bit). With ṙ chosen for a 20 % lag the bit keeps 80 % of the
/// hook's pace: the margin against the 90 % required is −0.10; with ṙ for 5 %, +0.05.
#[test]
fn the_sliding_to_bottom_margin_is_the_bits_share_of_the_hooks_pace() {
    use slidelab::study::limit::{margins, Criterion, LimitSettings};
    let (length, v) = (2000.0, 0.01);
    for lag in [0.2, 0.05] {
        let mut c = simple_case(length, vec![(0.0, 90.0)], 0.0, 10.0);
        c.fluid.viscosity_pa_s = 0.2;
        let s = &c.string[0];
        let ea = s.youngs_modulus_pa * s.linear_mass_kg_per_m / s.density_kg_m3;
        let rate = lag * v * ea / length;
        c.operation.hook = HookMotion::ConstantSpeed { speed_m_per_s: v };
        c.operation.wob = WobSchedule::Table {
            time_s: vec![0.0, 100.0],
            force_n: vec![0.0, 100.0 * rate],
        };
        c.numerics.duration_s = 20.0;
        assert!(validate(&c).is_empty(), "{:?}", validate(&c));
        let out = run_case(&c).unwrap();
        let d = &out.digest;
        let m = margins(d, &LimitSettings::default())[criterion_index(Criterion::SlidingToBottom)]
            .unwrap();
        eprintln!(
            "sliding to bottom, lag {lag}: bit {:.6} m/s, hook {:.6} m/s, margin {:.4}",
            d.bit_speed_m_s, d.hook_speed_m_s, m.margin
        );
        assert!(rel(d.hook_speed_m_s, v) < 1e-9);
        assert!(
            (d.bit_speed_m_s - v * (1.0 - lag)).abs() < 0.005 * v,
            "bit {} m/s, by hand {}",
            d.bit_speed_m_s,
            v * (1.0 - lag)
        );
        assert!(
            (m.margin - (0.1 - lag)).abs() < 0.005,
            "margin {}",
            m.margin
        );
    }
}

// ------------------------------------------------------------------ waveforms

/// The oscillators' waveforms (docs/model.md, Eq. 13) at chosen phases against their
/// definitions, and each form's pushing impulse per cycle by quadrature of that definition
/// (sine A/(πf), half-sine pulses of duty d 2dA/(πf), square A/(2f)): the solver's factor
/// must agree with the integral, not with itself.
#[test]
fn the_waveforms_are_their_definitions() {
    let sine = Waveform::Sine;
    let half = Waveform::HalfSinePulse { duty: 0.3 };
    let square = Waveform::Square;
    let table = Waveform::Table {
        phase: vec![0.0, 0.25, 0.5],
        force_fraction: vec![0.0, 1.0, -0.5],
    };
    for k in 0..200 {
        let p = (k as f64 + 0.37) / 200.0;
        assert!((sine.fraction_at(p) - (2.0 * PI * p).sin()).abs() < 1e-12);
        let h = if p < 0.3 { (PI * p / 0.3).sin() } else { 0.0 };
        assert!((half.fraction_at(p) - h).abs() < 1e-12, "{p}");
        assert_eq!(square.fraction_at(p), if p < 0.5 { 1.0 } else { -1.0 });
        // The table: linear between its points and from the last back to the first.
        let t = if p < 0.25 {
            4.0 * p
        } else if p < 0.5 {
            1.0 - 6.0 * (p - 0.25)
        } else {
            -0.5 + (p - 0.5) / 0.5 * 0.5
        };
        assert!(
            (table.fraction_at(p) - t).abs() < 1e-12,
            "{p}: {}",
            table.fraction_at(p)
        );
    }
    // The pushing impulse per cycle, by the midpoint rule on the definitions above.
    let n = 100_000;
    let impulse = |f: &dyn Fn(f64) -> f64| {
        (0..n)
            .map(|k| f((k as f64 + 0.5) / n as f64).max(0.0))
            .sum::<f64>()
            / n as f64
    };
    let by_quadrature = [
        impulse(&|p| (2.0 * PI * p).sin()),
        impulse(&|p| if p < 0.3 { (PI * p / 0.3).sin() } else { 0.0 }),
        impulse(&|p| if p < 0.5 { 1.0 } else { -1.0 }),
        // The table's positive part is a triangle from 0 up to 1 at 1/4 and down to 0 at 5/12.
        5.0 / 24.0,
    ];
    for (w, q) in [sine, half, square, table].iter().zip(by_quadrature) {
        assert!(
            (w.positive_impulse_factor() - q).abs() < 1e-4,
            "{w:?}: {} vs {q}",
            w.positive_impulse_factor()
        );
    }
    assert!((by_quadrature[0] - 1.0 / PI).abs() < 1e-6);
    assert!((by_quadrature[1] - 0.6 / PI).abs() < 1e-6);
}

/// In a run, each waveform drives its node with its definition: the tool's work over a run
/// (the energy account's oscillator term) is Σ F(t_j)·Δu_j with F from the definition above
/// and the node's centred displacement, computed here step by step from the state.
/// A waveform and its force fraction against phase, written out.
type Definition = (Waveform, fn(f64) -> f64);

#[test]
fn a_tool_pushes_with_its_waveform_in_a_run() {
    let forms: [Definition; 3] = [
        (Waveform::Square, |p| if p < 0.5 { 1.0 } else { -1.0 }),
        (Waveform::HalfSinePulse { duty: 0.25 }, |p| {
            if p < 0.25 {
                libm::sin(PI * p / 0.25)
            } else {
                0.0
            }
        }),
        (
            Waveform::Table {
                phase: vec![0.0, 0.5],
                force_fraction: vec![1.0, -0.2],
            },
            |p| {
                if p < 0.5 {
                    1.0 - 2.4 * p
                } else {
                    -0.2 + 2.4 * (p - 0.5)
                }
            },
        ),
    ];
    for (w, shape) in forms {
        let mut case = paper_case();
        case.numerics.ds_m = 6.0;
        case.numerics.dt = TimeStep::Keyword("auto".into());
        case.numerics.duration_s = 1.0;
        case.oscillators.truncate(1);
        case.oscillators[0].waveform = w.clone();
        case.oscillators[0].start_time_s = 0.05;
        let o = case.oscillators[0].clone();
        let mut sim = Simulation::new(&case);
        sim.enable_energy_audit();
        let node = sim.model().node_at(o.md_m);
        let dt = sim.dt_s();
        let mut work = 0.0;
        while !sim.is_done() {
            let t = sim.steps_done() as f64 * dt;
            let before = sim.state().1[node];
            sim.advance(1);
            let after = sim.state().1[node];
            let force = if t < o.start_time_s {
                0.0
            } else {
                let cycles = (t - o.start_time_s) * o.frequency_hz;
                o.amplitude_n * shape(cycles - cycles.floor())
            };
            work += force * 0.5 * dt * (before + after);
        }
        let audit = sim.energy_audit().unwrap().oscillator_work_j;
        eprintln!("{w:?}: tool work {audit:.3} J, by its definition {work:.3} J");
        assert!(work.abs() > 1.0);
        assert!(rel(audit, work) < 1e-9, "{w:?}: {audit} J vs {work} J");
    }
}
