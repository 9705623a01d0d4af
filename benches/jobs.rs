//! Benchmarks of the many-flight jobs (docs/performance.md, "The many-flight jobs"; docs/performance-log.md,
//! "2026-12-24: the many-flight jobs, third round"): the optima of the five evaluate VNs searched one by one and
//! stepped together through the batch, their attack margins one by one and together, the evaluation of one
//! javelin at the default VNs; the optima of 40 athletes' mean releases one by one and together (the athletes of
//! `javelin throws`), `javelin throws` on 2 000 throws of 200 athletes, the fit of lift and drag to 100 throws,
//! evaluate's landing contours (81 x 51, two javelins) and the q-optimised map of 31 x 31 on one thread. The
//! spread, the robust optimum and the design search are in `benches/questions.rs`, the maps of 101 x 101 in
//! `benches/flight.rs`.
//! Run with `cargo bench --no-default-features --features bench --bench jobs`; the pairs run on one thread,
//! so that a pair's two figures compare the same work.
use criterion::{Criterion, criterion_group, criterion_main};
use javelin::catalog;
use javelin::evaluate;
use javelin::flight::{Environment, Release, SpeedKind};
use javelin::inputs::Var;
use javelin::optimise::{self, OptimiseOptions};
use javelin::throws::{self, Javelins, ReadOptions};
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

/// The mean releases of `n` made-up athletes: VN 22 to 31 m/s, angles and attacks of their own.
fn athletes(n: usize) -> Vec<Release> {
    (0..n)
        .map(|a| {
            let f = a as f64;
            Release {
                speed_mps: 22.0 + (a % 10) as f64,
                angle_deg: 30.0 + 4.0 * (f * 0.9).sin(),
                attack_deg: 1.0 + 3.0 * (f * 1.7).cos(),
                pitch_rate_dps: 5.0 * (f * 0.3).sin(),
                height_m: 1.7 + 0.05 * (f * 0.4).cos(),
                ..Release::default()
            }
        })
        .collect()
}

/// `javelin throws`' athletes: their optima one by one (as before this round) and searched together.
fn athletes_optima(c: &mut Criterion) {
    let env = Environment::default();
    let opts = OptimiseOptions::default();
    let model = catalog::bundled("apollo-men-800").expect("bundled");
    let starts = athletes(40);
    c.bench_function("jobs/optima of 40 athletes, one by one, one thread", |b| {
        b.iter(|| starts.iter().map(|r| optimise::optimise(&*model, r, &env, &opts)).collect::<Vec<_>>())
    });
    c.bench_function("jobs/optima of 40 athletes, together, one thread", |b| {
        b.iter(|| optimise::optimise_many(&*model, &starts, &env, &opts))
    });
}

/// A throws file of `athletes` throwers, `each` throws apiece around their mean releases, the distances flown
/// with the men's model (and 0.3 m of made-up tape noise).
fn throws_file(athletes: usize, each: usize) -> String {
    let model = catalog::bundled("apollo-men-800").expect("bundled");
    let env = Environment::default();
    let mut releases = Vec::new();
    for (a, mean) in self::athletes(athletes).into_iter().enumerate() {
        for i in 0..each {
            let f = (a * each + i) as f64;
            let mut r = Release { speed_kind: SpeedKind::AtRelease, ..mean };
            for (var, by) in [(Var::Speed, 0.4), (Var::Angle, 2.0), (Var::Attack, 2.0), (Var::PitchRate, 4.0)] {
                var.set(&mut r, var.get(&mean) + by * (f * (1.3 + var.index() as f64)).sin());
            }
            releases.push((a, r));
        }
    }
    let flown: Vec<Release> = releases.iter().map(|r| r.1).collect();
    let landed = optimise::ranges_of(&*model, &flown, &env);
    let mut t = String::from("athlete,release_speed_mps,angle_deg,attack_deg,pitch_rate_dps,height_m,distance_m\n");
    for (i, ((a, r), d)) in releases.iter().zip(landed).enumerate() {
        let d = d.expect("flies") + 0.3 * (i as f64 * 12.9898).sin();
        t +=
            &format!("A{a},{},{},{},{},{},{d}\n", r.speed_mps, r.angle_deg, r.attack_deg, r.pitch_rate_dps, r.height_m);
    }
    t
}

/// `javelin throws` as the command runs it (read, flown, each athlete's optimum, the fit), all cores; and the
/// fit of lift and drag alone to 100 throws.
fn throws_jobs(c: &mut Criterion) {
    let find = |k: &str| catalog::find(k);
    let text = throws_file(200, 10);
    let t = throws::parse(&text, "bench.csv", &ReadOptions::default()).expect("reads");
    let j = Javelins::resolve(&t.throws, "apollo-men-800", "bench.csv", &find).expect("found");
    c.bench_function("jobs/throws, 2000 throws of 200 athletes (their optima, the fit), all cores", |b| {
        b.iter(|| {
            throws::analyse(&t.throws, &j, "apollo-men-800", "bench.csv", throws::BadRows::Refuse, &|_| {})
                .expect("flies")
        })
    });
    let text = throws_file(10, 10);
    let t = throws::parse(&text, "bench.csv", &ReadOptions::default()).expect("reads");
    let own: Vec<&throws::Throw> = t.throws.iter().collect();
    let model = catalog::bundled("apollo-men-800").expect("bundled");
    let env = Environment::default();
    c.bench_function("jobs/the fit of lift and drag to 100 throws, all cores", |b| {
        b.iter(|| throws::fit_lift_drag(&*model, &own, &env).expect("fits"))
    });
}

/// Evaluate's landing contours (the report's 81 x 51 grids of both javelins) and a q-optimised map.
fn grids(c: &mut Criterion) {
    let env = Environment::default();
    let model = catalog::bundled("apollo-men-800").expect("bundled");
    let against = catalog::bundled("old-rules-men-800").expect("bundled");
    let angles = optimise::Axis { var: Var::Angle, from: 15.0, to: 55.0, n: 81 };
    let attacks = optimise::Axis { var: Var::Attack, from: -20.0, to: 30.0, n: 51 };
    c.bench_function("jobs/evaluate's landing contours, 81 x 51, two javelins, all cores", |b| {
        b.iter(|| [&*model, &*against].map(|m| evaluate::landing_grid(m, 28.0, 1.8, &env, angles, attacks)))
    });
    let grid = optimise::MapGrid {
        base: Release::default(),
        x: optimise::Axis::new(Var::Angle, 20.0, 50.0, 31).expect("axis"),
        y: optimise::Axis::new(Var::Attack, -10.0, 20.0, 31).expect("axis"),
    };
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("a pool");
    c.bench_function("jobs/map 31 x 31, q optimised, one thread", |b| {
        b.iter(|| {
            one.install(|| {
                optimise::range_map(&*model, &env, &grid, optimise::MapPitchRate::Optimised, &|_, _| {}).expect("map")
            })
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    targets = optima, margins, evaluation, athletes_optima, throws_jobs, grids
}
criterion_main!(benches);
