//! The flight model against known answers (docs/flight-model.md and 7).

use crate::common::{analytic, smooth};
use javelin::aero::Coefficients;
use javelin::catalog;
use javelin::flight::{
    self, End, Environment, FlightError, Release, Settings, WindProfile, air_density, propagate, simulate,
    speed_angle_relation,
};

fn vacuum() -> impl javelin::aero::AeroModel {
    analytic(|_, _| Coefficients::default())
}

/// Closed form for zero coefficients: theta stays psi(0) + alpha_K(0) (= psi(0) here), the CG flies a parabola,
/// and the lower end (tail for a positive angle, tip for a negative one) touches first.
fn parabola(release: &Release, to_tip: f64, to_tail: f64) -> (f64, f64, f64, End) {
    let g = flight::G_MPS2;
    let psi = release.angle_deg.to_radians();
    let theta = psi + release.attack_deg.to_radians();
    let v = release.release_speed_mps();
    let (u0, w0) = (v * psi.cos(), v * psi.sin());
    let (end, drop, dx) = if theta.sin() > 0.0 {
        (End::Tail, to_tail * theta.sin(), -to_tail * theta.cos())
    } else {
        (End::Tip, -to_tip * theta.sin(), to_tip * theta.cos())
    };
    // z0 + w0 t - g t^2 / 2 = drop
    let t = (w0 + (w0 * w0 + 2.0 * g * (release.height_m - drop)).sqrt()) / g;
    let apex = if w0 > 0.0 { release.height_m + w0 * w0 / (2.0 * g) } else { release.height_m };
    (u0 * t + dx, apex, t, end)
}

#[test]
fn zero_coefficients_fly_the_closed_form_parabola() {
    let m = vacuum();
    let cases = [
        Release { angle_deg: 35.0, ..Release::default() },
        Release { angle_deg: 50.0, speed_mps: 20.0, height_m: 2.2, ..Release::default() },
        Release { angle_deg: -5.0, speed_mps: 25.0, height_m: 2.0, ..Release::default() },
        Release {
            angle_deg: 40.0,
            attack_deg: 10.0,
            speed_kind: javelin::flight::SpeedKind::AtRelease,
            speed_mps: 28.0,
            ..Release::default()
        },
    ];
    for r in cases {
        let (range, apex, t, end) = parabola(&r, 0.99, 2.7 - 0.99);
        for dt in [flight::DT_DEFAULT_S, 0.013] {
            let f = simulate(&m, &r, &Environment::default(), &Settings { dt_s: dt, ..Settings::default() }).unwrap();
            let s = f.summary;
            assert_eq!(s.first_contact, end, "{r:?}");
            assert!((s.range_m - range).abs() < 1e-6, "{r:?} dt {dt}: range {} vs {range}", s.range_m);
            assert!((s.apex_m - apex).abs() < 1e-6, "{r:?} dt {dt}: apex {} vs {apex}", s.apex_m);
            assert!((s.flight_time_s - t).abs() < 1e-6, "{r:?} dt {dt}: time {} vs {t}", s.flight_time_s);
            let theta0 = r.angle_deg + r.attack_deg;
            assert!((s.landing_theta_deg - theta0).abs() < 1e-9, "theta stays constant");
        }
    }
}

#[test]
fn rk4_error_falls_sixteen_fold_when_the_step_halves() {
    let m = analytic(smooth);
    // Calm, a uniform head wind, and a tail wind that grows with height (each stage's air velocity is its
    // own: a stage that took the wind at the step's start would make the method first order in the wind).
    let gusty =
        Environment { wind_profile: javelin::flight::WindProfile::PowerLaw { exponent: 0.3 }, ..Default::default() };
    // Calm from 0.2 s down; in wind the error is in its h^4 regime from 0.1 s (the head wind's ratio from 0.2 to
    // 0.1 s is 23).
    let calm_steps: &[f64] = &[0.2, 0.1, 0.05, 0.025];
    let wind_steps: &[f64] = &[0.1, 0.05, 0.025];
    for (wind_mps, env, steps) in [
        (0.0, Environment::default(), calm_steps),
        (-4.0, Environment::default(), wind_steps),
        (6.0, gusty, wind_steps),
    ] {
        let r = Release { pitch_rate_dps: -20.0, attack_deg: 5.0, wind_mps, ..Release::default() };
        let t_end = 3.2;
        let reference = propagate(&m, &r, &env, t_end, 0.0005).unwrap();
        let err = |dt: f64| {
            let y = propagate(&m, &r, &env, t_end, dt).unwrap();
            y.iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
        };
        let errors: Vec<f64> = steps.iter().map(|&dt| err(dt)).collect();
        for pair in errors.windows(2) {
            let (big, small) = (pair[0], pair[1]);
            let ratio = big / small;
            assert!(
                (12.0..20.0).contains(&ratio),
                "wind {wind_mps}: error ratio {ratio} ({big:e} / {small:e}) should be about 16"
            );
        }
    }
}

