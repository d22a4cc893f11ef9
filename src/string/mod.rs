//! The string discretised along MD: per-segment stiffness and per-node (lumped) properties.
//!
//! Nodes run from the hook (node 0, MD 0) to the bit (node n, MD = TD) on a uniform grid.
//! Segment k joins nodes k and k+1 and carries the properties of the string section at its
//! midpoint, so continuity of displacement and force at section joints (Eq. 15) holds by
//! construction. Each node carries half of each adjacent segment (mass, weight, contact).

pub mod buckling;
mod node_array;

pub use node_array::{NodeArray, NodeBlocks};

use crate::case::{Case, NormalForceModel};
use crate::well::WellPath;
use std::f64::consts::PI;

pub const GRAVITY_M_S2: f64 = 9.80665;

/// Properties of the discretised string, structure-of-arrays for the time loop.
#[derive(Clone, Debug)]
pub struct StringModel {
    pub ds_m: f64,
    /// MD of each node.
    pub md_m: Vec<f64>,
    /// Tributary length of each node (Δs, halved at both ends).
    pub tributary_m: Vec<f64>,
    /// EA/Δs of each segment.
    pub segment_stiffness_n_per_m: Vec<f64>,
    /// Axial wave speed √(E/ρ_s) of each segment.
    pub segment_wave_speed_m_s: Vec<f64>,
    /// String section index of each segment (0 = the bottom section).
    pub segment_section: Vec<usize>,
    pub mass_kg: Vec<f64>,
    /// Buoyed weight along the hole axis, q_e·cos θ·ℓ (positive down).
    pub axial_weight_n: Vec<f64>,
    /// The weight part of the contact force, q_e·sin θ·ℓ (or the paper's ρ_s A_s g sin θ·ℓ).
    pub lateral_weight_n: NodeArray,
    /// Multipliers of the node's axial force in the contact force: dθ/ds·ℓ and sin θ·dφ/ds·ℓ.
    pub build_factor: NodeArray,
    pub walk_factor: NodeArray,
    /// Whether any node's walk factor is not zero (where none is, the contact force needs no
    /// square root).
    pub walks: bool,
    /// The trajectory's dθ/ds and sin θ·dφ/ds at each node, and the buoyed weight per metre
    /// q_e, whatever contact model the dynamics use (buckling needs them).
    pub build_rate_rad_per_m: Vec<f64>,
    pub walk_rate_rad_per_m: Vec<f64>,
    pub buoyed_weight_n_per_m: Vec<f64>,
    /// The helical buckling load of each node (`buckling::limits`), for the lock-up margins and
    /// the helix's contact.
    pub helical_n: NodeArray,
    /// With `friction.buckling_contact`: r·ℓ/(4EI), which times F² is the helix's extra wall
    /// contact over the node (Mitchell). Empty when off.
    pub helix_contact_per_n2: Vec<f64>,
    /// Viscous drag coefficient π·D_o·C·ℓ of Eq. 6 (N per m/s).
    pub viscous_n_s_per_m: Vec<f64>,
    /// Upward speed of the annular return flow at the node.
    pub annular_velocity_m_s: Vec<f64>,
    pub mu_static: Vec<f64>,
    pub mu_dynamic: Vec<f64>,
    pub inclination_rad: Vec<f64>,
    pub hole_diameter_m: Vec<f64>,
    pub outer_diameter_m: Vec<f64>,
    /// Steel cross-section of each node's section (for stress), m².
    pub steel_area_m2: Vec<f64>,
    pub path: WellPath,
}

/// Segment count for a string of `length_m` at a requested step, in f64 so that no step can
/// overflow it (a step of 1e-300 m gives about 3e303): validation compares this with its node
/// limit before any grid is built.
pub fn segment_count_f64(length_m: f64, ds_m: f64) -> f64 {
    let n = (length_m / ds_m).round();
    if n.is_nan() {
        2.0
    } else {
        n.max(2.0)
    }
}

/// The largest segment count `segment_count` returns. Validation refuses far fewer nodes; the
/// bound only keeps `count + 1` and the grid's byte sizes from wrapping around for a case that
/// was not validated.
pub const MAX_SEGMENTS: usize = i32::MAX as usize;

/// Segment count for a string of `length_m` at a requested step; the step is then length/count.
pub fn segment_count(length_m: f64, ds_m: f64) -> usize {
    segment_count_f64(length_m, ds_m).min(MAX_SEGMENTS as f64) as usize
}

