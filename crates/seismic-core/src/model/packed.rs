//! A [`Structure`]'s equations with its DOF count `N` fixed at compile time and no allocation:
//! the form the fixed-size integrator ([`crate::solver::lockstep`]) steps, for one design
//! (`T = f64`) or for several designs of the same layout stepped in lockstep, one per lane of
//! `T` ([`crate::lanes`]). Every device adds its terms through [`Device::add_terms`], the same
//! code the general model uses.

use super::device::{Attachment, Device, COEFFICIENTS};
use super::devices::AnyDevice;
use super::floors::{Floors, Mass};
use super::storeys::YieldingStoreys;
use super::structure::Structure;
use super::system::{Model, StateRef, TangentWeights};
use crate::lanes::Real;

/// Largest DOF count the fixed-size path is compiled for; larger models take the general one.
pub const MAX_PACKED_DOFS: usize = 6;

/// One device of the packed model: its kind (lane 0's device dispatches every lane), where it
/// sits, and every lane's coefficients.
#[derive(Debug, Clone)]
struct PackedDevice<T> {
    kind: AnyDevice,
    at: Attachment,
    coefficients: [T; COEFFICIENTS],
}

/// Building plus devices of `T::LANES` designs with the same layout, `N` DOFs.
#[derive(Debug, Clone)]
pub struct Packed<T: Real, const N: usize> {
    floors: usize,
    floor_masses_kg: [T; N],
    /// Building stiffness, N/m, and damping, N·s/m, row `i` of the floors (symmetric).
    stiffness: [[T; N]; N],
    damping: [[T; N]; N],
    devices: Vec<PackedDevice<T>>,
    /// Every lane's yielding storeys, with their committed states (the model's history).
    storeys: YieldingStoreys,
    linear: bool,
    /// The one DOF whose tangent row and column change with the state, where exactly one
    /// device is nonlinear (its own DOF; see [`Packed::varying_dof`]).
    varying: Option<usize>,
}

/// True when `a` and `b` have the same DOFs, device kinds, attachments and equations, each
/// device linear or not alike (a liquid column without head loss is linear under the nonlinear
/// equations):
/// what lets them share lanes.
fn same_layout(a: &Structure, b: &Structure) -> bool {
    a.floor_count() == b.floor_count()
        && a.storey_laws().len() == b.storey_laws().len()
        && a.equations() == b.equations()
        && a.absorbers().len() == b.absorbers().len()
        && a.absorbers().iter().zip(b.absorbers()).all(|(x, y)| {
            // Device by device: which one is nonlinear decides the condensed tangent's DOF, and
            // a kind's linearity may hang on a value (a liquid column's head loss).
            x.kind() == y.kind() && x.device().is_linear(a.equations()) == y.device().is_linear(b.equations())
        })
        && a.attachments().iter().zip(b.attachments()).all(|(x, y)| {
            (x.own, x.floor, x.second, x.gravity_m_s2.to_bits()) == (y.own, y.floor, y.second, y.gravity_m_s2.to_bits())
        })
}

