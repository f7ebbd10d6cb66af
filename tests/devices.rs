//! The devices and rules added as plug-ins (issue 11): the tuned mass damper inerter, the tuned
//! liquid column damper, HHT-α and generalised-α, each against a reference coded afresh here:
//! Dop853 (ode_solvers) on the hand-written equations of motion, exact equivalences, closed-form
//! frequencies and spectral radii.

mod common;

use common::cli::seismic;
use nalgebra::{DMatrix, DVector};
use ode_solvers::{Dop853, OutputType, System};
use seismic::model::{
    Absorber, Building, Device, Equations, Inerter, LinearSystem, LiquidColumn, SpringMass, Structure,
};
use seismic::record::GroundMotion;
use seismic::solver::transient::{self, DriverSettings};
use seismic::solver::{generalized_alpha, hht, IntegrationRule, Newmark, NewmarkSettings};

const G: f64 = 9.81;

/// A test ground motion: two decaying sines at 0.01 s for 4 s (m/s²), starting at rest.
fn ground() -> GroundMotion {
    let dt = 0.01;
    let samples = (0..=400)
        .map(|i| {
            let t = i as f64 * dt;
            3.0 * (-0.4 * t).exp() * ((17.0 * t).sin() + 0.6 * (31.0 * t).sin())
        })
        .collect();
    GroundMotion::new("test", dt, samples).unwrap()
}

/// Accelerations of a hand-written model: `(q, v, a_g) -> q̈`.
type Accelerations<'a> = &'a dyn Fn(&[f64], &[f64], f64) -> Vec<f64>;

struct HandWritten<'a> {
    n: usize,
    accelerations: Accelerations<'a>,
    a0: f64,
    slope: f64,
}

impl System<f64, DVector<f64>> for HandWritten<'_> {
    fn system(&self, _t: f64, y: &DVector<f64>, dy: &mut DVector<f64>) {
        let n = self.n;
        let a_g = self.a0 + self.slope * y[2 * n];
        let (q, v) = y.as_slice()[..2 * n].split_at(n);
        let acc = (self.accelerations)(q, v, a_g);
        for i in 0..n {
            dy[i] = v[i];
            dy[n + i] = acc[i];
        }
        dy[2 * n] = 1.0;
    }
}

/// Displacements at every record sample by Dop853 at rtol 1e-11, one record interval at a time
/// (where a_g is linear; time carried in the state).
fn dop853(n: usize, accelerations: Accelerations, g: &GroundMotion) -> Vec<Vec<f64>> {
    let (ag, dt) = (g.samples_m_s2(), g.dt_s());
    let mut y = DVector::zeros(2 * n + 1);
    let mut out = vec![vec![0.0; n]];
    for w in ag.windows(2) {
        let sys = HandWritten { n, accelerations, a0: w[0], slope: (w[1] - w[0]) / dt };
        y[2 * n] = 0.0;
        let mut s = Dop853::from_param(
            sys,
            0.0,
            dt,
            dt,
            y.clone(),
            1e-11,
            1e-14,
            0.9,
            0.0,
            0.333,
            6.0,
            dt,
            0.0,
            1_000_000,
            u32::MAX,
            OutputType::Sparse,
        );
        s.integrate().expect("Dop853 integrates the reference");
        y = s.y_out().last().unwrap().clone();
        out.push(y.as_slice()[..n].to_vec());
    }
    out
}

/// Displacements at every record sample by `rule` through the library's driver.
fn library(
    model: &Structure,
    rule: &dyn IntegrationRule,
    g: &dyn seismic::solver::Excitation,
    substeps: usize,
) -> Vec<Vec<f64>> {
    struct Keep(usize, usize, Vec<Vec<f64>>);
    impl seismic::solver::Recorder for Keep {
        fn commit(&mut self, _t: f64, _a: f64, s: seismic::model::StateRef) {
            if self.1.is_multiple_of(self.0) {
                self.2.push(s.q.to_vec());
            }
            self.1 += 1;
        }
    }
    let settings = NewmarkSettings::default();
    let driver = DriverSettings { newton: settings.newton, max_halvings: settings.max_halvings };
    let mut keep = Keep(substeps, 0, Vec::new());
    transient::integrate(&mut model.clone(), rule, &driver, g, substeps, &mut keep).unwrap();
    keep.2
}

/// Largest |a_i[dof] − b_i[dof]| over the largest |b_i[dof]|, over the DOFs `dofs`.
fn relative_error(a: &[Vec<f64>], b: &[Vec<f64>], dofs: &[usize]) -> f64 {
    assert_eq!(a.len(), b.len());
    dofs.iter()
        .map(|&d| {
            let peak = b.iter().map(|x| x[d].abs()).fold(0.0, f64::max);
            a.iter().zip(b).map(|(x, y)| (x[d] - y[d]).abs()).fold(0.0, f64::max) / peak
        })
        .fold(0.0, f64::max)
}

fn newmark() -> Newmark {
    Newmark::new(NewmarkSettings::default())
}

// A two-storey building: floors of 100 and 80 kg on storeys of 6e4 and 4e4 N/m, 2 % damping.
fn two_storey() -> Building {
    Building::new(vec![100.0, 80.0], vec![6e4, 4e4], vec![0.02, 0.02]).unwrap()
}

