//! Measured throws (docs/throws.md): the file's checks, the comparison, and the fit of lift and drag
//! against distances flown with known factors.

use crate::common::{fails, run_javelin};
use javelin::aero::{AeroModel, Scaled};
use javelin::catalog::{self, Model};
use javelin::flight::{Environment, Release, Settings, simulate};
use javelin::throws::{self, BadRow, BadRowKind, DateProblem, Javelins, ReadOptions};

const HEADER: &str = "athlete,javelin,release_speed_mps,angle_deg,attack_deg,pitch_rate_dps,height_m,wind_mps,\
    behind_line_m,distance_m,landing";

/// Releases of three made-up throwers, varied in angle and attack so that lift and drag act differently.
fn releases() -> Vec<(&'static str, Release)> {
    let mut out = Vec::new();
    for (i, (who, vk, psi, k, q)) in [
        ("A", 28.0, 30.0, -2.0, 0.0),
        ("A", 28.4, 34.0, 2.0, 5.0),
        ("A", 27.6, 38.0, 6.0, -5.0),
        ("A", 28.1, 42.0, 0.0, 10.0),
        ("B", 25.0, 28.0, 4.0, 0.0),
        ("B", 25.5, 33.0, 8.0, 0.0),
        ("B", 24.6, 36.0, -4.0, 20.0),
        ("B", 25.2, 40.0, 3.0, -10.0),
    ]
    .into_iter()
    .enumerate()
    {
        out.push((
            who,
            Release {
                speed_mps: vk,
                speed_kind: javelin::flight::SpeedKind::AtRelease,
                angle_deg: psi,
                attack_deg: k,
                pitch_rate_dps: q,
                height_m: 1.75 + 0.02 * i as f64,
                wind_mps: if i % 3 == 0 { 1.5 } else { -0.5 },
            },
        ));
    }
    out
}

/// A throws file whose distances were flown by the program with CL and CD scaled by `lift` and `drag`.
fn flown_file(model: &dyn AeroModel, lift: f64, drag: f64) -> String {
    let scaled = Scaled { inner: model, lift, drag };
    let mut text = format!("{HEADER}\n");
    for (who, r) in releases() {
        let f = simulate(&scaled, &r, &Environment::default(), &Settings::summary_only()).unwrap();
        let behind = 0.8;
        text += &format!(
            "{who},apollo-men-800,{:?},{:?},{:?},{:?},{:?},{:?},{behind},{:?},{}\n",
            r.speed_mps,
            r.angle_deg,
            r.attack_deg,
            r.pitch_rate_dps,
            r.height_m,
            r.wind_mps,
            f.summary.range_m - behind,
            f.summary.first_contact.as_str()
        );
    }
    text
}

fn find(name: &str) -> Result<Model, catalog::ModelError> {
    catalog::find(name)
}

fn analyse(text: &str) -> throws::Report {
    let t = throws::parse(text, "t.csv", &ReadOptions::default()).unwrap();
    let j = Javelins::resolve(&t.throws, "apollo-men-800", "t.csv", &find).unwrap();
    throws::analyse(&t.throws, &j, "apollo-men-800", "t.csv", throws::BadRows::Refuse, &|_| {}).unwrap()
}

#[test]
fn the_fit_gives_back_the_factors_the_distances_were_flown_with() {
    let model = catalog::find("apollo-men-800").unwrap();
    for (lift, drag) in [(1.1, 0.9), (0.85, 1.2), (1.0, 1.0)] {
        let report = analyse(&flown_file(&*model, lift, drag));
        let fit = report.models[0].fit.expect("a fit with 8 throws");
        assert!((fit.lift_factor - lift).abs() < 1e-3, "lift {} for {lift}", fit.lift_factor);
        assert!((fit.drag_factor - drag).abs() < 1e-3, "drag {} for {drag}", fit.drag_factor);
        assert!(fit.rms_after_m < 1e-3, "rms after {}", fit.rms_after_m);
        // Noise-free distances: the standard errors are tiny, and the residuals before the fit are not zero
        // unless the factors are 1.
        assert!(fit.lift_factor_se < 1e-3 && fit.drag_factor_se < 1e-3);
        if lift != 1.0 {
            assert!(report.models[0].residual_rms_m > 0.1);
        } else {
            assert!(report.models[0].residual_rms_m < 1e-6);
        }
    }
}

