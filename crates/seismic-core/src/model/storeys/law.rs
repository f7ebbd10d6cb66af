//! One storey's hysteresis law: the laws of [`super`] behind one type.

use super::bilinear::Bilinear;
use super::bouc_wen::BoucWen;
use super::state::{StoreyState, Trial};
use crate::error::Invalid;

/// One storey's hysteresis law, with its elastic stiffness `k` (N/m) and strength `f_y` (N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StoreyLaw {
    /// Kinematic hardening (OpenSees `Steel01`, three arguments).
    Bilinear(Bilinear),
    /// Smooth hysteresis (OpenSees `BoucWen`, `A = 1`, no degradation).
    BoucWen(BoucWen),
}

impl StoreyLaw {
    /// Force, tangent and `z` at trial drift `drift_m` (m) from the committed state `c`.
    #[inline]
    pub fn trial(&self, c: &StoreyState, drift_m: f64) -> Trial {
        match self {
            Self::Bilinear(l) => l.trial(c, drift_m),
            Self::BoucWen(l) => l.trial(c, drift_m),
        }
    }

    /// Elastic stiffness `k`, N/m.
    pub fn stiffness_n_per_m(&self) -> f64 {
        match self {
            Self::Bilinear(l) => l.stiffness_n_per_m,
            Self::BoucWen(l) => l.stiffness_n_per_m,
        }
    }

    /// Strength `f_y`, N.
    pub fn yield_force_n(&self) -> f64 {
        match self {
            Self::Bilinear(l) => l.yield_force_n,
            Self::BoucWen(l) => l.yield_force_n,
        }
    }

    /// Yield drift `f_y / k`, m: what a ductility is measured against.
    pub fn yield_drift_m(&self) -> f64 {
        self.yield_force_n() / self.stiffness_n_per_m()
    }

    /// Post-yield stiffness ratio (`b` of the bilinear law, `α` of Bouc-Wen), -.
    pub fn post_yield_ratio(&self) -> f64 {
        match self {
            Self::Bilinear(l) => l.post_yield_ratio,
            Self::BoucWen(l) => l.alpha,
        }
    }

    /// The law's name in a scenario (`model = "…"`).
    pub fn name(&self) -> &'static str {
        match self {
            Self::Bilinear(_) => "bilinear",
            Self::BoucWen(_) => "bouc-wen",
        }
    }

    /// Checks the parameters, naming the scenario key at fault.
    pub fn validate(&self) -> Result<(), Invalid> {
        crate::model::spec::key_positive("yield_force_n", self.yield_force_n())?;
        let r = self.post_yield_ratio();
        if !(r.is_finite() && (0.0..1.0).contains(&r)) {
            return Err(Invalid::key(
                "post_yield_ratio",
                format!("post_yield_ratio = {} must be in [0, 1)", crate::numbers::show(r)),
            ));
        }
        match self {
            Self::Bilinear(_) => Ok(()),
            Self::BoucWen(l) => l.validate(),
        }
    }
}
