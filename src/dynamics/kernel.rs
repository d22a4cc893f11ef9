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

pub(super) fn wide_simd_available() -> bool {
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
