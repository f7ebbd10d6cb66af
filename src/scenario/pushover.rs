//! `[pushover]`: the static pushover's load pattern, target roof drift ratio and increments.

use super::checks::*;

/// The lateral load pattern of a pushover.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PushoverPattern {
    /// Floor mass × the first mode shape of the initial stiffness with P-Delta.
    Mode1,
    /// Proportional to the floor masses.
    Uniform,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPushover {
    pattern: Option<PushoverPattern>,
    target_roof_drift_ratio: Option<f64>,
    steps: Option<usize>,
}

/// Validated pushover settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushoverSettings {
    /// Lateral load pattern.
    pub pattern: PushoverPattern,
    /// Roof displacement over the building's height at the end, -.
    pub target_roof_drift_ratio: f64,
    /// Displacement increments to the target.
    pub steps: usize,
}

/// Default target roof drift ratio (-): 5 %, past the collapse drifts of FEMA P695's archetypes.
pub const DEFAULT_TARGET_ROOF_DRIFT_RATIO: f64 = 0.05;
/// Default increment count.
pub const DEFAULT_PUSHOVER_STEPS: usize = 1000;
/// Most increments of a pushover (each keeps a point of the curve with every storey's drift:
/// a million points of 50 storeys is 400 MB).
pub const MAX_PUSHOVER_STEPS: usize = 1_000_000;

impl Default for PushoverSettings {
    fn default() -> Self {
        Self {
            pattern: PushoverPattern::Mode1,
            target_roof_drift_ratio: DEFAULT_TARGET_ROOF_DRIFT_RATIO,
            steps: DEFAULT_PUSHOVER_STEPS,
        }
    }
}

pub(crate) fn pushover_settings(raw: Option<RawPushover>) -> std::result::Result<PushoverSettings, String> {
    let d = PushoverSettings::default();
    let Some(raw) = raw else { return Ok(d) };
    let target = raw.target_roof_drift_ratio.unwrap_or(d.target_roof_drift_ratio);
    if !(target.is_finite() && target > 0.0 && target <= 1.0) {
        return Err(format!("target_roof_drift_ratio = {} must lie in (0, 1]", crate::numbers::show(target)));
    }
    let steps = raw.steps.unwrap_or(d.steps);
    if steps == 0 {
        return Err("steps must be at least 1".into());
    }
    at_most("steps", steps, MAX_PUSHOVER_STEPS)?;
    Ok(PushoverSettings { pattern: raw.pattern.unwrap_or(d.pattern), target_roof_drift_ratio: target, steps })
}
