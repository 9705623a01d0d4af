//! `spread`'s own tests.

use javelin::flight::Release;
use javelin::inputs::{PerVar, Var};
use javelin::spread::*;

/// The spread's draws (made on all cores) are the robust search's shifts applied to the release, in order;
/// a variable's draws do not depend on which others scatter.
#[test]
fn the_draws_are_the_shifts_applied() {
    let base = Release::default();
    let sd = PerVar::from([(Var::Attack, 3.0), (Var::Speed, 0.3), (Var::PitchRate, 5.0)]);
    let (draws, shifts) = (draws(&base, &sd, 5000, 11), shifts(&sd, 5000, 11));
    assert_eq!(draws.len(), 5000);
    for (d, s) in draws.iter().zip(&shifts) {
        assert_eq!(*d, shifted(&base, &sd, s));
    }
    let alone = javelin::spread::draws(&base, &PerVar::from([(Var::Attack, 3.0)]), 5000, 11);
    assert!(draws.iter().zip(&alone).all(|(a, b)| a.attack_deg == b.attack_deg));
    assert!(draws.iter().zip(&alone).all(|(a, b)| a.speed_mps != b.speed_mps));
    assert_ne!(draws, javelin::spread::draws(&base, &sd, 5000, 12));
}

#[test]
fn the_deviates_are_standard_normal_and_depend_on_index_alone() {
    let z: Vec<f64> = (0..200_000).map(|i| normal(7, i, 2)).collect();
    let s = Stats::of(&z).unwrap();
    assert!(s.mean.abs() < 0.01 && (s.sd - 1.0).abs() < 0.01, "{s:?}");
    assert!((s.p05 + 1.6449).abs() < 0.02 && (s.p95 - 1.6449).abs() < 0.02, "{s:?}");
    assert_eq!(normal(7, 12345, 2), z[12345]);
    assert_ne!(normal(8, 12345, 2), z[12345]);
    assert_ne!(normal(7, 12345, 3), z[12345]);
}

#[test]
fn quantiles_interpolate() {
    let v = [1.0, 2.0, 3.0, 4.0, 5.0];
    assert_eq!(quantile(&v, 0.5), 3.0);
    assert_eq!(quantile(&v, 0.25), 2.0);
    assert_eq!(quantile(&v, 0.1), 1.4);
    let s = Stats::of(&[2.5; 7]).unwrap();
    assert_eq!((s.mean, s.sd, s.p05, s.p95), (2.5, 0.0, 2.5, 2.5));
}

/// A quantile by selection is the quantile of the sorted values, to the bit: ties, zeros of both signs,
/// one value, two, and every q from 0 to 1.
#[test]
fn a_quantile_by_selection_is_the_quantile_of_the_sorted_values() {
    let mut samples: Vec<Vec<f64>> = vec![vec![3.5], vec![2.0, -1.0], vec![0.0, -0.0, 0.0, 5.0, -0.0]];
    for n in [3, 10, 101, 1000] {
        // A deterministic jumble with many ties.
        samples.push((0..n).map(|i| ((i * 7919 % 97) as f64 / 4.0).floor() - 5.0).collect());
        samples.push((0..n).map(|i| normal(3, i as u64, 0) * 10.0).collect());
    }
    for values in samples {
        let mut sorted = values.clone();
        sorted.sort_unstable_by(f64::total_cmp);
        for k in 0..=40 {
            let q = f64::from(k) / 40.0;
            let mut v = values.clone();
            assert_eq!(quantile_unsorted(&mut v, q).to_bits(), quantile(&sorted, q).to_bits(), "{values:?} at {q}");
        }
    }
    assert!(quantile_unsorted(&mut [], 0.5).is_nan());
}
