//! `prefs`'s own tests.

use javelin::flight::Release;
use javelin::testing::prefs::*;

#[test]
fn the_speed_kind_is_read_and_so_is_the_older_flag() {
    use javelin::flight::SpeedKind;
    let read =
        |release: &str| Prefs::from_toml(&format!("format = 1\n[release]\n{release}\n")).map(|p| p.release.speed_kind);
    assert_eq!(read("speed_kind = \"at_release\""), Ok(SpeedKind::AtRelease));
    assert_eq!(read("speed_kind = \"nominal\""), Ok(SpeedKind::Nominal));
    assert_eq!(read("speed_is_nominal = false"), Ok(SpeedKind::AtRelease));
    let e = read("speed_kind = \"fast\"").unwrap_err();
    assert_eq!((e.key.as_deref(), e.line), (Some("release.speed_kind"), Some(3)), "{e}");
    assert_eq!(e.kind, PrefsKind::NotOneOf { expected: "\"nominal\" or \"at_release\"" }, "{e}");
    let p = Prefs { release: Release { speed_kind: SpeedKind::AtRelease, ..Release::default() }, ..Prefs::default() };
    assert_eq!(Prefs::from_toml(&p.to_toml()), Ok(p));
}

#[test]
fn settings_round_trip_and_corrupt_files_are_errors() {
    let p = Prefs { model: "aerodyne-ladies-600".into(), window_width: 900, ..Prefs::default() };
    assert_eq!(Prefs::from_toml(&p.to_toml()), Ok(p));
    for bad in ["", "format = 1\nmodel = [", "not toml at all [", "format = 2\nmodel = 'x'"] {
        assert!(Prefs::from_toml(bad).is_err(), "{bad:?}");
    }
    let p = Prefs { window_width: 10, ..Prefs::default() };
    let e = Prefs::from_toml(&p.to_toml()).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("window_width"), "{e}");
    assert_eq!(e.kind, PrefsKind::OutsideRange { value: 10, lo: 320, hi: 16384, unit: "pixels" }, "{e}");
}

#[test]
fn the_line_of_a_bad_value_comes_from_the_parser_in_any_toml_spelling() {
    // A dotted key, an inline table and a key spelled in quotes: each named at its own line.
    let text = "format = 1\n\"window_width\" = 10\nrelease.angle_deg = 1000\n\n\nrelease.height_m = -5\n";
    let (_, problems) = Prefs::from_toml_checked(text);
    let line = |key: &str| problems.iter().find(|p| p.key.as_deref() == Some(key)).and_then(|p| p.line);
    assert_eq!(
        (line("window_width"), line("release.angle_deg"), line("release.height_m")),
        (Some(2), Some(3), Some(6))
    );
    let (_, problems) = Prefs::from_toml_checked("format = 1\n\nrelease = { speed_mps = 30.0, angle_deg = 1000 }\n");
    assert_eq!(problems.iter().map(|p| p.line).collect::<Vec<_>>(), [Some(3)], "{problems:?}");
}

#[test]
fn bad_release_values_are_named_by_line_and_replaced_by_the_defaults() {
    let mine = Prefs { model: "old-rules-men-800".into(), ..Prefs::default() };
    let text = mine
        .to_toml()
        .replace("attack_deg = 0.0", "attack_deg = 1e300")
        .replace("speed_mps = 30.0", "speed_mps = nan")
        .replace("height_m = 1.8", "height_m = -5")
        .replace("angle_deg = 35.0", "angle_deg = 1000");
    let (p, problems) = Prefs::from_toml_checked(&text);
    assert_eq!(p.model, "old-rules-men-800", "the good values are kept");
    assert_eq!(p.release, Release::default(), "each bad value is the default");
    assert_eq!(problems.len(), 4, "{problems:?}");
    for key in ["speed_mps", "angle_deg", "attack_deg", "height_m"] {
        let p = problems.iter().find(|p| p.key.as_deref() == Some(&format!("release.{key}"))).unwrap();
        let want = text.lines().position(|l| l.starts_with(key)).unwrap() + 1;
        assert_eq!(p.line, Some(want), "{p:?}");
        assert!(matches!(p.kind, PrefsKind::OutsideLimits { .. }), "{p:?}");
    }
}

#[test]
fn a_corrupt_settings_file_is_reported_kept_and_replaced() {
    let dir = crate::common::tmp().join(format!("javelin-prefs-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let path = dir.join("settings.toml");
    assert_eq!(Prefs::load(&path), (Prefs::default(), None), "missing: the defaults, quietly");
    let mine = Prefs { model: "old-rules-men-800".into(), ..Prefs::default() };
    mine.save(&path).unwrap();
    assert_eq!(Prefs::load(&path), (mine, None));
    std::fs::write(&path, "format = 1\nmodel = [").unwrap();
    let (p, message) = Prefs::load(&path);
    assert_eq!(p, Prefs::default());
    let m = message.unwrap();
    assert!(m.contains("line 2: ") && m.contains("kept as") && m.contains("settings.toml.bad"), "{m}");
    assert_eq!(std::fs::read_to_string(dir.join("settings.toml.bad")).unwrap(), "format = 1\nmodel = [");
    assert_eq!(Prefs::load(&path), (Prefs::default(), None), "the file was replaced");
    std::fs::write(&path, "format = 1\nmodel = [").unwrap();
    let (_, m) = Prefs::load(&path);
    assert!(m.unwrap().contains("settings.toml.bad.2"), "a second bad file does not overwrite the first");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn each_kind_of_problem_is_worded_as_the_user_reads_it() {
    let text = "format = 1\nmodel = 3\nwindow_width = 10\nshoe = 1\n[release]\nangle_deg = 1000\nspeed_mps = 'x'\n\
                speed_is_nominal = 1\n";
    let (_, problems) = Prefs::from_toml_checked(text);
    // In the order of the keys, as the TOML table holds them.
    let words: Vec<String> = problems.iter().map(PrefsProblem::to_string).collect();
    assert_eq!(
        words,
        [
            "line 2: model has the wrong type (integer); the default is used",
            "line 6: release.angle_deg = 1000 is outside the limits (-10 to 80 deg); the default 35 is used",
            "line 8: release.speed_is_nominal must be true or false; the default is used",
            "line 7: release.speed_mps must be a number, found string; the default is used",
            "line 4: unknown setting 'shoe' (ignored)",
            "line 3: window_width = 10 is outside 320 to 16384 pixels; the default is used",
        ],
        "{problems:?}"
    );
    let e = Prefs::from_toml("format = 2\n").unwrap_err();
    assert_eq!(e.to_string(), "line 1: settings format 2, this program reads format 1; the defaults are used");
    let e = Prefs::from_toml("model = 'x'\n").unwrap_err();
    assert_eq!(e.to_string(), "settings format none, this program reads format 1; the defaults are used");
}

#[test]
fn a_name_a_terminal_cannot_show_is_a_text_problem_and_the_default_is_kept() {
    use javelin::testing::text::TextProblem;
    let (p, problems) = Prefs::from_toml_checked("format = 1\nmodel = \"apollo\\u001b[31m\"\n");
    assert_eq!(p.model, Prefs::default().model);
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert_eq!(problems[0].key.as_deref(), Some("model"));
    assert_eq!(problems[0].kind, PrefsKind::Text(TextProblem::Control('\u{1b}')));
    let words = "model contains the control character U+001B; names are printable text; the default is used";
    assert!(problems[0].to_string().ends_with(words), "{}", problems[0]);
}
