//! `[[records]]`: record files, suites, components, generated records, scaling; their names.

use super::checks::*;

/// Record names that would collide with a file some command writes (`<record>.csv` beside
/// `summary.json`, `frf.csv`, `j1_table.csv`, ...): the stems of every fixed output name and
/// the prefixes of the generated ones.
pub fn is_reserved_record_name(stem: &str) -> bool {
    const NAMES: [&str; 11] = [
        "summary",
        "design",
        "ga_history",
        "frf",
        "j1_table",
        "sweep",
        "validation",
        "report",
        "spectrum",
        "identify",
        "amplitude_ratio",
    ];
    const PREFIXES: [&str; 4] = ["frf_", "ga_history_", "j1_", "spectrum_"];
    let lower = stem.to_ascii_lowercase();
    NAMES.contains(&lower.as_str()) || PREFIXES.iter().any(|p| lower.starts_with(p)) || stem.starts_with('.')
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRecord {
    pub(crate) name: Option<String>,
    pub(crate) file: Option<String>,
    pub(crate) files: Option<String>,
    pub(crate) components: Option<Vec<String>>,
    pub(crate) columns: Option<Vec<usize>>,
    pub(crate) format: Option<RecordFormat>,
    pub(crate) column: Option<usize>,
    pub(crate) units: Option<String>,
    pub(crate) dt_s: Option<f64>,
    #[serde(default = "one")]
    pub(crate) scale: f64,
    pub(crate) scale_to: Option<RawScaleTo>,
    pub(crate) generator: Option<RawGenerator>,
    pub(crate) realisations: Option<usize>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawGenerator {
    pub(crate) kind: GeneratorKind,
    pub(crate) band_hz: Option<[f64; 2]>,
    pub(crate) fg_hz: Option<f64>,
    pub(crate) zeta_g: Option<f64>,
    pub(crate) ff_hz: Option<f64>,
    pub(crate) zeta_f: Option<f64>,
    pub(crate) rms_m_s2: Option<f64>,
    pub(crate) s0: Option<f64>,
    pub(crate) pga_g: Option<f64>,
    pub(crate) duration_s: f64,
    pub(crate) dt_s: f64,
    pub(crate) seed: Option<u64>,
    pub(crate) envelope: Option<RawEnvelope>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum GeneratorKind {
    WhiteNoise,
    KanaiTajimi,
    CloughPenzien,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawEnvelope {
    pub(crate) kind: EnvelopeKind,
    pub(crate) rise_s: Option<f64>,
    pub(crate) hold_s: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum EnvelopeKind {
    None,
    Trapezoid,
    SaragoniHart,
}

/// Most samples of one generated record's realisations together (1.6 GB).
pub const MAX_GENERATED_SAMPLES: usize = 200_000_000;

/// Most realisations of one generated record.
pub const MAX_REALISATIONS: usize = 1_000;

/// The default seed of a generated record: from its name, so that two records of one scenario
/// never share their random numbers.
pub(crate) fn seed_of(name: &str) -> u64 {
    use sha2::{Digest, Sha256};
    let digest = Sha256::digest(name.as_bytes());
    u64::from_le_bytes(digest[..8].try_into().unwrap_or_default())
}

pub(crate) fn generator(g: &RawGenerator, name: &str) -> std::result::Result<crate::generate::Generator, String> {
    use crate::generate::{Envelope, Generator, Intensity, Shape};
    let kind = match g.kind {
        GeneratorKind::WhiteNoise => "white-noise",
        GeneratorKind::KanaiTajimi => "kanai-tajimi",
        GeneratorKind::CloughPenzien => "clough-penzien",
    };
    let applies: &[&str] = match g.kind {
        GeneratorKind::WhiteNoise => &["band_hz"],
        GeneratorKind::KanaiTajimi => &["fg_hz", "zeta_g"],
        GeneratorKind::CloughPenzien => &["fg_hz", "zeta_g", "ff_hz", "zeta_f"],
    };
    let given = [
        ("band_hz", g.band_hz.is_some()),
        ("fg_hz", g.fg_hz.is_some()),
        ("zeta_g", g.zeta_g.is_some()),
        ("ff_hz", g.ff_hz.is_some()),
        ("zeta_f", g.zeta_f.is_some()),
    ];
    if let Some((key, _)) = given.iter().find(|(k, set)| *set && !applies.contains(k)) {
        return Err(format!("generator.{key} does not apply to kind = \"{kind}\""));
    }
    positive("generator.duration_s", g.duration_s)?;
    positive("generator.dt_s", g.dt_s)?;
    // The samples the generator makes: one at t = 0 and one every dt_s up to duration_s.
    let samples = (g.duration_s / g.dt_s).round() + 1.0;
    if !(samples >= 16.0 && samples <= crate::record::MAX_SAMPLES as f64) {
        return Err(format!(
            "generator: duration_s / dt_s + 1 = {} samples: give 16 to {}",
            crate::numbers::show(samples),
            crate::record::MAX_SAMPLES
        ));
    }
    let nyquist = 0.5 / g.dt_s;
    let need = |key: &str, v: Option<f64>| v.ok_or_else(|| format!("generator: kind = \"{kind}\" needs {key}"));
    let shape = match g.kind {
        GeneratorKind::WhiteNoise => {
            let [lo, hi] = g.band_hz.ok_or("generator: white-noise needs band_hz = [low, high]")?;
            if !(lo >= 0.0 && hi > lo && hi <= nyquist) {
                return Err(format!(
                    "generator.band_hz = [{lo}, {hi}]: give 0 <= low < high <= the {nyquist} Hz Nyquist frequency"
                ));
            }
            Shape::WhiteNoise { lo_hz: lo, hi_hz: hi }
        }
        GeneratorKind::KanaiTajimi => {
            Shape::KanaiTajimi { fg_hz: need("fg_hz", g.fg_hz)?, zeta_g: need("zeta_g", g.zeta_g)? }
        }
        GeneratorKind::CloughPenzien => Shape::CloughPenzien {
            fg_hz: need("fg_hz", g.fg_hz)?,
            zeta_g: need("zeta_g", g.zeta_g)?,
            ff_hz: need("ff_hz", g.ff_hz)?,
            zeta_f: need("zeta_f", g.zeta_f)?,
        },
    };
    for (key, v) in [("fg_hz", g.fg_hz), ("zeta_g", g.zeta_g), ("ff_hz", g.ff_hz), ("zeta_f", g.zeta_f)] {
        if let Some(v) = v {
            positive(&format!("generator.{key}"), v)?;
        }
    }
    let intensity = match (g.rms_m_s2, g.s0, g.pga_g) {
        (Some(r), None, None) => {
            in_range("generator.rms_m_s2", r, 1e-9, 100.0)?;
            Intensity::Rms(r)
        }
        (None, Some(s0), None) => {
            in_range("generator.s0", s0, 1e-20, 100.0)?;
            Intensity::S0(s0)
        }
        (None, None, Some(p)) => {
            in_range("generator.pga_g", p, 1e-9, 10.0)?;
            Intensity::PgaG(p)
        }
        _ => return Err("generator: give one of rms_m_s2, s0 or pga_g".into()),
    };
    let envelope = match &g.envelope {
        None => Envelope::None,
        Some(e) if e.kind != EnvelopeKind::Trapezoid && (e.rise_s.is_some() || e.hold_s.is_some()) => {
            return Err("generator.envelope: rise_s and hold_s go with kind = \"trapezoid\"".into())
        }
        Some(e) => match e.kind {
            EnvelopeKind::None => Envelope::None,
            EnvelopeKind::SaragoniHart => Envelope::SaragoniHart,
            EnvelopeKind::Trapezoid => {
                let (rise, hold) = (e.rise_s.unwrap_or(0.1 * g.duration_s), e.hold_s.unwrap_or(0.5 * g.duration_s));
                if !(rise > 0.0) {
                    return Err(format!("generator.envelope.rise_s = {} must be positive", crate::numbers::show(rise)));
                }
                if !(hold >= 0.0) {
                    return Err(format!(
                        "generator.envelope.hold_s = {} must be zero or positive",
                        crate::numbers::show(hold)
                    ));
                }
                if rise + hold >= g.duration_s {
                    return Err(format!(
                        "generator.envelope: rise_s + hold_s = {} must be below duration_s = {}",
                        crate::numbers::show(rise + hold),
                        crate::numbers::show(g.duration_s)
                    ));
                }
                Envelope::Trapezoid { rise_s: rise, hold_s: hold }
            }
        },
    };
    let gen = Generator {
        shape,
        intensity,
        envelope,
        duration_s: g.duration_s,
        dt_s: g.dt_s,
        seed: g.seed.unwrap_or_else(|| seed_of(name)),
    };
    if gen.bins_with_power() == 0 {
        return Err(format!(
            "generator: no frequency of a {} s record (spacing {} Hz) lies in the spectrum: widen band_hz or lengthen duration_s",
            crate::numbers::show(g.duration_s),
            crate::numbers::show(1.0 / g.duration_s)
        ));
    }
    Ok(gen)
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScaleTo {
    pub(crate) sa_g: f64,
    pub(crate) period_s: Option<f64>,
    pub(crate) period: Option<String>,
}

/// Where on the spectrum a record is scaled to its target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpectralPeriod {
    /// A period, s.
    Seconds(f64),
    /// The bare building's natural period of this mode (1-based): `"T1"`, `"T2"`, ...
    Mode(usize),
}

/// `scale_to`: the record scaled so that its pseudo-spectral acceleration at `period` (at the
/// `[spectrum]` damping) is `sa_g`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaleTo {
    /// Target pseudo-spectral acceleration, g.
    pub sa_g: f64,
    /// Where.
    pub period: SpectralPeriod,
}

pub(crate) fn one() -> f64 {
    1.0
}

/// Where a record comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum RecordSource {
    /// Generated: the generator and the realisation (from 0).
    Generated(crate::generate::Generator, u64),
    /// A record built into the binary.
    BuiltIn(&'static crate::record::BuiltIn),
    /// A file, resolved against the scenario's folder.
    File(PathBuf),
    /// A record given by a library caller (the Python module's numpy records), used as it is,
    /// with where it came from in words.
    Given(std::sync::Arc<crate::record::GroundMotion>, String),
}

/// A validated record request.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordSpec {
    /// Name used in outputs.
    pub name: String,
    /// The recording it is a component of, and the component (`components = [...]`).
    pub component_of: Option<(String, String)>,
    /// The generated record it is a realisation of (`realisations = N`).
    pub realisation_of: Option<String>,
    /// Scaling to a spectral target, on top of `scale`.
    pub scale_to: Option<ScaleTo>,
    /// Where it comes from.
    pub source: RecordSource,
    /// Reader options.
    pub options: ReadOptions,
    /// Scale factor on the accelerations (-).
    pub scale: f64,
}

impl RecordSpec {
    /// The record as a figure's title names it: a built-in record by its event, station and
    /// component; another by its name.
    pub fn title(&self) -> String {
        match &self.source {
            RecordSource::BuiltIn(b) => {
                let mut parts = b.description.splitn(2, ':');
                let event = parts.next().unwrap_or(b.description).trim();
                let column = format!("column {}", self.options.column.unwrap_or(b.column));
                let component = parts
                    .next()
                    .and_then(|c| c.split(',').find_map(|part| part.trim().strip_prefix(column.as_str())))
                    .map(str::trim);
                match component {
                    Some(c) if !c.is_empty() => format!("{event}, {c}"),
                    _ => event.to_string(),
                }
            }
            _ => self.name.clone(),
        }
    }
}

/// The records one `[[records]]` entry stands for: one file; every file a glob or folder
/// matches (`files`); or the components of one recording (`components`, as file extensions
/// or, with `columns`, as columns of one file).
pub(crate) fn records_of(r: RawRecord, base: &Path, floors: usize) -> std::result::Result<Vec<RecordSpec>, String> {
    if let Some(g) = &r.generator {
        return generated(&r, g);
    }
    if r.realisations.is_some() {
        return Err("realisations goes with generator = {...}".into());
    }
    match (&r.file, &r.files) {
        (Some(_), Some(_)) => return Err("give file or files, not both".into()),
        (None, None) => return Err("give file (one record), files (a glob or a folder) or generator".into()),
        _ => {}
    }
    if let Some(pattern) = r.files.clone() {
        if r.name.is_some() || r.components.is_some() || r.columns.is_some() {
            return Err("files = ... names each record by its file: name, components and columns go with file".into());
        }
        let paths = expand_files(&pattern, base)?;
        return paths
            .into_iter()
            .map(|p| {
                let file = p.to_string_lossy().into_owned();
                record(RawRecord { file: Some(file), files: None, ..r.clone() }, Path::new(""), None, floors)
            })
            .collect();
    }
    let file = r.file.clone().unwrap_or_default();
    let Some(components) = r.components.clone() else {
        if r.columns.is_some() {
            return Err("columns = [...] names the columns of components = [...]: give both".into());
        }
        return Ok(vec![record(r, base, None, floors)?]);
    };
    if components.is_empty() {
        return Err("components is empty".into());
    }
    let recording = r.name.clone().unwrap_or_else(|| default_record_name(&file));
    let mut out = Vec::new();
    match r.columns.clone() {
        Some(columns) => {
            if columns.len() != components.len() {
                return Err(format!("{} columns for {} components", columns.len(), components.len()));
            }
            for (c, col) in components.iter().zip(columns) {
                let raw = RawRecord {
                    name: Some(format!("{recording}.{c}")),
                    column: Some(col),
                    columns: None,
                    components: None,
                    ..r.clone()
                };
                out.push(record(raw, base, Some((recording.clone(), c.clone())), floors)?);
            }
        }
        None => {
            for c in &components {
                let raw = RawRecord {
                    name: Some(format!("{recording}.{c}")),
                    file: Some(format!("{file}.{c}")),
                    components: None,
                    ..r.clone()
                };
                out.push(record(raw, base, Some((recording.clone(), c.clone())), floors)?);
            }
        }
    }
    Ok(out)
}

/// The records of a generator: one, or `realisations` named `<name>.r1`, `<name>.r2`, ...
pub(crate) fn generated(r: &RawRecord, g: &RawGenerator) -> std::result::Result<Vec<RecordSpec>, String> {
    if r.file.is_some() || r.files.is_some() || r.components.is_some() || r.columns.is_some() || r.format.is_some() {
        return Err(
            "generator = {...} makes the record: file, files, components, columns and format do not apply".into()
        );
    }
    if r.units.is_some() || r.dt_s.is_some() || r.column.is_some() || r.scale_to.is_some() {
        return Err("generator = {...} states its own units (m/s2) and step (its dt_s); remove units, dt_s, column and scale_to".into());
    }
    if !(r.scale.is_finite() && r.scale > 0.0) {
        return Err(format!("scale = {} must be positive", crate::numbers::show(r.scale)));
    }
    let name = r.name.clone().unwrap_or_else(|| "generated".into());
    check_name("name", &name)?;
    let gen = generator(g, &name)?;
    let count = r.realisations.unwrap_or(1);
    if count == 0 {
        return Err("realisations = 0 gives no record".into());
    }
    at_most("realisations", count, MAX_REALISATIONS)?;
    if gen.samples().saturating_mul(count) > MAX_GENERATED_SAMPLES {
        return Err(format!(
            "{count} realisations of {} samples are above the limit of {MAX_GENERATED_SAMPLES} generated samples (memory): give fewer, shorter or coarser",
            gen.samples()
        ));
    }
    let spec = |k: usize, name: String, of: Option<String>| RecordSpec {
        name,
        component_of: None,
        realisation_of: of,
        scale_to: None,
        source: RecordSource::Generated(gen, k as u64),
        options: ReadOptions::default(),
        scale: r.scale,
    };
    Ok(match r.realisations {
        None => vec![spec(0, name, None)],
        Some(_) => (0..count).map(|k| spec(k, format!("{name}.r{}", k + 1), Some(name.clone()))).collect(),
    })
}

/// The files a glob (`records/*.AT2`) or a folder (every regular file in it but hidden ones
/// and `*.md` notes) names, relative to `base`, sorted; none is an error.
pub(crate) fn expand_files(pattern: &str, base: &Path) -> std::result::Result<Vec<PathBuf>, String> {
    let full = base.join(pattern);
    let mut paths: Vec<PathBuf> = if full.is_dir() {
        std::fs::read_dir(&full)
            .map_err(|e| format!("files = {pattern:?}: cannot read the folder: {e}"))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_file())
            .filter(|p| {
                let name = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                !name.starts_with('.') && !name.to_ascii_lowercase().ends_with(".md")
            })
            .collect()
    } else {
        let text = full.to_string_lossy().into_owned();
        glob::glob(&text)
            .map_err(|e| format!("files = {pattern:?}: not a valid glob: {e}"))?
            .filter_map(|p| p.ok())
            .filter(|p| p.is_file())
            .filter(|p| !p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.')))
            .collect()
    };
    paths.sort();
    if paths.is_empty() {
        return Err(format!("files = {pattern:?} matches no file"));
    }
    if paths.len() > MAX_RECORDS {
        return Err(format!("files = {pattern:?} matches {} files, above the limit of {MAX_RECORDS}", paths.len()));
    }
    Ok(paths)
}

pub(crate) fn record(
    r: RawRecord,
    base: &Path,
    component_of: Option<(String, String)>,
    floors: usize,
) -> std::result::Result<RecordSpec, String> {
    let file = r.file.clone().unwrap_or_default();
    let builtin = crate::record::built_in(&file);
    let source = match builtin {
        Some(b) => RecordSource::BuiltIn(b),
        None => RecordSource::File(base.join(&file)),
    };
    let scale_to = r.scale_to.clone().map(|t| scale_to(t, floors)).transpose()?;
    let units = match &r.units {
        Some(u) => Some(
            AccelerationUnits::parse(u)
                .ok_or_else(|| format!("units = {u:?}: expected \"g\", \"m/s2\" or \"cm/s2\""))?,
        ),
        None => None,
    };
    if let Some(dt) = r.dt_s {
        positive("dt_s", dt)?;
    }
    if !(r.scale.is_finite() && r.scale > 0.0) {
        return Err(format!("scale = {} must be positive", r.scale));
    }
    if r.column == Some(0) {
        return Err("column = 0: columns are counted from 1".into());
    }
    let format = r.format.unwrap_or(RecordFormat::AUTO);
    let column = r.column.or(builtin.map(|b| b.column));
    let name = r.name.unwrap_or_else(|| default_record_name(&file));
    check_name("name", &name)?;
    if is_reserved_record_name(&name) {
        return Err(format!(
            "name = {name:?} is reserved: {name}.csv would collide with an output of seismic (summary, design, frf, j1_..., ...); give another name"
        ));
    }
    Ok(RecordSpec {
        name,
        component_of,
        realisation_of: None,
        scale_to,
        source,
        options: ReadOptions { format, column, units, dt_s: r.dt_s },
        scale: r.scale,
    })
}

pub(crate) fn scale_to(t: RawScaleTo, floors: usize) -> std::result::Result<ScaleTo, String> {
    positive("scale_to.sa_g", t.sa_g)?;
    let period = match (t.period_s, t.period.as_deref()) {
        (Some(p), None) => {
            positive("scale_to.period_s", p)?;
            SpectralPeriod::Seconds(p)
        }
        (None, Some(name)) => {
            let mode = name
                .strip_prefix('T')
                .and_then(|m| m.parse::<usize>().ok())
                .filter(|m| (1..=floors).contains(m))
                .ok_or_else(|| format!("scale_to.period = {name:?}: give \"T1\" to \"T{floors}\" (a natural period of the bare building)"))?;
            SpectralPeriod::Mode(mode)
        }
        (Some(_), Some(_)) => return Err("scale_to: give period_s (s) or period = \"T1\", not both".into()),
        (None, None) => return Err("scale_to: give the period: period_s (s) or period = \"T1\"".into()),
    };
    Ok(ScaleTo { sa_g: t.sa_g, period })
}

/// A record's default name: its file name less a generic extension (`.txt`, `.csv`, `.AT2`, ...);
/// an extension that names a component (K-NET's `.NS`, `.EW2`) is kept, so that the components
/// of one recording get distinct names.
pub fn default_record_name(file: &str) -> String {
    const GENERIC: [&str; 10] = ["txt", "csv", "at2", "asc", "dat", "v1", "v2", "v2c", "acc", "tsv"];
    let path = Path::new(file);
    let name = path.file_name().map_or_else(|| file.to_string(), |n| n.to_string_lossy().into_owned());
    match path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase()) {
        Some(e) if GENERIC.contains(&e.as_str()) => path.file_stem().map_or(name, |s| s.to_string_lossy().into_owned()),
        _ => name,
    }
}