impl<T: Real, const N: usize> Packed<T, N> {
    /// Packs `designs`, one per lane (at most `T::LANES`; lanes beyond them repeat the first).
    /// None unless every design has `N` DOFs, the layout of the first (yielding storeys or
    /// not alike) and lumped floor masses (a full mass matrix takes the general model). Yielding
    /// storeys start at rest.
    pub fn new(designs: &[&Structure]) -> Option<Self> {
        let first = *designs.first()?;
        let lumped: Vec<&[f64]> = designs.iter().map(|d| d.floor_mass().lumped()).collect::<Option<_>>()?;
        if designs.len() > T::LANES
            || first.dof_count() != N
            || !designs.iter().all(|d| d.dof_count() == N && same_layout(first, d))
        {
            return None;
        }
        let design = |l: usize| designs.get(l).copied().unwrap_or(first);
        let nf = first.floor_count();
        let mut floor_masses_kg = [T::splat(0.0); N];
        let (mut stiffness, mut damping) = ([[T::splat(0.0); N]; N], [[T::splat(0.0); N]; N]);
        for i in 0..nf {
            floor_masses_kg[i] = T::from_fn(|l| lumped.get(l).unwrap_or(&lumped[0])[i]);
            for j in 0..nf {
                stiffness[i][j] = T::from_fn(|l| design(l).building_stiffness()[(i, j)]);
                damping[i][j] = T::from_fn(|l| design(l).building_damping()[(i, j)]);
            }
        }
        let devices: Vec<PackedDevice<T>> = (0..first.absorbers().len())
            .map(|d| {
                let at = first.attachments()[d];
                PackedDevice {
                    kind: *first.absorbers()[d].device(),
                    at,
                    coefficients: std::array::from_fn(|k| T::from_fn(|l| design(l).coefficients()[d][k])),
                }
            })
            .collect();
        let storeys = YieldingStoreys::new(T::LANES, |l| (design(l).storey_laws(), design(l).collapse_drift_m()));
        let mut nonlinear = devices.iter().filter(|d| !d.kind.is_linear(d.at.equations));
        // A yielding storey's tangent lies in its floors' rows: no single row varies then.
        let varying = match (nonlinear.next(), nonlinear.next(), storeys.count()) {
            (Some(d), None, 0) => Some(d.at.own),
            _ => None,
        };
        let linear = first.is_linear();
        Some(Self { floors: nf, floor_masses_kg, stiffness, damping, devices, storeys, linear, varying })
    }

    /// True when every device's equations are linear and no storey yields: the tangent is then
    /// the same at every state (for a given step).
    pub fn is_linear(&self) -> bool {
        self.linear
    }

    /// True when the only state-dependent terms are the yielding storeys' (every device
    /// linear): the tangent then changes only where a storey's tangent does.
    pub fn only_storeys_vary(&self) -> bool {
        self.storeys.count() > 0 && self.devices.iter().all(|d| d.kind.is_linear(d.at.equations))
    }

    /// Every lane's yielding storeys and their committed states.
    pub fn storeys(&self) -> &YieldingStoreys {
        &self.storeys
    }

    /// Puts the yielding storeys of the lanes in `lanes` back at rest: a run starts there, and
    /// a stopped lane rests there (its storeys' state is then harmless to the others').
    #[inline]
    pub fn rest(&mut self, lanes: T::Mask) {
        if self.storeys.count() > 0 {
            self.storeys.rest(lanes);
        }
    }

    /// Commits the yielding storeys of the lanes in `lanes` to the converged displacements `q`
    /// (the floors first), m.
    #[inline]
    pub fn commit(&mut self, q: &[T; N], lanes: T::Mask) {
        if self.storeys.count() > 0 {
            self.storeys.commit(q, lanes);
        }
    }

    /// The DOF whose tangent row and column are the only entries that change with the state,
    /// where exactly one device is nonlinear: a device's state-dependent tangent entries lie in
    /// its own DOF's row and column ([`Device::add_terms`]), so the
    /// rest of the tangent is the same at every state of a step size. None for a linear model
    /// and for several nonlinear devices.
    pub fn varying_dof(&self) -> Option<usize> {
        self.varying
    }

