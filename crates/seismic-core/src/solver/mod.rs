//! Time integrators over a [`Model`](crate::model::Model): one transient driver (Newton with a
//! pluggable convergence test, sub-stepping, recorders) with pluggable implicit rules (Newmark-β,
//! HHT-α, generalised-α), the Dop853 reference, and the exact state-transition solution of the
//! linear system; all read an [`Excitation`].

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

pub use excitation::{Excitation, Harmonic};
pub use generalized_alpha::generalized_alpha;
pub use hht::hht;
pub use newmark::{Newmark, NewmarkSettings};
pub use newton::{ConvergenceTest, NewtonFailure, NewtonSettings};
pub use rule::{AlphaFamily, IntegrationRule};
pub use transient::DriverSettings;

use crate::model::StateRef;

/// Sees every committed step of an analysis (an OpenSees recorder); `T` holds one design
/// (`f64`) or one per lane ([`crate::lanes`]).
pub trait Recorder<T = f64> {
    /// Called once per committed step, including the initial state at `t_s = 0`.
    fn commit(&mut self, t_s: f64, a_g_m_s2: f64, s: StateRef<T>);
}

impl<T, A: Recorder<T>, B: Recorder<T>> Recorder<T> for (A, B) {
    fn commit(&mut self, t_s: f64, a_g_m_s2: f64, s: StateRef<T>) {
        self.0.commit(t_s, a_g_m_s2, s);
        self.1.commit(t_s, a_g_m_s2, s);
    }
}

impl<T, R: Recorder<T> + ?Sized> Recorder<T> for &mut R {
    fn commit(&mut self, t_s: f64, a_g_m_s2: f64, s: StateRef<T>) {
        (**self).commit(t_s, a_g_m_s2, s);
    }
}

/// Counters of one analysis.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct IntegrationStats {
    /// Committed analysis steps.
    pub steps: usize,
    /// Newton iterations over all steps (0 for explicit methods).
    pub newton_iterations: usize,
    /// Steps that had to be retried with sub-steps.
    pub retried_steps: usize,
    /// Right-hand-side evaluations (Dop853 only).
    pub function_evaluations: usize,
}

/// An analysis that could not be completed, with the time at which it failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// Newton did not converge even after splitting the step.
    #[error("Newton failed at t = {time_s:.6} s: {failure} (after {retries} step halvings)")]
    Newton { time_s: f64, failure: NewtonFailure, retries: u32 },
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
    /// The job was asked to stop ([`crate::interrupt`]).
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

/// Fails when the job was asked to stop ([`crate::interrupt`]), on every
/// [`CHECK_EVERY`](crate::interrupt::CHECK_EVERY)-th step `k`.
pub(crate) fn check_interrupt(k: usize, time_s: f64) -> Result<(), IntegrationError> {
    if k.is_multiple_of(crate::interrupt::CHECK_EVERY) && crate::interrupt::requested() {
        return Err(IntegrationError::Interrupted { time_s });
    }
    Ok(())
}

/// Solves `M(q) q̈ = -r(q, q̇, 0, a_g)` for the accelerations, writing them into `a`.
pub(crate) fn accelerations<M: crate::model::Model>(
    model: &M,
    q: &[f64],
    v: &[f64],
    a_g: f64,
    work: &mut nalgebra::DMatrix<f64>,
    a: &mut [f64],
) -> bool {
    a.fill(0.0);
    let mut r = vec![0.0; a.len()];
    model.residual(StateRef { q, v, a }, a_g, &mut r);
    model.tangent(StateRef { q, v, a }, a_g, crate::model::TangentWeights::MASS, work);
    let ok = dense::solve_in_place(work, &mut r);
    for (ai, ri) in a.iter_mut().zip(&r) {
        *ai = -ri;
    }
    ok
}
