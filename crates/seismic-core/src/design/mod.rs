//! Absorber design: from a mass ratio and a target mode to physical absorber parameters, by a
//! closed-form rule on the mode's equivalent single-mode system (paper §3.1), or jointly for
//! all absorbers by minimising the paper's frequency-response cost (Eq. 16) with its GA or a
//! global optimiser, or by minimising J1 itself.

pub mod cost;
pub mod optim;
pub mod rules;
mod settings;
mod spec;

pub use cost::{FrfCost, Tunable};
pub use rules::fixed_points;
pub use settings::{Band, DesignSettings};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::{Error, Result};
pub use crate::model::Tuning;
use crate::model::{Absorber, AnySpec, Building, Structure, TuningTarget};
use optim::{Cost, Generation};
pub use spec::{AbsorberSpec, MassSpec, TuningName, DEFAULT_METHODS};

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
    /// Cost evaluations the optimisers used (the GA scores a repeated point once).
    pub evaluations: usize,
    /// Mean J1 over the records, where the design minimised it (`min-j1`).
    pub mean_j1: Option<f64>,
}

/// Mean J1 of a set of absorbers under the scenario's records (NaN where a run fails).
pub type J1Fn<'a> = dyn Fn(&[Absorber]) -> f64 + Sync + 'a;

/// The device of registered kind `kind` on `floor` with `mass_kg`, at frequency ratio and
/// damping ratio `tuning` against a target mode of `target_rad_s` (rad/s), built by the kind's
/// own rule (docs/model.md §4: pendulum `R = g/ω_d²`, spring-mass `k = m ω_d²`, ...); the kind
/// takes no keys of its own beyond these. Fails on an unknown kind.
pub fn physical_absorber(
    kind: &str,
    floor: usize,
    mass_kg: f64,
    target_rad_s: f64,
    tuning: Tuning,
    gravity_m_s2: f64,
) -> Result<Absorber> {
    let entry = crate::model::devices::kind(kind).ok_or_else(|| Error::Model(format!("no device kind {kind:?}")))?;
    let spec = entry
        .parse(&mut crate::model::spec::Keys::default(), TuningName::FixedPoints.label())
        .map_err(|e| Error::Model(e.into()))?;
    let at = TuningTarget { floor, mass_kg, equivalent_mass_kg: f64::NAN, omega_rad_s: target_rad_s, gravity_m_s2 };
    Ok(spec.tuned(&at, tuning))
}

