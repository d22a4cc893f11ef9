//! Where the string sticks, and the string in motion: a run's space–time map. At sampled steps
//! every node is stuck (its Iwan element inside ±μN: static friction holds it) or sliding down
//! or up (the element at its limit); the map keeps, for each of at most `MAX_BINS` MD bins and
//! `MAX_SAMPLES` times, the state most of the bin's nodes are in and their mean velocity, axial
//! force and displacement. So the zones the oscillators set sliding show at a glance, and the
//! page can play the run back as an animation.
//!
//! The map's samples span the whole run, so on a long run they are too sparse to show a tool's
//! vibration (30 s in 1000 samples is 30 ms a sample: under seven a cycle at 5 Hz). The last
//! stretch of the run is therefore also kept at a high rate (`Frames`): `FRAMES_PER_CYCLE`
//! frames a cycle of the tools (as often as the run records, at most), in a ring of
//! `WINDOW_FRAMES` frames, so it always holds the end of the run however long settling makes it.
//!
//! Memory, fixed whatever the well's length or the run's duration (`budget_bytes`): the map,
//! 300 × 1000 cells of a byte, an f64 velocity and two f32 (force, displacement), 5.1 MB; the
//! window, 600 frames × 300 bins of a byte and three f32, 2.3 MB. 7.4 MB a run at most.

use serde::Serialize;

pub const MAX_BINS: usize = 300;
pub const MAX_SAMPLES: usize = 1000;
/// Frames in the high-rate window at the end of the run.
pub const WINDOW_FRAMES: usize = 600;
/// Frames a cycle of the tools the window aims at (a 5 Hz tool: a frame every 5 ms, rounded
/// down to whole recording intervals).
pub const FRAMES_PER_CYCLE: f64 = 40.0;
/// The window's frame interval without tools.
pub const WINDOW_INTERVAL_WITHOUT_TOOLS_S: f64 = 0.01;

/// A node's state in the map.
pub const STUCK: i8 = 0;
pub const SLIDING_DOWN: i8 = 1;
pub const SLIDING_UP: i8 = -1;

/// The map: `state` and the other per-cell arrays are sample-major (`[sample * bins + bin]`).
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct SpaceTime {
    /// The MD at the middle of each bin.
    pub md_m: Vec<f64>,
    pub time_s: Vec<f64>,
    /// STUCK, SLIDING_DOWN or SLIDING_UP: the state of most of the bin's nodes (stuck on a tie).
    pub state: Vec<i8>,
    /// The mean velocity of the bin's nodes, positive down.
    pub velocity_m_s: Vec<f64>,
    /// The mean axial force of the bin's nodes (tension positive) and their mean displacement
    /// since the first sample (positive down), for the animation: single precision is far finer
    /// than a pixel.
    pub axial_force_n: Vec<f32>,
    pub displacement_m: Vec<f32>,
    /// The end of the run at a high rate, the same bins.
    pub window: Frames,
}

/// Frames of the string's state per MD bin (the map's bins), frame-major like the map.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct Frames {
    pub time_s: Vec<f64>,
    pub state: Vec<i8>,
    pub velocity_m_s: Vec<f32>,
    pub axial_force_n: Vec<f32>,
    pub displacement_m: Vec<f32>,
}

impl SpaceTime {
    /// Bytes the map and its window hold.
    pub fn heap_bytes(&self) -> usize {
        let w = &self.window;
        8 * (self.md_m.capacity()
            + self.time_s.capacity()
            + self.velocity_m_s.capacity()
            + w.time_s.capacity())
            + self.state.capacity()
            + w.state.capacity()
            + 4 * (self.axial_force_n.capacity()
                + self.displacement_m.capacity()
                + w.velocity_m_s.capacity()
                + w.axial_force_n.capacity()
                + w.displacement_m.capacity())
    }
}

