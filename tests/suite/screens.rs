//! Golden images of every screen with their texts, compared exactly (the framebuffer is deterministic), and
//! keystroke scripts that walk the whole program as a person would. How the goldens are compared and updated
//! (`UPDATE_SNAPSHOTS=NAME,...`) is in `golden.rs`.
use crate::golden::{self, Update};
use javelin::driver::{Driver, Tick};
use javelin::fb::{Frame, Ink, W};
use javelin::flight::Release;
use javelin::headless::{self, ShotOptions};
use javelin::inputs::Var;
use javelin::screens::{App, Session};
use javelin::script;
use std::path::Path;

/// Compares a frame and its texts with the golden `NAME` (see `golden.rs`).
fn check_golden(name: &str, frame: &Frame, ink: Ink) {
    golden::check(name, frame, ink);
}

fn shot(screen: &str, release: Release, opts: ShotOptions) -> App {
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
    let text = include_str!("screens.rs");
    for g in javelin::screens::GRAPHS.iter().map(|g| g.key) {
        assert!(text.contains(&format!("graph(\"{g}\")")), "no golden test for the graph {g}");
    }
}

/// Every PNG in screenshots/ is a golden: its texts are beside it and a test of this file compares it; every
/// texts file there is a golden's.
#[test]
fn every_golden_has_its_texts_and_its_test() {
    let dir = golden::golden_dir();
    // The goldens are compared here, and the TRACKED FLIGHT screen's in the track tests.
    let source = [include_str!("screens.rs"), include_str!("track.rs")].concat();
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
        let source = [include_str!("screens.rs"), include_str!("track.rs")].concat();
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
    use javelin::fb::colour::{WHITE, YELLOW};
    let dir = crate::common::tmp().join(format!("javelin-goldens-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let ink = colour();
    let named = |n: &str| Update::Named(vec![n.to_string()]);
    let mut hello = Frame::new();
    hello.text(8, 8, "HELLO", WHITE, 1);
    golden::check_in(&dir, "g", &hello, ink, &named("g"));
    assert!(dir.join("g.png").is_file() && dir.join("g.texts.json").is_file());
    golden::check_in(&dir, "g", &hello, ink, &Update::Nothing);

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
    golden::check_in(&dir, "g", &hello, ink, &Update::Nothing);
    golden::check_in(&dir, "g", &hello, ink, &Update::All);
    assert_eq!(std::fs::read(&png).unwrap(), other, "an update leaves a golden of the same pixels alone");

    let mut more = hello.clone();
    more.text(8, 24, "WORLD", YELLOW, 1);
    let fails = |frame: &Frame, update: &Update| {
        let run = std::panic::AssertUnwindSafe(|| golden::check_in(&dir, "g", frame, ink, update));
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
    golden::check_in(&dir, "g", &more, ink, &named("g"));
    golden::check_in(&dir, "g", &more, ink, &Update::Nothing);
    let e = fails(&hello, &Update::Nothing);
    assert!(e.contains("  - \"WORLD\" at (8, 24)"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_flashing_variable_differs_between_phases() {
    let app = shot("input", Release::default(), ShotOptions { var: Some(Var::Height), ..ShotOptions::default() });
    let f = app.render();
    let (a, b) = (f.to_rgb(Ink::Colour { phase: 0 }, 1), f.to_rgb(Ink::Colour { phase: 1 }, 1));
    let differ = a.chunks(3).zip(b.chunks(3)).filter(|(x, y)| x != y).count();
    assert!(differ > 200, "only {differ} pixels flash");
}

fn step_file(text: &str) -> script::Script {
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

#[test]
fn scripts_with_mistakes_are_refused_with_the_line() {
    for (text, says) in [
        ("key Hyper", "line 1: unknown key"),
        ("type 1\nwait soon", "line 2: wait needs seconds"),
        ("dump ../etc", "letters, digits"),
        ("jump", "unknown step 'jump'"),
    ] {
        let e = script::parse(text).unwrap_err().to_string();
        assert!(e.contains(says), "{text:?}: {e}");
    }
}

#[test]
fn a_dump_to_an_unwritable_folder_is_a_message_not_a_crash() {
    let mut app = App::new(Session::bundled());
    app.event(javelin::screens::Event::Key(javelin::screens::Key::F(9)));
    let requests = app.take_requests();
    let quit = headless::serve_requests(&mut app, requests, Path::new("/proc/javelin-cannot-write-here"));
    assert!(!quit);
    let m = app.session.message().unwrap().text.clone();
    assert!(m.contains("cannot create the dump folder") || m.contains("cannot write"), "{m}");
}

#[test]
fn shot_writes_the_texts_it_drew_with_their_boxes_ink_and_paper() {
    let d = crate::common::tmp().join(format!("javelin-texts-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let (png, json) = (d.join("input.png"), d.join("input.json"));
    let o = crate::common::run_javelin(
        &["shot", "--screen", "input", "--out", png.to_str().unwrap(), "--texts", json.to_str().unwrap()],
        30,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let texts = v["texts"].as_array().unwrap();
    let title = texts.iter().find(|t| t["text"] == "RELEASE DATA").expect("the heading");
    assert_eq!(
        (title["x"].as_i64(), title["y"].as_i64(), title["w"].as_i64(), title["h"].as_i64()),
        (Some(8), Some(4), Some(96), Some(8))
    );
    // The heading is yellow on the blue title bar: the paper is what was under the text.
    assert_eq!(title["ink_rgb"], serde_json::json!([255, 255, 0]));
    assert_eq!(title["paper_rgb"], serde_json::json!([0, 0, 255]));
    for t in texts {
        let (x, y, w, h) =
            (t["x"].as_i64().unwrap(), t["y"].as_i64().unwrap(), t["w"].as_i64().unwrap(), t["h"].as_i64().unwrap());
        assert!(x >= 0 && x + w <= 640 && y >= 0 && y + h <= 512 && w > 0, "{t}");
    }
    // In black and white the texts are as printed: the heading black on its white paper box.
    let (png, json) = (d.join("input-bw.png"), d.join("input-bw.json"));
    let args = ["shot", "--screen", "input", "--bw", "--out", png.to_str().unwrap(), "--texts", json.to_str().unwrap()];
    assert!(crate::common::run_javelin(&args, 30).status.success());
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let title = v["texts"].as_array().unwrap().iter().find(|t| t["text"] == "RELEASE DATA").expect("the heading");
    assert_eq!(
        (&title["ink_rgb"], &title["paper_rgb"]),
        (&serde_json::json!([0, 0, 0]), &serde_json::json!([255, 255, 255]))
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_scripts_expect_steps_check_the_texts_on_screen_and_name_the_line() {
    let out = crate::common::tmp().join(format!("javelin-expect-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut app = App::new(Session::bundled());
    headless::run(&mut app, &step_file("key Enter\nwait 0.1\nexpect RELEASE DATA\nexpect-not Zebra\n"), &out).unwrap();
    let mut app = App::new(Session::bundled());
    let e =
        headless::run(&mut app, &step_file("key Enter\n# a comment\nexpect Zebra\n"), &out).unwrap_err().to_string();
    assert!(e.starts_with("script line 3: no text on the screen contains \"Zebra\""), "{e}");
    assert!(e.contains("\"RELEASE DATA\""), "the texts on screen are listed: {e}");
    let mut app = App::new(Session::bundled());
    let e = headless::run(&mut app, &step_file("key Enter\nexpect-not RELEASE\n"), &out).unwrap_err().to_string();
    assert!(e.starts_with("script line 2: a text on the screen contains \"RELEASE\""), "{e}");
    assert!(script::parse("expect\n").unwrap_err().to_string().contains("expect needs the text"));
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn models_dir_gives_shot_and_script_the_same_title_screen_as_the_window() {
    let d = crate::common::tmp().join(format!("javelin-models-dir-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("mine")).unwrap();
    let men = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/apollo-men-800.toml")).unwrap();
    std::fs::write(d.join("mine/proto.toml"), men.replace("Apollo 800 g new rules (men)", "Workshop prototype"))
        .unwrap();
    let json = d.join("title.json");
    let o = crate::common::run_javelin(
        &[
            "shot",
            "--screen",
            "title",
            "--models-dir",
            d.join("mine").to_str().unwrap(),
            "--out",
            d.join("title.png").to_str().unwrap(),
            "--texts",
            json.to_str().unwrap(),
        ],
        30,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::read_to_string(&json).unwrap().contains("Workshop prototype"));
    std::fs::write(d.join("s.txt"), "expect Workshop prototype\n").unwrap();
    let o = crate::common::run_javelin(
        &[
            "script",
            d.join("s.txt").to_str().unwrap(),
            "--out-dir",
            d.join("out").to_str().unwrap(),
            "--models-dir",
            d.join("mine").to_str().unwrap(),
        ],
        30,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Without it, the prototype is not there.
    let o = crate::common::run_javelin(
        &[
            "script",
            d.join("s.txt").to_str().unwrap(),
            "--out-dir",
            d.join("out2").to_str().unwrap(),
            "--models-dir",
            d.to_str().unwrap(),
        ],
        30,
    );
    assert_eq!(o.status.code(), Some(1));
    std::fs::remove_dir_all(&d).ok();
}

/// WCAG 2 relative luminance of an sRGB colour.
fn luminance(rgb: [u8; 3]) -> f64 {
    let lin = |c: u8| {
        let c = f64::from(c) / 255.0;
        if c <= 0.03928 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
    };
    0.2126 * lin(rgb[0]) + 0.7152 * lin(rgb[1]) + 0.0722 * lin(rgb[2])
}

/// WCAG 2 contrast ratio of two colours.
fn contrast(a: [u8; 3], b: [u8; 3]) -> f64 {
    let (la, lb) = (luminance(a), luminance(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

#[test]
fn the_contrast_measure_is_wcags() {
    assert!((contrast([0, 0, 0], [255, 255, 255]) - 21.0).abs() < 1e-9);
    assert!((contrast([0, 0, 255], [0, 0, 0]) - 2.444).abs() < 1e-3);
}

/// Every text on every screen `shot` renders, in both flash phases and in black and white, has a contrast of at
/// least 4.5:1 between its ink and the paper under it (docs/workshop.md). Prints every text that does not,
/// then fails.
#[test]
fn every_text_on_every_screen_reads_at_four_and_a_half_to_one() {
    let mut bad = Vec::new();
    for screen in headless::SHOT_SCREENS {
        let opts = if screen == "throws" {
            ShotOptions { throws: Some("examples/throws/workshop.csv".into()), ..ShotOptions::default() }
        } else {
            ShotOptions::default()
        };
        let frame = shot(screen, Release::default(), opts).render();
        // Both flash phases, and black and white (solid ink on a paper box, or a dither's grey on white).
        for ink in [Ink::Colour { phase: 0 }, Ink::Colour { phase: 1 }, Ink::BlackAndWhite] {
            for (text, t) in frame.texts() {
                let (i, p) = Frame::text_inks(t, ink);
                let r = contrast(i, p);
                if r < 4.5 && !text.trim().is_empty() {
                    bad.push(format!("{screen} {ink:?}: {text:?} ink {i:?} on {p:?}: {r:.2}"));
                }
            }
        }
    }
    assert!(bad.is_empty(), "{} texts below 4.5:1:\n{}", bad.len(), bad.join("\n"));
}

/// The three kinds of message each have their colours, all readable (docs/workshop.md).
#[test]
fn each_kind_of_message_has_its_colours_and_reads_at_four_and_a_half_to_one() {
    use javelin::screens::MessageKind;
    let kinds = [MessageKind::Done, MessageKind::Note, MessageKind::Problem];
    let papers: Vec<_> = kinds.iter().map(|k| k.colours().0).collect();
    assert!(papers[0] != papers[1] && papers[1] != papers[2] && papers[0] != papers[2], "{papers:?}");
    for kind in kinds {
        let mut app = App::new(Session::bundled());
        app.session.say(kind, "a message");
        let f = app.render();
        let (_, t) = f.texts().find(|(s, _)| s.contains("a message")).expect("drawn");
        assert_eq!((t.paper, t.ink), kind.colours(), "{kind:?}");
        let r = contrast(t.ink.rgb(0), t.paper.rgb(0));
        assert!(r >= 4.5, "{kind:?}: {r:.2}");
    }
}

/// A message said on a screen goes when the screen does; one said while leaving (the set chosen) stays for
/// the next screen; a dump holds the screen, not the last dump's message.
#[test]
fn a_message_goes_with_its_screen_and_dumps_hold_no_message() {
    let out = crate::common::tmp().join(format!("javelin-messages-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut app = App::new(Session::bundled());
    let run = |app: &mut App, text: &str| headless::run(app, &step_file(text), &out).unwrap();
    run(&mut app, "key Enter\nkey F2\nkey Enter\nwait 0.05");
    assert_eq!(app.screen_name(), "input");
    assert!(app.session.message().is_some_and(|m| m.text.starts_with("Using")), "said while leaving the sets");
    run(&mut app, "key F1\nwait 0.05");
    assert_eq!(app.screen_name(), "help");
    assert!(app.session.message().is_none(), "gone with the input screen");
    app.session.say_problem("about the help screen");
    run(&mut app, "wait 0.05");
    assert!(app.session.message().is_some());
    run(&mut app, "key Esc\nwait 0.05");
    assert!(app.session.message().is_none(), "gone with the help screen");
    // Two dumps: the second holds the screen, not the first dump's message.
    run(&mut app, "key F9\nwait 0.05\nkey F10\nwait 0.05");
    assert!(app.session.message().is_some_and(|m| m.text.contains("Screen dumped")));
    assert!(app.render().shows("Screen dumped"), "the window shows the message");
    assert!(!app.render_screen().shows("Screen dumped"), "a dump does not");
    std::fs::remove_dir_all(&out).ok();
}

/// Quitting asks once; any other key in between goes on. Q on a map with q(0) on an axis says why it does
/// nothing.
#[test]
fn quitting_asks_once() {
    use javelin::screens::Request;
    let mut app = App::new(Session::bundled());
    let quits = |app: &mut App| app.take_requests().contains(&Request::Quit);
    app.event(javelin::screens::Event::Char('q'));
    assert!(!quits(&mut app), "one Q does not quit");
    assert!(app.session.message().unwrap().text.contains("Q again to quit"));
    app.event(javelin::screens::Event::Key(javelin::screens::Key::Down));
    assert!(app.session.message().is_none(), "another key takes the question back");
    app.event(javelin::screens::Event::Char('q'));
    assert!(!quits(&mut app), "the question is asked again");
    app.event(javelin::screens::Event::Char('Q'));
    assert!(quits(&mut app), "Q twice quits");
}

/// The summary's key 4 goes back to the release data entering the first value: digits typed are that value
/// and Enter takes it (it flew the old release before). With all six in, a typed digit gets a word.
#[test]
fn summary_key_4_edits_the_first_value_and_no_typed_character_vanishes() {
    let out = crate::common::tmp().join(format!("javelin-key4-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut app = App::new(Session::bundled());
    let run = |app: &mut App, text: &str| headless::run(app, &step_file(text), &out).unwrap();
    run(&mut app, "key Enter\nkey F5\nkey Enter\nwait 6");
    assert_eq!(app.screen_name(), "result");
    run(&mut app, "type 4\nwait 0.05\ntype 25\nkey Enter\nwait 0.05");
    assert_eq!(app.screen_name(), "input");
    assert_eq!(app.session.release().speed_mps, 25.0, "the digits are the first value");
    run(&mut app, "key Enter\nkey Enter\nkey Enter\nkey Enter\nkey Enter\nwait 0.05");
    run(&mut app, "type 7\nwait 0.05\nexpect all six values are in");
    std::fs::remove_dir_all(&out).ok();
}

/// In black and white, a text on a coloured bar is solid ink on solid paper: no dither inside its box.
#[test]
fn black_and_white_prints_text_on_bars_on_solid_paper() {
    let mut f = Frame::new();
    f.fill_rect(0, 100, 639, 120, javelin::fb::colour::BLUE);
    f.text(20, 106, "ON A BAR", javelin::fb::colour::CYAN, 1);
    let rgb = f.to_rgb(Ink::BlackAndWhite, 1);
    let at = |x: usize, y: usize| [rgb[(y * W + x) * 3], rgb[(y * W + x) * 3 + 1], rgb[(y * W + x) * 3 + 2]];
    let (_, t) = f.texts().next().unwrap();
    let mut ink = 0;
    for y in t.y as usize..(t.y + t.h) as usize {
        for x in t.x as usize..(t.x + t.w) as usize {
            let p = at(x, y);
            assert!(p == [0, 0, 0] || p == [255, 255, 255], "{p:?} at {x},{y}");
            let is_ink = f.get(x, y) == javelin::fb::colour::CYAN;
            assert_eq!(p == [0, 0, 0], is_ink, "ink black, paper white at {x},{y}");
            ink += usize::from(is_ink);
        }
    }
    assert!(ink > 50);
    // The bar outside the text is still a dither of the blue.
    let bar: Vec<[u8; 3]> = (300..340).map(|x| at(x, 104)).collect();
    assert!(bar.contains(&[0, 0, 0]) && bar.contains(&[255, 255, 255]));
}

/// In the window (background jobs) a throws file is read and flown on a worker: the screen shows the stage
/// and keeps answering; Esc cancels; otherwise the session takes the throws when they are there.
#[test]
fn the_throws_screen_reads_on_a_worker_and_esc_cancels() {
    let out = crate::common::tmp().join(format!("javelin-throws-worker-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut session = Session::bundled();
    session.set_compute(javelin::screens::Compute::Background);
    let mut app = App::new(session);
    let run = |app: &mut App, text: &str| headless::run(app, &step_file(text), &out).unwrap();
    run(&mut app, "type T\ntype examples/throws/workshop.csv\nkey Enter\nwait 0.02");
    assert!(app.session.is_reading_throws() || app.session.throws().is_some());
    for _ in 0..2000 {
        if app.session.throws().is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
        run(&mut app, "wait 0.02");
    }
    assert!(app.session.throws().is_some(), "the worker's throws were taken");
    assert!(app.session.message().unwrap().text.contains("throws read from examples/throws/workshop.csv"));
    // Once more, cancelled at once: nothing taken, the screen says so.
    app.session.close_throws();
    run(&mut app, "key Esc\nkey Esc\ntype T\nkey Enter\nkey Esc\nwait 0.02");
    assert!(!app.session.is_reading_throws());
    assert!(app.session.message().unwrap().text.contains("cancelled"));
    std::thread::sleep(std::time::Duration::from_millis(300));
    run(&mut app, "wait 0.1");
    assert!(app.session.throws().is_none(), "a cancelled read is dropped");
    std::fs::remove_dir_all(&out).ok();
}

/// The DESIGN screen as a designer uses it: D on the title opens it for a profile (and says why not for a
/// table); Up/Down picks a station, a diameter typed in mm and Enter changes the outline, and the key numbers
/// and the rules follow; a bad number is a message; F flies the design.
#[test]
fn the_design_screen_edits_a_station_and_flies_the_design() {
    use javelin::screens::{Event, Key};
    let mut app = App::new(Session::bundled());
    app.event(Event::Char('d'));
    assert_eq!(app.screen_name(), "title", "the Apollo table has no profile");
    assert!(app.session.message().unwrap().text.contains("is a table"));
    assert!(app.session.select_bundled("women-600"));
    app.event(Event::Char('d'));
    assert_eq!(app.screen_name(), "design");
    let texts = |app: &App| app.render_screen().texts().map(|(t, _)| t.to_string()).collect::<Vec<_>>().join("\n");
    let before = texts(&app);
    assert!(before.contains("keeps every rule") && before.contains("-0.048 m at 5 deg"), "{before}");
    // Station 3 of 8 (the largest diameter, in front of the grip) is chosen; one down is the grip's back.
    // Make it thicker than the front: the largest diameter is no longer in front of the grip.
    app.event(Event::Key(Key::Down));
    for ch in "26.5".chars() {
        app.event(Event::Char(ch));
    }
    app.event(Event::Key(Key::Enter));
    let after = texts(&app);
    assert!(after.contains("largest diameter 26.5 mm"), "{after}");
    assert!(after.contains("broken") && after.contains("in front of the grip"), "{after}");
    assert!(app.session.message().unwrap().text.contains("26.5 mm: computed again"));
    app.event(Event::Char('7'));
    app.event(Event::Char('.'));
    app.event(Event::Char('.'));
    app.event(Event::Key(Key::Enter));
    assert!(app.session.message().unwrap().text.contains("is not a diameter"));
    app.event(Event::Char('f'));
    assert_eq!(app.screen_name(), "flight");
    assert!(app.session.model().javelin().name.ends_with("(design)"), "the design is flown");
    assert_eq!(app.session.model().javelin().diameter_m, 0.0265);
}

/// The map's bands are metres short of the best (docs/workshop.md): from 0.1 m on a map that spans little,
/// slid down the series on one that spans much, the best always in the top band, no band empty at the top.
#[test]
fn map_bands_are_metres_short_of_the_best() {
    use javelin::screens::map::{shortfall_band, shortfalls};
    assert_eq!(shortfalls(12.0), [0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0]);
    let wide = shortfalls(85.0);
    assert!(wide[6] >= 42.5 && wide[5] < 42.5, "{wide:?}");
    let b = shortfalls(12.0);
    assert_eq!(shortfall_band(0.0, &b), 7, "the best is in the top band");
    assert_eq!(shortfall_band(0.3, &b), 5, "0.3 m short is in 0.25 - 0.5");
    assert_eq!(shortfall_band(100.0, &b), 0);
    // The map screen's key says so, and the best on the grid is in the top band's colour.
    let app = shot("map", Release::default(), ShotOptions::default());
    let texts: Vec<String> = app.render().texts().map(|(t, _)| t.to_string()).collect();
    assert!(texts.iter().any(|t| t == "m short of") && texts.iter().any(|t| t.starts_with("< 0.")), "{texts:?}");
}

/// The THROWS screen labels the athlete's optimum as at the mean VN and puts the best throw and its VN
/// beside it (docs/workshop.md: a coach read 80.42 m below a best throw of 81.97 m without a word).
#[test]
fn the_athletes_optimum_is_labelled_at_the_mean_vn_beside_the_best_throw() {
    let opts = ShotOptions { throws: Some("examples/throws/workshop.csv".into()), ..ShotOptions::default() };
    let texts: Vec<String> =
        shot("throws", Release::default(), opts).render().texts().map(|(t, _)| t.to_string()).collect();
    assert!(texts.iter().any(|t| t.starts_with("optimum at mean VN 23.93:")), "{texts:?}");
    assert!(texts.iter().any(|t| t.starts_with("best throw 62.89 m at VN 24.65 m/s")), "{texts:?}");
}

/// The compare screen shows all seven bundled javelins (the golden), and of more the chosen one and the
/// next, saying how many of how many and where to choose.
#[test]
fn the_compare_screen_says_how_many_javelins_it_shows_of_how_many() {
    let mut s = Session::bundled();
    assert_eq!(s.models().len(), 7);
    s.add_models(["apollo-men-800", "women-600"].map(|n| javelin::catalog::bundled(n).unwrap()));
    assert!(s.choose_model(8));
    let app = headless::shot(s, "compare", &ShotOptions::default()).unwrap();
    let texts: Vec<String> = app.render().texts().map(|(t, _)| t.to_string()).collect();
    let note = texts.iter().find(|t| t.contains("7 of 9 shown")).unwrap_or_else(|| panic!("{texts:?}"));
    assert!(note.contains("the chosen javelin and the next 6") && note.contains("title screen"), "{note}");
    // The chosen (the ninth, the women's 600 g again) is among the rows: twice the women's name.
    assert_eq!(texts.iter().filter(|t| t.starts_with("Women's 600 g")).count(), 2, "{texts:?}");
}
