//! seismic: time-history simulation of buildings fitted with dynamic vibration absorbers
//! (a pendulum and a spring-mass on a shear building), with the paper's J1 index.
//!
//! Layers, each depending only on those below: [`app`] → [`design`], [`metrics`] →
//! [`solver`] → [`model`] → [`record`]. The solver and model never see TOML or output.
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

pub mod accuracy;
pub mod app;
pub mod design;
pub mod error;
pub mod input;
pub mod interrupt;
pub mod lanes;
pub mod metrics;
pub mod model;
pub mod numbers;
pub mod output;
pub mod plausibility;
pub mod record;
pub mod scenario;
pub mod signal;
pub mod solver;
pub mod spectrum;
pub mod sweep;
pub mod validate;

pub use error::{Error, Result};
pub mod frf;
pub mod generate;
pub mod identify;
