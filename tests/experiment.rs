//! The paper's experiment (issue 10): random base excitation, simulated accelerometers, and
//! damping identified by fitting the model's amplitude ratio to the measured one. The rig is
//! simulated with the absorbers' damping set to ζ1 = ζ2 = 0.07 (the paper's identified values)
//! from physical values computed here from the closed forms, nonlinear pendulum, 3 % sensor
//! noise; the fit starts from the fixed-points damping and must find 0.07 again.

mod common;

use common::cli::seismic;

use std::path::Path;

use nalgebra::{Complex, DMatrix, DVector};
use seismic::scenario::Scenario;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The paper's absorbers at fixed-points frequencies with damping ratio `zeta`, as manual values.
fn rig_absorbers(zeta: f64) -> String {
    let (w, _) = common::two_storey_modes();
    let meq = common::equivalent_masses();
    let (m1, m2) = (common::MU1 * meq[0], common::MU2 * meq[1]);
    let (wd1, wd2) = (w[0] / (1.0 + common::MU1), w[1] / (1.0 + common::MU2));
    let r = common::G / (wd1 * wd1);
    format!(
        "[[absorbers]]\nkind = \"pendulum\"\nfloor = 2\nmode = 1\nmass_kg = {m1}\ntuning = \"manual\"\nlength_m = {r}\ndamping_nms = {}\n\
         [[absorbers]]\nkind = \"spring-mass\"\nfloor = 2\nmode = 2\nmass_kg = {m2}\ntuning = \"manual\"\nstiffness_n_per_m = {}\ndamping_ns_per_m = {}\n",
        2.0 * zeta * m1 * wd1 * r * r,
        m2 * wd2 * wd2,
        2.0 * zeta * m2 * wd2
    )
}

const PAPER_ABSORBERS: &str = paper_absorbers!();

/// Runs `scenario` (one generated record named `table`) and writes its base and floor-2
/// absolute accelerations, each with Gaussian noise of `noise` times its RMS, as a measurement.
fn simulate(dir: &Path, scenario: &str, noise: f64) -> std::path::PathBuf {
    let path = dir.join("rig.toml");
    std::fs::write(&path, scenario).unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("rig"))]);
    assert_eq!(code, 0, "{err}");
    let mut reader = csv::Reader::from_path(dir.join("rig/table.csv")).unwrap();
    let h = reader.headers().unwrap().clone();
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let (t, b, f) = (col("time_s"), col("ground_acc_m_s2"), col("a2_abs_m_s2"));
    let rows: Vec<[f64; 3]> =
        reader.records().map(|r| r.unwrap()).map(|r| [t, b, f].map(|i| r[i].parse::<f64>().unwrap())).collect();
    let rms = |k: usize| (rows.iter().map(|r| r[k] * r[k]).sum::<f64>() / rows.len() as f64).sqrt();
    let (rb, rf) = (rms(1), rms(2));
    use rand::SeedableRng;
    use rand_distr::Distribution;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
    let mut out = String::from("time_s,base_acc_m_s2,floor_acc_m_s2\n");
    for r in &rows {
        let (nb, nf): (f64, f64) =
            (rand_distr::StandardNormal.sample(&mut rng), rand_distr::StandardNormal.sample(&mut rng));
        out.push_str(&format!("{},{},{}\n", r[0], r[1] + noise * rb * nb, r[2] + noise * rf * nf));
    }
    let measured = dir.join("measured.csv");
    std::fs::write(&measured, out).unwrap();
    measured
}

fn fitted(dir: &Path) -> Vec<(String, f64, f64)> {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("identify.json")).unwrap()).unwrap();
    v["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            (
                p["parameter"].as_str().unwrap().to_string(),
                p["fitted"].as_f64().unwrap(),
                p["std_error"].as_f64().unwrap(),
            )
        })
        .collect()
}

const TABLE: &str = "[[records]]\nname = \"table\"\ngenerator = { kind = \"white-noise\", band_hz = [0.3, 25.0], rms_m_s2 = 0.3, duration_s = 300.0, dt_s = 0.005, seed = 7 }\n[analysis]\nerror_estimate = false\n";

