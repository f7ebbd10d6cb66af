//! Newton-Raphson for `r(x) = 0`; it knows nothing of the time integrator that poses the problem.

use crate::failure::NewtonFailure;
use nalgebra::DMatrix;

use super::dense::solve_real_in_place;
use crate::lanes::Real;

/// A square nonlinear system with its Jacobian.
pub trait NonlinearSystem {
    /// Writes `r(x)`.
    fn residual(&mut self, x: &[f64], r: &mut [f64]);
    /// Writes `∂r/∂x` at `x`.
    fn jacobian(&mut self, x: &[f64], j: &mut DMatrix<f64>);
    /// Writes both at `x`.
    fn residual_and_jacobian(&mut self, x: &[f64], r: &mut [f64], j: &mut DMatrix<f64>) {
        self.residual(x, r);
        self.jacobian(x, j);
    }
}

/// Newton settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSettings {
    /// Largest number of iterations before the solve counts as failed.
    pub max_iterations: usize,
    /// Converged when `‖Δx‖∞ ≤ tolerance · max(‖x‖∞, floor)`.
    pub tolerance: f64,
    /// Absolute floor of the displacement scale in the test above (m or rad).
    pub displacement_floor: f64,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        Self { max_iterations: 20, tolerance: 1e-10, displacement_floor: 1e-12 }
    }
}

/// When Newton has converged (OpenSees' `ConvergenceTest`), from the step's norms (‖·‖∞).
pub trait ConvergenceTest {
    /// True when the increment `increment` (the last one) at iterate norm `size`, with the
    /// residual falling from `previous` to `residual`, meets the test.
    fn converged(&self, increment: f64, size: f64, residual: f64, previous: f64) -> bool;
}

/// The default test: the increment, or the next increment estimated from the residual's fall
/// (`‖Δx_k‖ · ‖r_{k+1}‖ / ‖r_k‖`), is below `tolerance · max(‖x‖∞, floor)`: a linear problem
/// then needs a single solve.
impl ConvergenceTest for NewtonSettings {
    fn converged(&self, increment: f64, size: f64, residual: f64, previous: f64) -> bool {
        self.converged_lanes(increment, size, residual, previous)
    }
}

impl NewtonSettings {
    /// The default test lanewise, for designs stepped in lockstep (`T = f64`: one design).
    #[inline(always)]
    pub fn converged_lanes<T: Real>(&self, increment: T, size: T, residual: T, previous: T) -> T::Mask {
        let floor = T::splat(self.displacement_floor);
        // max(size, floor), the floor where size is NaN.
        let allowed = T::splat(self.tolerance) * T::select(size.greater(floor), size, floor);
        increment.at_most(allowed) | (increment * (residual / previous)).at_most(allowed)
    }
}

/// Reusable buffers for [`solve`].
#[derive(Debug, Clone)]
pub struct NewtonWork {
    r: Vec<f64>,
    j: DMatrix<f64>,
}

impl NewtonWork {
    /// Buffers for systems of dimension `n`.
    pub fn new(n: usize) -> Self {
        Self { r: vec![0.0; n], j: DMatrix::zeros(n, n) }
    }
}

/// Solves `r(x) = 0` from the guess in `x` in at most `max_iterations` tangent solves, until
/// `test` says it has converged; returns the number of tangent solves used.
#[inline]
pub fn solve(
    sys: &mut impl NonlinearSystem,
    x: &mut [f64],
    test: &impl ConvergenceTest,
    max_iterations: usize,
    work: &mut NewtonWork,
) -> Result<usize, NewtonFailure> {
    sys.residual_and_jacobian(x, &mut work.r, &mut work.j);
    let r0 = norm(&work.r);
    if !r0.is_finite() {
        return Err(NewtonFailure::NonFinite { iteration: 0 });
    }
    if r0 == 0.0 {
        return Ok(0);
    }
    let mut increment = f64::INFINITY;
    let mut previous = r0;
    for iteration in 1..=max_iterations {
        if iteration > 1 {
            sys.jacobian(x, &mut work.j);
        }
        if !solve_real_in_place(&mut work.j, &mut work.r) {
            return Err(NewtonFailure::Singular { iteration });
        }
        for (xi, dx) in x.iter_mut().zip(&work.r) {
            *xi -= dx;
        }
        increment = norm(&work.r);
        let size = norm(x);
        if !increment.is_finite() {
            return Err(NewtonFailure::NonFinite { iteration });
        }
        sys.residual(x, &mut work.r);
        let residual = norm(&work.r);
        if !residual.is_finite() {
            return Err(NewtonFailure::NonFinite { iteration });
        }
        if test.converged(increment, size, residual, previous) {
            return Ok(iteration);
        }
        previous = residual;
    }
    Err(NewtonFailure::NotConverged { iterations: max_iterations, increment })
}

/// ‖v‖∞; NaN if any entry is NaN.
fn norm(v: &[f64]) -> f64 {
    let mut m: f64 = 0.0;
    for x in v {
        let a = x.abs();
        if a > m || a.is_nan() {
            m = a;
        }
    }
    m
}
