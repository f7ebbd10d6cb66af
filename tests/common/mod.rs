//! Independent references for the tests, written from the paper (docs/paper.txt) and docs/model.md alone: the
//! 2-storey building and its absorbers assembled by hand, and the nonlinear equations of
//! docs/model.md §2 coded afresh for ode_solvers' Dop853. Nothing here calls the model under test.
#![allow(dead_code)]

/// The paper's two absorbers as scenario text: a pendulum on floor 2 tuned to mode 1 (μ1 = 0.12)
/// and a spring-mass on floor 2 tuned to mode 2 (μ2 = 0.052), by fixed points.
#[macro_export]
macro_rules! paper_absorbers {
    () => {
        "[[absorbers]]\nkind = \"pendulum\"\nfloor = 2\nmode = 1\nmass_ratio = 0.12\n[[absorbers]]\nkind = \"spring-mass\"\nfloor = 2\nmode = 2\nmass_ratio = 0.052\n"
    };
}

pub mod cli;

use nalgebra::{DMatrix, DVector, Matrix4, SVector, Vector4};
use ode_solvers::{Dop853, OutputType, System};

pub const G: f64 = 9.81;
pub const M1: f64 = 3.035;
pub const M2: f64 = 3.010;
pub const MU1: f64 = 0.12;
pub const MU2: f64 = 0.052;
pub const ZETA_S: [f64; 2] = [0.025, 0.01];

/// Storey stiffness from paper Eqs. 1-2 with E = 190 GPa (N/m).
pub fn storey_stiffness() -> f64 {
    4.0 * 12.0 * 190e9 * 1.667e-12 / 0.210f64.powi(3)
}

/// Closed-form eigen-solution of the 2-storey shear building: (ω1, ω2) in rad/s and the mode
/// shapes scaled to 1 at floor 2.
pub fn two_storey_modes() -> ([f64; 2], [[f64; 2]; 2]) {
    let k = storey_stiffness();
    // det([[2k - w² m1, -k], [-k, k - w² m2]]) = 0: m1 m2 λ² - (2k m2 + k m1) λ + k² = 0.
    let (a, b, c) = (M1 * M2, -(2.0 * k * M2 + k * M1), k * k);
    let disc = (b * b - 4.0 * a * c).sqrt();
    let lam = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)];
    // Row 2: -k x1 + (k - λ m2) x2 = 0 → x1/x2 = (k - λ m2)/k.
    let shapes = lam.map(|l| [(k - l * M2) / k, 1.0]);
    (lam.map(f64::sqrt), shapes)
}

/// Equivalent masses at floor 2 (paper Eq. 8-9).
pub fn equivalent_masses() -> [f64; 2] {
    let (_, s) = two_storey_modes();
    s.map(|p| M1 * p[0] * p[0] + M2 * p[1] * p[1])
}

/// Rayleigh damping C = a M + b K fitted to ζ1, ζ2 at ω1, ω2 (2 × 2, exact for two modes).
pub fn rayleigh() -> (f64, f64) {
    let (w, _) = two_storey_modes();
    // ζ_i = a/(2 ω_i) + b ω_i / 2
    let det = w[1] / w[0] - w[0] / w[1];
    let b = 2.0 * (ZETA_S[1] / w[0] - ZETA_S[0] / w[1]) / det;
    let a = 2.0 * ZETA_S[0] * w[0] - b * w[0] * w[0];
    (a, b)
}

/// Den Hartog's fixed points: (f, ζ) for mass ratio μ.
pub fn den_hartog(mu: f64) -> (f64, f64) {
    (1.0 / (1.0 + mu), (3.0 * mu / (8.0 * (1.0 + mu))).sqrt())
}

/// The paper's absorbers designed by fixed points: (m_d1, R, c_d1, m_d2, k_d2, c_d2).
#[derive(Clone, Copy, Debug)]
pub struct Absorbers {
    pub m1: f64,
    pub length: f64,
    pub c_theta: f64,
    pub m2: f64,
    pub k2: f64,
    pub c2: f64,
}

pub fn paper_absorbers(mu1: f64, mu2: f64) -> Absorbers {
    let (w, _) = two_storey_modes();
    let meq = equivalent_masses();
    let (f1, z1) = den_hartog(mu1);
    let (f2, z2) = den_hartog(mu2);
    let (m1, m2) = (mu1 * meq[0], mu2 * meq[1]);
    let (wd1, wd2) = (f1 * w[0], f2 * w[1]);
    let length = G / (wd1 * wd1);
    Absorbers {
        m1,
        length,
        c_theta: 2.0 * z1 * m1 * wd1 * length * length,
        m2,
        k2: m2 * wd2 * wd2,
        c2: 2.0 * z2 * m2 * wd2,
    }
}

