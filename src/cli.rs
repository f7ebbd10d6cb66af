//! Command-line arguments (clap derive).

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// Seismic time histories of buildings with dynamic vibration absorbers.
#[derive(Debug, Parser)]
#[command(name = "seismic", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands; each takes the scenario file first.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Designs the absorbers and runs every record with and without them: J1 and peaks.
    Run {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Output folder (default: output/<scenario name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// A record file to run as well (repeatable): replaces the scenario's record of the same
        /// name (the file name less a generic extension), or is added.
        #[arg(long = "record", value_name = "FILE")]
        records: Vec<PathBuf>,
    },
    /// Designs the absorbers by every method of [design] methods: Table 3 layout and costs.
    Design {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Output folder (default: output/<scenario name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// A record file to run as well (repeatable): replaces the scenario's record of the same
        /// name (the file name less a generic extension), or is added.
        #[arg(long = "record", value_name = "FILE")]
        records: Vec<PathBuf>,
    },
    /// Sweeps the absorbers' mass ratios ([sweep]), redesigning at every point: J1 tables and plots.
    Sweep {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Output folder (default: output/<scenario name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// A record file to run as well (repeatable): replaces the scenario's record of the same
        /// name (the file name less a generic extension), or is added.
        #[arg(long = "record", value_name = "FILE")]
        records: Vec<PathBuf>,
        /// Run only the K-th of N disjoint slices of the points (for batch job arrays), e.g. 2/8.
        #[arg(long, value_name = "K/N")]
        shard: Option<seismic::sweep::Shard>,
    },
    /// Joins the j1_table.csv of shard folders into the table one unsharded sweep writes.
    Merge {
        /// Scenario file (TOML) the shards were run from.
        scenario: PathBuf,
        /// Output folder (default: output/<scenario name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Folders written by `seismic sweep --shard`.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// The `--record` files the shards were run with (repeatable).
        #[arg(long = "record", value_name = "FILE")]
        records: Vec<PathBuf>,
    },
    /// Writes the validation report (validation.md) against independent references.
    Validate {
        /// Scenario file (TOML), e.g. scenarios/validation.toml.
        scenario: PathBuf,
        /// Output folder (default: output/<scenario name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// JSON written by peer/opensees_linear.py --json, to include the OpenSees comparison.
        #[arg(long)]
        peer: Option<PathBuf>,
    },
    /// Identifies damping (and more) from measured base and floor accelerations (paper §5).
    Identify {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Output folder (default: output/<scenario name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The measurement: columns of time, base and floor acceleration ([identify] names them).
        #[arg(long, value_name = "FILE")]
        measured: PathBuf,
    },
    /// Elastic response spectra (PSA, PSV, SD) of every record, with the building's periods.
    Spectrum {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Output folder (default: output/<scenario name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// A record file to run as well (repeatable): replaces the scenario's record of the same
        /// name (the file name less a generic extension), or is added.
        #[arg(long = "record", value_name = "FILE")]
        records: Vec<PathBuf>,
    },
    /// Static pushover of the bare building (`[pushover]`; no records needed): the capacity
    /// curve to a target roof drift ratio, P-Delta included.
    Pushover {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Output folder (default: output/<scenario name>/).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Frequency responses of the bare building and every design, and the mass-ratio families.
    Frf {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Output folder (default: output/<scenario name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// A record file to run as well (repeatable): replaces the scenario's record of the same
        /// name (the file name less a generic extension), or is added.
        #[arg(long = "record", value_name = "FILE")]
        records: Vec<PathBuf>,
    },
}
