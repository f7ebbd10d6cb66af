//! Elastic response spectra: the peak response of a damped single-degree-of-freedom oscillator
//! u'' + 2ζω u' + ω² u = −a_g(t) at rest at t = 0, by the exact solution for an excitation linear
//! between samples (Nigam and Jennings 1969). The one-step transition of (u, u') and of the two
//! end samples is the matrix exponential of the oscillator augmented with the excitation and its
//! constant slope, so no step is taken inside a sample interval and no error is made beyond
//! rounding.

use nalgebra::{Matrix4, Vector4};

use crate::record::{GroundMotion, G_TO_M_S2};

/// One record's spectrum on a period grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Periods, s.
    pub periods_s: Vec<f64>,
    /// Damping ratio of the oscillators (-).
    pub damping: f64,
    /// Peak relative displacement SD, m.
    pub sd_m: Vec<f64>,
}

impl Spectrum {
    /// Pseudo-velocity PSV = ω SD, m/s.
    pub fn psv_m_s(&self) -> Vec<f64> {
        self.periods_s.iter().zip(&self.sd_m).map(|(t, d)| std::f64::consts::TAU / t * d).collect()
    }

    /// Pseudo-acceleration PSA = ω² SD, in g (9.80665 m/s²).
    pub fn psa_g(&self) -> Vec<f64> {
        self.periods_s.iter().zip(&self.sd_m).map(|(t, d)| psa_g(*t, *d)).collect()
    }
}

/// PSA in g of a peak displacement `sd_m` at period `period_s`.
fn psa_g(period_s: f64, sd_m: f64) -> f64 {
    let w = std::f64::consts::TAU / period_s;
    w * w * sd_m / G_TO_M_S2
}

/// `count` periods from `lo_s` to `hi_s`, evenly spaced in log (both ends included).
pub fn log_periods(lo_s: f64, hi_s: f64, count: usize) -> Vec<f64> {
    if count == 1 {
        return vec![lo_s];
    }
    let (a, b) = (lo_s.ln(), hi_s.ln());
    (0..count).map(|i| crate::numbers::tidy((a + (b - a) * i as f64 / (count - 1) as f64).exp())).collect()
}

/// The spectrum of `ground` at `periods_s` and damping ratio `damping` (NaN at the periods left
/// when the job is [interrupted](crate::interrupt)).
pub fn spectrum(ground: &GroundMotion, periods_s: &[f64], damping: f64) -> Spectrum {
    let sd_m = periods_s
        .iter()
        .map(|&t| if crate::interrupt::requested() { f64::NAN } else { peak_displacement_m(ground, t, damping) })
        .collect();
    Spectrum { periods_s: periods_s.to_vec(), damping, sd_m }
}

/// Pseudo-spectral acceleration of `ground` at one period, g.
pub fn psa_at_g(ground: &GroundMotion, period_s: f64, damping: f64) -> f64 {
    psa_g(period_s, peak_displacement_m(ground, period_s, damping))
}

/// Peak |u| of the oscillator of period `period_s` under `ground`, m.
pub fn peak_displacement_m(ground: &GroundMotion, period_s: f64, damping: f64) -> f64 {
    let w = std::f64::consts::TAU / period_s;
    let h = ground.dt_s();
    // State [u, u', a, a'] over one interval, with a' = (a1 − a0)/h held constant.
    #[rustfmt::skip]
    let m = Matrix4::new(
        0.0, 1.0, 0.0, 0.0,
        -w * w, -2.0 * damping * w, -1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        0.0, 0.0, 0.0, 0.0,
    );
    let e = (m * h).exp();
    let acc = ground.samples_m_s2();
    let (mut u, mut v, mut peak) = (0.0f64, 0.0f64, 0.0f64);
    for pair in acc.windows(2) {
        let z = e * Vector4::new(u, v, pair[0], (pair[1] - pair[0]) / h);
        (u, v) = (z[0], z[1]);
        peak = peak.max(u.abs());
    }
    peak
}

/// The factor that scales `ground` so that its PSA at `period_s` is `sa_g`.
pub fn factor_to(ground: &GroundMotion, period_s: f64, damping: f64, sa_g: f64) -> f64 {
    sa_g / psa_at_g(ground, period_s, damping)
}

/// The one factor that lifts the mean PSA of `grounds` to at least `target` (period s, PSA g;
/// interpolated log-log) at every period of `periods_s`: the largest ratio of target to mean.
pub fn suite_factor(grounds: &[GroundMotion], target: &[(f64, f64)], periods_s: &[f64], damping: f64) -> f64 {
    periods_s
        .iter()
        .map(|&t| {
            let mean = grounds.iter().map(|g| psa_at_g(g, t, damping)).sum::<f64>() / grounds.len() as f64;
            interpolate_log(target, t) / mean
        })
        .fold(0.0, f64::max)
}

/// `table` (x ascending, y > 0) at `x`, linear in log x and log y, held at the ends.
pub fn interpolate_log(table: &[(f64, f64)], x: f64) -> f64 {
    let first = table[0];
    let last = table[table.len() - 1];
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    let i = table.windows(2).position(|w| x <= w[1].0).unwrap_or(0);
    let ((x0, y0), (x1, y1)) = (table[i], table[i + 1]);
    let f = (x.ln() - x0.ln()) / (x1.ln() - x0.ln());
    (y0.ln() + f * (y1.ln() - y0.ln())).exp()
}
