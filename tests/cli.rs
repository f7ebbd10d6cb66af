//! The `seismic` binary: the documented run, its outputs, and bad input (one-line error naming
//! the file and the problem, non-zero exit, no panic, nothing written).

mod common;

use common::cli::seismic;

use std::path::Path;

#[test]
fn run_writes_summary_and_histories() {
    let dir = common::scratch("run");
    let out = dir.join("out");
    let (code, stdout, stderr) = seismic(&["run", "scenarios/kobe.toml", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("J1") && stdout.contains("kobe"), "{stdout}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in ["scenario", "frequencies_hz", "equivalent_masses_kg", "absorbers", "records"] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    let pendulum = &summary["absorbers"][0];
    assert_eq!(pendulum["kind"], "pendulum");
    for key in ["floor", "mass_kg", "frequency_ratio", "damping_ratio", "length_m", "damping_nms"] {
        assert!(pendulum.get(key).is_some(), "pendulum lacks {key}");
    }
    let spring = &summary["absorbers"][1];
    assert_eq!(spring["kind"], "spring-mass");
    for key in ["stiffness_n_per_m", "damping_ns_per_m"] {
        assert!(spring.get(key).is_some(), "spring-mass lacks {key}");
    }
    let rec = &summary["records"][0];
    for key in [
        "name",
        "scale",
        "pga_m_s2",
        "J1",
        "peak_x2_m",
        "peak_x2_uncontrolled_m",
        "max_pendulum_angle_deg",
        "energy_balance_error",
    ] {
        assert!(rec.get(key).is_some(), "record lacks {key}");
    }
    let j1 = rec["J1"].as_f64().unwrap();
    let ratio = rec["peak_x2_m"].as_f64().unwrap() / rec["peak_x2_uncontrolled_m"].as_f64().unwrap();
    assert!((j1 - ratio).abs() < 1e-12);
    let csv = std::fs::read_to_string(out.join("kobe.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert_eq!(header, "time_s,ground_acc_m_s2,x1_m,x2_m,absorber1_theta_rad,absorber2_x_m,x2_uncontrolled_m,x2_normalised,x2_uncontrolled_normalised,a1_abs_m_s2,a2_abs_m_s2");
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 6000);
    // The normalised columns are x2 over the uncontrolled peak, and the uncontrolled one peaks at 1.
    let peak_unc = rows.iter().map(|r| r[6].abs()).fold(0.0, f64::max);
    let peak_norm = rows.iter().map(|r| r[8].abs()).fold(0.0, f64::max);
    assert!((peak_norm - 1.0).abs() < 1e-3, "{peak_norm}");
    assert!(rows.iter().all(|r| (r[7] - r[3] / rec["peak_x2_uncontrolled_m"].as_f64().unwrap()).abs() < 1e-5));
    assert!(peak_unc <= rec["peak_x2_uncontrolled_m"].as_f64().unwrap() * (1.0 + 1e-6));
    // Nothing half-written is left behind: the one hidden file is the run's manifest.
    let hidden: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert_eq!(hidden, vec![".seismic-run.manifest.json".to_string()]);
}

#[test]
fn shipped_scenarios_run() {
    for name in ["elcentro", "manual"] {
        let dir = common::scratch(name);
        let (code, _, stderr) =
            seismic(&["run", &format!("scenarios/{name}.toml"), "--out", dir.join("o").to_str().unwrap()]);
        assert_eq!(code, 0, "{name}: {stderr}");
    }
}

#[test]
fn design_and_frf_write_their_tables_and_plots() {
    let dir = common::scratch("design");
    let out = dir.join("o");
    let (code, stdout, stderr) = seismic(&["design", "scenarios/elcentro.toml", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("paper-ga") && stdout.contains("optimal"), "{stdout}");
    let design: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("design.json")).unwrap()).unwrap();
    for m in design["methods"].as_array().unwrap() {
        for key in [
            "method",
            "f1",
            "zeta1",
            "length_m",
            "damping_nms",
            "f2",
            "zeta2",
            "stiffness_n_per_m",
            "damping_ns_per_m",
            "cost",
        ] {
            assert!(m.get(key).is_some(), "{} lacks {key}", m["method"]);
        }
    }
    let csv = std::fs::read_to_string(out.join("design.csv")).unwrap();
    assert!(csv.starts_with("parameter,unit,fixed-points,"), "{csv}");
    assert!(std::fs::read_to_string(out.join("ga_history.csv")).unwrap().starts_with("generation,best_cost,mean_cost"));
    let (code, _, stderr) = seismic(&["frf", "scenarios/elcentro.toml", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    for f in ["frf.csv", "frf.svg", "frf_mu1_fixed-points.svg", "frf_mu2_ga.csv", "ga_history_mu1.svg"] {
        let text = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(!text.is_empty(), "{f}");
    }
    let frf = std::fs::read_to_string(out.join("frf.csv")).unwrap();
    assert!(frf.starts_with("frequency_hz,bare_building,fixed-points,"), "{}", &frf[..80]);
    assert_eq!(frf.lines().count(), 1002);
}

const GOOD: &str = r#"
name = "bad"
[[absorbers]]
kind = "pendulum"
floor = 2
mode = 1
mass_ratio = 0.12
[[records]]
name = "r"
file = "record.txt"
"#;

const RECORD: &str = "% Acc. in cm/sec^2 and dt=0.005 sec.\n0\n1\n-2\n1\n0\n";

fn expect_failure(label: &str, scenario: &str, record: &str, expected: &[&str]) {
    for command in ["run", "design"] {
        expect_failure_of(command, label, scenario, record, expected);
    }
}

fn expect_failure_of(command: &str, label: &str, scenario: &str, record: &str, expected: &[&str]) {
    let dir = common::scratch(&format!("{command}-{label}"));
    let path = dir.join("scenario.toml");
    std::fs::write(&path, scenario).unwrap();
    std::fs::write(dir.join("record.txt"), record).unwrap();
    let out = dir.join("out");
    let (code, stdout, stderr) = seismic(&[command, path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_ne!(code, 0, "{command} {label}: exit status 0\n{stdout}");
    assert!(!stderr.contains("panicked"), "{label}: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{label}: not one line: {stderr}");
    for e in expected {
        assert!(stderr.contains(e), "{label}: expected {e:?} in {stderr:?}");
    }
    assert!(!Path::new(&out).exists(), "{label}: output written");
}

#[test]
fn the_good_case_runs() {
    let dir = common::scratch("good");
    std::fs::write(dir.join("scenario.toml"), GOOD).unwrap();
    std::fs::write(dir.join("record.txt"), RECORD).unwrap();
    let (code, _, stderr) =
        seismic(&["run", dir.join("scenario.toml").to_str().unwrap(), "--out", dir.join("out").to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
}

#[test]
fn bad_scenarios_fail_cleanly() {
    let cases: Vec<(&str, String, &str, Vec<&str>)> = vec![
        ("toml", GOOD.replace("floor = 2", "floor = = 2"), RECORD, vec!["scenario.toml", "line 5, column"]),
        (
            "unknown-key",
            GOOD.replace("file = ", "colum = 1\nfile = "),
            RECORD,
            vec!["scenario.toml", "unknown field `colum`"],
        ),
        (
            "unknown-kind",
            GOOD.replace("\"pendulum\"", "\"pendulm\""),
            RECORD,
            vec!["kind = \"pendulm\" is not a device kind: expected one of `pendulum`"],
        ),
        ("missing-file", GOOD.replace("record.txt", "nowhere.txt"), RECORD, vec!["nowhere.txt", "cannot read"]),
        (
            "npts",
            GOOD.into(),
            "PEER\nX\nUNITS OF G\nNPTS= 9, DT= .01 SEC\n1 2 3\n",
            vec!["record.txt", "NPTS = 9 but the file holds 3"],
        ),
        (
            "non-numeric",
            GOOD.into(),
            "% Acc. in cm/sec^2 and dt=0.005 sec.\n0\n1.5\nx\n",
            vec!["record.txt", "line 4", "\"x\" is not a number"],
        ),
        (
            "non-finite",
            GOOD.into(),
            "% Acc. in cm/sec^2 and dt=0.005 sec.\n0\nnan\n",
            vec!["record.txt", "not a finite number"],
        ),
        (
            "dt-zero",
            GOOD.replace("file = \"record.txt\"", "file = \"record.txt\"\ndt_s = 0"),
            "% cm/s2\n0\n1\n",
            vec!["dt_s = 0 must be positive"],
        ),
        (
            "mass",
            format!("{GOOD}\n[building]\nfloor_masses_kg = [3.0, -1.0]\n"),
            RECORD,
            vec!["[building]", "floor mass 2 = -1 kg"],
        ),
        (
            "stiffness",
            format!("{GOOD}\n[building]\nstorey_stiffness_n_per_m = [1000.0, 0.0]\n"),
            RECORD,
            vec!["storey stiffness 2 = 0 N/m"],
        ),
        (
            "mass-ratio",
            GOOD.replace("mass_ratio = 0.12", "mass_ratio = 0.0"),
            RECORD,
            vec!["[[absorbers]] #1", "mass_ratio = 0 must be positive"],
        ),
        ("floor", GOOD.replace("floor = 2", "floor = 3"), RECORD, vec!["floor = 3 does not exist"]),
        ("mode", GOOD.replace("mode = 1", "mode = 5"), RECORD, vec!["mode = 5 does not exist"]),
        (
            "manual-missing",
            GOOD.replace("mass_ratio = 0.12", "mass_kg = 0.5\ntuning = \"manual\"\nlength_m = 0.06"),
            RECORD,
            vec!["needs damping_nms"],
        ),
        (
            "wrong-key",
            GOOD.replace("mass_ratio = 0.12", "mass_ratio = 0.12\nstiffness_n_per_m = 5.0"),
            RECORD,
            vec!["stiffness_n_per_m does not apply to a pendulum"],
        ),
        ("beta", format!("{GOOD}\n[analysis]\nbeta = 0.0\n"), RECORD, vec!["[analysis] beta = 0"]),
        (
            "exact-nonlinear",
            format!("{GOOD}\n[analysis]\nintegrator = \"exact\"\n"),
            RECORD,
            vec!["linear models only"],
        ),
        (
            "no-records",
            GOOD[..GOOD.find("[[records]]").unwrap()].to_string(),
            RECORD,
            vec!["no [[records]]: give at least one ground motion"],
        ),
        ("units", GOOD.into(), "% dt=0.005\n0\n1\n", vec!["does not state its units"]),
        (
            "bounds",
            format!("{GOOD}\n[design]\nfrequency_ratio_bounds = [1.0, 0.5]\n"),
            RECORD,
            vec!["[design] frequency_ratio_bounds = [1, 0.5]"],
        ),
        (
            "damping-bounds",
            format!("{GOOD}\n[design]\ndamping_ratio_bounds = [0.3, 0.2]\n"),
            RECORD,
            vec!["damping_ratio_bounds"],
        ),
        ("population", format!("{GOOD}\n[design]\npopulation = 1\n"), RECORD, vec!["[design] population = 1"]),
        ("mutation", format!("{GOOD}\n[design]\nmutation_rate = 1.5\n"), RECORD, vec!["[design] mutation_rate = 1.5"]),
        (
            "empty-band",
            format!("{GOOD}\n[design]\nbands_hz = [[5.0, 5.0]]\n"),
            RECORD,
            vec!["[design] bands_hz[0] = [5, 5]"],
        ),
        ("no-band", format!("{GOOD}\n[design]\nbands_hz = []\n"), RECORD, vec!["bands_hz is empty"]),
        ("weights", format!("{GOOD}\n[design]\nweights = [1.0]\n"), RECORD, vec!["weights has 1 entries for 2 bands"]),
        (
            "band-nyquist",
            format!("{GOOD}\n[design]\nbands_hz = [[0.0, 150.0]]\nweights = [1.0]\n"),
            RECORD,
            vec!["bands_hz reaches 150 Hz, beyond the 100 Hz Nyquist frequency"],
        ),
        (
            "long-pendulum",
            GOOD.replace(
                "mass_ratio = 0.12",
                "mass_kg = 0.5\ntuning = \"manual\"\nlength_m = 1000.0\ndamping_nms = 0.01",
            ),
            RECORD,
            vec!["pendulum length 1000 m is longer than anything physical"],
        ),
        (
            "negative-stiffness",
            GOOD.replace("\"pendulum\"", "\"spring-mass\"").replace(
                "mass_ratio = 0.12",
                "mass_kg = 0.5\ntuning = \"manual\"\nstiffness_n_per_m = -700.0\ndamping_ns_per_m = 5.0",
            ),
            RECORD,
            vec!["stiffness_n_per_m = -700 must be positive"],
        ),
        (
            "zero-mass",
            GOOD.replace(
                "mass_ratio = 0.12",
                "mass_kg = 0.0\ntuning = \"manual\"\nlength_m = 0.06\ndamping_nms = 0.01",
            ),
            RECORD,
            vec!["mass_kg = 0 must be positive"],
        ),
        ("method", format!("{GOOD}\n[design]\nmethods = [\"genetic\"]\n"), RECORD, vec!["unknown variant `genetic`"]),
    ];
    for (label, scenario, record, expected) in cases {
        expect_failure(label, &scenario, record, &expected);
    }
}

#[test]
fn a_missing_scenario_file_is_an_error() {
    let (code, _, stderr) = seismic(&["run", "no/such/scenario.toml"]);
    assert_ne!(code, 0);
    assert!(stderr.contains("no/such/scenario.toml") && stderr.contains("cannot read"), "{stderr}");
}
