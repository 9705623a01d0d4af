//! An optimisation from a thrower's release: its start (a tail-first input's valid start found on a grid), the
//! search, and the optimum with the sensitivities at the input and at the optimum; one thrower, or many of one
//! javelin searched together.

use super::flights::{Accept, range_of, ranges_and_ends, sensitivities_of_many};
use super::search::{search, search_many};
use super::{FREE, OptimiseError, OptimiseOptions, Optimum, Point, Sensitivity};
use crate::aero::AeroModel;
use crate::flight::{End, Environment, FlightError, Release, Settings, simulate};
use crate::inputs::{self, Var};

/// Whether an optimum is given with the sensitivities at the input and at the optimum (26 flights), or without
/// (empty lists: for callers that read only the releases, ranges and counts).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Sensitivities {
    /// With them, as [`optimise`] gives them.
    Found,
    /// Without them.
    Skipped,
}

/// Finds the release that throws furthest for this thrower, starting from `release`.
pub fn optimise(
    model: &dyn AeroModel,
    release: &Release,
    env: &Environment,
    opts: &OptimiseOptions,
) -> Result<Optimum, OptimiseError> {
    let (start, scanned, input_range) = prepare(model, release, env, opts, range_of(model, release, env))?;
    let accept = if opts.valid_only { Accept::TipFirst } else { Accept::Any };
    let searched = search(model, &start, env, &free_of(opts), accept, budget_after(opts, scanned));
    let found = Found { release, scanned, input_range, searched };
    let finished = finish_many(model, env, opts, vec![found], Sensitivities::Found).pop();
    // (Never `None`: a result for each search.)
    finished.unwrap_or(Err(OptimiseError::BadBudget(opts.max_flights)))
}

/// [`optimise`] from each of `releases` (throwers of one javelin), the searches stepped together through the
/// batch ([`search_many`]), and the inputs', the optima's and their sensitivities' flights each one batch: the
/// same optima, counts and paths as [`optimise`] on each, where the batch and the single flight agree (to the
/// bit: `tests/suite/batch.rs`). Run it on one thread: each round's flights are a batch of this thread.
pub fn optimise_many(
    model: &dyn AeroModel,
    releases: &[Release],
    env: &Environment,
    opts: &OptimiseOptions,
) -> Vec<Result<Optimum, OptimiseError>> {
    optimise_many_with(model, releases, env, opts, Sensitivities::Found)
}

