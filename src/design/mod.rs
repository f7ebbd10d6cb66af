//! Absorber design: from a mass ratio and a target mode to physical absorber parameters, by a
//! closed-form rule on the mode's equivalent single-mode system (paper §3.1), or jointly for
//! all absorbers by minimising the paper's frequency-response cost (Eq. 16) with its GA or a
//! global optimiser, or by minimising J1 itself.

pub mod cost;
pub mod optim;
pub mod rules;

pub use cost::{Band, FrfCost};
pub use rules::fixed_points;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::{Error, Result};
use crate::model::{Absorber, AbsorberKind, Building, Structure};
use crate::scenario::{AbsorberSpec, KindName, MassSpec, TuningName};
use optim::{Cost, DeSettings, GaSettings, Generation};

/// Frequency ratio `f = ω_d / Ω` and damping ratio `ζ` of an absorber (both -).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// Absorber frequency over the target mode's frequency.
    pub frequency_ratio: f64,
    /// Absorber damping ratio, relative to its own frequency.
    pub damping_ratio: f64,
}

/// Settings of the optimised designs (scenario `[design]`; defaults are the paper's).
#[derive(Debug, Clone, PartialEq)]
pub struct DesignSettings {
    /// Frequency bands of the cost and their weights (paper: 0-5 Hz and 5-10 Hz, w = 0.5).
    pub bands: Vec<Band>,
    /// Bounds of every absorber's frequency ratio (paper: 0.001 to 1).
    pub frequency_ratio_bounds: (f64, f64),
    /// Bounds of every absorber's damping ratio (paper: 0 to 0.2).
    pub damping_ratio_bounds: (f64, f64),
    /// Grid intervals per band before the peaks are refined.
    pub peak_grid: usize,
    /// GA settings (paper Table 2).
    pub ga: GaSettings,
    /// Seed of the GA and the global optimiser.
    pub seed: u64,
    /// Global optimiser settings.
    pub de: DeSettings,
    /// Time-history evaluations allowed to the J1-minimising design.
    pub j1_evaluations: usize,
}

impl Default for DesignSettings {
    fn default() -> Self {
        Self {
            bands: vec![Band { lo_hz: 0.0, hi_hz: 5.0, weight: 0.5 }, Band { lo_hz: 5.0, hi_hz: 10.0, weight: 0.5 }],
            frequency_ratio_bounds: (0.001, 1.0),
            damping_ratio_bounds: (0.0, 0.2),
            peak_grid: 200,
            ga: GaSettings::default(),
            seed: 1,
            de: DeSettings::default(),
            j1_evaluations: 150,
        }
    }
}

/// A designed absorber with the quantities it was designed from.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignedAbsorber {
    /// The physical absorber.
    pub absorber: Absorber,
    /// Target mode, 1-based.
    pub mode: usize,
    /// Equivalent mass of the target mode at the absorber floor, kg.
    pub equivalent_mass_kg: f64,
    /// Mass ratio μ = m_d / M_eq (-).
    pub mass_ratio: f64,
    /// Frequency and damping ratios it has.
    pub tuning: Tuning,
    /// Rule that chose it.
    pub rule: TuningName,
}

/// A complete design: every absorber, its FRF cost, and the optimiser's record.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// The absorbers, in scenario order.
    pub absorbers: Vec<DesignedAbsorber>,
    /// The paper's cost (Eq. 16) of this design.
    pub cost: f64,
    /// GA cost history per generation (empty unless a GA ran).
    pub ga_history: Vec<Generation>,
    /// Cost evaluations the optimisers used.
    pub evaluations: usize,
    /// Mean J1 over the records, where the design minimised it (`min-j1`).
    pub mean_j1: Option<f64>,
}

/// Mean J1 of a set of absorbers under the scenario's records (NaN where a run fails).
pub type J1Fn<'a> = dyn Fn(&[Absorber]) -> f64 + Sync + 'a;