#[test]
fn each_throw_is_compared_and_each_athlete_summed_up() {
    let model = catalog::find("apollo-men-800").unwrap();
    let report = analyse(&flown_file(&*model, 1.0, 1.0));
    assert_eq!(report.throws.len(), 8);
    for t in &report.throws {
        assert!(t.residual_m.abs() < 1e-6, "line {}: residual {}", t.line, t.residual_m);
        assert_eq!(Some(t.first_contact), t.landing_recorded);
    }
    assert_eq!(report.athletes.len(), 2);
    let a = &report.athletes[0];
    assert_eq!((a.athlete.as_str(), a.throws), ("A", 4));
    // VN of each throw by the inverted speed/angle relation; the mean of four.
    let own: Vec<Release> = releases().into_iter().filter(|(w, _)| *w == "A").map(|(_, r)| r).collect();
    let vns: Vec<f64> = own.iter().map(|r| throws::nominal_speed(r.speed_mps, r.angle_deg)).collect();
    assert!((a.vn_mean_mps - vns.iter().sum::<f64>() / 4.0).abs() < 1e-12);
    assert_eq!(a.vn_max_mps, vns.iter().copied().fold(f64::MIN, f64::max));
    let angles: Vec<f64> = own.iter().map(|r| r.angle_deg).collect();
    let mean = angles.iter().sum::<f64>() / 4.0;
    let sd = (angles.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 3.0).sqrt();
    assert!((a.mean.angle_deg - mean).abs() < 1e-12 && (a.sd.angle_deg - sd).abs() < 1e-12);
    // The optimum is the optimiser's for VN mean, the mean height, no wind.
    let base = Release {
        speed_mps: a.vn_mean_mps,
        speed_kind: javelin::flight::SpeedKind::Nominal,
        angle_deg: a.mean.angle_deg,
        attack_deg: a.mean.attack_deg,
        pitch_rate_dps: a.mean.pitch_rate_dps,
        height_m: a.mean.height_m,
        wind_mps: 0.0,
    };
    let o = javelin::optimise::optimise(&*model, &base, &Environment::default(), &Default::default()).unwrap();
    let got = a.optimum.unwrap();
    assert!((got.range_m - o.optimum.range_m).abs() < 1e-9);
    assert!((a.gain_over_mean_m.unwrap() - o.gain_m).abs() < 1e-9);
    let change = a.best_single_change.unwrap();
    assert!(["angle", "attack", "pitch-rate"].contains(&change.var.key()));
    assert!((change.by.abs() - a.sd.get(change.var)).abs() < 1e-12);
}

fn bad(text: &str) -> String {
    throws::parse(text, "t.csv", &ReadOptions::default()).unwrap_err().to_string()
}

fn row(fields: &str) -> String {
    format!("{HEADER}\n{fields}\n")
}

const GOOD: &str = "A,apollo-men-800,28,35,0,0,1.8,0,0.5,80,tip";

/// The bad rows of a refused file.
fn bad_rows(text: &str) -> Vec<BadRow> {
    throws::parse(text, "t.csv", &ReadOptions::default()).unwrap_err().0.rows
}

/// One class of bad row: the file `text` is refused with a row at `line`, blamed on `column`, of the kind
/// `kind` matches.
fn check_bad(text: &str, line: usize, column: Option<&str>, kind: fn(&BadRowKind) -> bool) {
    let rows = bad_rows(text);
    assert!(
        rows.iter().any(|b| b.line == line && b.column.as_deref() == column && kind(&b.kind) && b.file == "t.csv"),
        "{text:?}\n gave: {rows:#?}\n expected line {line}, column {column:?}"
    );
}

