//! The x86-64 vectors: SSE2 (the architecture's baseline), AVX2 and AVX-512F, and the entry to
//! each. `Avx2` and `Avx512` call intrinsics of instruction sets wider than the build's; they
//! are private to `simd`, so code runs with them only through `dispatch`, after the CPU was
//! found to have the set, and inlines into a function compiled for it.

use super::{Lanes, VectorPath, Vectorised};
use std::arch::x86_64::*;

#[derive(Clone, Copy)]
pub(super) struct Sse2(__m128d);
#[derive(Clone, Copy)]
pub(super) struct Avx2(__m256d);
#[derive(Clone, Copy)]
pub(super) struct Avx512(__m512d);

/// `job` on `path`'s vectors, each compiled for its instruction set.
#[inline(always)]
pub(super) fn dispatch<J: Vectorised>(path: VectorPath, job: J) -> J::Output {
    #[target_feature(enable = "avx512f")]
    fn with_avx512<J: Vectorised>(job: J) -> J::Output {
        job.run::<Avx512>()
    }
    #[target_feature(enable = "avx2")]
    fn with_avx2<J: Vectorised>(job: J) -> J::Output {
        job.run::<Avx2>()
    }
    match path {
        VectorPath::Avx512 if path.available() => {
            // SAFETY: the CPU has AVX-512F (checked by the guard).
            unsafe { with_avx512(job) }
        }
        VectorPath::Avx2 if path.available() => {
            // SAFETY: the CPU has AVX2 (checked by the guard).
            unsafe { with_avx2(job) }
        }
        _ => job.run::<Sse2>(),
    }
}

/// Sets of the 64-bit lanes' sign bits.
const SIGN: f64 = -0.0;

/// The methods of the three: each one intrinsic call (or a few) in an `unsafe` block whose
/// invariant is the module's: code with a type's values runs only on a CPU with its
/// instruction set.
macro_rules! intrinsics {
    ($(fn $name:ident($($args:tt)*) -> $out:ty { $($body:tt)* })*) => {
        $(
            #[inline(always)]
            fn $name($($args)*) -> $out {
                // SAFETY: the CPU has this type's instruction set: SSE2 is in every x86-64 CPU,
                // and AVX2's and AVX-512's values are made only in code that `dispatch`
                // entered after checking (module comment).
                unsafe { $($body)* }
            }
        )*
    };
}

impl Lanes for Sse2 {
    const N: usize = 2;
    #[inline(always)]
    unsafe fn load(p: *const f64) -> Self {
        // SAFETY: `p..p + 2` readable (the caller's); SSE2 is x86-64's baseline.
        Sse2(unsafe { _mm_loadu_pd(p) })
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f64) {
        // SAFETY: `p..p + 2` writable (the caller's); SSE2 is x86-64's baseline.
        unsafe { _mm_storeu_pd(p, self.0) }
    }
    intrinsics! {
        fn splat(x: f64) -> Self {
            Sse2(_mm_set1_pd(x))
        }
        fn add(self, b: Self) -> Self {
            Sse2(_mm_add_pd(self.0, b.0))
        }
        fn sub(self, b: Self) -> Self {
            Sse2(_mm_sub_pd(self.0, b.0))
        }
        fn mul(self, b: Self) -> Self {
            Sse2(_mm_mul_pd(self.0, b.0))
        }
        fn sqrt(self) -> Self {
            Sse2(_mm_sqrt_pd(self.0))
        }
        fn abs(self) -> Self {
            Sse2(_mm_andnot_pd(_mm_set1_pd(SIGN), self.0))
        }
        fn neg(self) -> Self {
            Sse2(_mm_xor_pd(_mm_set1_pd(SIGN), self.0))
        }
        fn min(self, b: Self) -> Self {
            // minpd returns the second operand unless the first is less.
            Sse2(_mm_min_pd(self.0, b.0))
        }
        fn max(self, b: Self) -> Self {
            Sse2(_mm_max_pd(self.0, b.0))
        }
        fn select_gt(a: Self, b: Self, x: Self, y: Self) -> Self {
            let m = _mm_cmpgt_pd(a.0, b.0);
            Sse2(_mm_or_pd(_mm_and_pd(m, x.0), _mm_andnot_pd(m, y.0)))
        }
        fn select_zero(a: Self, x: Self, y: Self) -> Self {
            let m = _mm_cmpeq_pd(a.0, _mm_setzero_pd());
            Sse2(_mm_or_pd(_mm_and_pd(m, x.0), _mm_andnot_pd(m, y.0)))
        }
        fn any_gt(a: Self, b: Self) -> bool {
            _mm_movemask_pd(_mm_cmpgt_pd(a.0, b.0)) != 0
        }
        fn shift_in(self, prev: Self) -> Self {
            Sse2(_mm_shuffle_pd::<0b01>(prev.0, self.0))
        }
    }
}

