//! `[analysis]`: the integrator and its rule parameters, the step, the device equations,
//! accuracy and the work limit.

use super::checks::*;

/// Time integrator named in a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorName {
    /// Newmark-β with Newton iterations.
    Newmark,
    /// HHT-α (`alpha` in [−1/3, 0]) with Newton iterations.
    Hht,
    /// Generalised-α (`rho_inf` in [0, 1]) with Newton iterations.
    GeneralizedAlpha,
    /// Dop853 reference (adaptive explicit Runge-Kutta).
    Dopri,
    /// Exact state-transition solution (linear models only).
    Exact,
}

impl IntegratorName {
    /// The name as written in scenarios and outputs.
    pub fn label(self) -> &'static str {
        match self {
            Self::Newmark => "newmark",
            Self::Hht => "hht",
            Self::GeneralizedAlpha => "generalized-alpha",
            Self::Dopri => "dopri",
            Self::Exact => "exact",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum EquationsName {
    Nonlinear,
    Linear,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawAnalysis {
    #[serde(default = "default_integrator")]
    pub(crate) integrator: IntegratorName,
    pub(crate) gamma: Option<f64>,
    pub(crate) beta: Option<f64>,
    pub(crate) step_s: Option<f64>,
    pub(crate) alpha: Option<f64>,
    pub(crate) rho_inf: Option<f64>,
    /// `equations`; `pendulum`, its name before other devices existed, is accepted too.
    #[serde(default = "default_equations", alias = "pendulum")]
    pub(crate) equations: EquationsName,
    #[serde(default = "default_gravity")]
    pub(crate) gravity_m_s2: f64,
    pub(crate) response_floor: Option<usize>,
    pub(crate) newton_tolerance: Option<f64>,
    pub(crate) max_iterations: Option<usize>,
    pub(crate) rtol: Option<f64>,
    pub(crate) atol: Option<f64>,
    pub(crate) accuracy: Option<f64>,
    pub(crate) error_estimate: Option<bool>,
    pub(crate) max_steps: Option<f64>,
    pub(crate) free_vibration_s: Option<f64>,
}

impl Default for RawAnalysis {
    fn default() -> Self {
        toml::from_str("").expect("every analysis key has a default")
    }
}

pub(crate) fn default_integrator() -> IntegratorName {
    IntegratorName::Newmark
}

pub(crate) fn default_equations() -> EquationsName {
    EquationsName::Nonlinear
}

pub(crate) fn default_gravity() -> f64 {
    STANDARD_GRAVITY_M_S2
}

/// Validated analysis settings.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisSettings {
    /// Integrator.
    pub integrator: IntegratorName,
    /// Newmark settings (β, γ of `newmark`; the Newton settings and step halvings of every
    /// implicit rule).
    pub newmark: NewmarkSettings,
    /// HHT-α's α (-), in [−1/3, 0].
    pub alpha: f64,
    /// Generalised-α's high-frequency spectral radius ρ∞ (-), in [0, 1].
    pub rho_inf: f64,
    /// Dop853 tolerances.
    pub dopri: DopriSettings,
    /// Requested analysis step, s (None: the converged default).
    pub step_s: Option<f64>,
    /// Device equations: nonlinear, or linearised (the pendulum's small angles, the liquid
    /// column's equivalent damping).
    pub equations: Equations,
    /// Gravity, m/s².
    pub gravity_m_s2: f64,
    /// Floor whose displacement defines J1, 1-based.
    pub response_floor: usize,
    /// Relative step error of J1 and the peaks aimed at (and warned about), -.
    pub accuracy: f64,
    /// Whether each record also runs at half the step, for the Richardson error estimate
    /// (and, at the default step, refinement until the estimate meets `accuracy`).
    pub error_estimate: bool,
    /// Most analysis steps one command may take in all.
    pub max_steps: f64,
    /// Seconds of zero ground motion run after each record (the residual drift settles), s.
    pub free_vibration_s: f64,
}

pub(crate) fn analysis(a: RawAnalysis, floors: usize) -> std::result::Result<AnalysisSettings, String> {
    if a.integrator != IntegratorName::Newmark {
        if let Some(key) = [("gamma", a.gamma), ("beta", a.beta)].iter().find(|(_, v)| v.is_some()).map(|(k, _)| k) {
            return Err(format!(
                "{key} applies to integrator = \"newmark\" only (HHT-α and generalised-α set theirs from alpha or rho_inf)"
            ));
        }
    }
    let defaults = NewmarkSettings::default();
    let (gamma, beta) = (a.gamma.unwrap_or(defaults.gamma), a.beta.unwrap_or(defaults.beta));
    if !(gamma.is_finite() && (0.5 - 1e-12..=1.0).contains(&gamma)) {
        return Err(format!("gamma = {gamma} must lie in [0.5, 1]"));
    }
    if !(beta.is_finite() && beta > 0.0 && beta <= 0.5) {
        return Err(format!("beta = {beta} must lie in (0, 0.5]"));
    }
    if let Some(h) = a.step_s {
        positive("step_s", h)?;
    }
    positive("gravity_m_s2", a.gravity_m_s2)?;
    let response_floor = a.response_floor.unwrap_or(floors);
    if response_floor == 0 || response_floor > floors {
        return Err(format!("response_floor = {response_floor} does not exist (floors 1 to {floors})"));
    }
    let mut newton = NewtonSettings::default();
    if let Some(t) = a.newton_tolerance {
        positive("newton_tolerance", t)?;
        if !(1e-15..=1e-2).contains(&t) {
            return Err(format!("newton_tolerance = {} must lie in [1e-15, 1e-2] (relative)", crate::numbers::show(t)));
        }
        newton.tolerance = t;
    }
    if let Some(m) = a.max_iterations {
        if m == 0 {
            return Err("max_iterations must be at least 1".into());
        }
        at_most("max_iterations", m, MAX_NEWTON_ITERATIONS)?;
        newton.max_iterations = m;
    }
    let mut dopri = DopriSettings::default();
    if let Some(r) = a.rtol {
        positive("rtol", r)?;
        dopri.rtol = r;
    }
    if let Some(t) = a.atol {
        positive("atol", t)?;
        dopri.atol = t;
    }
    let accuracy = a.accuracy.unwrap_or(DEFAULT_ACCURACY);
    if !(accuracy.is_finite() && accuracy > 0.0 && accuracy <= 0.1) {
        return Err(format!("accuracy = {accuracy} must lie in (0, 0.1] (a relative error)"));
    }
    let max_steps = a.max_steps.unwrap_or(DEFAULT_MAX_STEPS);
    positive("max_steps", max_steps)?;
    let equations = match a.equations {
        EquationsName::Nonlinear => Equations::Nonlinear,
        EquationsName::Linear => Equations::Linear,
    };
    let (alpha, rho_inf) = rule_parameters(&a)?;
    let free_vibration_s = a.free_vibration_s.unwrap_or(0.0);
    if !(free_vibration_s.is_finite() && free_vibration_s >= 0.0) {
        return Err(format!("free_vibration_s = {} must be zero or positive", crate::numbers::show(free_vibration_s)));
    }
    Ok(AnalysisSettings {
        integrator: a.integrator,
        alpha,
        rho_inf,
        newmark: NewmarkSettings { gamma, beta, newton, ..defaults },
        dopri,
        step_s: a.step_s,
        equations,
        gravity_m_s2: a.gravity_m_s2,
        response_floor,
        accuracy,
        error_estimate: a.error_estimate.unwrap_or(true),
        max_steps,
        free_vibration_s,
    })
}

/// HHT-α's α used when `alpha` is not given (-): mild high-frequency dissipation (ρ∞ ≈ 0.90).
pub const DEFAULT_HHT_ALPHA: f64 = -0.05;

/// Generalised-α's ρ∞ used when `rho_inf` is not given (-).
pub const DEFAULT_RHO_INF: f64 = 0.9;

/// `alpha` and `rho_inf`, each accepted only with the integrator it belongs to.
pub(crate) fn rule_parameters(a: &RawAnalysis) -> std::result::Result<(f64, f64), String> {
    if a.alpha.is_some() && a.integrator != IntegratorName::Hht {
        return Err("alpha applies to integrator = \"hht\" only".into());
    }
    if a.rho_inf.is_some() && a.integrator != IntegratorName::GeneralizedAlpha {
        return Err("rho_inf applies to integrator = \"generalized-alpha\" only".into());
    }
    let alpha = a.alpha.unwrap_or(DEFAULT_HHT_ALPHA);
    if !(alpha.is_finite() && (crate::solver::hht::MIN_ALPHA..=0.0).contains(&alpha)) {
        return Err(format!("alpha = {} must lie in [-1/3, 0] (HHT-α's stable range)", crate::numbers::show(alpha)));
    }
    let rho_inf = a.rho_inf.unwrap_or(DEFAULT_RHO_INF);
    if !(rho_inf.is_finite() && (0.0..=1.0).contains(&rho_inf)) {
        return Err(format!("rho_inf = {} must lie in [0, 1]", crate::numbers::show(rho_inf)));
    }
    Ok((alpha, rho_inf))
}