/// The building's own rows `M_s ẍ + C_s ẋ + K_s x` written out from its matrices (the
/// building's part is checked elsewhere; the devices are what is new).
fn building_forces(b: &Building, q: &[f64], v: &[f64]) -> Vec<f64> {
    let (k, c) = (b.stiffness_matrix(), b.damping_matrix());
    (0..2).map(|i| (0..2).map(|j| k[(i, j)] * q[j] + c[(i, j)] * v[j]).sum()).collect()
}

/// The test TMDI on floor 2: mass (kg), stiffness (N/m), damping (N·s/m), inertance (kg).
const TEST_INERTER: (f64, f64, f64, f64) = (6.0, 900.0, 25.0, 12.0);

/// The test TMDI with its inerter to `inerter_floor` (0 = the ground).
fn test_inerter(inerter_floor: usize) -> Inerter {
    let (mass_kg, stiffness_n_per_m, damping_ns_per_m, inertance_kg) = TEST_INERTER;
    Inerter { floor: 2, mass_kg, stiffness_n_per_m, damping_ns_per_m, inertance_kg, inerter_floor }
}

#[test]
fn the_inerter_matches_its_hand_written_equations() {
    // TMDI on floor 2, inerter to floor 1 and, separately, to the ground.
    let b = two_storey();
    let g = ground();
    let (m, k, c, inertance) = TEST_INERTER;
    for inerter_floor in [1, 0] {
        let device = test_inerter(inerter_floor);
        let model = Structure::new(&b, vec![Absorber::new(device)], Equations::Nonlinear, G).unwrap();
        // q = [x1, x2, xd]: m_j (ẍ_j + a_g) + storey forces − (spring on floor 2) − (inerter on floor i) = 0,
        // m (ẍd + a_g) + b (ẍd − ẍi) + k (xd − x2) + c (ẋd − ẋ2) = 0.
        let masses = b.mass().lumped().unwrap().to_vec();
        let acc = |q: &[f64], v: &[f64], a_g: f64| {
            let f = building_forces(&b, q, v);
            let spring = k * (q[2] - q[1]) + c * (v[2] - v[1]);
            let mut mass = DMatrix::from_diagonal(&DVector::from_vec(vec![masses[0], masses[1], m + inertance]));
            if inerter_floor == 1 {
                mass[(0, 0)] += inertance;
                mass[(0, 2)] -= inertance;
                mass[(2, 0)] -= inertance;
            }
            let rhs =
                DVector::from_vec(vec![-masses[0] * a_g - f[0], -masses[1] * a_g - f[1] + spring, -m * a_g - spring]);
            mass.lu().solve(&rhs).unwrap().as_slice().to_vec()
        };
        let label = format!("inerter to floor {inerter_floor}");
        assert_second_order(&label, &model, &newmark(), &g, &dop853(3, &acc, &g));
    }
}

#[test]
fn an_inerter_without_inertance_is_the_tuned_mass() {
    let b = two_storey();
    let g = ground();
    let tmdi = Inerter {
        floor: 2,
        mass_kg: 6.0,
        stiffness_n_per_m: 900.0,
        damping_ns_per_m: 25.0,
        inertance_kg: 0.0,
        inerter_floor: 1,
    };
    let tmd = SpringMass { floor: 2, mass_kg: 6.0, stiffness_n_per_m: 900.0, damping_ns_per_m: 25.0 };
    let with = |a: Absorber| library(&Structure::new(&b, vec![a], Equations::Nonlinear, G).unwrap(), &newmark(), &g, 4);
    let e = relative_error(&with(Absorber::new(tmdi)), &with(Absorber::new(tmd)), &[0, 1, 2]);
    assert!(e <= 1e-12, "{e}");
}

#[test]
fn a_grounded_inerter_rides_on_its_spring_at_the_square_root_of_k_over_m_plus_b() {
    // On a floor a thousand times stiffer than the device, the device's mode is √(k/(m+b)): the
    // generalised eigenvalues of the linearised model (K, M).
    let b = Building::new(vec![100.0], vec![1e9], vec![0.0]).unwrap();
    let (m, k, inertance) = (2.0, 800.0, 6.0);
    let device = Inerter {
        floor: 1,
        mass_kg: m,
        stiffness_n_per_m: k,
        damping_ns_per_m: 0.0,
        inertance_kg: inertance,
        inerter_floor: 0,
    };
    let model = Structure::new(&b, vec![Absorber::new(device)], Equations::Linear, G).unwrap();
    let lin = LinearSystem::at_rest(&model);
    let minv_k = lin.mass.clone().try_inverse().unwrap() * &lin.stiffness;
    let mut w2: Vec<f64> = minv_k.eigenvalues().unwrap().iter().copied().collect();
    w2.sort_by(f64::total_cmp);
    let expected = (k / (m + inertance)).sqrt();
    println!("device mode {} rad/s, expected {expected}", w2[0].sqrt());
    assert!((w2[0].sqrt() / expected - 1.0).abs() < 1e-5);
    assert!((device.natural_frequency_rad_s(G) / expected - 1.0).abs() < 1e-15);
}

fn column(head_loss: f64) -> LiquidColumn {
    // L = 2g/ω² for ω = 8 rad/s (near the building's first mode), B = 0.7 L, 3 % of the mass.
    let l = 2.0 * G / 64.0;
    LiquidColumn {
        floor: 2,
        length_m: l,
        horizontal_length_m: 0.7 * l,
        area_m2: 5.4 / (1000.0 * l),
        density_kg_m3: 1000.0,
        head_loss,
        linearisation_velocity_m_s: 0.1,
    }
}

