//! The device interface: everything attached to the building (an absorber of any kind) is a
//! [`Device`] that adds its own DOFs, residual rows, tangent entries, influence and energies to
//! the assembled [`Structure`](super::Structure), and names its own parameters and measures.
//! A kind is found by name in the [registry](super::devices); nothing outside a kind's own
//! file matches on the kind.

use std::fmt::Debug;

use super::devices::AnyDevice;
use super::{Energies, StateRef, TangentWeights, Tuning};
use crate::lanes::Real;

/// How many numbers a device's equations read ([`Device::coefficients`]).
pub const COEFFICIENTS: usize = 5;

/// A device's coefficients ([`Device::coefficients`]).
pub type Coefficients = [f64; COEFFICIENTS];

/// Which equations the devices use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Equations {
    /// Full nonlinear dynamics (the pendulum's large angles, the liquid column's quadratic
    /// head loss).
    Nonlinear,
    /// Small-amplitude linearised equations (the pendulum as a tuned mass on `x + R θ`, the
    /// liquid column with its stated equivalent linear damping).
    Linear,
}

/// Where a device sits among the assembled model's DOFs, and the equations it uses.
#[derive(Debug, Clone, Copy)]
pub struct Attachment {
    /// Index of the device's own DOF.
    pub own: usize,
    /// DOF index of the floor it stands on.
    pub floor: usize,
    /// DOF index of a second floor it couples to (None: the ground, or no second floor).
    pub second: Option<usize>,
    /// DOF count of the whole model (the tangent is `n × n`, column-major).
    pub n: usize,
    /// Flat tangent indices of (floor, floor), (floor, own), (own, floor), (own, own).
    pub ff: usize,
    /// See `ff`.
    pub fd: usize,
    /// See `ff`.
    pub df: usize,
    /// See `ff`.
    pub dd: usize,
    /// Equations in use.
    pub equations: Equations,
    /// Gravity, m/s².
    pub gravity_m_s2: f64,
}

impl Attachment {
    /// Flat column-major index of tangent entry (i, j).
    pub fn at(&self, i: usize, j: usize) -> usize {
        i + j * self.n
    }

    /// True for the nonlinear equations.
    pub fn nonlinear(&self) -> bool {
        self.equations == Equations::Nonlinear
    }
}

/// A physical parameter of a device as every output shows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameter {
    /// Output key, with its unit in the name (`length_m`).
    pub name: &'static str,
    /// Unit as printed (`m`, `N·m·s`).
    pub unit: &'static str,
    /// Value in that unit.
    pub value: f64,
}

/// How a device's stroke (its motion relative to its floor) is measured and reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StrokeMeasure {
    /// Summary key of the largest stroke of this kind (`max_pendulum_angle_deg`).
    pub key: &'static str,
    /// Whether the stroke is an angle (kept in rad, reported in degrees).
    pub angle: bool,
    /// History column suffix of the device's own DOF (`theta_rad`, `x_m`).
    pub coordinate: &'static str,
}

