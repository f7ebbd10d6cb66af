//! Ground-motion records: readers for PEER AT2 and column text files, units, interpolation.

use crate::error::{Error, Result};

/// Most samples a record may hold (beyond any real accelerogram; the analysis would not fit in memory).
pub const MAX_SAMPLES: usize = 50_000_000;

/// Standard gravity used to convert records given in g, m/s² per g.
pub const G_TO_M_S2: f64 = 9.80665;

/// A ground acceleration record sampled at a constant step, in m/s².
#[derive(Debug, Clone, PartialEq)]
pub struct GroundMotion {
    name: String,
    dt_s: f64,
    acc_m_s2: Vec<f64>,
}

/// Units of acceleration a record may be written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AccelerationUnits {
    /// Multiples of standard gravity.
    G,
    /// m/s².
    MetresPerSecond2,
    /// cm/s² (gal).
    CentimetresPerSecond2,
}

impl AccelerationUnits {
    /// Parses `"g"`, `"m/s2"` or `"cm/s2"` (also `m/s^2`, `cm/s^2`, `gal`).
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim().to_ascii_lowercase().replace('^', "").as_str() {
            "g" => Some(Self::G),
            "m/s2" | "m/sec2" => Some(Self::MetresPerSecond2),
            "cm/s2" | "cm/sec2" | "gal" => Some(Self::CentimetresPerSecond2),
            _ => None,
        }
    }

    /// Factor to m/s².
    pub fn to_m_s2(self) -> f64 {
        match self {
            Self::G => G_TO_M_S2,
            Self::MetresPerSecond2 => 1.0,
            Self::CentimetresPerSecond2 => 0.01,
        }
    }

    /// Short name as used in scenarios.
    pub fn name(self) -> &'static str {
        match self {
            Self::G => "g",
            Self::MetresPerSecond2 => "m/s2",
            Self::CentimetresPerSecond2 => "cm/s2",
        }
    }
}

/// How a record file is laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RecordFormat {
    /// PEER NGA AT2 when the header says so, else columns, with a time column when the header names one.
    Auto,
    /// PEER NGA AT2: 4 header lines, the 4th giving NPTS and DT, then values.
    At2,
    /// Whitespace- or comma-separated columns of samples at a constant step.
    Columns,
    /// First column time (s), chosen column acceleration.
    TimeValue,
}

/// What the reader needs beyond the file itself.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadOptions {
    /// Layout.
    pub format: RecordFormat,
    /// 1-based column of the acceleration (counting a time column, if any).
    pub column: usize,
    /// Units, where the file does not state them.
    pub units: Option<AccelerationUnits>,
    /// Sample step in s, where the file does not state it.
    pub dt_s: Option<f64>,
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self { format: RecordFormat::Auto, column: 1, units: None, dt_s: None }
    }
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
        text: include_str!("../ground_motions/RSN6_IMPVALL.I_I-ELC180.AT2"),
    },
    BuiltIn {
        name: "kobe",
        file: "kobe_1995_jma_ns_ew.txt",
        column: 1,
        description: "Hyogo-ken Nanbu (Kobe) 1995, JMA Kobe, N-S",
        text: include_str!("../ground_motions/kobe_1995_jma_ns_ew.txt"),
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
        if let Some(i) = acc_m_s2.iter().position(|a| !a.is_finite()) {
            return fail(format!("sample {} is not finite", i + 1));
        }
        Ok(Self { name, dt_s, acc_m_s2 })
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
        Self { name: self.name.clone(), dt_s: self.dt_s, acc_m_s2: self.acc_m_s2.iter().map(|a| a * factor).collect() }
    }

    /// Number of analysis steps with `substeps` steps per sample interval.
    pub fn step_count(&self, substeps: usize) -> usize {
        (self.acc_m_s2.len() - 1) * substeps
    }

    /// Accelerations (m/s²) at every analysis step, `substeps` per interval, from t = 0 to the
    /// end (`step_count(substeps) + 1` values), linearly interpolated.
    pub fn steps(&self, substeps: usize) -> impl Iterator<Item = f64> + '_ {
        let inv = 1.0 / substeps as f64;
        let first = self.acc_m_s2[0];
        std::iter::once(first).chain(self.acc_m_s2.windows(2).flat_map(move |w| {
            (1..=substeps).map(move |j| if j == substeps { w[1] } else { w[0] + (j as f64 * inv) * (w[1] - w[0]) })
        }))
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
    let format = match options.format {
        RecordFormat::Auto if looks_like_at2(text) => RecordFormat::At2,
        other => other,
    };
    let raw = match format {
        RecordFormat::At2 => parse_at2(text).map_err(fail)?,
        _ => parse_columns(text, options, format).map_err(fail)?,
    };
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
    let factor = units.to_m_s2();
    GroundMotion::new(source, dt, raw.values.into_iter().map(|v| v * factor).collect())
}

