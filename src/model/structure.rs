//! The assembled building-plus-absorbers model (paper Eq. 3, rebuilt in docs/model.md §2).

use nalgebra::DMatrix;

use super::{Absorber, AbsorberKind, Building, Model, StateRef, TangentWeights};
use crate::error::Result;

/// Which pendulum equations to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PendulumModel {
    /// Full large-angle dynamics: `cos θ`, `sin θ` and the centripetal `θ̇²` term.
    Nonlinear,
    /// Small-angle form: a classical tuned mass on the bob coordinate `x + R θ`.
    Linear,
}

/// What one degree of freedom is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dof {
    /// Floor displacement relative to the ground (m); floor number 1-based.
    Floor(usize),
    /// Pendulum angle (rad) of absorber `index` (0-based).
    PendulumAngle(usize),
    /// Spring-mass displacement relative to the ground (m) of absorber `index` (0-based).
    AbsorberDisplacement(usize),
}

/// Building plus absorbers; DOFs are the floors first, then one per absorber in order.
#[derive(Debug, Clone)]
pub struct Structure {
    floor_masses_kg: Vec<f64>,
    stiffness: DMatrix<f64>,
    damping: DMatrix<f64>,
    absorbers: Vec<Absorber>,
    /// Per absorber, its DOF indices and constants, derived from `absorbers` (the hot loop's view).
    terms: Vec<Term>,
    pendulum: PendulumModel,
    gravity_m_s2: f64,
}

/// An absorber as the residual and tangent use it: DOF `d` on floor DOF `f`, the flat
/// (column-major) tangent indices of (f, f), (f, d), (d, f), (d, d), and its constants.
#[derive(Debug, Clone, Copy)]
struct Term {
    d: usize,
    f: usize,
    ff: usize,
    fd: usize,
    df: usize,
    dd: usize,
    m: f64,
    kind: TermKind,
}

#[derive(Debug, Clone, Copy)]
enum TermKind {
    /// m R, m R², m g R, c_d1.
    Pendulum { ml: f64, mll: f64, mgl: f64, c: f64 },
    /// k, c.
    Spring { k: f64, c: f64 },
}

/// The terms of `absorbers` on a building of `floors` floors with gravity `g`.
fn terms(absorbers: &[Absorber], floors: usize, g: f64) -> Vec<Term> {
    let n = floors + absorbers.len();
    absorbers
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let (d, f, m) = (floors + i, a.floor - 1, a.mass_kg);
            let kind = match a.kind {
                AbsorberKind::Pendulum { length_m: l, damping_nms: c } => {
                    TermKind::Pendulum { ml: m * l, mll: m * l * l, mgl: m * g * l, c }
                }
                AbsorberKind::SpringMass { stiffness_n_per_m: k, damping_ns_per_m: c } => TermKind::Spring { k, c },
            };
            Term { d, f, ff: f + f * n, fd: f + d * n, df: d + f * n, dd: d + d * n, m, kind }
        })
        .collect()
}

/// Checks every absorber, naming the first bad one by its 1-based position.
fn validate_all(absorbers: &[Absorber], floors: usize) -> Result<()> {
    for (i, a) in absorbers.iter().enumerate() {
        a.validate(floors).map_err(|e| match e {
            crate::error::Error::Model(m) => crate::error::Error::Model(format!("[[absorbers]] #{}: {m}", i + 1)),
            other => other,
        })?;
    }
    Ok(())
}

impl Structure {
    /// Assembles the model; checks every absorber against the building.
    pub fn new(
        building: &Building,
        absorbers: Vec<Absorber>,
        pendulum: PendulumModel,
        gravity_m_s2: f64,
    ) -> Result<Self> {
        validate_all(&absorbers, building.storey_count())?;
        Ok(Self {
            floor_masses_kg: building.masses_kg().to_vec(),
            stiffness: building.stiffness_matrix(),
            damping: building.damping_matrix(),
            terms: terms(&absorbers, building.storey_count(), gravity_m_s2),
            absorbers,
            pendulum,
            gravity_m_s2,
        })
    }

    /// The bare building (no absorbers) as a model.
    pub fn bare(building: &Building, gravity_m_s2: f64) -> Result<Self> {
        Self::new(building, Vec::new(), PendulumModel::Linear, gravity_m_s2)
    }

    /// The same building with `absorbers` (replacing any it had) and pendulum equations `pendulum`.
    pub fn with_absorbers(&self, absorbers: Vec<Absorber>, pendulum: PendulumModel) -> Result<Self> {
        validate_all(&absorbers, self.floor_count())?;
        Ok(Self {
            terms: terms(&absorbers, self.floor_count(), self.gravity_m_s2),
            absorbers,
            pendulum,
            floor_masses_kg: self.floor_masses_kg.clone(),
            stiffness: self.stiffness.clone(),
            damping: self.damping.clone(),
            gravity_m_s2: self.gravity_m_s2,
        })
    }

