//! Stepping: one step j → j+1 of a simulation, with the hook boundary (Eq. 12), the sweep of
//! the nodes below it, the oscillators' point forces (Eq. 13) and the WOB at the bit (Eq. 14),
//! and the recorder's, the space-time map's and the energy audit's hooks. The step's three
//! vectorised parts (`sweep::Sweep`, `SegmentForces`, `FrictionLimits`) each enter the run's
//! vector path through `VectorPath::dispatch`.

use super::coefficients::ShapeField;
use super::sweep::{FrictionLimits, SegmentForces, Sweep};
use crate::dynamics::friction::TransitionLaw;
use crate::dynamics::recorder::WindowSums;
use crate::dynamics::simd::{SweepArrays, SweepInputs};
use crate::dynamics::{Drive, Simulation};

impl Simulation {
    /// One step j → j+1. `ACCUMULATE` adds this step to the window averages.
    #[inline(never)]
    pub(in crate::dynamics) fn step_once<L: TransitionLaw, const ACCUMULATE: bool>(
        &mut self,
        law: L,
    ) {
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
        if recording && self.recorder.reads_segment_forces(self.step) {
            self.simd.dispatch(SegmentForces {
                stiffness_n_per_m: k,
                displacement_m: &self.displacement_m[..n],
                out_n: &mut self.segment_force_n[..n - 1],
            });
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
        let space_time_step =
            recording && self.space_time.is_some() && self.recorder.is_series_step(self.step);
        if space_time_step && self.space_time.as_ref().is_some_and(|m| m.wants_next()) {
            let kept = &mut self.map_inputs;
            kept.velocity_before_m_s.clear();
            kept.velocity_before_m_s
                .extend_from_slice(&self.velocity_m_s);
            kept.displacement_before_m.clear();
            kept.displacement_before_m
                .extend_from_slice(&self.displacement_m);
        }

        // Interior nodes, then the bit: Iwan friction (Eq. 7) and the velocity/position update.
        self.sweep_nodes::<L, ACCUMULATE>(law, wob, top_segment_n);

        // Oscillators (Eq. 13): a point force at the tool's node. The update is linear in the
        // force, so adding its share after the sweep equals including it in the sweep.
        let mut previous = None;
        for k in 0..self.drives.len() {
            let work_j = self.drive(k, t, &mut previous);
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
            w.end_batch_step(hook_load_n, t + dt, bit_m, hook_m);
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
        let Some(map) = self.space_time.as_mut() else {
            return;
        };
        let c = &mut self.map_inputs;
        if map.wants_next() {
            self.simd.dispatch(FrictionLimits {
                law,
                model: &self.model,
                coefficients: &self.coefficients,
                segment_force_n: &self.segment_force_n,
                wob_n: wob,
                velocity_before_m_s: &c.velocity_before_m_s,
                out_n: &mut c.friction_limit_n,
                axial_n: &mut c.axial_force_n,
            });
        }
        // Each of the node's length, so that the closure's indexing needs one bounds check.
        let n = self.model.n_nodes();
        let (f, v_before) = (&self.friction_n[..n], &c.velocity_before_m_s[..n]);
        let (limits, axial) = (&c.friction_limit_n[..n], &c.axial_force_n[..n]);
        // u^j and the velocities before the step: the instant the probe series record.
        map.offer(t, v_before, &c.displacement_before_m, |i| {
            (
                crate::dynamics::space_time::node_state(f[i], limits[i], v_before[i]),
                axial[i],
            )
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
        let c = &self.coefficients;
        let mu = law.mu(c.mu_dynamic[0], c.mu_span[0], v0.abs());
        let fs = mu * normal;
        let ks = m.mu_static[0] * normal * self.inv_slip_m;
        let f = (self.friction_n[0] + ks * dt * v0).max(-fs).min(fs);
        self.friction_n[0] = f;
        if ACCUMULATE {
            // The hook node is outside the sweep; its window sums are kept here.
            let w = &mut self.recorder.window;
            let node = &mut w.nodes;
            let mut add = |field, x: f64| node.set(field, 0, node.get(field, 0) + x);
            add(WindowSums::FRICTION_SUM_N, f);
            add(WindowSums::NORMAL_SUM_N, normal);
            add(WindowSums::AXIAL_SUM_N, tn);
            add(WindowSums::FRICTION_WORK_J, f * v0 * dt);
            let (lo, hi) = (WindowSums::AXIAL_MIN_N, WindowSums::AXIAL_MAX_N);
            node.set(lo, 0, node.get(lo, 0).min(tn));
            node.set(hi, 0, node.get(hi, 0).max(tn));
        }
        let accel = (v0_next - v0) / dt;
        let hook_load_n = top_segment_n + self.coefficients.shape.get(ShapeField::STEADY_N, 0)
            - f
            - m.viscous_n_s_per_m[0] * v0_next
            - m.mass_kg[0] * accel;
        (hook_load_n, u0_next, v0_next)
    }

    /// Sweep every node below the hook one step, the interior nodes then the bit, in place.
    /// A node reads u^j of the node below from the buffer (not updated yet) and takes the
    /// force of the segment above from the node before it, which computed it from u^j too;
    /// so no node sees a neighbour's u^{j+1}, however the nodes are cut into vectors.
    /// `top_segment_n` is the force of the segment below the hook at u^j.
    #[inline(always)]
    fn sweep_nodes<L: TransitionLaw, const ACCUMULATE: bool>(
        &mut self,
        law: L,
        wob: f64,
        top_segment_n: f64,
    ) {
        let c = &self.coefficients;
        let nodes = SweepArrays::new(
            self.model.n_nodes(),
            SweepInputs {
                displacement_m: &mut self.displacement_m,
                velocity_m_s: &mut self.velocity_m_s,
                friction_n: &mut self.friction_n,
                shape: &c.shape,
                window: &mut self.recorder.window.nodes,
                stiffness_n_per_m: &self.model.segment_stiffness_n_per_m,
                keep: &c.keep,
                gain: &c.gain,
                spring_per_normal: &c.spring_per_normal,
                mu_dynamic: &c.mu_dynamic,
                mu_span: &c.mu_span,
            },
        );
        self.simd.dispatch(Sweep::<L, ACCUMULATE> {
            law,
            helix: self.helix,
            nodes,
            coefficients: c,
            top_segment_n,
            wob_n: wob,
        });
    }

    /// Oscillator `k` (Eq. 13) at time `t`: a point force at the tool's node, added to the
    /// step's new velocity and displacement. The update is linear in the force, so adding its
    /// share after the sweep equals including it there.
    /// Returns the tool's work over the step.
    #[inline(always)]
    fn drive(&mut self, k: usize, t: f64, previous: &mut Option<(usize, f64)>) -> f64 {
        let d = &self.drives[k];
        let ff = if t < d.start_time_s || d.amplitude_n == 0.0 {
            0.0
        } else {
            // `Drive::force_n`, with the waveform's value shared with the tool before when
            // both run the same waveform in phase (the paper's four tools do): the same
            // number without a sine per tool.
            let fraction = match *previous {
                Some((j, fraction)) if self.drives[j].in_phase_with(d) => fraction,
                _ => {
                    let cycles = (t - d.start_time_s) * d.frequency_hz;
                    d.waveform.fraction_at(cycles - cycles.floor())
                }
            };
            *previous = Some((k, fraction));
            d.amplitude_n * fraction
        };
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

impl Drive {
    /// Whether the two tools' waveforms have the same value at every time.
    fn in_phase_with(&self, other: &Drive) -> bool {
        self.start_time_s == other.start_time_s
            && self.frequency_hz == other.frequency_hz
            && self.waveform == other.waveform
    }
}

/// What the space-time map reads on its sample steps (buffers allocated once): the velocities
/// and displacements from before the step (the sweep updates both in place), and each node's
/// axial force and friction limit μ(v)·N.
#[derive(Clone, Debug)]
pub(in crate::dynamics) struct MapInputs {
    velocity_before_m_s: Vec<f64>,
    displacement_before_m: Vec<f64>,
    axial_force_n: Vec<f64>,
    friction_limit_n: Vec<f64>,
}

impl MapInputs {
    pub(in crate::dynamics) fn new(n_nodes: usize) -> MapInputs {
        MapInputs {
            velocity_before_m_s: Vec::with_capacity(n_nodes),
            displacement_before_m: Vec::with_capacity(n_nodes),
            axial_force_n: vec![0.0; n_nodes],
            friction_limit_n: vec![0.0; n_nodes],
        }
    }
}