/// The most a run's map and window can hold for `nodes` nodes (bytes), for the run's memory
/// estimate: the map's halving keeps at most `MAX_SAMPLES` samples, the window's ring
/// `WINDOW_FRAMES` frames.
pub fn budget_bytes(nodes: f64) -> f64 {
    let bins = nodes.clamp(1.0, MAX_BINS as f64);
    bins * (8.0
        + MAX_SAMPLES as f64 * (1.0 + 8.0 + 4.0 + 4.0)
        + WINDOW_FRAMES as f64 * (1.0 + 3.0 * 4.0))
        + 8.0 * (MAX_SAMPLES + WINDOW_FRAMES) as f64
}

/// The frequency the window's frame rate follows: the first tool's with a frequency, even at
/// zero amplitude (so a case and its twin without oscillators keep the same frames).
pub fn window_frequency_hz(oscillators: &[crate::case::Oscillator]) -> Option<f64> {
    oscillators
        .iter()
        .map(|o| o.frequency_hz)
        .find(|f| f.is_finite() && *f > 0.0)
}

/// Fills a `SpaceTime` as a run goes: every `every`-th offered step becomes a sample; when the
/// samples reach `MAX_SAMPLES`, every other one is dropped and `every` doubles, so a run that
/// settles for longer than planned still fits. From `window_from` offers on, every
/// `window_every`-th offer is also a frame of the window's ring.
#[derive(Clone, Debug)]
pub struct SpaceTimeRecorder {
    map: SpaceTime,
    /// Bin b holds nodes ⌈b·n/bins⌉ to ⌈(b + 1)·n/bins⌉ (`bin_of`).
    n_nodes: usize,
    every: u64,
    offered: u64,
    /// Offers since the start (`offered` restarts when the map halves).
    offers: u64,
    window_from: u64,
    window_every: u64,
    /// The ring's oldest frame once it is full.
    window_head: usize,
    /// Each bin's state, mean velocity, axial force and displacement at the step offered.
    states: Vec<i8>,
    velocity_sum: Vec<f64>,
    force_sum: Vec<f64>,
    displacement_sum: Vec<f64>,
    /// Each bin's mean displacement at the first sample: displacements are kept from there.
    displacement_start: Vec<f64>,
}

impl SpaceTimeRecorder {
    /// For `md_m` (the nodes) and about `expected_offers` offered steps over the run; the
    /// window is off until `with_window`.
    pub fn new(md_m: &[f64], expected_offers: u64) -> SpaceTimeRecorder {
        let n = md_m.len();
        let bins = n.clamp(1, MAX_BINS);
        let mut nodes_in_bin = vec![0.0_f64; bins];
        let mut md_sum = vec![0.0_f64; bins];
        for (i, &md) in md_m.iter().enumerate() {
            let b = bin_of(i, n, bins);
            nodes_in_bin[b] += 1.0;
            md_sum[b] += md;
        }
        let md = md_sum
            .iter()
            .zip(&nodes_in_bin)
            .map(|(s, c)| s / c.max(1.0))
            .collect();
        let every = expected_offers.div_ceil(MAX_SAMPLES as u64).max(1);
        // Room for the samples planned, or for all `MAX_SAMPLES` when a run that goes on
        // could outgrow half of them: growing by doubling then stays within the budget.
        let planned = (expected_offers / every + 1) as usize;
        let rows = if planned > MAX_SAMPLES / 2 {
            MAX_SAMPLES
        } else {
            planned
        };
        let cells = rows * bins;
        SpaceTimeRecorder {
            map: SpaceTime {
                md_m: md,
                time_s: Vec::with_capacity(rows),
                state: Vec::with_capacity(cells),
                velocity_m_s: Vec::with_capacity(cells),
                axial_force_n: Vec::with_capacity(cells),
                displacement_m: Vec::with_capacity(cells),
                window: Frames::default(),
            },
            n_nodes: n,
            every,
            offered: 0,
            offers: 0,
            window_from: u64::MAX,
            window_every: 1,
            window_head: 0,
            states: vec![STUCK; bins],
            velocity_sum: vec![0.0; bins],
            force_sum: vec![0.0; bins],
            displacement_sum: vec![0.0; bins],
            displacement_start: Vec::new(),
        }
    }

