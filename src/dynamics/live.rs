//! Live mode: a run that never ends and keeps its state while the driller changes the tools,
//! the hook speed and the weight on bit. It drives the same time step as an ordinary run
//! (`kernel.rs`), so with no change its hook load is that run's to the bit; what it records is
//! bounded (samples taken away by the caller, and per-node averages), so it can run for hours.
//!
//! How a change acts (each at the next time step, on the state as it is):
//! - a tool's amplitude: the force's envelope steps to the new value; its phase runs on;
//! - a tool's frequency: the phase is kept continuous (the force does not jump), the rate changes;
//! - tools off: their force is zero; switched on again they resume with the phase they would
//!   have had (a tool's clock never stops);
//! - hook speed (ROP): the hook goes on from where it is at the new speed (its position does not
//!   jump, its velocity steps);
//! - WOB: the force of the rock on the bit (Eq. 14) steps to the new value.

use super::friction::{Exponential, Parabolic, TransitionLaw};
use super::recorder::{node_force, Recorder, RecorderSetup};
use super::{RunError, Simulation};
use crate::case::{Case, FieldError, FrictionTransition, HookMotion, WobSchedule};
use crate::string::StringModel;

/// The hook's path after a change of speed is a straight line from the present position, kept
/// as a two-point table this long; it is re-anchored (same speed) before it runs out.
const HOOK_SPAN_S: f64 = 1.0e5;

/// Largest accepted settings: beyond any real tool or rig, and still resolved by the time step.
pub const MAX_AMPLITUDE_N: f64 = 1.0e6;
pub const MAX_FREQUENCY_HZ: f64 = 100.0;
pub const MAX_HOOK_SPEED_M_S: f64 = 0.1;
pub const MAX_WOB_N: f64 = 1.0e6;

/// What a tool is set to (the drive's own amplitude is zero while the tools are off).
#[derive(Clone, Debug, PartialEq)]
pub struct ToolSetting {
    pub md_m: f64,
    pub amplitude_n: f64,
    pub frequency_hz: f64,
}

/// The samples taken since the last `take_samples`: one per sample interval, each summing up
/// the steps in it. SI throughout.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LiveSamples {
    /// End of each sample interval, s.
    pub time_s: Vec<f64>,
    /// Hook load over the interval: least, greatest and mean, N.
    pub hook_load_min_n: Vec<f64>,
    pub hook_load_max_n: Vec<f64>,
    pub hook_load_mean_n: Vec<f64>,
    /// The WOB the rock applies (the setting), N.
    pub wob_set_n: Vec<f64>,
    /// Compression of the string's lowest segment (the load a sub just above the bit would
    /// read), least and greatest over the interval, N.
    pub wob_bit_min_n: Vec<f64>,
    pub wob_bit_max_n: Vec<f64>,
    /// ∫ F_f ds over the string at the interval's end (friction positive up), N.
    pub string_friction_n: Vec<f64>,
    /// ∫ F_f ds / ∫ N ds over the string at the interval's end.
    pub friction_coefficient: Vec<f64>,
    /// Bit and hook displacement since the start, m (positive down).
    pub bit_position_m: Vec<f64>,
    pub hook_position_m: Vec<f64>,
}

impl LiveSamples {
    pub fn len(&self) -> usize {
        self.time_s.len()
    }
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }
}

/// Sums of the sample interval in progress.
#[derive(Clone, Copy, Debug)]
struct Interval {
    steps: u64,
    hook_min: f64,
    hook_max: f64,
    hook_sum: f64,
    bit_min: f64,
    bit_max: f64,
}

impl Interval {
    const EMPTY: Interval = Interval {
        steps: 0,
        hook_min: f64::INFINITY,
        hook_max: f64::NEG_INFINITY,
        hook_sum: 0.0,
        bit_min: f64::INFINITY,
        bit_max: f64::NEG_INFINITY,
    };
}

