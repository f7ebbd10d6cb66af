//! Designs stepped in lockstep lanes: every lane's peaks equal its design run alone (the path a
//! single `seismic run` takes) bit for bit, nonlinear and linear, full and partial lane groups;
//! a lane whose step fails stops without stopping the others and its design runs alone (with
//! step halving); the J1 evaluator's batched samples equal its one-at-a-time samples; and the
//! fixed-size path agrees with the general driver (a separate implementation) to rounding. The
//! lane loops' AVX2 copies and default-build copies give the same bits, and where the CPU has
//! AVX-512 its eight lanes do what one design alone does.

mod common;
#[path = "common/designs.rs"]
mod designs;

use std::path::Path;

use designs::design;

use seismic::app::{self, J1Evaluator};
use seismic::frf::FrequencyResponse;
use seismic::lanes;
use seismic::metrics::{Layout, Peaks, ResponseRecorder};
use seismic::model::{Absorber, Building, Device, Equations, LinearSystem, Model, Structure};
use seismic::record::GroundMotion;
use seismic::scenario::{AnalysisSettings, Scenario};
use seismic::solver::Newmark;

fn scenario(name: &str) -> Scenario {
    Scenario::load(Path::new(&format!("scenarios/{name}.toml"))).unwrap()
}

fn structures(s: &Scenario, scales: &[f64], equations: Equations) -> Vec<Structure> {
    scales.iter().map(|&k| Structure::new(&s.building, design(s, k), equations, 9.81).unwrap()).collect()
}

/// Peaks of `model` run alone, as `seismic run` steps it.
fn alone(model: &Structure, ground: &GroundMotion, n: usize, a: &AnalysisSettings) -> Result<Peaks, String> {
    let mut rec = ResponseRecorder::new(Layout::of(model, a.response_floor), model.dof_count(), None);
    app::simulate(model, ground, n, a, &mut rec).map_err(|e| e.to_string())?;
    Ok(rec.finish().0)
}

#[test]
fn every_lane_equals_its_design_run_alone() {
    for (name, equations) in
        [("kobe", Equations::Nonlinear), ("elcentro", Equations::Nonlinear), ("kobe", Equations::Linear)]
    {
        let s = scenario(name);
        let ground = app::load_records(&s).unwrap().remove(0);
        let mut a = s.analysis.clone();
        a.equations = equations;
        // Four lanes, then three (the fourth lane idle); where the CPU has AVX-512, eight and
        // six in its eight lanes too.
        let mut sets = vec![&[1.0, 1.1, 1.25, 1.5][..], &[0.8, 1.3, 2.0][..]];
        if lanes::width() == 8 {
            sets.extend([&[0.5, 0.7, 0.9, 1.0, 1.1, 1.25, 1.5, 2.2][..], &[0.6, 0.8, 1.05, 1.3, 1.7, 2.0][..]]);
        } else {
            println!("no AVX-512: the eight-lane copy is not tested here");
        }
        for scales in sets {
            let models = structures(&s, scales, equations);
            let n = app::substeps(&models[0], ground.dt_s(), None);
            let refs: Vec<&Structure> = models.iter().collect();
            let lanes = app::simulate_lanes(&refs, &ground, n, &a).unwrap().expect("the lane path applies");
            assert_eq!(lanes.len(), scales.len());
            // The default-build copy of the kernel (where this CPU runs the AVX2 one) gives the
            // same bits; it has four lanes.
            if scales.len() <= 4 {
                let portable = lanes::portable(|| {
                    assert!(!lanes::avx2(), "portable() turns the AVX2 copies off");
                    app::simulate_lanes(&refs, &ground, n, &a)
                })
                .unwrap()
                .unwrap();
                assert_eq!(portable, lanes, "{name} {equations:?} {scales:?}: portable and AVX2 copies");
            }
            for (model, lane) in models.iter().zip(&lanes) {
                let single = alone(model, &ground, n, &a).unwrap();
                assert_eq!(lane.as_ref(), Some(&single), "{name} {equations:?} {scales:?}");
                // One design's default-build copy too.
                let portable = lanes::portable(|| alone(model, &ground, n, &a)).unwrap();
                assert_eq!(portable, single, "{name} {equations:?} {scales:?}: one design, portable and AVX2 copies");
            }
        }
    }
}

