//! Helpers shared by the integration tests: analytic models with known answers.
#![allow(dead_code)]

use javelin::aero::{AeroError, AeroModel, AeroReference, Coefficients, Javelin, Lookup};

/// The men's javelin's body with coefficients from a closure.
pub struct Analytic<F: Fn(f64, f64) -> Coefficients + Send + Sync> {
    pub javelin: Javelin,
    pub reference: AeroReference,
    pub f: F,
}

pub fn men_body() -> (Javelin, AeroReference) {
    (
        Javelin {
            name: "test body".into(),
            maker: "tests".into(),
            rules: String::new(),
            rule_set: None,
            mass_kg: 0.8,
            length_m: 2.7,
            diameter_m: 0.029,
            cg_from_tip_m: 0.99,
            pitch_inertia_kgm2: 0.42,
        },
        AeroReference {
            reference_area_m2: 0.0783,
            reference_length_m: 2.7,
            moment_reference_from_tip_m: 0.99,
            pitch_damping_cmq: 0.0,
        },
    )
}

pub fn analytic<F: Fn(f64, f64) -> Coefficients + Send + Sync>(f: F) -> Analytic<F> {
    let (javelin, reference) = men_body();
    Analytic { javelin, reference, f }
}

impl<F: Fn(f64, f64) -> Coefficients + Send + Sync> AeroModel for Analytic<F> {
    fn javelin(&self) -> &Javelin {
        &self.javelin
    }
    fn reference(&self) -> &AeroReference {
        &self.reference
    }
    fn coefficients(&self, alpha_rad: f64, airspeed_mps: f64) -> Result<Lookup, AeroError> {
        Ok(Lookup { coefficients: (self.f)(alpha_rad, airspeed_mps), clamped_alpha: false })
    }
    fn source(&self) -> &javelin::aero::ModelSource {
        static MADE: std::sync::LazyLock<javelin::aero::ModelSource> =
            std::sync::LazyLock::new(|| javelin::aero::ModelSource::Made { origin: "tests".into() });
        &MADE
    }
    fn kind(&self) -> &'static str {
        "analytic"
    }
}

/// A smooth, javelin-like model: lift and a nose-down moment growing with alpha, drag with alpha squared.
pub fn smooth(alpha: f64, _v: f64) -> Coefficients {
    Coefficients { cl: 0.5 * alpha.sin() * alpha.cos(), cd: 0.02 + 0.6 * alpha.sin().powi(2), cm: -0.04 * alpha.sin() }
}

/// The folder Cargo gives the integration tests for their files (`CARGO_TARGET_TMPDIR`, inside whatever target
/// folder the build uses): a test writes nowhere else, so it passes with `CARGO_TARGET_DIR` set anywhere and in a
/// checkout it cannot write to.
pub fn tmp() -> &'static std::path::Path {
    std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
}

