//! The record format interface: the [`Format`] trait every format's file implements, what a
//! reader is told beyond the file ([`ReadOptions`]), and [`RecordFormat`], a format of the
//! registry (`record/registry.rs`) as scenarios name it.

use super::raw::Raw;
use super::units::AccelerationUnits;

/// One record file format: how it is recognised and read.
pub(super) trait Format: Sync {
    /// Name as written in scenarios (`format = "at2"`).
    fn name(&self) -> &'static str;
    /// True when a file whose first lines are `head` is in this format (never for a format
    /// that cannot be recognised from its header).
    fn sniff(&self, head: &[&str]) -> bool;
    /// Reads the samples and what the file says about them; an error is a message naming the
    /// line and the problem.
    fn read(&self, text: &str, options: &ReadOptions) -> Result<Raw, String>;
    /// The free-text lines of the header, where a file may say it holds another series than
    /// accelerations (velocity, displacement).
    fn free_text<'a>(&self, text: &'a str) -> Vec<&'a str>;
    /// Checks what was read against the file's name (a K-NET extension names its component).
    fn check_source(&self, _source: &str, _raw: &Raw) -> Result<(), String> {
        Ok(())
    }
}

/// A column file's free text: its lines before the first number.
pub(super) fn lines_before_numbers(text: &str) -> Vec<&str> {
    text.lines()
        .take(100)
        .take_while(|l| l.split_whitespace().next().is_none_or(|t| t.parse::<f64>().is_err()))
        .collect()
}

/// How a record file is laid out: one format of the registry (`record/format.rs`), named as in
/// scenarios (`"auto"`, `"at2"`, `"knet"`, ...). [`RecordFormat::AUTO`] recognises the file: an
/// agency format by its header, else columns, with a time column when a header (or a comment
/// header) names one; a file that could be read two ways is refused.
#[derive(Clone, Copy)]
pub struct RecordFormat(pub(super) &'static dyn Format);

impl Default for RecordFormat {
    fn default() -> Self {
        Self::AUTO
    }
}

impl PartialEq for RecordFormat {
    fn eq(&self, other: &Self) -> bool {
        self.name() == other.name()
    }
}

impl Eq for RecordFormat {}

impl std::fmt::Debug for RecordFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "RecordFormat({:?})", self.name())
    }
}

/// What the reader needs beyond the file itself.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadOptions {
    /// Layout.
    pub format: RecordFormat,
    /// 1-based column of the acceleration, counting a time column (None: the first after the
    /// time column, or the first).
    pub column: Option<usize>,
    /// Units, where the file does not state them.
    pub units: Option<AccelerationUnits>,
    /// Sample step in s, where the file does not state it.
    pub dt_s: Option<f64>,
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self { format: RecordFormat::AUTO, column: None, units: None, dt_s: None }
    }
}
