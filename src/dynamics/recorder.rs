//! Bounded-memory recording: decimated time series at the hook and probe depths, snapshots along
//! MD at chosen times, and per-node sums over the analysis window. Never every node every step.

use super::batch_means::{self, Batch, MeanEstimate};
use crate::statics::StaticState;
use crate::string::NodeBlocks;
use crate::string::StringModel;
use serde::Serialize;

#[derive(Clone, Debug, Serialize)]
pub struct ProbeSeries {
    pub md_m: f64,
    /// Displacement since the start of the run, positive down.
    pub displacement_m: Vec<f64>,
    pub velocity_m_s: Vec<f64>,
    /// Mobilised friction coefficient F_f/N (signed: positive when friction acts up).
    pub friction_coefficient: Vec<f64>,
    pub axial_force_n: Vec<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Snapshot {
    pub time_s: f64,
    pub axial_force_n: Vec<f64>,
    pub contact_force_n_per_m: Vec<f64>,
    pub displacement_m: Vec<f64>,
    pub velocity_m_s: Vec<f64>,
    pub friction_coefficient: Vec<f64>,
}

/// Sums over the analysis window, filled by the time loop.
#[derive(Clone, Debug)]
pub struct WindowSums {
    pub steps: u64,
    pub hook_load_sum_n: f64,
    pub hook_load_min_n: f64,
    pub hook_load_max_n: f64,
    /// Per node, in blocks for the sweep (the fields below): the sums of the friction force,
    /// the contact force and the axial force, the axial force's extremes, and the friction's
    /// work.
    pub nodes: NodeBlocks,
    pub oscillator_work_j: f64,
    pub speed_fit: SpeedFit,
    /// The mean cycle at the tools' frequency: the segment forces (bin-major: one whole copy of
    /// the segment forces per phase bin, so each recorded step adds one contiguous slice), the
    /// WOB and the hook load summed into phase bins at the recorded steps, with the count of
    /// each bin. Transients that do not repeat with the tools average out, so the cycle's
    /// amplitude converges with the grid where the window's extremes do not.
    pub cycle_segment_sum_n: Vec<f64>,
    pub cycle_wob_sum_n: Vec<f64>,
    pub cycle_hook_sum_n: Vec<f64>,
    pub cycle_count: Vec<u64>,
    /// The window in consecutive batches of `batch_steps` steps, closed as they fill, and
    /// the one filling now: the standard errors of the window's means (`batch_means`).
    pub batches: Vec<Batch>,
    pub open_batch: Batch,
    pub batch_steps: u64,
    /// The string's friction summed over nodes and steps when the open batch began.
    friction_total_at_open_n: f64,
    open_speed_fit: SpeedFit,
}

/// The scalar results of a run: what a summary and its warnings need, small enough to pass
/// between workers.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Default, Serialize, serde::Deserialize, PartialEq)]
pub struct RunDigest {
    pub dt_s: f64,
    pub n_steps: u64,
    pub n_nodes: usize,
    pub analysis_window_s: (f64, f64),
    pub static_hook_load_n: f64,
    pub mean_hook_load_n: f64,
    pub min_hook_load_n: f64,
    pub max_hook_load_n: f64,
    /// ∫ F̄_f ds over the string.
    pub string_friction_n: f64,
    /// ∫ N̄ ds over the string.
    pub string_contact_n: f64,
    pub string_avg_friction_coefficient: f64,
    /// Work of friction and of the oscillators over the window.
    pub friction_work_j: f64,
    pub oscillator_work_j: f64,
    pub bit_advance_m: f64,
    /// Largest static compression where the hole is curved, as (MD, force), if any.
    pub build_compression: Option<(f64, f64)>,
    /// Largest alternating axial force amplitude (max − min)/2 over the window, and where.
    pub peak_alternating_force_n: f64,
    pub peak_alternating_md_m: f64,
    /// Largest alternating axial stress amplitude over the window (force amplitude / steel area).
    pub peak_alternating_stress_pa: f64,
    /// The same of the mean cycle at the tools' frequency (`WindowSums::cycle_amplitudes_n`):
    /// the alternating load the tools impose cycle after cycle, which converges with the grid.
    /// The hook-load swing of that cycle is peak to peak. Zero without tools.
    pub peak_cycle_force_n: f64,
    pub peak_cycle_md_m: f64,
    pub peak_cycle_stress_pa: f64,
    pub hook_load_cycle_swing_n: f64,
    /// Mean hook load over the second half of the window minus that over the first half: far
    /// from zero when the run has not settled.
    pub hook_load_drift_n: f64,
    /// Standard error of that difference, from the batch means of each half: a drift well
    /// past it (`recorder::DRIFT_SIGMAS`) is a transient, not stick-slip.
    pub hook_load_drift_se_n: f64,
    /// Standard errors of the window's mean hook load and of the string's mean friction
    /// (`string_friction_n`), by batch means (`dynamics::batch_means`); infinite for a window
    /// too short to tell.
    pub mean_hook_load_se_n: f64,
    pub string_friction_se_n: f64,
    /// The mean hook load's 95 % interval (±2 standard errors) is within the settling
    /// tolerance: a settling run goes on until this holds too.
    pub means_within_tolerance: bool,
    /// Which static state the run started from (`dynamics::Start`).
    pub start: super::Start,
    /// The hook load that starts the string sliding from rest: the static state at μ_s
    /// (Eq. 8), a question apart from whether it keeps sliding. None where that state runs
    /// away (it cannot break out from rest at all).
    pub breakout_hook_load_n: Option<f64>,
    /// The halves of the window agree and the bit follows the hook (`case::Settle`), judged
    /// for every run; with settling on, the time it happened.
    pub settled: bool,
    pub settled_at_s: Option<f64>,
    /// How long the run lasted (longer than asked when it went on to settle).
    pub duration_s: f64,
    /// Hook advance over the analysis window.
    pub hook_advance_m: f64,
    /// Least-squares speeds of the bit and the hook (m/s) over the analysis window of a settled
    /// run, or from the start of the first window to the end of an unsettled one.
    pub bit_speed_m_s: f64,
    pub hook_speed_m_s: f64,
    /// Standard error of the bit's speed from the window's batch speeds: the bit advances in
    /// bursts while the string sticks and slips.
    #[serde(default)]
    pub bit_speed_se_m_s: f64,
    /// The smallest margin of the compression to the helical buckling load, in hole inclined
    /// more than `string::buckling::LOCKUP_MIN_INCLINATION_DEG` (lock-up) and in the
    /// near-vertical hole above (vertical buckling), on the window means and on the most
    /// compressed instant. None where the string has no such hole.
    pub lockup: Option<BucklingMargin>,
    pub lockup_envelope: Option<BucklingMargin>,
    pub vertical_buckling: Option<BucklingMargin>,
    pub vertical_buckling_envelope: Option<BucklingMargin>,
}

/// Σt, Σt², Σu_bit, Σt·u_bit, Σu_hook, Σt·u_hook over some steps: least-squares speeds of the
/// bit and the hook, which stick-slip bursts do not throw off the way the displacements at the
/// two ends of the span are.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpeedFit {
    steps: u64,
    sums: [f64; 6],
}

