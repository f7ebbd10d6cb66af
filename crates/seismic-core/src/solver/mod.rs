//! Time integrators over a [`Model`](crate::model::Model): one transient driver (Newton with a
//! pluggable convergence test, sub-stepping, recorders) with pluggable implicit rules (Newmark-β,
//! HHT-α, generalised-α), the Dop853 reference, and the exact state-transition solution of the
//! linear system; all read an [`Excitation`].

pub mod analysis;
pub mod dense;
pub mod dopri;
pub mod exact;
pub mod excitation;
pub mod generalized_alpha;
pub mod hht;
pub mod lockstep;
pub mod newmark;
pub mod newton;
pub mod rule;
pub mod transient;

pub use crate::failure::{IntegrationError, NewtonFailure, DIVERGENCE_LIMIT};
pub use analysis::{IntegrationStats, Recorder};
pub use excitation::{Excitation, Harmonic};
pub use generalized_alpha::generalized_alpha;
pub use hht::hht;
pub use newmark::{Newmark, NewmarkSettings};
pub use newton::{ConvergenceTest, NewtonSettings};
pub use rule::{AlphaFamily, IntegrationRule};
pub use transient::DriverSettings;
