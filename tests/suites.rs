//! Record suites (issue 9 §3-4): globs and folders, the components of one recording with J1 per
//! component and for the worse one, `--record`, the metadata in every table, response spectra
//! against closed forms and a direct integration, and scaling to a target.

mod common;

use common::cli::seismic;

use std::path::Path;

use seismic::record::{GroundMotion, G_TO_M_S2};
use seismic::scenario::Scenario;

const ABSORBER: &str = "[[absorbers]]\nkind = \"pendulum\"\nfloor = 2\nmode = 1\nmass_ratio = 0.12\n";

fn scenario(records: &str) -> Scenario {
    let text = format!("name = \"suite\"\n{ABSORBER}{records}");
    Scenario::parse(&text, Path::new("tests/data/suite.toml")).unwrap()
}

fn names(s: &Scenario) -> Vec<String> {
    s.records.iter().map(|r| r.name.clone()).collect()
}

#[test]
fn a_glob_or_a_folder_gives_one_record_per_file() {
    let s = scenario("[[records]]\nfiles = \"formats/knet/AOM*\"\n");
    assert_eq!(names(&s), ["AOM0011801241951.EW", "AOM0011801241951.NS", "AOM0011801241951.UD"]);
    let s = scenario("[[records]]\nfiles = \"formats/esm\"\n");
    assert_eq!(names(&s), ["HI.ARS1..HNE.D.20190728.160908.C.ACC", "HI.ARS1..HNN.D.20190728.160908.C.ACC"]);
    let records = seismic::app::load_records(&s).unwrap();
    assert_eq!(records.iter().map(|g| g.meta().component.clone().unwrap()).collect::<Vec<_>>(), ["HNE", "HNN"]);
    let err = Scenario::parse(
        "name = \"x\"\n[[records]]\nfiles = \"formats/nothing/*.AT2\"\n",
        Path::new("tests/data/suite.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("[[records]] #1: files = \"formats/nothing/*.AT2\" matches no file"), "{err}");
}

#[test]
fn the_worse_component_of_a_recording_is_reported() {
    let dir = common::scratch("suite-components");
    let path = dir.join("s.toml");
    let knet = std::fs::canonicalize("tests/data/formats/knet/AOM0011801241951")
        .unwrap_or_else(|_| std::fs::canonicalize("tests/data/formats/knet").unwrap().join("AOM0011801241951"));
    std::fs::write(
        &path,
        format!(
            "name = \"c\"\n{ABSORBER}[[records]]\nfile = \"{}\"\ncomponents = [\"NS\", \"EW\"]\n[[records]]\nname = \"kobe\"\nfile = \"kobe\"\ncomponents = [\"NS\", \"EW\"]\ncolumns = [1, 2]\n",
            knet.display()
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let (code, stdout, err) = seismic(&["run", path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let records = v["records"].as_array().unwrap();
    let j1 = |name: &str| records.iter().find(|r| r["name"] == name).unwrap()["J1"].as_f64().unwrap();
    for (recording, rec) in v["recordings"].as_array().unwrap().iter().map(|r| (r["name"].as_str().unwrap(), r)) {
        let (ns, ew) = (j1(&format!("{recording}.NS")), j1(&format!("{recording}.EW")));
        let worse = if ns >= ew { "NS" } else { "EW" };
        assert_eq!(rec["worse_component"], worse, "{recording}");
        assert_eq!(rec["J1"].as_f64().unwrap(), ns.max(ew));
        assert!(
            stdout.contains(&format!("recording {recording}: J1 per component NS {ns:.4}, EW {ew:.4}; worse {worse}")),
            "{stdout}"
        );
    }
    // The metadata of the file reaches the tables.
    let ns = records.iter().find(|r| r["name"] == "AOM0011801241951.NS").unwrap();
    assert_eq!(ns["format"], "K-NET");
    assert_eq!(ns["station"], "AOM001");
    assert_eq!(ns["component"], "N-S");
    assert_eq!(ns["stated_peak"], "4.954 gal");
    assert!(ns["source"].as_str().unwrap().ends_with("AOM0011801241951.NS"));
}

#[test]
fn record_on_the_command_line_adds_or_replaces() {
    let dir = common::scratch("suite-record-flag");
    let path = dir.join("s.toml");
    std::fs::write(&path, format!("name = \"f\"\n{ABSORBER}[[records]]\nfile = \"kobe\"\n")).unwrap();
    let at2 = "tests/data/formats/peer/RSN763_LOMAP_GIL067.AT2";
    let out = dir.join("out");
    let (code, _, err) = seismic(&["run", path.to_str().unwrap(), "--out", out.to_str().unwrap(), "--record", at2]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let names: Vec<&str> = v["records"].as_array().unwrap().iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["kobe", "RSN763_LOMAP_GIL067"]);
    // A file whose name is a scenario record's replaces it.
    std::fs::copy(at2, dir.join("kobe.AT2")).unwrap();
    let (code, _, err) = seismic(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--record",
        dir.join("kobe.AT2").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let records = v["records"].as_array().unwrap();
    assert_eq!(records.len(), 1);
    assert_eq!(records[0]["format"], "PEER AT2");
    assert_eq!(records[0]["samples"], 7999);
    let (code, _, err) =
        seismic(&["run", path.to_str().unwrap(), "--out", out.to_str().unwrap(), "--record", "/no/such.AT2"]);
    assert_ne!(code, 0);
    assert!(err.contains("/no/such.AT2") && err.contains("cannot read"), "{err}");
}

#[test]
fn sweep_tables_name_each_records_source() {
    let dir = common::scratch("suite-sweep-source");
    let path = dir.join("s.toml");
    let at2 = std::fs::canonicalize("tests/data/formats/peer/RSN763_LOMAP_GIL067.AT2").unwrap();
    std::fs::write(
        &path,
        format!(
            "name = \"w\"\n{ABSORBER}[[records]]\nfile = \"{}\"\n[sweep]\nmu1 = [0.12]\ndesigns = [\"fixed-points\"]\n",
            at2.display()
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let (code, _, err) = seismic(&["sweep", path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let table = std::fs::read_to_string(out.join("j1_table.csv")).unwrap();
    assert!(table.lines().next().unwrap().ends_with(",source"), "{table}");
    let expected = format!("\"{} [PEER AT2, Loma Prieta, 10/18/1989, Gilroy - Gavilan Coll., 67]\"", at2.display());
    assert!(table.lines().nth(1).unwrap().ends_with(&expected), "{table}");
}

/// Peak |u| of u'' + 2ζωu' + ω²u = −a(t), a linear between samples, by classical RK4 at `sub`
/// steps per sample interval, the peak taken at the samples (as a spectrum is): a reference
/// written here, independent of the library's exponential.
fn rk4_peak(acc: &[f64], dt: f64, period: f64, zeta: f64, sub: usize) -> f64 {
    let w = std::f64::consts::TAU / period;
    let h = dt / sub as f64;
    let f = |u: f64, v: f64, a: f64| (v, -a - 2.0 * zeta * w * v - w * w * u);
    let (mut u, mut v, mut peak) = (0.0f64, 0.0f64, 0.0f64);
    for pair in acc.windows(2) {
        for k in 0..sub {
            let a = |s: f64| pair[0] + (pair[1] - pair[0]) * s;
            let (s0, s1) = (k as f64 / sub as f64, (k as f64 + 0.5) / sub as f64);
            let s2 = (k as f64 + 1.0) / sub as f64;
            let (k1u, k1v) = f(u, v, a(s0));
            let (k2u, k2v) = f(u + 0.5 * h * k1u, v + 0.5 * h * k1v, a(s1));
            let (k3u, k3v) = f(u + 0.5 * h * k2u, v + 0.5 * h * k2v, a(s1));
            let (k4u, k4v) = f(u + h * k3u, v + h * k3v, a(s2));
            u += h / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        peak = peak.max(u.abs());
    }
    peak
}

#[test]
fn the_spectrum_of_a_step_is_the_closed_form() {
    // A constant a0 from t = 0: u peaks at t = π/ω_d at (a0/ω²)(1 + exp(−ζπ/√(1 − ζ²))).
    let (a0, dt, zeta) = (1.5, 0.0005, 0.05);
    let g = GroundMotion::new("step", dt, vec![a0; 8001]).unwrap();
    for period in [0.2, 0.5, 1.0] {
        let w: f64 = std::f64::consts::TAU / period;
        let exact = a0 / (w * w) * (1.0 + (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp());
        let sd = seismic::spectrum::peak_displacement_m(&g, period, zeta);
        // The peak is sampled every dt: within (ω_d dt / 2)² / 2 of the true one.
        assert!((sd / exact - 1.0).abs() < 2e-5, "T = {period}: {sd} vs {exact}");
    }
}

#[test]
fn the_spectrum_of_a_sine_is_the_closed_form() {
    // a(t) = A sin Ωt from rest: the full solution (steady state plus the transient that
    // starts it from rest), evaluated at the samples.
    let (amp, zeta, period): (f64, f64, f64) = (2.0, 0.05, 0.5);
    let w: f64 = std::f64::consts::TAU / period;
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let big_w = 0.8 * w;
    let dt = 0.0005;
    let n = 40_000;
    let acc: Vec<f64> = (0..n).map(|i| amp * (big_w * i as f64 * dt).sin()).collect();
    let delta = (w * w - big_w * big_w).powi(2) + (2.0 * zeta * w * big_w).powi(2);
    let (c, d) = (-amp * (w * w - big_w * big_w) / delta, amp * 2.0 * zeta * w * big_w / delta);
    let (e, f) = (-d, (-zeta * w * d - big_w * c) / wd);
    let exact = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            c * (big_w * t).sin()
                + d * (big_w * t).cos()
                + (-zeta * w * t).exp() * (e * (wd * t).cos() + f * (wd * t).sin())
        })
        .fold(0.0f64, |m, u| m.max(u.abs()));
    let g = GroundMotion::new("sine", dt, acc).unwrap();
    let sd = seismic::spectrum::peak_displacement_m(&g, period, zeta);
    // The excitation is the sine interpolated linearly: (Ω dt)²/8 = 5e-6 of it.
    assert!((sd / exact - 1.0).abs() < 2e-5, "{sd} vs {exact}");
}

#[test]
fn the_spectrum_matches_a_direct_integration_of_el_centro() {
    let s = scenario("[[records]]\nfile = \"elcentro\"\n");
    let g = seismic::app::load_records(&s).unwrap().remove(0);
    for period in [0.1, 0.4358, 1.0, 3.0] {
        let sd = seismic::spectrum::peak_displacement_m(&g, period, 0.05);
        let reference = rk4_peak(g.samples_m_s2(), g.dt_s(), period, 0.05, 40);
        println!("El Centro SD({period} s) = {sd:.6e} m, RK4 {reference:.6e} m");
        assert!((sd / reference - 1.0).abs() < 1e-7, "T = {period}: {sd} vs {reference}");
    }
}

#[test]
fn scale_to_meets_its_target_and_reports_the_factor() {
    let s = scenario("[[records]]\nfile = \"elcentro\"\nscale_to = { sa_g = 0.4, period = \"T1\" }\n[[records]]\nfile = \"kobe\"\nscale_to = { sa_g = 0.3, period_s = 1.0 }\n");
    let unscaled =
        seismic::app::load_records(&scenario("[[records]]\nfile = \"elcentro\"\n[[records]]\nfile = \"kobe\"\n"))
            .unwrap();
    let scaled = seismic::app::load_records(&s).unwrap();
    let t1 = std::f64::consts::TAU / s.building.modes().omega_rad_s[0];
    for ((g, raw), (period, target)) in scaled.iter().zip(&unscaled).zip([(t1, 0.4), (1.0, 0.3)]) {
        let w = std::f64::consts::TAU / period;
        let psa = |g: &GroundMotion| rk4_peak(g.samples_m_s2(), g.dt_s(), period, 0.05, 40) * w * w / G_TO_M_S2;
        assert!((psa(g) / target - 1.0).abs() < 1e-6, "{}: {} g", g.name(), psa(g));
        assert!((g.scale() - target / psa(raw)).abs() < 1e-6 * g.scale(), "the factor used is reported");
    }
}

#[test]
fn a_suite_is_scaled_so_its_mean_spectrum_clears_the_target() {
    let records = "[[records]]\nfile = \"elcentro\"\n[[records]]\nfile = \"kobe\"\n";
    let target = "[scaling]\ntarget_spectrum = [[0.05, 0.5], [0.3, 1.2], [1.0, 0.6], [3.0, 0.2]]\n";
    let s = scenario(&format!("{records}{target}"));
    let scaled = seismic::app::load_records(&s).unwrap();
    let factor = scaled[0].scale();
    assert_eq!(factor, scaled[1].scale(), "one factor for the suite");
    let t1 = std::f64::consts::TAU / s.building.modes().omega_rad_s[0];
    let (lo, hi) = (0.2 * t1, 1.5 * t1);
    let table = [(0.05f64, 0.5f64), (0.3, 1.2), (1.0, 0.6), (3.0, 0.2)];
    let target_at = |t: f64| {
        let i = table.windows(2).position(|w| t <= w[1].0).unwrap();
        let (a, b) = (table[i], table[i + 1]);
        let f = (t.ln() - a.0.ln()) / (b.0.ln() - a.0.ln());
        (a.1.ln() + f * (b.1.ln() - a.1.ln())).exp()
    };
    let mut lowest = f64::INFINITY;
    for k in 0..50 {
        let t = (lo.ln() + (hi.ln() - lo.ln()) * k as f64 / 49.0).exp();
        let w = std::f64::consts::TAU / t;
        let mean =
            scaled.iter().map(|g| rk4_peak(g.samples_m_s2(), g.dt_s(), t, 0.05, 20) * w * w / G_TO_M_S2).sum::<f64>()
                / 2.0;
        lowest = lowest.min(mean / target_at(t));
    }
    println!("suite factor {factor:.6}; lowest mean/target over 0.2-1.5 T1: {lowest:.8}");
    assert!((lowest - 1.0).abs() < 1e-6, "the mean just clears the target: {lowest}");
}

#[test]
fn seismic_spectrum_writes_the_spectra_and_marks_the_periods() {
    let dir = common::scratch("suite-spectrum");
    let path = dir.join("s.toml");
    std::fs::write(
        &path,
        format!("name = \"sp\"\n{ABSORBER}[[records]]\nfile = \"elcentro\"\n[spectrum]\npoints = 30\n"),
    )
    .unwrap();
    let out = dir.join("out");
    let (code, stdout, err) = seismic(&["spectrum", path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("bare building periods T = [0.4358, 0.1668] s"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("spectrum.csv")).unwrap();
    assert_eq!(csv.lines().next().unwrap(), "period_s,elcentro_psa_g,elcentro_psv_m_s,elcentro_sd_m");
    assert_eq!(csv.lines().count(), 31);
    let row: Vec<f64> = csv.lines().nth(10).unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    let w = std::f64::consts::TAU / row[0];
    assert!((row[1] - w * w * row[3] / G_TO_M_S2).abs() < 1e-9 * row[1] && (row[2] - w * row[3]).abs() < 1e-9 * row[2]);
    // The printed peak is never below the PSA at a natural period (those are between grid points).
    let row: Vec<f64> = stdout.lines().nth(2).unwrap().split_whitespace().skip(1).map(|v| v.parse().unwrap()).collect();
    let (psa_t1, psa_t2, peak) = (row[2], row[3], row[4]);
    assert!(peak >= psa_t1 && peak >= psa_t2, "{stdout}");
    let svg = std::fs::read_to_string(out.join("spectrum_psa.svg")).unwrap();
    assert!(svg.contains("T₁ = 0.436 s") && svg.contains("T₂ = 0.167 s"), "the natural periods are marked");
}

// Found by an independent red-team pass.
#[test]
fn red_team_spectrum_work_hidden_files_and_scale_to_messages() {
    let dir = common::scratch("suite-rt");
    let path = dir.join("s.toml");
    std::fs::write(&path, format!("name = \"sp\"\n{ABSORBER}[[records]]\nfile = \"elcentro\"\n[spectrum]\npoints = 10000\n[analysis]\nmax_steps = 1000\n")).unwrap();
    let (code, stdout, err) = seismic(&["spectrum", path.to_str().unwrap(), "--out", dir.join("o").to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains("[spectrum]") && err.contains("max_steps"), "{err}");
    assert!(stdout.is_empty());
    std::fs::create_dir_all(dir.join("g")).unwrap();
    std::fs::write(dir.join("g/a.txt"), "% Acc. in cm/sec^2 and dt=0.005 sec.\n0\n1\n0\n").unwrap();
    std::fs::write(dir.join("g/.hidden"), "junk").unwrap();
    let s = Scenario::parse("name = \"h\"\n[[records]]\nfiles = \"g/*\"\n", &dir.join("h.toml")).unwrap();
    assert_eq!(names(&s), ["a"]);
    let err =
        Scenario::parse("name = \"p\"\n[[records]]\nfile = \"kobe\"\nscale_to = { sa_g = 0.4 }\n", Path::new("p.toml"))
            .unwrap_err();
    assert!(err.to_string().contains("scale_to: give the period"), "{err}");
}
