//! `seismic`: a thin front end that parses arguments, calls the library, prints, and exits.

mod cli;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use clap::Parser;
use seismic::output::OutputDir;
use seismic::scenario::{RecordSource, Scenario};
use seismic::solver::IntegrationError;

/// Exit status after Ctrl-C (128 + SIGINT, as shells report a process the signal ended).
const INTERRUPTED_EXIT: u8 = 130;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    let stop = stop_on_ctrl_c();
    let resumable = matches!(args.command, cli::Command::Sweep { .. });
    match execute(args.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if stop.load(Ordering::Relaxed) && interrupted(&e) => {
            let kept =
                if resumable { "; the rows finished so far are kept: the same command resumes from them" } else { "" };
            eprintln!(
                "seismic: interrupted (Ctrl-C) before everything asked for was computed: nothing was written{kept}"
            );
            ExitCode::from(INTERRUPTED_EXIT)
        }
        Err(e) => {
            // One line, whatever the message holds (a path with a line break). The library's
            // messages already carry their causes' text, so only the outermost is printed.
            eprintln!("seismic: {}", seismic::error::one_line(&e.to_string()));
            ExitCode::FAILURE
        }
    }
}

/// Makes Ctrl-C a stop request ([`seismic::interrupt`]) of this process's analyses, on this
/// thread and on Rayon's threads: they end within a few steps and their results are not
/// written. A second Ctrl-C quits at once (a half-written set is finished or removed by the
/// next run, as after a kill). Returns the flag.
fn stop_on_ctrl_c() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let seen = Arc::clone(&flag);
    let handler = ctrlc::set_handler(move || {
        if seen.load(Ordering::Relaxed) {
            std::process::exit(INTERRUPTED_EXIT.into());
        }
        // Said before the flag is set, so that it comes before the line saying they stopped.
        eprintln!("\nseismic: stopping (Ctrl-C): the analyses end within a few steps; Ctrl-C again quits at once");
        seen.store(true, Ordering::Relaxed);
    });
    if let Err(e) = handler {
        eprintln!("seismic: warning: Ctrl-C will end the process without cleaning up ({e})");
    }
    seismic::interrupt::install(Arc::clone(&flag));
    let workers = Arc::clone(&flag);
    let pool = rayon::ThreadPoolBuilder::new()
        .start_handler(move |_| seismic::interrupt::install(Arc::clone(&workers)))
        .build_global();
    if let Err(e) = pool {
        eprintln!(
            "seismic: warning: the analysis threads cannot watch for Ctrl-C ({e}): a second Ctrl-C ends the process"
        );
    }
    flag
}

/// True when `e` is, or was caused by, a stop on request ([`seismic::interrupt`]).
fn interrupted(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        matches!(c.downcast_ref::<seismic::Error>(), Some(seismic::Error::Interrupted))
            || matches!(c.downcast_ref::<IntegrationError>(), Some(IntegrationError::Interrupted { .. }))
    })
}

/// `result`, unless a stop was asked for while it was computed: then it may be cut short (a
/// GA's best so far) or have failed for it (an error that names no interruption), and the
/// stop is what is reported.
fn computed<T>(result: seismic::Result<T>) -> anyhow::Result<T> {
    seismic::interrupt::check()?;
    Ok(result?)
}

