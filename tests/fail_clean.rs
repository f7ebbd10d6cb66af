//! Runs that fail clean, never mix data, and say how far each number can be trusted (issue 8):
//! one test per hole, each driving the `seismic` binary as a user would, or the library where
//! the hole is inside it. Every expected value comes from the input itself, a closed form, or a
//! second integrator (Dop853), never from the code under test.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn seismic(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_seismic")).args(args).stdin(Stdio::null()).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs the binary with a deadline: a run that blocks is killed and reported as a hang.
fn seismic_within(args: &[&str], limit: Duration) -> (i32, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_seismic"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
            return (status.code().unwrap_or(-1), err);
        }
        if start.elapsed() > limit {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("seismic {args:?} still running after {limit:?}: it hangs");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A failure as the standards ask: non-zero, one line, no panic, each of `expected` named.
fn assert_clean_failure(code: i32, stderr: &str, expected: &[&str]) {
    assert_ne!(code, 0, "exit status 0: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "not one line: {stderr}");
    for e in expected {
        assert!(stderr.contains(e), "expected {e:?} in {stderr:?}");
    }
}

const PAPER: &str = concat!("\nname = \"case\"\n", paper_absorbers!());

/// A short record of its own (cm/s², 5 ms), starting and ending at rest.
const RECORD: &str = "% Acc. in cm/sec^2 and dt=0.005 sec.\n0\n40\n-80\n60\n-20\n0\n";

/// Writes `scenario` (with `extra` appended) and the short record into a fresh folder.
fn setup(label: &str, records: &str, extra: &str) -> (common::Scratch, PathBuf) {
    let dir = common::scratch(&format!("fc-{label}"));
    std::fs::write(dir.join("quake.txt"), RECORD).unwrap();
    let path = dir.join("scenario.toml");
    std::fs::write(&path, format!("{PAPER}{records}{extra}")).unwrap();
    (dir, path)
}

const QUAKE: &str = "[[records]]\nfile = \"quake.txt\"\n";

fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

// 1. Shards carry the fingerprint of what produced them; merge refuses foreign and stale ones.
#[test]
fn merge_refuses_shards_of_another_scenario_or_a_changed_one() {
    let sweep = "[[records]]\nfile = \"quake.txt\"\n[sweep]\nmu1 = [0.12, 0.24]\ndesigns = [\"fixed-points\"]\n";
    let (dir, a) = setup("merge", sweep, "");
    let b = dir.join("other.toml");
    std::fs::write(&b, format!("{PAPER}{}", sweep.replace("0.12, 0.24", "0.13, 0.25"))).unwrap();
    for (k, scenario) in [(1, &a), (2, &b)] {
        let (code, _, err) =
            seismic(&["sweep", s(scenario), "--shard", &format!("{k}/2"), "--out", s(&dir.join(format!("s{k}")))]);
        assert_eq!(code, 0, "{err}");
    }
    let (code, _, err) = seismic(&["merge", s(&a), "--out", s(&dir.join("m")), s(&dir.join("s1")), s(&dir.join("s2"))]);
    assert_clean_failure(code, &err, &["s2", "was written by another sweep"]);
    assert!(!dir.join("m").exists());
    // With the right second shard the merge goes through (the check is not a blanket refusal).
    let (code, _, err) = seismic(&["sweep", s(&a), "--shard", "2/2", "--out", s(&dir.join("s2"))]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = seismic(&["merge", s(&a), "--out", s(&dir.join("m")), s(&dir.join("s1")), s(&dir.join("s2"))]);
    assert_eq!(code, 0, "{err}");
    // A shard made before the record file changed is stale.
    std::fs::write(dir.join("quake.txt"), RECORD.replace("-80", "-81")).unwrap();
    let (code, _, err) =
        seismic(&["merge", s(&a), "--out", s(&dir.join("m2")), s(&dir.join("s1")), s(&dir.join("s2"))]);
    assert_clean_failure(code, &err, &["s1", "another sweep"]);
}

// 2. A resumed sweep does not trust a journal written before a record file changed.
#[test]
fn a_journal_is_resumed_only_for_the_same_records() {
    let sweep = "[[records]]\nfile = \"quake.txt\"\n[sweep]\nmu1 = [0.12, 0.24]\ndesigns = [\"fixed-points\"]\n";
    let (dir, path) = setup("journal", sweep, "");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    // An interrupted run's journal: one finished row with an impossible J1 that marks it.
    let plant = || {
        let scenario = seismic::scenario::Scenario::load(&path).unwrap();
        let records = seismic::app::load_records(&scenario).unwrap();
        let key = seismic::sweep::journal_key(&seismic::sweep::fingerprint(&scenario, &records), None);
        let (journal, _) = seismic::output::journal::Journal::open(&out, &key).unwrap();
        let marked = seismic::sweep::SweepRow {
            point: 0,
            line: "mu1".into(),
            record: "quake".into(),
            design: "fixed-points".into(),
            mu1: Some(0.12),
            mu2: Some(0.052),
            scale: 1.0,
            j1: Some(123.0),
            peak_response_m: Some(1.0),
            peak_response_uncontrolled_m: Some(1.0),
            max_stroke: Some(1.0),
            frf_cost: Some(1.0),
            status: "ok".into(),
            j1_error_estimate: None,
            warnings: String::new(),
            source: seismic::sweep::row_source(&scenario.records[0], &records[0]),
        };
        journal.append(&[marked]).unwrap();
    };
    plant();
    let (code, _, err) = seismic(&["sweep", s(&path), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("resuming from 1 rows"), "the planted journal is resumed from: {err}");
    assert!(std::fs::read_to_string(out.join("j1_table.csv")).unwrap().contains(",123.0,"));
    plant();
    std::fs::write(dir.join("quake.txt"), RECORD.replace("-80", "-81")).unwrap();
    let (code, _, err) = seismic(&["sweep", s(&path), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("resuming"), "{err}");
    assert!(!std::fs::read_to_string(out.join("j1_table.csv")).unwrap().contains(",123.0,"));
}

// 3. An output never replaces a file the run reads.
#[test]
fn an_output_never_replaces_an_input() {
    let (dir, path) = setup("input", "[[records]]\nfile = \"quake.csv\"\n", "");
    let text = "time (s),acc (g)\n0,0\n0.01,0.01\n0.02,-0.02\n0.03,0\n";
    std::fs::write(dir.join("quake.csv"), text).unwrap();
    let (code, stdout, err) = seismic(&["run", s(&path), "--out", s(&dir)]);
    assert_clean_failure(code, &err, &["quake.csv", "is read by this run", "another --out"]);
    assert!(stdout.is_empty(), "refused before any work: {stdout}");
    assert_eq!(std::fs::read_to_string(dir.join("quake.csv")).unwrap(), text);
    assert!(!dir.join("summary.json").exists());
}

// 4. A folder holds one run's complete set or the previous one; temp files never stay.
#[test]
fn a_failed_commit_leaves_the_previous_set_whole() {
    let (dir, path) = setup("commit", "[[records]]\nfile = \"kobe\"\n", "");
    let out = dir.join("out");
    std::fs::create_dir_all(out.join("kobe.csv")).unwrap(); // a folder where a file goes
    std::fs::write(out.join("summary.json"), "previous").unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&out)]);
    assert_clean_failure(code, &err, &["kobe.csv", "is a folder"]);
    assert_eq!(std::fs::read_to_string(out.join("summary.json")).unwrap(), "previous");
    assert_eq!(files_in(&out), vec!["kobe.csv", "summary.json"], "no stray temporary files");
}

#[test]
fn temporary_files_of_a_killed_run_are_cleaned_and_a_committed_set_is_finished() {
    let dir = common::scratch("fc-recover");
    // Left by a run killed while staging (this version's and the earlier versions' names).
    std::fs::write(dir.join(".seismic-tmp-Ab3x9Q"), "half").unwrap();
    std::fs::write(dir.join(".kobe.csv.tmp-4242"), "half").unwrap();
    // Left by a run killed after committing: its staged file and its commit record.
    std::fs::write(dir.join(".seismic-tmp-staged"), "new table").unwrap();
    std::fs::write(dir.join("old.csv"), "stale").unwrap();
    std::fs::write(
        dir.join(".seismic-commit.json"),
        r#"{"command":"run","renames":[[".seismic-tmp-staged","table.csv"]],"stale":["old.csv"]}"#,
    )
    .unwrap();
    let folder = seismic::output::OutputDir::open(&dir, &[]).unwrap();
    assert_eq!(std::fs::read_to_string(dir.join("table.csv")).unwrap(), "new table");
    drop(folder);
    assert_eq!(files_in(&dir), vec![".seismic-run.manifest.json", "table.csv"]);
}

#[test]
fn a_rerun_with_fewer_records_removes_the_old_files() {
    let (dir, path) = setup("fewer", "[[records]]\nfile = \"kobe\"\n[[records]]\nfile = \"quake.txt\"\n", "");
    let out = dir.join("out");
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    assert!(out.join("kobe.csv").exists() && out.join("quake.csv").exists());
    std::fs::write(&path, format!("{PAPER}{QUAKE}")).unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    // Only quake's files remain (its history, its figures, the summary and the report page).
    let quake = ["quake_absorbers", "quake_floor_accelerations", "quake_x2_normalised"];
    let mut expected = vec![".seismic-run.manifest.json".to_string(), "quake.csv".to_string()];
    expected.extend(quake.iter().flat_map(|f| [format!("{f}.png"), format!("{f}.svg")]));
    expected.extend(["report_run.html".to_string(), "summary.json".to_string()]);
    assert_eq!(files_in(&out), expected);
}

// 5. Outputs never follow a planted link.
#[cfg(unix)]
#[test]
fn a_planted_link_is_replaced_not_followed() {
    let (dir, path) = setup("link", QUAKE, "");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    std::os::unix::fs::symlink(&victim, out.join("summary.json")).unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    assert!(std::fs::symlink_metadata(out.join("summary.json")).unwrap().file_type().is_file());
}

// 6. An OS advisory lock, held for the whole run and taken before any work.
#[test]
fn of_many_concurrent_sweeps_on_one_folder_one_runs() {
    let sweep = "[[records]]\nfile = \"kobe\"\n[sweep]\nmu1 = { start = 0.12, stop = 0.3, count = 12 }\ndesigns = [\"fixed-points\"]\n";
    let (dir, path) = setup("race", sweep, "");
    let out = dir.join("out");
    let children: Vec<_> = (0..12)
        .map(|_| {
            Command::new(env!("CARGO_BIN_EXE_seismic"))
                .args(["sweep", s(&path), "--out", s(&out)])
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    let results: Vec<_> = children.into_iter().map(|c| c.wait_with_output().unwrap()).collect();
    let ran = results.iter().filter(|r| r.status.success()).count();
    assert_eq!(ran, 1, "exactly one sweep may run");
    for r in results.iter().filter(|r| !r.status.success()) {
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(err.contains("another seismic run is writing here"), "{err}");
    }
    let table = std::fs::read_to_string(out.join("j1_table.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 12);
}

#[test]
fn a_held_lock_stops_a_run_before_it_computes() {
    let (dir, path) = setup("held", QUAKE, "");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let lock = std::fs::File::create(out.join(".seismic.lock")).unwrap();
    lock.try_lock().unwrap();
    for command in ["run", "design", "frf", "sweep"] {
        let (code, stdout, err) = seismic(&[command, s(&path), "--out", s(&out)]);
        assert_clean_failure(code, &err, &["another seismic run is writing here"]);
        assert!(stdout.is_empty(), "{command} computed before locking: {stdout}");
    }
}

// 8 and 9. Sizes and work past their limits are refused up front, with the key to change.
#[test]
fn absurd_sizes_and_work_are_refused_before_any_work() {
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "count-2^62",
            "[sweep]\nmu1 = { start = 0.1, stop = 0.5, count = 4611686018427387904 }\n".into(),
            vec!["[sweep] mu1", "above the limit"],
        ),
        (
            "count-1e9",
            "[sweep]\nmu1 = { start = 0.1, stop = 0.5, count = 1000000000 }\n".into(),
            vec!["[sweep] mu1", "above the limit"],
        ),
        (
            "population",
            "[design]\npopulation = 4611686018427387904\n".into(),
            vec!["[design] population", "above the limit"],
        ),
        ("population-1e11", "[design]\npopulation = 100000000000\n".into(), vec!["[design] population"]),
        (
            "frf-points",
            "[design]\nfrf_points = 4611686018427387904\n".into(),
            vec!["[design] frf_points", "above the limit"],
        ),
        ("frf-points-1e9", "[design]\nfrf_points = 1000000000\n".into(), vec!["[design] frf_points"]),
        ("peak-grid", "[design]\npeak_grid = 1000000000000\n".into(), vec!["[design] peak_grid", "above the limit"]),
        (
            "scales",
            format!(
                "[sweep]\nmu1 = [0.12]\nscales = [{}]\n",
                (1..=100_000).map(|i| format!("{i}.0")).collect::<Vec<_>>().join(",")
            ),
            vec!["[sweep] scales", "above the limit of 100"],
        ),
        (
            "tiny-step",
            "[analysis]\nstep_s = 1e-9\n".into(),
            vec!["[analysis]", "analysis steps", "step_s = 1e-9 s", "max_steps"],
        ),
        (
            "tiny-step-exact",
            "[analysis]\nstep_s = 1e-300\nintegrator = \"exact\"\npendulum = \"linear\"\n".into(),
            vec!["max_steps"],
        ),
        ("tiny-step-dopri", "[analysis]\nstep_s = 1e-300\nintegrator = \"dopri\"\n".into(), vec!["max_steps"]),
    ];
    for (label, extra, expected) in cases {
        let (_dir, path) = setup(label, "[[records]]\nfile = \"kobe\"\n", &extra);
        let out = path.parent().unwrap().join("out");
        let (code, err) = seismic_within(&["run", s(&path), "--out", s(&out)], Duration::from_secs(60));
        assert_clean_failure(code, &err, &expected);
        assert!(!out.exists(), "{label}: output written");
    }
}

// A sweep's mass ratios are held to the limits `run` holds an absorber's to, and a range says
// what is wrong with it; both before any work.
#[test]
fn bad_sweep_ranges_and_mass_ratios_are_refused_before_any_work() {
    let cases: Vec<(&str, &str, Vec<&str>)> = vec![
        ("heavy", "mu1 = [30.0]", vec!["[sweep] mu1: mass ratio = 30 is above 10"]),
        ("light", "mu1 = [1e-300]", vec!["[sweep] mu1: mass ratio = 1e-300 is below 1e-6"]),
        ("negative-ratio", "mu1 = [0.1, -0.1]", vec!["[sweep] mu1: mass ratio = -0.1 must be positive"]),
        ("nan-ratio", "mu1 = [nan]", vec!["[sweep] mu1: mass ratio = NaN must be positive"]),
        ("typo", "mu1 = { start = 0.1, stop = 0.2, count = 2, step = 1 }", vec!["unknown key `step` in a range"]),
        ("one-of-two", "mu1 = { start = 0.1, stop = 0.2, count = 1 }", vec!["[sweep] mu1: count = 1 has no room"]),
        ("negative", "mu1 = { start = 0.1, stop = 0.2, count = -3 }", vec!["count = -3 must be a whole number"]),
        ("fraction", "mu1 = { start = 0.1, stop = 0.2, count = 2.5 }", vec!["expected i64"]),
        ("no-count", "mu1 = { start = 0.1, stop = 0.2 }", vec!["the range has no `count`"]),
        ("text", "mu1 = \"0.1\"", vec!["expected a list of values or { start, stop, count }"]),
    ];
    for (label, range, expected) in cases {
        let (_dir, path) = setup(label, "[[records]]\nfile = \"kobe\"\n", &format!("[sweep]\n{range}\n"));
        let out = path.parent().unwrap().join("out");
        let (code, err) = seismic_within(&["sweep", s(&path), "--out", s(&out)], Duration::from_secs(60));
        assert_clean_failure(code, &err, &expected);
        assert!(!out.exists(), "{label}: output written");
    }
    // A range of one point with equal ends is one point.
    let one = "[sweep]\nmu1 = { start = 0.12, stop = 0.12, count = 1 }\n";
    let (_dir, path) = setup("one-point", "[[records]]\nfile = \"kobe\"\n", one);
    let scenario = seismic::scenario::Scenario::load(&path).unwrap();
    assert_eq!(scenario.sweep.ratios, vec![(0, vec![0.12])]);
}

#[test]
fn absurd_absorbers_are_refused_naming_their_key() {
    let manual = |kind: &str, body: &str| {
        format!("name = \"a\"\n[[absorbers]]\nkind = \"{kind}\"\nfloor = 2\nmode = 1\n{body}\n[[records]]\nfile = \"kobe\"\n")
    };
    let cases = [
        (
            "short-pendulum",
            manual("pendulum", "mass_kg = 0.5\ntuning = \"manual\"\nlength_m = 1e-15\ndamping_nms = 0.01"),
            "",
            vec!["[[absorbers]] #1", "pendulum length 1e-15 m is shorter"],
        ),
        (
            "nano-pendulum",
            manual("pendulum", "mass_kg = 0.5\ntuning = \"manual\"\nlength_m = 1e-9\ndamping_nms = 0.01"),
            "",
            vec!["[[absorbers]] #1", "shorter than anything physical"],
        ),
        (
            "stiff-spring",
            manual(
                "spring-mass",
                "mass_kg = 0.5\ntuning = \"manual\"\nstiffness_n_per_m = 1e300\ndamping_ns_per_m = 5.0",
            ),
            "",
            vec!["[[absorbers]] #1", "max_steps"],
        ),
        (
            "stiff-spring-exact",
            manual(
                "spring-mass",
                "mass_kg = 0.5\ntuning = \"manual\"\nstiffness_n_per_m = 1e300\ndamping_ns_per_m = 5.0",
            ),
            "[analysis]\nintegrator = \"exact\"\n",
            vec!["max_steps"],
        ),
        (
            "stiff-spring-dopri",
            manual(
                "spring-mass",
                "mass_kg = 0.5\ntuning = \"manual\"\nstiffness_n_per_m = 1e300\ndamping_ns_per_m = 5.0",
            ),
            "[analysis]\nintegrator = \"dopri\"\n",
            vec!["max_steps"],
        ),
        (
            "feather",
            manual("spring-mass", "mass_kg = 1e-300"),
            "",
            vec!["[[absorbers]] #1", "mass_kg = 1e-300 is below"],
        ),
        (
            "tiny-ratio",
            manual("pendulum", "mass_ratio = 1e-300"),
            "",
            vec!["[[absorbers]] #1", "mass_ratio = 1e-300 is below"],
        ),
    ];
    for (label, scenario, extra, expected) in cases {
        let dir = common::scratch(&format!("fc-abs-{label}"));
        let path = dir.join("scenario.toml");
        std::fs::write(&path, format!("{scenario}{extra}")).unwrap();
        let (code, err) = seismic_within(&["run", s(&path), "--out", s(&dir.join("out"))], Duration::from_secs(60));
        assert_clean_failure(code, &err, &expected);
        assert!(err.contains("scenario.toml"), "{label}: names the file: {err}");
    }
}

// 10. Special files: refused at once, never read until memory runs out.
#[cfg(unix)]
#[test]
fn pipes_and_devices_are_refused_without_blocking() {
    let dir = common::scratch("fc-fifo");
    let fifo = dir.join("pipe.txt");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let scenario = |file: &str| format!("{PAPER}[[records]]\nname = \"r\"\nfile = \"{file}\"\n");
    for (label, file) in [("fifo", s(&fifo)), ("zero", "/dev/zero"), ("urandom", "/dev/urandom")] {
        let path = dir.join(format!("{label}.toml"));
        std::fs::write(&path, scenario(file)).unwrap();
        let (code, err) = seismic_within(&["run", s(&path), "--out", s(&dir.join("out"))], Duration::from_secs(30));
        assert_clean_failure(code, &err, &[file, "is not a regular file"]);
    }
    let (code, err) = seismic_within(&["run", s(&fifo), "--out", s(&dir.join("out"))], Duration::from_secs(30));
    assert_clean_failure(code, &err, &["pipe.txt", "a named pipe"]);
    let good = dir.join("good.toml");
    std::fs::write(&good, format!("{PAPER}[[records]]\nfile = \"kobe\"\n")).unwrap();
    let (code, err) = seismic_within(
        &["validate", s(&good), "--out", s(&dir.join("v")), "--peer", "/dev/zero"],
        Duration::from_secs(30),
    );
    assert_clean_failure(code, &err, &["/dev/zero", "is not a regular file"]);
    let shard = dir.join("shard");
    std::fs::create_dir_all(&shard).unwrap();
    assert!(Command::new("mkfifo").arg(shard.join("sweep.json")).status().unwrap().success());
    let (code, err) =
        seismic_within(&["merge", s(&good), "--out", s(&dir.join("m")), s(&shard)], Duration::from_secs(30));
    assert_clean_failure(code, &err, &["sweep.json", "is not a regular file"]);
}

#[test]
fn the_size_limit_holds_while_reading() {
    // /proc files report a size of 0 whatever they hold.
    let err = seismic::input::read_limited(Path::new("/proc/self/status"), 16).unwrap_err();
    assert!(err.to_string().contains("above the 0 MiB limit"), "{err}");
    assert!(seismic::input::read_limited(Path::new("/proc/self/status"), 1 << 20).is_ok());
}

// 11. No J1 from nothing.
#[test]
fn a_record_without_motion_is_an_error_not_a_nan() {
    for (label, record, extra) in
        [("zeros", "% Acc. in cm/sec^2 and dt=0.005 sec.\n0\n0\n0\n0\n", ""), ("underflow", RECORD, "scale = 1e-320\n")]
    {
        let (dir, path) = setup(label, &format!("{QUAKE}{extra}"), "");
        std::fs::write(dir.join("quake.txt"), record).unwrap();
        let (code, stdout, err) = seismic(&["run", s(&path), "--out", s(&dir.join("out"))]);
        assert_clean_failure(code, &err, &["quake"]);
        assert!(err.contains("every sample is zero") || err.contains("too small to compute J1"), "{err}");
        assert!(stdout.is_empty());
    }
}

// 12 and 13. Bad names, folders and duplicates are refused before any work.
#[test]
fn bad_names_and_folders_fail_before_any_work() {
    let long = "x".repeat(250);
    let cases: Vec<(String, Vec<&str>)> = vec![
        (format!("{QUAKE}name = \"a\\u0000b\"\n"), vec!["[[records]] #1", "control character"]),
        (format!("{QUAKE}name = \"{long}\"\n"), vec!["[[records]] #1", "is too long"]),
        (format!("{QUAKE}name = \"line\\nbreak\"\n"), vec!["control character"]),
        (format!("{QUAKE}[sweep]\nmu1 = [0.12]\nscales = [1.0, 0.5, 1.0]\n"), vec!["[sweep] scales lists 1 twice"]),
        (
            format!("{QUAKE}[sweep]\nmu1 = [0.12]\ndesigns = [\"ga\", \"ga\"]\n"),
            vec!["[sweep] designs lists \"ga\" twice"],
        ),
        (format!("{QUAKE}[sweep]\nmu1 = [0.12, 0.13, 0.12]\n"), vec!["[sweep] mu1 lists 0.12 twice"]),
    ];
    for (i, (records, expected)) in cases.into_iter().enumerate() {
        let (dir, path) = setup(&format!("names{i}"), &records, "");
        let (code, stdout, err) = seismic(&["run", s(&path), "--out", s(&dir.join("out"))]);
        assert_clean_failure(code, &err, &expected);
        assert!(stdout.is_empty() && !dir.join("out").exists());
    }
    let (dir, path) = setup("folders", QUAKE, "");
    std::fs::write(dir.join("afile"), "").unwrap();
    for (out, expected) in
        [(dir.join("afile"), "--out names a file"), (dir.join("afile/sub"), "cannot create the output folder")]
    {
        let (code, stdout, err) = seismic(&["run", s(&path), "--out", s(&out)]);
        assert_clean_failure(code, &err, &[expected]);
        assert!(stdout.is_empty(), "refused before any work: {stdout}");
    }
}

// 14. validate fails on a disagreement and leaves out what does not apply; design shows the
// paper's GA column only for the paper's case.
#[test]
fn validate_exits_non_zero_on_a_disagreement() {
    // At a 10 ms step (17 steps per period of mode 2) Newmark's period error is about 1 %, far
    // outside the 1e-3 tolerance against the exact solution.
    let (dir, path) = setup("validate", "[[records]]\nfile = \"elcentro\"\n", "[analysis]\nstep_s = 0.01\n");
    let out = dir.join("out");
    let (code, _, err) = seismic(&["validate", s(&path), "--out", s(&out)]);
    assert_clean_failure(code, &err, &["disagree with their reference"]);
    assert!(std::fs::read_to_string(out.join("validation.md")).unwrap().contains("**DISAGREES**"));
}

const ONE_STOREY: &str = r#"
name = "one_storey"
[building]
floor_masses_kg = [1000.0]
storey_stiffness_n_per_m = [1.0e5]
damping_ratios = [0.0]
[[absorbers]]
kind = "pendulum"
floor = 1
mode = 1
mass_ratio = 0.05
[[records]]
file = "elcentro"
"#;

#[test]
fn paper_comparisons_appear_only_for_the_papers_case() {
    let dir = common::scratch("fc-paper-only");
    let path = dir.join("one.toml");
    std::fs::write(&path, ONE_STOREY).unwrap();
    let (code, stdout, err) = seismic(&["design", s(&path), "--out", s(&dir.join("d"))]);
    assert_eq!(code, 0, "{err}");
    assert!(!stdout.contains("paper-ga"), "{stdout}");
    let (_, stdout, err) = seismic(&["validate", s(&path), "--out", s(&dir.join("v"))]);
    assert!(!err.contains("panicked"), "{err}");
    assert!(stdout.contains("checks"), "{stdout}");
    let report = std::fs::read_to_string(dir.join("v/validation.md")).unwrap();
    assert!(!report.contains("Table 3"), "{report}");
    let (code, _, err) = seismic(&["validate", s(&path), "--out", s(&dir.join("v2")), "--peer", s(&path)]);
    assert_clean_failure(code, &err, &["--peer", "paper's case only"]);
}

// 15. Errors name the file and the key, in the user's words.
#[test]
fn a_model_error_names_the_file_and_the_absorber() {
    // A building whose first mode is at 0.05 Hz: its fixed-points pendulum would be 100 m long.
    let scenario = "name = \"slow\"\n[building]\nfloor_masses_kg = [1000.0]\nstorey_stiffness_n_per_m = [98.7]\ndamping_ratios = [0.02]\n[[absorbers]]\nkind = \"pendulum\"\nfloor = 1\nmode = 1\nmass_ratio = 0.05\n[[records]]\nfile = \"elcentro\"\n";
    let dir = common::scratch("fc-model-error");
    let path = dir.join("slow.toml");
    std::fs::write(&path, scenario).unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("out"))]);
    assert_clean_failure(code, &err, &["slow.toml", "[[absorbers]] #1", "longer than anything physical"]);
    assert!(!err.contains("invalid model"), "{err}");
}

/// J1 of summary.json's first record.
fn summary_j1(dir: &Path) -> (f64, serde_json::Value) {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    (v["records"][0]["J1"].as_f64().unwrap(), v["records"][0].clone())
}

// 16. The default step meets its promise on a lightly damped building, and says so.
#[test]
fn the_default_step_is_accurate_on_an_undamped_one_storey_building() {
    let dir = common::scratch("fc-accuracy");
    let run = |label: &str, extra: &str| {
        let path = dir.join(format!("{label}.toml"));
        std::fs::write(&path, format!("{ONE_STOREY}[analysis]\n{extra}\n")).unwrap();
        let out = dir.join(label);
        let (code, _, err) = seismic(&["run", s(&path), "--out", s(&out)]);
        assert_eq!(code, 0, "{err}");
        summary_j1(&out)
    };
    // The reference: Dop853 at tight tolerances, sampled every 0.5 ms.
    let (reference, _) =
        run("dopri", "integrator = \"dopri\"\nrtol = 1e-11\natol = 1e-14\nerror_estimate = false\nstep_s = 0.0005");
    let (single, _) = run("single", "error_estimate = false");
    let (controlled, rec) = run("controlled", "");
    let error = |j: f64| (j / reference - 1.0).abs();
    println!("J1: reference {reference:.7}, single default step {single:.7} ({:.1e}), controlled {controlled:.7} ({:.1e}, estimated {})", error(single), error(controlled), rec["j1_error_estimate"]);
    assert!(error(single) > 1e-3, "the case is a real one: one default step misses 0.1 %");
    assert!(error(controlled) < 1e-3);
    let estimate = rec["j1_error_estimate"].as_f64().unwrap();
    assert!(estimate <= 1e-3 && estimate > error(controlled) / 3.0 && estimate < 3.0 * error(controlled), "{estimate}");
    // A step the user fixes is kept, and its error estimated too.
    let (fixed, rec) = run("fixed", "step_s = 0.0025");
    let estimate = rec["j1_error_estimate"].as_f64().unwrap();
    assert_eq!(rec["step_s"].as_f64().unwrap(), 0.0025);
    assert!(estimate > error(fixed) / 2.0 && estimate < 2.0 * error(fixed), "{estimate} vs {}", error(fixed));
}

// 17. A result too sensitive to trust is flagged, in summary.json, on stderr and in sweeps.
#[test]
fn a_whirling_lightly_damped_pendulum_is_flagged_ill_conditioned() {
    let scenario = "name = \"whirl\"\n[[absorbers]]\nkind = \"pendulum\"\nfloor = 2\nmode = 1\nmass_kg = 0.5\ntuning = \"manual\"\nlength_m = 0.0592\ndamping_nms = 0.0005\n[[records]]\nfile = \"kobe\"\n";
    let dir = common::scratch("fc-whirl");
    let path = dir.join("whirl.toml");
    std::fs::write(&path, scenario).unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("out"))]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("seismic: warning: kobe: ill-conditioned"), "{err}");
    let (_, rec) = summary_j1(&dir.join("out"));
    let warnings: Vec<&str> = rec["warnings"].as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
    assert!(warnings.iter().any(|w| w.starts_with("ill-conditioned")), "{warnings:?}");
    assert!(rec["j1_error_estimate"].as_f64().unwrap() > 1e-3);
}

