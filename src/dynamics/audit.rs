//! The energy account of a run (for checks and tests): the work of gravity, the hook, the bit
//! and the tools against the change of kinetic and strain energy and what friction and drag
//! took. It closes to round-off; `tests/dynamics.rs` holds it to that.

use super::Simulation;

impl Simulation {
    /// Keep an energy account of every step from now on (slower; for checks and tests).
    pub fn enable_energy_audit(&mut self) {
        let strain = self.strain_energy_j(&self.displacement_m);
        let kinetic = kinetic_energy_j(&self.model.mass_kg, &self.velocity_m_s);
        self.audit = Some(Box::new(EnergyAudit {
            kinetic_start_j: kinetic,
            strain_start_j: strain,
            kinetic_end_j: kinetic,
            strain_end_j: strain,
            ..Default::default()
        }));
    }

    /// The energy account so far, if enabled.
    pub fn energy_audit(&self) -> Option<&EnergyAudit> {
        self.audit.as_deref()
    }

    /// Strain energy of the segments at displacement `u`.
    pub fn strain_energy_j(&self, u: &[f64]) -> f64 {
        let k = &self.model.segment_stiffness_n_per_m;
        (0..k.len())
            .map(|s| 0.5 * k[s] * (u[s + 1] - u[s]).powi(2))
            .sum()
    }

    /// Add step j's work and dissipation to the audit. Forces at j act over the centred
    /// displacement Δt·(v^{j−1/2} + v^{j+1/2})/2: the inertial part then telescopes into the
    /// change of ½·m·v² at half steps, and the elastic part into the change of the
    /// scheme's strain energy ½·Σ k·e^{j}·e^{j+1}, so the account closes to round-off.
    pub(super) fn account_energy(&mut self, t: f64, wob: f64, hook_load_n: f64) {
        let dt = self.dt_s;
        let m = &self.model;
        let n = m.n_nodes();
        let mut a = self.audit.take().expect("audit on");
        let v_new = &self.velocity_m_s;
        let disp = |i: usize| 0.5 * dt * (a.velocity_before[i] + v_new[i]);
        for (i, v) in v_new.iter().enumerate() {
            let d = disp(i);
            a.gravity_work_j += m.axial_weight_n[i] * d;
            a.friction_work_j += self.friction_n[i] * d;
            a.viscous_work_j += m.viscous_n_s_per_m[i] * (v + m.annular_velocity_m_s[i]) * d;
        }
        a.hook_work_j += -hook_load_n * disp(0);
        a.bit_work_j += -wob * disp(n - 1);
        for drive in &self.drives {
            a.oscillator_work_j += drive.force_n(t) * disp(drive.node);
        }
        a.kinetic_end_j = kinetic_energy_j(&m.mass_kg, v_new);
        // Leapfrog's own strain energy between steps j and j+1: ½·Σ k·e^j·e^{j+1}, with the
        // extension e^j taken from u^{j+1} − Δt·v^{j+1/2}. With it the balance is exact.
        let u = &self.displacement_m;
        let k = &m.segment_stiffness_n_per_m;
        a.strain_end_j = (0..n - 1)
            .map(|s| {
                let e1 = u[s + 1] - u[s];
                let e0 = e1 - dt * (v_new[s + 1] - v_new[s]);
                0.5 * k[s] * e0 * e1
            })
            .sum();
        self.audit = Some(a);
    }
}

fn kinetic_energy_j(mass_kg: &[f64], v: &[f64]) -> f64 {
    mass_kg.iter().zip(v).map(|(m, v)| 0.5 * m * v * v).sum()
}

/// Where the energy of a run went: work done on the string by gravity, the hook, the bit and
/// the oscillators, against the change of its kinetic and strain energy and what friction
/// (including the Iwan springs' stored part) and viscous drag took.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct EnergyAudit {
    pub kinetic_start_j: f64,
    pub strain_start_j: f64,
    pub kinetic_end_j: f64,
    pub strain_end_j: f64,
    pub gravity_work_j: f64,
    pub hook_work_j: f64,
    pub bit_work_j: f64,
    pub oscillator_work_j: f64,
    pub friction_work_j: f64,
    pub viscous_work_j: f64,
    #[serde(skip)]
    pub(super) velocity_before: Vec<f64>,
}

impl EnergyAudit {
    /// Work in minus (energy gained plus energy dissipated): zero for an exact balance.
    pub fn imbalance_j(&self) -> f64 {
        let work =
            self.gravity_work_j + self.hook_work_j + self.bit_work_j + self.oscillator_work_j;
        let gained =
            (self.kinetic_end_j - self.kinetic_start_j) + (self.strain_end_j - self.strain_start_j);
        work - gained - self.friction_work_j - self.viscous_work_j
    }

    /// The scale the imbalance is judged against: the largest single term.
    pub fn scale_j(&self) -> f64 {
        [
            self.gravity_work_j,
            self.hook_work_j,
            self.bit_work_j,
            self.oscillator_work_j,
            self.friction_work_j,
            self.viscous_work_j,
            self.kinetic_end_j - self.kinetic_start_j,
            self.strain_end_j - self.strain_start_j,
        ]
        .iter()
        .fold(0.0, |m, x| m.max(x.abs()))
    }
}
