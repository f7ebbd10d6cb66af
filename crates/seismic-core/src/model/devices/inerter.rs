//! The tuned mass damper inerter (TMDI; Marian and Giaralis 2014, Prob. Eng. Mech. 38, 156-164):
//! a mass on `floor` joined to it by a spring and a dashpot, and an inerter of inertance b from
//! the mass to `inerter_floor` (0 = the ground). Coordinates relative to the ground:
//! `m (ẍ_d + a_g) + b (ẍ_d − ẍ_i) + k (x_d − x_j) + c (ẋ_d − ẋ_j) = 0`, with the spring's reaction
//! on floor j and the inerter's on floor i (docs/model.md §7).

use super::spring_mass::SpringMass;
use crate::error::Invalid;
use crate::lanes::Real;
use crate::model::device::{
    non_negative, Attachment, Coefficients, Device, Equations, Parameter, StrokeMeasure, COEFFICIENTS,
};
use crate::model::spec::{key_non_negative, physical_key, DeviceKind, DeviceSpec, Keys, TuningTarget};
use crate::model::system::{StateRef, TangentWeights, Tuning};
use crate::numbers::show;

/// Largest inertance accepted, in multiples of the moving mass: beyond any built inerter
/// (inertance ratios b/m of a few hundred are the practical limit of flywheel devices).
pub const MAX_INERTANCE_OVER_MASS: f64 = 1e4;

/// A TMDI: `mass_kg` on `floor`, spring `stiffness_n_per_m`, dashpot `damping_ns_per_m`, and an
/// inerter of `inertance_kg` to `inerter_floor` (0 = the ground).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inerter {
    /// Floor of the spring and dashpot, 1-based.
    pub floor: usize,
    /// Moving mass, kg.
    pub mass_kg: f64,
    /// Spring stiffness, N/m.
    pub stiffness_n_per_m: f64,
    /// Dashpot coefficient, N·s/m.
    pub damping_ns_per_m: f64,
    /// Inertance b, kg.
    pub inertance_kg: f64,
    /// Floor the inerter's second terminal is on (0 = the ground).
    pub inerter_floor: usize,
}

impl Inerter {
    /// Its tuned mass on the spring and dashpot, without the inerter.
    fn spring(&self) -> SpringMass {
        SpringMass {
            floor: self.floor,
            mass_kg: self.mass_kg,
            stiffness_n_per_m: self.stiffness_n_per_m,
            damping_ns_per_m: self.damping_ns_per_m,
        }
    }
}

