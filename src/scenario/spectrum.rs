//! `[spectrum]` and `[scaling]`: response-spectrum settings and the suite's scaling to a target.

use super::checks::*;

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSpectrum {
    pub(crate) damping: Option<f64>,
    pub(crate) period_range_s: Option<[f64; 2]>,
    pub(crate) points: Option<usize>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScaling {
    pub(crate) target_spectrum: Vec<[f64; 2]>,
    pub(crate) period_range_s: Option<[f64; 2]>,
}

/// `[spectrum]`: the response spectra of `seismic spectrum` and of `scale_to`.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumSettings {
    /// Damping ratio of the oscillators (-).
    pub damping: f64,
    /// Periods of `seismic spectrum`, s (log grid).
    pub periods_s: Vec<f64>,
}

/// `[scaling]`: one factor for all records, so that their mean spectrum is nowhere below a
/// target spectrum over a period range (ASCE 7-16 §16.2.3 style).
#[derive(Debug, Clone, PartialEq)]
pub struct SuiteScaling {
    /// Target spectrum: (period s, PSA g), periods ascending.
    pub target: Vec<(f64, f64)>,
    /// Period range, s (None: 0.2 T1 to 1.5 T1 of the bare building).
    pub period_range_s: Option<(f64, f64)>,
}

/// Most points of a spectrum.
pub const MAX_SPECTRUM_POINTS: usize = 10_000;

pub(crate) fn spectrum_settings(raw: Option<RawSpectrum>) -> std::result::Result<SpectrumSettings, String> {
    let raw = raw.unwrap_or_default();
    let damping = raw.damping.unwrap_or(0.05);
    if !(damping.is_finite() && (0.0..1.0).contains(&damping)) {
        return Err(format!("damping = {damping} must lie in [0, 1)"));
    }
    let (lo, hi) = ordered_pair("period_range_s", raw.period_range_s.unwrap_or([0.02, 5.0]))?;
    if lo <= 0.0 {
        return Err(format!("period_range_s = [{lo}, {hi}]: periods must be positive"));
    }
    let points = raw.points.unwrap_or(100);
    if points < 2 {
        return Err(format!("points = {points}: give at least 2"));
    }
    at_most("points", points, MAX_SPECTRUM_POINTS)?;
    Ok(SpectrumSettings { damping, periods_s: crate::spectrum::log_periods(lo, hi, points) })
}

pub(crate) fn suite_scaling(raw: Option<RawScaling>) -> std::result::Result<Option<SuiteScaling>, String> {
    let Some(raw) = raw else { return Ok(None) };
    if raw.target_spectrum.is_empty() {
        return Err("target_spectrum is empty: give [[period_s, sa_g], ...]".into());
    }
    at_most("target_spectrum's length", raw.target_spectrum.len(), MAX_SPECTRUM_POINTS)?;
    for (i, p) in raw.target_spectrum.iter().enumerate() {
        if !(p[0].is_finite() && p[0] > 0.0 && p[1].is_finite() && p[1] > 0.0) {
            return Err(format!("target_spectrum[{i}] = [{}, {}]: period and PSA must be positive", p[0], p[1]));
        }
        if i > 0 && p[0] <= raw.target_spectrum[i - 1][0] {
            return Err(format!("target_spectrum[{i}]: periods must increase"));
        }
    }
    let period_range_s = raw.period_range_s.map(|p| ordered_pair("period_range_s", p)).transpose()?;
    if let Some((lo, _)) = period_range_s {
        positive("period_range_s", lo)?;
    }
    Ok(Some(SuiteScaling { target: raw.target_spectrum.iter().map(|p| (p[0], p[1])).collect(), period_range_s }))
}