    /// Number of floors.
    pub fn floor_count(&self) -> usize {
        self.floor_masses_kg.len()
    }

    /// The absorbers, in DOF order.
    pub fn absorbers(&self) -> &[Absorber] {
        &self.absorbers
    }

    /// Pendulum equations in use.
    pub fn pendulum_model(&self) -> PendulumModel {
        self.pendulum
    }

    /// Gravity in m/s².
    pub fn gravity_m_s2(&self) -> f64 {
        self.gravity_m_s2
    }

    /// What each DOF is, in order.
    pub fn dofs(&self) -> Vec<Dof> {
        let floors = (1..=self.floor_count()).map(Dof::Floor);
        let abs = self.absorbers.iter().enumerate().map(|(i, a)| match a.kind {
            AbsorberKind::Pendulum { .. } => Dof::PendulumAngle(i),
            AbsorberKind::SpringMass { .. } => Dof::AbsorberDisplacement(i),
        });
        floors.chain(abs).collect()
    }

    /// Index of absorber `i`'s DOF and of its floor's DOF.
    fn absorber_dofs(&self, i: usize) -> (usize, usize) {
        (self.floor_count() + i, self.absorbers[i].floor - 1)
    }

    /// `(cos θ, sin θ)` as the chosen pendulum model sees them: `(1, θ)` when linear.
    fn trig(&self, theta: f64) -> (f64, f64) {
        match self.pendulum {
            PendulumModel::Nonlinear => {
                let (si, co) = theta.sin_cos();
                (co, si)
            }
            PendulumModel::Linear => (1.0, theta),
        }
    }

    fn nonlinear(&self) -> bool {
        self.pendulum == PendulumModel::Nonlinear
    }

    /// Floor rows of the residual: `M_s (ẍ + a_g) + C_s ẋ + K_s x`.
    fn floor_residual(&self, s: StateRef, a_g: f64, r: &mut [f64]) {
        let n = self.floor_count();
        // K_s and C_s are symmetric: column i is row i.
        let rows = self.stiffness.as_slice().chunks_exact(n).zip(self.damping.as_slice().chunks_exact(n));
        let (q, v) = (&s.q[..n], &s.v[..n]);
        for ((ri, (k_row, c_row)), (m, a)) in
            r[..n].iter_mut().zip(rows).zip(self.floor_masses_kg.iter().zip(&s.a[..n]))
        {
            let mut f = m * (a + a_g);
            for ((kj, cj), (qj, vj)) in k_row.iter().zip(c_row).zip(q.iter().zip(v)) {
                f += kj * qj + cj * vj;
            }
            *ri = f;
        }
    }

    /// The building's part of the tangent; the absorber entries are zeroed.
    fn floor_tangent(&self, w: TangentWeights, k: &mut DMatrix<f64>) {
        let n = self.floor_count();
        let dofs = k.nrows();
        let (ks, cs) = (self.stiffness.as_slice(), self.damping.as_slice());
        let flat = k.as_mut_slice();
        flat.fill(0.0);
        for j in 0..n {
            let column = &mut flat[j * dofs..j * dofs + n];
            for ((kij, s_ij), c_ij) in column.iter_mut().zip(&ks[j * n..(j + 1) * n]).zip(&cs[j * n..(j + 1) * n]) {
                *kij = w.stiffness * s_ij + w.damping * c_ij;
            }
            column[j] += w.mass * self.floor_masses_kg[j];
        }
    }

    /// Adds every absorber's residual rows (into `r`) and tangent entries (into `k`), computing
    /// each pendulum's trigonometry once for both.
    fn absorber_terms(
        &self,
        s: StateRef,
        a_g: f64,
        mut r: Option<&mut [f64]>,
        mut k: Option<(TangentWeights, &mut DMatrix<f64>)>,
    ) {
        let nl = self.nonlinear();
        for t in &self.terms {
            let (d, f, m) = (t.d, t.f, t.m);
            match t.kind {
                TermKind::Pendulum { ml, mll, mgl, c } => {
                    let (th, om, al) = (s.q[d], s.v[d], s.a[d]);
                    let (co, si) = self.trig(th);
                    let floor_abs = s.a[f] + a_g;
                    if let Some(r) = r.as_deref_mut() {
                        let centripetal = if nl { si * om * om } else { 0.0 };
                        r[f] += m * floor_abs + ml * (co * al - centripetal);
                        r[d] = ml * co * floor_abs + mll * al + c * om + mgl * si;
                    }
                    if let Some((w, k)) = k.as_mut() {
                        // d/dθ of the floor row and of the restoring/coupling terms of the θ row.
                        let (dfloor_dth, dth_dth, dfloor_dom) = if nl {
                            (-ml * (si * al + co * om * om), -ml * si * floor_abs + mgl * co, -2.0 * ml * si * om)
                        } else {
                            (0.0, mgl, 0.0)
                        };
                        let k = k.as_mut_slice();
                        k[t.ff] += w.mass * m;
                        k[t.fd] += w.mass * ml * co + w.stiffness * dfloor_dth + w.damping * dfloor_dom;
                        k[t.df] += w.mass * ml * co;
                        k[t.dd] += w.mass * mll + w.damping * c + w.stiffness * dth_dth;
                    }
                }
                TermKind::Spring { k: ks, c } => {
                    if let Some(r) = r.as_deref_mut() {
                        let spring = ks * (s.q[d] - s.q[f]) + c * (s.v[d] - s.v[f]);
                        r[f] -= spring;
                        r[d] = m * (s.a[d] + a_g) + spring;
                    }
                    if let Some((w, k)) = k.as_mut() {
                        let e = w.stiffness * ks + w.damping * c;
                        let k = k.as_mut_slice();
                        k[t.ff] += e;
                        k[t.fd] -= e;
                        k[t.df] -= e;
                        k[t.dd] += e + w.mass * m;
                    }
                }
            }
        }
    }
}