impl Device for Inerter {
    fn kind(&self) -> &'static str {
        "inerter"
    }
    fn floor(&self) -> usize {
        self.floor
    }
    fn second_floor(&self) -> Option<usize> {
        Some(self.inerter_floor)
    }
    fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    fn validate(&self, floors: usize) -> Result<(), Invalid> {
        self.spring().validate(floors)?;
        non_negative("inertance", self.inertance_kg, "kg")?;
        if self.inertance_kg > MAX_INERTANCE_OVER_MASS * self.mass_kg {
            return Err(format!(
                "inertance {} kg is above {MAX_INERTANCE_OVER_MASS:e} times the absorber's mass: beyond any built inerter",
                show(self.inertance_kg)
            ).into());
        }
        if self.inerter_floor > floors {
            return Err(format!(
                "inerter floor {} does not exist (the building has floors 1 to {floors}; 0 is the ground)",
                self.inerter_floor
            )
            .into());
        }
        Ok(())
    }

    /// `√(k / (m + b))`: the mass and the inerter both ride on the spring.
    fn natural_frequency_rad_s(&self, _g: f64) -> f64 {
        (self.stiffness_n_per_m / (self.mass_kg + self.inertance_kg)).sqrt()
    }

    fn damping_ratio(&self, g: f64) -> f64 {
        self.damping_ns_per_m / (2.0 * (self.mass_kg + self.inertance_kg) * self.natural_frequency_rad_s(g))
    }

    fn parameters(&self) -> Vec<Parameter> {
        vec![
            Parameter { name: "stiffness_n_per_m", unit: "N/m", value: self.stiffness_n_per_m },
            Parameter { name: "damping_ns_per_m", unit: "N·s/m", value: self.damping_ns_per_m },
            Parameter { name: "inertance_kg", unit: "kg", value: self.inertance_kg },
            Parameter { name: "inerter_floor", unit: "-", value: self.inerter_floor as f64 },
        ]
    }

    fn stroke_measure(&self) -> StrokeMeasure {
        StrokeMeasure { key: "max_inerter_stroke_m", angle: false, coordinate: "x_m" }
    }

    #[inline(always)]
    fn stroke<T: Real>(&self, at: &Attachment, q: &[T]) -> T {
        self.spring().stroke(at, q)
    }

    fn damping_parameter(&self) -> usize {
        1
    }

    fn is_linear(&self, _equations: Equations) -> bool {
        true
    }

    /// `[m, k, c, b, 0]`: the spring-mass's, then the inertance.
    fn coefficients(&self, at: &Attachment) -> Coefficients {
        let mut c = self.spring().coefficients(at);
        c[3] = self.inertance_kg;
        c
    }

    #[inline(always)]
    fn add_terms<T: Real>(
        &self,
        c: &[T; COEFFICIENTS],
        at: &Attachment,
        s: StateRef<T>,
        a_g: T,
        mut r: Option<&mut [T]>,
        mut k: Option<(TangentWeights, &mut [T])>,
    ) {
        self.spring().add_terms(c, at, s, a_g, r.as_deref_mut(), k.as_mut().map(|(w, k)| (*w, &mut **k)));
        let (d, b) = (at.own, c[3]);
        let relative = match at.second {
            Some(i) => s.a[d] - s.a[i],
            None => s.a[d] - T::splat(0.0),
        };
        if let Some(r) = r {
            r[d] += b * relative;
            if let Some(i) = at.second {
                r[i] -= b * relative;
            }
        }
        if let Some((w, k)) = k {
            let e = T::splat(w.mass) * b;
            k[at.dd] += e;
            if let Some(i) = at.second {
                k[at.at(d, i)] -= e;
                k[at.at(i, d)] -= e;
                k[at.at(i, i)] += e;
            }
        }
    }

    /// The inerter adds no ground inertia: the tuned mass's influence alone.
    fn add_influence(&self, at: &Attachment, q: &[f64], b: &mut [f64]) {
        self.spring().add_influence(at, q, b);
    }

    /// The mass's and the inerter's flywheel energy `½ b (ẋ_d − ẋ_i)²`.
    fn kinetic_energy(&self, at: &Attachment, q: &[f64], v: &[f64]) -> f64 {
        let relative = v[at.own] - at.second.map_or(0.0, |i| v[i]);
        self.spring().kinetic_energy(at, q, v) + 0.5 * self.inertance_kg * relative * relative
    }

    fn potential_energy(&self, at: &Attachment, q: &[f64]) -> f64 {
        self.spring().potential_energy(at, q)
    }

    fn dissipation_power(&self, at: &Attachment, q: &[f64], v: &[f64]) -> f64 {
        self.spring().dissipation_power(at, q, v)
    }
}

/// How the inertance is given.
#[derive(Debug, Clone, Copy)]
enum Inertance {
    /// The inertance b itself, kg.
    Kilograms(f64),
    /// β = b / M_eq, the target mode's equivalent mass at the floor.
    Ratio(f64),
}

/// An inerter request: its inertance, the floor of its second terminal, and the manual
/// stiffness and damping, if given.
#[derive(Debug, Clone, Copy)]
pub struct Spec {
    /// (k, N/m; c, N·s/m) under `tuning = "manual"`.
    manual: Option<(f64, f64)>,
    inertance: Inertance,
    /// Floor of the inerter's second terminal (0: the ground).
    inerter_floor: usize,
}