fn execute(command: cli::Command) -> anyhow::Result<()> {
    let none = Vec::new();
    let (path, out, extra) = match &command {
        cli::Command::Run { scenario, out, records }
        | cli::Command::Design { scenario, out, records }
        | cli::Command::Frf { scenario, out, records }
        | cli::Command::Spectrum { scenario, out, records }
        | cli::Command::Sweep { scenario, out, records, .. }
        | cli::Command::Merge { scenario, out, records, .. } => (scenario, out, records),
        cli::Command::Validate { scenario, out, .. }
        | cli::Command::Identify { scenario, out, .. }
        | cli::Command::Pushover { scenario, out } => (scenario, out, &none),
    };
    let (path, out) = (path.clone(), out.clone());
    let scenario = Scenario::load(&path)?.with_record_files(extra)?;
    let dir = out.unwrap_or_else(|| PathBuf::from("output").join(&scenario.name));
    // Every input is read and checked before the folder is locked and any work starts.
    // (identify reads a measurement, pushover no record: neither reads the scenario's records)
    let records = if matches!(command, cli::Command::Identify { .. } | cli::Command::Pushover { .. }) {
        Vec::new()
    } else {
        seismic::app::check_generated(&scenario)?;
        seismic::app::load_records(&scenario)?
    };
    let mut inputs = input_files(&scenario);
    match &command {
        cli::Command::Merge { shards, .. } => {
            inputs.extend(shards.iter().flat_map(|d| [d.join("j1_table.csv"), d.join("sweep.json")]))
        }
        cli::Command::Validate { peer: Some(p), .. } => inputs.push(p.clone()),
        cli::Command::Identify { measured, .. } => inputs.push(measured.clone()),
        _ => {}
    }
    seismic::output::check_inputs(&dir, &scenario, &inputs)?;
    let files = match command {
        cli::Command::Run { .. } => {
            let mut folder = OutputDir::open(&dir, &inputs)?;
            let bar = progress_bar("records");
            let report = seismic::app::run_with_progress(&scenario, &records, &|done, total| show(&bar, done, total));
            if let Some(b) = &bar {
                b.finish_and_clear();
            }
            let report = computed(report)?;
            say(&seismic::output::run_table(&report));
            let files = seismic::output::write_run(&report, &mut folder)?;
            for r in &report.records {
                for w in &r.warnings {
                    eprintln!("seismic: warning: {}: {w}", r.name);
                }
            }
            files
        }
        cli::Command::Design { .. } => {
            let mut folder = OutputDir::open(&dir, &inputs)?;
            let comparison = computed(seismic::app::design_records(&scenario, &records))?;
            say(&seismic::output::design_table(&comparison));
            seismic::output::write_design(&comparison, &mut folder)?
        }
        cli::Command::Sweep { shard, .. } => sweep(&scenario, &records, shard, &dir, &inputs)?,
        cli::Command::Merge { shards, .. } => {
            let fingerprint = seismic::sweep::fingerprint(&scenario, &records);
            let columns = seismic::output::SweepColumns::of(&scenario);
            let tables = shards
                .iter()
                .map(|d| Ok((d.display().to_string(), seismic::output::read_shard(d, &fingerprint, &columns)?)))
                .collect::<Result<Vec<_>, seismic::Error>>()?;
            let mut folder = OutputDir::open(&dir, &inputs)?;
            let rows = seismic::sweep::merge(&scenario, tables)?;
            let files = write_sweep_outputs(&scenario, &rows, &fingerprint, &mut folder)?;
            fail_on_failed_rows(&rows, &dir)?;
            files
        }
        cli::Command::Validate { peer, .. } => {
            let mut folder = OutputDir::open(&dir, &inputs)?;
            let v = computed(seismic::validate::validate(&scenario, peer.as_deref()))?;
            if let Some(note) = &v.not_checked {
                eprintln!("seismic: warning: validate: {note}");
            }
            let mut command = format!("seismic validate {} --out {}", path.display(), dir.display());
            if let Some(p) = &peer {
                command.push_str(&format!(" --peer {}", p.display()));
            }
            let text = seismic::validate::markdown(&v, &command);
            let failing = v.checks.iter().filter(|c| !c.passes()).count();
            say(&format!("{}\n", seismic::validate::tally(&v)));
            let files = folder.commit("validate", vec![("validation.md".to_string(), text.into_bytes())])?;
            if failing > 0 {
                anyhow::bail!(
                    "{failing} of {} checks disagree with their reference (marked DISAGREES in {})",
                    v.checks.len(),
                    dir.join("validation.md").display()
                );
            }
            files
        }
        cli::Command::Identify { measured, .. } => {
            let m = seismic::identify::read_measurement(&measured, &scenario.identify)?;
            let mut folder = OutputDir::open(&dir, &inputs)?;
            let id = computed(seismic::app::identify(&scenario, &m))?;
            say(&seismic::output::identify_table(&id));
            let files = seismic::output::write_identify(&id, &mut folder)?;
            for w in &id.warnings {
                eprintln!("seismic: warning: identify: {w}");
            }
            files
        }
        cli::Command::Spectrum { .. } => {
            let mut folder = OutputDir::open(&dir, &inputs)?;
            let report = computed(seismic::app::spectra(&scenario, &records))?;
            say(&seismic::output::spectrum_table(&report));
            seismic::output::write_spectrum(&report, &mut folder)?
        }
        cli::Command::Pushover { .. } => {
            let mut folder = OutputDir::open(&dir, &inputs)?;
            let report = computed(seismic::app::pushover(&scenario))?;
            say(&seismic::output::pushover_table(&report));
            seismic::output::write_pushover(&report, &mut folder)?
        }
        cli::Command::Frf { .. } => {
            let mut folder = OutputDir::open(&dir, &inputs)?;
            let report = computed(seismic::app::frf_records(&scenario, &records))?;
            say(&seismic::output::frf_summary(&report));
            seismic::output::write_frf(&report, &mut folder)?
        }
    };
    say(&format!("wrote {} files to {}\n", files.len(), dir.display()));
    Ok(())
}

