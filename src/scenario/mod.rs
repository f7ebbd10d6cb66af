//! Scenario files (TOML): a pure parse-and-validate layer. Each section's raw serde structure
//! (`deny_unknown_fields`) and its validation live in the section's own file (building, absorbers,
//! records, analysis, design, sweep, spectrum, identify); the domain types they produce live in
//! the model, design and solver. Everything is checked before any work starts.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::design::optim::GaSettings;
pub use crate::design::DEFAULT_METHODS;
use crate::design::{AbsorberSpec, Band, DesignSettings, MassSpec, TuningName};
use crate::error::{Error, Result};
use crate::model::spec::Keys;
use crate::model::{column_storey_stiffness, devices, Building, Equations, STANDARD_GRAVITY_M_S2};
use crate::record::{AccelerationUnits, GroundMotion, ReadOptions, RecordFormat};
use crate::solver::dopri::DopriSettings;
use crate::solver::{NewmarkSettings, NewtonSettings};

mod absorbers;
mod analysis;
mod building;
mod design;
mod identify;
mod records;
mod spectrum;
mod sweep;

use absorbers::*;
pub use analysis::*;
pub use building::*;
pub use design::*;
use identify::*;
pub use records::*;
pub use spectrum::*;
pub use sweep::*;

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
fn check_name(key: &str, name: &str) -> std::result::Result<(), String> {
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

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    name: String,
    #[serde(default)]
    building: RawBuilding,
    #[serde(default)]
    absorbers: Vec<toml::Table>,
    records: Vec<RawRecord>,
    #[serde(default)]
    analysis: RawAnalysis,
    #[serde(default)]
    design: RawDesign,
    sweep: Option<RawSweep>,
    spectrum: Option<RawSpectrum>,
    scaling: Option<RawScaling>,
    identify: Option<RawIdentify>,
}

/// Refuses `v` outside [lo, hi].
fn in_range(key: &str, v: f64, lo: f64, hi: f64) -> std::result::Result<(), String> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(format!("{key} = {} must lie in [{lo:e}, {hi}]", crate::numbers::show(v)))
    }
}

/// A scenario, validated.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Name, used for the default output folder.
    pub name: String,
    /// File it was read from.
    pub path: PathBuf,
    /// The scenario's text, as read (part of a sweep's fingerprint).
    pub text: String,
    /// The bare building.
    pub building: Building,
    /// Absorbers to design or build.
    pub absorbers: Vec<AbsorberSpec>,
    /// Records to run.
    pub records: Vec<RecordSpec>,
    /// Analysis settings.
    pub analysis: AnalysisSettings,
    /// Optimiser and cost settings.
    pub design: DesignSettings,
    /// What the design and FRF reports show.
    pub report: DesignReport,
    /// The mass-ratio sweep (defaults: each ratio from 1x to 4x its value in 31 points).
    pub sweep: SweepSettings,
    /// Response spectra settings.
    pub spectrum: SpectrumSettings,
    /// Scaling of the whole suite to a target spectrum.
    pub suite_scaling: Option<SuiteScaling>,
    /// `[identify]`: how a measurement is read and what is fitted.
    pub identify: crate::identify::Settings,
    /// Folders of `files = ...` record suites (no output may go there).
    pub record_folders: Vec<PathBuf>,
    /// Storey height, m, where the building is given by its columns (their length): the drift
    /// ratio's denominator for the plausibility warnings; None for storey stiffnesses.
    pub storey_height_m: Option<f64>,
}

