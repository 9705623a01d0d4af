//! The best release for a thrower, the sensitivity of the range to each input, and range maps
//! (docs/optimiser.md). The thrower's VN, z(0) and wind are fixed; psi(0), alpha_K(0) and q(0) are free,
//! unless held. The search is the crate's `dsc` (Davies-Swann-Campey) on the simulator's range.

use crate::aero::AeroModel;
use crate::batch::Outcome;
use crate::dsc::{self, DscOptions};
use crate::flight::{End, Environment, FlightError, Release, Settings, Technique, simulate};
use crate::inputs::{self, Var};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The variables the optimiser may move.
pub const FREE: [Var; 3] = [Var::Angle, Var::Attack, Var::PitchRate];

/// What to optimise and how.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimiseOptions {
    /// Variables held at the input's value.
    pub hold: Vec<Var>,
    /// Accept only tip-first landings.
    pub valid_only: bool,
    /// Stop after this many flights.
    pub max_flights: usize,
}

impl Default for OptimiseOptions {
    fn default() -> Self {
        OptimiseOptions { hold: Vec::new(), valid_only: false, max_flights: 300 }
    }
}

/// One release's range and how sensitive it is.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Point {
    /// psi(0), deg.
    pub angle_deg: f64,
    /// alpha_K(0), deg.
    pub attack_deg: f64,
    /// q(0), deg/s.
    pub pitch_rate_dps: f64,
    /// The range, m.
    pub range_m: f64,
    /// Which end landed first.
    pub first_contact: End,
    /// dR/d(variable) by central differences, in m per unit of the variable, for all six inputs.
    pub sensitivity: Vec<Sensitivity>,
}

/// dR/d(variable).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// The variable.
    pub var: Var,
    /// m per unit of the variable (m per m/s, per deg, per deg/s, per m).
    pub m_per_unit: f64,
    /// The unit of the variable.
    pub unit: &'static str,
}

/// The result of an optimisation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Optimum {
    /// The user's release.
    pub input: Point,
    /// The best release found.
    pub optimum: Point,
    /// optimum range minus input range, m.
    pub gain_m: f64,
    /// Flights used by the search (not counting the sensitivities).
    pub evaluations: usize,
    /// The best release after each stage: (angle, attack, pitch rate, range), for progress screens.
    pub path: Vec<[f64; 4]>,
    /// The variables held.
    pub held: Vec<Var>,
}

/// Why an optimisation could not be made.
#[derive(Debug, Clone, PartialEq)]
pub enum OptimiseError {
    /// The starting release cannot be thrown (its refusals).
    Refused(inputs::ReleaseProblems),
    /// The starting release cannot be flown (the flight's error).
    CannotFly(FlightError),
    /// psi(0), alpha_K(0) and q(0) are all held.
    NothingFree,
    /// The flight budget is not usable.
    BadBudget(usize),
    /// With valid landings only, every release tried landed tail first.
    NoValidLanding {
        /// Flights tried.
        flights: usize,
    },
}

impl std::fmt::Display for OptimiseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OptimiseError::Refused(why) => write!(f, "the starting release cannot be flown: {why}"),
            OptimiseError::CannotFly(why) => write!(f, "the starting release cannot be flown: {why}"),
            OptimiseError::NothingFree => {
                f.write_str("nothing to optimise: psi(0), alpha_K(0) and q(0) are all held (hold at most two)")
            }
            OptimiseError::BadBudget(n) => write!(f, "a flight budget of {n} is not usable (1 to 1000000)"),
            OptimiseError::NoValidLanding { flights } => write!(
                f,
                "no tip-first (valid) landing was found for this thrower in {flights} flights: every release tried \
                    lands tail first (try a lower attack angle, or let tail-first landings count)"
            ),
        }
    }
}

impl std::error::Error for OptimiseError {}

/// Why a range map could not be made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapError {
    /// Both axes are the same variable.
    SameAxes(Var),
    /// q(0) is an axis and also to be optimised at every point.
    PitchRateTwice,
    /// The map was no longer wanted and stopped.
    Cancelled,
}

impl std::fmt::Display for MapError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MapError::SameAxes(v) => write!(f, "the two axes must be different variables, both are {v}"),
            MapError::PitchRateTwice => f.write_str("q(0) cannot be both an axis and optimised at every point"),
            MapError::Cancelled => f.write_str("the map was cancelled"),
        }
    }
}

