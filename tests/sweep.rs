//! Sweeps: a row equals a single run of its point, the thread count and sharding do not change
//! the table, the reference point reproduces the regression value, failures become status rows.

mod common;

use std::path::Path;
use std::process::Command;

use seismic::app;
use seismic::design::{MassSpec, TuningName};
use seismic::scenario::Scenario;
use seismic::sweep::{self, Shard, SweepRow};

const SMALL: &str = r#"
name = "small_sweep"
[[absorbers]]
kind = "pendulum"
floor = 2
mode = 1
mass_ratio = 0.12
[[absorbers]]
kind = "spring-mass"
floor = 2
mode = 2
mass_ratio = 0.052
[[records]]
name = "kobe"
file = "kobe"
[[records]]
name = "elcentro"
file = "elcentro"
[sweep]
mu1 = [0.12, 0.24]
mu2 = { start = 0.052, stop = 0.104, count = 2 }
designs = ["fixed-points", "ga"]
"#;

fn small() -> Scenario {
    Scenario::parse(SMALL, Path::new("tests/small_sweep.toml")).unwrap()
}

fn quiet(_: usize, _: usize) {}

fn run_in_pool(threads: usize, s: &Scenario, shard: Option<Shard>) -> Vec<SweepRow> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| sweep::sweep(s, shard, &quiet).unwrap())
}

#[test]
fn a_sweep_row_equals_a_single_run_of_its_point() {
    let s = small();
    let rows = run_in_pool(2, &s, None);
    assert_eq!(rows.len(), 4 * 2 * 2);
    let mut checked_drift = false;
    for row in rows.iter().filter(|r| r.mu1 == Some(0.24) || r.mu2 == Some(0.104)) {
        let mut single = s.clone();
        single.absorbers[0].mass = MassSpec::Ratio(row.mu1.unwrap());
        single.absorbers[1].mass = MassSpec::Ratio(row.mu2.unwrap());
        let method = if row.design == "ga" { TuningName::Ga } else { TuningName::FixedPoints };
        single.absorbers.iter_mut().for_each(|a| a.tuning = method);
        let report = app::run(&single).unwrap();
        let rec = report.records.iter().find(|r| r.name == row.record).unwrap();
        assert_eq!(row.j1, Some(rec.performance.j1), "{row:?}");
        assert_eq!(row.peak_response_m, Some(rec.controlled.response_m()));
        // The drift warnings too, the building's without the absorbers among them.
        let drift: Vec<&String> = rec.warnings.iter().filter(|w| w.contains("inter-storey drift")).collect();
        assert!(drift.iter().all(|w| row.warnings.contains(w.as_str())), "{drift:?} against {}", row.warnings);
        checked_drift |= drift.iter().any(|w| w.contains("without the absorbers"));
    }
    assert!(checked_drift, "no point drifted past the elastic range without its absorbers");
}

#[test]
fn the_thread_count_does_not_change_the_table() {
    let s = small();
    assert_eq!(run_in_pool(1, &s, None), run_in_pool(2, &s, None));
}

#[test]
fn merged_shards_equal_the_unsharded_table() {
    let s = small();
    let whole = run_in_pool(2, &s, None);
    let shards: Vec<(String, Vec<SweepRow>)> =
        (1..=3).map(|k| (format!("s{k}"), run_in_pool(2, &s, Some(Shard { index: k, count: 3 })))).collect();
    assert!(shards.iter().all(|t| !t.1.is_empty()));
    let merged = sweep::merge(&s, shards.clone()).unwrap();
    assert_eq!(merged, whole);
    let columns = seismic::output::SweepColumns::of(&s);
    assert_eq!(
        seismic::output::sweep_table_csv(&merged, &columns).unwrap(),
        seismic::output::sweep_table_csv(&whole, &columns).unwrap()
    );
    // A missing shard or a repeated one is refused.
    assert!(sweep::merge(&s, shards[..2].to_vec()).unwrap_err().to_string().contains("missing points"));
    let twice = vec![shards[0].clone(), shards[0].clone(), shards[1].clone(), shards[2].clone()];
    let err = sweep::merge(&s, twice).unwrap_err().to_string();
    assert!(err.contains("appears in two shards: s1 and s1"), "{err}");
}

