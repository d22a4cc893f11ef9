//! Well trajectory: survey stations joined by minimum curvature, evaluated at any measured depth.

use crate::case::{SurveyStation, Trajectory, Well};

/// One station, inside the solver: radians, unit tangent (north, east, down) and position.
#[derive(Clone, Copy, Debug)]
struct Station {
    md_m: f64,
    tangent: [f64; 3],
    position_m: [f64; 3],
}

/// What the string needs to know of the hole at one measured depth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPoint {
    pub inclination_rad: f64,
    pub azimuth_rad: f64,
    /// Total curvature (dogleg severity) in rad/m.
    pub curvature_rad_per_m: f64,
    /// dθ/ds, the build rate (negative when dropping).
    pub build_rate_rad_per_m: f64,
    /// sin θ · dφ/ds, the walk part of the curvature (its sign does not matter to contact force).
    pub walk_rate_rad_per_m: f64,
    /// North, east, true vertical depth.
    pub position_m: [f64; 3],
}

#[derive(Clone, Debug)]
pub struct WellPath {
    stations: Vec<Station>,
}

fn tangent(inclination_rad: f64, azimuth_rad: f64) -> [f64; 3] {
    [
        libm::sin(inclination_rad) * libm::cos(azimuth_rad),
        libm::sin(inclination_rad) * libm::sin(azimuth_rad),
        libm::cos(inclination_rad),
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn normalise(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// Dogleg angle between two unit tangents, robust for tiny angles.
fn dogleg(t1: [f64; 3], t2: [f64; 3]) -> f64 {
    let d = [t2[0] - t1[0], t2[1] - t1[1], t2[2] - t1[2]];
    2.0 * libm::asin((0.5 * dot(d, d).sqrt()).min(1.0))
}

/// Tangent and position a distance `length` along the arc from (t1, p1) towards tangent t2,
/// where the whole arc to t2 has dogleg `beta` over `arc_length`.
fn along_arc(
    t1: [f64; 3],
    t2: [f64; 3],
    beta: f64,
    arc_length: f64,
    length: f64,
) -> ([f64; 3], [f64; 3]) {
    let f = if arc_length > 0.0 {
        length / arc_length
    } else {
        0.0
    };
    let (t, sub_beta) = if beta > 1e-9 {
        let s = libm::sin(beta);
        let a = libm::sin((1.0 - f) * beta) / s;
        let b = libm::sin(f * beta) / s;
        (
            normalise([
                a * t1[0] + b * t2[0],
                a * t1[1] + b * t2[1],
                a * t1[2] + b * t2[2],
            ]),
            f * beta,
        )
    } else {
        (
            normalise([
                (1.0 - f) * t1[0] + f * t2[0],
                (1.0 - f) * t1[1] + f * t2[1],
                (1.0 - f) * t1[2] + f * t2[2],
            ]),
            0.0,
        )
    };
    // Minimum curvature ratio factor for the sub-arc.
    let rf = if sub_beta > 1e-9 {
        2.0 / sub_beta * libm::tan(0.5 * sub_beta)
    } else {
        1.0
    };
    let h = 0.5 * length * rf;
    (
        t,
        [h * (t1[0] + t[0]), h * (t1[1] + t[1]), h * (t1[2] + t[2])],
    )
}

impl WellPath {
    /// Stations of the case's trajectory; a survey that does not start at the surface gets a
    /// vertical tie-in station at MD 0.
    pub fn from_well(well: &Well) -> WellPath {
        let raw: Vec<SurveyStation> = match &well.trajectory {
            Trajectory::BuildAndHold {
                kop_md_m,
                build_rate_deg_per_m,
                final_inclination_deg,
                azimuth_deg,
            } => {
                let az = *azimuth_deg;
                let mut s = vec![SurveyStation {
                    md_m: 0.0,
                    inclination_deg: 0.0,
                    azimuth_deg: az,
                }];
                if *final_inclination_deg > 0.0 && *build_rate_deg_per_m > 0.0 {
                    let end_of_build = kop_md_m + final_inclination_deg / build_rate_deg_per_m;
                    if *kop_md_m > 0.0 {
                        s.push(SurveyStation {
                            md_m: *kop_md_m,
                            inclination_deg: 0.0,
                            azimuth_deg: az,
                        });
                    }
                    s.push(SurveyStation {
                        md_m: end_of_build,
                        inclination_deg: *final_inclination_deg,
                        azimuth_deg: az,
                    });
                }
                s
            }
            Trajectory::Survey { stations } => {
                let mut s = Vec::with_capacity(stations.len() + 1);
                if stations.first().is_none_or(|st| st.md_m > 0.0) {
                    s.push(SurveyStation {
                        md_m: 0.0,
                        inclination_deg: 0.0,
                        azimuth_deg: stations.first().map_or(0.0, |st| st.azimuth_deg),
                    });
                }
                s.extend_from_slice(stations);
                s
            }
        };
        let mut stations: Vec<Station> = Vec::with_capacity(raw.len());
        for st in &raw {
            let t = tangent(st.inclination_deg.to_radians(), st.azimuth_deg.to_radians());
            let position_m = match stations.last() {
                None => [0.0; 3],
                Some(prev) => {
                    let beta = dogleg(prev.tangent, t);
                    let len = st.md_m - prev.md_m;
                    let (_, dp) = along_arc(prev.tangent, t, beta, len, len);
                    [
                        prev.position_m[0] + dp[0],
                        prev.position_m[1] + dp[1],
                        prev.position_m[2] + dp[2],
                    ]
                }
            };
            stations.push(Station {
                md_m: st.md_m,
                tangent: t,
                position_m,
            });
        }
        WellPath { stations }
    }

    /// The hole at a measured depth; straight beyond the last station.
    pub fn at(&self, md_m: f64) -> PathPoint {
        let k = self.stations.partition_point(|st| st.md_m <= md_m).max(1);
        let a = self.stations[k - 1];
        let (t, p, curvature, dt_ds) = if k < self.stations.len() {
            let b = self.stations[k];
            let len = b.md_m - a.md_m;
            let beta = dogleg(a.tangent, b.tangent);
            let (t, dp) = along_arc(a.tangent, b.tangent, beta, len, md_m - a.md_m);
            let curvature = if len > 0.0 { beta / len } else { 0.0 };
            // dt/ds on a circular arc is κ times the unit normal, which lies along (t2 − (t·t2) t).
            let dt_ds = if beta > 1e-9 {
                let c = dot(t, b.tangent);
                let nrm = [
                    b.tangent[0] - c * t[0],
                    b.tangent[1] - c * t[1],
                    b.tangent[2] - c * t[2],
                ];
                let nn = dot(nrm, nrm).sqrt();
                if nn > 1e-15 {
                    [
                        curvature * nrm[0] / nn,
                        curvature * nrm[1] / nn,
                        curvature * nrm[2] / nn,
                    ]
                } else {
                    [0.0; 3]
                }
            } else {
                [0.0; 3]
            };
            (t, add(a.position_m, dp), curvature, dt_ds)
        } else {
            let d = md_m - a.md_m;
            let p = [
                a.position_m[0] + d * a.tangent[0],
                a.position_m[1] + d * a.tangent[1],
                a.position_m[2] + d * a.tangent[2],
            ];
            (a.tangent, p, 0.0, [0.0; 3])
        };
        let inclination_rad = libm::acos(t[2].clamp(-1.0, 1.0));
        let sin_inc = libm::sin(inclination_rad);
        let azimuth_rad = libm::atan2(t[1], t[0]);
        // θ = acos(t_z) so dθ/ds = −(dt_z/ds)/sin θ; at vertical the whole curvature is build.
        let build_rate_rad_per_m = if sin_inc > 1e-9 {
            -dt_ds[2] / sin_inc
        } else {
            curvature
        };
        // The walk: the turn of the tangent out of its vertical plane, t × dt/ds on the
        // vertical, over sin θ. Taken from the curvature minus the build it would lift the
        // round-off of a well in one plane (about 1e-16·κ²) through a square root to a walk
        // of 1e-8·κ; this way that round-off stays near 1e-16·κ, and below 1e-9·κ (a share
        // of the curvature no force sees) it is none.
        let horizontal = (t[0] * t[0] + t[1] * t[1]).sqrt();
        let walk_rate_rad_per_m = if horizontal > 1e-9 {
            ((t[0] * dt_ds[1] - t[1] * dt_ds[0]) / horizontal).abs()
        } else {
            0.0
        };
        let walk_rate_rad_per_m = if walk_rate_rad_per_m > 1e-9 * curvature {
            walk_rate_rad_per_m
        } else {
            0.0
        };
        PathPoint {
            inclination_rad,
            azimuth_rad,
            curvature_rad_per_m: curvature,
            build_rate_rad_per_m,
            walk_rate_rad_per_m,
            position_m: p,
        }
    }

    /// Horizontal departure along the azimuth of the last station and TVD, for vertical sections.
    pub fn vertical_section(&self, md_m: f64) -> (f64, f64) {
        let p = self.at(md_m).position_m;
        let last = self.stations.last().map_or([0.0, 0.0, 1.0], |s| s.tangent);
        let h = (last[0] * last[0] + last[1] * last[1]).sqrt();
        let departure = if h > 1e-9 {
            (p[0] * last[0] + p[1] * last[1]) / h
        } else {
            (p[0] * p[0] + p[1] * p[1]).sqrt()
        };
        (departure, p[2])
    }
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::paper_case;

    #[test]
    fn paper_build_reaches_90_degrees_at_1400_m_with_radius_tvd() {
        let path = WellPath::from_well(&paper_case().well);
        let p = path.at(1400.0);
        assert!((p.inclination_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
        // Build radius R = 1/(0.1°/m): TVD at the end of build is KOP + R.
        let radius = 1.0 / 0.1f64.to_radians();
        assert!((p.position_m[2] - (500.0 + radius)).abs() < 1e-6);
        let mid = path.at(950.0);
        assert!((mid.inclination_rad - 45f64.to_radians()).abs() < 1e-9);
        assert!((mid.build_rate_rad_per_m - 0.1f64.to_radians()).abs() < 1e-9);
        assert!(mid.walk_rate_rad_per_m.abs() < 1e-6);
        let lateral = path.at(2500.0);
        assert_eq!(lateral.curvature_rad_per_m, 0.0);
        assert!((lateral.position_m[2] - (500.0 + radius)).abs() < 1e-6);
        assert!((lateral.position_m[0] - (radius + 1100.0)).abs() < 1e-6);
    }

    #[test]
    fn turn_in_the_horizontal_is_all_walk() {
        let well = Well {
            td_md_m: 1000.0,
            trajectory: Trajectory::Survey {
                stations: vec![
                    SurveyStation {
                        md_m: 0.0,
                        inclination_deg: 90.0,
                        azimuth_deg: 0.0,
                    },
                    SurveyStation {
                        md_m: 1000.0,
                        inclination_deg: 90.0,
                        azimuth_deg: 90.0,
                    },
                ],
            },
        };
        let p = WellPath::from_well(&well).at(500.0);
        let kappa = std::f64::consts::FRAC_PI_2 / 1000.0;
        assert!((p.curvature_rad_per_m - kappa).abs() < 1e-12);
        assert!(p.build_rate_rad_per_m.abs() < 1e-9);
        assert!((p.walk_rate_rad_per_m - kappa).abs() < 1e-9);
        assert!((p.azimuth_rad - 45f64.to_radians()).abs() < 1e-9);
    }

    /// A well that builds in one vertical plane does not walk, at any azimuth: the round-off
    /// between curvature and build must not come out as a walk (the sweep takes a square root
    /// for every node that walks), while a turn of 1e-3 of the curvature still does.
    #[test]
    fn a_well_in_one_vertical_plane_has_no_walk() {
        let survey = |turn_deg: f64| Well {
            td_md_m: 3000.0,
            trajectory: Trajectory::Survey {
                stations: [
                    (0.0, 0.0, 0.0),
                    (500.0, 0.0, 37.0),
                    (800.0, 30.0, 37.0),
                    (1900.0, 87.0, 37.0 + turn_deg),
                ]
                .iter()
                .map(|&(md_m, inclination_deg, azimuth_deg)| SurveyStation {
                    md_m,
                    inclination_deg,
                    azimuth_deg,
                })
                .collect(),
            },
        };
        for well in [paper_case().well, survey(0.0)] {
            let path = WellPath::from_well(&well);
            for k in 0..3000 {
                let p = path.at(k as f64);
                assert_eq!(p.walk_rate_rad_per_m, 0.0, "at {k} m: {p:?}");
            }
        }
        // 0.1° of turn over 57° of build: walk about 1e-3 of the curvature.
        let p = WellPath::from_well(&survey(0.1)).at(1200.0);
        let ratio = p.walk_rate_rad_per_m / p.curvature_rad_per_m;
        assert!(ratio > 5e-4 && ratio < 2e-3, "{ratio}");
    }
}
