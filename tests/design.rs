//! Absorber design: the FRF against closed forms, the closed-form rules, the optimisers.

mod common;

use std::path::Path;

use seismic::app;
use seismic::design::optim::Cost;
use seismic::design::TuningName;
use seismic::design::{rules, Designer, Tuning};
use seismic::model::LinearSystem;
use seismic::model::{Absorber, Building, Equations, Pendulum, SpringMass, Structure};
use seismic::scenario::Scenario;

fn scenario(name: &str) -> Scenario {
    Scenario::load(Path::new(&format!("scenarios/{name}.toml"))).unwrap()
}

/// Den Hartog's amplitude of an undamped primary mass with one absorber (paper Eqs. 11, 13),
/// g = ω/Ω. Den Hartog's damping ratio is c / (2 m_d Ω); with ζ relative to the absorber's own
/// frequency (as the paper's Eq. 15 and this project use it) that is ζ f.
fn den_hartog_amplitude(mu: f64, f: f64, zeta: f64, g: f64) -> f64 {
    let zeta = zeta * f;
    let num = (2.0 * zeta * g).powi(2) + (f * f - g * g).powi(2);
    let den = (2.0 * zeta * g).powi(2) * ((1.0 + mu) * g * g - 1.0).powi(2)
        + (g.powi(4) - (1.0 + mu) * f * f * g * g - (g * g - f * f)).powi(2);
    (num / den).sqrt()
}

fn single_storey_frf(absorber: Absorber) -> seismic::frf::FrequencyResponse {
    let building = Building::new(vec![10.0], vec![4000.0], vec![0.0]).unwrap();
    let s = Structure::new(&building, vec![absorber], Equations::Linear, 9.81).unwrap();
    seismic::frf::FrequencyResponse::new(LinearSystem::at_rest(&s), 0)
}

#[test]
fn frf_matches_den_hartog_for_one_absorber_of_either_kind() {
    let (m, k): (f64, f64) = (10.0, 4000.0);
    let omega = (k / m).sqrt();
    let (mu, f, zeta) = (0.1, 0.9, 0.12);
    let md = mu * m;
    let wd = f * omega;
    let spring = Absorber::new(SpringMass {
        floor: 1,
        mass_kg: md,
        stiffness_n_per_m: md * wd * wd,
        damping_ns_per_m: 2.0 * zeta * md * wd,
    });
    let r = 9.81 / (wd * wd);
    let pendulum =
        Absorber::new(Pendulum { floor: 1, mass_kg: md, length_m: r, damping_nms: 2.0 * zeta * md * wd * r * r });
    for kind in [spring, pendulum] {
        let mut frf = single_storey_frf(kind);
        let mut worst: f64 = 0.0;
        for i in 1..400 {
            let g = 0.005 * i as f64;
            let hz = g * omega / std::f64::consts::TAU;
            let expected = den_hartog_amplitude(mu, f, zeta, g);
            worst = worst.max((frf.amplitude_ratio(hz) / expected - 1.0).abs());
        }
        println!("{kind:?}: largest relative difference from Eq. 11/13 = {worst:.2e}");
        assert!(worst < 1e-10, "{worst}");
    }
}

#[test]
fn bare_frf_matches_the_modal_sum_for_classical_damping() {
    let s = scenario("elcentro");
    let mut frf = app::frequency_response(&s, Vec::new()).unwrap();
    let (w, shapes) = common::two_storey_modes();
    let masses = [common::M1, common::M2];
    let mut worst: f64 = 0.0;
    for i in 0..=1000 {
        let hz = 0.01 * i as f64;
        let om = std::f64::consts::TAU * hz;
        // 1 + Σ_r φ_r2 Γ_r ω² / (ω_r² − ω² + 2 i ζ_r ω_r ω), Γ_r = φ_rᵀ M 1 / φ_rᵀ M φ_r.
        let mut x = nalgebra::Complex::new(1.0, 0.0);
        for r in 0..2 {
            let phi = shapes[r];
            let modal_mass: f64 = (0..2).map(|j| masses[j] * phi[j] * phi[j]).sum();
            let gamma: f64 = (0..2).map(|j| masses[j] * phi[j]).sum::<f64>() / modal_mass;
            let den = nalgebra::Complex::new(w[r] * w[r] - om * om, 2.0 * common::ZETA_S[r] * w[r] * om);
            x += nalgebra::Complex::new(phi[1] * gamma * om * om, 0.0) / den;
        }
        worst = worst.max((frf.amplitude_ratio(hz) / x.norm() - 1.0).abs());
    }
    println!("bare building: largest relative difference from the modal sum = {worst:.2e}");
    assert!(worst < 1e-9, "{worst}");
}

