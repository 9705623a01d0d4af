//! Nothing panics on input from a user or a file: random releases, mutated model files, and a monkey on
//! the keyboard of the whole program.
use javelin::catalog;
use javelin::flight::{Environment, Release, Settings, simulate};
use javelin::screens::{App, Event, Key, Session};
use javelin::table::TableModel;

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

#[test]
fn random_releases_fly_or_say_why() {
    let mut rng = Rng(1);
    let specials = [f64::NAN, f64::INFINITY, -f64::INFINITY, 0.0, -0.0, 1e300, -1e300];
    for name in ["apollo-men-800", "aerodyne-ladies-600", "old-rules-men-800"] {
        let m = catalog::bundled(name).unwrap();
        for i in 0..400 {
            let mut r = Release {
                speed_mps: rng.uniform(0.1, 50.0),
                speed_is_nominal: rng.next() % 2 == 0,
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
            match simulate(&*m, &r, &Environment::default(), &Settings::default()) {
                Ok(f) => {
                    assert!(f.summary.range_m.is_finite() && f.summary.flight_time_s > 0.0, "{r:?}");
                    let last = f.samples.last().unwrap();
                    assert!(last.z_m.is_finite());
                }
                Err(e) => assert!(!e.to_string().is_empty()),
            }
        }
    }
}

#[test]
fn mutated_model_files_are_errors_not_panics() {
    let text = std::fs::read_to_string("models/aerodyne-ladies-600.toml").unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let garbage = ["", "x", "-1", "nan", "[", "]]", "= 3", "1e999", "\"s\"", "[[aero.table]]", "points = []"];
    let mut rng = Rng(7);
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
        if let Err(e) = TableModel::from_toml(&mutated, "mutated.toml") {
            for d in &e.0 {
                assert!(!d.message.is_empty() && !d.field.is_empty(), "{d:?}");
            }
        }
    }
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
    for _ in 0..4000 {
        if rng.next() % 3 == 0 {
            app.event(Event::Key(*rng.pick(&keys)));
        } else {
            app.event(Event::Char(*rng.pick(&chars)));
        }
        if rng.next() % 4 == 0 {
            app.advance(rng.uniform(0.0, 0.5));
        }
        let _ = app.take_requests();
        let _ = app.render();
        screens.insert(app.screen_name());
    }
    assert!(screens.len() >= 6, "the monkey saw only {screens:?}");
}