/// Values and what the file itself said about units and step.
struct Raw {
    values: Vec<f64>,
    units: Option<AccelerationUnits>,
    dt_s: Option<f64>,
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

fn looks_like_at2(text: &str) -> bool {
    text.lines().take(4).any(|l| l.to_ascii_uppercase().contains("NPTS"))
}

/// PEER NGA AT2: 3 free lines (the 3rd stating units), then `NPTS= n, DT= dt SEC` (or the older
/// `n dt` form), then values, the last line padded.
fn parse_at2(text: &str) -> std::result::Result<Raw, String> {
    let lines: Vec<&str> = text.lines().collect();
    let header_line =
        lines.iter().position(|l| l.to_ascii_uppercase().contains("NPTS")).ok_or("no NPTS line in the AT2 header")?;
    let header = lines[header_line];
    let (npts, dt) = at2_npts_dt(header)
        .ok_or_else(|| format!("line {}: cannot read NPTS and DT from {:?}", header_line + 1, header.trim()))?;
    if npts > MAX_SAMPLES {
        return Err(format!(
            "line {}: NPTS = {npts} is beyond the {MAX_SAMPLES}-sample limit of a record",
            header_line + 1
        ));
    }
    let units = lines[..header_line].iter().find_map(|l| units_in_text(l));
    let mut values = Vec::with_capacity(npts.min(8 * lines.len()));
    for (i, line) in lines.iter().enumerate().skip(header_line + 1) {
        for token in line.split_whitespace() {
            values.push(parse_number(token).map_err(|e| format!("line {}: {e}", i + 1))?);
        }
    }
    if values.len() != npts {
        return Err(format!("the header says NPTS = {npts} but the file holds {} samples", values.len()));
    }
    Ok(Raw { values, units: Some(units.unwrap_or(AccelerationUnits::G)), dt_s: Some(dt) })
}

/// Reads `NPTS=   5372, DT=   .0100 SEC,` or `5372  0.0100  NPTS, DT`.
fn at2_npts_dt(line: &str) -> Option<(usize, f64)> {
    let upper = line.to_ascii_uppercase();
    let after = |key: &str| -> Option<&str> {
        let at = upper.find(key)? + key.len();
        let rest = line[at..].trim_start_matches(|c: char| c == '=' || c.is_whitespace());
        rest.split(|c: char| c == ',' || c.is_whitespace()).next()
    };
    if let (Some(n), Some(d)) = (after("NPTS"), after("DT")) {
        if let (Ok(n), Ok(d)) = (n.parse::<usize>(), d.parse::<f64>()) {
            return Some((n, d));
        }
    }
    let mut nums = line.split(|c: char| c == ',' || c.is_whitespace()).filter(|s| !s.is_empty());
    let n = nums.next()?.parse::<usize>().ok()?;
    let d = nums.next()?.parse::<f64>().ok()?;
    Some((n, d))
}

/// Units stated in free text: `UNITS OF G`, `(g)`, `cm/sec^2`, `cm/s2`, `m/s^2`, `gal`.
fn units_in_text(line: &str) -> Option<AccelerationUnits> {
    let l = line.to_ascii_lowercase().replace([' ', '^'], "");
    if l.contains("cm/sec2") || l.contains("cm/s2") || l.contains("(gal)") {
        Some(AccelerationUnits::CentimetresPerSecond2)
    } else if l.contains("m/sec2") || l.contains("m/s2") {
        Some(AccelerationUnits::MetresPerSecond2)
    } else if l.contains("unitsofg") || l.contains("(g)") || l.contains("[g]") {
        Some(AccelerationUnits::G)
    } else {
        None
    }
}

/// A sample step stated in free text: `dt=0.005 sec`, `dt = 0.01 s`.
fn dt_in_text(line: &str) -> Option<f64> {
    let l = line.to_ascii_lowercase();
    l.match_indices("dt").find_map(|(at, _)| {
        let rest = l[at + 2..].trim_start();
        let rest = rest.strip_prefix('=').or_else(|| rest.strip_prefix(':'))?.trim_start();
        let end = rest
            .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-' || c == '+'))
            .unwrap_or(rest.len());
        rest[..end].trim_end_matches('.').parse().ok()
    })
}

fn parse_number(token: &str) -> std::result::Result<f64, String> {
    let v: f64 = token.parse().map_err(|_| format!("{token:?} is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{token:?} is not a finite number"))
    }
}