#[test]
fn sweep_rows_carry_their_error_estimate_and_warnings() {
    let sweep = "[[records]]\nfile = \"kobe\"\n[sweep]\nmu1 = [0.12]\ndesigns = [\"fixed-points\"]\n";
    let (dir, path) = setup("sweep-warn", sweep, "");
    let (code, _, err) = seismic(&["sweep", s(&path), "--out", s(&dir.join("out"))]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("seismic: warning: 1 of 1 rows carry warnings"), "{err}");
    let mut reader = csv::Reader::from_path(dir.join("out/j1_table.csv")).unwrap();
    let headers = reader.headers().unwrap().clone();
    let row = reader.records().next().unwrap().unwrap();
    let get = |k: &str| row.get(headers.iter().position(|h| h == k).unwrap()).unwrap().to_string();
    assert!(get("warnings").contains("went over the top"), "{:?}", get("warnings"));
    assert!(get("j1_error_estimate").parse::<f64>().unwrap() < 1e-3);
}

// 18. Plausibility warnings on the same channel.
#[test]
fn implausible_runs_are_warned_about() {
    let (dir, path) = setup("plausible", &format!("{QUAKE}scale = 0.01\n"), "[analysis]\nstep_s = 0.0003\n");
    std::fs::write(dir.join("quake.txt"), "% Acc. in cm/sec^2 and dt=0.005 sec.\n100\n0\n-50\n30\n80\n").unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("out"))]);
    assert_eq!(code, 0, "{err}");
    for w in
        ["does not start near zero", "does not end near zero", "was rounded to 2.941176e-4 s", "energy balance is off"]
    {
        assert!(err.contains(w), "{w}: {err}");
    }
    let (dir, path) = setup("plausible-kobe", "[[records]]\nfile = \"kobe\"\n", "");
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("out"))]);
    assert_eq!(code, 0, "{err}");
    // Kobe drives the paper's lab model far past its elastic range (x2 peaks at 156 mm on 0.21 m storeys).
    for w in ["went over the top", "inter-storey drift with the absorbers", "without the absorbers", "beyond 2.5 %"] {
        assert!(err.contains(w), "{w}: {err}");
    }
}

