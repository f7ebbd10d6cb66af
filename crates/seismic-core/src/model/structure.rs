//! The assembled building-plus-devices model (paper Eq. 3, rebuilt in docs/model.md §2): the
//! shear building's rows, to which every [`Device`](super::Device) adds its own.

use nalgebra::DMatrix;

use super::building::chain_matrix;
use super::building::Building;
use super::device::{check_device, Attachment, Coefficients, Device, Equations};
use super::devices::{Absorber, AnyDevice};
use super::floors::{Floors, Mass, Strided};
use super::mass::FloorMass;
use super::storeys::{PastCollapse, StoreyLaw, StoreyState, YieldingStoreys};
use super::system::{Energies, Model, StateRef, TangentWeights};
use crate::error::{Error, Result};

/// Building plus devices; DOFs are the floors first, then each device's, in order.
#[derive(Debug, Clone)]
pub struct Structure {
    floor_mass: FloorMass,
    /// `M_s 1` per floor, kg (derived from `floor_mass`).
    floor_influence: Vec<f64>,
    /// The linear part of the floors' stiffness, N/m: the storeys' where they are linear,
    /// plus P-Delta's geometric stiffness.
    stiffness: DMatrix<f64>,
    damping: DMatrix<f64>,
    /// The building as given (its storey laws and P-Delta loads, which the absorbers change).
    building: Building,
    /// Yielding storeys' laws and committed states (none: linear storeys).
    storeys: YieldingStoreys,
    absorbers: Vec<Absorber>,
    /// Per device, where it sits (derived from `absorbers`; the hot loop's view).
    attachments: Vec<Attachment>,
    /// Per device, its coefficients at its attachment (derived; formed once, not per step).
    coefficients: Vec<Coefficients>,
    equations: Equations,
    gravity_m_s2: f64,
}

/// Where each of `absorbers` sits on a building of `floors` floors.
fn attachments(absorbers: &[Absorber], floors: usize, equations: Equations, g: f64) -> Vec<Attachment> {
    let n = floors + absorbers.len();
    absorbers
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let (d, f) = (floors + i, a.floor() - 1);
            Attachment {
                own: d,
                floor: f,
                second: a.second_floor().filter(|&f| f > 0).map(|f| f - 1),
                n,
                ff: f + f * n,
                fd: f + d * n,
                df: d + f * n,
                dd: d + d * n,
                equations,
                gravity_m_s2: g,
            }
        })
        .collect()
}

/// Each device's coefficients at its attachment.
fn coefficients(absorbers: &[Absorber], attachments: &[Attachment]) -> Vec<Coefficients> {
    absorbers.iter().zip(attachments).map(|(a, at)| a.device().coefficients(at)).collect()
}

/// Checks every device (its own checks, then the damping limit), naming the first bad one by
/// its 1-based position.
fn validate_all(absorbers: &[Absorber], floors: usize, gravity_m_s2: f64) -> Result<()> {
    for (i, a) in absorbers.iter().enumerate() {
        check_device(&**a, floors, gravity_m_s2).map_err(|m| Error::Model(format!("[[absorbers]] #{}: {m}", i + 1)))?;
    }
    Ok(())
}

/// The linear part of the floors' stiffness (N/m): the storey springs where the storeys are
/// linear, plus P-Delta's `-P_i / h_i` with the absorbers' masses on their floors.
fn linear_stiffness(building: &Building, absorbers: &[Absorber], gravity_m_s2: f64) -> Result<DMatrix<f64>> {
    let mut extra_kg = vec![0.0; building.storey_count()];
    for a in absorbers {
        extra_kg[a.floor() - 1] += a.mass_kg();
    }
    let geometric = building.geometric_stiffness_n_per_m(&extra_kg, gravity_m_s2)?;
    let springs = match building.hysteresis() {
        Some(_) => None,
        None => Some(building.stiffness_matrix()),
    };
    Ok(match (springs, building.p_delta()) {
        (Some(k), None) => k,
        (Some(k), Some(_)) => k + chain_matrix(&geometric),
        (None, _) => chain_matrix(&geometric),
    })
}

impl Structure {
    /// Assembles the model; checks every device against the building.
    pub fn new(building: &Building, absorbers: Vec<Absorber>, equations: Equations, gravity_m_s2: f64) -> Result<Self> {
        validate_all(&absorbers, building.storey_count(), gravity_m_s2)?;
        let attachments = attachments(&absorbers, building.storey_count(), equations, gravity_m_s2);
        let laws = building.hysteresis().unwrap_or_default();
        let collapse_m = building.collapse_drift_m();
        Ok(Self {
            floor_mass: building.mass().clone(),
            floor_influence: building.mass().influence(),
            stiffness: linear_stiffness(building, &absorbers, gravity_m_s2)?,
            damping: building.damping_matrix(),
            building: building.clone(),
            storeys: YieldingStoreys::new(1, |_| (laws, &collapse_m)),
            coefficients: coefficients(&absorbers, &attachments),
            attachments,
            absorbers,
            equations,
            gravity_m_s2,
        })
    }

