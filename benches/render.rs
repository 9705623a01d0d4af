//! Rendering each screen headless into the framebuffer (docs/performance.md: at most 5 ms), with the flight,
//! optimisation and map computed beforehand. Run with `cargo bench --no-default-features --bench render`.
use criterion::{Criterion, criterion_group, criterion_main};
use javelin::testing::fb::{Frame, Ink};
use javelin::testing::headless::{self, ShotOptions};
use javelin::testing::screens::Session;
use std::hint::black_box;

fn screens(c: &mut Criterion) {
    let mut g = c.benchmark_group("render");
    for screen in headless::SHOT_SCREENS {
        let app = headless::shot(Session::bundled(), screen, &ShotOptions::default()).expect("screen");
        let mut frame = Frame::new();
        g.bench_function(screen, |b| {
            b.iter(|| {
                app.draw(black_box(&mut frame));
                frame.get(0, 0)
            })
        });
    }
    let app = headless::shot(Session::bundled(), "graph", &ShotOptions::default()).expect("graph");
    g.bench_function("graph + PNG encode", |b| {
        b.iter(|| app.render().png(Ink::Colour { phase: 0 }, 1).expect("png").len())
    });
    g.bench_function("frame to RGBA (window texture)", |b| {
        let f = app.render();
        b.iter(|| f.to_rgba(0).len())
    });
    g.finish();
}

criterion_group!(benches, screens);
criterion_main!(benches);
