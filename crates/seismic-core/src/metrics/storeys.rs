//! What each storey went through: its peak and residual drift, ductility, peak shear and the
//! work of its hysteretic force, with the force-drift loops for figures.

use crate::model::storeys::state::StoreyState;
use crate::model::{StateRef, Structure};
use crate::solver::Recorder;

/// One storey's response to one record (ground storey first).
#[derive(Debug, Clone, PartialEq)]
pub struct StoreyResponse {
    /// Storey number, 1 at the ground.
    pub storey: usize,
    /// Peak |drift|, m.
    pub peak_drift_m: f64,
    /// Peak |drift| over the storey's height (-), where the heights are given.
    pub peak_drift_ratio: Option<f64>,
    /// Peak |drift| over the yield drift `f_y / k` (-), for a yielding storey.
    pub ductility: Option<f64>,
    /// Drift at the end of the run, m (signed).
    pub residual_drift_m: f64,
    /// Peak |force| of the storey's spring (its hysteretic force: no P-Delta, no damping), N.
    pub peak_shear_n: f64,
    /// Work of that force over the run, `∫ F dd`, J (trapezoidal over the converged steps).
    pub hysteretic_energy_j: f64,
}

/// Force-drift samples of every storey, kept every few steps: one row of `storeys` drifts (m)
/// and one of forces (N) per time.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StoreyLoops {
    /// Storey count (row length).
    pub storeys: usize,
    /// Drifts, m, row by row.
    pub drift_m: Vec<f64>,
    /// Forces, N, row by row.
    pub force_n: Vec<f64>,
}

/// Records every storey's drift and force at each committed step. A yielding storey's force
/// and work come from the model's committed state ([`Recorder::commit_storeys`]); a linear
/// storey's force is `k d`, its work summed by the same trapezoid.
#[derive(Debug, Clone)]
pub struct StoreyRecorder {
    stiffness_n_per_m: Vec<f64>,
    heights_m: Option<Vec<f64>>,
    yield_drift_m: Option<Vec<f64>>,
    states: Vec<StoreyState>,
    peak_drift_m: Vec<f64>,
    peak_force_n: Vec<f64>,
    last: Vec<(f64, f64)>,
    work_j: Vec<f64>,
    keep_every: Option<usize>,
    until_kept: usize,
    loops: StoreyLoops,
}

impl StoreyRecorder {
    /// A recorder of `structure`'s storeys, keeping the loops every `keep_every` steps.
    pub fn new(structure: &Structure, keep_every: Option<usize>) -> Self {
        let building = structure.building();
        let n = building.storey_count();
        let laws = structure.storey_laws();
        Self {
            stiffness_n_per_m: building.storey_stiffness_n_per_m().to_vec(),
            heights_m: building.storey_heights_m().map(<[f64]>::to_vec),
            yield_drift_m: (!laws.is_empty()).then(|| laws.iter().map(|l| l.yield_drift_m()).collect()),
            states: Vec::new(),
            peak_drift_m: vec![0.0; n],
            peak_force_n: vec![0.0; n],
            last: vec![(0.0, 0.0); n],
            work_j: vec![0.0; n],
            keep_every,
            until_kept: 0,
            loops: StoreyLoops { storeys: n, ..StoreyLoops::default() },
        }
    }

    /// Each storey's response, and the loops kept.
    pub fn finish(self) -> (Vec<StoreyResponse>, StoreyLoops) {
        let responses = (0..self.peak_drift_m.len())
            .map(|i| StoreyResponse {
                storey: i + 1,
                peak_drift_m: self.peak_drift_m[i],
                peak_drift_ratio: self.heights_m.as_ref().map(|h| self.peak_drift_m[i] / h[i]),
                ductility: self.yield_drift_m.as_ref().map(|y| self.peak_drift_m[i] / y[i]),
                residual_drift_m: self.last[i].0,
                peak_shear_n: self.peak_force_n[i],
                hysteretic_energy_j: self.work_j[i],
            })
            .collect();
        (responses, self.loops)
    }
}

impl Recorder for StoreyRecorder {
    fn commit_storeys(&mut self, storeys: &[StoreyState]) {
        self.states.clear();
        self.states.extend_from_slice(storeys);
    }

    fn commit(&mut self, _t_s: f64, _a_g: f64, s: StateRef) {
        let keep = match self.keep_every {
            Some(k) if self.until_kept == 0 => {
                self.until_kept = k;
                true
            }
            _ => false,
        };
        if self.keep_every.is_some() {
            self.until_kept -= 1;
        }
        let mut below = 0.0;
        for i in 0..self.peak_drift_m.len() {
            let d = s.q[i] - below;
            below = s.q[i];
            let (force, work) = match self.states.get(i) {
                Some(state) => (state.force_n, state.work_j),
                None => {
                    let f = self.stiffness_n_per_m[i] * d;
                    let (d0, f0) = self.last[i];
                    (f, self.work_j[i] + 0.5 * (f0 + f) * (d - d0))
                }
            };
            self.peak_drift_m[i] = self.peak_drift_m[i].max(d.abs());
            self.peak_force_n[i] = self.peak_force_n[i].max(force.abs());
            self.work_j[i] = work;
            self.last[i] = (d, force);
            if keep {
                self.loops.drift_m.push(d);
                self.loops.force_n.push(force);
            }
        }
    }
}
