//! Newmark-β properties: second-order convergence, the default step's convergence, the
//! small-angle limit, scale invariance of J1 in the linear model, the energy balance, the
//! consistent tangent, and failures reported as errors.

mod common;

use std::path::Path;

use nalgebra::DMatrix;
use seismic::app;
use seismic::metrics::{Layout, ResponseRecorder};
use seismic::model::{Equations, Model, StateRef, Structure, TangentWeights};
use seismic::record::GroundMotion;
use seismic::scenario::{IntegratorName, Scenario};
use seismic::solver::{IntegrationError, Newmark, NewmarkSettings, Recorder};

fn scenario(name: &str) -> Scenario {
    Scenario::load(Path::new(&format!("scenarios/{name}.toml"))).unwrap()
}

/// Keeps x2 at every committed step.
#[derive(Default)]
struct X2(Vec<f64>);

impl Recorder for X2 {
    fn commit(&mut self, _t: f64, _a_g: f64, s: StateRef) {
        self.0.push(s.q[1]);
    }
}

/// A smooth 3 s record: a 2 Hz sine of 2 m/s² under a Hann window, sampled at 0.02 s.
fn sine_pulse() -> GroundMotion {
    let dt = 0.02;
    let n = 151;
    let samples = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            let window = (std::f64::consts::PI * t / 3.0).sin().powi(2);
            2.0 * window * (std::f64::consts::TAU * 2.0 * t).sin()
        })
        .collect();
    GroundMotion::new("pulse", dt, samples).unwrap()
}

fn paper_structure(s: &Scenario, pendulum: Equations) -> Structure {
    let designer = seismic::design::Designer::new(&s.building, &s.absorbers, 9.81, 2, &s.design).unwrap();
    let designed = designer.design(&|i| s.absorbers[i].tuning, None).unwrap().absorbers;
    Structure::new(&s.building, designed.iter().map(|d| d.absorber).collect(), pendulum, 9.81).unwrap()
}

fn sci(xs: &[f64]) -> String {
    xs.iter().map(|x| format!("{x:.3e}")).collect::<Vec<_>>().join(", ")
}

fn order(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn newmark_is_second_order_on_the_linear_model() {
    let ground = sine_pulse();
    let s = scenario("elcentro");
    let model = paper_structure(&s, Equations::Linear);
    let ab = common::paper_absorbers(common::MU1, common::MU2);
    let mut errors = Vec::new();
    for n in [2, 4, 8, 16] {
        let mut rec = X2::default();
        Newmark::new(NewmarkSettings::default()).integrate(&mut model.clone(), &ground, n, &mut rec).unwrap();
        let exact = common::exact_linear(&common::linear_tmd_system(&ab), ground.samples_m_s2(), ground.dt_s(), n);
        errors.push(rec.0.iter().zip(&exact).map(|(x, e)| (x - e[1]).abs()).fold(0.0, f64::max));
    }
    let p = order(&errors);
    println!("max |x2 error| = {}, observed orders {p:.3?}", sci(&errors));
    assert!(p.iter().all(|&o| (o - 2.0).abs() < 0.1), "orders {p:?}");
}

#[test]
fn newmark_is_second_order_on_the_nonlinear_model() {
    // El Centro's first 4 s at full scale swings the pendulum well past the small-angle range.
    let full = app::load_records(&scenario("elcentro")).unwrap().remove(0);
    let ground = GroundMotion::new("elcentro-4s", full.dt_s(), full.samples_m_s2()[..401].to_vec()).unwrap();
    let model = paper_structure(&scenario("elcentro"), Equations::Nonlinear);
    let ab = common::paper_absorbers(common::MU1, common::MU2);
    let (reference, _) = common::nonlinear_reference_x2(ab, ground.samples_m_s2(), ground.dt_s(), 1e-12);
    let mut errors = Vec::new();
    for n in [2, 4, 8, 16] {
        let mut rec = X2::default();
        Newmark::new(NewmarkSettings::default()).integrate(&mut model.clone(), &ground, n, &mut rec).unwrap();
        let at_samples = rec.0.iter().step_by(n);
        errors.push(at_samples.zip(&reference).map(|(x, r)| (x - r).abs()).fold(0.0, f64::max));
    }
    let p = order(&errors);
    println!("max |x2 error| = {}, observed orders {p:.3?}", sci(&errors));
    assert!(p.iter().all(|&o| (o - 2.0).abs() < 0.15), "orders {p:?}");
}

#[test]
fn default_step_has_converged_j1() {
    for name in ["elcentro", "kobe"] {
        let mut s = scenario(name);
        let base = app::run(&s).unwrap().records.remove(0);
        s.analysis.step_s = Some(base.step_s / 2.0);
        let half = app::run(&s).unwrap().records.remove(0);
        let change = (half.performance.j1 / base.performance.j1 - 1.0).abs();
        println!(
            "{name}: J1 = {:.6} at {:.3} ms, {:.6} at {:.3} ms: change {change:.2e}",
            base.performance.j1,
            base.step_s * 1e3,
            half.performance.j1,
            half.step_s * 1e3
        );
        assert!(change < 1e-3, "{name}: halving the default step changes J1 by {change}");
    }
}

fn normalised_x2(s: &Scenario) -> Vec<f64> {
    let r = app::run(s).unwrap().records.remove(0);
    let peak = r.uncontrolled.response_m();
    r.history.q.chunks(r.history.dof_count).map(|q| q[1] / peak).collect()
}

#[test]
fn nonlinear_pendulum_tends_to_linear_as_the_record_shrinks() {
    let mut diffs = Vec::new();
    for scale in [0.1, 0.01] {
        let mut s = scenario("elcentro");
        s.records[0].scale = scale;
        s.analysis.equations = Equations::Nonlinear;
        let nl = normalised_x2(&s);
        s.analysis.equations = Equations::Linear;
        let li = normalised_x2(&s);
        diffs.push(nl.iter().zip(&li).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max));
    }
    println!("max |nonlinear - linear| of x2/max|x2_unc| at scales 0.1, 0.01: {}", sci(&diffs));
    // The first neglected terms are O(θ²) relative: a tenth of the record, a hundredth of the gap.
    let ratio = diffs[0] / diffs[1];
    assert!((70.0..130.0).contains(&ratio), "ratio {ratio}");
    assert!(diffs[1] < 1e-3);
}