    /// Keep the end of the run at a high rate: offers come every `offer_interval_s`, about
    /// `expected_offers` of them (as given to `new`); frames follow `FRAMES_PER_CYCLE` at
    /// `frequency_hz` (or `WINDOW_INTERVAL_WITHOUT_TOOLS_S` apart without one) in whole offers.
    pub fn with_window(
        mut self,
        expected_offers: u64,
        offer_interval_s: f64,
        frequency_hz: Option<f64>,
    ) -> SpaceTimeRecorder {
        let interval_s = frequency_hz.map_or(WINDOW_INTERVAL_WITHOUT_TOOLS_S, |f| {
            1.0 / (f * FRAMES_PER_CYCLE)
        });
        let every = (interval_s / offer_interval_s).floor();
        self.window_every = if every.is_finite() && every >= 1.0 {
            every.min(u64::MAX as f64 / 2.0) as u64
        } else {
            1
        };
        self.window_from = expected_offers.saturating_sub(WINDOW_FRAMES as u64 * self.window_every);
        let cells = WINDOW_FRAMES * self.map.md_m.len();
        let w = &mut self.map.window;
        w.time_s.reserve_exact(WINDOW_FRAMES);
        w.state.reserve_exact(cells);
        w.velocity_m_s.reserve_exact(cells);
        w.axial_force_n.reserve_exact(cells);
        w.displacement_m.reserve_exact(cells);
        self
    }

    fn wants_window(&self) -> bool {
        self.offers >= self.window_from
            && (self.offers - self.window_from).is_multiple_of(self.window_every)
    }

    /// Whether the next offered step is a sample or a frame (the caller then keeps what
    /// `offer` needs: the velocities before the step).
    pub fn wants_next(&self) -> bool {
        self.offered.is_multiple_of(self.every) || self.wants_window()
    }

    /// Offer a step: `velocity_m_s` and `displacement_m` of every node; `node(i)` gives node
    /// i's state (STUCK, SLIDING_DOWN or SLIDING_UP) and axial force, asked only when the step
    /// is a sample or a frame.
    pub fn offer(
        &mut self,
        time_s: f64,
        velocity_m_s: &[f64],
        displacement_m: &[f64],
        node: impl Fn(usize) -> (i8, f64),
    ) {
        let sample = self.offered.is_multiple_of(self.every);
        let frame = self.wants_window();
        self.offered += 1;
        self.offers += 1;
        if !sample && !frame {
            return;
        }
        // A bin's nodes follow each other (`bin_of`): each bin's counts and sums are kept in
        // registers over its nodes, added in node order. The counts come from two sums, of the
        // states (down − up) and of the nodes not stuck (down + up): a state is −1, 0 or 1.
        let (n, bins) = (self.n_nodes, self.states.len());
        let (velocity_m_s, displacement_m) = (&velocity_m_s[..n], &displacement_m[..n]);
        let mut start = 0;
        for b in 0..bins {
            // The first node past bin b: ⌈(b + 1)·n/bins⌉.
            let end = ((b + 1) * n).div_ceil(bins);
            let (mut net_down, mut moving) = (0_i32, 0_i32);
            let (mut v, mut f, mut u) = (0.0, 0.0, 0.0);
            let nodes = start..end;
            for ((i, &velocity), &displacement) in nodes
                .clone()
                .zip(&velocity_m_s[nodes.clone()])
                .zip(&displacement_m[nodes])
            {
                let (state, force_n) = node(i);
                net_down += i32::from(state);
                moving += i32::from(state & 1);
                v += velocity;
                f += force_n;
                u += displacement;
            }
            let (down, up) = ((moving + net_down) / 2, (moving - net_down) / 2);
            let stuck = (end - start) as i32 - moving;
            let c = ((end - start) as f64).max(1.0);
            start = end;
            self.states[b] = majority([up as u32, stuck as u32, down as u32]);
            self.velocity_sum[b] = v / c;
            self.force_sum[b] = f / c;
            self.displacement_sum[b] = u / c;
        }
        if self.displacement_start.is_empty() {
            self.displacement_start = self.displacement_sum.clone();
        }
        for (u, u0) in self
            .displacement_sum
            .iter_mut()
            .zip(&self.displacement_start)
        {
            *u -= u0;
        }
        if sample {
            let m = &mut self.map;
            m.time_s.push(time_s);
            m.state.extend_from_slice(&self.states);
            m.velocity_m_s.extend_from_slice(&self.velocity_sum);
            m.axial_force_n
                .extend(self.force_sum.iter().map(|&f| f as f32));
            m.displacement_m
                .extend(self.displacement_sum.iter().map(|&u| u as f32));
            if m.time_s.len() >= MAX_SAMPLES {
                self.halve();
            }
        }
        if frame {
            self.push_frame(time_s);
        }
    }