#[test]
fn a_lane_that_fails_stops_alone_and_its_design_runs_alone_with_halved_steps() {
    // One Newton iteration against a 1e-12 tolerance under Kobe: the heavier designs' steps
    // cannot all converge whole (alone they are halved), the lighter ones' can.
    let s = scenario("kobe");
    let ground = app::load_records(&s).unwrap().remove(0);
    let mut a = s.analysis.clone();
    a.newmark.newton.max_iterations = 1;
    a.newmark.newton.tolerance = 1e-12;
    // Four lanes, and where the CPU has AVX-512 eight.
    let mut sets = vec![&[0.05, 0.3, 1.0, 3.0][..]];
    if lanes::width() == 8 {
        sets.push(&[0.05, 0.1, 0.3, 0.6, 1.0, 1.5, 2.0, 3.0]);
    }
    for scales in sets {
        let models = structures(&s, scales, Equations::Nonlinear);
        let n = app::substeps(&models[0], ground.dt_s(), None);
        let refs: Vec<&Structure> = models.iter().collect();
        let lanes = app::simulate_lanes(&refs, &ground, n, &a).unwrap().unwrap();
        let stopped = lanes.iter().filter(|l| l.is_none()).count();
        println!("{stopped} of {} lanes stopped", lanes.len());
        assert!(
            stopped >= 1 && stopped < lanes.len(),
            "want a mix of stopped and finished lanes, got {stopped} stopped"
        );
        // The heavier designs, in the upper half of eight lanes, stop: every lane's failure is kept.
        assert!(lanes.len() < 8 || lanes[4..].iter().all(Option::is_none), "{lanes:?}");
        for (model, lane) in models.iter().zip(&lanes) {
            let single = alone(model, &ground, n, &a);
            match lane {
                Some(peaks) => assert_eq!(Ok(peaks), single.as_ref()),
                None => {
                    // Alone, the design halves its failed steps and finishes.
                    let mut rec = ResponseRecorder::new(Layout::of(model, 2), model.dof_count(), None);
                    let stats = app::simulate(model, &ground, n, &a, &mut rec).unwrap();
                    assert!(stats.retried_steps > 0, "{stats:?}");
                }
            }
        }
    }
}

#[test]
fn batched_samples_equal_one_at_a_time_samples() {
    let s = scenario("kobe");
    let records = app::load_records(&s).unwrap();
    let bare = Structure::bare(&s.building, 9.81).unwrap();
    let designs: Vec<Vec<Absorber>> = [0.05, 0.3, 1.0, 1.2, 1.7, 3.0].iter().map(|&k| design(&s, k)).collect();
    // The scenario's settings, then ones under which some lanes stop (as in the test above).
    let mut failing = s.analysis.clone();
    failing.newmark.newton.max_iterations = 1;
    failing.newmark.newton.tolerance = 1e-12;
    // HHT-α's weighted residual in lanes too.
    let mut hht = s.analysis.clone();
    (hht.integrator, hht.alpha) = (seismic::scenario::IntegratorName::Hht, -0.1);
    for a in [&s.analysis, &failing, &hht] {
        let batched = J1Evaluator::new(&bare, &records, a).evaluate_all(&designs, 0);
        let single = J1Evaluator::new(&bare, &records, a);
        for (d, b) in designs.iter().zip(&batched) {
            let one = single.evaluate(d, 0).unwrap();
            assert_eq!(b.as_ref().unwrap(), &one);
        }
    }
}

#[test]
fn the_fixed_size_path_agrees_with_the_general_driver() {
    // Same equations and rule, separate code: dense pivoted elimination and Vec state against
    // the fixed-size unpivoted one; they differ by rounding only.
    let s = scenario("elcentro");
    let ground = app::load_records(&s).unwrap().remove(0);
    for equations in [Equations::Nonlinear, Equations::Linear] {
        let model = &structures(&s, &[1.0], equations)[0];
        let mut a = s.analysis.clone();
        a.equations = equations;
        let n = app::substeps(model, ground.dt_s(), None);
        let fixed = alone(model, &ground, n, &a).unwrap();
        let mut rec = ResponseRecorder::new(Layout::of(model, 2), model.dof_count(), None);
        Newmark::new(a.newmark).integrate(&mut model.clone(), &ground, n, &mut rec).unwrap();
        let general = rec.finish().0;
        for (x, y) in fixed.displacement.iter().zip(&general.displacement) {
            assert!((x / y - 1.0).abs() < 1e-9, "{equations:?}: {x} against {y}");
        }
    }
}