    /// The bare building (no devices) as a model.
    pub fn bare(building: &Building, gravity_m_s2: f64) -> Result<Self> {
        Self::new(building, Vec::new(), Equations::Linear, gravity_m_s2)
    }

    /// The same building with `absorbers` (replacing any it had) and device equations `equations`.
    pub fn with_absorbers(&self, absorbers: Vec<Absorber>, equations: Equations) -> Result<Self> {
        validate_all(&absorbers, self.floor_count(), self.gravity_m_s2)?;
        let attachments = attachments(&absorbers, self.floor_count(), equations, self.gravity_m_s2);
        let stiffness = match self.building.p_delta() {
            // The absorbers' weight loads the storeys below them.
            Some(_) => linear_stiffness(&self.building, &absorbers, self.gravity_m_s2)?,
            None => self.stiffness.clone(),
        };
        Ok(Self {
            coefficients: coefficients(&absorbers, &attachments),
            attachments,
            absorbers,
            equations,
            floor_mass: self.floor_mass.clone(),
            floor_influence: self.floor_influence.clone(),
            stiffness,
            damping: self.damping.clone(),
            building: self.building.clone(),
            storeys: YieldingStoreys::new(1, |_| (self.storey_laws(), self.storeys.collapse_drift_m(0))),
            gravity_m_s2: self.gravity_m_s2,
        })
    }

    /// The building as given.
    pub fn building(&self) -> &Building {
        &self.building
    }

    /// The yielding storeys' laws, ground storey first (empty for linear storeys).
    pub fn storey_laws(&self) -> &[StoreyLaw] {
        self.storeys.laws(0)
    }

    /// The yielding storeys' collapse drifts, m, ground storey first (empty for linear storeys).
    pub fn collapse_drift_m(&self) -> &[f64] {
        self.storeys.collapse_drift_m(0)
    }

    /// True when a storey yields (its force depends on its history).
    pub fn has_history(&self) -> bool {
        self.storeys.count() > 0
    }

    /// Number of floors.
    pub fn floor_count(&self) -> usize {
        self.floor_mass.len()
    }

    /// The floors' mass, kg.
    pub fn floor_mass(&self) -> &FloorMass {
        &self.floor_mass
    }

    /// The building's stiffness matrix (floors × floors), N/m: its linear part (without the
    /// yielding storeys, with P-Delta).
    pub fn building_stiffness(&self) -> &DMatrix<f64> {
        &self.stiffness
    }

    /// The building's damping matrix (floors × floors), N·s/m.
    pub fn building_damping(&self) -> &DMatrix<f64> {
        &self.damping
    }

    /// Each device's coefficients ([`Device::coefficients`]), in DOF order.
    pub fn coefficients(&self) -> &[Coefficients] {
        &self.coefficients
    }

    /// The devices, in DOF order.
    pub fn absorbers(&self) -> &[Absorber] {
        &self.absorbers
    }

    /// Where each device sits, in DOF order.
    pub fn attachments(&self) -> &[Attachment] {
        &self.attachments
    }

    /// Device equations in use.
    pub fn equations(&self) -> Equations {
        self.equations
    }

    /// Gravity in m/s².
    pub fn gravity_m_s2(&self) -> f64 {
        self.gravity_m_s2
    }

    /// True when every device's equations are linear (the exact solution applies).
    pub fn is_linear(&self) -> bool {
        !self.has_history() && self.devices().all(|(d, _)| d.is_linear(self.equations))
    }

    /// Each device (statically dispatched) with its attachment.
    fn devices(&self) -> impl Iterator<Item = (&AnyDevice, &Attachment)> {
        self.absorbers.iter().map(Absorber::device).zip(&self.attachments)
    }

    /// `work` on the building's part of the equations ([`Floors`]), its matrices read by
    /// columns.
    fn with_floors<O>(&self, work: impl FnOnce(&Floors<'_, f64, Strided<&[f64]>>) -> O) -> O {
        let n = self.floor_count();
        fn strided(m: &DMatrix<f64>) -> Strided<&[f64]> {
            Strided { data: m.as_slice(), stride: m.nrows() }
        }
        let (stiffness, damping) = (strided(&self.stiffness), strided(&self.damping));
        let full = match &self.floor_mass {
            FloorMass::Lumped(_) => None,
            FloorMass::Matrix(m) => Some(strided(m)),
        };
        let mass = match (&self.floor_mass, &full) {
            (FloorMass::Lumped(m), _) => Mass::Lumped(m),
            (FloorMass::Matrix(_), full) => Mass::Matrix {
                matrix: full.as_ref().expect("made above for a full mass"),
                influence: &self.floor_influence,
            },
        };
        work(&Floors { floors: n, mass, stiffness: &stiffness, damping: &damping })
    }

    /// Floor rows of the residual: `M_s (ẍ + 1 a_g) + C_s ẋ + K_s x`.
    fn floor_residual(&self, s: StateRef, a_g: f64, r: &mut [f64]) {
        self.with_floors(|f| f.residual(s, a_g, r));
    }

    /// The building's part of the tangent; the device entries are zeroed.
    fn floor_tangent(&self, w: TangentWeights, k: &mut DMatrix<f64>) {
        let dofs = k.nrows();
        let flat = k.as_mut_slice();
        flat.fill(0.0);
        self.with_floors(|f| f.tangent(w, &mut Strided { data: flat, stride: dofs }));
    }

    /// Adds the yielding storeys' forces (into `r`, when given) and tangents (into `k`), each
    /// evaluated from its committed state at the trial drift of `q`.
    fn storey_tangent(&self, q: &[f64], r: Option<&mut [f64]>, w: TangentWeights, k: &mut DMatrix<f64>) {
        let dofs = k.nrows();
        self.storeys.add_terms(q, r, Some((w, &mut Strided { data: k.as_mut_slice(), stride: dofs })));
    }

    /// Adds every device's residual rows (into `r`) and tangent entries (into `k`).
    fn device_terms(
        &self,
        s: StateRef,
        a_g: f64,
        mut r: Option<&mut [f64]>,
        mut k: Option<(TangentWeights, &mut DMatrix<f64>)>,
    ) {
        for ((device, at), c) in self.devices().zip(&self.coefficients) {
            let k = k.as_mut().map(|(w, k)| (*w, k.as_mut_slice()));
            device.add_terms_inlined(c, at, s, a_g, r.as_deref_mut(), k);
        }
    }
}

impl Model for Structure {
    fn dof_count(&self) -> usize {
        self.floor_count() + self.absorbers.len()
    }

