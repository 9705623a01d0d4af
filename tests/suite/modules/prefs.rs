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
    assert_eq!((&e.kind, e.line), (&PrefsKind::Setting("release.speed_kind".into()), Some(3)), "{e}");
    assert!(e.message.contains("\"nominal\" or \"at_release\""), "{e}");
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
    assert_eq!(e.kind, PrefsKind::Setting("window_width".into()), "{e}");
    assert!(e.message.contains("window_width = 10 is outside 320 to 16384"), "{e}");
}

#[test]
fn the_line_of_a_bad_value_comes_from_the_parser_in_any_toml_spelling() {
    // A dotted key, an inline table and a key spelled in quotes: each named at its own line.
    let text = "format = 1\n\"window_width\" = 10\nrelease.angle_deg = 1000\n\n\nrelease.height_m = -5\n";
    let (_, problems) = Prefs::from_toml_checked(text);
    let line = |key: &str| problems.iter().find(|p| p.kind == PrefsKind::Setting(key.into())).and_then(|p| p.line);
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
        let p = problems.iter().find(|p| p.kind == PrefsKind::Setting(format!("release.{key}"))).unwrap();
        let want = text.lines().position(|l| l.starts_with(key)).unwrap() + 1;
        assert_eq!(p.line, Some(want), "{p:?}");
        assert!(
            p.message.contains(&format!("release.{key} = ")) && p.message.contains("outside the limits ("),
            "{p:?}"
        );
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