#[test]
fn linear_j1_does_not_depend_on_record_scale() {
    let mut j1 = Vec::new();
    for scale in [0.05, 1.0, 3.0] {
        let mut s = scenario("kobe");
        s.analysis.equations = Equations::Linear;
        s.records[0].scale = scale;
        j1.push(app::run(&s).unwrap().records[0].performance.j1);
    }
    println!("linear J1 at scales 0.05, 1, 3: {j1:?}");
    assert!(j1.iter().all(|j| (j / j1[1] - 1.0).abs() < 1e-9), "{j1:?}");
}

#[test]
fn energy_balance_closes_on_both_records() {
    for name in ["elcentro", "kobe"] {
        for pendulum in [Equations::Nonlinear, Equations::Linear] {
            let mut s = scenario(name);
            s.analysis.equations = pendulum;
            let e = app::run(&s).unwrap().records[0].energy_balance_error;
            println!("{name} {pendulum:?}: energy balance error {e:.2e}");
            assert!(e < 1e-4, "{name} {pendulum:?}: {e}");
        }
    }
}

#[test]
fn energy_balance_detects_a_wrong_model() {
    // The same check on a model whose pendulum is linear but whose energy is counted with the
    // recorder of a nonlinear one must fail: the measure can tell right from wrong.
    let s = scenario("kobe");
    let linear = paper_structure(&s, Equations::Linear);
    let nonlinear = paper_structure(&s, Equations::Nonlinear);
    let ground = app::load_records(&s).unwrap().remove(0);
    let mut energy = seismic::metrics::EnergyRecorder::new(&nonlinear);
    Newmark::new(NewmarkSettings::default()).integrate(&mut linear.clone(), &ground, 7, &mut energy).unwrap();
    assert!(energy.balance_error() > 1e-2, "{}", energy.balance_error());
}

fn fd_check(model: &Structure, q: &[f64], v: &[f64], a: &[f64], a_g: f64) {
    let n = model.dof_count();
    let residual = |q: &[f64], v: &[f64], a: &[f64]| {
        let mut r = vec![0.0; n];
        model.residual(StateRef { q, v, a }, a_g, &mut r);
        r
    };
    for (which, w) in [(0, TangentWeights::STIFFNESS), (1, TangentWeights::DAMPING), (2, TangentWeights::MASS)] {
        let mut k = DMatrix::zeros(n, n);
        model.tangent(StateRef { q, v, a }, a_g, w, &mut k);
        for j in 0..n {
            let eps = 1e-6;
            let perturbed = |sign: f64| {
                let (mut q2, mut v2, mut a2) = (q.to_vec(), v.to_vec(), a.to_vec());
                [&mut q2, &mut v2, &mut a2][which][j] += sign * eps;
                residual(&q2, &v2, &a2)
            };
            let (rp, rm) = (perturbed(1.0), perturbed(-1.0));
            for i in 0..n {
                let fd = (rp[i] - rm[i]) / (2.0 * eps);
                let scale = k.amax().max(1e-12);
                assert!(
                    (fd - k[(i, j)]).abs() <= 1e-7 * scale,
                    "∂r{i}/∂({which}){j}: tangent {} vs finite difference {fd}",
                    k[(i, j)]
                );
            }
        }
    }
}

