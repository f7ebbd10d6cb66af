//! Cost per Newmark step of the paper's 4-DOF model under Kobe (nonlinear and linear pendulum)
//! and of the bare building, reported as steps per second by criterion (elements = design
//! steps): the general driver (`general`), the fixed-size path a single `seismic run` takes
//! (`single`), four designs stepped in lockstep lanes (`lanes`), and where the CPU has AVX-512
//! eight (`lanes8`, as a sweep steps them there); HHT-α (α = −0.1) on the nonlinear model by the
//! general driver (`hht/general`) and on the fixed-size path (`hht/single`).
//! One thread throughout (no rayon inside a run; `RAYON_NUM_THREADS` changes nothing).

#[path = "../tests/common/designs.rs"]
mod designs;

use std::path::Path;

use designs::design;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use seismic::app;
use seismic::metrics::{Layout, ResponseRecorder};
use seismic::model::{Equations, Model, Structure};
use seismic::scenario::{IntegratorName, Scenario};
use seismic::solver::{hht, transient, Newmark, NewmarkSettings};

fn benches(c: &mut Criterion) {
    let s = Scenario::load(Path::new("scenarios/kobe.toml")).unwrap();
    let ground = app::load_records(&s).unwrap().remove(0);
    let mut group = c.benchmark_group("newmark_kobe");
    group.sample_size(20);
    for (label, equations) in [("nonlinear", Equations::Nonlinear), ("linear", Equations::Linear)] {
        let mut analysis = s.analysis.clone();
        analysis.equations = equations;
        let model = Structure::new(&s.building, design(&s, 1.0), equations, 9.81).unwrap();
        let n = app::substeps(&model, ground.dt_s(), None);
        let steps = ground.step_count(n) as u64;
        group.throughput(Throughput::Elements(steps));
        // The general driver commits each step to the model it is given: its own copy.
        let mut own = model.clone();
        group.bench_function(format!("{label}/general"), |b| {
            b.iter(|| {
                let mut rec = ResponseRecorder::new(Layout::of(&own, 2), own.dof_count(), None);
                Newmark::new(NewmarkSettings::default()).integrate(&mut own, &ground, n, &mut rec).unwrap()
            })
        });
        group.bench_function(format!("{label}/single"), |b| {
            b.iter(|| {
                let mut rec = ResponseRecorder::new(Layout::of(&model, 2), model.dof_count(), None);
                app::simulate(&model, &ground, n, &analysis, &mut rec).unwrap()
            })
        });
        // Four designs of a sweep (mass ratios 1, 1.1, 1.2 and 1.3 times the paper's) at one step.
        let designs: Vec<Structure> = [1.0, 1.1, 1.2, 1.3]
            .iter()
            .map(|&k| Structure::new(&s.building, design(&s, k), equations, 9.81).unwrap())
            .collect();
        let lanes: Vec<&Structure> = designs.iter().collect();
        group.throughput(Throughput::Elements(4 * steps));
        group.bench_function(format!("{label}/lanes"), |b| {
            b.iter(|| app::simulate_lanes(&lanes, &ground, n, &analysis).unwrap().unwrap())
        });
        // The same four designs twice (the same work a lane) in AVX-512's eight lanes.
        if seismic::lanes::width() == 8 {
            let lanes: Vec<&Structure> = designs.iter().chain(&designs).collect();
            group.throughput(Throughput::Elements(8 * steps));
            group.bench_function(format!("{label}/lanes8"), |b| {
                b.iter(|| app::simulate_lanes(&lanes, &ground, n, &analysis).unwrap().unwrap())
            });
        }
    }
    let model = Structure::new(&s.building, design(&s, 1.0), Equations::Nonlinear, 9.81).unwrap();
    let n = app::substeps(&model, ground.dt_s(), None);
    let mut analysis = s.analysis.clone();
    (analysis.integrator, analysis.alpha) = (IntegratorName::Hht, -0.1);
    group.throughput(Throughput::Elements(ground.step_count(n) as u64));
    let mut own = model.clone();
    group.bench_function("hht/general", |b| {
        b.iter(|| {
            let mut rec = ResponseRecorder::new(Layout::of(&own, 2), own.dof_count(), None);
            let driver = NewmarkSettings::default().driver();
            transient::integrate(&mut own, &hht(-0.1), &driver, &ground, n, &mut rec).unwrap()
        })
    });
    group.bench_function("hht/single", |b| {
        b.iter(|| {
            let mut rec = ResponseRecorder::new(Layout::of(&model, 2), model.dof_count(), None);
            app::simulate(&model, &ground, n, &analysis, &mut rec).unwrap()
        })
    });
    let bare = Structure::bare(&s.building, 9.81).unwrap();
    let n = app::substeps(&bare, ground.dt_s(), None);
    group.throughput(Throughput::Elements(ground.step_count(n) as u64));
    group.bench_function("bare/single", |b| {
        b.iter(|| {
            let mut rec = ResponseRecorder::new(Layout::of(&bare, 2), bare.dof_count(), None);
            app::simulate(&bare, &ground, n, &s.analysis, &mut rec).unwrap()
        })
    });
    group.finish();
}

// No plots: criterion's plotters backend finds no font beside the project's own plotters set-up.
criterion_group! {
    name = integrator;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(integrator);
