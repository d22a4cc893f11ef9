//! Soft-string torque & drag: the static initial state (Eq. 8) on the solver's own grid.
//!
//! Node i balances the segment forces either side, its weight along the hole and its friction:
//! T_i − T_{i−1} + W_i − F_i = 0, with T_n = −WOB below the bit and F_i = dir·μ_i·N_i(T),
//! so the dynamic solver starts in exact discrete equilibrium. W_i is the weight along the hole
//! less the return flow's drag (`StringModel::steady_axial_force_n`), as in the dynamics.

/// The buckling loads live with the string's properties (the model's contact uses them).
pub use crate::string::buckling;

use crate::string::StringModel;

/// Which way the string is about to move, so which way friction acts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Sliding down (drilling, slacking off): friction acts up.
    Down,
    /// Picking up: friction acts down.
    Up,
    /// No friction (rotating off bottom, or the frictionless reference).
    None,
}

#[derive(Clone, Debug)]
pub struct StaticState {
    /// Axial force of each segment (positive in tension).
    pub segment_force_n: Vec<f64>,
    /// Axial force at each node: the mean of the segments either side (−WOB at the bit).
    pub node_force_n: Vec<f64>,
    /// Contact force of each node (over its tributary length).
    pub normal_force_n: Vec<f64>,
    /// Friction of each node, positive up.
    pub friction_n: Vec<f64>,
    /// Displacement of each node from the unstressed string, with the hook at zero.
    pub displacement_m: Vec<f64>,
    pub hook_load_n: f64,
    /// Where the compression ran away going up the string (a helix's wall contact growing
    /// with F², `friction.buckling_contact`): the string locks up and has no static state.
    pub locked_up_at_md_m: Option<f64>,
}

/// Compression past this (N) counts as run away: no drill string carries it.
const RUNAWAY_FORCE_N: f64 = 1e9;

/// Solve the static state for a bit force `wob_n` (positive pushes on the bit) and the given
/// friction coefficient of each node.
pub fn solve(model: &StringModel, wob_n: f64, mu: &[f64], motion: Motion) -> StaticState {
    let n = model.n_nodes();
    let direction = match motion {
        Motion::Down => 1.0,
        Motion::Up => -1.0,
        Motion::None => 0.0,
    };
    let mut segment = vec![0.0; n - 1];
    let mut node_force = vec![0.0; n];
    let mut normal = vec![0.0; n];
    let mut friction = vec![0.0; n];
    // Force below node i: −WOB under the bit, then the segment below.
    let mut below = -wob_n;
    let mut hook_load_n = 0.0;
    let mut locked_up_at_md_m = None;
    for i in (0..n).rev() {
        let w = model.steady_axial_force_n(i);
        // Fixed point for the force above (the contact force depends on the mean of the two).
        // It contracts by μ·κ·ℓ/2 per pass, a tiny number, so a few passes reach round-off.
        let mut above = below + w;
        let mut f = 0.0;
        let mut nf = 0.0;
        for _ in 0..60 {
            nf = model.normal_force_n(i, 0.5 * (above + below));
            f = direction * mu[i] * nf;
            let next = below + w - f;
            let converged = (next - above).abs() <= 1e-13 * (1.0 + next.abs());
            above = next;
            if converged {
                break;
            }
        }
        if (above.is_nan() || above.abs() >= RUNAWAY_FORCE_N) && locked_up_at_md_m.is_none() {
            locked_up_at_md_m = Some(model.md_m[i]);
        }
        normal[i] = nf;
        friction[i] = f;
        node_force[i] = 0.5 * (above + below);
        if i > 0 {
            segment[i - 1] = above;
        } else {
            hook_load_n = above;
        }
        below = above;
    }
    let mut displacement = vec![0.0; n];
    for k in 0..n - 1 {
        displacement[k + 1] = displacement[k] + segment[k] / model.segment_stiffness_n_per_m[k];
    }
    StaticState {
        segment_force_n: segment,
        node_force_n: node_force,
        normal_force_n: normal,
        friction_n: friction,
        displacement_m: displacement,
        hook_load_n,
        locked_up_at_md_m,
    }
}
