//! Readers on every shipped record, checked against the sample counts and peak accelerations
//! that ground_motions/PROVENANCE.md gives, and on malformed input.

use seismic::record::{parse_record, AccelerationUnits, ReadOptions, RecordFormat, BUILT_IN, G_TO_M_S2};

fn read(file: &str, options: ReadOptions) -> seismic::record::GroundMotion {
    let text = std::fs::read_to_string(format!("ground_motions/{file}")).unwrap();
    parse_record(&text, file, &options).unwrap_or_else(|e| panic!("{e}"))
}

fn column(c: usize) -> ReadOptions {
    ReadOptions { column: Some(c), ..ReadOptions::default() }
}

/// (file, column, samples, dt, PGA as PROVENANCE.md prints it, its unit in m/s², printed digits).
const TABLE: [(&str, usize, usize, f64, f64, f64, f64); 15] = [
    ("RSN6_IMPVALL.I_I-ELC180.AT2", 1, 5372, 0.01, 0.2808, G_TO_M_S2, 1e-4),
    ("RSN6_IMPVALL.I_I-ELC270.AT2", 1, 5346, 0.01, 0.2107, G_TO_M_S2, 1e-4),
    ("elcentro_1940_ns_chopra.csv", 2, 1560, 0.02, 0.3188, G_TO_M_S2, 1e-4), // column 1 is its time
    ("kobe_1995_jma_ns_ew.txt", 1, 6000, 0.005, 825.0, 0.01, 1.0),
    ("kobe_1995_jma_ns_ew.txt", 2, 6000, 0.005, 619.0, 0.01, 1.0),
    ("benchmark_suite/sylmar.txt", 1, 6000, 0.005, 858.0, 0.01, 1.0),
    ("benchmark_suite/sylmar.txt", 2, 6000, 0.005, 593.0, 0.01, 1.0),
    ("benchmark_suite/rinaldi.txt", 1, 6000, 0.005, 824.0, 0.01, 1.0),
    ("benchmark_suite/rinaldi.txt", 2, 6000, 0.005, 467.0, 0.01, 1.0),
    ("benchmark_suite/imperial_valley_1979_elcentro.txt", 1, 6000, 0.005, 307.0, 0.01, 1.0),
    ("benchmark_suite/imperial_valley_1979_elcentro.txt", 2, 6000, 0.005, 211.0, 0.01, 1.0),
    ("benchmark_suite/jiji.txt", 1, 18000, 0.005, 502.0, 0.01, 1.0),
    ("benchmark_suite/jiji.txt", 2, 18000, 0.005, 362.0, 0.01, 1.0),
    // PROVENANCE.md prints 506; the file's largest |value| is 505.46643 (read independently with
    // `python3 -c "print(max(abs(float(l.split()[0])) for l in open(F) if l[0] != '%'))"`).
    ("benchmark_suite/erzincan_1992.txt", 1, 4260, 0.005, 505.47, 0.01, 0.01),
    ("benchmark_suite/erzincan_1992.txt", 2, 4260, 0.005, 486.0, 0.01, 1.0),
];

#[test]
fn every_shipped_record_matches_its_provenance() {
    for (file, col, samples, dt, pga, unit, digit) in TABLE {
        let g = read(file, column(col));
        assert_eq!(g.samples_m_s2().len(), samples, "{file} column {col}");
        assert!((g.dt_s() - dt).abs() < 1e-12, "{file}: dt {}", g.dt_s());
        let printed = g.pga_m_s2() / unit;
        assert!((printed - pga).abs() <= 0.5 * digit + 1e-9, "{file} column {col}: PGA {printed} vs {pga}");
    }
}

#[test]
fn newhall_needs_units_and_dt_and_reads_with_them() {
    let text = std::fs::read_to_string("ground_motions/benchmark_suite/newhall.txt").unwrap();
    let err = parse_record(&text, "newhall.txt", &ReadOptions::default()).unwrap_err().to_string();
    assert!(err.contains("newhall.txt") && err.contains("units"), "{err}");
    let units_only = ReadOptions { units: Some(AccelerationUnits::CentimetresPerSecond2), ..ReadOptions::default() };
    let err = parse_record(&text, "newhall.txt", &units_only).unwrap_err().to_string();
    assert!(err.contains("dt_s"), "{err}");
    for (col, pga) in [(1, 722.0), (2, 643.0)] {
        let o = ReadOptions {
            column: Some(col),
            units: Some(AccelerationUnits::CentimetresPerSecond2),
            dt_s: Some(0.005),
            ..ReadOptions::default()
        };
        let g = parse_record(&text, "newhall.txt", &o).unwrap();
        assert_eq!(g.samples_m_s2().len(), 6000);
        assert!((g.pga_m_s2() / 0.01 - pga).abs() <= 0.5, "column {col}: {}", g.pga_m_s2());
    }
}

#[test]
fn built_in_records_are_the_shipped_files() {
    for b in BUILT_IN {
        let shipped = std::fs::read_to_string(format!("ground_motions/{}", b.file)).unwrap();
        assert_eq!(b.text, shipped, "{}", b.name);
    }
}

#[test]
fn interpolation_is_linear_between_samples() {
    let g = seismic::record::GroundMotion::new("t", 0.01, vec![0.0, 1.0, -1.0]).unwrap();
    assert_eq!(g.at(0.005), 0.5);
    let steps: Vec<f64> = g.steps(4).collect();
    assert_eq!(steps, vec![0.0, 0.25, 0.5, 0.75, 1.0, 0.5, 0.0, -0.5, -1.0]);
}

