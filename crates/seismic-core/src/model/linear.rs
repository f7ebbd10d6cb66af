//! The linearised model: constant mass, damping and stiffness matrices and the influence
//! vector, read off any [`Model`]'s tangent at rest (the frequency response, the design cost and
//! the exact solution all work on these).

use nalgebra::{DMatrix, DVector};

use super::system::{Model, StateRef, TangentWeights};

/// Constant matrices of a linear structural system (SI units).
#[derive(Debug, Clone)]
pub struct LinearSystem {
    /// Mass matrix.
    pub mass: DMatrix<f64>,
    /// Damping matrix.
    pub damping: DMatrix<f64>,
    /// Stiffness matrix.
    pub stiffness: DMatrix<f64>,
    /// Excitation influence vector (`-b a_g` is the load).
    pub influence: DVector<f64>,
}

impl LinearSystem {
    /// The matrices of `model` linearised at rest (exact for a linear model).
    pub fn at_rest(model: &impl Model) -> Self {
        let n = model.dof_count();
        let zero = vec![0.0; n];
        let s = StateRef { q: &zero, v: &zero, a: &zero };
        let matrix = |w| {
            let mut m = DMatrix::zeros(n, n);
            model.tangent(s, 0.0, w, &mut m);
            m
        };
        let mut b = vec![0.0; n];
        model.influence(&zero, &mut b);
        Self {
            mass: matrix(TangentWeights::MASS),
            damping: matrix(TangentWeights::DAMPING),
            stiffness: matrix(TangentWeights::STIFFNESS),
            influence: DVector::from_vec(b),
        }
    }
}
