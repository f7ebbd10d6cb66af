//! Throughput of a sweep: the paper's full study (both lines of 31 points, fixed points + GA,
//! El Centro + Kobe, default step control), and the same without the step error estimate.
//! The README's figures: `RAYON_NUM_THREADS=2 cargo bench --bench sweep` (this machine's two
//! cores; the points run in parallel).

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use seismic::scenario::Scenario;

fn benches(c: &mut Criterion) {
    let study = Scenario::load(Path::new("scenarios/paper_study.toml")).unwrap();
    let jobs = seismic::sweep::points(&study).len() * study.sweep.designs.len();
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.throughput(Throughput::Elements(jobs as u64));
    group.bench_function("paper_study", |b| b.iter(|| seismic::sweep::sweep(&study, None, &|_, _| {}).unwrap()));
    // The same study at the starting step alone: the cost of the step error estimate.
    let mut single = study.clone();
    single.analysis.error_estimate = false;
    group.bench_function("paper_study_no_estimate", |b| {
        b.iter(|| seismic::sweep::sweep(&single, None, &|_, _| {}).unwrap())
    });
    group.finish();
}

// No plots: criterion's plotters backend finds no font beside the project's own plotters set-up.
criterion_group! {
    name = sweep;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(sweep);