/// An undamped two-storey chain (m, k equal) at its natural frequencies, ω² = (k/m)(3 ∓ √5)/2:
/// the dynamic stiffness is singular and the response NaN, one frequency at a time and in lanes;
/// 1e-6 off a natural frequency the response is finite and large.
#[test]
fn the_response_of_an_undamped_building_at_resonance_is_singular() {
    let (m, k) = (3.0, 4000.0);
    let building = Building::new(vec![m, m], vec![k, k], vec![0.0, 0.0]).unwrap();
    let s = Structure::new(&building, Vec::new(), Equations::Linear, 9.81).unwrap();
    let mut frf = seismic::frf::FrequencyResponse::new(LinearSystem::at_rest(&s), 1);
    for sign in [-1.0, 1.0] {
        let hz = ((k / m) * (3.0 + sign * 5f64.sqrt()) / 2.0).sqrt() / std::f64::consts::TAU;
        assert!(frf.amplitude_ratio(hz).is_nan(), "{hz} Hz: {}", frf.amplitude_ratio(hz));
        let curve = frf.curve(&[hz, hz * (1.0 + 1e-6), 0.5 * hz, hz]);
        assert!(curve[0].is_nan() && curve[3].is_nan(), "{curve:?}");
        assert!(curve[1].is_finite() && curve[1] > 1e4, "{curve:?}");
        assert!(curve[2].is_finite(), "{curve:?}");
    }
}

#[test]
fn fixed_points_tuning_makes_the_invariant_points_equal() {
    // With f = 1/(1+μ), every damping passes through the same two points of height √(1 + 2/μ).
    let mu: f64 = 0.12;
    let t = rules::fixed_points(mu);
    let expected = (1.0 + 2.0 / mu).sqrt();
    // The invariant frequencies solve g⁴ − 2g²(1 + f² + μ f²)/(2+μ) + 2f²/(2+μ) = 0.
    let f2 = t.frequency_ratio.powi(2);
    let b = 2.0 * (1.0 + f2 + mu * f2) / (2.0 + mu);
    let c = 2.0 * f2 / (2.0 + mu);
    let disc = (b * b - 4.0 * c).sqrt();
    for g2 in [(b - disc) / 2.0, (b + disc) / 2.0] {
        for zeta in [0.0, 0.05, 0.2, 1.0, 10.0] {
            let a = den_hartog_amplitude(mu, t.frequency_ratio, zeta, g2.sqrt());
            assert!((a / expected - 1.0).abs() < 1e-9, "ζ = {zeta}: {a} vs {expected}");
        }
    }
}

/// The cost of one absorber on the single-storey system: the largest amplitude over 0-20 Hz.
#[test]
fn nishihara_asami_is_the_exact_minimax_and_the_optimiser_finds_it() {
    let toml = r#"
        name = "sdof"
        [building]
        floor_masses_kg = [10.0]
        storey_stiffness_n_per_m = [4000.0]
        damping_ratios = [0.0]
        [[absorbers]]
        kind = "spring-mass"
        floor = 1
        mode = 1
        mass_ratio = 0.1
        [[records]]
        file = "kobe"
        [design]
        bands_hz = [[0.0, 20.0]]
        weights = [1.0]
        frequency_ratio_bounds = [0.5, 1.0]
        damping_ratio_bounds = [0.0, 0.5]
        peak_grid = 2000
    "#;
    let s = Scenario::parse(toml, Path::new("sdof.toml")).unwrap();
    let designer = Designer::new(&s.building, &s.absorbers, 9.81, 1, &s.design).unwrap();
    let exact = rules::nishihara_asami(0.1);
    let optimal = designer.design(&|_| TuningName::Optimal, None).unwrap();
    let found = optimal.absorbers[0].tuning;
    let exact_cost = designer.cost_of(&[exact]);
    println!("Nishihara-Asami f = {:.6}, ζ = {:.6}, cost {exact_cost:.8}", exact.frequency_ratio, exact.damping_ratio);
    println!(
        "optimiser       f = {:.6}, ζ = {:.6}, cost {:.8}",
        found.frequency_ratio, found.damping_ratio, optimal.cost
    );
    assert!((found.frequency_ratio - exact.frequency_ratio).abs() < 1e-4);
    assert!((found.damping_ratio - exact.damping_ratio).abs() < 1e-3);
    assert!((optimal.cost / exact_cost - 1.0).abs() < 1e-7);
    // Den Hartog's fixed points are close to, and not better than, the exact optimum.
    let fp_cost = designer.cost_of(&[rules::fixed_points(0.1)]);
    assert!(fp_cost >= exact_cost * (1.0 - 1e-9), "{fp_cost} < {exact_cost}");
    // At the exact optimum the two resonant peaks are equal.
    let mut frf = designer.frf_cost(&[Some(exact)]).response(&[exact]).unwrap();
    let omega_hz = (400.0f64).sqrt() / std::f64::consts::TAU;
    let left = frf.band_peak(0.0, omega_hz * exact.frequency_ratio, 2000).amplitude;
    let right = frf.band_peak(omega_hz * exact.frequency_ratio, 20.0, 2000).amplitude;
    println!("peaks {left:.8} and {right:.8}");
    assert!((left / right - 1.0).abs() < 1e-5);
}