#[test]
fn hht_and_generalised_alpha_take_the_fixed_size_path_and_agree_with_the_general_driver() {
    // The weighted residual of HHT-α and generalised-α on the fixed-size path (what `seismic
    // run` takes) against the general driver's (dense storage, its own rule code), on the
    // nonlinear paper model under Kobe (the pendulum goes over the top) and the linear one.
    let s = scenario("kobe");
    let ground = app::load_records(&s).unwrap().remove(0);
    let rules = [
        (seismic::scenario::IntegratorName::Hht, seismic::solver::hht(-0.1)),
        (seismic::scenario::IntegratorName::GeneralizedAlpha, seismic::solver::generalized_alpha(0.8)),
    ];
    for equations in [Equations::Nonlinear, Equations::Linear] {
        let model = &structures(&s, &[1.0], equations)[0];
        let n = app::substeps(model, ground.dt_s(), None);
        for (integrator, rule) in rules {
            let mut a = s.analysis.clone();
            (a.equations, a.integrator, a.alpha, a.rho_inf) = (equations, integrator, -0.1, 0.8);
            let driver = a.newmark.driver();
            let mut packed = seismic::model::Packed::<f64, 4>::new(&[model]).unwrap();
            let mut rec = ResponseRecorder::new(Layout::of(model, 2), 4, None);
            let outcome =
                seismic::solver::lockstep::integrate(&mut packed, &rule, &driver, &ground, n, &mut rec).unwrap();
            assert!(outcome.failures[0].is_none(), "{:?}", outcome.failures);
            let fixed = rec.finish().0;
            let mut rec = ResponseRecorder::new(Layout::of(model, 2), model.dof_count(), None);
            let general_stats =
                seismic::solver::transient::integrate(&mut model.clone(), &rule, &driver, &ground, n, &mut rec)
                    .unwrap();
            let general = rec.finish().0;
            for (x, y) in fixed.displacement.iter().zip(&general.displacement) {
                assert!((x / y - 1.0).abs() < 1e-9, "{equations:?} {}: {x} against {y}", rule.name);
            }
            assert_eq!(outcome.stats, general_stats, "{equations:?} {}", rule.name);
            // What `seismic run` takes for this integrator: the fixed-size path, bit for bit; and
            // a sweep's lanes, two designs at once, each bit for bit its run alone.
            assert_eq!(alone(model, &ground, n, &a).unwrap(), fixed, "{equations:?} {}", rule.name);
            let lanes = app::simulate_lanes(&[model, model], &ground, n, &a).unwrap().expect("the rule takes lanes");
            assert_eq!(lanes, vec![Some(fixed.clone()), Some(fixed)], "{equations:?} {}", rule.name);
        }
    }
    // Halved steps (one Newton iteration against 1e-12 under three times Kobe): the sub-steps'
    // excitation and weighted states. With one iteration allowed every converged solve takes
    // exactly one and each halving turns one solve into two, on either path: iterations = steps
    // + halvings. Which steps converge in one iteration is decided at the margin by rounding,
    // which differs between the paths (pivoted dense against condensed elimination), so the
    // two may halve a step or two apart; their peaks agree to the truncation error of a step.
    // (Shifted away from zero, as in the test of Newmark's counts below: a step at rest solves in
    // no iteration.)
    let kobe =
        GroundMotion::new("shifted", ground.dt_s(), ground.samples_m_s2().iter().map(|a| 3.0 * a + 0.5).collect())
            .unwrap();
    let model = &structures(&s, &[1.0], Equations::Nonlinear)[0];
    let n = app::substeps(model, kobe.dt_s(), None);
    for (_, rule) in rules {
        let mut driver = s.analysis.newmark.driver();
        (driver.newton.max_iterations, driver.newton.tolerance) = (1, 1e-12);
        let mut packed = seismic::model::Packed::<f64, 4>::new(&[model]).unwrap();
        let counting = common::Counting { ground: &kobe, halvings: Default::default() };
        let mut rec = ResponseRecorder::new(Layout::of(model, 2), 4, None);
        let outcome =
            seismic::solver::lockstep::integrate(&mut packed, &rule, &driver, &counting, n, &mut rec).unwrap();
        assert!(outcome.failures[0].is_none(), "{:?}", outcome.failures);
        let (fixed, fixed_halvings) = (rec.finish().0, counting.halvings.into_inner());
        let counting = common::Counting { ground: &kobe, halvings: Default::default() };
        let mut rec = ResponseRecorder::new(Layout::of(model, 2), model.dof_count(), None);
        let general_stats =
            seismic::solver::transient::integrate(&mut model.clone(), &rule, &driver, &counting, n, &mut rec).unwrap();
        let (general, general_halvings) = (rec.finish().0, counting.halvings.into_inner());
        for (stats, halvings) in [(outcome.stats, fixed_halvings), (general_stats, general_halvings)] {
            assert!(stats.retried_steps > 0, "{}: {stats:?}", rule.name);
            assert_eq!(stats.newton_iterations, stats.steps + halvings, "{}: {stats:?}", rule.name);
        }
        for (x, y) in fixed.displacement.iter().zip(&general.displacement) {
            assert!((x / y - 1.0).abs() < 1e-6, "{} halved: {x} against {y}", rule.name);
        }
    }
}

