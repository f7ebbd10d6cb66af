//! The integration rule of the [transient driver](super::transient): how a step's end state
//! follows from its displacements, where in the step the residual is evaluated, and the
//! weights of the consistent tangent (OpenSees' `TransientIntegrator`). The Newmark family
//! (Newmark, HHT-α, generalised-α) shares [`AlphaFamily`]; a rule outside it implements
//! [`IntegrationRule`] directly.

use crate::model::TangentWeights;

/// The committed state at a step's start, the trial end state, and the state the residual is
/// evaluated at (for rules that evaluate inside the step).
#[derive(Debug, Clone)]
pub struct StepState {
    /// Committed displacements, velocities and accelerations at the step's start.
    pub q0: Vec<f64>,
    /// See `q0`.
    pub v0: Vec<f64>,
    /// See `q0`.
    pub a0: Vec<f64>,
    /// Trial velocities and accelerations at the step's end.
    pub v1: Vec<f64>,
    /// See `v1`.
    pub a1: Vec<f64>,
    /// State the residual is evaluated at (when the rule says so).
    pub qe: Vec<f64>,
    /// See `qe`.
    pub ve: Vec<f64>,
    /// See `qe`.
    pub ae: Vec<f64>,
}

impl StepState {
    /// A state at rest for `n` DOFs.
    pub fn at_rest(n: usize) -> Self {
        let z = vec![0.0; n];
        Self {
            q0: z.clone(),
            v0: z.clone(),
            a0: z.clone(),
            v1: z.clone(),
            a1: z.clone(),
            qe: z.clone(),
            ve: z.clone(),
            ae: z,
        }
    }

    /// Makes the trial end state (with displacements `q1`) the next step's start.
    pub fn commit(&mut self, q1: &[f64]) {
        self.q0.copy_from_slice(q1);
        std::mem::swap(&mut self.v0, &mut self.v1);
        std::mem::swap(&mut self.a0, &mut self.a1);
    }
}

/// An implicit one-step rule with the displacements at the step's end as unknowns.
pub trait IntegrationRule: Sync {
    /// Name as written in scenarios.
    fn name(&self) -> &'static str;
    /// Writes the predicted end displacements of a step of `h` s into `q1`.
    fn predict(&self, h: f64, st: &StepState, q1: &mut [f64]);
    /// Writes the end velocities and accelerations `v1`, `a1` for trial displacements `q1`;
    /// where the residual is evaluated inside the step it also writes `qe`, `ve`, `ae` and
    /// returns true (false: evaluate at `q1`, `v1`, `a1`).
    fn trial(&self, h: f64, q1: &[f64], st: &mut StepState) -> bool;
    /// Weights of the consistent tangent `∂r(evaluation state)/∂q1` for a step of `h` s.
    fn weights(&self, h: f64) -> TangentWeights;
    /// Where in the step the excitation is evaluated: `a_g = (1 − w) a_g0 + w a_g1` with this `w`.
    fn excitation_weight(&self) -> f64;
}

/// The constant-acceleration predictor `q1 = q0 + h v0 + ½ h² a0`.
#[inline]
pub fn constant_acceleration_predictor(h: f64, st: &StepState, q1: &mut [f64]) {
    for i in 0..q1.len() {
        q1[i] = st.q0[i] + h * st.v0[i] + 0.5 * h * h * st.a0[i];
    }
}

/// Newmark's tangent weights `∂r/∂q + γ/(β h) ∂r/∂q̇ + 1/(β h²) ∂r/∂q̈` for a step of `h` s
/// (the residual at the step's end).
#[inline]
pub fn newmark_weights(beta: f64, gamma: f64, h: f64) -> TangentWeights {
    TangentWeights { stiffness: 1.0, damping: gamma / (beta * h), mass: 1.0 / (beta * h * h) }
}

