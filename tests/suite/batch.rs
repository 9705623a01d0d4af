//! The batch path against the single flight: the same range to a micrometre and the same first contact for
//! 10 000 random releases on every bundled model and on a plugin, and the same errors in the same places.
use javelin::batch::{fly_many, fly_many_par};
use javelin::catalog;
use javelin::flight::{Environment, FlightError, Release, Settings, WindProfile, simulate};

/// Random releases over the usual ranges and a little beyond (a deterministic generator).
fn random_releases(n: usize, seed: u64) -> Vec<Release> {
    let mut s = seed;
    let mut next = move |lo: f64, hi: f64| {
        s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((s >> 11) as f64 / (1u64 << 53) as f64)
    };
    (0..n)
        .map(|_| Release {
            speed_mps: next(12.0, 36.0),
            angle_deg: next(10.0, 55.0),
            attack_deg: next(-20.0, 30.0),
            pitch_rate_dps: next(-80.0, 80.0),
            height_m: next(1.2, 2.5),
            wind_mps: next(-8.0, 8.0),
            ..Release::default()
        })
        .collect()
}

/// Every release flown both ways: equal ranges (1 um), first contacts and error kinds. Returns the count
/// of landings compared.
fn compare(model: &dyn javelin::aero::AeroModel, releases: &[Release], env: &Environment) -> usize {
    let settings = Settings::summary_only();
    let batch = fly_many(model, releases, env, &settings);
    assert_eq!(batch.len(), releases.len());
    let mut landed = 0;
    let mut worst = 0.0f64;
    for (r, b) in releases.iter().zip(&batch) {
        match (simulate(model, r, env, &settings), b) {
            (Ok(f), Ok(l)) => {
                let d = (f.summary.range_m - l.range_m).abs();
                worst = worst.max(d);
                assert!(d < 1e-6, "{}: {r:?}: {} vs {} m", model.javelin().name, f.summary.range_m, l.range_m);
                assert_eq!(f.summary.first_contact, l.first_contact, "{r:?}");
                assert_eq!(f.summary.steps, l.steps, "{r:?}");
                assert_eq!(f.summary.clamped_steps, l.clamped_steps, "{r:?}");
                assert!((f.summary.flight_time_s - l.flight_time_s).abs() < 1e-9);
                landed += 1;
            }
            (Err(a), Err(b)) => assert_eq!(std::mem::discriminant(&a), std::mem::discriminant(b), "{r:?}: {a} / {b}"),
            (a, b) => panic!("{r:?}: single {a:?}, batch {b:?}"),
        }
    }
    eprintln!("{}: {landed} landings, worst range difference {worst:e} m", model.javelin().name);
    landed
}

#[test]
fn the_batch_gives_the_single_flights_ranges_on_every_bundled_model() {
    for (name, _) in catalog::BUNDLED {
        let m = catalog::bundled(name).unwrap();
        let n = compare(&*m, &random_releases(10_000, 7), &Environment::default());
        assert!(n > 9_000, "{name}: only {n} of 10 000 landed");
    }
}

#[test]
fn the_batch_gives_the_single_flights_ranges_on_a_plugin_and_in_a_wind_profile() {
    let lib = crate::plugins::rust_plugin("rust_plugin");
    let plugin = catalog::load_path(&lib).unwrap();
    compare(&*plugin, &random_releases(10_000, 11), &Environment::default());
    let env =
        Environment { wind_profile: WindProfile::PowerLaw { exponent: 0.14 }, rho_kgm3: 1.1, ..Environment::default() };
    compare(&*catalog::bundled("apollo-men-800").unwrap(), &random_releases(2_000, 13), &env);
}

#[test]
fn the_batch_gives_the_single_flights_ranges_on_scaled_and_uneven_tables() {
    // A table scaled (the throws fit) takes the batch path's own lookup with the factors; a table whose
    // alpha spacing is uneven goes through the model's lanes. Both must equal the single flight.
    let men = catalog::bundled("apollo-men-800").unwrap();
    let scaled = javelin::aero::Scaled { inner: &*men, lift: 1.13, drag: 0.87 };
    compare(&scaled, &random_releases(2_000, 17), &Environment::default());
    let ladies = catalog::bundled("aerodyne-ladies-600").unwrap();
    compare(
        &javelin::aero::Scaled { inner: &*ladies, lift: 0.9, drag: 1.2 },
        &random_releases(2_000, 23),
        &Environment::default(),
    );
    let text = catalog::BUNDLED[0].1.replacen("[  2.0,", "[  2.5,", 1);
    let uneven = javelin::table::TableModel::from_toml(&text, "uneven.toml").unwrap();
    assert!(javelin::aero::AeroModel::tables(&uneven).unwrap().tables()[0].inv_uniform_step.is_none());
    compare(&uneven, &random_releases(2_000, 19), &Environment::default());
}

#[test]
fn releases_that_cannot_be_flown_get_their_own_error_in_place() {
    let m = catalog::bundled("apollo-men-800").unwrap();
    let mut rs = random_releases(21, 3);
    rs[0].height_m = 0.3; // the tail below the ground at a steep attitude
    rs[0].angle_deg = 60.0;
    rs[5].speed_mps = f64::NAN;
    rs[20].attack_deg = f64::INFINITY;
    compare(&*m, &rs, &Environment::default());
    let out = fly_many(&*m, &rs, &Environment::default(), &Settings::summary_only());
    assert!(matches!(out[0], Err(FlightError::BelowGround { .. })));
    assert!(matches!(out[5], Err(FlightError::BadRelease(_))));
    assert!(out[1].is_ok() && out[19].is_ok());
    // A bad step is every release's error.
    let bad = fly_many(&*m, &rs[..3], &Environment::default(), &Settings { dt_s: 0.0, ..Settings::default() });
    assert!(bad.iter().all(|r| matches!(r, Err(FlightError::BadSettings(_)))));
    assert!(fly_many(&*m, &[], &Environment::default(), &Settings::default()).is_empty());
}

#[test]
fn all_cores_give_the_same_results_as_one() {
    let m = catalog::bundled("aerodyne-ladies-600").unwrap();
    let rs = random_releases(3_000, 5);
    let one = fly_many(&*m, &rs, &Environment::default(), &Settings::summary_only());
    let all = fly_many_par(&*m, &rs, &Environment::default(), &Settings::summary_only());
    assert_eq!(one, all);
}