/// A liquid column on floor 2 of `s`'s building with head-loss coefficient `head_loss` (0 makes
/// it linear under the nonlinear equations).
fn liquid_column(s: &Scenario, head_loss: f64) -> Structure {
    let column = seismic::model::LiquidColumn {
        floor: 2,
        length_m: 2.0,
        horizontal_length_m: 1.5,
        area_m2: 1e-4,
        density_kg_m3: 1000.0,
        head_loss,
        linearisation_velocity_m_s: 0.1,
    };
    Structure::new(&s.building, vec![Absorber::new(column)], Equations::Nonlinear, 9.81).unwrap()
}

/// The paper's design with a liquid column of head-loss coefficient `head_loss` added on floor
/// 2 (nonlinear unless it is 0).
fn paper_and_liquid_column(s: &Scenario, head_loss: f64) -> Structure {
    let mut absorbers = design(s, 1.0);
    absorbers.extend(liquid_column(s, head_loss).absorbers().iter().copied());
    Structure::new(&s.building, absorbers, Equations::Nonlinear, 9.81).unwrap()
}

#[test]
fn a_nonlinear_device_changes_only_its_own_row_and_column_of_the_tangent() {
    // What lets the fixed-size path keep the rest of the tangent per step size: every entry
    // outside the nonlinear device's row and column is the same at two unlike states.
    let s = scenario("kobe");
    let paper = structures(&s, &[1.0], Equations::Nonlinear).remove(0);
    let column = liquid_column(&s, 20.0);
    let weights = seismic::model::TangentWeights { stiffness: 1.0, damping: 2e3, mass: 4e6 };
    let tangent_at = |model: &Structure, q: &[f64], v: &[f64], a: &[f64]| {
        let packed = seismic::model::Packed::<f64, 4>::new(&[model]).unwrap();
        let (mut r, mut k) = ([0.0; 4], [[0.0; 4]; 4]);
        packed.evaluate(seismic::model::StateRef { q, v, a }, 0.3, &mut r, Some((weights, &mut k)));
        (packed.varying_dof(), k)
    };
    // The liquid column alone has three DOFs; the paper's spring-mass beside it makes four.
    let spring = design(&s, 1.0).into_iter().find(|d| d.device().kind() == "spring-mass").unwrap();
    let column = Structure::new(&s.building, vec![column.absorbers()[0], spring], Equations::Nonlinear, 9.81).unwrap();
    let (q, v, a) = ([-0.03, 0.05, -1.2, 0.02], [-0.4, 0.3, -2.5, 0.1], [-2.0, 0.5, 4.0, -1.0]);
    for (model, own) in [(&paper, 2), (&column, 2)] {
        let (varying, k1) =
            tangent_at(model, &[0.01, 0.02, 0.4, -0.01], &[0.1, -0.2, 1.5, 0.3], &[1.0, 2.0, -3.0, 0.5]);
        let (_, k2) = tangent_at(model, &q, &v, &a);
        assert_eq!(varying, Some(own));
        let mut changed = 0;
        for j in 0..4 {
            for i in 0..4 {
                if i == own || j == own {
                    changed += usize::from(k1[j][i] != k2[j][i]);
                } else {
                    assert_eq!(k1[j][i].to_bits(), k2[j][i].to_bits(), "entry ({i}, {j})");
                }
            }
        }
        assert!(changed > 0, "the device's own entries did not change: the states are alike");
        // The varying row and column alone, over a tangent of NaN: the same bits as the whole
        // evaluation's at the second state.
        let packed = seismic::model::Packed::<f64, 4>::new(&[model]).unwrap();
        let (mut r, mut k, mut whole_r) = ([0.0; 4], [[f64::NAN; 4]; 4], [0.0; 4]);
        packed.evaluate_varying(seismic::model::StateRef { q: &q, v: &v, a: &a }, 0.3, &mut r, weights, &mut k, own);
        packed.evaluate(seismic::model::StateRef { q: &q, v: &v, a: &a }, 0.3, &mut whole_r, None);
        assert_eq!(r.map(f64::to_bits), whole_r.map(f64::to_bits));
        for i in 0..4 {
            assert_eq!(k[own][i].to_bits(), k2[own][i].to_bits(), "entry ({i}, {own})");
            assert_eq!(k[i][own].to_bits(), k2[i][own].to_bits(), "entry ({own}, {i})");
        }
    }
}

/// Counters and peaks of `model`'s run on the fixed-size path at `N` DOFs.
fn fixed_path<const N: usize>(
    model: &Structure,
    ground: &GroundMotion,
    n: usize,
    settings: &seismic::solver::NewmarkSettings,
) -> (seismic::solver::IntegrationStats, Peaks) {
    let mut packed = seismic::model::Packed::<f64, N>::new(&[model]).unwrap();
    let mut rec = ResponseRecorder::new(Layout::of(model, 2), N, None);
    let outcome =
        seismic::solver::lockstep::integrate(&mut packed, &settings.rule(), &settings.driver(), ground, n, &mut rec)
            .unwrap();
    assert!(outcome.failures[0].is_none(), "{:?}", outcome.failures);
    (outcome.stats, rec.finish().0)
}

