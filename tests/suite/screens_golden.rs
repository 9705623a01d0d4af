//! The goldens of every screen: each screen `shot` renders compared with its golden image and texts (the
//! framebuffer is deterministic), keystroke scripts that walk the whole program as a person would and whose
//! dumps are goldens, and the rules of the goldens themselves (every PNG in screenshots/ has its texts and its
//! test; `UPDATE_SNAPSHOTS=NAME,...` updates only the named). How the goldens are compared and updated is in
//! `golden.rs`; what the screens do beyond their pictures is in `screens_behaviour.rs`.
use crate::golden::{self, Update};
use javelin::flight::Release;
use javelin::inputs::Var;
use javelin::testing::driver::{Driver, Tick};
use javelin::testing::fb::{Frame, Ink};
use javelin::testing::headless::{self, ShotOptions};
use javelin::testing::screens::{App, Session};
use javelin::testing::script;
use std::path::Path;

/// Compares a frame and its texts with the golden `NAME` (see `golden.rs`).
fn check_golden(name: &str, frame: &Frame, ink: Ink) {
    golden::check(name, frame, ink);
}

/// A screen as `javelin shot --screen SCREEN` sets it up, from `release` (the design screen for the women's 600 g).
pub(crate) fn shot(screen: &str, release: Release, opts: ShotOptions) -> App {
    let mut s = Session::bundled();
    s.set_release(release);
    if screen == "design" {
        // The design screen edits a javelin made from its profile: the women's 600 g.
        assert!(s.select_bundled("women-600"));
    }
    headless::shot(s, screen, &opts).unwrap()
}

fn colour() -> Ink {
    Ink::Colour { phase: 0 }
}

/// One golden case: the screen set up as `shot` sets it up, its name checked, and the frame compared.
fn golden(name: &str, screen: &str, opts: ShotOptions, ink: Ink) {
    let app = shot(screen, Release::default(), opts);
    assert_eq!(app.screen_name(), if screen == "caution" { "input" } else { screen });
    check_golden(name, &app.render(), ink);
}

/// A test a golden image: a failure names the screen that changed.
macro_rules! goldens {
    ($($test:ident: $name:literal, $screen:literal, $opts:expr, $ink:expr;)*) => {
        $(
            #[test]
            fn $test() {
                golden($name, $screen, $opts, $ink);
            }
        )*
    };
}

fn with_var(v: Var) -> ShotOptions {
    ShotOptions { var: Some(v), ..ShotOptions::default() }
}

fn graph(key: &str) -> ShotOptions {
    ShotOptions { graph: Some(key.into()), ..ShotOptions::default() }
}

goldens! {
    golden_title: "title", "title", ShotOptions::default(), colour();
    golden_input: "input", "input", with_var(Var::Angle), colour();
    golden_input_phase1: "input-phase1", "input", with_var(Var::Angle), Ink::Colour { phase: 1 };
    golden_input_pitch_rate: "input-pitch-rate", "input", with_var(Var::PitchRate), colour();
    golden_caution: "caution", "caution", with_var(Var::Wind), colour();
    golden_help: "help", "help", with_var(Var::Attack), colour();
    golden_presets: "presets", "presets", ShotOptions::default(), colour();
    golden_flight_mid: "flight-mid", "flight", ShotOptions { time_s: Some(1.6), ..ShotOptions::default() }, colour();
    golden_flight_landed: "flight-landed", "flight", ShotOptions::default(), colour();
    golden_result: "result", "result", ShotOptions::default(), colour();
    golden_result_bw: "result-bw", "result", ShotOptions::default(), Ink::BlackAndWhite;
    golden_optimise: "optimise", "optimise", ShotOptions::default(), colour();
    golden_map: "map", "map", ShotOptions::default(), colour();
    golden_isometric: "isometric", "isometric", ShotOptions::default(), colour();
    golden_compare: "compare", "compare", ShotOptions::default(), colour();
    golden_spread: "spread", "spread", ShotOptions::default(), colour();
    golden_throws: "throws", "throws",
        ShotOptions { throws: Some("examples/throws/workshop.csv".into()), ..ShotOptions::default() }, colour();
    golden_design: "design", "design", ShotOptions::default(), colour();
    golden_graph_forces: "graph-forces", "graph", graph("forces"), colour();
    golden_graph_pitch_rate: "graph-pitch-rate", "graph", graph("pitch-rate"), colour();
    golden_graph_speed: "graph-speed", "graph", graph("speed"), colour();
    golden_graph_angles: "graph-angles", "graph", graph("angles"), colour();
    golden_graph_height: "graph-height", "graph", graph("height"), colour();
    golden_graph_coefficients: "graph-coefficients", "graph", graph("coefficients"), colour();
    golden_graph_any_alpha_k_x: "graph-any-alpha_K-x", "graph", graph("any:alpha_K:x"), colour();
}

