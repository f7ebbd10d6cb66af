//! The spring-mass absorber (a classical tuned mass): a mass joined to its floor by a spring
//! and a dashpot; its DOF is the mass's displacement relative to the ground (m).

use crate::error::Invalid;
use crate::lanes::Real;
use crate::model::device::{
    non_negative, positive, validate_common, Attachment, Coefficients, Device, Equations, Parameter, StrokeMeasure,
    COEFFICIENTS,
};
use crate::model::spec::{physical_key, DeviceKind, DeviceSpec, Keys, TuningTarget};
use crate::model::system::{StateRef, TangentWeights, Tuning};

/// A mass `mass_kg` on `floor` with a spring `stiffness_n_per_m` and a dashpot `damping_ns_per_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringMass {
    /// Floor it stands on, 1-based.
    pub floor: usize,
    /// Moving mass, kg.
    pub mass_kg: f64,
    /// Spring stiffness, N/m.
    pub stiffness_n_per_m: f64,
    /// Dashpot coefficient, N·s/m.
    pub damping_ns_per_m: f64,
}

impl Device for SpringMass {
    fn kind(&self) -> &'static str {
        "spring-mass"
    }
    fn floor(&self) -> usize {
        self.floor
    }
    fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    fn validate(&self, floors: usize) -> Result<(), Invalid> {
        validate_common(self.floor, self.mass_kg, floors)?;
        positive("absorber stiffness", self.stiffness_n_per_m, "N/m")?;
        non_negative("absorber damping", self.damping_ns_per_m, "N·s/m")
    }

    fn natural_frequency_rad_s(&self, _g: f64) -> f64 {
        (self.stiffness_n_per_m / self.mass_kg).sqrt()
    }

    fn damping_ratio(&self, g: f64) -> f64 {
        self.damping_ns_per_m / (2.0 * self.mass_kg * self.natural_frequency_rad_s(g))
    }

    fn parameters(&self) -> Vec<Parameter> {
        vec![
            Parameter { name: "stiffness_n_per_m", unit: "N/m", value: self.stiffness_n_per_m },
            Parameter { name: "damping_ns_per_m", unit: "N·s/m", value: self.damping_ns_per_m },
        ]
    }

    fn stroke_measure(&self) -> StrokeMeasure {
        StrokeMeasure { key: "max_spring_mass_stroke_m", angle: false, coordinate: "x_m" }
    }

    #[inline(always)]
    fn stroke<T: Real>(&self, at: &Attachment, q: &[T]) -> T {
        q[at.own] - q[at.floor]
    }

    fn damping_parameter(&self) -> usize {
        1
    }

    fn is_linear(&self, _equations: Equations) -> bool {
        true
    }

    /// `[m, k, c, 0, 0]`.
    fn coefficients(&self, _at: &Attachment) -> Coefficients {
        [self.mass_kg, self.stiffness_n_per_m, self.damping_ns_per_m, 0.0, 0.0]
    }

    // Always inlined: the registry's dispatch and the inerter both call it in the hot loop.
    #[inline(always)]
    fn add_terms<T: Real>(
        &self,
        c: &[T; COEFFICIENTS],
        at: &Attachment,
        s: StateRef<T>,
        a_g: T,
        r: Option<&mut [T]>,
        k: Option<(TangentWeights, &mut [T])>,
    ) {
        let [m, ks, damping, _, _] = *c;
        let (d, f) = (at.own, at.floor);
        if let Some(r) = r {
            let spring = ks * (s.q[d] - s.q[f]) + damping * (s.v[d] - s.v[f]);
            r[f] -= spring;
            r[d] = m * (s.a[d] + a_g) + spring;
        }
        if let Some((w, k)) = k {
            let e = T::splat(w.stiffness) * ks + T::splat(w.damping) * damping;
            k[at.ff] += e;
            k[at.fd] -= e;
            k[at.df] -= e;
            k[at.dd] += e + T::splat(w.mass) * m;
        }
    }

    fn add_influence(&self, at: &Attachment, _q: &[f64], b: &mut [f64]) {
        b[at.own] = self.mass_kg;
    }

    fn kinetic_energy(&self, at: &Attachment, _q: &[f64], v: &[f64]) -> f64 {
        0.5 * self.mass_kg * v[at.own] * v[at.own]
    }

    fn potential_energy(&self, at: &Attachment, q: &[f64]) -> f64 {
        0.5 * self.stiffness_n_per_m * (q[at.own] - q[at.floor]).powi(2)
    }

    fn dissipation_power(&self, at: &Attachment, _q: &[f64], v: &[f64]) -> f64 {
        self.damping_ns_per_m * (v[at.own] - v[at.floor]).powi(2)
    }
}

/// A spring-mass request: the manual stiffness and damping, if given.
#[derive(Debug, Clone, Copy)]
pub struct Spec {
    /// (k, N/m; c, N·s/m) under `tuning = "manual"`.
    manual: Option<(f64, f64)>,
}

impl DeviceSpec for Spec {
    type Device = SpringMass;

    fn kind(&self) -> &'static str {
        "spring-mass"
    }

    fn manual(&self, t: &TuningTarget) -> SpringMass {
        let (floor, mass_kg) = (t.floor, t.mass_kg);
        let (stiffness_n_per_m, damping_ns_per_m) = self.manual.unwrap_or((1.0, 0.0));
        SpringMass { floor, mass_kg, stiffness_n_per_m, damping_ns_per_m }
    }

    /// `k = m ω_d²`, `c = 2ζ m ω_d` (docs/model.md §4).
    fn tuned(&self, t: &TuningTarget, tuning: Tuning) -> SpringMass {
        let w = tuning.frequency_ratio * t.omega_rad_s;
        SpringMass {
            floor: t.floor,
            mass_kg: t.mass_kg,
            stiffness_n_per_m: t.mass_kg * w * w,
            damping_ns_per_m: 2.0 * tuning.damping_ratio * t.mass_kg * w,
        }
    }
}

/// The registry entry of `kind = "spring-mass"`: keys `stiffness_n_per_m`, `damping_ns_per_m` (manual).
pub struct Kind;

impl DeviceKind for Kind {
    type Spec = Spec;

    fn name(&self) -> &'static str {
        "spring-mass"
    }

    fn parse(&self, keys: &mut Keys, tuning: &str) -> Result<Spec, Invalid> {
        let stiffness = physical_key(keys, "stiffness_n_per_m", tuning, false)?;
        let damping = physical_key(keys, "damping_ns_per_m", tuning, true)?;
        Ok(Spec { manual: stiffness.zip(damping) })
    }
}
