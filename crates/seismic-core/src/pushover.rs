//! Static pushover of the bare building (OpenSees' `DisplacementControl` on the roof): lateral
//! loads of a fixed pattern scaled by a load factor, the roof displacement imposed in equal
//! increments to its target, each solved by Newton on the free floors' displacements and the
//! load factor (the bordered system), the yielding storeys committed after each increment and
//! a failed increment halved. P-Delta acts throughout; displacement control follows the
//! capacity curve through its softening.

use nalgebra::{DMatrix, DVector};

use crate::error::{Error, Result};
use crate::model::storeys::{StoreyLaw, StoreyState, Trial};
use crate::model::{chain_matrix, Building};

/// The lateral load pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadPattern {
    /// Floor mass × the first mode shape of the initial stiffness with P-Delta (`M φ1`).
    Mode1,
    /// Proportional to the floor masses (`M 1`).
    Uniform,
}

/// What to push and how far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushoverSettings {
    /// Lateral load pattern.
    pub pattern: LoadPattern,
    /// Roof displacement at the end, m.
    pub target_roof_displacement_m: f64,
    /// Equal roof-displacement increments to the target.
    pub steps: usize,
    /// Gravity for P-Delta's loads, m/s².
    pub gravity_m_s2: f64,
}

/// One converged increment of the capacity curve.
#[derive(Debug, Clone, PartialEq)]
pub struct CapacityPoint {
    /// Roof displacement, m.
    pub roof_displacement_m: f64,
    /// Base shear (the sum of the applied lateral loads), N.
    pub base_shear_n: f64,
    /// Every storey's drift, m, ground storey first.
    pub drift_m: Vec<f64>,
}

/// The capacity curve and its peak.
#[derive(Debug, Clone, PartialEq)]
pub struct Capacity {
    /// The lateral load pattern, normalised to sum to 1 (-), ground floor first.
    pub pattern: Vec<f64>,
    /// From rest to the target, one point per increment.
    pub points: Vec<CapacityPoint>,
    /// Largest base shear on the curve, N.
    pub peak_base_shear_n: f64,
    /// The roof displacement where it is reached, m.
    pub roof_displacement_at_peak_m: f64,
}

/// How many times one increment may be halved.
const MAX_HALVINGS: u32 = 20;
/// Newton iterations per (sub-)increment.
const MAX_ITERATIONS: usize = 50;

/// The building's storeys as the pushover sees them: each one's law (linear storeys as laws
/// that never yield) and P-Delta's geometric stiffness.
struct Storeys {
    laws: Vec<Law>,
    committed: Vec<StoreyState>,
    geometric: DMatrix<f64>,
}

enum Law {
    Linear(f64),
    Yielding(StoreyLaw),
}

impl Law {
    fn trial(&self, c: &StoreyState, d: f64) -> Trial {
        match self {
            Self::Linear(k) => Trial { force_n: k * d, tangent_n_per_m: *k, z: 0.0 },
            Self::Yielding(l) => l.trial(c, d),
        }
    }
}

fn drifts(x: &[f64]) -> Vec<f64> {
    (0..x.len()).map(|i| x[i] - if i == 0 { 0.0 } else { x[i - 1] }).collect()
}

impl Storeys {
    /// The restoring forces `R(x)` (N) and their tangent (N/m) at floor displacements `x`.
    fn forces(&self, x: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        let mut r = &self.geometric * DVector::from_column_slice(x);
        let mut k = self.geometric.clone();
        let d = drifts(x);
        for (i, (law, c)) in self.laws.iter().zip(&self.committed).enumerate() {
            let t = law.trial(c, d[i]);
            r[i] += t.force_n;
            k[(i, i)] += t.tangent_n_per_m;
            if i > 0 {
                r[i - 1] -= t.force_n;
                k[(i - 1, i - 1)] += t.tangent_n_per_m;
                k[(i - 1, i)] -= t.tangent_n_per_m;
                k[(i, i - 1)] -= t.tangent_n_per_m;
            }
        }
        (r, k)
    }

    fn commit(&mut self, x: &[f64]) {
        let d = drifts(x);
        for (i, (law, c)) in self.laws.iter().zip(&mut self.committed).enumerate() {
            *c = c.committed(d[i], law.trial(c, d[i]));
        }
    }
}

/// The load pattern `p` (-, summing to 1) of `building` with P-Delta stiffness `geometric`.
fn load_pattern(building: &Building, geometric: &DMatrix<f64>, pattern: LoadPattern) -> Vec<f64> {
    let mass = building.mass_matrix();
    let shape = match pattern {
        LoadPattern::Uniform => DVector::from_element(building.storey_count(), 1.0),
        LoadPattern::Mode1 => {
            let modes = building.modes_of(&(building.stiffness_matrix() + geometric));
            modes.shapes.column(0).into_owned()
        }
    };
    let p = &mass * shape;
    let total: f64 = p.iter().sum();
    p.iter().map(|v| v / total).collect()
}

