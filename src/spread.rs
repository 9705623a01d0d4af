//! Release variability (docs/variability.md): the spread of range when the release scatters, the chance of a
//! valid (tip-first) throw, the expected score, and the robust optimum that maximises it.
//!
//! Each draw's random numbers depend only on the seed, the draw's index and the variable (a counter-based
//! generator, [`normal`]), so the same seed gives the same numbers on any number of threads, and a robust
//! search can use the same draws for every candidate (common random numbers). The draws fly through the
//! batch path: a spread's in chunks on all cores, each chunk drawn and flown as one batch on its thread
//! ([`crate::batch::fly_many`]); a robust search's candidates through [`crate::batch::fly_many_par`].

use crate::aero::AeroModel;
use crate::batch::Outcome;
use crate::dsc::{self, DscOptions};
use crate::flight::{Environment, FlightError, Release};
use crate::inputs::{self, PerVar, Var};
use crate::optimise::{self, OptimiseOptions};
use serde::Serialize;
use std::collections::BTreeMap;

/// The variability docs/bench.md evaluates javelins under: sd speed 0.3 m/s, angle 2 deg, attack 3 deg,
/// pitch rate 5 deg/s.
pub const DEFAULT_SD: PerVar =
    PerVar::new().with(Var::Speed, 0.3).with(Var::Angle, 2.0).with(Var::Attack, 3.0).with(Var::PitchRate, 5.0);
/// The most draws a spread takes (every draw is kept for the screens: about 100 bytes each).
pub const MAX_DRAWS: usize = 1_000_000;
/// The most draws a candidate of the robust search takes (each candidate flies them all).
pub(crate) const MAX_ROBUST_DRAWS: usize = 100_000;