impl SpeedFit {
    /// Add one step's bit and hook positions.
    #[inline]
    pub fn add(&mut self, t_s: f64, bit_m: f64, hook_m: f64) {
        let f = &mut self.sums;
        self.steps += 1;
        f[0] += t_s;
        f[1] += t_s * t_s;
        f[2] += bit_m;
        f[3] += t_s * bit_m;
        f[4] += hook_m;
        f[5] += t_s * hook_m;
    }

    fn merged(mut self, other: &SpeedFit) -> SpeedFit {
        self.steps += other.steps;
        for (a, b) in self.sums.iter_mut().zip(&other.sums) {
            *a += b;
        }
        self
    }

    /// Least-squares speeds (bit, hook) over the steps added, m/s.
    pub fn speeds_m_s(&self) -> (f64, f64) {
        let n = self.steps as f64;
        let f = &self.sums;
        let denominator = n * f[1] - f[0] * f[0];
        if self.steps < 2 || denominator <= 0.0 {
            return (0.0, 0.0);
        }
        (
            (n * f[3] - f[0] * f[2]) / denominator,
            (n * f[5] - f[0] * f[4]) / denominator,
        )
    }
}

/// Helical load minus compression (N; negative when buckled) at the node where it is least.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct BucklingMargin {
    pub margin_n: f64,
    pub md_m: f64,
}

/// The smallest helical-load margin over the nodes `include` selects.
pub fn buckling_margin(
    helical_n: &[f64],
    axial_n: &[f64],
    md_m: &[f64],
    include: impl Fn(usize) -> bool,
) -> Option<BucklingMargin> {
    let mut best: Option<BucklingMargin> = None;
    for i in 0..helical_n.len().min(axial_n.len()) {
        if !include(i) || !axial_n[i].is_finite() {
            continue;
        }
        let m = helical_n[i] + axial_n[i];
        if best.is_none_or(|b| m < b.margin_n) {
            best = Some(BucklingMargin {
                margin_n: m,
                md_m: md_m[i],
            });
        }
    }
    best
}

/// Everything a run produces.
#[derive(Clone, Debug, Serialize)]
pub struct RunOutput {
    pub digest: RunDigest,
    pub time_s: Vec<f64>,
    pub hook_load_n: Vec<f64>,
    pub wob_n: Vec<f64>,
    pub probes: Vec<ProbeSeries>,
    pub snapshots: Vec<Snapshot>,
    pub md_m: Vec<f64>,
    /// Window time-averages per node, per metre of string.
    pub mean_friction_n_per_m: Vec<f64>,
    pub mean_contact_n_per_m: Vec<f64>,
    /// F̄_f / N̄ per node (Fig. 14).
    pub avg_friction_coefficient: Vec<f64>,
    /// Window mean, minimum and maximum of the axial force at each node.
    pub axial_force_mean_n: Vec<f64>,
    pub axial_force_min_n: Vec<f64>,
    pub axial_force_max_n: Vec<f64>,
    /// Half the peak-to-peak of each node's mean cycle at the tools' frequency (empty without
    /// tools): the alternating force for fatigue.
    pub axial_force_cycle_amplitude_n: Vec<f64>,
    pub static_axial_force_n: Vec<f64>,
    pub static_contact_n_per_m: Vec<f64>,
    /// Where the string sticks: each MD bin's state and velocity over time.
    pub space_time: super::SpaceTime,
}

