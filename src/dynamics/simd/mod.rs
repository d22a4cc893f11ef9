//! The one place of the solver with `unsafe`: vectors of f64 lanes, the choice of vector path
//! and the sweep's view of the per-node arrays. Everything outside this module is safe Rust
//! (`dynamics` denies `unsafe_code`); what is here keeps to three rules, each stated where an
//! `unsafe` block relies on it:
//!
//! - An intrinsic of an instruction set wider than the build's runs only inside a function
//!   compiled for that set, entered after the CPU was found to have it (`VectorPath::dispatch`).
//!   The vector types of those sets are private to this module, so code elsewhere can reach
//!   them only through `dispatch`.
//! - A raw load or store touches only memory that a length check has shown to be in the
//!   slice or per-node array it came from (`Lanes::from_slice`, `SweepArrays::walk`).
//! - The sweep's view holds the `&mut` borrows of the arrays it writes for as long as it
//!   lives, and hands out one cursor at a time.
//!
//! Every lane operation is one IEEE-754 operation, correctly rounded, with no fused
//! multiply-add, and the comparisons and selects are defined by what they return (not by an
//! instruction's NaN or signed-zero rules), so the same sequence of operations gives the same
//! bits in every lane of every path: the kernel is written once, generic over `Lanes`, and each
//! path only chooses how many nodes it takes at a time.

// Each `unsafe` states its invariant, and an `unsafe fn`'s body is no blanket licence.
#![deny(unsafe_op_in_unsafe_fn, clippy::undocumented_unsafe_blocks)]

mod arrays;
#[cfg(target_arch = "aarch64")]
mod neon;
#[cfg(test)]
mod tests;
#[cfg(target_arch = "wasm32")]
mod wasm;
#[cfg(target_arch = "x86_64")]
mod x86;

pub(super) use arrays::{NodeCursor, SweepArrays, SweepInputs};

/// A vector of `N` f64 lanes.
// `pub` for `friction::TransitionLaw`, whose methods take it; `simd` is private, so the crate
// alone names it.
pub trait Lanes: Copy {
    const N: usize;
    /// Lanes from `p`, which must be readable for `N` values (no alignment needed).
    ///
    /// # Safety
    /// `p..p + N` readable, and the vector type's instruction set enabled in the caller.
    #[doc(hidden)]
    unsafe fn load(p: *const f64) -> Self;
    /// # Safety
    /// `p..p + N` writable, and the vector type's instruction set enabled in the caller.
    #[doc(hidden)]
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

    /// The first `N` values of `s`.
    #[inline(always)]
    fn from_slice(s: &[f64]) -> Self {
        assert!(
            s.len() >= Self::N,
            "{} values for {} lanes",
            s.len(),
            Self::N
        );
        // SAFETY: `s` holds N values (checked above); the lanes' instruction set is enabled
        // wherever a value of their type exists (module comment).
        unsafe { Self::load(s.as_ptr()) }
    }

    /// The lanes into the first `N` values of `s`.
    #[inline(always)]
    fn write_to(self, s: &mut [f64]) {
        assert!(
            s.len() >= Self::N,
            "{} values for {} lanes",
            s.len(),
            Self::N
        );
        // SAFETY: as `from_slice`.
        unsafe { self.store(s.as_mut_ptr()) }
    }

    /// The last lane.
    #[inline(always)]
    fn last(self) -> f64 {
        let mut a = [0.0; MAX_LANES];
        self.write_to(&mut a);
        a[Self::N - 1]
    }

    /// `f` applied to each lane in turn (for what has no vector form, e.g. `exp`).
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut a = [0.0; MAX_LANES];
        self.write_to(&mut a);
        for x in &mut a[..Self::N] {
            *x = f(*x);
        }
        Self::from_slice(&a)
    }

    /// `x` clipped to ±`limit` (`limit` ≥ 0): `if x < −limit { −limit } else { x }`, then
    /// `if that > limit { limit } else { that }`.
    #[inline(always)]
    fn clip(self, limit: Self) -> Self {
        limit.min(limit.neg().max(self))
    }
}

/// The widest vector's lanes (AVX-512's eight).
pub(crate) const MAX_LANES: usize = 8;

/// Single nodes, and every path's nodes left over at the end of a run.
impl Lanes for f64 {
    const N: usize = 1;
    #[inline(always)]
    unsafe fn load(p: *const f64) -> f64 {
        // SAFETY: the caller's (`p` readable).
        unsafe { *p }
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f64) {
        // SAFETY: the caller's (`p` writable).
        unsafe { *p = self }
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

/// Work written once over `Lanes` and run on a vector path: `VectorPath::dispatch` compiles
/// `run` for each path's instruction set and calls the one the path names. A new vectorised
/// helper is one implementation of this trait (its `run` and everything it inlines is compiled
/// per path; what it calls without inlining is not).
pub(crate) trait Vectorised {
    type Output;
    fn run<V: Lanes>(self) -> Self::Output;
}

/// The widest vectors the CPU running the solver has, chosen once per run (`Simulation`
/// detects it when it is made; `VectorPath::dispatch` enters the path once per call of the
/// time loop). Every path does the same operations in the same order on each node, so all
/// give the same bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VectorPath {
    /// Two f64 lanes: SSE2 on x86-64, SIMD128 in the page, NEON on 64-bit ARM; single f64
    /// elsewhere.
    Baseline,
    /// AVX2: four f64 lanes.
    Avx2,
    /// AVX-512: eight f64 lanes.
    Avx512,
}

impl VectorPath {
    /// Every path, narrowest first.
    pub const ALL: [VectorPath; 3] = [VectorPath::Baseline, VectorPath::Avx2, VectorPath::Avx512];

    /// The widest path this CPU runs.
    pub fn detect() -> VectorPath {
        let mut widest = VectorPath::Baseline;
        for path in VectorPath::ALL {
            if path.available() {
                widest = path;
            }
        }
        widest
    }

    /// Whether this CPU can run the path.
    pub fn available(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            match self {
                VectorPath::Baseline => true,
                VectorPath::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
                VectorPath::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            self == VectorPath::Baseline
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            VectorPath::Baseline if cfg!(target_arch = "wasm32") => "simd128 (f64x2)",
            VectorPath::Baseline if cfg!(target_arch = "x86_64") => "baseline (SSE2, f64x2)",
            VectorPath::Baseline if cfg!(target_arch = "aarch64") => "baseline (NEON, f64x2)",
            VectorPath::Baseline => "scalar (f64)",
            VectorPath::Avx2 => "AVX2 (f64x4)",
            VectorPath::Avx512 => "AVX-512 (f64x8)",
        }
    }

    /// `job` on this path's vectors, compiled for its instruction set. A path this CPU does
    /// not have (which `Simulation::use_vector_path` refuses) runs the baseline, with the same
    /// bits.
    #[inline(always)]
    pub(crate) fn dispatch<J: Vectorised>(self, job: J) -> J::Output {
        #[cfg(target_arch = "x86_64")]
        {
            x86::dispatch(self, job)
        }
        #[cfg(target_arch = "wasm32")]
        {
            job.run::<wasm::Simd128>()
        }
        #[cfg(target_arch = "aarch64")]
        {
            job.run::<neon::Neon>()
        }
        #[cfg(not(any(
            target_arch = "x86_64",
            target_arch = "wasm32",
            target_arch = "aarch64"
        )))]
        {
            job.run::<f64>()
        }
    }
}
