//! Signal processing for measured accelerations: a zero-phase Butterworth low-pass (cascaded
//! biquads of the `biquad` crate, run forwards and backwards) and Welch's averaged H1 estimate of
//! a frequency response with its coherence (Hann windows, FFTs by the realfft crate).

use biquad::{Biquad, Coefficients, DirectForm2Transposed, ToHertz, Type};
use realfft::num_complex::Complex;

/// The Q of each second-order section of an even-order Butterworth filter.
fn butterworth_qs(order: usize) -> Vec<f64> {
    (1..=order / 2)
        .map(|k| 1.0 / (2.0 * ((2 * k - 1) as f64 * std::f64::consts::PI / (2 * order) as f64).cos()))
        .collect()
}

/// `x` low-passed at `cutoff_hz` by a Butterworth filter of even `order`, run forwards and then
/// backwards (zero phase; the magnitude is that of one pass squared), with the ends padded by
/// odd reflection over five cutoff periods so that the filter's start-up is not in the data.
pub fn lowpass_zero_phase(
    x: &[f64],
    dt_s: f64,
    cutoff_hz: f64,
    order: usize,
) -> Result<Vec<f64>, crate::error::Invalid> {
    let fs = 1.0 / dt_s;
    let sections = butterworth_qs(order)
        .into_iter()
        .map(|q| Coefficients::<f64>::from_params(Type::LowPass, fs.hz(), cutoff_hz.hz(), q))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| {
            crate::error::Invalid::key(
                "lowpass_hz",
                format!("cannot design the {order}th-order low-pass at {cutoff_hz} Hz: {e:?}"),
            )
        })?;
    let pad = ((5.0 * fs / cutoff_hz).ceil() as usize).min(x.len().saturating_sub(1));
    let (first, last) = (x[0], x[x.len() - 1]);
    let mut padded: Vec<f64> = (1..=pad).rev().map(|i| 2.0 * first - x[i]).collect();
    padded.extend_from_slice(x);
    padded.extend((1..=pad).map(|i| 2.0 * last - x[x.len() - 1 - i]));
    let run = |signal: &mut Vec<f64>| {
        for c in &sections {
            let mut f = DirectForm2Transposed::<f64>::new(*c);
            for v in signal.iter_mut() {
                *v = f.run(*v);
            }
        }
    };
    run(&mut padded);
    padded.reverse();
    run(&mut padded);
    padded.reverse();
    Ok(padded[pad..pad + x.len()].to_vec())
}

/// The design gain of one pass at `f_hz`: the bilinear transform of the analog Butterworth
/// prewarped at the cutoff, |H|² = 1 / (1 + (tan(π f/fs) / tan(π fc/fs))^(2n)).
pub fn butterworth_gain(f_hz: f64, dt_s: f64, cutoff_hz: f64, order: usize) -> f64 {
    let r = (std::f64::consts::PI * f_hz * dt_s).tan() / (std::f64::consts::PI * cutoff_hz * dt_s).tan();
    (1.0 / (1.0 + r.powi(2 * order as i32))).sqrt()
}

/// Welch's H1 estimate of the response of `output` to `input`.
#[derive(Debug, Clone)]
pub struct Estimate {
    /// Frequencies, Hz.
    pub frequencies_hz: Vec<f64>,
    /// H1 = G_xy / G_xx.
    pub h1: Vec<Complex<f64>>,
    /// Coherence |G_xy|² / (G_xx G_yy), in [0, 1].
    pub coherence: Vec<f64>,
    /// Auto-spectrum of the input (unscaled, for energy checks).
    pub gxx: Vec<f64>,
    /// Segments averaged.
    pub segments: usize,
}

/// H1 and coherence of `output` over `input` (same step `dt_s`) from Hann-windowed segments of
/// `segment` samples overlapping by `overlap` (a fraction), each with its mean removed.
pub fn h1(input: &[f64], output: &[f64], dt_s: f64, segment: usize, overlap: f64) -> Estimate {
    let step = ((segment as f64 * (1.0 - overlap)).round() as usize).max(1);
    let window: Vec<f64> =
        (0..segment).map(|n| 0.5 * (1.0 - (std::f64::consts::TAU * n as f64 / segment as f64).cos())).collect();
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(segment);
    let bins = segment / 2 + 1;
    let (mut gxx, mut gyy) = (vec![0.0; bins], vec![0.0; bins]);
    let mut gxy = vec![Complex::new(0.0, 0.0); bins];
    let mut segments = 0;
    let spectrum = |x: &[f64]| {
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let mut buf: Vec<f64> = x.iter().zip(&window).map(|(v, w)| (v - mean) * w).collect();
        let mut out = fft.make_output_vec();
        // Lengths match the plan by construction.
        let _ = fft.process(&mut buf, &mut out);
        out
    };
    let mut start = 0;
    while start + segment <= input.len().min(output.len()) {
        let (x, y) = (spectrum(&input[start..start + segment]), spectrum(&output[start..start + segment]));
        for k in 0..bins {
            gxx[k] += x[k].norm_sqr();
            gyy[k] += y[k].norm_sqr();
            gxy[k] += x[k].conj() * y[k];
        }
        segments += 1;
        start += step;
    }
    let frequencies_hz = (0..bins).map(|k| k as f64 / (segment as f64 * dt_s)).collect();
    let h1 = gxy.iter().zip(&gxx).map(|(c, a)| c / a).collect();
    let coherence = (0..bins)
        .map(|k| (gxy[k].norm_sqr() / (gxx[k] * gyy[k])).clamp(0.0, 1.0))
        .map(|c| if c.is_nan() { 0.0 } else { c })
        .collect();
    Estimate { frequencies_hz, h1, coherence, gxx, segments }
}
