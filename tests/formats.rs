//! Ground motions as the agencies write them (issue 9 §1-2): every real file in
//! tests/data/formats (from the agencies, via USGS gmprocess's test data; see its PROVENANCE.md)
//! reads with its samples, step and stated peak — the expected figures are those of
//! PROVENANCE.md, read by an independent reader — and every way a file used to be misread
//! silently is now an error naming the file and the line.

mod common;

use std::path::Path;

use seismic::record::{parse_record, ReadOptions, G_TO_M_S2};
use seismic::scenario::Scenario;

/// Loads `file` (relative to tests/data) as the record of a minimal scenario.
fn load(file: &str, extra: &str) -> Result<seismic::record::GroundMotion, String> {
    let toml = format!("name = \"formats\"\n[[records]]\nname = \"r\"\nfile = \"{file}\"\n{extra}\n");
    let s = Scenario::parse(&toml, Path::new("tests/data/scenario.toml")).map_err(|e| e.to_string())?;
    seismic::app::load_records(&s).map(|mut v| v.remove(0)).map_err(|e| e.to_string())
}

fn parse(text: &str) -> Result<seismic::record::GroundMotion, String> {
    parse_record(text, "f.txt", &ReadOptions::default()).map_err(|e| e.to_string())
}

#[test]
fn every_agency_file_reads_with_its_stated_peak() {
    // (file, format, samples, step s, peak in the file's units, units, station, component)
    let cases = [
        ("knet/AOM0011801241951.NS", "K-NET", 10200, 0.01, 4.954, "cm/s2", "AOM001", "N-S"),
        ("knet/AOM0011801241951.EW", "K-NET", 10200, 0.01, 4.078, "cm/s2", "AOM001", "E-W"),
        ("knet/AOM0011801241951.UD", "K-NET", 10200, 0.01, 2.240, "cm/s2", "AOM001", "U-D"),
        ("kiknet/NGNH311106302345.NS2", "KiK-net", 12000, 0.01, 0.618, "cm/s2", "NGNH31", "4"),
        ("kiknet/NGNH311106302345.EW2", "KiK-net", 12000, 0.01, 0.708, "cm/s2", "NGNH31", "5"),
        ("esm/HI.ARS1..HNE.D.20190728.160908.C.ACC.ASC", "ESM", 19128, 0.005, 0.300022, "cm/s2", "ARS1", "HNE"),
        ("esm/HI.ARS1..HNN.D.20190728.160908.C.ACC.ASC", "ESM", 19128, 0.005, 0.359017, "cm/s2", "ARS1", "HNN"),
        (
            "cosmos/us1000hyfh_akbmrp_AKBMR--n.1000hyfh.BNZ.--.acc.V2c",
            "COSMOS V2",
            42000,
            0.005,
            6.852,
            "cm/s2",
            "AK-BMR",
            "",
        ),
        ("cosmos/Cosmos12TimeSeriesTest.v1", "COSMOS V2", 7000, 0.01, 161.962, "cm/s2", "CE-J2236", "340 deg"),
    ];
    for (file, format, samples, dt, peak, units, station, component) in cases {
        let g = load(&format!("formats/{file}"), "").unwrap_or_else(|e| panic!("{file}: {e}"));
        let m = g.meta();
        println!(
            "{file}: {} {} samples, dt {} s, PGA {:.6} {units} ({:.6e} m/s2), stated {:?}",
            m.format,
            g.samples_m_s2().len(),
            g.dt_s(),
            g.pga_m_s2() / 0.01,
            g.pga_m_s2(),
            m.stated_peak
        );
        assert_eq!(m.format, format, "{file}");
        assert_eq!(g.samples_m_s2().len(), samples, "{file}");
        assert!((g.dt_s() - dt).abs() < 1e-12, "{file}: dt {}", g.dt_s());
        let decimals = format!("{peak}").split('.').nth(1).map_or(0, str::len).max(3);
        let read = g.pga_m_s2() / 0.01; // cm/s², the unit every one of these files is in
        assert!((read - peak).abs() <= 0.5 * 10f64.powi(-(decimals as i32)) + 1e-9, "{file}: {read} vs {peak}");
        assert_eq!(m.units, units);
        assert_eq!(m.station.as_deref(), Some(station), "{file}");
        if !component.is_empty() {
            assert_eq!(m.component.as_deref(), Some(component), "{file}");
        }
        assert!(m.stated_peak.is_some(), "{file}: the stated peak is kept");
    }
    // PEER NGA-West2 AT2 in g: no stated peak; the largest sample, read by hand from the file.
    let g = load("formats/peer/RSN763_LOMAP_GIL067.AT2", "").unwrap();
    assert_eq!(g.samples_m_s2().len(), 7999);
    assert_eq!(g.dt_s(), 0.005);
    assert_eq!(g.meta().format, "PEER AT2");
    let text = std::fs::read_to_string("tests/data/formats/peer/RSN763_LOMAP_GIL067.AT2").unwrap();
    let largest = text
        .lines()
        .skip(4)
        .flat_map(str::split_whitespace)
        .map(|t| t.parse::<f64>().unwrap().abs())
        .fold(0.0, f64::max);
    assert!((g.pga_m_s2() - largest * G_TO_M_S2).abs() < 1e-12);
}