/// A live run. Create it from a validated case; `advance` it; change it between advances.
pub struct LiveRun {
    sim: Simulation,
    tools: Vec<ToolSetting>,
    tools_on: bool,
    hook_speed_m_s: f64,
    /// The hook follows a line this run laid (after a change of speed), anchored then.
    anchored: bool,
    hook_anchor_s: f64,
    wob_n: f64,
    sample_every: u64,
    interval: Interval,
    samples: LiveSamples,
    hook_load_n: f64,
    /// Per-node friction and contact force, averaged over the last `profile_time_s` (an
    /// exponential average updated at every sample), for the friction along the string.
    profile_friction_n: Vec<f64>,
    profile_normal_n: Vec<f64>,
    profile_time_s: f64,
    profile_weight: f64,
    segment_force_n: Vec<f64>,
    initial_bit_m: f64,
    diverged_at_s: Option<f64>,
}

/// The sample interval the page's tracks need: 10 ms resolves a tool's cycle up to 50 Hz as a
/// band of least and greatest, and is a hundred samples per simulated second.
pub const SAMPLE_INTERVAL_S: f64 = 0.01;

impl LiveRun {
    /// A live run of `case` (validated by the caller). Its hook speed and WOB are taken as
    /// constant from their values at the start where the case gives tables.
    pub fn new(case: &Case) -> LiveRun {
        let mut sim = Simulation::new(case);
        let n = sim.model.n_nodes();
        // An ordinary run's recorder keeps every sample until the end: here it is never asked
        // for one (only step 0 is a multiple of u64::MAX), and the window never opens.
        sim.recorder = Recorder::new(RecorderSetup {
            n_nodes: n,
            dt_s: sim.dt_s,
            n_steps: 0,
            window_s: (f64::INFINITY, f64::INFINITY),
            record_every: u64::MAX,
            probe_nodes: Vec::new(),
            snapshot_steps: Vec::new(),
            cycle: None,
        });
        sim.n_steps = u64::MAX;
        sim.window_steps = (u64::MAX, u64::MAX);
        sim.window_mid_step = u64::MAX;
        sim.settle = None;
        let hook_speed_m_s = match &case.operation.hook {
            HookMotion::ConstantSpeed { speed_m_per_s } => *speed_m_per_s,
            h @ HookMotion::Table { .. } => {
                // The table's speed at the start, over the first time step.
                (h.position_m(sim.dt_s) - h.position_m(0.0)) / sim.dt_s
            }
        };
        let wob_n = case.operation.wob.force_n(0.0);
        let tools = case
            .oscillators
            .iter()
            .map(|o| ToolSetting {
                md_m: o.md_m,
                amplitude_n: o.amplitude_n,
                frequency_hz: o.frequency_hz,
            })
            .collect();
        let sample_every = ((SAMPLE_INTERVAL_S / sim.dt_s).round() as u64).max(1);
        let initial_bit_m = sim.displacement_m[n - 1];
        let table_hook = matches!(case.operation.hook, HookMotion::Table { .. });
        let mut live = LiveRun {
            tools,
            tools_on: true,
            hook_speed_m_s,
            anchored: false,
            hook_anchor_s: 0.0,
            wob_n,
            sample_every,
            interval: Interval::EMPTY,
            samples: LiveSamples::default(),
            hook_load_n: f64::NAN,
            profile_friction_n: sim.friction_n.to_vec(),
            profile_normal_n: vec![0.0; n],
            profile_time_s: 1.0,
            profile_weight: 0.0,
            segment_force_n: vec![0.0; n.saturating_sub(1)],
            initial_bit_m,
            diverged_at_s: None,
            sim,
        };
        if matches!(case.operation.wob, WobSchedule::Table { .. }) {
            live.sim.wob = WobSchedule::Constant { force_n: wob_n };
        }
        if table_hook {
            // A table ends (and the hook would stop there): live, the hook keeps its speed.
            live.anchor_hook();
        }
        live
    }

