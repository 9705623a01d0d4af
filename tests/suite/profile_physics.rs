//! The aerodynamics of a profile from its outline (docs/design.md, "The physics"), tested as a manufacturer
//! would: against textbook answers, two outlines that differ only at the tail or at the nose, the same outline
//! described by more stations, the stability against the javelin's own table, and the rules of shape.

use javelin::aero::{AeroModel, ModelSource};
use javelin::catalog;
use javelin::profile::{self, CALIBRATED, Constants, KeyNumbers, Profile, Stability};
use javelin::table::DataKind;

fn bundled_profile(name: &str) -> Profile {
    Profile::from_toml(catalog::bundled_text(name).unwrap(), name).unwrap()
}

fn made(p: &Profile) -> javelin::table::TableModel {
    p.model(&CALIBRATED, ModelSource::Made { origin: "test".into() })
}

/// The best range at `vn` from the evaluate VNs' starting release, by the optimiser.
fn optimum(m: &dyn AeroModel, vn: f64) -> f64 {
    let start = javelin::evaluate::start(vn, 1.8);
    javelin::optimise::optimise(m, &start, &javelin::flight::Environment::default(), &Default::default())
        .unwrap()
        .optimum
        .range_m
}

/// The Apollo profile with its stations changed by `f`.
fn apollo_with(f: impl Fn(&mut Vec<[f64; 2]>)) -> Profile {
    let mut p = bundled_profile("apollo-men-800-profile");
    f(&mut p.stations);
    p
}

fn cd0(p: &Profile) -> f64 {
    KeyNumbers::of(&made(p)).cd_0deg
}

/// Known answers: Prandtl-Schlichting's flat plate at Re 1e6 with transition at 5e5 (0.00293), Blasius below
/// the transition, roughness above the admissible roughness, a cylinder's crossflow drag below the crisis.
#[test]
fn friction_and_crossflow_give_the_textbook_numbers() {
    assert!((profile::skin_friction(1e6, 0.0, 1.0, 5e5) - 0.002927).abs() < 2e-6);
    assert!((profile::skin_friction(1e5, 0.0, 1.0, 5e5) - 1.328 / 1e5f64.sqrt()).abs() < 1e-12);
    // 0.1 mm on a 1 m plate at Re 1e6 is above the admissible 100 nu / V = 0.1 mm... just: 0.2 mm is.
    assert!(profile::skin_friction(1e6, 2e-4, 1.0, 5e5) > profile::skin_friction(1e6, 0.0, 1.0, 5e5));
    assert_eq!(profile::skin_friction(1e6, 1e-6, 1.0, 5e5), profile::skin_friction(1e6, 0.0, 1.0, 5e5));
    assert_eq!(profile::cylinder_crossflow_cd(5e4), 1.2);
    assert_eq!(profile::cylinder_crossflow_cd(1e6), 0.3);
}

/// A cone-cylinder with a flat base: its normal force and moment are Allen and Perkins' closed forms, the
/// slender-body part `sin 2a cos(a/2) A_base` acting at 2/3 of the cone, the crossflow `eta c_dc sin^2 a
/// A_plan` at the planform's centroid, to rounding (the integrals are exact on each segment).
#[test]
fn a_cone_cylinder_gives_allen_and_perkins_closed_form() {
    let (lc, l, d) = (0.3, 2.0, 0.025);
    let text = format!(
        "format = 1\n[javelin]\nname = \"cone-cylinder\"\n[profile]\nstations = [[0.0, 0.0], [{lc}, {d}], [{l}, \
         {d}]]\ngrip = {{ from_tip_m = 0.9, to_tip_m = 1.05, over_shaft_m = 0.0 }}\n[profile.mass]\nmass_kg = \
         0.8\ncg_from_tip_m = 1.0\npitch_inertia_kgm2 = 0.3\n"
    );
    let p = Profile::from_toml(&text, "cc.toml").unwrap();
    let m = made(&p);
    let s = l * d;
    let a_base = std::f64::consts::PI * d * d / 4.0;
    let (plan_cone, plan_cyl) = (0.5 * lc * d, (l - lc) * d);
    let plan_x = (plan_cone * 2.0 / 3.0 * lc + plan_cyl * 0.5 * (l + lc)) / (plan_cone + plan_cyl);
    let k = CALIBRATED;
    for deg in [2.0_f64, 8.0, 20.0] {
        let a = deg.to_radians();
        let c = m.coefficients(a, 26.0).unwrap().coefficients;
        let cn = c.cl * a.cos() + c.cd * a.sin();
        // The cone's loading weighted by cos^2 of its half-angle (slender-body theory for slopes near the axis).
        let cone = (0.5 * d / lc).atan().cos().powi(2);
        let pot = (2.0 * a).sin() * (0.5 * a).cos() * a_base * cone / s;
        let cross = k.crossflow_eta * 1.2 * a.sin().powi(2) * (plan_cone + plan_cyl) / s;
        assert!((cn - (pot + cross)).abs() < 1e-9, "{deg} deg: CN {cn} against {}", pot + cross);
        let cm = -(pot * (2.0 / 3.0 * lc - 1.0) + cross * (plan_x - 1.0)) / l;
        assert!((c.cm - cm).abs() < 1e-9, "{deg} deg: CM {} against {cm}", c.cm);
    }
}