#[test]
fn a_file_whose_samples_disagree_with_its_stated_peak_is_refused() {
    let dir = common::scratch("formats");
    let knet = std::fs::read_to_string("tests/data/formats/knet/AOM0011801241951.NS").unwrap();
    let bad = dir.join("AOM.NS");
    std::fs::write(&bad, knet.replace("Max. Acc. (gal)   4.954", "Max. Acc. (gal)   49.54")).unwrap();
    let err = load(bad.to_str().unwrap(), "").unwrap_err();
    assert!(err.contains("line 15: the file states a peak of 49.54 gal but its samples peak at 4.954"), "{err}");
    let esm = std::fs::read_to_string("tests/data/formats/esm/HI.ARS1..HNE.D.20190728.160908.C.ACC.ASC").unwrap();
    let bad = dir.join("bad.ASC");
    std::fs::write(&bad, esm.replace("PGA_CM/S^2: 0.300022", "PGA_CM/S^2: 0.400022")).unwrap();
    assert!(load(bad.to_str().unwrap(), "").unwrap_err().contains("states a peak of 0.400022 cm/s2"));
    let v1 = std::fs::read_to_string("tests/data/formats/cosmos/Cosmos12TimeSeriesTest.v1").unwrap();
    let bad = dir.join("bad.v1");
    std::fs::write(&bad, v1.replace("Max =  -161.962", "Max =  -16.962")).unwrap();
    assert!(load(bad.to_str().unwrap(), "").unwrap_err().contains("line 11: the file states a peak of -16.962 cm/s2"));
    std::fs::write(&bad, esm.replace("DATA_TYPE: ACCELERATION", "DATA_TYPE: VELOCITY")).unwrap();
    assert!(load(bad.to_str().unwrap(), "")
        .unwrap_err()
        .contains("DATA_TYPE: VELOCITY: seismic reads accelerations only"));
    std::fs::write(&bad, v1.replace("acceleration pts", "velocity     pts")).unwrap();
    assert!(load(bad.to_str().unwrap(), "").unwrap_err().contains("not an acceleration series"));
}

const AT2_BODY: &str = "NPTS=      4, DT=   .0100 SEC\n 0.0 0.1 -0.2 0.0\n";

fn at2(units_line: &str) -> String {
    format!("PEER NGA STRONG MOTION DATABASE RECORD\nSomewhere, 1999\n{units_line}\n{AT2_BODY}")
}