    /// The building's part of the equations ([`Floors`]), its arrays read as arrays.
    #[inline(always)]
    fn floors(&self) -> Floors<'_, T, [[T; N]; N]> {
        Floors {
            floors: self.floors,
            mass: Mass::Lumped(&self.floor_masses_kg),
            stiffness: &self.stiffness,
            damping: &self.damping,
        }
    }

    /// Floor rows of the residual, `M_s (ẍ + a_g) + C_s ẋ + K_s x` (N); device rows zeroed.
    #[inline(always)]
    fn floor_residual(&self, s: StateRef<T>, a_g: T, r: &mut [T; N]) {
        for i in 0..N {
            r[i] = T::splat(0.0);
        }
        self.floors().residual(s, a_g, r);
    }

    /// The building's part of the weighted tangent, column-major (`k[j][i]` is entry (i, j));
    /// device entries zeroed.
    #[inline(always)]
    fn floor_tangent(&self, w: TangentWeights, k: &mut [[T; N]; N]) {
        *k = [[T::splat(0.0); N]; N];
        self.floors().tangent(w, k);
    }

    /// Writes the residual `r` (N, or N·m for angles) at state `s` under ground acceleration
    /// `a_g` (m/s²), and the weighted tangent into `k` (column-major) when given.
    #[inline(always)]
    pub fn evaluate(&self, s: StateRef<T>, a_g: T, r: &mut [T; N], k: Option<(TangentWeights, &mut [[T; N]; N])>) {
        self.floor_residual(s, a_g, r);
        let yielding = self.storeys.count() > 0;
        match k {
            Some((w, k)) => {
                self.floor_tangent(w, k);
                if yielding {
                    self.storeys.add_terms(s.q, Some(&mut r[..]), Some((w, &mut *k)));
                }
                self.device_terms(s, a_g, r, Some((w, k)), |_| true);
            }
            None => {
                if yielding {
                    self.storeys.add_terms(s.q, Some(&mut r[..]), None::<(TangentWeights, &mut [[T; N]; N])>);
                }
                self.device_terms(s, a_g, r, None, |_| false)
            }
        }
    }

    /// [`Packed::evaluate`] with the tangent's row and column of the varying DOF `v`
    /// ([`Packed::varying_dof`]) only, for a solver that keeps the rest (which does not change
    /// with the state) from an earlier evaluation: row and column `v` are zeroed and written,
    /// the varying device also adds into its floor's diagonal entry, and the other entries of
    /// `k` are not to be read.
    #[inline(always)]
    pub fn evaluate_varying(
        &self,
        s: StateRef<T>,
        a_g: T,
        r: &mut [T; N],
        w: TangentWeights,
        k: &mut [[T; N]; N],
        v: usize,
    ) {
        self.floor_residual(s, a_g, r);
        for i in 0..N {
            k[v][i] = T::splat(0.0);
            k[i][v] = T::splat(0.0);
        }
        self.device_terms(s, a_g, r, Some((w, k)), |at| at.own == v);
    }

    /// Adds every device's residual rows into `r`, and the tangent terms into `k` of the
    /// devices `tangent_of` picks by their attachment.
    #[inline(always)]
    fn device_terms(
        &self,
        s: StateRef<T>,
        a_g: T,
        r: &mut [T; N],
        mut k: Option<(TangentWeights, &mut [[T; N]; N])>,
        tangent_of: impl Fn(&Attachment) -> bool,
    ) {
        for d in &self.devices {
            let tangent = match &mut k {
                Some((w, k)) if tangent_of(&d.at) => Some((*w, k.as_flattened_mut())),
                _ => None,
            };
            d.kind.add_terms_inlined(&d.coefficients, &d.at, s, a_g, Some(&mut r[..]), tangent);
        }
    }
}

/// Work to do at a DOF count fixed at compile time ([`with_dofs`]).
pub trait WithDofs {
    /// What the work gives.
    type Output;
    /// Does the work with `N` DOFs.
    fn call<const N: usize>(self) -> Self::Output;
}

/// Does `work` at `N = dofs` when the fixed-size path is compiled for that count (1 to
/// [`MAX_PACKED_DOFS`]); None otherwise.
pub fn with_dofs<W: WithDofs>(dofs: usize, work: W) -> Option<W::Output> {
    Some(match dofs {
        1 => work.call::<1>(),
        2 => work.call::<2>(),
        3 => work.call::<3>(),
        4 => work.call::<4>(),
        5 => work.call::<5>(),
        6 => work.call::<6>(),
        _ => return None,
    })
}
