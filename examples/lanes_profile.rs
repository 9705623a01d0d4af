//! What the pieces of a step cost: the latency of atan2 and sin_cos on one f64 (a chain of dependent calls,
//! as the single flight has), their throughput on a lane group (as the batch path has), and one right-hand
//! side of the single flight (RK4 steps without the landing, from `propagate`). Best of five rounds.
use javelin::catalog;
use javelin::flight::{Environment, Release, propagate};
use javelin::testing::lanes::{self, LANES, Lanes};
use std::hint::black_box;

fn best(f: impl Fn() -> f64) -> f64 {
    (0..5).map(|_| f()).fold(f64::INFINITY, f64::min)
}

#[target_feature(enable = "avx2,fma")]
fn pieces() {
    let n = 5_000_000u32;
    let per = |t: std::time::Instant| t.elapsed().as_secs_f64() * 1e9 / f64::from(n);
    // Each call's input depends on the last one's output: the latency.
    let atan_latency = best(|| {
        let (t, mut y) = (std::time::Instant::now(), 0.3);
        for _ in 0..n {
            y = lanes::atan2(y, 1.7) * 0.5 + 0.1;
        }
        black_box(y);
        per(t)
    });
    let sin_latency = best(|| {
        let (t, mut x) = (std::time::Instant::now(), 0.3);
        for _ in 0..n {
            let (s, c) = lanes::sin_cos(x);
            x = s * 0.5 + c * 0.25;
        }
        black_box(x);
        per(t)
    });
    // Independent lane groups: the throughput.
    let x: Lanes = Lanes(std::array::from_fn(|i| 20.0 + i as f64));
    let y: Lanes = Lanes(std::array::from_fn(|i| 3.0 - i as f64));
    let atan_group = best(|| {
        let t = std::time::Instant::now();
        for _ in 0..n {
            black_box(lanes::atan2(black_box(y), black_box(x)));
        }
        per(t)
    });
    let sin_group = best(|| {
        let t = std::time::Instant::now();
        for _ in 0..n {
            black_box(lanes::sin_cos(black_box(y)));
        }
        per(t)
    });
    println!("atan2: {atan_latency:.1} ns latency on one f64, {atan_group:.1} ns a group of {LANES}");
    println!("sin_cos: {sin_latency:.1} ns latency on one f64, {sin_group:.1} ns a group of {LANES}");
}

fn main() {
    if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU has AVX2 and FMA (checked just above).
        unsafe { pieces() }
    }
    let model = catalog::bundled("apollo-men-800").expect("bundled");
    let (release, env) = (Release::default(), Environment::default());
    // 80 steps of 0.05 s (the default flight's length), four right-hand sides each, no landing search.
    let eval = best(|| {
        let t = std::time::Instant::now();
        for _ in 0..20_000 {
            black_box(propagate(&*model, black_box(&release), &env, 4.0, 0.05).expect("flies"));
        }
        t.elapsed().as_secs_f64() * 1e9 / (20_000.0 * 320.0)
    });
    println!(
        "one right-hand side of the single flight (in RK4 steps): {eval:.1} ns; 325 a flight: {:.1} us",
        eval * 325.0 / 1000.0
    );
}
