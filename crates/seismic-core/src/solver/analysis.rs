//! What every analysis shares: the [`Recorder`] it commits its steps to, its counters, the stop
//! check and the initial accelerations.

use crate::failure::IntegrationError;
use crate::model::storeys::state::StoreyState;
use crate::model::system::{Model, StateRef, TangentWeights};

/// Sees every committed step of an analysis (an OpenSees recorder); `T` holds one design
/// (`f64`) or one per lane ([`crate::lanes`]).
pub trait Recorder<T = f64> {
    /// Called once per committed step, including the initial state at `t_s = 0`.
    fn commit(&mut self, t_s: f64, a_g_m_s2: f64, s: StateRef<T>);
    /// Called just before each [`Recorder::commit`] with the model's yielding storeys as
    /// committed ([`Model::storeys`]), where it has any. The default ignores them.
    fn commit_storeys(&mut self, storeys: &[StoreyState]) {
        let _ = storeys;
    }
}

impl<T, A: Recorder<T>, B: Recorder<T>> Recorder<T> for (A, B) {
    fn commit(&mut self, t_s: f64, a_g_m_s2: f64, s: StateRef<T>) {
        self.0.commit(t_s, a_g_m_s2, s);
        self.1.commit(t_s, a_g_m_s2, s);
    }
    fn commit_storeys(&mut self, storeys: &[StoreyState]) {
        self.0.commit_storeys(storeys);
        self.1.commit_storeys(storeys);
    }
}

/// A recorder that may be absent (None records nothing): one recorder type for runs that
/// record more or less, so that they share one compiled copy of the step loops.
impl<T, R: Recorder<T>> Recorder<T> for Option<R> {
    fn commit(&mut self, t_s: f64, a_g_m_s2: f64, s: StateRef<T>) {
        if let Some(r) = self {
            r.commit(t_s, a_g_m_s2, s);
        }
    }
    fn commit_storeys(&mut self, storeys: &[StoreyState]) {
        if let Some(r) = self {
            r.commit_storeys(storeys);
        }
    }
}

impl<T, R: Recorder<T> + ?Sized> Recorder<T> for &mut R {
    fn commit(&mut self, t_s: f64, a_g_m_s2: f64, s: StateRef<T>) {
        (**self).commit(t_s, a_g_m_s2, s);
    }
    fn commit_storeys(&mut self, storeys: &[StoreyState]) {
        (**self).commit_storeys(storeys);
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

/// Fails when the job was asked to stop ([`crate::interrupt`]), on every
/// [`CHECK_EVERY`](crate::interrupt::CHECK_EVERY)-th step `k`.
pub(crate) fn check_interrupt(k: usize, time_s: f64) -> Result<(), IntegrationError> {
    if k.is_multiple_of(crate::interrupt::CHECK_EVERY) && crate::interrupt::requested() {
        return Err(IntegrationError::Interrupted { time_s });
    }
    Ok(())
}

/// Solves `M(q) q̈ = -r(q, q̇, 0, a_g)` for the accelerations, writing them into `a`.
pub(crate) fn accelerations<M: Model>(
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
    model.tangent(StateRef { q, v, a }, a_g, TangentWeights::MASS, work);
    let ok = super::dense::solve_in_place(work, &mut r);
    for (ai, ri) in a.iter_mut().zip(&r) {
        *ai = -ri;
    }
    ok
}
