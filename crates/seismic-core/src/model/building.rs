//! The shear building: lumped floor masses, storey springs, classical modal damping.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use crate::error::{Error, Result};

/// Storey stiffness (N/m) of `count` identical columns fixed at both ends (paper Eqs. 1-2):
/// `count · 12 E I / l³`, with `modulus_pa` in Pa, `inertia_m4` in m⁴, `length_m` in m.
pub fn column_storey_stiffness(count: u32, modulus_pa: f64, inertia_m4: f64, length_m: f64) -> f64 {
    f64::from(count) * 12.0 * modulus_pa * inertia_m4 / length_m.powi(3)
}

/// A shear building of N storeys, numbered from the ground up (floor 1 is the lowest).
#[derive(Debug, Clone)]
pub struct Building {
    masses_kg: Vec<f64>,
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
        Ok(Self { masses_kg, storey_stiffness_n_per_m, damping_ratios })
    }

    /// Number of storeys (floors above the ground).
    pub fn storey_count(&self) -> usize {
        self.masses_kg.len()
    }

    /// Floor masses in kg, from floor 1 up.
    pub fn masses_kg(&self) -> &[f64] {
        &self.masses_kg
    }

    /// Storey stiffnesses in N/m, from the ground storey up.
    pub fn storey_stiffness_n_per_m(&self) -> &[f64] {
        &self.storey_stiffness_n_per_m
    }

    /// Modal damping ratios of the bare building, mode 1 first.
    pub fn damping_ratios(&self) -> &[f64] {
        &self.damping_ratios
    }

    /// Diagonal mass matrix (kg).
    pub fn mass_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_diagonal(&DVector::from_column_slice(&self.masses_kg))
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

    /// Modal analysis of the bare building: `K φ = ω² M φ`.
    pub fn modes(&self) -> Modes {
        let inv_sqrt_m: Vec<f64> = self.masses_kg.iter().map(|m| 1.0 / m.sqrt()).collect();
        let k = self.stiffness_matrix();
        let n = self.storey_count();
        let a = DMatrix::from_fn(n, n, |i, j| inv_sqrt_m[i] * k[(i, j)] * inv_sqrt_m[j]);
        let eig = SymmetricEigen::new(a);
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let omega_rad_s = order.iter().map(|&i| eig.eigenvalues[i].max(0.0).sqrt()).collect();
        let shapes = DMatrix::from_fn(n, n, |row, col| {
            let v = eig.eigenvectors[(row, order[col])] * inv_sqrt_m[row];
            // Sign convention: the top floor moves positively.
            let top = eig.eigenvectors[(n - 1, order[col])];
            if top < 0.0 {
                -v
            } else {
                v
            }
        });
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
    pub fn equivalent_mass(&self, masses_kg: &[f64], mode: usize, floor: usize) -> Result<f64> {
        let shape = self.shapes.column(mode - 1);
        let at_floor = shape[floor - 1];
        let peak = shape.amax();
        if at_floor.abs() <= 1e-9 * peak {
            return Err(Error::Model(format!(
                "mode {mode} has a node at floor {floor}: no absorber there can act on it"
            )));
        }
        Ok(shape.iter().zip(masses_kg).map(|(p, m)| m * (p / at_floor).powi(2)).sum())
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
