//! The sliding limit's P10/P50/P90 from a friction range: ordered, centred on the case's own
//! limit, and the same whether mapped exactly or sampled.

use slidelab::case::paper_case;
use slidelab::study::limit::{sliding_limit, LimitResult, LimitSettings};
use slidelab::study::odds::{combine, plan, OddsMethod, OddsSettings, Quantiles};

#[test]
fn limit_quantiles_are_ordered_centred_and_agree_with_sampling() {
    let mut case = paper_case();
    // 10 s runs and a 50 m tolerance keep the six searches short; the mapping is the same.
    case.numerics.duration_s = 10.0;
    let limit = LimitSettings {
        tolerance_m: 50.0,
        ..LimitSettings::default()
    };
    let own = case.friction.mu_dynamic;
    let settings = OddsSettings {
        open_hole: Some(Quantiles {
            p10: own - 0.05,
            p50: own,
            p90: own + 0.1,
        }),
        limit: limit.clone(),
        ..OddsSettings::default()
    };
    let p = plan(&case, &settings).unwrap();
    assert_eq!(p.method, OddsMethod::Exact);
    let results: Vec<LimitResult> = p
        .cases
        .iter()
        .map(|c| sliding_limit(c, &limit).unwrap())
        .collect();
    let exact = combine(&p, &results, &settings);
    for q in [&exact.with_tools, &exact.without_tools] {
        let (a, b, c) = (q.p10_m.unwrap(), q.p50_m.unwrap(), q.p90_m.unwrap());
        assert!(a < b && b < c, "P10 {a} < P50 {b} < P90 {c}");
    }
    // The P50 friction is the case's own: its limit is the case's as it is, to the bit.
    let as_is = sliding_limit(&case, &limit).unwrap();
    assert_eq!(exact.with_tools.p50_m, as_is.limit_md_m);
    assert_eq!(exact.without_tools.p50_m, as_is.limit_md_no_osc_m);
    // The tools buy depth at every friction.
    for e in [
        exact.extension.p10_m,
        exact.extension.p50_m,
        exact.extension.p90_m,
    ] {
        assert!(e.unwrap() > 0.0);
    }
    // Sampling the same three searches gives the same quantiles within its stated error.
    let mut p_sampled = p.clone();
    p_sampled.method = OddsMethod::Sampled;
    let sampled = combine(&p_sampled, &results, &settings);
    for (e, s) in [
        (&exact.with_tools, &sampled.with_tools),
        (&exact.without_tools, &sampled.without_tools),
    ] {
        for (k, (x, y)) in [(e.p10_m, s.p10_m), (e.p50_m, s.p50_m), (e.p90_m, s.p90_m)]
            .into_iter()
            .enumerate()
        {
            let (x, y) = (x.unwrap(), y.unwrap());
            let err = s.sampling_m[k];
            assert!(err > 0.0 && err < 100.0, "sampling error {err} m");
            assert!(
                (x - y).abs() <= 4.0 * err + 1.0,
                "quantile {k}: exact {x} vs sampled {y} ± {err}"
            );
        }
    }
}
