//! Flies 1024 typical releases through the batch path many times: a target for `perf record`. The argument is a
//! bundled model's name (`apollo-men-800` by default) or a model file's path.
use javelin::flight::{Environment, Release, Settings};
use javelin::{batch, catalog};

fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "apollo-men-800".into());
    // A bundled model's name, or a model file's path (a model of one's own, or a variant to compare).
    let model = catalog::bundled(&name)
        .or_else(|| catalog::load_path(std::path::Path::new(&name)).ok())
        .expect("a bundled model's name or a model file");
    let mut releases = Vec::new();
    for a in 0..16 {
        for k in 0..16 {
            for q in 0..4 {
                releases.push(Release {
                    angle_deg: 25.0 + 20.0 * f64::from(a) / 15.0,
                    attack_deg: -5.0 + 20.0 * f64::from(k) / 15.0,
                    pitch_rate_dps: -20.0 + 40.0 * f64::from(q) / 3.0,
                    ..Release::default()
                });
            }
        }
    }
    let (mut best, mut sum) = (f64::INFINITY, 0.0);
    // The best of ten rounds: the machine is shared, and the fastest round is the code's own speed. Under
    // `valgrind --tool=callgrind` (instructions, repeatable), ROUNDS=1 is enough.
    let rounds: usize = std::env::var("ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(10);
    for _ in 0..rounds {
        let t = std::time::Instant::now();
        for _ in 0..20 {
            for l in batch::fly_many(&*model, &releases, &Environment::default(), &Settings::summary_only())
                .into_iter()
                .flatten()
            {
                sum += l.range_m;
            }
        }
        best = best.min(t.elapsed().as_secs_f64() * 1e6 / (20.0 * releases.len() as f64));
    }
    println!("{name}: {best:.2} us a flight (best of {rounds} rounds; checksum {sum:.3})");
}
