//! The building and the fixed-points design against the paper's printed numbers
//! (Table 3, §4.1 equivalent masses) and docs/model.md §1 frequencies.

use seismic::design::{fixed_points, physical_absorber, Tuning};
use seismic::model::{column_storey_stiffness, Building};

fn paper_building() -> Building {
    let k = column_storey_stiffness(4, 190e9, 1.667e-12, 0.210);
    Building::new(vec![3.035, 3.010], vec![k, k], vec![0.025, 0.01]).unwrap()
}

/// Rounds to `digits` decimals, as the paper prints.
fn printed(x: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    (x * s).round() / s
}

#[test]
fn storey_stiffness_and_frequencies_match_model_md() {
    let k = column_storey_stiffness(4, 190e9, 1.667e-12, 0.210);
    assert_eq!(printed(k, 1), 1641.6);
    let f = paper_building().modes().frequencies_hz();
    assert_eq!(printed(f[0], 4), 2.2945);
    assert_eq!(printed(f[1], 4), 5.9960);
}

#[test]
fn equivalent_masses_match_paper_section_4_1() {
    let b = paper_building();
    let modes = b.modes();
    assert_eq!(printed(modes.equivalent_mass(b.mass(), 1, 2).unwrap(), 2), 4.17);
    assert_eq!(printed(modes.equivalent_mass(b.mass(), 2, 2).unwrap(), 2), 10.80);
    // §4.1: m_d1 = 0.5 kg and m_d2 = 0.56 kg for μ1 = 0.12, μ2 = 0.052.
    assert_eq!(printed(0.12 * modes.equivalent_mass(b.mass(), 1, 2).unwrap(), 1), 0.5);
    assert_eq!(printed(0.052 * modes.equivalent_mass(b.mass(), 2, 2).unwrap(), 2), 0.56);
}

#[test]
fn damping_matrix_reproduces_the_modal_ratios() {
    let b = paper_building();
    let modes = b.modes();
    let c = b.damping_matrix();
    for (r, zeta) in [0.025, 0.01].iter().enumerate() {
        let phi = modes.shapes.column(r);
        let cr = (phi.transpose() * &c * phi)[(0, 0)];
        let z = cr / (2.0 * modes.omega_rad_s[r]);
        assert!((z - zeta).abs() < 1e-12, "mode {}: ζ = {z}", r + 1);
    }
}

#[test]
fn fixed_points_column_of_table_3() {
    let b = paper_building();
    let modes = b.modes();
    let w = &modes.omega_rad_s;
    let t1 = fixed_points(0.12);
    let t2 = fixed_points(0.052);
    assert_eq!(printed(t1.frequency_ratio, 3), 0.893);
    assert_eq!(printed(t1.damping_ratio, 3), 0.200);
    assert_eq!(printed(t2.frequency_ratio, 3), 0.951);
    assert_eq!(printed(t2.damping_ratio, 3), 0.136);
    let meq = |mode| b.modes().equivalent_mass(b.mass(), mode, 2).unwrap();
    let pendulum = physical_absorber("pendulum", 2, 0.12 * meq(1), w[0], t1, 9.81).unwrap();
    let (length_m, damping_nms) = (pendulum.parameter("length_m").unwrap(), pendulum.parameter("damping_nms").unwrap());
    assert_eq!(printed(length_m, 3), 0.059);
    assert_eq!(printed(damping_nms, 3), 0.009);
    let spring = physical_absorber("spring-mass", 2, 0.052 * meq(2), w[1], t2, 9.81).unwrap();
    let stiffness_n_per_m = spring.parameter("stiffness_n_per_m").unwrap();
    let damping_ns_per_m = spring.parameter("damping_ns_per_m").unwrap();
    assert_eq!(printed(damping_ns_per_m, 3), 5.478);
    // k_d2 is proportional to M_2^2, which the paper prints as 10.80 (± 0.005 kg): its printed
    // 720.3 N/m is known only to ± 720.3 · 0.005 / 10.80 = ± 0.33 N/m (10.80 kg gives 720.24,
    // the unrounded 10.803 kg gives 720.47).
    let printed_precision = 720.3 * 0.005 / 10.80;
    assert!((stiffness_n_per_m - 720.3).abs() <= printed_precision, "k = {stiffness_n_per_m}");
}

#[test]
fn ga_column_of_table_3_follows_from_its_ratios() {
    // The GA column's pendulum follows from its f and ζ by the same formulas. (Its spring-mass
    // row does not: f2 = 0.899 gives k = 644.2 N/m against the printed 642.5; left to the GA issue.)
    let b = paper_building();
    let w = b.modes().omega_rad_s;
    let p = physical_absorber(
        "pendulum",
        2,
        0.12 * 4.17,
        w[0],
        Tuning { frequency_ratio: 0.854, damping_ratio: 0.2 },
        9.81,
    )
    .unwrap();
    let (length_m, damping_nms) = (p.parameter("length_m").unwrap(), p.parameter("damping_nms").unwrap());
    assert_eq!(printed(length_m, 3), 0.065);
    assert_eq!(printed(damping_nms, 3), 0.010);
}