// A sweep row carries run's record warnings too: the record's first sample is its peak and its
// last 80 % of it, and 0.0003 s does not divide the 0.005 s interval (17 steps of 2.941176e-4 s).
#[test]
fn sweep_rows_carry_the_record_warnings_of_a_run() {
    let sweep = "[analysis]\nstep_s = 0.0003\n[sweep]\nmu1 = [0.12, 0.24]\ndesigns = [\"fixed-points\"]\n";
    let (dir, path) = setup("sweep-record-warn", &format!("{QUAKE}scale = 0.01\n"), sweep);
    std::fs::write(dir.join("quake.txt"), "% Acc. in cm/sec^2 and dt=0.005 sec.\n100\n0\n-50\n30\n80\n").unwrap();
    let (code, _, err) = seismic(&["sweep", s(&path), "--out", s(&dir.join("out"))]);
    assert_eq!(code, 0, "{err}");
    let mut reader = csv::Reader::from_path(dir.join("out/j1_table.csv")).unwrap();
    let headers = reader.headers().unwrap().clone();
    let column = headers.iter().position(|h| h == "warnings").unwrap();
    let rows: Vec<String> = reader.records().map(|r| r.unwrap().get(column).unwrap().to_string()).collect();
    assert_eq!(rows.len(), 2);
    for row in rows {
        for w in [
            "does not start near zero (0.0100 m/s2, 100 % of its peak)",
            "does not end near zero (0.0080 m/s2, 80 % of its peak)",
            "was rounded to 2.941176e-4 s",
        ] {
            assert!(row.contains(w), "{w}: {row}");
        }
    }
}

