//! Vectors of f64 lanes for the node sweep: one trait, one implementation per instruction set
//! (AVX-512, AVX2, SSE2, WebAssembly SIMD128) and the plain f64 for single nodes.
//!
//! Every operation is one IEEE-754 operation per lane, correctly rounded, with no fused
//! multiply-add, and the comparisons and selects are defined by what they return (not by an
//! instruction's NaN or signed-zero rules), so the same sequence of operations gives the same
//! bits in every lane of every implementation: the sweep is written once, generic over `Lanes`,
//! and each path only chooses how many nodes it takes at a time.

/// A vector of `N` f64 lanes.
pub trait Lanes: Copy {
    const N: usize;
    /// `N` values from `p` (no alignment needed).
    ///
    /// # Safety
    /// `p..p + N` must be readable.
    unsafe fn load(p: *const f64) -> Self;
    /// # Safety
    /// `p..p + N` must be writable.
    unsafe fn store(self, p: *mut f64);
    fn splat(x: f64) -> Self;
    fn add(self, b: Self) -> Self;
    fn sub(self, b: Self) -> Self;
    fn mul(self, b: Self) -> Self;
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    fn neg(self) -> Self;
    /// `if self < b { self } else { b }` per lane.
    fn min(self, b: Self) -> Self;
    /// `if self > b { self } else { b }` per lane.
    fn max(self, b: Self) -> Self;
    /// `if a > b { x } else { y }` per lane.
    fn select_gt(a: Self, b: Self, x: Self, y: Self) -> Self;
    /// `if a == 0 { x } else { y }` per lane.
    fn select_zero(a: Self, x: Self, y: Self) -> Self;
    /// Whether `a > b` in any lane.
    fn any_gt(a: Self, b: Self) -> bool;
    /// `[prev[N − 1], self[0], …, self[N − 2]]`: the lanes moved up by one, the first taken
    /// from the last lane of `prev` (the value of the node before, from the vector before).
    fn shift_in(self, prev: Self) -> Self;
    /// The last lane.
    fn last(self) -> f64;
    /// `f` applied to each lane in turn (for what has no vector form, e.g. `exp`).
    fn map(self, f: impl Fn(f64) -> f64) -> Self;

    /// `x` clipped to ±`limit` (`limit` ≥ 0): `if x < −limit { −limit } else { x }`, then
    /// `if that > limit { limit } else { that }`.
    #[inline(always)]
    fn clip(self, limit: Self) -> Self {
        limit.min(limit.neg().max(self))
    }
}

