//! Benchmarks of the many-flight jobs (docs/performance.md, "The many-flight jobs"): the optima of the five
//! evaluate VNs searched one by one and stepped together through the batch, their attack margins one by one
//! and together, the evaluation of one javelin at the default VNs, and the q-fixed map's CSV.
//! Run with `cargo bench --no-default-features --features bench --bench jobs`; the pairs run on one thread,
//! so that a pair's two figures compare the same work.
use criterion::{Criterion, criterion_group, criterion_main};
use javelin::catalog;
use javelin::evaluate;
use javelin::flight::{Environment, Release};
use javelin::optimise::{self, OptimiseOptions};
use std::time::Duration;

const VNS: [f64; 5] = [24.0, 26.0, 28.0, 30.0, 32.0];

fn starts() -> Vec<Release> {
    VNS.iter().map(|&vn| evaluate::start(vn, 1.8)).collect()
}

fn optima(c: &mut Criterion) {
    let env = Environment::default();
    let opts = OptimiseOptions::default();
    for name in ["apollo-men-800", "aerodyne-ladies-600"] {
        let model = catalog::bundled(name).expect("bundled");
        let starts = starts();
        c.bench_function(&format!("jobs/{name} optima of 5 VNs, one by one, one thread"), |b| {
            b.iter(|| starts.iter().map(|r| optimise::optimise(&*model, r, &env, &opts)).collect::<Vec<_>>())
        });
        c.bench_function(&format!("jobs/{name} optima of 5 VNs, together, one thread"), |b| {
            b.iter(|| optimise::optimise_many(&*model, &starts, &env, &opts))
        });
    }
}

fn margins(c: &mut Criterion) {
    let env = Environment::default();
    let model = catalog::bundled("apollo-men-800").expect("bundled");
    let opts = OptimiseOptions::default();
    let tasks: Vec<(Release, f64)> = optimise::optimise_many(&*model, &starts(), &env, &opts)
        .into_iter()
        .zip(starts())
        .flat_map(|(o, s)| {
            let best = s.with_technique(o.expect("optimum").optimum.technique());
            [(best, -1.0), (best, 1.0)]
        })
        .collect();
    c.bench_function("jobs/attack margins of 5 VNs, one by one, one thread", |b| {
        b.iter(|| tasks.iter().map(|(r, d)| evaluate::attack_margin(&*model, r, &env, *d)).collect::<Vec<_>>())
    });
    c.bench_function("jobs/attack margins of 5 VNs, together, one thread", |b| {
        b.iter(|| evaluate::attack_margins(&*model, &tasks, &env))
    });
}

fn evaluation(c: &mut Criterion) {
    let env = Environment::default();
    let model = catalog::bundled("apollo-men-800").expect("bundled");
    let against = catalog::bundled("old-rules-men-800").expect("bundled");
    let speeds = evaluate::Speeds::default();
    c.bench_function("jobs/evaluate at the default VNs (24:32:5), two javelins, all cores", |b| {
        b.iter(|| evaluate::evaluate(&*model, &*against, &speeds, 1.8, &env).expect("evaluates"))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    targets = optima, margins, evaluation
}
criterion_main!(benches);
