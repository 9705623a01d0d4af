//! Release variability (docs/variability.md) against known answers: Gauss-Hermite quadrature of single
//! flights, the normal probability beyond a flat-landing boundary found by bisection, the single flight for
//! a standard deviation of 0, the same numbers on 1 and 2 threads, and the robust optimum's score.

use crate::common::{fails, fails_usage, run_javelin};
use javelin::batch::Outcome;
use javelin::catalog;
use javelin::flight::{End, Environment, Release, Settings, simulate};
use javelin::inputs::{PerVar, Var};
use javelin::optimise::OptimiseOptions;
use javelin::spread::{self, Objective};

/// Nodes and weights of n-point Gauss-Hermite quadrature (weight exp(-x^2)), by Newton's method on the
/// orthonormal Hermite recurrence (Numerical Recipes' gauher).
fn gauss_hermite(n: usize) -> Vec<(f64, f64)> {
    let pim4 = std::f64::consts::PI.powf(-0.25);
    let nf = n as f64;
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    let mut z = 0.0;
    for i in 0..n.div_ceil(2) {
        z = match i {
            0 => (2.0 * nf + 1.0).sqrt() - 1.85575 * (2.0 * nf + 1.0).powf(-0.16667),
            1 => z - 1.14 * nf.powf(0.426) / z,
            2 => 1.86 * z - 0.86 * x[0],
            3 => 1.91 * z - 0.91 * x[1],
            _ => 2.0 * z - x[i - 2],
        };
        let mut pp = 0.0;
        for _ in 0..100 {
            let (mut p1, mut p2) = (pim4, 0.0);
            for j in 0..n {
                let p3 = p2;
                p2 = p1;
                let jf = j as f64;
                p1 = z * (2.0 / (jf + 1.0)).sqrt() * p2 - (jf / (jf + 1.0)).sqrt() * p3;
            }
            pp = (2.0 * nf).sqrt() * p2;
            let z1 = z;
            z = z1 - p1 / pp;
            if (z - z1).abs() <= 1e-14 {
                break;
            }
        }
        x[i] = z;
        x[n - 1 - i] = -z;
        w[i] = 2.0 / (pp * pp);
        w[n - 1 - i] = w[i];
    }
    x.into_iter().zip(w).collect()
}

/// E[f(Z)] for a standard normal Z.
fn expect(f: impl Fn(f64) -> f64, n: usize) -> f64 {
    let sqrt_pi = std::f64::consts::PI.sqrt();
    gauss_hermite(n).iter().map(|(x, w)| w * f(std::f64::consts::SQRT_2 * x)).sum::<f64>() / sqrt_pi
}

/// The standard normal distribution function (erfc by Numerical Recipes' Chebyshev fit, |error| < 1.2e-7).
fn phi(x: f64) -> f64 {
    let z = x.abs() / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.5 * z);
    let erfc = t
        * (-z * z - 1.26551223
            + t * (1.00002368
                + t * (0.37409196
                    + t * (0.09678418
                        + t * (-0.18628806
                            + t * (0.27886807
                                + t * (-1.13520398 + t * (1.48851587 + t * (-0.82215223 + t * 0.17087277)))))))))
            .exp();
    if x >= 0.0 { 1.0 - 0.5 * erfc } else { 0.5 * erfc }
}

#[test]
fn the_quadrature_and_the_normal_function_are_right() {
    assert!((expect(|z| z * z, 20) - 1.0).abs() < 1e-12);
    assert!((expect(|z| z.powi(4), 20) - 3.0).abs() < 1e-10);
    assert!((expect(|z| (0.5 * z).cos(), 20) - (-0.125f64).exp()).abs() < 1e-12);
    assert!((phi(0.75) - 0.773_372_647_623).abs() < 2e-7);
    assert!((phi(-1.96) - 0.024_997_895_148).abs() < 2e-7);
}

fn range(model: &dyn javelin::aero::AeroModel, r: &Release) -> (f64, End) {
    let f = simulate(model, r, &Environment::default(), &Settings::summary_only()).unwrap();
    (f.summary.range_m, f.summary.first_contact)
}