    /// Add a frame to the window's ring, over the oldest once it is full.
    fn push_frame(&mut self, time_s: f64) {
        let states = &self.states;
        let bins = states.len();
        let w = &mut self.map.window;
        let (v, f, u) = (&self.velocity_sum, &self.force_sum, &self.displacement_sum);
        fn f32s(x: &[f64]) -> impl Iterator<Item = f32> + '_ {
            x.iter().map(|&v| v as f32)
        }
        if w.time_s.len() < WINDOW_FRAMES {
            w.time_s.push(time_s);
            w.state.extend_from_slice(states);
            w.velocity_m_s.extend(f32s(v));
            w.axial_force_n.extend(f32s(f));
            w.displacement_m.extend(f32s(u));
            return;
        }
        let k = self.window_head;
        let cells = k * bins..(k + 1) * bins;
        w.time_s[k] = time_s;
        w.state[cells.clone()].copy_from_slice(states);
        let put = |to: &mut [f32], from: &[f64]| {
            to.iter_mut().zip(f32s(from)).for_each(|(t, x)| *t = x);
        };
        put(&mut w.velocity_m_s[cells.clone()], v);
        put(&mut w.axial_force_n[cells.clone()], f);
        put(&mut w.displacement_m[cells], u);
        self.window_head = (k + 1) % WINDOW_FRAMES;
    }

    /// Keep every other sample and sample half as often from now on.
    fn halve(&mut self) {
        let bins = self.map.md_m.len();
        let m = &mut self.map;
        let samples = m.time_s.len();
        m.time_s = (0..samples).step_by(2).map(|k| m.time_s[k]).collect();
        every_other_row(&mut m.state, bins);
        every_other_row(&mut m.velocity_m_s, bins);
        every_other_row(&mut m.axial_force_n, bins);
        every_other_row(&mut m.displacement_m, bins);
        self.every *= 2;
        // The next sample falls `every` offers after the last one kept.
        self.offered = self.every / 2;
    }

    pub fn finish(mut self) -> SpaceTime {
        // The ring in time order: oldest first.
        let bins = self.map.md_m.len();
        let k = self.window_head;
        let w = &mut self.map.window;
        w.time_s.rotate_left(k);
        w.state.rotate_left(k * bins);
        w.velocity_m_s.rotate_left(k * bins);
        w.axial_force_n.rotate_left(k * bins);
        w.displacement_m.rotate_left(k * bins);
        self.map
    }
}

/// The state of a bin from its nodes' counts (up, stuck, down): the majority, stuck on a tie.
fn majority([up, stuck, down]: [u32; 3]) -> i8 {
    if down > stuck && down >= up {
        SLIDING_DOWN
    } else if up > stuck && up > down {
        SLIDING_UP
    } else {
        STUCK
    }
}

/// The bin of node `i` of `n` in `bins` (≤ n) bins of consecutive nodes.
fn bin_of(i: usize, n: usize, bins: usize) -> usize {
    i * bins / n.max(1)
}

/// Keep rows 0, 2, 4, … of a row-major array of `width`-long rows, in place.
fn every_other_row<T: Copy>(cells: &mut Vec<T>, width: usize) {
    let rows = cells.len() / width.max(1);
    for (to, from) in (0..rows).step_by(2).enumerate() {
        cells.copy_within(from * width..(from + 1) * width, to * width);
    }
    cells.truncate(rows.div_ceil(2) * width);
}

