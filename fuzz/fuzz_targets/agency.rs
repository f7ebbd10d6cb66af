//! The agency readers (K-NET / KiK-net, ESM, COSMOS V1/V2, and the format detection that picks
//! them) on arbitrary text: a record or an error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;
use seismic::record::{parse_record, ReadOptions, RecordFormat};

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else { return };
    let text = String::from_utf8_lossy(rest);
    let format = [RecordFormat::named("knet").unwrap(), RecordFormat::named("esm").unwrap(), RecordFormat::named("cosmos").unwrap(), RecordFormat::named("auto").unwrap()][usize::from(selector % 4)];
    let options = ReadOptions { format, ..ReadOptions::default() };
    if let Ok(g) = parse_record(&text, "fuzz.txt", &options) {
        assert!(g.dt_s() > 0.0 && g.samples_m_s2().len() >= 2 && g.samples_m_s2().iter().all(|a| a.is_finite()));
    }
});