pub struct Recorder {
    n_nodes: usize,
    dt_s: f64,
    /// Whether the series, probes and snapshots are kept (not for a run read only for its
    /// digest: `keep_digest_only`).
    series: bool,
    record_every: u64,
    window_s: (f64, f64),
    probe_nodes: Vec<usize>,
    /// Snapshot steps still to take, in increasing order.
    snapshot_steps: Vec<u64>,
    next_snapshot: usize,
    time_s: Vec<f64>,
    hook_load_n: Vec<f64>,
    wob_n: Vec<f64>,
    probes: Vec<ProbeSeries>,
    snapshots: Vec<Snapshot>,
    initial_displacement_m: Vec<f64>,
    /// Bit displacement at the start of the window's first half and of its current half.
    first_half_bit_start_m: Option<f64>,
    current_half_bit_start_m: Option<f64>,
    bit_end_m: f64,
    /// Sums over the current half of the analysis window (the time loop adds to these) and
    /// over the half before it: the halves tell whether the run has settled, and a settling
    /// run moves its window on by dropping the older half.
    pub window: WindowSums,
    first_half: Option<WindowSums>,
    /// The bit and hook speed fit from the start of the first analysis window to the end of
    /// the run (the window may have moved on): the longest baseline against stick-slip.
    pub since_first_window: SpeedFit,
    /// The tools' cycle: frequency, start time and phase bins (None without tools).
    cycle: Option<Cycle>,
}

/// Whether a window's two halves show a sliding string past its transient, and how well its
/// mean hook load is known (`case::Settle`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WindowVerdict {
    /// The halves' mean hook loads agree within the tolerance, or within `DRIFT_SIGMAS`
    /// standard errors of their difference (stick-slip alone parts them by chance).
    pub stationary: bool,
    /// Over the window the bit moves at the hook's speed.
    pub follows: bool,
    /// The 95 % interval of the window's mean hook load (±2 standard errors) is within the
    /// tolerance of the scale.
    pub precise: bool,
    pub hook_load: MeanEstimate,
    pub drift_n: f64,
    pub drift_se_n: f64,
    /// The larger of the mean hook load and the string's mean friction: what the tolerance is
    /// a fraction of.
    pub scale_n: f64,
}

impl WindowVerdict {
    /// Past the transient and sliding with the hook: the means are the steady sliding values.
    pub fn settled(&self) -> bool {
        self.stationary && self.follows
    }
}

/// A difference of the halves beyond 3 standard errors is a drift: by chance it happens to a
/// stationary window 0.3 % of the time.
pub const DRIFT_SIGMAS: f64 = 3.0;

/// The cycle the mean-cycle sums fold time into.
#[derive(Clone, Copy, Debug)]
pub struct Cycle {
    pub frequency_hz: f64,
    pub start_time_s: f64,
    pub bins: usize,
}

impl Cycle {
    /// Phase bins for a tool of `frequency_hz` recorded every `record_interval_s`: 16, or
    /// fewer so that each bin still gets a sample per cycle or two.
    pub fn new(frequency_hz: f64, start_time_s: f64, record_interval_s: f64) -> Cycle {
        let samples_per_cycle = 1.0 / (frequency_hz * record_interval_s);
        Cycle {
            frequency_hz,
            start_time_s,
            bins: (samples_per_cycle / 2.0).floor().clamp(2.0, 16.0) as usize,
        }
    }
    fn bin(&self, t_s: f64) -> usize {
        let cycles = (t_s - self.start_time_s) * self.frequency_hz;
        (((cycles - cycles.floor()) * self.bins as f64) as usize).min(self.bins - 1)
    }
}

impl WindowSums {
    /// The fields of `nodes`.
    pub const FRICTION_SUM_N: usize = 0;
    pub const NORMAL_SUM_N: usize = 1;
    pub const AXIAL_SUM_N: usize = 2;
    pub const AXIAL_MIN_N: usize = 3;
    pub const AXIAL_MAX_N: usize = 4;
    pub const FRICTION_WORK_J: usize = 5;

    fn new(n_nodes: usize) -> WindowSums {
        WindowSums {
            steps: 0,
            hook_load_sum_n: 0.0,
            hook_load_min_n: f64::INFINITY,
            hook_load_max_n: f64::NEG_INFINITY,
            nodes: NodeBlocks::filled(n_nodes, &{
                let mut start = [0.0; 6];
                start[Self::AXIAL_MIN_N] = f64::INFINITY;
                start[Self::AXIAL_MAX_N] = f64::NEG_INFINITY;
                start
            }),
            oscillator_work_j: 0.0,
            speed_fit: SpeedFit::default(),
            cycle_segment_sum_n: Vec::new(),
            cycle_wob_sum_n: Vec::new(),
            cycle_hook_sum_n: Vec::new(),
            cycle_count: Vec::new(),
            batches: Vec::new(),
            open_batch: Batch::default(),
            batch_steps: u64::MAX,
            friction_total_at_open_n: 0.0,
            open_speed_fit: SpeedFit::default(),
        }
    }