#[test]
fn condensed_and_whole_tangents_agree_with_the_general_driver() {
    // One nonlinear device: the fixed-size path condenses the tangent onto its DOF (the paper's
    // pendulum, which goes over the top under Kobe; a liquid column with head loss). Two: it
    // eliminates the tangent whole. Against the general driver, separate code.
    let s = scenario("kobe");
    let ground = app::load_records(&s).unwrap().remove(0);
    let paper = structures(&s, &[1.0], Equations::Nonlinear).remove(0);
    let column = liquid_column(&s, 20.0);
    let both = paper_and_liquid_column(&s, 20.0);
    assert_eq!(seismic::model::Packed::<f64, 4>::new(&[&paper]).unwrap().varying_dof(), Some(2));
    assert_eq!(seismic::model::Packed::<f64, 3>::new(&[&column]).unwrap().varying_dof(), Some(2));
    assert_eq!(seismic::model::Packed::<f64, 5>::new(&[&both]).unwrap().varying_dof(), None);
    let settings = &s.analysis.newmark;
    for model in [&paper, &column, &both] {
        let n = app::substeps(model, ground.dt_s(), None);
        let (fixed_stats, fixed) = match model.dof_count() {
            3 => fixed_path::<3>(model, &ground, n, settings),
            4 => fixed_path::<4>(model, &ground, n, settings),
            _ => fixed_path::<5>(model, &ground, n, settings),
        };
        let mut rec = ResponseRecorder::new(Layout::of(model, 2), model.dof_count(), None);
        let general_stats = Newmark::new(*settings).integrate(&mut model.clone(), &ground, n, &mut rec).unwrap();
        let general = rec.finish().0;
        for (x, y) in fixed.displacement.iter().zip(&general.displacement) {
            assert!((x / y - 1.0).abs() < 1e-9, "{} DOFs: {x} against {y}", model.dof_count());
        }
        // A tangent that is not the iterate's (a stale entry) would still converge, in more
        // iterations: the counts are the general driver's.
        assert_eq!(fixed_stats, general_stats, "{} DOFs", model.dof_count());
    }
}

#[test]
fn designs_whose_devices_differ_in_linearity_do_not_share_lanes() {
    // Both models are nonlinear (the pendulum), but one liquid column is linear (no head loss)
    // and the other not: condensed onto the pendulum alone, the second's column would keep a
    // stale tangent entry.
    let s = scenario("kobe");
    let (linear_column, nonlinear_column) = (paper_and_liquid_column(&s, 0.0), paper_and_liquid_column(&s, 20.0));
    assert_apart_in_lanes(&s, &linear_column, &nonlinear_column);
}

#[test]
fn designs_unlike_in_linearity_do_not_share_lanes() {
    // The linear design's factors are formed once a run; a nonlinear lane must not reuse them.
    let s = scenario("kobe");
    let (linear, nonlinear) = (liquid_column(&s, 0.0), liquid_column(&s, 20.0));
    assert!(linear.is_linear() && !nonlinear.is_linear());
    assert_apart_in_lanes(&s, &linear, &nonlinear);
}

/// `a` and `b` are not packed into lanes together under `s`'s first record, and the J1
/// evaluator's batch gives each what it gives the design alone.
fn assert_apart_in_lanes(s: &Scenario, a: &Structure, b: &Structure) {
    let ground = app::load_records(s).unwrap().remove(0);
    let n = app::substeps(a, ground.dt_s(), None);
    let lanes = app::simulate_lanes(&[a, b], &ground, n, &s.analysis).unwrap();
    assert!(lanes.is_none(), "the two designs were packed into lanes");
    let records = vec![ground];
    let bare = Structure::bare(&s.building, 9.81).unwrap();
    let evaluator = J1Evaluator::new(&bare, &records, &s.analysis);
    let designs: Vec<Vec<Absorber>> = [a, b].iter().map(|m| m.absorbers().to_vec()).collect();
    for (d, batched) in designs.iter().zip(evaluator.evaluate_all(&designs, 0)) {
        assert_eq!(batched.unwrap(), evaluator.evaluate(d, 0).unwrap());
    }
}

