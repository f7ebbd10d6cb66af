//! Cost per Newmark step of a yielding building (issue #28), reported as steps per second by
//! criterion (elements = design steps): the peer's 3-storey building with bilinear storeys,
//! P-Delta, Rayleigh damping and a 2 % TMD (case `three_bilinear_tmd` of
//! tests/data/opensees/inelastic.json: 2 × Chopra's El Centro, 0.002 s steps, exactly the model
//! `peer/opensees_inelastic.py --time` times in OpenSeesPy), against the same building with
//! linear storeys (`linear`) and with Bouc-Wen storeys (`bouc_wen`): the fixed-size path of one
//! `seismic run` (`single`), the general driver (`general`), and four designs (TMD masses 1 to
//! 1.3 times the peer's) in lockstep lanes (`lanes`). One thread throughout.

#[path = "../tests/common/designs.rs"]
mod designs;
#[path = "../tests/common/peer_case.rs"]
mod peer_case;

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use seismic::app;
use seismic::metrics::{Layout, ResponseRecorder};
use seismic::model::{Equations, Model, Structure};
use seismic::record::GroundMotion;
use seismic::scenario::Scenario;
use seismic::solver::Newmark;
use serde_json::{json, Value};

/// The peer case `case` with storeys of `law` and its TMD's mass times `mass_scale`: its
/// scenario, model and record.
fn peer(case: &Value, law: &str, mass_scale: f64) -> (Scenario, Structure, GroundMotion) {
    let mut case = case.clone();
    case["law"] = json!(law);
    if law == "bouc-wen" {
        (case["exponent"], case["beta"], case["gamma"]) = (json!(2.0), json!(0.5), json!(0.5));
    }
    let mass = case["tmd"]["mass_kg"].as_f64().unwrap();
    case["tmd"]["mass_kg"] = json!(mass * mass_scale);
    let s = Scenario::parse(&peer_case::scenario_of(&case), Path::new("bench.toml")).unwrap();
    let model = Structure::new(&s.building, designs::design(&s, 1.0), Equations::Nonlinear, 9.81).unwrap();
    let ground = app::load_records(&s).unwrap().remove(0);
    (s, model, ground)
}

fn benches(c: &mut Criterion) {
    let refs = peer_case::references();
    let case = &refs["cases"]["three_bilinear_tmd"];
    let mut group = c.benchmark_group("inelastic_3storey_tmd");
    group.sample_size(20);
    for (label, law) in [("bilinear", "bilinear"), ("bouc_wen", "bouc-wen"), ("linear", "linear")] {
        let (s, model, ground) = peer(case, law, 1.0);
        let n = app::substeps(&model, ground.dt_s(), s.analysis.step_s);
        group.throughput(Throughput::Elements(ground.step_count(n) as u64));
        group.bench_function(format!("{label}/single"), |b| {
            b.iter(|| {
                let mut rec = ResponseRecorder::new(Layout::of(&model, 3), model.dof_count(), None);
                app::simulate(&model, &ground, n, &s.analysis, &mut rec).unwrap()
            })
        });
        if law == "linear" {
            continue;
        }
        group.bench_function(format!("{label}/general"), |b| {
            b.iter(|| {
                let mut rec = ResponseRecorder::new(Layout::of(&model, 3), model.dof_count(), None);
                Newmark::new(s.analysis.newmark).integrate(&mut model.clone(), &ground, n, &mut rec).unwrap()
            })
        });
        let designs: Vec<Structure> = [1.0, 1.1, 1.2, 1.3].iter().map(|&k| peer(case, law, k).1).collect();
        let lanes: Vec<&Structure> = designs.iter().collect();
        group.throughput(Throughput::Elements(4 * ground.step_count(n) as u64));
        group.bench_function(format!("{label}/lanes"), |b| {
            b.iter(|| app::simulate_lanes(&lanes, &ground, n, &s.analysis).unwrap().unwrap())
        });
    }
    group.finish();
}

// No plots: criterion's plotters backend finds no font beside the project's own plotters set-up.
criterion_group! {
    name = inelastic;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(inelastic);
