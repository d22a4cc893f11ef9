//! Properties over generated valid cases: finite results, no panic, force and energy balance,
//! repeatability.

// The statics by hand: the platform's sin, cos and ln are fine here (clippy.toml).
#![allow(clippy::disallowed_methods)]

use proptest::prelude::*;
use slidelab::case::*;
use slidelab::dynamics::Simulation;
use slidelab::validate;

fn waveform() -> impl Strategy<Value = Waveform> {
    prop_oneof![
        Just(Waveform::Sine),
        Just(Waveform::Square),
        (0.1f64..1.0).prop_map(|duty| Waveform::HalfSinePulse { duty }),
        proptest::collection::vec(-1.0f64..1.0, 2..6).prop_map(|f| {
            let n = f.len();
            Waveform::Table {
                phase: (0..n).map(|k| k as f64 / n as f64).collect(),
                force_fraction: f,
            }
        }),
    ]
}

prop_compose! {
    fn oscillator(td: f64)(md in 0.05f64..1.0, amp in 0.0f64..50e3, f in 1.0f64..20.0,
                           start in 0.0f64..0.4, w in waveform()) -> Oscillator {
        Oscillator { name: String::new(), md_m: md * td, amplitude_n: amp, frequency_hz: f, spec: None,
                     start_time_s: start, waveform: w }
    }
}

prop_compose! {
    fn valid_case()(td in 300.0f64..2500.0)(
        td in Just(td),
        kop in 0.1f64..0.6,
        build in 0.03f64..0.3,
        inc in 0.0f64..95.0,
        mu_s in 0.05f64..0.4,
        mu_ratio in 0.5f64..1.0,
        exponential in any::<bool>(),
        slip in 1e-5f64..1e-3,
        wob in 0.0f64..60e3,
        speed in 0.0f64..0.01,
        density in 1000.0f64..1800.0,
        viscosity in 0.0f64..0.5,
        flow in 0.0f64..0.04,
        ds in 5.0f64..20.0,
        duration in 0.5f64..3.0,
        paper_normal in any::<bool>(),
        tools in proptest::collection::vec(oscillator(td), 0..4),
    ) -> Case {
        let mut c = paper_case();
        c.well.td_md_m = td;
        c.well.trajectory = Trajectory::BuildAndHold {
            kop_md_m: kop * td, build_rate_deg_per_m: build, final_inclination_deg: inc, azimuth_deg: 0.0,
        };
        c.hole[0].bottom_md_m = td;
        c.string[0].length_m = td;
        c.friction.mu_static = mu_s;
        c.friction.mu_dynamic = mu_s * mu_ratio;
        c.friction.slip_displacement_m = slip;
        c.friction.transition = if exponential {
            FrictionTransition::Exponential { critical_velocity_m_s: 0.05 }
        } else {
            FrictionTransition::Parabolic { critical_velocity_m_s: 0.05 }
        };
        c.friction.normal_force = if paper_normal { NormalForceModel::Paper } else { NormalForceModel::SoftString };
        c.operation.wob = WobSchedule::Constant { force_n: wob };
        c.operation.hook = HookMotion::ConstantSpeed { speed_m_per_s: speed };
        c.fluid.density_kg_m3 = density;
        c.fluid.viscosity_pa_s = viscosity;
        c.fluid.flow_rate_m3_per_s = flow;
        c.numerics.ds_m = ds;
        c.numerics.dt = TimeStep::Keyword("auto".into());
        c.numerics.duration_s = duration;
        c.numerics.probe_md_m = vec![0.5 * td];
        c.numerics.snapshot_times_s = vec![0.5 * duration];
        c.numerics.record_interval_s = 0.01;
        c.oscillators = tools;
        c
    }
}