impl std::error::Error for MapError {}

/// The unit of a release variable (from `help/inputs.toml`).
pub(crate) fn unit_of(v: Var) -> &'static str {
    v.spec().unit.as_str()
}

/// The scale of each free variable: one unit of the search's coordinates.
fn scale_of(v: Var) -> f64 {
    match v {
        Var::PitchRate => 10.0,
        _ => 2.0,
    }
}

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
    let step = |var: Var| match var {
        Var::PitchRate => 1.0,
        Var::Height => 0.01,
        _ => 0.1,
    };
    // [v1+, v1-, v2+, v2-, ..., centre]
    let mut releases = Vec::with_capacity(13);
    for var in Var::ALL {
        for sign in [1.0, -1.0] {
            let mut r = *release;
            var.set(&mut r, var.get(release) + sign * step(var));
            releases.push(r);
        }
    }
    releases.push(*release);
    let ranges = ranges_of(model, &releases, env);
    let centre = ranges[12];
    Var::ALL
        .iter()
        .enumerate()
        .map(|(k, &var)| {
            let h = step(var);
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
fn landings_of(model: &dyn AeroModel, releases: &[Release], env: &Environment) -> Vec<Outcome> {
    landings(model, releases, env, Threads::This)
}

/// The range and first contact of each release (`None`: it cannot be thrown or flown), on this thread: as
/// one batch when there are `LOCKSTEP_BATCH_MIN` or more, else one by one (a batch of a few costs as much
/// as one of sixteen). The same answers either way, where the batch and the single flight agree.
pub(crate) fn ranges_and_ends(
    model: &dyn AeroModel,
    releases: &[Release],
    env: &Environment,
) -> Vec<Option<(f64, End)>> {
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
pub(crate) fn outcomes(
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

impl Point {
    /// The technique of this release.
    pub fn technique(&self) -> Technique {
        Technique { angle_deg: self.angle_deg, attack_deg: self.attack_deg, pitch_rate_dps: self.pitch_rate_dps }
    }
}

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

/// The DSC search on the free variables of `release`; returns the best release, the flights used and the
/// path (the best angle, attack, pitch rate and range after each stage). Used by [`optimise`] and by maps
/// that optimise q(0) at every point.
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
fn search_options(max_flights: usize) -> DscOptions {
    DscOptions { initial_step: 1.0, step_tolerance: 0.02, max_evaluations: max_flights, shrink: 0.1 }
}

/// What the search minimises: minus the range, or infinity where the release cannot be thrown or lands as
/// `accept` does not accept.
fn objective_value(range: Option<(f64, End)>, accept: Accept) -> f64 {
    match range {
        Some((range, end)) if accept == Accept::Any || end == End::Tip => -range,
        _ => f64::INFINITY,
    }
}

/// The best release of a finished search, its evaluations and its path as [`search`] gives them.
fn searched(res: &dsc::DscResult, to_release: &dyn Fn(&[f64]) -> Release) -> (Release, usize, Vec<[f64; 4]>) {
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

/// The fewest flights [`ranges_and_ends`] flies as a batch: fewer fly one by one (a batch flies its sixteen
/// lanes whether they are full or not: a few flights in it cost as much as sixteen, about five single
/// flights).
const LOCKSTEP_BATCH_MIN: usize = 8;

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

/// One axis of a range map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Axis {
    /// The variable along it.
    pub var: Var,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of grid points (at least 2).
    pub n: usize,
}

impl Axis {
    /// The i-th grid value.
    pub fn value(&self, i: usize) -> f64 {
        self.from + (self.to - self.from) * i as f64 / (self.n.max(2) - 1) as f64
    }

    /// An axis of `n` points (2 to 1001) from `from` to `to` (different, both inside the variable's hard
    /// limits: every grid value is one that could be typed).
    pub fn new(var: Var, from: f64, to: f64, n: usize) -> Result<Axis, inputs::GridError> {
        if !(2..=1001).contains(&n) {
            return Err(inputs::GridError::Points { n, allowed: [2, 1001] });
        }
        inputs::grid_end(var, from)?;
        inputs::grid_end(var, to)?;
        if from == to {
            return Err(inputs::GridError::Order { from, to });
        }
        Ok(Axis { var, from, to, n })
    }
}

/// Range over a grid of two release variables.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RangeMap {
    /// Columns.
    pub x: Axis,
    /// Rows.
    pub y: Axis,
    /// Row-major (y outer, x inner) ranges in m; `None` where the release cannot be thrown.
    pub range_m: Vec<Option<f64>>,
    /// Which end landed first at each point.
    pub first_contact: Vec<Option<End>>,
    /// q(0) at each point when it was optimised there.
    pub pitch_rate_dps: Option<Vec<f64>>,
    /// The release the other variables were taken from.
    pub base: Release,
    /// Flights flown in all.
    pub flights: usize,
}

impl RangeMap {
    /// The range at column i, row j.
    pub fn at(&self, i: usize, j: usize) -> Option<f64> {
        self.range_m[j * self.x.n + i]
    }

    /// The largest range on the grid and its (i, j).
    pub fn best(&self) -> Option<(usize, usize, f64)> {
        let mut best: Option<(usize, usize, f64)> = None;
        for j in 0..self.y.n {
            for i in 0..self.x.n {
                if let Some(r) = self.at(i, j)
                    && best.is_none_or(|b| r > b.2)
                {
                    best = Some((i, j, r));
                }
            }
        }
        best
    }
}

/// How many independent chains of rows a q-optimised map is cut into (see [`range_map`]).
pub(crate) const MAP_BLOCKS: usize = 4;

/// One grid point: the range and first contact (None: cannot be thrown), and the q(0) used.
type Cell = (Option<(f64, End)>, f64);

/// The best q(0) of every cell of a grid row, and the flights used. All cells are searched together, so
/// each round is one batch: from a start (the optimum of the cell above, or for a first row the best of a
/// coarse scan from -40 to 40 deg/s), three points `h` apart; while the middle one is not
/// the best, the three move by `h` towards the better side; then the vertex of the parabola through them, and
/// `h` shrinks from 8 to 2 deg/s (the range is flat at its optimum: a vertex within 0.2 deg/s of it is within
/// 0.1 mm in range). A cell where a point cannot be flown falls back to [`search`].
fn optimise_q_row(
    model: &dyn AeroModel,
    row: &[Release],
    above: Option<&[f64]>,
    env: &Environment,
) -> (Vec<Cell>, usize) {
    let mut s = QRow { model, row, env, flights: 0, failed: vec![false; row.len()], best: vec![None; row.len()] };
    // The start: the optimum of the cell above, or for a first row the best of a coarse scan of q(0).
    let starts: Vec<f64> = match above {
        Some(a) => a.to_vec(),
        None => s.scan(),
    };
    let mut q = starts.clone();
    for h in [8.0, 2.0] {
        s.walk(&mut q, h);
    }
    // The final q of each cell, flown; the best point seen wins if it is further.
    let finals: Vec<(usize, f64)> = (0..row.len()).filter(|&i| !s.failed[i]).map(|i| (i, q[i])).collect();
    let got = s.fly(&finals);
    for (&(i, qi), g) in finals.iter().zip(got) {
        match g {
            Some(r) if s.best[i].is_none_or(|b| r.0 >= b.0) => s.best[i] = Some((r.0, r.1, qi)),
            Some(_) => {}
            None => s.failed[i] = true,
        }
    }
    let cells = (0..row.len())
        .map(|i| match s.best[i] {
            Some((r, e, qi)) if !s.failed[i] => (Some((r, e)), qi),
            _ => {
                let start = Release { pitch_rate_dps: starts[i], ..row[i] };
                let (best, used, _) = search(model, &start, env, &[Var::PitchRate], Accept::Any, 60);
                s.flights += used + 1;
                (range_of(model, &best, env), best.pitch_rate_dps)
            }
        })
        .collect();
    (cells, s.flights)
}

/// The search of one map row's best q(0): the row, the flights so far, the cells that failed, and the best
/// point seen in each cell (range, first contact, q).
struct QRow<'a> {
    model: &'a dyn AeroModel,
    row: &'a [Release],
    env: &'a Environment,
    flights: usize,
    failed: Vec<bool>,
    best: Vec<Option<(f64, End, f64)>>,
}

impl QRow<'_> {
    /// Flies cell `i` of the row with q(0) `q`, for every `(i, q)`, as one batch.
    fn fly(&mut self, qs: &[(usize, f64)]) -> Vec<Option<(f64, End)>> {
        let releases: Vec<Release> = qs.iter().map(|&(i, q)| Release { pitch_rate_dps: q, ..self.row[i] }).collect();
        self.flights += releases.len();
        landings_of(self.model, &releases, self.env)
            .iter()
            .map(|o| o.landing().map(|l| (l.range_m, l.first_contact)))
            .collect()
    }

    /// Each cell's best q(0) of a coarse scan from -40 to 40 deg/s (its own q(0) where none flies).
    fn scan(&mut self) -> Vec<f64> {
        const SCAN: [f64; 5] = [-40.0, -20.0, 0.0, 20.0, 40.0];
        let n = self.row.len();
        let points: Vec<(usize, f64)> = (0..n).flat_map(|i| SCAN.map(|q| (i, q))).collect();
        let got = self.fly(&points);
        (0..n)
            .map(|i| {
                let scan = &got[SCAN.len() * i..SCAN.len() * (i + 1)];
                let k = (0..SCAN.len())
                    .filter(|&k| scan[k].is_some())
                    .max_by(|&a, &b| scan[a].map_or(f64::MIN, |r| r.0).total_cmp(&scan[b].map_or(f64::MIN, |r| r.0)));
                k.map_or(self.row[i].pitch_rate_dps, |k| SCAN[k])
            })
            .collect()
    }

    /// Three points `h` apart around each cell's q, moved by `h` towards the better side while the middle
    /// one is not the best, then the vertex of the parabola through them (at most 16 rounds, a batch each).
    fn walk(&mut self, q: &mut [f64], h: f64) {
        let [lo, hi] = Var::PitchRate.spec().limits;
        let mut active: Vec<usize> = (0..self.row.len()).filter(|&i| !self.failed[i]).collect();
        for _ in 0..16 {
            if active.is_empty() {
                break;
            }
            let points: Vec<(usize, f64)> =
                active.iter().flat_map(|&i| [-h, 0.0, h].map(|d| (i, (q[i] + d).clamp(lo, hi)))).collect();
            let got = self.fly(&points);
            let mut still = Vec::new();
            for (k, &i) in active.iter().enumerate() {
                let (Some(a), Some(b), Some(c)) = (got[3 * k], got[3 * k + 1], got[3 * k + 2]) else {
                    self.failed[i] = true;
                    continue;
                };
                for (p, r) in [(points[3 * k].1, a), (points[3 * k + 1].1, b), (points[3 * k + 2].1, c)] {
                    if self.best[i].is_none_or(|x| r.0 > x.0) {
                        self.best[i] = Some((r.0, r.1, p));
                    }
                }
                let (ra, rb, rc) = (a.0, b.0, c.0);
                if ra > rb && q[i] - h >= lo {
                    q[i] -= h;
                    still.push(i);
                } else if rc > rb && q[i] + h <= hi {
                    q[i] += h;
                    still.push(i);
                } else {
                    let curve = ra - 2.0 * rb + rc;
                    if curve < 0.0 {
                        q[i] = (q[i] + (h * 0.5 * (ra - rc) / curve).clamp(-h, h)).clamp(lo, hi);
                    }
                }
            }
            active = still;
        }
    }
}

/// What a range map does with q(0) at each grid point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapPitchRate {
    /// The release's own q(0) (or the axis's, when q(0) is an axis): a few rows are one batch.
    AsGiven,
    /// The best q(0) of each point, by a one-variable search (row by row, each row's cells together).
    Optimised,
}

