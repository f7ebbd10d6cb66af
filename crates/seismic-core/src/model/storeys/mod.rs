//! Yielding storeys (OpenSees' uniaxial materials on a storey's drift `d = x_i - x_(i-1)`): each
//! law turns the last committed state and a trial drift into the storey's force and consistent
//! tangent, changing nothing ([`StoreyLaw::trial`], OpenSees' `setTrialStrain`); the model makes
//! the converged one the committed state ([`StoreyState::committed`], `commitState`). A step
//! Newton cannot solve is retried from the committed state as it stands: there is nothing to
//! revert.

mod bilinear;
mod bouc_wen;
mod law;
pub(crate) mod state;
mod yielding;

pub use bilinear::Bilinear;
pub use bouc_wen::{BoucWen, DEFAULT_BETA, DEFAULT_EXPONENT, DEFAULT_GAMMA};

pub use law::StoreyLaw;
pub use state::{PastCollapse, StoreyState, Trial};
pub use yielding::YieldingStoreys;
