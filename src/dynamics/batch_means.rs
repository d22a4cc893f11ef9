//! Means of a sliding string with their uncertainty: the method of batch means.
//!
//! A sliding string is a stationary process once its start-up transient has passed, but not a
//! periodic one: without oscillators it sticks and slips irregularly (the paper case's 20 s
//! block means of the hook load scatter by ±4 kN around 70 kN with no period), so two halves of
//! a window differ by more than any fixed percentage now and then by chance alone. What fits is
//! the window's mean with its standard error. The window is cut into consecutive batches
//! (`BATCHES_PER_HALF` in each half); the batch means of a stationary series are nearly
//! independent once a batch is longer than the series' memory, so their scatter gives the
//! standard error of the mean (Law & Kelton, *Simulation Modeling and Analysis*, §9.5.3,
//! non-overlapping batch means; Schmeiser 1982 for 10 to 30 batches). Where neighbouring batch
//! means are still correlated, the error is widened by the AR(1) factor √((1+ρ₁)/(1−ρ₁)) with
//! the batches' lag-1 correlation ρ₁ (capped, so one short window cannot claim a tiny error).

use serde::{Deserialize, Serialize};

/// Batches in each half of the analysis window: 16 in a window, within Schmeiser's 10 to 30.
pub const BATCHES_PER_HALF: u64 = 8;

/// The largest lag-1 correlation the AR(1) widening uses (a factor of 3 at most).
const MAX_LAG1_CORRELATION: f64 = 0.8;

/// Sums over one batch of consecutive steps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Batch {
    pub steps: u64,
    pub hook_load_sum_n: f64,
    /// Σ over the batch's steps of the string's total friction force.
    pub friction_sum_n: f64,
    /// Least-squares speeds of the bit and the hook over the batch, m/s.
    pub bit_speed_m_s: f64,
    pub hook_speed_m_s: f64,
}

impl Batch {
    pub fn hook_load_mean_n(&self) -> f64 {
        self.hook_load_sum_n / self.steps.max(1) as f64
    }
    pub fn friction_mean_n(&self) -> f64 {
        self.friction_sum_n / self.steps.max(1) as f64
    }
}

/// A window mean and its standard error from batch means.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct MeanEstimate {
    pub mean: f64,
    /// Standard error of `mean`, widened for the batches' lag-1 correlation.
    pub standard_error: f64,
    /// The same without the widening (for comparing two halves, where a drift must show).
    pub plain_standard_error: f64,
    pub batches: usize,
    pub lag1_correlation: f64,
}

/// The mean of `value` over `batches` (weighted by their steps) and its standard error.
/// With fewer than two batches the error is unknown: infinite.
pub fn estimate(batches: &[Batch], value: impl Fn(&Batch) -> f64) -> MeanEstimate {
    let steps: u64 = batches.iter().map(|b| b.steps).sum();
    let used: Vec<(f64, f64)> = batches
        .iter()
        .filter(|b| b.steps > 0)
        .map(|b| (value(b), b.steps as f64))
        .collect();
    if steps == 0 {
        return MeanEstimate::default();
    }
    let total = steps as f64;
    let mean = used.iter().map(|(x, w)| x * w).sum::<f64>() / total;
    if used.len() < 2 {
        return MeanEstimate {
            mean,
            standard_error: f64::INFINITY,
            plain_standard_error: f64::INFINITY,
            batches: used.len(),
            lag1_correlation: 0.0,
        };
    }
    // Weighted variance of the batch means, and the effective number of batches (equal
    // batches count fully; a short last batch of a half counts less).
    let squares = used.iter().map(|(x, w)| w * square(x - mean)).sum::<f64>();
    let effective = total * total / used.iter().map(|(_, w)| w * w).sum::<f64>();
    let variance = squares / total * effective / (effective - 1.0).max(1.0);
    let plain = (variance / effective).sqrt();
    let unweighted = used.iter().map(|(x, _)| square(x - mean)).sum::<f64>();
    let lag1 = if unweighted > 0.0 {
        used.windows(2)
            .map(|p| (p[0].0 - mean) * (p[1].0 - mean))
            .sum::<f64>()
            / unweighted
    } else {
        0.0
    };
    let rho = lag1.clamp(0.0, MAX_LAG1_CORRELATION);
    MeanEstimate {
        mean,
        standard_error: plain * ((1.0 + rho) / (1.0 - rho)).sqrt(),
        plain_standard_error: plain,
        batches: used.len(),
        lag1_correlation: lag1,
    }
}

/// Neighbouring batches merged in pairs (an odd last one kept): the same window in half as
/// many batches of twice the length.
pub fn merge_pairs(batches: &[Batch]) -> Vec<Batch> {
    batches
        .chunks(2)
        .map(|pair| {
            let steps: u64 = pair.iter().map(|b| b.steps).sum();
            let weighted = |f: fn(&Batch) -> f64| {
                pair.iter().map(|b| f(b) * b.steps as f64).sum::<f64>() / steps.max(1) as f64
            };
            Batch {
                steps,
                hook_load_sum_n: pair.iter().map(|b| b.hook_load_sum_n).sum(),
                friction_sum_n: pair.iter().map(|b| b.friction_sum_n).sum(),
                bit_speed_m_s: weighted(|b| b.bit_speed_m_s),
                hook_speed_m_s: weighted(|b| b.hook_speed_m_s),
            }
        })
        .collect()
}

