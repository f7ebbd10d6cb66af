//! How an analysis fails: [`IntegrationError`] (with Newton's [`NewtonFailure`]), and the
//! divergence bound a state is held to. Below every other module of the analysis, so that the
//! error types of the whole crate can carry it.

/// Why Newton stopped without converging.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NewtonFailure {
    /// The iteration limit was reached; the last increment norm is given.
    NotConverged { iterations: usize, increment: f64 },
    /// The tangent was singular at this iteration.
    Singular { iteration: usize },
    /// A residual or increment became NaN or infinite at this iteration.
    NonFinite { iteration: usize },
}

/// An analysis that could not be completed, with the time at which it failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// Newton did not converge even after splitting the step.
    #[error("Newton failed at t = {time_s:.6} s: {failure} (after {retries} step halvings)")]
    Newton { time_s: f64, failure: NewtonFailure, retries: u32 },
    /// The storeys of a yielding building collapsed: Newton failed at every sub-step, or the
    /// drift left every physical bound. The storey furthest beyond its yield drift is named.
    #[error("the storeys collapsed at t = {time_s:.6} s: {detail}, with storey {storey} at {ductility:.3e} times its yield drift")]
    Collapse {
        /// When, s.
        time_s: f64,
        /// The storey furthest beyond its yield drift, 1-based.
        storey: usize,
        /// Its drift over its yield drift, -.
        ductility: f64,
        /// What failed, in words.
        detail: String,
    },
    /// The state left every physical bound (unstable step or parameters).
    #[error("the response diverged at t = {time_s:.6} s: DOF {} reached {value:e} (an unstable step size or parameters)", dof + 1)]
    Diverged {
        /// When, s.
        time_s: f64,
        /// Which DOF (0-based; the message counts from 1).
        dof: usize,
        /// Its value (m or rad; NaN when not finite).
        value: f64,
    },
    /// The mass matrix was singular (a zero or negative mass).
    #[error("singular mass matrix at t = {time_s:.6} s")]
    SingularMass { time_s: f64 },
    /// The reference integrator stopped.
    #[error("the reference integrator stopped at t = {time_s:.6} s: {message}")]
    Reference { time_s: f64, message: String },
    /// The job was asked to stop (`crate::interrupt`).
    #[error("interrupted at t = {time_s:.6} s")]
    Interrupted { time_s: f64 },
}

impl std::fmt::Display for NewtonFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NewtonFailure::NotConverged { iterations, increment } => {
                write!(f, "no convergence in {iterations} iterations (last increment {increment:e})")
            }
            NewtonFailure::Singular { iteration } => {
                write!(f, "singular tangent at iteration {iteration}")
            }
            NewtonFailure::NonFinite { iteration } => {
                write!(f, "non-finite residual at iteration {iteration}")
            }
        }
    }
}

/// Largest |q| (m or rad) accepted before a response counts as diverged.
pub const DIVERGENCE_LIMIT: f64 = 1e6;

/// True when a displacement `x` (m or rad) with velocity `v` has left every physical bound:
/// either is not finite, or |x| is past [`DIVERGENCE_LIMIT`].
pub(crate) fn out_of_bounds(x: f64, v: f64) -> bool {
    !x.is_finite() || !v.is_finite() || x.abs() > DIVERGENCE_LIMIT
}

/// Fails when the state is non-finite or past [`DIVERGENCE_LIMIT`].
pub(crate) fn check_state(time_s: f64, q: &[f64], v: &[f64]) -> Result<(), IntegrationError> {
    for (dof, (&x, &xd)) in q.iter().zip(v).enumerate() {
        if out_of_bounds(x, xd) {
            return Err(IntegrationError::Diverged { time_s, dof, value: if x.is_finite() { x } else { f64::NAN } });
        }
    }
    Ok(())
}

/// `e` as the collapse of the yielding storeys (Newton fails at every sub-step, or the drift
/// runs away, once a storey has lost its stiffness), naming `critical`: the storey (1-based)
/// furthest beyond its yield drift and that ratio, where the model has yielding storeys; `e`
/// itself otherwise.
pub(crate) fn collapse(e: IntegrationError, critical: Option<(usize, f64)>) -> IntegrationError {
    let (time_s, detail) = match &e {
        IntegrationError::Newton { time_s, failure, retries } => {
            (*time_s, format!("Newton failed at every sub-step ({failure}, after {retries} step halvings)"))
        }
        IntegrationError::Diverged { time_s, .. } => (*time_s, "the drift left every physical bound".to_string()),
        _ => return e,
    };
    match critical {
        Some((storey, ductility)) => IntegrationError::Collapse { time_s, storey, ductility, detail },
        None => e,
    }
}