    fn commit(&mut self, s: StateRef) {
        self.storeys.commit(s.q, true);
    }

    fn storeys(&self) -> &[StoreyState] {
        self.storeys.committed(0)
    }

    fn critical_storey(&self, q: &[f64]) -> Option<(usize, f64)> {
        self.storeys.critical(0, q)
    }

    fn past_collapse(&self) -> Option<PastCollapse> {
        self.storeys.past_collapse(0)
    }

    fn residual(&self, s: StateRef, a_g: f64, r: &mut [f64]) {
        self.floor_residual(s, a_g, r);
        self.storeys.add_terms(s.q, Some(r), None::<(TangentWeights, &mut Strided<&mut [f64]>)>);
        self.device_terms(s, a_g, Some(r), None);
    }

    fn tangent(&self, s: StateRef, a_g: f64, w: TangentWeights, k: &mut DMatrix<f64>) {
        self.floor_tangent(w, k);
        self.storey_tangent(s.q, None, w, k);
        self.device_terms(s, a_g, None, Some((w, k)));
    }

    fn residual_and_tangent(&self, s: StateRef, a_g: f64, w: TangentWeights, r: &mut [f64], k: &mut DMatrix<f64>) {
        self.floor_residual(s, a_g, r);
        self.floor_tangent(w, k);
        self.storey_tangent(s.q, Some(r), w, k);
        self.device_terms(s, a_g, Some(r), Some((w, k)));
    }

    fn influence(&self, q: &[f64], b: &mut [f64]) {
        self.floor_influence(b);
        for (device, at) in self.devices() {
            device.add_influence(at, q, b);
        }
    }

    fn kinetic_energy(&self, q: &[f64], v: &[f64]) -> f64 {
        self.floor_energies(q, v).kinetic_j + self.devices().map(|(d, at)| d.kinetic_energy(at, q, v)).sum::<f64>()
    }

    fn potential_energy(&self, q: &[f64]) -> f64 {
        self.floor_energies(q, q).potential_j + self.devices().map(|(d, at)| d.potential_energy(at, q)).sum::<f64>()
    }

    fn dissipation_power(&self, q: &[f64], v: &[f64]) -> f64 {
        self.floor_energies(q, v).dissipation_w
            + self.devices().map(|(d, at)| d.dissipation_power(at, q, v)).sum::<f64>()
    }

    fn energies(&self, q: &[f64], v: &[f64], b: &mut [f64]) -> Energies {
        self.floor_influence(b);
        self.devices().fold(self.floor_energies(q, v), |e, (d, at)| e + d.add_energies(at, q, v, b))
    }
}

impl Structure {
    /// The floors' part of the influence: `M_s 1` (the devices' rows are zeroed).
    fn floor_influence(&self, b: &mut [f64]) {
        let n = self.floor_count();
        b[..n].copy_from_slice(&self.floor_influence);
        b[n..].fill(0.0);
    }

    /// The bare building's energies: `½ ẋᵀ M_s ẋ`, `½ xᵀ K_s x`, `ẋᵀ C_s ẋ`.
    fn floor_energies(&self, q: &[f64], v: &[f64]) -> Energies {
        let n = self.floor_count();
        let mut e = Energies::default();
        for i in 0..n {
            e.kinetic_j += match &self.floor_mass {
                FloorMass::Lumped(m) => 0.5 * m[i] * v[i] * v[i],
                FloorMass::Matrix(m) => (0..n).map(|j| 0.5 * v[i] * m[(i, j)] * v[j]).sum::<f64>(),
            };
            for j in 0..n {
                e.potential_j += 0.5 * q[i] * self.stiffness[(i, j)] * q[j];
                e.dissipation_w += v[i] * self.damping[(i, j)] * v[j];
            }
        }
        e
    }
}
