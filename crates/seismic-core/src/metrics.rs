//! Response measures: recorders that see each committed step, J1 and its companions.

mod storeys;

pub use storeys::{StoreyLoops, StoreyRecorder, StoreyResponse};

use crate::lanes::Real;
use crate::model::storeys::state::StoreyState;
use crate::model::{Absorber, Attachment, Device, Model, StateRef, StrokeMeasure, Structure};
use crate::solver::Recorder;

/// Where the measured quantities sit among the DOFs.
#[derive(Debug, Clone)]
pub struct Layout {
    floors: usize,
    response_floor: usize,
    /// Each device with where it sits.
    absorbers: Vec<(Absorber, Attachment)>,
}

impl Layout {
    /// The layout of `structure`, with J1 measured at `response_floor` (1-based).
    pub fn of(structure: &Structure, response_floor: usize) -> Self {
        let floors = structure.floor_count();
        let absorbers = structure.absorbers().iter().cloned().zip(structure.attachments().iter().copied()).collect();
        Self { floors, response_floor, absorbers }
    }
}

/// Peaks and running sums of one response.
#[derive(Debug, Clone, PartialEq)]
pub struct Peaks {
    /// max |q_i| per DOF (m or rad).
    pub displacement: Vec<f64>,
    /// max |ẍ_j + a_g| per floor, m/s².
    pub floor_absolute_acceleration_m_s2: Vec<f64>,
    /// max |x_j - x_{j-1}| per storey, m.
    pub drift_m: Vec<f64>,
    /// `x_j - x_{j-1}` per storey at the last committed step, m (signed): the residual drift
    /// once the motion has died out (`free_vibration_s`).
    pub residual_drift_m: Vec<f64>,
    /// RMS of the response-floor displacement, m.
    pub rms_response_m: f64,
    /// Per device, its largest |stroke| (m, or rad for an angle: see [`Peaks::absorber_measures`]).
    pub absorber_stroke: Vec<f64>,
    /// Per device, its largest |velocity| of its own DOF (m/s, or rad/s for an angle).
    pub absorber_velocity: Vec<f64>,
    /// Response floor, 1-based.
    pub response_floor: usize,
    /// Per device, how its stroke is measured.
    pub absorber_measures: Vec<StrokeMeasure>,
}

impl Peaks {
    /// Peak displacement of the response floor, m.
    pub fn response_m(&self) -> f64 {
        self.displacement[self.response_floor - 1]
    }

    /// Largest peak absolute acceleration over the floors, m/s².
    pub fn max_floor_acceleration_m_s2(&self) -> f64 {
        self.floor_absolute_acceleration_m_s2.iter().copied().fold(0.0, f64::max)
    }

    /// Largest stroke of the devices measured by `key` (degrees for angles, else m); None
    /// without such a device.
    pub fn max_stroke(&self, key: &str) -> Option<f64> {
        self.absorber_stroke
            .iter()
            .zip(&self.absorber_measures)
            .filter(|(_, m)| m.key == key)
            .map(|(s, m)| if m.angle { s.to_degrees() } else { *s })
            .reduce(f64::max)
    }

    /// Every stroke measure present, in device order, with its largest value (as [`Peaks::max_stroke`]).
    pub fn stroke_maxima(&self) -> Vec<(&'static str, f64)> {
        let mut keys: Vec<&'static str> = Vec::new();
        for m in &self.absorber_measures {
            if !keys.contains(&m.key) {
                keys.push(m.key);
            }
        }
        keys.into_iter().filter_map(|k| self.max_stroke(k).map(|v| (k, v))).collect()
    }

    /// Largest peak inter-storey drift, m.
    pub fn max_drift_m(&self) -> f64 {
        self.drift_m.iter().copied().fold(0.0, f64::max)
    }
}

/// A time history kept at every `every`-th committed step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct History {
    /// Times, s.
    pub time_s: Vec<f64>,
    /// Ground acceleration, m/s².
    pub ground_m_s2: Vec<f64>,
    /// DOF values, one row of `dof_count` per time.
    pub q: Vec<f64>,
    /// DOF count (row length of `q`).
    pub dof_count: usize,
    /// Absolute floor accelerations ẍ_j + a_g (what an accelerometer on floor j reads), one
    /// row of `floor_count` per time, m/s².
    pub floor_abs_acc_m_s2: Vec<f64>,
    /// Floor count (row length of `floor_abs_acc_m_s2`).
    pub floor_count: usize,
    /// Each absorber's signed stroke (its kind's [`StrokeMeasure`]: rad for an angle, m
    /// otherwise), one row of `absorber_count` per time.
    pub strokes: Vec<f64>,
    /// Absorber count (row length of `strokes`).
    pub absorber_count: usize,
}