/// Physical absorber of `kind` and `mass_kg` with absorber frequency `f Ω` and damping ratio ζ
/// (docs/model.md §4): pendulum `R = g/ω_d²`, `c_d1 = 2ζ m ω_d R²`; spring-mass `k = m ω_d²`, `c = 2ζ m ω_d`.
pub fn physical_absorber(
    kind: KindName,
    floor: usize,
    mass_kg: f64,
    target_rad_s: f64,
    tuning: Tuning,
    gravity_m_s2: f64,
) -> Absorber {
    let w = tuning.frequency_ratio * target_rad_s;
    let z = tuning.damping_ratio;
    let kind = match kind {
        KindName::Pendulum => {
            let length_m = gravity_m_s2 / (w * w);
            AbsorberKind::Pendulum { length_m, damping_nms: 2.0 * z * mass_kg * w * length_m * length_m }
        }
        KindName::SpringMass => {
            AbsorberKind::SpringMass { stiffness_n_per_m: mass_kg * w * w, damping_ns_per_m: 2.0 * z * mass_kg * w }
        }
    };
    Absorber { floor, mass_kg, kind }
}

/// What one absorber is designed against.
#[derive(Debug, Clone, Copy)]
struct Target {
    kind: KindName,
    floor: usize,
    mode: usize,
    mass_kg: f64,
    equivalent_mass_kg: f64,
    omega_rad_s: f64,
    structural_damping: f64,
    manual: Option<(f64, f64)>,
}

/// Designs the absorbers of a scenario on a building.
#[derive(Debug, Clone)]
pub struct Designer<'a> {
    building: &'a Building,
    bare: Structure,
    targets: Vec<Target>,
    gravity_m_s2: f64,
    response_floor: usize,
    settings: &'a DesignSettings,
}