/// SplitMix64's finaliser: a bijective mix of 64 bits (Steele, Lea and Flood 2014).
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A uniform number in (0, 1) from 64 random bits.
fn unit(bits: u64) -> f64 {
    ((bits >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// The standard normal deviate of draw `index`, variable `k`, for `seed`: a function of the three alone
/// (Box-Muller on two counter-based uniforms).
pub fn normal(seed: u64, index: u64, k: u64) -> f64 {
    let base = mix(seed ^ mix(index.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ mix(k.wrapping_add(0x632b_e59b_d9b4_e019))));
    let (u1, u2) = (unit(mix(base)), unit(mix(base ^ 0xd6e8_feb8_6659_fd93)));
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The `n` releases of a spread around `base`: each named variable drawn from a normal distribution with its
/// standard deviation, independently. Drawn on all cores (each draw's numbers depend only on the seed, its
/// index and the variable, so the draws are the same on any number of threads).
pub fn draws(base: &Release, sd: &PerVar, n: usize, seed: u64) -> Vec<Release> {
    use rayon::prelude::*;
    (0..n as u64).into_par_iter().map(|i| draw(base, sd, seed, i)).collect()
}

/// Draw `index` of the draws of `seed` around `base`.
fn draw(base: &Release, sd: &PerVar, seed: u64, index: u64) -> Release {
    shifted_by(base, sd, sd.iter().map(|(var, s)| shift(var, s, seed, index)))
}

/// The shift of each variable of `sd` in each of the `n` draws (in the order of [`Var::ALL`]): standard
/// deviation x deviate. A variable's deviates depend on the variable itself, not on the others.
pub fn shifts(sd: &PerVar, n: usize, seed: u64) -> Vec<Vec<f64>> {
    (0..n as u64).map(|i| sd.iter().map(|(var, s)| shift(var, s, seed, i)).collect()).collect()
}

/// Draw `index`'s shift of `var`, whose standard deviation is `sd`.
fn shift(var: Var, sd: f64, seed: u64, index: u64) -> f64 {
    let k = var.index() as u64;
    sd * normal(seed, index, k)
}

/// `base` with each variable of `sd` moved by its shift.
pub fn shifted(base: &Release, sd: &PerVar, shift: &[f64]) -> Release {
    shifted_by(base, sd, shift.iter().copied())
}

/// [`shifted`] with the shifts from an iterator (the spread's draws make them as they go).
fn shifted_by(base: &Release, sd: &PerVar, shift: impl IntoIterator<Item = f64>) -> Release {
    let mut r = *base;
    for ((var, _), d) in sd.iter().zip(shift) {
        var.set(&mut r, var.get(base) + d);
    }
    r
}

/// Summary statistics of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stats {
    /// Mean.
    pub mean: f64,
    /// Standard deviation (n - 1).
    pub sd: f64,
    /// 5th percentile.
    pub p05: f64,
    /// Quartile.
    pub p25: f64,
    /// Median.
    pub p50: f64,
    /// Quartile.
    pub p75: f64,
    /// 95th percentile.
    pub p95: f64,
}

/// The q-th quantile (0 to 1) of sorted values, linear between order statistics.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// [`quantile`] of values in any order (reordered): the same number, from the two order statistics it
/// needs found by selection instead of a sort of them all.
pub fn quantile_unsorted(values: &mut [f64], q: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let h = (values.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    let (_, &mut at_lo, above) = values.select_nth_unstable_by(lo, f64::total_cmp);
    // The next order statistic is the least of those above (when hi is lo + 1).
    let at_hi = if hi == lo { at_lo } else { above.iter().copied().min_by(f64::total_cmp).unwrap_or(at_lo) };
    at_lo + (h - lo as f64) * (at_hi - at_lo)
}

impl Stats {
    /// The statistics of `values`; `None` when there are none. The mean is taken about the first value, so
    /// that equal values give exactly that value and a standard deviation of exactly 0.
    pub fn of(values: &[f64]) -> Option<Stats> {
        Stats::of_sorted(values, &sorted_by_total_cmp(values))
    }

    /// [`Stats::of`] with `values` already sorted into `sorted` (by `f64::total_cmp`).
    fn of_sorted(values: &[f64], sorted: &[f64]) -> Option<Stats> {
        let first = *values.first()?;
        let n = values.len() as f64;
        let mean = first + values.iter().map(|v| v - first).sum::<f64>() / n;
        let sd = if values.len() > 1 {
            (values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0)).sqrt()
        } else {
            0.0
        };
        let q = |p| quantile(sorted, p);
        Some(Stats { mean, sd, p05: q(0.05), p25: q(0.25), p50: q(0.5), p75: q(0.75), p95: q(0.95) })
    }
}

/// `values` in the order of `f64::total_cmp`: what `sort_unstable_by(f64::total_cmp)` gives (unstable is
/// enough: numbers that total_cmp calls equal have the same bits), found faster. Each number becomes the
/// integer total_cmp itself compares (its bits, the magnitude's flipped when negative), the integers are
/// sorted on all cores, and each becomes its number again (the flip undoes itself).
fn sorted_by_total_cmp(values: &[f64]) -> Vec<f64> {
    use rayon::prelude::*;
    let flip = |b: i64| b ^ (((b >> 63) as u64) >> 1) as i64;
    let mut keys: Vec<i64> = values.iter().map(|v| flip(v.to_bits() as i64)).collect();
    keys.par_sort_unstable();
    keys.into_iter().map(|k| f64::from_bits(flip(k) as u64)).collect()
}

/// One draw and what became of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Draw {
    /// The release drawn.
    pub release: Release,
    /// What became of it: landed, refused (outside the hard limits, part of the javelin at or below the
    /// ground, a throw that comes down behind the thrower) or failed (the model's error).
    pub outcome: Outcome,
}

/// A spread of range (the JSON keys of docs/variability.md).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spread {
    /// Draws.
    pub n: usize,
    /// The seed.
    pub seed: u64,
    /// The standard deviations, by variable.
    pub sd: BTreeMap<String, f64>,
    /// Range over all flown draws.
    pub range_m: Option<Stats>,
    /// Range over the tip-first draws.
    pub valid_range_m: Option<Stats>,
    /// Tip-first draws / n.
    pub p_valid: f64,
    /// Refused draws / n: releases that cannot be thrown.
    pub p_refused: f64,
    /// Failed draws / n: thrown, but the model or the integration failed (never for the bundled tables).
    pub p_failed: f64,
    /// The first failed draw's error, in words.
    #[serde(serialize_with = "crate::text::display_or_null")]
    pub first_failure: Option<FlightError>,
    /// The mean over all n draws of the range when tip first and 0 otherwise (a foul scores nothing), m.
    pub score_m: f64,
    /// Every draw, for screens and plots.
    #[serde(skip)]
    pub draws: Vec<Draw>,
    /// The 20, 40, 60 and 80% points of the tip-first ranges (NaN when there are none), m: the SPREAD
    /// screen's colour bands, found once here instead of by a sort on every frame.
    #[serde(skip)]
    pub valid_quintiles_m: [f64; 4],
    /// [`Spread::p10_m`], found once here (the SPREAD screen and the panel show it on every frame).
    #[serde(skip)]
    p10_m: f64,
}

impl Spread {
    /// The 10th percentile of the score (range when tip first, else 0) over all n draws, m.
    pub fn p10_m(&self) -> f64 {
        self.p10_m
    }
}

fn scores(draws: &[Draw]) -> Vec<f64> {
    draws.iter().map(|d| d.outcome.score_m()).collect()
}

/// Why a spread (or a robust optimum) could not be made. Worded in the program's own terms; the command
/// line names its flags around it.
#[derive(Debug, Clone, PartialEq)]
pub enum SpreadError {
    /// A standard deviation that is not 0 to `most` (a quarter of the variable's hard-limit span).
    BadSd {
        /// The variable.
        var: Var,
        /// The standard deviation given.
        sd: f64,
        /// The largest allowed.
        most: f64,
    },
    /// A number of draws outside `allowed`.
    BadDraws {
        /// Draws asked for.
        n: usize,
        /// The range allowed.
        allowed: [usize; 2],
    },
    /// The centre release itself cannot be thrown.
    Refused(inputs::ReleaseProblems),
    /// The robust search's start, the nominal optimum, could not be found.
    Optimise(optimise::OptimiseError),
    /// The work was no longer wanted.
    Cancelled,
}

impl std::fmt::Display for SpreadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SpreadError::BadSd { var, sd, most } => write!(
                f,
                "a standard deviation of 0 to {} {} is expected for {var}, found {}",
                crate::text::num(*most),
                var.spec().unit,
                crate::text::num(*sd)
            ),
            SpreadError::BadDraws { n, allowed: [lo, hi] } => write!(f, "{n} draws: expected {lo} to {hi}"),
            SpreadError::Refused(p) => write!(f, "the release itself cannot be thrown: {p}"),
            SpreadError::Optimise(e) => write!(f, "{e}"),
            SpreadError::Cancelled => f.write_str("the spread was cancelled"),
        }
    }
}