impl Scenario {
    /// What `seismic identify` starts from: this scenario's building, absorbers and design.
    pub fn identify_subject(&self) -> crate::identify::Subject<'_> {
        crate::identify::Subject {
            name: &self.name,
            path: &self.path,
            building: &self.building,
            absorbers: &self.absorbers,
            gravity_m_s2: self.analysis.gravity_m_s2,
            response_floor: self.analysis.response_floor,
            design: &self.design,
        }
    }

    /// Reads and validates a scenario file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = crate::input::read_text(path, MAX_SCENARIO_BYTES).map_err(|m| scenario_error(path, m.into()))?;
        Self::parse(&text, path)
    }

    /// Parses and validates scenario text; `path` names it in errors and anchors relative files.
    pub fn parse(text: &str, path: &Path) -> Result<Self> {
        let raw: RawScenario = toml::from_str(text).map_err(|e| scenario_error(path, toml_message(text, &e)))?;
        let fail = |m: String| scenario_error(path, m);
        check_name("name", &raw.name).map_err(fail)?;
        let (building, storey_height_m) = building(raw.building).map_err(|m| fail(format!("[building] {m}")))?;
        let floors = building.storey_count();
        if floors > MAX_FLOORS {
            return Err(fail(format!("[building] {floors} floors, above the limit of {MAX_FLOORS}")));
        }
        if raw.absorbers.len() > MAX_ABSORBERS {
            return Err(fail(format!(
                "[[absorbers]]: {} absorbers, above the limit of {MAX_ABSORBERS}",
                raw.absorbers.len()
            )));
        }
        let absorbers = raw
            .absorbers
            .into_iter()
            .enumerate()
            .map(|(i, a)| {
                absorber(i + 1, a, floors, building.masses_kg().iter().sum())
                    .map_err(|m| fail(format!("[[absorbers]] #{}: {m}", i + 1)))
            })
            .collect::<Result<Vec<_>>>()?;
        if raw.records.is_empty() {
            return Err(fail("no [[records]]: give at least one ground motion".into()));
        }
        if raw.records.len() > MAX_RECORDS {
            return Err(fail(format!("[[records]]: {} records, above the limit of {MAX_RECORDS}", raw.records.len())));
        }
        let base = path.parent().unwrap_or(Path::new("."));
        let mut records = Vec::new();
        let record_folders: Vec<PathBuf> = raw
            .records
            .iter()
            .filter_map(|r| r.files.as_ref())
            .map(|pattern| {
                let full = base.join(pattern);
                if full.is_dir() {
                    full
                } else {
                    full.parent().map_or_else(|| PathBuf::from("."), Path::to_path_buf)
                }
            })
            .collect();
        for (i, r) in raw.records.into_iter().enumerate() {
            records.extend(records_of(r, base, floors).map_err(|m| fail(format!("[[records]] #{}: {m}", i + 1)))?);
        }
        if records.len() > MAX_RECORDS {
            return Err(fail(format!("[[records]]: {} records, above the limit of {MAX_RECORDS}", records.len())));
        }
        let mut names: Vec<&str> = records.iter().map(|r| r.name.as_str()).collect();
        names.sort_unstable();
        if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
            return Err(fail(format!("[[records]]: two records are named {:?}; give each a distinct name", w[0])));
        }
        let analysis = analysis(raw.analysis, floors).map_err(|m| fail(format!("[analysis] {m}")))?;
        let nonlinear = absorbers.iter().any(|a| !a.device.linear_under(analysis.equations));
        if analysis.integrator == IntegratorName::Exact && nonlinear {
            let m = "[analysis] integrator = \"exact\" solves linear models only: set equations = \"linear\" or use \"newmark\"";
            return Err(fail(m.into()));
        }
        let (design, report) = design(raw.design).map_err(|m| fail(format!("[design] {m}")))?;
        let by_ratio = absorbers.iter().filter(|a| matches!(a.mass, MassSpec::Ratio(_))).count();
        let curves = 2 + report.methods.len() + by_ratio * 2 * report.family_multipliers.len();
        if report.frf_points.saturating_mul(curves) > MAX_FRF_VALUES {
            return Err(fail(format!(
                "[design] frf_points × curves = {} × {curves} is above the limit of {MAX_FRF_VALUES} values: give fewer frf_points or family_multipliers",
                report.frf_points
            )));
        }
        let sweep = sweep(raw.sweep, &absorbers).map_err(|m| fail(format!("[sweep] {m}")))?;
        let spectrum = spectrum_settings(raw.spectrum).map_err(|m| fail(format!("[spectrum] {m}")))?;
        let identify = identify_settings(raw.identify, floors, absorbers.len(), analysis.response_floor)
            .map_err(|m| fail(format!("[identify] {m}")))?;
        let suite_scaling = suite_scaling(raw.scaling).map_err(|m| fail(format!("[scaling] {m}")))?;
        if suite_scaling.is_some() && records.iter().any(|r| r.scale_to.is_some()) {
            return Err(fail(
                "[scaling] scales the whole suite: remove scale_to from the records, or [scaling]".into(),
            ));
        }
        Ok(Self {
            name: raw.name,
            path: path.to_path_buf(),
            text: text.to_string(),
            building,
            absorbers,
            records,
            analysis,
            design,
            report,
            sweep,
            spectrum,
            suite_scaling,
            identify,
            record_folders,
            storey_height_m,
        })
    }
}

