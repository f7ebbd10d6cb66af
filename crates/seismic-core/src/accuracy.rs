//! How far a time-history result can be trusted in its step: Newmark's average acceleration is
//! second order, so the change of J1 and the peaks between steps h and h/2 is three times the
//! error left at h/2 (Richardson). At the default step the count of steps is doubled until that
//! estimate meets the target; at a step the user fixed, the estimate of that step's error is
//! reported. A result whose estimate will not fall as second order predicts is flagged: it is
//! sensitive to the step (a whirling pendulum is chaotic), not just inaccurate.

use crate::error::Result;

/// Most doublings of the default step count beyond the first pair (h, h/2): up to h/8.
pub const MAX_REFINEMENTS: usize = 2;

/// The measures whose step error is estimated: J1, peak response-floor displacement with and
/// without the absorbers (-, m, m).
pub type Measures = [f64; 3];

/// What the step control asks of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepControl {
    /// Step count per record interval to start from.
    pub substeps: usize,
    /// True when the user fixed the step: it is kept, and only its error estimated.
    pub fixed: bool,
    /// Whether to estimate at all (a second run at half the step).
    pub estimate: bool,
    /// Relative error aimed at (-).
    pub accuracy: f64,
    /// Record interval, s (for messages).
    pub dt_s: f64,
}

/// A result with the step it was computed at and what is known of its step error.
#[derive(Debug, Clone)]
pub struct Converged<T> {
    /// The reported analysis.
    pub result: T,
    /// Its step count per record interval.
    pub substeps: usize,
    /// Estimated relative step error of J1 and the peaks (None when not estimated).
    pub error_estimate: Option<f64>,
    /// What makes the result doubtful, in words.
    pub warnings: Vec<String>,
}

/// Largest relative change between two sets of measures (0 where both are 0).
pub fn relative_change(a: &Measures, b: &Measures) -> f64 {
    a.iter().zip(b).map(|(x, y)| if x == y { 0.0 } else { (x - y).abs() / y.abs() }).fold(0.0, |m, d| {
        if d.is_nan() {
            f64::INFINITY
        } else {
            m.max(d)
        }
    })
}

/// Runs `analyse` as `control` says and returns the reported result with its error estimate.
pub fn converge<T>(
    control: StepControl,
    analyse: impl Fn(usize) -> Result<T>,
    measures: impl Fn(&T) -> Measures,
) -> Result<Converged<T>> {
    let first = analyse(control.substeps)?;
    if !control.estimate {
        return Ok(Converged { result: first, substeps: control.substeps, error_estimate: None, warnings: Vec::new() });
    }
    let step = |n: usize| control.dt_s / n as f64;
    let mut coarse = (control.substeps, first);
    let mut fine = (2 * control.substeps, analyse(2 * control.substeps)?);
    let mut change = relative_change(&measures(&coarse.1), &measures(&fine.1));
    let mut warnings = Vec::new();
    if control.fixed {
        let estimate = change * 4.0 / 3.0;
        if estimate > control.accuracy {
            warnings.push(format!(
                "step error: J1 and the peaks change by {change:.1e} between step_s = {:.4e} s and half of it (estimated error {estimate:.1e}, above accuracy = {}): give a smaller step_s",
                step(coarse.0),
                crate::numbers::show(control.accuracy)
            ));
        }
        return Ok(Converged { result: coarse.1, substeps: coarse.0, error_estimate: Some(estimate), warnings });
    }
    let mut irregular = false;
    for _ in 0..MAX_REFINEMENTS {
        if change / 3.0 <= control.accuracy {
            break;
        }
        coarse = fine;
        fine = (2 * coarse.0, analyse(2 * coarse.0)?);
        let next = relative_change(&measures(&coarse.1), &measures(&fine.1));
        // Second order: each halving should cut the change about fourfold.
        irregular |= next > change / 2.0;
        change = next;
    }
    let estimate = change / 3.0;
    if estimate > control.accuracy && !irregular {
        warnings.push(format!(
            "step error: the estimated error {estimate:.1e} is still above accuracy = {} at the finest step tried ({:.4e} s, 1/8 of the starting step): give a smaller step_s or a looser accuracy",
            crate::numbers::show(control.accuracy),
            step(fine.0)
        ));
    } else if irregular {
        warnings.push(format!(
            "ill-conditioned: J1 and the peaks change by {change:.1e} between steps {:.4e} s and {:.4e} s and do not settle as the step shrinks (estimated error {estimate:.1e}, accuracy = {}); the response is sensitive to small changes (a pendulum whirling past 180 degrees is chaotic): treat these numbers with caution",
            step(coarse.0),
            step(fine.0),
            crate::numbers::show(control.accuracy)
        ));
    }
    Ok(Converged { result: fine.1, substeps: fine.0, error_estimate: Some(estimate), warnings })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A second-order "integrator": J1(h) = 0.8 + c h².
    fn second_order(c: f64) -> impl Fn(usize) -> Result<Measures> {
        move |n| {
            let h = 1.0 / n as f64;
            Ok([0.8 + c * h * h, 1.0 + c * h * h, 1.0])
        }
    }

    #[test]
    fn the_estimate_of_a_second_order_error_is_exact_and_refinement_meets_the_target() {
        let control = StepControl { substeps: 1, fixed: false, estimate: true, accuracy: 1e-3, dt_s: 1.0 };
        let c = converge(control, second_order(0.01), |m| *m).unwrap();
        // J1(1/2) = 0.8025: true relative error 0.0025/0.8 against the exact 0.8.
        let j1 = c.result[0];
        let true_error = ((j1 - 0.8) / 0.8).abs().max((c.result[1] - 1.0).abs());
        assert!(c.error_estimate.unwrap() <= 1e-3, "{c:?}");
        assert!((c.error_estimate.unwrap() / true_error - 1.0).abs() < 0.1, "{c:?} {true_error}");
        assert!(c.warnings.is_empty());
    }

    #[test]
    fn a_result_that_does_not_settle_is_flagged() {
        let control = StepControl { substeps: 1, fixed: false, estimate: true, accuracy: 1e-3, dt_s: 1.0 };
        // Changes that do not shrink with the step: chaos.
        let chaotic = |n: usize| -> Result<Measures> { Ok([0.8 + 0.05 * (n as f64).sin(), 1.0, 1.0]) };
        let c = converge(control, chaotic, |m| *m).unwrap();
        assert_eq!(c.substeps, 8);
        assert!(c.warnings[0].starts_with("ill-conditioned"), "{:?}", c.warnings);
    }

    #[test]
    fn a_fixed_step_is_kept_and_its_error_estimated() {
        let control = StepControl { substeps: 4, fixed: true, estimate: true, accuracy: 1e-3, dt_s: 1.0 };
        let c = converge(control, second_order(0.1), |m| *m).unwrap();
        assert_eq!(c.substeps, 4);
        let true_error = 0.1 / 16.0 / 0.8;
        assert!((c.error_estimate.unwrap() / true_error - 1.0).abs() < 0.01, "{c:?}");
        assert!(c.warnings[0].starts_with("step error"), "{:?}", c.warnings);
    }
}