#[test]
fn pendulum_tangent_matches_finite_differences() {
    let s = scenario("kobe");
    for pendulum in [Equations::Nonlinear, Equations::Linear] {
        let model = paper_structure(&s, pendulum);
        for (theta, omega) in [(0.3, 2.0), (2.5, -7.0), (-4.0, 0.5), (8.0, 12.0)] {
            let q = [0.02, 0.05, theta, 0.04];
            let v = [0.3, -0.4, omega, 0.2];
            let a = [1.0, -3.0, 20.0, 4.0];
            fd_check(&model, &q, &v, &a, 2.5);
        }
    }
}

#[test]
fn newton_failure_names_time_and_iterations() {
    let mut s = scenario("kobe");
    // One iteration to meet a tolerance below round-off: no step can converge.
    s.analysis.newmark.newton.max_iterations = 1;
    s.analysis.newmark.newton.tolerance = 1e-300;
    s.analysis.newmark.max_halvings = 2;
    let message = app::run(&s).unwrap_err().to_string();
    println!("{message}");
    assert!(message.contains("Newton failed at t = "), "{message}");
    assert!(message.contains("no convergence in 1 iterations"), "{message}");
}

#[test]
fn an_unstable_step_is_an_error_not_a_number() {
    // β = 0.01 with γ = 1/2 is stable only for ω h < 2.04; h = 0.1 s and ω2 ≈ 37.7 rad/s are not.
    let s = scenario("kobe");
    let model = Structure::bare(&s.building, 9.81).unwrap();
    let ground =
        GroundMotion::new("steps", 0.1, (0..400).map(|i| if i % 7 == 0 { 1.0 } else { 0.0 }).collect()).unwrap();
    let settings = NewmarkSettings { beta: 0.01, ..NewmarkSettings::default() };
    let mut rec = ResponseRecorder::new(Layout::of(&model, 2), 2, None);
    let err = Newmark::new(settings).integrate(&mut model.clone(), &ground, 1, &mut rec).unwrap_err();
    println!("{err}");
    assert!(matches!(err, IntegrationError::Diverged { .. }), "{err:?}");
}

#[test]
fn reference_integrators_agree_with_the_independent_references() {
    for name in ["elcentro", "kobe"] {
        // Library exact (linear) and Dop853 (nonlinear) integrators against tests/common.
        let mut s = scenario(name);
        s.analysis.equations = Equations::Linear;
        s.analysis.integrator = IntegratorName::Exact;
        let exact = app::run(&s).unwrap().records.remove(0);
        let ag = app::load_records(&s).unwrap().remove(0);
        let n = (exact.dt_s / exact.step_s).round() as usize;
        let ab = common::paper_absorbers(common::MU1, common::MU2);
        let ctrl = common::exact_linear(&common::linear_tmd_system(&ab), ag.samples_m_s2(), ag.dt_s(), n);
        let bare = common::exact_linear(&common::bare_system(), ag.samples_m_s2(), ag.dt_s(), n);
        let j1_ref = common::peak(ctrl.iter().map(|q| q[1])) / common::peak(bare.iter().map(|q| q[1]));
        println!("{name}: library exact J1 {:.9} vs tests/common {:.9}", exact.performance.j1, j1_ref);
        assert!((exact.performance.j1 / j1_ref - 1.0).abs() < 1e-8);
    }
}

#[test]
fn library_dop853_agrees_with_the_hand_coded_reference() {
    let mut s = scenario("elcentro");
    s.analysis.integrator = IntegratorName::Dopri;
    let r = app::run(&s).unwrap().records.remove(0);
    let ag = app::load_records(&s).unwrap().remove(0);
    let ab = common::paper_absorbers(common::MU1, common::MU2);
    let (x2_ref, _) = common::nonlinear_reference_x2(ab, ag.samples_m_s2(), ag.dt_s(), 1e-11);
    let x2: Vec<f64> = r.history.q.chunks(r.history.dof_count).map(|q| q[1]).collect();
    let err = x2.iter().zip(&x2_ref).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    println!("library Dop853 vs tests/common Dop853: max |x2 difference| = {err:.2e} m");
    // Both at rtol 1e-10..1e-11: agreement to 1e-8 of the peak is well inside either tolerance.
    assert!(err < 1e-8 * common::peak(x2_ref.iter().copied()), "{err}");
}

