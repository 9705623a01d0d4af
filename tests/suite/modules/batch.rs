//! `batch`'s own tests.

use javelin::aero::AeroModel;
use javelin::batch::*;
use javelin::flight::{Environment, FlightError, Release, Settings, WindProfile};
use javelin::testing::lanes::LANES;

/// A model that hides its tables (the batch asks it through `coefficients_lanes`) and refuses air speeds
/// above `refuse_above_mps`.
struct Opaque<'a> {
    inner: &'a dyn AeroModel,
    refuse_above_mps: f64,
}

impl AeroModel for Opaque<'_> {
    fn javelin(&self) -> &javelin::aero::Javelin {
        self.inner.javelin()
    }
    fn reference(&self) -> &javelin::aero::AeroReference {
        self.inner.reference()
    }
    fn coefficients(
        &self,
        alpha_rad: f64,
        airspeed_mps: f64,
    ) -> Result<javelin::aero::Lookup, javelin::aero::AeroError> {
        if airspeed_mps > self.refuse_above_mps {
            return Err(javelin::aero::AeroError {
                model: "opaque".into(),
                alpha_deg: alpha_rad.to_degrees(),
                airspeed_mps,
                kind: Box::new(javelin::aero::AeroKind::Refused("too fast".into())),
            });
        }
        self.inner.coefficients(alpha_rad, airspeed_mps)
    }
    fn source(&self) -> &javelin::aero::ModelSource {
        static MADE: std::sync::LazyLock<javelin::aero::ModelSource> =
            std::sync::LazyLock::new(|| javelin::aero::ModelSource::Made { origin: "test".into() });
        &MADE
    }
    fn kind(&self) -> &'static str {
        "opaque"
    }
}

/// The same landing, or the same error.
fn same_landing(a: &Result<Landing, FlightError>, b: &Result<Landing, FlightError>, what: &str) {
    match (a, b) {
        (Ok(a), Ok(b)) => assert_eq!(a, b, "{what}"),
        (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{what}"),
        _ => panic!("{what}: {a:?} vs {b:?}"),
    }
}

/// Every lane path this CPU has gives the portable lanes' landings to the bit (the suite tests the batch
/// against the single flight on this machine's widest path, this the others): bundled, scaled and opaque
/// models, calm and gusty air, two time steps.
#[test]
fn every_lane_path_gives_the_same_landings() {
    let values = super::lanes::values(5 * 600, 1.0);
    let releases: Vec<Release> = values
        .chunks_exact(5)
        .map(|v| Release {
            speed_mps: 26.0 + 6.0 * v[0],
            angle_deg: 35.0 + 25.0 * v[1],
            attack_deg: 15.0 * v[2],
            pitch_rate_dps: 40.0 * v[3],
            wind_mps: 5.0 * v[4],
            ..Release::default()
        })
        .collect();
    let calm = Environment::default();
    let gusty = Environment { wind_profile: WindProfile::PowerLaw { exponent: 0.15 }, ..calm };
    let fine = Settings { dt_s: 0.01, ..Settings::summary_only() };
    let paths: Vec<LanePath> = LanePath::ALL.into_iter().filter(|p| p.available()).collect();
    #[cfg(target_arch = "x86_64")]
    assert_eq!(
        paths.contains(&LanePath::Avx2),
        std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
    );
    for (name, _) in javelin::catalog::BUNDLED {
        let model = javelin::catalog::bundled(name).expect("bundled");
        let scaled = javelin::aero::Scaled { inner: &*model, lift: 0.8, drag: 1.3 };
        let opaque = Opaque { inner: &*model, refuse_above_mps: f64::INFINITY };
        for (m, env, settings) in [
            (&*model, &calm, &Settings::summary_only()),
            (&scaled as &dyn AeroModel, &gusty, &fine),
            (&opaque as &dyn AeroModel, &calm, &Settings::summary_only()),
        ] {
            let portable = fly_many_on(LanePath::Portable, m, &releases, env, settings).expect("every CPU");
            let widest = fly_many(m, &releases, env, settings);
            for &path in &paths {
                let got = fly_many_on(path, m, &releases, env, settings).expect("available");
                assert_eq!(got.len(), portable.len());
                for (i, (p, a)) in portable.iter().zip(&got).enumerate() {
                    same_landing(p, a, &format!("{name}, release {i}, {path:?}"));
                }
            }
            for (i, (p, w)) in portable.iter().zip(&widest).enumerate() {
                same_landing(p, w, &format!("{name}, release {i}, the widest path"));
            }
        }
    }
}

/// A flight the model refuses mid-batch fails alone: with a model that refuses air speeds above 25 m/s,
/// sixteen releases from 23.5 to 25.75 m/s, some refused in the air or near the ground, flown together give
/// each the landing or the error it gets flown alone.
#[test]
fn a_refused_flight_fails_only_its_own_lane() {
    let model = javelin::catalog::bundled("apollo-men-800").expect("bundled");
    let fussy = Opaque { inner: &*model, refuse_above_mps: 25.0 };
    let releases: Vec<Release> = (0..LANES)
        .map(|i| Release {
            speed_mps: 23.5 + 0.15 * i as f64,
            angle_deg: 35.0,
            attack_deg: 0.0,
            height_m: 1.0,
            ..Release::default()
        })
        .collect();
    let settings = Settings::summary_only();
    let env = Environment::default();
    for path in LanePath::ALL.into_iter().filter(|p| p.available()) {
        let all = fly_many_on(path, &fussy, &releases, &env, &settings).expect("available");
        let (mut landed, mut refused) = (0, 0);
        for (i, r) in releases.iter().enumerate() {
            let alone = fly_many_on(path, &fussy, std::slice::from_ref(r), &env, &settings).expect("available");
            same_landing(&all[i], &alone[0], &format!("lane {i}, {path:?}"));
            match &all[i] {
                Ok(l) => {
                    assert!(l.range_m > 0.0, "{l:?}");
                    landed += 1;
                }
                Err(FlightError::Aero(e)) => {
                    assert!(e.airspeed_mps > 25.0, "lane {i}: {e:?}");
                    refused += 1;
                }
                Err(other) => panic!("lane {i}: {other:?}"),
            }
        }
        assert!(landed >= 3 && refused >= 3, "{path:?}: {landed} landed, {refused} refused: {all:?}");
    }
}