/// What one absorber is designed against.
#[derive(Debug, Clone)]
struct Target {
    spec: AnySpec,
    mode: usize,
    at: TuningTarget,
    structural_damping: f64,
    tuning: TuningName,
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
                let at = |mode: usize, mass_kg: f64, equivalent_mass_kg: f64| TuningTarget {
                    floor: spec.floor,
                    mass_kg,
                    equivalent_mass_kg,
                    omega_rad_s: modes.omega_rad_s[mode - 1],
                    gravity_m_s2,
                };
                let mode = match (spec.mode, spec.mass) {
                    (Some(m), _) => m,
                    (None, MassSpec::Kilograms(m)) => {
                        let device = spec.device.manual(&at(1, m, f64::NAN));
                        let own = device.natural_frequency_rad_s(gravity_m_s2);
                        if !own.is_finite() {
                            // Its own frequency depends on a mode (an inertance given as a ratio).
                            return Err(Error::Model(format!(
                                "[[absorbers]] #{}: give its target mode (mode = 1, 2, ...)",
                                spec.index
                            )));
                        }
                        nearest_mode(&modes.omega_rad_s, own)
                    }
                    (None, MassSpec::Ratio(_)) => {
                        return Err(Error::Model(format!(
                            "[[absorbers]] #{}: a mass ratio needs a target mode",
                            spec.index
                        )))
                    }
                };
                let m_eq = modes.equivalent_mass(building.mass(), mode, spec.floor).map_err(context)?;
                let mass_kg = match spec.mass {
                    MassSpec::Ratio(mu) => mu * m_eq,
                    MassSpec::Kilograms(m) => m,
                };
                Ok(Target {
                    spec: spec.device,
                    mode,
                    at: at(mode, mass_kg, m_eq),
                    structural_damping: building.damping_ratios()[mode - 1],
                    tuning: spec.tuning,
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
        self.targets[i].at.mass_kg / self.targets[i].at.equivalent_mass_kg
    }

    /// Absorber `i` with frequency and damping ratios `tuning`.
    pub fn absorber(&self, i: usize, tuning: Tuning) -> Absorber {
        let t = &self.targets[i];
        t.spec.tuned(&t.at, tuning)
    }

    /// Absorber `i` as the scenario gives it under `tuning = "manual"`.
    fn manual_absorber(&self, i: usize) -> Absorber {
        let t = &self.targets[i];
        t.spec.manual(&t.at)
    }

    /// The tuning a closed-form rule (or the manual values) gives absorber `i`; None for the
    /// optimised rules, and for `manual` where the scenario gave no physical values.
    pub fn rule_tuning(&self, i: usize, rule: TuningName) -> Option<Tuning> {
        let t = &self.targets[i];
        let mu = self.mass_ratio(i);
        let zeta_s = t.structural_damping;
        let closed = |f: &dyn Fn(f64) -> Tuning| Some(t.spec.closed_form(f, mu, &t.at));
        match rule {
            TuningName::FixedPoints => closed(&rules::fixed_points),
            TuningName::WarburtonHarmonic => closed(&rules::warburton_harmonic),
            TuningName::WarburtonWhiteNoise => closed(&rules::warburton_white_noise),
            TuningName::Sadek => closed(&|mu| rules::sadek(mu, zeta_s)),
            TuningName::NishiharaAsami => closed(&rules::nishihara_asami),
            TuningName::Manual if t.tuning == TuningName::Manual => {
                let a = self.manual_absorber(i);
                let g = self.gravity_m_s2;
                Some(Tuning {
                    frequency_ratio: a.natural_frequency_rad_s(g) / t.at.omega_rad_s,
                    damping_ratio: a.damping_ratio(g),
                })
            }
            TuningName::Manual | TuningName::Ga | TuningName::Optimal | TuningName::MinJ1 => None,
        }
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
                let absorber = match rules[i] {
                    TuningName::Manual if t.tuning == TuningName::Manual => self.manual_absorber(i),
                    _ => self.absorber(i, tunings[i]),
                };
                self.check(i, &absorber)?;
                Ok(DesignedAbsorber {
                    absorber,
                    mode: t.mode,
                    equivalent_mass_kg: t.at.equivalent_mass_kg,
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
                self.check(i, &absorber)?;
                Ok(DesignedAbsorber {
                    absorber,
                    mode: t.mode,
                    equivalent_mass_kg: t.at.equivalent_mass_kg,
                    mass_ratio: self.mass_ratio(i),
                    tuning,
                    rule,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Design { absorbers, cost: self.cost_of(tunings), ga_history: Vec::new(), evaluations: 0, mean_j1: None })
    }

    /// Checks designed absorber `i` against the building, naming it in the message.
    fn check(&self, i: usize, absorber: &Absorber) -> Result<()> {
        crate::model::device::check_device(&**absorber, self.building.storey_count(), self.gravity_m_s2)
            .map_err(|m| Error::Model(format!("[[absorbers]] #{}: {m}", i + 1)))
    }
}

impl Tunable for Designer<'_> {
    fn absorber(&self, i: usize, tuning: Tuning) -> Absorber {
        Designer::absorber(self, i, tuning)
    }

    fn bare(&self) -> &Structure {
        &self.bare
    }

    fn response_floor(&self) -> usize {
        self.response_floor
    }

    fn settings(&self) -> &DesignSettings {
        self.settings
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

fn nearest_mode(omegas: &[f64], w: f64) -> usize {
    let i = (0..omegas.len()).min_by(|&a, &b| (omegas[a] - w).abs().total_cmp(&(omegas[b] - w).abs())).unwrap_or(0);
    i + 1
}
