//! TOML format 1: every shipped file loads, and every class of bad input gets a message naming the file,
//! the line and the field.
use javelin::aero::AeroModel;
use javelin::aero::{CoefProblem, FieldKind};
use javelin::catalog;
use javelin::table::{DataKind, RowProblem, TableModel};

const GOOD: &str = r#"format = 1

[javelin]
name = "Test"
maker = "tests"
mass_kg = 0.8
length_m = 2.7
diameter_m = 0.029
cg_from_tip_m = 0.99
pitch_inertia_kgm2 = 0.42

[aero]
reference_area_m2 = 0.0783
reference_length_m = 2.7
moment_reference_from_tip_m = 0.99
symmetric = true

[[aero.table]]
points = [
  [0.0, 0.0, 0.02, 0.0],
  [10.0, 0.03, 0.025, -0.002],
  [20.0, 0.09, 0.05, -0.007],
]
"#;

/// Replaces `from` (which must occur) by `to` in the good file, and asserts the one error names `line`
/// and a field containing `field`, and that its kind is `kind` (a reader's words contain `says`).
fn check(from: &str, to: &str, line: usize, field: &str, kind: fn(&DataKind) -> bool) {
    assert!(GOOD.contains(from), "case text {from:?} not in the good file");
    let text = GOOD.replacen(from, to, 1);
    let errs = TableModel::from_toml(&text, "case.toml").expect_err(&format!("{from} -> {to} should fail")).0;
    let e = errs.iter().find(|e| e.field.contains(field)).unwrap_or_else(|| panic!("no error on {field}: {errs:?}"));
    assert_eq!(e.line, Some(line), "{e}");
    assert_eq!(e.file, "case.toml");
    assert!(kind(&e.kind), "{from} -> {to}: {:?}", e.kind);
    assert!(e.to_string().starts_with(&format!("case.toml:{line}: ")), "{e}");
}

#[test]
fn the_good_file_loads() {
    let m = TableModel::from_toml(GOOD, "good.toml").unwrap();
    assert_eq!(m.javelin().name, "Test");
    assert_eq!(m.reference().pitch_damping_cmq, 0.0, "cmq is optional");
}

#[test]
fn bad_files_name_line_and_field() {
    check(
        "maker = \"tests\"",
        "maker = \"tests\"\ncolour = \"red\"",
        6,
        "colour",
        |k| matches!(k, DataKind::Syntax(w) if w.contains("unknown field")),
    );
    check(
        "mass_kg = 0.8",
        "mass_kg = \"heavy\"",
        6,
        "mass_kg",
        |k| matches!(k, DataKind::Syntax(w) if w.contains("invalid type")),
    );
    check("mass_kg = 0.8", "mass_kg = -0.8", 6, "javelin.mass_kg", |k| {
        matches!(k, DataKind::Field(FieldKind::Implausible { value: -0.8, lo: 0.1, hi: 5.0, unit: "kg" }))
    });
    check(
        "length_m = 2.7",
        "length_m = nan",
        7,
        "javelin.length_m",
        |k| matches!(k, DataKind::Field(FieldKind::NotFinite { value, .. }) if value.is_nan()),
    );
    check("cg_from_tip_m = 0.99", "cg_from_tip_m = 2.9", 9, "javelin.cg_from_tip_m", |k| {
        matches!(k, DataKind::Field(FieldKind::CgOutside { cg_m: 2.9, length_m: 2.7 }))
    });
    check("pitch_inertia_kgm2 = 0.42", "pitch_inertia_kgm2 = inf", 10, "pitch_inertia_kgm2", |k| {
        matches!(k, DataKind::Field(FieldKind::NotFinite { value: f64::INFINITY, .. }))
    });
    check("reference_area_m2 = 0.0783", "reference_area_m2 = 0", 13, "aero.reference_area_m2", |k| {
        matches!(k, DataKind::Field(FieldKind::Implausible { value: 0.0, unit: "m^2", .. }))
    });
    check("format = 1", "format = 2", 1, "format", |k| matches!(k, DataKind::Format { found: 2 }));
    check("[10.0, 0.03, 0.025, -0.002]", "[0.0, 0.03, 0.025, -0.002]", 21, "points[1]", |k| {
        matches!(k, DataKind::Row(RowProblem::AlphaTwice(0.0)))
    });
    check("[20.0, 0.09, 0.05, -0.007]", "[5.0, 0.09, 0.05, -0.007]", 22, "points[2]", |k| {
        matches!(k, DataKind::Row(RowProblem::AlphaDecreasing { alpha: 5.0, before: 10.0 }))
    });
    check("[10.0, 0.03, 0.025, -0.002]", "[10.0, 0.03, nan, -0.002]", 21, "points[1]", |k| {
        matches!(k, DataKind::Row(RowProblem::NotFinite { column: "cd", .. }))
    });
    check("[10.0, 0.03, 0.025, -0.002]", "[10.0, 0.03, -0.025, -0.002]", 21, "points[1]", |k| {
        matches!(k, DataKind::Row(RowProblem::Coefficients(CoefProblem::NegativeDrag(-0.025))))
    });
    check("[10.0, 0.03, 0.025, -0.002]", "[10.0, 0.03, 0.025]", 21, "points[1]", |k| {
        matches!(k, DataKind::Row(RowProblem::Length(3)))
    });
    check("[0.0, 0.0, 0.02, 0.0],", "[-5.0, 0.0, 0.02, 0.0],", 20, "points[0]", |k| {
        matches!(k, DataKind::Row(RowProblem::NegativeInSymmetric(-5.0)))
    });
    check(
        "points = [\n  [0.0, 0.0, 0.02, 0.0],\n  [10.0, 0.03, 0.025, -0.002],\n  [20.0, 0.09, 0.05, -0.007],\n]",
        "points = [[0.0, 0.0, 0.02, 0.0]]",
        19,
        "points",
        |k| matches!(k, DataKind::TooFewPoints { found: 1 }),
    );
    check(
        "[[aero.table]]\npoints",
        "[[aero.table]]\nairspeed_mps = 20.0\npoints = [[0.0, 0.0, 0.02, 0.0], [5.0, 0.0, 0.02, \
            0.0]]\n\n[[aero.table]]\npoints",
        23,
        "aero.table[1].airspeed_mps",
        |k| matches!(k, DataKind::AirspeedMissing),
    );
    check(
        "name = \"Test\"\n",
        "",
        3,
        "javelin",
        |k| matches!(k, DataKind::Syntax(w) if w.contains("missing field `name`")),
    );
}

