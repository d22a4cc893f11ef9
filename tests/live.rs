//! Live mode (`dynamics::live`): a run that keeps its state while its settings change.

// Expected values with tolerances: the platform's sin is fine here (clippy.toml).
#![allow(clippy::disallowed_methods)]

use slidelab::case::{preset, Case};
use slidelab::dynamics::live::{LiveRun, SAMPLE_INTERVAL_S};
use slidelab::dynamics::Simulation;

fn paper(duration_s: f64) -> Case {
    let mut c = preset("paper").unwrap();
    c.numerics.duration_s = duration_s;
    c
}

/// Run both one step at a time and return the live run's hook load of every step.
fn hook_loads(live: &mut LiveRun, steps: u64) -> Vec<f64> {
    (0..steps)
        .map(|_| {
            live.advance(1).unwrap();
            live.hook_load_n()
        })
        .collect()
}

#[test]
fn with_no_change_the_hook_load_is_an_ordinary_runs_to_the_bit() {
    let case = paper(8.0);
    let mut sim = Simulation::new(&case);
    let steps = sim.total_steps();
    while !sim.advance(10_000) {}
    let end_state: Vec<f64> = sim.state().0.to_vec();
    let out = sim.finish().unwrap();
    let mut live = LiveRun::new(&case);
    let hook = hook_loads(&mut live, steps);
    let dt = live.dt_s();
    let mut compared = 0;
    for (t, h) in out.time_s.iter().zip(&out.hook_load_n) {
        let step = (t / dt).round() as usize;
        assert_eq!(
            hook[step].to_bits(),
            h.to_bits(),
            "hook load at t = {t} s: live {} N, run {h} N",
            hook[step]
        );
        compared += 1;
    }
    assert!(compared > 1000, "only {compared} recorded samples compared");
    // The state itself, not only what the hook sees.
    let (u, _) = live.state();
    assert!(u
        .iter()
        .zip(&end_state)
        .all(|(a, b)| a.to_bits() == b.to_bits()));
    // Live samples span what was run and are handed over once.
    let samples = live.take_samples();
    let expected = (steps as f64 * dt / SAMPLE_INTERVAL_S).floor() as usize;
    assert_eq!(samples.len(), expected);
    assert!(live.take_samples().is_empty());
    let in_band = samples
        .hook_load_mean_n
        .iter()
        .zip(samples.hook_load_min_n.iter().zip(&samples.hook_load_max_n))
        .all(|(m, (lo, hi))| lo <= m && m <= hi);
    assert!(in_band, "a sample's mean outside its least and greatest");
}

#[test]
fn a_step_of_amplitude_reaches_the_hook_after_the_waves_travel_time() {
    let case = paper(30.0);
    let (mut same, mut changed) = (LiveRun::new(&case), LiveRun::new(&case));
    same.advance_time(5.0).unwrap();
    changed.advance_time(5.0).unwrap();
    let tool = changed.tools()[0].clone();
    let travel = changed.hook_travel_time_s().unwrap();
    let dt = changed.dt_s();
    // The nearest tool is the first (800 m, on the node at 801 m): MD / √(E/ρ) ≈ 0.156 s.
    let c = (case.string[0].youngs_modulus_pa / case.string[0].density_kg_m3).sqrt();
    let ds = case.numerics.ds_m;
    assert!((travel - tool.md_m / c).abs() < ds / c, "travel {travel} s");
    let delta_n = tool.amplitude_n;
    changed
        .set_tool(None, tool.amplitude_n + delta_n, tool.frequency_hz)
        .unwrap();
    let steps = ((travel + 0.1) / dt) as u64;
    let a = hook_loads(&mut same, steps);
    let b = hook_loads(&mut changed, steps);
    // The first step whose hook load differs by 1 % of the amplitude's change; that step's
    // hook load comes from the state at its start, k steps after the change. (The explicit
    // scheme lets a precursor of round-off size run ahead of the wave, at most a node a step:
    // the first differing bits show at 0.14 s. It is far below any reading.)
    let k = a
        .iter()
        .zip(&b)
        .position(|(x, y)| (x - y).abs() > 0.01 * delta_n)
        .expect("the change never reached the hook");
    let arrival_s = k as f64 * dt;
    eprintln!(
        "amplitude step +{:.0} kN: at the hook after {arrival_s:.4} s; travel time {travel:.4} s",
        delta_n / 1e3
    );
    assert!(
        arrival_s >= travel - dt,
        "arrived at {arrival_s} s, before the wave could"
    );
    assert!(
        arrival_s <= travel + SAMPLE_INTERVAL_S,
        "arrived at {arrival_s} s, later than the travel time plus one sample"
    );
    // And it is a real change, not round-off: tens of kN within a tool's cycle after arrival.
    let cycle = (1.0 / tool.frequency_hz / dt) as usize;
    let largest = a[k..(k + cycle).min(a.len())]
        .iter()
        .zip(&b[k..])
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(largest > 0.3 * delta_n, "largest difference {largest} N");
}