#[test]
fn newton_iterations_count_the_converged_solves_on_both_paths() {
    // With one iteration allowed every converged solve takes exactly one, and each halving
    // turns one solve into two: iterations = steps + halvings (steps at rest solve in none,
    // hence the shifted record, which starts away from zero). Failed attempts do not count.
    let s = scenario("kobe");
    let ground = app::load_records(&s).unwrap().remove(0);
    let shifted =
        GroundMotion::new("shifted", ground.dt_s(), ground.samples_m_s2().iter().map(|a| a + 0.5).collect()).unwrap();
    let mut settings = s.analysis.newmark;
    settings.newton.max_iterations = 1;
    settings.newton.tolerance = 1e-12;
    let model = &structures(&s, &[1.0], Equations::Nonlinear)[0];
    let n = app::substeps(model, ground.dt_s(), None);
    let mut packed = seismic::model::Packed::<f64, 4>::new(&[model]).unwrap();
    let counting = common::Counting { ground: &shifted, halvings: Default::default() };
    let mut rec = ResponseRecorder::new(Layout::of(model, 2), 4, None);
    let outcome =
        seismic::solver::lockstep::integrate(&mut packed, &settings.rule(), &settings.driver(), &counting, n, &mut rec)
            .unwrap();
    assert!(outcome.failures[0].is_none());
    let fixed = (outcome.stats, counting.halvings.into_inner());
    let counting = common::Counting { ground: &shifted, halvings: Default::default() };
    let general = Newmark::new(settings).integrate(&mut model.clone(), &counting, n, &mut rec).unwrap();
    for (stats, halvings) in [fixed, (general, counting.halvings.into_inner())] {
        println!("{stats:?}, {halvings} halvings");
        assert!(stats.retried_steps > 0);
        assert_eq!(stats.newton_iterations, stats.steps + halvings, "{stats:?}");
    }
}

/// The AVX2 copies are what runs where the CPU has AVX2, and eight lanes where it has
/// AVX-512F (so that the comparisons with the default-build copies below and above compare two
/// different codes there, and the eight-lane cases above run).
#[test]
fn the_avx_copies_run_where_the_cpu_has_them() {
    #[cfg(target_arch = "x86_64")]
    {
        assert_eq!(lanes::avx2(), std::is_x86_feature_detected!("avx2"));
        let avx512 = lanes::avx2() && std::is_x86_feature_detected!("avx512f");
        assert_eq!(lanes::avx512(), avx512);
        assert_eq!(lanes::width(), if avx512 { 8 } else { 4 });
    }
    // CI sets SEISMIC_REQUIRE_AVX512=1 where /proc/cpuinfo lists avx512f: there the eight-lane
    // tests must not be skipped.
    if std::env::var("SEISMIC_REQUIRE_AVX512").is_ok_and(|v| v == "1") {
        assert_eq!(lanes::width(), 8, "SEISMIC_REQUIRE_AVX512=1, but the eight AVX-512 lanes are off");
    }
    assert!(!lanes::portable(lanes::avx2));
    assert!(!lanes::portable(lanes::avx512));
    assert_eq!(lanes::portable(lanes::width), 4);
    // A panic inside portable() leaves the thread's setting as it was.
    let before = lanes::avx2();
    assert!(std::panic::catch_unwind(|| lanes::portable(|| panic!("inside"))).is_err());
    assert_eq!(lanes::avx2(), before);
}

/// Frequency responses of bare chain buildings of one to five floors and of the paper's
/// building with absorbers: every retained size the lane loop is compiled for (one to three
/// DOFs, and the general one).
fn responses(s: &Scenario) -> Vec<FrequencyResponse> {
    let mut out: Vec<FrequencyResponse> = (1..=5)
        .map(|n| {
            let b = Building::new(vec![2.0; n], vec![900.0 + 50.0 * n as f64; n], vec![0.02; n]).unwrap();
            FrequencyResponse::new(LinearSystem::at_rest(&Structure::bare(&b, 9.81).unwrap()), 0)
        })
        .collect();
    for model in structures(s, &[1.0, 1.7], Equations::Linear) {
        out.push(FrequencyResponse::new(LinearSystem::at_rest(&model), 1));
    }
    out
}

/// A response curve evaluated four frequencies at a time equals the frequencies one at a time,
/// bit for bit, on both copies of the lane loop (AVX2 where the CPU has it, and the default
/// build's); 0 Hz and a count that leaves a partial group included.
#[test]
fn a_curve_in_lanes_equals_its_points_one_at_a_time() {
    for mut frf in responses(&scenario("kobe")) {
        let freqs: Vec<f64> = (0..203).map(|i| 0.05 * i as f64).collect();
        let one: Vec<u64> = freqs.iter().map(|&f| frf.amplitude_ratio(f).to_bits()).collect();
        let curve: Vec<u64> = frf.curve(&freqs).iter().map(|x| x.to_bits()).collect();
        let portable: Vec<u64> = lanes::portable(|| frf.curve(&freqs)).iter().map(|x| x.to_bits()).collect();
        assert_eq!(curve, one);
        assert_eq!(portable, one);
    }
}

