//! Where a criterion's margin crosses zero, from several runs around the crossing.
//!
//! A sliding string's margins are noisy in depth: without oscillators it sticks and slips
//! irregularly, so the window mean of one run scatters by a few kilonewtons around the steady
//! value, and a single run at the shallowest failure can put the limit anywhere within that
//! scatter (one run 40 m shallower or deeper than its neighbours decides it). Near the crossing
//! the margin is close to linear in TD (each metre of lateral adds μ·w of drag), so a straight
//! line fitted by least squares through the runs around it averages their scatter: its zero is
//! the limit, and the line's own uncertainty gives the limit's interval (the classical inverse
//! prediction of a regression line: Draper & Smith, *Applied Regression Analysis*, §3.2).

use serde::{Deserialize, Serialize};

/// Degrees of freedom the runs' own standard errors count for in the scatter.
pub const PRIOR_DEGREES: f64 = 2.0;

/// A straight-line fit of margin against TD and its zero.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct CrossingFit {
    /// TD where the fitted margin is zero, m.
    pub crossing_md_m: f64,
    /// Half-width of its 95 % interval from the fit alone, m.
    pub fit_half_width_m: f64,
    /// Change of the margin per metre of TD (negative: it falls as the well gets deeper).
    pub slope_per_m: f64,
    /// Scatter of the runs about the line (in the margin's unit), at least their own
    /// standard errors.
    pub scatter: f64,
    pub runs: usize,
}

/// Student's t at 97.5 % for `dof` degrees of freedom (two-sided 95 %).
pub fn student_t_95(dof: usize) -> f64 {
    const TABLE: [f64; 10] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
    ];
    match dof {
        0 => f64::INFINITY,
        d if d <= TABLE.len() => TABLE[d - 1],
        d if d <= 20 => 2.086 + (2.228 - 2.086) * (20 - d) as f64 / 10.0,
        _ => 1.96,
    }
}

/// Fit `margin = a + b·(td − mean td)` to `points` (TD, margin, the margin's own standard
/// error) and find its zero. None with fewer than three runs, or where the margin does not
/// fall with depth (no crossing to speak of).
pub fn fit_crossing(points: &[(f64, f64, f64)]) -> Option<CrossingFit> {
    let n = points.len();
    if n < 3 {
        return None;
    }
    let nf = n as f64;
    let x_mean = points.iter().map(|p| p.0).sum::<f64>() / nf;
    let y_mean = points.iter().map(|p| p.1).sum::<f64>() / nf;
    let sxx = points.iter().map(|p| square(p.0 - x_mean)).sum::<f64>();
    let sxy = points
        .iter()
        .map(|p| (p.0 - x_mean) * (p.1 - y_mean))
        .sum::<f64>();
    if sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    if slope >= 0.0 || !slope.is_finite() {
        return None;
    }
    let crossing = x_mean - y_mean / slope;
    let residual = points
        .iter()
        .map(|p| square(p.1 - y_mean - slope * (p.0 - x_mean)))
        .sum::<f64>()
        / (nf - 2.0);
    // A handful of runs can line up by chance, so the runs' own standard errors (their batch
    // means') enter as a prior worth `PRIOR_DEGREES` degrees of freedom, pooled with the
    // residuals' n − 2: neither a lucky line-up nor one run's noisy error decides alone.
    let own = points.iter().map(|p| p.2 * p.2).sum::<f64>() / nf;
    let dof = nf - 2.0;
    let (variance, dof) = if own > 0.0 {
        (
            (residual * dof + own * PRIOR_DEGREES) / (dof + PRIOR_DEGREES),
            dof + PRIOR_DEGREES,
        )
    } else {
        (residual, dof)
    };
    let crossing_variance =
        variance / (slope * slope) * (1.0 / nf + square(crossing - x_mean) / sxx);
    Some(CrossingFit {
        crossing_md_m: crossing,
        fit_half_width_m: student_t_95(dof.round() as usize) * crossing_variance.sqrt(),
        slope_per_m: slope,
        scatter: variance.sqrt(),
        runs: n,
    })
}

