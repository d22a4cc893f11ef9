//! Buckling thresholds of a compressed string lying in the hole, and the helix's wall contact.
//! Here, beside the string's per-node properties, because the model needs them for the helix's
//! contact (`friction.buckling_contact`); `statics::buckling` is the same module.
//!
//! The onset loads come from one balance, Dawson & Paslay's (SPE 11167, 1984) stability of a
//! pipe on the low side of a straight hole, F² = 4·EI·w_n/r for sinusoidal and Chen, Lin &
//! Cheatham's (SPE 19176, 1990) F² = 8·EI·w_n/r for helical buckling, with w_n the lateral
//! load per metre that holds the pipe against the wall. In a curved hole w_n is not the weight
//! alone: compression F in a hole of curvature vector κ adds F·|κ| directed away from the centre
//! of curvature (Mitchell, "A buckling criterion for constant-curvature wellbores", SPE J 1999;
//! He & Kyllingstad, SPE 25370, 1995). In the frame of the hole's high side and its right,
//!
//!   w_n(F) = |(w·sin θ + F·dθ/ds, F·sin θ·dφ/ds)|,
//!
//! so in a build (dθ/ds > 0) curvature and gravity add, in a drop they oppose, and a turn adds
//! its part at right angles (as a vector, not a scalar). The threshold is the smallest F > 0
//! with F² = c·w_n(F), c = 4EI/r or 8EI/r; in a pure build this is Mitchell's closed form
//! F_sin = (2EIκ/r)·(1 + √(1 + r·w·sin θ/(EI·κ²))), in a drop the same with −1 for +1.
//! Near vertical, where w_n vanishes, Wu & Juvkam-Wold's (SPE 25773, 1993) vertical-hole loads
//! 2.55·(EI·w²)^(1/3) (sinusoidal) and 5.55·(EI·w²)^(1/3) (helical) are used as floors.
//!
//! The loads use the buoyed weight and the trajectory's curvature whatever contact model the
//! dynamics use (`friction.normal_force`): buckling is a property of the pipe in its hole.
//! r is the radial clearance (D_hole − OD)/2.

use super::StringModel;
use crate::case::Case;
use std::f64::consts::PI;

/// Helical buckling in hole inclined more than this is lock-up (the helix's wall contact adds
/// to the friction that the weight of an inclined string has to overcome); above it, in
/// near-vertical hole, it is vertical buckling: advice (heavier pipe, less WOB), for the wall
/// contact a helix adds there, r·F²/(4EI), is small against the string's weight.
pub const LOCKUP_MIN_INCLINATION_DEG: f64 = 10.0;

#[derive(Clone, Debug, PartialEq)]
pub struct BucklingLimits {
    /// Compressive force (positive) at which each node buckles sinusoidally and helically.
    pub sinusoidal_n: Vec<f64>,
    pub helical_n: Vec<f64>,
    /// True where the curved-hole form governs.
    pub curved: Vec<bool>,
    /// Bending stiffness EI and radial clearance r of each node, for the helix's contact.
    pub bending_stiffness_n_m2: Vec<f64>,
    pub clearance_m: Vec<f64>,
}

/// Bending stiffness of a pipe: E·π/64·(OD⁴ − ID⁴).
pub fn bending_stiffness_n_m2(youngs_modulus_pa: f64, od_m: f64, id_m: f64) -> f64 {
    youngs_modulus_pa * PI / 64.0 * (od_m.powi(4) - id_m.powi(4))
}

/// Lateral load per metre holding the pipe to the wall under compression `f_n`.
fn lateral_load_n_per_m(
    w_sin_n_per_m: f64,
    build_rad_per_m: f64,
    walk_rad_per_m: f64,
    f_n: f64,
) -> f64 {
    let high_side = w_sin_n_per_m + f_n * build_rad_per_m;
    let right = f_n * walk_rad_per_m;
    (high_side * high_side + right * right).sqrt()
}

