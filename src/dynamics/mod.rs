//! The explicit finite-difference solver of Eq. 9 with Iwan friction (Eq. 7), the hook boundary
//! (Eq. 12), oscillator point forces (Eq. 13) and the WOB at the bit (Eq. 14).
//!
//! Central differences in time written in their staggered (leapfrog) form: velocities live at
//! half steps, v^{j+1/2} = v^{j−1/2} + Δt·a^j, u^{j+1} = u^j + Δt·v^{j+1/2}, which is the same
//! scheme as Eq. 9. The viscous term uses the new velocity (as Eq. 9 does with U^{j+1}), which
//! keeps it unconditionally stable.
//!
//! Files: `setup.rs` (the initial state, the time step and the checks before a run), this file
//! (a run's life: set up, advance in chunks, settle, finish), `kernel/` (the time step itself:
//! stepping, coefficients, the sweep), `simd/` (vectors of f64 lanes, the vector path, and the
//! solver's only `unsafe`), `friction.rs` (the transition laws), `recorder.rs` (what a run
//! keeps), `audit.rs` (the energy account).

// Raw pointers and intrinsics live in `simd` alone, behind a safe interface.
#![deny(unsafe_code)]

mod audit;
pub mod batch_means;
pub mod friction;
mod kernel;
pub mod live;
mod recorder;
mod setup;
#[allow(unsafe_code)]
mod simd;
pub mod space_time;

pub use audit::EnergyAudit;
pub use space_time::SpaceTime;

use setup::spring_normal_n;

pub use recorder::{BucklingMargin, Cycle, ProbeSeries, RunDigest, RunOutput, Snapshot};
pub use setup::{
    breakout_hook_load_n, choose_time_step, estimated_bytes, initial_state,
    initial_state_and_start, initial_state_from, validate, validate_with_limits, RunLimits, Start,
    StepChoice, CONTACT_FORCE_MARGIN, NATIVE_LIMITS, PAGE_LIMITS,
};