fn paper_costs() -> (f64, f64, f64, f64) {
    let c = app::design(&scenario("elcentro")).unwrap();
    let cost = |m: &str| c.designs.iter().find(|(l, _)| l == m).unwrap().1.cost;
    (cost("optimal"), cost("ga"), cost("fixed-points"), cost(app::PAPER_GA))
}

#[test]
fn optimal_beats_ga_beats_fixed_points_on_the_paper_case() {
    let (opt, ga, fp, paper) = paper_costs();
    println!("cost: optimal {opt:.6} ≤ GA {ga:.6} ≤ fixed points {fp:.6}; paper's GA point {paper:.6}");
    assert!(opt <= ga + 1e-12 && ga <= fp);
    assert!(opt < paper);
}

/// A pattern search written here, independent of the optimiser under test: it polls ±e_i and
/// the diagonals ±e_i ± e_j (scaled to each variable's range), so that it can follow the
/// kinked valleys of a minimax cost, and halves the step when no poll improves.
fn pattern_search(cost: &impl Cost, mut x: Vec<f64>) -> (Vec<f64>, f64) {
    let bounds = cost.bounds().to_vec();
    let n = x.len();
    let mut directions: Vec<Vec<f64>> = Vec::new();
    for i in 0..n {
        for si in [1.0, -1.0] {
            let mut d = vec![0.0; n];
            d[i] = si;
            directions.push(d.clone());
            for j in i + 1..n {
                for sj in [1.0, -1.0] {
                    let mut e = d.clone();
                    e[j] = sj;
                    directions.push(e);
                }
            }
        }
    }
    let mut fx = cost.cost(&x);
    let mut step = 0.05;
    while step > 1e-10 {
        let mut improved = false;
        for d in &directions {
            let y: Vec<f64> = (0..n)
                .map(|k| (x[k] + step * d[k] * (bounds[k].1 - bounds[k].0)).clamp(bounds[k].0, bounds[k].1))
                .collect();
            let fy = cost.cost(&y);
            if fy < fx {
                (x, fx, improved) = (y, fy, true);
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    (x, fx)
}

#[test]
fn the_optimum_is_confirmed_by_a_grid_and_an_independent_local_search() {
    use rayon::prelude::*;
    let s = scenario("elcentro");
    let designer = Designer::new(&s.building, &s.absorbers, 9.81, 2, &s.design).unwrap();
    let cost = designer.frf_cost(&[None, None]);
    // A grid over the paper's whole box: f in [0.001, 1] by 0.05, ζ in [0, 0.2] by 0.025.
    let fs: Vec<f64> = (0..=20).map(|i| (0.05 * i as f64).max(0.001)).collect();
    let zs: Vec<f64> = (0..=8).map(|i| 0.025 * i as f64).collect();
    let mut points = Vec::new();
    for &f1 in &fs {
        for &z1 in &zs {
            for &f2 in &fs {
                for &z2 in &zs {
                    points.push(vec![f1, z1, f2, z2]);
                }
            }
        }
    }
    let mut scored: Vec<(f64, Vec<f64>)> =
        points.into_par_iter().map(|x| (cost.cost(&x), x)).filter(|(c, _)| c.is_finite()).collect();
    scored.sort_by(|a, b| a.0.total_cmp(&b.0));
    let optimal = designer.design(&|_| TuningName::Optimal, None).unwrap();
    let x_opt: Vec<f64> =
        optimal.absorbers.iter().flat_map(|a| [a.tuning.frequency_ratio, a.tuning.damping_ratio]).collect();
    // 1. No point of the global grid beats the optimiser, and the best grid point lies in its basin.
    let (grid_best, grid_x) = &scored[0];
    println!("global grid: best {grid_best:.6} at {grid_x:.3?}; optimiser {:.8} at {x_opt:.5?}", optimal.cost);
    assert!(optimal.cost <= *grid_best);
    let steps = [0.05, 0.025, 0.05, 0.025];
    assert!((0..4).all(|k| (grid_x[k] - x_opt[k]).abs() <= steps[k]), "the grid's best is in another basin");
    // 2. A fine grid around the optimiser's point (9⁴ points, ±0.01 in f, ±0.005 in ζ) finds nothing lower.
    let offsets: Vec<f64> = (-4..=4).map(|i| i as f64 / 4.0).collect();
    let mut fine = Vec::new();
    for a in &offsets {
        for b in &offsets {
            for c in &offsets {
                for d in &offsets {
                    let x = [x_opt[0] + 0.01 * a, x_opt[1] + 0.005 * b, x_opt[2] + 0.01 * c, x_opt[3] + 0.005 * d];
                    if x.iter().zip(cost.bounds()).all(|(v, (lo, hi))| v >= lo && v <= hi) {
                        fine.push(x.to_vec());
                    }
                }
            }
        }
    }
    let fine_best = fine.into_par_iter().map(|x| cost.cost(&x)).reduce(|| f64::INFINITY, f64::min);
    println!("fine grid around the optimum: best {fine_best:.8}");
    assert!(optimal.cost <= fine_best + 1e-12, "a neighbour beats the optimiser: {fine_best} < {}", optimal.cost);
    // 3. An independent pattern search from the grid's best agrees with it to 0.1 %.
    let (px, pc) = pattern_search(&cost, grid_x.clone());
    println!("pattern search from the grid's best: {pc:.8} at {px:.5?}");
    assert!(optimal.cost <= pc * (1.0 + 1e-9) && pc <= optimal.cost * (1.0 + 1e-3));
}

#[test]
fn ga_is_deterministic_for_a_seed_whatever_the_thread_count() {
    let s = scenario("elcentro");
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let designer = Designer::new(&s.building, &s.absorbers, 9.81, 2, &s.design).unwrap();
            designer.design(&|_| TuningName::Ga, None).unwrap()
        })
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one, two);
}

