//! The registry of device kinds: one file per kind, and here its variant in [`AnyDevice`] and
//! its entry in `KINDS`. Scenarios find a kind by its name; everything else sees only the
//! [`Device`] trait.

pub mod inerter;
pub mod liquid_column;
pub mod pendulum;
pub mod spring_mass;

// The signature types of `Device`, for the delegations enum_dispatch writes.
use super::device::{Attachment, Coefficients, Device, DeviceKind, Parameter, StrokeMeasure, COEFFICIENTS};
use super::{Energies, Equations, StateRef, TangentWeights};
use crate::lanes::Real;
use inerter::Inerter;
use liquid_column::LiquidColumn;
use pendulum::Pendulum;
use spring_mass::SpringMass;

/// A device of any registered kind: one variant per kind (the registration), dispatched by a
/// `match` that enum_dispatch writes for every `Device` method.
#[enum_dispatch::enum_dispatch(Device)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyDevice {
    /// `kind = "pendulum"`.
    Pendulum,
    /// `kind = "spring-mass"`.
    SpringMass,
    /// `kind = "inerter"`.
    Inerter,
    /// `kind = "liquid-column"`.
    LiquidColumn,
}

/// `$body` with `$d` bound to the device of every variant: the match enum_dispatch writes.
macro_rules! each_kind {
    ($device:expr, $d:ident => $body:expr) => {
        match $device {
            AnyDevice::Pendulum($d) => $body,
            AnyDevice::SpringMass($d) => $body,
            AnyDevice::Inerter($d) => $body,
            AnyDevice::LiquidColumn($d) => $body,
        }
    };
}

/// The hot-loop methods, always inlined into the fixed-size kernel ([`super::Packed`]) and its
/// recorder, where the calls enum_dispatch writes stay calls.
impl AnyDevice {
    /// [`Device::add_terms`], inlined.
    #[inline(always)]
    pub fn add_terms_inlined<T: Real>(
        &self,
        c: &[T; COEFFICIENTS],
        at: &Attachment,
        s: StateRef<T>,
        a_g_m_s2: T,
        r: Option<&mut [T]>,
        k: Option<(TangentWeights, &mut [T])>,
    ) {
        each_kind!(self, d => d.add_terms(c, at, s, a_g_m_s2, r, k))
    }

    /// [`Device::stroke`], inlined.
    #[inline(always)]
    pub fn stroke_inlined<T: Real>(&self, at: &Attachment, q: &[T]) -> T {
        each_kind!(self, d => d.stroke(at, q))
    }
}

/// Every kind, in the order the documentation lists them.
static KINDS: [&dyn DeviceKind; 4] = [&pendulum::Kind, &spring_mass::Kind, &inerter::Kind, &liquid_column::Kind];

/// The kind named `name` (as written in scenarios).
pub fn kind(name: &str) -> Option<&'static dyn DeviceKind> {
    KINDS.iter().copied().find(|k| k.name() == name)
}

/// Every kind's name.
pub fn names() -> Vec<&'static str> {
    KINDS.iter().map(|k| k.name()).collect()
}
