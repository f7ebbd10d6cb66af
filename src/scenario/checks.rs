//! The limits every section of a scenario is held to, the checks they share, and the types
//! their parsers read.

// What every section's parser reads: the crate's types and the shared checks.
pub(super) use std::path::{Path, PathBuf};

pub(super) use serde::Deserialize;

pub(super) use crate::design::optim::GaSettings;
pub(super) use crate::design::{AbsorberSpec, Band, DesignSettings, MassSpec, TuningName, DEFAULT_METHODS};
pub(super) use crate::error::Error;
pub(super) use crate::model::spec::Keys;
pub(super) use crate::model::storeys::{DEFAULT_BETA, DEFAULT_EXPONENT, DEFAULT_GAMMA};
pub(super) use crate::model::{
    column_storey_stiffness, devices, Building, Equations, GravityLoad, HysteresisModel, STANDARD_GRAVITY_M_S2,
};
pub(super) use crate::record::{AccelerationUnits, ReadOptions, RecordFormat};
pub(super) use crate::solver::dopri::DopriSettings;
pub(super) use crate::solver::{NewmarkSettings, NewtonSettings};

/// Largest scenario file read, bytes.
pub const MAX_SCENARIO_BYTES: u64 = 16 << 20;

/// Longest scenario or record name, bytes: every output file name made from it stays well
/// inside the 255-byte limit of file systems.
pub const MAX_NAME_BYTES: usize = 100;

/// Most values of one `[sweep]` ratio, and most points of a whole sweep.
pub const MAX_SWEEP_POINTS: usize = 100_000;

/// Most record scale factors of a sweep.
pub const MAX_SCALES: usize = 100;

/// Largest absorber mass as a ratio to the equivalent (or, for `mass_kg`, the building's) mass.
pub const MAX_MASS_RATIO: f64 = 10.0;

/// Most Newton iterations per step.
pub const MAX_NEWTON_ITERATIONS: usize = 1000;

/// Most storeys of a building (the model is dense: a step costs the cube of its size).
pub const MAX_FLOORS: usize = 50;

/// Most absorbers.
pub const MAX_ABSORBERS: usize = 20;

/// Most cost evaluations of a GA design: population × max_generations.
pub const MAX_GA_EVALUATIONS: usize = 10_000_000;

/// Most amplitude values `seismic frf` computes: frf_points × (designs + family curves).
pub const MAX_FRF_VALUES: usize = 10_000_000;

/// Most records of a scenario.
pub const MAX_RECORDS: usize = 1_000;

/// Largest GA population.
pub const MAX_POPULATION: usize = 10_000;

/// Largest GA generation count, and most J1 evaluations of `min-j1`.
pub const MAX_GENERATIONS: usize = 100_000;

/// Most points of an FRF plot.
pub const MAX_FRF_POINTS: usize = 1_000_000;

/// Most grid intervals per band of the peak search.
pub const MAX_PEAK_GRID: usize = 100_000;

/// Most mass-ratio multipliers of the FRF families.
pub const MAX_FAMILY: usize = 100;

/// Default for `[analysis] max_steps`: the analysis steps one command may take in all.
pub const DEFAULT_MAX_STEPS: f64 = 1e10;

/// Default for `[analysis] accuracy`: the relative step error of J1 and the peaks aimed at.
pub const DEFAULT_ACCURACY: f64 = 1e-3;

/// Smallest absorber mass as a fraction of the building's mass: lighter absorbers do nothing
/// measurable and make the mass matrix singular to working precision.
pub const MIN_ABSORBER_MASS_FRACTION: f64 = 1e-6;

/// Checks a scenario or record name that names an output folder or file.
pub(super) fn check_name(key: &str, name: &str) -> std::result::Result<(), String> {
    let problem = if name.trim().is_empty() {
        Some("is empty")
    } else if name.contains(['/', '\\']) {
        Some("holds a slash")
    } else if name.chars().any(char::is_control) {
        Some("holds a control character")
    } else if name.starts_with('.') {
        Some("starts with a dot")
    } else if name.len() > MAX_NAME_BYTES {
        Some("is too long")
    } else {
        None
    };
    match problem {
        Some(p) => Err(format!(
            "{key} = {name:?} {p}: give a name of at most {MAX_NAME_BYTES} bytes without slashes, control characters or a leading dot (it names an output)"
        )),
        None => Ok(()),
    }
}

/// Refuses `v` outside [lo, hi].
pub(super) fn in_range(key: &str, v: f64, lo: f64, hi: f64) -> std::result::Result<(), String> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(format!("{key} = {} must lie in [{lo:e}, {hi}]", crate::numbers::show(v)))
    }
}

pub(super) fn scenario_error(path: &Path, message: String) -> Error {
    Error::Scenario { path: path.to_path_buf(), message }
}

/// One line from a TOML error: `line L, column C: message`.
pub(super) fn toml_message(text: &str, e: &toml::de::Error) -> String {
    let message = e.message().trim().replace(['\n', '\r'], " ");
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            format!("line {line}, column {column}: {message}")
        }
        None => message,
    }
}

pub(super) fn positive(key: &str, v: f64) -> std::result::Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("{key} = {} must be positive", crate::numbers::show(v)))
    }
}

/// Refuses a count above its documented limit (the work or memory it asks for).
pub(super) fn at_most(key: &str, value: usize, limit: usize) -> std::result::Result<(), String> {
    if value > limit {
        Err(format!("{key} = {value} is above the limit of {limit}"))
    } else {
        Ok(())
    }
}

/// Refuses a list in which a value appears twice (its rows and files would collide).
pub(super) fn no_duplicates(key: &str, values: &[f64]) -> std::result::Result<(), String> {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    match sorted.windows(2).find(|w| w[0] == w[1]) {
        Some(w) => Err(format!("{key} lists {} twice", w[0])),
        None => Ok(()),
    }
}

/// Refuses a pair `[lo, hi]` that is not finite and ordered.
pub(super) fn ordered_pair(key: &str, p: [f64; 2]) -> std::result::Result<(f64, f64), String> {
    if !(p[0].is_finite() && p[1].is_finite()) || p[0] > p[1] {
        return Err(format!(
            "{key} = [{}, {}]: the lower bound must not exceed the upper",
            crate::numbers::show(p[0]),
            crate::numbers::show(p[1])
        ));
    }
    Ok((p[0], p[1]))
}