#[test]
fn each_class_of_bad_row_is_named_with_line_and_column() {
    use BadRowKind as K;
    use javelin::inputs::Var;
    check_bad(
        &row("A,apollo-men-800,abc,35,0,0,1.8,0,0.5,80,tip"),
        2,
        Some("release_speed_mps"),
        |k| matches!(k, K::NotANumber(t) if t == "abc"),
    );
    check_bad(&row("A,apollo-men-800,28,35,0,0,,0,0.5,80,tip"), 2, Some("height_m"), |k| matches!(k, K::NumberMissing));
    check_bad(
        &row("A,apollo-men-800,28,95,0,0,1.8,0,0.5,80,tip"),
        2,
        Some("angle_deg"),
        |k| matches!(k, K::Refused(p) if p.var == Var::Angle && p.value == 95.0),
    );
    check_bad(
        &row("A,apollo-men-800,60,35,0,0,1.8,0,0.5,80,tip"),
        2,
        Some("release_speed_mps"),
        |k| matches!(k, K::SpeedRefused(p) if p.value == 60.0),
    );
    check_bad(
        &row("A,apollo-men-800,28,35,0,2000,1.8,0,0.5,80,tip"),
        2,
        Some("pitch_rate_dps"),
        |k| matches!(k, K::Refused(p) if p.var == Var::PitchRate),
    );
    check_bad(
        &row("A,apollo-men-800,28,35,0,0,1.8,45,0.5,80,tip"),
        2,
        Some("wind_mps"),
        |k| matches!(k, K::Refused(p) if p.var == Var::Wind),
    );
    check_bad(&row("A,apollo-men-800,28,35,0,0,1.8,0,-1,80,tip"), 2, Some("behind_line_m"), |k| {
        matches!(k, K::Outside { value_m: -1.0, range: "0 to 10 m" })
    });
    check_bad(&row("A,apollo-men-800,28,35,0,0,1.8,0,0.5,0,tip"), 2, Some("distance_m"), |k| {
        matches!(k, K::Outside { value_m: 0.0, .. })
    });
    check_bad(
        &row("A,apollo-men-800,28,35,0,0,1.8,0,0.5,80,flat"),
        2,
        Some("landing"),
        |k| matches!(k, K::NotALanding(t) if t == "flat"),
    );
    check_bad(
        &row("A,apollo-men-800,28,35,0,0,1.8,0,0.5,NaN,tip"),
        2,
        Some("distance_m"),
        |k| matches!(k, K::NotFinite(t) if t == "NaN"),
    );
    check_bad(
        &row("A,apollo-men-800,28,35,0,0,1.8,0,0.5,\"80,5\",tip"),
        2,
        Some("distance_m"),
        |k| matches!(k, K::DecimalComma(t) if t == "80,5"),
    );
    check_bad(&row("A,apollo-men-800,28,35,0,0,1.8,0,0.5,80,5,tip"), 2, None, |k| {
        matches!(k, K::FieldCount { found: 12, expected: 11, decimal_commas: true })
    });
    check_bad(
        &format!("{HEADER}\n{GOOD}\n\n# a note\nB,apollo-men-800,28,35,0,0,x,0,0.5,80,tip\n"),
        5,
        Some("height_m"),
        |k| matches!(k, K::NotANumber(_)),
    );
    check_bad(
        &format!("{HEADER},colour\n{GOOD},red\n"),
        1,
        Some("colour"),
        |k| matches!(k, K::UnknownColumn(c) if c == "colour"),
    );
    check_bad("athlete,release_speed_mps,angle_deg,height_m\nA,28,35,1.8\n", 1, Some("distance_m"), |k| {
        matches!(k, K::ColumnMissing)
    });
    check_bad("release_speed_mps,angle_deg,height_m,distance_m\n28,35,1.8,80\n", 1, Some("attack_deg"), |k| {
        matches!(k, K::NoAttackColumn)
    });
    check_bad(
        "release_speed_mps,angle_deg,attack_deg,attitude_deg,height_m,distance_m\n28,35,2,38,1.8,80\n",
        2,
        Some("attitude_deg"),
        |k| matches!(k, K::AttackDisagrees { attitude_deg: 38.0, angle_deg: 35.0, attack_deg: 2.0 }),
    );
    check_bad(
        "athlete,date,release_speed_mps,angle_deg,attack_deg,height_m,distance_m\nA,14/12/2026,28,35,0,1.8,80\n",
        2,
        Some("date"),
        |k| matches!(k, K::NotADate { why: DateProblem::Shape, .. }),
    );
    check_bad(
        "athlete,date,release_speed_mps,angle_deg,attack_deg,height_m,distance_m\nA,2026-13-01,28,35,0,1.8,80\n",
        2,
        Some("date"),
        |k| matches!(k, K::NotADate { why: DateProblem::Month(13), .. }),
    );
    check_bad(&row("A\u{202e}B,apollo-men-800,28,35,0,0,1.8,0,0.5,80,tip"), 2, Some("athlete"), |k| {
        *k == K::Text(javelin::aero::TextProblem::Bidi('\u{202e}'))
    });
    check_bad("athlete;release_speed_mps;angle_deg\nA;28;35\n", 1, None, |k| matches!(k, K::HeaderSemicolons(_)));
    check_bad("", 1, None, |k| matches!(k, K::Empty));
    check_bad(&format!("{HEADER}\n"), 1, None, |k| matches!(k, K::NothingToFly { every_row_bad: false }));
    check_bad(&format!("{HEADER}\n# only a comment\n\n"), 1, None, |k| {
        matches!(k, K::NothingToFly { every_row_bad: false })
    });
    // The words of one, as docs/throws.md shows them.
    let e = bad(&row("A,apollo-men-800,abc,35,0,0,1.8,0,0.5,80,tip"));
    assert_eq!(e, "t.csv:2: column release_speed_mps: 'abc' is not a number");
}