impl Lanes for Avx2 {
    const N: usize = 4;
    #[inline(always)]
    unsafe fn load(p: *const f64) -> Self {
        // SAFETY: `p..p + 4` readable and AVX2 on this CPU (the caller's).
        Avx2(unsafe { _mm256_loadu_pd(p) })
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f64) {
        // SAFETY: `p..p + 4` writable and AVX2 on this CPU (the caller's).
        unsafe { _mm256_storeu_pd(p, self.0) }
    }
    intrinsics! {
        fn splat(x: f64) -> Self { Avx2(_mm256_set1_pd(x)) }
        fn add(self, b: Self) -> Self { Avx2(_mm256_add_pd(self.0, b.0)) }
        fn sub(self, b: Self) -> Self { Avx2(_mm256_sub_pd(self.0, b.0)) }
        fn mul(self, b: Self) -> Self { Avx2(_mm256_mul_pd(self.0, b.0)) }
        fn sqrt(self) -> Self { Avx2(_mm256_sqrt_pd(self.0)) }
        fn abs(self) -> Self { Avx2(_mm256_andnot_pd(_mm256_set1_pd(SIGN), self.0)) }
        fn neg(self) -> Self { Avx2(_mm256_xor_pd(_mm256_set1_pd(SIGN), self.0)) }
        fn min(self, b: Self) -> Self { Avx2(_mm256_min_pd(self.0, b.0)) }
        fn max(self, b: Self) -> Self { Avx2(_mm256_max_pd(self.0, b.0)) }
        fn select_gt(a: Self, b: Self, x: Self, y: Self) -> Self {
            let m = _mm256_cmp_pd::<_CMP_GT_OQ>(a.0, b.0);
            Avx2(_mm256_blendv_pd(y.0, x.0, m))
        }
        fn select_zero(a: Self, x: Self, y: Self) -> Self {
            let m = _mm256_cmp_pd::<_CMP_EQ_OQ>(a.0, _mm256_setzero_pd());
            Avx2(_mm256_blendv_pd(y.0, x.0, m))
        }
        fn any_gt(a: Self, b: Self) -> bool {
            _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(a.0, b.0)) != 0
        }
        fn shift_in(self, prev: Self) -> Self {
            // [prev2, prev3, self0, self1], then lanes 1, 0', 3, 2' of that and self.
            let t = _mm256_permute2f128_pd::<0x21>(prev.0, self.0);
            Avx2(_mm256_shuffle_pd::<0b0101>(t, self.0))
        }
    }
}

impl Lanes for Avx512 {
    const N: usize = 8;
    #[inline(always)]
    unsafe fn load(p: *const f64) -> Self {
        // SAFETY: `p..p + 8` readable and AVX-512F on this CPU (the caller's).
        Avx512(unsafe { _mm512_loadu_pd(p) })
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f64) {
        // SAFETY: `p..p + 8` writable and AVX-512F on this CPU (the caller's).
        unsafe { _mm512_storeu_pd(p, self.0) }
    }
    intrinsics! {
        fn splat(x: f64) -> Self { Avx512(_mm512_set1_pd(x)) }
        fn add(self, b: Self) -> Self { Avx512(_mm512_add_pd(self.0, b.0)) }
        fn sub(self, b: Self) -> Self { Avx512(_mm512_sub_pd(self.0, b.0)) }
        fn mul(self, b: Self) -> Self { Avx512(_mm512_mul_pd(self.0, b.0)) }
        fn sqrt(self) -> Self { Avx512(_mm512_sqrt_pd(self.0)) }
        fn abs(self) -> Self { Avx512(_mm512_abs_pd(self.0)) }
        fn neg(self) -> Self {
            let sign = _mm512_set1_epi64(i64::MIN);
            Avx512(_mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(self.0), sign)))
        }
        fn min(self, b: Self) -> Self { Avx512(_mm512_min_pd(self.0, b.0)) }
        fn max(self, b: Self) -> Self { Avx512(_mm512_max_pd(self.0, b.0)) }
        fn select_gt(a: Self, b: Self, x: Self, y: Self) -> Self {
            let m = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(a.0, b.0);
            Avx512(_mm512_mask_blend_pd(m, y.0, x.0))
        }
        fn select_zero(a: Self, x: Self, y: Self) -> Self {
            let m = _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(a.0, _mm512_setzero_pd());
            Avx512(_mm512_mask_blend_pd(m, y.0, x.0))
        }
        fn any_gt(a: Self, b: Self) -> bool {
            _mm512_cmp_pd_mask::<_CMP_GT_OQ>(a.0, b.0) != 0
        }
        fn shift_in(self, prev: Self) -> Self {
            Avx512(_mm512_castsi512_pd(_mm512_alignr_epi64::<7>(
                _mm512_castpd_si512(self.0),
                _mm512_castpd_si512(prev.0),
            )))
        }
    }
}