/// A device attached to the building: its equations relative to the ground, written as its
/// contributions to the residual `r = M(q) q̈ + f(q, q̇) + b(q) a_g` (N, or N·m for angles).
/// The registry's [`AnyDevice`] dispatches it statically (a `match`, no vtable, in the hot loop).
#[enum_dispatch::enum_dispatch]
pub trait Device: Debug + Send + Sync {
    /// Kind as written in scenarios and outputs (`pendulum`).
    fn kind(&self) -> &'static str;
    /// Floor it stands on or hangs from, 1-based.
    fn floor(&self) -> usize;
    /// Second floor it couples to (1-based; 0 = the ground), where it has one.
    fn second_floor(&self) -> Option<usize> {
        None
    }
    /// Moving mass, kg.
    fn mass_kg(&self) -> f64;
    /// Checks the physical parameters against a building of `floors` floors; the message
    /// names the parameter and its unit.
    fn validate(&self, floors: usize) -> Result<(), String>;
    /// Small-amplitude natural frequency on a fixed floor, rad/s.
    fn natural_frequency_rad_s(&self, gravity_m_s2: f64) -> f64;
    /// Damping ratio (of the linearised device) relative to its own frequency, -.
    fn damping_ratio(&self, gravity_m_s2: f64) -> f64;
    /// Its physical parameters, in output order.
    fn parameters(&self) -> Vec<Parameter>;
    /// How its stroke is measured.
    fn stroke_measure(&self) -> StrokeMeasure;
    /// Its stroke (m, or rad for an angle) at displacements `q`, lanewise.
    fn stroke<T: Real>(&self, at: &Attachment, q: &[T]) -> T
    where
        Self: Sized;
    /// What is implausible about a response whose largest |stroke| is `stroke` (m or rad) and
    /// largest |velocity| of its own DOF `velocity` (m/s or rad/s), each as the end of a sentence
    /// that starts with the device (`swung past 90 degrees ...`); empty when it is fine.
    fn response_warnings(&self, _stroke: f64, _velocity: f64) -> Vec<String> {
        Vec::new()
    }
    /// The damping parameter a measured response identifies (index into [`Device::parameters`]).
    fn damping_parameter(&self) -> usize;
    /// True when its equations in `equations` are linear in the state.
    fn is_linear(&self, equations: Equations) -> bool;
    /// Its parameters as the numbers [`Device::add_terms`] reads (a kind's own order, products
    /// formed once), for a device at `at`.
    fn coefficients(&self, at: &Attachment) -> Coefficients;
    /// Adds the residual rows into `r` and the weighted tangent entries into `k` (flat,
    /// column-major `n × n`) of a device of this kind with coefficients `c`, computing shared
    /// terms once for both. `T` holds one design per lane (`f64`: one design, with
    /// `c = self.coefficients(at)`); only the kind of `self` is read — never its fields, which
    /// are lane 0's — so one device dispatches the lanes of several designs. The tangent
    /// entries that depend on the state lie in the row and column of its own DOF: the fixed-size
    /// path inverts the rest only when the step size changes ([`crate::model::Packed::varying_dof`]).
    fn add_terms<T: Real>(
        &self,
        c: &[T; COEFFICIENTS],
        at: &Attachment,
        s: StateRef<T>,
        a_g_m_s2: T,
        r: Option<&mut [T]>,
        k: Option<(TangentWeights, &mut [T])>,
    ) where
        Self: Sized;
    /// Adds its part of the excitation influence `∂r/∂a_g` (kg, or kg·m for angles).
    fn add_influence(&self, at: &Attachment, q: &[f64], b: &mut [f64]);
    /// Its kinetic energy beyond the floor's, relative to the ground, J.
    fn kinetic_energy(&self, at: &Attachment, q: &[f64], v: &[f64]) -> f64;
    /// Its potential energy, J.
    fn potential_energy(&self, at: &Attachment, q: &[f64]) -> f64;
    /// Power dissipated in its dampers, W.
    fn dissipation_power(&self, at: &Attachment, q: &[f64], v: &[f64]) -> f64;
    /// Its influence (into `b`) and energies in one call (one dispatch per step for the
    /// energy recorder).
    fn add_energies(&self, at: &Attachment, q: &[f64], v: &[f64], b: &mut [f64]) -> Energies {
        self.add_influence(at, q, b);
        Energies {
            kinetic_j: self.kinetic_energy(at, q, v),
            potential_j: self.potential_energy(at, q),
            dissipation_w: self.dissipation_power(at, q, v),
        }
    }
}

/// A device of any registered kind: what designs, models and outputs hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Absorber(AnyDevice);

impl Absorber {
    /// Wraps a device of a registered kind.
    pub fn new(device: impl Into<AnyDevice>) -> Self {
        Self(device.into())
    }

    /// The device, statically dispatched (for the hot loops).
    pub fn device(&self) -> &AnyDevice {
        &self.0
    }

    /// The value of physical parameter `name` (in its unit), if the device has it.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.parameters().iter().find(|p| p.name == name).map(|p| p.value)
    }
}

