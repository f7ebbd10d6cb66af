//! Ground-motion records: the readers of the agencies' formats (PEER AT2, K-NET / KiK-net,
//! ESM, COSMOS V1/V2) and of plain column files, units, metadata, interpolation. Where a file
//! states its own peak the samples are checked against it; a file that could be read two ways,
//! or that is not an acceleration series, is refused.

mod at2;
mod columns;
mod cosmos;
mod esm;
mod format;
mod knet;
mod raw;
mod registry;
pub mod units;

pub use format::{ReadOptions, RecordFormat};
pub use raw::MAX_SAMPLES;
pub use units::{AccelerationUnits, G_TO_M_S2};

use crate::error::{Error, Result};

/// A ground acceleration record sampled at a constant step, in m/s².
#[derive(Debug, Clone, PartialEq)]
pub struct GroundMotion {
    name: String,
    dt_s: f64,
    acc_m_s2: Vec<f64>,
    meta: RecordMeta,
    scale: f64,
}

/// What a record file says about itself.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RecordMeta {
    /// The format it was read as (`PEER AT2`, `K-NET`, `KiK-net`, `ESM`, `COSMOS V2`, `columns`, ...).
    pub format: String,
    /// Station code, where the file names one.
    pub station: Option<String>,
    /// Component or channel (`N-S`, `HNE`, `340 deg`), where the file names one.
    pub component: Option<String>,
    /// Units of the file's samples (`g`, `cm/s2`, `m/s2`; K-NET: counts converted to cm/s2).
    pub units: String,
    /// The peak the file states, as written with its units (checked against the samples).
    pub stated_peak: Option<String>,
}

/// A record built into the binary, so scenarios work from any directory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BuiltIn {
    /// Name used in scenarios (`file = "kobe"`).
    pub name: &'static str,
    /// File name in `ground_motions/`.
    pub file: &'static str,
    /// Column of the component used.
    pub column: usize,
    /// What it is.
    pub description: &'static str,
    /// File contents.
    pub text: &'static str,
}

/// The built-in records.
pub const BUILT_IN: [BuiltIn; 2] = [
    BuiltIn {
        name: "elcentro",
        file: "RSN6_IMPVALL.I_I-ELC180.AT2",
        column: 1,
        description: "Imperial Valley 1940, El Centro Array #9, 180 (N-S), PEER NGA-West2 RSN6",
        text: include_str!("../../../../ground_motions/RSN6_IMPVALL.I_I-ELC180.AT2"),
    },
    BuiltIn {
        name: "kobe",
        file: "kobe_1995_jma_ns_ew.txt",
        column: 1,
        description: "Hyogo-ken Nanbu (Kobe) 1995, JMA Kobe: column 1 N-S, column 2 E-W",
        text: include_str!("../../../../ground_motions/kobe_1995_jma_ns_ew.txt"),
    },
];

/// Looks up a built-in record by name.
pub fn built_in(name: &str) -> Option<&'static BuiltIn> {
    BUILT_IN.iter().find(|b| b.name == name)
}