#[test]
fn the_liquid_column_matches_its_hand_written_equations() {
    let b = two_storey();
    let g = ground();
    let c = column(4.0);
    let model = Structure::new(&b, vec![Absorber::new(c)], Equations::Nonlinear, G).unwrap();
    assert_second_order("liquid column", &model, &newmark(), &g, &column_reference(&b, &c, &g));
}

/// The two-storey building with liquid column `c` on floor 2 by Dop853 on its hand-written
/// equations: q = [x1, x2, u]; floor 2 carries ρAL (ẍ2 + a_g) + ρAB ü;
/// ρAL ü + ½ ρA ξ |u̇| u̇ + 2ρAg u = −ρAB (ẍ2 + a_g).
fn column_reference(b: &Building, c: &LiquidColumn, g: &GroundMotion) -> Vec<Vec<f64>> {
    let (rho_a, l, bh, xi) = (c.density_kg_m3 * c.area_m2, c.length_m, c.horizontal_length_m, c.head_loss);
    let masses = b.mass().lumped().unwrap().to_vec();
    let acc = |q: &[f64], v: &[f64], a_g: f64| {
        let f = building_forces(b, q, v);
        let mass = DMatrix::from_row_slice(
            3,
            3,
            &[masses[0], 0.0, 0.0, 0.0, masses[1] + rho_a * l, rho_a * bh, 0.0, rho_a * bh, rho_a * l],
        );
        let rhs = DVector::from_vec(vec![
            -masses[0] * a_g - f[0],
            -(masses[1] + rho_a * l) * a_g - f[1],
            -rho_a * bh * a_g - 0.5 * rho_a * xi * v[2].abs() * v[2] - 2.0 * rho_a * G * q[2],
        ]);
        mass.lu().solve(&rhs).unwrap().as_slice().to_vec()
    };
    dop853(3, &acc, g)
}

/// `rule` on `model` at h = 1 ms and 0.5 ms against `reference`: within 1e-3 at 0.5 ms and
/// converging at second order.
fn assert_second_order(
    label: &str,
    model: &Structure,
    rule: &dyn IntegrationRule,
    g: &GroundMotion,
    reference: &[Vec<f64>],
) {
    let dofs: Vec<usize> = (0..reference[0].len()).collect();
    let coarse = relative_error(&library(model, rule, g, 10), reference, &dofs);
    let fine = relative_error(&library(model, rule, g, 20), reference, &dofs);
    let order = (coarse / fine).log2();
    println!("{label}: error {coarse:.2e} at h = 1 ms, {fine:.2e} at 0.5 ms, order {order:.2}");
    assert!(fine < 1e-3, "{label}: {fine}");
    assert!((order - 2.0).abs() < 0.15, "{label}: observed order {order}");
}

#[test]
fn an_undamped_small_amplitude_liquid_column_is_its_equivalent_tuned_mass() {
    // With α = B/L, the linear column is a tuned mass α² ρAL on a spring α² 2ρAg plus a rigid
    // (1 − α²) ρAL on the floor (docs/model.md §7); Newmark is invariant under that linear change
    // of coordinates, so the floors move the same to rounding.
    let g = ground();
    let c = column(0.0);
    let m = c.density_kg_m3 * c.area_m2 * c.length_m;
    let a2 = (c.horizontal_length_m / c.length_m).powi(2);
    // Undamped buildings: modal damping would give the heavier building another damping matrix.
    let undamped = |masses: Vec<f64>| Building::new(masses, vec![6e4, 4e4], vec![0.0, 0.0]).unwrap();
    let column_model =
        Structure::new(&undamped(vec![100.0, 80.0]), vec![Absorber::new(c)], Equations::Linear, G).unwrap();
    let tmd = SpringMass {
        floor: 2,
        mass_kg: a2 * m,
        stiffness_n_per_m: a2 * 2.0 * c.density_kg_m3 * c.area_m2 * G,
        damping_ns_per_m: 0.0,
    };
    let tmd_model =
        Structure::new(&undamped(vec![100.0, 80.0 + (1.0 - a2) * m]), vec![Absorber::new(tmd)], Equations::Linear, G)
            .unwrap();
    let e =
        relative_error(&library(&column_model, &newmark(), &g, 4), &library(&tmd_model, &newmark(), &g, 4), &[0, 1]);
    println!("liquid column vs equivalent tuned mass: {e:.2e}");
    assert!(e < 1e-9, "{e}");
}

/// Free vibration of an undamped one-storey building at ω h = 10⁶ after a one-sample pulse:
/// the spectral radius of the step. A repeated root makes |x_n| ~ n^(p−1) ρ^n, so the decay per
/// step over [n, 2n], `(|x_2n| / |x_n|)^(1/n)`, is `ρ · 2^((p−1)/n)`: two windows (n = 100, 200)
/// eliminate the unknown power, `ρ = d_200² / d_100`.
fn decay_per_step(rule: &dyn IntegrationRule) -> f64 {
    let (m, k) = (1.0, 1e12); // ω = 10⁶ rad/s
    let b = Building::new(vec![m], vec![k], vec![0.0]).unwrap();
    let model = Structure::new(&b, vec![], Equations::Linear, G).unwrap();
    let dt = 1.0; // ω h = 10⁶ with one step per sample (ρ(ωh) is within 2e-4 of ρ∞ there)
    let mut samples = vec![0.0; 400];
    samples[1] = 1.0;
    let g = GroundMotion::new("pulse", dt, samples).unwrap();
    let q = library(&model, rule, &g, 1);
    let peak = |n: usize| (n..n + 4).map(|i| q[i][0].abs()).fold(0.0, f64::max);
    let decay = |n: usize| (peak(2 * n) / peak(n)).powf(1.0 / n as f64);
    decay(100) * decay(100) / decay(50)
}