/// A measured release speed out of range is called the release speed VK(0), which the column holds, never
/// the nominal speed VN (issue 38), at both ends and on the command line too.
#[test]
fn a_release_speed_out_of_range_is_called_vk0_not_vn() {
    for (speed, says) in [
        ("60", "t.csv:2: column release_speed_mps: the release speed VK(0) = 60 m/s is outside the limits"),
        ("0", "t.csv:2: column release_speed_mps: the release speed VK(0) = 0 m/s is outside the limits"),
        ("-3", "the release speed VK(0) = -3 m/s is outside the limits: it must be above 0 and at most 50 m/s"),
    ] {
        let e = bad(&row(&format!("A,apollo-men-800,{speed},35,0,0,1.8,0,0.5,80,tip")));
        assert!(e.contains(says), "speed {speed} gave: {e}\n expected: {says}");
        assert!(!e.contains("VN") && !e.contains("Nominal"), "speed {speed} gave: {e}");
    }
}

/// A date is checked against the calendar (issue 38): months of 30 days, February's 28 or 29 by the
/// Gregorian leap years (every fourth year, but not a century unless it divides by 400); the refusal names
/// the line and the column.
#[test]
fn a_date_not_on_the_calendar_is_refused_with_its_line() {
    let file = |date: &str| {
        format!(
            "athlete,date,release_speed_mps,angle_deg,attack_deg,height_m,distance_m\n\
                A,2026-06-01,28,35,0,1.8,80\nA,{date},28,35,0,1.8,80\n"
        )
    };
    let opts = ReadOptions::default();
    for good in ["2026-01-31", "2026-02-28", "2024-02-29", "2000-02-29", "2026-04-30", "2026-12-31", "1987-07-01"] {
        let read = throws::parse(&file(good), "t.csv", &opts);
        assert!(read.is_ok(), "{good} was refused: {}", read.unwrap_err());
        assert_eq!(read.unwrap().throws[1].date.as_deref(), Some(good));
    }
    let day = |year, month, days| DateProblem::Day { year, month, days };
    for (date, why) in [
        ("2026-02-31", day(2026, 2, 28)),
        ("2026-02-29", day(2026, 2, 28)),
        ("1900-02-29", day(1900, 2, 28)),
        ("2024-02-30", day(2024, 2, 29)),
        ("2026-04-31", day(2026, 4, 30)),
        ("2026-09-31", day(2026, 9, 30)),
        ("2026-01-32", day(2026, 1, 31)),
        ("2026-01-00", day(2026, 1, 31)),
        ("2026-00-10", DateProblem::Month(0)),
        ("2026-13-01", DateProblem::Month(13)),
        ("2026-2-3", DateProblem::Shape),
        ("31.01.2026", DateProblem::Shape),
    ] {
        let rows = bad_rows(&file(date));
        assert_eq!(rows.len(), 1, "{date}: only the bad row is blamed: {rows:?}");
        let b = &rows[0];
        assert!((b.line, b.column.as_deref()) == (3, Some("date")), "{date}: {b}");
        assert!(matches!(&b.kind, BadRowKind::NotADate { text, why: w } if text == date && *w == why), "{date}: {b:?}");
    }
    // The words, which name the month and its days.
    let e = bad(&file("2026-02-31"));
    assert_eq!(e, "t.csv:3: column date: '2026-02-31' is not a date: February 2026 has days 01 to 28");
    assert!(bad(&file("2026-00-10")).ends_with("there is no month 0 (expected 01 to 12)"));
    assert!(bad(&file("31.01.2026")).ends_with("expected one written YYYY-MM-DD"));
}

#[test]
fn every_bad_row_is_reported_at_once_and_skip_bad_keeps_the_good_ones() {
    let text = format!(
        "{HEADER}\n{GOOD}\nA,apollo-men-800,x,35,0,0,1.8,0,0.5,80,tip\n{GOOD}\n\
            A,apollo-men-800,28,35,0,0,1.8,0,0.5,80,bad\n"
    );
    let e = bad_rows(&text);
    let places: Vec<_> = e.iter().map(|b| (b.line, b.column.as_deref())).collect();
    assert_eq!(places, [(3, Some("release_speed_mps")), (5, Some("landing"))], "{e:?}");
    let opts = ReadOptions { skip_bad: true, ..ReadOptions::default() };
    let t = throws::parse(&text, "t.csv", &opts).unwrap();
    assert_eq!(t.throws.iter().map(|t| t.line).collect::<Vec<_>>(), vec![2, 4]);
    assert_eq!(t.skipped.rows.iter().map(|b| b.line).collect::<Vec<_>>(), vec![3, 5]);
}