#[test]
fn the_reference_point_reproduces_the_regression_value() {
    // The fixed-points row at (0.12, 0.052) under Kobe against Dop853 on the equations coded
    // afresh in tests/common (the regression test's reference), at the record samples.
    let s = small();
    let rows = run_in_pool(2, &s, None);
    let row = rows.iter().find(|r| r.point == 0 && r.design == "fixed-points" && r.record == "kobe").unwrap();
    let ag = app::load_records(&s).unwrap().remove(0);
    let ab = common::paper_absorbers(common::MU1, common::MU2);
    let (x2, _) = common::nonlinear_reference_x2(ab, ag.samples_m_s2(), ag.dt_s(), 1e-11);
    let bare = common::exact_linear(&common::bare_system(), ag.samples_m_s2(), ag.dt_s(), 1);
    let reference = common::peak(x2.iter().copied()) / common::peak(bare.iter().map(|q| q[1]));
    let j1 = row.j1.unwrap();
    println!("sweep J1 at the reference point {j1:.6}, independent reference {reference:.6}");
    assert!((j1 / reference - 1.0).abs() < 1e-3);
}

#[test]
fn a_failing_point_becomes_a_status_row_and_the_rest_completes() {
    // At 1e8 times Kobe the building moves past the 1e6 m divergence limit: those rows fail.
    let mut s = small();
    s.sweep.scales = vec![1.0, 1e8];
    s.sweep.designs = vec![TuningName::FixedPoints];
    let rows = run_in_pool(2, &s, None);
    let (ok, failed): (Vec<&SweepRow>, Vec<&SweepRow>) = rows.iter().partition(|r| r.is_ok());
    assert_eq!(ok.len(), 8);
    assert_eq!(failed.len(), 8);
    assert!(ok.iter().all(|r| r.scale == 1.0 && r.j1.is_some()));
    assert!(
        failed.iter().all(|r| r.scale == 1e8 && r.j1.is_none() && r.status.contains("diverged")),
        "{:?}",
        failed[0]
    );
    // The status names the DOF from 1 with its signed value, not "|0| = -1.5e6".
    assert!(failed.iter().all(|r| r.status.contains(": DOF ") && !r.status.contains('|')), "{}", failed[0].status);
}

#[test]
fn the_cli_writes_tables_and_plots_and_fails_when_rows_fail() {
    let dir = common::scratch("sweep");
    let scenario = dir.join("s.toml");
    std::fs::write(
        &scenario,
        SMALL.replace("designs = [\"fixed-points\", \"ga\"]", "designs = [\"fixed-points\"]\nscales = [1.0, 1e-5]"),
    )
    .unwrap();
    let bin = env!("CARGO_BIN_EXE_seismic");
    let out = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let status =
        Command::new(bin).args(["sweep", scenario.to_str().unwrap(), "--out", &out("whole")]).output().unwrap();
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    for f in [
        "j1_table.csv",
        "sweep.json",
        "j1_mu1_kobe_scale1.svg",
        // A scale's files are named as it is written short (not 0.00001).
        "j1_mu2_elcentro_scale1e-5.svg",
        "j1_scale_kobe.svg",
        "j1_pivot_kobe_fixed-points_scale1.csv",
    ] {
        assert!(dir.join("whole").join(f).exists(), "{f}");
    }
    let header = std::fs::read_to_string(dir.join("whole/j1_table.csv")).unwrap();
    assert!(header.starts_with("point,line,record,design,mu1,mu2,scale,J1,peak_x2_m,peak_x2_uncontrolled_m,max_pendulum_angle_deg,peak_ductility,peak_ductility_uncontrolled,residual_drift_m,residual_drift_uncontrolled_m,frf_cost,status"));
    for k in 1..=2 {
        let st = Command::new(bin)
            .args(["sweep", scenario.to_str().unwrap(), "--shard", &format!("{k}/2"), "--out", &out(&format!("s{k}"))])
            .output()
            .unwrap();
        assert!(st.status.success());
    }
    let st = Command::new(bin)
        .args(["merge", scenario.to_str().unwrap(), "--out", &out("merged"), &out("s1"), &out("s2")])
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    assert_eq!(
        std::fs::read(dir.join("merged/j1_table.csv")).unwrap(),
        std::fs::read(dir.join("whole/j1_table.csv")).unwrap()
    );
    let bad = Command::new(bin).args(["sweep", scenario.to_str().unwrap(), "--shard", "3/2"]).output().unwrap();
    assert!(!bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("1 <= K <= N"));
    // Failing rows: outputs are written, the exit status says so.
    std::fs::write(
        &scenario,
        SMALL.replace("designs = [\"fixed-points\", \"ga\"]", "designs = [\"fixed-points\"]\nscales = [1.0, 1e8]"),
    )
    .unwrap();
    let st = Command::new(bin).args(["sweep", scenario.to_str().unwrap(), "--out", &out("failing")]).output().unwrap();
    assert!(!st.status.success());
    assert!(
        String::from_utf8_lossy(&st.stderr).contains("8 of 16 sweep rows failed"),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    assert!(dir.join("failing/j1_table.csv").exists());
}

#[test]
fn a_grid_sweep_covers_the_product_and_draws_heat_maps() {
    let mut s = small();
    s.sweep.mode = seismic::scenario::SweepMode::Grid;
    s.sweep.designs = vec![TuningName::FixedPoints];
    let rows = run_in_pool(2, &s, None);
    // 2 x 2 points, 2 records.
    assert_eq!(rows.len(), 8);
    let mut pairs: Vec<(f64, f64)> = rows.iter().map(|r| (r.mu1.unwrap(), r.mu2.unwrap())).collect();
    pairs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    pairs.dedup();
    assert_eq!(pairs, vec![(0.12, 0.052), (0.12, 0.104), (0.24, 0.052), (0.24, 0.104)]);
    let files = seismic::output::sweep_files(&s, &rows, "fingerprint").unwrap();
    let names: Vec<String> = files.iter().map(|(p, _)| p.clone()).collect();
    assert!(names.contains(&"j1_heatmap_kobe_fixed-points.svg".to_string()), "{names:?}");
    let pivot = files.iter().find(|(p, _)| p.ends_with("j1_pivot_kobe_fixed-points.csv")).unwrap();
    let text = String::from_utf8(pivot.1.clone()).unwrap();
    assert_eq!(text.lines().count(), 3);
    assert!(text.lines().skip(1).all(|l| l.split(',').count() == 3 && !l.contains(",,")), "{text}");
}

#[test]
fn a_sweep_asked_to_stop_journals_nothing_and_fails() {
    let s = small();
    seismic::interrupt::install(std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true)));
    let journalled = std::sync::atomic::AtomicUsize::new(0);
    let finished = |rows: &[SweepRow]| {
        journalled.fetch_add(rows.len(), std::sync::atomic::Ordering::Relaxed);
    };
    let records = app::load_records(&s).unwrap();
    // Run on this thread only, where the stop request is installed.
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).use_current_thread().build().unwrap();
    let hooks = sweep::SweepHooks { done: Vec::new(), finished: &finished, progress: &quiet };
    let result = pool.install(|| sweep::sweep_with(&s, &records, None, hooks));
    assert!(matches!(result, Err(seismic::Error::Interrupted)), "{:?}", result.map(|r| r.len()));
    assert_eq!(journalled.into_inner(), 0);
}