/// Columns of numbers with `%` or `#` comments and at most one header line of names.
fn parse_columns(text: &str, options: &ReadOptions, format: RecordFormat) -> std::result::Result<Raw, String> {
    let mut units = None;
    let mut dt_s = None;
    let mut header: Option<Vec<String>> = None;
    // Commas and semicolons separate columns only under a header line that uses them; anywhere
    // else they would silently split decimal-comma numbers.
    let mut comma_separated = false;
    let mut rows: Vec<(usize, Vec<f64>)> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim();
        if trimmed.is_empty() {
            continue;
        }
        if let Some(comment) = trimmed.strip_prefix('%').or_else(|| trimmed.strip_prefix('#')) {
            units = units.or_else(|| units_in_text(comment));
            dt_s = dt_s.or_else(|| dt_in_text(comment));
            continue;
        }
        let fields: Vec<&str> =
            trimmed.split(|c: char| c == ',' || c == ';' || c.is_whitespace()).filter(|s| !s.is_empty()).collect();
        let starts_numeric = fields.first().is_some_and(|f| f.parse::<f64>().is_ok());
        if !starts_numeric && rows.is_empty() && header.is_none() {
            units = units.or_else(|| units_in_text(trimmed));
            comma_separated = trimmed.contains([',', ';']);
            header = Some(trimmed.split([',', ';']).map(|s| s.trim().to_ascii_lowercase()).collect());
            continue;
        }
        if !comma_separated && trimmed.contains([',', ';']) {
            return Err(format!(
                "line {}: {trimmed:?} holds a comma: decimal commas are not read (write 0.5, not 0,5), and comma-separated columns need a header line naming them",
                i + 1
            ));
        }
        let values = fields
            .iter()
            .map(|f| parse_number(f))
            .collect::<std::result::Result<Vec<_>, _>>()
            .map_err(|e| format!("line {}: {e}", i + 1))?;
        rows.push((i + 1, values));
    }
    let has_time = match format {
        RecordFormat::TimeValue => true,
        RecordFormat::Columns => false,
        _ => header
            .as_ref()
            .and_then(|h| h.first())
            .is_some_and(|f| f.starts_with("time") || f == "t" || f.starts_with("t ")),
    };
    let column = if has_time && options.column == 1 { 2 } else { options.column };
    if column == 0 {
        return Err("column 0 does not exist: columns are counted from 1".into());
    }
    let mut values = Vec::with_capacity(rows.len());
    let mut times = Vec::new();
    for (line, row) in &rows {
        let v = row
            .get(column - 1)
            .ok_or_else(|| format!("line {line}: no column {column} (the line has {})", row.len()))?;
        values.push(*v);
        if has_time {
            times.push(row[0]);
        }
    }
    if values.is_empty() {
        return Err("no samples in the file".into());
    }
    if has_time {
        dt_s = Some(uniform_step(&times)?);
    }
    Ok(Raw { values, units, dt_s })
}

/// The constant step of a time column; an uneven column is an error.
fn uniform_step(times: &[f64]) -> std::result::Result<f64, String> {
    if times.len() < 2 {
        return Err("a time column needs at least two rows".into());
    }
    let first = times[1] - times[0];
    if !(first > 0.0) {
        return Err("the time column does not increase".into());
    }
    for (i, w) in times.windows(2).enumerate() {
        if ((w[1] - w[0]) - first).abs() > 1e-3 * first {
            return Err(format!(
                "the time column is not evenly spaced at row {} ({} s after {} s; the first step is {first} s)",
                i + 2,
                w[1],
                w[0]
            ));
        }
    }
    let dt = (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64;
    Ok(dt)
}