use crate::case::{Case, FrictionTransition, HookMotion, Waveform, WobSchedule};
use crate::statics::StaticState;
use crate::string::{NodeArray, StringModel};
use friction::{Exponential, Parabolic, TransitionLaw};
use kernel::NodeCoefficients;
use recorder::{Recorder, RecorderSetup};
pub use simd::VectorPath;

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
    /// Settling stops at the end of the transient (`stop_when_stationary`).
    stationary_is_enough: bool,
    hook: HookMotion,
    // State: displacement at step j, velocity at j − 1/2, friction at j − 1.
    displacement_m: NodeArray,
    velocity_m_s: NodeArray,
    friction_n: NodeArray,
    segment_force_n: Vec<f64>,
    coefficients: NodeCoefficients,
    /// The contact force includes the helix's wall contact (`friction.buckling_contact`).
    helix: bool,
    /// The widest vectors of the CPU: the sweep is compiled for each (same results).
    simd: VectorPath,
    recorder: Recorder,
    /// None for a run read only for its digest (`digest_only`).
    space_time: Option<space_time::SpaceTimeRecorder>,
    /// What the space-time map reads, kept on its sample steps (its states judge each
    /// friction element with the velocity the step used).
    map_inputs: kernel::MapInputs,
    audit: Option<Box<EnergyAudit>>,
    initial: StaticState,
    /// Which static state the run started from, and the hook load that breaks the string out
    /// from rest (None where the state at μ_s runs away).
    start: (Start, Option<f64>),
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
        Self::starting(case, Start::BreakingOut)
    }

    /// Set up a run that starts from the first static state from `first` on that does not
    /// run away (`setup::initial_state_from`).
    pub fn starting(case: &Case, first: Start) -> Simulation {
        Self::starting_mobilised(case, first, 0.0)
    }

    /// [`Simulation::starting`], `Start::Mobilised` at friction coefficient `mobilised_mu`.
    pub fn starting_mobilised(case: &Case, first: Start, mobilised_mu: f64) -> Simulation {
        let model = StringModel::new(case);
        let (initial, start) = setup::initial_state_mobilised(case, &model, first, mobilised_mu);
        let choice = choose_time_step(case, &model, &initial);
        let breakout = match start {
            Start::BreakingOut => initial
                .locked_up_at_md_m
                .is_none()
                .then_some(initial.hook_load_n),
            _ => breakout_hook_load_n(case, &model),
        };
        let mut sim = Self::with_state(case, model, initial, choice);
        sim.start = (start, breakout);
        sim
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
        let recorder = Recorder::new(RecorderSetup {
            n_nodes: n,
            dt_s: dt,
            n_steps: choice.n_steps,
            window_s: (w0, w1.min(choice.n_steps as f64 * dt)),
            record_every,
            probe_nodes,
            snapshot_steps,
            // The mean cycle at the first working tool's frequency.
            cycle: case
                .oscillators
                .iter()
                .find(|o| o.amplitude_n > 0.0)
                .map(|o| {
                    recorder::Cycle::new(o.frequency_hz, o.start_time_s, record_every as f64 * dt)
                }),
        });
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
            stationary_is_enough: false,
            displacement_m: NodeArray::from_slice(&initial.displacement_m),
            velocity_m_s: NodeArray::filled(n, 0.0),
            friction_n: NodeArray::from_slice(&initial.friction_n),
            segment_force_n: initial.segment_force_n.clone(),
            coefficients,
            helix,
            simd: VectorPath::detect(),
            recorder,
            space_time: Some(
                space_time::SpaceTimeRecorder::new(&model.md_m, choice.n_steps / record_every + 1)
                    .with_window(
                        choice.n_steps / record_every + 1,
                        record_every as f64 * dt,
                        space_time::window_frequency_hz(&case.oscillators),
                    ),
            ),
            map_inputs: kernel::MapInputs::new(n),
            audit: None,
            diverged_at_s: None,
            start: (Start::BreakingOut, Some(initial.hook_load_n)),
            initial,
            model,
        }
    }

    /// The run for its digest alone (a study's): without the space-time map, the animation's
    /// frames, the series, probes and snapshots, which only look on: a tenth to a third less
    /// work and megabytes less memory, the same digest. Its output has empty series.
    /// A settling run that stops once past its transient, however well its means are known:
    /// for a limit search, which fits a line through several runs and so pools their scatter
    /// (`study::limit_fit`) instead of lengthening each.
    pub fn stop_when_stationary(mut self) -> Simulation {
        self.stationary_is_enough = true;
        self
    }

    pub fn digest_only(mut self) -> Simulation {
        self.space_time = None;
        self.recorder.keep_digest_only();
        self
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
    /// The vector instructions the time step runs on.
    pub fn vector_path(&self) -> VectorPath {
        self.simd
    }

    /// Run the time step on narrower vectors than the CPU's widest (to compare the paths, in
    /// tests and the benchmark). A path the CPU lacks is refused: it returns false.
    pub fn use_vector_path(&mut self, path: VectorPath) -> bool {
        if path.available() {
            self.simd = path;
        }
        self.simd == path
    }

    pub fn friction_n(&self) -> &[f64] {
        &self.friction_n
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
        let (verdict, hook_advance_m) = self.window_verdict();
        let space_time = self
            .space_time
            .map(space_time::SpaceTimeRecorder::finish)
            .unwrap_or_default();
        let mut out = self.recorder.finish(
            &self.model,
            &self.initial,
            self.n_steps,
            verdict,
            self.settled_at_s,
            hook_advance_m,
        );
        let m = &self.model;
        let lockup_angle = crate::string::buckling::LOCKUP_MIN_INCLINATION_DEG.to_radians();
        let inclined = |i: usize| m.inclination_rad[i] > lockup_angle;
        let margin = |axial: &[f64], pick: &dyn Fn(usize) -> bool| {
            recorder::buckling_margin(&m.helical_n, axial, &m.md_m, pick)
        };
        out.space_time = space_time;
        let d = &mut out.digest;
        d.lockup = margin(&out.axial_force_mean_n, &inclined);
        d.lockup_envelope = margin(&out.axial_force_min_n, &inclined);
        d.vertical_buckling = margin(&out.axial_force_mean_n, &|i| !inclined(i));
        d.vertical_buckling_envelope = margin(&out.axial_force_min_n, &|i| !inclined(i));
        (d.start, d.breakout_hook_load_n) = self.start;
        Ok(out)
    }

    /// How the window fares against `case::Settle`, and the hook's advance over it.
    fn window_verdict(&self) -> (recorder::WindowVerdict, f64) {
        let (t0, t1) = (
            self.window_steps.0 as f64 * self.dt_s,
            self.window_steps.1.min(self.n_steps) as f64 * self.dt_s,
        );
        let hook_advance = self.hook.position_m(t1) - self.hook.position_m(t0);
        let tolerance = self
            .settle
            .map_or(crate::case::default_settle_tolerance(), |s| s.0);
        (self.recorder.window_verdict(tolerance), hook_advance)
    }

    /// At the end of the planned steps: stop once settled with its mean known within the
    /// tolerance (or out of time), else go on by half a window and move the window with it.
    fn settle_or_extend(&mut self) {
        let Some((_, max_steps)) = self.settle else {
            return;
        };
        let verdict = self.window_verdict().0;
        if verdict.settled() && (verdict.precise || self.stationary_is_enough) {
            self.settled_at_s = Some(self.step as f64 * self.dt_s);
            return;
        }
        let (start, end) = self.window_steps;
        if verdict.settled() {
            // Past the transient, the mean not yet known well enough: grow the window, so
            // that its standard error falls as 1/√length.
            let length = end - start;
            if length == 0 || self.n_steps + length > max_steps {
                return;
            }
            self.n_steps += length;
            self.window_steps = (start, self.n_steps);
            self.window_mid_step = end;
            self.recorder.grow(self.n_steps);
            return;
        }
        // Still in its transient: move the window on by half, dropping the older half.
        let half = end - self.window_mid_step;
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
}
