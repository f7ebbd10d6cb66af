//! The transient driver (OpenSees' `DirectIntegrationAnalysis`): for every step it asks the
//! [rule](super::rule) for a predictor, solves the rule's nonlinear step by Newton with a
//! pluggable [convergence test](super::newton::ConvergenceTest), halves a step Newton cannot
//! solve, and commits each step to a [`Recorder`]. It knows nothing of the rule's formulas.

use nalgebra::DMatrix;

use super::analysis::{accelerations, check_interrupt, IntegrationStats, Recorder};
use super::excitation::Excitation;
use super::newton::{self, NewtonSettings, NewtonWork, NonlinearSystem};
use super::rule::{IntegrationRule, StepState};
use crate::failure::{check_state, collapse, IntegrationError};
use crate::model::{Model, StateRef};

/// Driver settings: the Newton settings of each step and how often a failed step may be halved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriverSettings {
    /// Newton iteration limit and convergence test.
    pub newton: NewtonSettings,
    /// How many times a failed step may be halved before the analysis fails.
    pub max_halvings: u32,
}

/// Steps `model` from rest through `excitation` with `substeps` analysis steps per interval,
/// by `rule`, committing every converged step (sub-steps included) to the model
/// ([`Model::commit`]) and every analysis step to `recorder`.
pub fn integrate<M: Model, R: IntegrationRule + ?Sized, E: Excitation + ?Sized>(
    model: &mut M,
    rule: &R,
    settings: &DriverSettings,
    excitation: &E,
    substeps: usize,
    recorder: &mut impl Recorder,
) -> Result<IntegrationStats, IntegrationError> {
    let n = model.dof_count();
    let h = excitation.interval_s() / substeps as f64;
    let mut step = Step { model, rule, st: StepState::at_rest(n), h, a_g0: 0.0, a_g1: 0.0, weighted: false };
    let mut work = NewtonWork::new(n);
    let mut mass = DMatrix::zeros(n, n);
    let a_g0 = excitation.at_step(0, substeps);
    if !accelerations(&*step.model, &step.st.q0, &step.st.v0, a_g0, &mut mass, &mut step.st.a0) {
        return Err(IntegrationError::SingularMass { time_s: 0.0 });
    }
    record(&*step.model, recorder, 0.0, a_g0, &step.st);
    let driver = Driver { settings, excitation };
    let mut stats = IntegrationStats::default();
    let mut q1 = vec![0.0; n];
    let mut previous = a_g0;
    for k in 1..=excitation.intervals() * substeps {
        let a_g1 = excitation.at_step(k, substeps);
        let t0 = (k - 1) as f64 * h;
        driver.advance(&mut step, &mut work, &mut q1, t0, h, (previous, a_g1), 0, &mut stats)?;
        let t1 = k as f64 * h;
        check_state(t1, &step.st.q0, &step.st.v0).map_err(|e| collapse(e, step.model.critical_storey(&step.st.q0)))?;
        if let Some(fallen) = step.model.past_collapse() {
            return Err(fallen.error(t1));
        }
        check_interrupt(k, t1)?;
        record(&*step.model, recorder, t1, a_g1, &step.st);
        stats.steps += 1;
        previous = a_g1;
    }
    Ok(stats)
}

/// Shows the committed state `st` at `t_s` under `a_g` to `recorder`, the model's yielding
/// storeys first.
fn record<M: Model>(model: &M, recorder: &mut impl Recorder, t_s: f64, a_g: f64, st: &StepState) {
    let storeys = model.storeys();
    if !storeys.is_empty() {
        recorder.commit_storeys(storeys);
    }
    recorder.commit(t_s, a_g, StateRef { q: &st.q0, v: &st.v0, a: &st.a0 });
}

/// One step as a nonlinear system in the end displacements.
struct Step<'m, M, R: ?Sized> {
    model: &'m mut M,
    rule: &'m R,
    st: StepState,
    h: f64,
    a_g0: f64,
    a_g1: f64,
    /// Whether the last trial evaluates inside the step (at `qe`, `ve`, `ae`).
    weighted: bool,
}

