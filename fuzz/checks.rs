//! What each fuzz target checks, one function per target: an input gives a valid result or an
//! error, never a panic. The targets (`fuzz_targets/`) call these on libFuzzer's inputs, and
//! the workspace test `tests/fuzz_seeds.rs` on every seed in `corpus/`, so that a seed that
//! panics fails `cargo test`.

use seismic::record::{parse_record, AccelerationUnits, ReadOptions, RecordFormat};

/// The PEER AT2 reader on arbitrary text.
pub fn at2(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let options = ReadOptions { format: RecordFormat::named("at2").unwrap(), ..ReadOptions::default() };
    if let Ok(g) = parse_record(&text, "fuzz.AT2", &options) {
        assert!(g.dt_s() > 0.0 && g.samples_m_s2().iter().all(|a| a.is_finite()));
    }
}

/// The column and time-value (CSV) readers, every layout and column, with and without units
/// and step given (the first byte picks them).
pub fn columns(data: &[u8]) {
    let Some((&selector, rest)) = data.split_first() else { return };
    let text = String::from_utf8_lossy(rest);
    let format = [
        RecordFormat::named("auto").unwrap(),
        RecordFormat::named("columns").unwrap(),
        RecordFormat::named("time-value").unwrap(),
    ][usize::from(selector % 3)];
    let options = ReadOptions {
        format,
        // None (the default column), or columns 1 to 3.
        column: [None, Some(1), Some(2), Some(3)][usize::from(selector / 3 % 4)],
        units: (selector & 0x40 != 0).then_some(AccelerationUnits::CentimetresPerSecond2),
        dt_s: (selector & 0x80 != 0).then_some(0.01),
    };
    if let Ok(g) = parse_record(&text, "fuzz.txt", &options) {
        assert!(g.dt_s() > 0.0 && g.samples_m_s2().len() >= 2);
    }
}

/// The K-NET / KiK-net, ESM and COSMOS readers and the format detection (the first byte picks
/// the reader).
pub fn agency(data: &[u8]) {
    let Some((&selector, rest)) = data.split_first() else { return };
    let text = String::from_utf8_lossy(rest);
    let format = [
        RecordFormat::named("knet").unwrap(),
        RecordFormat::named("esm").unwrap(),
        RecordFormat::named("cosmos").unwrap(),
        RecordFormat::named("auto").unwrap(),
    ][usize::from(selector % 4)];
    let options = ReadOptions { format, ..ReadOptions::default() };
    if let Ok(g) = parse_record(&text, "fuzz.txt", &options) {
        assert!(g.dt_s() > 0.0 && g.samples_m_s2().len() >= 2 && g.samples_m_s2().iter().all(|a| a.is_finite()));
    }
}

/// The scenario parser and validator: a scenario or a one-line error.
pub fn scenario(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Err(e) = seismic::scenario::Scenario::parse(&text, std::path::Path::new("fuzz.toml")) {
        assert!(!e.to_string().contains('\n'), "{e}");
    }
}