#[test]
fn one_standard_deviation_agrees_with_gauss_hermite_quadrature_of_single_flights() {
    let model = catalog::find("apollo-men-800").unwrap();
    for (var, sd, base) in [
        (Var::Angle, 3.0, Release::default()),
        (Var::Attack, 4.0, Release { attack_deg: 4.0, ..Release::default() }),
        (Var::Speed, 1.0, Release::default()),
    ] {
        let at = |z: f64| {
            let mut r = base;
            var.set(&mut r, var.get(&base) + sd * z);
            range(&*model, &r).0
        };
        let m1 = expect(at, 24);
        let m2 = expect(|z| at(z).powi(2), 24);
        let var_r = m2 - m1 * m1;
        let m4 = expect(|z| (at(z) - m1).powi(4), 24);
        let n = 10_000;
        let s = spread::spread(
            &*model,
            &base,
            &Environment::default(),
            spread::Draws { sd: &PerVar::from([(var, sd)]), n, seed: 3 },
            &|_, _| {},
        )
        .unwrap();
        let st = s.range_m.unwrap();
        let se_mean = (var_r / n as f64).sqrt();
        let se_sd = ((m4 - var_r * var_r) / n as f64).sqrt() / (2.0 * var_r.sqrt());
        assert!((st.mean - m1).abs() < 4.0 * se_mean, "{var}: mean {} against {m1} (se {se_mean})", st.mean);
        assert!(
            (st.sd - var_r.sqrt()).abs() < 4.0 * se_sd,
            "{var}: sd {} against {} (se {se_sd})",
            st.sd,
            var_r.sqrt()
        );
        assert_eq!(s.p_valid, 1.0, "{var}: every draw lands tip first here");
        assert!((s.score_m - st.mean).abs() < 1e-9);
    }
}

#[test]
fn near_the_flat_landing_boundary_p_valid_is_the_normal_probability_beyond_it() {
    // The pre-1986 javelin lands flat at low attack angles when released low (psi(0) 25 deg).
    let model = catalog::find("old-rules-men-800").unwrap();
    let base = Release { angle_deg: 25.0, ..Release::default() };
    let end_at = |a: f64| range(&*model, &Release { attack_deg: a, ..base }).1;
    let (mut lo, mut hi) = (-20.0, 5.0);
    assert_eq!((end_at(lo), end_at(hi)), (End::Tail, End::Tip));
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if end_at(mid) == End::Tail { lo = mid } else { hi = mid }
    }
    let boundary = 0.5 * (lo + hi);
    let sd = 2.0;
    let n = 10_000;
    for offset in [1.5, 0.0, -1.0] {
        let at = Release { attack_deg: boundary + offset, ..base };
        let s = spread::spread(
            &*model,
            &at,
            &Environment::default(),
            spread::Draws { sd: &PerVar::from([(Var::Attack, sd)]), n, seed: 11 },
            &|_, _| {},
        )
        .unwrap();
        let p = phi(offset / sd);
        let se = (p * (1.0 - p) / n as f64).sqrt();
        assert!((s.p_valid - p).abs() < 4.0 * se, "offset {offset}: P(valid) {} against {p} (se {se})", s.p_valid);
        // A flat landing scores nothing: the score is the tip-first ranges' sum over all draws.
        let tips: f64 = s.draws.iter().filter_map(|d| d.outcome.tip_first_m()).sum();
        assert!((s.score_m - tips / n as f64).abs() < 1e-9);
    }
}

#[test]
fn a_standard_deviation_of_zero_gives_the_single_flight() {
    let model = catalog::find("aerodyne-ladies-600").unwrap();
    let base = Release { speed_mps: 25.0, height_m: 1.7, ..Release::default() };
    let s = spread::spread(
        &*model,
        &base,
        &Environment::default(),
        spread::Draws { sd: &PerVar::from([(Var::Angle, 0.0), (Var::Attack, 0.0)]), n: 500, seed: 1 },
        &|_, _| {},
    )
    .unwrap();
    let (r, end) = range(&*model, &base);
    let st = s.range_m.unwrap();
    assert!((st.mean - r).abs() < 1e-6, "{} against {r}", st.mean);
    assert_eq!((st.sd, st.p05, st.p95), (0.0, st.mean, st.mean), "every draw is the same flight");
    assert_eq!(end, End::Tip);
    assert_eq!((s.p_valid, s.p_refused), (1.0, 0.0));
    assert!(s.draws.iter().all(|d| d.release == base));
}

