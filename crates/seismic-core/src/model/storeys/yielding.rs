//! The yielding storeys of one design, or of several designs stepped in lockstep lanes
//! ([`crate::lanes`]): every storey's law and committed state per lane, and the one code that
//! adds their forces and tangents to the equations, written once over [`Real`] for the general
//! model ([`Structure`](crate::model::Structure)) and the fixed-size one
//! ([`Packed`](crate::model::Packed)). A lane evaluates its laws on its own drift alone, so it
//! does exactly the arithmetic of its design stepped alone.

use super::law::StoreyLaw;
use super::state::{PastCollapse, StoreyState, Trial};
use crate::lanes::{Mask, Real};
use crate::model::floors::ColumnsMut;
use crate::model::system::TangentWeights;

/// Storey `i`'s drift (0-based) at displacements `q` (the floors first), m.
#[inline(always)]
pub(crate) fn drift<T: Real>(q: &[T], i: usize) -> T {
    if i == 0 {
        q[0]
    } else {
        q[i] - q[i - 1]
    }
}

/// Laws and committed states of `count` yielding storeys in `lanes` lanes, lane by lane (lane
/// `l`'s storey `i` at `l · count + i`), ground storey first; empty for linear storeys.
#[derive(Debug, Clone, PartialEq)]
pub struct YieldingStoreys {
    lanes: usize,
    count: usize,
    laws: Vec<StoreyLaw>,
    /// Each storey's collapse drift, m (infinite: none).
    collapse_m: Vec<f64>,
    committed: Vec<StoreyState>,
}

impl YieldingStoreys {
    /// The storeys of `lanes` lanes, lane `l` with the laws and collapse drifts (m) `of(l)`
    /// (each the same length), at rest.
    pub fn new<'a>(lanes: usize, of: impl Fn(usize) -> (&'a [StoreyLaw], &'a [f64])) -> Self {
        let count = of(0).0.len();
        let laws: Vec<StoreyLaw> = (0..lanes).flat_map(|l| of(l).0.iter().copied()).collect();
        let collapse_m: Vec<f64> = (0..lanes).flat_map(|l| of(l).1[..count].iter().copied()).collect();
        debug_assert_eq!(laws.len(), lanes * count, "every lane has as many storeys");
        Self { lanes, count, committed: vec![StoreyState::default(); laws.len()], laws, collapse_m }
    }

    /// Lane `lane`'s collapse drifts, m, ground storey first.
    pub fn collapse_drift_m(&self, lane: usize) -> &[f64] {
        &self.collapse_m[lane * self.count..(lane + 1) * self.count]
    }

    /// Lane `lane`'s lowest storey whose committed drift is past its collapse drift and its
    /// yield drift, if any (a storey that has not yielded has not collapsed, whatever its drift:
    /// a small shake-table model can drift a tenth of its height elastically).
    #[inline]
    pub fn past_collapse(&self, lane: usize) -> Option<PastCollapse> {
        let (laws, limits) = (self.laws(lane), self.collapse_drift_m(lane));
        let states = self.committed(lane);
        let past = |i: usize| {
            let d = states[i].drift_m.abs();
            !(d <= limits[i] || d <= laws[i].yield_drift_m())
        };
        (0..self.count).find(|&i| past(i)).map(|i| PastCollapse {
            storey: i + 1,
            drift_m: states[i].drift_m,
            collapse_drift_m: limits[i],
            ductility: (states[i].drift_m / laws[i].yield_drift_m()).abs(),
        })
    }

    /// Number of yielding storeys (0: linear storeys).
    pub fn count(&self) -> usize {
        self.count
    }

    /// Lane `lane`'s laws, ground storey first.
    pub fn laws(&self, lane: usize) -> &[StoreyLaw] {
        &self.laws[lane * self.count..(lane + 1) * self.count]
    }

    /// Lane `lane`'s committed states, ground storey first.
    pub fn committed(&self, lane: usize) -> &[StoreyState] {
        &self.committed[lane * self.count..(lane + 1) * self.count]
    }

    /// Every storey of the lanes in `lanes` back at rest (no drift, force or work).
    #[cold]
    pub(crate) fn rest<M: Mask>(&mut self, lanes: M) {
        for (l, states) in self.committed.chunks_mut(self.count.max(1)).enumerate() {
            if lanes.holds(l) {
                states.fill(StoreyState::default());
            }
        }
    }

    /// Adds each storey's force at the trial displacements `q` into `r` (floor `i` gains the
    /// force of storey `i`, the floor below loses it) and its tangent, weighted by
    /// `w.stiffness`, into `k`'s 2×2 block of the two floors, each from its committed state.
    #[inline(always)]
    pub(crate) fn add_terms<T: Real>(
        &self,
        q: &[T],
        mut r: Option<&mut [T]>,
        mut k: Option<(TangentWeights, &mut impl ColumnsMut<T>)>,
    ) {
        for i in 0..self.count {
            let (force, tangent) = self.trial(i, drift(q, i));
            if let Some(r) = r.as_deref_mut() {
                r[i] += force;
                if i > 0 {
                    r[i - 1] -= force;
                }
            }
            if let Some((w, k)) = k.as_mut() {
                let kt = T::splat(w.stiffness) * tangent;
                k.column_mut(i)[i] += kt;
                if i > 0 {
                    k.column_mut(i - 1)[i - 1] += kt;
                    k.column_mut(i)[i - 1] -= kt;
                    k.column_mut(i - 1)[i] -= kt;
                }
            }
        }
    }

    /// Storey `i`'s force (N) and tangent (N/m) in every lane at trial drift `d` (m).
    #[inline(always)]
    fn trial<T: Real>(&self, i: usize, d: T) -> (T, T) {
        let mut trials = T::per_lane(Trial { force_n: 0.0, tangent_n_per_m: 0.0, z: 0.0 });
        for (l, t) in trials.as_mut().iter_mut().enumerate() {
            let at = l * self.count + i;
            *t = self.laws[at].trial(&self.committed[at], d.lane(l));
        }
        let t = trials.as_ref();
        (T::from_fn(|l| t[l].force_n), T::from_fn(|l| t[l].tangent_n_per_m))
    }

    /// Commits every storey of the lanes in `lanes` to its state at the converged
    /// displacements `q` (OpenSees' `commitState`); the other lanes keep theirs.
    #[inline]
    pub(crate) fn commit<T: Real>(&mut self, q: &[T], lanes: T::Mask) {
        for i in 0..self.count {
            let d = drift(q, i);
            for l in (0..self.lanes).filter(|&l| lanes.holds(l)) {
                let at = l * self.count + i;
                let c = &mut self.committed[at];
                *c = c.committed(d.lane(l), self.laws[at].trial(c, d.lane(l)));
            }
        }
    }

    /// Lane `lane`'s storey (1-based) furthest beyond its yield drift at displacements `q`,
    /// with that drift over its yield drift (-); None without yielding storeys.
    pub fn critical<T: Real>(&self, lane: usize, q: &[T]) -> Option<(usize, f64)> {
        let laws = self.laws(lane);
        let ductility = |i: usize| (drift(q, i).lane(lane) / laws[i].yield_drift_m()).abs();
        (0..self.count).map(|i| (i + 1, ductility(i))).max_by(|a, b| a.1.total_cmp(&b.1))
    }
}