/// Computes a range map on all cores, with q(0) as `pitch_rate` says. `progress(done, total)` is called
/// from worker threads as rows finish.
pub fn range_map(
    model: &dyn AeroModel,
    env: &Environment,
    grid: &MapGrid,
    pitch_rate: MapPitchRate,
    progress: &dyn crate::progress::Progress,
) -> Result<RangeMap, MapError> {
    let MapGrid { base, x, y } = *grid;
    if x.var == y.var {
        return Err(MapError::SameAxes(x.var));
    }
    if pitch_rate == MapPitchRate::Optimised && (x.var == Var::PitchRate || y.var == Var::PitchRate) {
        return Err(MapError::PitchRateTwice);
    }
    let (cells, flights) = match pitch_rate {
        MapPitchRate::AsGiven => map_as_given(model, env, grid, progress),
        MapPitchRate::Optimised => map_optimising_q(model, env, grid, progress),
    };
    if progress.cancelled() {
        return Err(MapError::Cancelled);
    }
    Ok(RangeMap {
        x,
        y,
        range_m: cells.iter().map(|c| c.0.map(|v| v.0)).collect(),
        first_contact: cells.iter().map(|c| c.0.map(|v| v.1)).collect(),
        pitch_rate_dps: (pitch_rate == MapPitchRate::Optimised).then(|| cells.iter().map(|c| c.1).collect()),
        base,
        flights,
    })
}

