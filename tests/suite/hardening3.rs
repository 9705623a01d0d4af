//! Bad input, third round (issue 38): each class of problem held everywhere it applies, not only at the
//! example an outside test found. The binary runs under a deadline (a guard, not a timing assertion).
use crate::common::{fails, men_toml, run_javelin, strings};
use javelin::table::TableModel;
use std::path::{Path, PathBuf};

/// A fresh folder for one test, under the tests' own temporary folder.
fn scratch(name: &str) -> PathBuf {
    crate::common::scratch("hard3", name)
}

/// The errors of the men's table with one row replaced.
fn table_errors(from: &str, to: &str) -> Vec<javelin::table::DataError> {
    let text = men_toml();
    assert!(text.contains(from), "{from:?}");
    match TableModel::from_toml(&text.replacen(from, to, 1), "t.toml") {
        Ok(_) => panic!("{to:?} should be refused"),
        Err(e) => e.0,
    }
}

#[test]
fn one_bad_row_is_one_error_not_a_cascade() {
    let first = "[  0.0,  0.00000,  0.01800,  0.00000]";
    let second = "[  2.0,  0.00295,  0.01809, -0.00018]";
    let fourth = "[  6.0,  0.01347,  0.01932, -0.00086]";
    for (row, to, field) in [
        (first, "[  0.0,  0.00000, -0.01800,  0.00000]", "aero.table[0].points[0]"),
        (first, "[  nan,  0.00000,  0.01800,  0.00000]", "aero.table[0].points[0]"),
        (first, "[  0.0,  0.00000,  0.01800]", "aero.table[0].points[0]"),
        (first, "[  0.0,  0.5,  0.01800,  0.00000]", "aero.table[0].points[0]"),
        (first, "[  200.0,  0.00000,  0.01800,  0.00000]", "aero.table[0].points[0]"),
        (first, "[  -1.0,  0.00000,  0.01800,  0.00000]", "aero.table[0].points[0]"),
        (second, "[  2.0,  0.00295,  inf, -0.00018]", "aero.table[0].points[1]"),
        (second, "[  200.0,  0.00295,  0.01809, -0.00018]", "aero.table[0].points[1]"),
        (fourth, "[  60.0,  0.01347,  0.01932, -0.00086]", "aero.table[0].points[4]"),
        (fourth, "[  1.0,  0.01347,  0.01932, -0.00086]", "aero.table[0].points[3]"),
    ] {
        let errors = table_errors(row, to);
        assert_eq!(errors.len(), 1, "{to}: {errors:#?}");
        assert_eq!(errors[0].field, field, "{to}");
    }
}

fn ok(args: &[&str]) -> String {
    let o = run_javelin(args, 120);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Everything under `dir`, as sorted relative paths (links not followed).
fn tree(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            out.push(p.strip_prefix(dir).unwrap().display().to_string());
            if std::fs::symlink_metadata(&p).unwrap().is_dir() {
                todo.push(p);
            }
        }
    }
    out.sort();
    out
}

/// A folder `real/` and a link `link` to it in `d`.
#[cfg(unix)]
fn linked_folder(d: &Path) -> (PathBuf, PathBuf) {
    let real = d.join("real");
    std::fs::create_dir_all(&real).unwrap();
    let link = d.join("link");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    (real, link)
}

#[cfg(unix)]
#[test]
fn no_output_of_any_command_goes_through_a_link_however_the_path_is_spelt() {
    let d = scratch("links");
    let (real, link) = linked_folder(&d);
    let l = link.display().to_string();
    let script = d.join("s.txt");
    std::fs::write(&script, "dump title\n").unwrap();
    let s = script.to_str().unwrap();
    for spelt in [format!("{l}/"), format!("{l}/sub"), format!("{l}/sub/"), format!("{l}/./sub"), l.clone()] {
        let file = |name: &str| format!("{}/{name}", spelt.trim_end_matches('/'));
        let evaluate = ["evaluate", "--model", "women-600", "--against", "aerodyne-ladies-600", "--speeds", "24:26:2"];
        let mut cases: Vec<Vec<String>> = vec![
            strings(&["script", s, "--out-dir", &spelt]),
            strings(&[&evaluate[..], &["--format", "html", "--out-dir", &spelt]].concat()),
            strings(&[
                "shot",
                "--screen",
                "title",
                "--out",
                &d.join("t.png").display().to_string(),
                "--texts",
                &file("t.json"),
            ]),
            strings(&["design", "women-600", "--write-table", &file("t.toml")]),
        ];
        for (mut args, ext) in crate::common::file_outputs() {
            args.push(file(&format!("out.{ext}")));
            cases.push(args);
        }
        for args in cases {
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            fails(&args, "is a symbolic link");
        }
    }
    assert!(tree(&real).is_empty(), "written through the link: {:?}", tree(&real));
    assert!(!d.join("t.png").exists(), "a refused shot wrote its PNG");
}

