//! The explicit finite-difference solver of Eq. 9 with Iwan friction (Eq. 7), the hook boundary
//! (Eq. 12), oscillator point forces (Eq. 13) and the WOB at the bit (Eq. 14).
//!
//! Central differences in time written in their staggered (leapfrog) form: velocities live at
//! half steps, v^{j+1/2} = v^{j−1/2} + Δt·a^j, u^{j+1} = u^j + Δt·v^{j+1/2}, which is the same
//! scheme as Eq. 9. The viscous term uses the new velocity (as Eq. 9 does with U^{j+1}), which
//! keeps it unconditionally stable.

pub mod friction;
mod recorder;
mod setup;

use setup::spring_normal_n;

pub use recorder::{BucklingMargin, Cycle, ProbeSeries, RunDigest, RunOutput, Snapshot};
pub use setup::{
    choose_time_step, estimated_bytes, initial_state, validate, validate_with_limits, RunLimits,
    StepChoice, CONTACT_FORCE_MARGIN, NATIVE_LIMITS, PAGE_LIMITS,
};

use crate::case::{Case, FrictionTransition, HookMotion, Waveform, WobSchedule};
use crate::statics::StaticState;
use crate::string::StringModel;
use friction::{Exponential, Parabolic, TransitionLaw};
use recorder::Recorder;

/// One oscillator as the solver drives it.
#[derive(Clone, Debug)]
struct Drive {
    node: usize,
    amplitude_n: f64,
    frequency_hz: f64,
    start_time_s: f64,
    waveform: Waveform,
}

impl Drive {
    fn force_n(&self, t_s: f64) -> f64 {
        if t_s < self.start_time_s || self.amplitude_n == 0.0 {
            return 0.0;
        }
        let cycles = (t_s - self.start_time_s) * self.frequency_hz;
        self.amplitude_n * self.waveform.fraction_at(cycles - cycles.floor())
    }
}

/// A run in progress. `advance` moves it on by a number of steps so that a caller (the web
/// worker) can report progress and see a cancel between chunks.
pub struct Simulation {
    model: StringModel,
    transition: FrictionTransition,
    inv_slip_m: f64,
    wob: WobSchedule,
    drives: Vec<Drive>,
    dt_s: f64,
    n_steps: u64,
    step: u64,
    /// The analysis window [start, end) and its middle, in steps.
    window_steps: (u64, u64),
    window_mid_step: u64,
    /// Settling: the tolerance and the most steps the run may take.
    settle: Option<(f64, u64)>,
    settled_at_s: Option<f64>,
    hook: HookMotion,
    // State: displacement at step j, velocity at j − 1/2, friction at j − 1.
    displacement_m: Vec<f64>,
    velocity_m_s: Vec<f64>,
    friction_n: Vec<f64>,
    segment_force_n: Vec<f64>,
    coefficients: NodeCoefficients,
    /// The well has no walk anywhere, so the contact force needs no square root.
    planar: bool,
    /// The contact force includes the helix's wall contact (`friction.buckling_contact`).
    helix: bool,
    /// The CPU runs AVX2: the sweep is compiled for it as well (same results, wider vectors).
    wide_simd: bool,
    recorder: Recorder,
    audit: Option<Box<EnergyAudit>>,
    initial: StaticState,
    diverged_at_s: Option<f64>,
}

/// Why a run stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum RunError {
    Diverged { time_s: f64 },
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Diverged { time_s } => write!(
                f,
                "the solution became non-finite at t = {time_s:.4} s: reduce the time step (numerics.dt)"
            ),
        }
    }
}

impl Simulation {
    /// Set up a run from a validated case.
    pub fn new(case: &Case) -> Simulation {
        let model = StringModel::new(case);
        let initial = initial_state(case, &model);
        let choice = choose_time_step(case, &model, &initial);
        Self::with_state(case, model, initial, choice)
    }

