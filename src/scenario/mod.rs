//! Scenario files (TOML): a pure parse-and-validate layer. Each section's raw serde structure
//! (`deny_unknown_fields`) and its validation live in the section's own file (building, absorbers,
//! records, analysis, design, sweep, spectrum, identify); the domain types they produce live in
//! the model, design and solver. Everything is checked before any work starts.

use std::path::{Path, PathBuf};

use serde::Deserialize;

pub use crate::design::DEFAULT_METHODS;
use crate::error::{Error, Result};
use crate::record::GroundMotion;

mod absorbers;
mod analysis;
mod building;
mod checks;
mod design;
mod identify;
mod pushover;
mod records;
mod spectrum;
mod sweep;

use absorbers::*;
pub use analysis::*;
pub use building::*;
use checks::*;
pub use checks::{
    DEFAULT_ACCURACY, DEFAULT_MAX_STEPS, MAX_ABSORBERS, MAX_FAMILY, MAX_FLOORS, MAX_FRF_POINTS, MAX_FRF_VALUES,
    MAX_GA_EVALUATIONS, MAX_GENERATIONS, MAX_MASS_RATIO, MAX_NAME_BYTES, MAX_NEWTON_ITERATIONS, MAX_PEAK_GRID,
    MAX_POPULATION, MAX_RECORDS, MAX_SCALES, MAX_SCENARIO_BYTES, MAX_SWEEP_POINTS, MIN_ABSORBER_MASS_FRACTION,
};
pub use design::*;
use identify::*;
pub use pushover::*;
pub use records::*;
pub use spectrum::*;
pub use sweep::*;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    name: String,
    #[serde(default)]
    building: RawBuilding,
    #[serde(default)]
    absorbers: Vec<toml::Table>,
    #[serde(default)]
    records: Vec<RawRecord>,
    #[serde(default)]
    analysis: RawAnalysis,
    #[serde(default)]
    design: RawDesign,
    sweep: Option<RawSweep>,
    spectrum: Option<RawSpectrum>,
    scaling: Option<RawScaling>,
    identify: Option<RawIdentify>,
    pushover: Option<RawPushover>,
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
    /// `[pushover]`: the static pushover's settings.
    pub pushover: PushoverSettings,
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
        let building = building(raw.building).map_err(|m| fail(format!("[building] {m}")))?;
        let floors = building.storey_count();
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
                absorber(i + 1, a, floors, building.mass().total_kg())
                    .map_err(|m| fail(format!("[[absorbers]] #{}: {m}", i + 1)))
            })
            .collect::<Result<Vec<_>>>()?;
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
        if building.hysteresis().is_some()
            && matches!(analysis.integrator, IntegratorName::Exact | IntegratorName::Dopri)
        {
            return Err(fail(format!(
                "[analysis] integrator = {:?} steps linear storeys only: [building.hysteresis] needs \"newmark\", \"hht\" or \"generalized-alpha\"",
                analysis.integrator.label()
            )));
        }
        let pushover = pushover_settings(raw.pushover).map_err(|m| fail(format!("[pushover] {m}")))?;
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
            pushover,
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

/// Turns a model error into an error of the scenario file (it names `[[absorbers]] #k` or the
/// key), so that every message names the file.
pub fn in_scenario(scenario: &Scenario, e: Error) -> Error {
    match e {
        Error::Model(message) => Error::Scenario { path: scenario.path.clone(), message },
        other => other,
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