#[test]
fn every_shipped_file_loads_and_is_bundled() {
    let mut n = 0;
    for entry in std::fs::read_dir("models").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let m = catalog::load_path(&path).unwrap_or_else(|e| panic!("{e}"));
        let stem = path.file_stem().unwrap().to_str().unwrap();
        let b = catalog::bundled(stem).expect("every shipped file is compiled in");
        assert_eq!(m.javelin(), b.javelin());
        n += 1;
    }
    assert_eq!(n, catalog::BUNDLED.len() + catalog::BUNDLED_PROFILES.len());
}

#[test]
fn symmetric_tables_are_odd_in_cl_and_cm_and_even_in_cd() {
    let m = catalog::bundled("apollo-men-800").unwrap();
    for a_deg in [0.5, 3.0, 17.3, 44.0, 89.0] {
        let p = m.coefficients(f64::to_radians(a_deg), 30.0).unwrap().coefficients;
        let n = m.coefficients(f64::to_radians(-a_deg), 30.0).unwrap().coefficients;
        assert_eq!((p.cl, p.cd, p.cm), (-n.cl, n.cd, -n.cm));
    }
    // Linear between rows: 3 deg is halfway between the 2 and 4 deg rows.
    let c = m.coefficients(f64::to_radians(3.0), 30.0).unwrap().coefficients;
    assert!((c.cl - 0.5 * (0.00295 + 0.00746)).abs() < 1e-12);
    // Outside the table: clamped, and flagged.
    let l = m.coefficients(f64::to_radians(120.0), 30.0).unwrap();
    assert!(l.clamped_alpha && (l.coefficients.cd - 0.65).abs() < 1e-12);
}

#[test]
fn speed_tables_interpolate_linearly_and_clamp_outside() {
    let m = catalog::bundled("aerodyne-ladies-600").unwrap();
    let a = f64::to_radians(10.0);
    let cd = |v: f64| m.coefficients(a, v).unwrap().coefficients.cd;
    assert!((cd(20.0) - 0.02503).abs() < 1e-12 && (cd(30.0) - 0.02292).abs() < 1e-12);
    assert!((cd(25.0) - 0.5 * (0.02503 + 0.02292)).abs() < 1e-12);
    assert_eq!(cd(5.0), cd(20.0));
    assert_eq!(cd(45.0), cd(30.0));
}

#[test]
fn unknown_models_and_unreadable_files_are_clear_errors() {
    let e = catalog::find("no-such-javelin").err().unwrap().to_string();
    assert!(e.contains("no-such-javelin") && e.contains("models list"), "{e}");
    let e = catalog::load_path(std::path::Path::new("/nonexistent/x.toml")).err().unwrap();
    assert!(
        matches!(&e, catalog::ModelError::File(f) if f.kind == javelin::files::FileProblem::Missing { link_to: None }),
        "{e:?}"
    );
    let e = e.to_string();
    assert!(e.contains("/nonexistent/x.toml") && e.contains("no such file"), "{e}");
}

#[test]
fn regression_a_syntax_error_inside_an_array_names_the_array() {
    // Found by tests/robustness.rs: a line of "= 3" inside `points` gave an empty field name.
    check(
        "[10.0, 0.03, 0.025, -0.002],",
        "= 3,",
        21,
        "aero.table[0].points[1]",
        |k| matches!(k, DataKind::Syntax(w) if w.contains("in array")),
    );
}