#[test]
fn a_command_that_fails_writes_nothing() {
    let d = scratch("nothing");
    let p = |n: &str| d.join(n).display().to_string();
    // The second output refused: the first is not written either.
    fails(
        &["design", "women-600", "--write-table", &p("t1.toml"), "--optimise", "--write-design", &p("missing/x.toml")],
        "the folder does not exist",
    );
    fails(&["shot", "--screen", "title", "--out", &p("missing/t.png"), "--texts", &p("t.json")], "--out");
    std::fs::write(d.join("there.png"), "x").unwrap();
    fails(&["shot", "--screen", "title", "--out", &p("there.png"), "--texts", &p("t2.json")], "exists already");
    fails(&["spread", "--n", "10", "--draws", &p("d.csv"), "--hist", &p("missing/h.png")], "--hist");
    fails(&["spread", "--n", "10", "--draws", &p("d.CSV"), "--hist", &p("d.txt")], "--hist");
    // Two outputs of one command on one file.
    fails(
        &["design", "women-600", "--write-table", &p("same.toml"), "--optimise", "--write-design", &p("./same.toml")],
        "both name",
    );
    // A script whose dump exists already: refused before the first step (and its own dumps folder too).
    std::fs::create_dir_all(d.join("out")).unwrap();
    std::fs::write(d.join("out/b.png"), "x").unwrap();
    std::fs::write(d.join("s.txt"), "dump a\nkey Enter\ndump b\n").unwrap();
    fails(&["script", &p("s.txt"), "--out-dir", &p("out")], "b.png");
    // A report folder refused before the throws are flown, and not made.
    fails(
        &[
            "evaluate",
            "--model",
            "women-600",
            "--against",
            "aerodyne-ladies-600",
            "--format",
            "md",
            "--out-dir",
            &p("there.png/r"),
        ],
        "is not a folder",
    );
    // A name that ends in a slash is a folder's name, not a file's.
    fails(&["shot", "--screen", "title", "--out", &p("x.png/")], "ends with a slash");
    let mut left = tree(&d);
    left.retain(|f| !["there.png", "s.txt", "out", "out/b.png"].contains(&f.as_str()));
    assert!(left.is_empty(), "a failed command wrote {left:?}");
}

#[cfg(unix)]
#[test]
fn models_list_prints_every_name_on_one_line() {
    let d = scratch("names");
    std::fs::write(d.join("evil\napollo-men-800  Apollo  bundled.toml"), men_toml()).unwrap();
    std::fs::write(d.join("bell\u{7}.toml"), men_toml()).unwrap();
    std::fs::write(d.join("tab\there.toml"), men_toml()).unwrap();
    let o = run_javelin(&["models", "list", "--models-dir", d.to_str().unwrap()], 30);
    assert!(o.status.success());
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    for text in [&out, &err] {
        assert!(!text.contains('\u{7}') && !text.contains('\t'), "{text:?}");
        assert!(!text.lines().any(|l| l.starts_with("apollo-men-800  Apollo  bundled")), "a forged line: {text}");
    }
    assert_eq!(
        out.lines().count(),
        javelin::catalog::BUNDLED.len() + javelin::catalog::BUNDLED_PROFILES.len(),
        "{out}"
    );
    assert_eq!(err.matches("rename it").count(), 3, "{err}");
    assert!(err.contains("\\u{a}apollo-men-800"), "{err}");
}

#[cfg(unix)]
#[test]
fn a_chosen_models_folder_that_is_not_one_is_said() {
    let d = scratch("modelsdir");
    let file = d.join("file.toml");
    std::fs::write(&file, men_toml()).unwrap();
    let looped = d.join("loop");
    std::os::unix::fs::symlink(&looped, &looped).unwrap();
    let missing = d.join("missing");
    for (dir, says) in [(&missing, "no such folder"), (&file, "a file, not a folder"), (&looped, "cannot be followed")]
    {
        let dir = dir.to_str().unwrap();
        // Before the subcommand, after it, and by the environment.
        fails(&["--models-dir", dir, "models", "list"], says);
        fails(&["models", "list", "--models-dir", dir], says);
        fails(&["fly", "--models-dir", dir], "--models-dir");
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_javelin"))
            .args(["models", "list"])
            .env("JAVELIN_MODELS_DIR", dir)
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.code() == Some(1) && e.contains("JAVELIN_MODELS_DIR") && e.contains(says), "{e}");
    }
    // Given before the subcommand, as `javelin --help` lists it, it works there too.
    let mine = d.join("mine");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("proto.toml"), men_toml()).unwrap();
    assert!(ok(&["--models-dir", mine.to_str().unwrap(), "models", "list"]).contains("proto"));
}