impl Scenario {
    /// The scenario with the records of `files` (paths as given, format recognised from each
    /// file): a record of the same name (the file's default name) is replaced, others are added.
    pub fn with_record_files(mut self, files: &[PathBuf]) -> Result<Self> {
        let floors = self.building.storey_count();
        let mut seen: Vec<String> = Vec::new();
        for f in files {
            let text = f.to_string_lossy().into_owned();
            // Exactly the `[[records]]` entry `file = "<path>"`, with its defaults.
            let mut entry = toml::Table::new();
            entry.insert("file".into(), toml::Value::String(text.clone()));
            let raw: RawRecord =
                entry.try_into().map_err(|e| scenario_error(&self.path, format!("--record {text}: {e}")))?;
            let spec = record(raw, Path::new(""), None, floors)
                .map_err(|m| scenario_error(&self.path, format!("--record {text}: {m}")))?;
            if seen.contains(&spec.name) {
                return Err(scenario_error(
                    &self.path,
                    format!("--record {text}: another --record file is also named {:?}; rename one", spec.name),
                ));
            }
            seen.push(spec.name.clone());
            match self.records.iter_mut().find(|r| r.name == spec.name) {
                Some(r) => *r = spec,
                None => self.records.push(spec),
            }
            // The fingerprint of a sweep covers what the command line changed.
            self.text.push_str(&format!("\n# --record {text}\n"));
        }
        if self.records.len() > MAX_RECORDS {
            return Err(scenario_error(
                &self.path,
                format!("{} records, above the limit of {MAX_RECORDS}", self.records.len()),
            ));
        }
        Ok(self)
    }
}

impl Scenario {
    /// The scenario with `records` in place of its `[[records]]`: a library caller's own records
    /// (the Python module's), each with where it came from in words. Their names are checked as
    /// a `[[records]]` name is; `[scaling]` still applies to them.
    pub fn with_given_records(mut self, records: Vec<(GroundMotion, String)>) -> Result<Self> {
        let fail = |m: String| scenario_error(&self.path, m);
        if records.is_empty() {
            return Err(fail("no records given: give at least one ground motion".into()));
        }
        if records.len() > MAX_RECORDS {
            return Err(fail(format!("{} records given, above the limit of {MAX_RECORDS}", records.len())));
        }
        let mut specs: Vec<RecordSpec> = Vec::new();
        for (i, (motion, source)) in records.into_iter().enumerate() {
            let name = motion.name().to_string();
            let named = |m: String| fail(format!("record #{} ({name:?}): {m}", i + 1));
            check_name("name", &name).map_err(named)?;
            if is_reserved_record_name(&name) {
                return Err(named("the name is reserved: its .csv would collide with an output of seismic".into()));
            }
            if specs.iter().any(|s| s.name == name) {
                return Err(named("another given record has this name; give each a distinct name".into()));
            }
            specs.push(RecordSpec {
                name,
                component_of: None,
                realisation_of: None,
                scale_to: None,
                source: RecordSource::Given(std::sync::Arc::new(motion), source),
                options: ReadOptions::default(),
                scale: 1.0,
            });
        }
        self.records = specs;
        Ok(self)
    }
}

/// The record of one `[[records]]` entry holding a single `file` (a path resolved against
/// `base`, or a built-in name) with its reader keys (`format`, `column`, `units`, `dt_s`,
/// `scale`, `name`): how a library caller reads a record file as a scenario would. `source`
/// names the entry in errors.
pub fn record_entry(entry: toml::Table, base: &Path, source: &str) -> Result<RecordSpec> {
    let fail = |message: String| Error::Record { source_name: source.to_string(), message };
    let raw: RawRecord =
        entry.try_into().map_err(|e: toml::de::Error| fail(e.message().trim().replace(['\n', '\r'], " ")))?;
    if raw.scale_to.is_some() || raw.components.is_some() || raw.files.is_some() || raw.generator.is_some() {
        return Err(fail(
            "a single record file is read here: scale_to, components, files and generator go in a scenario".into(),
        ));
    }
    if raw.file.is_none() {
        return Err(fail("give the file".into()));
    }
    records::record(raw, base, None, usize::MAX).map_err(fail)
}

fn scenario_error(path: &Path, message: String) -> Error {
    Error::Scenario { path: path.to_path_buf(), message }
}

/// One line from a TOML error: `line L, column C: message`.
fn toml_message(text: &str, e: &toml::de::Error) -> String {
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

fn positive(key: &str, v: f64) -> std::result::Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("{key} = {} must be positive", crate::numbers::show(v)))
    }
}

/// Refuses a count above its documented limit (the work or memory it asks for).
fn at_most(key: &str, value: usize, limit: usize) -> std::result::Result<(), String> {
    if value > limit {
        Err(format!("{key} = {value} is above the limit of {limit}"))
    } else {
        Ok(())
    }
}

/// Refuses a list in which a value appears twice (its rows and files would collide).
fn no_duplicates(key: &str, values: &[f64]) -> std::result::Result<(), String> {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    match sorted.windows(2).find(|w| w[0] == w[1]) {
        Some(w) => Err(format!("{key} lists {} twice", w[0])),
        None => Ok(()),
    }
}
