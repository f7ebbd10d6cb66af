//! What a scenario asks of a device before its frequency and damping are chosen: a kind's keys
//! ([`Keys`]), the request ([`DeviceSpec`]) and the registry entry that reads it
//! ([`DeviceKind`]). A kind implements both in its own file; the registry
//! ([`devices`](super::devices)) wraps them.

use std::fmt::Debug;

use super::device::{Device, Equations, StrokeMeasure};
use super::system::Tuning;
use crate::error::Invalid;

/// The kind-specific keys of one `[[absorbers]]` entry, as numbers; a kind takes the keys it
/// knows and [`Keys::finish`] refuses any left over.
#[derive(Debug, Clone, Default)]
pub struct Keys {
    values: Vec<(String, f64)>,
}

impl Keys {
    /// Keys from `(name, value)` pairs.
    pub fn new(values: Vec<(String, f64)>) -> Self {
        Self { values }
    }

    /// Removes and returns key `name`.
    pub fn take(&mut self, name: &str) -> Option<f64> {
        let i = self.values.iter().position(|(k, _)| k == name)?;
        Some(self.values.remove(i).1)
    }

    /// The first key no one has taken yet.
    pub fn first_name(&self) -> Option<&str> {
        self.values.first().map(|(k, _)| k.as_str())
    }

    /// Fails on the first key no one took.
    pub fn finish(self, kind: &str) -> Result<(), Invalid> {
        match self.values.first() {
            Some((k, _)) => Err(Invalid::key(k, format!("{k} does not apply to {}", an_absorber_of(kind)))),
            None => Ok(()),
        }
    }
}

/// What a design needs to build one device: where, how heavy, and at which frequency and
/// damping ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TuningTarget {
    /// Floor, 1-based.
    pub floor: usize,
    /// Moving mass, kg.
    pub mass_kg: f64,
    /// Equivalent mass of the target mode at the floor, kg.
    pub equivalent_mass_kg: f64,
    /// Target mode's circular frequency, rad/s.
    pub omega_rad_s: f64,
    /// Gravity, m/s².
    pub gravity_m_s2: f64,
}

/// A validated request for one device of a kind, before its frequency and damping are chosen.
pub trait DeviceSpec: Debug + Clone + Send + Sync {
    /// The device it builds.
    type Device: Device;
    /// Kind name.
    fn kind(&self) -> &'static str;
    /// The mass the kind's own keys fix (the liquid column's `ρ A L`), kg; None when the
    /// scenario gives it by `mass_kg` or `mass_ratio`.
    fn own_mass_kg(&self) -> Option<f64> {
        None
    }
    /// True when the device's equations under `equations` are linear in the state (what the
    /// exact solution needs).
    fn linear_under(&self, _equations: Equations) -> bool {
        true
    }
    /// How the kind's stroke is measured (read off a device of the kind; it depends on no value).
    fn stroke_measure(&self) -> StrokeMeasure {
        let unit =
            TuningTarget { floor: 1, mass_kg: 1.0, equivalent_mass_kg: 1.0, omega_rad_s: 1.0, gravity_m_s2: 1.0 };
        self.manual(&unit).stroke_measure()
    }
    /// The device built from the scenario's physical values (`tuning = "manual"`) at `target`'s
    /// floor and mass.
    fn manual(&self, target: &TuningTarget) -> Self::Device;
    /// The device with frequency ratio and damping ratio `tuning` against `target`.
    fn tuned(&self, target: &TuningTarget, tuning: Tuning) -> Self::Device;
    /// The tuning a closed-form tuned-mass `rule` (a function of the mass ratio) gives this
    /// device of mass ratio `mu` (-): the rule itself for a tuned mass.
    fn closed_form(&self, rule: &dyn Fn(f64) -> Tuning, mu: f64, _target: &TuningTarget) -> Tuning {
        rule(mu)
    }
}

/// One kind in the registry: its name and how its keys are read.
pub trait DeviceKind: Sync {
    /// The request it reads.
    type Spec: DeviceSpec;
    /// Kind name as written in scenarios (`kind = "pendulum"`).
    fn name(&self) -> &'static str;
    /// Reads the kind's own keys; under `tuning = "manual"` the physical values must be given,
    /// under any other `tuning` (its label) they must be absent.
    fn parse(&self, keys: &mut Keys, tuning: &str) -> Result<Self::Spec, Invalid>;
}

/// "a pendulum absorber", "an inerter absorber".
pub fn an_absorber_of(kind: &str) -> String {
    let article = if kind.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
    format!("{article} {kind} absorber")
}

/// Takes a physical key: required under `tuning = "manual"`, refused under a rule. A value
/// given must be positive (`non_negative`: zero or positive).
pub fn physical_key(keys: &mut Keys, name: &str, tuning: &str, non_negative: bool) -> Result<Option<f64>, Invalid> {
    match (keys.take(name), tuning == "manual") {
        (Some(v), true) if non_negative => key_non_negative(name, v).map(|()| Some(v)),
        (Some(v), true) => key_positive(name, v).map(|()| Some(v)),
        (None, true) => Err(Invalid::key(name, format!("tuning = \"manual\" needs {name}"))),
        (Some(_), false) => Err(Invalid::key(
            name,
            format!("{name} is chosen by tuning = \"{tuning}\"; remove it or use tuning = \"manual\""),
        )),
        (None, false) => Ok(None),
    }
}

/// Fails unless scenario key `name = value` is finite and positive.
pub fn key_positive(name: &str, value: f64) -> Result<(), Invalid> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Invalid::key(name, format!("{name} = {} must be positive", crate::numbers::show(value))))
    }
}

/// Fails unless scenario key `name = value` is finite and zero or positive.
pub fn key_non_negative(name: &str, value: f64) -> Result<(), Invalid> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Invalid::key(name, format!("{name} = {} must be zero or positive", crate::numbers::show(value))))
    }
}
