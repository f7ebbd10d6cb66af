//! The shear building: its floors' mass (lumped, or any symmetric positive-definite matrix),
//! storey springs, classical modal damping.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::mass::FloorMass;
use crate::error::{Error, Result};

/// Storey stiffness (N/m) of `count` identical columns fixed at both ends (paper Eqs. 1-2):
/// `count · 12 E I / l³`, with `modulus_pa` in Pa, `inertia_m4` in m⁴, `length_m` in m.
pub fn column_storey_stiffness(count: u32, modulus_pa: f64, inertia_m4: f64, length_m: f64) -> f64 {
    f64::from(count) * 12.0 * modulus_pa * inertia_m4 / length_m.powi(3)
}

/// A shear building of N storeys, numbered from the ground up (floor 1 is the lowest).
#[derive(Debug, Clone)]
pub struct Building {
    mass: FloorMass,
    storey_stiffness_n_per_m: Vec<f64>,
    damping_ratios: Vec<f64>,
}

/// Natural frequencies (rad/s, ascending) and mass-normalised mode shapes (columns).
#[derive(Debug, Clone)]
pub struct Modes {
    /// Circular natural frequencies in rad/s, ascending.
    pub omega_rad_s: Vec<f64>,
    /// Mode shapes as columns, normalised so that `φᵀ M φ = 1`.
    pub shapes: DMatrix<f64>,
}

/// Largest floor mass accepted, kg (a million tonnes: beyond any building floor).
pub const MAX_FLOOR_MASS_KG: f64 = 1e9;
/// Largest storey stiffness accepted, N/m.
pub const MAX_STOREY_STIFFNESS_N_PER_M: f64 = 1e14;

impl Building {
    /// A building from floor masses (kg), storey stiffnesses (N/m) and modal damping ratios (-),
    /// one of each per storey; every value is checked.
    pub fn new(masses_kg: Vec<f64>, storey_stiffness_n_per_m: Vec<f64>, damping_ratios: Vec<f64>) -> Result<Self> {
        let n = masses_kg.len();
        if n == 0 {
            return Err(Error::Model("the building needs at least one floor".into()));
        }
        check_lengths("storey stiffnesses", storey_stiffness_n_per_m.len(), n)?;
        check_lengths("damping ratios", damping_ratios.len(), n)?;
        check_all(&masses_kg, "floor mass", "kg", |m| m > 0.0 && m <= MAX_FLOOR_MASS_KG)?;
        check_all(&storey_stiffness_n_per_m, "storey stiffness", "N/m", |k| {
            k > 0.0 && k <= MAX_STOREY_STIFFNESS_N_PER_M
        })?;
        check_all(&damping_ratios, "damping ratio", "", |z| (0.0..1.0).contains(&z))?;
        Ok(Self { mass: FloorMass::Lumped(masses_kg), storey_stiffness_n_per_m, damping_ratios })
    }