    pub fn model(&self) -> &StringModel {
        &self.sim.model
    }
    pub fn dt_s(&self) -> f64 {
        self.sim.dt_s
    }
    /// Simulated time, s (the start of the next step).
    pub fn time_s(&self) -> f64 {
        self.sim.step as f64 * self.sim.dt_s
    }
    pub fn steps_done(&self) -> u64 {
        self.sim.step
    }
    /// The steps in one sample interval.
    pub fn sample_every(&self) -> u64 {
        self.sample_every
    }
    /// The hook load of the last step, N (NaN before the first).
    pub fn hook_load_n(&self) -> f64 {
        self.hook_load_n
    }
    pub fn tools(&self) -> &[ToolSetting] {
        &self.tools
    }
    pub fn tools_on(&self) -> bool {
        self.tools_on
    }
    pub fn hook_speed_m_s(&self) -> f64 {
        self.hook_speed_m_s
    }
    pub fn wob_n(&self) -> f64 {
        self.wob_n
    }
    /// Displacement at the current step and velocity at the half step before, of every node.
    pub fn state(&self) -> (&[f64], &[f64]) {
        self.sim.state()
    }
    pub fn error(&self) -> Option<RunError> {
        self.diverged_at_s
            .map(|time_s| RunError::Diverged { time_s })
    }

    /// The time an axial wave takes from the tool nearest the hook to the hook, s (None
    /// without tools): ∫ ds / √(E/ρ) over the segments above it.
    pub fn hook_travel_time_s(&self) -> Option<f64> {
        let m = &self.sim.model;
        self.sim
            .drives
            .iter()
            .map(|d| {
                (0..d.node)
                    .map(|s| (m.md_m[s + 1] - m.md_m[s]) / m.segment_wave_speed_m_s[s])
                    .sum::<f64>()
            })
            .min_by(f64::total_cmp)
    }

    /// Each tool's force at the start of the next step, N (zero while the tools are off).
    pub fn tool_forces_n(&self) -> Vec<f64> {
        let t = self.time_s();
        self.sim.drives.iter().map(|d| d.force_n(t)).collect()
    }

    /// Set tool `index` (every tool when None) to an amplitude and a frequency.
    pub fn set_tool(
        &mut self,
        index: Option<usize>,
        amplitude_n: f64,
        frequency_hz: f64,
    ) -> Result<(), Vec<FieldError>> {
        if !(0.0..=MAX_AMPLITUDE_N).contains(&amplitude_n) {
            return Err(range_error(
                "amplitude_n",
                amplitude_n,
                0.0,
                MAX_AMPLITUDE_N,
            ));
        }
        if !(frequency_hz > 0.0 && frequency_hz <= MAX_FREQUENCY_HZ) {
            return Err(range_error(
                "frequency_hz",
                frequency_hz,
                0.0,
                MAX_FREQUENCY_HZ,
            ));
        }
        let count = self.tools.len();
        let range = match index {
            None => 0..count,
            Some(i) if i < count => i..i + 1,
            Some(i) => {
                return Err(vec![FieldError::new(
                    "tool",
                    format!("there is no tool {i}: the case has {count}"),
                )])
            }
        };
        let t = self.time_s();
        for k in range {
            self.tools[k].amplitude_n = amplitude_n;
            self.tools[k].frequency_hz = frequency_hz;
            let d = &mut self.sim.drives[k];
            if t > d.start_time_s && d.frequency_hz != frequency_hz {
                // The same phase now at the new rate: the force does not jump.
                let cycles = (t - d.start_time_s) * d.frequency_hz;
                let phase = cycles - cycles.floor();
                d.start_time_s = t - phase / frequency_hz;
            }
            d.frequency_hz = frequency_hz;
            d.amplitude_n = if self.tools_on { amplitude_n } else { 0.0 };
        }
        Ok(())
    }

    /// Switch every tool on (at its set amplitude) or off.
    pub fn set_tools_on(&mut self, on: bool) {
        self.tools_on = on;
        for (d, s) in self.sim.drives.iter_mut().zip(&self.tools) {
            d.amplitude_n = if on { s.amplitude_n } else { 0.0 };
        }
    }

