//! A building whose floors' mass is a full symmetric matrix (a consistent mass): its natural
//! frequencies against the closed-form roots of `det(K − ω² M) = 0`, and its response under El
//! Centro against the exact state-transition solution of `M ẍ + C ẋ + K x = −M 1 a_g` assembled
//! here by hand (tests/common), with C the Rayleigh matrix fitted to both modal ratios (what
//! classical modal damping is for two storeys).

mod common;

use nalgebra::{DMatrix, DVector};
use seismic::app;
use seismic::metrics::{Layout, ResponseRecorder};
use seismic::model::{Absorber, Building, Equations, FloorMass, Model, SpringMass, Structure};
use seismic::scenario::{IntegratorName, Scenario};

/// Masses (kg) and storey stiffness (N/m) of a two-storey building with coupled floor masses.
const M: [[f64; 2]; 2] = [[3.0, 0.4], [0.4, 2.5]];
const K_STOREY: f64 = 1600.0;
const ZETA: [f64; 2] = [0.02, 0.05];

fn stiffness() -> DMatrix<f64> {
    DMatrix::from_row_slice(2, 2, &[2.0 * K_STOREY, -K_STOREY, -K_STOREY, K_STOREY])
}

fn mass() -> DMatrix<f64> {
    DMatrix::from_row_slice(2, 2, &[M[0][0], M[0][1], M[1][0], M[1][1]])
}

/// ω1², ω2² from `(m11 m22 − m12²) λ² − (k11 m22 + k22 m11 − 2 k12 m12) λ + (k11 k22 − k12²) = 0`.
fn closed_form_eigenvalues() -> [f64; 2] {
    let (m, k) = (mass(), stiffness());
    let a = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(0, 1)];
    let b = -(k[(0, 0)] * m[(1, 1)] + k[(1, 1)] * m[(0, 0)] - 2.0 * k[(0, 1)] * m[(0, 1)]);
    let c = k[(0, 0)] * k[(1, 1)] - k[(0, 1)] * k[(0, 1)];
    let d = (b * b - 4.0 * a * c).sqrt();
    [(-b - d) / (2.0 * a), (-b + d) / (2.0 * a)]
}

fn building() -> Building {
    Building::with_mass_matrix(mass(), vec![K_STOREY; 2], ZETA.to_vec()).unwrap()
}

#[test]
fn the_modes_of_a_full_mass_matrix_are_the_roots_of_the_characteristic_equation() {
    let modes = building().modes();
    for (w, lambda) in modes.omega_rad_s.iter().zip(closed_form_eigenvalues()) {
        assert!((w * w / lambda - 1.0).abs() < 1e-12, "ω² = {} against {lambda}", w * w);
    }
    // Mass-normalised: Φᵀ M Φ = I.
    let phi = &modes.shapes;
    let identity = phi.transpose() * mass() * phi;
    assert!((identity - DMatrix::identity(2, 2)).amax() < 1e-12);
    // The effective load's influence is M 1, and the total mass 1ᵀ M 1.
    let m = FloorMass::Matrix(mass());
    assert_eq!(m.influence(), vec![3.4, 2.9]);
    assert!((m.total_kg() - 6.3).abs() < 1e-12);
}

#[test]
fn a_full_mass_building_responds_as_the_exact_solution_says() {
    let [l1, l2] = closed_form_eigenvalues();
    let (w1, w2) = (l1.sqrt(), l2.sqrt());
    // Rayleigh C = a0 M + a1 K with both ratios met (Chopra, Dynamics of Structures, §11.4).
    let a1 = 2.0 * (ZETA[1] * w2 - ZETA[0] * w1) / (w2 * w2 - w1 * w1);
    let a0 = 2.0 * ZETA[0] * w1 - a1 * w1 * w1;
    let c = mass() * a0 + stiffness() * a1;
    let b = &mass() * DVector::from_element(2, 1.0);
    let mut s = Scenario::parse("name = \"full\"\n[[records]]\nfile = \"elcentro\"\n", "full.toml".as_ref()).unwrap();
    let ground = app::load_records(&s).unwrap().remove(0);
    let model = Structure::bare(&building(), 9.81).unwrap();
    let n = app::substeps(&model, ground.dt_s(), None);
    let reference = common::exact_linear(&(mass(), c, stiffness(), b), ground.samples_m_s2(), ground.dt_s(), n);
    let reference_peak = common::peak(reference.iter().map(|q| q[1]));
    for (integrator, tolerance) in [(IntegratorName::Exact, 1e-9), (IntegratorName::Newmark, 1e-3)] {
        s.analysis.integrator = integrator;
        let mut rec = ResponseRecorder::new(Layout::of(&model, 2), model.dof_count(), None);
        app::simulate(&model, &ground, n, &s.analysis, &mut rec).unwrap();
        let peak = rec.finish().0.response_m();
        println!("{integrator:?}: peak x2 {peak:.9} m against the exact {reference_peak:.9} m");
        assert!((peak / reference_peak - 1.0).abs() < tolerance, "{integrator:?}: {peak} against {reference_peak}");
    }
}

