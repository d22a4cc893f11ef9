//! SlideLab: axial dynamics of a sliding drillstring with drag reduction oscillators.
//!
//! The layout follows the computation: a [`case`] describes the well, string, fluid, friction,
//! oscillators and numerics; [`well`] and [`string`] turn it into a grid; [`statics`] gives the
//! soft-string initial state; [`dynamics`] integrates the wave equation with Iwan friction;
//! [`study`] runs what users ask (with/without comparison, sweeps, limits); [`plot`] draws charts
//! on any plotters backend. Only the `wasm` module (the folder `src/wasm/`, compiled for
//! WebAssembly alone) knows about the browser.

// Unit tests compare with tolerances and may use the platform's sin and exp (clippy.toml).
#![cfg_attr(test, allow(clippy::disallowed_methods))]
// An `unsafe fn`'s body states each unsafe operation's invariant in a block of its own.
#![deny(unsafe_op_in_unsafe_fn)]

pub mod case;
pub mod dynamics;
pub mod error;
pub mod export;
pub mod plot;
pub mod statics;
pub mod string;
pub mod study;
pub mod well;

pub use dynamics::{validate, validate_with_limits, NATIVE_LIMITS, PAGE_LIMITS};
pub use error::Error;

#[cfg(target_arch = "wasm32")]
mod wasm;