#[test]
fn bom_crlf_attitude_semicolons_and_decimal_commas_are_read() {
    let plain = throws::parse(&row(GOOD), "t.csv", &ReadOptions::default()).unwrap().throws;
    let bom_crlf = format!("\u{feff}{HEADER}\r\n{GOOD}\r\n");
    assert_eq!(throws::parse(&bom_crlf, "t.csv", &ReadOptions::default()).unwrap().throws, plain);
    let attitude = "athlete,javelin,release_speed_mps,angle_deg,attitude_deg,pitch_rate_dps,height_m,wind_mps,\
        behind_line_m,distance_m,landing\nA,apollo-men-800,28,35,35,0,1.8,0,0.5,80,tip\n";
    assert_eq!(throws::parse(attitude, "t.csv", &ReadOptions::default()).unwrap().throws, plain);
    let semi = format!("{}\n{}\n", HEADER.replace(',', ";"), "A;apollo-men-800;28,0;35;0;0;1,8;0;0,5;80;tip");
    let opts = ReadOptions { delimiter: b';', decimal_comma: true, skip_bad: false };
    assert_eq!(throws::parse(&semi, "t.csv", &opts).unwrap().throws, plain);
}

#[test]
fn a_javelin_that_does_not_exist_is_named_at_its_line() {
    let text = format!("{HEADER}\n{GOOD}\nA,no-such-javelin,28,35,0,0,1.8,0,0.5,80,tip\n");
    let t = throws::parse(&text, "t.csv", &ReadOptions::default()).unwrap();
    let e = Javelins::resolve(&t.throws, "apollo-men-800", "t.csv", &find).err().unwrap();
    let b = &e.0.rows[0];
    assert!((b.line, b.column.as_deref()) == (3, Some("javelin")), "{b:?}");
    assert!(matches!(&b.kind, BadRowKind::Javelin { why, named: true } if why.contains("no-such-javelin")), "{b:?}");
}

#[test]
fn a_throw_below_the_ground_is_a_bad_row() {
    // A javelin pointing steeply down from 0.3 m: the tip is under the ground at release.
    let text = row("A,apollo-men-800,28,-10,-50,0,0.3,0,0.5,80,tip");
    let t = throws::parse(&text, "t.csv", &ReadOptions::default()).unwrap();
    let j = Javelins::resolve(&t.throws, "apollo-men-800", "t.csv", &find).unwrap();
    let e = throws::analyse(&t.throws, &j, "apollo-men-800", "t.csv", throws::BadRows::Refuse, &|_| {})
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("t.csv:2: column height_m: cannot be thrown"), "{e}");
}

#[test]
fn fewer_than_three_throws_give_no_fit_and_say_why() {
    let report = analyse(&format!("{HEADER}\n{GOOD}\n{GOOD}\n"));
    assert!(report.models[0].fit.is_none());
    assert!(report.models[0].note.as_deref().unwrap().contains("needs 3 or more"));
    // One throw: the standard deviations are 0 and there is no single change to suggest.
    let one = analyse(&row(GOOD));
    assert_eq!(one.athletes[0].sd.angle_deg, 0.0);
    assert!(one.athletes[0].best_single_change.is_none());
}