impl Lanes for f64 {
    const N: usize = 1;
    #[inline(always)]
    unsafe fn load(p: *const f64) -> f64 {
        *p
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f64) {
        *p = self;
    }
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn add(self, b: f64) -> f64 {
        self + b
    }
    #[inline(always)]
    fn sub(self, b: f64) -> f64 {
        self - b
    }
    #[inline(always)]
    fn mul(self, b: f64) -> f64 {
        self * b
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn neg(self) -> f64 {
        -self
    }
    #[inline(always)]
    fn min(self, b: f64) -> f64 {
        if self < b {
            self
        } else {
            b
        }
    }
    #[inline(always)]
    fn max(self, b: f64) -> f64 {
        if self > b {
            self
        } else {
            b
        }
    }
    #[inline(always)]
    fn select_gt(a: f64, b: f64, x: f64, y: f64) -> f64 {
        if a > b {
            x
        } else {
            y
        }
    }
    #[inline(always)]
    fn select_zero(a: f64, x: f64, y: f64) -> f64 {
        if a == 0.0 {
            x
        } else {
            y
        }
    }
    #[inline(always)]
    fn any_gt(a: f64, b: f64) -> bool {
        a > b
    }
    #[inline(always)]
    fn shift_in(self, prev: f64) -> f64 {
        prev
    }
    #[inline(always)]
    fn last(self) -> f64 {
        self
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> f64 {
        f(self)
    }
}

/// Lanes through an array, for `map` and `last` (rare: once per run of nodes, or where the
/// operation has no vector form).
macro_rules! via_array {
    ($n:literal) => {
        #[inline(always)]
        fn last(self) -> f64 {
            let mut a = [0.0; $n];
            // SAFETY: `a` holds N values.
            unsafe { self.store(a.as_mut_ptr()) };
            a[$n - 1]
        }
        #[inline(always)]
        fn map(self, f: impl Fn(f64) -> f64) -> Self {
            let mut a = [0.0; $n];
            // SAFETY: `a` holds N values.
            unsafe {
                self.store(a.as_mut_ptr());
                for x in &mut a {
                    *x = f(*x);
                }
                Self::load(a.as_ptr())
            }
        }
    };
}

#[cfg(target_arch = "x86_64")]
pub(super) use x86::{Avx2, Avx512, Sse2};

/// The x86-64 vectors. Their methods call the intrinsics of a wider instruction set than the
/// crate is compiled for: they are only used inside the sweep's `#[target_feature]` functions
/// (after the CPU was checked at run time), where they inline into code compiled for it.
#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::Lanes;
    use std::arch::x86_64::*;

    #[derive(Clone, Copy)]
    pub struct Sse2(__m128d);
    #[derive(Clone, Copy)]
    pub struct Avx2(__m256d);
    #[derive(Clone, Copy)]
    pub struct Avx512(__m512d);

    // SAFETY (every `unsafe` block below): the intrinsic's instruction set is the one the
    // caller was compiled for (SSE2 is x86-64's baseline; see the module's comment).

    impl Lanes for Sse2 {
        const N: usize = 2;
        #[inline(always)]
        unsafe fn load(p: *const f64) -> Self {
            Sse2(_mm_loadu_pd(p))
        }
        #[inline(always)]
        unsafe fn store(self, p: *mut f64) {
            _mm_storeu_pd(p, self.0)
        }
        #[inline(always)]
        fn splat(x: f64) -> Self {
            unsafe { Sse2(_mm_set1_pd(x)) }
        }
        #[inline(always)]
        fn add(self, b: Self) -> Self {
            unsafe { Sse2(_mm_add_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn sub(self, b: Self) -> Self {
            unsafe { Sse2(_mm_sub_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn mul(self, b: Self) -> Self {
            unsafe { Sse2(_mm_mul_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            unsafe { Sse2(_mm_sqrt_pd(self.0)) }
        }
        #[inline(always)]
        fn abs(self) -> Self {
            unsafe { Sse2(_mm_andnot_pd(_mm_set1_pd(-0.0), self.0)) }
        }
        #[inline(always)]
        fn neg(self) -> Self {
            unsafe { Sse2(_mm_xor_pd(_mm_set1_pd(-0.0), self.0)) }
        }
        #[inline(always)]
        fn min(self, b: Self) -> Self {
            // minpd returns the second operand unless the first is less.
            unsafe { Sse2(_mm_min_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn max(self, b: Self) -> Self {
            unsafe { Sse2(_mm_max_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn select_gt(a: Self, b: Self, x: Self, y: Self) -> Self {
            unsafe {
                let m = _mm_cmpgt_pd(a.0, b.0);
                Sse2(_mm_or_pd(_mm_and_pd(m, x.0), _mm_andnot_pd(m, y.0)))
            }
        }
        #[inline(always)]
        fn select_zero(a: Self, x: Self, y: Self) -> Self {
            unsafe {
                let m = _mm_cmpeq_pd(a.0, _mm_setzero_pd());
                Sse2(_mm_or_pd(_mm_and_pd(m, x.0), _mm_andnot_pd(m, y.0)))
            }
        }
        #[inline(always)]
        fn any_gt(a: Self, b: Self) -> bool {
            unsafe { _mm_movemask_pd(_mm_cmpgt_pd(a.0, b.0)) != 0 }
        }
        #[inline(always)]
        fn shift_in(self, prev: Self) -> Self {
            unsafe { Sse2(_mm_shuffle_pd::<0b01>(prev.0, self.0)) }
        }
        via_array!(2);
    }

    impl Lanes for Avx2 {
        const N: usize = 4;
        #[inline(always)]
        unsafe fn load(p: *const f64) -> Self {
            Avx2(_mm256_loadu_pd(p))
        }
        #[inline(always)]
        unsafe fn store(self, p: *mut f64) {
            _mm256_storeu_pd(p, self.0)
        }
        #[inline(always)]
        fn splat(x: f64) -> Self {
            unsafe { Avx2(_mm256_set1_pd(x)) }
        }
        #[inline(always)]
        fn add(self, b: Self) -> Self {
            unsafe { Avx2(_mm256_add_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn sub(self, b: Self) -> Self {
            unsafe { Avx2(_mm256_sub_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn mul(self, b: Self) -> Self {
            unsafe { Avx2(_mm256_mul_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            unsafe { Avx2(_mm256_sqrt_pd(self.0)) }
        }
        #[inline(always)]
        fn abs(self) -> Self {
            unsafe { Avx2(_mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0)) }
        }
        #[inline(always)]
        fn neg(self) -> Self {
            unsafe { Avx2(_mm256_xor_pd(_mm256_set1_pd(-0.0), self.0)) }
        }
        #[inline(always)]
        fn min(self, b: Self) -> Self {
            unsafe { Avx2(_mm256_min_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn max(self, b: Self) -> Self {
            unsafe { Avx2(_mm256_max_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn select_gt(a: Self, b: Self, x: Self, y: Self) -> Self {
            unsafe {
                let m = _mm256_cmp_pd::<_CMP_GT_OQ>(a.0, b.0);
                Avx2(_mm256_blendv_pd(y.0, x.0, m))
            }
        }
        #[inline(always)]
        fn select_zero(a: Self, x: Self, y: Self) -> Self {
            unsafe {
                let m = _mm256_cmp_pd::<_CMP_EQ_OQ>(a.0, _mm256_setzero_pd());
                Avx2(_mm256_blendv_pd(y.0, x.0, m))
            }
        }
        #[inline(always)]
        fn any_gt(a: Self, b: Self) -> bool {
            unsafe { _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(a.0, b.0)) != 0 }
        }
        #[inline(always)]
        fn shift_in(self, prev: Self) -> Self {
            unsafe {
                // [prev2, prev3, self0, self1], then lanes 1, 0', 3, 2' of that and self.
                let t = _mm256_permute2f128_pd::<0x21>(prev.0, self.0);
                Avx2(_mm256_shuffle_pd::<0b0101>(t, self.0))
            }
        }
        via_array!(4);
    }

    impl Lanes for Avx512 {
        const N: usize = 8;
        #[inline(always)]
        unsafe fn load(p: *const f64) -> Self {
            Avx512(_mm512_loadu_pd(p))
        }
        #[inline(always)]
        unsafe fn store(self, p: *mut f64) {
            _mm512_storeu_pd(p, self.0)
        }
        #[inline(always)]
        fn splat(x: f64) -> Self {
            unsafe { Avx512(_mm512_set1_pd(x)) }
        }
        #[inline(always)]
        fn add(self, b: Self) -> Self {
            unsafe { Avx512(_mm512_add_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn sub(self, b: Self) -> Self {
            unsafe { Avx512(_mm512_sub_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn mul(self, b: Self) -> Self {
            unsafe { Avx512(_mm512_mul_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            unsafe { Avx512(_mm512_sqrt_pd(self.0)) }
        }
        #[inline(always)]
        fn abs(self) -> Self {
            unsafe { Avx512(_mm512_abs_pd(self.0)) }
        }
        #[inline(always)]
        fn neg(self) -> Self {
            unsafe {
                let sign = _mm512_set1_epi64(i64::MIN);
                Avx512(_mm512_castsi512_pd(_mm512_xor_si512(
                    _mm512_castpd_si512(self.0),
                    sign,
                )))
            }
        }
        #[inline(always)]
        fn min(self, b: Self) -> Self {
            unsafe { Avx512(_mm512_min_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn max(self, b: Self) -> Self {
            unsafe { Avx512(_mm512_max_pd(self.0, b.0)) }
        }
        #[inline(always)]
        fn select_gt(a: Self, b: Self, x: Self, y: Self) -> Self {
            unsafe {
                let m = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(a.0, b.0);
                Avx512(_mm512_mask_blend_pd(m, y.0, x.0))
            }
        }
        #[inline(always)]
        fn select_zero(a: Self, x: Self, y: Self) -> Self {
            unsafe {
                let m = _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(a.0, _mm512_setzero_pd());
                Avx512(_mm512_mask_blend_pd(m, y.0, x.0))
            }
        }
        #[inline(always)]
        fn any_gt(a: Self, b: Self) -> bool {
            unsafe { _mm512_cmp_pd_mask::<_CMP_GT_OQ>(a.0, b.0) != 0 }
        }
        #[inline(always)]
        fn shift_in(self, prev: Self) -> Self {
            unsafe {
                Avx512(_mm512_castsi512_pd(_mm512_alignr_epi64::<7>(
                    _mm512_castpd_si512(self.0),
                    _mm512_castpd_si512(prev.0),
                )))
            }
        }
        via_array!(8);
    }
}

#[cfg(target_arch = "wasm32")]
pub(super) use wasm::Simd128;

/// WebAssembly SIMD128 (the crate is built with it for the page).
#[cfg(target_arch = "wasm32")]
mod wasm {
    use super::Lanes;
    use core::arch::wasm32::*;

    #[derive(Clone, Copy)]
    pub struct Simd128(v128);

    impl Lanes for Simd128 {
        const N: usize = 2;
        #[inline(always)]
        unsafe fn load(p: *const f64) -> Self {
            Simd128(v128_load(p as *const v128))
        }
        #[inline(always)]
        unsafe fn store(self, p: *mut f64) {
            v128_store(p as *mut v128, self.0)
        }
        #[inline(always)]
        fn splat(x: f64) -> Self {
            Simd128(f64x2_splat(x))
        }
        #[inline(always)]
        fn add(self, b: Self) -> Self {
            Simd128(f64x2_add(self.0, b.0))
        }
        #[inline(always)]
        fn sub(self, b: Self) -> Self {
            Simd128(f64x2_sub(self.0, b.0))
        }
        #[inline(always)]
        fn mul(self, b: Self) -> Self {
            Simd128(f64x2_mul(self.0, b.0))
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            Simd128(f64x2_sqrt(self.0))
        }
        #[inline(always)]
        fn abs(self) -> Self {
            Simd128(f64x2_abs(self.0))
        }
        #[inline(always)]
        fn neg(self) -> Self {
            Simd128(f64x2_neg(self.0))
        }
        #[inline(always)]
        fn min(self, b: Self) -> Self {
            // pmin(x, y) is `if y < x { y } else { x }`: with the operands swapped, the
            // definition above (and one minpd on x86).
            Simd128(f64x2_pmin(b.0, self.0))
        }
        #[inline(always)]
        fn max(self, b: Self) -> Self {
            // pmax(x, y) is `if x < y { y } else { x }`.
            Simd128(f64x2_pmax(b.0, self.0))
        }
        #[inline(always)]
        fn select_gt(a: Self, b: Self, x: Self, y: Self) -> Self {
            Simd128(v128_bitselect(x.0, y.0, f64x2_gt(a.0, b.0)))
        }
        #[inline(always)]
        fn any_gt(a: Self, b: Self) -> bool {
            v128_any_true(f64x2_gt(a.0, b.0))
        }
        #[inline(always)]
        fn select_zero(a: Self, x: Self, y: Self) -> Self {
            Simd128(v128_bitselect(x.0, y.0, f64x2_eq(a.0, f64x2_splat(0.0))))
        }
        #[inline(always)]
        fn shift_in(self, prev: Self) -> Self {
            Simd128(i64x2_shuffle::<1, 2>(prev.0, self.0))
        }
        via_array!(2);
    }
}
