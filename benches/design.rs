//! Cost of one evaluation of the paper's design cost (Eq. 16) and of one FRF point, and of a
//! whole GA design, on the paper's case. The README's figures: `RAYON_NUM_THREADS=2 cargo bench
//! --bench design` (the GA scores its population in parallel).

use std::path::Path;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use seismic::design::optim::Cost;
use seismic::design::TuningName;
use seismic::design::{Designer, Tuning};
use seismic::scenario::Scenario;

fn benches(c: &mut Criterion) {
    let s = Scenario::load(Path::new("scenarios/elcentro.toml")).unwrap();
    let designer = Designer::new(&s.building, &s.absorbers, 9.81, 2, &s.design).unwrap();
    let cost = designer.frf_cost(&[None, None]);
    let x = [0.85, 0.2, 0.9, 0.15];
    c.bench_function("frf_cost_eval", |b| b.iter(|| cost.cost(black_box(&x))));
    let tunings =
        [Tuning { frequency_ratio: 0.85, damping_ratio: 0.2 }, Tuning { frequency_ratio: 0.9, damping_ratio: 0.15 }];
    let mut frf = cost.response(&tunings).unwrap();
    c.bench_function("frf_point", |b| b.iter(|| frf.amplitude_ratio(black_box(2.3))));
    let mut group = c.benchmark_group("design");
    group.sample_size(10);
    group.bench_function("ga_paper_case", |b| b.iter(|| designer.design(&|_| TuningName::Ga, None).unwrap()));
    group.bench_function("optimal_paper_case", |b| b.iter(|| designer.design(&|_| TuningName::Optimal, None).unwrap()));
    group.finish();
}

// No plots: criterion's plotters backend finds no font beside the project's own plotters set-up.
criterion_group! {
    name = design;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(design);
