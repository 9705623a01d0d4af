//! Benchmarks for the questions users bring (docs/performance.md): `throws` with the fit on 100 and on
//! 100 000 throws (the documented maximum, docs/bad-input.md), spreads of 10 000 draws and the yardstick's of
//! 100 000, a robust optimisation with 2 000 draws, `evaluate` over 6 speeds.
//! Run with `cargo bench --no-default-features --features bench --bench questions`; figures go in
//! docs/performance.md.
use criterion::{Criterion, criterion_group, criterion_main};
use javelin::aero::Scaled;
use javelin::catalog;
use javelin::evaluate;
use javelin::flight::{Environment, Release, Settings};
use javelin::optimise::OptimiseOptions;
use javelin::spread;
use javelin::throws::{self, Javelins, ReadOptions};
use std::time::Duration;

/// `n` throws by `athletes` throwers, flown with CL x 0.97 and CD x 1.05 plus up to 0.5 m of
/// deterministic noise on the tape, as a throws file.
fn throws_file(n: usize, athletes: usize) -> String {
    let model = catalog::bundled("apollo-men-800").expect("bundled");
    let scaled = Scaled { inner: &*model, lift: 0.97, drag: 1.05 };
    let releases: Vec<Release> = (0..n)
        .map(|i| {
            let f = i as f64;
            Release {
                speed_mps: 25.0 + (i % 5) as f64 + 0.3 * (f * 0.7).sin(),
                speed_kind: javelin::flight::SpeedKind::AtRelease,
                angle_deg: 33.0 + 4.0 * (f * 1.3).sin(),
                attack_deg: 2.0 + 5.0 * (f * 0.9).cos(),
                pitch_rate_dps: 10.0 * (f * 2.1).sin(),
                height_m: 1.8,
                wind_mps: 0.0,
            }
        })
        .collect();
    let flown = javelin::batch::fly_many_par(&scaled, &releases, &Environment::default(), &Settings::summary_only());
    let mut t = String::from("athlete,release_speed_mps,angle_deg,attack_deg,pitch_rate_dps,height_m,distance_m\n");
    for (i, (r, l)) in releases.iter().zip(flown).enumerate() {
        let noise = if n > 100 { 0.5 * (i as f64 * 12.9898).sin() } else { 0.0 };
        let d = l.expect("flies").range_m + noise;
        let (v, a, k, q, z) = (r.speed_mps, r.angle_deg, r.attack_deg, r.pitch_rate_dps, r.height_m);
        t += &format!("T{},{v},{a},{k},{q},{z},{d}\n", i % athletes);
    }
    t
}

/// Reads, flies, sums up and fits a throws file, as `javelin throws` does.
fn read_and_analyse(text: &str) -> throws::Report {
    let find = |k: &str| catalog::find(k);
    let t = throws::parse(text, "bench.csv", &ReadOptions::default()).expect("reads");
    let j: Javelins = Javelins::resolve(&t.throws, "apollo-men-800", "bench.csv", &find).expect("found");
    throws::analyse(&t.throws, &j, "apollo-men-800", "bench.csv", throws::BadRows::Refuse, &|_| {}).expect("flies")
}

fn throws_fit(c: &mut Criterion) {
    for (n, athletes) in [(100, 5), (100_000, 200)] {
        let text = throws_file(n, athletes);
        let r = read_and_analyse(&text);
        let fit = r.models[0].fit.expect("fit");
        println!(
            "throws: {n} throws, {} flights, lift {:.5} drag {:.5} (flown with 0.97, 1.05)",
            r.flights, fit.lift_factor, fit.drag_factor
        );
        c.bench_function(&format!("throws/{n} throws, {athletes} athletes, with the fit"), |b| {
            b.iter(|| read_and_analyse(&text))
        });
    }
}

fn spreads(c: &mut Criterion) {
    let env = Environment::default();
    for name in ["apollo-men-800", "aerodyne-ladies-600"] {
        let model = catalog::bundled(name).expect("bundled");
        let release = Release { speed_mps: if name.contains("ladies") { 25.0 } else { 30.0 }, ..Release::default() };
        c.bench_function(&format!("spread/{name} 10000 draws, two cores"), |b| {
            b.iter(|| {
                spread::spread(
                    &*model,
                    &release,
                    &env,
                    spread::Draws { sd: &spread::DEFAULT_SD, n: 10_000, seed: 1 },
                    &|_, _| {},
                )
                .expect("spread")
            })
        });
    }
    // The held-out check's spread (benches/yardstick/run.sh): 100 000 draws of docs/variability.md's example.
    let old_rules = catalog::bundled("old-rules-men-800").expect("bundled");
    let release = Release { angle_deg: 25.0, attack_deg: -3.0, ..Release::default() };
    // (The yardstick's standard deviations are the default ones.)
    let sd = spread::DEFAULT_SD;
    let mut g = c.benchmark_group("spread");
    g.sample_size(10);
    g.bench_function("old-rules-men-800 100000 draws (the yardstick's), two cores", |b| {
        b.iter(|| {
            spread::spread(&*old_rules, &release, &env, spread::Draws { sd: &sd, n: 100_000, seed: 1 }, &|_, _| {})
                .expect("spread")
        })
    });
    g.finish();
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

fn profile_table(c: &mut Criterion) {
    let text = catalog::bundled_text("apollo-men-800-profile").expect("bundled");
    let p = javelin::profile::Profile::from_toml(text, "bench").expect("reads");
    c.bench_function("profile/the table computed from the Apollo profile", |b| {
        b.iter(|| p.model(&javelin::profile::CALIBRATED, javelin::aero::ModelSource::Made { origin: "bench".into() }))
    });
}

/// `design --optimise` as the command runs it: the search from the Apollo profile over the five evaluate VNs
/// (docs/design.md: within a minute on two cores).
fn design_search(c: &mut Criterion) {
    let text = catalog::bundled_text("apollo-men-800-profile").expect("bundled");
    let p = javelin::profile::Profile::from_toml(text, "bench").expect("reads");
    let speeds = [24.0, 26.0, 28.0, 30.0, 32.0];
    c.bench_function("design/--optimise from the Apollo profile, 5 VNs", |b| {
        b.iter(|| {
            javelin::design::optimise_design(&p, &javelin::profile::CALIBRATED, &speeds, 300, &|_, _| {})
                .expect("legal")
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(5));
    targets = throws_fit, spreads, evaluation, profile_table, design_search
}
criterion_main!(benches);
