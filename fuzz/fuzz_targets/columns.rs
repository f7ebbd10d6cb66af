//! The column and time-value (CSV) readers on arbitrary text, every layout and column, with and
//! without units and step given: a record or an error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;
use seismic::record::{parse_record, AccelerationUnits, ReadOptions, RecordFormat};

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else { return };
    let text = String::from_utf8_lossy(rest);
    let format = [RecordFormat::named("auto").unwrap(), RecordFormat::named("columns").unwrap(), RecordFormat::named("time-value").unwrap()][usize::from(selector % 3)];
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
});
