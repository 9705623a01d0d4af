//! Times the parts of a 10 000-draw spread of the default release: drawing the releases, flying them on one
//! thread and on all cores, summarising; then the whole `spread::spread`. Each the best of 20 rounds (the
//! machine is shared: the fastest round is the code's own speed).
use javelin::flight::{Environment, Release};
use javelin::{catalog, optimise, spread};
use std::time::Instant;

fn best_ms<T>(mut f: impl FnMut() -> T) -> f64 {
    (0..20)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(f());
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "apollo-men-800".into());
    let model = catalog::bundled(&name).expect("bundled");
    let (env, base, sd) = (Environment::default(), Release::default(), &spread::DEFAULT_SD);
    let releases = spread::draws(&base, sd, 10_000, 1);
    let landings = optimise::landings(&*model, &releases, &env, optimise::Threads::All);
    let flown: Vec<spread::Draw> =
        releases.iter().zip(&landings).map(|(r, l)| spread::Draw { release: *r, outcome: *l }).collect();
    let draw = best_ms(|| spread::draws(&base, sd, 10_000, 1));
    let one = best_ms(|| optimise::landings(&*model, &releases, &env, optimise::Threads::This));
    let all = best_ms(|| optimise::landings(&*model, &releases, &env, optimise::Threads::All));
    let summary = best_ms(|| spread::summarise(flown.clone(), sd, 1));
    let whole = best_ms(|| {
        spread::spread(&*model, &base, &env, spread::Draws { sd, n: 10_000, seed: 1 }, &|_, _| {}).expect("spread")
    });
    println!(
        "{name}: draws {draw:.2} ms, flights {one:.2} ms on one thread, {all:.2} ms on all cores, \
         summary {summary:.2} ms; the whole spread {whole:.2} ms"
    );
}
