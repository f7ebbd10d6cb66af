//! What a format's reader gives ([`Raw`]: the samples and what the file says of them), the
//! stated-peak check, and the number and count checks every reader shares.

use super::units::AccelerationUnits;

/// Most samples a record may hold (beyond any real accelerogram; the analysis would not fit in memory).
pub const MAX_SAMPLES: usize = 50_000_000;

/// Values and what the file itself said about them (what a [`format::Format`] reads).
pub(super) struct Raw {
    pub(super) values: Vec<f64>,
    pub(super) units: Option<AccelerationUnits>,
    pub(super) dt_s: Option<f64>,
    pub(super) format: &'static str,
    pub(super) station: Option<String>,
    pub(super) component: Option<String>,
    pub(super) stated_peak: Option<StatedPeak>,
}

impl Raw {
    /// Samples with nothing else known.
    pub(super) fn plain(format: &'static str, values: Vec<f64>) -> Self {
        Self { values, units: None, dt_s: None, format, station: None, component: None, stated_peak: None }
    }
}

/// A peak the file states: its text (whose decimals set the tolerance), its value in the
/// file's units, and where it was found.
pub(super) struct StatedPeak {
    pub(super) text: String,
    pub(super) units: &'static str,
    pub(super) line: usize,
    /// Factor from the stated units to the samples' units.
    pub(super) to_samples: f64,
}

impl StatedPeak {
    /// A peak stated as `text` in `units` on `line`, in the samples' own units.
    pub(super) fn same_units(text: &str, units: &'static str, line: usize) -> Self {
        Self { text: text.to_string(), units, line, to_samples: 1.0 }
    }
}

impl StatedPeak {
    /// Refuses samples whose peak |value| differs from the stated one by more than half a unit
    /// of its last printed digit (and 1e-6 of it).
    pub(super) fn check(&self, values: &[f64]) -> std::result::Result<(), String> {
        let stated: f64 = self
            .text
            .parse()
            .map_err(|_| format!("line {}: stated peak {:?} is not a number", self.line, self.text))?;
        let decimals = self.text.split_once('.').map_or(0, |(_, d)| d.chars().take_while(char::is_ascii_digit).count());
        let tolerance = 0.5 * 10f64.powi(-(decimals as i32)) + 1e-6 * stated.abs();
        // In the stated units.
        let peak = values.iter().fold(0.0f64, |m, v| m.max(v.abs())) / self.to_samples;
        if (peak - stated.abs()).abs() > tolerance {
            return Err(format!(
                "line {}: the file states a peak of {} {} but its samples peak at {} {}: the file is damaged or misread",
                self.line,
                self.text,
                self.units,
                crate::numbers::show(crate::numbers::tidy(peak)),
                self.units
            ));
        }
        Ok(())
    }
}

/// A finite number, or a message naming the token.
pub(super) fn parse_number(token: &str) -> std::result::Result<f64, String> {
    let v: f64 = token.parse().map_err(|_| format!("{token:?} is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{token:?} is not a finite number"))
    }
}

/// Refuses a sample count beyond [`MAX_SAMPLES`] before the samples are read.
pub(super) fn check_count(line: usize, what: &str, n: usize) -> std::result::Result<(), String> {
    if n > MAX_SAMPLES {
        return Err(format!("line {line}: {what} = {n} is beyond the {MAX_SAMPLES}-sample limit of a record"));
    }
    Ok(())
}