/// A limit rounded to what its interval supports: to 10 m while the half-width is under
/// 100 m, to 50 m under 500 m, else to 100 m (a limit of 4,047 m ± 38 m reads "4,050 m").
pub fn rounding_step_m(half_width_m: f64) -> f64 {
    if half_width_m < 100.0 {
        10.0
    } else if half_width_m < 500.0 {
        50.0
    } else {
        100.0
    }
}

/// x², written out (the same bits on every target).
fn square(x: f64) -> f64 {
    x * x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exact_line_crosses_where_it_should() {
        // margin = 6000 − 1.5·td: zero at 4000 m, the runs exactly on it (no scatter, no own
        // error), so the interval is nil.
        let pts: Vec<_> = [3900.0, 3950.0, 4000.0, 4050.0, 4100.0]
            .iter()
            .map(|&x| (x, 6000.0 - 1.5 * x, 0.0))
            .collect();
        let f = fit_crossing(&pts).unwrap();
        assert!((f.crossing_md_m - 4000.0).abs() < 1e-9);
        assert!(f.fit_half_width_m < 1e-6);
        assert!((f.slope_per_m + 1.5).abs() < 1e-12);
    }

    #[test]
    fn the_interval_covers_the_true_crossing_about_95_percent_of_the_time() {
        // 1000 noisy lines (slope −60 N/m, Gaussian scatter 2 kN by Box–Muller from a fixed-seed
        // LCG, 5 runs 40 m apart around a true zero at 4000 m): the 95 % interval should hold
        // the truth in 95 % of them; with 1000 trials the count's own sd is 0.7 %, so 92–98 %.
        let mut state: u64 = 7;
        let mut uniform = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let mut covered = 0;
        let trials = 1000;
        for _ in 0..trials {
            let pts: Vec<_> = (-2..=2)
                .map(|k| {
                    let x = 3990.0 + 40.0 * k as f64;
                    let z = (-2.0 * uniform().ln()).sqrt()
                        * (2.0 * std::f64::consts::PI * uniform()).cos();
                    (x, -60.0 * (x - 4000.0) + 2000.0 * z, 0.0)
                })
                .collect();
            // A line that happens not to fall counts as a miss.
            let Some(f) = fit_crossing(&pts) else {
                continue;
            };
            if (f.crossing_md_m - 4000.0).abs() <= f.fit_half_width_m {
                covered += 1;
            }
        }
        let share = covered as f64 / trials as f64;
        assert!((0.92..=0.98).contains(&share), "coverage {share}");
    }

    #[test]
    fn runs_own_errors_count_as_a_prior() {
        // On the line exactly (no residual), each run's mean known to ±3: the pooled variance
        // is (0·2 + 9·2)/(2 + 2) = 4.5 on 4 degrees of freedom.
        let pts: Vec<_> = [0.0, 10.0, 20.0, 30.0]
            .iter()
            .map(|&x| (x, 15.0 - x, 3.0))
            .collect();
        let f = fit_crossing(&pts).unwrap();
        assert!((f.scatter - 4.5_f64.sqrt()).abs() < 1e-12);
        // Slope −1, the crossing at the runs' mean TD: var = 4.5·(1/4).
        let var: f64 = 4.5 * 0.25;
        assert!((f.fit_half_width_m - 2.776 * var.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn no_crossing_without_a_falling_margin() {
        let rising: Vec<_> = (0..4).map(|x| (x as f64, x as f64, 0.0)).collect();
        assert!(fit_crossing(&rising).is_none());
        assert!(fit_crossing(&rising[..2]).is_none());
    }

    #[test]
    fn rounding_follows_the_interval() {
        assert_eq!(rounding_step_m(38.0), 10.0);
        assert_eq!(rounding_step_m(140.0), 50.0);
        assert_eq!(rounding_step_m(900.0), 100.0);
    }
}
