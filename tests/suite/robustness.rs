//! Properties over random input, from a seeded generator (a failure prints the case; the seed replays it):
//! every flight that succeeds ends with its lower end on the ground and a finite range; every mutated model
//! file that loads flies or says why; a monkey typing any Unicode into the whole program leaves it
//! answering keys. (A generator of our own rather than proptest: the properties are the same, and a fresh
//! `cargo test` stays within its three minutes.)
use javelin::catalog;
use javelin::flight::{Environment, Release, Settings, simulate};
use javelin::table::TableModel;
use javelin::testing::screens::{App, Event, Key, Session};

/// A small deterministic generator (SplitMix64), so a failure can be replayed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[(self.next() % v.len() as u64) as usize]
    }
}

/// Flies `r`: a flight that succeeds ends at contact, with the lower end on the ground to 1e-6 m, the range
/// the contact point's x and finite; one that fails says why.
fn landed_or_said_why(m: &dyn javelin::aero::AeroModel, r: &Release) -> bool {
    match simulate(m, r, &Environment::default(), &Settings::default()) {
        Ok(f) => {
            let s = &f.summary;
            assert!(s.range_m.is_finite() && s.flight_time_s > 0.0, "{r:?}");
            let last = f.samples.last().unwrap();
            let (to_tip, to_tail) = (m.javelin().cg_to_tip_m(), m.javelin().cg_to_tail_m());
            let th = last.theta_deg.to_radians();
            let (tip, tail) = (last.z_m + to_tip * th.sin(), last.z_m - to_tail * th.sin());
            assert!(tip.min(tail).abs() < 1e-6, "{r:?}: the lower end is at {} m at contact", tip.min(tail));
            let x = match s.first_contact {
                javelin::flight::End::Tip => last.x_m + to_tip * th.cos(),
                javelin::flight::End::Tail => last.x_m - to_tail * th.cos(),
            };
            assert!((x - s.range_m).abs() < 1e-9, "{r:?}: range {} but contact at x = {x}", s.range_m);
            true
        }
        Err(e) => {
            assert!(!e.to_string().is_empty(), "{r:?}");
            false
        }
    }
}

#[test]
fn random_releases_fly_or_say_why() {
    let mut rng = Rng(1);
    let specials = [f64::NAN, f64::INFINITY, -f64::INFINITY, 0.0, -0.0, 1e300, -1e300];
    for name in ["apollo-men-800", "aerodyne-ladies-600", "old-rules-men-800"] {
        let m = catalog::bundled(name).unwrap();
        for i in 0..400 {
            let mut r = Release {
                speed_mps: rng.uniform(0.1, 50.0),
                speed_kind: if rng.next().is_multiple_of(2) {
                    javelin::flight::SpeedKind::Nominal
                } else {
                    javelin::flight::SpeedKind::AtRelease
                },
                angle_deg: rng.uniform(-10.0, 80.0),
                attack_deg: rng.uniform(-60.0, 60.0),
                pitch_rate_dps: rng.uniform(-1000.0, 1000.0),
                height_m: rng.uniform(0.2, 4.0),
                wind_mps: rng.uniform(-30.0, 30.0),
            };
            if i % 10 == 0 {
                let v = *rng.pick(&specials);
                let var = *rng.pick(&javelin::inputs::Var::ALL);
                var.set(&mut r, v);
            }
            landed_or_said_why(&*m, &r);
        }
    }
}