fn parse_err(text: &str, options: &ReadOptions) -> String {
    parse_record(text, "bad.txt", options).unwrap_err().to_string()
}

#[test]
fn malformed_records_are_clear_errors() {
    let at2_header = "PEER NGA STRONG MOTION DATABASE RECORD\nX\nACCELERATION TIME SERIES IN UNITS OF G\n";
    let cases: Vec<(String, ReadOptions, &str)> = vec![
        (
            format!("{at2_header}NPTS=   4, DT=   .0100 SEC,\n 0.1 0.2 0.3\n"),
            ReadOptions::default(),
            "NPTS = 4 but the file holds 3",
        ),
        (
            format!("{at2_header}NPTS=   3, DT=   0 SEC,\n 0.1 0.2 0.3\n"),
            ReadOptions::default(),
            "dt = 0 s must be positive",
        ),
        (
            format!("{at2_header}NPTS=   3, DT=   .01 SEC,\n 0.1 abc 0.3\n"),
            ReadOptions::default(),
            "line 5: \"abc\" is not a number",
        ),
        (
            format!("{at2_header}NPTS=   3, DT=   .01 SEC,\n 0.1 NaN 0.3\n"),
            ReadOptions::default(),
            "not a finite number",
        ),
        (format!("{at2_header}NPTS=   x, DT=   .01 SEC,\n"), ReadOptions::default(), "cannot read NPTS and DT"),
        // Found by the fuzzer (fuzz/, target at2): an absurd NPTS once overflowed an allocation.
        (
            format!("{at2_header}NPTS= 18446744073709551615, DT=1 .1\n"),
            ReadOptions::default(),
            "line 4: NPTS = 18446744073709551615 is beyond the 50000000-sample limit",
        ),
        (
            "% Acc. in cm/sec^2 and dt=0.005 sec.\n1 2\n3 inf\n".into(),
            column(2),
            "line 3: \"inf\" is not a finite number",
        ),
        ("".into(), ReadOptions::default(), "no samples"),
        ("% only a comment\n".into(), ReadOptions::default(), "no samples"),
        ("% Acc. in cm/sec^2 and dt=0.005 sec.\n1 2\n3 4\n".into(), column(3), "line 2: no column 3"),
        ("% Acc. in cm/sec^2 and dt=0.005 sec.\n1 2\n".into(), ReadOptions::default(), "needs at least 2"),
        ("% dt=0.005 sec.\n1\n2\n".into(), ReadOptions::default(), "does not state its units"),
        ("% Acc. in cm/sec^2\n1\n2\n".into(), ReadOptions::default(), "does not state its sample step"),
        (
            "% Acc. in cm/sec^2 and dt=0.005 sec.\n1\n2\n".into(),
            ReadOptions { dt_s: Some(0.01), ..ReadOptions::default() },
            "the scenario gives dt = 0.01 but the file says 0.005",
        ),
        (
            "% Acc. in cm/sec^2 and dt=0.005 sec.\n1\n2\n".into(),
            ReadOptions { units: Some(AccelerationUnits::G), ..ReadOptions::default() },
            "the scenario gives units = \"g\" but the file says \"cm/s2\"",
        ),
        ("time,acc (g)\n0,0\n0.02,0.1\n0.05,0.2\n".into(), ReadOptions::default(), "not evenly spaced at row 3"),
        ("time,acc (g)\n0,0\n0,0.1\n".into(), ReadOptions::default(), "does not increase"),
        (
            "% Acc. in cm/sec^2 and dt=0.005 sec.\n0,5\n1,25\n".into(),
            ReadOptions::default(),
            "line 2: \"0,5\" holds a comma: decimal commas are not read",
        ),
        ("% Acc. in cm/sec^2 and dt=0.005 sec.\n0,5;1,2\n".into(), column(2), "holds a comma"),
    ];
    for (text, options, expected) in cases {
        let err = parse_err(&text, &options);
        assert!(err.starts_with("bad.txt: "), "{err}");
        assert!(err.contains(expected), "expected {expected:?} in {err:?}");
        assert!(!err.contains('\n'), "one line: {err:?}");
    }
}

#[test]
fn readers_cope_with_real_world_layouts() {
    // CRLF, a byte-order mark, tabs, a padded last AT2 line, and the older AT2 `n dt` form.
    let at2 = "\u{feff}PEER\r\nX\r\nUNITS OF G\r\n3   0.02   NPTS, DT\r\n 0.1\t0.2\r\n 0.3          \r\n";
    let g = parse_record(at2, "old.at2", &ReadOptions::default()).unwrap();
    assert_eq!(g.samples_m_s2().len(), 3);
    assert_eq!(g.dt_s(), 0.02);
    assert!((g.samples_m_s2()[2] - 0.3 * G_TO_M_S2).abs() < 1e-12);
    let cols = "# units m/s^2, dt = 0.01 s\r\n1\t2\r\n3\t4\r\n";
    let g = parse_record(
        cols,
        "cols.txt",
        &ReadOptions { column: Some(2), format: RecordFormat::named("columns").unwrap(), ..ReadOptions::default() },
    )
    .unwrap();
    assert_eq!(g.samples_m_s2(), &[2.0, 4.0]);
    assert_eq!(g.dt_s(), 0.01);
}
