//! The plain C yardstick (`benches/yardstick/`, docs/performance.md "Against a plain C RK4") is the same model
//! as the program: its map and its spread-drawn flights land where `javelin map` and `javelin spread` land.
//! The C is compiled with the system's `cc` into this run's `CARGO_TARGET_TMPDIR`, and models reach it through
//! `flatten.py` (Python 3.11's tomllib); without either, each test prints a note and checks nothing.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// How far the C's ranges may be from the program's, m: the batch is held to the single flight this close
/// (docs/flight-model.md); the two programs agree to rounding (about 1e-13 m measured), far inside the 1 mm a
/// yardstick needs.
const RANGE_TOLERANCE_M: f64 = 1e-6;

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn run(cmd: &mut Command) -> Output {
    let o = cmd.output().unwrap_or_else(|e| panic!("{cmd:?} runs: {e}"));
    assert!(o.status.success(), "{cmd:?} failed:\n{}", String::from_utf8_lossy(&o.stderr));
    o
}

/// The compiled yardstick and its folder, or why the tests cannot run here (no `cc`, no Python 3.11).
fn yardstick() -> Result<&'static (PathBuf, PathBuf), &'static str> {
    static BUILT: OnceLock<Result<(PathBuf, PathBuf), &'static str>> = OnceLock::new();
    BUILT
        .get_or_init(|| {
            let has =
                |prog: &str, args: &[&str]| Command::new(prog).args(args).output().is_ok_and(|o| o.status.success());
            if !has("cc", &["--version"]) {
                return Err("no `cc` on PATH");
            }
            if !has("python3", &["-c", "import tomllib"]) {
                return Err("no python3 with tomllib (3.11 or later) on PATH");
            }
            let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("yardstick-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let exe = dir.join("javelin-yard");
            // As benches/yardstick/run.sh builds it, so that what is tested is what is timed.
            run(Command::new("cc")
                .args(["-O2", "-march=native", "-Wall", "-o"])
                .arg(&exe)
                .arg(repo().join("benches/yardstick/javelin.c"))
                .arg("-lm"));
            Ok((exe, dir))
        })
        .as_ref()
        .map_err(|e| *e)
}

/// Prints why a test checks nothing here, and says whether it may go on.
macro_rules! yardstick_or_skip {
    () => {
        match yardstick() {
            Ok(y) => y,
            Err(why) => {
                eprintln!("note: the C yardstick test is skipped: {why}");
                return;
            }
        }
    };
}

/// models/NAME.toml flattened for the C.
fn flat_model(dir: &Path, name: &str) -> PathBuf {
    let out = run(Command::new("python3")
        .arg(repo().join("benches/yardstick/flatten.py"))
        .arg(repo().join(format!("models/{name}.toml"))));
    // Tests run side by side and may flatten the same model: each writes its own file, then renames it into
    // place (the contents are the same), so that none reads a file half written.
    let path = dir.join(format!("{name}.flat"));
    let own = dir.join(format!("{name}.{:?}.flat", std::thread::current().id()).replace(['(', ')'], ""));
    std::fs::write(&own, out.stdout).unwrap();
    std::fs::rename(&own, &path).unwrap();
    path
}

fn javelin(args: &[&str]) -> Output {
    run(Command::new(env!("CARGO_BIN_EXE_javelin")).args(args))
}

fn text(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

/// A CSV's rows as cells, without its header.
fn rows(csv: &str) -> Vec<Vec<String>> {
    csv.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect()
}

/// The map of the range in the grid, coarser: release angle 20 to 50 deg by attack -10 to 20 deg.
const X: &str = "angle:20:50:11";
const Y: &str = "attack:-10:20:11";

fn map_agrees(model: &str) {
    let (exe, dir) = yardstick_or_skip!();
    let flat = flat_model(dir, model);
    // The CSV as the program prints it, byte for byte: the columns, the axis values, the range to 0.1 mm and
    // the first contact.
    let program_csv = text(&javelin(&["map", "--model", model, "--x", X, "--y", Y]));
    let c_csv = text(&run(Command::new(exe).arg("map").arg(&flat).args(["--x", X, "--y", Y])));
    assert_eq!(c_csv, program_csv, "{model}: the C's map CSV differs from `javelin map`'s");
    // The ranges to full precision: the program's JSON, the C's --precise CSV.
    let json_path = dir.join(format!("{model}.map.json"));
    let _ = std::fs::remove_file(&json_path);
    javelin(&["map", "--model", model, "--x", X, "--y", Y, "--out", json_path.to_str().unwrap()]);
    let j: Value = serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    let precise = text(&run(Command::new(exe).arg("map").arg(&flat).args(["--x", X, "--y", Y, "--precise"])));
    let c_rows = rows(&precise);
    assert_eq!(c_rows.len(), 121);
    let (mut worst, mut cells) = (0.0f64, 0);
    for (k, row) in c_rows.iter().enumerate() {
        let (jy, ix) = (k / 11, k % 11);
        let program = j["range_m"][jy][ix].as_f64();
        let c = (!row[2].is_empty()).then(|| row[2].parse::<f64>().unwrap());
        assert_eq!(c.is_some(), program.is_some(), "{model} at {row:?}: one landed, the other not");
        if let (Some(a), Some(b)) = (program, c) {
            worst = worst.max((a - b).abs());
            cells += 1;
            assert_eq!(j["first_contact"][jy][ix].as_str(), Some(row[3].as_str()), "{model} at {row:?}");
        }
    }
    assert_eq!(cells, 121, "{model}: every cell of this grid lands");
    assert!(worst <= RANGE_TOLERANCE_M, "{model}: the C's ranges differ from the program's by up to {worst} m");
    eprintln!("{model}: the C map agrees with `javelin map` to {worst:.1e} m over {cells} cells");
}

#[test]
fn the_c_map_of_the_mens_javelin_is_the_programs() {
    map_agrees("apollo-men-800");
}

#[test]
fn the_c_map_of_the_ladies_javelin_with_two_airspeeds_is_the_programs() {
    map_agrees("aerodyne-ladies-600");
}

#[test]
fn the_c_flights_are_the_spreads_draws_landing_where_the_spread_lands() {
    let (exe, dir) = yardstick_or_skip!();
    let model = "old-rules-men-800";
    let flat = flat_model(dir, model);
    // docs/variability.md's example: a quarter of these land flat, so both ends' contacts are compared.
    let release = ["--angle", "25", "--attack", "-3"];
    let sd = ["--sd", "speed=0.3", "--sd", "angle=2", "--sd", "attack=3", "--sd", "pitch-rate=5"];
    let draws = dir.join("spread-draws.csv");
    let _ = std::fs::remove_file(&draws);
    let mut args = vec!["spread", "--model", model, "--n", "2000", "--draws", draws.to_str().unwrap()];
    args.extend(release.iter().chain(&sd));
    javelin(&args);
    let program = std::fs::read_to_string(&draws).unwrap();
    let c = text(&run(Command::new(exe).arg("flights").arg(&flat).arg("2000").args(release).args(sd).arg("--draws")));
    assert_eq!(c.lines().next(), program.lines().next(), "the columns of `javelin spread --draws`");
    let (p_rows, c_rows) = (rows(&program), rows(&c));
    assert_eq!(p_rows.len(), 2000);
    assert_eq!(c_rows.len(), 2000);
    let (mut worst, mut tails) = (0.0f64, 0);
    for (p, c) in p_rows.iter().zip(&c_rows) {
        assert_eq!(p[0], c[0], "the draw's index");
        // The same release: the same counter-based normal numbers (libm's log and cos on both sides).
        for col in 1..7 {
            let (a, b): (f64, f64) = (p[col].parse().unwrap(), c[col].parse().unwrap());
            assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0), "draw {}, column {col}: {a} against {b}", p[0]);
        }
        assert_eq!(p[8..], c[8..], "draw {}: the first contact and the status", p[0]);
        if !p[7].is_empty() {
            let (a, b): (f64, f64) = (p[7].parse().unwrap(), c[7].parse().unwrap());
            worst = worst.max((a - b).abs());
        }
        tails += usize::from(p[8] == "tail");
    }
    assert!(tails > 100 && tails < 1900, "both ends land first in this spread ({tails} tails)");
    assert!(worst <= RANGE_TOLERANCE_M, "the C's ranges differ from the spread's by up to {worst} m");
    eprintln!("{model}: the C's 2000 draws agree with `javelin spread` to {worst:.1e} m");
}

#[test]
fn the_yardstick_refuses_a_damaged_model_file_by_line() {
    let (exe, dir) = yardstick_or_skip!();
    let flat = std::fs::read_to_string(flat_model(dir, "apollo-men-800")).unwrap();
    let damaged = dir.join("damaged.flat");
    std::fs::write(&damaged, flat.replacen("mass_kg 0.8", "mass_kg heavy", 1)).unwrap();
    let o = Command::new(exe).arg("map").arg(&damaged).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(o.stdout.is_empty(), "nothing is written before the model is read");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("damaged.flat:3:") && err.contains("mass_kg"), "{err}");
    // The flattener names the field a model lacks.
    let toml = dir.join("no-mass.toml");
    let source = std::fs::read_to_string(repo().join("models/apollo-men-800.toml")).unwrap();
    std::fs::write(&toml, source.replacen("mass_kg = 0.8", "", 1)).unwrap();
    let o = Command::new("python3").arg(repo().join("benches/yardstick/flatten.py")).arg(&toml).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(o.stdout.is_empty());
    assert!(String::from_utf8_lossy(&o.stderr).contains("javelin.mass_kg: missing"));
}
