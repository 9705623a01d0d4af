//! The command line's errors, each typed and worded once at the edge (docs/bad-input.md): every error that
//! was worded in place before it had a type of its own keeps its exact words and its exit code. Each case
//! compares the whole of stderr, not a part of it.
use crate::common::{EXIT_INPUT, EXIT_USAGE, run_javelin};
use std::path::PathBuf;

/// A fresh folder for one test's files.
fn scratch(name: &str) -> PathBuf {
    crate::common::scratch("clierr", name)
}

/// The binary must fail with exit code `code` and say exactly `stderr` (every line of it), nothing on stdout.
#[track_caller]
fn says_exactly(args: &[&str], stderr: &str, code: i32) {
    let o = run_javelin(args, 60);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(e, stderr, "{args:?}: stderr");
    assert_eq!(o.status.code(), Some(code), "{args:?}: the exit code (stderr {e:?})");
    assert!(o.stdout.is_empty(), "{args:?}: stdout {}", String::from_utf8_lossy(&o.stdout));
}

/// The binary must fail with exit code `code`: what it said on stderr.
#[track_caller]
fn failure_words(args: &[&str], code: i32) -> String {
    let o = run_javelin(args, 60);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(code), "{args:?}: the exit code (stderr {e:?})");
    e
}

/// A throws file of the columns `javelin throws` reads, with these rows.
fn throws_file(dir: &std::path::Path, name: &str, rows: &[&str]) -> String {
    let path = dir.join(name);
    let mut text =
        "athlete,date,javelin,release_speed_mps,angle_deg,attack_deg,pitch_rate_dps,height_m,distance_m\n".to_string();
    for r in rows {
        text += r;
        text.push('\n');
    }
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn flags_of_their_own_keep_their_words() {
    let d = scratch("flags");
    let png = d.join("s.png").display().to_string();
    says_exactly(
        &["shot", "--screen", "flight", "--time", "-1", "--out", &png],
        "javelin: --time -1: expected a time of 0 s or more (a time past the landing shows the landing)\n",
        EXIT_INPUT,
    );
    let txt = d.join("map.txt").display().to_string();
    says_exactly(
        &["map", "--x", "angle:30:40:2", "--y", "attack:0:2:2", "--out", &txt],
        &format!(
            "javelin: --out {txt}: the map is written as FILE.csv or FILE.json (pictures: `javelin shot --screen \
             map`)\n"
        ),
        EXIT_INPUT,
    );
    says_exactly(
        &["evaluate", "--model", "apollo-men-800", "--against", "women-600", "--height", "50"],
        "javelin: --height: Release height z(0) = 50 m is outside the limits: it must be at least 0.2 and at most 4 \
         m\n",
        EXIT_INPUT,
    );
    let missing = d.join("missing.toml").display().to_string();
    says_exactly(
        &["models", "check", &missing],
        &format!("{missing}: no such file\njavelin: 1 of 1 model files are invalid\n"),
        EXIT_INPUT,
    );
}

#[test]
fn track_errors_keep_their_words() {
    let d = scratch("track");
    let big = d.join("big.csv");
    std::fs::File::create(&big).unwrap().set_len(200 << 20).unwrap();
    let big = big.display().to_string();
    says_exactly(
        &["track", &big],
        &format!("javelin: {big}: larger than 128 MB: not a track this program reads\n"),
        EXIT_INPUT,
    );
    let missing = d.join("missing.csv").display().to_string();
    says_exactly(&["track", &missing], &format!("javelin: {missing}: no such file\n"), EXIT_INPUT);
    let one = d.join("one.csv");
    std::fs::write(&one, "time_s,point,x_m,y_m\n0,tip,0,1\n").unwrap();
    let one = one.display().to_string();
    says_exactly(
        &["track", &one],
        &format!("javelin: {one}: no tail point named 'tail' (the file has: tip) [--tail NAME]\n"),
        EXIT_INPUT,
    );
    says_exactly(
        &["track", &one, "--scale", "10", "--origin", "0,0"],
        &format!(
            "javelin: {one}:1: the points are in metres (x_m,y_m): a scale and origin apply only to pixels [drop \
             --scale and --origin]\n"
        ),
        EXIT_INPUT,
    );
    says_exactly(
        &["track", &one, "--throws-row", "--distance", "50", "--format", "json"],
        "javelin: --throws-row prints a throws file (CSV): it does not go with --format json\n",
        EXIT_INPUT,
    );
}

#[test]
fn throws_errors_keep_their_words() {
    let d = scratch("throws");
    let good = throws_file(&d, "good.csv", &["a,2024-01-01,apollo-men-800,28.5,36,0,0,1.8,70"]);
    let unknown = throws_file(&d, "unknown.csv", &["a,2024-01-01,no-such-javelin,28.5,36,0,0,1.8,70"]);
    says_exactly(
        &["throws", &good, "--delimiter", "x"],
        "javelin: --delimiter 'x': expected one ASCII character such as , ; or a tab (not #, which starts a \
         comment)\n",
        EXIT_INPUT,
    );
    says_exactly(
        &["throws", &good, "--athlete", "Nobody"],
        &format!("javelin: {good}: no throws by 'Nobody'; the athletes are a\n"),
        EXIT_INPUT,
    );
    says_exactly(
        &["throws", &unknown, "--skip-bad"],
        &format!("javelin: {unknown}: no throw is left to fly\n"),
        EXIT_INPUT,
    );
    let e = failure_words(&["throws", &unknown], EXIT_INPUT);
    assert!(e.starts_with(&format!("javelin: {unknown}:2: column javelin: no javelin model named 'no-such-javelin'")));
    let folder = d.join("folder.toml");
    std::fs::create_dir_all(&folder).unwrap();
    let folder = folder.display().to_string();
    says_exactly(
        &["throws", &good, "--write-corrected", &folder],
        &format!("javelin: --write-corrected {folder}: is a folder; name the new TOML file to write\n"),
        EXIT_INPUT,
    );
    // A file written for another locale: the flags that read it are named.
    let semis = d.join("semis.csv");
    std::fs::write(&semis, "athlete;date;distance_m\na;2024-01-01;70,5\n").unwrap();
    let semis = semis.display().to_string();
    let e = failure_words(&["throws", &semis], EXIT_INPUT);
    assert!(e.ends_with("[--delimiter ';' --decimal-comma]\n"), "{e}");
}

#[test]
fn spread_errors_keep_their_words() {
    let d = scratch("spread");
    let one = throws_file(&d, "one.csv", &["a,2024-01-01,apollo-men-800,28.5,36,0,0,1.8,70"]);
    says_exactly(
        &["spread"],
        "javelin: no variability given: --sd VAR=SD (e.g. --sd angle=2 --sd attack=3) or --from-throws FILE \
         --athlete NAME\n",
        EXIT_INPUT,
    );
    says_exactly(
        &["spread", "--from-throws", &one],
        "javelin: --from-throws needs --athlete NAME (whose scatter to take)\n",
        EXIT_INPUT,
    );
    says_exactly(&["spread", "--athlete", "a"], "javelin: --athlete applies with --from-throws FILE\n", EXIT_INPUT);
    says_exactly(
        &["spread", "--from-throws", &one, "--athlete", "a"],
        &format!("javelin: {one}: 'a' has 1 throw; a standard deviation needs 2 or more\n"),
        EXIT_INPUT,
    );
    says_exactly(&["spread", "--sd", "angle=2", "--sd", "angle=3"], "javelin: --sd angle is given twice\n", EXIT_INPUT);
    says_exactly(
        &["spread", "--sd", "angle=200"],
        "javelin: --sd angle=200: a standard deviation of 0 to 22.5 deg is expected\n",
        EXIT_INPUT,
    );
    says_exactly(
        &["spread", "--sd", "angle=2", "--n", "0"],
        "javelin: --n 0: expected 1 to 1000000 draws\n",
        EXIT_INPUT,
    );
    says_exactly(
        &["optimise", "--robust", "--sd", "angle=2", "--n", "3"],
        "javelin: --n 3: the robust search needs 10 to 100000 draws\n",
        EXIT_INPUT,
    );
}

#[test]
fn design_errors_keep_their_words() {
    let d = scratch("design");
    let e = failure_words(&["design", "apollo-men-800"], EXIT_INPUT);
    assert!(
        e.starts_with(
            "javelin: apollo-men-800 is a bundled table model, not a profile: design reads a javelin's outline \
             (docs/design.md); the bundled profiles are "
        ),
        "{e}"
    );
    let not = d.join("not.toml");
    std::fs::write(&not, "name = 1\n").unwrap();
    let not = not.display().to_string();
    says_exactly(
        &["design", &not],
        &format!("javelin: {not}: not a profile (a profile has a [profile] table: docs/design.md)\n"),
        EXIT_INPUT,
    );
    let x = d.join("x.toml").display().to_string();
    says_exactly(
        &["design", "apollo-men-800-profile", "--write-design", &x],
        "javelin: --write-design writes what --optimise finds: give --optimise\n",
        EXIT_INPUT,
    );
}

/// The command line's own usage errors (a `UsageError` each): their whole words and exit code 2.
#[test]
fn usage_errors_keep_their_words() {
    let d = scratch("usage");
    let png = d.join("s.png").display().to_string();
    let never = d.join("never").display().to_string();
    let javelins = ["evaluate", "--model", "apollo-men-800", "--against", "apollo-men-800"];
    says_exactly(
        &[&javelins[..], &["--format", "md"][..]].concat(),
        "javelin: --format html, md and pdf write DIR/report.html, DIR/report.md or DIR/report.pdf: give --out-dir \
         DIR\n",
        EXIT_USAGE,
    );
    says_exactly(
        &[&javelins[..], &["--out-dir", never.as_str()][..]].concat(),
        "javelin: --out-dir applies to --format html, md and pdf\n",
        EXIT_USAGE,
    );
    says_exactly(
        &["spread", "--from-throws", "examples/throws/workshop.csv", "--athlete", "Ben Sample", "--angle", "30"],
        "javelin: with --from-throws the spread is centred on the athlete's mean release: leave out --angle (or use \
         --sd alone)\n",
        EXIT_USAGE,
    );
    says_exactly(
        &["optimise", "--dt", "0.01"],
        "javelin: --dt applies to `fly` only; `optimise` flies with the default step of 0.05 s\n",
        EXIT_USAGE,
    );
    says_exactly(
        &["shot", "--screen", "map", "--var", "angle", "--out", &png],
        "javelin: --var applies to the input, help, caution screen(s), not to 'map'\n",
        EXIT_USAGE,
    );
    says_exactly(
        &["--replay", "x.script", "fly"],
        "javelin: --replay applies to the window only (javelin --replay ...), not to a subcommand\n",
        EXIT_USAGE,
    );
    says_exactly(
        &["--replay-size", "1000x800"],
        "javelin: --replay-size applies with --replay SCRIPT (a window opened for use takes its saved size)\n",
        EXIT_USAGE,
    );
    assert!(!std::path::Path::new(&png).exists() && !std::path::Path::new(&never).exists(), "nothing written");
}

#[test]
fn a_model_named_as_a_file_that_is_not_there_is_said_to_be_no_such_file() {
    // A name with a folder or a model file's extension is a file the user meant: said so, not "no model named".
    for name in ["./nosuch.toml", "nosuch.toml", "sub/proto", "/nowhere/proto.so"] {
        let e = failure_words(&["fly", "--model", name], EXIT_INPUT);
        assert!(
            e.starts_with(&format!("javelin: {name}: no such file, nor a model of that name (looked in: bundled")),
            "{e}"
        );
        assert!(e.ends_with("; `javelin models list` shows them\n"), "{e}");
    }
    let e = failure_words(&["fly", "--model", "nope"], EXIT_INPUT);
    assert!(e.starts_with("javelin: no javelin model named 'nope' (looked in: bundled"), "{e}");
}

#[test]
fn design_says_a_file_that_is_not_toml_is_that_at_its_line() {
    let d = scratch("design-not-toml");
    let broken = d.join("broken.toml");
    std::fs::write(&broken, "name = \"x\"\n[javelin\nmass_kg = 0.8\n").unwrap();
    let broken = broken.display().to_string();
    let e = failure_words(&["design", &broken], EXIT_INPUT);
    assert!(e.starts_with(&format!("javelin: {broken}:2: ")) && e.contains("unclosed table"), "{e}");
}