/// The calibration on the Apollo profile gives the constants kept, each inside its published range; the
/// Apollo profile's optima are within 5% of its table's at VN 26 to 32 and between 86 and 95 m at VN 30.
#[test]
fn the_calibration_keeps_the_constants_in_their_ranges_and_the_apollo_optima() {
    let p = bundled_profile("apollo-men-800-profile");
    let table = catalog::bundled("apollo-men-800").unwrap();
    let k = profile::calibrate(&p, &*table);
    for ((a, b), [lo, hi]) in k.as_array().into_iter().zip(CALIBRATED.as_array()).zip(Constants::RANGES) {
        assert!((a - b).abs() <= 1e-9 * a.abs().max(1.0), "{k:?} against {CALIBRATED:?}");
        assert!((lo..=hi).contains(&a), "{a} outside {lo} to {hi}");
    }
    let m = made(&p);
    let rms = profile::rms_against(&m, &*table, profile::CALIBRATION_SPEED_MPS);
    println!("apollo rms cl {:.5} cd {:.5} cm {:.5}", rms[0], rms[1], rms[2]);
    for vn in [26.0, 28.0, 30.0, 32.0] {
        let (a, t) = (optimum(&m, vn), optimum(&*table, vn));
        assert!(((a - t) / t).abs() < 0.05, "VN {vn}: profile {a:.2} m, table {t:.2} m");
        if vn == 30.0 {
            assert!((86.0..=95.0).contains(&a), "VN 30: {a:.2} m");
        }
    }
    let women = optimum(&made(&bundled_profile("women-600")), 25.0);
    assert!((60.0..=70.0).contains(&women), "women-600 at VN 25: {women:.2} m");
}

/// The 1986 change from the outlines alone, by the same model: the pre-1986 profile 3 to 20% further at VN 30;
/// the 1999 change: women-600 shorter than the pre-1999 Aerodyne profile from the same release at VN 25.
#[test]
fn the_rule_changes_come_out_from_the_outlines() {
    let (old, new) =
        (made(&bundled_profile("old-rules-men-800-profile")), made(&bundled_profile("apollo-men-800-profile")));
    let further = optimum(&old, 30.0) / optimum(&new, 30.0) - 1.0;
    println!("the pre-1986 outline {:.1}% further at VN 30", 100.0 * further);
    assert!((0.03..=0.20).contains(&further), "the pre-1986 outline {:.1}% further", 100.0 * further);
    let env = javelin::flight::Environment::default();
    let release = javelin::evaluate::start(25.0, 1.8);
    let fly =
        |m: &dyn AeroModel| javelin::flight::simulate(m, &release, &env, &Default::default()).unwrap().summary.range_m;
    let (women, aerodyne) =
        (fly(&made(&bundled_profile("women-600"))), fly(&made(&bundled_profile("aerodyne-ladies-600-profile"))));
    let shorter = 1.0 - women / aerodyne;
    println!("women-600 {women:.2} m, the pre-1999 Aerodyne profile {aerodyne:.2} m: {:.1}% shorter", 100.0 * shorter);
    assert!(shorter > 0.0, "women-600 {women:.2} m against the Aerodyne {aerodyne:.2} m");
}

