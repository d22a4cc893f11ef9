//! What the sweep folds before the first step: per-node constants that turn its divisions into
//! multiplications, the well's shape in the sweep's blocks, and the interior nodes cut into
//! runs that share their constants.

use crate::dynamics::CONTACT_FORCE_MARGIN;
use crate::string::{NodeBlocks, StringModel};

/// The nodes of a block: the widest vector (AVX-512's, a 64-byte line). Blocks start at node 1
/// (the first the sweep takes, which `NodeArray` puts at the start of a line), so every vector
/// of every path lies within one line, and runs begin and end at blocks.
pub(super) const BLOCK: usize = NodeBlocks::BLOCK;

/// Per-node constants of the update, folded once so the sweep multiplies instead of divides,
/// and the interior nodes cut into runs over which the constants that do not follow the well's
/// shape stay the same: the sweep holds those in registers instead of streaming an array of
/// each (a node's data then fits the core's first-level cache better: the paper case streams
/// the shape's three arrays and the state's three instead of fourteen).
///
/// The friction coefficient is read from here everywhere, as μ_d and μ_s − μ_d, the pair the
/// transition laws take (`friction::TransitionLaw`).
#[derive(Clone, Debug)]
pub(in crate::dynamics) struct NodeCoefficients {
    pub(super) dt_s: f64,
    /// μ_s·Δt/x_s: times N and v gives the friction spring's increment k_s·Δu.
    pub(super) spring_per_normal: Vec<f64>,
    pub(super) mu_dynamic: Vec<f64>,
    /// μ_s − μ_d, as the transition laws compute it.
    pub(super) mu_span: Vec<f64>,
    /// m/(m + c·Δt) and Δt/(m + c·Δt): v^{j+1/2} = keep·v^{j−1/2} + gain·force, with the
    /// viscous drag taken at the new velocity.
    pub(super) keep: Vec<f64>,
    pub(in crate::dynamics) gain: Vec<f64>,
    /// The well's shape at each node, in blocks for the sweep (fields `ShapeField`).
    pub(super) shape: NodeBlocks,
    /// The interior nodes (1 to the one above the bit) in order, and the bit alone.
    pub(super) runs: Vec<NodeRun>,
    pub(super) bit: NodeRun,
}

/// The field indices of `NodeCoefficients::shape`: per node, what the contact force and the
/// steady force take from the well and the string.
pub(super) struct ShapeField;

impl ShapeField {
    /// W_lat, the build and walk factors (`StringModel`).
    pub(super) const LATERAL_WEIGHT_N: usize = 0;
    pub(super) const BUILD: usize = 1;
    pub(super) const WALK: usize = 2;
    /// Weight along the hole minus the return flow's steady drag.
    pub(super) const STEADY_N: usize = 3;
    /// With buckling contact (zero without): the helical buckling load, r·ℓ/(4EI), and the
    /// contact force up to which the friction spring stiffens (the one the time step was
    /// chosen for, with its margin): past it the spring keeps that stiffness, so a helix
    /// pressing harder cannot make the explicit step unstable; only the tiny elastic travel
    /// x_s grows there.
    pub(super) const HELICAL_N: usize = 4;
    pub(super) const HELIX_PER_N2: usize = 5;
    pub(super) const SPRING_NORMAL_CAP_N: usize = 6;

    fn blocks(m: &StringModel, initial_normal_n: &[f64]) -> NodeBlocks {
        let n = m.n_nodes();
        let helix = m.has_helix_contact();
        let mut b = NodeBlocks::filled(n, &[]);
        for (i, &normal_n) in initial_normal_n[..n].iter().enumerate() {
            b.set(Self::LATERAL_WEIGHT_N, i, m.lateral_weight_n[i]);
            b.set(Self::BUILD, i, m.build_factor[i]);
            b.set(Self::WALK, i, m.walk_factor[i]);
            b.set(Self::STEADY_N, i, m.steady_axial_force_n(i));
            if helix {
                b.set(Self::HELICAL_N, i, m.helical_n[i]);
                b.set(Self::HELIX_PER_N2, i, m.helix_contact_per_n2[i]);
            }
            b.set(
                Self::SPRING_NORMAL_CAP_N,
                i,
                CONTACT_FORCE_MARGIN * normal_n,
            );
        }
        b
    }
}

