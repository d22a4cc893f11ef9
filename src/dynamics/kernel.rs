//! The time step: the per-node loop of Eq. 9 with Iwan friction (Eq. 7), the hook boundary
//! (Eq. 12), the oscillators' point forces (Eq. 13) and the WOB at the bit (Eq. 14). This is
//! where a run spends its time: `step_once` handles the ends and the tools, `sweep` the nodes
//! between them, specialised at compile time for the friction law, plane wells and the helix,
//! and dispatched to AVX2 where the CPU has it.

use super::friction::TransitionLaw;
use super::{Simulation, CONTACT_FORCE_MARGIN};
use crate::string::StringModel;

impl Simulation {
    /// One step j → j+1. `ACCUMULATE` adds this step to the window averages.
    #[inline(never)]
    pub(super) fn step_once<L: TransitionLaw, const ACCUMULATE: bool>(&mut self, law: L) {
        let dt = self.dt_s;
        let t = self.step as f64 * dt;
        let n = self.model.n_nodes();
        let bit = n - 1;
        let wob = self.wob.force_n(t);
        if self.step == self.window_steps.0 {
            self.recorder.note_window_start(self.displacement_m[bit]);
        }
        if self.step == self.window_mid_step && self.step > self.window_steps.0 {
            self.recorder.split_window(self.displacement_m[bit]);
        }

        // The sweep computes each segment's force from u^j where it needs it; the recorder
        // wants them all, on the steps it samples.
        let recording = self.recorder.wants(self.step);
        let k = &self.model.segment_stiffness_n_per_m[..n - 1];
        if recording {
            let u = &self.displacement_m[..n];
            let seg = &mut self.segment_force_n[..n - 1];
            for s in 0..n - 1 {
                seg[s] = k[s] * (u[s + 1] - u[s]);
            }
        }
        let top_segment_n = k[0] * (self.displacement_m[1] - self.displacement_m[0]);

        // Hook boundary (Eq. 12): node 0 follows the hook; its reaction is the hook load.
        let (hook_load_n, u0_next, v0_next) =
            self.hook_node::<L, ACCUMULATE>(law, t, top_segment_n);

        if recording {
            self.recorder.record(
                self.step,
                hook_load_n,
                wob,
                &self.model,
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
        let space_time_step = recording && self.recorder.is_series_step(self.step);
        if space_time_step && self.space_time.wants_next() {
            self.velocity_before_m_s.clear();
            self.velocity_before_m_s
                .extend_from_slice(&self.velocity_m_s);
        }

        // Interior nodes, then the bit: Iwan friction (Eq. 7) and the velocity/position update,
        // from u^j into the second displacement buffer (so every node reads u^j of its
        // neighbours however the loop is cut into vectors).
        self.sweep_nodes::<L, ACCUMULATE>(law, wob);
        std::mem::swap(&mut self.displacement_m, &mut self.displacement_next_m);

        // Oscillators (Eq. 13): a point force at the tool's node. The update is linear in the
        // force, so adding its share after the sweep equals including it in the sweep.
        for k in 0..self.drives.len() {
            let work_j = self.drive(k, t);
            if ACCUMULATE {
                self.recorder.window.oscillator_work_j += work_j;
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
        if space_time_step {
            self.offer_space_time::<L>(law, t, wob);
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

    /// Offer the step to the space-time map: each node stuck or sliding by its friction
    /// element against the limit μ(v)·N this step used (v before the step, N from u^j).
    fn offer_space_time<L: TransitionLaw>(&mut self, law: L, t: f64, wob: f64) {
        let m = &self.model;
        let (seg, f, v_before) = (
            &self.segment_force_n,
            &self.friction_n,
            &self.velocity_before_m_s,
        );
        // u^j and the velocities before the step: the instant the probe series record.
        self.space_time
            .offer(t, v_before, &self.displacement_next_m, |i| {
                let tn = super::recorder::node_force(seg, i, wob);
                let normal = m.normal_force_n(i, tn);
                let limit = law.mu(m.mu_static[i], m.mu_dynamic[i], v_before[i].abs()) * normal;
                (super::space_time::node_state(f[i], limit, v_before[i]), tn)
            });
    }

    /// The hook node (Eq. 12) at time `t`: node 0 follows the hook, its friction element is
    /// updated and its reaction is the hook load. Returns the hook load and node 0's next
    /// displacement and velocity (set once the step's other updates are done).
    #[inline(always)]
    fn hook_node<L: TransitionLaw, const ACCUMULATE: bool>(
        &mut self,
        law: L,
        t: f64,
        top_segment_n: f64,
    ) -> (f64, f64, f64) {
        let dt = self.dt_s;
        let m = &self.model;
        let u0_next = self.hook.position_m(t + dt);
        let v0_next = (u0_next - self.displacement_m[0]) / dt;
        let v0 = self.velocity_m_s[0];
        let tn = top_segment_n;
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
        let hook_load_n = top_segment_n + self.coefficients.steady_force_n[0]
            - f
            - m.viscous_n_s_per_m[0] * v0_next
            - m.mass_kg[0] * accel;
        (hook_load_n, u0_next, v0_next)
    }

    /// Sweep every node below the hook one step, the interior nodes then the bit: read u^j
    /// from the first displacement buffer, write u^{j+1} into the second.
    #[inline(always)]
    fn sweep_nodes<L: TransitionLaw, const ACCUMULATE: bool>(&mut self, law: L, wob: f64) {
        let m = &self.model;
        let n = m.n_nodes();
        let bit = n - 1;
        let dt = self.dt_s;
        let k = &m.segment_stiffness_n_per_m[..n - 1];
        let c = &self.coefficients;
        let (u, u_out) = (
            &self.displacement_m[..n],
            &mut self.displacement_next_m[..n],
        );
        let w = &mut self.recorder.window;
        for (range, below_bit_n) in [(1..bit, None), (bit..n, Some(-wob))] {
            let r = range.clone();
            let (a, b) = (r.start, r.end);
            let slices = Sweep {
                u_above: &u[a - 1..b - 1],
                u_here: &u[r.clone()],
                u_below: &u[(a + 1).min(n)..(b + 1).min(n)],
                k_above: &k[a - 1..b - 1],
                k_below: &k[a.min(n - 1)..b.min(n - 1)],
                below_bit_n,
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
                u_next: &mut u_out[r.clone()],
                v: &mut self.velocity_m_s[r.clone()],
                friction: &mut self.friction_n[r.clone()],
                friction_sum: &mut w.friction_sum_n[r.clone()],
                normal_sum: &mut w.normal_sum_n[r.clone()],
                axial_sum: &mut w.axial_sum_n[r.clone()],
                axial_min: &mut w.axial_min_n[r.clone()],
                axial_max: &mut w.axial_max_n[r.clone()],
                friction_work: &mut w.friction_work_j[r],
            };
            sweep_dispatch::<L, ACCUMULATE>(law, self.planar, self.helix, self.simd, slices);
        }
    }

    /// Oscillator `k` (Eq. 13) at time `t`: a point force at the tool's node, added to the
    /// step's new velocity and displacement (after the swap, in the first buffer). The update
    /// is linear in the force, so adding its share after the sweep equals including it there.
    /// Returns the tool's work over the step.
    #[inline(always)]
    fn drive(&mut self, k: usize, t: f64) -> f64 {
        let d = &self.drives[k];
        let ff = d.force_n(t);
        if ff == 0.0 {
            return 0.0;
        }
        let dt = self.dt_s;
        let dv = ff * self.coefficients.gain[d.node];
        self.velocity_m_s[d.node] += dv;
        self.displacement_m[d.node] += dt * dv;
        ff * self.velocity_m_s[d.node] * dt
    }
}

/// Per-node constants of the update, folded once so the sweep multiplies instead of divides.
#[derive(Clone, Debug)]
pub(super) struct NodeCoefficients {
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
    pub(super) fn new(
        m: &StringModel,
        dt: f64,
        slip_m: f64,
        initial_normal_n: &[f64],
    ) -> NodeCoefficients {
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

/// The slices one sweep over a run of nodes works on, all of the same length: the node's own
/// u^j and its neighbours' (above, below), the stiffness of the segments above and below it,
/// and the per-node constants. For the bit's sweep `below_bit_n` is the force below it (−WOB)
/// and the slices below are empty.
struct Sweep<'a> {
    u_above: &'a [f64],
    u_here: &'a [f64],
    u_below: &'a [f64],
    k_above: &'a [f64],
    k_below: &'a [f64],
    below_bit_n: Option<f64>,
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
    u_next: &'a mut [f64],
    v: &'a mut [f64],
    friction: &'a mut [f64],
    friction_sum: &'a mut [f64],
    normal_sum: &'a mut [f64],
    axial_sum: &'a mut [f64],
    axial_min: &'a mut [f64],
    axial_max: &'a mut [f64],
    friction_work: &'a mut [f64],
}

impl<'a> Sweep<'a> {
    /// Every per-node slice cut to `len`, so that the loop's index checks fold away.
    #[inline(always)]
    fn trimmed(self, len: usize) -> Sweep<'a> {
        Sweep {
            u_above: &self.u_above[..len],
            u_here: &self.u_here[..len],
            u_below: &self.u_below[..len],
            k_above: &self.k_above[..len],
            k_below: &self.k_below[..len],
            below_bit_n: self.below_bit_n,
            lateral_weight_n: &self.lateral_weight_n[..len],
            build: &self.build[..len],
            walk: &self.walk[..len],
            mu_static: &self.mu_static[..len],
            mu_dynamic: &self.mu_dynamic[..len],
            spring_per_normal: &self.spring_per_normal[..len],
            keep: &self.keep[..len],
            gain: &self.gain[..len],
            steady_force_n: &self.steady_force_n[..len],
            helical_n: &self.helical_n[..len],
            helix_coefficient: &self.helix_coefficient[..len],
            spring_normal_cap_n: &self.spring_normal_cap_n[..len],
            dt: self.dt,
            u_next: &mut self.u_next[..len],
            v: &mut self.v[..len],
            friction: &mut self.friction[..len],
            friction_sum: &mut self.friction_sum[..len],
            normal_sum: &mut self.normal_sum[..len],
            axial_sum: &mut self.axial_sum[..len],
            axial_min: &mut self.axial_min[..len],
            axial_max: &mut self.axial_max[..len],
            friction_work: &mut self.friction_work[..len],
        }
    }
}

/// The widest vectors the CPU running the solver has, chosen once per run. Every path does the
/// same operations in the same order on each node, so all give the same bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VectorPath {
    /// Whatever the compile target has (SSE2's two lanes on x86-64, SIMD128 in the page).
    Baseline,
    /// AVX2: four f64 lanes.
    Avx2,
    /// AVX-512: eight f64 lanes.
    Avx512,
}

impl VectorPath {
    /// The widest path this CPU runs.
    pub fn detect() -> VectorPath {
        let mut widest = VectorPath::Baseline;
        for path in VectorPath::ALL {
            if path.available() {
                widest = path;
            }
        }
        widest
    }

    /// Every path, narrowest first.
    pub const ALL: [VectorPath; 3] = [VectorPath::Baseline, VectorPath::Avx2, VectorPath::Avx512];

    /// Whether this CPU can run the path.
    pub fn available(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            match self {
                VectorPath::Baseline => true,
                VectorPath::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
                VectorPath::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            self == VectorPath::Baseline
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            VectorPath::Baseline if cfg!(target_arch = "wasm32") => "simd128 (f64x2)",
            VectorPath::Baseline => "baseline (SSE2, f64x2)",
            VectorPath::Avx2 => "AVX2 (f64x4)",
            VectorPath::Avx512 => "AVX-512 (f64x8)",
        }
    }
}

#[inline(always)]
fn sweep_dispatch<L: TransitionLaw, const ACCUMULATE: bool>(
    law: L,
    planar: bool,
    helix: bool,
    path: VectorPath,
    s: Sweep,
) {
    macro_rules! by_shape {
        ($f:ident) => {
            match (planar, helix) {
                (true, false) => $f::<L, ACCUMULATE, true, false>(law, s),
                (false, false) => $f::<L, ACCUMULATE, false, false>(law, s),
                (true, true) => $f::<L, ACCUMULATE, true, true>(law, s),
                (false, true) => $f::<L, ACCUMULATE, false, true>(law, s),
            }
        };
    }
    #[cfg(target_arch = "x86_64")]
    match path {
        // SAFETY: the CPU's support was checked at run time (`VectorPath::detect`).
        VectorPath::Avx512 => return unsafe { by_shape!(sweep_avx512) },
        VectorPath::Avx2 => return unsafe { by_shape!(sweep_avx2) },
        VectorPath::Baseline => {}
    }
    let _ = path;
    by_shape!(sweep)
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

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn sweep_avx512<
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

/// The nodes of one sweep: the interior nodes in a loop that vectorises, or the bit alone.
#[inline(always)]
fn sweep<L: TransitionLaw, const ACCUMULATE: bool, const PLANAR: bool, const HELIX: bool>(
    law: L,
    s: Sweep,
) {
    let len = s.u_here.len();
    match s.below_bit_n {
        None => {
            let mut s = s.trimmed(len);
            for i in 0..len {
                // Segment forces from u^j (tension positive).
                let above = s.k_above[i] * (s.u_here[i] - s.u_above[i]);
                let below = s.k_below[i] * (s.u_below[i] - s.u_here[i]);
                node::<L, false, PLANAR, HELIX>(law, &mut s, i, above, below);
            }
            // The window sums in a second, simpler pass over the same nodes (u^j is still
            // intact in its buffer): folded into the loop above they keep it from
            // vectorising, which made window steps about three times dearer.
            if ACCUMULATE {
                for i in 0..len {
                    let above = s.k_above[i] * (s.u_here[i] - s.u_above[i]);
                    let below = s.k_below[i] * (s.u_below[i] - s.u_here[i]);
                    let tn = 0.5 * (above + below);
                    let normal = contact_force::<PLANAR, HELIX>(
                        s.lateral_weight_n[i],
                        s.build[i],
                        s.walk[i],
                        s.helical_n[i],
                        s.helix_coefficient[i],
                        tn,
                    );
                    let (f, v) = (s.friction[i], s.v[i]);
                    accumulate(&mut s, i, tn, normal, f, v);
                }
            }
        }
        Some(below) => {
            let above = s.k_above[0] * (s.u_here[0] - s.u_above[0]);
            let mut s = s;
            node::<L, ACCUMULATE, PLANAR, HELIX>(law, &mut s, 0, above, below);
        }
    }
}

/// One node: contact force from its axial force, μ(v), the Iwan element clipped to ±μN, then
/// the leapfrog update, and (on window steps) the window sums. Branch-free so that the loop
/// vectorises; no floating-point contraction, so every instruction set gives the same bits.
#[inline(always)]
fn node<L: TransitionLaw, const ACCUMULATE: bool, const PLANAR: bool, const HELIX: bool>(
    law: L,
    s: &mut Sweep,
    i: usize,
    above: f64,
    below: f64,
) {
    let tn = 0.5 * (above + below);
    let normal = contact_force::<PLANAR, HELIX>(
        s.lateral_weight_n[i],
        s.build[i],
        s.walk[i],
        s.helical_n[i],
        s.helix_coefficient[i],
        tn,
    );
    let vi = s.v[i];
    let fs = law.mu(s.mu_static[i], s.mu_dynamic[i], vi.abs()) * normal;
    let cap = s.spring_normal_cap_n[i];
    let spring_normal = if HELIX && normal > cap { cap } else { normal };
    let f = clip(
        s.friction[i] + s.spring_per_normal[i] * spring_normal * vi,
        fs,
    );
    s.friction[i] = f;
    let force = below - above + s.steady_force_n[i] - f;
    let v_new = s.keep[i] * vi + s.gain[i] * force;
    s.v[i] = v_new;
    s.u_next[i] = s.u_here[i] + s.dt * v_new;
    if ACCUMULATE {
        accumulate(s, i, tn, normal, f, v_new);
    }
}

/// A node's share of the window sums: friction, contact and axial force, the axial force's
/// extremes, and the friction's work over the step at the new velocity.
#[inline(always)]
fn accumulate(s: &mut Sweep, i: usize, tn: f64, normal: f64, f: f64, v_new: f64) {
    s.friction_sum[i] += f;
    s.normal_sum[i] += normal;
    s.axial_sum[i] += tn;
    let (lo, hi) = (s.axial_min[i], s.axial_max[i]);
    s.axial_min[i] = if tn < lo { tn } else { lo };
    s.axial_max[i] = if tn > hi { tn } else { hi };
    s.friction_work[i] += f * v_new * s.dt;
}
