//! Sinks for results: JSON summary, time-history CSV, the printed table. Every file is written
//! whole or not at all (temporary file, fsync, rename).

mod csv_out;
mod design_out;
pub mod figure;
mod folder;
mod frf_out;
mod history_plot;
mod identify_out;
pub mod journal;
mod json;
mod pushover_out;
mod report;
mod spectrum_out;
mod sweep_out;
mod table;

pub use csv_out::{history_columns, history_csv, history_values};
pub use design_out::{design_csv, design_json, design_table, ga_history_csv};
pub use frf_out::{frf_files, frf_summary, frf_tables};
pub use identify_out::{amplitude_ratio_csv, identify_files, identify_json, identify_table};
pub use json::summary_json;
pub use pushover_out::{pushover_csv, pushover_files, pushover_json, pushover_table};
pub use spectrum_out::{spectrum_csv, spectrum_files, spectrum_table};
pub use sweep_out::{read_shard, read_sweep_table, sweep_files, sweep_table, sweep_table_csv, SweepColumns};
pub use table::run_table;

pub use folder::OutputDir;
pub use report::report_html;

use std::path::{Path, PathBuf};

use crate::app::{DesignComparison, FrfReport, RunReport};
use crate::error::Result;

/// Writes `summary.json` and one `<record>.csv` per record into `out`; returns the paths.
pub fn write_run(report: &RunReport, out: &mut OutputDir) -> Result<Vec<PathBuf>> {
    let mut files = vec![("summary.json".to_string(), summary_json(report)?)];
    for (i, r) in report.records.iter().enumerate() {
        files.push((format!("{}.csv", r.name), history_csv(report, i)?));
        files.extend(history_plot::history_figures(report, i)?);
    }
    let warnings: Vec<String> =
        report.records.iter().flat_map(|r| r.warnings.iter().map(move |w| format!("{}: {w}", r.name))).collect();
    out.commit("run", with_report("run", &report.scenario, &run_table(report), &warnings, files))
}

/// Writes `design.json`, `design.csv` and, where a GA ran, `ga_history.csv` into `out`.
pub fn write_design(c: &DesignComparison, out: &mut OutputDir) -> Result<Vec<PathBuf>> {
    let mut files = vec![("design.json".to_string(), design_json(c)?), ("design.csv".to_string(), design_csv(c)?)];
    if let Some((label, d)) = c.designs.iter().find(|(_, d)| !d.ga_history.is_empty()) {
        files.push(("ga_history.csv".to_string(), ga_history_csv(&d.ga_history)?));
        files.extend(design_out::ga_history_figure(label, &d.ga_history)?);
    }
    out.commit("design", with_report("design", &c.scenario, &design_table(c), &[], files))
}

/// Writes the curves, families and GA histories of `seismic frf` into `out`.
pub fn write_frf(r: &FrfReport, out: &mut OutputDir) -> Result<Vec<PathBuf>> {
    let files = frf_files(r)?;
    out.commit("frf", with_report("frf", &r.scenario, &frf_summary(r), &[], files))
}

/// Writes the amplitude ratios and fitted values of `seismic identify` into `out`.
pub fn write_identify(id: &crate::identify::Identification, out: &mut OutputDir) -> Result<Vec<PathBuf>> {
    let files = identify_files(id)?;
    out.commit("identify", with_report("identify", &id.scenario, &identify_table(id), &id.warnings, files))
}

/// Writes the capacity curve of `seismic pushover` into `out`.
pub fn write_pushover(r: &crate::app::PushoverReport, out: &mut OutputDir) -> Result<Vec<PathBuf>> {
    let files = pushover_files(r)?;
    out.commit("pushover", with_report("pushover", &r.scenario, &pushover_table(r), &[], files))
}

/// Writes the spectra of `seismic spectrum` into `out`.
pub fn write_spectrum(r: &crate::app::SpectrumReport, out: &mut OutputDir) -> Result<Vec<PathBuf>> {
    let files = spectrum_files(r)?;
    out.commit("spectrum", with_report("spectrum", &r.scenario, &spectrum_table(r), &[], files))
}

