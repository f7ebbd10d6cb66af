//! K-NET and KiK-net ASCII (NIED): 17 header lines of an 18-character key and a value, then
//! integer counts. Accelerations are counts times the `Scale Factor` (`3920(gal)/6182761`)
//! less their mean (the logger's offset is thousands of counts); `Max. Acc. (gal)` is the peak
//! after that, and is checked. KiK-net files carry the sensor in their extension (`.NS1` in the
//! borehole, `.NS2` at the surface) and a channel number in `Dir.`.

use super::{check_count, parse_number, AccelerationUnits, Raw, StatedPeak};

/// Header lines before the counts.
const HEADER_LINES: usize = 17;

/// Reads a K-NET or KiK-net file.
pub(super) fn parse(text: &str) -> Result<Raw, String> {
    let lines: Vec<&str> = text.lines().collect();
    if lines.len() < HEADER_LINES {
        return Err(format!("a K-NET header has {HEADER_LINES} lines; the file has {}", lines.len()));
    }
    let field = |key: &str| -> Result<(usize, &str), String> {
        lines[..HEADER_LINES]
            .iter()
            .enumerate()
            .find(|(_, l)| l.starts_with(key))
            .map(|(i, l)| (i + 1, l.get(18..).unwrap_or("").trim()))
            .ok_or_else(|| format!("the K-NET header has no {key:?} line"))
    };
    let (line, freq) = field("Sampling Freq(Hz)")?;
    let hz: f64 = freq
        .trim_end_matches(|c: char| c.is_ascii_alphabetic())
        .parse()
        .map_err(|_| format!("line {line}: sampling frequency {freq:?} is not a number"))?;
    if !(hz.is_finite() && hz > 0.0) {
        return Err(format!("line {line}: sampling frequency {freq:?} must be positive"));
    }
    let (line, scale) = field("Scale Factor")?;
    let factor = scale_factor(scale).ok_or_else(|| {
        format!("line {line}: cannot read the scale factor {scale:?} (expected e.g. 3920(gal)/6182761)")
    })?;
    let (peak_line, peak) = field("Max. Acc. (gal)")?;
    let station = field("Station Code").ok().map(|(_, s)| s.to_string());
    let component = field("Dir.").ok().map(|(_, s)| s.to_string());
    let duration = field("Duration Time(s)").ok().and_then(|(_, d)| d.parse::<f64>().ok());
    if let Some(d) = duration {
        check_count(HEADER_LINES, "Duration Time(s) × Sampling Freq", (d * hz).min(1e18) as usize)?;
    }
    let mut counts = Vec::new();
    for (i, line) in lines.iter().enumerate().skip(HEADER_LINES) {
        for token in line.split_whitespace() {
            counts.push(parse_number(token).map_err(|e| format!("line {}: {e}", i + 1))?);
        }
    }
    if counts.is_empty() {
        return Err("no samples after the K-NET header".into());
    }
    let mean = counts.iter().sum::<f64>() / counts.len() as f64;
    let values = counts.iter().map(|c| (c - mean) * factor).collect();
    let kik = component.as_deref().is_some_and(|d| d.chars().all(|c| c.is_ascii_digit()));
    Ok(Raw {
        units: Some(AccelerationUnits::CentimetresPerSecond2),
        dt_s: Some(1.0 / hz),
        station,
        component,
        stated_peak: Some(StatedPeak { text: peak.to_string(), units: "gal", line: peak_line }),
        ..Raw::plain(if kik { "KiK-net" } else { "K-NET" }, values)
    })
}

/// `3920(gal)/6182761` → gal per count.
fn scale_factor(text: &str) -> Option<f64> {
    let (num, den) = text.split_once('/')?;
    let num: f64 = num.trim().trim_end_matches("(gal)").trim().parse().ok()?;
    let den: f64 = den.trim().parse().ok()?;
    let f = num / den;
    (f.is_finite() && f > 0.0).then_some(f)
}