/// Newmark's kinematics: `a1 = (q1 − q0 − h v0)/(β h²) − (1/(2β) − 1) a0`,
/// `v1 = v0 + h ((1 − γ) a0 + γ a1)`, written into `st`.
#[inline]
pub fn newmark_kinematics(beta: f64, gamma: f64, h: f64, q1: &[f64], st: &mut StepState) {
    let (b, g) = (beta, gamma);
    let (c_q, c_a) = (1.0 / (b * h * h), 0.5 / b - 1.0);
    let n = q1.len();
    let (q0, v0, a0) = (&st.q0[..n], &st.v0[..n], &st.a0[..n]);
    let (a1, v1) = (&mut st.a1[..n], &mut st.v1[..n]);
    for i in 0..n {
        a1[i] = (q1[i] - q0[i] - h * v0[i]) * c_q - c_a * a0[i];
        v1[i] = v0[i] + h * ((1.0 - g) * a0[i] + g * a1[i]);
    }
}

/// The Newmark family in Chung and Hulbert's (1993) form: Newmark's kinematics with β and γ,
/// and the residual `M a_{n+1−αm} + f(q_{n+1−αf}, v_{n+1−αf}) + b a_g(t_{n+1−αf})`, where
/// `x_{n+1−α} = (1−α) x_{n+1} + α x_n` (αm = αf = 0 gives Newmark's equations; the
/// [`Newmark`](super::Newmark) rule itself skips the weighted state).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlphaFamily {
    /// Name as written in scenarios.
    pub name: &'static str,
    /// β (-).
    pub beta: f64,
    /// γ (-).
    pub gamma: f64,
    /// αm (-).
    pub alpha_m: f64,
    /// αf (-).
    pub alpha_f: f64,
}

impl IntegrationRule for AlphaFamily {
    fn name(&self) -> &'static str {
        self.name
    }

    #[inline]
    fn predict(&self, h: f64, st: &StepState, q1: &mut [f64]) {
        constant_acceleration_predictor(h, st, q1);
    }

    /// Newmark's `a1`, `v1` from `q1`, and the weighted evaluation state.
    #[inline]
    fn trial(&self, h: f64, q1: &[f64], st: &mut StepState) -> bool {
        newmark_kinematics(self.beta, self.gamma, h, q1, st);
        self.weighted_state(q1, st);
        true
    }

    /// `(1−αf) ∂r/∂q + (1−αf) γ/(β h) ∂r/∂q̇ + (1−αm)/(β h²) ∂r/∂q̈`.
    #[inline]
    fn weights(&self, h: f64) -> TangentWeights {
        let (b, g) = (self.beta, self.gamma);
        TangentWeights {
            stiffness: 1.0 - self.alpha_f,
            damping: (1.0 - self.alpha_f) * g / (b * h),
            mass: (1.0 - self.alpha_m) / (b * h * h),
        }
    }

    /// `1 − αf`.
    #[inline]
    fn excitation_weight(&self) -> f64 {
        1.0 - self.alpha_f
    }
}

impl AlphaFamily {
    /// True when the residual is evaluated inside the step (αm or αf not 0): HHT-α and
    /// generalised-α; false for Newmark's members.
    pub fn weighted(&self) -> bool {
        self.alpha_m != 0.0 || self.alpha_f != 0.0
    }

    /// The evaluation state `x_{n+1−α} = (1−α) x_{n+1} + α x_n` (αf for q and q̇, αm for q̈).
    fn weighted_state(&self, q1: &[f64], st: &mut StepState) {
        let (am, af) = (self.alpha_m, self.alpha_f);
        let n = q1.len();
        let (q0, v0, a0, v1, a1) = (&st.q0[..n], &st.v0[..n], &st.a0[..n], &st.v1[..n], &st.a1[..n]);
        let (qe, ve, ae) = (&mut st.qe[..n], &mut st.ve[..n], &mut st.ae[..n]);
        for i in 0..n {
            qe[i] = (1.0 - af) * q1[i] + af * q0[i];
            ve[i] = (1.0 - af) * v1[i] + af * v0[i];
            ae[i] = (1.0 - am) * a1[i] + am * a0[i];
        }
    }
}