/// Linear matrices (M, C, K, b) of the building with the pendulum as a classical tuned mass on
/// the bob coordinate u = x2 + R θ (paper Eq. 10) and the spring-mass; DOFs [x1, x2, u, x3].
pub fn linear_tmd_system(ab: &Absorbers) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DVector<f64>) {
    let k = storey_stiffness();
    let (ra, rb) = rayleigh();
    let kp = ab.m1 * G / ab.length;
    let cp = ab.c_theta / (ab.length * ab.length);
    let ks = DMatrix::from_row_slice(2, 2, &[2.0 * k, -k, -k, k]);
    let ms = DMatrix::from_row_slice(2, 2, &[M1, 0.0, 0.0, M2]);
    let cs = &ms * ra + &ks * rb;
    let mut m = DMatrix::zeros(4, 4);
    let mut c = DMatrix::zeros(4, 4);
    let mut kk = DMatrix::zeros(4, 4);
    m.view_mut((0, 0), (2, 2)).copy_from(&ms);
    c.view_mut((0, 0), (2, 2)).copy_from(&cs);
    kk.view_mut((0, 0), (2, 2)).copy_from(&ks);
    m[(2, 2)] = ab.m1;
    m[(3, 3)] = ab.m2;
    for (dof, kd, cd) in [(2, kp, cp), (3, ab.k2, ab.c2)] {
        kk[(1, 1)] += kd;
        kk[(dof, dof)] += kd;
        kk[(1, dof)] -= kd;
        kk[(dof, 1)] -= kd;
        c[(1, 1)] += cd;
        c[(dof, dof)] += cd;
        c[(1, dof)] -= cd;
        c[(dof, 1)] -= cd;
    }
    let b = DVector::from_column_slice(&[M1, M2, ab.m1, ab.m2]);
    (m, c, kk, b)
}

/// The bare 2-storey building (M, C, K, b).
pub fn bare_system() -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DVector<f64>) {
    let k = storey_stiffness();
    let (ra, rb) = rayleigh();
    let ks = DMatrix::from_row_slice(2, 2, &[2.0 * k, -k, -k, k]);
    let ms = DMatrix::from_row_slice(2, 2, &[M1, 0.0, 0.0, M2]);
    let cs = &ms * ra + &ks * rb;
    (ms.clone(), cs, ks, DVector::from_column_slice(&[M1, M2]))
}

/// The nonlinear equations of docs/model.md §2, y = [x1, x2, θ, x3, ẋ1, ẋ2, θ̇, ẋ3], with a_g linear
/// over the current segment.
#[derive(Clone, Copy, Debug)]
pub struct Nonlinear {
    pub ab: Absorbers,
    pub k: f64,
    pub ra: f64,
    pub rb: f64,
    pub a0: f64,
    pub slope: f64,
}

/// [x1, x2, θ, x3, ẋ1, ẋ2, θ̇, ẋ3, τ]: τ, the time since the segment start, is carried as a
/// state so that the system is autonomous (ode_solvers 0.6.2's Dop853 evaluates its 12th stage
/// at c12 = 0 instead of 1, which breaks explicitly time-dependent right-hand sides).
type State8 = SVector<f64, 9>;

impl System<f64, State8> for Nonlinear {
    fn system(&self, _t: f64, y: &State8, dy: &mut State8) {
        let ag = self.a0 + self.slope * y[8];
        let (x1, x2, th, x3) = (y[0], y[1], y[2], y[3]);
        let (v1, v2, w, v3) = (y[4], y[5], y[6], y[7]);
        let (m, r, cth) = (self.ab.m1, self.ab.length, self.ab.c_theta);
        let k = self.k;
        // C_s = a M + b K_s
        let cs1 = self.ra * M1 * v1 + self.rb * (2.0 * k * v1 - k * v2);
        let cs2 = self.ra * M2 * v2 + self.rb * (-k * v1 + k * v2);
        let ks1 = 2.0 * k * x1 - k * x2;
        let ks2 = -k * x1 + k * x2;
        let mass = Matrix4::new(
            M1,
            0.0,
            0.0,
            0.0, //
            0.0,
            M2 + m,
            m * r * th.cos(),
            0.0, //
            0.0,
            m * r * th.cos(),
            m * r * r,
            0.0, //
            0.0,
            0.0,
            0.0,
            self.ab.m2,
        );
        let spring = self.ab.k2 * (x2 - x3) + self.ab.c2 * (v2 - v3);
        let rhs = Vector4::new(
            -M1 * ag - cs1 - ks1,
            -(M2 + m) * ag + m * r * th.sin() * w * w - cs2 - ks2 - spring,
            -m * r * th.cos() * ag - cth * w - m * G * r * th.sin(),
            -self.ab.m2 * ag + spring,
        );
        let acc = mass.lu().solve(&rhs).expect("the mass matrix is positive definite");
        for i in 0..4 {
            dy[i] = y[i + 4];
            dy[i + 4] = acc[i];
        }
        dy[8] = 1.0;
    }
}