    /// The hook goes on from where it is at `speed_m_s` (positive down).
    pub fn set_hook_speed(&mut self, speed_m_s: f64) -> Result<(), Vec<FieldError>> {
        if !(-MAX_HOOK_SPEED_M_S..=MAX_HOOK_SPEED_M_S).contains(&speed_m_s) {
            return Err(range_error(
                "hook_speed_m_s",
                speed_m_s,
                -MAX_HOOK_SPEED_M_S,
                MAX_HOOK_SPEED_M_S,
            ));
        }
        self.hook_speed_m_s = speed_m_s;
        self.anchor_hook();
        Ok(())
    }

    /// The rock's force on the bit from the next step.
    pub fn set_wob(&mut self, wob_n: f64) -> Result<(), Vec<FieldError>> {
        if !(0.0..=MAX_WOB_N).contains(&wob_n) {
            return Err(range_error("wob_n", wob_n, 0.0, MAX_WOB_N));
        }
        self.wob_n = wob_n;
        self.sim.wob = WobSchedule::Constant { force_n: wob_n };
        Ok(())
    }

    /// The hook's path from now: a line from its present position at the set speed.
    fn anchor_hook(&mut self) {
        let t = self.time_s();
        let p = self.sim.displacement_m[0];
        self.hook_anchor_s = t;
        self.anchored = true;
        self.sim.hook = HookMotion::Table {
            time_s: vec![t, t + HOOK_SPAN_S],
            position_m: vec![p, p + self.hook_speed_m_s * HOOK_SPAN_S],
        };
    }

    /// Run `steps` more steps. Stops early (and returns the error) if the solution became
    /// non-finite.
    pub fn advance(&mut self, steps: u64) -> Result<(), RunError> {
        if let Some(e) = self.error() {
            return Err(e);
        }
        match self.sim.transition {
            FrictionTransition::Parabolic {
                critical_velocity_m_s,
            } => self.run_steps(
                steps,
                Parabolic {
                    inv_critical_velocity: 1.0 / critical_velocity_m_s,
                },
            ),
            FrictionTransition::Exponential {
                critical_velocity_m_s,
            } => self.run_steps(
                steps,
                Exponential {
                    inv_critical_velocity: 1.0 / critical_velocity_m_s,
                },
            ),
        }
        self.error().map_or(Ok(()), Err)
    }

    /// Run on by (at least) `seconds` of simulated time, in whole steps.
    pub fn advance_time(&mut self, seconds: f64) -> Result<(), RunError> {
        let steps = (seconds / self.sim.dt_s).ceil().max(0.0);
        self.advance(steps.min(u64::MAX as f64) as u64)
    }

    fn run_steps<L: TransitionLaw>(&mut self, steps: u64, law: L) {
        let n = self.sim.model.n_nodes();
        let bit = n - 1;
        for _ in 0..steps {
            if self.anchored && self.time_s() - self.hook_anchor_s > 0.5 * HOOK_SPAN_S {
                self.anchor_hook();
            }
            let sim = &mut self.sim;
            let m = &sim.model;
            let dt = sim.dt_s;
            // What the hook load needs from before the step (as `Simulation::hook_node` has it).
            let k = &m.segment_stiffness_n_per_m;
            let top_segment_n = k[0] * (sim.displacement_m[1] - sim.displacement_m[0]);
            let v0 = sim.velocity_m_s[0];
            let bit_segment_n =
                k[bit - 1] * (sim.displacement_m[bit] - sim.displacement_m[bit - 1]);
            let t = sim.step as f64 * dt;
            let sampling = (sim.step + 1).is_multiple_of(self.sample_every);
            if sampling {
                let u = &sim.displacement_m;
                for (s, f) in self.segment_force_n.iter_mut().enumerate() {
                    *f = k[s] * (u[s + 1] - u[s]);
                }
            }
            let wob = sim.wob.force_n(t);
            sim.step_once::<L, false>(law);
            // The hook load of the step, in the order of `Simulation::hook_node`'s own sum so that
            // it is the same number to the bit.
            let m = &sim.model;
            let f0 = sim.friction_n[0];
            let v0_next = sim.velocity_m_s[0];
            let accel = (v0_next - v0) / dt;
            let hook_load_n = top_segment_n + m.steady_axial_force_n(0)
                - f0
                - m.viscous_n_s_per_m[0] * v0_next
                - m.mass_kg[0] * accel;
            self.hook_load_n = hook_load_n;
            if !hook_load_n.is_finite() {
                self.diverged_at_s = Some(t);
                return;
            }
            let iv = &mut self.interval;
            iv.steps += 1;
            iv.hook_min = iv.hook_min.min(hook_load_n);
            iv.hook_max = iv.hook_max.max(hook_load_n);
            iv.hook_sum += hook_load_n;
            let compression = -bit_segment_n;
            iv.bit_min = iv.bit_min.min(compression);
            iv.bit_max = iv.bit_max.max(compression);
            if sampling {
                self.take_sample(wob);
            }
        }
    }

