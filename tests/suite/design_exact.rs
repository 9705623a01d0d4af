//! `javelin design` and the DESIGN screen are exact about what they make (docs/design.md): the design flown
//! is the one on the screen, a diameter is taken as typed or refused, an outline that gives no number or no
//! flight says why, the outputs are written all or none, and a design search keeps the mass and the rules
//! every javelin keeps, and writes a design that reads back as itself.
use javelin::profile::{self, Mass, Profile};
use javelin::testing::headless::{self, ShotOptions};
use javelin::testing::screens::{App, Event, Key, Session};
use std::path::PathBuf;

/// The women's 600 g on the DESIGN screen, its largest-diameter station (0.84 m, 23.0 mm) chosen.
fn women_design() -> App {
    let mut s = Session::bundled();
    assert!(s.select_bundled("women-600"));
    headless::shot(s, "design", &ShotOptions::default()).unwrap()
}

/// Types `text` at the screen, then Enter.
fn enter(app: &mut App, text: &str) {
    for ch in text.chars() {
        app.event(Event::Char(ch));
    }
    app.event(Event::Key(Key::Enter));
}

fn texts(app: &App) -> String {
    app.render_screen().texts().map(|(t, _)| t.to_string()).collect::<Vec<_>>().join("\n")
}

fn message(app: &App) -> String {
    app.session.message().map(|m| m.text.clone()).unwrap_or_default()
}

/// F on the screen, and the range flown.
fn fly(app: &mut App) -> f64 {
    app.event(Event::Char('f'));
    assert_eq!(app.screen_name(), "flight", "{}", message(app));
    app.session.flight().unwrap().summary.range_m
}

/// The diameter of the chosen station of the women's 600 g (its third), m.
fn chosen_diameter(app: &App) -> f64 {
    let text = app.session.model().profile_text().unwrap();
    Profile::from_toml(text, "flown").unwrap().stations[2][1]
}

/// The regression of issue 37: F after an earlier design flew the earlier one (the session knew the models it
/// had flown by a source that every design of the screen shared). The same edit gives the same flight, alone
/// or after another design, and the javelin flown is the one on the screen.
#[test]
fn f_after_an_earlier_design_flies_the_design_on_the_screen() {
    let mut alone = women_design();
    enter(&mut alone, "23.5");
    let range_alone = fly(&mut alone);
    assert_eq!(chosen_diameter(&alone), 0.0235);

    let mut app = women_design();
    enter(&mut app, "28");
    let range_28 = fly(&mut app);
    assert_eq!(chosen_diameter(&app), 0.028);
    assert_ne!(range_28, range_alone, "two outlines, two flights");
    // Back on the screen with the 28 mm design (the session's javelin now), the same station to 23.5 mm.
    let session = std::mem::replace(&mut app.session, Session::bundled());
    let mut again = headless::shot(session, "design", &ShotOptions::default()).unwrap();
    assert!(texts(&again).contains("largest diameter 28.0 mm"), "{}", texts(&again));
    enter(&mut again, "23.5");
    assert!(texts(&again).contains("largest diameter 23.5 mm"));
    let range_again = fly(&mut again);
    assert_eq!(chosen_diameter(&again), 0.0235, "the javelin flown is the one on the screen");
    assert_eq!(range_again, range_alone, "the same design flies the same");
    // Flying the first design once more selects it again, not a copy and not the other.
    let models = again.session.models().len();
    let session = std::mem::replace(&mut again.session, Session::bundled());
    let mut third = headless::shot(session, "design", &ShotOptions::default()).unwrap();
    assert_eq!(fly(&mut third), range_alone);
    assert_eq!(third.session.models().len(), models, "one entry a design");
}