/// A smooth 800 g outline's CD at 0 deg is of a slender body's order (0.006 to 0.025), and the terms add up.
#[test]
fn a_smooth_outline_has_a_slender_bodys_drag_term_by_term() {
    for name in ["apollo-men-800-profile", "old-rules-men-800-profile", "women-600", "aerodyne-ladies-600-profile"] {
        let p = bundled_profile(name);
        let d = p.drag_terms(profile::CALIBRATION_SPEED_MPS);
        let cd = cd0(&p);
        assert!((0.006..=0.025).contains(&cd), "{name}: CD0 {cd}");
        // CD0 at 26 m/s is the table's, between its 20 and 32 m/s rows: within half a per cent of the terms.
        assert!((d.total() / cd - 1.0).abs() < 0.005, "{name}: {d:?} against {cd}");
        assert!(d.friction > d.grip && d.grip > d.tip && d.tip >= 0.0 && d.base >= 0.0, "{name}: {d:?}");
    }
}

/// A thick against a slim tail (6 against 3.6 mm at its end) changes CD0 by a few per cent and the VN 30
/// optimum by well under 1.5 m.
#[test]
fn the_tail_end_changes_the_drag_by_a_few_per_cent() {
    let (thick, slim) =
        (apollo_with(|s| s.last_mut().unwrap()[1] = 0.006), apollo_with(|s| s.last_mut().unwrap()[1] = 0.0036));
    let (a, b) = (cd0(&thick), cd0(&slim));
    assert!((a / b - 1.0).abs() < 0.15, "CD0 {a} against {b}");
    let (ra, rb) = (optimum(&made(&thick), 30.0), optimum(&made(&slim), 30.0));
    assert!((ra - rb).abs() < 1.5, "{ra:.2} m against {rb:.2} m");
}

/// A blunt nose costs drag and range: a station of 20.5 mm 1 mm behind the tip, and a flat 23 mm face, each
/// at least 0.001 in CD0 (the face under 0.05 in all), and each flies shorter than the point; the rules of
/// shape refuse both (the tip's angle).
#[test]
fn a_blunt_nose_costs_drag_and_range() {
    let point = bundled_profile("apollo-men-800-profile");
    let near = apollo_with(|s| s.insert(1, [0.001, 0.0205]));
    let face = apollo_with(|s| s[0] = [0.0, 0.023]);
    let (c0, r0) = (cd0(&point), optimum(&made(&point), 30.0));
    for (what, p) in [("20.5 mm at 1 mm", &near), ("23 mm face", &face)] {
        let c = cd0(p);
        assert!(c >= c0 + 0.001 && c < 0.05, "{what}: CD0 {c} against the point's {c0}");
        let r = optimum(&made(p), 30.0);
        assert!(r < r0, "{what}: {r:.2} m against the point's {r0:.2} m");
        assert!(p.shape_violations().iter().any(|v| v.field == "the angle of the tip"), "{what}");
    }
}

/// The same outline with one collinear station more in every segment, or resampled at 400 stations, is the
/// same javelin: the margin within 2 mm, the optimum within 5 cm (here: to rounding).
#[test]
fn more_stations_on_the_same_outline_are_the_same_javelin() {
    let p = bundled_profile("apollo-men-800-profile");
    let halves = apollo_with(|s| {
        let mut out = Vec::new();
        for w in s.windows(2) {
            out.push(w[0]);
            out.push([0.5 * (w[0][0] + w[1][0]), 0.5 * (w[0][1] + w[1][1])]);
        }
        out.push(*s.last().unwrap());
        *s = out;
    });
    let many = apollo_with(|s| {
        // 57 points on each of the seven segments, on the segment itself: the same polyline.
        let mut out = Vec::new();
        for w in s.windows(2) {
            for k in 0..57 {
                let t = f64::from(k) / 57.0;
                out.push([w[0][0] + t * (w[1][0] - w[0][0]), w[0][1] + t * (w[1][1] - w[0][1])]);
            }
        }
        out.push(*s.last().unwrap());
        *s = out;
    });
    let (k0, r0) = (KeyNumbers::of(&made(&p)), optimum(&made(&p), 30.0));
    for (what, q) in [("one more in each segment", &halves), ("400 stations", &many)] {
        let k = KeyNumbers::of(&made(q));
        assert!((k.static_margin_m - k0.static_margin_m).abs() < 2e-3, "{what}: {k:?} against {k0:?}");
        assert!((k.cd_0deg - k0.cd_0deg).abs() < 1e-9, "{what}: {k:?} against {k0:?}");
        let r = optimum(&made(q), 30.0);
        assert!((r - r0).abs() < 0.05, "{what}: {r:.3} m against {r0:.3} m");
        assert_eq!(q.shape_violations(), p.shape_violations(), "{what}");
    }
}

