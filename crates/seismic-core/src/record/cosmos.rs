//! COSMOS V1 / V2 (`.v1`, `.v2`, `.V2c`; COSMOS strong-motion format v01.20): a stated number of
//! text lines (line 11 giving the processed peak, `Max = -161.962 cm/sec2`), 100 integer and 100
//! real header values in stated Fortran formats (real value 62: the sampling interval in ms),
//! comment lines, then `N acceleration pts ... units=cm/sec2 ... Format=(8F10.5)` and the
//! samples in fixed-width fields (read by width: Fortran lets fields touch).

use super::format::{Format, ReadOptions};
use super::raw::{check_count, Raw, StatedPeak};
use super::units::parse_token;
use super::units::AccelerationUnits;

/// Reads a COSMOS V1 or V2 file (the first series in it, which must be an acceleration).
fn parse(text: &str) -> Result<Raw, String> {
    let lines: Vec<&str> = text.lines().collect();
    let line = |i: usize| lines.get(i).copied().ok_or_else(|| format!("the COSMOS file ends at line {i}"));
    let text_count = number_before(line(0)?, "text lines")
        .ok_or_else(|| "line 1: no \"(Format v.. with N text lines)\": not a COSMOS file".to_string())?;
    let mut at = text_count;
    let (_, int_lines, _) = block_header(line(at)?, at + 1, "Integer-header values")?;
    at = at.checked_add(1 + int_lines).filter(|e| *e < lines.len()).ok_or_else(|| {
        format!("line {}: {int_lines} integer-header lines are announced but the file ends first", at + 1)
    })?;
    let (real_count, real_lines, real_format) = block_header(line(at)?, at + 1, "Real-header values")?;
    let real_end = at.checked_add(1 + real_lines).filter(|e| *e <= lines.len()).ok_or_else(|| {
        format!("line {}: {real_lines} real-header lines are announced but the file ends first", at + 1)
    })?;
    let reals = fixed_width(&lines[at + 1..real_end], real_format, real_count, at + 2)?;
    at = real_end;
    let comments = number_before(line(at)?, "Comment line")
        .ok_or_else(|| format!("line {}: expected \"N Comment line(s) follow\"", at + 1))?;
    at = at
        .checked_add(1 + comments)
        .filter(|e| *e < lines.len())
        .ok_or_else(|| format!("line {}: {comments} comment lines are announced but the file ends first", at + 1))?;
    let data_header = line(at)?;
    let npts: usize = data_header
        .split_whitespace()
        .next()
        .and_then(|t| t.parse().ok())
        .filter(|_| data_header.contains("pts"))
        .ok_or_else(|| format!("line {}: expected \"N acceleration pts ...\"", at + 1))?;
    let lower = data_header.to_ascii_lowercase();
    if !lower.contains("acceleration") {
        return Err(format!(
            "line {}: {:?}: not an acceleration series; seismic reads accelerations only",
            at + 1,
            data_header.trim()
        ));
    }
    check_count(at + 1, "pts", npts)?;
    let units_text = lower.split("units=").nth(1).map(|r| r.split(['(', ',']).next().unwrap_or("").trim().to_string());
    let units = units_text
        .as_deref()
        .and_then(parse_token)
        .ok_or_else(|| format!("line {}: units {:?} not understood", at + 1, units_text.unwrap_or_default()))?;
    let format = data_header
        .split("Format=")
        .nth(1)
        .and_then(field_format)
        .ok_or_else(|| format!("line {}: no Format=(..) for the samples", at + 1))?;
    let rows = npts.div_ceil(format.0.max(1));
    let data = lines
        .get(at + 1..at + 1 + rows)
        .ok_or_else(|| format!("the header says {npts} pts but the file ends first"))?;
    let values = fixed_width(data, format, npts, at + 2)?;
    // What follows the samples is the end of the channel, not more samples.
    if let Some(next) = lines.get(at + 1 + rows) {
        if next.split_whitespace().next().is_some_and(|t| t.parse::<f64>().is_ok()) {
            return Err(format!("line {}: more samples than the header's {npts} pts", at + 2 + rows));
        }
    }
    let dt_ms =
        reals.get(61).copied().filter(|v| *v > 0.0).ok_or_else(|| {
            "real header value 62 (the sampling interval in ms) is missing or unspecified".to_string()
        })?;
    // "approx 70 secs" must agree with pts × the interval.
    let approx = data_header
        .split("approx")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|v| v.parse::<f64>().ok());
    if let Some(secs) = approx {
        let length = npts as f64 * dt_ms / 1000.0;
        if (length - secs).abs() > 0.05 * secs + 1.0 {
            return Err(format!(
                "line {}: {npts} pts at {dt_ms} ms (real header value 62) last {length} s, not the approx {secs} secs stated",
                at + 1
            ));
        }
    }
    let stated_peak = lines.get(10).map(|l| stated_max(l, units)).transpose()?.flatten();
    let station =
        lines.get(4).and_then(|l| l.split("Code:").nth(1)).and_then(|r| r.split_whitespace().next()).map(String::from);
    let component = lines
        .get(8)
        .map(|l| l.split("(Rcrdr").next().unwrap_or(l))
        .and_then(|l| l.rsplit_once(':'))
        .map(|(_, r)| r.trim().to_string())
        .filter(|c| !c.is_empty());
    Ok(Raw {
        units: Some(units),
        dt_s: Some(dt_ms / 1000.0),
        station,
        component,
        stated_peak,
        ..Raw::plain(if text.contains("Corrected acceleration") { "COSMOS V2" } else { "COSMOS V1" }, values)
    })
}