impl GroundMotion {
    /// A record from samples in m/s² at step `dt_s`; needs at least two finite samples and dt > 0.
    pub fn new(name: impl Into<String>, dt_s: f64, acc_m_s2: Vec<f64>) -> Result<Self> {
        let name = name.into();
        let fail = |message: String| Err(Error::Record { source_name: name.clone(), message });
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return fail(format!("dt = {dt_s} s must be positive"));
        }
        if acc_m_s2.len() < 2 {
            return fail(format!("{} samples: a record needs at least 2", acc_m_s2.len()));
        }
        if acc_m_s2.len() > MAX_SAMPLES {
            return fail(format!("{} samples, above the limit of {MAX_SAMPLES}", acc_m_s2.len()));
        }
        if let Some(i) = acc_m_s2.iter().position(|a| !a.is_finite()) {
            return fail(format!("sample {} is not finite", i + 1));
        }
        Ok(Self {
            name,
            dt_s,
            acc_m_s2,
            meta: RecordMeta { format: "samples".into(), ..RecordMeta::default() },
            scale: 1.0,
        })
    }

    /// The record named `name`.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// The record with `meta` as what its file says about it.
    pub fn with_meta(mut self, meta: RecordMeta) -> Self {
        self.meta = meta;
        self
    }

    /// What its file says about it.
    pub fn meta(&self) -> &RecordMeta {
        &self.meta
    }

    /// The factor applied to the file's accelerations so far (every `scaled` multiplied), -.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Name (file or built-in name).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Sample step, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Samples, m/s².
    pub fn samples_m_s2(&self) -> &[f64] {
        &self.acc_m_s2
    }

    /// Duration from the first to the last sample, s.
    pub fn duration_s(&self) -> f64 {
        (self.acc_m_s2.len() - 1) as f64 * self.dt_s
    }

    /// Peak ground acceleration, m/s².
    pub fn pga_m_s2(&self) -> f64 {
        self.acc_m_s2.iter().fold(0.0, |m, a| m.max(a.abs()))
    }

    /// The record multiplied by `factor`.
    pub fn scaled(&self, factor: f64) -> Self {
        Self {
            name: self.name.clone(),
            dt_s: self.dt_s,
            acc_m_s2: self.acc_m_s2.iter().map(|a| a * factor).collect(),
            meta: self.meta.clone(),
            scale: self.scale * factor,
        }
    }

    /// The record followed by `seconds` (s) of zero ground motion, whole samples rounded up:
    /// what lets a yielding building settle to its residual drift.
    pub fn with_free_vibration(&self, seconds: f64) -> Result<Self> {
        let extra = (seconds / self.dt_s).ceil();
        if !(extra.is_finite() && extra >= 0.0 && self.acc_m_s2.len() as f64 + extra <= MAX_SAMPLES as f64) {
            return Err(Error::Record {
                source_name: self.name.clone(),
                message: format!(
                    "free_vibration_s = {} adds {extra} samples of {} s: above the limit of {MAX_SAMPLES} samples",
                    crate::numbers::show(seconds),
                    crate::numbers::show(self.dt_s)
                ),
            });
        }
        let mut acc_m_s2 = self.acc_m_s2.clone();
        acc_m_s2.resize(acc_m_s2.len() + extra as usize, 0.0);
        Ok(Self { acc_m_s2, ..self.clone() })
    }

    /// Number of analysis steps with `substeps` steps per sample interval.
    pub fn step_count(&self, substeps: usize) -> usize {
        (self.acc_m_s2.len() - 1) * substeps
    }

    /// Accelerations (m/s²) at every analysis step, `substeps` per interval, from t = 0 to the
    /// end (`step_count(substeps) + 1` values), linearly interpolated.
    pub fn steps(&self, substeps: usize) -> impl Iterator<Item = f64> + '_ {
        (0..=self.step_count(substeps)).map(move |k| self.at_step(k, substeps))
    }

    /// Acceleration (m/s²) at analysis step `k` of `substeps` per interval: the sample itself on
    /// a sample, else linearly interpolated between the two around it.
    #[inline]
    pub fn at_step(&self, k: usize, substeps: usize) -> f64 {
        let (i, j) = (k / substeps, k % substeps);
        let a = &self.acc_m_s2;
        if j == 0 {
            a[i]
        } else {
            a[i] + (j as f64 * (1.0 / substeps as f64)) * (a[i + 1] - a[i])
        }
    }

    /// Acceleration (m/s²) at time `t_s`, linearly interpolated, held at the ends.
    pub fn at(&self, t_s: f64) -> f64 {
        let x = (t_s / self.dt_s).max(0.0);
        let i = x.floor() as usize;
        if i + 1 >= self.acc_m_s2.len() {
            return *self.acc_m_s2.last().unwrap_or(&0.0);
        }
        let frac = x - i as f64;
        self.acc_m_s2[i] + frac * (self.acc_m_s2[i + 1] - self.acc_m_s2[i])
    }
}