    fn with_batches(mut self, batch_steps: u64) -> WindowSums {
        self.batch_steps = batch_steps.max(1);
        self
    }

    /// The end of a step in the window: its hook load into the open batch, which closes
    /// when full (after the sweep has added the step's friction to the node sums).
    #[inline]
    pub fn end_batch_step(&mut self, hook_load_n: f64, t_s: f64, bit_m: f64, hook_m: f64) {
        self.open_batch.steps += 1;
        self.open_batch.hook_load_sum_n += hook_load_n;
        self.open_speed_fit.add(t_s, bit_m, hook_m);
        if self.open_batch.steps >= self.batch_steps {
            self.close_batch();
        }
    }

    /// Close the open batch (if it has steps), taking its share of the string's friction.
    fn close_batch(&mut self) {
        if self.open_batch.steps == 0 {
            return;
        }
        let total = self.nodes.field(Self::FRICTION_SUM_N).sum::<f64>();
        self.open_batch.friction_sum_n = total - self.friction_total_at_open_n;
        self.friction_total_at_open_n = total;
        (
            self.open_batch.bit_speed_m_s,
            self.open_batch.hook_speed_m_s,
        ) = std::mem::take(&mut self.open_speed_fit).speeds_m_s();
        self.batches.push(std::mem::take(&mut self.open_batch));
    }

    /// The mean hook load and the string's mean friction with their standard errors.
    pub fn hook_load_estimate(&self) -> MeanEstimate {
        batch_means::estimate(&self.batches, Batch::hook_load_mean_n)
    }
    pub fn friction_estimate(&self) -> MeanEstimate {
        batch_means::estimate(&self.batches, Batch::friction_mean_n)
    }

    /// The closed batches and the open one as it stands.
    fn batches_so_far(&self) -> Vec<Batch> {
        let mut all = self.batches.clone();
        if self.open_batch.steps > 0 {
            let total = self.nodes.field(Self::FRICTION_SUM_N).sum::<f64>();
            let (bit_speed_m_s, hook_speed_m_s) = self.open_speed_fit.speeds_m_s();
            all.push(Batch {
                friction_sum_n: total - self.friction_total_at_open_n,
                bit_speed_m_s,
                hook_speed_m_s,
                ..self.open_batch
            });
        }
        all
    }

    fn with_cycle(mut self, bins: usize) -> WindowSums {
        let segments = self.nodes.len().saturating_sub(1);
        self.cycle_segment_sum_n = vec![0.0; segments * bins];
        self.cycle_wob_sum_n = vec![0.0; bins];
        self.cycle_hook_sum_n = vec![0.0; bins];
        self.cycle_count = vec![0; bins];
        self
    }

    /// Half the peak-to-peak of the mean cycle of each node's axial force (the mean of the
    /// segments either side, −WOB below the bit), and of the hook load. Empty (and 0) without
    /// a cycle, or when a phase bin is still empty.
    pub fn cycle_amplitudes_n(&self) -> (Vec<f64>, f64) {
        let bins = self.cycle_count.len();
        if bins == 0 || self.cycle_count.contains(&0) {
            return (Vec::new(), 0.0);
        }
        let segments = self.cycle_segment_sum_n.len() / bins;
        let nodes = segments + 1;
        let mut lo = vec![f64::INFINITY; nodes];
        let mut hi = vec![f64::NEG_INFINITY; nodes];
        for b in 0..bins {
            let c = self.cycle_count[b] as f64;
            let seg = &self.cycle_segment_sum_n[b * segments..(b + 1) * segments];
            for i in 0..nodes {
                let above = if i > 0 { seg[i - 1] } else { seg[0] };
                let below = if i < segments {
                    seg[i]
                } else {
                    -self.cycle_wob_sum_n[b]
                };
                let f = if i == 0 {
                    below / c
                } else {
                    0.5 * (above + below) / c
                };
                lo[i] = lo[i].min(f);
                hi[i] = hi[i].max(f);
            }
        }
        let force = lo.iter().zip(&hi).map(|(l, h)| 0.5 * (h - l)).collect();
        let hook = self
            .cycle_hook_sum_n
            .iter()
            .zip(&self.cycle_count)
            .map(|(s, c)| s / *c as f64)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
                (l.min(x), h.max(x))
            });
        (force, 0.5 * (hook.1 - hook.0))
    }

    /// Both halves as one window.
    fn merged(mut self, other: &WindowSums) -> WindowSums {
        self.steps += other.steps;
        self.hook_load_sum_n += other.hook_load_sum_n;
        self.hook_load_min_n = self.hook_load_min_n.min(other.hook_load_min_n);
        self.hook_load_max_n = self.hook_load_max_n.max(other.hook_load_max_n);
        let add = |a: &mut [f64], b: &[f64]| a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
        for sum in [
            Self::FRICTION_SUM_N,
            Self::NORMAL_SUM_N,
            Self::AXIAL_SUM_N,
            Self::FRICTION_WORK_J,
        ] {
            self.nodes.combine(&other.nodes, sum, |a, b| a + b);
        }
        self.nodes
            .combine(&other.nodes, Self::AXIAL_MIN_N, f64::min);
        self.nodes
            .combine(&other.nodes, Self::AXIAL_MAX_N, f64::max);
        self.oscillator_work_j += other.oscillator_work_j;
        self.speed_fit = self.speed_fit.merged(&other.speed_fit);
        add(&mut self.cycle_segment_sum_n, &other.cycle_segment_sum_n);
        add(&mut self.cycle_wob_sum_n, &other.cycle_wob_sum_n);
        add(&mut self.cycle_hook_sum_n, &other.cycle_hook_sum_n);
        for (a, b) in self.cycle_count.iter_mut().zip(&other.cycle_count) {
            *a += b;
        }
        self.batches.extend_from_slice(&other.batches);
        self
    }

    fn mean_hook_load_n(&self) -> f64 {
        self.hook_load_sum_n / self.steps.max(1) as f64
    }
}