/// The soft-string static state at the verge of sliding down (Eq. 8 with docs/model.md), by
/// hand from the case's own fields, for a build-and-hold well: inclination θ(s) = 0 above the
/// KOP, (s − KOP)·b in the build, the final inclination below it; build rate b in the build;
/// node i carries ℓ = Δs (Δs/2 at the ends) of the pipe's buoyed weight q_e = (m + ρ(A_i −
/// A_o))·g; its weight along the hole less the return flow's drag is q_e·ℓ·cos θ −
/// π·D_o·C·v_a·ℓ (Eq. 6), its contact force |q_e·ℓ·sin θ − T·b·ℓ| (the paper's option:
/// m·g·ℓ·sin θ) at the mean T of the segments either side; from T = −WOB under the bit up,
/// T_above = T_below + W − μ_s·N(T), each node to its fixed point. Returns the hook load and
/// the scale (weight plus friction) to judge it against.
fn static_hook_load_by_hand(c: &Case, n_nodes: usize) -> (f64, f64) {
    use std::f64::consts::PI;
    let Trajectory::BuildAndHold {
        kop_md_m,
        build_rate_deg_per_m,
        final_inclination_deg,
        ..
    } = c.well.trajectory
    else {
        panic!("build and hold only")
    };
    let (b, inc) = (
        build_rate_deg_per_m.to_radians(),
        final_inclination_deg.to_radians(),
    );
    let eob = kop_md_m + inc / b;
    let theta = |s: f64| {
        if s < kop_md_m {
            0.0
        } else if s < eob {
            (s - kop_md_m) * b
        } else {
            inc
        }
    };
    let build = |s: f64| if (kop_md_m..eob).contains(&s) { b } else { 0.0 };
    let p = &c.string[0];
    let (d_o, d_w) = (p.outer_diameter_m, c.hole[0].diameter_m);
    // The buoyancy factor's weight, m·g·(1 − ρ_mud/ρ_steel).
    let q_e = p.linear_mass_kg_per_m * 9.80665 * (1.0 - c.fluid.density_kg_m3 / p.density_kg_m3);
    let q_air = p.linear_mass_kg_per_m * 9.80665;
    let drag = PI * d_o * 2.0 * c.fluid.viscosity_pa_s * c.fluid.eccentricity_coefficient
        / (d_o * libm::log(d_w / d_o))
        * c.fluid.flow_rate_m3_per_s
        / (PI / 4.0 * (d_w * d_w - d_o * d_o));
    let ds = c.well.td_md_m / (n_nodes - 1) as f64;
    let mu = c.friction.mu_static;
    let mut below = -c.operation.wob.force_n(0.0);
    let mut scale = below.abs();
    for i in (0..n_nodes).rev() {
        let s = i as f64 * ds;
        let ell = if i == 0 || i == n_nodes - 1 {
            0.5 * ds
        } else {
            ds
        };
        let th = theta(s);
        let w = q_e * ell * libm::cos(th) - drag * ell;
        let normal = |t: f64| match c.friction.normal_force {
            NormalForceModel::SoftString => (q_e * ell * libm::sin(th) - t * build(s) * ell).abs(),
            NormalForceModel::Paper => q_air * ell * libm::sin(th),
        };
        let mut above = below + w;
        for _ in 0..200 {
            above = below + w - mu * normal(0.5 * (above + below));
        }
        scale += w.abs() + mu * normal(0.5 * (above + below));
        below = above;
    }
    (below, scale)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn generated_cases_validate_run_and_stay_finite(case in valid_case()) {
        prop_assert_eq!(validate(&case), vec![]);
        let out = Simulation::new(&case).run().expect("a valid case runs");
        let d = &out.digest;
        for x in [d.mean_hook_load_n, d.min_hook_load_n, d.max_hook_load_n, d.string_friction_n,
                  d.string_contact_n, d.friction_work_j, d.oscillator_work_j, d.bit_advance_m] {
            prop_assert!(x.is_finite());
        }
        prop_assert!(out.hook_load_n.iter().all(|h| h.is_finite()));
        prop_assert!(out.avg_friction_coefficient.iter().all(|m| m.is_finite()));
        prop_assert!(out.snapshots.iter().all(|s| s.axial_force_n.iter().all(|f| f.is_finite())));
        // The mobilised coefficient F_f/N never exceeds μ_s, instant by instant and on average.
        let mu_s = case.friction.mu_static;
        prop_assert!(out.probes.iter().all(|p| p.friction_coefficient.iter().all(|m| m.abs() <= mu_s + 1e-9)));
        prop_assert!(out.snapshots.iter().all(|s| s.friction_coefficient.iter().all(|m| m.abs() <= mu_s + 1e-9)));
        prop_assert!(d.string_friction_n.abs() <= case.friction.mu_static * d.string_contact_n * (1.0 + 1e-9) + 1e-6);
    }

    #[test]
    fn energy_balance_closes(case in valid_case()) {
        let mut sim = Simulation::new(&case);
        sim.enable_energy_audit();
        while !sim.advance(10_000) {}
        let a = sim.energy_audit().expect("enabled").clone();
        let scale = a.scale_j();
        // With the scheme's own energy measures the account is exact up to round-off over
        // thousands of steps; 1e-6 of the largest term is far above that and far below any
        // real error (a missing force or a wrong sign is of the order of the term itself).
        prop_assert!(a.imbalance_j().abs() <= 1e-6 * scale + 1e-9,
            "imbalance {} J of {} J: {:?}", a.imbalance_j(), scale, a);
    }

    #[test]
    fn the_static_state_is_the_soft_string_recursion_by_hand(case in valid_case()) {
        let model = slidelab::string::StringModel::new(&case);
        let st = slidelab::dynamics::initial_state(&case, &model);
        let (hook, scale) = static_hook_load_by_hand(&case, model.n_nodes());
        prop_assert!((st.hook_load_n - hook).abs() <= 1e-7 * scale,
            "hook load {} vs {} by hand (scale {})", st.hook_load_n, hook, scale);
    }

    #[test]
    fn runs_are_bit_identical(case in valid_case()) {
        let a = Simulation::new(&case).run().unwrap();
        let b = Simulation::new(&case).run().unwrap();
        prop_assert_eq!(a.digest, b.digest);
        prop_assert_eq!(a.hook_load_n, b.hook_load_n);
    }
}

