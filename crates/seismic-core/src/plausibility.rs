//! Plausibility warnings: results that were computed correctly but describe something a real
//! building or device would not do, or rest on input that looks doubtful.

use crate::metrics::Peaks;
use crate::model::Absorber;
use crate::record::GroundMotion;

/// Inter-storey drift ratio beyond which elastic columns are no longer a fair model (-): 2.5 %,
/// the order of the life-safety drift limits of steel moment frames.
pub const MAX_ELASTIC_DRIFT_RATIO: f64 = 0.025;
/// Energy-balance error above which the integration is doubtful (-).
pub const MAX_ENERGY_BALANCE_ERROR: f64 = 1e-3;
/// A record whose first or last sample exceeds this fraction of its peak does not start or end
/// at rest (-).
pub const MAX_END_FRACTION: f64 = 0.05;

/// Warnings on a response: devices past their range (each says its own: a pendulum past 90°),
/// and, for linear storeys of heights `storey_heights_m` (m, where known), drift past the
/// elastic range (with and, where given, without the absorbers). Yielding storeys
/// (`yielding`) model what lies past it.
pub fn response_warnings(
    controlled: &Peaks,
    uncontrolled: Option<&Peaks>,
    storey_heights_m: Option<&[f64]>,
    yielding: bool,
    absorbers: &[Absorber],
) -> Vec<String> {
    let mut out = Vec::new();
    let peaks = controlled.absorber_stroke.iter().zip(&controlled.absorber_velocity);
    for (k, ((&stroke, &velocity), device)) in peaks.zip(absorbers).enumerate() {
        for w in device.response_warnings(stroke, velocity) {
            out.push(format!("the {} ([[absorbers]] #{}) {w}", device.kind(), k + 1));
        }
    }
    let Some(heights) = storey_heights_m.filter(|_| !yielding) else { return out };
    let peaks = std::iter::once(("with", controlled)).chain(uncontrolled.map(|u| ("without", u)));
    for (label, p) in peaks {
        let (storey, ratio) = p
            .drift_m
            .iter()
            .zip(heights)
            .map(|(d, h)| d / h)
            .enumerate()
            .fold((0, 0.0), |best, (i, r)| if r > best.1 { (i, r) } else { best });
        if ratio > MAX_ELASTIC_DRIFT_RATIO {
            out.push(format!(
                "the largest inter-storey drift {label} the absorbers is {:.1} % of its storey's height (storey {}, {} m), beyond {:.1} %: the elastic-column model no longer holds",
                100.0 * ratio,
                storey + 1,
                heights[storey],
                100.0 * MAX_ELASTIC_DRIFT_RATIO
            ));
        }
    }
    out
}

/// Warnings on a run: those of [`record_warnings`], and a poor energy balance.
pub fn run_warnings(
    ground: &GroundMotion,
    requested_step_s: Option<f64>,
    step_s: f64,
    energy_error: f64,
) -> Vec<String> {
    let mut out = record_warnings(ground, requested_step_s, step_s);
    if energy_error > MAX_ENERGY_BALANCE_ERROR {
        out.push(format!(
            "the energy balance is off by {energy_error:.1e} of the largest energy (above {MAX_ENERGY_BALANCE_ERROR:e}): the integration is doubtful"
        ));
    }
    out
}

/// Warnings on a record and the step taken through it (s; `requested_step_s` the scenario's,
/// if any): a record that does not start or end near rest, a step rounded to fit the record
/// interval. What a sweep row carries of [`run_warnings`] (its lanes keep no energies).
pub fn record_warnings(ground: &GroundMotion, requested_step_s: Option<f64>, step_s: f64) -> Vec<String> {
    let mut out = Vec::new();
    let samples = ground.samples_m_s2();
    let pga = ground.pga_m_s2();
    // Stationary generated noise neither starts nor ends at rest by design.
    let ends: &[(&str, f64)] = if ground.meta().format == "generated" {
        &[]
    } else {
        &[("start", samples[0]), ("end", samples[samples.len() - 1])]
    };
    for &(end, value) in ends {
        if value.abs() > MAX_END_FRACTION * pga {
            out.push(format!(
                "the record does not {end} near zero ({value:.4} m/s2, {:.0} % of its peak): is it cut from a longer record?",
                100.0 * value.abs() / pga
            ));
        }
    }
    if let Some(h) = requested_step_s {
        if (step_s - h).abs() > 1e-9 * h {
            out.push(format!(
                "step_s = {} s was rounded to {step_s:.6e} s to fit a whole number of steps in the {} s record interval",
                crate::numbers::show(h),
                ground.dt_s()
            ));
        }
    }
    out
}
