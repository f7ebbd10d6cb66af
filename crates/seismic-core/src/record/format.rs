//! The registry of record formats: one file per format (its reader and its [`Format`]), and
//! here the trait, the list `FORMATS` and the recognition of a file by its header. Scenarios
//! name a format by [`Format::name`]; everything else sees [`RecordFormat`].

use super::Raw;
use super::{at2, columns, cosmos, esm, knet, ReadOptions};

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

/// Every format: first the column files (automatic recognition, which is the default, plain
/// columns, time and value), which no header identifies, then the agency formats, tried in this
/// order when a file is recognised.
pub(super) static FORMATS: [&dyn Format; 7] = [
    &columns::Columns::AUTO,
    &columns::Columns::PLAIN,
    &columns::Columns::TIME_VALUE,
    &knet::Knet,
    &esm::Esm,
    &cosmos::Cosmos,
    &at2::At2,
];

/// The format a file is in, recognised from its first 80 lines: the first format of
/// [`FORMATS`] that knows its header, else columns recognised from their header (`auto`).
pub(super) fn recognise(text: &str) -> &'static dyn Format {
    let head: Vec<&str> = text.lines().take(80).collect();
    FORMATS.iter().copied().find(|f| f.sniff(&head)).unwrap_or(FORMATS[0])
}

/// A column file's free text: its lines before the first number.
pub(super) fn lines_before_numbers(text: &str) -> Vec<&str> {
    text.lines()
        .take(100)
        .take_while(|l| l.split_whitespace().next().is_none_or(|t| t.parse::<f64>().is_err()))
        .collect()
}