#[test]
fn paper_case_energy_account_closes_and_the_mean_hook_load_balances_the_forces() {
    let case = paper_case();
    let mut sim = Simulation::new(&case);
    sim.enable_energy_audit();
    while !sim.advance(10_000) {}
    let a = sim.energy_audit().unwrap().clone();
    eprintln!(
        "paper case energy imbalance: {:.3e} of {:.3e} J",
        a.imbalance_j(),
        a.scale_j()
    );
    assert!(
        a.imbalance_j().abs() < 1e-6 * a.scale_j(),
        "{a:?} imbalance {}",
        a.imbalance_j()
    );
    // The oscillators put energy in; friction takes it out.
    assert!(a.oscillator_work_j > 0.0 && a.friction_work_j > 0.0);
    // Time-averaged force balance of the whole string over the window: hook load = weight
    // along the hole − WOB − friction − viscous drag (inertia averages out).
    let out = Simulation::new(&case).run().unwrap();
    let model = slidelab::string::StringModel::new(&case);
    let weight: f64 = model.axial_weight_n.iter().sum();
    let window = out.digest.analysis_window_s.1 - out.digest.analysis_window_s.0;
    let mean_speed = out.digest.bit_advance_m / window;
    let viscous: f64 = model.viscous_n_s_per_m.iter().sum::<f64>() * mean_speed;
    let balance = weight - 40e3 - out.digest.string_friction_n - viscous;
    let err = (out.digest.mean_hook_load_n - balance).abs();
    assert!(
        err < 0.005 * weight,
        "mean hook load {} vs balance {balance}",
        out.digest.mean_hook_load_n
    );
}

/// The energy account charges friction with the solver's own element forces, so it balances
/// whatever law made them. Here those forces are held to Eq. 7 step by step, by hand: each
/// interior node's element moves by k_s·Δt·v = μ_s·N·Δt·v/x_s (v the velocity before the
/// step, positive down, so the force grows upward against downward motion) and is clipped to
/// ±μ(|v|)·N, with μ(v) = μ_d + (μ_s − μ_d)(1 − |v|/v_c)² below v_c and μ_d above written out
/// here (docs/paper-case.md), N the contact force at the node's axial force from u^j. The
/// paper case's first 1.5 s on a 6 m grid: the tools start, the string breaks loose, slides
/// and sticks, so both branches of the clip are taken at many nodes.
#[test]
fn the_friction_the_energy_account_charges_follows_eq_7_by_hand() {
    let mut case = paper_case();
    case.numerics.ds_m = 6.0;
    case.numerics.dt = TimeStep::Keyword("auto".into());
    case.numerics.duration_s = 1.5;
    let (mu_s, mu_d, x_s) = (
        case.friction.mu_static,
        case.friction.mu_dynamic,
        case.friction.slip_displacement_m,
    );
    let FrictionTransition::Parabolic {
        critical_velocity_m_s: v_c,
    } = case.friction.transition
    else {
        panic!("the paper case's law is parabolic")
    };
    let mu = |v: f64| {
        let x = v.abs() / v_c;
        if x < 1.0 {
            mu_d + (mu_s - mu_d) * (1.0 - x) * (1.0 - x)
        } else {
            mu_d
        }
    };
    let mut sim = Simulation::new(&case);
    let model = sim.model().clone();
    let k = model.segment_stiffness_n_per_m.clone();
    let dt = sim.dt_s();
    let n = model.n_nodes();
    let (mut clipped, mut elastic, mut up) = (0usize, 0usize, 0usize);
    while !sim.is_done() {
        let (u, v) = sim.state();
        let (u, v) = (u.to_vec(), v.to_vec());
        let f_before = sim.friction_n().to_vec();
        sim.advance(1);
        let f = sim.friction_n();
        for i in 1..n - 1 {
            let t = 0.5 * (k[i - 1] * (u[i] - u[i - 1]) + k[i] * (u[i + 1] - u[i]));
            let normal = model.normal_force_n(i, t);
            let limit = mu(v[i]) * normal;
            let trial = f_before[i] + mu_s * normal * dt * v[i] / x_s;
            let scale = mu_s * normal + 1e-12;
            if trial.abs() <= limit {
                assert!(
                    (f[i] - trial).abs() <= 1e-9 * scale,
                    "node {i}: {} vs elastic {trial}",
                    f[i]
                );
                elastic += 1;
            } else {
                assert!(
                    (f[i] - limit.copysign(trial)).abs() <= 1e-9 * scale,
                    "node {i}: {} vs clipped {}",
                    f[i],
                    limit.copysign(trial)
                );
                clipped += 1;
                up += usize::from(v[i] < 0.0 && f[i] < 0.0);
            }
        }
    }
    eprintln!("Eq. 7 by hand: {elastic} elastic and {clipped} sliding node-steps, {up} of them sliding up");
    assert!(elastic > 10_000 && clipped > 10_000 && up > 1_000);
}
