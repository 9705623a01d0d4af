//! The many-flight jobs on the batch path (docs/performance-log.md, "2026-12-24: the many-flight jobs, third
//! round") give what the one-at-a-time path gives: the athletes' optima of `javelin throws` searched together,
//! the optima's inputs, releases and sensitivities flown as batches, the valid-only start's grid as one batch,
//! the design search's score. The batch and the single flight agree to the bit (`tests/suite/batch.rs`), so
//! these compare bits, not tolerances.

use javelin::catalog;
use javelin::evaluate;
use javelin::flight::{End, Environment, Release, SpeedKind};
use javelin::inputs::Var;
use javelin::optimise::{self, Accept, OptimiseOptions};
use javelin::throws::{self, Javelins, ReadOptions};

/// Throwers of two javelins: `n_men` athletes with the men's, `n_women` with the women's, five throws each,
/// each athlete with a scatter of their own; the distances are made up (the fit is not what is compared).
fn throws_file(n_men: usize, n_women: usize) -> String {
    let mut t =
        String::from("athlete,javelin,release_speed_mps,angle_deg,attack_deg,pitch_rate_dps,height_m,distance_m\n");
    for a in 0..n_men + n_women {
        let javelin = if a < n_men { "apollo-men-800" } else { "women-600" };
        let fa = a as f64;
        for i in 0..5 {
            let f = (5 * a + i) as f64;
            let (v, psi) =
                (24.0 + (a % 7) as f64 + 0.4 * (f * 0.7).sin(), 30.0 + (fa * 0.9).sin() * 4.0 + 2.0 * (f * 1.3).sin());
            let (k, q) =
                (1.0 + 3.0 * (fa * 1.7).cos() + 2.0 * (f * 0.9).cos(), 5.0 * (fa * 0.3).sin() + 4.0 * (f * 2.1).sin());
            let z = 1.7 + 0.05 * (f * 0.4).cos();
            let d = 2.0 * v + 10.0 + (f * 12.9898).sin();
            t += &format!("A{a},{javelin},{v},{psi},{k},{q},{z},{d}\n");
        }
    }
    t
}

/// Each athlete's optimum, gain and best single change in the report of `javelin throws` (the optima of each
/// javelin's athletes searched together) are those of the athlete's mean release optimised alone, and the
/// single changes flown alone, to the bit; and the report's flights are the throws, each athlete's search
/// and changes, and each javelin's fit, counted alone.
#[test]
fn the_athletes_optima_searched_together_are_each_searched_alone() {
    let text = throws_file(13, 4);
    let find = |k: &str| catalog::find(k);
    let file = throws::parse(&text, "jobs.csv", &ReadOptions::default()).expect("reads");
    let javelins = Javelins::resolve(&file.throws, "apollo-men-800", "jobs.csv", &find).expect("found");
    let report =
        throws::analyse(&file.throws, &javelins, "apollo-men-800", "jobs.csv", throws::BadRows::Refuse, &|_| {})
            .expect("flies");
    assert_eq!(report.athletes.len(), 17);
    let env = Environment::default();
    let mut flights = file.throws.len();
    for a in &report.athletes {
        let model = javelins.models.iter().find(|(_, m)| m.javelin().name == a.javelin).expect("its javelin").1.clone();
        let mean = Release {
            speed_mps: a.vn_mean_mps,
            speed_kind: SpeedKind::Nominal,
            angle_deg: a.mean.angle_deg,
            attack_deg: a.mean.attack_deg,
            pitch_rate_dps: a.mean.pitch_rate_dps,
            height_m: a.mean.height_m,
            wind_mps: 0.0,
        };
        let alone = optimise::optimise(&*model, &mean, &env, &OptimiseOptions::default()).expect("an optimum");
        flights += alone.evaluations;
        let o = a.optimum.as_ref().expect("an optimum");
        assert_eq!(
            [o.angle_deg, o.attack_deg, o.pitch_rate_dps, o.range_m].map(f64::to_bits),
            [alone.optimum.angle_deg, alone.optimum.attack_deg, alone.optimum.pitch_rate_dps, alone.optimum.range_m]
                .map(f64::to_bits),
            "{}",
            a.athlete
        );
        assert_eq!(a.gain_over_mean_m.map(f64::to_bits), Some(alone.gain_m.to_bits()), "{}", a.athlete);
        // The single changes, each flown alone; the last of equal gains is the one kept.
        let mut best: Option<(Var, f64, f64)> = None;
        for var in optimise::FREE {
            let s = a.sd.get(var);
            if s > 0.0 {
                for by in [s, -s] {
                    let mut r = mean;
                    var.set(&mut r, var.get(&mean) + by);
                    flights += 1;
                    if let Some((range, _)) = optimise::range_of(&*model, &r, &env) {
                        let gain = range - alone.input.range_m;
                        if best.is_none_or(|b| gain >= b.2) {
                            best = Some((var, by, gain));
                        }
                    }
                }
            }
        }
        let got = a.best_single_change.as_ref().map(|c| (c.var, c.by.to_bits(), c.gain_m.to_bits()));
        assert_eq!(got, best.map(|(v, by, g)| (v, by.to_bits(), g.to_bits())), "{}", a.athlete);
    }
    for (_, model) in &javelins.models {
        let own: Vec<&throws::Throw> = file
            .throws
            .iter()
            .filter(|t| {
                t.javelin.as_deref().and_then(|k| javelins.by_key(k)).is_some_and(|m| m.source() == model.source())
            })
            .collect();
        assert_eq!(own.len() % 5, 0);
        flights += match throws::fit_lift_drag(&**model, &own, &env) {
            Ok((_, used)) => used,
            Err(f) => f.flights,
        };
    }
    assert_eq!(report.flights, flights, "the flights counted as if each athlete were searched alone");
}