/// Per-metre properties of one string section in its hole and fluid.
struct SectionProps {
    ea_n: f64,
    linear_mass_kg_m: f64,
    wave_speed_m_s: f64,
    buoyed_weight_n_m: f64,
    air_weight_n_m: f64,
    od_m: f64,
    steel_area_m2: f64,
}

impl StringModel {
    /// Build the grid. Expects a validated case.
    pub fn new(case: &Case) -> StringModel {
        let td = case.well.td_md_m;
        let n_seg = segment_count(td, case.numerics.ds_m);
        let ds = td / n_seg as f64;
        let n_nodes = n_seg + 1;
        let path = WellPath::from_well(&case.well);
        let fluid = &case.fluid;

        let sections: Vec<SectionProps> = case
            .string
            .iter()
            .map(|s| {
                // The body's steel carries the load; all the steel (joints too) is buoyed.
                let body_mass_kg_m = s.plain_end_mass_kg_per_m.unwrap_or(s.linear_mass_kg_per_m);
                let steel_area_m2 = body_mass_kg_m / s.density_kg_m3;
                let q_e = buoyed_weight_n_per_m(s, fluid.density_kg_m3, fluid.density_kg_m3);
                SectionProps {
                    ea_n: s.youngs_modulus_pa * steel_area_m2,
                    linear_mass_kg_m: s.linear_mass_kg_per_m,
                    // √(EA/m): the body's stiffness over the whole mass (√(E/ρ) for plain pipe).
                    wave_speed_m_s: (s.youngs_modulus_pa / s.density_kg_m3
                        * (body_mass_kg_m / s.linear_mass_kg_per_m))
                        .sqrt(),
                    buoyed_weight_n_m: q_e,
                    air_weight_n_m: s.linear_mass_kg_per_m * GRAVITY_M_S2,
                    od_m: s.outer_diameter_m,
                    steel_area_m2,
                }
            })
            .collect();
        // Section boundaries measured up from the bit: section k spans [bottom_k, top_k) of
        // distance-from-bit; the top section runs to the surface.
        let mut section_top_from_bit = Vec::with_capacity(sections.len());
        let mut acc = 0.0;
        for (k, s) in case.string.iter().enumerate() {
            acc += if k + 1 == case.string.len() {
                f64::INFINITY
            } else {
                s.length_m
            };
            section_top_from_bit.push(acc);
        }
        let section_at = |md: f64| -> usize {
            let from_bit = td - md;
            section_top_from_bit
                .partition_point(|&top| top <= from_bit)
                .min(sections.len() - 1)
        };

        let md_m: Vec<f64> = (0..n_nodes).map(|i| i as f64 * ds).collect();
        let segment_section: Vec<usize> = (0..n_seg)
            .map(|k| section_at((k as f64 + 0.5) * ds))
            .collect();
        let segment_stiffness_n_per_m = segment_section
            .iter()
            .map(|&s| sections[s].ea_n / ds)
            .collect();
        let segment_wave_speed_m_s = segment_section
            .iter()
            .map(|&s| sections[s].wave_speed_m_s)
            .collect();

        let mut m = StringModel {
            ds_m: ds,
            tributary_m: vec![0.0; n_nodes],
            segment_stiffness_n_per_m,
            segment_wave_speed_m_s,
            segment_section: segment_section.clone(),
            mass_kg: vec![0.0; n_nodes],
            axial_weight_n: vec![0.0; n_nodes],
            lateral_weight_n: NodeArray::filled(n_nodes, 0.0),
            build_factor: NodeArray::filled(n_nodes, 0.0),
            walk_factor: NodeArray::filled(n_nodes, 0.0),
            walks: false,
            build_rate_rad_per_m: vec![0.0; n_nodes],
            walk_rate_rad_per_m: vec![0.0; n_nodes],
            buoyed_weight_n_per_m: vec![0.0; n_nodes],
            helical_n: NodeArray::filled(0, 0.0),
            helix_contact_per_n2: Vec::new(),
            viscous_n_s_per_m: vec![0.0; n_nodes],
            annular_velocity_m_s: vec![0.0; n_nodes],
            mu_static: vec![0.0; n_nodes],
            mu_dynamic: vec![0.0; n_nodes],
            inclination_rad: vec![0.0; n_nodes],
            hole_diameter_m: vec![0.0; n_nodes],
            outer_diameter_m: vec![0.0; n_nodes],
            steel_area_m2: vec![0.0; n_nodes],
            md_m,
            path,
        };

        for i in 0..n_nodes {
            let md = m.md_m[i];
            let p = m.path.at(md);
            let hole = hole_section_at(case, md);
            let d_hole = hole.diameter_m;
            let mu_s = hole.mu_static.unwrap_or(case.friction.mu_static);
            let mu_d = hole.mu_dynamic.unwrap_or(case.friction.mu_dynamic);
            // The two half segments either side of the node.
            let halves: [Option<usize>; 2] = [
                if i > 0 {
                    Some(segment_section[i - 1])
                } else {
                    None
                },
                if i < n_seg {
                    Some(segment_section[i])
                } else {
                    None
                },
            ];
            let (mut len, mut mass, mut q_e, mut q_air, mut visc, mut od_len) =
                (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            for s in halves.iter().flatten() {
                let sp = &sections[*s];
                let h = 0.5 * ds;
                len += h;
                mass += sp.linear_mass_kg_m * h;
                q_e += sp.buoyed_weight_n_m * h;
                q_air += sp.air_weight_n_m * h;
                od_len += sp.od_m * h;
                // Eq. 6: C = 2ζλ / (D_o ln(D_w/D_o)); drag per length π D_o C (u̇ + v).
                let c = 2.0 * case.fluid.viscosity_pa_s * case.fluid.eccentricity_coefficient
                    / (sp.od_m * libm::log(d_hole / sp.od_m));
                visc += PI * sp.od_m * c * h;
            }
            let od = od_len / len;
            let sec = &sections[section_at(md.min(td - 1e-9))];
            let (sin_t, cos_t) = libm::sincos(p.inclination_rad);
            m.tributary_m[i] = len;
            m.mass_kg[i] = mass;
            m.axial_weight_n[i] = q_e * cos_t;
            m.build_rate_rad_per_m[i] = p.build_rate_rad_per_m;
            m.walk_rate_rad_per_m[i] = p.walk_rate_rad_per_m;
            m.buoyed_weight_n_per_m[i] = q_e / len;
            match case.friction.normal_force {
                NormalForceModel::SoftString => {
                    m.lateral_weight_n[i] = q_e * sin_t;
                    m.build_factor[i] = p.build_rate_rad_per_m * len;
                    m.walk_factor[i] = p.walk_rate_rad_per_m * len;
                }
                NormalForceModel::Paper => {
                    m.lateral_weight_n[i] = q_air * sin_t;
                }
            }
            m.viscous_n_s_per_m[i] = visc;
            let annulus_m2 = PI / 4.0 * (d_hole * d_hole - od * od);
            m.annular_velocity_m_s[i] = case.fluid.flow_rate_m3_per_s / annulus_m2;
            m.mu_static[i] = mu_s;
            m.mu_dynamic[i] = mu_d;
            m.inclination_rad[i] = p.inclination_rad;
            m.hole_diameter_m[i] = d_hole;
            m.outer_diameter_m[i] = od;
            m.steel_area_m2[i] = sec.steel_area_m2;
        }
        let b = buckling::limits(case, &m);
        if case.friction.buckling_contact {
            m.helix_contact_per_n2 = (0..n_nodes)
                .map(|i| b.clearance_m[i] * m.tributary_m[i] / (4.0 * b.bending_stiffness_n_m2[i]))
                .collect();
        }
        m.helical_n = NodeArray::from_slice(&b.helical_n);
        m.walks = m.walk_factor.iter().any(|&w| w != 0.0);
        m
    }

    /// Whether the contact force includes the helix's wall contact.
    pub fn has_helix_contact(&self) -> bool {
        !self.helix_contact_per_n2.is_empty()
    }

    /// The helix's wall contact over node i at node axial force `tension_n` (0 unless the
    /// compression is past the helical load).
    #[inline(always)]
    pub fn helix_contact_n(&self, i: usize, tension_n: f64) -> f64 {
        match (self.helical_n.get(i), self.helix_contact_per_n2.get(i)) {
            (Some(&hel), Some(&c)) if -tension_n > hel => c * tension_n * tension_n,
            _ => 0.0,
        }
    }

    /// Weight along the hole minus the return flow's drag on a string at rest: the steady
    /// axial load of node i, the same in the static state and in the dynamics.
    #[inline]
    pub fn steady_axial_force_n(&self, i: usize) -> f64 {
        self.axial_weight_n[i] - self.viscous_n_s_per_m[i] * self.annular_velocity_m_s[i]
    }

    pub fn n_nodes(&self) -> usize {
        self.md_m.len()
    }

    /// Node nearest a measured depth.
    pub fn node_at(&self, md_m: f64) -> usize {
        ((md_m / self.ds_m).round().max(0.0) as usize).min(self.n_nodes() - 1)
    }

    /// Contact force on node i at node axial force `tension_n` (soft-string, Johancsik).
    #[inline(always)]
    pub fn normal_force_n(&self, i: usize, tension_n: f64) -> f64 {
        normal_force(
            self.lateral_weight_n[i],
            self.build_factor[i],
            self.walk_factor[i],
            tension_n,
        ) + self.helix_contact_n(i, tension_n)
    }

    /// Stable explicit time step: 2/ω_max with ω_max² bounded by Gershgorin's row sums of
    /// M⁻¹K, including the friction springs' stiffness at `friction_stiffness_n_per_m`.
    pub fn stable_time_step_s(&self, friction_stiffness_n_per_m: &[f64]) -> f64 {
        let n = self.n_nodes();
        let k = &self.segment_stiffness_n_per_m;
        let mut omega2_max: f64 = 0.0;
        for i in 1..n {
            let above = k[i - 1];
            let below = if i < n - 1 { k[i] } else { 0.0 };
            let row = 2.0 * (above + below) + friction_stiffness_n_per_m[i];
            omega2_max = omega2_max.max(row / self.mass_kg[i]);
        }
        2.0 / omega2_max.sqrt()
    }
}

/// Buoyed weight per metre of a string section (Eq. 3) with `inside_kg_m3` of fluid in the bore
/// and `outside_kg_m3` in the annulus: its weight in air, less the outside fluid's weight over
/// the steel's own volume (the nominal mass over the steel density, so tool joints and upsets
/// are buoyed as the mass that describes them), less the weight of the outside fluid the bore
/// holds in place of the inside fluid. With one fluid it is the buoyancy factor's
/// m·g·(1 − ρ_f/ρ_s), whatever the diameters say.
pub fn buoyed_weight_n_per_m(
    section: &crate::case::StringSection,
    inside_kg_m3: f64,
    outside_kg_m3: f64,
) -> f64 {
    let steel_volume_m3_per_m = section.linear_mass_kg_per_m / section.density_kg_m3;
    let bore_m2 = PI / 4.0 * section.inner_diameter_m * section.inner_diameter_m;
    (section.linear_mass_kg_per_m
        - outside_kg_m3 * steel_volume_m3_per_m
        - (outside_kg_m3 - inside_kg_m3) * bore_m2)
        * GRAVITY_M_S2
}

/// N = √((T·walk)² + (W_lat − T·build)²): tension in a build lifts the pipe off the low side,
/// compression presses it down.
#[inline(always)]
pub fn normal_force(lateral_weight_n: f64, build: f64, walk: f64, tension_n: f64) -> f64 {
    let a = tension_n * walk;
    let b = lateral_weight_n - tension_n * build;
    (a * a + b * b).sqrt()
}

/// The hole section at a measured depth (the last one below its bottom).
pub fn hole_section_at(case: &Case, md_m: f64) -> &crate::case::HoleSection {
    let k = case.hole.partition_point(|h| h.bottom_md_m < md_m);
    &case.hole[k.min(case.hole.len() - 1)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_counts_of_any_step_stay_in_range() {
        assert_eq!(segment_count(3000.0, 3.0), 1000);
        assert_eq!(segment_count(3000.0, 2000.0), 2);
        // A denormal or tiny step saturates instead of wrapping (issue 15).
        assert_eq!(segment_count_f64(3000.0, 1e-300), 3e303);
        assert_eq!(segment_count(3000.0, 1e-300), MAX_SEGMENTS);
        assert_eq!(segment_count(3000.0, 5e-324), MAX_SEGMENTS);
        assert!(segment_count(3000.0, 5e-324).checked_add(1).is_some());
        for ds in [0.0, -1.0, f64::NAN, f64::INFINITY, -0.0] {
            let n = segment_count(3000.0, ds);
            assert!((2..=MAX_SEGMENTS).contains(&n), "Δs = {ds}: {n}");
        }
    }
}