impl History {
    /// DOF `dof` at sample `i`.
    pub fn value(&self, i: usize, dof: usize) -> f64 {
        self.q[i * self.dof_count + dof]
    }

    /// Absolute acceleration of floor `floor` (0-based) at sample `i`, m/s².
    pub fn floor_abs_acc(&self, i: usize, floor: usize) -> f64 {
        self.floor_abs_acc_m_s2[i * self.floor_count + floor]
    }

    /// Stroke of absorber `absorber` (0-based) at sample `i` (rad or m).
    pub fn stroke(&self, i: usize, absorber: usize) -> f64 {
        self.strokes[i * self.absorber_count + absorber]
    }
}

/// Running peaks of a response, lanewise: one design (`f64`) or one per lane ([`crate::lanes`]).
#[derive(Debug, Clone)]
struct PeakTracker<T> {
    /// max |q_i| per DOF (m or rad).
    displacement: Vec<T>,
    /// max |ẍ_j + a_g| per floor, m/s².
    floor_acceleration_m_s2: Vec<T>,
    /// max |x_j − x_{j−1}| per storey, m.
    drift_m: Vec<T>,
    /// `x_j − x_{j−1}` per storey at the last commit, m.
    last_drift_m: Vec<T>,
    /// Per device, max |stroke| (m or rad) and max |velocity| of its own DOF.
    stroke: Vec<T>,
    velocity: Vec<T>,
    /// Σ x_r² of the response floor, m², over `count` commits.
    sum_sq: T,
    count: usize,
}

/// `*peak = x` where `x > *peak`, lanewise.
#[inline(always)]
fn raise<T: Real>(peak: &mut T, x: T) {
    *peak = T::select(x.greater(*peak), x, *peak);
}

impl<T: Real> PeakTracker<T> {
    fn new(layout: &Layout, dofs: usize) -> Self {
        let zeros = |n: usize| vec![T::splat(0.0); n];
        let devices = layout.absorbers.len();
        Self {
            displacement: zeros(dofs),
            floor_acceleration_m_s2: zeros(layout.floors),
            drift_m: zeros(layout.floors),
            last_drift_m: zeros(layout.floors),
            stroke: zeros(devices),
            velocity: zeros(devices),
            sum_sq: T::splat(0.0),
            count: 0,
        }
    }

    #[inline(always)]
    fn commit(&mut self, layout: &Layout, a_g: f64, s: StateRef<T>) {
        for (peak, &x) in self.displacement.iter_mut().zip(s.q) {
            raise(peak, x.abs());
        }
        let nf = layout.floors;
        let a_g = T::splat(a_g);
        let mut below = T::splat(0.0);
        let floors = self.drift_m.iter_mut().zip(&mut self.last_drift_m).zip(self.floor_acceleration_m_s2.iter_mut());
        for (((drift, last), acc), (&x, &a)) in floors.zip(s.q[..nf].iter().zip(&s.a[..nf])) {
            *last = x - below;
            raise(drift, last.abs());
            raise(acc, (a + a_g).abs());
            below = x;
        }
        let devices = self.stroke.iter_mut().zip(self.velocity.iter_mut()).zip(&layout.absorbers);
        for ((stroke, velocity), (device, at)) in devices {
            raise(stroke, device.device().stroke_inlined(at, s.q).abs());
            raise(velocity, s.v[at.own].abs());
        }
        let x = s.q[layout.response_floor - 1];
        self.sum_sq += x * x;
        self.count += 1;
    }