// 19. min-j1 does not depend on the thread count.
#[test]
fn min_j1_is_the_same_on_one_and_two_threads() {
    let text = format!(
        "{PAPER}[[records]]\nfile = \"kobe\"\n[[records]]\nfile = \"elcentro\"\n[[records]]\nname = \"half\"\nfile = \"elcentro\"\nscale = 0.5\n[design]\nmethods = [\"min-j1\"]\nj1_evaluations = 12\n[analysis]\npendulum = \"linear\"\n"
    );
    let scenario = seismic::scenario::Scenario::parse(&text, Path::new("mj.toml")).unwrap();
    let design = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| seismic::app::design(&scenario).unwrap()).designs[0].1.clone()
    };
    let (one, two) = (design(1), design(2));
    assert_eq!(one.mean_j1.map(f64::to_bits), two.mean_j1.map(f64::to_bits));
    assert_eq!(format!("{:?}", one.absorbers), format!("{:?}", two.absorbers));
}

// 20. No command's file replaces another's.
#[test]
fn the_commands_share_a_folder_without_clashing() {
    let (dir, path) = setup("shared", "[[records]]\nname = \"frf\"\nfile = \"quake.txt\"\n", "");
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("out"))]);
    assert_clean_failure(code, &err, &["[[records]] #1", "name = \"frf\" is reserved"]);
    let sweep = "[[records]]\nfile = \"quake.txt\"\n[sweep]\nmu1 = [0.12, 0.24]\ndesigns = [\"fixed-points\"]\n[design]\nmethods = [\"fixed-points\"]\n";
    std::fs::write(&path, format!("{PAPER}{sweep}")).unwrap();
    let out = dir.join("out");
    let mut seen: Vec<(String, Vec<u8>)> = Vec::new();
    for command in ["run", "design", "frf", "sweep"] {
        let (code, stdout, err) = seismic(&[command, s(&path), "--out", s(&out)]);
        assert_eq!(code, 0, "{command}: {err}");
        let written: Vec<String> = stdout.lines().filter(|l| l.starts_with("wrote")).map(String::from).collect();
        assert_eq!(written.len(), 1);
        // Every file written so far is still there, byte for byte.
        for (name, bytes) in &seen {
            assert_eq!(&std::fs::read(out.join(name)).unwrap(), bytes, "{command} replaced {name}");
        }
        seen = files_in(&out)
            .into_iter()
            .filter(|n| !n.starts_with('.'))
            .map(|n| (n.clone(), std::fs::read(out.join(&n)).unwrap()))
            .collect();
    }
    assert!(seen.iter().any(|(n, _)| n == "quake.csv") && seen.iter().any(|(n, _)| n == "j1_table.csv"));
}