/// The optima of many throwers (their inputs' and optima's flights, and all their sensitivities, each one
/// batch) are [`optimise::optimise`]'s on each, to the bit: release, range, sensitivities, count and path.
#[test]
fn optima_together_are_the_optima_alone_to_the_bit() {
    let env = Environment::default();
    for (name, opts) in [
        ("apollo-men-800", OptimiseOptions::default()),
        ("aerodyne-ladies-600", OptimiseOptions { hold: vec![Var::Attack], ..OptimiseOptions::default() }),
        ("old-rules-men-800", OptimiseOptions { valid_only: true, ..OptimiseOptions::default() }),
    ] {
        let m = catalog::bundled(name).unwrap();
        let mut starts: Vec<Release> = (0..10)
            .map(|i| Release {
                speed_mps: 20.0 + 1.3 * f64::from(i),
                attack_deg: f64::from(i % 4) * 3.0,
                ..Release::default()
            })
            .collect();
        // One that cannot be thrown, one that lands tail first (a valid-only search starts from a grid).
        starts.insert(3, Release { speed_mps: 80.0, ..Release::default() });
        starts.push(Release { speed_mps: 20.0, angle_deg: 60.0, attack_deg: 15.0, ..Release::default() });
        let together = optimise::optimise_many(&*m, &starts, &env, &opts);
        assert_eq!(together.len(), starts.len());
        for (start, t) in starts.iter().zip(together) {
            assert_eq!(optimise::optimise(&*m, start, &env, &opts), t, "{name} from {start:?}");
        }
    }
}

/// The sensitivities (twelve neighbours, one batch; with many releases, all of theirs one batch) are the
/// central differences of the ranges flown alone, to the bit.
#[test]
fn sensitivities_are_the_central_differences_of_single_flights() {
    let env = Environment::default();
    let m = catalog::bundled("apollo-men-800").unwrap();
    for r in [Release::default(), Release { speed_mps: 24.0, angle_deg: 40.0, attack_deg: 6.0, ..Release::default() }] {
        let got = optimise::sensitivities(&*m, &r, &env);
        for (s, var) in got.iter().zip(Var::ALL) {
            let h = match var {
                Var::PitchRate => 1.0,
                Var::Height => 0.01,
                _ => 0.1,
            };
            let at = |by: f64| {
                let mut x = r;
                var.set(&mut x, var.get(&r) + by);
                optimise::range_of(&*m, &x, &env).expect("flies").0
            };
            assert_eq!(s.var, var);
            assert_eq!(s.m_per_unit.to_bits(), ((at(h) - at(-h)) / (2.0 * h)).to_bits(), "d/d{var} at {r:?}");
        }
        let o = optimise::optimise(&*m, &r, &env, &OptimiseOptions::default()).unwrap();
        assert_eq!(o.input.sensitivity, got);
        let best = r.with_technique(o.optimum.technique());
        assert_eq!(o.optimum.sensitivity, optimise::sensitivities(&*m, &best, &env));
    }
}

