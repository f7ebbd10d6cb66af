//! seismic: time-history simulation of buildings fitted with dynamic vibration absorbers
//! (a pendulum and a spring-mass on a shear building), with the paper's J1 index.
//!
//! The physics and numerics live in the `seismic-core` crate (re-exported here under the same
//! module names); this crate adds scenarios (TOML → typed settings, [`scenario`]), the jobs both
//! the binary and the Python module run ([`app`], [`sweep`], [`validate`]) and their outputs
//! ([`output`]). Layers, each depending only on those below: [`app`] → [`design`],
//! [`metrics`] → [`solver`] → [`model`] → [`record`].
//!
//! ```
//! use std::path::Path;
//! use seismic::scenario::Scenario;
//!
//! // The paper's building (the defaults) with a fixed-points pendulum, under built-in Kobe.
//! let toml = r#"
//!     name = "example"
//!     [[absorbers]]
//!     kind = "pendulum"
//!     floor = 2
//!     mode = 1
//!     mass_ratio = 0.12
//!     [[records]]
//!     file = "kobe"
//!     [analysis]
//!     pendulum = "linear"
//! "#;
//! let scenario = Scenario::parse(toml, Path::new("example.toml")).unwrap();
//! let report = seismic::app::run(&scenario).unwrap();
//! // Den Hartog: f = 1 / (1 + μ).
//! assert!((report.absorbers[0].tuning.frequency_ratio - 1.0 / 1.12).abs() < 1e-12);
//! assert!(report.records[0].performance.j1 < 1.0);
//! ```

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
    record, signal, solver, spectrum,
};
pub use seismic_core::{Error, Result};