/// The files a scenario reads: itself and its record files.
fn input_files(scenario: &Scenario) -> Vec<PathBuf> {
    let mut files = vec![scenario.path.clone()];
    files.extend(scenario.records.iter().filter_map(|r| match &r.source {
        RecordSource::File(p) => Some(p.clone()),
        RecordSource::BuiltIn(_) | RecordSource::Generated(..) | RecordSource::Given(..) => None,
    }));
    files
}

/// Prints to stdout. The files are the results: a closed or full stdout (`| head`, `> /dev/full`)
/// loses only the printed copy, said once on stderr, and never stops the run.
fn say(text: &str) {
    use std::io::Write;
    static WARNED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        if e.kind() != std::io::ErrorKind::BrokenPipe && !WARNED.swap(true, std::sync::atomic::Ordering::Relaxed) {
            eprintln!("seismic: warning: cannot print to stdout ({e}); the files are written all the same");
        }
    }
}

/// `seismic sweep`: checked, locked, journalled (resumable), written, and failed when any row failed.
fn sweep(
    scenario: &Scenario,
    records: &[seismic::record::GroundMotion],
    shard: Option<seismic::sweep::Shard>,
    dir: &Path,
    inputs: &[PathBuf],
) -> anyhow::Result<Vec<PathBuf>> {
    seismic::sweep::check_sweep(scenario, records)?;
    // The lock covers the whole run: the journal lives in the folder.
    let mut folder = OutputDir::open(dir, inputs)?;
    let fingerprint = seismic::sweep::fingerprint(scenario, records);
    let (journal, done) =
        seismic::output::journal::Journal::open(dir, &seismic::sweep::journal_key(&fingerprint, shard))?;
    if !done.is_empty() {
        eprintln!("seismic: resuming from {} rows an interrupted run finished", done.len());
    }
    let bar = progress_bar("point-designs");
    let progress = |done: usize, total: usize| show(&bar, done, total);
    let journal_error = std::sync::Mutex::new(None);
    let finished = |rows: &[seismic::sweep::SweepRow]| {
        if let Err(e) = journal.append(rows) {
            if let Ok(mut slot) = journal_error.lock() {
                slot.get_or_insert(e);
            }
        }
    };
    let hooks = seismic::sweep::SweepHooks { done, finished: &finished, progress: &progress };
    let rows = seismic::sweep::sweep_with(scenario, records, shard, hooks);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    if let Some(e) = journal_error.into_inner().ok().flatten() {
        eprintln!("seismic: warning: the resume journal could not be written: {e}");
    }
    let rows = rows?;
    // The journal goes only once the outputs are safely written.
    let files = write_sweep_outputs(scenario, &rows, &fingerprint, &mut folder)?;
    journal.finish();
    let warned = rows.iter().filter(|r| !r.warnings.is_empty()).count();
    if warned > 0 {
        eprintln!(
            "seismic: warning: {warned} of {} rows carry warnings (see the warnings column of {})",
            rows.len(),
            dir.join("j1_table.csv").display()
        );
    }
    fail_on_failed_rows(&rows, dir)?;
    Ok(files)
}

/// A progress bar counting `what` on stderr when it is a terminal; None otherwise (quiet in
/// logs and pipes). It ticks on its own, so a long single record shows that it is alive.
fn progress_bar(what: &str) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(0);
        bar.set_style(
            indicatif::ProgressStyle::with_template(&format!(
                "{{spinner}} {{elapsed_precise}} [{{bar:40}}] {{pos}}/{{len}} {what}, eta {{eta}}"
            ))
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar.enable_steady_tick(std::time::Duration::from_millis(200));
        bar
    })
}

/// Moves `bar` (if any) to `done` of `total`.
fn show(bar: &Option<indicatif::ProgressBar>, done: usize, total: usize) {
    if let Some(b) = bar {
        b.set_length(total as u64);
        b.set_position(done as u64);
    }
}

/// Prints and writes a sweep's results.
fn write_sweep_outputs(
    scenario: &Scenario,
    rows: &[seismic::sweep::SweepRow],
    fingerprint: &str,
    folder: &mut OutputDir,
) -> anyhow::Result<Vec<PathBuf>> {
    say(&seismic::output::sweep_table(scenario, rows));
    Ok(seismic::output::write_sweep(scenario, rows, fingerprint, folder)?)
}

/// Fails when any row of a written sweep failed: the exit status says so.
fn fail_on_failed_rows(rows: &[seismic::sweep::SweepRow], dir: &Path) -> anyhow::Result<()> {
    let failed = rows.iter().filter(|r| !r.is_ok()).count();
    if failed > 0 {
        anyhow::bail!(
            "{failed} of {} sweep rows failed; the others are in {} (status column)",
            rows.len(),
            dir.display()
        );
    }
    Ok(())
}