#[test]
fn a_mass_matrix_that_is_not_symmetric_or_not_positive_definite_is_refused() {
    let asymmetric = DMatrix::from_row_slice(2, 2, &[3.0, 0.4, 0.3, 2.5]);
    let err = Building::with_mass_matrix(asymmetric, vec![K_STOREY; 2], ZETA.to_vec()).unwrap_err().to_string();
    assert!(err.contains("must be symmetric"), "{err}");
    let indefinite = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
    let err = Building::with_mass_matrix(indefinite, vec![K_STOREY; 2], ZETA.to_vec()).unwrap_err().to_string();
    assert!(err.contains("not positive definite"), "{err}");
}

#[test]
fn a_spring_mass_on_a_full_mass_building_responds_as_the_exact_solution_says() {
    // A spring-mass on floor 2 (DOF 3, relative to the ground) assembled by hand around the
    // full-mass building: M3 = [M 0; 0 m], K3 and C3 with the absorber's spring and dashpot
    // between floor 2 and its mass, influence [M 1; m].
    let (md, kd, cd) = (0.3, 120.0, 0.8);
    let [l1, l2] = closed_form_eigenvalues();
    let (w1, w2) = (l1.sqrt(), l2.sqrt());
    let a1 = 2.0 * (ZETA[1] * w2 - ZETA[0] * w1) / (w2 * w2 - w1 * w1);
    let a0 = 2.0 * ZETA[0] * w1 - a1 * w1 * w1;
    let (mut m3, mut c3, mut k3) = (DMatrix::zeros(3, 3), DMatrix::zeros(3, 3), DMatrix::zeros(3, 3));
    m3.view_mut((0, 0), (2, 2)).copy_from(&mass());
    m3[(2, 2)] = md;
    c3.view_mut((0, 0), (2, 2)).copy_from(&(mass() * a0 + stiffness() * a1));
    k3.view_mut((0, 0), (2, 2)).copy_from(&stiffness());
    for (matrix, value) in [(&mut c3, cd), (&mut k3, kd)] {
        matrix[(1, 1)] += value;
        matrix[(2, 2)] += value;
        matrix[(1, 2)] -= value;
        matrix[(2, 1)] -= value;
    }
    let b = DVector::from_column_slice(&[3.4, 2.9, md]);
    let mut s = Scenario::parse("name = \"full\"\n[[records]]\nfile = \"elcentro\"\n", "full.toml".as_ref()).unwrap();
    let ground = app::load_records(&s).unwrap().remove(0);
    let absorber = Absorber::new(SpringMass { floor: 2, mass_kg: md, stiffness_n_per_m: kd, damping_ns_per_m: cd });
    let model = Structure::new(&building(), vec![absorber], Equations::Linear, 9.81).unwrap();
    let n = app::substeps(&model, ground.dt_s(), None);
    let reference = common::exact_linear(&(m3, c3, k3, b), ground.samples_m_s2(), ground.dt_s(), n);
    for dof in [1, 2] {
        let reference_peak = common::peak(reference.iter().map(|q| q[dof]));
        for (integrator, tolerance) in [(IntegratorName::Exact, 1e-9), (IntegratorName::Newmark, 1e-3)] {
            s.analysis.integrator = integrator;
            let mut rec = ResponseRecorder::new(Layout::of(&model, 2), model.dof_count(), Some(1));
            app::simulate(&model, &ground, n, &s.analysis, &mut rec).unwrap();
            let (_, history) = rec.finish();
            let peak = common::peak(history.q.chunks(history.dof_count).map(|q| q[dof]));
            assert!(
                (peak / reference_peak - 1.0).abs() < tolerance,
                "{integrator:?} DOF {dof}: {peak} against {reference_peak}"
            );
        }
    }
}
