//! Plain column files: `%` or `#` comments, at most one header line of names (plain or as a
//! comment), samples in whitespace-, comma- or semicolon-separated columns, with or without a
//! time column.

use super::format::{Format, ReadOptions};
use super::raw::{parse_number, Raw, MAX_SAMPLES};
use super::units::AccelerationUnits;
use super::units::{in_text, mentions, unknown_slashed, Stated};

/// Reads a column file, its first column time or not as `time_column` says (None: a time column
/// where a header names one; a first column that rises like a time with no header saying so is
/// refused, asking for `format`).
fn parse(text: &str, options: &ReadOptions, time_column: Option<bool>) -> Result<Raw, String> {
    let mut dt_stated: Option<(usize, f64)> = None;
    let mut header: Option<Vec<String>> = None;
    let mut comment_names: Option<Vec<String>> = None;
    let mut text_lines = Vec::new();
    // Commas and semicolons separate columns only under a header line that uses them (the one
    // it uses: a comma under a semicolon header is a decimal comma); anywhere else they would
    // silently split decimal-comma numbers.
    let mut separator: Option<char> = None;
    let mut stated: Vec<(usize, AccelerationUnits)> = Vec::new();
    // Every value in one buffer, rows of one width: 8 bytes a value, so a record at the size
    // limit fits in memory.
    let mut flat: Vec<f64> = Vec::new();
    let mut width: Option<(usize, usize)> = None;
    let mut rows = 0usize;
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim();
        if trimmed.is_empty() {
            continue;
        }
        if let Some(comment) = trimmed.strip_prefix('%').or_else(|| trimmed.strip_prefix('#')) {
            stated.extend(stated_units(comment, i + 1)?.into_iter().map(|u| (i + 1, u)));
            if let Some(dt) = dt_in_text(comment) {
                if dt.is_nan() {
                    return Err(format!("line {}: the sample step is written as a fraction: write dt = 0.01 s", i + 1));
                }
                match dt_stated {
                    None => dt_stated = Some((i + 1, dt)),
                    Some((l, d)) if (d - dt).abs() > 1e-9 * d => {
                        return Err(format!("line {}: states dt = {dt} s but line {l} states {d} s", i + 1))
                    }
                    Some(_) => {}
                }
            }
            if rows == 0 && names_time(comment) {
                comment_names = Some(names(comment));
            }
            continue;
        }
        let fields: Vec<&str> = match separator {
            Some(sep) => trimmed.split(sep).map(str::trim).filter(|s| !s.is_empty()).collect(),
            None => {
                trimmed.split(|c: char| c == ',' || c == ';' || c.is_whitespace()).filter(|s| !s.is_empty()).collect()
            }
        };
        let starts_numeric = fields.first().is_some_and(|f| f.parse::<f64>().is_ok());
        if fields.first().is_some_and(|f| is_decimal_comma(f)) {
            return Err(format!(
                "line {}: {trimmed:?} holds a comma: decimal commas are not read (write 0.5, not 0,5)",
                i + 1
            ));
        }
        if !starts_numeric && rows == 0 {
            text_lines.push((i + 1, trimmed));
            if header.is_none() {
                stated.extend(stated_units(trimmed, i + 1)?.into_iter().map(|u| (i + 1, u)));
                separator = if trimmed.contains(';') {
                    Some(';')
                } else if trimmed.contains(',') {
                    Some(',')
                } else {
                    None
                };
                header = Some(match separator {
                    Some(sep) => trimmed.split(sep).map(|s| s.trim().to_ascii_lowercase()).collect(),
                    None => names(trimmed),
                });
            }
            continue;
        }
        if text_lines.len() > 1 {
            return Err(unsupported(&text_lines));
        }
        let stray = match separator {
            Some(';') => trimmed.contains(','),
            Some(_) => trimmed.contains(';'),
            None => trimmed.contains([',', ';']),
        };
        if stray {
            return Err(format!(
                "line {}: {trimmed:?} holds a comma: decimal commas are not read (write 0.5, not 0,5), and comma-separated columns need a header line naming them",
                i + 1
            ));
        }
        match width {
            None => width = Some((i + 1, fields.len())),
            Some((l, w)) if w != fields.len() => {
                return Err(format!(
                    "line {}: {} values where line {l} has {w}: rows of unequal length (wrapped samples, a count or step line, a cut row) are not read as columns",
                    i + 1,
                    fields.len()
                ))
            }
            Some(_) => {}
        }
        if rows >= MAX_SAMPLES {
            return Err(format!("line {}: more than the {MAX_SAMPLES}-sample limit of a record", i + 1));
        }
        for f in &fields {
            flat.push(parse_number(f).map_err(|e| format!("line {}: {e}", i + 1))?);
        }
        rows += 1;
    }
    // Where the file states its units two ways the scenario's `units` decides.
    let units = match (units_of(&stated), options.units) {
        (Err(_), Some(given)) => Some(given),
        (result, _) => result?,
    };
    if text_lines.len() > 1 && rows == 0 {
        return Err(unsupported(&text_lines));
    }
    let (first_line, w) = width.ok_or("no samples in the file")?;
    let at = |r: usize, c: usize| flat[r * w + c];
    let names_of = header.clone().or_else(|| comment_names.clone());
    let time_named = names_of.as_ref().and_then(|h| h.first()).is_some_and(|f| is_time_name(f));
    let rising = rows >= 3 && w >= 2 && (1..rows).all(|r| at(r, 0) > at(r - 1, 0));
    let has_time = match time_column {
        Some(given) => given,
        None if time_named => true,
        _ if rising => {
            return Err(
                "the first column rises like a time column, but no header names it time: give format = \"time-value\" (time, then acceleration) or format = \"columns\" (every column a series)"
                    .into(),
            )
        }
        _ => false,
    };
    let column = options.column.unwrap_or(if has_time { 2 } else { 1 });
    if column == 0 {
        return Err("column 0 does not exist: columns are counted from 1".into());
    }
    if column > w {
        return Err(format!("line {first_line}: no column {column} (the line has {w})"));
    }
    if has_time && column == 1 {
        return Err("column = 1 is the time column: give the column of the acceleration".into());
    }
    let values: Vec<f64> = if w == 1 { flat.clone() } else { (0..rows).map(|r| at(r, column - 1)).collect() };
    if w == 1 && rows > 2 && values[0].fract() == 0.0 && values[0] as usize == rows - 1 {
        return Err(format!(
            "line {first_line}: {} is the number of samples that follow, not a sample: remove it or give the format",
            values[0]
        ));
    }
    let mut dt_s = dt_stated.map(|d| d.1);
    if has_time {
        let times: Vec<f64> = (0..rows).map(|r| at(r, 0)).collect();
        let factor = time_unit(names_of.as_ref().and_then(|h| h.first()).map_or("", String::as_str))?;
        let dt = uniform_step(&times)? * factor;
        if let Some((l, d)) = dt_stated {
            if (d - dt).abs() > 1e-6 * dt {
                return Err(format!("line {l} states dt = {d} s but the time column steps by {dt} s"));
            }
        }
        dt_s = Some(dt);
    }
    drop(flat);
    let format_name = if has_time { "time-value" } else { "columns" };
    let component = header.or(comment_names).and_then(|h| h.get(column - 1).cloned());
    Ok(Raw { units, dt_s, component, ..Raw::plain(format_name, values) })
}