    /// The peaks of lane `l`.
    fn peaks(&self, layout: &Layout, l: usize) -> Peaks {
        let lane = |v: &[T]| v.iter().map(|x| x.lane(l)).collect::<Vec<f64>>();
        Peaks {
            displacement: lane(&self.displacement),
            floor_absolute_acceleration_m_s2: lane(&self.floor_acceleration_m_s2),
            drift_m: lane(&self.drift_m),
            residual_drift_m: lane(&self.last_drift_m),
            rms_response_m: (self.sum_sq.lane(l) / self.count.max(1) as f64).sqrt(),
            absorber_stroke: lane(&self.stroke),
            absorber_velocity: lane(&self.velocity),
            response_floor: layout.response_floor,
            absorber_measures: layout.absorbers.iter().map(|(a, _)| a.stroke_measure()).collect(),
        }
    }
}

/// Tracks peaks and (optionally) a decimated history.
#[derive(Debug, Clone)]
pub struct ResponseRecorder {
    layout: Layout,
    peaks: PeakTracker<f64>,
    keep_every: Option<usize>,
    /// Commits left before the next one kept in the history.
    until_kept: usize,
    history: History,
}

impl ResponseRecorder {
    /// A recorder for `layout` with `dofs` DOFs; `keep_every = Some(k)` keeps every k-th step.
    pub fn new(layout: Layout, dofs: usize, keep_every: Option<usize>) -> Self {
        let (floor_count, absorber_count) = (layout.floors, layout.absorbers.len());
        Self {
            peaks: PeakTracker::new(&layout, dofs),
            layout,
            keep_every,
            until_kept: 0,
            history: History { dof_count: dofs, floor_count, absorber_count, ..History::default() },
        }
    }

    /// The peaks and the history seen so far.
    pub fn finish(self) -> (Peaks, History) {
        (self.peaks.peaks(&self.layout, 0), self.history)
    }

    /// Appends the committed state at `t_s` (s) to the history.
    #[inline(never)]
    fn keep(&mut self, t_s: f64, a_g: f64, s: StateRef) {
        let nf = self.layout.floors;
        self.history.time_s.push(t_s);
        self.history.ground_m_s2.push(a_g);
        self.history.q.extend_from_slice(s.q);
        self.history.floor_abs_acc_m_s2.extend(s.a[..nf].iter().map(|a| a + a_g));
        self.history.strokes.extend(self.layout.absorbers.iter().map(|(d, at)| d.device().stroke(at, s.q)));
    }
}

impl Recorder for ResponseRecorder {
    /// The peaks inline in the step loop; the history (every k-th step) apart.
    #[inline(always)]
    fn commit(&mut self, t_s: f64, a_g: f64, s: StateRef) {
        self.peaks.commit(&self.layout, a_g, s);
        if let Some(k) = self.keep_every {
            if self.until_kept == 0 {
                self.keep(t_s, a_g, s);
                self.until_kept = k;
            }
            self.until_kept -= 1;
        }
    }
}

/// Tracks the peaks of several designs stepped in lockstep, one per lane of `T`.
#[derive(Debug, Clone)]
pub struct LanePeaks<T> {
    layout: Layout,
    peaks: PeakTracker<T>,
}

impl<T: Real> LanePeaks<T> {
    /// A recorder for designs of layout `layout` (any lane's: strokes depend on it alone) with
    /// `dofs` DOFs.
    pub fn new(layout: Layout, dofs: usize) -> Self {
        Self { peaks: PeakTracker::new(&layout, dofs), layout }
    }

    /// The peaks of every lane, in lane order.
    pub fn finish(self) -> Vec<Peaks> {
        (0..T::LANES).map(|l| self.peaks.peaks(&self.layout, l)).collect()
    }
}

impl<T: Real> Recorder<T> for LanePeaks<T> {
    #[inline(always)]
    fn commit(&mut self, _t_s: f64, a_g: f64, s: StateRef<T>) {
        self.peaks.commit(&self.layout, a_g, s);
    }
}

/// Integrates the energy balance `E_in = T + V + E_d + W` along the committed steps (trapezoid
/// rule): input, kinetic, potential (springs, P-Delta, pendulum gravity), damped, and the work
/// of the yielding storeys' forces.
pub struct EnergyRecorder<'m, M> {
    model: &'m M,
    b: Vec<f64>,
    /// The yielding storeys' work so far, J.
    storey_work_j: f64,
    balance: EnergyBalance,
    last: Option<(f64, f64, f64)>,
    input_j: f64,
    dissipated_j: f64,
    max_error_j: f64,
    max_scale_j: f64,
}

