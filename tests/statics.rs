//! Soft-string statics against closed-form results.

// Closed forms with tolerances: the platform's exp is fine here (clippy.toml).
#![allow(clippy::disallowed_methods)]

mod common;
use common::*;
use slidelab::statics::{solve, Motion};
use slidelab::string::{StringModel, GRAVITY_M_S2};
use std::f64::consts::PI;

/// The field's buoyed weight: nominal weight in air times the buoyancy factor 1 − ρ_mud/ρ_steel
/// (API RP 7G; Bourgoyne et al., *Applied Drilling Engineering*, Eq. 7.9), which holds for any
/// shape of steel, tool joints included, with one fluid inside and out.
fn buoyancy_factor_weight_n_per_m(s: &slidelab::case::StringSection, mud_kg_m3: f64) -> f64 {
    s.linear_mass_kg_per_m * GRAVITY_M_S2 * (1.0 - mud_kg_m3 / s.density_kg_m3)
}

/// 5½ in 21.90 lb/ft drill pipe: adjusted 36.76 kg/m with its tool joints, 29.5 kg/m plain end
/// (19.81 lb/ft), OD 139.7 mm, ID 121.4 mm (API RP 7G, Table 1). Its diameters describe only
/// the body's steel, a quarter less than the mass says; the hook load must still be the
/// buoyancy factor's, and the body's area must set the stretch.
#[test]
fn pipe_whose_nominal_mass_includes_tool_joints_is_buoyed_by_its_whole_steel() {
    let mut case = simple_case(3000.0, vec![(0.0, 0.0)], 0.0, 5.0);
    let pipe = &mut case.string[0];
    pipe.outer_diameter_m = 0.1397;
    pipe.inner_diameter_m = 0.1214;
    pipe.linear_mass_kg_per_m = 36.76;
    pipe.plain_end_mass_kg_per_m = Some(29.5);
    pipe.density_kg_m3 = 7850.0;
    case.fluid.density_kg_m3 = 1030.0; // seawater
    assert_eq!(slidelab::validate(&case), vec![]);
    let model = StringModel::new(&case);
    let expected = buoyancy_factor_weight_n_per_m(&case.string[0], 1030.0) * 3000.0;
    let st = solve(&model, 0.0, &model.mu_static, Motion::None);
    assert!(
        rel(st.hook_load_n, expected) < 1e-9,
        "{} vs the buoyancy factor's {expected}",
        st.hook_load_n
    );
    // Buoying only the steel the diameters describe leaves it 3.0 % heavier, far past round-off.
    let geometric_n = (36.76 - 1030.0 * PI / 4.0 * (0.1397f64.powi(2) - 0.1214f64.powi(2)))
        * GRAVITY_M_S2
        * 3000.0;
    assert!(rel(geometric_n, expected) > 0.025);
    // Stretch under its own weight, hanging from the hook: ∫ T/(EA) with T = q·(L − s) gives
    // q·L²/(2·E·A_body), the body's plain-end area 29.5/7850 m².
    let ea_body = case.string[0].youngs_modulus_pa * 29.5 / 7850.0;
    let stretch_m = expected / 3000.0 * 3000.0 * 3000.0 / (2.0 * ea_body);
    let bit = *st.displacement_m.last().unwrap();
    // The grid's trapezoid sum of a linear tension is exact but for the half node at each end.
    assert!(rel(bit, stretch_m) < 2e-3, "{bit} vs {stretch_m}");
}

