//! `seismic pushover`: the bare building's static pushover to the target roof drift ratio.

use super::imports::*;
use crate::pushover::{Capacity, LoadPattern, PushoverSettings};
use crate::scenario::PushoverPattern;

/// What `seismic pushover` computed.
#[derive(Debug, Clone)]
pub struct PushoverReport {
    /// Scenario name.
    pub scenario: String,
    /// The pattern's name (`mode1`, `uniform`).
    pub pattern: &'static str,
    /// The building's height, m.
    pub height_m: f64,
    /// Target roof drift ratio, -.
    pub target_roof_drift_ratio: f64,
    /// Whether P-Delta acted.
    pub p_delta: bool,
    /// The capacity curve.
    pub capacity: Capacity,
}

/// Pushes the scenario's bare building (`[pushover]`) to its target roof drift ratio.
pub fn pushover(scenario: &Scenario) -> Result<PushoverReport> {
    let b = &scenario.building;
    let fail = |m: &str| Error::Scenario { path: scenario.path.clone(), message: m.into() };
    let height_m =
        b.height_m().ok_or_else(|| fail("[pushover] needs storey_height_m: its target is a roof drift ratio"))?;
    let s = &scenario.pushover;
    let (pattern, name) = match s.pattern {
        PushoverPattern::Mode1 => (LoadPattern::Mode1, "mode1"),
        PushoverPattern::Uniform => (LoadPattern::Uniform, "uniform"),
    };
    let settings = PushoverSettings {
        pattern,
        target_roof_displacement_m: s.target_roof_drift_ratio * height_m,
        steps: s.steps,
        gravity_m_s2: scenario.analysis.gravity_m_s2,
    };
    let capacity = crate::pushover::pushover(b, &settings).map_err(|e| in_scenario(scenario, e))?;
    Ok(PushoverReport {
        scenario: scenario.name.clone(),
        pattern: name,
        height_m,
        target_roof_drift_ratio: s.target_roof_drift_ratio,
        p_delta: b.p_delta().is_some(),
        capacity,
    })
}