#[test]
fn hht_and_generalised_alpha_damp_the_highest_frequencies_by_their_closed_form_radius() {
    for alpha in [-1.0 / 3.0, -0.1] {
        let expected = (1.0 + alpha) / (1.0 - alpha);
        let measured = decay_per_step(&hht(alpha));
        println!("HHT α = {alpha:.3}: decay per step {measured:.4}, ρ∞ = {expected:.4}");
        assert!((measured / expected - 1.0).abs() < 2e-3, "{measured} vs {expected}");
    }
    for rho in [0.3, 0.6, 0.9] {
        let measured = decay_per_step(&generalized_alpha(rho));
        println!("generalised-α ρ∞ = {rho}: decay per step {measured:.4}");
        assert!((measured - rho).abs() < 2e-3, "{measured} vs {rho}");
    }
    // Newmark's average acceleration does not dissipate (|ρ| = 1; the 4-sample peaks of an
    // undecaying oscillation at ω h = 10⁶ scatter by about 2e-4).
    let newmark_decay = decay_per_step(&newmark());
    println!("Newmark: decay per step {newmark_decay}");
    assert!((newmark_decay - 1.0).abs() < 1e-3, "{newmark_decay}");
}

#[test]
fn the_alpha_rules_at_zero_dissipation_are_newmark_and_converge_at_second_order() {
    let b = two_storey();
    let g = ground();
    let c = column(4.0);
    let model = Structure::new(&b, vec![Absorber::new(c)], Equations::Nonlinear, G).unwrap();
    // HHT at α = 0 is Newmark's rule exactly; generalised-α at ρ∞ = 1 (αm = αf = ½) is Newmark's
    // average acceleration on a linear model (its mid-step equilibrium is the mean of Newmark's).
    let e = relative_error(&library(&model, &hht(0.0), &g, 4), &library(&model, &newmark(), &g, 4), &[0, 1, 2]);
    assert!(e == 0.0, "hht(0): {e}");
    let linear = model.with_absorbers(model.absorbers().to_vec(), Equations::Linear).unwrap();
    let e = relative_error(
        &library(&linear, &generalized_alpha(1.0), &g, 4),
        &library(&linear, &newmark(), &g, 4),
        &[0, 1, 2],
    );
    assert!(e < 1e-9, "generalized-alpha(1) on the linear model: {e}");
    // On the nonlinear model (the liquid column's quadratic head loss) against Dop853.
    let exact = column_reference(&b, &c, &g);
    for rule in [hht(-0.05), generalized_alpha(0.9)] {
        assert_second_order(rule.name(), &model, &rule, &g, &exact);
    }
}

fn j1_of(summary: &std::path::Path) -> f64 {
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(summary).unwrap()).unwrap();
    v["records"][0]["J1"].as_f64().unwrap()
}