    fn with_state(
        case: &Case,
        model: StringModel,
        initial: StaticState,
        choice: StepChoice,
    ) -> Simulation {
        let n = model.n_nodes();
        let dt = choice.dt_s;
        let coefficients = NodeCoefficients::new(
            &model,
            dt,
            case.friction.slip_displacement_m,
            &spring_normal_n(&model, &initial),
        );
        let helix = model.has_helix_contact();
        let planar = model.walk_factor.iter().all(|&w| w == 0.0);
        let drives = case
            .oscillators
            .iter()
            .map(|o| Drive {
                node: model.node_at(o.md_m),
                amplitude_n: o.amplitude_n,
                frequency_hz: o.frequency_hz,
                start_time_s: o.start_time_s,
                waveform: o.waveform.clone(),
            })
            .collect();
        let (w0, w1) = case.analysis_window_s();
        let window_steps = ((w0 / dt).round() as u64, (w1 / dt).round() as u64);
        // Settling moves the window on only when it ends with the run.
        let settle = case
            .numerics
            .settle
            .filter(|_| window_steps.1 >= choice.n_steps)
            .map(|s| {
                let max_steps = ((s.max_duration_s / dt).round() as u64).max(choice.n_steps);
                (s.tolerance, max_steps)
            });
        let probe_nodes: Vec<usize> = case
            .numerics
            .probe_md_m
            .iter()
            .map(|&md| model.node_at(md))
            .collect();
        // The chosen times within the run, and always the last step (the end state).
        let last_step = choice.n_steps - 1;
        let snapshot_steps: Vec<u64> = case
            .numerics
            .snapshot_times_s
            .iter()
            .map(|&t| (t / dt).round() as u64)
            .filter(|&s| s <= choice.n_steps)
            .map(|s| s.min(last_step))
            .chain(std::iter::once(last_step))
            .collect();
        let record_every = ((case.numerics.record_interval_s / dt).round() as u64).max(1);
        let recorder = Recorder::new(
            n,
            dt,
            choice.n_steps,
            (w0, w1.min(choice.n_steps as f64 * dt)),
            record_every,
            probe_nodes,
            snapshot_steps,
            // The mean cycle at the first working tool's frequency.
            case.oscillators
                .iter()
                .find(|o| o.amplitude_n > 0.0)
                .map(|o| {
                    recorder::Cycle::new(o.frequency_hz, o.start_time_s, record_every as f64 * dt)
                }),
        );
        Simulation {
            transition: case.friction.transition,
            inv_slip_m: 1.0 / case.friction.slip_displacement_m,
            hook: case.operation.hook.clone(),
            wob: case.operation.wob.clone(),
            drives,
            dt_s: dt,
            n_steps: choice.n_steps,
            step: 0,
            window_mid_step: (window_steps.0 + window_steps.1) / 2,
            window_steps,
            settle,
            settled_at_s: None,
            displacement_m: initial.displacement_m.clone(),
            velocity_m_s: vec![0.0; n],
            friction_n: initial.friction_n.clone(),
            segment_force_n: initial.segment_force_n.clone(),
            coefficients,
            planar,
            helix,
            wide_simd: wide_simd_available(),
            recorder,
            audit: None,
            diverged_at_s: None,
            initial,
            model,
        }
    }