#[test]
fn switching_the_tools_on_raises_the_hook_load_without_a_restart() {
    let case = paper(30.0);
    let mut live = LiveRun::new(&case);
    live.set_tools_on(false);
    live.advance_time(12.0).unwrap();
    let off = live.take_samples();
    let mean_late = |s: &slidelab::dynamics::live::LiveSamples, from_s: f64| {
        let v: Vec<f64> = s
            .time_s
            .iter()
            .zip(&s.hook_load_mean_n)
            .filter(|(t, _)| **t >= from_s)
            .map(|(_, h)| *h)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let hook_off = mean_late(&off, 7.0);
    let t_on = live.time_s();
    live.set_tools_on(true);
    live.advance_time(12.0).unwrap();
    let on = live.take_samples();
    // The samples go on from where they stopped: one run, no restart.
    assert!((on.time_s[0] - t_on - SAMPLE_INTERVAL_S).abs() < 1e-9);
    let hook_on = mean_late(&on, t_on + 7.0);
    eprintln!(
        "mean hook load, tools off: {:.1} kN; switched on: {:.1} kN",
        hook_off / 1e3,
        hook_on / 1e3
    );
    assert!(
        hook_on > hook_off + 10e3,
        "off {hook_off} N, on {hook_on} N"
    );
    // The string's friction along its length falls with the tools on.
    let (md, mu) = live.friction_profile(100);
    assert_eq!(md.len(), 100);
    assert!(mu.iter().all(|m| m.is_finite() && m.abs() <= 0.3));
}

#[test]
fn a_change_of_hook_speed_goes_on_from_where_the_hook_is() {
    let case = paper(30.0);
    let mut live = LiveRun::new(&case);
    live.advance_time(2.0).unwrap();
    let before = live.state().0[0];
    let speed = 60.0 / 3600.0;
    live.set_hook_speed(speed).unwrap();
    live.advance(1).unwrap();
    let dt = live.dt_s();
    let after = live.state().0[0];
    assert!(
        ((after - before) / dt - speed).abs() < 1e-9,
        "hook moved {} m in a step",
        after - before
    );
    live.advance_time(1.0).unwrap();
    let s = live.take_samples();
    let n = s.len();
    let v = (s.hook_position_m[n - 1] - s.hook_position_m[n - 2]) / SAMPLE_INTERVAL_S;
    assert!((v - speed).abs() < 1e-9, "hook speed {v} m/s");
    // A larger WOB: the string just above the bit carries it (the mean of its band over the
    // last second, before and after).
    let bit_load = |s: &slidelab::dynamics::live::LiveSamples| {
        let n = s.len();
        let last = n - (1.0 / SAMPLE_INTERVAL_S) as usize..n;
        let sum: f64 = last
            .clone()
            .map(|i| 0.5 * (s.wob_bit_min_n[i] + s.wob_bit_max_n[i]))
            .sum();
        sum / last.len() as f64
    };
    let before = bit_load(&s);
    live.set_wob(live.wob_n() + 40e3).unwrap();
    live.advance_time(2.0).unwrap();
    let s = live.take_samples();
    let after = bit_load(&s);
    eprintln!(
        "load above the bit: {:.1} kN, then {:.1} kN",
        before / 1e3,
        after / 1e3
    );
    assert!(
        (after - before - 40e3).abs() < 10e3,
        "{before} N then {after} N"
    );
    assert!(s.wob_set_n.iter().all(|w| *w == live.wob_n()));
}

#[test]
fn settings_out_of_range_are_refused_by_name() {
    let mut live = LiveRun::new(&paper(30.0));
    for (r, field) in [
        (live.set_tool(None, -1.0, 5.0), "amplitude_n"),
        (live.set_tool(None, 1e4, 0.0), "frequency_hz"),
        (live.set_tool(None, f64::NAN, 5.0), "amplitude_n"),
        (live.set_tool(Some(9), 1e4, 5.0), "tool"),
        (live.set_hook_speed(f64::INFINITY), "hook_speed_m_s"),
        (live.set_wob(-5.0), "wob_n"),
    ] {
        assert_eq!(r.unwrap_err()[0].field, field);
    }
    // Nothing was changed by the refused settings.
    assert_eq!(live.tools()[0].amplitude_n, 30e3);
    assert_eq!(live.wob_n(), 40e3);
}

#[test]
fn a_change_of_frequency_keeps_the_tools_phase_and_off_silences_them() {
    let mut live = LiveRun::new(&paper(30.0));
    // A time inside a cycle, where the sine is well away from zero.
    live.advance_time(2.03).unwrap();
    let before = live.tool_forces_n();
    assert!(before.iter().all(|f| f.abs() > 1e3), "{before:?}");
    live.set_tool(None, 30e3, 12.0).unwrap();
    let after = live.tool_forces_n();
    for (a, b) in before.iter().zip(&after) {
        assert!(
            (a - b).abs() < 1e-6 * 30e3,
            "the force jumped from {a} N to {b} N"
        );
    }
    // And it runs on at the new rate from the phase it had: A·sin(2π(φ + 12 Hz·(t − t_c))).
    let (t_change, f_old) = (live.time_s(), 5.0);
    let phase = (t_change * f_old).fract();
    live.advance(777).unwrap();
    let cycles = phase + 12.0 * (live.time_s() - t_change);
    let expected = 30e3 * (2.0 * std::f64::consts::PI * cycles).sin();
    let now = live.tool_forces_n()[0];
    assert!(
        (now - expected).abs() < 1.0,
        "{now} N, expected {expected} N"
    );
    live.set_tools_on(false);
    assert!(live.tool_forces_n().iter().all(|f| *f == 0.0));
    live.set_tools_on(true);
    assert!(live.tool_forces_n().iter().any(|f| *f != 0.0));
}
