//! How far each number can be trusted: the step-error estimate against Dop853 on a lightly
//! damped building, ill-conditioning and plausibility warnings (in summary.json, on stderr and
//! in sweep rows), validate's exit status, thread-count independence and numbers without float
//! noise. Expected values come from a closed form or a second integrator, never from the code
//! under test.

mod common;

use std::path::Path;

use common::cli::{assert_clean_failure, s, seismic, setup, PAPER, QUAKE};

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

#[test]
fn red_team_an_unmet_accuracy_on_a_regular_case_is_a_step_error_not_chaos() {
    let dir = common::scratch("fc-rt-accuracy");
    let path = dir.join("w.toml");
    std::fs::write(&path, format!("{ONE_STOREY}[analysis]\naccuracy = 1e-6\n")).unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("o"))]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("step error: the estimated error") && !err.contains("ill-conditioned"), "{err}");
}