#[test]
fn the_new_devices_and_rules_run_through_every_command() {
    // scenarios/devices.toml: an inerter and a liquid column, tuned by fixed points, under HHT-α.
    let dir = tempfile::tempdir().unwrap();
    let out = |c: &str| dir.path().join(c).to_string_lossy().into_owned();
    for command in ["run", "design", "frf", "sweep"] {
        let (code, stdout, stderr) = seismic(&[command, "scenarios/devices.toml", "--out", &out(command)]);
        assert_eq!(code, 0, "{command}: {stdout}{stderr}");
    }
    let summary = std::fs::read_to_string(dir.path().join("run/summary.json")).unwrap();
    for key in [
        "\"kind\": \"inerter\"",
        "\"inertance_kg\"",
        "\"inerter_floor\"",
        "\"kind\": \"liquid-column\"",
        "\"head_loss\"",
        "\"max_inerter_stroke_m\"",
        "\"alpha\": -0.05",
        "\"max_liquid_displacement_m\"",
        "\"integrator\": \"hht\"",
    ] {
        assert!(summary.contains(key), "summary.json lacks {key}");
    }
    let history = std::fs::read_to_string(dir.path().join("run/kobe.csv")).unwrap();
    assert!(
        history.lines().next().unwrap().contains("absorber1_u_m,absorber2_x_m"),
        "{}",
        history.lines().next().unwrap()
    );
    let design = std::fs::read_to_string(dir.path().join("design/design.json")).unwrap();
    assert!(design.contains("\"inertance_kg\"") && design.contains("\"horizontal_length_m\""));
    let table = std::fs::read_to_string(dir.path().join("sweep/j1_table.csv")).unwrap();
    assert!(table.lines().count() > 60, "{} rows", table.lines().count());
    let header = table.lines().next().unwrap();
    assert!(header.contains(",J1,peak_x2_m,peak_x2_uncontrolled_m,max_liquid_displacement_m,"), "{header}");
    let first: Vec<&str> = table.lines().nth(1).unwrap().split(',').collect();
    assert!(first[10].parse::<f64>().unwrap() > 0.0, "the liquid column's stroke is recorded: {first:?}");
    assert!(dir.path().join("frf/frf.csv").exists());
    let (code, _, stderr) = seismic(&["validate", "scenarios/devices.toml", "--out", &out("validate")]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("the scenario's integrator is hht; these checks run the Newmark path"), "{stderr}");
    // The same scenario by the Dop853 reference: J1 within the default accuracy (1e-4).
    let text = std::fs::read_to_string("scenarios/devices.toml").unwrap();
    let dopri = text.replace("integrator = \"hht\"", "integrator = \"dopri\"").replace("alpha = -0.05\n", "");
    let scenario = dir.path().join("dopri.toml");
    std::fs::write(&scenario, dopri).unwrap();
    let (code, stdout, stderr) = seismic(&["run", scenario.to_str().unwrap(), "--out", &out("dopri")]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let (hht, reference) = (j1_of(&dir.path().join("run/summary.json")), j1_of(&dir.path().join("dopri/summary.json")));
    println!("J1: HHT-α {hht}, Dop853 {reference}");
    assert!((hht - reference).abs() <= 1e-4, "{hht} vs {reference}");
}

#[test]
fn device_keys_are_checked_by_their_kind() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string("scenarios/devices.toml").unwrap();
    let cases = [
        ("inertance_ratio = 0.1 ", "", "an inerter needs inertance_kg or inertance_ratio"),
        (
            "inertance_ratio = 0.1 ",
            "inertance = 0.4 ",
            "an inerter needs inertance_kg or inertance_ratio (β = b / M_eq) (inertance is not a key of an inerter absorber)",
        ),
        ("inerter_floor = 1\n", "inerter_floor = 7\n", "inerter floor 7 does not exist"),
        ("horizontal_ratio = 0.7 ", "horizontal_ratio = 1.2 ", "horizontal_ratio = 1.2 must be between 0 and 1"),
        (
            "horizontal_ratio = 0.7 ",
            "length_m = 0.5\nhorizontal_ratio = 0.7 ",
            "length_m is chosen by tuning = \"fixed-points\"",
        ),
        ("alpha = -0.05\n", "alpha = -0.5\n", "alpha = -0.5 must lie in [-1/3, 0]"),
        (
            "integrator = \"hht\"\n",
            "integrator = \"generalized-alpha\"\n",
            "alpha applies to integrator = \"hht\" only",
        ),
        (
            "inerter_floor = 1\n",
            "inerter_floor = 1\nhead_loss = 2\n",
            "head_loss does not apply to an inerter absorber",
        ),
        // Red-team findings: ignored Newmark parameters, absurd columns, a locked inerter.
        ("alpha = -0.05\n", "alpha = -0.05\ngamma = 1.0\n", "gamma applies to integrator = \"newmark\" only"),
        (
            "linearisation_velocity_m_s = 0.1 ",
            "linearisation_velocity_m_s = 1e-300 ",
            "linearisation velocity 1e-300 m/s is outside the range accepted",
        ),
        ("horizontal_ratio = 0.7 ", "horizontal_ratio = 0.2 ", "wider than its horizontal length"),
        (
            "inerter_floor = 1\ntuning = \"fixed-points\"",
            "inerter_floor = 1\ntuning = \"manual\"\nstiffness_n_per_m = 60\ndamping_ns_per_m = 1e6",
            "damping_ns_per_m = 1000000 gives a damping ratio of",
        ),
    ];
    for (from, to, expected) in cases {
        let path = dir.path().join("s.toml");
        std::fs::write(&path, base.replacen(from, to, 1)).unwrap();
        let (code, stdout, stderr) =
            seismic(&["run", path.to_str().unwrap(), "--out", dir.path().join("o").to_str().unwrap()]);
        assert_ne!(code, 0, "{expected}: {stdout}");
        assert!(stderr.contains(expected) && stderr.trim().lines().count() == 1, "{expected}: {stderr}");
        assert!(stdout.is_empty(), "{stdout}");
    }
}

#[test]
fn errors_carry_their_typed_cause() {
    use std::error::Error as _;
    // A Newton failure is an analysis error of the record, with the integrator's error as its
    // source (not its text), and one line that says both.
    let mut s = seismic::scenario::Scenario::load(std::path::Path::new("scenarios/kobe.toml")).unwrap();
    s.analysis.newmark.newton.max_iterations = 1;
    s.analysis.newmark.newton.tolerance = 1e-300;
    s.analysis.newmark.max_halvings = 1;
    let e = seismic::app::run(&s).unwrap_err();
    assert!(matches!(e, seismic::error::Error::Analysis { .. }), "{e:?}");
    let cause = e.source().and_then(|c| c.downcast_ref::<seismic::solver::IntegrationError>());
    assert!(matches!(cause, Some(seismic::solver::IntegrationError::Newton { .. })), "{cause:?}");
    let line = e.to_string();
    assert!(line.starts_with("kobe: Newton failed at t = ") && !line.contains('\n'), "{line}");
    // An output that cannot be written keeps the I/O error.
    let io = std::io::Error::new(std::io::ErrorKind::PermissionDenied, "denied");
    let e = seismic::error::Error::output("out/summary.json", io);
    assert_eq!(e.to_string(), "out/summary.json: denied");
    assert!(e.source().and_then(|c| c.downcast_ref::<std::io::Error>()).is_some());
}

