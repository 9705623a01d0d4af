//! The manufacturer's bench (docs/bench.md): a javelin against itself, a CG moved forward, the rules
//! field by field, agreement with `optimise`, and the report.

use crate::common::{fails, fails_usage, run_javelin};
use javelin::aero::AeroModel;
use javelin::catalog;
use javelin::evaluate::{self, Speeds};
use javelin::flight::Environment;
use javelin::optimise::{self, OptimiseOptions};
use javelin::rules;
use javelin::table::TableModel;

fn bundled_text(name: &str) -> &'static str {
    catalog::BUNDLED.iter().find(|(n, _)| *n == name).unwrap().1
}

/// A bundled javelin with one line of its TOML replaced.
fn edited(name: &str, from: &str, to: &str) -> TableModel {
    let text = bundled_text(name);
    assert!(text.contains(from), "{from}");
    TableModel::from_toml(&text.replacen(from, to, 1), "edited.toml").unwrap()
}

#[test]
fn a_javelin_against_itself_gains_exactly_nothing() {
    let m = catalog::find("aerodyne-ladies-600").unwrap();
    let e = evaluate::evaluate(&*m, &*m, &Speeds::default(), 1.8, &Environment::default()).unwrap();
    assert_eq!(e.rows.len(), 5);
    for r in &e.rows {
        assert_eq!(r.gain_m, 0.0, "VN {}", r.speed_mps);
        assert_eq!(r.model, r.against);
    }
    assert_eq!(e.rows.iter().map(|r| r.speed_mps).collect::<Vec<_>>(), [24.0, 26.0, 28.0, 30.0, 32.0]);
}

#[test]
fn a_cg_moved_forward_lands_steeper_with_a_larger_attack_margin() {
    // The pre-1986 javelin with its CG 3 cm nearer the tip; its tables and their moment reference unchanged,
    // so the normal force now acts further behind the CG.
    let original = catalog::find("old-rules-men-800").unwrap();
    let forward = edited("old-rules-men-800", "cg_from_tip_m = 1.04", "cg_from_tip_m = 1.01");
    assert_eq!(forward.reference(), original.reference());
    let e = evaluate::evaluate(&forward, &*original, &Speeds::default(), 1.8, &Environment::default()).unwrap();
    for r in &e.rows {
        assert!(
            r.model.landing_theta_deg < r.against.landing_theta_deg - 1.0,
            "VN {}: {} against {}",
            r.speed_mps,
            r.model.landing_theta_deg,
            r.against.landing_theta_deg
        );
        let before = r.against.attack_margin_down_deg.expect("the original lands flat below its optimum");
        assert!(
            r.model.attack_margin_down_deg.is_none_or(|m| m > before + 1.0),
            "VN {}: {:?} against {before}",
            r.speed_mps,
            r.model.attack_margin_down_deg
        );
        assert!(r.model.p_valid >= r.against.p_valid);
    }
}

#[test]
fn the_attack_margin_is_where_the_landing_turns_flat_to_a_hundredth_of_a_degree() {
    let m = catalog::find("old-rules-men-800").unwrap();
    let env = Environment::default();
    let row = evaluate::at_speed(&*m, 28.0, 1.8, &env).unwrap();
    let margin = row.attack_margin_down_deg.unwrap();
    let at = |d: f64| {
        let r = javelin::flight::Release {
            speed_mps: 28.0,
            angle_deg: row.angle_deg,
            attack_deg: row.attack_deg - d,
            pitch_rate_dps: row.pitch_rate_dps,
            ..Default::default()
        };
        optimise::range_of(&*m, &r, &env).unwrap().1
    };
    assert_eq!(at(margin), javelin::flight::End::Tail);
    assert_eq!(at(margin - evaluate::MARGIN_TOLERANCE_DEG), javelin::flight::End::Tip);
}

#[test]
fn the_optima_are_those_of_optimise_for_the_same_thrower() {
    let m = catalog::find("apollo-men-800").unwrap();
    let r = catalog::find("aerodyne-ladies-600").unwrap();
    let env = Environment::default();
    let speeds = Speeds::new(26.0, 30.0, 3).unwrap();
    let e = evaluate::evaluate(&*m, &*r, &speeds, 1.9, &env).unwrap();
    for row in &e.rows {
        for (model, got) in [(&m, &row.model), (&r, &row.against)] {
            let o =
                optimise::optimise(&**model, &evaluate::start(row.speed_mps, 1.9), &env, &OptimiseOptions::default())
                    .unwrap();
            assert_eq!(got.range_m, o.optimum.range_m);
            assert_eq!((got.angle_deg, got.attack_deg), (o.optimum.angle_deg, o.optimum.attack_deg));
        }
        assert_eq!(row.gain_m, row.model.range_m - row.against.range_m);
    }
}