#[test]
fn every_spelling_of_the_at2_units_line_is_read() {
    let cases = [
        ("ACCELERATION TIME SERIES IN UNITS OF G", G_TO_M_S2),
        ("ACCELERATION TIME SERIES IN UNITS OF GAL", 0.01),
        ("ACCELERATION TIME SERIES IN UNITS OF CM/SEC/SEC", 0.01),
        ("ACCELERATION TIME SERIES IN UNITS OF CM/S**2", 0.01),
        ("ACCELERATION TIME SERIES IN UNITS OF CM/S/S", 0.01),
        ("ACCELERATION TIME SERIES IN UNITS OF M/S/S", 1.0),
        ("ACCELERATION TIME SERIES IN UNITS OF M/SEC**2", 1.0),
    ];
    for (line, factor) in cases {
        let g = parse(&at2(line)).unwrap_or_else(|e| panic!("{line}: {e}"));
        assert!((g.pga_m_s2() - 0.2 * factor).abs() < 1e-15, "{line}: {}", g.pga_m_s2());
    }
    for line in ["ACCELERATION TIME SERIES IN UNITS OF FURLONGS", "unitsofgal"] {
        let err = parse(&at2(line)).unwrap_err();
        assert!(err.starts_with("f.txt: line 3: "), "{err}");
        assert!(err.contains("not understood") || err.contains("names none"), "{err}");
    }
}

#[test]
fn velocity_and_displacement_series_are_refused() {
    let err = parse(&at2("VELOCITY TIME SERIES IN UNITS OF CM/S")).unwrap_err();
    assert!(err.contains("line 3") && err.contains("a velocity series; seismic reads accelerations only"), "{err}");
    let err = parse(&at2("DISPLACEMENT TIME SERIES IN UNITS OF CM")).unwrap_err();
    assert!(err.contains("a displacement series"), "{err}");
    for ext in ["VT2", "DT2"] {
        let err = parse_record(&at2("UNITS OF G"), &format!("RSN1_X.{ext}"), &ReadOptions::default()).unwrap_err();
        assert!(
            err.to_string()
                .contains(&format!("a PEER {} series ({ext})", if ext == "VT2" { "velocity" } else { "displacement" })),
            "{err}"
        );
    }
}

#[test]
fn a_time_column_named_in_a_comment_header_is_the_time() {
    let text = "# time (s)  acceleration (g)\n0.00 0.0\n0.01 0.1\n0.02 -0.2\n0.03 0.0\n";
    let g = parse(text).unwrap();
    assert_eq!(g.dt_s(), 0.01);
    assert!((g.pga_m_s2() - 0.2 * G_TO_M_S2).abs() < 1e-15, "the time column is not read as the acceleration");
    // The scenario's dt_s must then agree with the time column.
    let dir = common::scratch("formats-c");
    std::fs::write(dir.join("c.txt"), text).unwrap();
    let err = load(dir.join("c.txt").to_str().unwrap(), "dt_s = 0.02").unwrap_err();
    assert!(err.contains("the scenario gives dt = 0.02 but the file says 0.01"), "{err}");
}

#[test]
fn a_file_that_reads_two_ways_is_refused_asking_for_its_format() {
    let text = "% acc (g)\n0.00 0.0\n0.01 0.1\n0.02 -0.2\n0.03 0.0\n";
    let err = parse_record(text, "f.txt", &ReadOptions { dt_s: Some(0.01), ..ReadOptions::default() }).unwrap_err();
    assert!(err.to_string().contains("give format = \"time-value\""), "{err}");
    // Told the format, it reads either way.
    use seismic::record::RecordFormat;
    let as_time = parse_record(
        text,
        "f.txt",
        &ReadOptions { format: RecordFormat::named("time-value").unwrap(), ..ReadOptions::default() },
    );
    assert!((as_time.unwrap().pga_m_s2() - 0.2 * G_TO_M_S2).abs() < 1e-15);
    let as_columns = parse_record(
        text,
        "f.txt",
        &ReadOptions { format: RecordFormat::named("columns").unwrap(), dt_s: Some(0.01), ..ReadOptions::default() },
    );
    assert!((as_columns.unwrap().pga_m_s2() - 0.03 * G_TO_M_S2).abs() < 1e-15);
}