/// A run of nodes `start..end`: whole blocks of `BLOCK` from node 1 on (the nodes short of a
/// block above the bit at the end). With `uniform` they share the stiffness of the segment
/// below, keep, gain, spring constant, μ_s and μ_d (bit for bit), held here; without, those
/// differ within a block (where two sections meet, and in the nodes short of a block) and are
/// read per node. `walks` where the well walks at one of them at least (the contact force then
/// takes a square root).
#[derive(Clone, Copy, Debug)]
pub(super) struct NodeRun {
    pub(super) start: usize,
    pub(super) end: usize,
    pub(super) walks: bool,
    pub(super) uniform: bool,
    pub(super) stiffness_n_per_m: f64,
    pub(super) keep: f64,
    pub(super) gain: f64,
    pub(super) spring_per_normal: f64,
    pub(super) mu_dynamic: f64,
    /// μ_s − μ_d, as the transition laws compute it.
    pub(super) mu_span: f64,
}

impl NodeCoefficients {
    pub(in crate::dynamics) fn new(
        m: &StringModel,
        dt: f64,
        slip_m: f64,
        initial_normal_n: &[f64],
    ) -> NodeCoefficients {
        let n = m.n_nodes();
        let damped = |i: usize| m.mass_kg[i] + m.viscous_n_s_per_m[i] * dt;
        let mut c = NodeCoefficients {
            dt_s: dt,
            spring_per_normal: (0..n).map(|i| m.mu_static[i] * dt / slip_m).collect(),
            mu_dynamic: m.mu_dynamic[..n].to_vec(),
            mu_span: (0..n).map(|i| m.mu_static[i] - m.mu_dynamic[i]).collect(),
            keep: (0..n).map(|i| m.mass_kg[i] / damped(i)).collect(),
            gain: (0..n).map(|i| dt / damped(i)).collect(),
            shape: ShapeField::blocks(m, initial_normal_n),
            runs: Vec::new(),
            bit: NodeRun {
                start: 0,
                end: 0,
                walks: true,
                uniform: true,
                stiffness_n_per_m: 0.0,
                keep: 0.0,
                gain: 0.0,
                spring_per_normal: 0.0,
                mu_dynamic: 0.0,
                mu_span: 0.0,
            },
        };
        c.runs = c.interior_runs(m);
        // No segment below the bit: its stiffness is never used.
        c.bit = c.run_at(m, n - 1, 0.0);
        c
    }

    /// The constants of node `i` as a run of one.
    pub(super) fn run_at(&self, m: &StringModel, i: usize, stiffness_n_per_m: f64) -> NodeRun {
        NodeRun {
            start: i,
            end: i + 1,
            walks: m.walk_factor[i] != 0.0,
            uniform: true,
            stiffness_n_per_m,
            keep: self.keep[i],
            gain: self.gain[i],
            spring_per_normal: self.spring_per_normal[i],
            mu_dynamic: self.mu_dynamic[i],
            mu_span: self.mu_span[i],
        }
    }

    fn interior_runs(&self, m: &StringModel) -> Vec<NodeRun> {
        let n = m.n_nodes();
        let k = &m.segment_stiffness_n_per_m;
        let mut runs: Vec<NodeRun> = Vec::new();
        if n < 3 {
            return runs;
        }
        let key = |i: usize| {
            let r = self.run_at(m, i, k[i]);
            [
                r.stiffness_n_per_m,
                r.keep,
                r.gain,
                r.spring_per_normal,
                r.mu_dynamic,
                m.mu_static[i],
            ]
            .map(f64::to_bits)
        };
        let bit = n - 1;
        let mut start = 1;
        while start < bit {
            let end = (start + BLOCK).min(bit);
            let uniform = end - start == BLOCK && (start..end).all(|i| key(i) == key(start));
            let walks = m.walk_factor[start..end].iter().any(|&w| w != 0.0);
            match runs.last_mut() {
                Some(r)
                    if r.walks == walks
                        && r.uniform == uniform
                        && (!uniform || key(r.start) == key(start)) =>
                {
                    r.end = end
                }
                _ => runs.push(NodeRun {
                    start,
                    end,
                    walks,
                    uniform,
                    ..self.run_at(m, start, k[start])
                }),
            }
            start = end;
        }
        runs
    }
}