#[test]
fn the_sweep_table_names_the_response_floor_and_reads_back_only_under_its_own_names() {
    let mut s = seismic::scenario::Scenario::load(std::path::Path::new("scenarios/devices.toml")).unwrap();
    s.analysis.response_floor = 1;
    let row = seismic::sweep::SweepRow {
        point: 0,
        line: "mu1".into(),
        record: "kobe".into(),
        design: "fixed-points".into(),
        mu1: Some(0.05),
        mu2: None,
        scale: 0.1,
        j1: Some(0.9),
        peak_response_m: Some(0.01),
        peak_response_uncontrolled_m: Some(0.011),
        max_stroke: Some(0.02),
        peak_ductility: Some(2.5),
        peak_ductility_uncontrolled: Some(3.5),
        residual_drift_m: Some(0.004),
        residual_drift_uncontrolled_m: None,
        frf_cost: Some(3.0),
        status: "ok".into(),
        j1_error_estimate: Some(1e-5),
        warnings: String::new(),
        source: "built-in kobe".into(),
    };
    let columns = seismic::output::SweepColumns::of(&s);
    let csv = seismic::output::sweep_table_csv(std::slice::from_ref(&row), &columns).unwrap();
    let text = String::from_utf8(csv.clone()).unwrap();
    assert!(
        text.starts_with(
            "point,line,record,design,mu1,mu2,scale,J1,peak_x1_m,peak_x1_uncontrolled_m,max_liquid_displacement_m,"
        ),
        "{text}"
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("j1_table.csv");
    std::fs::write(&path, &csv).unwrap();
    assert_eq!(seismic::output::read_sweep_table(&path, &columns).unwrap(), vec![row]);
    s.analysis.response_floor = 2;
    let e = seismic::output::read_sweep_table(&path, &seismic::output::SweepColumns::of(&s)).unwrap_err().to_string();
    assert!(e.contains("its columns are not this scenario's sweep table's"), "{e}");
}

#[test]
fn the_device_equations_key_keeps_its_earlier_name() {
    let text = std::fs::read_to_string("scenarios/kobe.toml").unwrap();
    let parse = |t: String| seismic::scenario::Scenario::parse(&t, std::path::Path::new("kobe.toml"));
    let new = parse(text.replace("equations = \"nonlinear\"", "equations = \"linear\"")).unwrap();
    let old = parse(text.replace("equations = \"nonlinear\"", "pendulum = \"linear\"")).unwrap();
    assert_eq!((new.analysis.equations, old.analysis.equations), (Equations::Linear, Equations::Linear));
    let both =
        parse(text.replace("equations = \"nonlinear\"", "equations = \"linear\"\npendulum = \"linear\"")).unwrap_err();
    assert!(both.to_string().contains("equations"), "{both}");
}

use nalgebra::Complex;

/// `|X_j + X_g| / |X_g|` of floor `j` under harmonic ground displacement, by a complex solve of
/// `(K − ω² M + i ω C) X = ω² b X_g` written out in the test.
fn hand_frf(m: &DMatrix<f64>, c: &DMatrix<f64>, k: &DMatrix<f64>, b: &[f64], j: usize, hz: f64) -> f64 {
    let w = std::f64::consts::TAU * hz;
    let n = b.len();
    let a = DMatrix::from_fn(n, n, |r, s| Complex::new(k[(r, s)] - w * w * m[(r, s)], w * c[(r, s)]));
    let rhs = DVector::from_fn(n, |r, _| Complex::new(w * w * b[r], 0.0));
    let x = a.lu().solve(&rhs).unwrap();
    (x[j] + Complex::new(1.0, 0.0)).norm()
}

/// The building's own M, C, K in the first two rows and columns of 3 × 3 matrices.
fn building_matrices(b: &Building) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let embed = |x: DMatrix<f64>| DMatrix::from_fn(3, 3, |r, s| if r < 2 && s < 2 { x[(r, s)] } else { 0.0 });
    (embed(b.mass_matrix()), embed(b.damping_matrix()), embed(b.stiffness_matrix()))
}

