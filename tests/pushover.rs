//! `seismic pushover` against closed forms: the elastic slope of a load pattern, the post-yield
//! slope of a storey under P-Delta, and the peak base shear of an elastic-perfectly-plastic
//! building.

use std::path::Path;

use nalgebra::{DMatrix, DVector};
use seismic::app::{pushover, PushoverReport};
use seismic::scenario::Scenario;

fn push(text: &str) -> PushoverReport {
    pushover(&Scenario::parse(text, Path::new("pushover.toml")).unwrap()).unwrap()
}

#[test]
fn elastic_slope_is_the_lateral_stiffness_of_the_pattern() {
    // Uniform pattern p = m / Σm on linear storeys: the roof moves (K⁻¹ p)_3 per newton of
    // base shear, K the storeys' tridiagonal matrix built here by hand.
    let (m, k) = ([2.0e5, 2.0e5, 1.6e5], [1.6e8, 1.4e8, 1.0e8]);
    let r = push(
        "name = \"p\"\n[building]\nfloor_masses_kg = [2.0e5, 2.0e5, 1.6e5]\nstorey_stiffness_n_per_m = [1.6e8, 1.4e8, 1.0e8]\nstorey_height_m = 3.5\ndamping_ratios = [0.02, 0.02, 0.02]\n[pushover]\npattern = \"uniform\"\ntarget_roof_drift_ratio = 0.01\nsteps = 10\n",
    );
    let kk = DMatrix::from_row_slice(3, 3, &[k[0] + k[1], -k[1], 0.0, -k[1], k[1] + k[2], -k[2], 0.0, -k[2], k[2]]);
    let total: f64 = m.iter().sum();
    let p = DVector::from_iterator(3, m.iter().map(|v| v / total));
    let flexibility = kk.try_inverse().unwrap() * p;
    let slope = 1.0 / flexibility[2];
    for point in &r.capacity.points[1..] {
        let got = point.base_shear_n / point.roof_displacement_m;
        assert!((got / slope - 1.0).abs() < 1e-9, "{got} vs {slope}");
    }
}

#[test]
fn post_yield_slope_under_p_delta_is_b_k_less_p_over_h() {
    // One bilinear storey: V = b k d + f_y (1 - b) - P d / h once yielded, P = g m.
    let (m, k, h, fy, b) = (5.0e5, 1.0e8, 4.0, 2.0e6, 0.05);
    let r = push(&format!(
        "name = \"p\"\n[building]\nfloor_masses_kg = [{m:?}]\nstorey_stiffness_n_per_m = [{k:?}]\nstorey_height_m = {h:?}\ndamping_ratios = [0.02]\np_delta = true\n[building.hysteresis]\nmodel = \"bilinear\"\nyield_force_n = {fy:?}\npost_yield_ratio = {b:?}\n[pushover]\ntarget_roof_drift_ratio = 0.02\nsteps = 400\n"
    ));
    let p = 9.81 * m;
    let pts = &r.capacity.points;
    let (a, z) = (&pts[300], &pts[400]);
    let slope = (z.base_shear_n - a.base_shear_n) / (z.roof_displacement_m - a.roof_displacement_m);
    let exact = b * k - p / h;
    assert!((slope / exact - 1.0).abs() < 1e-9, "{slope} vs {exact}");
    let at_end = b * k * z.roof_displacement_m + fy * (1.0 - b) - p * z.roof_displacement_m / h;
    assert!((z.base_shear_n / at_end - 1.0).abs() < 1e-9);
}

#[test]
fn peak_base_shear_of_an_elastic_perfectly_plastic_building_is_f_y1_less_p_delta() {
    // The ground storey yields first; the peak is V = f_y1 (1 - P_1 / (h_1 k_1)), after which
    // P-Delta makes the curve fall. P_1 = g Σm.
    let (k1, h1, fy1) = (1.6e8, 4.0, 2.0e6);
    let r = push(
        "name = \"p\"\n[building]\nfloor_masses_kg = [2.0e5, 2.0e5, 1.6e5]\nstorey_stiffness_n_per_m = [1.6e8, 1.4e8, 1.0e8]\nstorey_height_m = [4.0, 3.5, 3.5]\ndamping_ratios = [0.02, 0.02, 0.02]\np_delta = true\n[building.hysteresis]\nmodel = \"bilinear\"\nyield_force_n = [2.0e6, 3.0e6, 2.5e6]\npost_yield_ratio = 0.0\n[pushover]\ntarget_roof_drift_ratio = 0.05\nsteps = 2000\n",
    );
    let p1 = 9.81 * (2.0e5 + 2.0e5 + 1.6e5);
    let exact = fy1 * (1.0 - p1 / (h1 * k1));
    // The resolution: one increment of roof displacement on the elastic branch.
    let du = 0.05 * 11.0 / 2000.0;
    let resolution = du * r.capacity.points[1].base_shear_n / r.capacity.points[1].roof_displacement_m;
    let peak = r.capacity.peak_base_shear_n;
    assert!(peak <= exact * (1.0 + 1e-12) && exact - peak <= resolution, "{peak} vs {exact} (± {resolution})");
    let last = r.capacity.points.last().unwrap();
    assert!(last.base_shear_n < 0.9 * peak, "the curve falls after the peak: {}", last.base_shear_n);
}

#[test]
fn pushover_without_storey_heights_is_refused() {
    let text = "name = \"p\"\n[building]\nfloor_masses_kg = [2.0e5]\nstorey_stiffness_n_per_m = [1.0e8]\ndamping_ratios = [0.02]\n[pushover]\n";
    let e = pushover(&Scenario::parse(text, Path::new("p.toml")).unwrap()).unwrap_err().to_string();
    assert!(e.contains("p.toml") && e.contains("storey_height_m"), "{e}");
}