/// Starts `seismic sweep` of `text` in `dir` (scenario `s.toml`, folder `out`) and waits until
/// its journal holds more than `rows` rows; returns the running child, the scenario and the folder.
fn sweep_until_journalled(dir: &Path, text: &str, rows: usize) -> (std::process::Child, String, std::path::PathBuf) {
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, text).unwrap();
    let out = dir.join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_seismic"))
        .args(["sweep", scenario.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let journal = out.join(".sweep_journal.csv");
    let start = std::time::Instant::now();
    while std::fs::read_to_string(&journal).map(|t| t.lines().count()).unwrap_or(0) <= rows + 1
        && start.elapsed().as_secs() < 60
    {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    (child, scenario.to_str().unwrap().to_string(), out)
}

/// Runs the sweep of `scenario` again into `out`, which holds an interrupted run's journal:
/// it resumes, and its table is byte for byte a fresh run's.
fn assert_resumes_to_a_fresh_table(dir: &Path, scenario: &str, out: &Path) {
    let bin = env!("CARGO_BIN_EXE_seismic");
    let resumed = Command::new(bin).args(["sweep", scenario, "--out", out.to_str().unwrap()]).output().unwrap();
    let stderr = String::from_utf8_lossy(&resumed.stderr);
    assert!(resumed.status.success(), "{stderr}");
    assert!(stderr.contains("resuming from"), "{stderr}");
    assert!(!out.join(".sweep_journal.csv").exists() && !out.join(".seismic.lock").exists());
    let fresh = dir.join("fresh");
    let st = Command::new(bin).args(["sweep", scenario, "--out", fresh.to_str().unwrap()]).output().unwrap();
    assert!(st.status.success());
    assert_eq!(std::fs::read(out.join("j1_table.csv")).unwrap(), std::fs::read(fresh.join("j1_table.csv")).unwrap());
}

#[test]
fn an_interrupted_sweep_resumes_without_losing_rows() {
    let dir = common::scratch("resume");
    let long = SMALL
        .replace("mu1 = [0.12, 0.24]", "mu1 = { start = 0.12, stop = 0.48, count = 24 }")
        .replace("designs = [\"fixed-points\", \"ga\"]", "designs = [\"ga\"]");
    let (mut child, scenario, out) = sweep_until_journalled(&dir, &long, 3);
    child.kill().unwrap(); // SIGKILL: no chance to clean up
    child.wait().unwrap();
    let kept = std::fs::read_to_string(out.join(".sweep_journal.csv")).unwrap().lines().count() - 1;
    assert!(kept >= 4, "{kept} rows kept");
    assert!(!out.join("j1_table.csv").exists(), "the run was cut before its outputs");
    // The stale lock of the killed run is taken over; the finished rows are not recomputed.
    assert_resumes_to_a_fresh_table(&dir, &scenario, &out);
}

/// Ctrl-C (SIGINT) mid-sweep: the analyses stop, the chunks they were in are not journalled
/// (their rows would hold "interrupted" failures), nothing is written, the lock is released,
/// the exit status is 130 with a last line saying so, and the same command resumes to the table
/// of a fresh run.
#[cfg(unix)]
#[test]
fn a_sweep_stopped_by_ctrl_c_writes_nothing_says_so_and_resumes() {
    let dir = common::scratch("ctrl_c");
    // 1024 jobs of one record, 32 chunks of 32 (a few seconds): the first chunks' rows come long
    // before the end.
    let long = SMALL
        .replace("mu1 = [0.12, 0.24]", "mu1 = { start = 0.12, stop = 0.48, count = 32 }")
        .replace("count = 2 }", "count = 32 }\nmode = \"grid\"")
        .replace("designs = [\"fixed-points\", \"ga\"]", "designs = [\"fixed-points\"]")
        .replace("[[records]]\nname = \"elcentro\"\nfile = \"elcentro\"\n", "");
    let (child, scenario, out) = sweep_until_journalled(&dir, &long, 0);
    // SAFETY: kill(2) on the child's PID, which is ours until we wait for it.
    let sent = unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) };
    assert_eq!(sent, 0);
    let stopped = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&stopped.stderr);
    assert_eq!(stopped.status.code(), Some(130), "{stderr}");
    let last = stderr.lines().last().unwrap_or_default();
    assert!(last.starts_with("seismic: interrupted (Ctrl-C)") && last.contains("nothing was written"), "{stderr}");
    let names: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names, vec![".sweep_journal.csv".to_string()], "only the journal is left");
    let journal = std::fs::read_to_string(out.join(".sweep_journal.csv")).unwrap();
    let kept = journal.lines().count() - 1;
    assert!((32..1024).contains(&kept), "{kept} rows kept");
    assert!(!journal.to_lowercase().contains("interrupt"), "{journal}");
    assert_resumes_to_a_fresh_table(&dir, &scenario, &out);
}