#[test]
fn the_frequency_response_of_the_new_devices_matches_hand_written_matrices() {
    let b = two_storey();
    let hz: Vec<f64> = (1..200).map(|i| 0.05 * i as f64).collect();
    // TMDI on floor 2, inerter to floor 1 (coupling two floors) and to the ground.
    let (m, k, c, inertance) = TEST_INERTER;
    for inerter_floor in [1, 0] {
        let device = test_inerter(inerter_floor);
        let model = Structure::new(&b, vec![Absorber::new(device)], Equations::Linear, G).unwrap();
        let mut frf = seismic::frf::FrequencyResponse::new(LinearSystem::at_rest(&model), 1);
        let (mut mm, mut cc, mut kk) = building_matrices(&b);
        mm[(2, 2)] = m + inertance;
        if inerter_floor == 1 {
            mm[(0, 0)] += inertance;
            mm[(0, 2)] -= inertance;
            mm[(2, 0)] -= inertance;
        }
        for (mat, v) in [(&mut kk, k), (&mut cc, c)] {
            mat[(1, 1)] += v;
            mat[(1, 2)] -= v;
            mat[(2, 1)] -= v;
            mat[(2, 2)] += v;
        }
        let influence = [b.mass().lumped().unwrap()[0], b.mass().lumped().unwrap()[1], m];
        let worst = hz
            .iter()
            .map(|&f| (frf.amplitude_ratio(f) / hand_frf(&mm, &cc, &kk, &influence, 1, f) - 1.0).abs())
            .fold(0.0, f64::max);
        println!("inerter to floor {inerter_floor}: FRF within {worst:.1e}");
        assert!(worst < 1e-9, "{worst}");
    }
    // The liquid column, with its stated equivalent linear damping c_eq = 4ρAξV/(3π).
    let col = column(4.0);
    let (rho_a, l, bh) = (col.density_kg_m3 * col.area_m2, col.length_m, col.horizontal_length_m);
    let c_eq = 4.0 * rho_a * col.head_loss * col.linearisation_velocity_m_s / (3.0 * std::f64::consts::PI);
    let model = Structure::new(&b, vec![Absorber::new(col)], Equations::Linear, G).unwrap();
    let mut frf = seismic::frf::FrequencyResponse::new(LinearSystem::at_rest(&model), 1);
    let (mut mm, mut cc, mut kk) = building_matrices(&b);
    mm[(1, 1)] += rho_a * l;
    mm[(1, 2)] = rho_a * bh;
    mm[(2, 1)] = rho_a * bh;
    mm[(2, 2)] = rho_a * l;
    cc[(2, 2)] = c_eq;
    kk[(2, 2)] = 2.0 * rho_a * G;
    let influence = [b.mass().lumped().unwrap()[0], b.mass().lumped().unwrap()[1] + rho_a * l, rho_a * bh];
    let worst = hz
        .iter()
        .map(|&f| (frf.amplitude_ratio(f) / hand_frf(&mm, &cc, &kk, &influence, 1, f) - 1.0).abs())
        .fold(0.0, f64::max);
    println!("liquid column: FRF within {worst:.1e}");
    assert!(worst < 1e-9, "{worst}");
}

/// The device of a one-storey building (10 kg, 4000 N/m, undamped: Ω = 20 rad/s) designed by
/// fixed points from the `[[absorbers]]` entry `absorber`.
fn designed_on_one_storey(absorber: &str) -> Absorber {
    let text = format!(
        "name = \"one\"\n[building]\nfloor_masses_kg = [10.0]\nstorey_stiffness_n_per_m = [4000.0]\ndamping_ratios = [0.0]\n[[absorbers]]\nfloor = 1\nmode = 1\ntuning = \"fixed-points\"\n{absorber}\n[[records]]\nfile = \"kobe\"\n"
    );
    let s = seismic::scenario::Scenario::parse(&text, std::path::Path::new("one.toml")).unwrap();
    let designer = seismic::design::Designer::new(&s.building, &s.absorbers, G, 1, &s.design).unwrap();
    designer.design(&|_| seismic::design::TuningName::FixedPoints, None).unwrap().absorbers[0].absorber
}

