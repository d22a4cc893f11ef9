//! 64-bit ARM's NEON (Advanced SIMD), in every CPU of the architecture. Every operation is
//! the plain IEEE-754 one per lane; `vfmaq_f64` (fused) is not used.

use super::Lanes;
use core::arch::aarch64::*;

#[derive(Clone, Copy)]
pub(super) struct Neon(float64x2_t);

/// Each method one intrinsic call (or a few) in an `unsafe` block.
macro_rules! intrinsics {
    ($(fn $name:ident($($args:tt)*) -> $out:ty { $($body:tt)* })*) => {
        $(
            #[inline(always)]
            fn $name($($args)*) -> $out {
                // SAFETY: NEON is in every aarch64 CPU (the target's baseline), and these
                // intrinsics touch no memory.
                unsafe { $($body)* }
            }
        )*
    };
}

impl Lanes for Neon {
    const N: usize = 2;
    #[inline(always)]
    unsafe fn load(p: *const f64) -> Self {
        // SAFETY: `p..p + 2` readable (the caller's); vld1q_f64 needs no alignment beyond f64's.
        Neon(unsafe { vld1q_f64(p) })
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f64) {
        // SAFETY: `p..p + 2` writable (the caller's); vst1q_f64 needs no alignment beyond f64's.
        unsafe { vst1q_f64(p, self.0) }
    }
    intrinsics! {
        fn splat(x: f64) -> Self {
            Neon(vdupq_n_f64(x))
        }
        fn add(self, b: Self) -> Self {
            Neon(vaddq_f64(self.0, b.0))
        }
        fn sub(self, b: Self) -> Self {
            Neon(vsubq_f64(self.0, b.0))
        }
        fn mul(self, b: Self) -> Self {
            Neon(vmulq_f64(self.0, b.0))
        }
        fn sqrt(self) -> Self {
            Neon(vsqrtq_f64(self.0))
        }
        fn abs(self) -> Self {
            Neon(vabsq_f64(self.0))
        }
        fn neg(self) -> Self {
            Neon(vnegq_f64(self.0))
        }
        fn min(self, b: Self) -> Self {
            // Not vminq_f64, whose NaN and signed-zero rules differ from `Lanes::min`'s: the
            // comparison and a select.
            Neon(vbslq_f64(vcltq_f64(self.0, b.0), self.0, b.0))
        }
        fn max(self, b: Self) -> Self {
            Neon(vbslq_f64(vcgtq_f64(self.0, b.0), self.0, b.0))
        }
        fn select_gt(a: Self, b: Self, x: Self, y: Self) -> Self {
            Neon(vbslq_f64(vcgtq_f64(a.0, b.0), x.0, y.0))
        }
        fn select_zero(a: Self, x: Self, y: Self) -> Self {
            Neon(vbslq_f64(vceqzq_f64(a.0), x.0, y.0))
        }
        fn any_gt(a: Self, b: Self) -> bool {
            vmaxvq_u32(vreinterpretq_u32_u64(vcgtq_f64(a.0, b.0))) != 0
        }
        fn shift_in(self, prev: Self) -> Self {
            // [prev[1], self[0]]: the pair's lanes from lane 1 of `prev` on.
            Neon(vextq_f64::<1>(prev.0, self.0))
        }
    }
}
