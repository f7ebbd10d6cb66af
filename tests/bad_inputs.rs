//! The corpus of malformed and awkward real-world record files in tests/data: each bad one
//! gives its exact one-line error, each awkward-but-valid one reads; a huge record is read or
//! refused by size without exhausting memory.

mod common;

use std::path::Path;

use seismic::app;
use seismic::scenario::Scenario;

/// Loads `file` (relative to tests/data) as the record of a minimal scenario.
fn load(file: &str, extra: &str) -> Result<Vec<seismic::record::GroundMotion>, String> {
    let toml = format!("name = \"corpus\"\n[[records]]\nname = \"r\"\nfile = \"{file}\"\n{extra}\n");
    let s = Scenario::parse(&toml, Path::new("tests/data/scenario.toml")).map_err(|e| e.to_string())?;
    app::load_records(&s).map_err(|e| e.to_string())
}

#[test]
fn every_bad_file_gives_its_exact_error() {
    let cases = [
        ("bad/truncated.AT2", "", "tests/data/bad/truncated.AT2: the header says NPTS = 5372 but the file holds 100 samples"),
        ("bad/wrong_npts.AT2", "", "tests/data/bad/wrong_npts.AT2: the header says NPTS = 12 but the file holds 10 samples"),
        ("bad/header_only.AT2", "", "tests/data/bad/header_only.AT2: the header says NPTS = 5372 but the file holds 0 samples"),
        ("bad/npts_text.AT2", "", "tests/data/bad/npts_text.AT2: line 4: cannot read NPTS and DT from \"NPTS=  many, DT=   .0100 SEC,\""),
        ("bad/empty.txt", "units = \"g\"\ndt_s = 0.01", "tests/data/bad/empty.txt: no samples in the file"),
        ("bad/junk.bin", "", "tests/data/bad/junk.bin: is not a text file (not valid UTF-8)"),
        (
            "bad/decimal_comma.txt",
            "",
            "tests/data/bad/decimal_comma.txt: line 2: \"0,0\" holds a comma: decimal commas are not read (write 0.5, not 0,5), and comma-separated columns need a header line naming them",
        ),
        ("bad/not_a_number.txt", "", "tests/data/bad/not_a_number.txt: line 4: \"-1.12e\" is not a number"),
        ("bad/infinite.txt", "", "tests/data/bad/infinite.txt: line 3: \"inf\" is not a finite number"),
        ("bad/no_units.txt", "dt_s = 0.01", "tests/data/bad/no_units.txt: the file does not state its units: give units = \"g\" | \"m/s2\" | \"cm/s2\""),
        ("bad/uneven_time.csv", "", "tests/data/bad/uneven_time.csv: the time column is not evenly spaced at row 3 (0.05 s after 0.02 s; the first step is 0.02 s)"),
        ("bad/missing.txt", "", "tests/data/bad/missing.txt: cannot read: No such file or directory (os error 2)"),
    ];
    for (file, extra, expected) in cases {
        let err = load(file, extra).unwrap_err();
        assert_eq!(err, expected, "{file}");
    }
}

#[test]
fn awkward_but_valid_files_read() {
    // CRLF line ends, a UTF-8 byte-order mark before a CSV header, tab separators.
    let crlf = load("good/crlf.txt", "").unwrap().remove(0);
    let tabs = load("good/tabs.txt", "").unwrap().remove(0);
    assert_eq!(crlf.samples_m_s2().len(), 200);
    assert_eq!(crlf.samples_m_s2(), tabs.samples_m_s2());
    assert_eq!(crlf.dt_s(), 0.005);
    let bom = load("good/bom.csv", "").unwrap().remove(0);
    assert_eq!(bom.dt_s(), 0.02);
    assert!((bom.samples_m_s2()[1] - 0.0063 * seismic::record::G_TO_M_S2).abs() < 1e-12);
}

#[test]
fn a_million_sample_record_reads() {
    let dir = common::scratch("million");
    let path = dir.join("million.txt");
    let mut text = String::from("% Acc. in cm/sec^2 and dt=0.005 sec.\n");
    for i in 0..1_000_000u32 {
        text.push_str(&format!("{:.3}\n", (f64::from(i) * 0.01).sin()));
    }
    std::fs::write(&path, text).unwrap();
    let g = load(path.to_str().unwrap(), "").unwrap().remove(0);
    assert_eq!(g.samples_m_s2().len(), 1_000_000);
    assert!((g.duration_s() - 4999.995).abs() < 1e-6);
}

#[test]
fn a_record_past_the_size_limit_is_refused_unread() {
    let dir = common::scratch("huge");
    let path = dir.join("huge.txt");
    let f = std::fs::File::create(&path).unwrap();
    f.set_len(seismic::input::MAX_INPUT_BYTES + 1).unwrap(); // sparse: nothing is written
    let err = load(path.to_str().unwrap(), "").unwrap_err();
    assert!(err.ends_with("the file is 256 MiB or more, above the 256 MiB limit for an input file"), "{err}");
    let _ = std::fs::remove_file(&path);
}

/// A string value holding a line break (TOML's `\n`), in every key that takes a name, a kind
/// or a choice, gives a one-line error (the fuzzer's first scenario find: an unknown kind was
/// echoed raw).
#[test]
fn a_value_holding_a_line_break_gives_a_one_line_error() {
    let good = "name = \"s\"\n[[absorbers]]\nkind = \"pendulum\"\nfloor = 2\nmode = 1\nmass_ratio = 0.12\ntuning = \"fixed-points\"\n[[records]]\nname = \"kobe\"\nfile = \"kobe\"\n[analysis]\nequations = \"nonlinear\"\nintegrator = \"newmark\"\n";
    Scenario::parse(good, Path::new("s.toml")).unwrap();
    // (A file path may hold a line break: the command line and the Python module print such
    // messages on one line themselves.)
    let keys = [
        "name = \"s",
        "kind = \"pendulum",
        "tuning = \"fixed-points",
        "name = \"kobe",
        "equations = \"nonlinear",
        "integrator = \"newmark",
    ];
    let one_line = |bad: &str, what: &str| {
        let err = Scenario::parse(bad, Path::new("s.toml")).map(|_| ()).expect_err(what).to_string();
        assert!(!err.contains(['\n', '\r']), "{what}: {err:?}");
    };
    for key in keys {
        for brk in ["\\n", "\\r"] {
            let bad = good.replacen(key, &format!("{key}{brk}x"), 1);
            assert_ne!(bad, good, "{key}");
            one_line(&bad, key);
        }
    }
    // A key no kind has, holding a string with a line break, or named with one.
    let absorber = "mass_ratio = 0.12\n";
    for extra in ["note = \"a\\nb\"\n", "\"a\\nb\" = 1\n", "\"a\\rb\" = 1\n"] {
        one_line(&good.replacen(absorber, &format!("{absorber}{extra}"), 1), extra);
    }
}
