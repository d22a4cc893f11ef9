//! Every figure SlideLab reports, once: its name (the key in the summary, a study's table, the
//! CSV files and the package's types), the label every surface shows, its unit, and how it
//! converges. The command line, the page's summary, its Studies tables and the Paper tab label
//! a figure from here, so two different figures never share a label.

use serde::Serialize;

/// How a figure settles as the run goes on and the grid is refined.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Convergence {
    /// A time-average over the analysis window: converges with the grid, and is known to its
    /// standard error (batch means).
    Mean,
    /// From the mean cycle at the tools' frequency: converges with the grid.
    MeanCycle,
    /// The window's largest or smallest instant: grows as the grid is refined (sharper shocks)
    /// and as the window gets longer.
    WindowExtreme,
    /// From a static (soft-string) state: exact for the grid.
    Static,
    /// A sliding limit: a fitted crossing with its 95 % interval.
    Limit,
    /// An input or a count, not a result.
    Input,
}

/// One reported figure.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Figure {
    pub key: &'static str,
    pub label: &'static str,
    /// The SI unit ("" for a ratio).
    pub unit: &'static str,
    /// The page's unit kind (`www/units.js`).
    pub kind: &'static str,
    pub convergence: Convergence,
    pub definition: &'static str,
}

const fn figure(
    key: &'static str,
    label: &'static str,
    unit: &'static str,
    kind: &'static str,
    convergence: Convergence,
    definition: &'static str,
) -> Figure {
    Figure {
        key,
        label,
        unit,
        kind,
        convergence,
        definition,
    }
}

use Convergence::*;

/// The figures, in the order a summary lists them.
pub const FIGURES: &[Figure] = &[
    figure("friction_reduction", "Friction reduction", "", "percent", Mean,
        "1 − string friction with oscillators / string friction without, over the analysis window."),
    figure("mean_hook_load_n", "Mean hook load with oscillators", "N", "force", Mean,
        "Time-average of the hook load over the analysis window."),
    figure("mean_hook_load_no_osc_n", "Mean hook load without oscillators", "N", "force", Mean,
        "The same, of the twin with every amplitude at zero."),
    figure("breakout_hook_load_n", "Breakout hook load from rest (μs)", "N", "force", Static,
        "Static hook load at the verge of sliding down from rest at μs with the WOB (Eq. 8): what starting the string from rest takes."),
    figure("static_hook_load_n", "Hook load of the starting state", "N", "force", Static,
        "Static hook load of the state the run started from (`start`)."),
    figure("hook_load_cycle_swing_n", "Hook-load swing, mean cycle", "N", "force", MeanCycle,
        "Peak-to-peak of the mean cycle of the hook load at the tools' frequency."),
    figure("hook_load_swing_n", "Hook-load swing, window extremes", "N", "force", WindowExtreme,
        "Largest minus smallest hook load over the analysis window."),
    figure("min_hook_load_n", "Lowest hook load", "N", "force", WindowExtreme,
        "Smallest hook load over the analysis window."),
    figure("max_hook_load_n", "Highest hook load", "N", "force", WindowExtreme,
        "Largest hook load over the analysis window."),
    figure("string_friction_n", "String friction with oscillators", "N", "force", Mean,
        "∫ F̄f ds: the window-mean friction force summed along the string."),
    figure("string_friction_no_osc_n", "String friction without oscillators", "N", "force", Mean,
        "The same, of the twin."),
    figure("string_avg_friction_coefficient", "String avg. friction coefficient", "", "ratio", Mean,
        "∫ F̄f ds / ∫ N̄ ds over the window, with oscillators."),
    figure("string_avg_friction_coefficient_no_osc", "String avg. friction coefficient without oscillators", "", "ratio", Mean,
        "The same, of the twin."),
    figure("peak_cycle_force_n", "Peak alternating force, mean cycle", "N", "force", MeanCycle,
        "Largest half peak-to-peak of the mean cycle of the axial force along the string (the fatigue check's)."),
    figure("peak_cycle_stress_pa", "Peak alternating stress, mean cycle", "Pa", "stress", MeanCycle,
        "That force over the steel area where it is largest."),
    figure("peak_alternating_force_n", "Peak alternating force, window extremes", "N", "force", WindowExtreme,
        "Largest (max − min)/2 of the axial force along the string over the window."),
    figure("peak_alternating_stress_pa", "Peak alternating stress, window extremes", "Pa", "stress", WindowExtreme,
        "That force over the steel area."),
    figure("bit_advance_m", "Bit advance with oscillators", "m", "displacement", WindowExtreme,
        "How far the bit moved over the analysis window."),
    figure("bit_advance_no_osc_m", "Bit advance without oscillators", "m", "displacement", WindowExtreme,
        "The same, of the twin."),
    figure("wob_n", "WOB", "N", "force", Input, "Weight on bit held at the bit."),
    figure("limit_md_m", "Sliding limit with oscillators", "m", "depth", Limit,
        "TD where the governing criterion's margin crosses zero (a line through the runs around it), with its 95 % interval."),
    figure("limit_md_no_osc_m", "Sliding limit without oscillators", "m", "depth", Limit,
        "The same, of the twin."),
    figure("extension_m", "Extension the oscillators buy", "m", "depth", Limit,
        "Sliding limit with oscillators minus without."),
];