#[test]
fn every_graph_has_its_golden_test() {
    // The list above names each graph; a new graph needs its golden too.
    let text = include_str!("screens_golden.rs");
    for g in javelin::testing::screens::GRAPHS.iter().map(|g| g.key) {
        assert!(text.contains(&format!("graph(\"{g}\")")), "no golden test for the graph {g}");
    }
}

/// Every PNG in screenshots/ is a golden: its texts are beside it and a test of this file compares it; every
/// texts file there is a golden's.
#[test]
fn every_golden_has_its_texts_and_its_test() {
    let dir = golden::golden_dir();
    // The goldens are compared here, and the TRACKED FLIGHT screen's in the track tests.
    let source = [include_str!("screens_golden.rs"), include_str!("track.rs")].concat();
    let names = golden::golden_names(&dir);
    assert!(!names.is_empty(), "no goldens in {}", dir.display());
    for n in &names {
        assert!(dir.join(format!("{n}.texts.json")).is_file(), "screenshots/{n}.png has no {n}.texts.json beside it");
        assert!(source.contains(&format!("\"{n}\"")), "screenshots/{n}.png is compared by no test");
    }
    for e in std::fs::read_dir(&dir).unwrap() {
        let f = e.unwrap().file_name().into_string().unwrap();
        if let Some(stem) = f.strip_suffix(".texts.json") {
            assert!(names.iter().any(|n| n == stem), "screenshots/{f} is the texts of no golden");
        }
    }
}

