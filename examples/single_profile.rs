//! Flies the default release many times through the single flight: a target for `perf record`.
use javelin::catalog;
use javelin::flight::{Environment, Release, Settings, simulate};

fn main() {
    let model = catalog::bundled("apollo-men-800").expect("bundled");
    let (release, env, settings) = (Release::default(), Environment::default(), Settings::summary_only());
    let n = 40_000;
    let (mut best, mut sum, mut steps) = (f64::INFINITY, 0.0, 0);
    // The best of ten rounds: the machine is shared, and the fastest round is the code's own speed. Under
    // `valgrind --tool=callgrind` (instructions, repeatable), ROUNDS=1 is enough.
    let rounds: usize = std::env::var("ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(10);
    for _ in 0..rounds {
        let t = std::time::Instant::now();
        for _ in 0..n {
            let f = simulate(&*model, std::hint::black_box(&release), &env, &settings).expect("flies");
            sum += f.summary.range_m;
            steps = f.summary.steps;
        }
        best = best.min(t.elapsed().as_secs_f64() * 1e6 / f64::from(n));
    }
    println!("{best:.2} us a flight (best of {rounds} rounds), {steps} steps (checksum {sum:.3})");
}