#[test]
fn two_runs_cannot_share_an_output_folder() {
    let dir = common::scratch("lock");
    // Another process holds the folder's advisory lock (this test process, on its own open file).
    let lock = std::fs::File::create(dir.join(".seismic.lock")).unwrap();
    lock.try_lock().unwrap();
    let bin = env!("CARGO_BIN_EXE_seismic");
    let st = Command::new(bin).args(["run", "scenarios/kobe.toml", "--out", dir.to_str().unwrap()]).output().unwrap();
    assert!(!st.status.success());
    let stderr = String::from_utf8_lossy(&st.stderr);
    assert!(stderr.contains("another seismic run is writing here"), "{stderr}");
    assert!(!dir.join("summary.json").exists());
    // A lock file nobody holds (left by a killed run, or written by hand) is no obstacle.
    drop(lock);
    std::fs::write(dir.join(".seismic.lock"), "1\n").unwrap();
    let st = Command::new(bin).args(["run", "scenarios/kobe.toml", "--out", dir.to_str().unwrap()]).output().unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
}

#[test]
fn a_journal_row_not_of_this_sweep_is_run_again() {
    // A row whose last field (the record's source) was cut, as by a hand edit of the journal,
    // is not taken: its job runs again and the table equals a fresh run's.
    let mut s = small();
    s.sweep.designs = vec![TuningName::FixedPoints];
    let fresh = run_in_pool(2, &s, None);
    let mut done = fresh.clone();
    done[0].source.truncate(5);
    done[0].j1 = Some(123.0);
    let records = app::load_records(&s).unwrap();
    let hooks = sweep::SweepHooks { done, finished: &|_| {}, progress: &quiet };
    let rows = sweep::sweep_with(&s, &records, None, hooks).unwrap();
    assert_eq!(rows, fresh);
}