#[test]
fn an_unsupported_agency_format_is_refused_as_such() {
    let smc = "*  CORRECTED ACCELEROGRAM SMC\nStation: X\nComponent: 90\n  1.0  2.0\n";
    let err = parse(smc).unwrap_err();
    assert!(err.contains("unsupported format: 3 lines of text before the samples"), "{err}");
    assert!(err.contains("looks like USGS SMC"), "{err}");
    // A K-NET file whose header is cut is named as K-NET-like, not "\"Lat.\" is not a number".
    let knet = std::fs::read_to_string("tests/data/formats/knet/AOM0011801241951.NS").unwrap();
    let cut: String = knet.lines().skip(1).take(30).map(|l| format!("{l}\n")).collect();
    let err = parse(&cut).unwrap_err();
    assert!(err.contains("unsupported format") && err.contains("looks like K-NET"), "{err}");
}

#[test]
fn cosmos_fields_that_touch_are_read_by_width() {
    // Fortran's F10.5 writes -100.00000 in all ten columns: nothing separates it from the next.
    let v1 = std::fs::read_to_string("tests/data/formats/cosmos/Cosmos12TimeSeriesTest.v1").unwrap();
    let first = v1.lines().nth(46).unwrap();
    let touching = format!("-100.00000-100.00000{}", &first[20..]);
    let text = v1.replacen(first, &touching, 1);
    let g = parse_record(&text, "touch.v1", &ReadOptions::default()).unwrap();
    assert_eq!(&g.samples_m_s2()[..3], &[-1.0, -1.0, 0.0]);
}

/// Writes `text` to a fresh file named `name` and reads it as a record (default options).
fn read_file(name: &str, text: &str, extra: &str) -> Result<seismic::record::GroundMotion, String> {
    let dir = common::scratch("formats-rt");
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    load(path.to_str().unwrap(), extra)
}

fn sine(n: usize) -> Vec<f64> {
    (0..n).map(|i| 0.3 * (i as f64 * 0.37).sin()).collect()
}

// Found by an independent red-team pass of the readers; each was misread with exit 0 (or
// panicked) before its fix.
#[test]
fn red_team_time_columns_are_never_read_as_acceleration() {
    let a = sine(50);
    let with_time = |header: &str, dt: f64| -> String {
        format!(
            "{header}{}",
            a.iter().enumerate().map(|(i, v)| format!("{:.4} {v}\n", i as f64 * dt)).collect::<String>()
        )
    };
    // A header naming time in other words, or in ms.
    for header in ["sec acc(g)\n", "seconds,accel (g)\n", "Zeit[s] acc(g)\n"] {
        let text = with_time(header, 0.01).replace(' ', if header.contains(',') { "," } else { " " });
        let g = read_file("h.txt", &text, "").unwrap_or_else(|e| panic!("{header}: {e}"));
        assert!((g.dt_s() - 0.01).abs() < 1e-12 && (g.pga_m_s2() - 0.3 * G_TO_M_S2).abs() < 0.01, "{header}");
    }
    let ms = format!(
        "time (ms) acc (g)\n{}",
        a.iter().enumerate().map(|(i, v)| format!("{} {v}\n", i * 10)).collect::<String>()
    );
    assert_eq!(read_file("ms.txt", &ms, "").unwrap().dt_s(), 0.01);
    // No header: a rising first column, even with a gap or rounding, is refused.
    let mut gap = with_time("% acc in g\n", 0.01);
    gap = gap.lines().filter(|l| !l.starts_with("0.1000")).map(|l| format!("{l}\n")).collect();
    let err = read_file("gap.txt", &gap, "dt_s = 0.01").unwrap_err();
    assert!(err.contains("rises like a time column"), "{err}");
    let hz60 = with_time("% acc in g\n", 1.0 / 60.0);
    assert!(read_file("hz60.txt", &hz60, "dt_s = 0.0166667").unwrap_err().contains("rises like a time column"));
    // The step stated two ways, or inside a word.
    let conflict = format!("# dt = 0.02\n{}", with_time("time (s) acc (g)\n", 0.01));
    assert!(read_file("c.txt", &conflict, "").unwrap_err().contains("dt = 0.02 s but the time column steps by 0.01 s"));
    let schmidt =
        format!("% Schmidt: 2019, acc in g\n% dt = 0.01\n{}", a.iter().map(|v| format!("{v}\n")).collect::<String>());
    assert_eq!(read_file("s.txt", &schmidt, "").unwrap().dt_s(), 0.01);
}