impl<'m, M: Model> EnergyRecorder<'m, M> {
    /// A recorder for `model`.
    pub fn new(model: &'m M) -> Self {
        Self {
            model,
            b: vec![0.0; model.dof_count()],
            storey_work_j: 0.0,
            balance: EnergyBalance::default(),
            last: None,
            input_j: 0.0,
            dissipated_j: 0.0,
            max_error_j: 0.0,
            max_scale_j: 0.0,
        }
    }

    /// Largest |E_in − (T + V + E_d)| over the largest energy scale seen (-); 0 if no energy entered.
    pub fn balance_error(&self) -> f64 {
        if self.max_scale_j > 0.0 {
            self.max_error_j / self.max_scale_j
        } else {
            0.0
        }
    }

    /// The terms of the balance at the last committed step.
    pub fn balance(&self) -> EnergyBalance {
        EnergyBalance { error: self.balance_error(), ..self.balance }
    }
}

/// The energy balance at the end of a run, relative to the ground: input = kinetic +
/// potential + damped + hysteretic, J; `error` the largest closing error over the run, as a
/// fraction of the largest energy.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EnergyBalance {
    /// Work of the ground motion, J.
    pub input_j: f64,
    /// Kinetic energy, J.
    pub kinetic_j: f64,
    /// Potential energy of the linear springs, P-Delta's (negative) and the pendulums' gravity, J.
    pub potential_j: f64,
    /// Energy dissipated in the dampers (viscous), J.
    pub damped_j: f64,
    /// Work of the yielding storeys' forces, J (0 for linear storeys, whose strain energy is
    /// potential).
    pub hysteretic_j: f64,
    /// Largest |input − the rest| over the largest energy, -.
    pub error: f64,
}

impl<M: Model> Recorder for EnergyRecorder<'_, M> {
    fn commit_storeys(&mut self, storeys: &[StoreyState]) {
        self.storey_work_j = storeys.iter().map(|s| s.work_j).sum();
    }

    fn commit(&mut self, t_s: f64, a_g: f64, s: StateRef) {
        let e = self.model.energies(s.q, s.v, &mut self.b);
        let input_power: f64 = -a_g * s.v.iter().zip(&self.b).map(|(v, b)| v * b).sum::<f64>();
        let dissipation = e.dissipation_w;
        if let Some((t0, p0, d0)) = self.last {
            let h = t_s - t0;
            self.input_j += 0.5 * h * (p0 + input_power);
            self.dissipated_j += 0.5 * h * (d0 + dissipation);
        }
        self.last = Some((t_s, input_power, dissipation));
        let stored = e.kinetic_j + e.potential_j + self.storey_work_j;
        self.balance = EnergyBalance {
            input_j: self.input_j,
            kinetic_j: e.kinetic_j,
            potential_j: e.potential_j,
            damped_j: self.dissipated_j,
            hysteretic_j: self.storey_work_j,
            error: 0.0,
        };
        self.max_error_j = self.max_error_j.max((self.input_j - stored - self.dissipated_j).abs());
        self.max_scale_j = self.max_scale_j.max(self.input_j.abs()).max(stored + self.dissipated_j);
    }
}

/// The paper's J1: peak response-floor displacement with absorbers over that without (-).
pub fn j1(controlled: &Peaks, uncontrolled: &Peaks) -> f64 {
    controlled.response_m() / uncontrolled.response_m()
}

/// J1 and its companions for one record.
#[derive(Debug, Clone, PartialEq)]
pub struct Performance {
    /// Peak response-floor displacement ratio (paper's J1), -.
    pub j1: f64,
    /// Peak absolute floor acceleration ratio (largest over floors), -.
    pub acceleration_ratio: f64,
    /// RMS response-floor displacement ratio, -.
    pub rms_ratio: f64,
    /// Peak inter-storey drift ratio (largest over storeys; the benchmarks' "J1"), -.
    pub drift_ratio: f64,
}

/// Ratios of the controlled to the uncontrolled peaks.
pub fn performance(controlled: &Peaks, uncontrolled: &Peaks) -> Performance {
    Performance {
        j1: j1(controlled, uncontrolled),
        acceleration_ratio: controlled.max_floor_acceleration_m_s2() / uncontrolled.max_floor_acceleration_m_s2(),
        rms_ratio: controlled.rms_response_m / uncontrolled.rms_response_m,
        drift_ratio: controlled.max_drift_m() / uncontrolled.max_drift_m(),
    }
}
