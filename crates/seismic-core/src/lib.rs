//! seismic-core: the physics and numerics of seismic, with no file formats of its own output,
//! no command line and no terminal: shear buildings and their absorbers as models
//! ([`model`]), the time integrators that step them ([`solver`], [`lanes`]), ground-motion
//! records ([`record`]), spectra, signals and generated motions, absorber design
//! ([`design`]), the frequency response ([`frf`]), identification's fit ([`identify`]) and the
//! response metrics ([`metrics`]). Every quantity is SI (kg, m, s, N, rad).
//!
//! Layers, each depending only on those below (no module imports one that imports it back,
//! checked by `.ci/module_cycles.py`): [`failure`] and [`error`] at the bottom; [`record`],
//! [`lanes`] and [`model`]; [`solver`] over the model and the records; [`metrics`], [`frf`],
//! [`design`] and [`spectrum`] over those; [`identify`] at the top. Errors are typed
//! ([`Error`]), each naming its file, key, line or record.

// The numerical kernels index several arrays of one length by one DOF, lane or frequency index,
// and the checks write `!(x <= limit)` so that NaN is refused along with out-of-range values.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod accuracy;
pub mod design;
pub mod error;
pub mod failure;
pub mod frf;
pub mod generate;
pub mod identify;
pub mod input;
pub mod interrupt;
pub mod lanes;
pub mod metrics;
pub mod model;
pub mod numbers;
pub mod plausibility;
pub mod pushover;
pub mod record;
pub mod signal;
pub mod solver;
pub mod spectrum;

pub use error::{Error, Result};