/// Den Hartog's fixed points of a force-excited primary: the heights of |X1| K / F where the
/// undamped (c = 0) and locked (c → ∞) curves cross between 0.5 Ω and 1.5 Ω; `x1(ω, c)`.
fn fixed_point_heights(x1: &dyn Fn(f64, f64) -> f64) -> Vec<f64> {
    let omega = 20.0;
    let diff = |w: f64| x1(w, 0.0) - x1(w, 1e9);
    let grid: Vec<f64> = (0..=20_000).map(|i| omega * (0.5 + i as f64 / 20_000.0)).collect();
    let mut heights = Vec::new();
    for w in grid.windows(2) {
        if diff(w[0]).signum() != diff(w[1]).signum() {
            let (mut lo, mut hi) = (w[0], w[1]);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if diff(lo).signum() == diff(mid).signum() {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            // Skip the undamped curve's poles, where the difference changes sign through infinity.
            if x1(lo, 1e9) < 100.0 {
                heights.push(x1(lo, 1e9));
            }
        }
    }
    heights
}

/// |X1| K / F of the primary (10 kg, 4000 N/m) with a device whose 2 × 2 matrices, given the
/// device damping c, are `(M, C, K)` (primary first).
fn force_response(w: f64, c: f64, device: &dyn Fn(f64) -> [[f64; 4]; 3]) -> f64 {
    let [m, cc, k] = device(c);
    let z = |i: usize| Complex::new(k[i] - w * w * m[i], w * cc[i]);
    let a = nalgebra::Matrix2::new(z(0), z(1), z(2), z(3));
    let x = a.lu().solve(&nalgebra::Vector2::new(Complex::new(4000.0, 0.0), Complex::new(0.0, 0.0))).unwrap();
    x[0].norm()
}

#[test]
fn the_new_devices_tuned_by_fixed_points_have_equal_fixed_points_under_force_excitation() {
    // Den Hartog's property, checked on the force-excited primary written out here: the curves
    // for every damping cross at two frequencies, and the rule is optimal when they are equally
    // high. Grounded TMDI: a tuned mass of m + b (μ' = μ + β = 0.25, heights √(1 + 2/μ') = 3).
    let d = designed_on_one_storey("kind = \"inerter\"\nmass_ratio = 0.05\ninertance_ratio = 0.2\ninerter_floor = 0");
    let (m, k, b) = (d.mass_kg(), d.parameter("stiffness_n_per_m").unwrap(), d.parameter("inertance_kg").unwrap());
    assert!((b / 10.0 - 0.2).abs() < 1e-12 && (m / 10.0 - 0.05).abs() < 1e-12);
    let tmdi = |c: f64| [[10.0, 0.0, 0.0, m + b], [c, -c, -c, c], [4000.0 + k, -k, -k, k]];
    let heights = fixed_point_heights(&|w, c| force_response(w, c, &tmdi));
    println!("TMDI fixed-point heights {heights:?}");
    assert_eq!(heights.len(), 2, "{heights:?}");
    assert!((heights[0] / heights[1] - 1.0).abs() < 1e-6 && (heights[0] - 3.0).abs() < 1e-6, "{heights:?}");
    // Liquid column (B/L = 0.9, light enough to be a U-tube at Ω = 20 rad/s), linearised: its
    // own mass matrix [[ρAL, ρAB], [ρAB, ρAL]].
    let d = designed_on_one_storey("kind = \"liquid-column\"\nmass_ratio = 0.005\nhorizontal_ratio = 0.9");
    let (l, bh, area) = (
        d.parameter("length_m").unwrap(),
        d.parameter("horizontal_length_m").unwrap(),
        d.parameter("area_m2").unwrap(),
    );
    let rho_a = 1000.0 * area;
    let tlcd = |c: f64| {
        [[10.0 + rho_a * l, rho_a * bh, rho_a * bh, rho_a * l], [0.0, 0.0, 0.0, c], [4000.0, 0.0, 0.0, 2.0 * rho_a * G]]
    };
    let heights = fixed_point_heights(&|w, c| force_response(w, c, &tlcd));
    println!("liquid column fixed-point heights {heights:?}");
    assert_eq!(heights.len(), 2, "{heights:?}");
    assert!((heights[0] / heights[1] - 1.0).abs() < 1e-6, "{heights:?}");
}

#[test]
fn a_harmonic_excitation_drives_a_storey_to_its_closed_form_steady_state() {
    // One storey, ω_n = 20 rad/s, ζ = 5 %, under a_g = 2 sin(14 t) m/s² for 40 s (80 decay
    // times of the free vibration): the last seconds' amplitude of x is
    // a0 / √((ω_n² − ω²)² + (2ζ ω_n ω)²), by every rule.
    let b = Building::new(vec![10.0], vec![4000.0], vec![0.05]).unwrap();
    let model = Structure::new(&b, vec![], Equations::Linear, G).unwrap();
    let (a0, w, wn, zeta) = (2.0, 14.0, 20.0, 0.05);
    let excitation =
        seismic::solver::Harmonic { amplitude_m_s2: a0, omega_rad_s: w, interval_s: 0.01, intervals: 4000 };
    let expected = a0 / ((wn * wn - w * w).powi(2) + (2.0 * zeta * wn * w).powi(2)).sqrt();
    for rule in [&newmark() as &dyn IntegrationRule, &hht(-0.1), &generalized_alpha(0.8)] {
        let q = library(&model, rule, &excitation, 10);
        let amplitude = q[3500..].iter().map(|x| x[0].abs()).fold(0.0, f64::max);
        println!("{}: steady amplitude {amplitude:.6e} m, closed form {expected:.6e} m", rule.name());
        assert!((amplitude / expected - 1.0).abs() < 2e-4, "{}: {amplitude} vs {expected}", rule.name());
    }
}

#[test]
fn an_inertance_ratio_without_a_mode_is_refused_not_guessed() {
    // β = b / M_eq needs the mode's equivalent mass: with mass_kg and no mode the device's own
    // frequency is unknown, and no mode may be picked for it.
    let text = "name = \"x\"\n[[absorbers]]\nkind = \"inerter\"\nfloor = 2\nmass_kg = 0.2\ninertance_ratio = 0.1\ninerter_floor = 1\ntuning = \"manual\"\nstiffness_n_per_m = 100.0\ndamping_ns_per_m = 1.0\n[[records]]\nfile = \"kobe\"\n";
    let s = seismic::scenario::Scenario::parse(text, std::path::Path::new("x.toml")).unwrap();
    let e = seismic::design::Designer::new(&s.building, &s.absorbers, G, 2, &s.design).unwrap_err().to_string();
    assert!(e.contains("[[absorbers]] #1: give its target mode"), "{e}");
}

#[test]
fn a_liquid_column_far_from_its_linearisation_velocity_is_warned_about() {
    // The stated damping ratio of a column holds only if its liquid moves at about V: far from
    // it the run's damping is another (here 100 times the head loss, the column locked).
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("scenarios/devices.toml").unwrap();
    let path = dir.path().join("s.toml");
    for (v, warned) in [("0.1", false), ("1e-3", true)] {
        let scenario =
            text.replacen("linearisation_velocity_m_s = 0.1 ", &format!("linearisation_velocity_m_s = {v} "), 1);
        std::fs::write(&path, scenario).unwrap();
        let out = dir.path().join(format!("o{v}"));
        let (code, stdout, stderr) = seismic(&["run", path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(code, 0, "{stdout}{stderr}");
        let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
        assert_eq!(summary.contains("far from the linearisation_velocity_m_s"), warned, "V = {v}: {stderr}");
    }
}