#[test]
fn vertical_frictionless_hook_load_is_buoyed_weight_minus_wob() {
    let mut case = simple_case(2000.0, vec![(0.0, 0.0)], 0.0, 4.0);
    case.operation.wob = slidelab::case::WobSchedule::Constant { force_n: 50e3 };
    let model = StringModel::new(&case);
    let s = &case.string[0];
    let q_e = buoyancy_factor_weight_n_per_m(s, case.fluid.density_kg_m3);
    let buoyed_weight = q_e * 2000.0;
    let st = solve(&model, 50e3, &model.mu_static, Motion::Down);
    assert!(
        rel(st.hook_load_n, buoyed_weight - 50e3) < 1e-9,
        "{} vs {}",
        st.hook_load_n,
        buoyed_weight - 50e3
    );
    // Along the string the axial force is the buoyed weight below less the WOB,
    // T(s) = q_e·(L − s) − WOB: at each interior node the mean of its two segments (each node
    // carries its tributary half-segments' weight) is that to round-off.
    let n = model.n_nodes();
    for i in 1..n - 1 {
        let by_hand = q_e * (2000.0 - model.md_m[i]) - 50e3;
        assert!(
            (st.node_force_n[i] - by_hand).abs() < 1e-9 * buoyed_weight,
            "node {i} at {} m: {} vs {by_hand}",
            model.md_m[i],
            st.node_force_n[i]
        );
    }
    // The dynamic run starts from that state: its first recorded hook load is the same.
    let run = slidelab::study::run_case(&case).unwrap();
    assert!(rel(run.hook_load_n[0], buoyed_weight - 50e3) < 1e-9);
}

#[test]
fn capstan_weightless_string_through_a_90_degree_bend() {
    let mu = 0.3;
    // Vertical 100 m, 90° build at 1°/m, then 110 m horizontal.
    let case = simple_case(
        300.0,
        vec![(0.0, 0.0), (100.0, 0.0), (190.0, 90.0)],
        mu,
        0.5,
    );
    let mut model = StringModel::new(&case);
    model.axial_weight_n.iter_mut().for_each(|w| *w = 0.0);
    model.lateral_weight_n.iter_mut().for_each(|w| *w = 0.0);
    let pull_at_bit = 10e3;
    // Picking up: the bit end is pulled with T1 (a negative WOB), friction acts down.
    let st = solve(&model, -pull_at_bit, &model.mu_static, Motion::Up);
    let expected = (mu * PI / 2.0).exp();
    let ratio = st.hook_load_n / pull_at_bit;
    eprintln!(
        "capstan: T2/T1 = {ratio:.6}, e^(μπ/2) = {expected:.6}, error {:.2e}",
        rel(ratio, expected)
    );
    assert!(
        rel(ratio, expected) < 0.005,
        "T2/T1 = {ratio}, capstan {expected}"
    );
    // Pushing through the same bend: compression grows by the same factor.
    let st = solve(&model, pull_at_bit, &model.mu_static, Motion::Down);
    let ratio = -st.hook_load_n / pull_at_bit;
    assert!(rel(ratio, expected) < 0.005, "push ratio {ratio}");
}

#[test]
fn pushing_a_horizontal_string_takes_mu_times_weight_times_length() {
    let mu = 0.25;
    let length = 1200.0;
    let case = simple_case(length, vec![(0.0, 90.0)], mu, 3.0);
    let model = StringModel::new(&case);
    let q_e: f64 = model.lateral_weight_n.iter().sum::<f64>() / length;
    let st = solve(&model, 0.0, &model.mu_static, Motion::Down);
    let expected = mu * q_e * length;
    assert!(
        rel(-st.hook_load_n, expected) < 1e-9,
        "{} vs {expected}",
        -st.hook_load_n
    );
    // Pulling out takes the same force in tension.
    let st = solve(&model, 0.0, &model.mu_static, Motion::Up);
    assert!(rel(st.hook_load_n, expected) < 1e-9);
}

#[test]
fn tension_in_a_build_lifts_the_string_off_the_low_side() {
    // N = |q_e sin θ − T dθ/ds|: with enough tension the contact force changes sign through zero.
    let case = simple_case(
        1500.0,
        vec![(0.0, 0.0), (500.0, 0.0), (1400.0, 90.0)],
        0.0,
        3.0,
    );
    let model = StringModel::new(&case);
    let i = model.node_at(950.0);
    let q_lat = model.lateral_weight_n[i];
    let lift = q_lat / model.build_factor[i];
    assert!(model.normal_force_n(i, lift).abs() < 1e-6 * q_lat);
    assert!(model.normal_force_n(i, 0.0) > 0.99 * q_lat);
    assert!(model.normal_force_n(i, -lift) > 1.99 * q_lat);
}

