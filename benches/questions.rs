//! Benchmarks for the questions users bring (SPEC.md section 8): `throws` with the fit on 100 throws, a
//! spread of 10 000 draws, a robust optimisation with 2 000 draws, `evaluate` over 6 speeds.
//! Run with `cargo bench --no-default-features --bench questions`; figures go in the README.
use criterion::{Criterion, criterion_group, criterion_main};
use javelin::aero::Scaled;
use javelin::catalog;
use javelin::evaluate;
use javelin::flight::{Environment, Release, Settings, simulate};
use javelin::optimise::OptimiseOptions;
use javelin::spread;
use javelin::throws::{self, Javelins, ReadOptions};
use std::time::Duration;

/// 100 throws by 5 throwers, flown with CL x 0.97 and CD x 1.05, as a throws file.
fn hundred_throws() -> String {
    let model = catalog::bundled("apollo-men-800").expect("bundled");
    let scaled = Scaled { inner: &*model, lift: 0.97, drag: 1.05 };
    let mut t = String::from("athlete,release_speed_mps,angle_deg,attack_deg,pitch_rate_dps,height_m,distance_m\n");
    for i in 0..100 {
        let f = f64::from(i);
        let r = Release {
            speed_mps: 25.0 + (i % 5) as f64 + 0.3 * (f * 0.7).sin(),
            speed_kind: javelin::flight::SpeedKind::AtRelease,
            angle_deg: 33.0 + 4.0 * (f * 1.3).sin(),
            attack_deg: 2.0 + 5.0 * (f * 0.9).cos(),
            pitch_rate_dps: 10.0 * (f * 2.1).sin(),
            height_m: 1.8,
            wind_mps: 0.0,
        };
        let d =
            simulate(&scaled, &r, &Environment::default(), &Settings::summary_only()).expect("flies").summary.range_m;
        t += &format!(
            "T{},{},{},{},{},{},{d}\n",
            i % 5,
            r.speed_mps,
            r.angle_deg,
            r.attack_deg,
            r.pitch_rate_dps,
            r.height_m
        );
    }
    t
}

fn throws_fit(c: &mut Criterion) {
    let text = hundred_throws();
    let find = |k: &str| catalog::find(k);
    let run = || {
        let t = throws::parse(&text, "bench.csv", &ReadOptions::default()).expect("reads");
        let j: Javelins = Javelins::resolve(&t.throws, "apollo-men-800", "bench.csv", &find).expect("found");
        throws::analyse(&t.throws, &j, "apollo-men-800", "bench.csv", throws::BadRows::Refuse, &|_| {}).expect("flies")
    };
    let r = run();
    let fit = r.models[0].fit.expect("fit");
    println!(
        "throws: {} flights, lift {:.5} drag {:.5} (flown with 0.97, 1.05)",
        r.flights, fit.lift_factor, fit.drag_factor
    );
    c.bench_function("throws/100 throws, 5 athletes, with the fit", |b| b.iter(run));
}

fn spreads(c: &mut Criterion) {
    let env = Environment::default();
    for name in ["apollo-men-800", "aerodyne-ladies-600"] {
        let model = catalog::bundled(name).expect("bundled");
        let release = Release { speed_mps: if name.contains("ladies") { 25.0 } else { 30.0 }, ..Release::default() };
        c.bench_function(&format!("spread/{name} 10000 draws, two cores"), |b| {
            b.iter(|| {
                spread::spread(&*model, &release, &env, &spread::DEFAULT_SD, 10_000, 1, &|_, _| {}).expect("spread")
            })
        });
    }
    let model = catalog::bundled("apollo-men-800").expect("bundled");
    let robust = || {
        let opts = OptimiseOptions::default();
        let (sd, score) = (&spread::DEFAULT_SD, spread::Objective::Score);
        spread::robust_optimum(
            &*model,
            &Release::default(),
            &env,
            &spread::RobustSearch { sd, n: 2000, seed: 1, objective: score },
            &opts,
        )
        .expect("robust")
    };
    println!("robust: {} candidates x 2000 draws", robust().candidates);
    c.bench_function("spread/robust optimisation, 2000 draws, two cores", |b| b.iter(robust));
}

fn evaluation(c: &mut Criterion) {
    let env = Environment::default();
    let model = catalog::bundled("aerodyne-ladies-600").expect("bundled");
    let against = catalog::bundled("apollo-men-800").expect("bundled");
    let speeds = evaluate::Speeds::new(22.0, 32.0, 6).expect("speeds");
    c.bench_function("evaluate/6 speeds x 2 javelins, two cores", |b| {
        b.iter(|| evaluate::evaluate(&*model, &*against, &speeds, 1.8, &env).expect("evaluates"))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(5));
    targets = throws_fit, spreads, evaluation
}
criterion_main!(benches);