/// What a recorder is asked to keep: the grid and steps, the analysis window, every how many
/// steps to sample, at which nodes and steps, and the mean cycle (with tools).
pub struct RecorderSetup {
    pub n_nodes: usize,
    pub dt_s: f64,
    pub n_steps: u64,
    pub window_s: (f64, f64),
    pub record_every: u64,
    pub probe_nodes: Vec<usize>,
    pub snapshot_steps: Vec<u64>,
    pub cycle: Option<Cycle>,
}

impl Recorder {
    pub fn new(setup: RecorderSetup) -> Recorder {
        let RecorderSetup {
            n_nodes,
            dt_s,
            n_steps,
            window_s,
            record_every,
            probe_nodes,
            mut snapshot_steps,
            cycle,
        } = setup;
        snapshot_steps.sort_unstable();
        snapshot_steps.dedup();
        let samples = (n_steps / record_every + 1) as usize;
        let series = || Vec::with_capacity(samples);
        Recorder {
            n_nodes,
            dt_s,
            series: true,
            record_every,
            window_s,
            probes: probe_nodes
                .iter()
                .map(|_| ProbeSeries {
                    md_m: 0.0,
                    displacement_m: series(),
                    velocity_m_s: series(),
                    friction_coefficient: series(),
                    axial_force_n: series(),
                })
                .collect(),
            probe_nodes,
            snapshots: Vec::with_capacity(snapshot_steps.len()),
            snapshot_steps,
            next_snapshot: 0,
            time_s: series(),
            hook_load_n: series(),
            wob_n: series(),
            initial_displacement_m: Vec::new(),
            first_half_bit_start_m: None,
            current_half_bit_start_m: None,
            bit_end_m: 0.0,
            window: WindowSums::new(n_nodes)
                .with_cycle(cycle.map_or(0, |c| c.bins))
                .with_batches(batch_means::batch_steps(
                    ((window_s.1 - window_s.0) / dt_s).round().max(0.0) as u64,
                )),
            first_half: None,
            since_first_window: SpeedFit::default(),
            cycle,
        }
    }

    #[inline]
    /// Whether step `step` adds to the time series (every `record_every` steps).
    pub fn is_series_step(&self, step: u64) -> bool {
        step.is_multiple_of(self.record_every)
    }

    /// Keep only what the digest needs: the window sums, the speed fits and the mean cycle,
    /// not the series, probes and snapshots (a study's run). The digest is the same.
    pub fn keep_digest_only(&mut self) {
        self.series = false;
        for v in [&mut self.time_s, &mut self.hook_load_n, &mut self.wob_n] {
            *v = Vec::new();
        }
        self.probes.clear();
        self.probe_nodes.clear();
    }

    /// Whether step `step` is one the recorder looks at (`record` then): a series step or a
    /// snapshot's. The run checks its hook load on these, whatever the recorder keeps.
    pub fn wants(&self, step: u64) -> bool {
        step.is_multiple_of(self.record_every)
            || self.snapshot_steps.get(self.next_snapshot) == Some(&step)
    }

    /// Whether `record` at step `step`, one it `wants`, reads the segment forces: always
    /// when the series are kept, else only for the mean cycle, in the window.
    pub fn reads_segment_forces(&self, step: u64) -> bool {
        self.series || self.cycle_takes(step)
    }

    /// Whether step `step` adds to the mean cycle: a series step in the window, with tools.
    fn cycle_takes(&self, step: u64) -> bool {
        let t_s = step as f64 * self.dt_s;
        self.cycle.is_some()
            && t_s >= self.window_s.0
            && t_s < self.window_s.1
            && step.is_multiple_of(self.record_every)
    }