impl Model for Structure {
    fn dof_count(&self) -> usize {
        self.floor_count() + self.absorbers.len()
    }

    fn residual(&self, s: StateRef, a_g: f64, r: &mut [f64]) {
        self.floor_residual(s, a_g, r);
        self.absorber_terms(s, a_g, Some(r), None);
    }

    fn tangent(&self, s: StateRef, a_g: f64, w: TangentWeights, k: &mut DMatrix<f64>) {
        self.floor_tangent(w, k);
        self.absorber_terms(s, a_g, None, Some((w, k)));
    }

    fn residual_and_tangent(&self, s: StateRef, a_g: f64, w: TangentWeights, r: &mut [f64], k: &mut DMatrix<f64>) {
        self.floor_residual(s, a_g, r);
        self.floor_tangent(w, k);
        self.absorber_terms(s, a_g, Some(r), Some((w, k)));
    }

    fn influence(&self, q: &[f64], b: &mut [f64]) {
        let n = self.floor_count();
        b[..n].copy_from_slice(&self.floor_masses_kg);
        for (idx, ab) in self.absorbers.iter().enumerate() {
            let (d, f) = self.absorber_dofs(idx);
            match ab.kind {
                AbsorberKind::Pendulum { length_m, .. } => {
                    b[f] += ab.mass_kg;
                    b[d] = ab.mass_kg * length_m * self.trig(q[d]).0;
                }
                AbsorberKind::SpringMass { .. } => b[d] = ab.mass_kg,
            }
        }
    }

    fn kinetic_energy(&self, q: &[f64], v: &[f64]) -> f64 {
        let n = self.floor_count();
        let mut t: f64 = (0..n).map(|i| 0.5 * self.floor_masses_kg[i] * v[i] * v[i]).sum();
        for (idx, ab) in self.absorbers.iter().enumerate() {
            let (d, f) = self.absorber_dofs(idx);
            t += match ab.kind {
                AbsorberKind::Pendulum { length_m: l, .. } => {
                    let co = self.trig(q[d]).0;
                    0.5 * ab.mass_kg * (v[f] * v[f] + 2.0 * l * co * v[f] * v[d] + l * l * v[d] * v[d])
                }
                AbsorberKind::SpringMass { .. } => 0.5 * ab.mass_kg * v[d] * v[d],
            };
        }
        t
    }

    fn potential_energy(&self, q: &[f64]) -> f64 {
        let n = self.floor_count();
        let mut u = 0.0;
        for i in 0..n {
            for j in 0..n {
                u += 0.5 * q[i] * self.stiffness[(i, j)] * q[j];
            }
        }
        for (idx, ab) in self.absorbers.iter().enumerate() {
            let (d, f) = self.absorber_dofs(idx);
            u += match ab.kind {
                AbsorberKind::Pendulum { length_m: l, .. } => {
                    let lift = match self.pendulum {
                        PendulumModel::Nonlinear => 1.0 - q[d].cos(),
                        PendulumModel::Linear => 0.5 * q[d] * q[d],
                    };
                    ab.mass_kg * self.gravity_m_s2 * l * lift
                }
                AbsorberKind::SpringMass { stiffness_n_per_m: k, .. } => 0.5 * k * (q[d] - q[f]).powi(2),
            };
        }
        u
    }

    fn dissipation_power(&self, _q: &[f64], v: &[f64]) -> f64 {
        let n = self.floor_count();
        let mut p = 0.0;
        for i in 0..n {
            for j in 0..n {
                p += v[i] * self.damping[(i, j)] * v[j];
            }
        }
        for (idx, ab) in self.absorbers.iter().enumerate() {
            let (d, f) = self.absorber_dofs(idx);
            p += match ab.kind {
                AbsorberKind::Pendulum { damping_nms: c, .. } => c * v[d] * v[d],
                AbsorberKind::SpringMass { damping_ns_per_m: c, .. } => c * (v[d] - v[f]).powi(2),
            };
        }
        p
    }
}
