//! ESM / ITACA ASCII (`*.ACC.ASC`): a header of `KEY: value` lines (`NDATA`,
//! `SAMPLING_INTERVAL_S`, `UNITS`, `DATA_TYPE`, `PGA_CM/S^2`, `STATION_CODE`, `STREAM`), then
//! one sample a line. Only `DATA_TYPE: ACCELERATION` is read; `NDATA` and the stated PGA are
//! checked.

use super::format::{Format, ReadOptions};
use super::raw::{check_count, parse_number, Raw, StatedPeak};
use super::units::parse_token;

/// Reads an ESM file.
fn parse(text: &str) -> Result<Raw, String> {
    let lines: Vec<&str> = text.lines().collect();
    let is_key = |l: &str| {
        l.split_once(':').is_some_and(|(k, _)| {
            !k.is_empty() && k.chars().all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || "_/^-.".contains(c))
        })
    };
    let end = lines.iter().position(|l| !is_key(l)).unwrap_or(lines.len());
    let field = |key: &str| -> Option<(usize, &str)> {
        lines[..end].iter().enumerate().find_map(|(i, l)| {
            let (k, v) = l.split_once(':')?;
            (k == key).then(|| (i + 1, v.trim()))
        })
    };
    let need = |key: &str| field(key).ok_or_else(|| format!("the ESM header has no {key} line"));
    let (line, kind) = need("DATA_TYPE")?;
    if !kind.eq_ignore_ascii_case("ACCELERATION") {
        return Err(format!("line {line}: DATA_TYPE: {kind}: seismic reads accelerations only"));
    }
    let (line, dt) = need("SAMPLING_INTERVAL_S")?;
    let dt: f64 = dt.parse().map_err(|_| format!("line {line}: SAMPLING_INTERVAL_S {dt:?} is not a number"))?;
    let (line, units) = need("UNITS")?;
    let units = parse_token(units).ok_or_else(|| format!("line {line}: units {units:?} not understood"))?;
    let (line, ndata) = need("NDATA")?;
    let ndata: usize = ndata.parse().map_err(|_| format!("line {line}: NDATA {ndata:?} is not a count"))?;
    check_count(line, "NDATA", ndata)?;
    let mut values = Vec::with_capacity(ndata.min(lines.len()));
    for (i, l) in lines.iter().enumerate().skip(end) {
        for token in l.split_whitespace() {
            values.push(parse_number(token).map_err(|e| format!("line {}: {e}", i + 1))?);
        }
    }
    if values.len() != ndata {
        return Err(format!("the header says NDATA = {ndata} but the file holds {} samples", values.len()));
    }
    let stated_peak = field("PGA_CM/S^2").filter(|(_, v)| !v.is_empty()).map(|(line, v)| {
        let mut peak = StatedPeak::same_units(v, "cm/s2", line);
        peak.to_samples = 0.01 / units.to_m_s2();
        peak
    });
    if let Some((line, d)) = field("DURATION_S").filter(|(_, v)| !v.is_empty()) {
        let d: f64 = d.parse().map_err(|_| format!("line {line}: DURATION_S {d:?} is not a number"))?;
        if (ndata as f64 * dt - d).abs() > 1.5 * dt + 1e-9 * d {
            return Err(format!(
                "line {line}: DURATION_S {d} s disagrees with NDATA × SAMPLING_INTERVAL_S = {ndata} × {dt} s"
            ));
        }
    }
    Ok(Raw {
        units: Some(units),
        dt_s: Some(dt),
        station: field("STATION_CODE").map(|(_, s)| s.to_string()).filter(|s| !s.is_empty()),
        component: field("STREAM").map(|(_, s)| s.to_string()).filter(|s| !s.is_empty()),
        stated_peak,
        ..Raw::plain("ESM", values)
    })
}

/// `format = "esm"` (ESM and ITACA ASCII): recognised by `SAMPLING_INTERVAL_S:` and `NDATA:`
/// header lines.
pub(super) struct Esm;

impl Format for Esm {
    fn name(&self) -> &'static str {
        "esm"
    }

    fn sniff(&self, head: &[&str]) -> bool {
        head.iter().any(|l| l.starts_with("SAMPLING_INTERVAL_S:")) && head.iter().any(|l| l.starts_with("NDATA:"))
    }

    fn read(&self, text: &str, _options: &ReadOptions) -> Result<Raw, String> {
        parse(text)
    }

    /// None: every header line is a key and a value.
    fn free_text<'a>(&self, _text: &'a str) -> Vec<&'a str> {
        Vec::new()
    }
}