// 21. Numbers without float noise.
#[test]
fn generated_values_print_without_float_noise() {
    let sweep = "[[records]]\nfile = \"quake.txt\"\n[sweep]\nmode = \"grid\"\nmu1 = { start = 0.1, stop = 0.5, count = 5 }\nmu2 = { start = 0.03, stop = 0.09, count = 3 }\ndesigns = [\"fixed-points\"]\n";
    let (dir, path) = setup("noise", sweep, "");
    let out = dir.join("out");
    let (code, stdout, err) = seismic(&["sweep", s(&path), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    let pivot = std::fs::read_to_string(out.join("j1_pivot_quake_fixed-points.csv")).unwrap();
    assert!(pivot.starts_with("mu1\\mu2,0.03,0.06,0.09\n"), "{pivot}");
    let labels: Vec<&str> = pivot.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
    assert_eq!(labels, ["0.1", "0.2", "0.3", "0.4", "0.5"]);
    assert!(!stdout.contains("0000000") && !stdout.contains("9999999"), "{stdout}");
    let table = std::fs::read_to_string(out.join("j1_table.csv")).unwrap();
    assert!(table.contains(",0.3,0.06,"), "{table}");
    // The default sweep: 1x to 4x the base ratio.
    let (dir, path) = setup("noise-default", QUAKE, "");
    let scenario = seismic::scenario::Scenario::load(&path).unwrap();
    let mu1: Vec<String> = scenario.sweep.ratios[0].1.iter().map(|m| m.to_string()).collect();
    assert_eq!(mu1[1], "0.132");
    assert!(mu1.iter().all(|m| m.len() <= 8), "{mu1:?}");
    // History columns: a record in g converted to m/s² carries no noise digits.
    std::fs::write(dir.join("g.csv"), "time (s),acc (g)\n0,0\n0.01,0.0368115\n0.02,-0.0368115\n0.03,0\n").unwrap();
    std::fs::write(&path, format!("{PAPER}[[records]]\nfile = \"g.csv\"\n")).unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("out"))]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(dir.join("out/g.csv")).unwrap();
    // 0.0368115 g × 9.80665 m/s² per g = 0.360997496475 m/s² exactly (368115 × 980665 = 360 997 496 475).
    assert!(csv.lines().nth(2).unwrap().starts_with("0.01,3.60997496475e-1,"), "{csv}");
}