impl std::error::Error for SpreadError {}

/// Checks the standard deviations: finite, 0 or more, at most a quarter of the variable's hard-limit span
/// (a wider spread is not a scatter around a release).
pub(crate) fn check_sd(sd: &PerVar) -> Result<(), SpreadError> {
    for (var, s) in sd.iter() {
        let spec = var.spec();
        let most = (spec.limits[1] - spec.limits[0]) / 4.0;
        if !(s.is_finite() && s >= 0.0 && s <= most) {
            return Err(SpreadError::BadSd { var, sd: s, most });
        }
    }
    Ok(())
}

/// Flies the draws (on all cores): what became of each, and the first failed flight's error.
pub(crate) fn fly_draws(
    model: &dyn AeroModel,
    releases: &[Release],
    env: &Environment,
) -> (Vec<Outcome>, Option<FlightError>) {
    optimise::outcomes(model, releases, env, optimise::Threads::All)
}

/// The draws of a spread: the standard deviations, how many, and the seed (the same seed gives the same
/// draws on any number of threads).
#[derive(Debug, Clone, Copy)]
pub struct Draws<'a> {
    /// A standard deviation per variable.
    pub sd: &'a PerVar,
    /// How many draws, 1 to [`MAX_DRAWS`].
    pub n: usize,
    /// The seed.
    pub seed: u64,
}

/// The spread of range around `base`.
pub fn spread(
    model: &dyn AeroModel,
    base: &Release,
    env: &Environment,
    d: Draws<'_>,
    progress: &dyn crate::progress::Progress,
) -> Result<Spread, SpreadError> {
    let Draws { sd, n, seed } = d;
    check_sd(sd)?;
    if !(1..=MAX_DRAWS).contains(&n) {
        return Err(SpreadError::BadDraws { n, allowed: [1, MAX_DRAWS] });
    }
    if let Err(refusals) = inputs::check_release(base) {
        return Err(SpreadError::Refused(refusals));
    }
    let (draws, first_failure) = draw_and_fly(model, base, env, d, progress)?;
    Ok(Spread { first_failure, ..summarise(draws, sd, seed) })
}

/// Draws made and flown between two looks at the spread's progress: a chunk is drawn and flown as one batch
/// on one thread, the chunks on all cores (64 lane groups: docs/performance-log.md).
pub const PROGRESS_CHUNK: usize = 1024;

