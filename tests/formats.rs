//! Ground motions as the agencies write them (issue 9 §1-2): every real file in
//! tests/data/formats (from the agencies, via USGS gmprocess's test data; see its PROVENANCE.md)
//! reads with its samples, step and stated peak — the expected figures are those of
//! PROVENANCE.md, read by an independent reader — and every way a file used to be misread
//! silently is now an error naming the file and the line.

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
    let dir = std::env::temp_dir().join(format!("seismic-formats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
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
    let dir = std::env::temp_dir().join(format!("seismic-formats-c-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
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
    let as_time =
        parse_record(text, "f.txt", &ReadOptions { format: RecordFormat::TimeValue, ..ReadOptions::default() });
    assert!((as_time.unwrap().pga_m_s2() - 0.2 * G_TO_M_S2).abs() < 1e-15);
    let as_columns = parse_record(
        text,
        "f.txt",
        &ReadOptions { format: RecordFormat::Columns, dt_s: Some(0.01), ..ReadOptions::default() },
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