#[test]
fn sections_add_their_own_buoyed_weights_and_join_continuously() {
    // 200 m of BHA (heavier, stiffer per metre) and 300 m of HWDP under drill pipe.
    let mut case = simple_case(2000.0, vec![(0.0, 0.0)], 0.0, 2.0);
    let pipe = case.string[0].clone();
    let mut bha = pipe.clone();
    bha.name = "BHA".into();
    bha.outer_diameter_m = 0.1651;
    bha.inner_diameter_m = 0.0714;
    bha.linear_mass_kg_per_m = 136.0;
    bha.length_m = 200.0;
    let mut hwdp = pipe.clone();
    hwdp.name = "HWDP".into();
    hwdp.outer_diameter_m = 0.1397;
    hwdp.inner_diameter_m = 0.0825;
    hwdp.linear_mass_kg_per_m = 74.5;
    hwdp.length_m = 300.0;
    case.string = vec![bha.clone(), hwdp.clone(), pipe.clone()];
    assert_eq!(slidelab::validate(&case), vec![]);
    let model = StringModel::new(&case);
    let q = |s: &slidelab::case::StringSection| {
        buoyancy_factor_weight_n_per_m(s, case.fluid.density_kg_m3)
    };
    let expected = q(&bha) * 200.0 + q(&hwdp) * 300.0 + q(&pipe) * 1500.0;
    let st = solve(&model, 0.0, &model.mu_static, Motion::None);
    assert!(
        rel(st.hook_load_n, expected) < 1e-9,
        "{} vs {expected}",
        st.hook_load_n
    );
    // Continuity (Eq. 15): the force just above and below the BHA/HWDP joint at 1800 m differ
    // only by the weight of the node between them.
    let j = model.node_at(1800.0);
    let jump = st.segment_force_n[j - 1] - st.segment_force_n[j];
    assert!(rel(jump, model.axial_weight_n[j]) < 1e-9);
    // Stiffness changes at the joint: EA/Δs of the BHA segment is larger.
    assert!(model.segment_stiffness_n_per_m[j] > model.segment_stiffness_n_per_m[j - 1]);
}

/// The static state includes the return flow's drag the dynamics apply: with the hook still
/// and 30 L/s circulating, the held-still run's mean hook load is the static one. (Coulomb
/// friction, μs = μd: with μs > μd the verge of sliding is metastable and a held string may
/// slip into another equilibrium.)
#[test]
fn the_static_state_carries_the_return_flow_drag() {
    let mut case = slidelab::case::paper_case();
    case.oscillators.clear();
    case.friction.mu_dynamic = case.friction.mu_static;
    case.fluid.flow_rate_m3_per_s = 0.03;
    case.operation.hook = slidelab::case::HookMotion::ConstantSpeed { speed_m_per_s: 0.0 };
    case.numerics.ds_m = 6.0;
    case.numerics.dt = slidelab::case::TimeStep::Keyword("auto".into());
    case.numerics.duration_s = 5.0;
    case.numerics.snapshot_times_s.clear();
    let run = slidelab::study::run_case(&case).unwrap();
    let d = &run.digest;
    assert!(
        rel(d.mean_hook_load_n, d.static_hook_load_n) < 1e-6,
        "held still {} N, static {} N",
        d.mean_hook_load_n,
        d.static_hook_load_n
    );
    // And the drag is there: without the flow the static hook load is higher.
    case.fluid.flow_rate_m3_per_s = 0.0;
    let still = slidelab::study::run_case(&case).unwrap();
    assert!(still.digest.static_hook_load_n > d.static_hook_load_n + 1e3);
}

