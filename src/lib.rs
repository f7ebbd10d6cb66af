//! seismic: time-history simulation of buildings fitted with dynamic vibration absorbers
//! (a pendulum and a spring-mass on a shear building), with the paper's J1 index.
//!
//! The physics and numerics live in the `seismic-core` crate (re-exported here under the same
//! module names); this crate adds scenarios (TOML → typed settings, [`scenario`]), the jobs both
//! the binary and the Python module run ([`app`], [`sweep`], [`validate`]) and their outputs
//! ([`output`]). Layers, each depending only on those below: [`output`] → [`sweep`],
//! [`validate`] → [`app`] → [`scenario`] → the core.
//!
//! Examples: the book's chapter "From Rust" (`docs/src/rust.md`), whose code runs as this
//! crate's doc-tests.

// The numerical kernels index several arrays of one length by one DOF, lane or frequency index,
// and the checks write `!(x <= limit)` so that NaN is refused along with out-of-range values.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod app;
pub mod output;
pub mod scenario;
pub mod sweep;
pub mod validate;

pub use seismic_core::{
    accuracy, design, error, frf, generate, identify, input, interrupt, lanes, metrics, model, numbers, plausibility,
    pushover, record, signal, solver, spectrum,
};
pub use seismic_core::{Error, Result};

/// The book's "From Rust" chapter, so that its examples run as doc-tests.
#[doc = include_str!("../docs/src/rust.md")]
#[cfg(doctest)]
pub struct BookFromRust;
