//! The scenario parser and validator on arbitrary text: a scenario or a one-line error.
#![no_main]
use libfuzzer_sys::fuzz_target;

#[allow(dead_code)] // each target calls one of the checks
#[path = "../checks.rs"]
mod checks;

fuzz_target!(|data: &[u8]| checks::scenario(data));