/// A golden is what the command line shows: `javelin shot --texts` writes the golden's texts file byte for
/// byte, and its picture pixel for pixel.
#[test]
fn a_goldens_texts_are_what_shot_texts_writes() {
    let d = crate::common::tmp().join(format!("javelin-golden-shot-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let (png, json) = (d.join("help.png"), d.join("help.json"));
    let args = ["shot", "--screen", "help", "--var", "attack", "--out", png.to_str().unwrap(), "--texts"];
    let o = crate::common::run_javelin(&[&args[..], &[json.to_str().unwrap()]].concat(), 30);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dir = golden::golden_dir();
    assert_eq!(std::fs::read_to_string(&json).unwrap(), std::fs::read_to_string(dir.join("help.texts.json")).unwrap());
    let rgb = |p: &Path| image::open(p).unwrap().to_rgb8().into_raw();
    assert!(rgb(&png) == rgb(&dir.join("help.png")), "shot's picture is the golden's");
    std::fs::remove_dir_all(&d).ok();
}

/// `UPDATE_SNAPSHOTS` is read as the names of goldens, `1` or `all`; a name that is no golden's (a typo) fails
/// here instead of updating nothing without a word.
#[test]
fn update_snapshots_names_goldens() {
    assert_eq!(Update::parse(None), Update::Nothing);
    assert_eq!(Update::parse(Some(" ")), Update::Nothing);
    assert_eq!(Update::parse(Some("1")), Update::All);
    assert_eq!(Update::parse(Some("ALL")), Update::All);
    let named = Update::parse(Some("map, isometric,"));
    assert_eq!(named, Update::Named(vec!["map".into(), "isometric".into()]));
    assert!(named.covers("map") && named.covers("isometric") && !named.covers("title"));
    if let Update::Named(names) = Update::from_env() {
        // The goldens are compared here, and the TRACKED FLIGHT screen's in the track tests.
        let source = [include_str!("screens_golden.rs"), include_str!("track.rs")].concat();
        for n in names {
            assert!(source.contains(&format!("\"{n}\"")), "UPDATE_SNAPSHOTS names {n:?}, which is no golden");
        }
    }
}

/// The comparison itself, on goldens in a scratch folder: an update makes a golden and its texts, which then
/// pass; a golden written in other bytes with the same pixels passes, and an update leaves its bytes alone; a
/// new text fails with the pixels counted and the text named (+), is not updated when another golden is named,
/// and is when it is; a text gone is named (-).
#[test]
fn a_golden_is_compared_by_pixels_and_texts_and_updated_only_by_name() {
    use image::ImageEncoder;
    use javelin::testing::fb::colour::{WHITE, YELLOW};
    let dir = crate::common::tmp().join(format!("javelin-goldens-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let ink = colour();
    let named = |n: &str| Update::Named(vec![n.to_string()]);
    // No copies of these goldens in the docs (their copies are `golden.rs`'s test).
    let no_copies = dir.join("no-copies");
    let mut hello = Frame::new();
    hello.text(8, 8, "HELLO", WHITE, 1);
    golden::check_in(&dir, &no_copies, "g", &hello, ink, &named("g"));
    assert!(dir.join("g.png").is_file() && dir.join("g.texts.json").is_file());
    golden::check_in(&dir, &no_copies, "g", &hello, ink, &Update::Nothing);

    let png = dir.join("g.png");
    let img = image::open(&png).unwrap().to_rgb8();
    let mut other = Vec::new();
    image::codecs::png::PngEncoder::new_with_quality(
        &mut other,
        image::codecs::png::CompressionType::Fast,
        image::codecs::png::FilterType::NoFilter,
    )
    .write_image(img.as_raw(), img.width(), img.height(), image::ColorType::Rgb8)
    .unwrap();
    assert_ne!(other, std::fs::read(&png).unwrap(), "the second encoding differs in its bytes");
    std::fs::write(&png, &other).unwrap();
    golden::check_in(&dir, &no_copies, "g", &hello, ink, &Update::Nothing);
    golden::check_in(&dir, &no_copies, "g", &hello, ink, &Update::All);
    assert_eq!(std::fs::read(&png).unwrap(), other, "an update leaves a golden of the same pixels alone");

    let mut more = hello.clone();
    more.text(8, 24, "WORLD", YELLOW, 1);
    let fails = |frame: &Frame, update: &Update| {
        let run = std::panic::AssertUnwindSafe(|| golden::check_in(&dir, &no_copies, "g", frame, ink, update));
        let e = std::panic::catch_unwind(run).expect_err("the golden differs");
        e.downcast_ref::<String>().cloned().unwrap_or_default()
    };
    let differ = more.to_rgb(ink, 1).chunks(3).zip(hello.to_rgb(ink, 1).chunks(3)).filter(|(a, b)| a != b).count();
    assert!(differ > 0);
    let e = fails(&more, &named("other"));
    assert!(e.contains(&format!("g: {differ} pixels differ")), "{e}");
    assert!(e.contains("  + \"WORLD\" at (8, 24) 40x8 ink [255,255,0] paper [0,0,0]"), "{e}");
    assert!(!e.contains("HELLO"), "an unchanged text is not named: {e}");
    assert!(dir.join("g.actual.png").is_file() && dir.join("g.diff.png").is_file());
    golden::check_in(&dir, &no_copies, "g", &more, ink, &named("g"));
    golden::check_in(&dir, &no_copies, "g", &more, ink, &Update::Nothing);
    let e = fails(&hello, &Update::Nothing);
    assert!(e.contains("  - \"WORLD\" at (8, 24)"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}
/// A script's text, read (a test's own script is well formed).
pub(crate) fn step_file(text: &str) -> script::Script {
    script::parse(text).unwrap()
}

#[test]
fn a_script_walks_the_whole_program_and_its_dumps_equal_the_goldens() {
    let out = crate::common::tmp().join(format!("javelin-walk-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut app = App::new(Session::bundled());
    let mut dumped = Dumped::default();
    let mut run = |app: &mut App, text: &str| dumped.run(app, text, &out);
    run(&mut app, "dump walk-title\nkey Enter");
    assert_eq!(app.screen_name(), "input");
    // Each value in turn; a non-number is refused and the variable stays.
    run(&mut app, "type 29.5\nkey Enter\ntype 36\nkey Enter\ntype 4\nkey Enter");
    let r = app.session.release();
    assert_eq!((r.speed_mps, r.angle_deg, r.attack_deg), (29.5, 36.0, 4.0));
    run(&mut app, "type fast\nkey Enter\ndump walk-refused");
    assert_eq!(app.session.release().pitch_rate_dps, 0.0, "a non-number changes nothing");
    run(&mut app, "type -10\nkey Enter\nkey Enter");
    assert_eq!(app.session.release().pitch_rate_dps, -10.0);
    assert_eq!(app.session.release().height_m, 1.8, "Enter alone keeps the value");
    // An unusual wind: the caution, kept.
    run(&mut app, "type 9\nkey Enter\ndump walk-caution\ntype K");
    assert_eq!(app.session.release().wind_mps, 9.0);
    run(&mut app, "dump walk-input-ready\nkey Enter\nwait 1.0\ndump walk-flight");
    assert_eq!(app.screen_name(), "flight");
    run(&mut app, "wait 5");
    assert_eq!(app.screen_name(), "result", "the summary follows the landing");
    run(
        &mut app,
        "dump walk-result phase1\ntype 6\ndump walk-graph phase1\nkey Right\nkey Right\nkey Right\nkey Right\ndump \
            walk-graph-height phase1\nkey Esc",
    );
    run(
        &mut app,
        "type 5\nwait 3\ndump walk-optimise\nkey Esc\ntype 7\nwait 0.1\ndump walk-map\ntype i\ndump \
            walk-isometric\ntype i\ntype q\nwait 3\ndump walk-map-q\nkey Esc",
    );
    // With q(0) optimised the map's subtitle says so and still fits: nothing drawn in its row near the right edge.
    let q = image::open(out.join("walk-map-q.png")).unwrap().to_rgb8();
    assert_eq!(q.width(), 640);
    for y in 22..30 {
        for x in 624..640 {
            assert_eq!(q.get_pixel(x, y).0, [0, 0, 0], "the subtitle runs past the screen at ({x}, {y})");
        }
    }
    assert!((300..600).any(|x| q.get_pixel(x, 26).0 != [0, 0, 0]), "the subtitle is drawn");
    // The program's own dumps: option 1 and 2 on the summary, never overwriting.
    run(&mut app, "type 1\ntype 2\ntype 1");
    let mut dumps: Vec<String> =
        std::fs::read_dir(out.join("dumps")).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    dumps.sort();
    assert_eq!(dumps, ["javelin-0001-bw.png", "javelin-0001.png", "javelin-0002.png"]);
    assert!(app.session.message().unwrap().text.contains("javelin-0002.png"), "the screen says where it went");
    // The optimum flies from the optimiser.
    run(&mut app, "type 5\nwait 3\ntype F\nwait 0.5");
    assert_eq!(app.screen_name(), "flight");
    let o = app.session.optimum().cloned().unwrap();
    assert_eq!(app.session.release().angle_deg, o.optimum.angle_deg);
    run(&mut app, "wait 6\ntype Q");
    for name in [
        "walk-title",
        "walk-refused",
        "walk-caution",
        "walk-input-ready",
        "walk-flight",
        "walk-result",
        "walk-graph",
        "walk-graph-height",
        "walk-optimise",
        "walk-map",
        "walk-isometric",
    ] {
        let (frame, ink) = dumped.get(name);
        check_golden(name, frame, ink);
    }
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn a_script_opens_a_throws_file_and_flies_a_throw_with_its_measured_distance() {
    let out = crate::common::tmp().join(format!("javelin-walk-throws-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut app = App::new(Session::bundled());
    let mut dumped = Dumped::default();
    let mut run = |app: &mut App, text: &str| dumped.run(app, text, &out);
    run(&mut app, "type T\ndump walk-throws-prompt");
    assert_eq!(app.screen_name(), "throws");
    // A file that is not there: a message, and the prompt stays.
    run(&mut app, "type nowhere.csv\nkey Enter\nwait 0.05");
    assert!(app.session.message().unwrap().text.contains("nowhere.csv"));
    assert!(app.session.throws().is_none());
    let backspaces = "key Backspace\n".repeat("nowhere.csv".len());
    run(&mut app, &format!("{backspaces}type examples/throws/workshop.csv\nkey Enter\nwait 0.05\nkey Right\nkey Down"));
    let loaded = app.session.throws().cloned().expect("read");
    assert_eq!(app.session.throws_path(), "examples/throws/workshop.csv", "remembered for the settings");
    let ben = &loaded.report.athletes[1];
    let (throw, result) = loaded.of_athlete(&ben.athlete)[1];
    run(&mut app, "dump walk-throws\nkey Enter\nwait 0.5\ndump walk-throws-flight");
    assert_eq!(app.screen_name(), "flight");
    assert_eq!(app.session.release(), throw.release);
    let m = app.session.measured().expect("the flight is of a measured throw");
    assert_eq!(m.distance_m, throw.distance_m);
    let sim = app.session.flight().unwrap().summary.range_m - throw.behind_line_m;
    assert!((sim - result.simulated_m).abs() < 1e-9, "the screen flies what the report flew");
    run(&mut app, "wait 6\ndump walk-throws-result phase1\nkey Esc");
    assert_eq!(app.screen_name(), "throws", "back to the throws after the summary");
    run(&mut app, "type G\ndump walk-throws-graph phase1\nkey Esc\ntype 5\nwait 0.1");
    assert_eq!(app.screen_name(), "flight");
    assert!(app.session.measured().is_none(), "the optimum is not a measured throw");
    let o = ben.optimum.unwrap();
    assert_eq!((app.session.release().angle_deg, app.session.release().speed_mps), (o.angle_deg, ben.vn_mean_mps));
    for name in ["walk-throws-prompt", "walk-throws", "walk-throws-flight", "walk-throws-result", "walk-throws-graph"] {
        let (frame, ink) = dumped.get(name);
        check_golden(name, frame, ink);
    }
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn a_script_shows_the_spread_edits_a_standard_deviation_and_finds_the_robust_optimum() {
    let out = crate::common::tmp().join(format!("javelin-walk-spread-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut app = App::new(Session::bundled());
    let mut dumped = Dumped::default();
    let mut run = |app: &mut App, text: &str| dumped.run(app, text, &out);
    // The pre-1986 javelin released low and flat: some draws land tail first.
    run(&mut app, "key Down\nkey Down\nkey Enter\nkey Enter\ntype 25\nkey Enter\ntype -3\nkey Enter");
    run(&mut app, "key Enter\nkey Enter\nkey Enter\nkey Enter\nwait 6");
    assert_eq!(app.screen_name(), "result");
    run(&mut app, "type 9\nwait 0.05\ndump walk-spread");
    assert_eq!(app.screen_name(), "spread");
    let first = app.session.spread().cloned().expect("flown");
    assert!(first.p_valid < 1.0 && first.p_valid > 0.0, "P(valid) {}", first.p_valid);
    // The attack angle's standard deviation (the selected line after Down), typed: 1 deg scatters less.
    run(&mut app, "key Down\ntype 1\nkey Enter\nwait 0.05\ndump walk-spread-sd");
    assert_eq!(app.session.sd().get(javelin::inputs::Var::Attack), Some(1.0));
    let second = app.session.spread().cloned().unwrap();
    assert!(second.p_valid > first.p_valid, "{} then {}", first.p_valid, second.p_valid);
    // A bad value is a message and changes nothing.
    run(&mut app, "type 99\nkey Enter\nwait 0.05");
    assert_eq!(app.session.sd().get(javelin::inputs::Var::Attack), Some(1.0));
    assert!(app.session.message().unwrap().text.contains("a standard deviation of 0 to"));
    run(&mut app, "wait 8\nkey Esc\ntype 5\nwait 3\ntype R\nwait 0.1\ndump walk-optimise-robust");
    for name in ["walk-spread", "walk-spread-sd", "walk-optimise-robust"] {
        let (frame, ink) = dumped.get(name);
        check_golden(name, frame, ink);
    }
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn a_script_evaluates_a_javelin_against_another_from_compare() {
    let out = crate::common::tmp().join(format!("javelin-walk-evaluate-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut app = App::new(Session::bundled());
    let mut dumped = Dumped::default();
    let mut run = |app: &mut App, text: &str| dumped.run(app, text, &out);
    run(
        &mut app,
        "key Enter\nkey F5\nwait 6\ntype 8\nwait 0.05\ndump walk-compare\ntype E\nwait 0.1\ndump walk-evaluate",
    );
    assert_eq!(app.screen_name(), "evaluate");
    run(&mut app, "type T\ndump walk-evaluate-regions\nkey Right\nwait 0.1\ndump walk-evaluate-other");
    for name in ["walk-compare", "walk-evaluate", "walk-evaluate-regions", "walk-evaluate-other"] {
        let (frame, ink) = dumped.get(name);
        check_golden(name, frame, ink);
    }
    std::fs::remove_dir_all(&out).ok();
}

/// The frames of a walk's `dump` steps, each with the ink it was written in: a golden's texts are compared
/// too, and a PNG does not hold them.
#[derive(Default)]
struct Dumped(Vec<(String, Frame, Ink)>);

impl Dumped {
    /// Runs a script as `headless::run` does (each `dump NAME` written to `out/NAME.png`, never over a file;
    /// the program's own dumps to `out/dumps`), keeping each dump's frame; the PNG written reads back as the
    /// frame's pixels.
    fn run(&mut self, app: &mut App, text: &str, out: &Path) {
        std::fs::create_dir_all(out).unwrap();
        let mut driver = Driver::new(app, Some(step_file(text)));
        loop {
            match driver.frame(&[], script::FRAME_S) {
                Tick::Frame => {}
                Tick::Serve(requests) => {
                    headless::serve_requests(driver.app(), requests, &out.join("dumps"));
                }
                Tick::Dump { name, ink, .. } => {
                    let ink = ink.ink();
                    let frame = driver.screen().clone();
                    let path = out.join(format!("{name}.png"));
                    headless::save_png(&frame, &path, ink, 1, javelin::files::Overwrite::Never).unwrap();
                    let png = image::open(&path).unwrap().to_rgb8();
                    assert!(*png.as_raw() == frame.to_rgb(ink, 1), "{name}: the dump written is not the screen");
                    self.0.push((name, frame, ink));
                }
                Tick::ExpectFailed { line, text, .. } => panic!("script line {line}: expect {text:?} failed"),
                Tick::Quit { line, steps_left } => {
                    assert_eq!(steps_left, 0, "the program quit at line {line}, {steps_left} steps before the end");
                    return;
                }
                Tick::Done => return,
            }
        }
    }

    /// The frame of the dump `name` and its ink.
    fn get(&self, name: &str) -> (&Frame, Ink) {
        let (_, frame, ink) = self.0.iter().find(|d| d.0 == name).unwrap_or_else(|| panic!("no dump {name}"));
        (frame, *ink)
    }
}