#[test]
fn mutated_model_files_are_errors_not_panics() {
    let text = std::fs::read_to_string("models/aerodyne-ladies-600.toml").unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let garbage = ["", "x", "-1", "nan", "[", "]]", "= 3", "1e999", "\"s\"", "[[aero.table]]", "points = []"];
    let mut rng = Rng(7);
    let mut loaded = 0;
    for _ in 0..600 {
        let mut l: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
        for _ in 0..(1 + rng.next() % 3) {
            let i = (rng.next() % l.len() as u64) as usize;
            match rng.next() % 4 {
                0 => {
                    l.remove(i);
                }
                1 => l[i] = rng.pick(&garbage).to_string(),
                2 => {
                    // Replace a number on the line.
                    let g = rng.pick(&garbage).to_string();
                    l[i] = l[i].replacen(|c: char| c.is_ascii_digit(), &g, 1);
                }
                _ => {
                    let j = (rng.next() % l.len() as u64) as usize;
                    l.swap(i, j);
                }
            }
        }
        let mutated = l.join("\n");
        match TableModel::from_toml(&mutated, "mutated.toml") {
            Err(e) => {
                for d in &e.0 {
                    assert!(!d.kind.to_string().is_empty() && !d.field.is_empty(), "{d:?}");
                }
            }
            // A mutated file that loads is a javelin: it flies a typical release and random ones, or says why.
            Ok(m) => {
                loaded += 1;
                landed_or_said_why(&m, &Release { speed_mps: 25.0, height_m: 1.7, ..Release::default() });
                for _ in 0..3 {
                    let r = Release {
                        angle_deg: rng.uniform(0.0, 60.0),
                        attack_deg: rng.uniform(-20.0, 30.0),
                        pitch_rate_dps: rng.uniform(-100.0, 100.0),
                        ..Release::default()
                    };
                    landed_or_said_why(&m, &r);
                }
            }
        }
    }
    assert!(loaded > 50, "only {loaded} of 600 mutated files loaded: the property saw too few javelins");
}

#[test]
fn a_monkey_on_the_keyboard_cannot_crash_the_program() {
    let keys = [
        Key::Enter,
        Key::Escape,
        Key::Backspace,
        Key::Up,
        Key::Down,
        Key::Left,
        Key::Right,
        Key::Tab,
        Key::F(1),
        Key::F(2),
        Key::F(3),
        Key::F(5),
        Key::F(9),
    ];
    let chars = [
        '0', '1', '2', '3', '4', '5', '6', '7', '8', '9', '.', '-', 'e', 'K', 'R', 'F', 'H', 'P', 'M', 'O', 'X', 'I',
        'V', 'A', ' ', '?', 'x',
    ];
    let mut rng = Rng(42);
    let mut app = App::new(Session::bundled());
    let mut screens = std::collections::BTreeSet::new();
    let dir = crate::common::tmp().join(format!("javelin-monkey-{}", std::process::id()));
    for step in 0..4000 {
        match rng.next() % 6 {
            0 | 1 => app.event(Event::Key(*rng.pick(&keys))),
            2 | 3 => app.event(Event::Char(*rng.pick(&chars))),
            // Any Unicode scalar value: control characters, combining marks, emoji, the private use area.
            _ => {
                let c = loop {
                    if let Some(c) = char::from_u32((rng.next() % 0x11_0000) as u32) {
                        break c;
                    }
                };
                app.event(Event::Char(c));
            }
        }
        if rng.next().is_multiple_of(4) {
            app.advance(rng.uniform(0.0, 0.5));
        }
        // The requests are served as the window serves them (dumps into a scratch folder, throws files read).
        let requests = app.take_requests();
        let _ = javelin::testing::headless::serve_requests(&mut app, requests, &dir);
        let _ = app.render();
        screens.insert(app.screen_name());
        // Every so often, and at the end: the program still answers a key (F9 asks for a dump from anywhere).
        if step % 500 == 499 {
            app.event(Event::Key(Key::F(9)));
            let asked = app.take_requests();
            assert!(
                asked.iter().any(|r| matches!(r, javelin::testing::screens::Request::Dump { .. })),
                "step {step}: F9 unanswered on {}",
                app.screen_name()
            );
        }
    }
    assert!(screens.len() >= 6, "the monkey saw only {screens:?}");
    // And back to the start: Escape leads out of any screen, and the title answers Enter with the input.
    for _ in 0..20 {
        if app.screen_name() == "title" {
            break;
        }
        app.event(Event::Key(Key::Escape));
        app.advance(0.1);
    }
    assert_eq!(app.screen_name(), "title");
    app.event(Event::Key(Key::Enter));
    assert_eq!(app.screen_name(), "input");
    std::fs::remove_dir_all(&dir).ok();
}
