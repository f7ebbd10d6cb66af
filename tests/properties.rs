//! Properties over random records and absorbers (proptest): scale invariance and sign symmetry
//! of the linear model, J1 → 1 as the absorber vanishes, peaks unchanged by a quiet lead-in,
//! the energy balance, and Newmark's exact energy conservation for an undamped linear system.

use proptest::prelude::*;
use seismic::metrics::{EnergyRecorder, Layout, Peaks, ResponseRecorder};
use seismic::model::{Absorber, Building, Equations, Model, Pendulum, SpringMass, StateRef, Structure};
use seismic::record::GroundMotion;
use seismic::solver::{Newmark, NewmarkSettings, Recorder};

fn building(damped: bool) -> Building {
    let k = seismic::model::column_storey_stiffness(4, 190e9, 1.667e-12, 0.210);
    let z = if damped { vec![0.025, 0.01] } else { vec![0.0, 0.0] };
    Building::new(vec![3.035, 3.010], vec![k, k], z).unwrap()
}

/// A pendulum tuned near mode 1 and a spring-mass near mode 2, from ratios.
fn absorbers(b: &Building, mu: (f64, f64), f: (f64, f64), zeta: (f64, f64)) -> Vec<Absorber> {
    let modes = b.modes();
    let meq = |m| modes.equivalent_mass(b.mass(), m, 2).unwrap();
    let t1 = seismic::design::Tuning { frequency_ratio: f.0, damping_ratio: zeta.0 };
    let t2 = seismic::design::Tuning { frequency_ratio: f.1, damping_ratio: zeta.1 };
    vec![
        seismic::design::physical_absorber("pendulum", 2, mu.0 * meq(1), modes.omega_rad_s[0], t1, 9.81).unwrap(),
        seismic::design::physical_absorber("spring-mass", 2, mu.1 * meq(2), modes.omega_rad_s[1], t2, 9.81).unwrap(),
    ]
}

fn peaks(model: &Structure, g: &GroundMotion, substeps: usize) -> Peaks {
    let mut rec = ResponseRecorder::new(Layout::of(model, 2), model.dof_count(), None);
    Newmark::new(NewmarkSettings::default()).integrate(&mut model.clone(), g, substeps, &mut rec).unwrap();
    rec.finish().0
}

fn j1(model: &Structure, bare: &Structure, g: &GroundMotion) -> f64 {
    peaks(model, g, 10).response_m() / peaks(bare, g, 10).response_m()
}

fn record(samples: Vec<f64>) -> GroundMotion {
    GroundMotion::new("random", 0.01, samples).unwrap()
}

fn samples() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-5.0..5.0f64, 50..200)
}