// Found by an independent red-team pass of the above; each failed before its fix.
#[test]
fn red_team_wrong_answers_are_now_errors() {
    let (dir, path) = setup("rt-commas", "[[records]]\nfile = \"eu.csv\"\nunits = \"m/s2\"\ndt_s = 0.01\n", "");
    std::fs::write(dir.join("eu.csv"), "acc (m/s2);vel\n0,0000;0,0000\n2,9876;0,0000\n-1,5000;0,0000\n0,0000;0,0000\n")
        .unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("o"))]);
    assert_clean_failure(code, &err, &["eu.csv", "line 2", "decimal commas are not read"]);
    let (dir, path) = setup("rt-units", "[[records]]\nfile = \"u.txt\"\ndt_s = 0.01\n", "");
    std::fs::write(dir.join("u.txt"), "% PGA = 0.10 g (0.98 m/s2); acceleration in g\n0\n0.1\n-0.05\n0\n").unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("o"))]);
    assert_clean_failure(code, &err, &["u.txt", "states its units two ways", "give units"]);
    std::fs::write(&path, format!("{PAPER}[[records]]\nfile = \"u.txt\"\ndt_s = 0.01\nunits = \"g\"\n")).unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("o"))]);
    assert_eq!(code, 0, "the scenario's units decide: {err}");
    // Two --record files of one name.
    let (dir, path) = setup("rt-record", QUAKE, "");
    for sub in ["a", "b"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
        std::fs::write(dir.join(sub).join("q.txt"), RECORD).unwrap();
    }
    let (code, _, err) = seismic(&[
        "run",
        s(&path),
        "--out",
        s(&dir.join("o")),
        "--record",
        s(&dir.join("a/q.txt")),
        "--record",
        s(&dir.join("b/q.txt")),
    ]);
    assert_clean_failure(code, &err, &["--record", "also named \"q\""]);
    // The paper's building with other mass ratios is not the paper's case.
    let (dir, path) = setup("rt-paper", "[[records]]\nfile = \"elcentro\"\n", "");
    std::fs::write(&path, format!("{}[[records]]\nfile = \"elcentro\"\n", PAPER.replace("0.12", "0.3"))).unwrap();
    let (code, stdout, err) = seismic(&["design", s(&path), "--out", s(&dir.join("d"))]);
    assert_eq!(code, 0, "{err}");
    assert!(!stdout.contains("paper-ga"), "{stdout}");
}