    pub fn model(&self) -> &StringModel {
        &self.model
    }
    pub fn initial(&self) -> &StaticState {
        &self.initial
    }
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }
    pub fn total_steps(&self) -> u64 {
        self.n_steps
    }
    pub fn steps_done(&self) -> u64 {
        self.step
    }
    pub fn is_done(&self) -> bool {
        self.step >= self.n_steps || self.diverged_at_s.is_some()
    }
    /// Displacement at the current step j and velocity at j − 1/2 of every node.
    pub fn state(&self) -> (&[f64], &[f64]) {
        (&self.displacement_m, &self.velocity_m_s)
    }

    /// Friction force of every node (positive up) after the last step.
    pub fn friction_n(&self) -> &[f64] {
        &self.friction_n
    }

    /// Keep an energy account of every step from now on (slower; for checks and tests).
    pub fn enable_energy_audit(&mut self) {
        let strain = self.strain_energy_j(&self.displacement_m);
        let kinetic = kinetic_energy_j(&self.model.mass_kg, &self.velocity_m_s);
        self.audit = Some(Box::new(EnergyAudit {
            kinetic_start_j: kinetic,
            strain_start_j: strain,
            kinetic_end_j: kinetic,
            strain_end_j: strain,
            ..Default::default()
        }));
    }

    /// The energy account so far, if enabled.
    pub fn energy_audit(&self) -> Option<&EnergyAudit> {
        self.audit.as_deref()
    }

    /// Strain energy of the segments at displacement `u`.
    pub fn strain_energy_j(&self, u: &[f64]) -> f64 {
        let k = &self.model.segment_stiffness_n_per_m;
        (0..k.len())
            .map(|s| 0.5 * k[s] * (u[s + 1] - u[s]).powi(2))
            .sum()
    }

    pub fn error(&self) -> Option<RunError> {
        self.diverged_at_s
            .map(|time_s| RunError::Diverged { time_s })
    }

    /// Run up to `max_steps` more steps; returns true when the run is complete.
    pub fn advance(&mut self, max_steps: u64) -> bool {
        let end = self.step.saturating_add(max_steps).min(self.n_steps);
        match self.transition {
            FrictionTransition::Parabolic {
                critical_velocity_m_s,
            } => self.run_until(
                end,
                Parabolic {
                    inv_critical_velocity: 1.0 / critical_velocity_m_s,
                },
            ),
            FrictionTransition::Exponential {
                critical_velocity_m_s,
            } => self.run_until(
                end,
                Exponential {
                    inv_critical_velocity: 1.0 / critical_velocity_m_s,
                },
            ),
        }
        self.is_done()
    }

    /// Run to the end.
    pub fn run(mut self) -> Result<RunOutput, RunError> {
        while !self.advance(u64::MAX) {}
        self.finish()
    }

    /// The recorded results of a completed run.
    pub fn finish(self) -> Result<RunOutput, RunError> {
        if let Some(e) = self.error() {
            return Err(e);
        }
        let (settled, hook_advance_m) = self.settled();
        let mut out = self.recorder.finish(
            &self.model,
            &self.initial,
            self.n_steps,
            settled,
            self.settled_at_s,
            hook_advance_m,
        );
        let m = &self.model;
        let lockup_angle = crate::statics::buckling::LOCKUP_MIN_INCLINATION_DEG.to_radians();
        let inclined = |i: usize| m.inclination_rad[i] > lockup_angle;
        let margin = |axial: &[f64], pick: &dyn Fn(usize) -> bool| {
            recorder::buckling_margin(&m.helical_n, axial, &m.md_m, pick)
        };
        let d = &mut out.digest;
        d.lockup = margin(&out.axial_force_mean_n, &inclined);
        d.lockup_envelope = margin(&out.axial_force_min_n, &inclined);
        d.vertical_buckling = margin(&out.axial_force_mean_n, &|i| !inclined(i));
        d.vertical_buckling_envelope = margin(&out.axial_force_min_n, &|i| !inclined(i));
        Ok(out)
    }

    /// Whether the window has settled (see `case::Settle`), and the hook's advance over it.
    fn settled(&self) -> (bool, f64) {
        let (t0, t1) = (
            self.window_steps.0 as f64 * self.dt_s,
            self.window_steps.1.min(self.n_steps) as f64 * self.dt_s,
        );
        let hook_advance = self.hook.position_m(t1) - self.hook.position_m(t0);
        let tolerance = self
            .settle
            .map_or(crate::case::default_settle_tolerance(), |s| s.0);
        (self.recorder.window_settled(tolerance), hook_advance)
    }

    /// At the end of the planned steps: stop if settled (or out of time), else go on by half a
    /// window and move the window with it.
    fn settle_or_extend(&mut self) {
        let Some((_, max_steps)) = self.settle else {
            return;
        };
        if self.settled().0 {
            self.settled_at_s = Some(self.step as f64 * self.dt_s);
            return;
        }
        let half = self.window_steps.1 - self.window_mid_step;
        if half == 0 || self.n_steps + half > max_steps {
            return;
        }
        self.n_steps += half;
        self.window_steps = (self.window_mid_step, self.n_steps);
        self.window_mid_step = self.window_steps.0 + half;
        self.recorder.extend(self.n_steps);
    }

    fn run_until<L: TransitionLaw>(&mut self, end: u64, law: L) {
        while self.step < end && self.diverged_at_s.is_none() {
            let in_window = self.step >= self.window_steps.0 && self.step < self.window_steps.1;
            if in_window {
                self.step_once::<L, true>(law);
            } else {
                self.step_once::<L, false>(law);
            }
        }
    }

    /// Add step j's work and dissipation to the audit. Forces at j act over the centred
    /// displacement Δt·(v^{j−1/2} + v^{j+1/2})/2: the inertial part then telescopes into the
    /// change of ½·m·v² at half steps, and the elastic part into the change of the
    /// scheme's strain energy ½·Σ k·e^{j}·e^{j+1}, so the account closes to round-off.
    fn account_energy(&mut self, t: f64, wob: f64, hook_load_n: f64) {
        let dt = self.dt_s;
        let m = &self.model;
        let n = m.n_nodes();
        let mut a = self.audit.take().expect("audit on");
        let v_new = &self.velocity_m_s;
        let disp = |i: usize| 0.5 * dt * (a.velocity_before[i] + v_new[i]);
        for i in 0..n {
            let d = disp(i);
            a.gravity_work_j += m.axial_weight_n[i] * d;
            a.friction_work_j += self.friction_n[i] * d;
            a.viscous_work_j += m.viscous_n_s_per_m[i] * (v_new[i] + m.annular_velocity_m_s[i]) * d;
        }
        a.hook_work_j += -hook_load_n * disp(0);
        a.bit_work_j += -wob * disp(n - 1);
        for drive in &self.drives {
            a.oscillator_work_j += drive.force_n(t) * disp(drive.node);
        }
        a.kinetic_end_j = kinetic_energy_j(&m.mass_kg, v_new);
        // Leapfrog's own strain energy between steps j and j+1: ½·Σ k·e^j·e^{j+1}, with the
        // extension e^j taken from u^{j+1} − Δt·v^{j+1/2}. With it the balance is exact.
        let u = &self.displacement_m;
        let k = &m.segment_stiffness_n_per_m;
        a.strain_end_j = (0..n - 1)
            .map(|s| {
                let e1 = u[s + 1] - u[s];
                let e0 = e1 - dt * (v_new[s + 1] - v_new[s]);
                0.5 * k[s] * e0 * e1
            })
            .sum();
        self.audit = Some(a);
    }

    /// One step j → j+1. `ACCUMULATE` adds this step to the window averages.
    #[inline(never)]
    fn step_once<L: TransitionLaw, const ACCUMULATE: bool>(&mut self, law: L) {
        let dt = self.dt_s;
        let t = self.step as f64 * dt;
        let n = self.model.n_nodes();
        let bit = n - 1;
        let m = &self.model;
        let wob = self.wob.force_n(t);
        if self.step == self.window_steps.0 {
            self.recorder.note_window_start(self.displacement_m[bit]);
        }
        if self.step == self.window_mid_step && self.step > self.window_steps.0 {
            self.recorder.split_window(self.displacement_m[bit]);
        }

        // Segment forces from u^j.
        {
            let u = &self.displacement_m[..n];
            let k = &m.segment_stiffness_n_per_m[..n - 1];
            let seg = &mut self.segment_force_n[..n - 1];
            for s in 0..n - 1 {
                seg[s] = k[s] * (u[s + 1] - u[s]);
            }
        }

        // Hook boundary (Eq. 12): node 0 follows the hook; its reaction is the hook load.
        let u0_next = self.hook.position_m(t + dt);
        let v0_next = (u0_next - self.displacement_m[0]) / dt;
        let hook_load_n = {
            let v0 = self.velocity_m_s[0];
            let tn = self.segment_force_n[0];
            let normal = m.normal_force_n(0, tn);
            let mu = law.mu(m.mu_static[0], m.mu_dynamic[0], v0.abs());
            let fs = mu * normal;
            let ks = m.mu_static[0] * normal * self.inv_slip_m;
            let f = (self.friction_n[0] + ks * dt * v0).max(-fs).min(fs);
            self.friction_n[0] = f;
            if ACCUMULATE {
                // The hook node is outside the sweep; its window sums are kept here.
                let w = &mut self.recorder.window;
                w.friction_sum_n[0] += f;
                w.normal_sum_n[0] += normal;
                w.axial_sum_n[0] += tn;
                w.axial_min_n[0] = w.axial_min_n[0].min(tn);
                w.axial_max_n[0] = w.axial_max_n[0].max(tn);
                w.friction_work_j[0] += f * v0 * dt;
            }
            let accel = (v0_next - v0) / dt;
            self.segment_force_n[0] + self.coefficients.steady_force_n[0]
                - f
                - m.viscous_n_s_per_m[0] * v0_next
                - m.mass_kg[0] * accel
        };

        let recording = self.recorder.wants(self.step);
        if recording {
            self.recorder.record(
                self.step,
                hook_load_n,
                wob,
                m,
                &self.displacement_m,
                &self.velocity_m_s,
                &self.segment_force_n,
            );
            if !hook_load_n.is_finite() {
                self.diverged_at_s = Some(t);
                return;
            }
        }

        if let Some(a) = self.audit.as_mut() {
            a.velocity_before.clear();
            a.velocity_before.extend_from_slice(&self.velocity_m_s);
        }

        // Interior nodes, then the bit: Iwan friction (Eq. 7) and the velocity/position update.
        {
            let c = &self.coefficients;
            let seg = &self.segment_force_n[..n - 1];
            let below_bit = [-wob];
            let interior = 1..bit;
            let sweeps: [(std::ops::Range<usize>, &[f64], &[f64]); 2] = [
                (interior.clone(), &seg[..bit - 1], &seg[1..bit]),
                (bit..n, &seg[bit - 1..bit], &below_bit[..]),
            ];
            for (range, above, below) in sweeps {
                let r = range.clone();
                let w = &mut self.recorder.window;
                let slices = Sweep {
                    above,
                    below,
                    lateral_weight_n: &m.lateral_weight_n[r.clone()],
                    build: &m.build_factor[r.clone()],
                    walk: &m.walk_factor[r.clone()],
                    mu_static: &m.mu_static[r.clone()],
                    mu_dynamic: &m.mu_dynamic[r.clone()],
                    spring_per_normal: &c.spring_per_normal[r.clone()],
                    keep: &c.keep[r.clone()],
                    gain: &c.gain[r.clone()],
                    steady_force_n: &c.steady_force_n[r.clone()],
                    helical_n: &m.helical_n[r.clone()],
                    helix_coefficient: &c.helix_coefficient[r.clone()],
                    spring_normal_cap_n: &c.spring_normal_cap_n[r.clone()],
                    dt,
                    u: &mut self.displacement_m[r.clone()],
                    v: &mut self.velocity_m_s[r.clone()],
                    friction: &mut self.friction_n[r.clone()],
                    friction_sum: &mut w.friction_sum_n[r.clone()],
                    normal_sum: &mut w.normal_sum_n[r.clone()],
                    axial_sum: &mut w.axial_sum_n[r.clone()],
                    axial_min: &mut w.axial_min_n[r.clone()],
                    axial_max: &mut w.axial_max_n[r.clone()],
                    friction_work: &mut w.friction_work_j[r],
                };
                sweep_dispatch::<L, ACCUMULATE>(
                    law,
                    self.planar,
                    self.helix,
                    self.wide_simd,
                    slices,
                );
            }
        }

        // Oscillators (Eq. 13): a point force at the tool's node. The update is linear in the
        // force, so adding its share after the sweep equals including it in the sweep.
        for d in &self.drives {
            let ff = d.force_n(t);
            if ff != 0.0 {
                let dv = ff * self.coefficients.gain[d.node];
                self.velocity_m_s[d.node] += dv;
                self.displacement_m[d.node] += dt * dv;
                if ACCUMULATE {
                    self.recorder.window.oscillator_work_j += ff * self.velocity_m_s[d.node] * dt;
                }
            }
        }

        self.displacement_m[0] = u0_next;
        self.velocity_m_s[0] = v0_next;
        if self.audit.is_some() {
            self.account_energy(t, wob, hook_load_n);
        }
        if recording {
            self.recorder.record_friction(
                self.step,
                &self.model,
                &self.friction_n,
                &self.segment_force_n,
                wob,
            );
        }
        if ACCUMULATE {
            self.recorder.window.steps += 1;
            let w = &mut self.recorder.window;
            let (bit_m, hook_m) = (self.displacement_m[bit], self.displacement_m[0]);
            w.speed_fit.add(t + dt, bit_m, hook_m);
            self.recorder.since_first_window.add(t + dt, bit_m, hook_m);
            w.hook_load_sum_n += hook_load_n;
            w.hook_load_min_n = w.hook_load_min_n.min(hook_load_n);
            w.hook_load_max_n = w.hook_load_max_n.max(hook_load_n);
        }
        self.step += 1;
        if self.step == self.n_steps {
            self.recorder.final_state(&self.displacement_m);
            self.settle_or_extend();
        }
    }
}