impl Spec {
    fn inertance_kg(&self, t: &TuningTarget) -> f64 {
        match self.inertance {
            Inertance::Kilograms(b) => b,
            Inertance::Ratio(beta) => beta * t.equivalent_mass_kg,
        }
    }
}

impl DeviceSpec for Spec {
    type Device = Inerter;

    fn kind(&self) -> &'static str {
        "inerter"
    }

    fn manual(&self, t: &TuningTarget) -> Inerter {
        let (stiffness_n_per_m, damping_ns_per_m) = self.manual.unwrap_or((1.0, 0.0));
        Inerter {
            floor: t.floor,
            mass_kg: t.mass_kg,
            stiffness_n_per_m,
            damping_ns_per_m,
            inertance_kg: self.inertance_kg(t),
            inerter_floor: self.inerter_floor,
        }
    }

    /// `k = (m + b) ω_d²`, `c = 2ζ (m + b) ω_d`.
    fn tuned(&self, t: &TuningTarget, tuning: Tuning) -> Inerter {
        let w = tuning.frequency_ratio * t.omega_rad_s;
        let b = self.inertance_kg(t);
        let total = t.mass_kg + b;
        Inerter {
            floor: t.floor,
            mass_kg: t.mass_kg,
            stiffness_n_per_m: total * w * w,
            damping_ns_per_m: 2.0 * tuning.damping_ratio * total * w,
            inertance_kg: b,
            inerter_floor: self.inerter_floor,
        }
    }

    /// A tuned-mass rule is applied with `μ + β`: with its inerter to the ground, a TMDI on a
    /// force-excited primary is exactly a tuned mass of `m + b` (the inerter's reaction goes to
    /// the ground, not to the primary), so Den Hartog's fixed points hold with `μ + β`. Under
    /// base excitation, or with the inerter to a floor, it is the usual approximation.
    fn closed_form(&self, rule: &dyn Fn(f64) -> Tuning, mu: f64, t: &TuningTarget) -> Tuning {
        rule(mu + self.inertance_kg(t) / t.equivalent_mass_kg)
    }
}

/// The registry entry of `kind = "inerter"`: keys `inertance_kg` or `inertance_ratio` (β),
/// `inerter_floor`, and `stiffness_n_per_m`, `damping_ns_per_m` (manual).
pub struct Kind;

impl DeviceKind for Kind {
    type Spec = Spec;

    fn name(&self) -> &'static str {
        "inerter"
    }

    fn parse(&self, keys: &mut Keys, tuning: &str) -> Result<Spec, Invalid> {
        let stiffness = physical_key(keys, "stiffness_n_per_m", tuning, false)?;
        let damping = physical_key(keys, "damping_ns_per_m", tuning, true)?;
        let inertance = match (keys.take("inertance_kg"), keys.take("inertance_ratio")) {
            (Some(_), Some(_)) => return Err("give inertance_kg or inertance_ratio, not both".into()),
            (Some(b), None) => key_non_negative("inertance_kg", b).map(|()| Inertance::Kilograms(b))?,
            (None, Some(beta)) => key_non_negative("inertance_ratio", beta).map(|()| Inertance::Ratio(beta))?,
            (None, None) => return Err("an inerter needs inertance_kg or inertance_ratio (β = b / M_eq)".into()),
        };
        let floor = keys.take("inerter_floor").ok_or("an inerter needs inerter_floor (0 = the ground)")?;
        if !(floor >= 0.0 && floor.fract() == 0.0 && floor <= 1e3) {
            return Err(format!("inerter_floor = {} must be a floor number (0 = the ground)", show(floor)).into());
        }
        Ok(Spec { manual: stiffness.zip(damping), inertance, inerter_floor: floor as usize })
    }
}