#[test]
fn the_same_seed_gives_the_same_numbers_on_one_and_two_threads() {
    let model = catalog::find("apollo-men-800").unwrap();
    let run = |threads: usize, seed: u64| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            spread::spread(
                &*model,
                &Release::default(),
                &Environment::default(),
                spread::Draws { sd: &spread::DEFAULT_SD, n: 5000, seed },
                &|_, _| {},
            )
            .unwrap()
        })
    };
    let one = run(1, 42);
    assert_eq!(one, run(2, 42));
    assert_ne!(one.range_m, run(2, 43).range_m, "another seed, other draws");
}

#[test]
fn the_quintiles_of_the_tip_first_ranges_split_them_in_fifths() {
    let model = catalog::find("apollo-men-800").unwrap();
    let sd = &spread::DEFAULT_SD;
    let sp = spread::spread(
        &*model,
        &Release::default(),
        &Environment::default(),
        spread::Draws { sd, n: 2000, seed: 7 },
        &|_, _| {},
    )
    .unwrap();
    let tips: Vec<f64> = sp.draws.iter().filter_map(|d| d.outcome.tip_first_m()).collect();
    assert!(tips.len() > 1000, "{}", tips.len());
    for (k, cut) in sp.valid_quintiles_m.iter().enumerate() {
        // The share of tip-first ranges below the cut is k + 1 fifths, to one draw.
        let below = tips.iter().filter(|&&r| r < *cut).count() as f64 / tips.len() as f64;
        let want = (k + 1) as f64 / 5.0;
        assert!(
            (below - want).abs() <= 1.0 / tips.len() as f64 + 1e-12,
            "cut {k}: {below} of the draws below {cut}, not {want}"
        );
    }
}

#[test]
fn refused_draws_are_counted_not_flown() {
    // From 0.35 m with a wide scatter of attack, the draws inclined more than about 12 deg put the tail in
    // the ground at release (and below about -21 deg the tip): exactly those are refused.
    let model = catalog::find("apollo-men-800").unwrap();
    let j = model.javelin();
    let base = Release { height_m: 0.35, angle_deg: 5.0, attack_deg: -5.0, ..Release::default() };
    let s = spread::spread(
        &*model,
        &base,
        &Environment::default(),
        spread::Draws { sd: &PerVar::from([(Var::Attack, 6.0)]), n: 2000, seed: 1 },
        &|_, _| {},
    )
    .unwrap();
    let below = |r: &Release| {
        let th = (r.angle_deg + r.attack_deg).to_radians();
        r.height_m + j.cg_to_tip_m() * th.sin() <= 0.0 || r.height_m - j.cg_to_tail_m() * th.sin() <= 0.0
    };
    for d in &s.draws {
        assert_eq!(d.outcome == Outcome::Refused, below(&d.release), "{:?}", d.release);
    }
    let refused = s.draws.iter().filter(|d| d.outcome == Outcome::Refused).count();
    assert!(refused > 20, "{refused} refused");
    assert_eq!(s.p_refused, refused as f64 / 2000.0);
    assert!(s.p_valid + s.p_refused <= 1.0);
}

#[test]
fn the_robust_optimum_scores_at_least_the_nominal_under_new_draws() {
    let model = catalog::find("old-rules-men-800").unwrap();
    let env = Environment::default();
    let base = Release::default();
    let sd = spread::DEFAULT_SD;
    let r = spread::robust_optimum(
        &*model,
        &base,
        &env,
        &spread::RobustSearch { sd: &sd, n: 2000, seed: 1, objective: Objective::Score },
        &OptimiseOptions::default(),
    )
    .unwrap();
    assert!(r.robust.score_m >= r.nominal.score_m, "on its own draws");
    let at = |j: &spread::Judged| Release {
        angle_deg: j.angle_deg,
        attack_deg: j.attack_deg,
        pitch_rate_dps: j.pitch_rate_dps,
        ..base
    };
    let robust = spread::judge(&*model, &at(&r.robust), &env, &sd, 20_000, 977);
    let nominal = spread::judge(&*model, &at(&r.nominal), &env, &sd, 20_000, 977);
    assert!(robust.score_m >= nominal.score_m, "robust {} against nominal {}", robust.score_m, nominal.score_m);
    assert!(nominal.range_m >= robust.range_m - 1e-9, "the nominal optimum throws furthest without scatter");
}