#[test]
fn red_team_units_and_series_stated_in_free_text_are_read_or_refused() {
    let body: String = sine(20).iter().map(|v| format!("{v}\n")).collect();
    // NPTS in a comment: a column file, in the units its comment says.
    let g = read_file("n.txt", &format!("# NPTS= 20, DT= 0.01 SEC, acceleration in cm/s2\n{body}"), "").unwrap();
    assert_eq!(g.meta().format, "columns");
    assert!((g.pga_m_s2() - 0.3 * 0.01).abs() < 1e-3);
    // AT2: the title and station lines are not read for units; a velocity line is refused.
    let at2 =
        |line2: &str, line3: &str| format!("PEER NGA STRONG MOTION DATABASE RECORD\n{line2}\n{line3}\n{AT2_BODY}");
    let g = parse(&at2("Gal Canyon, 1999", "ACCELERATION TIME SERIES IN UNITS OF G")).unwrap();
    assert!((g.pga_m_s2() - 0.2 * G_TO_M_S2).abs() < 1e-12);
    for line3 in ["VELOCITY IN CM/SEC", "VELOCITY TIME-SERIES (CM/S)", "DISPLACEMENT IN CM"] {
        let err = parse(&at2("X", line3)).unwrap_err();
        assert!(
            err.contains("line 3")
                && (err.contains("series; seismic reads accelerations only") || err.contains("not an acceleration")),
            "{line3}: {err}"
        );
    }
    // Column files: units stated two ways, velocity or foreign units, even with `units` given.
    assert!(read_file("cv.txt", &format!("# converted from cm/s2 to g\n{body}"), "dt_s = 0.01")
        .unwrap_err()
        .contains("two ways"));
    for header in ["velocity (cm/s)", "acc (ft/s2)"] {
        let err = read_file("v.txt", &format!("{header}\n{body}"), "units = \"cm/s2\"\ndt_s = 0.01").unwrap_err();
        assert!(err.contains("line 1"), "{header}: {err}");
    }
    // COSMOS: units that contradict the stated Max are caught by the peak check.
    let v2c = std::fs::read_to_string("tests/data/formats/cosmos/us1000hyfh_akbmrp_AKBMR--n.1000hyfh.BNZ.--.acc.V2c")
        .unwrap();
    let err = read_file("g.V2c", &v2c.replace("units=cm/sec2(04)", "units=g(01)"), "").unwrap_err();
    assert!(err.contains("line 11: the file states a peak of -6.852 cm/s2"), "{err}");
}