/// Per-node constants of the update, folded once so the sweep multiplies instead of divides.
#[derive(Clone, Debug)]
struct NodeCoefficients {
    /// μ_s·Δt/x_s: times N and v gives the friction spring's increment k_s·Δu.
    spring_per_normal: Vec<f64>,
    /// m/(m + c·Δt) and Δt/(m + c·Δt): v^{j+1/2} = keep·v^{j−1/2} + gain·force, with the
    /// viscous drag taken at the new velocity.
    keep: Vec<f64>,
    gain: Vec<f64>,
    /// Weight along the hole minus the return flow's steady drag.
    steady_force_n: Vec<f64>,
    /// With buckling contact: r·ℓ/(4EI) (zero without), and the contact force up to which
    /// the friction spring stiffens (the one the time step was chosen for, with its margin):
    /// past it the spring keeps that stiffness, so a helix pressing harder cannot make the
    /// explicit step unstable; only the tiny elastic travel x_s grows there.
    helix_coefficient: Vec<f64>,
    spring_normal_cap_n: Vec<f64>,
}

impl NodeCoefficients {
    fn new(m: &StringModel, dt: f64, slip_m: f64, initial_normal_n: &[f64]) -> NodeCoefficients {
        let n = m.n_nodes();
        let helix = m.has_helix_contact();
        let damped = |i: usize| m.mass_kg[i] + m.viscous_n_s_per_m[i] * dt;
        NodeCoefficients {
            spring_per_normal: (0..n).map(|i| m.mu_static[i] * dt / slip_m).collect(),
            keep: (0..n).map(|i| m.mass_kg[i] / damped(i)).collect(),
            gain: (0..n).map(|i| dt / damped(i)).collect(),
            steady_force_n: (0..n).map(|i| m.steady_axial_force_n(i)).collect(),
            helix_coefficient: if helix {
                m.helix_contact_per_n2.clone()
            } else {
                vec![0.0; n]
            },
            spring_normal_cap_n: initial_normal_n
                .iter()
                .map(|nf| CONTACT_FORCE_MARGIN * nf)
                .collect(),
        }
    }
}

