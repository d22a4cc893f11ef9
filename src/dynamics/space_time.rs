//! Where the string sticks: a run's space–time map. At sampled steps every node is stuck (its
//! Iwan element inside ±μN: static friction holds it) or sliding down or up (the element at its
//! limit); the map keeps, for each of at most `MAX_BINS` MD bins and `MAX_SAMPLES` times, the
//! state most of the bin's nodes are in and their mean velocity. So the zones the oscillators
//! set sliding show at a glance, within a fixed budget: 300 × 1000 cells of one byte and one
//! f64, 2.7 MB, however long or fine the run.

use serde::Serialize;

pub const MAX_BINS: usize = 300;
pub const MAX_SAMPLES: usize = 1000;

/// A node's state in the map.
pub const STUCK: i8 = 0;
pub const SLIDING_DOWN: i8 = 1;
pub const SLIDING_UP: i8 = -1;

/// The map: `state` and `velocity_m_s` are sample-major (`[sample * bins + bin]`).
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct SpaceTime {
    /// The MD at the middle of each bin.
    pub md_m: Vec<f64>,
    pub time_s: Vec<f64>,
    /// STUCK, SLIDING_DOWN or SLIDING_UP: the state of most of the bin's nodes (stuck on a tie).
    pub state: Vec<i8>,
    /// The mean velocity of the bin's nodes, positive down.
    pub velocity_m_s: Vec<f64>,
}

/// Fills a `SpaceTime` as a run goes: every `every`-th offered step becomes a sample; when the
/// samples reach `MAX_SAMPLES`, every other one is dropped and `every` doubles, so a run that
/// settles for longer than planned still fits.
#[derive(Clone, Debug)]
pub struct SpaceTimeRecorder {
    map: SpaceTime,
    bin_of_node: Vec<usize>,
    nodes_in_bin: Vec<f64>,
    every: u64,
    offered: u64,
    counts: Vec<[u32; 3]>,
    velocity_sum: Vec<f64>,
}

impl SpaceTimeRecorder {
    /// For `md_m` (the nodes) and about `expected_offers` offered steps over the run.
    pub fn new(md_m: &[f64], expected_offers: u64) -> SpaceTimeRecorder {
        let n = md_m.len();
        let bins = n.clamp(1, MAX_BINS);
        let bin_of_node: Vec<usize> = (0..n).map(|i| i * bins / n.max(1)).collect();
        let mut nodes_in_bin = vec![0.0_f64; bins];
        let mut md_sum = vec![0.0_f64; bins];
        for (i, &b) in bin_of_node.iter().enumerate() {
            nodes_in_bin[b] += 1.0;
            md_sum[b] += md_m[i];
        }
        let md = md_sum
            .iter()
            .zip(&nodes_in_bin)
            .map(|(s, c)| s / c.max(1.0))
            .collect();
        SpaceTimeRecorder {
            map: SpaceTime {
                md_m: md,
                ..Default::default()
            },
            bin_of_node,
            nodes_in_bin,
            every: expected_offers.div_ceil(MAX_SAMPLES as u64).max(1),
            offered: 0,
            counts: vec![[0; 3]; bins],
            velocity_sum: vec![0.0; bins],
        }
    }

    /// Whether the next offered step is a sample (the caller then calls `sample`).
    pub fn wants_next(&self) -> bool {
        self.offered.is_multiple_of(self.every)
    }

    /// Offer a step: `state(i)` is node i's state (STUCK, SLIDING_DOWN or SLIDING_UP), asked
    /// only when the step is a sample.
    pub fn offer(&mut self, time_s: f64, velocity_m_s: &[f64], state: impl Fn(usize) -> i8) {
        let take = self.wants_next();
        self.offered += 1;
        if !take {
            return;
        }
        for c in &mut self.counts {
            *c = [0; 3];
        }
        self.velocity_sum.fill(0.0);
        for (i, &b) in self.bin_of_node.iter().enumerate() {
            self.counts[b][(state(i) + 1) as usize] += 1;
            self.velocity_sum[b] += velocity_m_s[i];
        }
        let m = &mut self.map;
        m.time_s.push(time_s);
        for (b, c) in self.counts.iter().enumerate() {
            let [up, stuck, down] = *c;
            m.state.push(if down > stuck && down >= up {
                SLIDING_DOWN
            } else if up > stuck && up > down {
                SLIDING_UP
            } else {
                STUCK
            });
            m.velocity_m_s
                .push(self.velocity_sum[b] / self.nodes_in_bin[b].max(1.0));
        }
        if m.time_s.len() >= MAX_SAMPLES {
            self.halve();
        }
    }

    /// Keep every other sample and sample half as often from now on.
    fn halve(&mut self) {
        let bins = self.map.md_m.len();
        let m = &mut self.map;
        let keep: Vec<usize> = (0..m.time_s.len()).step_by(2).collect();
        m.time_s = keep.iter().map(|&k| m.time_s[k]).collect();
        m.state = keep
            .iter()
            .flat_map(|&k| m.state[k * bins..(k + 1) * bins].to_vec())
            .collect();
        m.velocity_m_s = keep
            .iter()
            .flat_map(|&k| m.velocity_m_s[k * bins..(k + 1) * bins].to_vec())
            .collect();
        self.every *= 2;
        // The next sample falls `every` offers after the last one kept.
        self.offered = self.every / 2;
    }

    pub fn finish(self) -> SpaceTime {
        self.map
    }
}

/// A node's state from its friction element after a step: sliding when the element is at its
/// limit ±μ(v)·N, in the direction of its velocity; stuck inside it. A node without wall
/// contact (no limit) is held by nothing: it slides whenever it moves.
#[inline]
pub fn node_state(friction_n: f64, limit_n: f64, velocity_m_s: f64) -> i8 {
    let free = (limit_n.is_nan() || limit_n <= 0.0) && velocity_m_s != 0.0;
    if free || (limit_n > 0.0 && friction_n.abs() >= limit_n * (1.0 - 1e-9)) {
        if velocity_m_s >= 0.0 {
            SLIDING_DOWN
        } else {
            SLIDING_UP
        }
    } else {
        STUCK
    }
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
        r.offer(0.5, &v, |i| states[i]);
        let m = r.finish();
        assert_eq!(m.state, states.to_vec());
        assert_eq!(m.velocity_m_s, v.to_vec());
        assert_eq!(m.time_s, vec![0.5]);
    }

    #[test]
    fn a_long_run_stays_within_the_budget_and_keeps_its_span() {
        let md: Vec<f64> = (0..2000).map(|i| i as f64 * 3.0).collect();
        let mut r = SpaceTimeRecorder::new(&md, 5000);
        let v = vec![0.1; md.len()];
        // Four times the offers planned, as a run that settles late.
        for k in 0..20_000 {
            r.offer(k as f64 * 0.01, &v, |i| {
                if i < 1000 {
                    STUCK
                } else {
                    SLIDING_DOWN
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
