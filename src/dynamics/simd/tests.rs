use super::{Lanes, VectorPath, Vectorised};

/// Values that tell the comparisons' and selects' rules apart (signed zeros, ties, tiny and
/// huge magnitudes).
const VALUES: [f64; 32] = [
    0.0, -0.0, 1.0, -1.0, 0.5, 2.5, -2.5, 1e-300, -1e300, 3.0, 0.25, -0.25, 7.0, 1.0, 0.0, -7.5,
    -0.0, 0.0, 2.5, 1.0, -1.0, 4.0, -0.5, 0.0, 5e-324, -5e-324, 9.0, -9.0, 0.5, 1.5, -0.0, 3.0,
];

/// Each vector's operations against the same operations on single f64, lane by lane.
struct MatchesScalar;

impl Vectorised for MatchesScalar {
    type Output = usize;
    fn run<V: Lanes>(self) -> usize {
        let values = &VALUES;
        let n = V::N;
        for s in 0..values.len() - 2 * n {
            let (a, b, c) = (&values[s..], &values[s + 1..], &values[s + n..]);
            let (va, vb, vc) = (V::from_slice(a), V::from_slice(b), V::from_slice(c));
            let lanes = |v: V| {
                let mut out = [0.0; super::MAX_LANES];
                v.write_to(&mut out);
                out[..n].iter().map(|x| x.to_bits()).collect::<Vec<_>>()
            };
            let scalar = |f: &dyn Fn(f64, f64, f64) -> f64| {
                (0..n)
                    .map(|i| f(a[i], b[i], c[i]).to_bits())
                    .collect::<Vec<_>>()
            };
            assert_eq!(lanes(va.add(vb)), scalar(&|x, y, _| x + y));
            assert_eq!(lanes(va.sub(vb)), scalar(&|x, y, _| x - y));
            assert_eq!(lanes(va.mul(vb)), scalar(&|x, y, _| x * y));
            assert_eq!(lanes(va.abs().sqrt()), scalar(&|x, _, _| x.abs().sqrt()));
            assert_eq!(lanes(va.neg()), scalar(&|x, _, _| -x));
            assert_eq!(lanes(va.min(vb)), scalar(&|x, y, _| Lanes::min(x, y)));
            assert_eq!(lanes(va.max(vb)), scalar(&|x, y, _| Lanes::max(x, y)));
            assert_eq!(lanes(va.clip(vb.abs())), scalar(&|x, y, _| x.clip(y.abs())));
            assert_eq!(
                lanes(V::select_gt(va, vb, vc, va)),
                scalar(&|x, y, z| if x > y { z } else { x })
            );
            assert_eq!(
                lanes(V::select_zero(va, vb, vc)),
                scalar(&|x, y, z| if x == 0.0 { y } else { z })
            );
            assert_eq!(V::any_gt(va, vb), (0..n).any(|i| a[i] > b[i]));
            assert_eq!(V::any_gt(vb, va), (0..n).any(|i| b[i] > a[i]));
            // Lane 0 from the last lane of c, then a's lanes moved up.
            let shifted = lanes(va.shift_in(vc));
            assert_eq!(shifted[0], c[n - 1].to_bits());
            assert_eq!(&shifted[1..], &scalar(&|x, _, _| x)[..n - 1]);
            assert_eq!(va.last().to_bits(), a[n - 1].to_bits());
            assert_eq!(lanes(va.map(|x| x * 3.0)), scalar(&|x, _, _| x * 3.0));
        }
        n
    }
}

#[test]
fn every_vector_operation_matches_the_scalar_one() {
    assert_eq!(MatchesScalar.run::<f64>(), 1);
    for path in VectorPath::ALL {
        if path.available() {
            let lanes = path.dispatch(MatchesScalar);
            assert!(
                lanes >= 2
                    || cfg!(not(any(
                        target_arch = "x86_64",
                        target_arch = "wasm32",
                        target_arch = "aarch64"
                    )))
            );
        }
    }
}

/// The lanes each path dispatches to: the widest this CPU has is the one `detect` picks, and a
/// path the CPU lacks runs the baseline rather than its own instructions.
#[test]
fn dispatch_runs_the_path_it_names_or_the_baseline() {
    struct Width;
    impl Vectorised for Width {
        type Output = usize;
        fn run<V: Lanes>(self) -> usize {
            V::N
        }
    }
    let baseline = VectorPath::Baseline.dispatch(Width);
    for (path, lanes) in VectorPath::ALL.into_iter().zip([baseline, 4, 8]) {
        let expected = if path.available() { lanes } else { baseline };
        assert_eq!(path.dispatch(Width), expected, "{}", path.name());
    }
    assert!(VectorPath::detect().available());
}

#[test]
#[should_panic(expected = "values for")]
fn a_load_past_the_slice_is_refused() {
    struct LoadPast;
    impl Vectorised for LoadPast {
        type Output = ();
        fn run<V: Lanes>(self) {
            let short = vec![1.0; V::N - 1];
            let _ = V::from_slice(&short);
        }
    }
    VectorPath::detect().dispatch(LoadPast);
}