#[test]
fn bundled_models_throw_the_ranges_of_docs_models_md() {
    // (model, VN, z(0), range by an independent high-order integration)
    let cases = [
        ("apollo-men-800", 30.0, 1.8, 90.614),
        ("aerodyne-ladies-600", 25.0, 1.7, 67.408),
        ("old-rules-men-800", 30.0, 1.8, 100.005),
    ];
    for (name, vn, z0, want) in cases {
        let m = catalog::bundled(name).unwrap();
        let r = Release { speed_mps: vn, height_m: z0, ..Release::default() };
        let s = simulate(&*m, &r, &Environment::default(), &Settings::default()).unwrap().summary;
        // docs/models.md gives 3 decimals: within 1 mm plus the half-millimetre of rounding.
        assert!((s.range_m - want).abs() < 1.5e-3, "{name}: {} vs {want}", s.range_m);
        assert_eq!(s.first_contact, End::Tip, "{name}");
        assert_eq!(s.clamped_steps, 0);
    }
}

#[test]
fn default_step_is_within_a_millimetre_of_the_converged_range() {
    for name in ["apollo-men-800", "aerodyne-ladies-600", "old-rules-men-800"] {
        let m = catalog::bundled(name).unwrap();
        for p in javelin::inputs::presets() {
            let r = p.release();
            let at = |dt_s| simulate(&*m, &r, &Environment::default(), &Settings { dt_s, ..Settings::default() });
            let (coarse, fine) = (at(flight::DT_DEFAULT_S).unwrap(), at(0.0005).unwrap());
            let err = (coarse.summary.range_m - fine.summary.range_m).abs();
            assert!(err < 1e-3, "{name} / {}: {err} m", p.name);
        }
    }
}

#[test]
fn landing_is_located_on_the_ground_to_a_micrometre() {
    let m = catalog::bundled("apollo-men-800").unwrap();
    for r in [Release::default(), Release { angle_deg: 20.0, attack_deg: 20.0, ..Release::default() }] {
        let f = simulate(&*m, &r, &Environment::default(), &Settings::default()).unwrap();
        let last = f.samples.last().unwrap();
        let th = last.theta_deg.to_radians();
        let (tip, tail) = (last.z_m + 0.99 * th.sin(), last.z_m - 1.71 * th.sin());
        let lower = tip.min(tail);
        // The search stops within a nanometre of the ground, above or below (a micrometre is asked).
        assert!(lower.abs() < 1e-8, "lower end at {lower} m");
        assert!((last.t_s - f.summary.flight_time_s).abs() < 1e-12);
        // Every earlier sample has both ends above the ground.
        for s in &f.samples[..f.samples.len() - 1] {
            let th = s.theta_deg.to_radians();
            assert!(s.z_m + 0.99 * th.sin() > 0.0 && s.z_m - 1.71 * th.sin() > 0.0);
        }
    }
}

#[test]
fn speed_angle_relation_matches_its_formula() {
    for (vn, psi, want) in [
        (30.0, 35.0, 30.0),
        (30.0, 45.0, 30.0 - 0.2825 - 0.00223 * 800.0),
        (25.0, 25.0, 25.0 + 0.2825 + 0.00223 * 600.0),
    ] {
        assert!((speed_angle_relation(vn, psi) - want).abs() < 1e-12);
        let r = Release { speed_mps: vn, angle_deg: psi, ..Release::default() };
        assert!((r.release_speed_mps() - want).abs() < 1e-12);
        assert_eq!(Release { speed_kind: javelin::flight::SpeedKind::AtRelease, ..r }.release_speed_mps(), vn);
    }
}

#[test]
fn every_sample_variable_is_consistent() {
    let m = catalog::bundled("apollo-men-800").unwrap();
    let r = Release { wind_mps: -3.0, attack_deg: 4.0, pitch_rate_dps: -10.0, ..Release::default() };
    let f = simulate(&*m, &r, &Environment::default(), &Settings::default()).unwrap();
    let s0 = f.samples[0];
    assert_eq!((s0.t_s, s0.x_m, s0.z_m), (0.0, 0.0, 1.8));
    assert!((s0.theta_deg - 39.0).abs() < 1e-12 && (s0.q_dps + 10.0).abs() < 1e-12);
    for s in &f.samples {
        assert!((s.vk_mps - s.u_mps.hypot(s.w_mps)).abs() < 1e-9);
        assert!((s.v_mps - (s.u_mps + 3.0).hypot(s.w_mps)).abs() < 1e-9, "air speed uses the headwind");
        assert!((s.alpha_k_deg - (s.theta_deg - s.gamma_deg)).abs() < 1e-9);
        assert!((s.alpha_deg - (s.theta_deg - s.psi_a_deg)).abs() < 1e-9);
        let qs = 0.5 * 1.2 * s.v_mps * s.v_mps * 0.0783;
        assert!((s.lift_n - qs * s.cl).abs() < 1e-9 && (s.drag_n - qs * s.cd).abs() < 1e-9);
    }
}