/// The one unit the file's comments and header state; two different ones are an error (a
/// comment may quote a peak in other units: the reader cannot tell which the samples are in).
fn units_of(stated: &[(usize, AccelerationUnits)]) -> Result<Option<AccelerationUnits>, String> {
    let Some(&(first_line, first)) = stated.first() else { return Ok(None) };
    match stated.iter().find(|(_, u)| *u != first) {
        Some((line, other)) => Err(format!(
            "the file states its units two ways ({} on line {first_line}, {} on line {line}): give units = \"g\" | \"m/s2\" | \"cm/s2\"",
            first.name(),
            other.name()
        )),
        None => Ok(Some(first)),
    }
}

/// Every unit stated on line `line`; units the reader does not know are an error.
fn stated_units(text: &str, line: usize) -> Result<Vec<AccelerationUnits>, String> {
    if let Stated::Unknown(token) = in_text(text) {
        return Err(format!("line {line}: units {token:?} not understood (expected g, gal, cm/s2 or m/s2)"));
    }
    if let Some(token) = unknown_slashed(text) {
        return Err(format!(
            "line {line}: units {token:?} are not an acceleration seismic reads (g, gal, cm/s2, m/s2)"
        ));
    }
    Ok(mentions(text))
}

/// Column names of a header line.
fn names(text: &str) -> Vec<String> {
    let sep = if text.contains([',', ';']) { &[',', ';'][..] } else { &[' ', '\t'][..] };
    let mut out: Vec<String> = Vec::new();
    let mut pending = String::new();
    for part in text.split(sep).map(str::trim).filter(|p| !p.is_empty()) {
        // "acc (g)" split on spaces: a bracketed unit belongs to the name before it.
        if part.starts_with('(') || part.starts_with('[') {
            pending = format!("{pending} {part}");
        } else {
            if !pending.is_empty() {
                out.push(pending.trim().to_ascii_lowercase());
            }
            pending = part.to_string();
        }
    }
    if !pending.is_empty() {
        out.push(pending.trim().to_ascii_lowercase());
    }
    out
}