/// A node's state from its friction element after a step: sliding when the element is at its
/// limit ±μ(v)·N, in the direction of its velocity; stuck inside it. A node without wall
/// contact (no limit, or a limit that is not a number) is held by nothing: it slides whenever
/// it moves.
#[inline]
pub fn node_state(friction_n: f64, limit_n: f64, velocity_m_s: f64) -> i8 {
    // Without branches (`&`, `|`, no `&&`): stuck and sliding nodes mix along the string, and
    // a branch on them would be mispredicted at every change.
    let contact = limit_n > 0.0;
    let free = !contact & (velocity_m_s != 0.0);
    let at_limit = contact & (friction_n.abs() >= limit_n * (1.0 - 1e-9));
    let direction = if velocity_m_s >= 0.0 {
        SLIDING_DOWN
    } else {
        SLIDING_UP
    };
    i8::from(free | at_limit) * direction
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_take_the_majority_and_the_mean_velocity() {
        let md: Vec<f64> = (0..6).map(|i| i as f64).collect();
        let mut r = SpaceTimeRecorder::new(&md, 1);
        // Six nodes in six bins (fewer than MAX_BINS): each bin is one node.
        let v = [0.0, 1.0, -1.0, 2.0, 0.0, -3.0];
        let states = [
            STUCK,
            SLIDING_DOWN,
            SLIDING_UP,
            SLIDING_DOWN,
            STUCK,
            SLIDING_UP,
        ];
        let u = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        r.offer(0.5, &v, &u, |i| (states[i], 10.0 * i as f64));
        // A second sample: displacements count from the first.
        let u2 = u.map(|x| x + 0.25);
        r.offer(0.75, &v, &u2, |i| (states[i], -(i as f64)));
        let m = r.finish();
        assert_eq!(m.state[..6], states);
        assert_eq!(m.velocity_m_s[..6], v);
        assert_eq!(m.time_s, vec![0.5, 0.75]);
        assert_eq!(m.axial_force_n[..6], [0.0, 10.0, 20.0, 30.0, 40.0, 50.0]);
        assert_eq!(m.axial_force_n[6..], [0.0, -1.0, -2.0, -3.0, -4.0, -5.0]);
        assert_eq!(m.displacement_m[..6], [0.0; 6]);
        assert_eq!(m.displacement_m[6..], [0.25; 6]);
        // No window asked for: none kept.
        assert!(m.window.time_s.is_empty());
    }

    /// `offer` takes bin b's nodes as ⌈b·n/bins⌉ to ⌈(b + 1)·n/bins⌉: exactly those `bin_of`
    /// puts in it.
    #[test]
    fn each_bins_range_holds_the_nodes_of_that_bin() {
        for n in (1..40).chain([299, 300, 301, 1001, 2001, 6007]) {
            let bins = n.clamp(1, MAX_BINS);
            for i in 0..n {
                let b = bin_of(i, n, bins);
                assert!(b < bins);
                assert!((b * n).div_ceil(bins) <= i && i < ((b + 1) * n).div_ceil(bins));
            }
        }
    }

    #[test]
    fn a_long_run_stays_within_the_budget_and_keeps_its_span() {
        let md: Vec<f64> = (0..2000).map(|i| i as f64 * 3.0).collect();
        let mut r = SpaceTimeRecorder::new(&md, 5000);
        let v = vec![0.1; md.len()];
        // Four times the offers planned, as a run that settles late.
        for k in 0..20_000 {
            r.offer(k as f64 * 0.01, &v, &v, |i| {
                if i < 1000 {
                    (STUCK, 1.0)
                } else {
                    (SLIDING_DOWN, 2.0)
                }
            });
        }
        let m = r.finish();
        assert_eq!(m.md_m.len(), MAX_BINS);
        assert!(m.time_s.len() <= MAX_SAMPLES && m.time_s.len() > MAX_SAMPLES / 4);
        assert_eq!(m.state.len(), m.time_s.len() * MAX_BINS);
        assert!(m.time_s.windows(2).all(|w| w[1] > w[0]));
        assert!(*m.time_s.last().unwrap() > 190.0, "{:?}", m.time_s.last());
        // Half the bins stuck, half sliding down, in every sample.
        assert_eq!(m.state[0], STUCK);
        assert_eq!(m.state[MAX_BINS - 1], SLIDING_DOWN);
        let last = m.time_s.len() - 1;
        assert_eq!(m.axial_force_n[last * MAX_BINS], 1.0);
        assert_eq!(m.axial_force_n[(last + 1) * MAX_BINS - 1], 2.0);
        assert_eq!(m.displacement_m.len(), m.state.len());
    }

    #[test]
    fn the_window_keeps_the_end_of_the_run_in_order_at_its_frame_rate() {
        let md: Vec<f64> = (0..900).map(|i| i as f64 * 3.0).collect();
        // Offers every 2 ms for 30 s, a 5 Hz tool: a frame every 2 offers (4 ms, 50 a cycle).
        let planned = 15_000;
        let mut r = SpaceTimeRecorder::new(&md, planned).with_window(planned, 0.002, Some(5.0));
        let zeros = vec![0.0; md.len()];
        // A run that goes on past its plan (settling): the window follows it.
        let offers = planned + 1001;
        for k in 0..offers {
            let t = k as f64 * 0.002;
            let u: Vec<f64> = md.iter().map(|x| x * 1e-6 + t).collect();
            r.offer(t, &zeros, &u, |i| {
                (if i % 2 == 0 { STUCK } else { SLIDING_UP }, t)
            });
        }
        let m = r.finish();
        let w = &m.window;
        assert_eq!(w.time_s.len(), WINDOW_FRAMES);
        assert!(
            w.time_s
                .windows(2)
                .all(|p| (p[1] - p[0] - 0.004).abs() < 1e-9),
            "{:?}",
            &w.time_s[..4]
        );
        // The last frame is the last multiple of the frame interval before the end.
        let end = (offers - 1) as f64 * 0.002;
        assert!(end - w.time_s[WINDOW_FRAMES - 1] < 0.004 + 1e-9);
        // Every frame's cells are its own time's: force t, displacement t since the start.
        for (k, &t) in w.time_s.iter().enumerate() {
            let row = k * MAX_BINS..(k + 1) * MAX_BINS;
            assert!(w.axial_force_n[row.clone()]
                .iter()
                .all(|&f| (f as f64 - t).abs() < 1e-4));
            assert!(w.displacement_m[row.clone()]
                .iter()
                .all(|&u| (u as f64 - t).abs() < 1e-4));
            // Three nodes a bin, two stuck and one sliding or the reverse: stuck wins on a tie
            // or a majority, sliding up on its majority.
            assert!(w.state[row].iter().all(|s| [STUCK, SLIDING_UP].contains(s)));
        }
        assert!(
            m.heap_bytes() as f64 <= budget_bytes(md.len() as f64),
            "{} > {}",
            m.heap_bytes(),
            budget_bytes(md.len() as f64)
        );
    }

    #[test]
    fn every_other_row_keeps_the_even_rows() {
        let mut x: Vec<i32> = (0..10).collect();
        every_other_row(&mut x, 2);
        assert_eq!(x, vec![0, 1, 4, 5, 8, 9]);
        let mut y: Vec<i32> = (0..6).collect();
        every_other_row(&mut y, 3);
        assert_eq!(y, vec![0, 1, 2]);
    }

    #[test]
    fn a_node_slides_only_at_its_friction_limit() {
        assert_eq!(node_state(99.0, 100.0, 0.2), STUCK);
        assert_eq!(node_state(100.0, 100.0, 0.2), SLIDING_DOWN);
        assert_eq!(node_state(-100.0, 100.0, -0.2), SLIDING_UP);
        // No wall contact: nothing holds the node.
        assert_eq!(node_state(0.0, 0.0, 1.0), SLIDING_DOWN);
        assert_eq!(node_state(0.0, 0.0, 0.0), STUCK);
    }
}