/// The slices one sweep over a run of nodes works on, all of the same length.
struct Sweep<'a> {
    above: &'a [f64],
    below: &'a [f64],
    lateral_weight_n: &'a [f64],
    build: &'a [f64],
    walk: &'a [f64],
    mu_static: &'a [f64],
    mu_dynamic: &'a [f64],
    spring_per_normal: &'a [f64],
    keep: &'a [f64],
    gain: &'a [f64],
    steady_force_n: &'a [f64],
    helical_n: &'a [f64],
    helix_coefficient: &'a [f64],
    spring_normal_cap_n: &'a [f64],
    dt: f64,
    u: &'a mut [f64],
    v: &'a mut [f64],
    friction: &'a mut [f64],
    friction_sum: &'a mut [f64],
    normal_sum: &'a mut [f64],
    axial_sum: &'a mut [f64],
    axial_min: &'a mut [f64],
    axial_max: &'a mut [f64],
    friction_work: &'a mut [f64],
}

fn wide_simd_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[inline(always)]
fn sweep_dispatch<L: TransitionLaw, const ACCUMULATE: bool>(
    law: L,
    planar: bool,
    helix: bool,
    wide: bool,
    s: Sweep,
) {
    #[cfg(target_arch = "x86_64")]
    if wide {
        // SAFETY: AVX2 support was checked at run time (`wide_simd_available`).
        unsafe {
            match (planar, helix) {
                (true, false) => sweep_avx2::<L, ACCUMULATE, true, false>(law, s),
                (false, false) => sweep_avx2::<L, ACCUMULATE, false, false>(law, s),
                (true, true) => sweep_avx2::<L, ACCUMULATE, true, true>(law, s),
                (false, true) => sweep_avx2::<L, ACCUMULATE, false, true>(law, s),
            }
        }
        return;
    }
    let _ = wide;
    match (planar, helix) {
        (true, false) => sweep::<L, ACCUMULATE, true, false>(law, s),
        (false, false) => sweep::<L, ACCUMULATE, false, false>(law, s),
        (true, true) => sweep::<L, ACCUMULATE, true, true>(law, s),
        (false, true) => sweep::<L, ACCUMULATE, false, true>(law, s),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn sweep_avx2<
    L: TransitionLaw,
    const ACCUMULATE: bool,
    const PLANAR: bool,
    const HELIX: bool,
>(
    law: L,
    s: Sweep,
) {
    sweep::<L, ACCUMULATE, PLANAR, HELIX>(law, s)
}

/// x clipped to ±limit (limit ≥ 0). Comparisons and selects rather than f64::min/max: the
/// NaN and signed-zero rules of those cost several instructions each in WebAssembly, and a
/// NaN here stops the run anyway.
#[inline(always)]
fn clip(x: f64, limit: f64) -> f64 {
    let lower = if x < -limit { -limit } else { x };
    if lower > limit {
        limit
    } else {
        lower
    }
}

/// `string::normal_force`, with the square root left out where the well has no walk.
#[inline(always)]
fn contact_force<const PLANAR: bool, const HELIX: bool>(
    lateral_weight_n: f64,
    build: f64,
    walk: f64,
    helical_n: f64,
    helix_coefficient: f64,
    tension_n: f64,
) -> f64 {
    let soft = if PLANAR {
        (lateral_weight_n - tension_n * build).abs()
    } else {
        crate::string::normal_force(lateral_weight_n, build, walk, tension_n)
    };
    if HELIX {
        // `StringModel::helix_contact_n`, as a select so the loop stays vectorised.
        let helix = helix_coefficient * tension_n * tension_n;
        soft + if -tension_n > helical_n { helix } else { 0.0 }
    } else {
        soft
    }
}

/// The inner loop: contact force from the node's axial force, μ(v), the Iwan element clipped
/// to ±μN, then the leapfrog update. Branch-free so that it vectorises; no floating-point
/// contraction, so every instruction set gives the same bits.
#[inline(always)]
fn sweep<L: TransitionLaw, const ACCUMULATE: bool, const PLANAR: bool, const HELIX: bool>(
    law: L,
    s: Sweep,
) {
    let len = s.u.len();
    let (above, below) = (&s.above[..len], &s.below[..len]);
    let (lat, build, walk) = (&s.lateral_weight_n[..len], &s.build[..len], &s.walk[..len]);
    let (mu_s, mu_d) = (&s.mu_static[..len], &s.mu_dynamic[..len]);
    let (kpn, keep, gain) = (&s.spring_per_normal[..len], &s.keep[..len], &s.gain[..len]);
    let steady = &s.steady_force_n[..len];
    let (helical, helix_c, cap) = (
        &s.helical_n[..len],
        &s.helix_coefficient[..len],
        &s.spring_normal_cap_n[..len],
    );
    let (v, fr) = (&mut s.v[..len], &mut s.friction[..len]);
    let (fsum, nsum) = (&mut s.friction_sum[..len], &mut s.normal_sum[..len]);
    let asum = &mut s.axial_sum[..len];
    let (amin, amax, work) = (
        &mut s.axial_min[..len],
        &mut s.axial_max[..len],
        &mut s.friction_work[..len],
    );
    let u = s.u;
    let dt = s.dt;
    for i in 0..len {
        let tn = 0.5 * (above[i] + below[i]);
        let normal =
            contact_force::<PLANAR, HELIX>(lat[i], build[i], walk[i], helical[i], helix_c[i], tn);
        let vi = v[i];
        let fs = law.mu(mu_s[i], mu_d[i], vi.abs()) * normal;
        let spring_normal = if HELIX && normal > cap[i] {
            cap[i]
        } else {
            normal
        };
        let f = clip(fr[i] + kpn[i] * spring_normal * vi, fs);
        fr[i] = f;
        let force = below[i] - above[i] + steady[i] - f;
        let v_new = keep[i] * vi + gain[i] * force;
        v[i] = v_new;
        u[i] += dt * v_new;
    }
    // The window sums in a second, simpler pass over the same nodes: folded into the loop
    // above they keep it from vectorising, which made window steps about three times dearer.
    if ACCUMULATE {
        for i in 0..len {
            let tn = 0.5 * (above[i] + below[i]);
            let normal = contact_force::<PLANAR, HELIX>(
                lat[i], build[i], walk[i], helical[i], helix_c[i], tn,
            );
            let f = fr[i];
            fsum[i] += f;
            nsum[i] += normal;
            asum[i] += tn;
            amin[i] = if tn < amin[i] { tn } else { amin[i] };
            amax[i] = if tn > amax[i] { tn } else { amax[i] };
            work[i] += f * v[i] * dt;
        }
    }
}

fn kinetic_energy_j(mass_kg: &[f64], v: &[f64]) -> f64 {
    mass_kg.iter().zip(v).map(|(m, v)| 0.5 * m * v * v).sum()
}

/// Where the energy of a run went: work done on the string by gravity, the hook, the bit and
/// the oscillators, against the change of its kinetic and strain energy and what friction
/// (including the Iwan springs' stored part) and viscous drag took.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct EnergyAudit {
    pub kinetic_start_j: f64,
    pub strain_start_j: f64,
    pub kinetic_end_j: f64,
    pub strain_end_j: f64,
    pub gravity_work_j: f64,
    pub hook_work_j: f64,
    pub bit_work_j: f64,
    pub oscillator_work_j: f64,
    pub friction_work_j: f64,
    pub viscous_work_j: f64,
    #[serde(skip)]
    velocity_before: Vec<f64>,
}

impl EnergyAudit {
    /// Work in minus (energy gained plus energy dissipated): zero for an exact balance.
    pub fn imbalance_j(&self) -> f64 {
        let work =
            self.gravity_work_j + self.hook_work_j + self.bit_work_j + self.oscillator_work_j;
        let gained =
            (self.kinetic_end_j - self.kinetic_start_j) + (self.strain_end_j - self.strain_start_j);
        work - gained - self.friction_work_j - self.viscous_work_j
    }

    /// The scale the imbalance is judged against: the largest single term.
    pub fn scale_j(&self) -> f64 {
        [
            self.gravity_work_j,
            self.hook_work_j,
            self.bit_work_j,
            self.oscillator_work_j,
            self.friction_work_j,
            self.viscous_work_j,
            self.kinetic_end_j - self.kinetic_start_j,
            self.strain_end_j - self.strain_start_j,
        ]
        .iter()
        .fold(0.0, |m, x| m.max(x.abs()))
    }
}
