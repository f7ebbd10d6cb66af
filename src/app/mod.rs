//! Scenario → work → results: designs the absorbers, loads the records, runs the controlled and
//! uncontrolled analyses and measures them. Formats nothing (see [`crate::output`]). One file a
//! job: `records` (loading and checking), `steps` (step selection, stepping), `j1` (J1 of
//! candidates, for sweeps and the J1 design), `budget` (work limits), `design` (design and FRF
//! reports), `spectrum`; this file runs a scenario and holds its report.

mod budget;
mod design;
mod imports;
mod j1;
mod pushover;
mod records;
mod run;
mod spectrum;
mod steps;

pub use crate::scenario::in_scenario;
pub use budget::*;
pub use design::*;
pub use j1::*;
pub use pushover::*;
pub use records::*;
pub use run::*;
pub use spectrum::*;
pub use steps::*;