/// A map's grid: the release the other variables come from, and the axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapGrid {
    /// The release the other variables come from.
    pub base: Release,
    /// Columns.
    pub x: Axis,
    /// Rows.
    pub y: Axis,
}

impl MapGrid {
    /// The releases of row `j`.
    fn row(&self, j: usize) -> Vec<Release> {
        (0..self.x.n)
            .map(|i| {
                let mut r = self.base;
                self.x.var.set(&mut r, self.x.value(i));
                self.y.var.set(&mut r, self.y.value(j));
                r
            })
            .collect()
    }
}

/// About how many flights a batch of the q-fixed map flies: whole rows, enough of them that the lanes left
/// idle at a batch's end (its last flights finishing one by one) are few against the flights, and few enough
/// that a cancel is seen within a few rows.
const MAP_BATCH_FLIGHTS: usize = 512;

/// Every cell of the grid as given, a few whole rows a batch ([`MAP_BATCH_FLIGHTS`]), the batches on all
/// cores; and the flights.
fn map_as_given(
    model: &dyn AeroModel,
    env: &Environment,
    grid: &MapGrid,
    progress: &dyn crate::progress::Progress,
) -> (Vec<Cell>, usize) {
    let (done, flights) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let per = (MAP_BATCH_FLIGHTS / grid.x.n.max(1)).clamp(1, grid.y.n.max(1));
    let chunks: Vec<Vec<Cell>> = (0..grid.y.n)
        .step_by(per)
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|first| {
            if progress.cancelled() {
                return Vec::new();
            }
            // The rows are one batch: the lanes stay full across the rows, idle only at the batch's end.
            let rows = first..(first + per).min(grid.y.n);
            let releases: Vec<Release> = rows.clone().flat_map(|j| grid.row(j)).collect();
            flights.fetch_add(releases.len(), Ordering::Relaxed);
            let cells: Vec<Cell> = landings_of(model, &releases, env)
                .into_iter()
                .zip(&releases)
                .map(|(l, r)| (l.landing().map(|l| (l.range_m, l.first_contact)), r.pitch_rate_dps))
                .collect();
            progress.done(done.fetch_add(rows.len(), Ordering::Relaxed) + rows.len(), grid.y.n);
            cells
        })
        .collect();
    (chunks.into_iter().flatten().collect(), flights.into_inner())
}

