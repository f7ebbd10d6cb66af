//! Dynamic vibration absorbers: the pendulum and the spring-mass, as physical devices.

use crate::error::{Error, Result};
use crate::numbers::show;

/// Longest pendulum accepted, m: beyond anything built (the largest building pendulums are a
/// few tens of metres); a longer one is a units slip or a detuned design.
pub const MAX_PENDULUM_LENGTH_M: f64 = 100.0;
/// Shortest pendulum accepted, m: shorter ones leave the mass matrix singular to working
/// precision (its angle term m R² vanishes beside the floor masses).
pub const MIN_PENDULUM_LENGTH_M: f64 = 1e-3;

/// What kind of absorber, with its physical parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AbsorberKind {
    /// A point mass on a rigid rod of `length_m` pivoted on the floor, with a rotational
    /// damper of `damping_nms` (N·m·s) at the pivot.
    Pendulum { length_m: f64, damping_nms: f64 },
    /// A mass on a spring of `stiffness_n_per_m` and a dashpot of `damping_ns_per_m` to the floor.
    SpringMass { stiffness_n_per_m: f64, damping_ns_per_m: f64 },
}

/// An absorber of `mass_kg` attached to `floor` (1-based, counted from the ground up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Absorber {
    /// Floor it hangs from or stands on, 1-based.
    pub floor: usize,
    /// Moving mass in kg.
    pub mass_kg: f64,
    /// Kind and physical parameters.
    pub kind: AbsorberKind,
}

impl Absorber {
    /// Checks the physical parameters (positive mass, length, stiffness; non-negative damping).
    pub fn validate(&self, floors: usize) -> Result<()> {
        let bad = |msg: String| Err(Error::Model(msg));
        if self.floor == 0 || self.floor > floors {
            return bad(format!(
                "absorber floor {} does not exist (the building has floors 1 to {floors})",
                self.floor
            ));
        }
        if !(self.mass_kg.is_finite() && self.mass_kg > 0.0) {
            return bad(format!("absorber mass {} kg must be positive", show(self.mass_kg)));
        }
        let (stiff, damp, names) = match self.kind {
            AbsorberKind::Pendulum { length_m, damping_nms } => {
                (length_m, damping_nms, ("pendulum length", "m", "pendulum damping", "N·m·s"))
            }
            AbsorberKind::SpringMass { stiffness_n_per_m, damping_ns_per_m } => {
                (stiffness_n_per_m, damping_ns_per_m, ("absorber stiffness", "N/m", "absorber damping", "N·s/m"))
            }
        };
        if !(stiff.is_finite() && stiff > 0.0) {
            return bad(format!("{} {} {} must be positive", names.0, show(stiff), names.1));
        }
        if !(damp.is_finite() && damp >= 0.0) {
            return bad(format!("{} {} {} must be non-negative", names.2, show(damp), names.3));
        }
        if matches!(self.kind, AbsorberKind::Pendulum { .. }) && stiff < MIN_PENDULUM_LENGTH_M {
            return bad(format!(
                "pendulum length {} m is shorter than anything physical (limit {MIN_PENDULUM_LENGTH_M} m)",
                show(stiff)
            ));
        }
        if matches!(self.kind, AbsorberKind::Pendulum { .. }) && stiff > MAX_PENDULUM_LENGTH_M {
            return bad(format!(
                "pendulum length {} m is longer than anything physical (limit {MAX_PENDULUM_LENGTH_M} m)",
                show(stiff)
            ));
        }
        Ok(())
    }

    /// Small-angle natural frequency of the absorber on a fixed floor, rad/s.
    pub fn natural_frequency_rad_s(&self, gravity_m_s2: f64) -> f64 {
        match self.kind {
            AbsorberKind::Pendulum { length_m, .. } => (gravity_m_s2 / length_m).sqrt(),
            AbsorberKind::SpringMass { stiffness_n_per_m, .. } => (stiffness_n_per_m / self.mass_kg).sqrt(),
        }
    }

    /// Damping ratio relative to the absorber's own frequency (-).
    pub fn damping_ratio(&self, gravity_m_s2: f64) -> f64 {
        let w = self.natural_frequency_rad_s(gravity_m_s2);
        match self.kind {
            AbsorberKind::Pendulum { length_m, damping_nms } => {
                damping_nms / (2.0 * self.mass_kg * w * length_m * length_m)
            }
            AbsorberKind::SpringMass { damping_ns_per_m, .. } => damping_ns_per_m / (2.0 * self.mass_kg * w),
        }
    }

    /// The two physical parameters with their output names: `length_m`, `damping_nms` for a
    /// pendulum; `stiffness_n_per_m`, `damping_ns_per_m` for a spring-mass.
    pub fn physical(&self) -> [(&'static str, f64); 2] {
        match self.kind {
            AbsorberKind::Pendulum { length_m, damping_nms } => [("length_m", length_m), ("damping_nms", damping_nms)],
            AbsorberKind::SpringMass { stiffness_n_per_m, damping_ns_per_m } => {
                [("stiffness_n_per_m", stiffness_n_per_m), ("damping_ns_per_m", damping_ns_per_m)]
            }
        }
    }

    /// True for a pendulum.
    pub fn is_pendulum(&self) -> bool {
        matches!(self.kind, AbsorberKind::Pendulum { .. })
    }

    /// Name of the kind as used in scenarios and outputs.
    pub fn kind_name(&self) -> &'static str {
        match self.kind {
            AbsorberKind::Pendulum { .. } => "pendulum",
            AbsorberKind::SpringMass { .. } => "spring-mass",
        }
    }
}