#[test]
fn red_team_rows_components_and_counts_are_checked() {
    let v = sine(100);
    // Wrapped samples and a count line are refused, not read as column 1.
    let wrapped: String = v.chunks(5).map(|c| c.iter().map(|x| format!("{x} ")).collect::<String>() + "\n").collect();
    let err = read_file("w.txt", &format!("% acc in g\n{wrapped}9.9\n"), "dt_s = 0.01").unwrap_err();
    assert!(err.contains("rows of unequal length"), "{err}");
    let counted: String = format!("% acc in g\n100\n{}", v.iter().map(|x| format!("{x}\n")).collect::<String>());
    assert!(read_file("cnt.txt", &counted, "dt_s = 0.01").unwrap_err().contains("number of samples that follow"));
    // time, NS, EW: an explicit column is the column, the time column is not a component.
    let tne: String = format!(
        "time (s) ns (g) ew (g)\n{}",
        v.iter().enumerate().map(|(i, x)| format!("{} {x} {}\n", i as f64 * 0.01, 2.0 * x)).collect::<String>()
    );
    assert!((read_file("tne.txt", &tne, "column = 2").unwrap().pga_m_s2() - 0.3 * G_TO_M_S2).abs() < 0.01);
    assert!((read_file("tne.txt", &tne, "column = 3").unwrap().pga_m_s2() - 0.6 * G_TO_M_S2).abs() < 0.02);
    assert!(read_file("tne.txt", &tne, "column = 1").unwrap_err().contains("column = 1 is the time column"));
    // K-NET: the extension names the component; the duration the sample count; 17 header lines.
    let ns = std::fs::read_to_string("tests/data/formats/knet/AOM0011801241951.NS").unwrap();
    assert!(read_file("X.EW", &ns, "").unwrap_err().contains("Dir. N-S is not the component its extension .EW names"));
    let kik = std::fs::read_to_string("tests/data/formats/kiknet/NGNH311106302345.NS2").unwrap();
    assert!(read_file("K.NS1", &kik, "").unwrap_err().contains("Dir. 4 is not the component"));
    let doubled = format!("{ns}{}", ns.lines().skip(17).map(|l| format!("{l}\n")).collect::<String>());
    assert!(read_file("D.NS", &doubled, "").unwrap_err().contains("is 10200 samples, but the file holds 20400"));
    let no_memo: String = ns.lines().filter(|l| !l.starts_with("Memo.")).map(|l| format!("{l}\n")).collect();
    assert!(read_file("M.NS", &no_memo, "").unwrap_err().contains("line 17"));
    // COSMOS: fewer pts than samples, an interval that contradicts the length, absurd counts.
    let v1 = std::fs::read_to_string("tests/data/formats/cosmos/Cosmos12TimeSeriesTest.v1").unwrap();
    assert!(read_file("l.v1", &v1.replace("   7000  acceleration pts", "   6000  acceleration pts"), "")
        .unwrap_err()
        .contains("more samples than"));
    assert!(read_file("d.v1", &v1.replacen("    10.000000    70.000000", "     5.000000    70.000000", 1), "")
        .unwrap_err()
        .contains("not the approx 70 secs"));
    for huge in [" 1000000000000 Real-header values", " 18446744073709551615 Real-header values"] {
        let err = read_file("h.v1", &v1.replace(" 100 Real-header values", huge), "").unwrap_err();
        assert!(err.contains("a COSMOS header holds 100"), "{err}");
    }
    let wrap = v1.replace("follow on  17 lines", "follow on  18446744073709551610 lines");
    assert!(read_file("r.v1", &wrap, "").is_err());
    // ESM: the duration must agree with NDATA × the interval.
    let esm = std::fs::read_to_string("tests/data/formats/esm/HI.ARS1..HNE.D.20190728.160908.C.ACC.ASC").unwrap();
    let err = read_file("e.ASC", &esm.replace("SAMPLING_INTERVAL_S: 0.005000", "SAMPLING_INTERVAL_S: 0.010000"), "")
        .unwrap_err();
    assert!(err.contains("DURATION_S 95.64 s disagrees"), "{err}");
}

#[test]
fn a_peak_stated_in_other_units_is_checked_in_them() {
    // The ESM file rewritten in m/s²: its PGA_CM/S^2 line still speaks cm/s² and must still match.
    let esm = std::fs::read_to_string("tests/data/formats/esm/HI.ARS1..HNE.D.20190728.160908.C.ACC.ASC").unwrap();
    let mut out = String::new();
    let mut data = false;
    for line in esm.lines() {
        if data {
            out.push_str(&format!("{:e}\n", line.trim().parse::<f64>().unwrap() / 100.0));
        } else {
            out.push_str(&line.replace("UNITS: cm/s^2", "UNITS: m/s^2"));
            out.push('\n');
            data = line.starts_with("USER5");
        }
    }
    let g = read_file("ms.ASC", &out, "").unwrap();
    assert!((g.pga_m_s2() - 0.300022e-2).abs() < 1e-9);
    let err = read_file("ms2.ASC", &out.replace("PGA_CM/S^2: 0.300022", "PGA_CM/S^2: 30.0022"), "").unwrap_err();
    assert!(err.contains("states a peak of 30.0022 cm/s2"), "{err}");
}
