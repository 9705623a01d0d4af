//! Plugin javelins through the C ABI: the example plugins in Rust and C, and broken ones, loaded in-process.
use javelin::catalog::{self, Model};
use javelin::flight::{Environment, FlightError, Release, Settings, simulate};
use javelin::inputs::Var;
use javelin::optimise::{self, Axis};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// target/<profile>, found from this test executable (target/<profile>/deps/plugins-...).
fn target_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.parent().unwrap().parent().unwrap().to_path_buf()
}

/// A Rust example plugin. `cargo test` builds the cdylib examples; when only this test was built, build it.
pub fn rust_plugin(name: &str) -> PathBuf {
    let path = target_dir().join("examples").join(format!("lib{name}.{}", std::env::consts::DLL_EXTENSION));
    if !path.exists() {
        let profile = target_dir().file_name().unwrap().to_str().unwrap().to_string();
        let profile = if profile == "debug" { "test".to_string() } else { profile };
        let st = Command::new(env!("CARGO"))
            .args(["build", "--no-default-features", "--profile", &profile, "--example", name])
            .status()
            .unwrap();
        assert!(st.success());
    }
    path
}

/// A C plugin compiled with the system compiler into this test run's own directory.
fn c_plugin(source: &Path, flags: &[&str], out_name: &str) -> PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    let dir = DIR.get_or_init(|| {
        let d = target_dir().join(format!("c-plugins-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    });
    let out = dir.join(format!("lib{out_name}.{}", std::env::consts::DLL_EXTENSION));
    let st = Command::new("cc")
        .args(["-shared", "-fPIC", "-O2", "-Wall", "-Iexamples/c_plugin", "-o"])
        .arg(&out)
        .arg(source)
        .args(flags)
        .arg("-lm")
        .status()
        .expect("a C compiler (cc) is installed");
    assert!(st.success(), "cc {source:?} {flags:?}");
    out
}

fn broken(flag: &str) -> Result<Model, catalog::ModelError> {
    let lib = c_plugin(Path::new("tests/plugins/broken.c"), &[&format!("-D{flag}")], &flag.to_lowercase());
    catalog::load_path(&lib)
}

#[test]
fn a_plugin_serving_the_bundled_table_flies_the_same_range() {
    let plugin = catalog::load_path(&rust_plugin("table_plugin")).unwrap();
    let table = catalog::bundled("apollo-men-800").unwrap();
    assert_eq!(plugin.kind(), "plugin");
    assert_eq!(plugin.javelin().mass_kg, table.javelin().mass_kg);
    assert_eq!(plugin.reference(), table.reference());
    for r in
        [Release::default(), Release { attack_deg: 8.0, pitch_rate_dps: -20.0, wind_mps: -3.0, ..Release::default() }]
    {
        let a = simulate(&*plugin, &r, &Environment::default(), &Settings::default()).unwrap().summary;
        let b = simulate(&*table, &r, &Environment::default(), &Settings::default()).unwrap().summary;
        assert!((a.range_m - b.range_m).abs() < 1e-9, "{} vs {}", a.range_m, b.range_m);
        assert_eq!(a.first_contact, b.first_contact);
    }
}

#[test]
fn the_c_and_rust_example_plugins_load_and_fly() {
    let c = catalog::load_path(&c_plugin(Path::new("examples/c_plugin/prototype.c"), &[], "prototype")).unwrap();
    assert_eq!(c.javelin().name, "Prototype C-1 (men, C plugin)");
    assert_eq!(c.javelin().maker, "Example Javelins Ltd");
    let r = catalog::load_path(&rust_plugin("rust_plugin")).unwrap();
    assert_eq!(r.javelin().name, "Prototype R-2 (men, Rust plugin)");
    for m in [&c, &r] {
        let s = simulate(&**m, &Release::default(), &Environment::default(), &Settings::default()).unwrap().summary;
        assert!(s.range_m > 60.0 && s.range_m < 120.0, "{}: {}", m.javelin().name, s.range_m);
        assert!(m.notes()[0].contains("ABI version 1"));
    }
}

#[test]
fn each_broken_plugin_gets_its_own_clear_error() {
    use javelin::aero::{AeroKind, CoefProblem, FieldKind, FieldProblem, TextProblem};
    use javelin::plugin::{DescriptorProblem as D, PluginError};
    // A probe's answer refused for a reason `f` matches.
    fn answer(p: &D, f: fn(&CoefProblem) -> bool) -> bool {
        let D::Probe(e) = p else { return false };
        matches!(&*e.kind, AeroKind::PluginAnswer { problem, .. } if f(problem))
    }
    // A field of the descriptor refused for a reason `f` matches.
    fn field(p: &D, name: &str, f: fn(&FieldKind) -> bool) -> bool {
        let D::Fields(v) = p else { return false };
        v.iter().any(|FieldProblem { field, kind }| field == name && f(kind))
    }
    type Kind<'a> = &'a dyn Fn(&D) -> bool;
    let cases: [(&str, Kind); 12] = [
        ("WRONG_VERSION", &|p| matches!(p, D::Version(2))),
        ("ERROR_RETURN", &|p| matches!(p, D::Probe(e) if matches!(*e.kind, AeroKind::PluginCode { code: 7, .. }))),
        ("NAN_ALPHA", &|p| answer(p, |c| matches!(c, CoefProblem::NotFinite { what: "cd", .. }))),
        ("NULL_NAME", &|p| matches!(p, D::NullString("name"))),
        ("NULL_FN", &|p| matches!(p, D::NullFunction)),
        ("BAD_CG", &|p| field(p, "javelin.cg_from_tip_m", |k| matches!(k, FieldKind::CgOutside { .. }))),
        ("NULL_DESC", &|p| matches!(p, D::NullDescriptor)),
        // Issue 10: answers and numbers no body in air has, and a name that would be printed raw.
        ("HUGE_CM", &|p| answer(p, |c| matches!(c, CoefProblem::TooLarge { what: "cm", value: 1e300, .. }))),
        ("NEG_CD", &|p| answer(p, |c| matches!(c, CoefProblem::NegativeDrag(-0.5)))),
        ("ESC_NAME", &|p| field(p, "javelin.name", |k| *k == FieldKind::Text(TextProblem::Control('\u{1b}')))),
        ("HUGE_DIAMETER", &|p| {
            field(p, "javelin.diameter_m", |k| matches!(k, FieldKind::Implausible { value: 100.0, lo: 0.005, .. }))
        }),
        ("NO_SYMBOL", &|_| false),
    ];
    for (flag, kind) in cases {
        let e = broken(flag).err().unwrap_or_else(|| panic!("{flag} should be refused"));
        match &e {
            catalog::ModelError::Plugin(PluginError::MissingSymbol { .. }) => assert_eq!(flag, "NO_SYMBOL"),
            catalog::ModelError::Plugin(PluginError::Descriptor { problem, .. }) => {
                assert!(kind(problem), "{flag}: {problem:?}")
            }
            other => panic!("{flag}: {other:?}"),
        }
        let words = e.to_string();
        assert!(words.contains(&format!("lib{}.", flag.to_lowercase())), "{flag}: the message names the library: {e}");
    }
    // The words of docs/models.md: what did not match, and what to do.
    let e = broken("WRONG_VERSION").err().unwrap().to_string();
    assert!(e.contains("plugin ABI version 2, but this program speaks version 1"), "{e}");
    // Probe failures name alpha and speed.
    let e = broken("ERROR_RETURN").err().unwrap().to_string();
    assert!(e.contains("alpha") && e.contains("air speed") && e.contains("returned error code 7"), "{e}");
    let e = catalog::load_path(Path::new("/nonexistent/libnothing.so")).err().unwrap();
    assert!(
        matches!(&e, catalog::ModelError::File(f) if f.kind == javelin::files::FileProblem::Missing { link_to: None }),
        "{e:?}"
    );
    assert!(e.to_string().contains("libnothing.so: no such file"), "{e}");
}

#[test]
fn a_rust_panic_in_a_plugin_is_an_error_not_an_unwind() {
    let e = catalog::load_path(&rust_plugin("panicking_plugin")).err().unwrap();
    use javelin::aero::AeroKind;
    use javelin::plugin::{DescriptorProblem, PluginError};
    assert!(
        matches!(
            &e,
            catalog::ModelError::Plugin(PluginError::Descriptor { problem: DescriptorProblem::Probe(p), .. })
                if matches!(*p.kind, AeroKind::PluginCode { code: -99, .. })
        ),
        "{e:?}"
    );
}

#[test]
fn an_error_during_a_flight_ends_that_flight_and_names_plugin_alpha_and_speed() {
    let m = broken("LATE_ERROR").unwrap();
    // A release at 35 m/s that slows through 28..29 m/s air speed.
    let r = Release { speed_mps: 35.0, ..Release::default() };
    match simulate(&*m, &r, &Environment::default(), &Settings::default()) {
        Err(FlightError::Aero(e)) => {
            assert!(matches!(*e.kind, javelin::aero::AeroKind::PluginCode { code: 3, .. }), "{e:?}");
            let t = e.to_string();
            assert!(t.contains("Broken") && t.contains("error code 3") && t.contains("air speed 28."), "{t}");
        }
        other => panic!("{other:?}"),
    }
    // The same model still flies a release that stays below 28 m/s.
    let slow = Release { speed_mps: 22.0, ..Release::default() };
    assert!(simulate(&*m, &slow, &Environment::default(), &Settings::default()).is_ok());
}

#[test]
fn plugin_flights_from_many_threads_match_one_thread() {
    let m = catalog::load_path(&c_plugin(Path::new("examples/c_plugin/prototype.c"), &[], "prototype_mt")).unwrap();
    let x = Axis { var: Var::Angle, from: 25.0, to: 45.0, n: 9 };
    let y = Axis { var: Var::Attack, from: -5.0, to: 15.0, n: 9 };
    let parallel = optimise::range_map(
        &*m,
        &Environment::default(),
        &optimise::MapGrid { base: Release::default(), x, y },
        optimise::MapPitchRate::AsGiven,
        &|_, _| {},
    )
    .unwrap();
    let serial: Vec<Option<f64>> = (0..9)
        .flat_map(|j| (0..9).map(move |i| (i, j)))
        .map(|(i, j)| {
            let r = Release { angle_deg: x.value(i), attack_deg: y.value(j), ..Release::default() };
            optimise::range_of(&*m, &r, &Environment::default()).map(|v| v.0)
        })
        .collect();
    // The map flies in batches on every core: the single flights' ranges to a micrometre, in the same cells.
    assert_eq!(parallel.range_m.len(), serial.len());
    for (a, b) in parallel.range_m.iter().zip(&serial) {
        match (a, b) {
            (Some(a), Some(b)) => assert!((a - b).abs() < 1e-6, "{a} vs {b}"),
            (a, b) => assert_eq!(a, b),
        }
    }
    let handles: Vec<_> = (0..4)
        .map(|k| {
            let m = m.clone();
            std::thread::spawn(move || {
                let r = Release { angle_deg: 30.0 + f64::from(k), ..Release::default() };
                simulate(&*m, &r, &Environment::default(), &Settings::default()).unwrap().summary.range_m
            })
        })
        .collect();
    for (k, h) in handles.into_iter().enumerate() {
        let r = Release { angle_deg: 30.0 + k as f64, ..Release::default() };
        let one = simulate(&*m, &r, &Environment::default(), &Settings::default()).unwrap().summary.range_m;
        assert_eq!(h.join().unwrap(), one);
    }
}

#[test]
fn models_check_reports_a_plugin() {
    let lib = rust_plugin("rust_plugin");
    let o = Command::new(env!("CARGO_BIN_EXE_javelin")).args(["models", "check"]).arg(&lib).output().unwrap();
    let t = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(t.contains("Prototype R-2") && t.contains("ABI version 1") && t.contains("probed at 365"), "{t}");
    let o = Command::new(env!("CARGO_BIN_EXE_javelin"))
        .args(["fly", "--format", "json", "--model"])
        .arg(&lib)
        .output()
        .unwrap();
    assert!(o.status.success());
}