/// The draws of `d` around `base`, each made and flown in the chunk it falls in, the chunks on all cores (no
/// pass that waits for all the draws before the flights, nor for a group of chunks before the next): every
/// draw and what became of it, in order, and the first failed flight's error.
fn draw_and_fly(
    model: &dyn AeroModel,
    base: &Release,
    env: &Environment,
    Draws { sd, n, seed }: Draws<'_>,
    progress: &dyn crate::progress::Progress,
) -> Result<(Vec<Draw>, Option<FlightError>), SpreadError> {
    use rayon::prelude::*;
    let done = crate::progress::Tally::new();
    // Every slot is written by its chunk below (`outcomes` gives an outcome a release). Filled first on all
    // cores, so that the pages are touched there and not on one thread (a fill on one thread made a spread of
    // 100 000 about 3% slower); written in place, the chunks need no copy of them all at the end.
    let mut all = Vec::new();
    rayon::iter::repeat_n(Draw { release: *base, outcome: Outcome::Refused }, n).collect_into_vec(&mut all);
    let failures: Vec<Result<Option<FlightError>, SpreadError>> = all
        .par_chunks_mut(PROGRESS_CHUNK)
        .enumerate()
        .map(|(c, out)| {
            if progress.cancelled() {
                return Err(SpreadError::Cancelled);
            }
            let first = (c * PROGRESS_CHUNK) as u64;
            let releases: Vec<Release> = (first..first + out.len() as u64).map(|i| draw(base, sd, seed, i)).collect();
            let (outcomes, failure) = optimise::outcomes(model, &releases, env, optimise::Threads::This);
            debug_assert_eq!(outcomes.len(), releases.len(), "an outcome a release");
            for ((slot, release), outcome) in out.iter_mut().zip(releases).zip(outcomes) {
                *slot = Draw { release, outcome };
            }
            done.add(out.len(), n, progress);
            Ok(failure)
        })
        .collect();
    let mut first_failure = None;
    for f in failures {
        first_failure = first_failure.or(f?);
    }
    Ok((all, first_failure))
}

/// The statistics of flown draws (without the first failure's error, which the flights alone know).
pub fn summarise(draws: Vec<Draw>, sd: &PerVar, seed: u64) -> Spread {
    let n = draws.len();
    let all: Vec<f64> = draws.iter().filter_map(|d| d.outcome.range_m()).collect();
    let valid: Vec<f64> = draws.iter().filter_map(|d| d.outcome.tip_first_m()).collect();
    // The two samples sorted side by side; when every landed draw came down tip first (the usual case) they
    // are the same, sorted once.
    let (sorted, all_sorted) =
        rayon::join(|| sorted_by_total_cmp(&valid), || (all.len() != valid.len()).then(|| sorted_by_total_cmp(&all)));
    let valid_quintiles_m = [1, 2, 3, 4].map(|q| quantile(&sorted, f64::from(q) / 5.0));
    let refused = draws.iter().filter(|d| d.outcome == Outcome::Refused).count();
    let failed = draws.iter().filter(|d| d.outcome == Outcome::Failed).count();
    let mut scores = scores(&draws);
    let score = scores.iter().sum::<f64>() / n.max(1) as f64;
    let p10_m = quantile_unsorted(&mut scores, 0.1);
    Spread {
        n,
        seed,
        sd: sd.iter().map(|(v, s)| (v.key().to_string(), s)).collect(),
        range_m: Stats::of_sorted(&all, all_sorted.as_ref().unwrap_or(&sorted)),
        valid_range_m: Stats::of_sorted(&valid, &sorted),
        p_valid: valid.len() as f64 / n.max(1) as f64,
        p_refused: refused as f64 / n.max(1) as f64,
        p_failed: failed as f64 / n.max(1) as f64,
        first_failure: None,
        score_m: score,
        draws,
        valid_quintiles_m,
        p10_m,
    }
}

/// What the robust search maximises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Objective {
    /// The expected score: mean of the range when tip first, 0 otherwise.
    Score,
    /// The 10th percentile of the score: nine throws in ten do at least this well.
    P10,
}

/// A release judged under the variability: the JSON object of `optimise --robust`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Judged {
    /// psi(0), deg.
    pub angle_deg: f64,
    /// alpha_K(0), deg.
    pub attack_deg: f64,
    /// q(0), deg/s.
    pub pitch_rate_dps: f64,
    /// The expected score, m.
    pub score_m: f64,
    /// P(tip first).
    pub p_valid: f64,
    /// The 10th percentile of the score, m.
    pub p10_m: f64,
    /// The nominal range of the release itself (no scatter), m.
    pub range_m: f64,
    /// Draws refused / n.
    pub p_refused: f64,
    /// Draws whose flight failed / n (the model's errors).
    pub p_failed: f64,
    /// The first failed draw's error, in words.
    #[serde(serialize_with = "crate::text::display_or_null")]
    pub first_failure: Option<FlightError>,
}