/// A valid-only search from a tail-first input starts from the best tip-first release of a grid of 45 (one
/// batch): the grid flown alone gives the same start, and the search from it the same optimum and count.
#[test]
fn the_valid_start_grid_flown_as_one_batch_is_the_grid_flown_alone() {
    let env = Environment::default();
    let m = catalog::bundled("old-rules-men-800").unwrap();
    // Thrown steeply at 20 m/s with 15 deg of attack it lands tail first.
    let input = Release { speed_mps: 20.0, angle_deg: 60.0, attack_deg: 15.0, ..Release::default() };
    assert_eq!(optimise::range_of(&*m, &input, &env).map(|r| r.1), Some(End::Tail), "a tail-first input");
    let mut start = (input, f64::NEG_INFINITY);
    for a in [25.0, 30.0, 35.0, 40.0, 45.0] {
        for i in 0..9 {
            let r = Release { angle_deg: a, attack_deg: -10.0 + 2.5 * f64::from(i), ..input };
            if let Some((range, End::Tip)) = optimise::range_of(&*m, &r, &env)
                && range > start.1
            {
                start = (r, range);
            }
        }
    }
    let opts = OptimiseOptions { valid_only: true, ..OptimiseOptions::default() };
    let o = optimise::optimise(&*m, &input, &env, &opts).unwrap();
    let (best, used, path) = optimise::search(&*m, &start.0, &env, &optimise::FREE, Accept::TipFirst, 300 - 45);
    assert_eq!(o.evaluations, used + 45);
    assert_eq!(o.path, path);
    assert_eq!(
        [o.optimum.angle_deg, o.optimum.attack_deg, o.optimum.pitch_rate_dps],
        [best.angle_deg, best.attack_deg, best.pitch_rate_dps]
    );
}

/// Evaluate's rows (the optima found together, without the sensitivities a row does not show) are the rows
/// of each VN's optimum found alone, to the bit.
#[test]
fn the_evaluation_rows_are_the_rows_of_each_optimum_found_alone() {
    let env = Environment::default();
    let m = catalog::bundled("apollo-men-800").unwrap();
    let vns = [22.0, 26.0, 30.0];
    for (vn, t) in vns.iter().zip(evaluate::at_speeds(&*m, &vns, 1.8, &env)) {
        assert_eq!(evaluate::at_speed(&*m, *vn, 1.8, &env).unwrap(), t.unwrap(), "VN {vn}");
    }
}

/// A design's score (its VNs' optima found together) is the mean of each VN's optimum found alone and
/// judged under the design draws, to the bit.
#[test]
fn a_designs_score_is_the_mean_of_each_optimum_found_alone() {
    let env = Environment::default();
    let m = catalog::bundled("apollo-men-800").unwrap();
    let speeds = [24.0, 28.0, 32.0];
    let mut sum = 0.0;
    for &vn in &speeds {
        let start = evaluate::start(vn, javelin::design::HEIGHT_M);
        let o = optimise::optimise(&*m, &start, &env, &OptimiseOptions::default()).unwrap();
        let best = start.with_technique(o.optimum.technique());
        let sd = &javelin::spread::DEFAULT_SD;
        sum +=
            javelin::spread::judge(&*m, &best, &env, sd, javelin::design::DESIGN_DRAWS, javelin::design::DESIGN_SEED)
                .score_m;
    }
    let got = javelin::design::expected_score(&*m, &speeds, &env).unwrap();
    assert_eq!(got.to_bits(), (sum / speeds.len() as f64).to_bits());
}