#[test]
fn every_rule_field_violated_one_at_a_time_is_named() {
    let fine = catalog::find("apollo-men-800").unwrap();
    assert_eq!(rules::check(fine.javelin()).conforms, Some(true));
    for (from, to, field, says) in [
        ("length_m = 2.7\n", "length_m = 2.75\n", "length_m", "length_m 2.75 m: outside 2.60 to 2.70 m for men-800"),
        (
            "cg_from_tip_m = 0.99",
            "cg_from_tip_m = 1.08",
            "cg_from_tip_m",
            "cg_from_tip_m 1.08 m: outside 0.90 to 1.06 m for men-800",
        ),
        (
            "diameter_m = 0.029",
            "diameter_m = 0.031",
            "diameter_m",
            "diameter_m 0.031 m: outside 0.025 to 0.030 m for men-800",
        ),
        ("mass_kg = 0.8", "mass_kg = 0.79", "mass_kg", "mass_kg 0.79 kg: outside at least 0.800 kg for men-800"),
    ] {
        let m = edited("apollo-men-800", from, to);
        let r = rules::check(m.javelin());
        assert_eq!(r.conforms, Some(false), "{field}");
        assert_eq!(r.violations.len(), 1, "{field}: {:?}", r.violations);
        assert_eq!(r.violations[0].field, field);
        assert_eq!(r.violations[0].to_string(), says);
    }
    // The women's set for the men's javelin: every field but the mass is outside.
    let m = edited("apollo-men-800", "rule_set = \"men-800\"", "rule_set = \"women-600\"");
    let fields: Vec<String> = rules::check(m.javelin()).violations.into_iter().map(|v| v.field).collect();
    assert_eq!(fields, ["length_m", "cg_from_tip_m", "diameter_m"]);
    // A rule set that does not exist is an error at load, naming the field and the known sets.
    let text = bundled_text("apollo-men-800").replacen("rule_set = \"men-800\"", "rule_set = \"men-900\"", 1);
    let e = TableModel::from_toml(&text, "x.toml").unwrap_err().0;
    assert!(
        matches!(&e[..], [d] if d.field == "javelin.rule_set"
            && matches!(&d.kind, javelin::table::DataKind::RuleSet(given) if given == "men-900")),
        "{e:?}"
    );
    let words = e[0].kind.to_string();
    assert!(words.starts_with("'men-900' is not a rule set of help/rules.toml; expected one of "), "{words}");
    assert!(words.contains("women-600"), "{words}");
    // No rule set: nothing to conform to, and the flight does not care.
    let none = edited("apollo-men-800", "rule_set = \"men-800\"\n", "");
    assert_eq!(rules::check(none.javelin()).conforms, None);
}

#[test]
fn the_bundled_javelins_name_their_rule_sets() {
    for (name, set) in
        [("apollo-men-800", "men-800"), ("aerodyne-ladies-600", "women-600"), ("old-rules-men-800", "men-800")]
    {
        let m = catalog::find(name).unwrap();
        assert_eq!(m.javelin().rule_set.as_deref(), Some(set));
        assert_eq!(rules::check(m.javelin()).conforms, Some(true), "{name}");
    }
}