/// Runs the `javelin` binary and gives up after `secs`: a hang fails with a message instead of a stuck run
/// (a guard, not a timing assertion).
pub fn run_javelin(args: &[&str], secs: u64) -> std::process::Output {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let mut child = Command::new(env!("CARGO_BIN_EXE_javelin"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    let until = Instant::now() + Duration::from_secs(secs);
    loop {
        if child.try_wait().unwrap().is_some() {
            return child.wait_with_output().unwrap();
        }
        if Instant::now() > until {
            let _ = child.kill();
            panic!("{args:?} did not finish within {secs} s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The exit code of bad input or a file (docs/command-line.md).
pub const EXIT_INPUT: i32 = 1;
/// The exit code of a command line that cannot be used as given.
pub const EXIT_USAGE: i32 = 2;

/// The binary must fail as bad input (exit 1), within 30 s, with `says` on stderr and no panic.
#[track_caller]
pub fn fails(args: &[&str], says: &str) {
    fails_with(EXIT_INPUT, args, says);
}

/// The binary must refuse its command line (exit 2), within 30 s, with `says` on stderr and no panic.
#[track_caller]
pub fn fails_usage(args: &[&str], says: &str) {
    fails_with(EXIT_USAGE, args, says);
}

/// The binary must fail with exit code `code`, within 30 s, with `says` on stderr and no panic.
#[track_caller]
pub fn fails_with(code: i32, args: &[&str], says: &str) {
    let here = std::panic::Location::caller();
    let o = run_javelin(args, 30);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{args:?} should fail; stdout {}", String::from_utf8_lossy(&o.stdout));
    assert!(e.contains(says), "{args:?}: stderr {e:?} should contain {says:?}");
    assert!(!e.contains("panicked"), "{args:?} panicked: {e}");
    assert_eq!(o.status.code(), Some(code), "{here}: {args:?}: the exit code (stderr {e:?})");
}

/// The SHA-256 of a file by the system's `sha256sum` (not by the program's own hash).
pub fn sha256sum(path: &std::path::Path) -> String {
    let o = std::process::Command::new("sha256sum").arg(path).output().expect("sha256sum runs");
    String::from_utf8_lossy(&o.stdout).split_whitespace().next().unwrap().to_string()
}

/// The file of a bundled model in the repository.
pub fn bundled_file(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models").join(format!("{name}.toml"))
}

/// The command-line words `words` as owned strings (for a command built up before it is run).
pub fn strings(words: &[&str]) -> Vec<String> {
    words.iter().map(|w| w.to_string()).collect()
}

/// The commands that write one named file, each ending with the flag of its output (the path goes last), and
/// the extension that output takes: what the bad-input tests refuse to write over, through a link or into a
/// folder reached through one.
pub fn file_outputs() -> Vec<(Vec<String>, &'static str)> {
    vec![
        (strings(&["shot", "--screen", "title", "--out"]), "png"),
        (strings(&["map", "--x", "angle:30:40:2", "--y", "attack:0:2:2", "--out"]), "csv"),
        (strings(&["spread", "--sd", "angle=2", "--n", "20", "--hist"]), "png"),
        (strings(&["spread", "--sd", "angle=2", "--n", "20", "--draws"]), "csv"),
    ]
}

/// A fresh path for one test's files under [`tmp`]: `javelin-GROUP-NAME-PID`, with nothing there (for a
/// command that makes its own folder).
pub fn fresh(group: &str, name: &str) -> std::path::PathBuf {
    let d = tmp().join(format!("javelin-{group}-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A fresh, empty folder for one test's files (see [`fresh`]).
pub fn scratch(group: &str, name: &str) -> std::path::PathBuf {
    let d = fresh(group, name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The text of the bundled men's javelin, the file the bad-input tests edit.
pub fn men_toml() -> String {
    std::fs::read_to_string(bundled_file("apollo-men-800")).unwrap()
}

/// The keys of a JSON output that docs/json.md does not name: every key of `v` at every depth (array elements'
/// keys as `key[].inner`), those under `meta` looked up in the page's `meta` section and the rest in the section
/// headed `` ## `section` ``. A key is named when each of its names (`stability`, `margins`, `alpha_deg`) is a
/// word of something the section writes in backticks (`stability.margins[].alpha_deg`, or `alpha_deg` in a list).
pub fn keys_not_in_docs_json_md(v: &serde_json::Value, section: &str) -> Vec<String> {
    let page = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/json.md")).unwrap();
    let words_of = |heading: &str| -> std::collections::BTreeSet<String> {
        let start = format!("## `{heading}`");
        let body = page.split("\n## ").find(|s| format!("## {s}").starts_with(&start));
        let body = body.unwrap_or_else(|| panic!("docs/json.md has no section {start}"));
        // Every other piece split at a backtick is inside backticks.
        let quoted = body.split('`').skip(1).step_by(2);
        quoted.flat_map(|q| q.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))).map(str::to_string).collect()
    };
    let (section_words, meta_words) = (words_of(section), words_of("meta"));
    let paths = json_key_paths(v);
    let mut missing: Vec<String> = paths
        .into_iter()
        .filter(|p| {
            let words = if p[0] == "meta" { &meta_words } else { &section_words };
            !p.iter().all(|name| words.contains(name.trim_end_matches("[]")))
        })
        .map(|p| p.join("."))
        .collect();
    missing.sort();
    missing.dedup();
    missing
}

/// Every key of a JSON value (objects inside arrays too), as the path to it: the keys above it, each that holds an
/// array marked `[]`, then the key itself.
pub fn json_key_paths(v: &serde_json::Value) -> Vec<Vec<String>> {
    fn walk(v: &serde_json::Value, path: &[String], out: &mut Vec<Vec<String>>) {
        match v {
            serde_json::Value::Object(o) => {
                for (k, x) in o {
                    let mut p = path.to_vec();
                    p.push(k.clone());
                    out.push(p.clone());
                    walk(x, &p, out);
                }
            }
            serde_json::Value::Array(a) => {
                let mut p = path.to_vec();
                if let Some(last) = p.last_mut() {
                    last.push_str("[]");
                }
                a.iter().for_each(|x| walk(x, &p, out))
            }
            _ => {}
        }
    }
    let mut paths = Vec::new();
    walk(v, &[], &mut paths);
    paths
}