#[test]
fn wind_changes_the_flight_through_the_air_relative_velocity() {
    let m = catalog::bundled("apollo-men-800").unwrap();
    let range = |w: f64, profile| {
        let env = Environment { wind_profile: profile, ..Environment::default() };
        simulate(&*m, &Release { wind_mps: w, ..Release::default() }, &env, &Settings::default())
            .unwrap()
            .summary
            .range_m
    };
    let calm = range(0.0, WindProfile::Uniform);
    assert!(range(3.0, WindProfile::Uniform) != calm && range(-3.0, WindProfile::Uniform) < calm);
    assert_eq!(range(3.0, WindProfile::PowerLaw { exponent: 0.0 }), range(3.0, WindProfile::Uniform));
    assert!(
        range(-3.0, WindProfile::PowerLaw { exponent: 0.14 }) < range(-3.0, WindProfile::Uniform),
        "stronger headwind aloft"
    );
}

#[test]
fn air_density_from_the_weather() {
    assert!((air_density(15.0, 1013.25, 0.0) - 1.2250).abs() < 5e-4);
    assert!(air_density(30.0, 1013.25, 0.0) < air_density(0.0, 1013.25, 0.0));
    assert!((air_density(15.0, 1013.25, 1000.0) / air_density(15.0, 1013.25, 0.0) - 0.887).abs() < 0.01);
    let m = catalog::bundled("apollo-men-800").unwrap();
    let thin = Environment { rho_kgm3: 1.0, ..Environment::default() };
    let a = simulate(&*m, &Release::default(), &thin, &Settings::default()).unwrap().summary.range_m;
    let b = simulate(&*m, &Release::default(), &Environment::default(), &Settings::default()).unwrap().summary.range_m;
    assert!(a != b);
}

#[test]
fn releases_that_cannot_be_flown_are_errors_that_say_which() {
    let m = catalog::bundled("apollo-men-800").unwrap();
    let env = Environment::default();
    let low = Release { height_m: 0.5, angle_deg: 40.0, ..Release::default() };
    match simulate(&*m, &low, &env, &Settings::default()) {
        Err(FlightError::BelowGround { end: End::Tail, height_m }) => assert!(height_m < 0.0),
        other => panic!("{other:?}"),
    }
    let nan = Release { angle_deg: f64::NAN, ..Release::default() };
    assert!(matches!(simulate(&*m, &nan, &env, &Settings::default()), Err(FlightError::BadRelease(_))));
    let slow = Release { speed_mps: 5.0, angle_deg: 80.0, ..Release::default() };
    let e = simulate(&*m, &slow, &env, &Settings::default()).unwrap_err();
    assert!(e.to_string().contains("release speed"), "{e}");
    // No gravity: it never comes down.
    let space = Environment { g_mps2: 0.0, rho_kgm3: 0.0, ..env };
    match simulate(&*m, &Release::default(), &space, &Settings::default()) {
        Err(FlightError::NoLanding { max_time_s }) => assert_eq!(max_time_s, 60.0),
        other => panic!("{other:?}"),
    }
    // A model whose coefficients blow up.
    let wild = analytic(|a, _| Coefficients { cl: 1e308 * (1.0 + a.abs()), cd: 1e308, cm: 0.0 });
    assert!(matches!(
        simulate(&wild, &Release::default(), &env, &Settings::default()),
        Err(FlightError::NotFinite { .. })
    ));
}

#[test]
fn clamped_angles_of_attack_are_counted() {
    // A table that covers only 0..10 deg: a steep attack angle leaves it.
    let text = std::fs::read_to_string("models/apollo-men-800.toml").unwrap();
    let start = text.find("  [ 12.0").unwrap();
    let end = start + text[start..].find("\n]").unwrap() + 1;
    let short = format!("{}{}", &text[..start], &text[end..]);
    let m = javelin::table::TableModel::from_toml(&short, "short.toml").unwrap();
    let r = Release { attack_deg: 20.0, ..Release::default() };
    let s = simulate(&m, &r, &Environment::default(), &Settings::default()).unwrap().summary;
    assert!(s.clamped_steps > 0);
    let s = simulate(&m, &Release::default(), &Environment::default(), &Settings::default()).unwrap().summary;
    assert!(s.clamped_steps < s.steps);
}