#[test]
fn the_spread_command_gives_the_json_keys_of_docs_json_md() {
    let o = run_javelin(&["spread", "--sd", "angle=2", "--sd", "attack=3", "--n", "2000", "--format", "json"], 60);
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
            "first_failure",
            "meta",
            "n",
            "p10_m",
            "p_failed",
            "p_refused",
            "p_valid",
            "range_m",
            "score_m",
            "sd",
            "seed",
            "valid_range_m"
        ]
    );
    assert_eq!(keys(&v["range_m"]), ["mean", "p05", "p25", "p50", "p75", "p95", "sd"]);
    assert_eq!(v["sd"]["angle_deg"], 2.0);
    let o = run_javelin(&["optimise", "--robust", "--n", "300", "--format", "json"], 60);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in ["robust", "nominal"] {
        assert_eq!(
            keys(&v[k]),
            [
                "angle_deg",
                "attack_deg",
                "first_failure",
                "p10_m",
                "p_failed",
                "p_refused",
                "p_valid",
                "pitch_rate_dps",
                "range_m",
                "score_m"
            ],
            "{k}"
        );
    }
}

#[test]
fn spread_flags_are_checked() {
    fails(&["spread"], "no variability given");
    fails_usage(&["spread", "--sd", "angle"], "expected VAR=SD");
    fails_usage(&["spread", "--sd", "colour=2"], "unknown variable 'colour'");
    fails(&["spread", "--sd", "angle=-1"], "a standard deviation of 0 to");
    fails(&["spread", "--sd", "angle=2", "--sd", "angle=3"], "given twice");
    fails(&["spread", "--sd", "angle=2", "--n", "0"], "--n 0: expected 1 to");
    fails(&["spread", "--sd", "angle=2", "--n", "5000000"], "--n 5000000: expected 1 to 1000000 draws");
    fails(&["optimise", "--robust", "--n", "500000"], "the robust search needs 10 to 100000 draws");
    fails(&["spread", "--sd", "angle=2", "--hist", "h.jpg"], "FILE.png");
    fails(&["spread", "--sd", "angle=2", "--athlete", "Ben"], "--athlete applies with --from-throws");
    fails(&["spread", "--from-throws", "examples/throws/workshop.csv"], "--from-throws needs --athlete");
    fails_usage(&["spread", "--sd", "angle=2", "--dt", "0.01"], "--dt applies to `fly` only");
}