/// Peaks of several bands searched together equal each band searched alone (bands with one
/// maximum, several, and maxima at a band's ends), bit for bit.
#[test]
fn bands_searched_together_equal_each_band_alone() {
    let bands = [(0.5, 1.0), (1.0, 4.0), (2.0, 2.3), (3.0, 9.0), (0.2, 12.0), (6.0, 6.5)];
    for mut frf in responses(&scenario("kobe")) {
        let together = frf.band_peaks(&bands, 40);
        for (&(lo, hi), p) in bands.iter().zip(&together) {
            let alone = frf.band_peak(lo, hi, 40);
            assert_eq!(p.frequency_hz.to_bits(), alone.frequency_hz.to_bits(), "{lo}-{hi} Hz");
            assert_eq!(p.amplitude.to_bits(), alone.amplitude.to_bits(), "{lo}-{hi} Hz");
        }
    }
}

/// scenarios/yielding.toml (bilinear storeys, P-Delta, Rayleigh damping, a TMD), or the same
/// building with Bouc-Wen storeys, and the first 8 s of its record (the strong shaking, where
/// the storeys yield).
fn yielding(model: &str) -> (Scenario, GroundMotion) {
    let path = Path::new("scenarios/yielding.toml");
    let text = std::fs::read_to_string(path).unwrap().replace("model = \"bilinear\"", &format!("model = \"{model}\""));
    let s = Scenario::parse(&text, path).unwrap();
    let whole = app::load_records(&s).unwrap().remove(0);
    let samples = (8.0 / whole.dt_s()) as usize;
    let ground = GroundMotion::new("elcentro_x2_8s", whole.dt_s(), whole.samples_m_s2()[..samples].to_vec()).unwrap();
    (s, ground)
}

#[test]
fn yielding_storeys_take_the_fixed_size_path_and_agree_with_the_general_driver() {
    use seismic::metrics::StoreyRecorder;
    for law in ["bilinear", "bouc-wen"] {
        let (s, ground) = yielding(law);
        let model = &structures(&s, &[1.0], Equations::Nonlinear)[0];
        let packed = seismic::model::Packed::<f64, 4>::new(&[model]).unwrap();
        assert!(packed.only_storeys_vary() && !packed.is_linear() && packed.storeys().count() == 3, "{law}");
        let n = app::substeps(model, ground.dt_s(), s.analysis.step_s);
        let mut fixed = (ResponseRecorder::new(Layout::of(model, 3), 4, None), StoreyRecorder::new(model, None));
        let fixed_stats = app::simulate(model, &ground, n, &s.analysis, &mut fixed).unwrap();
        let mut general = (ResponseRecorder::new(Layout::of(model, 3), 4, None), StoreyRecorder::new(model, None));
        let general_stats =
            Newmark::new(s.analysis.newmark).integrate(&mut model.clone(), &ground, n, &mut general).unwrap();
        // The same Newton iterations; the answers differ by the eliminations' rounding only.
        assert_eq!(fixed_stats, general_stats, "{law}");
        let (fixed_peaks, general_peaks) = (fixed.0.finish().0, general.0.finish().0);
        for (x, y) in fixed_peaks.displacement.iter().zip(&general_peaks.displacement) {
            assert!((x / y - 1.0).abs() < 1e-9, "{law}: {x} against {y}");
        }
        let (fixed_storeys, general_storeys) = (fixed.1.finish().0, general.1.finish().0);
        for (f, g) in fixed_storeys.iter().zip(&general_storeys) {
            assert!(f.ductility.unwrap() > 1.0, "{law} storey {}: it yields", f.storey);
            for (x, y, what) in [
                (f.peak_drift_m, g.peak_drift_m, "peak drift"),
                (f.peak_shear_n, g.peak_shear_n, "peak shear"),
                (f.hysteretic_energy_j, g.hysteretic_energy_j, "work"),
            ] {
                assert!((x / y - 1.0).abs() < 1e-9, "{law} storey {} {what}: {x} against {y}", f.storey);
            }
            let scale = g.peak_drift_m;
            assert!(
                (f.residual_drift_m - g.residual_drift_m).abs() < 1e-9 * scale,
                "{law} storey {} residual",
                f.storey
            );
        }
    }
}

