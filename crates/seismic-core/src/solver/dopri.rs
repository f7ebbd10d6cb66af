//! Reference integrator: the same equations in first-order form, `y = [q, q̇, τ]`, stepped by
//! ode_solvers' Dop853 (explicit Runge-Kutta 8(5,3)) over each analysis step, where the
//! piecewise-linear ground acceleration is smooth.
//!
//! τ, the time since the step started, is a state (dτ/dt = 1) so that the system is
//! autonomous: ode_solvers 0.6.2 evaluates Dop853's 12th stage at c12 = 0 instead of 1, which
//! makes its error estimate wrong for right-hand sides that read the time argument.

use std::cell::RefCell;

use nalgebra::{DMatrix, DVector};
use ode_solvers::{Dop853, OutputType, System};

use super::analysis::{accelerations, IntegrationStats, Recorder};
use super::excitation::Excitation;
use crate::failure::{check_state, IntegrationError};
use crate::model::{Model, StateRef};

/// Error tolerances of the reference integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DopriSettings {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (m, m/s, rad, rad/s).
    pub atol: f64,
}

impl Default for DopriSettings {
    fn default() -> Self {
        Self { rtol: 1e-10, atol: 1e-13 }
    }
}

/// One analysis step's right-hand side: ground acceleration `a_g0 + slope · τ`.
struct Rhs<'m, M> {
    model: &'m M,
    a_g0: f64,
    slope: f64,
    mass: RefCell<DMatrix<f64>>,
}

impl<M: Model> System<f64, DVector<f64>> for Rhs<'_, M> {
    fn system(&self, _t: f64, y: &DVector<f64>, dy: &mut DVector<f64>) {
        let n = self.model.dof_count();
        let a_g = self.a_g0 + self.slope * y[2 * n];
        let (q, v) = y.as_slice()[..2 * n].split_at(n);
        let (dq, rest) = dy.as_mut_slice().split_at_mut(n);
        let (dv, dtau) = rest.split_at_mut(n);
        dq.copy_from_slice(v);
        dtau[0] = 1.0;
        // A singular mass matrix leaves dv non-finite; the committed state check reports it.
        if !accelerations(self.model, q, v, a_g, &mut self.mass.borrow_mut(), dv) {
            dv.fill(f64::NAN);
        }
    }
}

/// Integrates `model` from rest through `ground` with `substeps` output steps per record
/// interval, committing every output step to `recorder`.
pub fn integrate<M: Model>(
    model: &M,
    ground: &dyn Excitation,
    substeps: usize,
    settings: &DopriSettings,
    recorder: &mut impl Recorder,
) -> Result<IntegrationStats, IntegrationError> {
    if !model.storeys().is_empty() {
        return Err(IntegrationError::Reference {
            time_s: 0.0,
            message: "Dop853 steps models without history only (these storeys yield)".into(),
        });
    }
    let n = model.dof_count();
    let h = ground.interval_s() / substeps as f64;
    let mut y = DVector::zeros(2 * n + 1);
    let mut a = vec![0.0; n];
    let mut mass = DMatrix::zeros(n, n);
    let mut stats = IntegrationStats::default();
    let mut commit = |t: f64, a_g: f64, y: &DVector<f64>| {
        let (q, v) = y.as_slice()[..2 * n].split_at(n);
        check_state(t, q, v)?;
        if !accelerations(model, q, v, a_g, &mut mass, &mut a) {
            return Err(IntegrationError::SingularMass { time_s: t });
        }
        recorder.commit(t, a_g, StateRef { q, v, a: &a });
        Ok(())
    };
    let a_g: Vec<f64> = (0..=ground.intervals() * substeps).map(|k| ground.at_step(k, substeps)).collect();
    commit(0.0, a_g[0], &y)?;
    for (k, w) in (1..).zip(a_g.windows(2)) {
        let t0 = (k - 1) as f64 * h;
        let (a0, a1) = (w[0], w[1]);
        let rhs = Rhs { model, a_g0: a0, slope: (a1 - a0) / h, mass: RefCell::new(DMatrix::zeros(n, n)) };
        y[2 * n] = 0.0;
        let mut solver = Dop853::from_param(
            rhs,
            0.0,
            h,
            h,
            y,
            settings.rtol,
            settings.atol,
            0.9,
            0.0,
            0.333,
            6.0,
            h,
            0.0,
            100_000,
            u32::MAX,
            OutputType::Sparse,
        );
        let res = solver.integrate().map_err(|e| IntegrationError::Reference { time_s: t0, message: e.to_string() })?;
        stats.function_evaluations += res.num_eval as usize;
        y = solver
            .y_out()
            .last()
            .cloned()
            .ok_or(IntegrationError::Reference { time_s: t0, message: "no output".into() })?;
        super::analysis::check_interrupt(k, k as f64 * h)?;
        commit(k as f64 * h, a1, &y)?;
        stats.steps += 1;
    }
    Ok(stats)
}
