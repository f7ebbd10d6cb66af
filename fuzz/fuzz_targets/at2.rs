//! The PEER AT2 reader on arbitrary text: it returns a record or an error, never panics.
#![no_main]
use libfuzzer_sys::fuzz_target;

#[allow(dead_code)] // each target calls one of the checks
#[path = "../checks.rs"]
mod checks;

fuzz_target!(|data: &[u8]| checks::at2(data));
