//! The device interface: everything attached to the building (an absorber of any kind) is a
//! [`Device`] that adds its own DOFs, residual rows, tangent entries, influence and energies to
//! the assembled [`Structure`](super::structure::Structure), and names its own parameters and measures.
//! A kind is found by name in the [registry](super::devices); nothing outside a kind's own
//! file matches on the kind.

use std::fmt::Debug;

use super::system::{Energies, StateRef, TangentWeights};
use crate::error::Invalid;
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
/// The registry's [`AnyDevice`](super::devices::AnyDevice) dispatches it statically (a `match`, no vtable, in the hot loop).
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
    fn validate(&self, floors: usize) -> Result<(), Invalid>;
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

/// Fails unless `value` is finite and positive; names the parameter and its unit.
pub fn positive(what: &str, value: f64, unit: &str) -> Result<(), Invalid> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Invalid::key(what, format!("{what} {} {unit} must be positive", crate::numbers::show(value))))
    }
}

/// Fails unless `value` is finite and non-negative; names the parameter and its unit.
pub fn non_negative(what: &str, value: f64, unit: &str) -> Result<(), Invalid> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Invalid::key(what, format!("{what} {} {unit} must be non-negative", crate::numbers::show(value))))
    }
}

/// Fails unless `value` lies in `[lo, hi]`; names the parameter, its unit and the range.
pub fn within(what: &str, value: f64, unit: &str, (lo, hi): (f64, f64)) -> Result<(), Invalid> {
    if value >= lo && value <= hi {
        Ok(())
    } else {
        Err(Invalid::key(
            what,
            format!(
                "{what} {} {unit} is outside the range accepted, {lo:e} to {hi:e} {unit}",
                crate::numbers::show(value)
            ),
        ))
    }
}

/// Largest damping ratio of a device (far past critical: the device is locked to its floor), -.
pub const MAX_DAMPING_RATIO: f64 = 10.0;

/// A device's own checks against a building of `floors` floors, then the damping limit.
pub fn check_device(device: &dyn Device, floors: usize, gravity_m_s2: f64) -> Result<(), Invalid> {
    device.validate(floors)?;
    check_damping_ratio(device, gravity_m_s2)
}

/// Refuses a device damped so heavily it would be locked to its floor (a damping ratio above
/// [`MAX_DAMPING_RATIO`]), naming its damping parameter.
fn check_damping_ratio(device: &dyn Device, gravity_m_s2: f64) -> Result<(), Invalid> {
    let zeta = device.damping_ratio(gravity_m_s2);
    if zeta <= MAX_DAMPING_RATIO {
        return Ok(());
    }
    let p = device.parameters()[device.damping_parameter()];
    Err(Invalid::key(
        p.name,
        format!(
            "{} = {} gives a damping ratio of {} (limit {MAX_DAMPING_RATIO}): the absorber would be locked to its floor",
            p.name,
            crate::numbers::show(crate::numbers::tidy(p.value)),
            crate::numbers::show(crate::numbers::tidy(zeta))
        ),
    ))
}

/// The checks every device shares: its floor exists and its mass is positive.
pub fn validate_common(floor: usize, mass_kg: f64, floors: usize) -> Result<(), Invalid> {
    if floor == 0 || floor > floors {
        return Err(Invalid::key(
            "floor",
            format!("absorber floor {floor} does not exist (the building has floors 1 to {floors})"),
        ));
    }
    if !(mass_kg.is_finite() && mass_kg > 0.0) {
        return Err(Invalid::key(
            "absorber mass",
            format!("absorber mass {} kg must be positive", crate::numbers::show(mass_kg)),
        ));
    }
    Ok(())
}