impl<'a> Designer<'a> {
    /// Resolves every absorber's mass and target mode against the bare building's modes.
    pub fn new(
        building: &'a Building,
        specs: &[AbsorberSpec],
        gravity_m_s2: f64,
        response_floor: usize,
        settings: &'a DesignSettings,
    ) -> Result<Self> {
        let modes = building.modes();
        let targets = specs
            .iter()
            .map(|spec| {
                let context = |e: Error| match e {
                    Error::Model(m) => Error::Model(format!("[[absorbers]] #{}: {m}", spec.index)),
                    other => other,
                };
                let manual_frequency = |m: f64| {
                    let a = manual_absorber(spec.kind, spec.floor, m, spec.manual.unwrap_or((1.0, 0.0)));
                    a.natural_frequency_rad_s(gravity_m_s2)
                };
                let mode = match (spec.mode, spec.mass) {
                    (Some(m), _) => m,
                    (None, MassSpec::Kilograms(m)) => nearest_mode(&modes.omega_rad_s, manual_frequency(m)),
                    (None, MassSpec::Ratio(_)) => {
                        return Err(Error::Model(format!(
                            "[[absorbers]] #{}: a mass ratio needs a target mode",
                            spec.index
                        )))
                    }
                };
                let m_eq = modes.equivalent_mass(building.masses_kg(), mode, spec.floor).map_err(context)?;
                let mass_kg = match spec.mass {
                    MassSpec::Ratio(mu) => mu * m_eq,
                    MassSpec::Kilograms(m) => m,
                };
                Ok(Target {
                    kind: spec.kind,
                    floor: spec.floor,
                    mode,
                    mass_kg,
                    equivalent_mass_kg: m_eq,
                    omega_rad_s: modes.omega_rad_s[mode - 1],
                    structural_damping: building.damping_ratios()[mode - 1],
                    manual: spec.manual,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let bare = Structure::bare(building, gravity_m_s2)?;
        Ok(Self { building, bare, targets, gravity_m_s2, response_floor, settings })
    }

    /// Number of absorbers.
    pub fn len(&self) -> usize {
        self.targets.len()
    }

    /// True when there are no absorbers.
    pub fn is_empty(&self) -> bool {
        self.targets.is_empty()
    }

    /// Mass ratio of absorber `i` (-).
    pub fn mass_ratio(&self, i: usize) -> f64 {
        self.targets[i].mass_kg / self.targets[i].equivalent_mass_kg
    }

    /// Absorber `i` with frequency and damping ratios `tuning`.
    pub fn absorber(&self, i: usize, tuning: Tuning) -> Absorber {
        let t = &self.targets[i];
        physical_absorber(t.kind, t.floor, t.mass_kg, t.omega_rad_s, tuning, self.gravity_m_s2)
    }

    /// The tuning a closed-form rule (or the manual values) gives absorber `i`; None for the
    /// optimised rules.
    pub fn rule_tuning(&self, i: usize, rule: TuningName) -> Option<Tuning> {
        let t = &self.targets[i];
        let mu = self.mass_ratio(i);
        Some(match rule {
            TuningName::FixedPoints => rules::fixed_points(mu),
            TuningName::WarburtonHarmonic => rules::warburton_harmonic(mu),
            TuningName::WarburtonWhiteNoise => rules::warburton_white_noise(mu),
            TuningName::Sadek => rules::sadek(mu, t.structural_damping),
            TuningName::NishiharaAsami => rules::nishihara_asami(mu),
            TuningName::Manual => {
                let a = manual_absorber(t.kind, t.floor, t.mass_kg, t.manual?);
                let g = self.gravity_m_s2;
                Tuning {
                    frequency_ratio: a.natural_frequency_rad_s(g) / t.omega_rad_s,
                    damping_ratio: a.damping_ratio(g),
                }
            }
            TuningName::Ga | TuningName::Optimal | TuningName::MinJ1 => return None,
        })
    }

    /// The paper's cost with the absorbers whose entry in `fixed` is None as variables.
    pub fn frf_cost(&'a self, fixed: &[Option<Tuning>]) -> FrfCost<'a> {
        FrfCost::new(self, fixed.to_vec())
    }

    /// The paper's cost (Eq. 16) of a complete set of tunings.
    pub fn cost_of(&self, tunings: &[Tuning]) -> f64 {
        let fixed: Vec<Option<Tuning>> = tunings.iter().copied().map(Some).collect();
        self.frf_cost(&fixed).cost(&[])
    }

    /// Designs every absorber by `rule_of(i)`; the optimised rules act jointly on the
    /// absorbers that name them. `j1` evaluates J1 for the `MinJ1` rule.
    pub fn design(&self, rule_of: &dyn Fn(usize) -> TuningName, j1: Option<&J1Fn>) -> Result<Design> {
        let n = self.len();
        let rules: Vec<TuningName> = (0..n).map(rule_of).collect();
        let mut tunings: Vec<Option<Tuning>> = (0..n).map(|i| self.rule_tuning(i, rules[i])).collect();
        let (mut history, mut evaluations, mut mean_j1) = (Vec::new(), 0, None);
        for method in [TuningName::Optimal, TuningName::Ga, TuningName::MinJ1] {
            let vars: Vec<usize> = (0..n).filter(|&i| rules[i] == method).collect();
            if vars.is_empty() {
                continue;
            }
            // Absorbers still to be optimised by a later method sit at fixed points meanwhile.
            let fixed: Vec<Option<Tuning>> = (0..n)
                .map(|i| {
                    if vars.contains(&i) {
                        None
                    } else {
                        tunings[i].or_else(|| self.rule_tuning(i, TuningName::FixedPoints))
                    }
                })
                .collect();
            let cost = self.frf_cost(&fixed);
            let mut rng = ChaCha8Rng::seed_from_u64(self.settings.seed);
            let found = match method {
                TuningName::Ga => {
                    let o = optim::genetic_algorithm(&cost, &self.settings.ga, &mut rng);
                    history = o.history.clone();
                    o
                }
                TuningName::Optimal => optim::global_minimum(&cost, &self.settings.de, &mut rng),
                _ => {
                    let j1 =
                        j1.ok_or_else(|| Error::Model("tuning = \"min-j1\" needs the scenario's records".into()))?;
                    let start = optim::global_minimum(&cost, &self.settings.de, &mut rng);
                    let time_history = J1Cost { designer: self, frf: &cost, j1 };
                    let mut o = optim::nelder_mead(&time_history, &start.best.x, 0.02, self.settings.j1_evaluations);
                    o.evaluations += start.evaluations;
                    mean_j1 = Some(o.best.cost);
                    o
                }
            };
            evaluations += found.evaluations;
            for (k, &i) in vars.iter().enumerate() {
                tunings[i] =
                    Some(Tuning { frequency_ratio: found.best.x[2 * k], damping_ratio: found.best.x[2 * k + 1] });
            }
        }
        let tunings: Vec<Tuning> = tunings.into_iter().map(|t| t.expect("every absorber is tuned")).collect();
        let absorbers = (0..n)
            .map(|i| {
                let t = &self.targets[i];
                let absorber = match (rules[i], t.manual) {
                    (TuningName::Manual, Some(values)) => manual_absorber(t.kind, t.floor, t.mass_kg, values),
                    _ => self.absorber(i, tunings[i]),
                };
                absorber.validate(self.building.storey_count()).map_err(|e| match e {
                    Error::Model(m) => Error::Model(format!("[[absorbers]] #{}: {m}", i + 1)),
                    other => other,
                })?;
                Ok(DesignedAbsorber {
                    absorber,
                    mode: t.mode,
                    equivalent_mass_kg: t.equivalent_mass_kg,
                    mass_ratio: self.mass_ratio(i),
                    tuning: tunings[i],
                    rule: rules[i],
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Design { absorbers, cost: self.cost_of(&tunings), ga_history: history, evaluations, mean_j1 })
    }

    /// The design with the given tunings for every absorber, labelled `rule`.
    pub fn fixed_design(&self, tunings: &[Tuning], rule: TuningName) -> Result<Design> {
        let absorbers = tunings
            .iter()
            .enumerate()
            .map(|(i, &tuning)| {
                let t = &self.targets[i];
                let absorber = self.absorber(i, tuning);
                absorber.validate(self.building.storey_count())?;
                Ok(DesignedAbsorber {
                    absorber,
                    mode: t.mode,
                    equivalent_mass_kg: t.equivalent_mass_kg,
                    mass_ratio: self.mass_ratio(i),
                    tuning,
                    rule,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Design { absorbers, cost: self.cost_of(tunings), ga_history: Vec::new(), evaluations: 0, mean_j1: None })
    }

    /// The bare building as a model (absorbers are added to it per evaluation).
    fn bare(&self) -> &Structure {
        &self.bare
    }
}

/// Mean J1 over the records as a cost of the FRF cost's variables.
struct J1Cost<'c, 'a> {
    designer: &'c Designer<'a>,
    frf: &'c FrfCost<'a>,
    j1: &'c J1Fn<'c>,
}

impl Cost for J1Cost<'_, '_> {
    fn bounds(&self) -> &[(f64, f64)] {
        self.frf.bounds()
    }

    fn cost(&self, x: &[f64]) -> f64 {
        let tunings = self.frf.tunings(x);
        let absorbers: Vec<Absorber> = tunings.iter().enumerate().map(|(i, t)| self.designer.absorber(i, *t)).collect();
        (self.j1)(&absorbers)
    }
}

fn manual_absorber(kind: KindName, floor: usize, mass_kg: f64, (s, d): (f64, f64)) -> Absorber {
    let kind = match kind {
        KindName::Pendulum => AbsorberKind::Pendulum { length_m: s, damping_nms: d },
        KindName::SpringMass => AbsorberKind::SpringMass { stiffness_n_per_m: s, damping_ns_per_m: d },
    };
    Absorber { floor, mass_kg, kind }
}

fn nearest_mode(omegas: &[f64], w: f64) -> usize {
    let i = (0..omegas.len()).min_by(|&a, &b| (omegas[a] - w).abs().total_cmp(&(omegas[b] - w).abs())).unwrap_or(0);
    i + 1
}