/// `stability` agrees with the javelin's own table: at every table speed, each row from 1 to 10 deg has the
/// moment about the CG nose-up exactly where the javelin is called unstable (at or below the angle named).
#[test]
fn stability_agrees_with_the_javelins_own_table() {
    for name in ["apollo-men-800-profile", "old-rules-men-800-profile", "women-600", "aerodyne-ladies-600-profile"] {
        let m = made(&bundled_profile(name));
        let st = Stability::of(&m);
        println!("{name}: {}", st.words());
        for v in profile::TABLE_SPEEDS {
            for deg in 1..=10 {
                let c = m.coefficients(f64::from(deg).to_radians(), v).unwrap().coefficients;
                let nose_up = c.cm >= 0.0;
                let called_unstable = st.unstable_below_deg.is_some_and(|a| f64::from(deg) <= a + 1e-9);
                assert!(!nose_up || called_unstable, "{name} at {v} m/s, {deg} deg: CM {} but {st:?}", c.cm);
            }
        }
        let margins: Vec<f64> = st.margins.iter().map(|m| m.alpha_deg).collect();
        assert_eq!(margins, [2.0, 5.0, 10.0]);
        if let Some(a) = st.unstable_below_deg {
            assert!(st.margins[0].static_margin_m < 0.0 || a < 2.0, "{name}: {st:?}");
        }
    }
}

/// The bundled profiles made to today's rules keep every rule of shape; a profile that breaks them gets each
/// rule with its value and limit in one unit; the reduction allowed behind the head is allowed, a larger one
/// refused; a tail under 3.5 mm, a hollow (concave) profile and a grip off the CG are refused.
#[test]
fn the_rules_of_shape_are_tried_with_values_and_limits() {
    for name in ["apollo-men-800-profile", "women-600", "aerodyne-ladies-600-profile"] {
        let p = bundled_profile(name);
        let checks = p.shape_checks();
        assert!(checks.len() >= 9, "{name}: {checks:?}");
        assert!(checks.iter().all(|c| c.kept), "{name}: {:?}", p.shape_violations());
        assert!(checks.iter().all(|c| !c.citation.is_empty() && c.citation.contains("TR 38")), "{name}");
    }
    let fields = |p: &Profile| p.shape_violations().into_iter().map(|v| v.field).collect::<Vec<_>>();
    // The largest diameter behind the grip, a thin tail, a grip too thick and not over the CG.
    let mut bad = apollo_with(|s| {
        s[4] = [1.80, 0.0296];
        s[6] = [2.55, 0.0060];
    });
    bad.grip.over_shaft_m = 0.009;
    bad.mass = profile::Mass::Measured { mass_kg: 0.8, cg_from_tip_m: 1.10, pitch_inertia_kgm2: Some(0.42) };
    let f = fields(&bad);
    for want in [
        "the diameter immediately in front of the grip (0.920 m from the tip)",
        "the diameter 150 mm from the tail (D8)",
        "the grip's cord over the shaft's diameter",
        "the CG under the grip",
        "the largest rise of the diameter between the grip and the tail",
    ] {
        assert!(f.iter().any(|x| x == want), "{want} not in {f:?}");
    }
    let v = bad.shape_violations();
    let over = v.iter().find(|x| x.field == "the grip's cord over the shaft's diameter").unwrap();
    assert_eq!((over.unit, over.allowed.as_str()), ("mm", "at most 8.00 mm"));
    assert!((over.value - 9.0).abs() < 1e-9);
    // 2 mm less just behind a head that ends at 0.30 m, regained within 300 mm: allowed; 3 mm: refused.
    let dip = |fall: f64| apollo_with(|s| s.splice(2..2, [[0.301, 0.0262 - fall], [0.55, 0.0270]]).for_each(drop));
    assert!(!fields(&dip(0.002)).iter().any(|x| x.starts_with("the largest fall")), "{:?}", fields(&dip(0.002)));
    assert!(fields(&dip(0.003)).iter().any(|x| x.starts_with("the largest fall")), "{:?}", fields(&dip(0.003)));
    let thin = apollo_with(|s| s.last_mut().unwrap()[1] = 0.003);
    assert!(fields(&thin).iter().any(|x| x == "the least diameter behind the grip"));
    // A hollow between 1.8 and 2.4 m: 1.5 mm below the straight line at 2.1 m.
    let hollow = apollo_with(|s| s.insert(5, [2.10, 0.5 * (0.0250 + 0.0175) - 0.003]));
    assert!(fields(&hollow).iter().any(|x| x.starts_with("the largest gap under")), "{:?}", fields(&hollow));
    let cmd = crate::common::run_javelin(&["models", "check", "apollo-men-800-profile"], 60);
    assert!(cmd.status.success(), "{}", String::from_utf8_lossy(&cmd.stderr));
}

