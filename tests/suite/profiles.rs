//! Javelins from their profiles (docs/design.md): the file's checks, mass properties and aerodynamics
//! against known answers, the calibration on the Apollo men's table and the check on the pre-1986 one.

use javelin::aero::ModelSource;
use javelin::catalog;
use javelin::profile::{self, Constants, Mass, Profile};
use javelin::table::DataKind;

fn bundled_profile(name: &str) -> Profile {
    let path = format!("{}/models/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Profile::from_toml(&std::fs::read_to_string(&path).unwrap(), &path).unwrap()
}

fn made(p: &Profile, k: &Constants) -> javelin::table::TableModel {
    p.model(k, ModelSource::Made { origin: "tests".into() })
}

/// A uniform rod: mass m L, CG at L/2, inertia m L^2 / 12.
#[test]
fn a_uniform_rod_has_the_inertia_of_a_rod() {
    let text = "format = 1\n[javelin]\nname = \"rod\"\n[profile]\nstations = [[0.0, 0.02], [1.0, 0.02], [2.5, \
        0.02]]\ngrip = { from_tip_m = 1.0, to_tip_m = 1.15, over_shaft_m = 0.0 }\n[profile.parts]\nhead = { length_m = \
        0.3, mass_kg = 0.096 }\nshaft_kg_per_m = 0.32\ngrip_kg = 0.0\n";
    let p = Profile::from_toml(text, "rod.toml").unwrap();
    let (m, cg, i) = p.mass_properties();
    assert!((m - 0.8).abs() < 1e-9, "{m}");
    assert!((cg - 1.25).abs() < 1e-6, "{cg}");
    assert!((i - 0.8 * 2.5 * 2.5 / 12.0).abs() < 1e-6, "{i}");
    // More mass in the head moves the CG forward.
    let heavy =
        Profile { mass: Mass::Parts { head_length_m: 0.3, head_kg: 0.2, shaft_kg_per_m: 0.32, grip_kg: 0.0 }, ..p };
    assert!(heavy.mass_properties().1 < 1.2);
}

/// Every problem of a profile file is named by its line and field.
#[test]
fn a_bad_profile_is_named_by_line_and_field() {
    let good =
        std::fs::read_to_string(format!("{}/models/apollo-men-800-profile.toml", env!("CARGO_MANIFEST_DIR"))).unwrap();
    type Kind = fn(&DataKind) -> bool;
    let cases: [(&str, &str, &str, Kind); 6] = [
        ("[1.80, 0.0250]", "[0.20, 0.0250]", "profile.stations[4]", |k| {
            matches!(k, DataKind::StationOrder { at_m: 0.2, .. })
        }),
        ("[0.0, 0.0], [0.30", "[0.1, 0.0], [0.30", "profile.stations[0]", |k| matches!(k, DataKind::TipNotAtZero(0.1))),
        ("[0.92, 0.0290]", "[0.92, 0.290]", "profile.stations[2]", |k| matches!(k, DataKind::Diameter(0.29))),
        ("from_tip_m = 0.92", "from_tip_m = 3.92", "profile.grip", |k| {
            matches!(k, DataKind::GripOutside { from_tip_m: 3.92, .. })
        }),
        ("cg_from_tip_m = 0.99", "cg_from_tip_m = 2.99", "profile.mass.cg_from_tip_m", |k| {
            matches!(k, DataKind::CgOutside { cg_m: 2.99, .. })
        }),
        ("mass_kg = 0.80", "mass_kg = 80", "profile.mass.mass_kg", |k| {
            matches!(k, DataKind::OutOfRange { value: 80.0, lo: 0.1, hi: 5.0, unit: "kg" })
        }),
    ];
    for (from, to, field, kind) in cases {
        let bad = good.replacen(from, to, 1);
        let e = Profile::from_toml(&bad, "bad.toml").expect_err(to).0;
        assert!(e.iter().any(|d| d.field == field && kind(&d.kind) && d.line.is_some()), "{to}: {e:?}");
    }
}

/// `design --format json` gives the keys of docs/design.md; `--write-table` writes a model that loads;
/// every command takes a profile file where it takes a model.
#[test]
fn the_design_command_gives_the_keys_and_writes_a_table_that_loads() {
    let o = crate::common::run_javelin(&["design", "apollo-men-800-profile", "--format", "json"], 120);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let keys = |v: &serde_json::Value| {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(
        keys(&v),
        [
            "calibration",
            "cg_from_tip_m",
            "drag",
            "key",
            "mass_kg",
            "meta",
            "optima",
            "pitch_inertia_kgm2",
            "rules",
            "stability"
        ]
    );
    assert_eq!(
        keys(&v["key"]),
        ["cd_0deg", "cl_10deg", "cm_10deg", "cp_30deg_from_tip_m", "cp_5deg_from_tip_m", "static_margin_m"]
    );
    assert!(v["calibration"]["cl_rms"].as_f64().unwrap() < 0.02);
    // The static margin at 5 deg, whatever its sign (the physics makes the Apollo outline unstable at the
    // smallest angles: docs/aerodynamics.md).
    assert!(v["key"]["static_margin_m"].as_f64().unwrap().is_finite());
    assert_eq!(v["optima"].as_array().unwrap().len(), 5);
    let o = crate::common::run_javelin(&["design", "women-600", "--format", "json"], 120);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["calibration"].is_null(), "no bundled table of the women's 600 g");
    assert_eq!(v["rules"]["conforms"], true);
    let dir = crate::common::tmp().join(format!("javelin-design-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("women.toml");
    let o = crate::common::run_javelin(&["design", "women-600", "--write-table", out.to_str().unwrap()], 120);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let written = javelin::table::TableModel::from_toml(&std::fs::read_to_string(&out).unwrap(), "women.toml").unwrap();
    let bundled = catalog::bundled("women-600").unwrap();
    assert_eq!(profile::rms_against(&written, &*bundled, 26.0), [0.0; 3], "the table written is the table flown");
    // A profile file where a model is taken.
    let path = format!("{}/models/apollo-men-800-profile.toml", env!("CARGO_MANIFEST_DIR"));
    let o = crate::common::run_javelin(&["fly", "--model", &path, "--format", "json"], 60);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::remove_dir_all(&dir).ok();
}

/// A profile written as TOML reads back as itself (what `design --optimise` writes is what it found).
#[test]
fn a_profile_written_reads_back_as_itself() {
    for name in ["apollo-men-800-profile", "old-rules-men-800-profile", "women-600"] {
        let p = bundled_profile(name);
        assert_eq!(Profile::from_toml(&p.to_toml(), "again.toml").unwrap(), p, "{name}");
    }
    let text = "format = 1\n[javelin]\nname = \"parts\"\n[profile]\nstations = [[0.0, 0.0], [0.3, 0.026], [1.0, \
        0.028], [2.6, 0.005]]\ngrip = { from_tip_m = 0.9, to_tip_m = 1.05, over_shaft_m = 0.004 \
        }\n[profile.parts]\nhead = { length_m = 0.3, mass_kg = 0.1 }\nshaft_kg_per_m = 0.25\ngrip_kg = 0.05\n";
    let p = Profile::from_toml(text, "parts.toml").unwrap();
    assert_eq!(Profile::from_toml(&p.to_toml(), "again.toml").unwrap(), p);
}

/// Moving the CG by the design's knob puts it where asked, the mass kept, for a measured mass and for parts
/// (whose inertia the outline then gives); a lump moved back raises the measured inertia.
#[test]
fn the_cg_knob_moves_mass_between_head_and_tail() {
    use javelin::design::{Knobs, apply, knobs_of};
    let p = bundled_profile("apollo-men-800-profile");
    assert_eq!(apply(&p, &knobs_of(&p)).unwrap(), p, "the start's own knobs change nothing");
    let back = apply(&p, &Knobs { cg_from_tip_m: 1.05, ..knobs_of(&p) }).unwrap();
    let (m, cg, i) = back.mass_properties();
    assert_eq!((m, cg), (0.8, 1.05));
    // 0.8 * 0.06 / 2.25 kg moved from 0.15 m to 2.40 m: the second moment gains dm (2.40^2 - 0.15^2).
    let dm = 0.8 * 0.06 / 2.25;
    let want = 0.42 + 0.8 * 0.99 * 0.99 + dm * (2.40f64.powi(2) - 0.15f64.powi(2)) - 0.8 * 1.05 * 1.05;
    assert!((i - want).abs() < 1e-12, "{i} {want}");
    let text = "format = 1\n[javelin]\nname = \"parts\"\n[profile]\nstations = [[0.0, 0.0], [0.3, 0.026], [1.0, \
        0.028], [2.6, 0.005]]\ngrip = { from_tip_m = 0.9, to_tip_m = 1.05, over_shaft_m = 0.004 \
        }\n[profile.parts]\nhead = { length_m = 0.3, mass_kg = 0.1 }\nshaft_kg_per_m = 0.25\ngrip_kg = 0.05\n";
    let parts = Profile::from_toml(text, "parts.toml").unwrap();
    let (m0, c0, _) = parts.mass_properties();
    let fwd = apply(&parts, &Knobs { cg_from_tip_m: c0 - 0.04, ..knobs_of(&parts) }).unwrap();
    let (m1, c1, _) = fwd.mass_properties();
    assert!((m1 - m0).abs() < 1e-4 && (c1 - (c0 - 0.04)).abs() < 1e-5, "{m0} {m1} {c0} {c1}");
    let Mass::Parts { head_kg, .. } = fwd.mass else { panic!("parts stay parts") };
    assert!(head_kg > 0.1, "mass went into the head");
}

/// More mass in the head moves the CG forward: the javelin is stable down to a smaller angle, flies the same
/// release shorter and, at VN 24, lands it steeper, the more the further forward (50 mm, then 90 mm, the
/// rules' limit). (At higher speeds the landing angle from this release moves by less than a degree either way:
/// the weakly damped pitch oscillation's phase at landing, docs/aerodynamics.md.)
#[test]
fn more_mass_in_the_head_steepens_the_landing() {
    use javelin::design::{Knobs, apply, knobs_of};
    let p = bundled_profile("apollo-men-800-profile");
    let forward = |cg: f64| apply(&p, &Knobs { cg_from_tip_m: cg, ..knobs_of(&p) }).unwrap();
    let env = javelin::flight::Environment::default();
    let release = javelin::evaluate::start(24.0, 1.8);
    let fly = |q: &Profile| {
        let m = made(q, &profile::CALIBRATED);
        let f = javelin::flight::simulate(&m, &release, &env, &Default::default()).unwrap();
        let below = profile::Stability::of(&m).unstable_below_deg.unwrap_or(0.0);
        (f.summary.landing_theta_deg, f.summary.range_m, below)
    };
    let (start, by_50, by_90) = (fly(&p), fly(&forward(0.94)), fly(&forward(0.90)));
    assert!(by_50.0 < start.0 - 0.5 && by_90.0 < by_50.0 - 0.3, "landing angles {start:?}, {by_50:?}, {by_90:?}");
    assert!(by_50.1 < start.1 && by_90.1 < by_50.1, "ranges {start:?}, {by_50:?}, {by_90:?}");
    assert!(by_50.2 < start.2 && by_90.2 < by_50.2, "unstable below {start:?}, {by_50:?}, {by_90:?}");
}

/// The search keeps to the rules and does no worse than its start; a start that breaks its rules is refused
/// with the rules named; the command writes the design as a profile that loads and keeps the rules.
#[test]
fn the_design_search_finds_a_legal_javelin_no_worse_than_its_start() {
    let p = bundled_profile("apollo-men-800-profile");
    let d = javelin::design::optimise_design(&p, &profile::CALIBRATED, &[26.0, 30.0], 120, &|_, _| {}).unwrap();
    assert!(javelin::design::broken_rules(&d.profile).is_empty(), "{:?}", javelin::design::broken_rules(&d.profile));
    assert!(d.score_m >= d.start_score_m, "{} against {}", d.score_m, d.start_score_m);
    assert!(!d.binding.is_empty(), "a design better than the start is stopped by a rule");
    let illegal =
        Profile { mass: Mass::Measured { mass_kg: 0.8, cg_from_tip_m: 1.2, pitch_inertia_kgm2: Some(0.42) }, ..p };
    match javelin::design::optimise_design(&illegal, &profile::CALIBRATED, &[28.0], 10, &|_, _| {}) {
        Err(javelin::design::DesignError::StartIllegal(v)) => {
            assert!(v.iter().any(|r| r.field == "cg_from_tip_m"), "{v:?}")
        }
        other => panic!("{other:?}"),
    }
    let dir = crate::common::tmp().join(format!("javelin-design-opt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("best.toml");
    let args =
        ["design", "apollo-men-800-profile", "--optimise", "--write-design", out.to_str().unwrap(), "--format", "json"];
    let o = crate::common::run_javelin(&args, 120);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let missing = crate::common::keys_not_in_docs_json_md(&v, "design FILE --format json");
    assert!(missing.is_empty(), "docs/json.md's `design` does not name {missing:?}");
    let design = &v["design"];
    assert!(design["gain_m"].as_f64().unwrap() >= 0.0 && design["binding"].as_array().is_some_and(|b| !b.is_empty()));
    let written = Profile::from_toml(&std::fs::read_to_string(&out).unwrap(), "best.toml").unwrap();
    assert!(javelin::design::broken_rules(&written).is_empty());
    assert_eq!(design["profile_toml"].as_str().unwrap(), std::fs::read_to_string(&out).unwrap());
    crate::common::fails(&args, "exists already");
    std::fs::remove_dir_all(&dir).ok();
}
