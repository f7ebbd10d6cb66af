//! The registry of device kinds: one file per kind (its device, its request and its entry), and
//! here its variant in [`AnyDevice`] and [`AnySpec`] and its entry in the kinds' list: one line
//! in `kinds!`. Scenarios find a kind by its name ([`kind`]); everything else sees only the
//! [`Device`] trait, an [`Absorber`] and an [`AnySpec`].

pub mod inerter;
pub mod liquid_column;
pub mod pendulum;
pub mod spring_mass;

// The signature types of `Device`, for the delegations enum_dispatch writes.
use super::device::{Attachment, Coefficients, Device, Equations, Parameter, StrokeMeasure, COEFFICIENTS};
use super::spec::{DeviceKind, DeviceSpec, Keys, TuningTarget};
use super::system::{Energies, StateRef, TangentWeights, Tuning};
use crate::error::Invalid;
use crate::lanes::Real;
use inerter::Inerter;
use liquid_column::LiquidColumn;
use pendulum::Pendulum;
use spring_mass::SpringMass;

/// The registration of every kind, `Variant(file)` in the order the documentation lists them:
/// the variant of [`AnyDevice`] and [`AnySpec`], and the entry of [`kind`].
macro_rules! kinds {
    ($($variant:ident($file:ident)),* $(,)?) => {
        /// `$body` with `$d` bound to the device of every variant: the match enum_dispatch writes.
        macro_rules! each_kind {
            ($device:expr, $d:ident => $body:expr) => {
                match $device {
                    $(AnyDevice::$variant($d) => $body,)*
                }
            };
        }

        /// The request of any registered kind, as a scenario's `[[absorbers]]` entry reads it.
        #[derive(Debug, Clone, Copy)]
        pub enum AnySpec {
            $(
                #[doc = concat!("A request for a [`", stringify!($variant), "`].")]
                $variant($file::Spec),
            )*
        }

        /// `$body` with `$s` bound to the request of every variant, its device wrapped.
        macro_rules! each_spec {
            ($spec:expr, $s:ident => $body:expr) => {
                match $spec {
                    $(AnySpec::$variant($s) => $body,)*
                }
            };
        }

        /// Every kind, in the order the documentation lists them.
        static KINDS: &[Kind] = &[
            $(Kind {
                name: || $file::Kind.name(),
                parse: |keys, tuning| $file::Kind.parse(keys, tuning).map(AnySpec::$variant),
            },)*
        ];
    };
}

kinds! { Pendulum(pendulum), SpringMass(spring_mass), Inerter(inerter), LiquidColumn(liquid_column) }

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

/// [`DeviceSpec`]'s methods for a request of any kind, the devices built wrapped in an
/// [`Absorber`].
impl AnySpec {
    /// Kind name.
    pub fn kind(&self) -> &'static str {
        each_spec!(self, s => s.kind())
    }

    /// [`DeviceSpec::own_mass_kg`], kg.
    pub fn own_mass_kg(&self) -> Option<f64> {
        each_spec!(self, s => s.own_mass_kg())
    }

    /// [`DeviceSpec::linear_under`].
    pub fn linear_under(&self, equations: Equations) -> bool {
        each_spec!(self, s => s.linear_under(equations))
    }

    /// [`DeviceSpec::stroke_measure`].
    pub fn stroke_measure(&self) -> StrokeMeasure {
        each_spec!(self, s => s.stroke_measure())
    }

    /// [`DeviceSpec::manual`]: the device from the scenario's physical values at `target`'s
    /// floor and mass.
    pub fn manual(&self, target: &TuningTarget) -> Absorber {
        each_spec!(self, s => Absorber::new(s.manual(target)))
    }

    /// [`DeviceSpec::tuned`]: the device with frequency and damping ratios `tuning`.
    pub fn tuned(&self, target: &TuningTarget, tuning: Tuning) -> Absorber {
        each_spec!(self, s => Absorber::new(s.tuned(target, tuning)))
    }

    /// [`DeviceSpec::closed_form`]: the tuning a closed-form tuned-mass `rule` gives this
    /// request at mass ratio `mu` (-).
    pub fn closed_form(&self, rule: &dyn Fn(f64) -> Tuning, mu: f64, target: &TuningTarget) -> Tuning {
        each_spec!(self, s => s.closed_form(rule, mu, target))
    }
}

/// A registered kind: its name and how its keys are read.
pub struct Kind {
    name: fn() -> &'static str,
    parse: fn(&mut Keys, &str) -> Result<AnySpec, Invalid>,
}

impl Kind {
    /// Kind name as written in scenarios (`kind = "pendulum"`).
    pub fn name(&self) -> &'static str {
        (self.name)()
    }

    /// Reads the kind's own keys ([`DeviceKind::parse`]).
    pub fn parse(&self, keys: &mut Keys, tuning: &str) -> Result<AnySpec, Invalid> {
        (self.parse)(keys, tuning)
    }
}

/// The kind named `name` (as written in scenarios).
pub fn kind(name: &str) -> Option<&'static Kind> {
    KINDS.iter().find(|k| k.name() == name)
}

/// Every kind's name.
pub fn names() -> Vec<&'static str> {
    KINDS.iter().map(Kind::name).collect()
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