#[test]
fn ga_over_seeds_reproduces_table_3_in_kind() {
    let mut s = scenario("elcentro");
    let (opt, _, fp, paper) = paper_costs();
    let mut rows = Vec::new();
    for seed in 1..=8 {
        s.design.seed = seed;
        let designer = Designer::new(&s.building, &s.absorbers, 9.81, 2, &s.design).unwrap();
        let d = designer.design(&|_| TuningName::Ga, None).unwrap();
        let t: Vec<Tuning> = d.absorbers.iter().map(|a| a.tuning).collect();
        rows.push((t[0].frequency_ratio, t[0].damping_ratio, t[1].frequency_ratio, t[1].damping_ratio, d.cost));
    }
    for r in &rows {
        println!("GA: f1 {:.4} ζ1 {:.4} f2 {:.4} ζ2 {:.4} cost {:.5}", r.0, r.1, r.2, r.3, r.4);
    }
    let spread = |k: fn(&(f64, f64, f64, f64, f64)) -> f64| {
        let v: Vec<f64> = rows.iter().map(k).collect();
        v.iter().copied().fold(f64::NEG_INFINITY, f64::max) - v.iter().copied().fold(f64::INFINITY, f64::min)
    };
    println!(
        "spread over 8 seeds: f1 {:.4}, f2 {:.4}, cost {:.4}; paper GA f1 0.854, f2 0.899 (cost {paper:.4})",
        spread(|r| r.0),
        spread(|r| r.2),
        spread(|r| r.4)
    );
    // Like the paper's GA, each run lowers the frequency ratios below the fixed points'
    // (0.893, 0.951) and costs less than fixed points; none beats the optimum.
    for r in &rows {
        assert!(r.0 < 0.893 && r.2 < 0.951, "{r:?}");
        assert!(r.4 < fp && r.4 >= opt * (1.0 - 1e-9), "{r:?}");
    }
}
