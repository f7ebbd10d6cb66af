//! The peer cases of yielding storeys (tests/data/opensees/inelastic.json, written by
//! `peer/opensees_inelastic.py`) as seismic scenarios: shared by tests/inelastic.rs and
//! benches/inelastic.rs, so that both run exactly the model OpenSees ran.
// Each file that includes this module uses part of it.
#![allow(dead_code)]

use std::path::PathBuf;

use serde_json::Value;

/// The repository's root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The OpenSeesPy references, tests/data/opensees/inelastic.json.
pub fn references() -> Value {
    let text = std::fs::read_to_string(root().join("tests/data/opensees/inelastic.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// A JSON list of numbers.
pub fn list(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// Numbers as a TOML list, every digit kept.
pub fn toml_list(v: &[f64]) -> String {
    format!("[{}]", v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", "))
}

/// The scenario of one peer case (its building, storeys and TMD), under Chopra's El Centro in g
/// at the peer's step (a tenth of the record's), Newmark average acceleration.
pub fn scenario_of(case: &Value) -> String {
    let mut t = String::from("name = \"peer\"\n[building]\n");
    t += &format!("floor_masses_kg = {}\n", toml_list(&list(&case["floor_masses_kg"])));
    t += &format!("storey_stiffness_n_per_m = {}\n", toml_list(&list(&case["storey_stiffness_n_per_m"])));
    if let Some(c) = case.get("damping_ns_per_m") {
        // An SDOF's dashpot c = 2 ζ √(k m) is its modal damping ζ.
        let (m, k) = (list(&case["floor_masses_kg"])[0], list(&case["storey_stiffness_n_per_m"])[0]);
        t += &format!("damping_ratios = [{:?}]\n", c.as_f64().unwrap() / (2.0 * (k * m).sqrt()));
    }
    if let Some(r) = case.get("rayleigh") {
        t += &format!("rayleigh = {{ modes = [1, 2], ratios = {} }}\n", toml_list(&list(&r["ratios"])));
    }
    if let Some(h) = case.get("storey_height_m") {
        t += &format!("storey_height_m = {}\np_delta = true\n", toml_list(&list(h)));
    }
    let law = case["law"].as_str().unwrap();
    if law != "linear" {
        t += &format!(
            "[building.hysteresis]\nmodel = \"{law}\"\nyield_force_n = {}\npost_yield_ratio = {}\n",
            toml_list(&list(&case["yield_force_n"])),
            toml_list(&list(&case["post_yield_ratio"]))
        );
        if law == "bouc-wen" {
            t += &format!(
                "exponent = {:?}\nbeta = {:?}\ngamma = {:?}\n",
                case["exponent"].as_f64().unwrap(),
                case["beta"].as_f64().unwrap(),
                case["gamma"].as_f64().unwrap()
            );
        }
    }
    if let Some(tmd) = case.get("tmd") {
        let n = list(&case["floor_masses_kg"]).len();
        t += &format!(
            "[[absorbers]]\nkind = \"spring-mass\"\nfloor = {n}\nmode = 1\ntuning = \"manual\"\nmass_kg = {:?}\nstiffness_n_per_m = {:?}\ndamping_ns_per_m = {:?}\n",
            tmd["mass_kg"].as_f64().unwrap(),
            tmd["stiffness_n_per_m"].as_f64().unwrap(),
            tmd["damping_ns_per_m"].as_f64().unwrap()
        );
    }
    let record = root().join("ground_motions/elcentro_1940_ns_chopra.csv");
    let scale = case.get("scale").and_then(Value::as_f64).unwrap_or(1.0);
    t += &format!(
        "[[records]]\nname = \"chopra\"\nfile = {:?}\nunits = \"g\"\nscale = {scale:?}\n[analysis]\nstep_s = 0.002\nerror_estimate = false\n",
        record.display().to_string()
    );
    t
}