/// Writes the sweep's table, pivots, plots and summary into `out`.
pub fn write_sweep(
    scenario: &crate::scenario::Scenario,
    rows: &[crate::sweep::SweepRow],
    fingerprint: &str,
    out: &mut OutputDir,
) -> Result<Vec<PathBuf>> {
    let files = sweep_files(scenario, rows, fingerprint)?;
    let warned = rows.iter().filter(|r| !r.warnings.is_empty()).count();
    let failed = rows.iter().filter(|r| !r.is_ok()).count();
    let mut notes = Vec::new();
    if warned > 0 {
        notes.push(format!("{warned} of {} rows carry warnings (see the warnings column of j1_table.csv)", rows.len()));
    }
    if failed > 0 {
        notes.push(format!("{failed} of {} rows failed (see the status column of j1_table.csv)", rows.len()));
    }
    out.commit("sweep", with_report("sweep", &scenario.name, &sweep_table(scenario, rows), &notes, files))
}

/// The report page's name for `command`: one per command, since the commands share an output
/// folder by default and no command's file may replace another's.
pub fn report_name(command: &str) -> String {
    format!("report_{command}.html")
}

/// `files` and their report page ([`report_name`]).
fn with_report(
    command: &str,
    scenario: &str,
    summary: &str,
    warnings: &[String],
    mut files: Vec<(String, Vec<u8>)>,
) -> Vec<(String, Vec<u8>)> {
    let page = report_html(command, scenario, summary, warnings, &files);
    files.push((report_name(command), page));
    files
}

/// True when a file named `name` in an output folder may be written by some command for
/// `scenario`: the reserved names of every command, and each record's history file.
pub fn may_be_written(name: &str, scenario: &crate::scenario::Scenario) -> bool {
    let path = Path::new(name);
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let ext = path.extension().map(|s| s.to_string_lossy().to_ascii_lowercase()).unwrap_or_default();
    let output_kind = ["csv", "json", "svg", "md", "html", "png"].contains(&ext.as_str());
    let bookkeeping = name == folder::LOCK_FILE || name == journal::JOURNAL_FILE || name.starts_with(".seismic-");
    let report = stem.starts_with("report_") && ext == "html";
    bookkeeping
        || report
        || (output_kind && crate::scenario::is_reserved_record_name(&stem))
        || scenario.records.iter().any(|r| {
            name == format!("{}.csv", r.name)
                || (name.starts_with(&format!("{}_", r.name)) && ["svg", "png"].contains(&ext.as_str()))
        })
}

/// Refuses, before any work, an output folder `dir` in which an output of `scenario` could
/// replace one of `inputs` (the files the run reads).
pub fn check_inputs(dir: &Path, scenario: &crate::scenario::Scenario, inputs: &[PathBuf]) -> Result<()> {
    let refuse = |path: &Path, message: String| Err(crate::error::Error::output_message(path.to_path_buf(), message));
    for folder in &scenario.record_folders {
        if folder::same_file(folder, dir) {
            return refuse(dir, "is the folder of a files = ... record suite: outputs there would be read as records next time; give another --out".into());
        }
    }
    // A link (or hard link) to an input under a name an output takes.
    if let Ok(entries) = std::fs::read_dir(dir) {
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if may_be_written(&name, scenario) && inputs.iter().any(|i| folder::same_file(i, &entry.path())) {
                return refuse(&entry.path(), "is read by this run (directly or through a link), and an output of that name would replace it: give another --out".into());
            }
        }
    }
    for input in inputs {
        let (Some(parent), Some(name)) = (input.parent(), input.file_name()) else { continue };
        let parent = if parent.as_os_str().is_empty() { Path::new(".") } else { parent };
        let name = name.to_string_lossy();
        if folder::same_file(parent, dir) && may_be_written(&name, scenario) {
            return Err(crate::error::Error::output_message(
                input.clone(),
                format!(
                    "is read by this run, and an output of the same name would replace it in {}: give another --out",
                    dir.display()
                ),
            ));
        }
    }
    Ok(())
}
