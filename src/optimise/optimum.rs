//! An optimisation from a thrower's release: its start (a tail-first input's valid start found on a grid), the
//! search, and the optimum with the sensitivities at the input and at the optimum; one thrower, or many of one
//! javelin searched together.

use super::flights::{Accept, range_of, sensitivities};
use super::search::{search, search_many};
use super::{FREE, OptimiseError, OptimiseOptions, Optimum, Point};
use crate::aero::AeroModel;
use crate::flight::{End, Environment, FlightError, Release, Settings, simulate};
use crate::inputs::{self, Var};

fn point(model: &dyn AeroModel, r: &Release, env: &Environment, range: (f64, End)) -> Point {
    Point {
        angle_deg: r.angle_deg,
        attack_deg: r.attack_deg,
        pitch_rate_dps: r.pitch_rate_dps,
        range_m: range.0,
        first_contact: range.1,
        sensitivity: sensitivities(model, r, env),
    }
}

/// Finds the release that throws furthest for this thrower, starting from `release`.
pub fn optimise(
    model: &dyn AeroModel,
    release: &Release,
    env: &Environment,
    opts: &OptimiseOptions,
) -> Result<Optimum, OptimiseError> {
    let (start, scanned, input_range) = prepare(model, release, env, opts)?;
    let accept = if opts.valid_only { Accept::TipFirst } else { Accept::Any };
    let searched = search(model, &start, env, &free_of(opts), accept, budget_after(opts, scanned));
    finish(model, release, env, opts, (scanned, input_range), searched)
}

/// [`optimise`] from each of `releases` (throwers of one javelin), the searches stepped together through the
/// batch ([`search_many`]): the same optima, counts and paths as [`optimise`] on each, where the batch and
/// the single flight agree (to the bit: `tests/suite/batch.rs`). Run it on one thread: each round's
/// flights are a batch of this thread.
pub fn optimise_many(
    model: &dyn AeroModel,
    releases: &[Release],
    env: &Environment,
    opts: &OptimiseOptions,
) -> Vec<Result<Optimum, OptimiseError>> {
    let prepared: Vec<_> = releases.iter().map(|r| prepare(model, r, env, opts)).collect();
    let starts: Vec<(Release, usize)> = prepared
        .iter()
        .filter_map(|p| p.as_ref().ok())
        .map(|(start, scanned, _)| (*start, budget_after(opts, *scanned)))
        .collect();
    let accept = if opts.valid_only { Accept::TipFirst } else { Accept::Any };
    let mut searched = search_many(model, &starts, env, &free_of(opts), accept).into_iter();
    releases
        .iter()
        .zip(prepared)
        .map(|(release, p)| {
            let (_, scanned, input_range) = p?;
            let Some(found) = searched.next() else {
                // (Not reached: a search for every start.)
                return Err(OptimiseError::BadBudget(opts.max_flights));
            };
            finish(model, release, env, opts, (scanned, input_range), found)
        })
        .collect()
}

/// The variables an optimisation moves.
fn free_of(opts: &OptimiseOptions) -> Vec<Var> {
    FREE.into_iter().filter(|v| !opts.hold.contains(v)).collect()
}

/// The search's flight budget after `scanned` flights of a valid start.
fn budget_after(opts: &OptimiseOptions, scanned: usize) -> usize {
    opts.max_flights.saturating_sub(scanned).max(1)
}

/// An optimisation's start: the release the search starts from, the flights used to find it, and the input's
/// range and first contact; or why there is none.
fn prepare(
    model: &dyn AeroModel,
    release: &Release,
    env: &Environment,
    opts: &OptimiseOptions,
) -> Result<(Release, usize, (f64, End)), OptimiseError> {
    let input_range = range_of(model, release, env).ok_or_else(|| {
        // Only on failure, the reason in words: the refusals, or the flight's own error.
        match inputs::check_release(release) {
            Err(refusals) => OptimiseError::Refused(refusals),
            Ok(_) => match simulate(model, release, env, &Settings::summary_only()) {
                Err(e) => OptimiseError::CannotFly(e),
                // (Not reached: the range was had just above.)
                Ok(_) => OptimiseError::CannotFly(FlightError::BadRelease(crate::flight::BadRelease::NotFlown)),
            },
        }
    })?;
    let free = free_of(opts);
    if free.is_empty() {
        return Err(OptimiseError::NothingFree);
    }
    if !(1..=1_000_000).contains(&opts.max_flights) {
        return Err(OptimiseError::BadBudget(opts.max_flights));
    }
    // A tail-first input gives the valid-only search nowhere to start: take the best tip-first release of a
    // coarse grid over the free angles instead (at most 45 flights, counted).
    let (start, scanned) = if opts.valid_only && input_range.1 != End::Tip {
        valid_start(model, release, env, &free)
    } else {
        (*release, 0)
    };
    Ok((start, scanned, input_range))
}

/// The optimum from a finished search (its best release, flights and path), with the sensitivities at the
/// input and at the optimum.
fn finish(
    model: &dyn AeroModel,
    release: &Release,
    env: &Environment,
    opts: &OptimiseOptions,
    (scanned, input_range): (usize, (f64, End)),
    (best, used, path): (Release, usize, Vec<[f64; 4]>),
) -> Result<Optimum, OptimiseError> {
    let evaluations = used + scanned;
    let best_range = range_of(model, &best, env).unwrap_or(input_range);
    if opts.valid_only && best_range.1 != End::Tip {
        return Err(OptimiseError::NoValidLanding { flights: evaluations });
    }
    Ok(Optimum {
        input: point(model, release, env, input_range),
        optimum: point(model, &best, env, best_range),
        gain_m: best_range.0 - input_range.0,
        evaluations,
        path,
        held: opts.hold.clone(),
    })
}

/// The best tip-first release on a coarse grid of the free angles around `release` (psi(0) 25 to 45 deg,
/// alpha_K(0) -10 to 10 deg; q(0) kept), and the flights used; `release` itself when none lands tip first.
fn valid_start(model: &dyn AeroModel, release: &Release, env: &Environment, free: &[Var]) -> (Release, usize) {
    let angles: Vec<f64> =
        if free.contains(&Var::Angle) { vec![25.0, 30.0, 35.0, 40.0, 45.0] } else { vec![release.angle_deg] };
    let attacks: Vec<f64> = if free.contains(&Var::Attack) {
        (0..9).map(|i| -10.0 + 2.5 * f64::from(i)).collect()
    } else {
        vec![release.attack_deg]
    };
    let (mut best, mut best_range, mut flights) = (*release, f64::NEG_INFINITY, 0);
    for &a in &angles {
        for &k in &attacks {
            let r = Release { angle_deg: a, attack_deg: k, ..*release };
            flights += 1;
            if let Some((range, End::Tip)) = range_of(model, &r, env)
                && range > best_range
            {
                (best, best_range) = (r, range);
            }
        }
    }
    (best, flights)
}