#[test]
fn a_failed_step_is_retried_with_sub_steps_and_the_run_completes() {
    // One Newton iteration against a 1e-12 tolerance: under three times Kobe some full steps
    // cannot converge, their halves can (OpenSees-style sub-stepping).
    let mut s = scenario("kobe");
    s.records[0].scale = 3.0;
    // At the starting step alone: the step control's finer runs converge without retries.
    s.analysis.error_estimate = false;
    let reference = app::run(&s).unwrap().records.remove(0);
    s.analysis.newmark.newton.max_iterations = 1;
    s.analysis.newmark.newton.tolerance = 1e-12;
    let retried = app::run(&s).unwrap().records.remove(0);
    println!(
        "{} steps retried; J1 {:.6} against {:.6}",
        retried.stats.retried_steps, retried.performance.j1, reference.performance.j1
    );
    assert!(retried.stats.retried_steps > 0);
    assert_eq!(reference.stats.retried_steps, 0);
    assert!((retried.performance.j1 / reference.performance.j1 - 1.0).abs() < 1e-3);
}

/// A model that records every state committed to it, and otherwise is `inner`.
struct Committing {
    inner: Structure,
    committed: Vec<Vec<f64>>,
}

impl Model for Committing {
    fn dof_count(&self) -> usize {
        self.inner.dof_count()
    }
    fn commit(&mut self, s: StateRef) {
        self.committed.push(s.q.to_vec());
    }
    fn residual(&self, s: StateRef, a_g: f64, r: &mut [f64]) {
        self.inner.residual(s, a_g, r)
    }
    fn tangent(&self, s: StateRef, a_g: f64, w: TangentWeights, k: &mut DMatrix<f64>) {
        self.inner.tangent(s, a_g, w, k)
    }
    fn influence(&self, q: &[f64], b: &mut [f64]) {
        self.inner.influence(q, b)
    }
    fn kinetic_energy(&self, q: &[f64], v: &[f64]) -> f64 {
        self.inner.kinetic_energy(q, v)
    }
    fn potential_energy(&self, q: &[f64]) -> f64 {
        self.inner.potential_energy(q)
    }
    fn dissipation_power(&self, q: &[f64], v: &[f64]) -> f64 {
        self.inner.dissipation_power(q, v)
    }
}

/// The displacements of every committed step a recorder sees (after the initial state).
#[derive(Default)]
struct Steps(Vec<Vec<f64>>);

impl Recorder for Steps {
    fn commit(&mut self, t_s: f64, _a_g: f64, s: StateRef) {
        if t_s > 0.0 {
            self.0.push(s.q.to_vec());
        }
    }
}

#[test]
fn the_driver_commits_every_converged_step_to_the_model() {
    // Each converged step, and each converged half of a halved one, is committed to the model
    // with the state it converged to: a run of n steps without halvings commits n states, the
    // recorder's; each halving adds one.
    let s = scenario("kobe");
    let ground = sine_pulse();
    let n = 4;
    let steps = ground.step_count(n);
    let mut model = Committing { inner: paper_structure(&s, Equations::Nonlinear), committed: Vec::new() };
    let mut seen = Steps::default();
    let stats = Newmark::new(NewmarkSettings::default()).integrate(&mut model, &ground, n, &mut seen).unwrap();
    assert_eq!(stats.retried_steps, 0);
    assert_eq!(model.committed.len(), steps);
    assert_eq!(model.committed, seen.0);
    // One iteration against a 1e-12 tolerance under three times Kobe: some full steps cannot
    // converge, their halves can (as in the test above).
    let mut settings = NewmarkSettings::default();
    settings.newton.max_iterations = 1;
    settings.newton.tolerance = 1e-12;
    let kobe = app::load_records(&s).unwrap().remove(0).scaled(3.0);
    let counting = common::Counting { ground: &kobe, halvings: Default::default() };
    let mut model = Committing { inner: paper_structure(&s, Equations::Nonlinear), committed: Vec::new() };
    let n = app::substeps(&model.inner, kobe.dt_s(), None);
    let mut seen = Steps::default();
    let stats = Newmark::new(settings).integrate(&mut model, &counting, n, &mut seen).unwrap();
    let (steps, halvings) = (kobe.step_count(n), counting.halvings.into_inner());
    assert!(stats.retried_steps > 0 && halvings > 0, "{stats:?}");
    // A halving replaces one step by two converged halves: one more commit each.
    assert_eq!(model.committed.len(), steps + halvings);
    // The recorder's states are among the committed ones, in order (a halved step's second
    // half ends where the step does).
    let mut rest = model.committed.iter();
    for q in &seen.0 {
        assert!(rest.any(|c| c == q), "a recorded state was never committed");
    }
}