/// Pushes `building` (its own storeys and P-Delta, no absorbers) to the target roof
/// displacement.
pub fn pushover(building: &Building, settings: &PushoverSettings) -> Result<Capacity> {
    let n = building.storey_count();
    let kg = building.geometric_stiffness_n_per_m(&vec![0.0; n], settings.gravity_m_s2)?;
    let geometric = chain_matrix(&kg);
    let pattern = load_pattern(building, &geometric, settings.pattern);
    let laws = match building.hysteresis() {
        Some(l) => l.iter().copied().map(Law::Yielding).collect(),
        None => building.storey_stiffness_n_per_m().iter().map(|&k| Law::Linear(k)).collect(),
    };
    let mut storeys = Storeys { laws, committed: vec![StoreyState::default(); n], geometric };
    let mut x = vec![0.0; n];
    let mut lambda = 0.0;
    let mut points = vec![CapacityPoint { roof_displacement_m: 0.0, base_shear_n: 0.0, drift_m: vec![0.0; n] }];
    let du = settings.target_roof_displacement_m / settings.steps as f64;
    for k in 1..=settings.steps {
        let roof = du * k as f64;
        advance(&mut storeys, &pattern, &mut x, &mut lambda, roof - du, roof, 0)?;
        points.push(CapacityPoint { roof_displacement_m: x[n - 1], base_shear_n: lambda, drift_m: drifts(&x) });
    }
    let peak = points.iter().max_by(|a, b| a.base_shear_n.total_cmp(&b.base_shear_n)).expect("at least the origin");
    Ok(Capacity {
        peak_base_shear_n: peak.base_shear_n,
        roof_displacement_at_peak_m: peak.roof_displacement_m,
        pattern,
        points,
    })
}

/// Moves the roof from `from` to `to` (m), halving where Newton fails; commits the storeys.
fn advance(
    storeys: &mut Storeys,
    p: &[f64],
    x: &mut Vec<f64>,
    lambda: &mut f64,
    from: f64,
    to: f64,
    depth: u32,
) -> Result<()> {
    match equilibrium(storeys, p, x, *lambda, to) {
        Some((next, l)) => {
            storeys.commit(&next);
            *x = next;
            *lambda = l;
            Ok(())
        }
        None if depth < MAX_HALVINGS => {
            let mid = 0.5 * (from + to);
            advance(storeys, p, x, lambda, from, mid, depth + 1)?;
            advance(storeys, p, x, lambda, mid, to, depth + 1)
        }
        None => Err(Error::Model(format!(
            "pushover: no equilibrium at a roof displacement of {} m, even in increments {} times smaller",
            crate::numbers::show(to),
            1u64 << MAX_HALVINGS
        ))),
    }
}

/// Newton on `R(x) = λ p` with the roof at `roof` (m), from `x0` and `λ0`: the unknowns are the
/// floors below the roof and λ (N). None where it does not converge.
fn equilibrium(storeys: &Storeys, p: &[f64], x0: &[f64], lambda0: f64, roof: f64) -> Option<(Vec<f64>, f64)> {
    let n = x0.len();
    let mut x = x0.to_vec();
    // The first guess moves every floor in proportion, as the last increment did.
    let scale = if x0[n - 1] != 0.0 { roof / x0[n - 1] } else { 1.0 };
    if x0[n - 1] != 0.0 && scale.is_finite() && scale > 0.0 {
        x.iter_mut().for_each(|v| *v *= scale);
    }
    x[n - 1] = roof;
    let mut lambda = lambda0;
    let size = roof.abs().max(1e-12);
    for _ in 0..MAX_ITERATIONS {
        let (r, k) = storeys.forces(&x);
        let residual = DVector::from_fn(n, |i, _| r[i] - lambda * p[i]);
        // Columns: ∂/∂x_j for the free floors, then ∂/∂λ = -p (the roof's column is imposed).
        let j = DMatrix::from_fn(n, n, |i, c| if c + 1 < n { k[(i, c)] } else { -p[i] });
        let step = j.lu().solve(&residual)?;
        for c in 0..n - 1 {
            x[c] -= step[c];
        }
        lambda -= step[n - 1];
        if !(x.iter().all(|v| v.is_finite()) && lambda.is_finite()) {
            return None;
        }
        let largest = step.rows(0, n - 1).amax();
        if largest <= 1e-12 * size && step[n - 1].abs() <= 1e-12 * lambda.abs().max(1.0) {
            return Some((x, lambda));
        }
    }
    None
}