    /// A building whose floors' mass is the symmetric positive-definite matrix `mass_kg`
    /// (floors × floors, kg), with storey stiffnesses (N/m) and modal damping ratios (-), one of
    /// each per storey; every value is checked. The matrix is kept as `(M + Mᵀ)/2` (it may be
    /// asymmetric by rounding, 1e-12 of its largest entry), and as lumped masses where it is
    /// diagonal (the fast case).
    pub fn with_mass_matrix(
        mass_kg: DMatrix<f64>,
        storey_stiffness_n_per_m: Vec<f64>,
        damping_ratios: Vec<f64>,
    ) -> Result<Self> {
        let n = mass_kg.nrows();
        if mass_kg.ncols() != n {
            return Err(Error::Model(format!("the mass matrix is {n} × {}: it must be square", mass_kg.ncols())));
        }
        let mut b = Self::new(mass_kg.diagonal().iter().copied().collect(), storey_stiffness_n_per_m, damping_ratios)?;
        let scale = mass_kg.amax();
        if let Some((i, j)) = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).find(|&(i, j)| {
            let (a, b) = (mass_kg[(i, j)], mass_kg[(j, i)]);
            !(a.is_finite() && (a - b).abs() <= 1e-12 * scale)
        }) {
            return Err(Error::Model(format!(
                "mass matrix entry ({}, {}) = {} kg is not finite or not equal to entry ({}, {}): it must be symmetric",
                i + 1,
                j + 1,
                crate::numbers::show(mass_kg[(i, j)]),
                j + 1,
                i + 1
            )));
        }
        let symmetric = 0.5 * (&mass_kg + mass_kg.transpose());
        if symmetric.clone().cholesky().is_none() {
            return Err(Error::Model("the mass matrix is not positive definite".into()));
        }
        let diagonal = (0..n).all(|i| (0..n).all(|j| i == j || symmetric[(i, j)] == 0.0));
        if !diagonal {
            b.mass = FloorMass::Matrix(symmetric);
        }
        Ok(b)
    }

    /// The same building with modal damping ratios `damping_ratios` (-), one per mode.
    pub fn with_damping_ratios(&self, damping_ratios: Vec<f64>) -> Result<Self> {
        check_lengths("damping ratios", damping_ratios.len(), self.storey_count())?;
        check_all(&damping_ratios, "damping ratio", "", |z| (0.0..1.0).contains(&z))?;
        Ok(Self { damping_ratios, ..self.clone() })
    }

    /// Number of storeys (floors above the ground).
    pub fn storey_count(&self) -> usize {
        self.mass.len()
    }

    /// The floors' mass, kg.
    pub fn mass(&self) -> &FloorMass {
        &self.mass
    }

    /// Storey stiffnesses in N/m, from the ground storey up.
    pub fn storey_stiffness_n_per_m(&self) -> &[f64] {
        &self.storey_stiffness_n_per_m
    }

    /// Modal damping ratios of the bare building, mode 1 first.
    pub fn damping_ratios(&self) -> &[f64] {
        &self.damping_ratios
    }

    /// The mass matrix (kg).
    pub fn mass_matrix(&self) -> DMatrix<f64> {
        self.mass.matrix()
    }

    /// Tridiagonal storey stiffness matrix `K_s` (N/m).
    pub fn stiffness_matrix(&self) -> DMatrix<f64> {
        let n = self.storey_count();
        let k = &self.storey_stiffness_n_per_m;
        let mut m = DMatrix::zeros(n, n);
        for i in 0..n {
            m[(i, i)] = k[i] + k.get(i + 1).copied().unwrap_or(0.0);
            if i + 1 < n {
                m[(i, i + 1)] = -k[i + 1];
                m[(i + 1, i)] = -k[i + 1];
            }
        }
        m
    }

    /// Modal analysis of the bare building: `K φ = ω² M φ`, solved as the symmetric problem
    /// `L⁻¹ K L⁻ᵀ y = ω² y` with `M = L Lᵀ` (`L = diag(√m)` for lumped masses), `φ = L⁻ᵀ y`.
    pub fn modes(&self) -> Modes {
        let k = self.stiffness_matrix();
        let n = self.storey_count();
        let (a, back) = match &self.mass {
            FloorMass::Lumped(m) => {
                let inv_sqrt_m: Vec<f64> = m.iter().map(|m| 1.0 / m.sqrt()).collect();
                let a = DMatrix::from_fn(n, n, |i, j| inv_sqrt_m[i] * k[(i, j)] * inv_sqrt_m[j]);
                (a, BackToFloors::Scale(inv_sqrt_m))
            }
            FloorMass::Matrix(m) => {
                let l = m.clone().cholesky().expect("positive definite: checked when the building was made").l();
                let l_inv = l.try_inverse().expect("a Cholesky factor of a positive-definite matrix is invertible");
                let a = &l_inv * &k * l_inv.transpose();
                (0.5 * (&a + a.transpose()), BackToFloors::Matrix(l_inv.transpose()))
            }
        };
        let eig = SymmetricEigen::new(a);
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let omega_rad_s = order.iter().map(|&i| eig.eigenvalues[i].max(0.0).sqrt()).collect();
        let mut shapes = DMatrix::zeros(n, n);
        for (col, &i) in order.iter().enumerate() {
            let phi = back.apply(&eig.eigenvectors.column(i).into_owned());
            // Sign convention: the top floor moves positively.
            let sign = if eig.eigenvectors[(n - 1, i)] < 0.0 { -1.0 } else { 1.0 };
            shapes.set_column(col, &(phi * sign));
        }
        Modes { omega_rad_s, shapes }
    }

    /// Classical modal damping matrix `C_s = M Φ diag(2 ζ_r ω_r) Φᵀ M` (N·s/m), with
    /// mass-normalised Φ; for two storeys it equals the Rayleigh matrix fitted to both ratios.
    pub fn damping_matrix(&self) -> DMatrix<f64> {
        let modes = self.modes();
        let m = self.mass_matrix();
        let diag = DVector::from_iterator(
            self.storey_count(),
            self.damping_ratios.iter().zip(&modes.omega_rad_s).map(|(z, w)| 2.0 * z * w),
        );
        let mphi = &m * &modes.shapes;
        &mphi * DMatrix::from_diagonal(&diag) * mphi.transpose()
    }
}

