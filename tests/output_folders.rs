//! Output folders hold one run's complete set or the previous one, never a mix: one-set
//! commits, locks, planted links, resume journals, shard fingerprints, commands sharing a
//! folder, and results of a stopped job never written. Each test drives the `seismic` binary as
//! a user would, or the library where the hole is inside it.

mod common;

use std::process::{Command, Stdio};

use common::cli::{assert_clean_failure, files_in, s, seismic, setup, PAPER, QUAKE, RECORD};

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
            peak_ductility: None,
            peak_ductility_uncontrolled: None,
            residual_drift_m: None,
            residual_drift_uncontrolled_m: None,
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
