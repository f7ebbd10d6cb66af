//! PEER NGA-West1/West2 AT2: three free lines (the third stating the series and its units),
//! then `NPTS= n, DT= dt SEC` (or the older `n dt` form), then the samples, the last line padded.

use super::format::{Format, ReadOptions};
use super::raw::{check_count, parse_number, Raw};
use super::units::AccelerationUnits;
use super::units::{in_text, unknown_slashed, Stated};

/// Reads an AT2 file.
fn parse(text: &str) -> Result<Raw, String> {
    let lines: Vec<&str> = text.lines().collect();
    let header_line =
        lines.iter().position(|l| l.to_ascii_uppercase().contains("NPTS")).ok_or("no NPTS line in the AT2 header")?;
    let header = lines[header_line];
    let (npts, dt) = npts_dt(header)
        .ok_or_else(|| format!("line {}: cannot read NPTS and DT from {:?}", header_line + 1, header.trim()))?;
    check_count(header_line + 1, "NPTS", npts)?;
    // The units line is the one before NPTS (line 3); the NPTS line may state them too. The
    // title and station lines are never read for units ("Gal Canyon").
    let units_lines: Vec<(usize, &str)> =
        [header_line.checked_sub(1), Some(header_line)].into_iter().flatten().map(|i| (i, lines[i])).collect();
    let units = units_of(&units_lines)?;
    let mut values = Vec::with_capacity(npts.min(8 * lines.len()));
    for (i, line) in lines.iter().enumerate().skip(header_line + 1) {
        for token in line.split_whitespace() {
            values.push(parse_number(token).map_err(|e| format!("line {}: {e}", i + 1))?);
        }
    }
    if values.len() != npts {
        return Err(format!("the header says NPTS = {npts} but the file holds {} samples", values.len()));
    }
    let station = lines.get(1).map(|l| l.trim().to_string()).filter(|l| !l.is_empty());
    Ok(Raw { units: Some(units), dt_s: Some(dt), station, ..Raw::plain("PEER AT2", values) })
}

/// The units the header lines state: the line that speaks of units must name known ones; a
/// header silent about units is in g, as PEER writes it.
fn units_of(header: &[(usize, &str)]) -> Result<AccelerationUnits, String> {
    let mut found: Option<(usize, AccelerationUnits)> = None;
    for &(i, line) in header {
        if let Some(token) = unknown_slashed(line) {
            return Err(format!(
                "line {}: units {token:?} are not an acceleration seismic reads (g, gal, cm/s2, m/s2)",
                i + 1
            ));
        }
        let u = match in_text(line) {
            Stated::Units(u) => u,
            Stated::Unknown(token) => {
                return Err(format!("line {}: units {token:?} not understood (expected g, gal, cm/s2 or m/s2)", i + 1))
            }
            Stated::Nothing if line.to_ascii_lowercase().contains("unit") => {
                return Err(format!(
                    "line {}: {:?} speaks of units but names none that seismic knows (g, gal, cm/s2, m/s2)",
                    i + 1,
                    line.trim()
                ))
            }
            Stated::Nothing => continue,
        };
        match found {
            Some((l, f)) if f != u => {
                return Err(format!("line {} states {} but line {} states {}", i + 1, u.name(), l + 1, f.name()))
            }
            _ => found = Some((i, u)),
        }
    }
    Ok(found.map_or(AccelerationUnits::G, |f| f.1))
}

/// Reads `NPTS=   5372, DT=   .0100 SEC,` or `5372  0.0100  NPTS, DT`.
fn npts_dt(line: &str) -> Option<(usize, f64)> {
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

/// `format = "at2"`: recognised by `NPTS` in one of the first four lines (not a comment).
pub(super) struct At2;

impl Format for At2 {
    fn name(&self) -> &'static str {
        "at2"
    }

    fn sniff(&self, head: &[&str]) -> bool {
        head.iter().take(4).any(|l| l.to_ascii_uppercase().contains("NPTS") && !l.trim_start().starts_with(['#', '%']))
    }

    fn read(&self, text: &str, _options: &ReadOptions) -> Result<Raw, String> {
        parse(text)
    }

    /// The three free lines before `NPTS`.
    fn free_text<'a>(&self, text: &'a str) -> Vec<&'a str> {
        text.lines().take(3).collect()
    }
}
