//! Exact solution of the linear system `M q̈ + C q̇ + K q = -b a_g(t)` under piecewise-linear
//! `a_g`, by the state-transition matrix of the augmented system (a matrix exponential).
//! Independent of Newmark; used to check the linear path.

use nalgebra::{DMatrix, DVector};

use crate::model::LinearSystem;

use super::analysis::{IntegrationStats, Recorder};
use super::excitation::Excitation;
use crate::failure::IntegrationError;
use crate::model::StateRef;

/// Steps the exact solution through `ground` at `substeps` steps per record interval.
pub fn integrate(
    sys: &LinearSystem,
    ground: &dyn Excitation,
    substeps: usize,
    recorder: &mut impl Recorder,
) -> Result<IntegrationStats, IntegrationError> {
    let n = sys.mass.nrows();
    let h = ground.interval_s() / substeps as f64;
    let m_inv = sys.mass.clone().try_inverse().ok_or(IntegrationError::SingularMass { time_s: 0.0 })?;
    // z = [q, v, a_g, da_g/dt]; ż = Z z, with a_g linear in each step.
    let mut z = DMatrix::zeros(2 * n + 2, 2 * n + 2);
    let mk = -&m_inv * &sys.stiffness;
    let mc = -&m_inv * &sys.damping;
    let mb = -&m_inv * &sys.influence;
    for i in 0..n {
        z[(i, n + i)] = 1.0;
        for j in 0..n {
            z[(n + i, j)] = mk[(i, j)];
            z[(n + i, n + j)] = mc[(i, j)];
        }
        z[(n + i, 2 * n)] = mb[i];
    }
    z[(2 * n, 2 * n + 1)] = 1.0;
    let phi = (z * h).exp();
    let mut state = DVector::zeros(2 * n + 2);
    let mut a = DVector::zeros(n);
    let mut commit = |t: f64, a_g: f64, y: &DVector<f64>, a: &mut DVector<f64>| {
        let q = y.rows(0, n).into_owned();
        let v = y.rows(n, n).into_owned();
        *a = &mk * &q + &mc * &v + &mb * a_g;
        recorder.commit(t, a_g, StateRef { q: q.as_slice(), v: v.as_slice(), a: a.as_slice() });
    };
    let a_g: Vec<f64> = (0..=ground.intervals() * substeps).map(|k| ground.at_step(k, substeps)).collect();
    commit(0.0, a_g[0], &state, &mut a);
    let mut stats = IntegrationStats::default();
    for (k, w) in (1..).zip(a_g.windows(2)) {
        let (a0, a1) = (w[0], w[1]);
        state[2 * n] = a0;
        state[2 * n + 1] = (a1 - a0) / h;
        state = &phi * &state;
        super::analysis::check_interrupt(k, k as f64 * h)?;
        commit(k as f64 * h, a1, &state, &mut a);
        stats.steps += 1;
    }
    Ok(stats)
}
