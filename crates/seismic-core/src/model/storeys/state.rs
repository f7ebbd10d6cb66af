//! What a storey remembers between steps and what a law answers at a trial drift (a leaf: the
//! model's interface reads it without reading the laws).

/// What a storey remembers between steps: its committed drift (m), force (N), Bouc-Wen's
/// hysteretic variable `z` (-, 0 for the bilinear law) and the work its force has done,
/// `W = ∫ F dd` (J, trapezoidal over the converged steps, as OpenSees' `Steel01` accumulates it).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StoreyState {
    /// Drift, m.
    pub drift_m: f64,
    /// Hysteretic force (the storey's shear without P-Delta or damping), N.
    pub force_n: f64,
    /// Bouc-Wen's `z` (-1 ≤ z ≤ 1); 0 for the bilinear law.
    pub z: f64,
    /// Work of the hysteretic force since rest, J.
    pub work_j: f64,
}

/// A law's answer at a trial drift: the force (N), its consistent tangent `dF/dd` (N/m) and
/// the state it would commit to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trial {
    /// Force, N.
    pub force_n: f64,
    /// Consistent tangent, N/m.
    pub tangent_n_per_m: f64,
    /// Bouc-Wen's `z` at the trial drift (0 for the bilinear law).
    pub z: f64,
}

impl StoreyState {
    /// The state after the step from `self` to drift `drift_m`, whose law gave `trial`; the
    /// work grows by the trapezoid `½ (F_0 + F_1) (d_1 - d_0)`.
    pub fn committed(&self, drift_m: f64, trial: Trial) -> Self {
        Self {
            drift_m,
            force_n: trial.force_n,
            z: trial.z,
            work_j: self.work_j + 0.5 * (self.force_n + trial.force_n) * (drift_m - self.drift_m),
        }
    }
}

/// A storey past its collapse drift: which (1-based), its drift (m), that collapse drift (m)
/// and its drift over its yield drift (-).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PastCollapse {
    /// The storey, 1-based.
    pub storey: usize,
    /// Its committed drift, m.
    pub drift_m: f64,
    /// Its collapse drift, m.
    pub collapse_drift_m: f64,
    /// Its drift over its yield drift, -.
    pub ductility: f64,
}

impl PastCollapse {
    /// The collapse as the error of a run at `time_s` (s).
    pub fn error(&self, time_s: f64) -> crate::failure::IntegrationError {
        crate::failure::IntegrationError::Collapse {
            time_s,
            storey: self.storey,
            ductility: self.ductility,
            detail: format!(
                "storey {} drifted {:.4} m, past its collapse drift of {:.4} m (collapse_drift_ratio of its height)",
                self.storey, self.drift_m, self.collapse_drift_m
            ),
        }
    }
}