/// A profile file's mistakes are named where they are and in the file's words: a station of the wrong type in
/// a one-line array by its own index, an unclosed table header by its text, an empty name at the name's line,
/// a head that is not a table without the reader's internal names; more stations than the limit refused.
#[test]
fn a_profile_files_mistakes_are_named_where_they_are() {
    let good = catalog::bundled_text("apollo-men-800-profile").unwrap();
    let line_of = |text: &str, what: &str| text.lines().position(|l| l.contains(what)).unwrap() + 1;
    let err = |text: &str| Profile::from_toml(text, "bad.toml").expect_err("refused").0;
    let bad = good.replacen("[1.80, 0.0250]", "[1.80, \"x\"]", 1);
    let e = err(&bad);
    assert!(
        e.iter().any(|d| d.field == "profile.stations[4]"
            && matches!(&d.kind, DataKind::StationNotPair(s) if s == "[1.8, \"x\"]")),
        "{e:?}"
    );
    let bad = good.replacen("[profile]", "[profile", 1);
    let e = err(&bad);
    assert!(e[0].field.contains("[profile") && e[0].line == Some(line_of(&bad, "[profile")), "{e:?}");
    let bad = good.replacen("name = \"Apollo 800 g new rules (men), from its profile\"", "name = \"\"", 1);
    let e = err(&bad);
    assert!(e.iter().all(|d| d.line == Some(line_of(&bad, "name = \"\"")) && d.field == "javelin.name"), "{e:?}");
    let parts = good.replacen(
        "[profile.mass]\nmass_kg = 0.80\ncg_from_tip_m = 0.99\npitch_inertia_kgm2 = 0.42",
        "[profile.parts]\nhead = \"heavy\"\nshaft_kg_per_m = 0.2\ngrip_kg = 0.03",
        1,
    );
    let e = err(&parts);
    let words = e.iter().map(|d| d.to_string()).collect::<Vec<_>>().join("\n");
    assert!(!words.contains("Raw") && !words.contains("struct") && words.contains("length_m, mass_kg"), "{words}");
    let many: Vec<String> = (0..=profile::MAX_STATIONS).map(|i| format!("[{}, 0.02]", i as f64 * 1e-3)).collect();
    let bad = good.replacen(
        good.lines().find(|l| l.starts_with("stations")).unwrap(),
        &format!("stations = [{}]", many.join(", ")),
        1,
    );
    let e = err(&bad);
    assert!(
        e.iter()
            .any(|d| d.field == "profile.stations"
                && matches!(d.kind, DataKind::StationCount { found: 2001, most: 2000 })),
        "{e:?}"
    );
}
