//! Buckling thresholds of a compressed string lying in the hole.
//!
//! Straight inclined hole: Dawson–Paslay sinusoidal F_sin = 2√(EI·w·sin θ / r) and
//! Chen–Cheatham helical F_hel = 2√2·√(EI·w·sin θ / r).
//! Curved hole (build or walk, curvature κ): the curved-hole sinusoidal load
//! F_sin = (2EIκ/r)·(1 + √(1 + r·w·sin θ/(EI·κ²))), which tends to Dawson–Paslay as κ → 0,
//! and the helical load taken as √2 times it (the straight-hole ratio).
//! Near vertical, where w·sin θ vanishes, the vertical-hole helical load 5.55·(EI·w²)^(1/3)
//! (Wu & Juvkam-Wold) and 2.55·(EI·w²)^(1/3) for sinusoidal are used as floors.
//! Here w is the buoyed weight per metre and r the radial clearance (D_hole − OD)/2.

use crate::case::Case;
use crate::string::StringModel;
use std::f64::consts::{PI, SQRT_2};

#[derive(Clone, Debug, PartialEq)]
pub struct BucklingLimits {
    /// Compressive force (positive) at which each node buckles sinusoidally and helically.
    pub sinusoidal_n: Vec<f64>,
    pub helical_n: Vec<f64>,
    /// True where the curved-hole form governs.
    pub curved: Vec<bool>,
}

/// Thresholds at every node of the grid.
pub fn limits(case: &Case, model: &StringModel) -> BucklingLimits {
    let n = model.n_nodes();
    let mut out = BucklingLimits {
        sinusoidal_n: Vec::with_capacity(n),
        helical_n: Vec::with_capacity(n),
        curved: Vec::with_capacity(n),
    };
    for i in 0..n {
        let seg = model.segment_section[i.min(n - 2)];
        let s = &case.string[seg];
        let ei = s.youngs_modulus_pa * PI / 64.0
            * (s.outer_diameter_m.powi(4) - s.inner_diameter_m.powi(4));
        let len = model.tributary_m[i];
        let w = (model.axial_weight_n[i].powi(2) + model.lateral_weight_n[i].powi(2)).sqrt() / len;
        let r = 0.5 * (model.hole_diameter_m[i] - model.outer_diameter_m[i]);
        let w_sin = model.lateral_weight_n[i] / len;
        let kappa = (model.build_factor[i].powi(2) + model.walk_factor[i].powi(2)).sqrt() / len;
        let vertical_floor = (ei * w * w).cbrt();
        let (sin, curved) = if kappa > 1e-9 {
            let f = 2.0 * ei * kappa / r * (1.0 + (1.0 + r * w_sin / (ei * kappa * kappa)).sqrt());
            (f, true)
        } else {
            (2.0 * (ei * w_sin / r).sqrt(), false)
        };
        out.sinusoidal_n.push(sin.max(2.55 * vertical_floor));
        out.helical_n
            .push((SQRT_2 * sin).max(5.55 * vertical_floor));
        out.curved.push(curved);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{paper_case, SurveyStation, Trajectory};

    #[test]
    fn horizontal_section_matches_chen_cheatham() {
        let case = paper_case();
        let model = StringModel::new(&case);
        let b = limits(&case, &model);
        let i = model.node_at(2500.0);
        let s = &case.string[0];
        let ei = s.youngs_modulus_pa * PI / 64.0
            * (s.outer_diameter_m.powi(4) - s.inner_diameter_m.powi(4));
        let w = model.lateral_weight_n[i] / model.tributary_m[i];
        let r = 0.5 * (0.2159 - 0.1397);
        let expected = 2.0 * SQRT_2 * (ei * w / r).sqrt();
        assert!((b.helical_n[i] - expected).abs() < 1e-9 * expected);
        assert!((b.helical_n[i] / b.sinusoidal_n[i] - SQRT_2).abs() < 1e-12);
        assert!(!b.curved[i]);
    }

    #[test]
    fn curved_form_tends_to_the_straight_one_at_small_curvature() {
        let mut case = paper_case();
        // A very gentle build: 90° over 90 km would be κ = 1.7e-5 rad/m.
        case.well.trajectory = Trajectory::Survey {
            stations: vec![
                SurveyStation {
                    md_m: 0.0,
                    inclination_deg: 60.0,
                    azimuth_deg: 0.0,
                },
                SurveyStation {
                    md_m: 3000.0,
                    inclination_deg: 60.003,
                    azimuth_deg: 0.0,
                },
            ],
        };
        let model = StringModel::new(&case);
        let b = limits(&case, &model);
        let i = model.node_at(1500.0);
        let s = &case.string[0];
        let ei = s.youngs_modulus_pa * PI / 64.0
            * (s.outer_diameter_m.powi(4) - s.inner_diameter_m.powi(4));
        let w_sin = model.lateral_weight_n[i] / model.tributary_m[i];
        let straight = 2.0 * (ei * w_sin / (0.5 * (0.2159 - 0.1397))).sqrt();
        assert!(b.curved[i]);
        assert!((b.sinusoidal_n[i] - straight).abs() < 0.01 * straight);
        // In the paper's 3°/30 m build the curvature raises the threshold well above that.
        let paper = paper_case();
        let pm = StringModel::new(&paper);
        let pb = limits(&paper, &pm);
        let j = pm.node_at(950.0);
        assert!(pb.curved[j]);
        let w45 = pm.lateral_weight_n[j] / pm.tributary_m[j];
        assert!(pb.sinusoidal_n[j] > 2.0 * (ei * w45 / (0.5 * (0.2159 - 0.1397))).sqrt());
    }
}