/// Reads a record from the text of a file; `source` names it in errors.
pub fn parse_record(text: &str, source: &str, options: &ReadOptions) -> Result<GroundMotion> {
    let fail = |message: String| Error::Record { source_name: source.to_string(), message };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let format = if options.format == RecordFormat::AUTO { registry::recognise(text) } else { options.format.0 };
    refuse_other_series(source, &format.free_text(text)).map_err(fail)?;
    let raw = format.read(text, options).map_err(fail)?;
    format.check_source(source, &raw).map_err(fail)?;
    let names = reconcile(
        "units",
        raw.units.map(AccelerationUnits::name),
        options.units.map(AccelerationUnits::name),
        |a, b| a == b,
    )
    .map_err(fail)?;
    let units = names
        .and_then(AccelerationUnits::parse)
        .ok_or_else(|| fail("the file does not state its units: give units = \"g\" | \"m/s2\" | \"cm/s2\"".into()))?;
    let dt = reconcile("dt", raw.dt_s, options.dt_s, |a, b| (a - b).abs() <= 1e-6 * a.abs()).map_err(fail)?;
    let dt = dt.ok_or_else(|| fail("the file does not state its sample step: give dt_s".into()))?;
    if let Some(stated) = &raw.stated_peak {
        stated.check(&raw.values).map_err(fail)?;
    }
    let factor = units.to_m_s2();
    let meta = RecordMeta {
        format: raw.format.to_string(),
        station: raw.station,
        component: raw.component,
        units: units.name().to_string(),
        stated_peak: raw.stated_peak.map(|p| format!("{} {}", p.text, p.units)),
    };
    Ok(GroundMotion::new(source, dt, raw.values.into_iter().map(|v| v * factor).collect())?.with_meta(meta))
}

/// Refuses velocity and displacement series (PEER `.VT2` / `.DT2`, a free-text `header` that
/// says so): the analysis needs accelerations, and reading one as such is a silent 1000x error.
fn refuse_other_series(source: &str, header: &[&str]) -> std::result::Result<(), String> {
    let lower = source.to_ascii_lowercase();
    for (ext, what) in [(".vt2", "velocity"), (".dt2", "displacement")] {
        if lower.ends_with(ext) {
            return Err(format!(
                "a PEER {what} series ({}): seismic reads accelerations only",
                &ext[1..].to_uppercase()
            ));
        }
    }
    for (i, line) in header.iter().enumerate() {
        let upper = line.to_ascii_uppercase();
        let words: Vec<&str> = upper.split(|c: char| !c.is_ascii_alphabetic()).collect();
        for what in ["VELOCITY", "DISPLACEMENT"] {
            let said = words.iter().any(|w| w.starts_with(what)) && !upper.contains("ACCEL");
            if said {
                return Err(format!(
                    "line {}: {:?}: a {} series; seismic reads accelerations only",
                    i + 1,
                    line.trim(),
                    what.to_ascii_lowercase()
                ));
            }
        }
    }
    Ok(())
}

/// Combines what the file says with what the scenario says; they must agree where both speak.
fn reconcile<T: Copy + std::fmt::Debug>(
    what: &str,
    file: Option<T>,
    given: Option<T>,
    agree: impl Fn(T, T) -> bool,
) -> std::result::Result<Option<T>, String> {
    match (file, given) {
        (Some(f), Some(g)) if !agree(f, g) => Err(format!("the scenario gives {what} = {g:?} but the file says {f:?}")),
        (f, g) => Ok(f.or(g)),
    }
}

/// The constant step of a time column (s); an uneven or non-increasing column is an error.
pub fn uniform_time_step(times: &[f64]) -> std::result::Result<f64, crate::error::Invalid> {
    columns::uniform_step(times).map_err(|m| crate::error::Invalid::key("time", m))
}
