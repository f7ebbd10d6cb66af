//! The shear building: its floors' mass (lumped, or any symmetric positive-definite matrix),
//! storey springs (linear, or yielding by a [`StoreyLaw`]), P-Delta, and classical modal or
//! Rayleigh damping.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::mass::FloorMass;
use super::storeys::{Bilinear, BoucWen, StoreyLaw};
use crate::error::{Error, Invalid, Result};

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
    damping: Damping,
    /// Storey heights, m (drift ratios, P-Delta), where given.
    storey_heights_m: Option<Vec<f64>>,
    /// Yielding storeys, one law per storey; None: linear storeys.
    hysteresis: Option<Vec<StoreyLaw>>,
    /// Where P-Delta acts, the storeys' gravity loads.
    p_delta: Option<GravityLoad>,
    /// The drift over its height past which a yielded storey has collapsed, -.
    collapse_drift_ratio: f64,
}

/// The default [`Building::collapse_drift_ratio`]: 10 %, the drift often taken as collapse in
/// incremental dynamic analysis (Vamvatsikos & Cornell 2002).
pub const DEFAULT_COLLAPSE_DRIFT_RATIO: f64 = 0.10;

/// The bare building's damping.
#[derive(Debug, Clone, PartialEq)]
pub enum Damping {
    /// Classical modal damping, one ratio (-) per mode.
    Modal(Vec<f64>),
    /// Rayleigh damping `C = a0 M + a1 K0` fitted to ratio `ratios[i]` (-) in mode `modes[i]`
    /// (1-based) of the initial stiffness `K0` (no P-Delta, no absorbers).
    Rayleigh {
        /// The two modes fitted, 1-based, different.
        modes: [usize; 2],
        /// Their damping ratios, -.
        ratios: [f64; 2],
    },
}

/// The storeys' gravity loads `P_i` for P-Delta (each storey gains the geometric stiffness
/// `-P_i / h_i`).
#[derive(Debug, Clone, PartialEq)]
pub enum GravityLoad {
    /// `P_i = g ×` the mass of floor `i` and every floor above it, absorbers included.
    FromMasses,
    /// Given per storey, N (e.g. FEMA P695's 1.05 D + 0.25 L).
    Given(Vec<f64>),
}