/// Every node of the static state is in the discrete equilibrium the module states (Eq. 8 on
/// the grid): T_above = T_below + W_i − F_i, with F_i = dir·μ_i·N_i taken at the mean of the
/// two segment forces, to round-off. In a sharp build (0.5°/m) under μ = 0.4 the contact force
/// follows the axial force strongly enough that a fixed point stopped after one pass leaves
/// F_i off by μ·κ·ℓ/2 of itself, about 3e-3 here: eight orders above the tolerance. (The
/// contact force itself is checked by hand in `tension_in_a_build_lifts_the_string_off_the_low_side`.)
#[test]
fn every_node_of_the_static_state_balances_to_round_off() {
    let wob_n = 10e3;
    let case = simple_case(
        800.0,
        vec![(0.0, 0.0), (200.0, 0.0), (380.0, 90.0)],
        0.4,
        2.0,
    );
    let model = StringModel::new(&case);
    let n = model.n_nodes();
    for (motion, direction) in [(Motion::Up, -1.0), (Motion::Down, 1.0)] {
        let st = solve(&model, wob_n, &model.mu_static, motion);
        assert_eq!(st.locked_up_at_md_m, None);
        for i in 0..n {
            let below = if i == n - 1 {
                -wob_n
            } else {
                st.segment_force_n[i]
            };
            let above = if i == 0 {
                st.hook_load_n
            } else {
                st.segment_force_n[i - 1]
            };
            let f = direction * model.mu_static[i] * model.normal_force_n(i, 0.5 * (above + below));
            let scale = 1.0 + above.abs() + below.abs();
            assert!(
                (st.friction_n[i] - f).abs() <= 1e-11 * scale,
                "{motion:?}, node {i}: friction {} against μN = {f}",
                st.friction_n[i]
            );
            let balance = above - (below + model.steady_axial_force_n(i) - f);
            assert!(
                balance.abs() <= 1e-11 * scale,
                "{motion:?}, node {i}: out of balance by {balance} N"
            );
        }
    }
}

/// The static runaway of a helix in horizontal hole against its closed form. Pushed from the
/// bit with a helix's wall contact N_h = r·F²/(4EI) per metre (Mitchell, "Simple frictional
/// analysis of helical buckling of tubing", SPE Drilling Engineering, 1986) on top of the
/// weight q_e, the compression obeys dF/ds = μ(q_e + c·F²), c = r/(4EI), a Riccati equation:
/// F = √(q_e/c)·tan(μ√(q_e·c)·s + atan(F₀√(c/q_e))), which runs away at
/// s* = (π/2 − atan(F₀√(c/q_e)))/(μ√(q_e·c)) from the bit. EI, r and q_e by hand from the paper's
/// pipe and hole; F₀ = 400 kN, above the Chen–Cheatham helical load 2√2·√(EI·q_e/r) ≈ 278 kN,
/// so the helix starts at the bit. The solver must report the lock-up there, to 1 % of s*
/// (the grid's 1 m and the 1e9 N it takes as run away, 0.6 m short of the pole, are well inside).
#[test]
fn a_helix_pushed_in_horizontal_hole_locks_up_where_the_riccati_solution_runs_away() {
    let (td, mu, f0) = (3000.0, 0.3, 400e3);
    let mut case = simple_case(td, vec![(0.0, 90.0), (td, 90.0)], mu, 1.0);
    case.friction.buckling_contact = true;
    let model = StringModel::new(&case);
    let s = &case.string[0];
    let (od, id) = (s.outer_diameter_m, s.inner_diameter_m);
    let ei = s.youngs_modulus_pa * PI / 64.0 * (od.powi(4) - id.powi(4));
    let r = (case.hole[0].diameter_m - od) / 2.0;
    let q_e = (s.linear_mass_kg_per_m + case.fluid.density_kg_m3 * PI / 4.0 * (id * id - od * od))
        * GRAVITY_M_S2;
    let helical = 2.0 * 2f64.sqrt() * (ei * q_e / r).sqrt();
    assert!(
        f0 > 1.3 * helical,
        "the helix must start at the bit: {helical} N"
    );
    let c = r / (4.0 * ei);
    let s_star = (PI / 2.0 - (f0 * (c / q_e).sqrt()).atan()) / (mu * (q_e * c).sqrt());
    let st = solve(&model, f0, &model.mu_static, Motion::Down);
    let at = st.locked_up_at_md_m.expect("the helix runs away");
    eprintln!(
        "helix lock-up {:.1} m from the bit, closed form {s_star:.1} m",
        td - at
    );
    assert!(
        rel(td - at, s_star) < 0.01,
        "{} m from the bit against {s_star} m",
        td - at
    );
}
