//! The model's interface: the [`Model`] trait (residual, tangent, influence, energies) and the
//! state it is evaluated at, the tangent's weights, a device's [`Tuning`] and gravity.

use nalgebra::DMatrix;

use super::storeys::state::{PastCollapse, StoreyState};

/// Frequency ratio `f = ω_d / Ω` and damping ratio `ζ` of an absorber (both -): what the
/// closed-form rules and the optimisers choose, and what a [`DeviceSpec`](super::spec::DeviceSpec) turns into a device.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// Absorber frequency over the target mode's frequency.
    pub frequency_ratio: f64,
    /// Absorber damping ratio, relative to its own frequency.
    pub damping_ratio: f64,
}

/// Standard gravity used by default, m/s².
pub const STANDARD_GRAVITY_M_S2: f64 = 9.81;

/// A kinematic state: generalised displacements `q`, velocities `v`, accelerations `a`
/// (m, m/s, m/s² for translations; rad, rad/s, rad/s² for pendulum angles).
/// `T` holds one design (`f64`) or one per lane ([`crate::lanes`]).
#[derive(Debug)]
pub struct StateRef<'a, T = f64> {
    /// Displacements.
    pub q: &'a [T],
    /// Velocities.
    pub v: &'a [T],
    /// Accelerations.
    pub a: &'a [T],
}

// By hand: derived impls would ask `T: Copy` of references that are always copyable.
impl<T> Clone for StateRef<'_, T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for StateRef<'_, T> {}

/// Weights of the consistent tangent `K_T = s ∂r/∂q + d ∂r/∂q̇ + m ∂r/∂q̈`.
#[derive(Debug, Clone, Copy)]
pub struct TangentWeights {
    /// Weight of `∂r/∂q`.
    pub stiffness: f64,
    /// Weight of `∂r/∂q̇`.
    pub damping: f64,
    /// Weight of `∂r/∂q̈`.
    pub mass: f64,
}

impl TangentWeights {
    /// Weights that make the tangent the mass matrix `M(q)`.
    pub const MASS: Self = Self { stiffness: 0.0, damping: 0.0, mass: 1.0 };
    /// Weights that make the tangent `∂r/∂q̇` (the damping matrix).
    pub const DAMPING: Self = Self { stiffness: 0.0, damping: 1.0, mass: 0.0 };
    /// Weights that make the tangent `∂r/∂q` (the stiffness matrix).
    pub const STIFFNESS: Self = Self { stiffness: 1.0, damping: 0.0, mass: 0.0 };
}

/// Equations of motion relative to the ground, written as a residual
/// `r(q, q̇, q̈, a_g) = M(q) q̈ + f(q, q̇) + b(q) a_g = 0` (N, or N·m for angles).
///
/// The model owns its committed state (OpenSees' `commitState`): every evaluation reads the
/// last committed state and the trial state it is given, and changes nothing, so a step that
/// Newton cannot solve is retried (halved) from the committed state as it stands; the transient
/// driver calls [`Model::commit`] once a step (or a half step) has converged. An element whose
/// forces depend on its history (a yielding storey) keeps that history there; one without
/// history has nothing to commit. The yielding storeys ([`super::storeys`]) have one; the
/// fixed-size path ([`Packed`](super::packed::Packed)) and the reference integrators (Dop853,
/// the exact solution) step models without history only.
pub trait Model {
    /// Number of degrees of freedom.
    fn dof_count(&self) -> usize;
    /// Makes the converged state `s` at the end of a step the committed one, from which the next
    /// step's evaluations start. The default (no element with history) keeps nothing.
    fn commit(&mut self, s: StateRef) {
        let _ = s;
    }
    /// The yielding storeys' committed states, ground storey first (empty: no storey with
    /// history), what storey recorders read after each committed step.
    fn storeys(&self) -> &[StoreyState] {
        &[]
    }
    /// The storey (1-based) furthest beyond its yield drift at displacements `q`, with that
    /// drift over its yield drift (-): what a collapse is reported by. None without yielding
    /// storeys.
    fn critical_storey(&self, q: &[f64]) -> Option<(usize, f64)> {
        let _ = q;
        None
    }
    /// The lowest yielding storey whose committed drift is past its collapse drift
    /// ([`Building::collapse_drift_ratio`](crate::model::Building::collapse_drift_ratio)), if
    /// any: the run has collapsed even where Newton still converges. None without yielding storeys.
    fn past_collapse(&self) -> Option<PastCollapse> {
        None
    }
    /// Writes the residual into `r` for ground acceleration `a_g_m_s2`.
    fn residual(&self, s: StateRef, a_g_m_s2: f64, r: &mut [f64]);
    /// Writes the weighted tangent into `k` (overwriting it).
    fn tangent(&self, s: StateRef, a_g_m_s2: f64, w: TangentWeights, k: &mut DMatrix<f64>);
    /// Writes both the residual and the tangent at one state (one evaluation of shared terms).
    fn residual_and_tangent(&self, s: StateRef, a_g_m_s2: f64, w: TangentWeights, r: &mut [f64], k: &mut DMatrix<f64>) {
        self.residual(s, a_g_m_s2, r);
        self.tangent(s, a_g_m_s2, w, k);
    }
    /// Writes the excitation influence `b(q) = ∂r/∂a_g` (kg, or kg·m for angles).
    fn influence(&self, q: &[f64], b: &mut [f64]);
    /// Kinetic energy relative to the ground, J.
    fn kinetic_energy(&self, q: &[f64], v: &[f64]) -> f64;
    /// Potential energy (springs and pendulum gravity), J.
    fn potential_energy(&self, q: &[f64]) -> f64;
    /// Power dissipated in all dampers, W.
    fn dissipation_power(&self, q: &[f64], v: &[f64]) -> f64;
    /// The influence into `b` and the energies at one state, in one pass (what an energy
    /// recorder reads every step).
    fn energies(&self, q: &[f64], v: &[f64], b: &mut [f64]) -> Energies {
        self.influence(q, b);
        Energies {
            kinetic_j: self.kinetic_energy(q, v),
            potential_j: self.potential_energy(q),
            dissipation_w: self.dissipation_power(q, v),
        }
    }
}

/// Kinetic and potential energy (J) and dissipated power (W) at one state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Energies {
    /// Kinetic energy relative to the ground, J.
    pub kinetic_j: f64,
    /// Potential energy, J.
    pub potential_j: f64,
    /// Power dissipated in the dampers, W.
    pub dissipation_w: f64,
}

impl std::ops::Add for Energies {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            kinetic_j: self.kinetic_j + o.kinetic_j,
            potential_j: self.potential_j + o.potential_j,
            dissipation_w: self.dissipation_w + o.dissipation_w,
        }
    }
}
