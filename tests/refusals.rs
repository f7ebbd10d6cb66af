//! Bad input is refused before any work, with a one-line error naming the file, key or line
//! and a non-zero exit: absurd sizes and work, bad ranges and absorbers, special files, records
//! without motion, bad names, and the wrong answers a red team found. Expected values come from
//! the input itself, never from the code under test.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

use common::cli::{assert_clean_failure, s, seismic, seismic_within, setup, PAPER, QUAKE, RECORD};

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
    // Only the table's header names the designs (the scratch folder's random name may hold any letters).
    let header = stdout.lines().find(|l| l.trim_start().starts_with("parameter")).expect("a design table");
    assert!(header.contains("optimal"), "{stdout}");
    assert!(!header.contains("paper-ga"), "{stdout}");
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