/// The smallest F > 0 with F² = c·w_n(F): where compression first overcomes the lateral load
/// that keeps the pipe straight on the wall. Returns 0 when w_n(0) = 0 and the curvature adds
/// nothing (a straight vertical hole: the vertical floors then govern).
pub fn onset_load_n(c: f64, w_sin_n_per_m: f64, build_rad_per_m: f64, walk_rad_per_m: f64) -> f64 {
    let g = |f: f64| {
        f * f - c * lateral_load_n_per_m(w_sin_n_per_m, build_rad_per_m, walk_rad_per_m, f)
    };
    let kappa = libm::hypot(build_rad_per_m, walk_rad_per_m);
    if c.is_nan() || c <= 0.0 || (w_sin_n_per_m <= 0.0 && kappa == 0.0) {
        return 0.0;
    }
    // g(0) ≤ 0 and g grows like F²: step out geometrically to the first F with g > 0, then
    // bisect. The step is small enough (4 %) that a dip of g back below zero between two
    // samples would need a curvature no drillable hole has.
    let scale = (c * w_sin_n_per_m.max(0.0)).sqrt().max(c * kappa).max(1.0);
    let mut lo = 0.0;
    let mut hi = 1e-3 * scale;
    while g(hi) <= 0.0 {
        lo = hi;
        hi *= 1.04;
        if hi > 1e12 {
            return hi;
        }
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if g(mid) <= 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// Thresholds at every node of the grid.
pub fn limits(case: &Case, model: &StringModel) -> BucklingLimits {
    let n = model.n_nodes();
    let mut out = BucklingLimits {
        sinusoidal_n: Vec::with_capacity(n),
        helical_n: Vec::with_capacity(n),
        curved: Vec::with_capacity(n),
        bending_stiffness_n_m2: Vec::with_capacity(n),
        clearance_m: Vec::with_capacity(n),
    };
    for i in 0..n {
        let seg = model.segment_section[i.min(n - 2)];
        let s = &case.string[seg];
        let ei =
            bending_stiffness_n_m2(s.youngs_modulus_pa, s.outer_diameter_m, s.inner_diameter_m);
        let w = model.buoyed_weight_n_per_m[i];
        let r = 0.5 * (model.hole_diameter_m[i] - model.outer_diameter_m[i]);
        let w_sin = w * libm::sin(model.inclination_rad[i]);
        let (build, walk) = (model.build_rate_rad_per_m[i], model.walk_rate_rad_per_m[i]);
        let curved = libm::hypot(build, walk) > 1e-9;
        let vertical_floor = libm::cbrt((ei * w * w).abs());
        let sin = onset_load_n(4.0 * ei / r, w_sin, build, walk);
        let hel = onset_load_n(8.0 * ei / r, w_sin, build, walk);
        out.sinusoidal_n.push(sin.max(2.55 * vertical_floor));
        out.helical_n.push(hel.max(5.55 * vertical_floor));
        out.curved.push(curved);
        out.bending_stiffness_n_m2.push(ei);
        out.clearance_m.push(r);
    }
    out
}

/// Extra wall contact per metre of a helically buckled pipe under compression F, Mitchell's
/// r·F²/(4EI) (SPE 14729, 1986). Zero below the helical load. (Past the sinusoidal load but
/// below the helical one the contact added is small and is left out.)
pub fn helix_contact_n_per_m(
    compression_n: f64,
    helical_n: f64,
    ei_n_m2: f64,
    clearance_m: f64,
) -> f64 {
    if compression_n > helical_n && ei_n_m2 > 0.0 {
        clearance_m * compression_n * compression_n / (4.0 * ei_n_m2)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{paper_case, SurveyStation, Trajectory};
    use std::f64::consts::SQRT_2;

    #[test]
    fn horizontal_section_matches_chen_cheatham() {
        let case = paper_case();
        let model = StringModel::new(&case);
        let b = limits(&case, &model);
        let i = model.node_at(2500.0);
        let s = &case.string[0];
        let ei =
            bending_stiffness_n_m2(s.youngs_modulus_pa, s.outer_diameter_m, s.inner_diameter_m);
        let w = model.lateral_weight_n[i] / model.tributary_m[i];
        let r = 0.5 * (0.2159 - 0.1397);
        let expected = 2.0 * SQRT_2 * (ei * w / r).sqrt();
        assert!((b.helical_n[i] - expected).abs() < 1e-9 * expected);
        assert!((b.helical_n[i] / b.sinusoidal_n[i] - SQRT_2).abs() < 1e-9);
        assert!(!b.curved[i]);
    }

    /// Mitchell's closed forms, by hand: build F = (cκ/2)(1 + √(1 + 4w/(cκ²))), drop the
    /// same with −1, and a turn where F⁴ = c²(w² + F²κ²) is a quadratic in F².
    #[test]
    fn build_drop_and_turn_match_the_closed_forms() {
        let (ei, r, w) = (4.0e6, 0.038, 250.0);
        let c = 8.0 * ei / r;
        let kappa = 3f64.to_radians() / 30.0;
        let build = 0.5 * c * kappa * (1.0 + (1.0 + 4.0 * w / (c * kappa * kappa)).sqrt());
        let drop = 0.5 * c * kappa * (-1.0 + (1.0 + 4.0 * w / (c * kappa * kappa)).sqrt());
        let f2 = 0.5 * (c * c * kappa * kappa + ((c * kappa).powi(4) + 4.0 * c * c * w * w).sqrt());
        let turn = f2.sqrt();
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        assert!(rel(onset_load_n(c, w, kappa, 0.0), build) < 1e-9);
        assert!(rel(onset_load_n(c, w, -kappa, 0.0), drop) < 1e-9);
        assert!(rel(onset_load_n(c, w, 0.0, kappa), turn) < 1e-9);
        // A drop lowers the load below the straight hole's, a build and a turn raise it, and
        // the turn (at right angles) less than a build of the same curvature.
        let straight = (c * w).sqrt();
        assert!(drop < straight && straight < turn && turn < build);
    }

    /// An S-well dropping from 30°: the drop's load is below the straight hole's at 30°, not
    /// above it as |κ| would make it.
    #[test]
    fn a_drop_section_buckles_sooner_than_a_tangent() {
        let mut case = paper_case();
        case.well.trajectory = Trajectory::Survey {
            stations: vec![
                SurveyStation {
                    md_m: 0.0,
                    inclination_deg: 0.0,
                    azimuth_deg: 0.0,
                },
                SurveyStation {
                    md_m: 500.0,
                    inclination_deg: 0.0,
                    azimuth_deg: 0.0,
                },
                SurveyStation {
                    md_m: 800.0,
                    inclination_deg: 30.0,
                    azimuth_deg: 0.0,
                },
                SurveyStation {
                    md_m: 1500.0,
                    inclination_deg: 30.0,
                    azimuth_deg: 0.0,
                },
                SurveyStation {
                    md_m: 1800.0,
                    inclination_deg: 0.0,
                    azimuth_deg: 0.0,
                },
            ],
        };
        case.well.td_md_m = 2500.0;
        case.hole.last_mut().unwrap().bottom_md_m = 2500.0;
        let model = StringModel::new(&case);
        let b = limits(&case, &model);
        let tangent = model.node_at(1200.0);
        let dropping = model.node_at(1550.0);
        assert!(b.curved[dropping] && model.build_rate_rad_per_m[dropping] < 0.0);
        let inc = model.inclination_rad[dropping];
        let s = &case.string[0];
        let ei =
            bending_stiffness_n_m2(s.youngs_modulus_pa, s.outer_diameter_m, s.inner_diameter_m);
        let r = b.clearance_m[dropping];
        let w_sin = model.buoyed_weight_n_per_m[dropping] * libm::sin(inc);
        let straight_here = 2.0 * SQRT_2 * (ei * w_sin / r).sqrt();
        assert!(b.helical_n[dropping] < straight_here);
        assert!(b.helical_n[dropping] < b.helical_n[tangent]);
    }

    #[test]
    fn the_paper_contact_option_leaves_the_buckling_loads_alone() {
        let soft = paper_case();
        let mut paper = soft.clone();
        paper.friction.normal_force = crate::case::NormalForceModel::Paper;
        let (ms, mp) = (StringModel::new(&soft), StringModel::new(&paper));
        assert_eq!(limits(&soft, &ms), limits(&paper, &mp));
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
        let ei =
            bending_stiffness_n_m2(s.youngs_modulus_pa, s.outer_diameter_m, s.inner_diameter_m);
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