    /// Record the friction coefficient F_f/N of step `step`, after the sweep has updated the
    /// friction with this step's contact force, so that both come from the same instant.
    pub fn record_friction(
        &mut self,
        step: u64,
        model: &StringModel,
        friction: &[f64],
        segment_force: &[f64],
        wob_n: f64,
    ) {
        if !self.series {
            return;
        }
        if step.is_multiple_of(self.record_every) {
            for (p, &node) in self.probes.iter_mut().zip(&self.probe_nodes) {
                let normal = model.normal_force_n(node, node_force(segment_force, node, wob_n));
                p.friction_coefficient.push(ratio(friction[node], normal));
            }
        }
        if let Some(snap) = self.snapshots.last_mut() {
            if snap.friction_coefficient.is_empty() && snap.time_s == step as f64 * self.dt_s {
                snap.friction_coefficient = (0..self.n_nodes)
                    .map(|i| {
                        let normal = model.normal_force_n(i, node_force(segment_force, i, wob_n));
                        ratio(friction[i], normal)
                    })
                    .collect();
            }
        }
    }

    /// Record the state at the start of step `step` (the friction coefficient follows in
    /// `record_friction`).
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &mut self,
        step: u64,
        hook_load_n: f64,
        wob_n: f64,
        model: &StringModel,
        u: &[f64],
        v: &[f64],
        segment_force: &[f64],
    ) {
        let t_s = step as f64 * self.dt_s;
        if let Some(cycle) = self.cycle {
            if self.cycle_takes(step) {
                let b = cycle.bin(t_s);
                let w = &mut self.window;
                w.cycle_count[b] += 1;
                w.cycle_hook_sum_n[b] += hook_load_n;
                w.cycle_wob_sum_n[b] += wob_n;
                let segments = segment_force.len();
                let row = &mut w.cycle_segment_sum_n[b * segments..(b + 1) * segments];
                for (sum, f) in row.iter_mut().zip(segment_force) {
                    *sum += f;
                }
            }
        }
        if !self.series {
            // Its snapshot steps still pass, so that the run checks its hook load on the
            // steps a full run does.
            if self.snapshot_steps.get(self.next_snapshot) == Some(&step) {
                self.next_snapshot += 1;
            }
            return;
        }
        if self.initial_displacement_m.is_empty() {
            self.initial_displacement_m = u.to_vec();
        }
        if step.is_multiple_of(self.record_every) {
            self.time_s.push(step as f64 * self.dt_s);
            self.hook_load_n.push(hook_load_n);
            self.wob_n.push(wob_n);
            for (p, &node) in self.probes.iter_mut().zip(&self.probe_nodes) {
                let tn = node_force(segment_force, node, wob_n);
                p.md_m = model.md_m[node];
                p.displacement_m
                    .push(u[node] - self.initial_displacement_m[node]);
                p.velocity_m_s.push(v[node]);
                p.axial_force_n.push(tn);
            }
        }
        if self.snapshot_steps.get(self.next_snapshot) == Some(&step) {
            self.next_snapshot += 1;
            self.snapshots.push(self.snapshot(
                step as f64 * self.dt_s,
                model,
                u,
                v,
                segment_force,
                wob_n,
            ));
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn snapshot(
        &self,
        time_s: f64,
        model: &StringModel,
        u: &[f64],
        v: &[f64],
        segment_force: &[f64],
        wob_n: f64,
    ) -> Snapshot {
        let n = self.n_nodes;
        let mut s = Snapshot {
            time_s,
            axial_force_n: Vec::with_capacity(n),
            contact_force_n_per_m: Vec::with_capacity(n),
            displacement_m: Vec::with_capacity(n),
            velocity_m_s: Vec::with_capacity(n),
            friction_coefficient: Vec::with_capacity(n),
        };
        for i in 0..n {
            let tn = node_force(segment_force, i, wob_n);
            let normal = model.normal_force_n(i, tn);
            s.axial_force_n.push(tn);
            s.contact_force_n_per_m.push(normal / model.tributary_m[i]);
            s.displacement_m
                .push(u[i] - self.initial_displacement_m.get(i).copied().unwrap_or(0.0));
            s.velocity_m_s.push(v[i]);
        }
        s
    }

    /// Called once after the last step, with the final state.
    pub fn final_state(&mut self, u: &[f64]) {
        self.bit_end_m = u[self.n_nodes - 1];
    }

    pub fn note_window_start(&mut self, bit_m: f64) {
        if self.current_half_bit_start_m.is_none() {
            self.current_half_bit_start_m = Some(bit_m);
        }
    }

    /// The current half of the window ends here (at the window's middle, or at the end of a
    /// settling run that goes on): it becomes the first half, and a new one starts.
    pub fn split_window(&mut self, bit_m: f64) {
        let fresh = WindowSums::new(self.n_nodes)
            .with_cycle(self.cycle.map_or(0, |c| c.bins))
            .with_batches(self.window.batch_steps);
        self.window.close_batch();
        self.first_half = Some(std::mem::replace(&mut self.window, fresh));
        self.first_half_bit_start_m = self.current_half_bit_start_m;
        self.current_half_bit_start_m = Some(bit_m);
    }

    /// A settling run goes on to `n_steps`: the window now ends there and starts at the middle
    /// of the old one; the end state is taken at the new last step.
    pub fn extend(&mut self, n_steps: u64) {
        let half_s = 0.5 * (self.window_s.1 - self.window_s.0);
        self.window_s = (self.window_s.0 + half_s, n_steps as f64 * self.dt_s);
        self.snapshot_steps.push(n_steps - 1);
    }

    /// A settling run past its transient whose mean is not yet known well enough goes on to
    /// `n_steps` with its window grown instead of moved: it keeps its start, the whole window
    /// so far becomes the first half (its batches merged in pairs, so that there stay 16 of
    /// twice the length: batch means with growing batches, Fishman's LBATCH) and the steps
    /// from here to `n_steps` the second.
    pub fn grow(&mut self, n_steps: u64) {
        if let Some(first) = self.first_half.take() {
            self.window.close_batch();
            let current = std::mem::replace(&mut self.window, WindowSums::new(0));
            let mut whole = first.merged(&current);
            whole.batches = batch_means::merge_pairs(&whole.batches);
            whole.batch_steps = current.batch_steps.saturating_mul(2);
            whole.friction_total_at_open_n = whole.nodes.field(WindowSums::FRICTION_SUM_N).sum();
            self.window = whole;
            self.current_half_bit_start_m = self.first_half_bit_start_m;
        }
        self.window_s = (self.window_s.0, n_steps as f64 * self.dt_s);
        self.snapshot_steps.push(n_steps - 1);
    }

    /// The settling test of `case::Settle` on the two halves of the window so far.
    pub fn window_verdict(&self, tolerance: f64) -> WindowVerdict {
        let Some(first) = &self.first_half else {
            return WindowVerdict::default();
        };
        let (early, late) = (first.batches_so_far(), self.window.batches_so_far());
        let estimate = |b: &[Batch]| batch_means::estimate(b, Batch::hook_load_mean_n);
        let (a, b) = (estimate(&early), estimate(&late));
        let both: Vec<Batch> = early.iter().chain(&late).copied().collect();
        let whole = estimate(&both);
        let friction = batch_means::estimate(&both, Batch::friction_mean_n).mean;
        let scale_n = a.mean.abs().max(b.mean.abs()).max(friction.abs()).max(1.0);
        let (bit, hook) = first.speed_fit.merged(&self.window.speed_fit).speeds_m_s();
        // The bit advances in bursts as the string sticks and slips: a lag within twice the
        // standard error of its batch speeds is the bursts', not a string still compressing.
        let bit_noise_m_s = 2.0 * batch_means::estimate(&both, |b| b.bit_speed_m_s).standard_error;
        let follows = (bit - hook).abs()
            <= crate::case::SETTLE_BIT_FOLLOW_FRACTION * hook.abs()
                + crate::case::SETTLE_STILL_SPEED_M_S
                + if bit_noise_m_s.is_finite() {
                    bit_noise_m_s
                } else {
                    0.0
                };
        let drift_n = b.mean - a.mean;
        // The halves' difference against its own noise, without the correlation widening: a
        // drift makes neighbouring batches alike, and widening for that would hide it.
        let drift_se_n = libm::hypot(a.plain_standard_error, b.plain_standard_error);
        WindowVerdict {
            stationary: drift_n.abs() <= tolerance * scale_n
                || drift_n.abs() <= DRIFT_SIGMAS * drift_se_n,
            follows,
            precise: 2.0 * whole.standard_error <= tolerance * scale_n,
            hook_load: whole,
            drift_n,
            drift_se_n,
            scale_n,
        }
    }

    pub fn finish(
        mut self,
        model: &StringModel,
        initial: &StaticState,
        n_steps: u64,
        verdict: WindowVerdict,
        settled_at_s: Option<f64>,
        hook_advance_m: f64,
    ) -> RunOutput {
        let settled = verdict.settled();
        let hook_load_drift_n = self.first_half.as_ref().map_or(0.0, |f| {
            self.window.mean_hook_load_n() - f.mean_hook_load_n()
        });
        self.window.close_batch();
        let current = std::mem::replace(&mut self.window, WindowSums::new(0));
        let window = match self.first_half.take() {
            Some(first) => first.merged(&current),
            None => current,
        };
        let w = &window;
        let (hook_estimate, friction_estimate) = (w.hook_load_estimate(), w.friction_estimate());
        let steps = w.steps.max(1) as f64;
        let n = self.n_nodes;
        let mut mean_friction = Vec::with_capacity(n);
        let mut mean_contact = Vec::with_capacity(n);
        let mut avg_mu = Vec::with_capacity(n);
        let (mut string_friction, mut string_contact) = (0.0, 0.0);
        for i in 0..n {
            let f = w.nodes.get(WindowSums::FRICTION_SUM_N, i) / steps;
            let c = w.nodes.get(WindowSums::NORMAL_SUM_N, i) / steps;
            string_friction += f;
            string_contact += c;
            mean_friction.push(f / model.tributary_m[i]);
            mean_contact.push(c / model.tributary_m[i]);
            avg_mu.push(ratio(f, c));
        }
        let mut peak_alternating_force_n = 0.0;
        let mut peak_alternating_md_m = 0.0;
        let mut peak_alternating_stress_pa: f64 = 0.0;
        for i in 0..n {
            let amp = 0.5
                * (w.nodes.get(WindowSums::AXIAL_MAX_N, i)
                    - w.nodes.get(WindowSums::AXIAL_MIN_N, i));
            if amp.is_finite() && amp > peak_alternating_force_n {
                peak_alternating_force_n = amp;
                peak_alternating_md_m = model.md_m[i];
            }
            if amp.is_finite() {
                peak_alternating_stress_pa =
                    peak_alternating_stress_pa.max(amp / model.steel_area_m2[i]);
            }
        }
        // The bit's pace: over the settled window when the run settled; otherwise from the
        // first window's start, the longest baseline against stick-slip bursts.
        let speeds = if settled {
            w.speed_fit.speeds_m_s()
        } else {
            self.since_first_window.speeds_m_s()
        };
        let (cycle_force, hook_cycle) = w.cycle_amplitudes_n();
        let (mut peak_cycle_force_n, mut peak_cycle_md_m, mut peak_cycle_stress_pa) =
            (0.0_f64, 0.0, 0.0_f64);
        for (i, &a) in cycle_force.iter().enumerate() {
            if a > peak_cycle_force_n {
                peak_cycle_force_n = a;
                peak_cycle_md_m = model.md_m[i];
            }
            peak_cycle_stress_pa = peak_cycle_stress_pa.max(a / model.steel_area_m2[i]);
        }
        let mut build_compression: Option<(f64, f64)> = None;
        for i in 0..n {
            let tn = initial.node_force_n[i];
            let curved = model.build_factor[i] != 0.0 || model.walk_factor[i] != 0.0;
            if curved && tn < 0.0 && build_compression.is_none_or(|(_, f)| tn < f) {
                build_compression = Some((model.md_m[i], tn));
            }
        }
        let digest = RunDigest {
            dt_s: self.dt_s,
            n_steps,
            n_nodes: n,
            analysis_window_s: self.window_s,
            static_hook_load_n: initial.hook_load_n,
            mean_hook_load_n: w.hook_load_sum_n / steps,
            min_hook_load_n: w.hook_load_min_n,
            max_hook_load_n: w.hook_load_max_n,
            string_friction_n: string_friction,
            string_contact_n: string_contact,
            string_avg_friction_coefficient: ratio(string_friction, string_contact),
            friction_work_j: w.nodes.field(WindowSums::FRICTION_WORK_J).sum(),
            oscillator_work_j: w.oscillator_work_j,
            bit_advance_m: self.bit_end_m
                - self
                    .first_half_bit_start_m
                    .or(self.current_half_bit_start_m)
                    .unwrap_or(0.0),
            settled,
            settled_at_s,
            duration_s: n_steps as f64 * self.dt_s,
            hook_advance_m,
            bit_speed_m_s: speeds.0,
            hook_speed_m_s: speeds.1,
            bit_speed_se_m_s: batch_means::estimate(&w.batches, |b| b.bit_speed_m_s).standard_error,
            lockup: None,
            lockup_envelope: None,
            vertical_buckling: None,
            vertical_buckling_envelope: None,
            build_compression,
            peak_alternating_force_n,
            peak_alternating_md_m,
            peak_alternating_stress_pa,
            peak_cycle_force_n,
            peak_cycle_md_m,
            peak_cycle_stress_pa,
            hook_load_cycle_swing_n: 2.0 * hook_cycle,
            hook_load_drift_n,
            hook_load_drift_se_n: verdict.drift_se_n,
            mean_hook_load_se_n: hook_estimate.standard_error,
            string_friction_se_n: friction_estimate.standard_error,
            means_within_tolerance: verdict.precise,
            start: super::Start::BreakingOut,
            breakout_hook_load_n: None,
        };
        RunOutput {
            digest,
            time_s: self.time_s,
            hook_load_n: self.hook_load_n,
            wob_n: self.wob_n,
            probes: self.probes,
            snapshots: self.snapshots,
            md_m: model.md_m.clone(),
            mean_friction_n_per_m: mean_friction,
            mean_contact_n_per_m: mean_contact,
            avg_friction_coefficient: avg_mu,
            axial_force_mean_n: w
                .nodes
                .field(WindowSums::AXIAL_SUM_N)
                .map(|a| a / steps)
                .collect(),
            axial_force_min_n: w.nodes.field(WindowSums::AXIAL_MIN_N).collect(),
            axial_force_max_n: w.nodes.field(WindowSums::AXIAL_MAX_N).collect(),
            axial_force_cycle_amplitude_n: cycle_force,
            static_axial_force_n: initial.node_force_n.clone(),
            static_contact_n_per_m: initial
                .normal_force_n
                .iter()
                .zip(&model.tributary_m)
                .map(|(nf, l)| nf / l)
                .collect(),
            space_time: Default::default(),
        }
    }
}

/// Axial force at a node: the mean of the segments either side (−WOB below the bit).
#[inline]
pub fn node_force(segment_force: &[f64], node: usize, wob_n: f64) -> f64 {
    let n_seg = segment_force.len();
    let above = if node > 0 {
        segment_force[node - 1]
    } else {
        segment_force[0]
    };
    let below = if node < n_seg {
        segment_force[node]
    } else {
        -wob_n
    };
    if node == 0 {
        below
    } else {
        0.5 * (above + below)
    }
}

#[inline]
fn ratio(a: f64, b: f64) -> f64 {
    if b.abs() > 1e-12 {
        a / b
    } else {
        0.0
    }
}