/// Steps in a batch for a window of `window_steps`: a sixteenth of it, at least one step.
pub fn batch_steps(window_steps: u64) -> u64 {
    (window_steps / (2 * BATCHES_PER_HALF)).max(1)
}

/// x², written out (the same bits on every target).
fn square(x: f64) -> f64 {
    x * x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn batches(values: &[f64], steps: u64) -> Vec<Batch> {
        values
            .iter()
            .map(|&x| Batch {
                steps,
                hook_load_sum_n: x * steps as f64,
                ..Batch::default()
            })
            .collect()
    }

    #[test]
    fn a_constant_series_is_known_exactly() {
        let e = estimate(&batches(&[5.0; 16], 10), Batch::hook_load_mean_n);
        assert_eq!(e.mean, 5.0);
        assert_eq!(e.standard_error, 0.0);
    }

    #[test]
    fn independent_batches_give_the_textbook_standard_error() {
        // Alternating ±1 around 10: sample variance 16/15, standard error √(16/15/16) = 0.258;
        // the lag-1 correlation is negative, so no widening.
        let v: Vec<f64> = (0..16)
            .map(|k| if k % 2 == 0 { 11.0 } else { 9.0 })
            .collect();
        let e = estimate(&batches(&v, 4), Batch::hook_load_mean_n);
        assert!((e.mean - 10.0).abs() < 1e-12);
        let expected = (16.0_f64 / 15.0 / 16.0).sqrt();
        assert!((e.standard_error - expected).abs() < 1e-12, "{e:?}");
        assert!(e.lag1_correlation < 0.0);
    }

    #[test]
    fn a_drift_is_widened_for_its_correlation() {
        // A linear drift: neighbouring batches alike, so the error grows by the AR(1) factor
        // (capped at ρ = 0.8: a factor of 3).
        let v: Vec<f64> = (0..16).map(|k| k as f64).collect();
        let e = estimate(&batches(&v, 4), Batch::hook_load_mean_n);
        assert!(e.lag1_correlation > 0.8);
        assert!((e.standard_error / e.plain_standard_error - 3.0).abs() < 1e-12);
    }

    #[test]
    fn merged_pairs_keep_the_mean_and_halve_the_count() {
        let v: Vec<f64> = (0..16).map(|k| (k * k) as f64).collect();
        let b = batches(&v, 3);
        let m = merge_pairs(&b);
        assert_eq!(m.len(), 8);
        assert_eq!(m[1].steps, 6);
        assert_eq!(m[1].hook_load_mean_n(), 0.5 * (4.0 + 9.0));
        let (a, c) = (
            estimate(&b, Batch::hook_load_mean_n).mean,
            estimate(&m, Batch::hook_load_mean_n).mean,
        );
        assert!((a - c).abs() < 1e-12);
    }

    #[test]
    fn one_batch_has_no_known_error() {
        let e = estimate(&batches(&[3.0], 4), Batch::hook_load_mean_n);
        assert_eq!(e.mean, 3.0);
        assert!(e.standard_error.is_infinite());
    }

    #[test]
    fn white_noise_standard_error_matches_its_scatter() {
        // Batches of i.i.d. uniform noise (a fixed-seed LCG): the estimated standard error of
        // each 16-batch mean against the actual spread of those means over 400 windows.
        let mut state: u64 = 12345;
        let mut uniform = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let (mut means, mut estimated) = (Vec::new(), Vec::new());
        for _ in 0..400 {
            let v: Vec<f64> = (0..16).map(|_| uniform()).collect();
            let e = estimate(&batches(&v, 1), Batch::hook_load_mean_n);
            means.push(e.mean);
            estimated.push(e.plain_standard_error);
        }
        let m = means.iter().sum::<f64>() / 400.0;
        let spread = (means.iter().map(|x| (x - m).powi(2)).sum::<f64>() / 399.0).sqrt();
        // The true standard error: σ/√16 with σ² = 1/12 for a uniform on [−½, ½].
        let truth = (1.0_f64 / 12.0 / 16.0).sqrt();
        let rms = (estimated.iter().map(|s| s * s).sum::<f64>() / 400.0).sqrt();
        // 400 windows: the spread is within 10 % of the truth (its own error is 1/√800 = 3.5 %),
        // and so is the root-mean-square estimate.
        assert!(
            (spread / truth - 1.0).abs() < 0.1,
            "spread {spread} truth {truth}"
        );
        assert!((rms / truth - 1.0).abs() < 0.1, "rms {rms} truth {truth}");
    }
}