fn ratios() -> impl Strategy<Value = ((f64, f64), (f64, f64), (f64, f64))> {
    ((0.02..0.3f64, 0.02..0.3f64), (0.7..1.0f64, 0.7..1.0f64), (0.02..0.3f64, 0.02..0.3f64))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn linear_j1_is_scale_invariant(acc in samples(), (mu, f, z) in ratios(), scale in 1e-3..1e3f64) {
        let b = building(true);
        let model = Structure::new(&b, absorbers(&b, mu, f, z), Equations::Linear, 9.81).unwrap();
        let bare = Structure::bare(&b, 9.81).unwrap();
        let g = record(acc);
        let (a, s) = (j1(&model, &bare, &g), j1(&model, &bare, &g.scaled(scale)));
        prop_assert!((a / s - 1.0).abs() < 1e-9, "{a} vs {s}");
    }

    #[test]
    fn j1_tends_to_one_as_the_absorbers_vanish(acc in samples(), (_, f, z) in ratios()) {
        let b = building(true);
        let model = Structure::new(&b, absorbers(&b, (1e-9, 1e-9), f, z), Equations::Nonlinear, 9.81).unwrap();
        let bare = Structure::bare(&b, 9.81).unwrap();
        let j = j1(&model, &bare, &record(acc));
        prop_assert!((j - 1.0).abs() < 1e-6, "J1 = {j}");
    }

    #[test]
    fn a_quiet_lead_in_leaves_the_peaks_unchanged(acc in samples(), (mu, f, z) in ratios(), zeros in 1usize..100) {
        let b = building(true);
        let model = Structure::new(&b, absorbers(&b, mu, f, z), Equations::Nonlinear, 9.81).unwrap();
        // A record that starts from zero (otherwise the lead-in would add a ramp up to its first value).
        let original: Vec<f64> = std::iter::once(0.0).chain(acc).collect();
        let shifted: Vec<f64> = std::iter::repeat_n(0.0, zeros).chain(original.iter().copied()).collect();
        let (p, q) = (peaks(&model, &record(original), 10), peaks(&model, &record(shifted), 10));
        // From rest, zero excitation keeps the state exactly zero: the same steps follow.
        prop_assert!(p.displacement.iter().zip(&q.displacement).all(|(a, b)| (a - b).abs() <= 1e-12 * a.abs().max(1e-300)));
    }

    #[test]
    fn reversing_the_record_sign_mirrors_the_linear_response(acc in samples(), (mu, f, z) in ratios()) {
        let b = building(true);
        let model = Structure::new(&b, absorbers(&b, mu, f, z), Equations::Linear, 9.81).unwrap();
        let negated: Vec<f64> = acc.iter().map(|a| -a).collect();
        let (p, q) = (peaks(&model, &record(acc), 10), peaks(&model, &record(negated), 10));
        prop_assert!(p.displacement.iter().zip(&q.displacement).all(|(a, b)| (a - b).abs() <= 1e-12 * a.abs().max(1e-300)));
    }

    #[test]
    fn the_energy_balance_closes_for_random_absorbers(acc in samples(), (mu, f, z) in ratios(), nonlinear in any::<bool>()) {
        let b = building(true);
        let pendulum = if nonlinear { Equations::Nonlinear } else { Equations::Linear };
        let model = Structure::new(&b, absorbers(&b, mu, f, z), pendulum, 9.81).unwrap();
        let mut energy = EnergyRecorder::new(&model);
        Newmark::new(NewmarkSettings::default()).integrate(&mut model.clone(), &record(acc), 20, &mut energy).unwrap();
        prop_assert!(energy.balance_error() < 1e-3, "{}", energy.balance_error());
    }

    #[test]
    fn average_acceleration_conserves_the_energy_of_an_undamped_linear_system(acc in samples(), (mu, f, _) in ratios()) {
        // A pulse, then 3 s of quiet: with γ = 1/2, β = 1/4 and no damping anywhere, T + V stays
        // constant once the excitation stops.
        let b = building(false);
        let abs = absorbers(&b, mu, f, (0.0, 0.0));
        let (p, s) = (&abs[0], &abs[1]);
        let abs = vec![
            Absorber::new(Pendulum { floor: 2, mass_kg: p.mass_kg(), length_m: p.parameter("length_m").unwrap(), damping_nms: 0.0 }),
            Absorber::new(SpringMass {
                floor: 2,
                mass_kg: s.mass_kg(),
                stiffness_n_per_m: s.parameter("stiffness_n_per_m").unwrap(),
                damping_ns_per_m: 0.0,
            }),
        ];
        let model = Structure::new(&b, abs, Equations::Linear, 9.81).unwrap();
        let pulse = acc.len();
        let samples: Vec<f64> = acc.into_iter().chain(std::iter::repeat_n(0.0, 300)).collect();
        struct Energies<'m>(&'m Structure, Vec<f64>);
        impl Recorder for Energies<'_> {
            fn commit(&mut self, _t: f64, _a: f64, s: StateRef) {
                self.1.push(self.0.kinetic_energy(s.q, s.v) + self.0.potential_energy(s.q));
            }
        }
        let mut rec = Energies(&model, Vec::new());
        Newmark::new(NewmarkSettings::default()).integrate(&mut model.clone(), &record(samples), 10, &mut rec).unwrap();
        // The record ramps from its last pulse sample to zero over one interval: quiet from sample `pulse` on.
        let after = &rec.1[pulse * 10..];
        let e0 = after[0];
        let drift = after.iter().map(|e| (e - e0).abs()).fold(0.0, f64::max);
        prop_assert!(drift <= 1e-10 * e0, "energy drift {drift} of {e0}");
    }
}