#[test]
fn red_team_an_unmet_accuracy_on_a_regular_case_is_a_step_error_not_chaos() {
    let dir = common::scratch("fc-rt-accuracy");
    let path = dir.join("w.toml");
    std::fs::write(&path, format!("{ONE_STOREY}[analysis]\naccuracy = 1e-6\n")).unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("o"))]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("step error: the estimated error") && !err.contains("ill-conditioned"), "{err}");
}

#[test]
fn red_team_a_closed_or_full_stdout_loses_only_the_printed_copy() {
    let (dir, path) = setup("rt-stdout", QUAKE, "");
    let mut child = Command::new(env!("CARGO_BIN_EXE_seismic"))
        .args(["run", s(&path), "--out", s(&dir.join("o"))])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away, as `| head -0` would
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
    assert!(dir.join("o/summary.json").exists());
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_seismic"))
        .args(["run", s(&path), "--out", s(&dir.join("o2"))])
        .stdout(full)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot print to stdout"));
    assert!(dir.join("o2/summary.json").exists());
}

#[test]
fn red_team_limits_on_work_that_the_budget_did_not_see() {
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "iterations",
            "[analysis]\nmax_iterations = 1000000000\n".into(),
            vec!["max_iterations = 1000000000 is above the limit of 1000"],
        ),
        ("tolerance", "[analysis]\nnewton_tolerance = 1e-300\n".into(), vec!["newton_tolerance = 1e-300 must lie in"]),
        ("ga", "[design]\npopulation = 10000\nmax_generations = 100000\n".into(), vec!["population × max_generations"]),
        (
            "frf",
            format!(
                "[design]\nfrf_points = 100000\nfamily_multipliers = [{}]\n",
                (1..=100).map(|i| format!("{i}.0")).collect::<Vec<_>>().join(",")
            ),
            vec!["frf_points × curves"],
        ),
        ("refinement", "[analysis]\nmax_steps = 2e5\n".into(), vec!["max_steps"]),
    ];
    for (label, extra, expected) in cases {
        let (dir, path) = setup(&format!("rt-{label}"), "[[records]]\nfile = \"elcentro\"\n", &extra);
        let (code, err) = seismic_within(&["run", s(&path), "--out", s(&dir.join("o"))], Duration::from_secs(60));
        assert_clean_failure(code, &err, &expected);
    }
    let floors = vec!["3.0"; 300].join(", ");
    let dir = common::scratch("fc-rt-floors");
    let path = dir.join("big.toml");
    std::fs::write(&path, format!("name = \"big\"\n[building]\nfloor_masses_kg = [{floors}]\nstorey_stiffness_n_per_m = [{floors}]\ndamping_ratios = [{}]\n[[records]]\nfile = \"kobe\"\n", vec!["0.02"; 300].join(", "))).unwrap();
    let (code, err) = seismic_within(&["run", s(&path), "--out", s(&dir.join("o"))], Duration::from_secs(60));
    assert_clean_failure(code, &err, &["300 floors, above the limit of 50"]);
}

#[test]
fn red_team_the_folder_keeps_its_bookkeeping_and_inputs_safe() {
    // A link planted at the journal's name is removed, not followed.
    let sweep = "[[records]]\nfile = \"quake.txt\"\n[sweep]\nmu1 = [0.12]\ndesigns = [\"fixed-points\"]\n";
    let (dir, path) = setup("rt-journal", sweep, "");
    let out = dir.join("o");
    std::fs::create_dir_all(&out).unwrap();
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    std::os::unix::fs::symlink(&victim, out.join(".sweep_journal.csv")).unwrap();
    let (code, _, err) = seismic(&["sweep", s(&path), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    // One to an input is refused before any work.
    std::os::unix::fs::symlink(dir.join("quake.txt"), out.join(".sweep_journal.csv")).unwrap();
    let (code, _, err) = seismic(&["sweep", s(&path), "--out", s(&out)]);
    assert_clean_failure(code, &err, &[".sweep_journal.csv", "is read by this run"]);
    assert_eq!(std::fs::read_to_string(dir.join("quake.txt")).unwrap(), RECORD);
    // A scenario under a bookkeeping name inside --out is an input, not a lock to remove.
    let (dir, _) = setup("rt-lockname", QUAKE, "");
    let odd = dir.join(".seismic.lock");
    std::fs::write(&odd, format!("{PAPER}[[records]]\nfile = \"quake.txt\"\n")).unwrap();
    let (code, _, err) = seismic(&["run", s(&odd), "--out", s(&dir)]);
    assert_clean_failure(code, &err, &[".seismic.lock", "is read by this run"]);
    assert!(odd.exists());
    // The folders a failed run created are removed again.
    let (dir, path) = setup("rt-parents", QUAKE, "");
    std::fs::write(dir.join("quake.txt"), "% Acc. in cm/sec^2 and dt=0.005 sec.\n0\n0\n0\n").unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("pp/q/r"))]);
    assert_clean_failure(code, &err, &["every sample is zero"]);
    assert!(!dir.join("pp").exists());
    // A record suite's folder is no output folder.
    let (dir, path) = setup("rt-suite", "[[records]]\nfiles = \"recs\"\n", "");
    std::fs::create_dir_all(dir.join("recs")).unwrap();
    std::fs::write(dir.join("recs/a.txt"), RECORD).unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("recs"))]);
    assert_clean_failure(code, &err, &["recs", "record suite"]);
    // A link to an input at an output's name is refused before any work.
    let (dir, path) = setup("rt-link-input", QUAKE, "");
    let out = dir.join("o");
    std::fs::create_dir_all(&out).unwrap();
    std::os::unix::fs::symlink(&path, out.join("summary.json")).unwrap();
    let (code, stdout, err) = seismic(&["run", s(&path), "--out", s(&out)]);
    assert_clean_failure(code, &err, &["summary.json", "is read by this run"]);
    assert!(stdout.is_empty(), "{stdout}");
}