/// A diameter is taken as typed or refused with a word on the screen, never a string with characters dropped
/// ("-5" was 5, "2.5e1" 2.51, "1e308" 1308); the limits are a profile file's (0 to 50 mm).
#[test]
fn a_diameter_is_taken_as_typed_or_refused() {
    // (typed, Some(diameter taken, m) or None, what the message says)
    let cases: [(&str, Option<f64>, &str); 12] = [
        ("-5", None, "-5 mm is outside 0 to 50 mm"),
        ("2.5e1", Some(0.025), "is 25 mm: computed again"),
        ("1e308", None, "1e308 mm is outside 0 to 50 mm"),
        ("nan", None, "'nan' is not a finite number"),
        ("inf", None, "'inf' is not a finite number"),
        ("", None, "nothing typed"),
        ("  ", None, "nothing typed"),
        ("60", None, "60 mm is outside 0 to 50 mm"),
        ("50.001", None, "50.001 mm is outside"),
        ("2,5", None, "'2,5' is not a diameter"),
        ("+24.5", Some(0.0245), "is 24.5 mm"),
        ("0x19", None, "'0x19' is not a diameter"),
    ];
    for (typed, taken, said) in cases {
        let mut app = women_design();
        enter(&mut app, typed);
        assert_eq!(app.screen_name(), "design", "{typed:?}: the keys typed never leave the screen");
        let m = message(&app);
        assert!(m.contains(said), "{typed:?}: {m}");
        let screen = texts(&app);
        match taken {
            Some(d) => assert!(screen.contains(&format!("largest diameter {:.1} mm", d * 1000.0)), "{typed:?}"),
            None => assert!(screen.contains("largest diameter 23.0 mm"), "{typed:?}: the outline is as it was"),
        }
    }
    // 50 mm is a profile file's largest diameter: taken.
    let mut app = women_design();
    enter(&mut app, "50");
    assert!(texts(&app).contains("largest diameter 50.0 mm"), "{}", message(&app));
    // A diameter longer than any is refused whole, never cut to its first characters.
    let mut app = women_design();
    enter(&mut app, "25.00000000000000001");
    assert!(message(&app).contains("was longer than a diameter"), "{}", message(&app));
    assert!(texts(&app).contains("largest diameter 23.0 mm"));
    // Esc clears what is typed (nothing taken); a second Esc leaves.
    let mut app = women_design();
    for ch in "26".chars() {
        app.event(Event::Char(ch));
    }
    app.event(Event::Key(Key::Escape));
    assert_eq!(app.screen_name(), "design");
    app.event(Event::Key(Key::Enter));
    assert!(message(&app).contains("nothing typed"));
    assert!(texts(&app).contains("largest diameter 23.0 mm"));
}

/// Every station made 0 mm, one by one: the edit that would leave no javelin (a profile file would refuse it)
/// is refused with the file's reason, and the screen never shows a number that is not one.
#[test]
fn an_all_zero_outline_is_refused_with_the_reason_and_no_nan_is_shown() {
    let mut app = women_design();
    let mut refused = Vec::new();
    for _ in 0..8 {
        enter(&mut app, "0");
        let (m, screen) = (message(&app), texts(&app));
        if m.contains("not taken") {
            refused.push(m.clone());
        }
        for bad in ["NaN", "inf"] {
            assert!(!screen.contains(bad), "{bad} on the screen: {screen}");
        }
        app.event(Event::Key(Key::Down));
    }
    assert!(!refused.is_empty(), "an outline of zeros is not a javelin");
    assert!(refused.iter().all(|m| m.contains("would not be a profile")), "{refused:?}");
    // What is on the screen still flies, and F flies it.
    let screen = texts(&app);
    let largest = screen.lines().find(|l| l.contains("largest diameter")).unwrap().to_string();
    app.event(Event::Char('f'));
    assert!(app.screen_name() == "flight" || message(&app).contains("Cannot fly"), "{}", message(&app));
    let d = app.session.model().javelin().diameter_m;
    assert!(largest.contains(&format!("largest diameter {:.1} mm", d * 1000.0)), "{largest} against {d}");
}

/// A profile text named `name` (the women's 600 g's outline).
fn women_named(name: &str) -> String {
    let text = javelin::catalog::bundled_text("women-600").unwrap();
    let line = text.lines().find(|l| l.starts_with("name = ")).unwrap();
    text.replace(line, &format!("name = {}", toml::Value::String(name.into())))
}

/// The names of issue 37 that did not read back: a combining accent, a zero-width space, a soft hyphen.
const NAMES: [&str; 3] = ["Lance\u{301} 600", "Zero\u{200B}width", "soft\u{AD}hyphen"];

