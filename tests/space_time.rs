//! The space-time map against the probe series it must agree with: at a probe's depth, the map's
//! bin holds the probe's node, and the map samples the same steps the series record.

use slidelab::case::paper_case;
use slidelab::dynamics::space_time::{MAX_BINS, SLIDING_DOWN, SLIDING_UP, STUCK};
use slidelab::study::run_case;

#[test]
fn the_map_matches_the_probe_series_at_the_probe_depths() {
    // Δs so that the string has as many nodes as the map has bins: each bin is one node, and
    // the map's cell at a probe is that node's own velocity and state.
    let mut case = paper_case();
    case.numerics.ds_m = case.well.td_md_m / (MAX_BINS - 1) as f64;
    let out = run_case(&case).unwrap();
    let map = &out.space_time;
    let (bins, n) = (map.md_m.len(), out.md_m.len());
    assert!(!out.probes.is_empty());
    for probe in &out.probes {
        // The probe's node, and the bin the recorder puts it in (node i goes to bin i·bins/n).
        let node = out
            .md_m
            .iter()
            .enumerate()
            .min_by(|a, b| {
                (a.1 - probe.md_m)
                    .abs()
                    .total_cmp(&(b.1 - probe.md_m).abs())
            })
            .unwrap()
            .0;
        let bin = node * bins / n;
        let half_bin_m = 0.5 * (out.md_m[n - 1] - out.md_m[0]) / bins as f64;
        assert!(
            (map.md_m[bin] - probe.md_m).abs() <= half_bin_m + 1e-9,
            "probe at {} m, bin centre {} m",
            probe.md_m,
            map.md_m[bin]
        );
        let mu_d = case.friction.mu_dynamic;
        let mu_s = case.friction.mu_static;
        let (mut matched, mut sliding, mut friction_opposes) = (0, 0, 0);
        for (k, &t) in map.time_s.iter().enumerate() {
            // The series sample of the same step: the same time to rounding.
            let j = out.time_s.partition_point(|&s| s < t - 1e-9);
            assert!(
                j < out.time_s.len() && (out.time_s[j] - t).abs() < 1e-9,
                "map sample at {t} s has no series sample"
            );
            matched += 1;
            // One node per bin: the cell's mean velocity is the probe's velocity, to the bit.
            let (v_cell, v_probe) = (map.velocity_m_s[k * bins + bin], probe.velocity_m_s[j]);
            assert_eq!(v_cell.to_bits(), v_probe.to_bits(), "velocity at {t} s");
            // The cell's state and the probe's mobilised friction coefficient F_f/N (positive
            // when friction acts up): sliding means at the limit μ(v)·N, which lies between μd
            // and μs; stuck means inside it; a sliding cell moves the way its state says.
            let (state, mu) = (map.state[k * bins + bin], probe.friction_coefficient[j]);
            let tol = 1e-6;
            match state {
                STUCK => assert!(mu.abs() <= mu_s * (1.0 + tol), "stuck at {t} s with μ {mu}"),
                SLIDING_DOWN | SLIDING_UP => {
                    sliding += 1;
                    assert!(
                        mu.abs() >= mu_d * (1.0 - tol),
                        "sliding at {t} s with μ {mu}"
                    );
                    assert_eq!(state == SLIDING_DOWN, v_probe >= 0.0, "direction at {t} s");
                    // Friction opposes the slip.
                    friction_opposes += usize::from((mu > 0.0) == (state == SLIDING_DOWN));
                }
                other => panic!("state {other} at {t} s"),
            }
        }
        eprintln!(
            "probe {} m: {matched} samples, {sliding} sliding, friction opposing the slip in {friction_opposes}",
            probe.md_m
        );
        assert!(matched > 100 && sliding > 0);
        assert_eq!(friction_opposes, sliding);
    }
}