#[test]
fn the_paper_rig_damping_is_identified_from_noisy_accelerations() {
    let dir = common::scratch("exp-rig");
    let measured = simulate(&dir, &format!("name = \"rig\"\n{}{TABLE}", rig_absorbers(0.07)), 0.03);
    let fit = dir.join("fit.toml");
    std::fs::write(&fit, format!("name = \"fit\"\n{PAPER_ABSORBERS}[[records]]\nfile = \"kobe\"\n")).unwrap();
    let out = dir.join("id");
    let (code, stdout, err) = seismic(&["identify", s(&fit), "--measured", s(&measured), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    println!("{stdout}");
    let p = fitted(&out);
    assert_eq!(p[0].0, "absorber1_damping");
    assert_eq!(p[1].0, "absorber2_damping");
    // Stated tolerance: 10 % of the true 0.07 (the pendulum swings to about 20 degrees, which
    // the small-angle model cannot follow exactly; the sensor noise adds its own bias).
    for (name, value, _) in &p {
        assert!((value / 0.07 - 1.0).abs() < 0.10, "{name} = {value}");
    }
    let csv = std::fs::read_to_string(out.join("amplitude_ratio.csv")).unwrap();
    assert!(csv.starts_with("frequency_hz,measured,coherence,model_initial,model_fitted\n"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("identify.json")).unwrap()).unwrap();
    assert!(json["parameters"][0]["damping_nms"]["fitted"].as_f64().is_some());
    assert!(json["parameters"][1]["damping_ns_per_m"]["fitted"].as_f64().is_some());
    assert!(json["residual_rms_fitted"].as_f64().unwrap() < json["residual_rms_initial"].as_f64().unwrap());
    assert!(out.join("amplitude_ratio.svg").exists());
}

#[test]
fn a_building_damping_ratio_is_identified() {
    // The bare building (no absorbers) with the paper's damping 0.025 / 0.01; the fit starts
    // from 0.05 / 0.03. Long segments resolve the 0.12 Hz half-power band of mode 2.
    let dir = common::scratch("exp-building");
    let table = TABLE.replace("duration_s = 300.0", "duration_s = 1200.0");
    let measured = simulate(&dir, &format!("name = \"bare\"\n{table}"), 0.03);
    let fit = dir.join("fit.toml");
    std::fs::write(
        &fit,
        "name = \"fit\"\n[building]\ndamping_ratios = [0.05, 0.03]\n[[records]]\nfile = \"kobe\"\n[identify]\nfit = [\"building_damping\"]\nsegment_s = 100.0\n",
    )
    .unwrap();
    let out = dir.join("id");
    let (code, stdout, err) = seismic(&["identify", s(&fit), "--measured", s(&measured), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    println!("{stdout}");
    let p = fitted(&out);
    // Stated tolerance: 15 % (the Hann window's leakage over a 0.12 Hz peak widens it a little).
    for ((name, value, _), truth) in p.iter().zip([0.025, 0.01]) {
        assert!((value / truth - 1.0).abs() < 0.15, "{name} = {value}, true {truth}");
    }
}

/// H(f) = X2 / A_g of the linear 4-DOF system of tests/common (pendulum as its tuned mass),
/// relative displacement of floor 2 per ground acceleration, and the absolute amplitude ratio.
fn exact_responses(f_hz: f64) -> (Complex<f64>, f64) {
    let ab = common::paper_absorbers(common::MU1, common::MU2);
    let (m, c, k, b) = common::linear_tmd_system(&ab);
    let w = std::f64::consts::TAU * f_hz;
    let a = DMatrix::from_fn(4, 4, |i, j| Complex::new(k[(i, j)] - w * w * m[(i, j)], w * c[(i, j)]));
    let rhs = DVector::from_fn(4, |i, _| Complex::new(-b[i], 0.0));
    let x = a.lu().solve(&rhs).unwrap();
    // Absolute acceleration of floor 2 over the base's: (−ω² x2 + a_g) / a_g with a_g = 1.
    (x[1], (Complex::new(1.0, 0.0) - x[1] * w * w).norm())
}

#[test]
fn h1_of_the_linear_model_under_white_noise_is_its_frf() {
    let dir = common::scratch("exp-h1");
    let scenario = format!("name = \"lin\"\n{PAPER_ABSORBERS}{TABLE}pendulum = \"linear\"\n");
    let measured = simulate(&dir, &scenario, 0.0);
    let m = seismic::identify::read_measurement(
        &measured,
        &Scenario::parse("name = \"x\"\n[[records]]\nfile = \"kobe\"\n", Path::new("x.toml")).unwrap().identify,
    )
    .unwrap();
    let est = seismic::signal::h1(&m.base_m_s2, &m.floor_m_s2, m.dt_s, 4000, 0.5);
    let mut worst: f64 = 0.0;
    for (k, f) in est.frequencies_hz.iter().enumerate().filter(|(_, f)| (1.0..=8.0).contains(*f)) {
        let exact = exact_responses(*f).1;
        worst = worst.max((est.h1[k].norm() / exact - 1.0).abs());
    }
    println!("H1 against the exact FRF over 1-8 Hz: worst relative difference {worst:.3e}");
    // Stated tolerance: 5 % (the Hann window's leakage at the resonances, 29 averages).
    assert!(worst < 0.05, "{worst}");
}

#[test]
fn the_low_pass_matches_its_design() {
    let (dt, fc, order) = (0.005, 10.0, 4);
    for f in [1.0, 5.0, 8.0, 10.0, 12.0, 20.0, 40.0] {
        let x: Vec<f64> = (0..20_000).map(|i| (std::f64::consts::TAU * f * i as f64 * dt).sin()).collect();
        let y = seismic::signal::lowpass_zero_phase(&x, dt, fc, order).unwrap();
        // Amplitude in the middle, away from the ends.
        let amp = |v: &[f64]| (v[5000..15000].iter().map(|a| a * a).sum::<f64>() / 10_000.0 * 2.0).sqrt();
        let gain = amp(&y) / amp(&x);
        // Zero phase: forwards and backwards, the gain of one pass squared.
        let design = seismic::signal::butterworth_gain(f, dt, fc, order).powi(2);
        // And the bilinear Butterworth's closed form at the cutoff: 1/√2 per pass.
        if f == fc {
            assert!((design - 0.5).abs() < 1e-12);
        }
        assert!((gain - design).abs() < 1e-3, "{f} Hz: {gain} vs {design}");
    }
}

#[test]
fn the_generated_noise_has_its_target_spectrum() {
    // White noise and Kanai-Tajimi: the Welch PSD averaged over 40 realisations against the
    // target within 10 % in every 1 Hz band of the passband.
    for generator in [
        "{ kind = \"white-noise\", band_hz = [0.5, 20.0], rms_m_s2 = 0.5, duration_s = 60.0, dt_s = 0.005, seed = 1 }",
        "{ kind = \"kanai-tajimi\", fg_hz = 2.5, zeta_g = 0.6, s0 = 0.001, duration_s = 60.0, dt_s = 0.005, seed = 2 }",
    ] {
        let text = format!("name = \"g\"\n[[records]]\nname = \"n\"\ngenerator = {generator}\nrealisations = 40\n");
        let scenario = Scenario::parse(&text, Path::new("g.toml")).unwrap();
        let records = seismic::app::load_records(&scenario).unwrap();
        // The targets, from the closed forms: white noise rms² over its band; Kanai-Tajimi
        // 4π S0 (1 + 4ζ²r²) / ((1 − r²)² + 4ζ²r²), r = f / fg.
        let target_at = |f: f64| {
            if generator.contains("white-noise") {
                0.25 / 19.5
            } else {
                let (r, z) = (f / 2.5, 0.6);
                4.0 * std::f64::consts::PI * 0.001 * (1.0 + 4.0 * z * z * r * r)
                    / ((1.0 - r * r).powi(2) + 4.0 * z * z * r * r)
            }
        };
        let segment = 2000; // 10 s: 0.1 Hz bins
        let mut psd = vec![0.0; segment / 2 + 1];
        for r in &records {
            let e = seismic::signal::h1(r.samples_m_s2(), r.samples_m_s2(), r.dt_s(), segment, 0.5);
            // Hann-windowed periodogram to one-sided PSD: 2 |X|² / (fs Σw²), averaged.
            let w2: f64 = (0..segment)
                .map(|n| (0.5 * (1.0 - (std::f64::consts::TAU * n as f64 / segment as f64).cos())).powi(2))
                .sum();
            for (p, gxx) in psd.iter_mut().zip(&e.gxx) {
                *p += 2.0 * gxx / (e.segments as f64) * r.dt_s() / w2 / records.len() as f64;
            }
        }
        for lo in 1..19 {
            let bins: Vec<usize> = (0..psd.len())
                .filter(|k| (*k as f64 * 0.1) >= lo as f64 && (*k as f64 * 0.1) < lo as f64 + 1.0)
                .collect();
            let measured: f64 = bins.iter().map(|&k| psd[k]).sum::<f64>() / bins.len() as f64;
            let target: f64 = bins.iter().map(|&k| target_at(k as f64 * 0.1)).sum::<f64>() / bins.len() as f64;
            assert!((measured / target - 1.0).abs() < 0.10, "{generator}: {lo}-{} Hz: {measured} vs {target}", lo + 1);
        }
        // Reproducible: the same seed gives the same samples.
        assert_eq!(seismic::app::load_records(&scenario).unwrap()[3], records[3]);
    }
}

#[test]
fn the_rms_response_matches_the_random_vibration_integral() {
    // Linear model, white noise: σ²(x2) = ∫ |H(f)|² G(f) df, H from the hand-assembled matrices.
    let text = format!(
        "name = \"rv\"\n{PAPER_ABSORBERS}[[records]]\nname = \"n\"\ngenerator = {{ kind = \"white-noise\", band_hz = [0.5, 20.0], rms_m_s2 = 0.5, duration_s = 300.0, dt_s = 0.005, seed = 5 }}\nrealisations = 16\n[analysis]\npendulum = \"linear\"\nerror_estimate = false\n"
    );
    let scenario = Scenario::parse(&text, Path::new("rv.toml")).unwrap();
    let report = seismic::app::run(&scenario).unwrap();
    let simulated = (report.records.iter().map(|r| r.controlled.rms_response_m.powi(2)).sum::<f64>()
        / report.records.len() as f64)
        .sqrt();
    let g = 0.5f64.powi(2) / 19.5;
    let n = 200_000;
    let df = 19.5 / n as f64;
    let integral: f64 = (0..n).map(|i| exact_responses(0.5 + (i as f64 + 0.5) * df).0.norm_sqr() * g * df).sum();
    println!("RMS x2: simulated {simulated:.6e} m, random-vibration integral {:.6e} m", integral.sqrt());
    // Stated tolerance: 3 % (16 realisations of 300 s; the start from rest).
    assert!((simulated / integral.sqrt() - 1.0).abs() < 0.03);
    let ensemble = &report.ensembles[0];
    assert_eq!(ensemble.members.len(), 16);
}

#[test]
fn the_absolute_accelerations_are_what_an_accelerometer_reads() {
    // Undamped one-storey building: m (ẍ + a_g) = −k x at every instant.
    let dir = common::scratch("exp-abs");
    let path = dir.join("one.toml");
    std::fs::write(&path, "name = \"one\"\n[building]\nfloor_masses_kg = [1000.0]\nstorey_stiffness_n_per_m = [1.0e5]\ndamping_ratios = [0.0]\n[[records]]\nfile = \"kobe\"\n").unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("o"))]);
    assert_eq!(code, 0, "{err}");
    let mut reader = csv::Reader::from_path(dir.join("o/kobe.csv")).unwrap();
    let h = reader.headers().unwrap().clone();
    let (x, a) = (h.iter().position(|c| c == "x1_m").unwrap(), h.iter().position(|c| c == "a1_abs_m_s2").unwrap());
    let mut worst: f64 = 0.0;
    for r in reader.records().map(|r| r.unwrap()) {
        let (x, a): (f64, f64) = (r[x].parse().unwrap(), r[a].parse().unwrap());
        worst = worst.max((a + 100.0 * x).abs());
    }
    assert!(worst < 1e-8, "{worst}");
}

#[test]
fn bad_measurements_are_refused_with_nothing_written() {
    let dir = common::scratch("exp-bad");
    let fit = dir.join("fit.toml");
    std::fs::write(&fit, format!("name = \"fit\"\n{PAPER_ABSORBERS}[[records]]\nfile = \"kobe\"\n")).unwrap();
    let header = "time_s,base_acc_m_s2,floor_acc_m_s2\n";
    let noise = |n: usize, dt: f64| -> String {
        (0..n)
            .map(|i| {
                format!(
                    "{},{},{}\n",
                    i as f64 * dt,
                    ((i * 7919) % 101) as f64 / 50.0 - 1.0,
                    ((i * 104729) % 97) as f64 / 48.0 - 1.0
                )
            })
            .collect()
    };
    let uneven: String = (0..5000)
        .map(|i| format!("{},{},{}\n", i as f64 * 0.005 + if i == 2000 { 0.002 } else { 0.0 }, 0.1, 0.2))
        .collect();
    let cases = [
        ("short", format!("{header}{}", noise(500, 0.005)), "less than one 60 s segment"),
        ("uneven", format!("{header}{uneven}"), "not evenly spaced"),
        ("nan", format!("{header}0,0,0\n0.005,nan,0\n"), "line 3: \"nan\" is not a finite number"),
        (
            "silent",
            format!(
                "{header}{}",
                (0..20000).map(|i| format!("{},0,{}\n", i as f64 * 0.005, (i % 7) as f64 - 3.0)).collect::<String>()
            ),
            "no energy",
        ),
        (
            "constant",
            format!(
                "{header}{}",
                (0..20000).map(|i| format!("{},{},0\n", i as f64 * 0.005, (i % 7) as f64 - 3.0)).collect::<String>()
            ),
            "the floor signal is constant",
        ),
        ("cut-row", format!("{header}0,0,0\n0.005,1\n"), "line 3: 2 values under a header of 3 names"),
        ("nyquist", format!("{header}{}", noise(12000, 0.05)), "Nyquist"),
    ];
    for (label, text, expected) in cases {
        let m = dir.join(format!("{label}.csv"));
        std::fs::write(&m, text).unwrap();
        let out = dir.join(format!("out-{label}"));
        let (code, _, err) = seismic(&["identify", s(&fit), "--measured", s(&m), "--out", s(&out)]);
        assert_ne!(code, 0, "{label}");
        assert_eq!(err.trim_end().lines().count(), 1, "{label}: {err}");
        assert!(err.contains(expected), "{label}: {err}");
        assert!(!out.exists(), "{label}: output written");
    }
}

// Found by an independent red-team pass of the generators and identify.
#[test]
fn red_team_generators_meet_their_rms_and_refuse_what_does_not_apply() {
    // Narrow and peaked spectra: the expected mean square is rms² over the synthesised bins.
    for (generator, realisations) in [
        ("{ kind = \"white-noise\", band_hz = [0.5, 0.55], rms_m_s2 = 0.5, duration_s = 19.995, dt_s = 0.005 }", 400),
        ("{ kind = \"clough-penzien\", fg_hz = 2.5, zeta_g = 0.6, ff_hz = 0.25, zeta_f = 0.02, rms_m_s2 = 1.0, duration_s = 20.0, dt_s = 0.01 }", 1000),
    ] {
        let text = format!("name = \"g\"\n[[records]]\nname = \"n\"\ngenerator = {generator}\nrealisations = {realisations}\n");
        let records = seismic::app::load_records(&Scenario::parse(&text, Path::new("g.toml")).unwrap()).unwrap();
        let ms: f64 = records.iter().map(|r| r.samples_m_s2().iter().map(|v| v * v).sum::<f64>() / r.samples_m_s2().len() as f64).sum::<f64>() / records.len() as f64;
        let target = if generator.contains("0.55") { 0.25 } else { 1.0 };
        println!("{generator}: mean square {ms:.4} (target {target})");
        assert!((ms / target - 1.0).abs() < 0.12, "{generator}: {ms}");
    }
    let refused = [
        ("{ kind = \"kanai-tajimi\", fg_hz = 2.5, zeta_g = 0.6, band_hz = [0.5, 1.0], s0 = 0.001, duration_s = 20.0, dt_s = 0.01 }", "generator.band_hz does not apply to kind = \"kanai-tajimi\""),
        ("{ kind = \"white-noise\", band_hz = [0.5, 10.0], fg_hz = 2.0, rms_m_s2 = 0.5, duration_s = 20.0, dt_s = 0.01 }", "generator.fg_hz does not apply"),
        ("{ kind = \"white-noise\", band_hz = [0.5, 10.0], rms_m_s2 = 0.5, duration_s = 20.0, dt_s = 0.01, envelope = { kind = \"saragoni-hart\", rise_s = 2.0 } }", "rise_s and hold_s go with kind = \"trapezoid\""),
        ("{ kind = \"white-noise\", band_hz = [2.0001, 2.0002], rms_m_s2 = 0.5, duration_s = 20.0, dt_s = 0.01 }", "no frequency of a 20 s record"),
        ("{ kind = \"white-noise\", band_hz = [0.5, 10.0], rms_m_s2 = 1e300, duration_s = 20.0, dt_s = 0.01 }", "generator.rms_m_s2 = 1e300 must lie in"),
        ("{ kind = \"kanai-tajimi\", fg_hz = 2.5, s0 = 0.001, duration_s = 20.0, dt_s = 0.01 }", "kind = \"kanai-tajimi\" needs zeta_g"),
    ];
    for (generator, expected) in refused {
        let text = format!("name = \"g\"\n[[records]]\nname = \"n\"\ngenerator = {generator}\n");
        let err = Scenario::parse(&text, Path::new("g.toml")).unwrap_err().to_string();
        assert!(err.contains(expected), "{err}");
    }
    // Two records without a seed do not share their random numbers.
    let text = "name = \"g\"\n[[records]]\nname = \"a\"\ngenerator = { kind = \"white-noise\", band_hz = [0.5, 10.0], rms_m_s2 = 0.5, duration_s = 60.0, dt_s = 0.01 }\n[[records]]\nname = \"b\"\ngenerator = { kind = \"white-noise\", band_hz = [0.5, 10.0], rms_m_s2 = 0.5, duration_s = 60.0, dt_s = 0.01 }\n";
    let r = seismic::app::load_records(&Scenario::parse(text, Path::new("g.toml")).unwrap()).unwrap();
    let (a, b) = (r[0].samples_m_s2(), r[1].samples_m_s2());
    let corr = a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>()
        / (a.iter().map(|x| x * x).sum::<f64>() * b.iter().map(|y| y * y).sum::<f64>()).sqrt();
    assert!(corr.abs() < 0.1, "{corr}");
}

#[test]
fn red_team_oversized_generators_are_refused_before_they_are_made() {
    let dir = common::scratch("exp-rt-big");
    let path = dir.join("big.toml");
    std::fs::write(&path, format!("name = \"big\"\n{PAPER_ABSORBERS}[[records]]\nname = \"n\"\ngenerator = {{ kind = \"white-noise\", band_hz = [0.5, 20.0], rms_m_s2 = 0.5, duration_s = 20000.0, dt_s = 0.005 }}\nrealisations = 100\n")).unwrap();
    let (code, stdout, err) = seismic(&["run", s(&path), "--out", s(&dir.join("o"))]);
    assert_ne!(code, 0);
    assert!(err.contains("above the limit of 200000000 generated samples") || err.contains("max_steps"), "{err}");
    assert!(stdout.is_empty());
    std::fs::write(&path, format!("name = \"big\"\n{PAPER_ABSORBERS}[[records]]\nname = \"n\"\ngenerator = {{ kind = \"white-noise\", band_hz = [0.5, 20.0], rms_m_s2 = 0.5, duration_s = 200000.0, dt_s = 0.005 }}\nrealisations = 3\n")).unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("o"))]);
    assert_ne!(code, 0);
    assert!(err.contains("max_steps"), "{err}");
    // One realisation has no standard deviation; stationary noise does not warn of its ends.
    std::fs::write(&path, format!("name = \"one\"\n{PAPER_ABSORBERS}[[records]]\nname = \"n\"\ngenerator = {{ kind = \"white-noise\", band_hz = [0.5, 20.0], rms_m_s2 = 0.1, duration_s = 30.0, dt_s = 0.005 }}\nrealisations = 1\n[analysis]\nerror_estimate = false\n")).unwrap();
    let (code, _, err) = seismic(&["run", s(&path), "--out", s(&dir.join("o1"))]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("near zero"), "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("o1/summary.json")).unwrap()).unwrap();
    assert!(v["ensembles"][0]["J1"]["std"].is_null());
    // Its source reads as the scenario wrote it.
    let source = v["records"][0]["source"].as_str().unwrap();
    assert!(source.starts_with("generated white-noise 0.5-20 Hz, seed "), "{source}");
}