/// Every cell with its best q(0): row by row, each row's cells searched together in batches, starting from
/// the row above. The rows are cut into [`MAP_BLOCKS`] blocks, each a chain of rows on a thread of its own
/// (no waiting between threads until the end); each block's first row starts from a coarse scan. A fixed
/// number of blocks, not one a thread, so that the map is the same on any number of threads.
fn map_optimising_q(
    model: &dyn AeroModel,
    env: &Environment,
    grid: &MapGrid,
    progress: &dyn crate::progress::Progress,
) -> (Vec<Cell>, usize) {
    let (done, flights) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let n = grid.y.n;
    let per = n.div_ceil(MAP_BLOCKS.clamp(1, n));
    let chains: Vec<Vec<Cell>> = (0..n)
        .step_by(per)
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|first| {
            let mut cells: Vec<Cell> = Vec::with_capacity(grid.x.n * per);
            let mut above: Option<Vec<f64>> = None;
            for j in first..(first + per).min(n) {
                if progress.cancelled() {
                    break;
                }
                let (row, used) = optimise_q_row(model, &grid.row(j), above.as_deref(), env);
                flights.fetch_add(used, Ordering::Relaxed);
                above = Some(row.iter().map(|c| c.1).collect());
                cells.extend(row);
                progress.done(done.fetch_add(1, Ordering::Relaxed) + 1, n);
            }
            cells
        })
        .collect();
    (chains.into_iter().flatten().collect(), flights.into_inner())
}