/// The hysteresis law every storey follows, without its per-storey strengths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HysteresisModel {
    /// Bilinear with kinematic hardening (OpenSees `Steel01`).
    Bilinear,
    /// Bouc-Wen (OpenSees `BoucWen`, `A = 1`, no degradation) with exponent `n`, `β`, `γ`.
    BoucWen {
        /// Exponent `n`.
        exponent: f64,
        /// `β`.
        beta: f64,
        /// `γ`.
        gamma: f64,
    },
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
        Ok(Self {
            mass: FloorMass::Lumped(masses_kg),
            storey_stiffness_n_per_m,
            damping: Damping::Modal(damping_ratios),
            storey_heights_m: None,
            hysteresis: None,
            p_delta: None,
            collapse_drift_ratio: DEFAULT_COLLAPSE_DRIFT_RATIO,
        })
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
        Ok(Self { damping: Damping::Modal(damping_ratios), ..self.clone() })
    }

    /// The same building with Rayleigh damping fitted to `ratios` (-) in `modes` (1-based,
    /// different, at most the storey count).
    pub fn with_rayleigh(&self, modes: [usize; 2], ratios: [f64; 2]) -> std::result::Result<Self, Invalid> {
        let n = self.storey_count();
        if let Some(m) = modes.iter().find(|&&m| m == 0 || m > n) {
            return Err(Invalid::key(
                "rayleigh",
                format!("rayleigh mode {m} is out of range: the building has {n} modes"),
            ));
        }
        if modes[0] == modes[1] {
            return Err(Invalid::key("rayleigh", format!("rayleigh modes must differ (both are {})", modes[0])));
        }
        if let Some(z) = ratios.iter().find(|z| !(z.is_finite() && (0.0..1.0).contains(*z))) {
            return Err(Invalid::key(
                "rayleigh",
                format!("rayleigh ratio {} must be in [0, 1)", crate::numbers::show(*z)),
            ));
        }
        let b = Self { damping: Damping::Rayleigh { modes, ratios }, ..self.clone() };
        if let Some((mode, z)) = b.damping_ratios().iter().enumerate().find(|(_, z)| !(**z < 1.0)) {
            return Err(Invalid::key(
                "rayleigh",
                format!("rayleigh damping makes mode {} overdamped (ratio {})", mode + 1, crate::numbers::show(*z)),
            ));
        }
        // A negative coefficient (ratios that fall too fast with frequency) damps some mode
        // negatively: energy would be created. (Below -1e-12: rounding of a zero coefficient.)
        if let Some((mode, z)) = b.damping_ratios().iter().enumerate().find(|(_, z)| **z < -1e-12) {
            return Err(Invalid::key(
                "rayleigh",
                format!(
                    "rayleigh damping gives mode {} a negative damping ratio ({:.3e}): choose ratios whose fit has no negative coefficient",
                    mode + 1,
                    z
                ),
            ));
        }
        Ok(b)
    }

    /// The same building with storey heights `heights_m` (m, one per storey, from the ground up).
    pub fn with_storey_heights(&self, heights_m: Vec<f64>) -> std::result::Result<Self, Invalid> {
        if heights_m.len() != self.storey_count() {
            return Err(Invalid::key(
                "storey_height_m",
                format!("storey_height_m has {} values for {} storeys", heights_m.len(), self.storey_count()),
            ));
        }
        for h in &heights_m {
            crate::model::spec::key_positive("storey_height_m", *h)?;
        }
        Ok(Self { storey_heights_m: Some(heights_m), ..self.clone() })
    }

    /// The same building with P-Delta under gravity loads `load`; needs the storey heights.
    pub fn with_p_delta(&self, load: GravityLoad) -> std::result::Result<Self, Invalid> {
        if self.storey_heights_m.is_none() {
            return Err(Invalid::key("p_delta", "p_delta needs storey_height_m (P-Delta acts through P / h)"));
        }
        if let GravityLoad::Given(p) = &load {
            if p.len() != self.storey_count() {
                return Err(Invalid::key(
                    "gravity_load_n",
                    format!("gravity_load_n has {} values for {} storeys", p.len(), self.storey_count()),
                ));
            }
            for v in p {
                crate::model::spec::key_non_negative("gravity_load_n", *v)?;
            }
        }
        Ok(Self { p_delta: Some(load), ..self.clone() })
    }

    /// The same building with yielding storeys: `model` in every storey, with strength
    /// `yield_force_n[i]` (N) and post-yield ratio `post_yield_ratio[i]` (-) in storey `i + 1`
    /// and its elastic stiffness.
    pub fn with_hysteresis(
        &self,
        model: HysteresisModel,
        yield_force_n: &[f64],
        post_yield_ratio: &[f64],
    ) -> std::result::Result<Self, Invalid> {
        let n = self.storey_count();
        for (key, values) in [("yield_force_n", yield_force_n), ("post_yield_ratio", post_yield_ratio)] {
            if values.len() != n {
                return Err(Invalid::key(key, format!("{key} has {} values for {n} storeys", values.len())));
            }
        }
        let laws = (0..n)
            .map(|i| {
                let (k, f_y, r) = (self.storey_stiffness_n_per_m[i], yield_force_n[i], post_yield_ratio[i]);
                let law = match model {
                    HysteresisModel::Bilinear => {
                        StoreyLaw::Bilinear(Bilinear { stiffness_n_per_m: k, yield_force_n: f_y, post_yield_ratio: r })
                    }
                    HysteresisModel::BoucWen { exponent, beta, gamma } => StoreyLaw::BoucWen(BoucWen {
                        stiffness_n_per_m: k,
                        yield_force_n: f_y,
                        alpha: r,
                        exponent,
                        beta,
                        gamma,
                    }),
                };
                law.validate().map_err(|e| Invalid { message: format!("storey {}: {}", i + 1, e.message), ..e })?;
                Ok(law)
            })
            .collect::<std::result::Result<_, Invalid>>()?;
        Ok(Self { hysteresis: Some(laws), ..self.clone() })
    }

    /// The yielding storeys' laws, ground storey first; None for linear storeys.
    pub fn hysteresis(&self) -> Option<&[StoreyLaw]> {
        self.hysteresis.as_deref()
    }

    /// The same building whose yielding storeys collapse past the drift ratio `ratio` (0 < ratio ≤ 1).
    pub fn with_collapse_drift_ratio(&self, ratio: f64) -> std::result::Result<Self, Invalid> {
        if !(ratio > 0.0 && ratio <= 1.0) {
            return Err(Invalid::key(
                "collapse_drift_ratio",
                format!("collapse_drift_ratio = {} must lie in (0, 1]", crate::numbers::show(ratio)),
            ));
        }
        Ok(Self { collapse_drift_ratio: ratio, ..self.clone() })
    }

    /// The drift ratio past which a yielding storey has collapsed, -.
    pub fn collapse_drift_ratio(&self) -> f64 {
        self.collapse_drift_ratio
    }

    /// Each storey's collapse drift, m: [`Building::collapse_drift_ratio`] of its height, infinite
    /// where the heights are not given (no P-Delta then, so no storey loses its stiffness).
    pub fn collapse_drift_m(&self) -> Vec<f64> {
        match &self.storey_heights_m {
            Some(h) => h.iter().map(|h| self.collapse_drift_ratio * h).collect(),
            None => vec![f64::INFINITY; self.storey_count()],
        }
    }

    /// Storey heights, m, ground storey first, where given.
    pub fn storey_heights_m(&self) -> Option<&[f64]> {
        self.storey_heights_m.as_deref()
    }

    /// Total height, m, where the storey heights are given.
    pub fn height_m(&self) -> Option<f64> {
        self.storey_heights_m.as_ref().map(|h| h.iter().sum())
    }

    /// The P-Delta gravity loads, where P-Delta acts.
    pub fn p_delta(&self) -> Option<&GravityLoad> {
        self.p_delta.as_ref()
    }

    /// The damping as given.
    pub fn damping(&self) -> &Damping {
        &self.damping
    }

    /// Each storey's gravity load `P_i` (N, ground storey first) with `extra_kg[j]` more mass
    /// on floor `j + 1` (the absorbers'), under gravity `gravity_m_s2`; None without P-Delta.
    pub fn gravity_loads_n(&self, extra_kg: &[f64], gravity_m_s2: f64) -> Option<Vec<f64>> {
        Some(match self.p_delta.as_ref()? {
            GravityLoad::Given(p) => p.clone(),
            GravityLoad::FromMasses => {
                let floor: Vec<f64> = self.mass.influence().iter().zip(extra_kg).map(|(m, e)| m + e).collect();
                (0..floor.len()).map(|i| gravity_m_s2 * floor[i..].iter().sum::<f64>()).collect()
            }
        })
    }

    /// The geometric stiffness of P-Delta, `-P_i / h_i` per storey (N/m, ground storey
    /// first), with `extra_kg` absorber mass per floor; zero without P-Delta. Fails, naming the
    /// storey, where a storey's initial stiffness `k_i - P_i / h_i` is not positive.
    pub fn geometric_stiffness_n_per_m(&self, extra_kg: &[f64], gravity_m_s2: f64) -> Result<Vec<f64>> {
        let n = self.storey_count();
        let (Some(p), Some(h)) = (self.gravity_loads_n(extra_kg, gravity_m_s2), &self.storey_heights_m) else {
            return Ok(vec![0.0; n]);
        };
        let kg: Vec<f64> = p.iter().zip(h).map(|(p, h)| -p / h).collect();
        if let Some(i) = (0..n).find(|&i| !(self.storey_stiffness_n_per_m[i] + kg[i] > 0.0)) {
            return Err(Error::Model(format!(
                "p_delta: storey {} has P / h = {} N/m, at least its stiffness {} N/m: its initial stiffness is not positive",
                i + 1,
                crate::numbers::show(-kg[i]),
                crate::numbers::show(self.storey_stiffness_n_per_m[i])
            )));
        }
        Ok(kg)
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

    /// Modal damping ratios of the bare building, mode 1 first (for Rayleigh damping,
    /// `a0 / (2 ω_r) + a1 ω_r / 2` in each mode `r`).
    pub fn damping_ratios(&self) -> Vec<f64> {
        match &self.damping {
            Damping::Modal(z) => z.clone(),
            Damping::Rayleigh { .. } => {
                let (a0, a1) = self.rayleigh_coefficients().expect("Rayleigh damping");
                self.modes().omega_rad_s.iter().map(|w| a0 / (2.0 * w) + a1 * w / 2.0).collect()
            }
        }
    }

    /// Rayleigh's `a0` (1/s) and `a1` (s): `a0 = 2 ω_i ω_j (ζ_i ω_j - ζ_j ω_i) / (ω_j² - ω_i²)`,
    /// `a1 = 2 (ζ_j ω_j - ζ_i ω_i) / (ω_j² - ω_i²)`; None for modal damping.
    pub fn rayleigh_coefficients(&self) -> Option<(f64, f64)> {
        let Damping::Rayleigh { modes: [i, j], ratios: [zi, zj] } = self.damping else { return None };
        let omega = self.modes().omega_rad_s;
        let (wi, wj) = (omega[i - 1], omega[j - 1]);
        let d = wj * wj - wi * wi;
        Some((2.0 * wi * wj * (zi * wj - zj * wi) / d, 2.0 * (zj * wj - zi * wi) / d))
    }

    /// The mass matrix (kg).
    pub fn mass_matrix(&self) -> DMatrix<f64> {
        self.mass.matrix()
    }

    /// Tridiagonal storey stiffness matrix `K_s` (N/m): the elastic (initial) stiffness.
    pub fn stiffness_matrix(&self) -> DMatrix<f64> {
        chain_matrix(&self.storey_stiffness_n_per_m)
    }

    /// Modal analysis of the bare building: `K φ = ω² M φ`, solved as the symmetric problem
    /// `L⁻¹ K L⁻ᵀ y = ω² y` with `M = L Lᵀ` (`L = diag(√m)` for lumped masses), `φ = L⁻ᵀ y`.
    pub fn modes(&self) -> Modes {
        self.modes_of(&self.stiffness_matrix())
    }

    /// Modal analysis of the floors' mass with the stiffness matrix `k` (N/m), as
    /// [`Building::modes`] (the pushover's first mode with P-Delta).
    pub fn modes_of(&self, k: &DMatrix<f64>) -> Modes {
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
                let a = &l_inv * k * l_inv.transpose();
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

    /// The damping matrix (N·s/m): classical modal damping `C_s = M Φ diag(2 ζ_r ω_r) Φᵀ M`
    /// with mass-normalised Φ (for two storeys it equals the Rayleigh matrix fitted to both
    /// ratios), or Rayleigh's `a0 M + a1 K0`.
    pub fn damping_matrix(&self) -> DMatrix<f64> {
        let m = self.mass_matrix();
        if let Some((a0, a1)) = self.rayleigh_coefficients() {
            return a0 * m + a1 * self.stiffness_matrix();
        }
        let modes = self.modes();
        let ratios = self.damping_ratios();
        let diag = DVector::from_iterator(
            self.storey_count(),
            ratios.iter().zip(&modes.omega_rad_s).map(|(z, w)| 2.0 * z * w),
        );
        let mphi = &m * &modes.shapes;
        &mphi * DMatrix::from_diagonal(&diag) * mphi.transpose()
    }
}

/// The floors' matrix (N/m, tridiagonal) of springs `storey[i]` (N/m) between floor `i` and the
/// floor below it (the ground under the first): the storeys' stiffness, or P-Delta's.
pub fn chain_matrix(storey: &[f64]) -> DMatrix<f64> {
    let n = storey.len();
    let mut m = DMatrix::zeros(n, n);
    for i in 0..n {
        m[(i, i)] = storey[i] + storey.get(i + 1).copied().unwrap_or(0.0);
        if i + 1 < n {
            m[(i, i + 1)] = -storey[i + 1];
            m[(i + 1, i)] = -storey[i + 1];
        }
    }
    m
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
