//! Bad input from every source (docs/bad-input.md, issue 10): each case is one of the inputs an outside test
//! found mishandled, and each names its source and the allowed range. The binary runs under a deadline, so a
//! hang is a failure with a message rather than a stuck test run (a guard, not a timing assertion).
use crate::common::{analytic, fails, fails_usage, men_toml, run_javelin};
use javelin::aero::{AeroError, AeroModel, AeroReference, Coefficients, Javelin, Lookup};
use javelin::flight::{Environment, FlightError, Release, Settings, propagate, simulate};
use javelin::table::TableModel;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// An output path no test writes: a command refused before it writes its output names it, and a file left
/// there by anyone else (the old `/tmp/x.png`) cannot change which refusal comes first.
const NEVER_WRITTEN_PNG: &str = concat!(env!("CARGO_TARGET_TMPDIR"), "/javelin-never-written.png");

fn succeeds(args: &[&str]) -> String {
    let o = run_javelin(args, 60);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A fresh folder for one test.
fn scratch(name: &str) -> PathBuf {
    crate::common::scratch("hard", name)
}

/// Writes the men's model with one replacement into `dir/name` and returns the path as a string.
fn model_with(dir: &Path, name: &str, from: &str, to: &str) -> String {
    let text = men_toml();
    assert!(text.contains(from), "{from:?}");
    let p = dir.join(name);
    std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn the_step_is_bounded_and_refused_where_it_does_not_apply() {
    fails(&["fly", "--dt", "1e-9"], "--dt 1e-9 s is outside 0.0001 to 0.2 s");
    fails(&["fly", "--dt", "0"], "--dt 0 s is outside");
    fails(&["fly", "--dt", "-0.05"], "--dt -0.05 s is outside");
    fails(&["fly", "--dt", "nan"], "--dt NaN s is outside");
    succeeds(&["fly", "--dt", "0.0001"]);
    for cmd in [
        &["optimise"][..],
        &["map", "--x", "angle:30:40:3", "--y", "attack:-2:2:3"],
        &["shot", "--screen", "title", "--out", NEVER_WRITTEN_PNG],
    ] {
        let mut args = cmd.to_vec();
        args.extend(["--dt", "0.01"]);
        fails_usage(&args, "--dt applies to `fly` only");
    }
    // The core says so too, with its own variant (it was BadRelease), and propagate no longer loops on 0.
    let m = javelin::catalog::bundled("apollo-men-800").unwrap();
    let e = simulate(&*m, &Release::default(), &Environment::default(), &Settings { dt_s: 0.0, ..Settings::default() });
    assert!(matches!(e, Err(FlightError::BadSettings(_))), "{e:?}");
    let e = propagate(&*m, &Release::default(), &Environment::default(), 1.0, 0.0);
    assert!(matches!(e, Err(FlightError::BadSettings(_))), "{e:?}");
}

#[test]
fn models_that_would_hang_a_flight_are_refused_and_flights_end() {
    let d = scratch("item2");
    let far = model_with(&d, "far.toml", "moment_reference_from_tip_m = 0.99", "moment_reference_from_tip_m = 1e300");
    fails(
        &["models", "check", &far],
        "far.toml:22: aero.moment_reference_from_tip_m: 1e300 m is not plausible for a javelin: expected -2.7 to 5.4 m",
    );
    let big = model_with(&d, "big.toml", "[  2.0,  0.00295,  0.01809, -0.00018]", "[  2.0,  0.00295,  0.01809, 1e300]");
    fails(&["models", "check", &big], "aero.table[0].points[1]: cm 1e300 is larger than a body in air can have");
    // A model in code (no load-time checks) with a moment no javelin has: the flight ends with a reason.
    let wild = analytic(|a, _| Coefficients { cl: 0.0, cd: 0.02, cm: 1e6 * a.sin() });
    let started = Instant::now();
    let e = simulate(
        &wild,
        &Release { attack_deg: 5.0, ..Release::default() },
        &Environment::default(),
        &Settings::default(),
    );
    assert!(matches!(e, Err(FlightError::Unphysical { .. })), "{e:?}");
    assert!(e.unwrap_err().to_string().contains("pitch rate reached"));
    assert!(started.elapsed() < Duration::from_secs(5));
    // Drawing costs bounded work whatever the numbers.
    let mut f = javelin::testing::fb::Frame::new();
    f.arc(320, 256, 1e300, 0.0, 1e300, javelin::testing::fb::colour::WHITE);
    f.arc(320, 256, 50.0, -1e300, 1e300, javelin::testing::fb::colour::WHITE);
    f.arc(320, 256, f64::NAN, 0.0, 1.0, javelin::testing::fb::colour::WHITE);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_message_with_non_ascii_letters_is_drawn_not_a_panic() {
    let mut s = javelin::testing::screens::Session::bundled();
    s.say_problem(
        "Some models did not load: prototype-légère: models/prototype-légère.toml:12: javelin.mass_kg: -8 kg \
        is not plausible for a javelin: expected 0.1 to 5 kg ✓ 日本",
    );
    let app = javelin::testing::screens::App::new(s);
    let f = app.render();
    // The characters the font lacks are boxes (drawn, so the row has ink), not a panic or nothing.
    assert!(f.pixels().iter().any(|&c| c != 0));
}

#[test]
fn script_dumps_never_overwrite_and_never_follow_a_link() {
    let d = scratch("item5");
    let script = d.join("s.txt");
    std::fs::write(&script, "dump first\n").unwrap();
    let out = d.join("out");
    let (s, o) = (script.to_str().unwrap(), out.to_str().unwrap());
    succeeds(&["script", s, "--out-dir", o]);
    fails(&["script", s, "--out-dir", o], "first.png: exists already; it is not overwritten");
    #[cfg(unix)]
    {
        let victim = d.join("victim.txt");
        std::fs::write(&victim, "keep me").unwrap();
        std::fs::write(&script, "dump linked\n").unwrap();
        std::os::unix::fs::symlink(&victim, out.join("linked.png")).unwrap();
        fails(&["script", s, "--out-dir", o], "linked.png: is a symbolic link");
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me", "nothing written through the link");
        // The program's own dumps (F9) refuse a `dumps` folder that is a link, and say so on screen.
        let elsewhere = d.join("elsewhere");
        std::fs::create_dir_all(&elsewhere).unwrap();
        std::os::unix::fs::symlink(&elsewhere, out.join("dumps")).unwrap();
        let shot = javelin::testing::fb::Frame::new();
        let e = javelin::testing::headless::dump_to_dir(
            &shot,
            &out.join("dumps"),
            javelin::testing::fb::Ink::Colour { phase: 0 },
        )
        .unwrap_err();
        assert!(e.to_string().contains("dumps: is a symbolic link"), "{e}");
        assert_eq!(std::fs::read_dir(&elsewhere).unwrap().count(), 0);
    }
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_truncated_or_foreign_library_is_refused_before_the_loader() {
    let d = scratch("item6");
    let exe = std::fs::read(env!("CARGO_BIN_EXE_javelin")).unwrap();
    let trunc = d.join("libtrunc.so");
    std::fs::write(&trunc, &exe[..3000]).unwrap();
    fails(&["models", "check", trunc.to_str().unwrap()], "truncated or damaged");
    let text = d.join("libtext.so");
    std::fs::write(&text, "not a library at all").unwrap();
    fails(&["models", "check", text.to_str().unwrap()], "not a shared library of this platform: no ELF header");
    // A whole ELF file the loader itself refuses: the loader's own reason is kept.
    let e = javelin::plugin::load(&d.join("libmissing.so")).unwrap_err().to_string();
    assert!(e.contains("libmissing.so"), "{e}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn the_order_error_names_the_right_table() {
    let text = men_toml().replace(
        "[[aero.table]]\n",
        "[[aero.table]]\nairspeed_mps = 10.0\npoints = [[0.0, 0.0, 0.02, 0.0]]\n\n[[aero.table]]\nairspeed_mps = \
            30.0\npoints = [[0.0, 0.0, 0.02, 0.0], [10.0, 0.03, 0.03, -0.002]]\n\n[[aero.table]]\nairspeed_mps = \
            20.0\n",
    );
    let errs = TableModel::from_toml(&text, "t.toml").unwrap_err().0;
    let fields: Vec<&str> = errs.iter().map(|e| e.field.as_str()).collect();
    assert!(fields.contains(&"aero.table[0].points"), "{fields:?}");
    assert!(
        fields.contains(&"aero.table[2].airspeed_mps"),
        "the third table is out of order, not the second: {fields:?}"
    );
}

#[test]
fn optimise_refuses_what_it_cannot_do() {
    fails(&["optimise", "--hold", "angle", "--hold", "attack", "--hold", "pitch-rate"], "nothing to optimise");
    fails_usage(&["optimise", "--format", "csv"], "invalid value 'csv'");
    fails_usage(&["optimise", "--max-flights", "0"], "0 is not in 10..=100000");
    // No tip-first landing for this thrower anywhere: a clear refusal, not a tail-first "optimum".
    fails(&["optimise", "--valid-only", "--speed", "5"], "no tip-first (valid) landing was found");
    // A tail-first input still finds a valid optimum when one exists.
    let out = succeeds(&["optimise", "--valid-only", "--attack", "25", "--pitch-rate", "60", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["optimum"]["first_contact"], "tip", "{out}");
}

#[test]
fn map_axes_are_checked_and_printed_as_typed() {
    fails_usage(
        &["map", "--x", "speed:1e308:-1e308:3", "--y", "angle:30:40:2"],
        "'--x <X>': 'speed:1e308:-1e308:3': 1e308 is outside the limits",
    );
    fails_usage(
        &["map", "--x", "angle:-20:50:3", "--y", "attack:0:5:2"],
        "-20 is outside the limits of release angle (-10 to 80 deg)",
    );
    fails(
        &["map", "--x", "angle:30:40:3", "--y", "attack:0:5:2", "--out", "m.png"],
        "--out m.png: the map is written as FILE.csv or FILE.json",
    );
    let csv = succeeds(&["map", "--x", "attack:-3.4:0:3", "--y", "angle:30:40:2"]);
    let first: Vec<&str> = csv.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
    assert_eq!(&first[..3], &["-3.4", "-1.7", "0"], "{csv}");
}

#[test]
fn weather_flags_are_checked_alone() {
    fails(&["fly", "--temperature", "1e6"], "--temperature 1000000 deg C is outside -50 to 60 deg C");
    fails(&["fly", "--pressure", "1e-300"], "--pressure 1e-300 hPa is outside 850 to 1100 hPa");
    fails(&["fly", "--temperature", "-274"], "--temperature -274 deg C is outside");
    fails(&["fly", "--altitude", "20000"], "--altitude 20000 m is outside -500 to 5000 m");
    fails(&["fly", "--rho", "3"], "--rho 3 kg/m^3 is outside 0.5 to 1.6");
    succeeds(&["fly", "--temperature", "30", "--altitude", "1500"]);
}

#[test]
fn negative_values_parse_and_odd_paths_get_clear_messages() {
    fails(
        &["shot", "--screen", "flight", "--time", "-5", "--out", NEVER_WRITTEN_PNG],
        "--time -5: expected a time of 0 s or more",
    );
    fails_usage(&["optimise", "--max-flights", "-1"], "-1 is not in 10..=100000");
    // Every numeric flag takes a negative number as its value and says what is wrong with it.
    fails_usage(&["spread", "--sd", "angle=2", "--seed", "-3"], "-3 is negative: expected a whole number of 0 or more");
    fails_usage(&["spread", "--sd", "angle=2", "--n", "-1"], "-1 is negative");
    fails_usage(&["optimise", "--robust", "--n", "-1"], "-1 is negative");
    fails_usage(
        &["evaluate", "--model", "apollo-men-800", "--against", "apollo-men-800", "--speeds", "-2:30:3"],
        "Nominal speed VN = -2 m/s is outside the limits",
    );
    fails(&["fly", "--height", "-1"], "Release height z(0) = -1 m is outside the limits");
    fails(&["evaluate", "--model", "apollo-men-800", "--against", "apollo-men-800", "--height", "-1"], "--height");
    let d = scratch("item11");
    fails(&["fly", "--model", d.to_str().unwrap()], "a directory, not a file");
    #[cfg(unix)]
    {
        let link = d.join("gone.toml");
        std::os::unix::fs::symlink(d.join("nothing.toml"), &link).unwrap();
        fails(&["fly", "--model", link.to_str().unwrap()], "a symbolic link to");
    }
    let latin = d.join("latin1.toml");
    std::fs::write(
        &latin,
        men_toml()
            .replace("maker = \"Apollo (reconstructed)\"", "maker = \"L\u{e9}g\u{e8}re\"")
            .replace('\u{e9}', "\u{1}"),
    )
    .unwrap();
    let mut bytes = std::fs::read(&latin).unwrap();
    let at = bytes.iter().position(|&b| b == 1).unwrap();
    bytes[at] = 0xe9; // Latin-1 e-acute: not UTF-8.
    std::fs::write(&latin, bytes).unwrap();
    fails(&["models", "check", latin.to_str().unwrap()], "latin1.toml:10: byte 0xe9 is not UTF-8");
    let huge = model_with(&d, "huge.toml", "mass_kg = 0.8", "mass_kg = 1e300");
    let o = run_javelin(&["models", "check", &huge], 30);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("javelin.mass_kg: 1e300 kg is not plausible") && e.len() < 300, "{e}");
    std::fs::remove_dir_all(&d).ok();
}

/// A model that records whether it was ever asked about a non-finite alpha or speed.
struct Blowing {
    javelin: Javelin,
    reference: AeroReference,
    asked_nan: std::sync::atomic::AtomicBool,
}

impl AeroModel for Blowing {
    fn javelin(&self) -> &Javelin {
        &self.javelin
    }
    fn reference(&self) -> &AeroReference {
        &self.reference
    }
    fn coefficients(&self, alpha_rad: f64, v: f64) -> Result<Lookup, AeroError> {
        if !(alpha_rad.is_finite() && v.is_finite()) {
            self.asked_nan.store(true, std::sync::atomic::Ordering::Relaxed);
        }
        // Finite, but so large that the next stage's state is not.
        Ok(Lookup { coefficients: Coefficients { cl: 1e300, cd: 1e300, cm: 0.0 }, clamped_alpha: false })
    }
    fn source(&self) -> &javelin::aero::ModelSource {
        static MADE: std::sync::LazyLock<javelin::aero::ModelSource> =
            std::sync::LazyLock::new(|| javelin::aero::ModelSource::Made { origin: "tests".into() });
        &MADE
    }
    fn kind(&self) -> &'static str {
        "test"
    }
}

#[test]
fn a_host_side_nan_is_not_blamed_on_the_model() {
    let (javelin, reference) = crate::common::men_body();
    let m = Blowing { javelin, reference, asked_nan: false.into() };
    let e = simulate(&m, &Release::default(), &Environment::default(), &Settings::default()).unwrap_err();
    assert!(matches!(e, FlightError::NotFinite { .. }), "{e:?}");
    assert!(!m.asked_nan.load(std::sync::atomic::Ordering::Relaxed), "the model was asked about a NaN state");
}

#[test]
fn values_once_accepted_silently_are_refused_with_words() {
    let d = scratch("item12");
    let wide = model_with(&d, "wide.toml", "diameter_m = 0.029", "diameter_m = 100");
    fails(
        &["models", "check", &wide],
        "javelin.diameter_m: 100 m is not plausible for a javelin: expected 0.005 to 0.1 m",
    );
    let lift =
        model_with(&d, "lift.toml", "[  0.0,  0.00000,  0.01800,  0.00000]", "[  0.0,  0.5,  0.01800,  0.00000]");
    fails(&["models", "check", &lift], "a symmetric table has cl = cm = 0 at alpha 0");
    let esc = model_with(&d, "esc.toml", "name = \"Apollo 800 g new rules (men)\"", "name = \"Apollo\\u001b[31m red\"");
    let o = run_javelin(&["models", "check", &esc], 30);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.code() == Some(1) && e.contains("javelin.name: contains the control character U+001B"), "{e}");
    assert!(!e.contains('\u{1b}'), "no raw escape on the terminal");
    fails(&["shot", "--screen", "flight", "--time", "nan", "--out", NEVER_WRITTEN_PNG], "--time NaN");
    fails_usage(
        &["shot", "--screen", "input", "--graph", "forces", "--out", NEVER_WRITTEN_PNG],
        "--graph applies to the graph screen(s), not to 'input'",
    );
    fails_usage(
        &["shot", "--screen", "result", "--time", "1", "--out", NEVER_WRITTEN_PNG],
        "--time applies to the flight screen(s)",
    );
    fails_usage(&["shot", "--screen", "map", "--var", "angle", "--out", NEVER_WRITTEN_PNG], "--var applies to");
    fails_usage(&["shot", "--screen", "title", "--scale", "5", "--out", NEVER_WRITTEN_PNG], "5 is not in 1..=4");
    let script = d.join("quit.txt");
    std::fs::write(&script, "key Enter\nkey F5\nwait 6\nkey Enter\n# comment\ntype q\ntype q\nwait 0.1\ndump never\n")
        .unwrap();
    let out = d.join("out");
    fails(
        &["script", script.to_str().unwrap(), "--out-dir", out.to_str().unwrap()],
        "script line 7: the program quit here; the 2 steps after it were not run",
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn devices_and_fifos_are_not_read() {
    #[cfg(unix)]
    {
        fails(&["models", "check", "/dev/zero"], "/dev/zero: a device, not a regular file");
        let d = scratch("item13");
        let fifo = d.join("pipe.toml");
        let st = Command::new("mkfifo").arg(&fifo).status().unwrap();
        assert!(st.success());
        fails(&["models", "check", fifo.to_str().unwrap()], "a named pipe (FIFO), not a regular file");
        fails(&["script", fifo.to_str().unwrap(), "--out-dir", d.to_str().unwrap()], "a named pipe");
        let big = d.join("big.toml");
        let f = std::fs::File::create(&big).unwrap();
        f.set_len(javelin::files::MAX_TEXT_BYTES + 1).unwrap();
        fails(&["models", "check", big.to_str().unwrap()], "larger than 16 MB");
        std::fs::remove_dir_all(&d).ok();
    }
}

#[test]
fn models_check_times_a_plugin_probe() {
    let lib = crate::plugins::rust_plugin("rust_plugin");
    let out = succeeds(&["models", "check", lib.to_str().unwrap()]);
    assert!(out.contains("probe: ") && out.contains(" us a call"), "{out}");
}

/// The binary run in folder `dir` (for the user model folder `dir/models`).
fn run_in(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_javelin")).args(args).current_dir(dir).output().expect("runs")
}

#[test]
fn every_output_file_refuses_an_existing_file_and_a_symbolic_link() {
    let d = scratch("writer");
    let taken = d.join("taken");
    std::fs::create_dir_all(&taken).unwrap();
    let target = d.join("target.txt");
    std::fs::write(&target, "keep me").unwrap();
    let throws = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/throws/workshop.csv");
    // Each output flag, with the file it writes.
    let mut cases = crate::common::file_outputs();
    cases.push((crate::common::strings(&["throws", throws, "--model", "apollo-men-800", "--write-corrected"]), "toml"));
    for (i, (args, ext)) in cases.iter().enumerate() {
        let existing = d.join(format!("existing-{i}.{ext}"));
        std::fs::write(&existing, "old").unwrap();
        let link = d.join(format!("link-{i}.{ext}"));
        std::os::unix::fs::symlink(&target, &link).unwrap();
        for (path, says) in [(&existing, "exists already"), (&link, "symbolic link")] {
            let mut a: Vec<&str> = args.iter().map(String::as_str).collect();
            a.push(path.to_str().unwrap());
            let o = run_javelin(&a, 120);
            let e = String::from_utf8_lossy(&o.stderr);
            assert!(o.status.code() == Some(1) && e.contains(says), "{a:?}: {e}");
        }
        assert_eq!(std::fs::read_to_string(&existing).unwrap(), "old", "{args:?} wrote over a file");
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me", "{args:?} wrote through a link");
        // No temporary file is left behind.
        let left: Vec<String> = std::fs::read_dir(&d)
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n.ends_with(".tmp"))
            .collect();
        assert!(left.is_empty(), "{args:?} left {left:?}");
    }
    // Where overwriting is what users want, --force asks for it (and still never through a link).
    let png = d.join("existing-0.png");
    succeeds(&["shot", "--screen", "title", "--out", png.to_str().unwrap(), "--force"]);
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    fails(&["shot", "--screen", "title", "--out", d.join("link-0.png").to_str().unwrap(), "--force"], "symbolic link");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn the_extension_is_what_is_written_and_a_folder_is_said_to_be_one() {
    let d = scratch("extensions");
    fails(&["shot", "--screen", "title", "--out", d.join("x.jpg").to_str().unwrap()], "is written as FILE.png");
    let throws = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/throws/workshop.csv");
    fails(&["throws", throws, "--write-corrected", d.join("x.so").to_str().unwrap()], "is written as FILE.toml");
    assert!(!d.join("x.so").exists() && !d.join("x.jpg").exists());
    let folder = d.join("folder.toml");
    std::fs::create_dir_all(&folder).unwrap();
    fails(&["throws", throws, "--write-corrected", folder.to_str().unwrap()], "is a folder");
    let file = d.join("file");
    std::fs::write(&file, "x").unwrap();
    let script = d.join("empty.txt");
    std::fs::write(&script, "").unwrap();
    fails(&["script", script.to_str().unwrap(), "--out-dir", file.to_str().unwrap()], "not a folder");
    fails(&["throws", throws, "--delimiter", "#"], "not #, which starts a comment");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_report_folder_is_checked_before_its_first_file_is_written() {
    let d = scratch("report");
    std::fs::write(d.join("report.md"), "mine").unwrap();
    fails(
        &[
            "evaluate",
            "--model",
            "apollo-men-800",
            "--against",
            "apollo-men-800",
            "--speeds",
            "30:30:1",
            "--format",
            "md",
            "--out-dir",
            d.to_str().unwrap(),
        ],
        "holds report.md already",
    );
    assert!(!d.join("range.png").exists() && !d.join("contours.png").exists(), "nothing is written");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_dump_takes_the_number_after_the_highest_in_its_folder() {
    let d = scratch("dumpnumbers");
    std::fs::write(d.join("javelin-0007.png"), "old").unwrap();
    std::fs::write(d.join("javelin-0002.png"), "old").unwrap();
    let shot =
        javelin::testing::headless::shot(javelin::testing::screens::Session::bundled(), "title", &Default::default())
            .unwrap()
            .render();
    let colour = javelin::testing::fb::Ink::Colour { phase: 0 };
    let first = javelin::testing::headless::dump_to_dir(&shot, &d, colour).unwrap();
    let second = javelin::testing::headless::dump_to_dir(&shot, &d, colour).unwrap();
    assert_eq!(first.file_name().unwrap(), "javelin-0008.png");
    assert_eq!(second.file_name().unwrap(), "javelin-0009.png");
    assert_eq!(std::fs::read_to_string(d.join("javelin-0007.png")).unwrap(), "old");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_release_too_slow_to_carry_the_javelin_forward_has_no_distance_not_a_negative_one() {
    fails(&["fly", "--speed", "0.0000001"], "behind the release point: no distance");
    // A map's cells there are empty, never negative.
    let csv = succeeds(&["map", "--x", "speed:0.001:2:3", "--y", "angle:30:70:3"]);
    for line in csv.lines().skip(1) {
        let range = line.split(',').nth(2).unwrap();
        assert!(range.is_empty() || range.parse::<f64>().unwrap() >= 0.0, "{line}");
    }
    assert_eq!(javelin::flight::wrap_deg(-4313.0), -4313.0 + 12.0 * 360.0);
    assert_eq!(javelin::flight::wrap_deg(-29.1), -29.1);
}

#[test]
fn window_only_flags_on_a_subcommand_are_refused() {
    fails_usage(&["fly", "--frame-log", "x.csv"], "--frame-log applies to the window only");
}

#[test]
fn a_throws_file_of_many_bad_rows_names_the_first_fifty_and_counts_the_rest() {
    let d = scratch("badrows");
    let header = "athlete,release_speed_mps,angle_deg,attack_deg,height_m,distance_m\n";
    let rows: String = (0..500).map(|i| format!("A,{},35,0,1.8,80\n", 100 + i)).collect();
    let file = d.join("bad.csv");
    std::fs::write(&file, format!("{header}{rows}")).unwrap();
    let o = run_javelin(&["throws", file.to_str().unwrap()], 60);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert_eq!(e.lines().filter(|l| l.contains("bad.csv:")).count(), 50, "{e}");
    assert!(e.contains("and 450 more problems"), "{e}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn the_guides_user_model_is_found_by_its_file_name_and_a_bundled_name_is_shadowed_with_a_note() {
    let d = scratch("guide");
    std::fs::create_dir_all(d.join("models")).unwrap();
    let mine = men_toml().replace("Apollo 800 g new rules (men)", "My prototype");
    std::fs::write(d.join("models/my-prototype.toml"), &mine).unwrap();
    for args in [
        &["models", "check", "my-prototype.toml"][..],
        &["fly", "--model", "my-prototype.toml"],
        &["fly", "--model", "my-prototype"],
    ] {
        let o = run_in(&d, args);
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    }
    // A user's file of a bundled name is used, with a note, and listed beside the bundled one.
    std::fs::write(d.join("models/apollo-men-800.toml"), men_toml().replace("Apollo 800 g new rules (men)", "Mine"))
        .unwrap();
    let o = run_in(&d, &["fly", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["meta"]["model"]["name"], "Mine");
    assert_eq!(v["meta"]["model"]["origin"], "file");
    assert!(String::from_utf8_lossy(&o.stderr).contains("note: 'apollo-men-800' is models/apollo-men-800.toml"));
    let list = String::from_utf8_lossy(&run_in(&d, &["models", "list"]).stdout).to_string();
    assert_eq!(list.lines().filter(|l| l.starts_with("apollo-men-800 ")).count(), 2, "{list}");
    // A copy of the bundled file is the bundled model.
    std::fs::write(d.join("models/apollo-men-800.toml"), men_toml()).unwrap();
    let o = run_in(&d, &["fly", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["meta"]["model"]["origin"], "bundled");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn one_javelin_file_is_one_javelin_however_a_throws_file_names_it() {
    let d = scratch("one-javelin");
    std::fs::create_dir_all(d.join("data/sub")).unwrap();
    std::fs::write(d.join("data/sub/men.toml"), men_toml()).unwrap();
    let absolute = d.join("data/sub/men.toml").canonicalize().unwrap();
    let workshop = std::fs::read_to_string("examples/throws/workshop.csv").unwrap();
    // The men's rows name the one javelin four ways: its bundled name, a path from the throws file's own
    // folder, the same path with ./ and an absolute path.
    let names = ["apollo-men-800", "sub/men.toml", "./sub/men.toml", absolute.to_str().unwrap()];
    let mut k = 0;
    let text: String = workshop
        .lines()
        .map(|l| {
            if l.contains(",apollo-men-800,") {
                k += 1;
                l.replace(",apollo-men-800,", &format!(",{},", names[k % names.len()])) + "\n"
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    std::fs::write(d.join("data/throws.csv"), text).unwrap();
    // Run from another folder: the paths are read from the throws file's folder.
    let o = run_in(&d, &["throws", "data/throws.csv"]);
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success(), "{err}");
    assert_eq!(out.matches("\njavelin Apollo 800 g new rules (men) (16 throws)").count(), 1, "{out}");
    assert!(err.contains("name the same javelin as") && err.contains("flown and fitted as one"), "{err}");
    // Two javelins fitted and no --model: --write-corrected asks which, and writes the one named.
    let out_file = d.join("corrected.toml");
    let o = run_in(&d, &["throws", "data/throws.csv", "--write-corrected", "corrected.toml"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.code() == Some(1) && err.contains("several javelins have a fit") && err.contains("--model"),
        "{err}"
    );
    assert!(!out_file.exists());
    let o =
        run_in(&d, &["throws", "data/throws.csv", "--write-corrected", "corrected.toml", "--model", "sub/men.toml"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let written = std::fs::read_to_string(&out_file).unwrap();
    assert!(written.contains("Apollo 800 g new rules (men) (corrected)"), "{written}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn an_empty_name_a_bidirectional_control_and_a_file_name_not_utf8_are_reported() {
    use std::os::unix::ffi::OsStrExt;
    let d = scratch("names");
    std::fs::create_dir_all(d.join("models")).unwrap();
    let named =
        |name: &str| men_toml().replace("name = \"Apollo 800 g new rules (men)\"", &format!("name = \"{name}\""));
    std::fs::write(d.join("models/empty.toml"), named("")).unwrap();
    std::fs::write(d.join("models/bidi.toml"), named("Apollo \u{202e}gnp.exe")).unwrap();
    let not_utf8 = std::ffi::OsStr::from_bytes(b"bad\xff.toml");
    std::fs::write(d.join("models").join(not_utf8), men_toml()).unwrap();
    let o = run_in(&d, &["models", "list"]);
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(out.contains("javelin.name: is empty"), "{out}");
    assert!(out.contains("bidirectional control U+202E") && !out.contains('\u{202e}'), "{out}");
    assert!(err.contains("bad\\xFF.toml") && err.contains("not UTF-8"), "{err}");
    fails(&["models", "check", d.join("models/bidi.toml").to_str().unwrap()], "bidirectional control U+202E");
    std::fs::remove_dir_all(&d).ok();
}
