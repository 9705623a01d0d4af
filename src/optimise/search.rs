//! The DSC search on the free variables of a release: one search alone (its points flown one by one), or many
//! stepped together (each round's points one batch).

use super::flights::{Accept, landings_of, range_of};
use super::scale_of;
use crate::aero::AeroModel;
use crate::dsc::{self, DscOptions};
use crate::flight::{End, Environment, Release};
use crate::inputs::Var;
use std::collections::HashMap;

/// The DSC search on the free variables of `release`; returns the best release, the flights used and the
/// path (the best angle, attack, pitch rate and range after each stage). Used by
/// [`optimise`](super::optimise) and by maps that optimise q(0) at every point.
pub fn search(
    model: &dyn AeroModel,
    release: &Release,
    env: &Environment,
    free: &[Var],
    accept: Accept,
    max_flights: usize,
) -> (Release, usize, Vec<[f64; 4]>) {
    let to_release = |y: &[f64]| {
        let mut r = *release;
        for (v, yi) in free.iter().zip(y) {
            v.set(&mut r, yi * scale_of(*v));
        }
        r
    };
    let objective = |y: &[f64]| objective_value(range_of(model, &to_release(y), env), accept);
    let y0: Vec<f64> = free.iter().map(|v| v.get(release) / scale_of(*v)).collect();
    let res = dsc::minimise(objective, &y0, &search_options(max_flights));
    searched(&res, &to_release)
}

/// The settings of the release search: unit first step, 0.02 of a unit's tolerance.
pub(super) fn search_options(max_flights: usize) -> DscOptions {
    DscOptions { initial_step: 1.0, step_tolerance: 0.02, max_evaluations: max_flights, shrink: 0.1 }
}

/// What the search minimises: minus the range, or infinity where the release cannot be thrown or lands as
/// `accept` does not accept.
pub(super) fn objective_value(range: Option<(f64, End)>, accept: Accept) -> f64 {
    match range {
        Some((range, end)) if accept == Accept::Any || end == End::Tip => -range,
        _ => f64::INFINITY,
    }
}

/// The best release of a finished search, its evaluations and its path as [`search`] gives them.
pub(super) fn searched(
    res: &dsc::DscResult,
    to_release: &dyn Fn(&[f64]) -> Release,
) -> (Release, usize, Vec<[f64; 4]>) {
    let path = res
        .path
        .iter()
        .map(|(y, f)| {
            let r = to_release(y);
            [r.angle_deg, r.attack_deg, r.pitch_rate_dps, -f]
        })
        .collect();
    (to_release(&res.x), res.evaluations, path)
}

/// A range and first contact (`None`: the release cannot be thrown or flown).
type RangeEnd = Option<(f64, End)>;

/// A round of searches stepped together flies as one batch, with the points each search may ask for next,
/// when at least this many searches ask for a point; fewer fly only the points asked for, one by one (a
/// batch of sixteen lanes costs about five single flights however few of its lanes are busy, and a round
/// brings each search about three of the points it goes on to ask for).
const LOCKSTEP_SEARCHES_MIN: usize = 3;

/// [`search`] from each `(start, flight budget)`, the searches stepped together: each round, every search
/// that has not finished asks for its next point (the DSC search as a resumable value), and the points of all
/// of them, with the points each may ask for after it, fly as one batch on this thread (a round of
/// fewer than `LOCKSTEP_SEARCHES_MIN` searches flies only the points asked for, one by one). Each search asks
/// for the same points as [`search`] alone (a point flown ahead is kept for when it is asked for, and is not
/// counted), so it gives the same release, count and path where the batch and the single flight agree (to
/// the bit: `tests/suite/batch.rs`).
pub fn search_many(
    model: &dyn AeroModel,
    starts: &[(Release, usize)],
    env: &Environment,
    free: &[Var],
    accept: Accept,
) -> Vec<(Release, usize, Vec<[f64; 4]>)> {
    let to_release = |start: &Release, y: &[f64]| {
        let mut r = *start;
        for (v, yi) in free.iter().zip(y) {
            v.set(&mut r, yi * scale_of(*v));
        }
        r
    };
    let key = |y: &[f64]| y.iter().map(|v| v.to_bits()).collect::<Vec<u64>>();
    let mut searches: Vec<(dsc::Search, HashMap<Vec<u64>, f64>)> = starts
        .iter()
        .map(|(start, budget)| {
            let y0: Vec<f64> = free.iter().map(|v| v.get(start) / scale_of(*v)).collect();
            (dsc::Search::new(&y0, &search_options(*budget)), HashMap::new())
        })
        .collect();
    loop {
        // Each search told the values it already has, until it asks for one it has not (or stops); then
        // the points of this round, (search, point), each search's point asked for first.
        let mut round: Vec<(usize, Vec<f64>)> = Vec::new();
        let mut asked = 0;
        for (i, (search, known)) in searches.iter_mut().enumerate() {
            while let Some(v) = search.point().and_then(|p| known.get(&key(p)).copied()) {
                search.tell(v);
            }
            let Some(p) = search.point() else { continue };
            asked += 1;
            round.push((i, p.to_vec()));
            for l in search.likely() {
                if !known.contains_key(&key(l)) && key(l) != key(p) {
                    round.push((i, l.clone()));
                }
            }
        }
        if asked == 0 {
            break;
        }
        // (search, point, its range and first contact)
        let flown: Vec<(usize, Vec<f64>, RangeEnd)> = if asked >= LOCKSTEP_SEARCHES_MIN {
            let releases: Vec<Release> = round.iter().map(|(i, y)| to_release(&starts[*i].0, y)).collect();
            let ranges = landings_of(model, &releases, env)
                .into_iter()
                .map(|o| o.landing().map(|l| (l.range_m, l.first_contact)));
            round.into_iter().zip(ranges).map(|((i, y), r)| (i, y, r)).collect()
        } else {
            // Only the points asked for (each search's first).
            let mut firsts = round;
            firsts.dedup_by_key(|(i, _)| *i);
            firsts
                .into_iter()
                .map(|(i, y)| {
                    let r = range_of(model, &to_release(&starts[i].0, &y), env);
                    (i, y, r)
                })
                .collect()
        };
        for (i, y, range) in flown {
            searches[i].1.insert(key(&y), objective_value(range, accept));
        }
    }
    searches
        .into_iter()
        .zip(starts)
        .map(|((search, _), (start, _))| searched(&search.result(), &|y| to_release(start, y)))
        .collect()
}