impl std::ops::Deref for Absorber {
    type Target = dyn Device;
    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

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
    pub fn finish(self, kind: &str) -> Result<(), String> {
        match self.values.first() {
            Some((k, _)) => Err(format!("{k} does not apply to {}", an_absorber_of(kind))),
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
pub trait DeviceSpec: Debug + Send + Sync {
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
    fn manual(&self, target: &TuningTarget) -> Absorber;
    /// The device with frequency ratio and damping ratio `tuning` against `target`.
    fn tuned(&self, target: &TuningTarget, tuning: Tuning) -> Absorber;
    /// The tuning a closed-form tuned-mass `rule` (a function of the mass ratio) gives this
    /// device of mass ratio `mu` (-): the rule itself for a tuned mass.
    fn closed_form(&self, rule: &dyn Fn(f64) -> Tuning, mu: f64, _target: &TuningTarget) -> Tuning {
        rule(mu)
    }
}

/// One kind in the registry: its name and how its keys are read.
pub trait DeviceKind: Sync {
    /// Kind name as written in scenarios (`kind = "pendulum"`).
    fn name(&self) -> &'static str;
    /// Reads the kind's own keys; under `tuning = "manual"` the physical values must be given,
    /// under any other `tuning` (its label) they must be absent.
    fn parse(&self, keys: &mut Keys, tuning: &str) -> Result<Box<dyn DeviceSpec>, String>;
}

/// "a pendulum absorber", "an inerter absorber".
pub fn an_absorber_of(kind: &str) -> String {
    let article = if kind.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
    format!("{article} {kind} absorber")
}

/// Takes a physical key: required under `tuning = "manual"`, refused under a rule. A value
/// given must be positive (`non_negative`: zero or positive).
pub fn physical_key(keys: &mut Keys, name: &str, tuning: &str, non_negative: bool) -> Result<Option<f64>, String> {
    match (keys.take(name), tuning == "manual") {
        (Some(v), true) if non_negative => key_non_negative(name, v).map(|()| Some(v)),
        (Some(v), true) => key_positive(name, v).map(|()| Some(v)),
        (None, true) => Err(format!("tuning = \"manual\" needs {name}")),
        (Some(_), false) => {
            Err(format!("{name} is chosen by tuning = \"{tuning}\"; remove it or use tuning = \"manual\""))
        }
        (None, false) => Ok(None),
    }
}

/// Fails unless scenario key `name = value` is finite and positive.
pub fn key_positive(name: &str, value: f64) -> Result<(), String> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(format!("{name} = {} must be positive", crate::numbers::show(value)))
    }
}

/// Fails unless scenario key `name = value` is finite and zero or positive.
pub fn key_non_negative(name: &str, value: f64) -> Result<(), String> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(format!("{name} = {} must be zero or positive", crate::numbers::show(value)))
    }
}

/// Fails unless `value` is finite and positive; names the parameter and its unit.
pub fn positive(what: &str, value: f64, unit: &str) -> Result<(), String> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(format!("{what} {} {unit} must be positive", crate::numbers::show(value)))
    }
}

/// Fails unless `value` is finite and non-negative; names the parameter and its unit.
pub fn non_negative(what: &str, value: f64, unit: &str) -> Result<(), String> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(format!("{what} {} {unit} must be non-negative", crate::numbers::show(value)))
    }
}

/// Fails unless `value` lies in `[lo, hi]`; names the parameter, its unit and the range.
pub fn within(what: &str, value: f64, unit: &str, (lo, hi): (f64, f64)) -> Result<(), String> {
    if value >= lo && value <= hi {
        Ok(())
    } else {
        Err(format!(
            "{what} {} {unit} is outside the range accepted, {lo:e} to {hi:e} {unit}",
            crate::numbers::show(value)
        ))
    }
}

/// Largest damping ratio of a device (far past critical: the device is locked to its floor), -.
pub const MAX_DAMPING_RATIO: f64 = 10.0;

/// A device's own checks against a building of `floors` floors, then the damping limit.
pub fn check_device(device: &dyn Device, floors: usize, gravity_m_s2: f64) -> Result<(), String> {
    device.validate(floors)?;
    check_damping_ratio(device, gravity_m_s2)
}

/// Refuses a device damped so heavily it would be locked to its floor (a damping ratio above
/// [`MAX_DAMPING_RATIO`]), naming its damping parameter.
fn check_damping_ratio(device: &dyn Device, gravity_m_s2: f64) -> Result<(), String> {
    let zeta = device.damping_ratio(gravity_m_s2);
    if zeta <= MAX_DAMPING_RATIO {
        return Ok(());
    }
    let p = device.parameters()[device.damping_parameter()];
    Err(format!(
        "{} = {} gives a damping ratio of {} (limit {MAX_DAMPING_RATIO}): the absorber would be locked to its floor",
        p.name,
        crate::numbers::show(crate::numbers::tidy(p.value)),
        crate::numbers::show(crate::numbers::tidy(zeta))
    ))
}

/// The checks every device shares: its floor exists and its mass is positive.
pub fn validate_common(floor: usize, mass_kg: f64, floors: usize) -> Result<(), String> {
    if floor == 0 || floor > floors {
        return Err(format!("absorber floor {floor} does not exist (the building has floors 1 to {floors})"));
    }
    if !(mass_kg.is_finite() && mass_kg > 0.0) {
        return Err(format!("absorber mass {} kg must be positive", crate::numbers::show(mass_kg)));
    }
    Ok(())
}