#[test]
fn the_command_gives_the_json_keys_of_docs_json_md_and_a_corrected_table_that_flies() {
    let dir = crate::common::tmp().join(format!("javelin-throws-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let model = catalog::find("apollo-men-800").unwrap();
    let file = dir.join("t.csv");
    std::fs::write(&file, flown_file(&*model, 1.05, 0.95)).unwrap();
    let out = dir.join("corrected.toml");
    let o = run_javelin(
        &["throws", file.to_str().unwrap(), "--format", "json", "--write-corrected", out.to_str().unwrap()],
        60,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let keys = |v: &serde_json::Value| -> Vec<String> {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(keys(&v), ["athletes", "meta", "models", "throws"]);
    assert_eq!(
        keys(&v["throws"][0]),
        ["athlete", "first_contact", "javelin", "landing_recorded", "line", "measured_m", "residual_m", "simulated_m"]
    );
    assert_eq!(
        keys(&v["athletes"][0]),
        [
            "athlete",
            "best_single_change",
            "gain_over_mean_m",
            "mean",
            "optimum",
            "sd",
            "throws",
            "vn_max_mps",
            "vn_mean_mps"
        ]
    );
    assert_eq!(keys(&v["athletes"][0]["sd"]), ["angle_deg", "attack_deg", "height_m", "pitch_rate_dps", "speed_mps"]);
    assert_eq!(keys(&v["athletes"][0]["optimum"]), ["angle_deg", "attack_deg", "pitch_rate_dps", "range_m"]);
    assert_eq!(keys(&v["athletes"][0]["best_single_change"]), ["by", "gain_m", "var"]);
    assert_eq!(
        keys(&v["models"][0]["fit"]),
        ["drag_factor", "drag_factor_se", "lift_factor", "lift_factor_se", "rms_after_m"]
    );
    // The corrected javelin flies the throws' releases to the measured distances.
    let corrected = catalog::load_path(&out).unwrap();
    assert!(corrected.javelin().name.ends_with("(corrected)"));
    let scaled = Scaled { inner: &*model, lift: 1.05, drag: 0.95 };
    for (_, r) in releases() {
        let a = simulate(&*corrected, &r, &Environment::default(), &Settings::summary_only()).unwrap();
        let b = simulate(&scaled, &r, &Environment::default(), &Settings::summary_only()).unwrap();
        assert!((a.summary.range_m - b.summary.range_m).abs() < 0.01);
    }
    // Never overwritten.
    fails(
        &["throws", file.to_str().unwrap(), "--write-corrected", out.to_str().unwrap()],
        "exists already; it is not overwritten",
    );
    // The bundled example file reads and fits.
    let o = run_javelin(&["throws", "examples/throws/workshop.csv"], 60);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("model check  lift_factor"), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_files_on_the_command_line_say_where() {
    let dir = crate::common::tmp().join(format!("javelin-throws-bad-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.csv");
    std::fs::write(&file, format!("{HEADER}\n{GOOD}\nA,apollo-men-800,28,35,0,0,1.8,0,0.5,80,sideways\n")).unwrap();
    let f = file.to_str().unwrap();
    fails(&["throws", f], "bad.csv:3: column landing: 'sideways' is not a landing");
    let o = run_javelin(&["throws", f, "--skip-bad"], 60);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("1 bad row(s) skipped"));
    fails(&["throws", f, "--skip-bad", "--athlete", "Nobody"], "no throws by 'Nobody'; the athletes are A");
    fails(&["throws", dir.join("missing.csv").to_str().unwrap()], "missing.csv");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_file_of_more_throws_than_can_be_flown_at_once_is_refused() {
    let mut text = String::from("release_speed_mps,angle_deg,attack_deg,height_m,distance_m\n");
    for _ in 0..=throws::MAX_THROWS {
        text += "28,35,0,1.8,80\n";
    }
    let e = bad_rows(&text);
    assert!(matches!(e[..], [BadRow { line: 1, kind: BadRowKind::TooManyThrows(100_001), .. }]), "{e:?}");
}

/// `n` throws of the eight releases above (cycled, each a little faster than the last time round), flown
/// with CL x `lift` and CD x `drag`, the tape adding up to `noise_m` of deterministic noise.
fn many_throws(model: &dyn AeroModel, n: usize, lift: f64, drag: f64, noise_m: f64) -> String {
    let scaled = Scaled { inner: model, lift, drag };
    let base = releases();
    let rel: Vec<Release> = (0..n)
        .map(|i| {
            let (_, r) = base[i % base.len()];
            Release { speed_mps: r.speed_mps + 0.01 * (i / base.len()) as f64 % 1.5, ..r }
        })
        .collect();
    let flown = javelin::batch::fly_many_par(&scaled, &rel, &Environment::default(), &Settings::summary_only());
    let mut text = format!("{HEADER}\n");
    for (i, (r, l)) in rel.iter().zip(flown).enumerate() {
        let d = l.unwrap().range_m - 0.8 + noise_m * (i as f64 * 12.9898).sin();
        let (v, a, k, q, z, w) = (r.speed_mps, r.angle_deg, r.attack_deg, r.pitch_rate_dps, r.height_m, r.wind_mps);
        text += &format!("T{},apollo-men-800,{v:?},{a:?},{k:?},{q:?},{z:?},{w:?},0.8,{d:?},\n", i % 7);
    }
    text
}

/// More throws than the fit's first sample: the search on the sample, then on all of them, gives back the
/// factors the distances were flown with, within two standard errors of the noise.
#[test]
fn a_fit_of_many_throws_gives_back_the_factors_within_two_standard_errors() {
    let model = catalog::find("apollo-men-800").unwrap();
    let n = 2 * throws::FIT_SAMPLE + 500;
    let report = analyse(&many_throws(&*model, n, 1.05, 0.93, 0.5));
    let fit = report.models[0].fit.expect("a fit");
    assert!((fit.lift_factor - 1.05).abs() < 2.0 * fit.lift_factor_se.max(1e-4), "{fit:?}");
    assert!((fit.drag_factor - 0.93).abs() < 2.0 * fit.drag_factor_se.max(1e-4), "{fit:?}");
    assert!((fit.rms_after_m - 0.5 / 2f64.sqrt()).abs() < 0.05, "the noise's RMS is left: {fit:?}");
    // Fewer than twenty passes of every throw, the sample's search and the athletes' optima included (the
    // search on all the throws from the start took some forty).
    assert!(report.flights < 20 * n, "{} flights for {n} throws", report.flights);
}

/// A fit whose best factors are at the edge of the search is no fit, and says so.
#[test]
fn a_fit_stopped_at_its_limit_says_so() {
    let model = catalog::find("apollo-men-800").unwrap();
    let text = flown_file(&*model, 1.0, 1.0);
    // Every distance a tenth of what the release gives: more drag than the search allows.
    let tripled: String = text
        .lines()
        .map(|l| {
            let mut f: Vec<String> = l.split(',').map(str::to_string).collect();
            if let Ok(d) = f[9].parse::<f64>() {
                f[9] = format!("{}", 0.1 * d);
            }
            f.join(",") + "\n"
        })
        .collect();
    let report = analyse(&tripled);
    assert!(report.models[0].fit.is_none(), "{:?}", report.models[0].fit);
    let note = report.models[0].note.clone().unwrap();
    assert!(note.contains("stopped at its limit"), "{note}");
}

/// A line without quotes is split the same as the CSV reader splits it.
#[test]
fn lines_with_and_without_quotes_read_the_same() {
    let model = catalog::find("apollo-men-800").unwrap();
    let plain = flown_file(&*model, 1.0, 1.0);
    let quoted: String = plain
        .lines()
        .enumerate()
        .map(
            |(i, l)| {
                if i == 0 { format!("{l}\n") } else { format!("\"{}\", {}\n", &l[..1], &l[2..].replace(',', " , ")) }
            },
        )
        .collect();
    let (a, b) = (analyse(&plain), analyse(&quoted));
    assert_eq!(a.throws.len(), b.throws.len());
    for (x, y) in a.throws.iter().zip(&b.throws) {
        assert_eq!((x.measured_m, x.simulated_m, &x.athlete), (y.measured_m, y.simulated_m, &y.athlete));
    }
}

/// A quote opened and not closed is named with its column, not counted as missing fields; `--model` beside
/// rows that name their javelins says which is flown.
#[test]
fn a_half_quoted_field_and_an_unused_model_are_said() {
    let dir = crate::common::tmp().join(format!("javelin-halfq-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("half.csv");
    std::fs::write(
        &f,
        "athlete,release_speed_mps,angle_deg,attack_deg,pitch_rate_dps,height_m,distance_m\nA,\"28.0,35,0,0,1.8,80\n",
    )
    .unwrap();
    crate::common::fails(
        &["throws", f.to_str().unwrap()],
        "half.csv:2: column release_speed_mps: a quote (\") opens this field",
    );
    let workshop = format!("{}/examples/throws/workshop.csv", env!("CARGO_MANIFEST_DIR"));
    let o = crate::common::run_javelin(&["throws", &workshop, "--model", "aerodyne-ladies-600"], 60);
    assert!(o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("every row names its javelin; --model aerodyne-ladies-600 is not flown"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The screens' reading of a throws file names the first 50 rows it skipped, then how many more: 120 bad rows
/// and one good give 51 notes.
#[test]
fn the_screens_notes_of_skipped_rows_are_bounded() {
    let mut text = String::from("athlete,release_speed_mps,angle_deg,attack_deg,pitch_rate_dps,height_m,distance_m\n");
    text += "A,28.0,35,0,0,1.8,80\n";
    for _ in 0..120 {
        text += "A,fast,35,0,0,1.8,80\n";
    }
    let l = javelin::throws::Loaded::from_text(&text, "many.csv", "apollo-men-800", &javelin::catalog::find).unwrap();
    assert_eq!(l.notes.len(), javelin::throws::MAX_ROWS_SHOWN + 1);
    assert_eq!(l.notes.last().unwrap(), "and 70 more (the first 50 are shown)");
}

/// Every corrected javelin loads back: from a long throws path, of a javelin corrected already (again and
/// again), with its alpha values as the table had them; a fit that would give coefficients no javelin of
/// its size can have is refused with words and writes nothing.
#[test]
fn every_corrected_javelin_loads_back_or_is_refused_before_writing() {
    let dir = crate::common::tmp().join(format!("javelin-corrected-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let deep = dir.join("d".repeat(200));
    std::fs::create_dir_all(&deep).unwrap();
    let model = catalog::find("apollo-men-800").unwrap();
    let file = deep.join(format!("{}.csv", "x".repeat(200)));
    std::fs::write(&file, flown_file(&*model, 1.05, 0.95)).unwrap();
    let mut from = "apollo-men-800".to_string();
    for round in 1..=3 {
        let out = dir.join(format!("c{round}.toml"));
        let text = flown_file(&*model, 1.05, 0.95).replace(",apollo-men-800,", &format!(",{from},"));
        std::fs::write(&file, text).unwrap();
        let o = run_javelin(&["throws", file.to_str().unwrap(), "--write-corrected", out.to_str().unwrap()], 60);
        assert!(o.status.success(), "round {round}: {}", String::from_utf8_lossy(&o.stderr));
        let back = catalog::load_path(&out).unwrap();
        let want = if round == 1 { " (corrected)".to_string() } else { format!(" (corrected {round})") };
        assert_eq!(back.javelin().name, format!("Apollo 800 g new rules (men){want}"));
        let written = std::fs::read_to_string(&out).unwrap();
        assert!(written.contains("\n  [6.0, ") && !written.contains("000000000"), "{written}");
        assert!(written.contains(&format!("# throws file: {}", file.display())));
        from = out.to_str().unwrap().to_string();
    }
    // CD of 4 at 90 deg is possible for this javelin (at most 5), but not 1.5 times that.
    let men = std::fs::read_to_string("models/apollo-men-800.toml").unwrap();
    let draggy = men.replace("[ 90.0,  0.00000,  0.65000, -0.07944]", "[ 90.0,  0.00000,  4.00000, -0.07944]");
    assert_ne!(draggy, men);
    let draggy_path = dir.join("draggy.toml");
    std::fs::write(&draggy_path, &draggy).unwrap();
    let draggy_model = catalog::load_path(&draggy_path).unwrap();
    let text = flown_file(&*draggy_model, 1.0, 1.5).replace(",apollo-men-800,", ",draggy.toml,");
    std::fs::write(dir.join("draggy.csv"), text).unwrap();
    let out = dir.join("refused.toml");
    let o = run_javelin(
        &["throws", dir.join("draggy.csv").to_str().unwrap(), "--write-corrected", out.to_str().unwrap()],
        60,
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.code() == Some(1) && err.contains("at alpha 90 deg") && err.contains("nothing written"), "{err}");
    assert!(!err.contains("a bug"), "{err}");
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A file of many bad rows is read in bounded memory: the first 50 bad rows are kept, the rest counted,
/// whether the file is refused or its bad rows skipped.
#[test]
fn a_file_of_many_bad_rows_keeps_fifty_and_counts_the_rest() {
    let mut text = format!("{HEADER}\n");
    text += "Ann,apollo-men-800,28,35,2,0,1.8,0,0.5,80,tip\n";
    for _ in 0..300_000 {
        text += "Ann,apollo-men-800,fast,35,2,0,1.8,0,0.5,80,tip\n";
    }
    let skip = ReadOptions { skip_bad: true, ..ReadOptions::default() };
    let read = throws::parse(&text, "many.csv", &skip).unwrap();
    assert_eq!((read.throws.len(), read.skipped.rows.len(), read.skipped.more), (1, 50, 299_950));
    let refused = throws::parse(&text, "many.csv", &ReadOptions::default()).err().unwrap();
    assert_eq!((refused.0.rows.len(), refused.0.count()), (50, 300_000));
    let words = refused.to_string();
    assert_eq!(words.lines().count(), 51, "{}", &words[..200]);
    assert!(words.ends_with("and 299950 more problems (the first 50 are shown)"), "{}", &words[words.len() - 100..]);
}
