//! The scenario's own design at scaled mass ratios: several designs of one layout, as a sweep
//! makes them (shared by tests/lanes.rs and benches/integrator.rs).

use seismic::design::{Designer, MassSpec};
use seismic::model::Absorber;
use seismic::scenario::Scenario;

/// The scenario's design (its own tuning rules) at `scale` times its mass ratios.
pub fn design(s: &Scenario, scale: f64) -> Vec<Absorber> {
    let mut specs = s.absorbers.clone();
    for a in &mut specs {
        if let MassSpec::Ratio(mu) = a.mass {
            a.mass = MassSpec::Ratio(mu * scale);
        }
    }
    let a = &s.analysis;
    let designer = Designer::new(&s.building, &specs, a.gravity_m_s2, a.response_floor, &s.design).unwrap();
    designer.design(&|i| specs[i].tuning, None).unwrap().absorbers.iter().map(|d| d.absorber).collect()
}
