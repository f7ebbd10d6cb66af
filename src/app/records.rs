//! The scenario's records: loading them (files, built-ins, generated, scaled to a target) and
//! the checks that refuse a record before any work.

use super::imports::*;

/// Smallest peak ground acceleration analysed, m/s²: below it the responses fall towards the
/// floating-point underflow range, where J1 (a ratio of two of them) loses its meaning.
pub const MIN_PGA_M_S2: f64 = 1e-9;

/// Largest peak ground acceleration analysed, m/s² (100 g: beyond any earthquake or shake
/// table; larger values are misread units or scales).
pub const MAX_PGA_M_S2: f64 = 1000.0;

/// Checks the records against the scenario before any work: a record with no motion, and cost
/// bands past a record's Nyquist frequency, are refused.
pub fn check_records(scenario: &Scenario, records: &[GroundMotion]) -> Result<()> {
    for (g, spec) in records.iter().zip(&scenario.records) {
        let source_name = source_label(spec);
        if g.pga_m_s2() == 0.0 {
            return Err(Error::Record {
                source_name,
                message: "every sample is zero (after scaling): there is no motion, and J1 is undefined".into(),
            });
        }
        if g.pga_m_s2() > MAX_PGA_M_S2 {
            return Err(Error::Record {
                source_name,
                message: format!(
                    "the peak acceleration is {} m/s2 after scaling, above {MAX_PGA_M_S2} m/s2 (100 g): check the units and scale",
                    crate::numbers::show(g.pga_m_s2())
                ),
            });
        }
        if g.pga_m_s2() < MIN_PGA_M_S2 {
            return Err(Error::Record {
                source_name,
                message: format!(
                    "the peak acceleration is {:e} m/s2 after scaling, below {MIN_PGA_M_S2:e} m/s2: too small to compute J1 with (check scale)",
                    g.pga_m_s2()
                ),
            });
        }
    }
    check_bands(scenario, records)
}

/// Fails when a cost band reaches past the Nyquist frequency of a record (nothing there to design for).
pub(crate) fn check_bands(scenario: &Scenario, records: &[GroundMotion]) -> Result<()> {
    let top = scenario.design.bands.iter().map(|b| b.hi_hz).fold(0.0, f64::max);
    for (g, spec) in records.iter().zip(&scenario.records) {
        let nyquist = 0.5 / g.dt_s();
        if top > nyquist {
            return Err(Error::Scenario {
                path: scenario.path.clone(),
                message: format!(
                    "[design] bands_hz reaches {top} Hz, beyond the {} Hz Nyquist frequency of record {:?} (sampled every {} s: is that its step?)",
                    crate::numbers::show(nyquist),
                    spec.name,
                    crate::numbers::show(g.dt_s())
                ),
            });
        }
    }
    Ok(())
}

/// Reads every record of the scenario, before any analysis starts, scaled by its `scale`, then
/// by its `scale_to` target or the suite's `[scaling]` (the factor used is the record's
/// [`GroundMotion::scale`]).
pub fn load_records(scenario: &Scenario) -> Result<Vec<GroundMotion>> {
    if scenario.records.is_empty() {
        return Err(Error::Scenario {
            path: scenario.path.clone(),
            message: "no [[records]]: give at least one ground motion".into(),
        });
    }
    let mut records: Vec<GroundMotion> = scenario.records.iter().map(load_record).collect::<Result<_>>()?;
    let periods_s: Vec<f64> = scenario.building.modes().omega_rad_s.iter().map(|w| std::f64::consts::TAU / w).collect();
    let damping = scenario.spectrum.damping;
    for (g, spec) in records.iter_mut().zip(&scenario.records) {
        if let Some(t) = spec.scale_to {
            let period = match t.period {
                SpectralPeriod::Seconds(p) => p,
                SpectralPeriod::Mode(m) => periods_s[m - 1],
            };
            let factor = crate::spectrum::factor_to(g, period, damping, t.sa_g);
            if !(factor.is_finite() && factor > 0.0) {
                return Err(Error::Record {
                    source_name: spec.name.clone(),
                    message: format!("scale_to: the record has no response at {period} s to scale"),
                });
            }
            *g = g.scaled(factor);
        }
    }
    if let Some(suite) = &scenario.suite_scaling {
        let (lo, hi) = suite.period_range_s.unwrap_or((0.2 * periods_s[0], 1.5 * periods_s[0]));
        let grid = crate::spectrum::log_periods(lo, hi, 50);
        let factor = crate::spectrum::suite_factor(&records, &suite.target, &grid, damping);
        if !(factor.is_finite() && factor > 0.0) {
            return Err(Error::Scenario {
                path: scenario.path.clone(),
                message: "[scaling] the records have no response over the period range to scale".into(),
            });
        }
        records = records.iter().map(|g| g.scaled(factor)).collect();
    }
    let free_s = scenario.analysis.free_vibration_s;
    if free_s > 0.0 {
        records = records.iter().map(|g| g.with_free_vibration(free_s)).collect::<Result<_>>()?;
    }
    Ok(records)
}

/// Reads one record as its spec says (file, built-in, generated or given), scaled by its `scale`.
pub fn load_record(spec: &RecordSpec) -> Result<GroundMotion> {
    let ground = match &spec.source {
        RecordSource::BuiltIn(b) => parse_record(b.text, b.name, &spec.options)?,
        RecordSource::File(path) => {
            let shown = path.display().to_string();
            let text = crate::input::read_text(path, crate::input::MAX_INPUT_BYTES)
                .map_err(|e| Error::Record { source_name: shown.clone(), message: e.into() })?;
            parse_record(&text, &shown, &spec.options)?
        }
        RecordSource::Generated(g, k) => g.realisation(&spec.name, *k)?,
        RecordSource::Given(g, _) => (**g).clone(),
    };
    Ok(ground.scaled(spec.scale))
}

/// Where a record comes from, for outputs: its file, or the built-in record it is.
pub fn source_label(spec: &RecordSpec) -> String {
    match &spec.source {
        RecordSource::BuiltIn(b) => format!("built-in {} ({})", b.name, b.description),
        RecordSource::File(p) => p.display().to_string(),
        RecordSource::Generated(g, k) => {
            format!("generated {}, seed {}, realisation {}", g.shape.label(), g.seed, k + 1)
        }
        RecordSource::Given(_, source) => source.clone(),
    }
}
