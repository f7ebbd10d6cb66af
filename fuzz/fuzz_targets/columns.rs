//! The column and time-value (CSV) readers on arbitrary text, every layout and column, with and
//! without units and step given: a record or an error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

#[allow(dead_code)] // each target calls one of the checks
#[path = "../checks.rs"]
mod checks;

fuzz_target!(|data: &[u8]| checks::columns(data));