/// The figure of a key.
pub fn figure_of(key: &str) -> Option<&'static Figure> {
    FIGURES.iter().find(|f| f.key == key)
}

/// A figure's label (the key itself for one not in the registry).
pub fn label(key: &str) -> &str {
    figure_of(key).map_or(key, |f| f.label)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn no_two_figures_share_a_key_or_a_label() {
        let keys: HashSet<_> = FIGURES.iter().map(|f| f.key).collect();
        let labels: HashSet<_> = FIGURES.iter().map(|f| f.label).collect();
        assert_eq!(keys.len(), FIGURES.len());
        assert_eq!(labels.len(), FIGURES.len());
    }

    #[test]
    fn figures_that_differ_in_convergence_say_so_in_their_labels() {
        // The two swings and the two peak stresses are different figures: each label names
        // its kind.
        for key in [
            "hook_load_swing_n",
            "peak_alternating_stress_pa",
            "peak_alternating_force_n",
        ] {
            assert!(label(key).ends_with("window extremes"), "{key}");
        }
        for key in [
            "hook_load_cycle_swing_n",
            "peak_cycle_stress_pa",
            "peak_cycle_force_n",
        ] {
            assert!(label(key).ends_with("mean cycle"), "{key}");
        }
    }

    #[test]
    fn every_number_of_a_summary_has_a_figure_or_is_bookkeeping() {
        // The summary's numeric fields: each a registered figure, or one of the run's own
        // sizes, times, standard errors and flags.
        let bookkeeping = [
            "dt_s",
            "ds_m",
            "n_steps",
            "n_nodes",
            "duration_s",
            "duration_no_osc_s",
            "settled_at_s",
            "settled_at_no_osc_s",
            "mean_hook_load_se_n",
            "mean_hook_load_no_osc_se_n",
            "friction_reduction_se",
            "oscillator_work_j",
            "friction_work_j",
            "peak_cycle_md_m",
            "peak_alternating_md_m",
        ];
        let case = crate::case::paper_case();
        let mut quick = case.clone();
        quick.numerics.duration_s = 2.0;
        quick.numerics.ds_m = 12.0;
        quick.numerics.dt = crate::case::TimeStep::Keyword("auto".into());
        let pair = crate::study::run_pair(&quick).unwrap();
        let json = serde_json::to_value(&pair.summary).unwrap();
        for (key, value) in json.as_object().unwrap() {
            if value.is_number() {
                assert!(
                    figure_of(key).is_some() || bookkeeping.contains(&key.as_str()),
                    "summary field {key} has no figure"
                );
            }
        }
    }
}