/// True for `2,9876` or `-0,5`: a number written with a decimal comma.
fn is_decimal_comma(field: &str) -> bool {
    let Some((whole, frac)) = field.trim_start_matches(['-', '+']).split_once(',') else { return false };
    !whole.is_empty()
        && !frac.is_empty()
        && whole.bytes().all(|b| b.is_ascii_digit())
        && frac.bytes().all(|b| b.is_ascii_digit())
}

/// True when a comment reads as column names starting with time: `# time (s)  acc (g)`.
fn names_time(comment: &str) -> bool {
    let n = names(comment);
    // A comment is a header only when it reads as a few names, the first plainly `time`/`t`
    // (free prose such as "second column consists of ..." is not).
    (2..=8).contains(&n.len())
        && n.first().is_some_and(|f| {
            let word: String = f.chars().take_while(|c| c.is_alphabetic()).collect();
            word == "time" || word == "t"
        })
}

fn is_time_name(name: &str) -> bool {
    let n = name.trim().to_ascii_lowercase();
    let word: String = n.chars().take_while(|c| c.is_alphabetic()).collect();
    ["time", "t", "sec", "secs", "second", "seconds", "s", "zeit", "tiempo", "temps", "tempo"].contains(&word.as_str())
        || n.starts_with("time")
        || n == "t_s"
}

/// The factor from a time column's unit to seconds: `(s)`, `[s]`, `_s` or none: 1; `(ms)`: 1e-3.
fn time_unit(name: &str) -> Result<f64, String> {
    let n = name.to_ascii_lowercase().replace(' ', "");
    let unit: String = n
        .split(['(', '['])
        .nth(1)
        .map(|u| u.trim_end_matches([')', ']']).to_string())
        .or_else(|| n.rsplit_once('_').map(|(_, u)| u.to_string()))
        .unwrap_or_default();
    match unit.as_str() {
        "" | "s" | "sec" | "secs" | "seconds" => Ok(1.0),
        "ms" | "msec" => Ok(1e-3),
        "min" => Ok(60.0),
        other => Err(format!("the time column's unit {other:?} is not understood (give s or ms)")),
    }
}

