//! WebAssembly SIMD128: the crate is built with it for the page (.cargo/config.toml), so its
//! intrinsics are the build's own and only the loads and stores, through raw pointers, are
//! unsafe.

use super::Lanes;
use core::arch::wasm32::*;

#[derive(Clone, Copy)]
pub(super) struct Simd128(v128);

impl Lanes for Simd128 {
    const N: usize = 2;
    #[inline(always)]
    unsafe fn load(p: *const f64) -> Self {
        // SAFETY: `p..p + 2` readable (the caller's); v128_load needs no alignment.
        Simd128(unsafe { v128_load(p as *const v128) })
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f64) {
        // SAFETY: `p..p + 2` writable (the caller's); v128_store needs no alignment.
        unsafe { v128_store(p as *mut v128, self.0) }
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
        // definition of `Lanes::min` (and one minpd on x86).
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
}
