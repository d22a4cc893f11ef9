//! Properties over generated valid cases: finite results, no panic, force and energy balance,
//! repeatability.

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
    fn the_static_state_balances_the_hook_load(case in valid_case()) {
        let model = slidelab::string::StringModel::new(&case);
        let st = slidelab::dynamics::initial_state(&case, &model);
        // Weight along the hole less the return flow's drag, as the statics and dynamics take it.
        let weight: f64 = (0..model.n_nodes()).map(|i| model.steady_axial_force_n(i)).sum();
        let friction: f64 = st.friction_n.iter().sum();
        let wob = case.operation.wob.force_n(0.0);
        let balance = weight - wob - friction;
        prop_assert!((st.hook_load_n - balance).abs() <= 1e-9 * (weight.abs() + wob + friction.abs()),
            "hook load {} vs balance {}", st.hook_load_n, balance);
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
