//! What the screens do beyond their pictures: scripts refused with the line and their `expect` steps, the texts
//! `shot --texts` writes, every text readable at 4.5:1, messages, keys (quitting, the summary's 4), black and
//! white, the THROWS screen's worker, the DESIGN screen's editing, the map's bands, the THROWS and compare
//! screens' words. The goldens of the screens are in `screens_golden.rs`.
use crate::screens_golden::{shot, step_file};
use javelin::flight::Release;
use javelin::inputs::Var;
use javelin::testing::fb::{Frame, Ink, W};
use javelin::testing::headless::{self, ShotOptions};
use javelin::testing::screens::{App, Session};
use javelin::testing::script;
use std::path::Path;

#[test]
fn the_flashing_variable_differs_between_phases() {
    let app = shot("input", Release::default(), ShotOptions { var: Some(Var::Height), ..ShotOptions::default() });
    let f = app.render();
    let (a, b) = (f.to_rgb(Ink::Colour { phase: 0 }, 1), f.to_rgb(Ink::Colour { phase: 1 }, 1));
    let differ = a.chunks(3).zip(b.chunks(3)).filter(|(x, y)| x != y).count();
    assert!(differ > 200, "only {differ} pixels flash");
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
    app.event(javelin::testing::screens::Event::Key(javelin::testing::screens::Key::F(9)));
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
    use javelin::testing::screens::MessageKind;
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
    use javelin::testing::screens::Request;
    let mut app = App::new(Session::bundled());
    let quits = |app: &mut App| app.take_requests().contains(&Request::Quit);
    app.event(javelin::testing::screens::Event::Char('q'));
    assert!(!quits(&mut app), "one Q does not quit");
    assert!(app.session.message().unwrap().text.contains("Q again to quit"));
    app.event(javelin::testing::screens::Event::Key(javelin::testing::screens::Key::Down));
    assert!(app.session.message().is_none(), "another key takes the question back");
    app.event(javelin::testing::screens::Event::Char('q'));
    assert!(!quits(&mut app), "the question is asked again");
    app.event(javelin::testing::screens::Event::Char('Q'));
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
    f.fill_rect(0, 100, 639, 120, javelin::testing::fb::colour::BLUE);
    f.text(20, 106, "ON A BAR", javelin::testing::fb::colour::CYAN, 1);
    let rgb = f.to_rgb(Ink::BlackAndWhite, 1);
    let at = |x: usize, y: usize| [rgb[(y * W + x) * 3], rgb[(y * W + x) * 3 + 1], rgb[(y * W + x) * 3 + 2]];
    let (_, t) = f.texts().next().unwrap();
    let mut ink = 0;
    for y in t.y as usize..(t.y + t.h) as usize {
        for x in t.x as usize..(t.x + t.w) as usize {
            let p = at(x, y);
            assert!(p == [0, 0, 0] || p == [255, 255, 255], "{p:?} at {x},{y}");
            let is_ink = f.get(x, y) == javelin::testing::fb::colour::CYAN;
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
    session.set_compute(javelin::testing::screens::Compute::Background);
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
    use javelin::testing::screens::{Event, Key};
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
    use javelin::testing::screens::map::{shortfall_band, shortfalls};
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