/// [`optimise_many`], with or without the sensitivities.
pub(crate) fn optimise_many_with(
    model: &dyn AeroModel,
    releases: &[Release],
    env: &Environment,
    opts: &OptimiseOptions,
    sensitivities: Sensitivities,
) -> Vec<Result<Optimum, OptimiseError>> {
    let inputs = ranges_and_ends(model, releases, env);
    let prepared: Vec<_> = releases.iter().zip(inputs).map(|(r, input)| prepare(model, r, env, opts, input)).collect();
    let starts: Vec<(Release, usize)> = prepared
        .iter()
        .filter_map(|p| p.as_ref().ok())
        .map(|(start, scanned, _)| (*start, budget_after(opts, *scanned)))
        .collect();
    let accept = if opts.valid_only { Accept::TipFirst } else { Accept::Any };
    let mut searched = search_many(model, &starts, env, &free_of(opts), accept).into_iter();
    let mut out: Vec<Option<Result<Optimum, OptimiseError>>> = Vec::with_capacity(releases.len());
    let mut found = Vec::new();
    for (release, p) in releases.iter().zip(prepared) {
        let item = match p {
            Err(e) => Some(Err(e)),
            Ok((_, scanned, input_range)) => match searched.next() {
                Some(searched) => {
                    found.push(Found { release, scanned, input_range, searched });
                    None
                }
                // (Not reached: a search for every start.)
                None => Some(Err(OptimiseError::BadBudget(opts.max_flights))),
            },
        };
        out.push(item);
    }
    let mut finished = finish_many(model, env, opts, found, sensitivities).into_iter();
    out.into_iter()
        .map(|o| o.or_else(|| finished.next()).unwrap_or(Err(OptimiseError::BadBudget(opts.max_flights))))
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

/// An optimisation's start from the input and its range and first contact (`None`: it cannot be thrown or
/// flown): the release the search starts from, the flights used to find it, and the input's range and first
/// contact; or why there is none.
fn prepare(
    model: &dyn AeroModel,
    release: &Release,
    env: &Environment,
    opts: &OptimiseOptions,
    input: Option<(f64, End)>,
) -> Result<(Release, usize, (f64, End)), OptimiseError> {
    let input_range = input.ok_or_else(|| {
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

/// A finished search of [`optimise`]: the input, the flights its start took and its range, and the search's
/// best release, flights and path.
struct Found<'a> {
    release: &'a Release,
    scanned: usize,
    input_range: (f64, End),
    searched: (Release, usize, Vec<[f64; 4]>),
}

/// The optima from finished searches, in order: the optima's flights one batch (one by one when few), and the
/// sensitivities at the inputs and at the optima one batch.
fn finish_many(
    model: &dyn AeroModel,
    env: &Environment,
    opts: &OptimiseOptions,
    found: Vec<Found<'_>>,
    sensitivities: Sensitivities,
) -> Vec<Result<Optimum, OptimiseError>> {
    let bests: Vec<Release> = found.iter().map(|f| f.searched.0).collect();
    let best_ranges = ranges_and_ends(model, &bests, env);
    // Each search's optimum, or why there is none; and the releases whose sensitivities are wanted.
    let judged: Vec<Result<(f64, End), OptimiseError>> = found
        .iter()
        .zip(best_ranges)
        .map(|(f, best_range)| {
            let best_range = best_range.unwrap_or(f.input_range);
            if opts.valid_only && best_range.1 != End::Tip {
                return Err(OptimiseError::NoValidLanding { flights: f.searched.1 + f.scanned });
            }
            Ok(best_range)
        })
        .collect();
    let around: Vec<Release> = match sensitivities {
        Sensitivities::Found => {
            found.iter().zip(&judged).filter(|(_, j)| j.is_ok()).flat_map(|(f, _)| [*f.release, f.searched.0]).collect()
        }
        Sensitivities::Skipped => Vec::new(),
    };
    let mut sensitivity = sensitivities_of_many(model, &around, env).into_iter();
    let mut next = || sensitivity.next().unwrap_or_default();
    found
        .into_iter()
        .zip(judged)
        .map(|(f, best_range)| {
            let best_range = best_range?;
            let (best, used, path) = f.searched;
            Ok(Optimum {
                input: point(f.release, f.input_range, next()),
                optimum: point(&best, best_range, next()),
                gain_m: best_range.0 - f.input_range.0,
                evaluations: used + f.scanned,
                path,
                held: opts.hold.clone(),
            })
        })
        .collect()
}

/// A release's point of an optimum: its angles, its range and first contact, and its sensitivities.
fn point(r: &Release, range: (f64, End), sensitivity: Vec<Sensitivity>) -> Point {
    Point {
        angle_deg: r.angle_deg,
        attack_deg: r.attack_deg,
        pitch_rate_dps: r.pitch_rate_dps,
        range_m: range.0,
        first_contact: range.1,
        sensitivity,
    }
}

/// The best tip-first release on a coarse grid of the free angles around `release` (psi(0) 25 to 45 deg,
/// alpha_K(0) -10 to 10 deg; q(0) kept), the grid one batch, and the flights used; `release` itself when none
/// lands tip first.
fn valid_start(model: &dyn AeroModel, release: &Release, env: &Environment, free: &[Var]) -> (Release, usize) {
    let angles: Vec<f64> =
        if free.contains(&Var::Angle) { vec![25.0, 30.0, 35.0, 40.0, 45.0] } else { vec![release.angle_deg] };
    let attacks: Vec<f64> = if free.contains(&Var::Attack) {
        (0..9).map(|i| -10.0 + 2.5 * f64::from(i)).collect()
    } else {
        vec![release.attack_deg]
    };
    let grid: Vec<Release> = angles
        .iter()
        .flat_map(|&a| attacks.iter().map(move |&k| Release { angle_deg: a, attack_deg: k, ..*release }))
        .collect();
    let (mut best, mut best_range) = (*release, f64::NEG_INFINITY);
    for (r, got) in grid.iter().zip(ranges_and_ends(model, &grid, env)) {
        if let Some((range, End::Tip)) = got
            && range > best_range
        {
            (best, best_range) = (*r, range);
        }
    }
    (best, grid.len())
}