/// The robust optimum beside the nominal one.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustOptimum {
    /// The release that maximises the objective.
    pub robust: Judged,
    /// The nominal optimum (best single release) under the same draws.
    pub nominal: Judged,
    /// The objective.
    pub objective: Objective,
    /// Flights flown by the robust search (draws x candidates).
    pub flights: usize,
    /// Candidates the search judged.
    pub candidates: usize,
}

/// Judges `release` under `sd` with the draws of `seed` (the same for every release: common random numbers).
pub fn judge(model: &dyn AeroModel, release: &Release, env: &Environment, sd: &PerVar, n: usize, seed: u64) -> Judged {
    // A release that cannot be thrown scores nothing and is never valid.
    let s = spread(model, release, env, Draws { sd, n, seed }, &|_, _| {})
        .unwrap_or_else(|_| summarise(Vec::new(), sd, seed));
    let range = optimise::range_of(model, release, env).map_or(f64::NAN, |r| r.0);
    Judged {
        angle_deg: release.angle_deg,
        attack_deg: release.attack_deg,
        pitch_rate_dps: release.pitch_rate_dps,
        score_m: s.score_m,
        p_valid: s.p_valid,
        p10_m: s.p10_m(),
        range_m: range,
        p_refused: s.p_refused,
        p_failed: s.p_failed,
        first_failure: s.first_failure,
    }
}

/// What a robust search judges a candidate by: the scatter, the draws (common to every candidate) and what
/// it maximises.
#[derive(Debug, Clone, Copy)]
pub struct RobustSearch<'a> {
    /// The standard deviations.
    pub sd: &'a PerVar,
    /// Draws a candidate.
    pub n: usize,
    /// The seed of the draws.
    pub seed: u64,
    /// What is maximised.
    pub objective: Objective,
}

/// The release (free: psi(0), alpha_K(0), q(0) unless held) that maximises the expected score or its 10th
/// percentile under the variability, by DSC from the nominal optimum, with the same draws for every candidate.
pub fn robust_optimum(
    model: &dyn AeroModel,
    release: &Release,
    env: &Environment,
    search: &RobustSearch<'_>,
    opts: &OptimiseOptions,
) -> Result<RobustOptimum, SpreadError> {
    let RobustSearch { sd, n, seed, objective } = *search;
    check_sd(sd)?;
    if !(10..=MAX_ROBUST_DRAWS).contains(&n) {
        return Err(SpreadError::BadDraws { n, allowed: [10, MAX_ROBUST_DRAWS] });
    }
    let nominal = optimise::optimise(model, release, env, opts).map_err(SpreadError::Optimise)?;
    let start = release.with_technique(nominal.optimum.technique());
    let free: Vec<Var> = optimise::FREE.into_iter().filter(|v| !opts.hold.contains(v)).collect();
    let scale = |v: Var| if v == Var::PitchRate { 10.0 } else { 2.0 };
    let to_release = |y: &[f64]| {
        let mut r = start;
        for (v, yi) in free.iter().zip(y) {
            v.set(&mut r, yi * scale(*v));
        }
        r
    };
    // The standard normal deviates, drawn once: every candidate is the same draws shifted.
    let shifts = shifts(sd, n, seed);
    let value = |r: &Release| -> f64 {
        if inputs::check_release(r).is_err() {
            return f64::NEG_INFINITY;
        }
        let releases: Vec<Release> = shifts.iter().map(|d| shifted(r, sd, d)).collect();
        let (landings, _) = fly_draws(model, &releases, env);
        let mut s: Vec<f64> = landings.iter().map(Outcome::score_m).collect();
        match objective {
            Objective::Score => s.iter().sum::<f64>() / n as f64,
            Objective::P10 => quantile_unsorted(&mut s, 0.1),
        }
    };
    let y0: Vec<f64> = free.iter().map(|v| v.get(&start) / scale(*v)).collect();
    let dopts = DscOptions { initial_step: 0.5, step_tolerance: 0.02, max_evaluations: 120, shrink: 0.1 };
    let res = dsc::minimise(|y| -value(&to_release(y)), &y0, &dopts);
    let best = to_release(&res.x);
    Ok(RobustOptimum {
        robust: judge(model, &best, env, sd, n, seed),
        nominal: judge(model, &start, env, sd, n, seed),
        objective,
        flights: res.evaluations * n,
        candidates: res.evaluations,
    })
}
