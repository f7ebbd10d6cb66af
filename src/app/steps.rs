//! Step selection and stepping: the starting analysis step of a model, the step control, and
//! the one call that steps a model by the scenario's integrator.

use super::imports::*;
use crate::lanes::{with_lanes, Real, WithLanes};
use crate::metrics::LanePeaks;
use crate::model::packed::{with_dofs, Packed, WithDofs};
use crate::solver::{lockstep, AlphaFamily, DriverSettings, IntegrationError};

/// Starting analysis steps per shortest natural period of the linearised model; the step
/// control ([`crate::accuracy`]) refines from there until the estimated error meets the target.
pub const STEPS_PER_SHORTEST_PERIOD: f64 = 200.0;

/// `peak_m`, or an error naming `record` when it is zero or not finite.
pub(crate) fn nonzero_response(peak_m: f64, record: &str) -> Result<f64> {
    if peak_m > 0.0 && peak_m.is_finite() {
        Ok(peak_m)
    } else {
        Err(Error::Record {
            source_name: record.to_string(),
            message: format!(
                "the uncontrolled response is {peak_m} m: J1 (the ratio to it) is undefined; is the record all zeros or scaled to nothing?"
            ),
        })
    }
}

/// The step control of one record on `structure`, from the scenario's analysis settings.
pub fn step_control(structure: &Structure, dt_s: f64, a: &AnalysisSettings) -> StepControl {
    StepControl {
        substeps: substeps(structure, dt_s, a.step_s),
        fixed: a.step_s.is_some(),
        estimate: a.error_estimate,
        accuracy: a.accuracy,
        dt_s,
    }
}

/// Analysis steps per record interval: from `step_s` if given, else from the shortest period.
pub fn substeps(structure: &Structure, dt_s: f64, step_s: Option<f64>) -> usize {
    let target = step_s.unwrap_or_else(|| shortest_period_s(structure) / STEPS_PER_SHORTEST_PERIOD);
    ((dt_s / target) * (1.0 - 1e-9)).ceil().max(1.0) as usize
}

/// Shortest natural period of the model linearised at rest (undamped), s.
pub fn shortest_period_s(model: &impl Model) -> f64 {
    let lin = LinearSystem::at_rest(model);
    let omega_max_sq = match lin.mass.clone().cholesky() {
        Some(ch) => {
            let l_inv = ch.l().try_inverse().unwrap_or_else(|| DMatrix::identity(lin.mass.nrows(), lin.mass.nrows()));
            let a = &l_inv * &lin.stiffness * l_inv.transpose();
            a.symmetric_eigenvalues().iter().copied().fold(0.0, f64::max)
        }
        None => 0.0,
    };
    if omega_max_sq > 0.0 {
        std::f64::consts::TAU / omega_max_sq.sqrt()
    } else {
        f64::INFINITY
    }
}

/// The scenario's integrator as a member of the Newmark family (Newmark-β, HHT-α,
/// generalised-α); None for Dop853 and the exact solution.
pub fn alpha_rule(a: &AnalysisSettings) -> Option<AlphaFamily> {
    match a.integrator {
        IntegratorName::Newmark => Some(a.newmark.rule()),
        IntegratorName::Hht => Some(hht(a.alpha)),
        IntegratorName::GeneralizedAlpha => Some(generalized_alpha(a.rho_inf)),
        IntegratorName::Dopri | IntegratorName::Exact => None,
    }
}

/// Steps `model` through `ground` with the scenario's integrator. Every rule of the Newmark
/// family on a model of at most [`MAX_PACKED_DOFS`](crate::model::MAX_PACKED_DOFS) DOFs takes
/// the fixed-size path ([`lockstep`]), larger models the general driver (the same algorithm on
/// dense storage).
///
/// Generic in the recorder, so that its `commit` inlines into the step loop: a trait object
/// made a linear step 1.4 times slower (108 ns against 75 ns, `newmark_kobe/linear/single`;
/// the call clobbers every vector register). Each recorder type compiles its own copy of the
/// loops: the crate's callers keep to two.
pub fn simulate(
    model: &Structure,
    ground: &GroundMotion,
    substeps: usize,
    a: &AnalysisSettings,
    recorder: &mut impl Recorder,
) -> Result<IntegrationStats> {
    let driver = a.newmark.driver();
    let stats = match (a.integrator, alpha_rule(a)) {
        (IntegratorName::Dopri, _) => dopri::integrate(model, ground, substeps, &a.dopri, recorder)?,
        (IntegratorName::Exact, _) => exact::integrate(&LinearSystem::at_rest(model), ground, substeps, recorder)?,
        (integrator, Some(rule)) => {
            let fixed = Alone { model, ground, substeps, rule: &rule, settings: &driver, recorder: &mut *recorder };
            match with_dofs(model.dof_count(), fixed).flatten() {
                Some(outcome) => outcome?,
                // The general driver commits each step to the model: a copy of it, this run's own.
                None if integrator == IntegratorName::Newmark => {
                    Newmark::new(a.newmark).integrate(&mut model.clone(), ground, substeps, recorder)?
                }
                None => transient::integrate(&mut model.clone(), &rule, &driver, ground, substeps, recorder)?,
            }
        }
        (_, None) => unreachable!("every other integrator is of the Newmark family"),
    };
    Ok(stats)
}

