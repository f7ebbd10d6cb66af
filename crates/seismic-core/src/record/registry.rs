//! The registry of record formats: one file per format (its reader and its [`Format`]), and
//! here the list of them, the recognition of a file by its header, and the names scenarios use
//! ([`RecordFormat`]). A new format is a file and one line in `FORMATS`.

use super::format::{Format, RecordFormat};
use super::{at2, columns, cosmos, esm, knet};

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

impl RecordFormat {
    /// Recognised from the file (the default).
    pub const AUTO: Self = Self(&columns::Columns::AUTO);

    /// The format named `name` as in scenarios (`"at2"`, `"knet"` for K-NET and KiK-net,
    /// `"esm"`, `"cosmos"` for V1/V2, `"columns"`, `"time-value"`, `"auto"`).
    pub fn named(name: &str) -> Option<Self> {
        FORMATS.iter().find(|f| f.name() == name).map(|f| Self(*f))
    }

    /// Every format's name, as in scenarios.
    pub fn names() -> Vec<&'static str> {
        FORMATS.iter().map(|f| f.name()).collect()
    }

    /// Name as written in scenarios.
    pub fn name(self) -> &'static str {
        self.0.name()
    }
}

/// Names of the registry's formats, for serde's "expected one of" (checked against the
/// registry by a test).
const FORMAT_NAMES: [&str; 7] = ["auto", "columns", "time-value", "knet", "esm", "cosmos", "at2"];

impl<'de> serde::Deserialize<'de> for RecordFormat {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        Self::named(&name).ok_or_else(|| serde::de::Error::unknown_variant(&name, &FORMAT_NAMES))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_registered_format_is_named_for_serde() {
        assert_eq!(RecordFormat::names(), FORMAT_NAMES);
        for name in FORMAT_NAMES {
            assert_eq!(RecordFormat::named(name).map(RecordFormat::name), Some(name));
        }
        assert!(RecordFormat::named("AT2").is_none());
    }
}