/// The refusal of a file with a header this reader does not know, naming what it looks like.
fn unsupported(text_lines: &[(usize, &str)]) -> String {
    let all: String = text_lines.iter().map(|(_, l)| *l).collect::<Vec<_>>().join("\n");
    let looks = [
        ("Origin Time", "K-NET / KiK-net (give format = \"knet\")"),
        ("Scale Factor", "K-NET / KiK-net with a damaged header"),
        ("EVENT_NAME:", "ESM (give format = \"esm\")"),
        ("Integer-header", "COSMOS (give format = \"cosmos\")"),
        ("NPTS", "PEER AT2 (give format = \"at2\")"),
        ("SMC", "USGS SMC, which seismic does not read"),
        ("GeoNet", "GeoNet V1A/V2A, which seismic does not read"),
    ]
    .iter()
    .find(|(sig, _)| all.contains(sig))
    .map_or_else(String::new, |(_, what)| format!(", looks like {what}"));
    format!(
        "unsupported format: {} lines of text before the samples (from line {}: {:?}){looks}; seismic reads PEER AT2, K-NET, KiK-net, ESM, COSMOS V1/V2 and column files with at most one header line",
        text_lines.len(),
        text_lines[0].0,
        text_lines[0].1
    )
}

/// A sample step stated in free text: `dt=0.005 sec`, `dt = 0.01 s`.
fn dt_in_text(line: &str) -> Option<f64> {
    let l = line.to_ascii_lowercase();
    l.match_indices("dt").find_map(|(at, _)| {
        if l[..at].chars().next_back().is_some_and(|c| c.is_alphanumeric()) {
            return None; // inside a word ("Schmidt")
        }
        let rest = l[at + 2..].trim_start();
        let rest = rest.strip_prefix('=').or_else(|| rest.strip_prefix(':'))?.trim_start();
        let end = rest
            .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-' || c == '+'))
            .unwrap_or(rest.len());
        let value: f64 = rest[..end].trim_end_matches('.').parse().ok()?;
        let after = rest[end..].trim_start();
        if after.starts_with('/') {
            return Some(f64::NAN); // a fraction such as 1/100: refused below
        }
        if after.starts_with("ms") || after.starts_with("msec") {
            Some(value / 1000.0)
        } else {
            Some(value)
        }
    })
}

/// The constant step of a time column; an uneven column is an error.
pub(super) fn uniform_step(times: &[f64]) -> Result<f64, String> {
    if times.len() < 2 {
        return Err("a time column needs at least two rows".into());
    }
    let first = times[1] - times[0];
    if first.is_nan() || first <= 0.0 {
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
    Ok((times[times.len() - 1] - times[0]) / (times.len() - 1) as f64)
}

/// `format = "auto"`, `"columns"` or `"time-value"`: a column file, whose time column is
/// recognised from its header, absent or first; no header identifies one.
pub(super) struct Columns {
    name: &'static str,
    /// Whether the first column is time (None: as the header says).
    time_column: Option<bool>,
}

impl Columns {
    /// `format = "auto"`: a time column where a header names one.
    pub(super) const AUTO: Self = Self { name: "auto", time_column: None };
    /// `format = "columns"`: every column a series.
    pub(super) const PLAIN: Self = Self { name: "columns", time_column: Some(false) };
    /// `format = "time-value"`: the first column time in s.
    pub(super) const TIME_VALUE: Self = Self { name: "time-value", time_column: Some(true) };
}

impl Format for Columns {
    fn name(&self) -> &'static str {
        self.name
    }

    fn sniff(&self, _head: &[&str]) -> bool {
        false
    }

    fn read(&self, text: &str, options: &ReadOptions) -> Result<Raw, String> {
        parse(text, options, self.time_column)
    }

    fn free_text<'a>(&self, text: &'a str) -> Vec<&'a str> {
        super::format::lines_before_numbers(text)
    }
}