/// The texts a screen set up as `javelin shot` sets it up draws.
fn texts_of(session: javelin::screens::Session, screen: &str, var: Option<javelin::inputs::Var>) -> Vec<String> {
    let opts = javelin::headless::ShotOptions { time_s: None, graph: None, var, throws: None };
    let app = javelin::headless::shot(session, screen, &opts).unwrap_or_else(|e| panic!("{screen}: {e}"));
    app.render().texts().map(|(s, _)| s.to_string()).collect()
}

#[test]
fn scripts_are_bounded_and_their_words_say_where() {
    use javelin::script::{DumpInk, MAX_STEPS, ScriptProblem, Step, parse};
    let many = "key Enter\n".repeat(MAX_STEPS + 1);
    let e = parse(&many).unwrap_err();
    assert_eq!((e.line, &e.problem), (MAX_STEPS + 1, &ScriptProblem::TooManySteps));
    assert!(e.to_string().contains(&format!("at most {MAX_STEPS} steps")), "{e}");
    assert!(parse(&"key Enter\n".repeat(MAX_STEPS)).is_ok());
    let e = parse(&"wait 600\n".repeat(7)).unwrap_err();
    assert_eq!((e.line, &e.problem), (7, &ScriptProblem::TooLong));
    assert!(e.to_string().contains("3600 s"), "{e}");
    // One character is the key that types it.
    assert_eq!(parse("key 5\nkey K\n").unwrap().steps, [Step::Type("5".into()), Step::Type("K".into())]);
    assert!(parse("key 55\n").unwrap_err().to_string().contains("`type TEXT`"));
    // A repeated dump names both lines, before anything runs.
    let e = parse("dump a\nkey Enter\ndump a bw\n").unwrap_err();
    assert_eq!((e.line, &e.problem), (3, &ScriptProblem::DumpTwice { first: 1 }));
    assert!(e.to_string().starts_with("script line 3: line 1 dumps this name already"), "{e}");
    // Both flash phases by name; the default is phase 0, as `shot`'s.
    let inks: Vec<DumpInk> = parse("dump a\ndump b phase0\ndump c phase1\ndump d bw\n")
        .unwrap()
        .steps
        .into_iter()
        .map(|s| match s {
            Step::Dump { ink, .. } => ink,
            other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(inks, [DumpInk::Phase0, DumpInk::Phase0, DumpInk::Phase1, DumpInk::BlackAndWhite]);
    assert_eq!(DumpInk::Phase0.ink(), javelin::fb::Ink::Colour { phase: 0 });
    assert!(matches!(parse("dump a phase0 phase1\n").unwrap_err().problem, ScriptProblem::DumpOptions));
    // The binary: a script too long is refused at once, and a failed expect names the file and the line.
    let d = scratch("scripts");
    let long = d.join("long.txt");
    std::fs::write(&long, "wait 600\n".repeat(1_000)).unwrap();
    fails(&["script", long.to_str().unwrap(), "--out-dir", d.join("o").to_str().unwrap()], "long.txt: script line 7");
    let s = d.join("expect.txt");
    std::fs::write(&s, "key Enter\nexpect NOTHING LIKE THIS\n").unwrap();
    fails(
        &["script", s.to_str().unwrap(), "--out-dir", d.join("o").to_str().unwrap()],
        &format!("{}: script line 2: no text on the screen contains", s.display()),
    );
}

#[test]
fn the_screens_say_what_they_use() {
    use javelin::flight::{Release, SpeedKind};
    use javelin::screens::Session;
    // A measured throw's fixed VK(0), as the settings bring it back after a restart: not called VN.
    let mut s = Session::bundled();
    s.set_release(Release { speed_mps: 28.4, speed_kind: SpeedKind::AtRelease, ..Release::default() });
    let texts = texts_of(s, "input", Some(javelin::inputs::Var::Speed));
    assert!(texts.iter().any(|t| t == "release speed"), "{texts:?}");
    assert!(texts.iter().any(|t| t.contains("given: relation off")), "{texts:?}");
    assert!(texts.iter().any(|t| t.starts_with("Enter release speed VK(0)")), "{texts:?}");
    assert!(!texts.iter().any(|t| t.contains("nominal speed") || t == "VN"), "{texts:?}");
    let texts = texts_of(Session::bundled(), "input", Some(javelin::inputs::Var::Speed));
    assert!(texts.iter().any(|t| t == "nominal speed"), "{texts:?}");
    // The EVALUATE screen names the release height it uses (the session's).
    let mut s = Session::bundled();
    s.set_release(Release { height_m: 1.75, ..Release::default() });
    let texts = texts_of(s, "evaluate", None);
    assert!(texts.iter().any(|t| t.contains("z(0) 1.75 m")), "{texts:?}");
    // The title lists every bundled javelin, each tagged by where its table comes from.
    let s = Session::bundled();
    assert_eq!(s.models().len(), javelin::catalog::BUNDLED.len() + javelin::catalog::BUNDLED_PROFILES.len());
    let texts = texts_of(s, "title", None);
    for (key, _) in javelin::catalog::BUNDLED_PROFILES {
        // Cut to fit beside its tag, the name still begins the row.
        let name: String = javelin::catalog::bundled(key).unwrap().javelin().name.chars().take(30).collect();
        assert!(texts.iter().any(|t| t.contains(&name)), "{name} not on the title: {texts:?}");
    }
    let tags: Vec<&String> = texts.iter().filter(|t| t.ends_with(" m") && t.contains(" g ")).collect();
    let profiles = javelin::catalog::BUNDLED_PROFILES.len();
    assert_eq!(tags.len(), javelin::catalog::BUNDLED.len() + profiles, "{tags:?}");
    let made = tags.iter().filter(|t| t.starts_with("profile ")).count();
    assert_eq!(made, profiles + 1, "the profiles and women-600: {tags:?}");
}

#[test]
fn no_type_name_of_the_program_reaches_a_user() {
    let text = men_toml();
    for (from, to) in [
        ("[javelin]", "javelin = 5\n[other]"),
        ("[aero]", "aero = \"x\"\n[other2]"),
        ("points = [", "points = 3\nxpoints = ["),
        ("symmetric = true", "symmetric = \"yes\""),
    ] {
        assert!(text.contains(from), "{from}");
        let e = match TableModel::from_toml(&text.replacen(from, to, 1), "t.toml") {
            Ok(_) => panic!("{to} accepted"),
            Err(e) => e.to_string(),
        };
        for internal in ["struct", "enum ", "Raw", "Spanned"] {
            assert!(!e.contains(internal), "{to}: {e}");
        }
    }
}

#[test]
fn file_and_settings_errors_have_kinds_to_match() {
    use javelin::files::{FileProblem, Thing, read_text};
    use javelin::inputs::Var;
    use javelin::prefs::{Prefs, PrefsKind};
    let d = scratch("kinds");
    assert_eq!(read_text(&d.join("none.toml")).unwrap_err().kind, FileProblem::Missing { link_to: None });
    assert_eq!(read_text(&d).unwrap_err().kind, FileProblem::NotRegular { thing: Thing::Folder, through_link: false });
    std::fs::write(d.join("latin1.toml"), b"a = 1\nname = \"caf\xe9\"\n").unwrap();
    let e = read_text(&d.join("latin1.toml")).unwrap_err();
    assert_eq!((e.kind, e.line), (FileProblem::NotUtf8 { byte: 0xe9 }, Some(2)));
    let (_, problems) = Prefs::from_toml_checked("format = 1\n[release]\nspeed_mps = 99\nshoe = 3\n");
    let found: Vec<(Option<&str>, &PrefsKind)> = problems.iter().map(|p| (p.key.as_deref(), &p.kind)).collect();
    let speed = PrefsKind::OutsideLimits { var: Var::Speed, value: 99.0, default: 30.0 };
    assert_eq!(found, [(Some("release.shoe"), &PrefsKind::Unknown), (Some("release.speed_mps"), &speed)]);
    assert!(matches!(Prefs::from_toml_checked("format = [").1[0].kind, PrefsKind::Syntax(_)));
}

#[test]
fn exit_codes_tell_usage_from_bad_input() {
    let code = |args: &[&str]| run_javelin(args, 60).status.code();
    // Usage: the command line itself.
    assert_eq!(code(&["fly", "--no-such-flag"]), Some(2));
    assert_eq!(code(&["map", "--x", "angle:30:40:3", "--y", "attack:-2:2:3", "--dt", "0.01"]), Some(2));
    assert_eq!(code(&["--frame-log", "x.csv", "fly"]), Some(2));
    // Bad input or a file.
    assert_eq!(code(&["fly", "--speed", "100"]), Some(1));
    assert_eq!(code(&["fly", "--model", "/no/such/model.toml"]), Some(1));
    assert_eq!(code(&["models", "list", "--models-dir", "/no/such/folder"]), Some(1));
    let help = ok(&["--help"]);
    assert!(help.contains("Exit codes: 0 done; 1 bad input or a file") && help.contains("2 usage"), "{help}");
}