impl Modes {
    /// Natural frequencies in Hz, ascending.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.omega_rad_s.iter().map(|w| w / std::f64::consts::TAU).collect()
    }

    /// Equivalent mass (kg) of mode `mode` (1-based) at floor `floor` (1-based), paper Eq. 7:
    /// `φᵀ M φ` with the shape scaled to 1 at that floor. Fails where the floor is a node.
    pub fn equivalent_mass(&self, mass: &FloorMass, mode: usize, floor: usize) -> Result<f64> {
        let shape = self.shapes.column(mode - 1);
        let at_floor = shape[floor - 1];
        let peak = shape.amax();
        if at_floor.abs() <= 1e-9 * peak {
            return Err(Error::Model(format!(
                "mode {mode} has a node at floor {floor}: no absorber there can act on it"
            )));
        }
        Ok(match mass {
            FloorMass::Lumped(masses_kg) => shape.iter().zip(masses_kg).map(|(p, m)| m * (p / at_floor).powi(2)).sum(),
            FloorMass::Matrix(m) => {
                let scaled = shape / at_floor;
                scaled.dot(&(m * &scaled))
            }
        })
    }
}

/// `L⁻ᵀ` of the modal analysis: a shape of the symmetric problem back to floor displacements.
enum BackToFloors {
    /// `1/√m` per floor (lumped masses).
    Scale(Vec<f64>),
    /// `L⁻ᵀ` of the Cholesky factor `M = L Lᵀ`.
    Matrix(DMatrix<f64>),
}

impl BackToFloors {
    fn apply(&self, y: &DVector<f64>) -> DVector<f64> {
        match self {
            Self::Scale(s) => DVector::from_fn(y.len(), |row, _| y[row] * s[row]),
            Self::Matrix(m) => m * y,
        }
    }
}

fn check_lengths(what: &str, got: usize, floors: usize) -> Result<()> {
    if got == floors {
        Ok(())
    } else {
        Err(Error::Model(format!("{got} {what} given for {floors} floors")))
    }
}

fn check_all(values: &[f64], what: &str, unit: &str, ok: impl Fn(f64) -> bool) -> Result<()> {
    match values.iter().position(|&v| !(v.is_finite() && ok(v))) {
        None => Ok(()),
        Some(i) => {
            Err(Error::Model(format!("{what} {} = {} {unit} is out of range", i + 1, crate::numbers::show(values[i]))))
        }
    }
}