/// The integer just before `word` on `line` (`100 Integer-header values` → 100).
fn number_before(line: &str, word: &str) -> Option<usize> {
    let before = &line[..line.find(word)?];
    before.split_whitespace().last()?.trim_start_matches('(').parse().ok()
}

/// `100 Real-header values follow on 17 lines, Format= (6F13.6)` → (100, 17, (6, 13)).
fn block_header(line: &str, number: usize, what: &str) -> Result<(usize, usize, (usize, usize)), String> {
    let bad =
        || format!("line {number}: expected \"N {what} follow on L lines, Format= (..)\", found {:?}", line.trim());
    let count = number_before(line, what).ok_or_else(bad)?;
    if count > 10_000 {
        return Err(format!("line {number}: {count} {what}: a COSMOS header holds 100"));
    }
    let lines = number_before(line, "lines").ok_or_else(bad)?;
    if lines > 10_000 {
        return Err(format!("line {number}: {lines} lines of {what}: a COSMOS header holds 10 to 20"));
    }
    let format = line.split("Format=").nth(1).and_then(field_format).ok_or_else(bad)?;
    Ok((count, lines, format))
}

/// A Fortran field format: `(8F10.5)` → (8 per line, width 10).
fn field_format(text: &str) -> Option<(usize, usize)> {
    let inner = text.trim().trim_start_matches('(');
    let kind = inner.find(['F', 'E', 'I', 'f', 'e', 'i'])?;
    let per_line: usize = inner[..kind].trim().parse().ok()?;
    let width: usize = inner[kind + 1..].split(['.', ')']).next()?.trim().parse().ok()?;
    (per_line > 0 && width > 0).then_some((per_line, width))
}

/// The first `count` values of fixed-width `lines` (first line number `first`).
fn fixed_width(
    lines: &[&str],
    (per_line, width): (usize, usize),
    count: usize,
    first: usize,
) -> Result<Vec<f64>, String> {
    let mut values = Vec::with_capacity(count);
    for (i, line) in lines.iter().enumerate() {
        let chars: Vec<char> = line.chars().collect();
        for field in chars.chunks(width).take(per_line) {
            if values.len() == count {
                break;
            }
            let token: String = field.iter().collect();
            let token = token.trim();
            if token.is_empty() {
                continue;
            }
            let v: f64 = token
                .replace(['D', 'd'], "E")
                .parse()
                .map_err(|_| format!("line {}: {token:?} is not a number", first + i))?;
            if !v.is_finite() {
                return Err(format!("line {}: {token:?} is not a finite number", first + i));
            }
            values.push(v);
        }
    }
    if values.len() != count {
        return Err(format!("the header says {count} values but the file holds {}", values.len()));
    }
    Ok(values)
}

/// `... Max =  -161.962 cm/sec2 at ...` on the 11th text line, with its conversion to the
/// samples' units.
fn stated_max(line: &str, units: AccelerationUnits) -> Result<Option<StatedPeak>, String> {
    let Some(rest) = line.split("Max =").nth(1) else { return Ok(None) };
    let mut words = rest.split_whitespace();
    let Some(value) = words.next().map(|v| v.trim_end_matches(',')) else { return Ok(None) };
    let Some(stated_units) = words.next().and_then(parse_token) else { return Ok(None) };
    let mut peak = StatedPeak::same_units(value, stated_units.name(), 11);
    peak.to_samples = stated_units.to_m_s2() / units.to_m_s2();
    Ok(Some(peak))
}

/// `format = "cosmos"` (COSMOS V1 and V2): recognised by `(Format v` on the first line or an
/// `Integer-header values follow` line.
pub(super) struct Cosmos;

impl Format for Cosmos {
    fn name(&self) -> &'static str {
        "cosmos"
    }

    fn sniff(&self, head: &[&str]) -> bool {
        head.first().is_some_and(|l| l.contains("(Format v"))
            || head.iter().any(|l| l.contains("Integer-header values follow"))
    }

    fn read(&self, text: &str, _options: &ReadOptions) -> Result<Raw, String> {
        parse(text)
    }

    /// None: the text header is read field by field for what the series is.
    fn free_text<'a>(&self, _text: &'a str) -> Vec<&'a str> {
        Vec::new()
    }
}