/// x2(t) of the nonlinear model at the record samples, by Dop853 at tight tolerance,
/// integrating each record interval (where a_g is linear) separately; also max |θ| (rad).
pub fn nonlinear_reference_x2(ab: Absorbers, ag: &[f64], dt: f64, rtol: f64) -> (Vec<f64>, f64) {
    let (ra, rb) = rayleigh();
    let k = storey_stiffness();
    let mut y = State8::zeros();
    let mut x2 = vec![0.0];
    let mut max_theta: f64 = 0.0;
    for i in 0..ag.len() - 1 {
        let sys = Nonlinear { ab, k, ra, rb, a0: ag[i], slope: (ag[i + 1] - ag[i]) / dt };
        y[8] = 0.0;
        let mut solver = solver_with(sys, y, dt, rtol);
        solver.integrate().expect("Dop853 integrates the reference");
        y = *solver.y_out().last().unwrap();
        x2.push(y[1]);
        max_theta = max_theta.max(y[2].abs());
    }
    (x2, max_theta)
}

fn solver_with(sys: Nonlinear, y: State8, dt: f64, rtol: f64) -> Dop853<f64, State8, Nonlinear> {
    Dop853::from_param(
        sys,
        0.0,
        dt,
        dt,
        y,
        rtol,
        rtol * 1e-3,
        0.9,
        0.0,
        0.333,
        6.0,
        dt,
        0.0,
        1_000_000,
        u32::MAX,
        OutputType::Sparse,
    )
}

/// Exact response of `M q̈ + C q̇ + K q = -b a_g` to piecewise-linear `a_g` (samples `ag` at
/// `dt`), on the grid of `substeps` steps per interval, by the matrix exponential of the
/// augmented state [q, q̇, a_g, ȧ_g]. Returns q at every grid point.
pub fn exact_linear(
    sys: &(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DVector<f64>),
    ag: &[f64],
    dt: f64,
    substeps: usize,
) -> Vec<DVector<f64>> {
    let (m, c, k, b) = sys;
    let n = m.nrows();
    let minv = m.clone().try_inverse().unwrap();
    let mut a = DMatrix::zeros(2 * n + 2, 2 * n + 2);
    a.view_mut((0, n), (n, n)).copy_from(&DMatrix::identity(n, n));
    a.view_mut((n, 0), (n, n)).copy_from(&(-&minv * k));
    a.view_mut((n, n), (n, n)).copy_from(&(-&minv * c));
    a.view_mut((n, 2 * n), (n, 1)).copy_from(&(-&minv * b));
    a[(2 * n, 2 * n + 1)] = 1.0;
    let h = dt / substeps as f64;
    let phi = (a * h).exp();
    let mut z = DVector::zeros(2 * n + 2);
    let mut out = vec![z.rows(0, n).into_owned()];
    for i in 0..ag.len() - 1 {
        let slope = (ag[i + 1] - ag[i]) / dt;
        for j in 0..substeps {
            z[2 * n] = ag[i] + slope * h * j as f64;
            z[2 * n + 1] = slope;
            z = &phi * &z;
            out.push(z.rows(0, n).into_owned());
        }
    }
    out
}

/// Largest |x| in a series.
pub fn peak(xs: impl IntoIterator<Item = f64>) -> f64 {
    xs.into_iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// A fresh, empty scratch folder for one test (its name starts with the test's), removed when
/// the value is dropped; it derefs to its path.
pub struct Scratch(tempfile::TempDir);

impl std::ops::Deref for Scratch {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        self.0.path()
    }
}

impl AsRef<std::path::Path> for Scratch {
    fn as_ref(&self) -> &std::path::Path {
        self.0.path()
    }
}

/// A [`Scratch`] folder for the test `name`.
pub fn scratch(name: &str) -> Scratch {
    Scratch(tempfile::Builder::new().prefix(&format!("seismic-test-{name}-")).tempdir().unwrap())
}

/// An excitation that counts the mid-step values asked for: one per halved step.
pub struct Counting<'a> {
    /// The record.
    pub ground: &'a seismic::record::GroundMotion,
    /// Calls of `at` so far: one per halved step.
    pub halvings: std::sync::atomic::AtomicUsize,
}

impl seismic::solver::Excitation for Counting<'_> {
    fn interval_s(&self) -> f64 {
        self.ground.interval_s()
    }
    fn intervals(&self) -> usize {
        self.ground.intervals()
    }
    fn at_step(&self, k: usize, substeps: usize) -> f64 {
        self.ground.at_step(k, substeps)
    }
    fn at(&self, t_s: f64) -> f64 {
        self.halvings.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        self.ground.at(t_s)
    }
}
