//! The PEER AT2 reader on arbitrary text: it returns a record or an error, never panics.
#![no_main]
use libfuzzer_sys::fuzz_target;
use seismic::record::{parse_record, ReadOptions, RecordFormat};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let options = ReadOptions { format: RecordFormat::named("at2").unwrap(), ..ReadOptions::default() };
    if let Ok(g) = parse_record(&text, "fuzz.AT2", &options) {
        assert!(g.dt_s() > 0.0 && g.samples_m_s2().iter().all(|a| a.is_finite()));
    }
});