impl<M: Model, R: IntegrationRule + ?Sized> Step<'_, M, R> {
    /// The excitation where the rule evaluates the residual.
    fn a_g(&self) -> f64 {
        let w = self.rule.excitation_weight();
        if w == 1.0 {
            self.a_g1
        } else {
            w * self.a_g1 + (1.0 - w) * self.a_g0
        }
    }

    /// Sets the trial state for `x`.
    fn kinematics(&mut self, x: &[f64]) {
        self.weighted = self.rule.trial(self.h, x, &mut self.st);
    }
}

/// The state the residual is evaluated at: the trial end state, or the rule's weighted one.
macro_rules! evaluation {
    ($step:expr, $x:expr) => {
        if $step.weighted {
            StateRef { q: &$step.st.qe, v: &$step.st.ve, a: &$step.st.ae }
        } else {
            StateRef { q: $x, v: &$step.st.v1, a: &$step.st.a1 }
        }
    };
}

impl<M: Model, R: IntegrationRule + ?Sized> NonlinearSystem for Step<'_, M, R> {
    #[inline]
    fn residual(&mut self, x: &[f64], r: &mut [f64]) {
        self.kinematics(x);
        let a_g = self.a_g();
        self.model.residual(evaluation!(self, x), a_g, r);
    }

    #[inline]
    fn jacobian(&mut self, x: &[f64], j: &mut DMatrix<f64>) {
        // Newton evaluates the residual at the same x just before: the trial state is current.
        let (a_g, w) = (self.a_g(), self.rule.weights(self.h));
        self.model.tangent(evaluation!(self, x), a_g, w, j);
    }

    #[inline]
    fn residual_and_jacobian(&mut self, x: &[f64], r: &mut [f64], j: &mut DMatrix<f64>) {
        self.kinematics(x);
        let (a_g, w) = (self.a_g(), self.rule.weights(self.h));
        self.model.residual_and_tangent(evaluation!(self, x), a_g, w, r, j);
    }
}

/// What the driver needs besides the step: its settings and the excitation (for sub-steps).
struct Driver<'a, E: ?Sized> {
    settings: &'a DriverSettings,
    excitation: &'a E,
}

impl<E: Excitation + ?Sized> Driver<'_, E> {
    /// Advances `step` by `h` from `t0` under excitation `(a_g0, a_g1)` at the step's ends,
    /// halving the step where Newton fails (OpenSees-style).
    #[allow(clippy::too_many_arguments)]
    fn advance<M: Model, R: IntegrationRule + ?Sized>(
        &self,
        step: &mut Step<'_, M, R>,
        work: &mut NewtonWork,
        q1: &mut [f64],
        t0: f64,
        h: f64,
        (a_g0, a_g1): (f64, f64),
        depth: u32,
        stats: &mut IntegrationStats,
    ) -> Result<(), IntegrationError> {
        step.h = h;
        step.a_g0 = a_g0;
        step.a_g1 = a_g1;
        step.rule.predict(h, &step.st, q1);
        let newton = &self.settings.newton;
        match newton::solve(step, q1, newton, newton.max_iterations, work) {
            Ok(iterations) => {
                stats.newton_iterations += iterations;
                // Newton's last evaluation was the residual at q1: v1 and a1 belong to it.
                step.st.commit(q1);
                step.model.commit(StateRef { q: &step.st.q0, v: &step.st.v0, a: &step.st.a0 });
                Ok(())
            }
            Err(failure) if depth >= self.settings.max_halvings => {
                let time_s = t0 + h;
                let newton = IntegrationError::Newton { time_s, failure, retries: depth };
                Err(collapse(newton, step.model.critical_storey(q1)))
            }
            Err(_) => {
                if depth == 0 {
                    stats.retried_steps += 1;
                }
                let half = 0.5 * h;
                let a_mid = self.excitation.at(t0 + half);
                self.advance(step, work, q1, t0, half, (a_g0, a_mid), depth + 1, stats)?;
                self.advance(step, work, q1, t0 + half, half, (a_mid, a_g1), depth + 1, stats)
            }
        }
    }
}
