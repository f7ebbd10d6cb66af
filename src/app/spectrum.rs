//! `seismic spectrum`: response spectra of the scenario's records.

use super::imports::*;

/// Everything `seismic spectrum` computed.
#[derive(Debug, Clone)]
pub struct SpectrumReport {
    /// Scenario name.
    pub scenario: String,
    /// Natural periods of the bare building, s.
    pub building_periods_s: Vec<f64>,
    /// One spectrum per record, in scenario order.
    pub records: Vec<RecordSpectrum>,
}

/// One record's response spectrum.
#[derive(Debug, Clone)]
pub struct RecordSpectrum {
    /// Record name.
    pub name: String,
    /// Scale factor applied to the file's accelerations (-).
    pub scale: f64,
    /// Peak ground acceleration after scaling, m/s².
    pub pga_m_s2: f64,
    /// The spectrum on the `[spectrum]` grid.
    pub spectrum: crate::spectrum::Spectrum,
    /// PSA at each natural period of the bare building, g.
    pub psa_at_building_periods_g: Vec<f64>,
}

/// The response spectra of every record (as scaled) at the scenario's `[spectrum]` periods and
/// damping, in parallel.
pub fn spectra(scenario: &Scenario, records: &[GroundMotion]) -> Result<SpectrumReport> {
    let s = &scenario.spectrum;
    let work: f64 = records.iter().map(|g| g.samples_m_s2().len() as f64).sum::<f64>() * (s.periods_s.len() + 2) as f64;
    if work > scenario.analysis.max_steps {
        return Err(Error::Scenario {
            path: scenario.path.clone(),
            message: format!(
                "[spectrum] {work:.2e} oscillator steps (samples × periods), above [analysis] max_steps = {:e}: give fewer points or raise max_steps",
                scenario.analysis.max_steps
            ),
        });
    }
    let building_periods_s: Vec<f64> =
        scenario.building.modes().omega_rad_s.iter().map(|w| std::f64::consts::TAU / w).collect();
    let records = records
        .par_iter()
        .zip(&scenario.records)
        .map(|(g, spec)| RecordSpectrum {
            name: spec.name.clone(),
            scale: g.scale(),
            pga_m_s2: g.pga_m_s2(),
            spectrum: crate::spectrum::spectrum(g, &s.periods_s, s.damping),
            psa_at_building_periods_g: building_periods_s
                .iter()
                .map(|t| crate::spectrum::psa_at_g(g, *t, s.damping))
                .collect(),
        })
        .collect();
    Ok(SpectrumReport { scenario: scenario.name.clone(), building_periods_s, records })
}