#[test]
fn an_athletes_scatter_comes_from_the_throws_file_and_the_histogram_is_a_png() {
    let dir = crate::common::tmp().join(format!("javelin-spread-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let hist = dir.join("hist.png");
    let o = run_javelin(
        &[
            "spread",
            "--from-throws",
            "examples/throws/workshop.csv",
            "--athlete",
            "Ben Sample",
            "--n",
            "1000",
            "--format",
            "json",
            "--hist",
            hist.to_str().unwrap(),
        ],
        60,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // The athlete's standard deviations, as the throws report gives them, to a thousandth.
    let t = run_javelin(&["throws", "examples/throws/workshop.csv", "--athlete", "Ben Sample", "--format", "json"], 60);
    let t: serde_json::Value = serde_json::from_slice(&t.stdout).unwrap();
    let athlete = &t["athletes"][0];
    for (sd, theirs) in [("angle_deg", "angle_deg"), ("pitch_rate_dps", "pitch_rate_dps"), ("height_m", "height_m")] {
        let (a, b) = (v["sd"][sd].as_f64().unwrap(), athlete["sd"][theirs].as_f64().unwrap());
        assert!((a - b).abs() <= 0.0005 && a == (a * 1000.0).round() / 1000.0, "{sd}: {a} against {b}");
    }
    // Centred on the athlete's mean release (VN, angles, pitch rate, height), not the default release.
    let release = &v["meta"]["release"];
    assert_eq!(release["speed_kind"], "nominal");
    assert!((release["speed_mps"].as_f64().unwrap() - athlete["vn_mean_mps"].as_f64().unwrap()).abs() < 1e-9);
    for key in ["angle_deg", "attack_deg", "pitch_rate_dps", "height_m"] {
        assert!((release[key].as_f64().unwrap() - athlete["mean"][key].as_f64().unwrap()).abs() < 1e-9, "{key}");
    }
    // So the spread's mean range is about the athlete's mean-release distance (80.42 - 0.60 m for Ben),
    // never the 90 m of the default release.
    let mean_release_m =
        athlete["optimum"]["range_m"].as_f64().unwrap() - athlete["gain_over_mean_m"].as_f64().unwrap();
    let mean = v["range_m"]["mean"].as_f64().unwrap();
    assert!((mean - mean_release_m).abs() < 1.5, "{mean} against {mean_release_m}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("centred on Ben Sample's mean release over 8 throws"));
    // The ladies' athlete is flown with her own javelin; a release flag beside --from-throws is refused.
    let o = run_javelin(
        &["spread", "--from-throws", "examples/throws/workshop.csv", "--athlete", "Anna Example", "--n", "50"],
        60,
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("javelin Apollo Aerodyne 600 g (ladies)"));
    fails_usage(
        &["spread", "--from-throws", "examples/throws/workshop.csv", "--athlete", "Ben Sample", "--angle", "30"],
        "leave out --angle",
    );
    let img = image::open(&hist).unwrap();
    assert_eq!((img.width(), img.height()), (640, 512));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A model that fails for the faster draws: its failures are counted apart from the refused releases, with
/// the first one's reason, in the spread, its CSV and the robust optimum's judgement.
#[test]
fn failed_flights_are_counted_apart_from_refused_releases() {
    use javelin::aero::{AeroError, AeroModel, AeroReference, Javelin, Lookup};
    struct FailsWhenFast(javelin::catalog::Model);
    impl AeroModel for FailsWhenFast {
        fn javelin(&self) -> &Javelin {
            self.0.javelin()
        }
        fn reference(&self) -> &AeroReference {
            self.0.reference()
        }
        fn coefficients(&self, alpha_rad: f64, airspeed_mps: f64) -> Result<Lookup, AeroError> {
            if airspeed_mps > 30.3 {
                return Err(AeroError {
                    model: "fails when fast".into(),
                    alpha_deg: alpha_rad.to_degrees(),
                    airspeed_mps,
                    kind: Box::new(javelin::aero::AeroKind::Refused("no data above 30.3 m/s".into())),
                });
            }
            self.0.coefficients(alpha_rad, airspeed_mps)
        }
        fn source(&self) -> &javelin::aero::ModelSource {
            self.0.source()
        }
        fn kind(&self) -> &'static str {
            "test"
        }
    }
    let model = FailsWhenFast(catalog::find("apollo-men-800").unwrap());
    let base = Release { speed_mps: 30.0, ..Release::default() };
    let sd = PerVar::from([(Var::Speed, 0.5)]);
    let s =
        spread::spread(&model, &base, &Environment::default(), spread::Draws { sd: &sd, n: 2000, seed: 1 }, &|_, _| {})
            .unwrap();
    let fast = s.draws.iter().filter(|d| d.release.speed_mps > 30.3).count();
    assert!(fast > 200 && fast < 1000, "{fast} fast draws");
    assert_eq!(s.p_failed, fast as f64 / 2000.0);
    assert_eq!(s.p_refused, 0.0);
    for d in &s.draws {
        assert_eq!(d.outcome == Outcome::Failed, d.release.speed_mps > 30.3, "{:?}", d.release);
    }
    let why = s.first_failure.as_ref().expect("the first failure's reason").to_string();
    assert!(why.contains("no data above 30.3 m/s"), "{why}");
    let json = serde_json::to_value(&s).unwrap();
    assert_eq!(json["p_failed"], serde_json::json!(s.p_failed));
    assert!(json["first_failure"].as_str().unwrap().contains("no data above"));
    let judged = spread::judge(&model, &base, &Environment::default(), &sd, 2000, 1);
    assert_eq!((judged.p_failed, judged.p_refused), (s.p_failed, 0.0));
    // The bundled table never fails.
    let plain = catalog::find("apollo-men-800").unwrap();
    let s = spread::spread(
        &*plain,
        &base,
        &Environment::default(),
        spread::Draws { sd: &sd, n: 2000, seed: 1 },
        &|_, _| {},
    )
    .unwrap();
    assert_eq!((s.p_failed, s.first_failure.is_none()), (0.0, true));
}
