//! K-NET and KiK-net ASCII (NIED): 17 header lines of an 18-character key and a value, then
//! integer counts. Accelerations are counts times the `Scale Factor` (`3920(gal)/6182761`)
//! less their mean (the logger's offset is thousands of counts); `Max. Acc. (gal)` is the peak
//! after that, and is checked. KiK-net files carry the sensor in their extension (`.NS1` in the
//! borehole, `.NS2` at the surface) and a channel number in `Dir.`.

use super::format::{Format, ReadOptions};
use super::raw::{check_count, parse_number, Raw, StatedPeak};
use super::units::AccelerationUnits;

/// Header lines before the counts.
const HEADER_LINES: usize = 17;

/// Reads a K-NET or KiK-net file.
fn parse(text: &str) -> Result<Raw, String> {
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
    if !lines[HEADER_LINES - 1].starts_with("Memo.") {
        return Err(format!(
            "line {HEADER_LINES}: {:?}: a K-NET header ends with its Memo. line on line {HEADER_LINES} (is a header line missing?)",
            lines[HEADER_LINES - 1].trim()
        ));
    }
    let (duration_line, duration) = field("Duration Time(s)")?;
    let duration: f64 =
        duration.parse().map_err(|_| format!("line {duration_line}: duration {duration:?} is not a number"))?;
    let expected = (duration * hz).round();
    check_count(duration_line, "Duration Time(s) × Sampling Freq", expected.min(1e18) as usize)?;
    let mut counts = Vec::new();
    for (i, line) in lines.iter().enumerate().skip(HEADER_LINES) {
        for token in line.split_whitespace() {
            counts.push(parse_number(token).map_err(|e| format!("line {}: {e}", i + 1))?);
        }
    }
    if counts.is_empty() {
        return Err("no samples after the K-NET header".into());
    }
    if counts.len() as f64 != expected {
        return Err(format!(
            "line {duration_line}: Duration Time(s) {duration} at {hz} Hz is {expected} samples, but the file holds {}",
            counts.len()
        ));
    }
    let mean = counts.iter().sum::<f64>() / counts.len() as f64;
    let values = counts.iter().map(|c| (c - mean) * factor).collect();
    let kik = component.as_deref().is_some_and(|d| d.chars().all(|c| c.is_ascii_digit()));
    Ok(Raw {
        units: Some(AccelerationUnits::CentimetresPerSecond2),
        dt_s: Some(1.0 / hz),
        station,
        component,
        stated_peak: Some(StatedPeak::same_units(peak, "gal", peak_line)),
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

/// Refuses a file whose extension names another component than its `Dir.` line: K-NET `.NS`
/// `.EW` `.UD` are `N-S` `E-W` `U-D`; KiK-net `.NS1 .EW1 .UD1` (borehole) are 1 2 3 and
/// `.NS2 .EW2 .UD2` (surface) 4 5 6.
fn check_component(source: &str, direction: Option<&str>) -> Result<(), String> {
    let Some(ext) = std::path::Path::new(source).extension().map(|e| e.to_string_lossy().to_ascii_uppercase()) else {
        return Ok(());
    };
    let expected = match ext.as_str() {
        "NS" => "N-S",
        "EW" => "E-W",
        "UD" => "U-D",
        "NS1" => "1",
        "EW1" => "2",
        "UD1" => "3",
        "NS2" => "4",
        "EW2" => "5",
        "UD2" => "6",
        _ => return Ok(()),
    };
    match direction {
        Some(d) if d != expected => Err(format!(
            "line 13: Dir. {d} is not the component its extension .{ext} names ({expected}): the file is misnamed"
        )),
        _ => Ok(()),
    }
}

/// `format = "knet"` (K-NET and KiK-net): recognised by `Origin Time` on the first line and a
/// `Scale Factor` line.
pub(super) struct Knet;

impl Format for Knet {
    fn name(&self) -> &'static str {
        "knet"
    }

    fn sniff(&self, head: &[&str]) -> bool {
        head.first().is_some_and(|l| l.starts_with("Origin Time")) && head.iter().any(|l| l.starts_with("Scale Factor"))
    }

    fn read(&self, text: &str, _options: &ReadOptions) -> Result<Raw, String> {
        parse(text)
    }

    /// None: every header line is a key and a value.
    fn free_text<'a>(&self, _text: &'a str) -> Vec<&'a str> {
        Vec::new()
    }

    fn check_source(&self, source: &str, raw: &Raw) -> Result<(), String> {
        check_component(source, raw.component.as_deref())
    }
}
