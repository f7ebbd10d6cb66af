//! Newmark-β with Newton iterations on the consistent tangent (docs/model.md §3).

use nalgebra::DMatrix;

use super::newton::{self, NewtonSettings, NewtonWork, NonlinearSystem};
use super::{accelerations, check_state, IntegrationError, IntegrationStats, Recorder};
use crate::model::{Model, StateRef, TangentWeights};
use crate::record::GroundMotion;

/// Newmark parameters and the Newton settings of each step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkSettings {
    /// γ (-), 1/2 for no numerical damping.
    pub gamma: f64,
    /// β (-), 1/4 for the constant average acceleration rule.
    pub beta: f64,
    /// Newton iteration settings.
    pub newton: NewtonSettings,
    /// How many times a failed step may be halved before the analysis fails.
    pub max_halvings: u32,
}

impl Default for NewmarkSettings {
    fn default() -> Self {
        Self { gamma: 0.5, beta: 0.25, newton: NewtonSettings::default(), max_halvings: 6 }
    }
}

/// The Newmark-β integrator; it owns its coefficients and asks the model only for the
/// residual and tangent.
#[derive(Debug, Clone)]
pub struct Newmark {
    settings: NewmarkSettings,
}

/// State at the start of a step and the scratch of the step being solved.
struct Step<'m, M> {
    model: &'m M,
    gamma: f64,
    beta: f64,
    h: f64,
    a_g: f64,
    q0: Vec<f64>,
    v0: Vec<f64>,
    a0: Vec<f64>,
    v1: Vec<f64>,
    a1: Vec<f64>,
}

impl<M: Model> Step<'_, M> {
    /// Weights of the consistent tangent: `∂r/∂q + γ/(β h) ∂r/∂q̇ + 1/(β h²) ∂r/∂q̈`.
    fn weights(&self) -> TangentWeights {
        TangentWeights {
            stiffness: 1.0,
            damping: self.gamma / (self.beta * self.h),
            mass: 1.0 / (self.beta * self.h * self.h),
        }
    }

    /// Newmark's `q̈_{n+1}` and `q̇_{n+1}` as functions of `q_{n+1}`.
    fn kinematics(&mut self, q1: &[f64]) {
        let (b, g, h) = (self.beta, self.gamma, self.h);
        let (c_q, c_a) = (1.0 / (b * h * h), 0.5 / b - 1.0);
        let n = q1.len();
        let (q0, v0, a0) = (&self.q0[..n], &self.v0[..n], &self.a0[..n]);
        let (a1, v1) = (&mut self.a1[..n], &mut self.v1[..n]);
        for i in 0..n {
            a1[i] = (q1[i] - q0[i] - h * v0[i]) * c_q - c_a * a0[i];
            v1[i] = v0[i] + h * ((1.0 - g) * a0[i] + g * a1[i]);
        }
    }
}

impl<M: Model> NonlinearSystem for Step<'_, M> {
    fn residual(&mut self, x: &[f64], r: &mut [f64]) {
        self.kinematics(x);
        self.model.residual(StateRef { q: x, v: &self.v1, a: &self.a1 }, self.a_g, r);
    }

    fn jacobian(&mut self, x: &[f64], j: &mut DMatrix<f64>) {
        // Newton evaluates the residual at the same x just before: v1 and a1 are current.
        self.model.tangent(StateRef { q: x, v: &self.v1, a: &self.a1 }, self.a_g, self.weights(), j);
    }

    fn residual_and_jacobian(&mut self, x: &[f64], r: &mut [f64], j: &mut DMatrix<f64>) {
        self.kinematics(x);
        self.model.residual_and_tangent(StateRef { q: x, v: &self.v1, a: &self.a1 }, self.a_g, self.weights(), r, j);
    }
}

impl Newmark {
    /// An integrator with the given settings.
    pub fn new(settings: NewmarkSettings) -> Self {
        Self { settings }
    }

    /// Steps `model` from rest through the whole record with `substeps` analysis steps per
    /// record interval, committing every analysis step to `recorder`.
    pub fn integrate<M: Model>(
        &self,
        model: &M,
        ground: &GroundMotion,
        substeps: usize,
        recorder: &mut impl Recorder,
    ) -> Result<IntegrationStats, IntegrationError> {
        let n = model.dof_count();
        let h = ground.dt_s() / substeps as f64;
        let mut step = Step {
            model,
            gamma: self.settings.gamma,
            beta: self.settings.beta,
            h,
            a_g: 0.0,
            q0: vec![0.0; n],
            v0: vec![0.0; n],
            a0: vec![0.0; n],
            v1: vec![0.0; n],
            a1: vec![0.0; n],
        };
        let mut work = NewtonWork::new(n);
        let mut mass = DMatrix::zeros(n, n);
        let mut excitation = ground.steps(substeps);
        let a_g0 = excitation.next().unwrap_or(0.0);
        if !accelerations(model, &step.q0, &step.v0, a_g0, &mut mass, &mut step.a0) {
            return Err(IntegrationError::SingularMass { time_s: 0.0 });
        }
        recorder.commit(0.0, a_g0, StateRef { q: &step.q0, v: &step.v0, a: &step.a0 });
        let mut stats = IntegrationStats::default();
        let mut q1 = vec![0.0; n];
        for (k, a_g1) in (1..).zip(excitation) {
            let t0 = (k - 1) as f64 * h;
            self.advance(&mut step, &mut work, &mut q1, ground, t0, h, a_g1, 0, &mut stats)?;
            let t1 = k as f64 * h;
            check_state(t1, &step.q0, &step.v0)?;
            recorder.commit(t1, a_g1, StateRef { q: &step.q0, v: &step.v0, a: &step.a0 });
            stats.steps += 1;
        }
        Ok(stats)
    }

    /// Advances `step` by `h` from `t0`, halving the step where Newton fails (OpenSees-style).
    #[allow(clippy::too_many_arguments)]
    fn advance<M: Model>(
        &self,
        step: &mut Step<'_, M>,
        work: &mut NewtonWork,
        q1: &mut [f64],
        ground: &GroundMotion,
        t0: f64,
        h: f64,
        a_g1: f64,
        depth: u32,
        stats: &mut IntegrationStats,
    ) -> Result<(), IntegrationError> {
        step.h = h;
        step.a_g = a_g1;
        // Predictor: constant acceleration over the step.
        for i in 0..q1.len() {
            q1[i] = step.q0[i] + h * step.v0[i] + 0.5 * h * h * step.a0[i];
        }
        match newton::solve(step, q1, &self.settings.newton, work) {
            Ok(iterations) => {
                stats.newton_iterations += iterations;
                step.commit(q1);
                Ok(())
            }
            Err(failure) if depth >= self.settings.max_halvings => {
                Err(IntegrationError::Newton { time_s: t0 + h, failure, retries: depth })
            }
            Err(_) => {
                if depth == 0 {
                    stats.retried_steps += 1;
                }
                let half = 0.5 * h;
                let a_mid = ground.at(t0 + half);
                self.advance(step, work, q1, ground, t0, half, a_mid, depth + 1, stats)?;
                self.advance(step, work, q1, ground, t0 + half, half, a_g1, depth + 1, stats)
            }
        }
    }
}

impl<M: Model> Step<'_, M> {
    /// Makes the converged `q1` the start of the next step. Newton's last evaluation was the
    /// residual at `q1`, so `v1` and `a1` already belong to it.
    fn commit(&mut self, q1: &[f64]) {
        self.q0.copy_from_slice(q1);
        std::mem::swap(&mut self.v0, &mut self.v1);
        std::mem::swap(&mut self.a0, &mut self.a1);
    }
}
