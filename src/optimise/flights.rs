//! Releases flown for the optimiser and its callers: one by the single flight, many through the batch (on
//! this thread or all cores), their ranges, landings and sensitivities.

use super::{Sensitivity, unit_of};
use crate::aero::AeroModel;
use crate::batch::Outcome;
use crate::flight::{End, Environment, FlightError, Release, Settings, simulate};
use crate::inputs::{self, Var};

/// The range of a release, or `None` when it cannot be flown or breaks a hard limit.
pub fn range_of(model: &dyn AeroModel, release: &Release, env: &Environment) -> Option<(f64, End)> {
    if inputs::check_release(release).is_err() {
        return None;
    }
    simulate(model, release, env, &Settings::summary_only()).ok().map(|f| (f.summary.range_m, f.summary.first_contact))
}

/// dR/dv for every input, by central differences (falls back to one side at a limit). The twelve
/// neighbours (and the release itself, when a one-sided difference needs it) fly as one batch.
pub fn sensitivities(model: &dyn AeroModel, release: &Release, env: &Environment) -> Vec<Sensitivity> {
    sensitivities_of_many(model, std::slice::from_ref(release), env).pop().unwrap_or_default()
}

/// [`sensitivities`] of every release, their neighbours all one batch: the same numbers as one at a time
/// (a flight's lanes do not depend on the others').
pub(super) fn sensitivities_of_many(
    model: &dyn AeroModel,
    releases: &[Release],
    env: &Environment,
) -> Vec<Vec<Sensitivity>> {
    // [v1+, v1-, v2+, v2-, ..., centre] of each release
    const EACH: usize = 2 * Var::ALL.len() + 1;
    let mut around = Vec::with_capacity(EACH * releases.len());
    for release in releases {
        for var in Var::ALL {
            for sign in [1.0, -1.0] {
                let mut r = *release;
                var.set(&mut r, var.get(release) + sign * sensitivity_step(var));
                around.push(r);
            }
        }
        around.push(*release);
    }
    let ranges = ranges_of(model, &around, env);
    ranges.chunks(EACH).map(sensitivities_from).collect()
}

/// The step of each input's difference.
fn sensitivity_step(var: Var) -> f64 {
    match var {
        Var::PitchRate => 1.0,
        Var::Height => 0.01,
        _ => 0.1,
    }
}

/// The sensitivities from the ranges of one release's neighbours and of itself (`[v1+, v1-, ..., centre]`).
fn sensitivities_from(ranges: &[Option<f64>]) -> Vec<Sensitivity> {
    let centre = ranges[2 * Var::ALL.len()];
    Var::ALL
        .iter()
        .enumerate()
        .map(|(k, &var)| {
            let h = sensitivity_step(var);
            let m_per_unit = match (ranges[2 * k], ranges[2 * k + 1]) {
                (Some(p), Some(m)) => (p - m) / (2.0 * h),
                (Some(p), None) => centre.map_or(f64::NAN, |c| (p - c) / h),
                (None, Some(m)) => centre.map_or(f64::NAN, |c| (c - m) / h),
                (None, None) => f64::NAN,
            };
            Sensitivity { var, m_per_unit, unit: unit_of(var) }
        })
        .collect()
}

/// The ranges of many releases through the batch path (`None` where one cannot be flown or breaks a hard
/// limit), in order.
pub fn ranges_of(model: &dyn AeroModel, releases: &[Release], env: &Environment) -> Vec<Option<f64>> {
    landings_of(model, releases, env).iter().map(Outcome::range_m).collect()
}

/// What became of many releases through the batch path, on this thread.
pub(super) fn landings_of(model: &dyn AeroModel, releases: &[Release], env: &Environment) -> Vec<Outcome> {
    landings(model, releases, env, Threads::This)
}

/// The range and first contact of each release (`None`: it cannot be thrown or flown), on this thread: as
/// one batch when there are `LOCKSTEP_BATCH_MIN` or more, else one by one (a batch of a few costs as much
/// as one of sixteen). The same answers either way, where the batch and the single flight agree.
pub fn ranges_and_ends(model: &dyn AeroModel, releases: &[Release], env: &Environment) -> Vec<Option<(f64, End)>> {
    if releases.len() < LOCKSTEP_BATCH_MIN {
        return releases.iter().map(|r| range_of(model, r, env)).collect();
    }
    landings_of(model, releases, env).iter().map(|o| o.landing().map(|l| (l.range_m, l.first_contact))).collect()
}

/// Where a batch of flights runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Threads {
    /// On this thread (for callers that are themselves one of many parallel jobs).
    This,
    /// On all cores.
    All,
}

/// Which landings a search accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Accept {
    /// Tip first or tail first.
    Any,
    /// Tip first only (a valid throw).
    TipFirst,
}

/// What became of many releases through the batch path, in order (a release that breaks a hard limit is
/// refused without flying), with the first failed flight's error.
pub fn outcomes(
    model: &dyn AeroModel,
    releases: &[Release],
    env: &Environment,
    threads: Threads,
) -> (Vec<Outcome>, Option<FlightError>) {
    let ok: Vec<bool> = releases.iter().map(|r| inputs::check_release(r).is_ok()).collect();
    // Usually every release can be thrown: then the releases fly as they are, without a copy of them all.
    let all_ok = ok.iter().all(|ok| *ok);
    let flyable: Vec<Release> =
        if all_ok { Vec::new() } else { releases.iter().zip(&ok).filter(|(_, ok)| **ok).map(|(r, _)| *r).collect() };
    let to_fly = if all_ok { releases } else { &flyable };
    let settings = Settings::summary_only();
    let flown = match threads {
        Threads::All => crate::batch::fly_many_par(model, to_fly, env, &settings),
        Threads::This => crate::batch::fly_many(model, to_fly, env, &settings),
    };
    let first_failure = flown.iter().find_map(|r| r.as_ref().err().filter(|e| !e.is_refusal()).cloned());
    if all_ok {
        return (flown.iter().map(Outcome::of).collect(), first_failure);
    }
    let mut flown = flown.iter();
    let each =
        ok.iter().map(|ok| if *ok { flown.next().map_or(Outcome::Failed, Outcome::of) } else { Outcome::Refused });
    (each.collect(), first_failure)
}

/// What became of many releases through the batch path, in order.
pub fn landings(model: &dyn AeroModel, releases: &[Release], env: &Environment, threads: Threads) -> Vec<Outcome> {
    outcomes(model, releases, env, threads).0
}

/// The fewest flights [`ranges_and_ends`] flies as a batch: fewer fly one by one (a batch flies its sixteen
/// lanes whether they are full or not: a few flights in it cost as much as sixteen, about five single
/// flights).
const LOCKSTEP_BATCH_MIN: usize = 8;