#[test]
fn red_team_shards_run_with_record_merge_with_it() {
    let sweep = "[[records]]\nfile = \"kobe\"\n[sweep]\nmu1 = [0.12, 0.24]\ndesigns = [\"fixed-points\"]\n";
    let (dir, path) = setup("rt-merge-record", sweep, "");
    let extra = s(&dir.join("quake.txt")).to_string();
    for k in 1..=2 {
        let (code, _, err) = seismic(&[
            "sweep",
            s(&path),
            "--shard",
            &format!("{k}/2"),
            "--out",
            s(&dir.join(format!("s{k}"))),
            "--record",
            &extra,
        ]);
        assert_eq!(code, 0, "{err}");
    }
    let (code, _, err) =
        seismic(&["merge", s(&path), "--out", s(&dir.join("m")), s(&dir.join("s1")), s(&dir.join("s2"))]);
    assert_clean_failure(code, &err, &["another sweep", "--record files the shards were run with"]);
    let (code, _, err) = seismic(&[
        "merge",
        s(&path),
        "--out",
        s(&dir.join("m")),
        s(&dir.join("s1")),
        s(&dir.join("s2")),
        "--record",
        &extra,
    ]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn red_team_messages_name_the_key_in_one_line() {
    let manual = |body: &str| {
        format!("name = \"a\"\n[[absorbers]]\nkind = \"spring-mass\"\nfloor = 2\nmode = 2\n{body}\n[[records]]\nfile = \"kobe\"\n")
    };
    let cases = [
        (manual("mass_kg = 1e300"), vec!["mass_kg = 1e300 is above 10 times"]),
        (
            manual("mass_kg = 0.5\ntuning = \"manual\"\nstiffness_n_per_m = 700.0\ndamping_ns_per_m = 1e300"),
            vec!["damping_ns_per_m = 1e300 gives a damping ratio"],
        ),
        (
            "name = \"b\"\n[building]\nfloor_masses_kg = [1e300, 1e300]\n[[records]]\nfile = \"kobe\"\n".to_string(),
            vec!["[building]", "floor mass 1 = 1e300 kg is out of range"],
        ),
        ("name = \"c\"\n[[records]]\nfile = \"kobe\"\nscale = 1e200\n".to_string(), vec!["kobe", "above 1000 m/s2"]),
        (
            "name = \"d\"\n[design]\nfrf_max_hz = 1e300\n[[records]]\nfile = \"kobe\"\n".to_string(),
            vec!["frf_max_hz = 1e300 is above"],
        ),
    ];
    for (i, (scenario, expected)) in cases.into_iter().enumerate() {
        let dir = common::scratch(&format!("fc-rt-msg{i}"));
        let path = dir.join("m.toml");
        std::fs::write(&path, scenario).unwrap();
        let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("o"))]);
        assert_clean_failure(code, &err, &expected);
    }
    // `dt = 10 ms` is 0.01 s.
    let g = seismic::record::parse_record("% cm/s2, dt = 10 ms\n0\n1\n0\n", "r.txt", &Default::default()).unwrap();
    assert_eq!(g.dt_s(), 0.01);
    // A path with a line break still gives one line.
    let dir = common::scratch("fc-rt-newline");
    let odd = dir.join("two\nlines.toml");
    let (code, _, err) = seismic(&["run", s(&odd), "--out", s(&dir.join("o"))]);
    assert_clean_failure(code, &err, &["two\\nlines.toml", "cannot read"]);
}

/// A test's scratch folder, files and all, is gone when the test lets it go (the suite used to
/// leave every one of them in the system's temporary folder).
#[test]
fn scratch_folders_are_removed_when_the_test_ends() {
    let dir = common::scratch("removed");
    std::fs::create_dir_all(dir.join("out")).unwrap();
    std::fs::write(dir.join("out").join("x.csv"), "a\n").unwrap();
    let path = dir.to_path_buf();
    assert!(path.join("out").join("x.csv").exists());
    drop(dir);
    assert!(!path.exists(), "{} left behind", path.display());
}

#[test]
fn an_output_name_too_long_for_a_file_system_is_refused_and_the_folder_stays_usable() {
    // Before any file is staged or the commit record written, so the next run here is not
    // left to finish a commit it cannot.
    let dir = common::scratch("long-output-name");
    let out = dir.join("out");
    let mut folder = seismic::output::OutputDir::open(&out, &[]).unwrap();
    let long = format!("{}.csv", "x".repeat(300));
    let err = folder.commit("run", vec![(long, b"1\n".to_vec())]).unwrap_err().to_string();
    assert!(err.contains("the file name is 304 bytes, above the 255"), "{err}");
    drop(folder);
    let mut again = seismic::output::OutputDir::open(&out, &[]).unwrap();
    again.commit("run", vec![("a.csv".into(), b"1\n".to_vec())]).unwrap();
    assert_eq!(std::fs::read_to_string(out.join("a.csv")).unwrap(), "1\n");
}

#[test]
fn results_of_a_job_asked_to_stop_are_not_written() {
    // A GA stopped mid-way returns its best so far, a spectrum NaN periods: whatever a job
    // computed once Ctrl-C was asked for, the commit refuses it and the folder stays as it was.
    let dir = common::scratch("stopped-commit");
    let out = dir.join("out");
    let mut folder = seismic::output::OutputDir::open(&out, &[]).unwrap();
    seismic::interrupt::install(std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true)));
    let err = folder.commit("run", vec![("a.csv".into(), b"1\n".to_vec())]).unwrap_err();
    assert!(matches!(err, seismic::Error::Interrupted), "{err}");
    drop(folder);
    let left: Vec<_> = std::fs::read_dir(&out).map(|d| d.map(|e| e.unwrap().file_name()).collect()).unwrap_or_default();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn a_commit_left_that_cannot_be_finished_is_named_with_what_to_do() {
    // A record of an interrupted commit whose rename no file system takes (as a 270-byte scale
    // label once made): the next run says what stopped it and what to do, not only the OS error.
    let dir = common::scratch("unfinishable-commit");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join(".seismic-tmp-staged"), "1\n").unwrap();
    let record = serde_json::json!({
        "command": "sweep",
        "renames": [[".seismic-tmp-staged", format!("{}.csv", "x".repeat(300))]],
        "stale": [],
    });
    std::fs::write(out.join(".seismic-commit.json"), record.to_string()).unwrap();
    let err = seismic::output::OutputDir::open(&out, &[]).unwrap_err().to_string();
    assert!(err.contains(".seismic-commit.json"), "{err}");
    assert!(err.contains("stopped while writing its files") && err.contains("use another --out"), "{err}");
}