    /// Close the sample interval: its hook-load band, the bit's load, the string's friction,
    /// and the friction profile's running average.
    fn take_sample(&mut self, wob: f64) {
        let sim = &self.sim;
        let m = &sim.model;
        let n = m.n_nodes();
        let iv = std::mem::replace(&mut self.interval, Interval::EMPTY);
        let interval_s = iv.steps as f64 * sim.dt_s;
        // The exponential average's weight for this sample, the first ones counting fully
        // until the average spans its time.
        self.profile_weight = (self.profile_weight + interval_s).min(self.profile_time_s);
        let alpha = interval_s / self.profile_weight.max(interval_s);
        let (mut friction_sum, mut normal_sum) = (0.0, 0.0);
        for i in 0..n {
            let f = sim.friction_n[i];
            let normal = m.normal_force_n(i, node_force(&self.segment_force_n, i, wob));
            friction_sum += f;
            normal_sum += normal;
            self.profile_friction_n[i] += alpha * (f - self.profile_friction_n[i]);
            self.profile_normal_n[i] += alpha * (normal - self.profile_normal_n[i]);
        }
        let s = &mut self.samples;
        s.time_s.push(sim.step as f64 * sim.dt_s);
        s.hook_load_min_n.push(iv.hook_min);
        s.hook_load_max_n.push(iv.hook_max);
        s.hook_load_mean_n
            .push(iv.hook_sum / iv.steps.max(1) as f64);
        s.wob_set_n.push(wob);
        s.wob_bit_min_n.push(iv.bit_min);
        s.wob_bit_max_n.push(iv.bit_max);
        s.string_friction_n.push(friction_sum);
        s.friction_coefficient.push(if normal_sum > 0.0 {
            friction_sum / normal_sum
        } else {
            0.0
        });
        s.bit_position_m
            .push(sim.displacement_m[n - 1] - self.initial_bit_m);
        s.hook_position_m.push(sim.displacement_m[0]);
    }

    /// The samples since the last call (the run keeps none once they are taken).
    pub fn take_samples(&mut self) -> LiveSamples {
        std::mem::take(&mut self.samples)
    }

    /// The friction along the string averaged over about the last second: per MD bin of at
    /// most `max_bins`, the bin's MD (middle) and F̄_f / N̄ (the Fig. 14 coefficient, signed:
    /// positive where friction acts up).
    pub fn friction_profile(&self, max_bins: usize) -> (Vec<f64>, Vec<f64>) {
        let m = &self.sim.model;
        let n = m.n_nodes();
        let bins = max_bins.clamp(1, n);
        let mut md = Vec::with_capacity(bins);
        let mut mu = Vec::with_capacity(bins);
        for b in 0..bins {
            let (lo, hi) = (b * n / bins, ((b + 1) * n / bins).max(b * n / bins + 1));
            let f: f64 = self.profile_friction_n[lo..hi].iter().sum();
            let normal: f64 = self.profile_normal_n[lo..hi].iter().sum();
            md.push(0.5 * (m.md_m[lo] + m.md_m[hi - 1]));
            mu.push(if normal > 0.0 { f / normal } else { 0.0 });
        }
        (md, mu)
    }
}

/// A setting out of its range, as the one-element list the setters return.
fn range_error(field: &str, value: f64, lo: f64, hi: f64) -> Vec<FieldError> {
    vec![FieldError::new(
        field,
        format!("must be between {lo} and {hi} (SI), got {value}"),
    )]
}