/// One design stepped by the fixed-size path.
struct Alone<'a, R> {
    model: &'a Structure,
    ground: &'a GroundMotion,
    substeps: usize,
    rule: &'a AlphaFamily,
    settings: &'a DriverSettings,
    recorder: &'a mut R,
}

impl<R: Recorder> WithDofs for Alone<'_, R> {
    type Output = Option<std::result::Result<IntegrationStats, IntegrationError>>;
    fn call<const N: usize>(self) -> Self::Output {
        let mut packed = Packed::<f64, N>::new(&[self.model])?;
        Some(
            lockstep::integrate(&mut packed, self.rule, self.settings, self.ground, self.substeps, self.recorder)
                .and_then(|outcome| match outcome.failures.into_iter().flatten().next() {
                    Some(e) => Err(e),
                    None => Ok(outcome.stats),
                }),
        )
    }
}

/// Steps up to [`lanes::width`](crate::lanes::width) designs of one layout (`models`; eight
/// where the CPU has AVX-512, else four) through `ground` in lockstep lanes by the scenario's rule of the Newmark family: per
/// design its peaks, or None where its lane stopped (run it alone: its error, or a halved step,
/// is its own). None when the path does not apply: Dop853 or the exact solution, more than
/// [`MAX_PACKED_DOFS`](crate::model::MAX_PACKED_DOFS) DOFs, layouts that differ, more designs
/// than lanes.
pub fn simulate_lanes(
    models: &[&Structure],
    ground: &GroundMotion,
    substeps: usize,
    a: &AnalysisSettings,
) -> Result<Option<Vec<Option<Peaks>>>> {
    let (Some(first), Some(rule)) = (models.first(), alpha_rule(a)) else { return Ok(None) };
    let settings = a.newmark.driver();
    let lanes = Lanes { models, ground, substeps, rule: &rule, settings: &settings, response_floor: a.response_floor };
    Ok(with_dofs(first.dof_count(), lanes).flatten().transpose()?)
}

/// Several designs stepped by the fixed-size path in lockstep.
struct Lanes<'a> {
    models: &'a [&'a Structure],
    ground: &'a GroundMotion,
    substeps: usize,
    rule: &'a AlphaFamily,
    settings: &'a DriverSettings,
    response_floor: usize,
}

impl WithDofs for Lanes<'_> {
    type Output = Option<std::result::Result<Vec<Option<Peaks>>, IntegrationError>>;
    fn call<const N: usize>(self) -> Self::Output {
        with_lanes(self.models.len(), LanesOf::<N>(self))
    }
}

/// [`Lanes`] at `N` DOFs, stepped in the lane type [`with_lanes`] picks for the CPU.
struct LanesOf<'a, const N: usize>(Lanes<'a>);

impl<const N: usize> WithLanes for LanesOf<'_, N> {
    type Output = Option<std::result::Result<Vec<Option<Peaks>>, IntegrationError>>;
    fn call<T: Real>(self) -> Self::Output {
        let l = self.0;
        let mut packed = Packed::<T, N>::new(l.models)?;
        let mut rec = LanePeaks::<T>::new(Layout::of(l.models[0], l.response_floor), N);
        Some(lockstep::integrate(&mut packed, l.rule, l.settings, l.ground, l.substeps, &mut rec).map(|outcome| {
            let peaks = rec.finish();
            (0..l.models.len()).map(|i| outcome.failures[i].is_none().then(|| peaks[i].clone())).collect()
        }))
    }
}