/// A combining accent (or U+200B, U+00AD) in a javelin's name made the DESIGN screen say the javelin "is a
/// table": the screen reads the profile the model was made from again, and that text did not read back (its
/// name in Rust's escapes, which TOML does not read). It opens, with the name as it is.
#[test]
fn a_name_with_an_accent_opens_the_design_screen() {
    for name in NAMES {
        let text = women_named(name);
        let source = javelin::aero::ModelSource::Made { origin: format!("test {name}") };
        let model = javelin::catalog::model_from_toml(&text, "accent.toml", source).unwrap();
        let mut s = Session::bundled();
        s.select_loaded(&(std::sync::Arc::new(model) as javelin::catalog::Model));
        let app = headless::shot(s, "design", &ShotOptions::default()).unwrap_or_else(|e| panic!("{name:?}: {e}"));
        assert!(texts(&app).contains(name), "{name:?}");
    }
    // And from the command line, from a file.
    let dir = tmp("accent-shot");
    let file = dir.join("lance.toml");
    std::fs::write(&file, women_named(NAMES[0])).unwrap();
    let png = dir.join("design.png");
    let o = crate::common::run_javelin(
        &["shot", "--screen", "design", "--model", file.to_str().unwrap(), "--out", png.to_str().unwrap()],
        60,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(png.is_file());
}

/// A fresh folder for a test's files.
fn tmp(what: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("design-exact-{what}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A rod balanced near its tail with almost no pitch inertia, which no VN flies (its pitch rate runs away):
/// an outline that gives no flight.
const NEEDLE: &str = "format = 1\n[javelin]\nname = \"needle\"\n[profile]\nstations = [[0.0, 0.0], [0.01, 0.02], \
    [2.5, 0.02], [2.6, 0.0]]\ngrip = { from_tip_m = 2.25, to_tip_m = 2.4, over_shaft_m = 0.005 }\n\
    [profile.mass]\nmass_kg = 0.8\ncg_from_tip_m = 2.3\npitch_inertia_kgm2 = 0.001\n";

/// `design` of an outline that gives no flight says why at every VN (it printed "NaN m none"); the JSON's
/// range is null and `no_flight` has the reason.
#[test]
fn design_of_an_outline_that_gives_no_flight_says_why_at_each_vn() {
    let dir = tmp("needle");
    let file = dir.join("needle.toml");
    std::fs::write(&file, NEEDLE).unwrap();
    let o = crate::common::run_javelin(&["design", file.to_str().unwrap()], 120);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(!text.contains("NaN"), "{text}");
    let no_flight: Vec<&str> = text.lines().filter(|l| l.contains("no flight: ")).collect();
    assert_eq!(no_flight.len(), 5, "{text}");
    assert!(no_flight.iter().all(|l| l.contains("pitch rate")), "{text}");
    let o = crate::common::run_javelin(&["design", file.to_str().unwrap(), "--format", "json"], 120);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for optimum in v["optima"].as_array().unwrap() {
        assert!(optimum["range_m"].is_null() && optimum["first_contact"].is_null(), "{optimum}");
        assert!(optimum["no_flight"].as_str().unwrap().contains("pitch rate"), "{optimum}");
    }
    // A javelin that flies has no reason given.
    let o = crate::common::run_javelin(&["design", "women-600", "--format", "json"], 120);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["optima"].as_array().unwrap().iter().all(|o| o["no_flight"].is_null() && o["range_m"].is_f64()));
}

/// `design apollo-men-800` said "no such file": it is a bundled table, not a profile; the bundled profiles are
/// named.
#[test]
fn design_of_a_bundled_table_says_it_is_a_table_and_names_the_profiles() {
    let o = crate::common::run_javelin(&["design", "apollo-men-800"], 30);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("apollo-men-800 is a bundled table model, not a profile"), "{err}");
    for name in ["apollo-men-800-profile", "old-rules-men-800-profile", "aerodyne-ladies-600-profile", "women-600"] {
        assert!(err.contains(name), "{name}: {err}");
    }
    assert!(!err.contains("no such file"), "{err}");
}

/// Every output path is checked before any work, and nothing is written when any cannot be.
#[test]
fn design_outputs_are_checked_first_and_written_all_or_none() {
    let dir = tmp("outputs");
    let table = dir.join("table.toml");
    let design = dir.join("design.toml");
    let there = dir.join("there.toml");
    std::fs::write(&there, "kept").unwrap();
    let p = |x: &PathBuf| x.to_str().unwrap().to_string();
    let missing = p(&dir.join("no-such-folder").join("t.toml"));
    // (arguments after the profile, what the message says)
    let cases: [(Vec<String>, &str); 5] = [
        (vec!["--write-table".into(), missing.clone()], "--write-table"),
        (vec!["--write-table".into(), p(&there)], "exists already"),
        (vec!["--write-table".into(), p(&table), "--optimise".into(), "--write-design".into(), p(&there)], "exists"),
        (vec!["--write-table".into(), p(&table), "--optimise".into(), "--write-design".into(), missing], "folder"),
        (
            vec!["--write-table".into(), p(&table), "--optimise".into(), "--write-design".into(), p(&table)],
            "its own file",
        ),
    ];
    for (args, said) in cases {
        let mut all = vec!["design", "women-600"];
        all.extend(args.iter().map(String::as_str));
        let started = std::time::Instant::now();
        let o = crate::common::run_javelin(&all, 60);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{all:?}: {err}");
        assert!(err.contains(said), "{all:?}: {err}");
        assert!(o.stdout.is_empty(), "{all:?}: nothing reported");
        // Before any work: a design search takes tens of seconds, its optima seconds.
        assert!(started.elapsed().as_secs_f64() < 5.0, "{all:?}: {:?}", started.elapsed());
        assert!(!table.exists() && !design.exists(), "{all:?}: nothing written");
        assert_eq!(std::fs::read_to_string(&there).unwrap(), "kept");
    }
}

/// A men's 700 g profile by parts with a long head (1.2 m): the rule set has no table of dimensions.
const LONG_HEAD_700: &str = "format = 1\n[javelin]\nname = \"Long head 700\"\nrule_set = \"men-700\"\n[profile]\n\
    stations = [[0.0, 0.0], [0.305, 0.0232], [0.915, 0.026], [1.055, 0.0258], [1.85, 0.0209], [2.18, 0.0158], \
    [2.29, 0.0113], [2.45, 0.0045]]\ngrip = { from_tip_m = 0.915, to_tip_m = 1.055, over_shaft_m = 0.006 }\n\
    [profile.parts]\nhead = { length_m = 1.2, mass_kg = 0.466 }\nshaft_kg_per_m = 0.1475\ngrip_kg = 0.05\n";

/// A youth 400 g javelin, measured (a light implement; its rule set has no table of dimensions either).
const YOUTH_400: &str = "format = 1\n[javelin]\nname = \"Youth 400\"\nrule_set = \"youth-400\"\n[profile]\n\
    stations = [[0.0, 0.0], [0.2364, 0.0196], [0.7093, 0.022], [0.8275, 0.0218], [1.4356, 0.0177], \
    [1.6889, 0.0134], [1.7733, 0.0096], [1.9, 0.0038]]\ngrip = { from_tip_m = 0.7093, to_tip_m = 0.8275, \
    over_shaft_m = 0.005 }\n[profile.mass]\nmass_kg = 0.4\ncg_from_tip_m = 0.8\n";

fn rods(name: &str) -> Profile {
    match name {
        "long-head-700" => Profile::from_toml(LONG_HEAD_700, "long-head-700.toml").unwrap(),
        "youth-400" => Profile::from_toml(YOUTH_400, "youth-400.toml").unwrap(),
        bundled => Profile::from_toml(javelin::catalog::bundled_text(bundled).unwrap(), bundled).unwrap(),
    }
}

/// Whether every number of a TOML text is finite.
fn all_finite(text: &str) -> bool {
    fn finite(v: &toml::Value) -> bool {
        match v {
            toml::Value::Float(f) => f.is_finite(),
            toml::Value::Array(a) => a.iter().all(finite),
            toml::Value::Table(t) => t.values().all(finite),
            _ => true,
        }
    }
    text.parse::<toml::Table>().is_ok_and(|t| t.values().all(finite))
}

/// Every design search keeps the start's mass and the rules of construction every javelin keeps, whatever
/// its rule set: the grip over the CG (a men's 700 g design had moved it 0.54 m away), no station behind the
/// grip under 3.5 mm, the grip at most 8 mm over the shaft; and never holds a number that is not finite.
#[test]
fn every_design_search_keeps_the_mass_and_the_grip_over_its_cg() {
    for name in ["apollo-men-800-profile", "women-600", "long-head-700", "youth-400"] {
        let start = rods(name);
        let d = javelin::design::optimise_design(&start, &profile::CALIBRATED, &[28.0], 40, &|_, _| {})
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let (m0, ..) = start.mass_properties();
        let (m, cg, inertia) = d.profile.mass_properties();
        assert!((m - m0).abs() <= 1e-9, "{name}: the mass kept, {m0} kg to {m} kg");
        let g = d.profile.grip;
        assert!((g.from_tip_m..=g.to_tip_m).contains(&cg), "{name}: the CG {cg} m under the grip {g:?}");
        assert!(g.over_shaft_m <= 0.008, "{name}");
        for s in d.profile.stations.iter().filter(|s| s[0] >= g.to_tip_m) {
            assert!(s[1] >= 0.0035 - 1e-12, "{name}: {s:?} behind the grip");
        }
        assert!(inertia.is_finite() && d.score_m.is_finite(), "{name}");
        assert!(javelin::design::broken_rules(&d.profile).is_empty(), "{name}: {:?}", d.profile);
        if let Mass::Parts { head_kg, shaft_kg_per_m, .. } = d.profile.mass {
            assert!(head_kg.is_finite() && head_kg >= 0.0 && shaft_kg_per_m.is_finite() && shaft_kg_per_m >= 0.0);
        }
    }
}

/// A knob setting that cannot keep the mass is refused, never made with a part of infinite or negative mass:
/// a head that runs to the tail leaves no shaft to move mass to (that gave `shaft_kg_per_m = inf`).
#[test]
fn a_cg_that_cannot_be_reached_with_the_mass_kept_is_refused() {
    use javelin::design::{Knobs, apply, knobs_of};
    let whole_head = LONG_HEAD_700.replace("length_m = 1.2", "length_m = 2.45");
    let p = Profile::from_toml(&whole_head, "whole-head.toml").unwrap();
    assert_eq!(apply(&p, &knobs_of(&p)).as_ref(), Some(&p), "the start's own knobs change nothing");
    assert_eq!(apply(&p, &Knobs { cg_from_tip_m: knobs_of(&p).cg_from_tip_m - 0.02, ..knobs_of(&p) }), None);
    // More than the head weighs cannot move forward out of it.
    let p = rods("long-head-700");
    assert_eq!(apply(&p, &Knobs { cg_from_tip_m: 0.3, ..knobs_of(&p) }), None);
    let moved = apply(&p, &Knobs { cg_from_tip_m: 0.9, ..knobs_of(&p) }).unwrap();
    let (m, cg, _) = moved.mass_properties();
    assert!((m - p.mass_properties().0).abs() < 1e-12 && (cg - 0.9).abs() < 1e-9, "{m} {cg}");
    for k in [f64::NAN, f64::INFINITY] {
        assert_eq!(apply(&p, &Knobs { tail_scale: k, ..knobs_of(&p) }), None);
    }
}

/// A written design reads back as itself, with the mass kept and no `inf` or NaN in it, whatever its name:
/// through `design --optimise --write-design` (the names of issue 37 were written in Rust's escapes).
#[test]
fn a_written_design_reads_back_as_itself_whatever_its_name() {
    let dir = tmp("names");
    for (i, name) in NAMES.iter().enumerate() {
        let file = dir.join(format!("named-{i}.toml"));
        std::fs::write(&file, women_named(name)).unwrap();
        let start = Profile::from_toml(&women_named(name), "start").unwrap();
        let out = dir.join(format!("design-{i}.toml"));
        let o = crate::common::run_javelin(
            &["design", file.to_str().unwrap(), "--optimise", "--write-design", out.to_str().unwrap()],
            600,
        );
        assert!(o.status.success(), "{name:?}: {}", String::from_utf8_lossy(&o.stderr));
        let written = std::fs::read_to_string(&out).unwrap();
        assert!(all_finite(&written) && !written.contains("\\u{"), "{written}");
        let back = Profile::from_toml(&written, "back").unwrap_or_else(|e| panic!("{name:?}: {e}\n{written}"));
        assert_eq!(back.name, format!("{name} (optimised design)"));
        assert_eq!(Profile::from_toml(&back.to_toml(), "again").unwrap(), back, "{name:?}: reads back as itself");
        assert!((back.mass_properties().0 - start.mass_properties().0).abs() <= 1e-9, "{name:?}: the mass kept");
        assert!(javelin::design::broken_rules(&back).is_empty());
    }
}

/// The long-headed 700 g profile by parts through the command: the design written has finite parts and the
/// start's mass (it was `shaft_kg_per_m = inf`, then 143 g lighter).
#[test]
fn the_long_headed_700_g_design_is_written_with_its_mass() {
    let dir = tmp("long-head");
    let file = dir.join("long.toml");
    std::fs::write(&file, LONG_HEAD_700).unwrap();
    let out = dir.join("design.toml");
    let o = crate::common::run_javelin(
        &["design", file.to_str().unwrap(), "--optimise", "--write-design", out.to_str().unwrap()],
        600,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let written = std::fs::read_to_string(&out).unwrap();
    assert!(all_finite(&written), "{written}");
    let back = Profile::from_toml(&written, "back").unwrap();
    let start = Profile::from_toml(LONG_HEAD_700, "start").unwrap();
    assert!((back.mass_properties().0 - start.mass_properties().0).abs() <= 1e-9, "{written}");
    let (cg, g) = (back.mass_properties().1, back.grip);
    assert!((g.from_tip_m..=g.to_tip_m).contains(&cg), "{written}");
}

/// `design` and the DESIGN screen say "stable" only where it holds, naming the angle below which it does not,
/// with the margins at 2, 5 and 10 deg; and list the drag term by term (friction, grip, tip, base).
#[test]
fn stability_and_the_drag_terms_are_shown_as_they_are() {
    for name in ["women-600", "apollo-men-800-profile"] {
        let o = crate::common::run_javelin(&["design", name, "--format", "json"], 120);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let s = &v["stability"];
        let alphas: Vec<f64> =
            s["margins"].as_array().unwrap().iter().map(|m| m["alpha_deg"].as_f64().unwrap()).collect();
        assert_eq!(alphas, [2.0, 5.0, 10.0], "{name}");
        let at_5 = s["margins"][1]["static_margin_m"].as_f64().unwrap();
        assert!((at_5 - v["key"]["static_margin_m"].as_f64().unwrap()).abs() < 1e-12, "{name}");
        let d = &v["drag"];
        let terms: f64 = ["friction", "grip", "tip", "base"].iter().map(|k| d[k].as_f64().unwrap()).sum();
        assert!((terms - d["total"].as_f64().unwrap()).abs() < 1e-12, "{name}: {d}");
        assert!(d["friction"].as_f64().unwrap() > 0.0 && d["total"].as_f64().unwrap() > 0.0, "{name}: {d}");
        // The text says so in words: "stable" only without an angle below which it is not.
        let o = crate::common::run_javelin(&["design", name], 120);
        let text = String::from_utf8(o.stdout).unwrap();
        let line = text.lines().find(|l| l.starts_with("static margin")).unwrap();
        match s["unstable_below_deg"].as_f64() {
            None => assert!(line.contains("stable from 0 to 10 deg") && !line.contains("unstable"), "{line}"),
            Some(a) if a < 10.0 => assert!(line.contains(&format!("unstable below {a:.2} deg")), "{line}"),
            Some(_) => assert!(line.contains("unstable from 0 to 10 deg"), "{line}"),
        }
        assert!(text.lines().any(|l| l.contains("friction") && l.contains("grip") && l.contains("base")), "{text}");
        // The screen says the same.
        let mut session = Session::bundled();
        assert!(session.select_bundled(name));
        let screen = texts(&headless::shot(session, "design", &ShotOptions::default()).unwrap());
        match s["unstable_below_deg"].as_f64() {
            None => assert!(screen.contains("stable from 0 to 10 deg") && !screen.contains("UNSTABLE"), "{screen}"),
            Some(a) if a < 10.0 => assert!(screen.contains(&format!("UNSTABLE below {a:.2} deg")), "{screen}"),
            Some(_) => assert!(screen.contains("UNSTABLE from 0 to 10 deg"), "{screen}"),
        }
        assert!(screen.contains(&format!("{:+.3} m at 5 deg", at_5)), "{screen}");
        assert!(screen.contains("CD0 at 26 m/s: friction "), "{screen}");
    }
}
