//! A building's mass matrix over its floors (kg): lumped floor masses (a diagonal matrix, the
//! fast case every shear building has) or any symmetric positive-definite matrix (a consistent
//! mass, a model condensed from finite elements). Everything that reads the building's mass
//! reads it through [`FloorMass`].

use nalgebra::{DMatrix, DVector};

/// A building's mass matrix over its floors, kg.
#[derive(Debug, Clone, PartialEq)]
pub enum FloorMass {
    /// Lumped floor masses, kg, floor 1 first: a diagonal matrix.
    Lumped(Vec<f64>),
    /// A symmetric positive-definite matrix, kg.
    Matrix(DMatrix<f64>),
}

impl FloorMass {
    /// Number of floors.
    pub fn len(&self) -> usize {
        match self {
            Self::Lumped(m) => m.len(),
            Self::Matrix(m) => m.nrows(),
        }
    }

    /// True for a building without floors (never a valid one).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The lumped floor masses, kg; None for a full matrix.
    pub fn lumped(&self) -> Option<&[f64]> {
        match self {
            Self::Lumped(m) => Some(m),
            Self::Matrix(_) => None,
        }
    }

    /// The matrix, kg.
    pub fn matrix(&self) -> DMatrix<f64> {
        match self {
            Self::Lumped(m) => DMatrix::from_diagonal(&DVector::from_column_slice(m)),
            Self::Matrix(m) => m.clone(),
        }
    }

    /// `M 1`: the mass a ground acceleration loads each floor with (the effective load is
    /// `−M 1 a_g`), kg.
    pub fn influence(&self) -> Vec<f64> {
        match self {
            Self::Lumped(m) => m.clone(),
            Self::Matrix(m) => m.row_iter().map(|row| row.sum()).collect(),
        }
    }

    /// `1ᵀ M 1`: the building's total translating mass, kg.
    pub fn total_kg(&self) -> f64 {
        self.influence().iter().sum()
    }
}
