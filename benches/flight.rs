//! Benchmarks for docs/performance.md: one flight, one optimisation, range maps.
//! Run with `cargo bench --no-default-features --bench flight`; figures go in docs/performance.md.
use criterion::{Criterion, criterion_group, criterion_main};
use javelin::flight::{Environment, Release, Settings, simulate};
use javelin::inputs::Var;
use javelin::optimise::{self, Axis, OptimiseOptions};
use javelin::{batch, catalog};
use std::hint::black_box;
use std::time::Duration;

fn one_flight(c: &mut Criterion) {
    let model = catalog::bundled("apollo-men-800").expect("bundled");
    let release = Release::default();
    let env = Environment::default();
    // The default step's error against a converged answer (RK4 at 0.5 ms), printed beside the timing.
    let at = |dt_s: f64| {
        let s = Settings { dt_s, ..Settings::summary_only() };
        simulate(&*model, &release, &env, &s).expect("flies").summary.range_m
    };
    let err_mm = (at(Settings::default().dt_s) - at(0.0005)).abs() * 1000.0;
    println!(
        "flight: default step {} s, range {:.4} m, error against converged {err_mm:.4} mm",
        Settings::default().dt_s,
        at(0.04)
    );
    let summary = Settings::summary_only();
    c.bench_function("flight/apollo-men-800 summary", |b| {
        b.iter(|| simulate(&*model, black_box(&release), &env, &summary).expect("flies").summary.range_m)
    });
    let full = Settings::default();
    c.bench_function("flight/apollo-men-800 with samples", |b| {
        b.iter(|| simulate(&*model, black_box(&release), &env, &full).expect("flies").samples.len())
    });
}

/// 1024 releases around a typical throw (psi 25-45 deg, alpha_K -5-15 deg, q -20-20 deg/s).
fn typical_releases() -> Vec<Release> {
    let mut out = Vec::with_capacity(1024);
    for a in 0..16 {
        for k in 0..16 {
            for q in 0..4 {
                out.push(Release {
                    angle_deg: 25.0 + 20.0 * f64::from(a) / 15.0,
                    attack_deg: -5.0 + 20.0 * f64::from(k) / 15.0,
                    pitch_rate_dps: -20.0 + 40.0 * f64::from(q) / 3.0,
                    ..Release::default()
                });
            }
        }
    }
    out
}

/// The batch path against the scalar yardstick (the single flight in a loop), one thread, per flight.
fn batch(c: &mut Criterion) {
    let env = Environment::default();
    let releases = typical_releases();
    let summary = Settings::summary_only();
    let mut g = c.benchmark_group("batch");
    g.throughput(criterion::Throughput::Elements(releases.len() as u64));
    // Every bundled model (tables and profiles); the scalar yardstick for the two javelins of the original.
    for name in catalog::BUNDLED.iter().chain(&catalog::BUNDLED_PROFILES).map(|(name, _)| *name) {
        let model = catalog::bundled(name).expect("bundled");
        g.bench_function(format!("{name} 1024 flights, batch, one thread"), |b| {
            b.iter(|| batch::fly_many(&*model, black_box(&releases), &env, &summary).len())
        });
        if !["apollo-men-800", "aerodyne-ladies-600"].contains(&name) {
            continue;
        }
        g.bench_function(format!("{name} 1024 flights, scalar yardstick, one thread"), |b| {
            b.iter(|| {
                black_box(&releases)
                    .iter()
                    .map(|r| simulate(&*model, r, &env, &summary).map_or(0.0, |f| f.summary.range_m))
                    .sum::<f64>()
            })
        });
    }
    g.finish();
}

fn optimisation(c: &mut Criterion) {
    let env = Environment::default();
    for (name, vn, z0) in [("apollo-men-800", 30.0, 1.8), ("aerodyne-ladies-600", 25.0, 1.7)] {
        let model = catalog::bundled(name).expect("bundled");
        let release = Release { speed_mps: vn, height_m: z0, ..Release::default() };
        let opts = OptimiseOptions::default();
        let free = [Var::Angle, Var::Attack, Var::PitchRate];
        c.bench_function(&format!("optimise/{name} search"), |b| {
            b.iter(|| {
                optimise::search(&*model, black_box(&release), &env, &free, optimise::Accept::Any, opts.max_flights).1
            })
        });
        c.bench_function(&format!("optimise/{name} with sensitivities"), |b| {
            b.iter(|| optimise::optimise(&*model, black_box(&release), &env, &opts).expect("optimises").gain_m)
        });
    }
}

fn maps(c: &mut Criterion) {
    let model = catalog::bundled("apollo-men-800").expect("bundled");
    let env = Environment::default();
    let base = Release::default();
    let x = Axis { var: Var::Angle, from: 20.0, to: 50.0, n: 101 };
    let y = Axis { var: Var::Attack, from: -15.0, to: 25.0, n: 101 };
    let mut g = c.benchmark_group("map");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("101x101 angle x attack, q fixed", |b| {
        b.iter(|| {
            optimise::range_map(
                &*model,
                &env,
                &optimise::MapGrid { base, x, y },
                optimise::MapPitchRate::AsGiven,
                &|_, _| {},
            )
            .expect("maps")
            .flights
        })
    });
    g.bench_function("101x101 angle x attack, q optimised", |b| {
        b.iter(|| {
            optimise::range_map(
                &*model,
                &env,
                &optimise::MapGrid { base, x, y },
                optimise::MapPitchRate::Optimised,
                &|_, _| {},
            )
            .expect("maps")
            .flights
        })
    });
    g.finish();
}

criterion_group!(benches, one_flight, batch, optimisation, maps);
criterion_main!(benches);
