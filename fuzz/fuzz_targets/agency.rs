//! The agency readers (K-NET / KiK-net, ESM, COSMOS V1/V2, and the format detection that picks
//! them) on arbitrary text: a record or an error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

#[allow(dead_code)] // each target calls one of the checks
#[path = "../checks.rs"]
mod checks;

fuzz_target!(|data: &[u8]| checks::agency(data));