#[test]
fn yielding_designs_in_lanes_equal_each_design_run_alone() {
    for law in ["bilinear", "bouc-wen"] {
        let (s, ground) = yielding(law);
        // A full group of four (or eight where the CPU has AVX-512) and a partial one.
        let sets = match lanes::width() {
            8 => vec![&[0.4, 0.6, 0.8, 1.0, 1.2, 1.5, 2.0, 2.5][..], &[0.7, 1.2, 3.0][..]],
            _ => vec![&[1.0, 0.5, 1.5, 2.0][..], &[0.7, 1.2, 3.0][..]],
        };
        for scales in sets {
            let models = structures(&s, scales, Equations::Nonlinear);
            let refs: Vec<&Structure> = models.iter().collect();
            let n = app::substeps(&models[0], ground.dt_s(), s.analysis.step_s);
            let lanes = app::simulate_lanes(&refs, &ground, n, &s.analysis).unwrap().expect("the designs share lanes");
            for (model, lane) in models.iter().zip(&lanes) {
                let single = alone(model, &ground, n, &s.analysis).unwrap();
                assert_eq!(lane.as_ref(), Some(&single), "{law} {scales:?}");
            }
        }
    }
}

#[test]
fn yielding_storeys_under_hht_alpha_agree_with_the_general_driver() {
    // HHT-α evaluates the residual inside the step and commits the storeys at its end: the
    // fixed-size path against the general driver's own rule code, storey by storey.
    use seismic::metrics::StoreyRecorder;
    let (s, ground) = yielding("bilinear");
    let model = &structures(&s, &[1.0], Equations::Nonlinear)[0];
    let n = app::substeps(model, ground.dt_s(), s.analysis.step_s);
    let mut a = s.analysis.clone();
    (a.integrator, a.alpha) = (seismic::scenario::IntegratorName::Hht, -0.1);
    let mut fixed = (ResponseRecorder::new(Layout::of(model, 3), 4, None), StoreyRecorder::new(model, None));
    let fixed_stats = app::simulate(model, &ground, n, &a, &mut fixed).unwrap();
    let mut general = (ResponseRecorder::new(Layout::of(model, 3), 4, None), StoreyRecorder::new(model, None));
    let rule = seismic::solver::hht(-0.1);
    let general_stats =
        seismic::solver::transient::integrate(&mut model.clone(), &rule, &a.newmark.driver(), &ground, n, &mut general)
            .unwrap();
    assert_eq!(fixed_stats, general_stats);
    for (x, y) in fixed.0.finish().0.displacement.iter().zip(&general.0.finish().0.displacement) {
        assert!((x / y - 1.0).abs() < 1e-9, "{x} against {y}");
    }
    for (f, g) in fixed.1.finish().0.iter().zip(&general.1.finish().0) {
        assert!(f.ductility.unwrap() > 1.0, "storey {} yields", f.storey);
        assert!((f.hysteretic_energy_j / g.hysteretic_energy_j - 1.0).abs() < 1e-9, "storey {}", f.storey);
        assert!((f.residual_drift_m - g.residual_drift_m).abs() < 1e-9 * g.peak_drift_m, "storey {}", f.storey);
    }
}

#[test]
fn a_design_whose_storeys_collapse_stops_its_lane_while_the_others_go_on() {
    // scenarios/yielding.toml's building at its own strength and stronger, and one at a tenth
    // of it with no hardening: under P-Delta that one's storeys lose all stiffness once they
    // yield. Each design's own TMD (tuned to its own building); one layout.
    let (s, ground) = yielding("bilinear");
    let building = |strength: f64, post_yield_ratio: f64| {
        let path = Path::new("scenarios/yielding.toml");
        let text = std::fs::read_to_string(path)
            .unwrap()
            .replace(
                "yield_force_n = [2.3e6, 1.8e6, 0.9e6]",
                &format!("yield_force_n = [{}, {}, {}]", 2.3e6 * strength, 1.8e6 * strength, 0.9e6 * strength),
            )
            .replace("post_yield_ratio = 0.03", &format!("post_yield_ratio = {post_yield_ratio}"));
        let variant = Scenario::parse(&text, path).unwrap();
        Structure::new(&variant.building, design(&variant, 1.0), Equations::Nonlinear, 9.81).unwrap()
    };
    let models = [building(1.0, 0.03), building(0.1, 0.0), building(1.5, 0.03), building(3.0, 0.03)];
    let refs: Vec<&Structure> = models.iter().collect();
    let n = app::substeps(&models[0], ground.dt_s(), s.analysis.step_s);
    let lanes = app::simulate_lanes(&refs, &ground, n, &s.analysis).unwrap().expect("the designs share lanes");
    // The weak design, alone, collapses: an error naming a storey (halved steps cannot save it).
    let weak = alone(&models[1], &ground, n, &s.analysis).unwrap_err();
    assert!(weak.contains("the storeys collapsed") && weak.contains("storey"), "{weak}");
    assert_eq!(lanes[1], None, "the collapsed design's lane stops");
    // The others finish, each exactly as it does alone.
    for i in [0, 2, 3] {
        let single = alone(&models[i], &ground, n, &s.analysis).unwrap();
        assert_eq!(lanes[i].as_ref(), Some(&single), "design {i}");
    }
}