#[test]
fn the_command_gives_the_json_keys_of_docs_json_md() {
    let o = run_javelin(
        &[
            "evaluate",
            "--model",
            "apollo-men-800",
            "--against",
            "old-rules-men-800",
            "--speeds",
            "26:30:2",
            "--format",
            "json",
        ],
        60,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let keys = |v: &serde_json::Value| {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(keys(&v), ["meta", "rows", "rules"]);
    assert_eq!(keys(&v["rows"][0]), ["against", "gain_m", "model", "speed_mps"]);
    assert_eq!(
        keys(&v["rows"][0]["model"]),
        [
            "angle_deg",
            "attack_deg",
            "attack_margin_down_deg",
            "attack_margin_up_deg",
            "first_failure",
            "landing_theta_deg",
            "p_failed",
            "p_valid",
            "pitch_rate_dps",
            "range_m",
            "score_m"
        ]
    );
    assert_eq!(keys(&v["rules"]["model"]), ["conforms", "rule_set", "violations"]);
    assert_eq!(v["rows"][1]["speed_mps"], 30.0);
}

#[test]
fn evaluate_flags_are_checked() {
    fails(&["evaluate", "--model", "apollo-men-800", "--against", "nothing-here"], "nothing-here");
    fails_usage(
        &["evaluate", "--model", "apollo-men-800", "--against", "apollo-men-800", "--speeds", "24:32"],
        "expected FROM:TO:N",
    );
    fails_usage(
        &["evaluate", "--model", "apollo-men-800", "--against", "apollo-men-800", "--speeds", "24:60:3"],
        "outside the limits",
    );
    fails_usage(
        &["evaluate", "--model", "apollo-men-800", "--against", "apollo-men-800", "--speeds", "30:24:3"],
        "FROM must be below TO",
    );
    fails(&["evaluate", "--model", "apollo-men-800", "--against", "apollo-men-800", "--height", "9"], "--height");
    fails_usage(
        &["evaluate", "--model", "apollo-men-800", "--against", "apollo-men-800", "--format", "md"],
        "give --out-dir DIR",
    );
    fails_usage(
        &[
            "evaluate",
            "--model",
            "apollo-men-800",
            "--against",
            "apollo-men-800",
            "--out-dir",
            concat!(env!("CARGO_TARGET_TMPDIR"), "/javelin-never-written"),
        ],
        "--out-dir applies to --format html, md and pdf",
    );
}

/// Every VN's row found together (the optima stepped together, the attack margins' bisections a batch a
/// round) is the row [`evaluate::at_speed`] finds alone.
#[test]
fn the_rows_found_together_are_the_rows_found_one_by_one() {
    let env = Environment::default();
    for name in ["old-rules-men-800", "women-600"] {
        let m = catalog::find(name).unwrap();
        let vns = [18.0, 24.0, 28.0, 32.0];
        let together = evaluate::at_speeds(&*m, &vns, 1.8, &env);
        for (vn, t) in vns.iter().zip(together) {
            let (a, t) = (evaluate::at_speed(&*m, *vn, 1.8, &env).unwrap(), t.unwrap());
            assert!((a.range_m - t.range_m).abs() < 1e-6, "{name} at {vn}");
            assert!((a.angle_deg - t.angle_deg).abs() < 1e-3 && (a.attack_deg - t.attack_deg).abs() < 1e-3);
            for (x, y) in
                [(a.attack_margin_down_deg, t.attack_margin_down_deg), (a.attack_margin_up_deg, t.attack_margin_up_deg)]
            {
                match (x, y) {
                    (Some(x), Some(y)) => assert!((x - y).abs() <= evaluate::MARGIN_TOLERANCE_DEG, "{name} at {vn}"),
                    (x, y) => assert_eq!(x, y, "{name} at {vn}"),
                }
            }
            assert!((a.score_m - t.score_m).abs() < 1e-3 && (a.p_valid - t.p_valid).abs() < 1e-3, "{name} at {vn}");
        }
    }
}

/// The attack margins found together are each margin found alone, one direction or both, from releases
/// that land tail first already (margin 0), that stay tip first to the limit (none) and in between.
#[test]
fn attack_margins_found_together_are_each_found_alone() {
    let env = Environment::default();
    let m = catalog::find("old-rules-men-800").unwrap();
    // Thrown steeply at 20 m/s with 15 deg of attack it lands tail first already.
    let flat = javelin::flight::Release { speed_mps: 20.0, angle_deg: 60.0, attack_deg: 15.0, ..Default::default() };
    let mut tasks = vec![(flat, -1.0), (flat, 1.0)];
    for attack in [-20.0, -6.0, 0.0, 4.0, 12.0, 30.0] {
        for vn in [20.0, 28.0] {
            for direction in [-1.0, 1.0] {
                let r = javelin::flight::Release { speed_mps: vn, attack_deg: attack, ..Default::default() };
                tasks.push((r, direction));
            }
        }
    }
    let together = evaluate::attack_margins(&*m, &tasks, &env);
    let alone: Vec<Option<f64>> = tasks.iter().map(|(r, d)| evaluate::attack_margin(&*m, r, &env, *d)).collect();
    assert_eq!(together, alone);
    // Each margin found is a tail-first landing.
    for ((r, d), margin) in tasks.iter().zip(&together) {
        if let Some(margin) = margin {
            let at = javelin::flight::Release { attack_deg: r.attack_deg + d * margin, ..*r };
            assert_eq!(optimise::range_of(&*m, &at, &env).map(|x| x.1), Some(javelin::flight::End::Tail), "{r:?} {d}");
        }
    }
    assert!(together.contains(&Some(0.0)) && together.contains(&None), "{together:?}");
    assert!(together.iter().any(|m| m.is_some_and(|m| m > 0.0)), "{together:?}");
}