#[test]
fn red_team_identify_refuses_or_warns_on_garbage() {
    let dir = common::scratch("exp-rt-garbage");
    let measured = simulate(&dir, &format!("name = \"rig\"\n{}{TABLE}", rig_absorbers(0.07)), 0.03);
    let fit = dir.join("fit.toml");
    let write_fit = |extra: &str| {
        std::fs::write(
            &fit,
            format!("name = \"fit\"\n{PAPER_ABSORBERS}[[records]]\nfile = \"kobe\"\n[identify]\n{extra}"),
        )
        .unwrap()
    };
    write_fit("lowpass_hz = 1e-6\n");
    let (code, _, err) = seismic(&["identify", s(&fit), "--measured", s(&measured), "--out", s(&dir.join("a"))]);
    assert_ne!(code, 0);
    assert!(err.contains("lowpass_hz = 1e-6 cuts into the fit band"), "{err}");
    // Independent noise on the floor channel: the fit runs, and says it means little.
    let text = std::fs::read_to_string(&measured).unwrap();
    let mut noise = String::from("time_s,base_acc_m_s2,floor_acc_m_s2\n");
    for (i, line) in text.lines().skip(1).enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        noise.push_str(&format!("{},{},{}\n", f[0], f[1], ((i * 7919) % 1009) as f64 / 504.5 - 1.0));
    }
    let noisy = dir.join("noisy.csv");
    std::fs::write(&noisy, noise).unwrap();
    write_fit("");
    let (_, _, err) = seismic(&["identify", s(&fit), "--measured", s(&noisy), "--out", s(&dir.join("b"))]);
    assert!(err.contains("warning: identify: the mean coherence over the band is"), "{err}");
    // A byte-order mark and quoted names are read; a repeated name is refused.
    let bom = dir.join("bom.csv");
    std::fs::write(
        &bom,
        format!(
            "\u{feff}\"time_s\",\"base_acc_m_s2\",\"floor_acc_m_s2\"\n{}",
            text.lines().skip(1).map(|l| format!("{l}\n")).collect::<String>()
        ),
    )
    .unwrap();
    let (code, _, err) = seismic(&["identify", s(&fit), "--measured", s(&bom), "--out", s(&dir.join("c"))]);
    assert_eq!(code, 0, "{err}");
    // identify needs the measurement, not the scenario's records: a missing one is no obstacle.
    std::fs::write(&fit, format!("name = \"fit\"\n{PAPER_ABSORBERS}[[records]]\nfile = \"nowhere.txt\"\n")).unwrap();
    let (code, _, err) = seismic(&["identify", s(&fit), "--measured", s(&measured), "--out", s(&dir.join("e"))]);
    assert_eq!(code, 0, "{err}");
    write_fit("");
    let twice = dir.join("twice.csv");
    std::fs::write(&twice, text.replacen("floor_acc_m_s2", "base_acc_m_s2", 1)).unwrap();
    let (code, _, err) = seismic(&["identify", s(&fit), "--measured", s(&twice), "--out", s(&dir.join("d"))]);
    assert_ne!(code, 0);
    assert!(err.contains("line 1: two columns are named \"base_acc_m_s2\""), "{err}");
}

#[test]
fn a_generator_at_the_sample_limit_is_refused_before_it_generates() {
    // duration / dt = 5e7 makes 5e7 + 1 samples (one at t = 0): one above the record limit.
    let g = |duration: &str| {
        format!(
            "name = \"g\"\n[[records]]\nname = \"n\"\ngenerator = {{ kind = \"white-noise\", band_hz = [0.5, 20.0], rms_m_s2 = 0.5, duration_s = {duration}, dt_s = 0.005, seed = 1 }}\n"
        )
    };
    let limit = seismic::record::MAX_SAMPLES;
    let e = Scenario::parse(&g("250000.0"), Path::new("g.toml")).unwrap_err().to_string();
    assert!(e.contains(&format!("duration_s / dt_s + 1 = {} samples", limit + 1)), "{e}");
    // One sample fewer is accepted (and not generated here).
    assert!(Scenario::parse(&g("249999.995"), Path::new("g.toml")).is_ok());
}
