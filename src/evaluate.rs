//! The manufacturer's bench (docs/bench.md): a prototype against a reference javelin, thrower by
//! thrower (VN), with each one's optimum release, the gain, the landing angle, the attack margins to a flat
//! landing, the expected score and P(valid) under the default variability, and the rules.

use crate::aero::AeroModel;
use crate::flight::{End, Environment, FlightError, Release, Settings, simulate};
use crate::inputs::{self, GridError, Var};
use crate::optimise::{self, OptimiseOptions};
use crate::rules::{self, RulesReport};
use crate::spread;
use rayon::prelude::*;
use serde::Serialize;

/// Draws for the score and P(valid) at each optimum.
pub const DRAWS: usize = 2000;
/// Their seed (the same draws for both javelins: common random numbers).
pub const SEED: u64 = 1;
/// The attack margins are found to this, deg.
pub const MARGIN_TOLERANCE_DEG: f64 = 0.01;

/// The thrower speeds of an evaluation: `FROM:TO:N`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Speeds {
    /// First VN, m/s.
    pub from: f64,
    /// Last VN, m/s.
    pub to: f64,
    /// How many (1: `from` only).
    pub n: usize,
}

impl Default for Speeds {
    fn default() -> Self {
        Speeds { from: 24.0, to: 32.0, n: 5 }
    }
}

impl Speeds {
    /// `n` speeds (1 to 50) from `from` to `to` (each VN inside the hard limits, `from` below `to` when
    /// there are several).
    pub fn new(from: f64, to: f64, n: usize) -> Result<Speeds, GridError> {
        if !(1..=50).contains(&n) {
            return Err(GridError::Points { n, allowed: [1, 50] });
        }
        inputs::grid_end(Var::Speed, from)?;
        inputs::grid_end(Var::Speed, to)?;
        if n > 1 && from >= to {
            return Err(GridError::Order { from, to });
        }
        Ok(Speeds { from, to, n })
    }

    /// The speeds.
    pub fn values(&self) -> Vec<f64> {
        if self.n == 1 {
            return vec![self.from];
        }
        (0..self.n).map(|i| self.from + (self.to - self.from) * i as f64 / (self.n - 1) as f64).collect()
    }
}

/// One javelin at one VN.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AtSpeed {
    /// The optimum psi(0), deg.
    pub angle_deg: f64,
    /// The optimum alpha_K(0), deg.
    pub attack_deg: f64,
    /// The optimum q(0), deg/s.
    pub pitch_rate_dps: f64,
    /// Its range, m.
    pub range_m: f64,
    /// theta at landing, deg.
    pub landing_theta_deg: f64,
    /// How far alpha_K(0) can go down from the optimum before the landing is tail first, deg (`None`: it
    /// never is within the hard limits).
    pub attack_margin_down_deg: Option<f64>,
    /// The same, up.
    pub attack_margin_up_deg: Option<f64>,
    /// The expected score under the default variability, m.
    pub score_m: f64,
    /// P(tip first) under the default variability.
    pub p_valid: f64,
    /// The share of those draws whose flight failed (the model's errors; never for a bundled table).
    pub p_failed: f64,
    /// The first failed draw's error, in words.
    #[serde(serialize_with = "crate::text::display_or_null")]
    pub first_failure: Option<FlightError>,
}

/// One VN: both javelins and the gain.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// VN, m/s.
    pub speed_mps: f64,
    /// The prototype.
    pub model: AtSpeed,
    /// The reference.
    pub against: AtSpeed,
    /// The prototype's optimum range minus the reference's, m.
    pub gain_m: f64,
}

/// One of the two javelins an evaluation compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The javelin evaluated.
    Prototype,
    /// The javelin it is compared with.
    Reference,
}

impl Row {
    /// The figures of one side at this VN.
    pub fn at(&self, side: Side) -> &AtSpeed {
        match side {
            Side::Prototype => &self.model,
            Side::Reference => &self.against,
        }
    }
}

/// Both javelins' rules.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rules {
    /// The prototype's.
    pub model: RulesReport,
    /// The reference's.
    pub against: RulesReport,
}

/// An evaluation (the JSON keys of docs/bench.md).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// One row per VN.
    pub rows: Vec<Row>,
    /// The rules of both.
    pub rules: Rules,
    /// The prototype's name.
    #[serde(skip)]
    pub model_name: String,
    /// The reference's name.
    #[serde(skip)]
    pub against_name: String,
    /// The release height, m.
    #[serde(skip)]
    pub height_m: f64,
}

/// The thrower's starting release at VN: psi(0) 35 deg, no attack, no pitch rate, no wind.
pub fn start(vn: f64, height_m: f64) -> Release {
    Release { speed_mps: vn, height_m, ..Release::default() }
}

/// How far alpha_K(0) can move from `r` in `direction` (+1 up, -1 down) before the landing is tail first:
/// a batch of 0.5 deg steps to the hard limit, then bisection to [`MARGIN_TOLERANCE_DEG`]. `None` when it
/// stays tip first (or cannot be thrown) all the way to the limit.
pub fn attack_margin(model: &dyn AeroModel, r: &Release, env: &Environment, direction: f64) -> Option<f64> {
    attack_margins(model, &[(*r, direction)], env).pop().flatten()
}

/// [`attack_margin`] of every `(release, direction)`, found together: the releases' own landings are one
/// batch, every search's 0.5 deg steps one batch, and each round of the bisections one batch (a round of
/// fewer than eight flies one by one). The same margins as [`attack_margin`] on each.
pub fn attack_margins(model: &dyn AeroModel, tasks: &[(Release, f64)], env: &Environment) -> Vec<Option<f64>> {
    const STEP: f64 = 0.5;
    let own: Vec<Release> = tasks.iter().map(|t| t.0).collect();
    let own_ends = optimise::ranges_and_ends(model, &own, env);
    let [lo, hi] = Var::Attack.spec().limits;
    // The steps of each search, one batch for all.
    let steps: Vec<Vec<Release>> = tasks
        .iter()
        .map(|&(r, direction)| {
            let room = if direction > 0.0 { hi - r.attack_deg } else { r.attack_deg - lo };
            let steps = (room / STEP).floor().max(0.0) as usize;
            (1..=steps)
                .map(|k| Release { attack_deg: r.attack_deg + direction * STEP * k as f64, ..r })
                .chain(
                    (room > steps as f64 * STEP)
                        .then_some(Release { attack_deg: r.attack_deg + direction * room, ..r }),
                )
                .collect()
        })
        .collect();
    let needs_steps: Vec<bool> = own_ends.iter().map(|e| e.is_none_or(|e| e.1 != End::Tail)).collect();
    let all: Vec<Release> =
        steps.iter().zip(&needs_steps).filter(|(_, n)| **n).flat_map(|(s, _)| s.iter().copied()).collect();
    let mut flown_all = optimise::landings(model, &all, env, optimise::Threads::This).into_iter();
    // Each search's bracket (inside, outside), or its answer.
    let mut answer: Vec<Option<Option<f64>>> = vec![None; tasks.len()];
    let mut bracket: Vec<(f64, f64)> = vec![(0.0, 0.0); tasks.len()];
    for (i, tried) in steps.iter().enumerate() {
        if !needs_steps[i] {
            answer[i] = Some(Some(0.0));
            continue;
        }
        let flown: Vec<_> = flown_all.by_ref().take(tried.len()).collect();
        let Some(first_tail) = flown.iter().position(|l| l.landing().is_some_and(|l| l.first_contact == End::Tail))
        else {
            answer[i] = Some(None);
            continue;
        };
        // Stop at a release that cannot be thrown before any tail-first one: the margin is not reached.
        if flown[..first_tail].iter().any(|l| l.landing().is_none()) {
            answer[i] = Some(None);
            continue;
        }
        let inside = if first_tail == 0 { 0.0 } else { STEP * first_tail as f64 };
        bracket[i] = (inside, (tried[first_tail].attack_deg - tasks[i].0.attack_deg).abs());
    }
    // The bisections, a round of all of them at a time.
    loop {
        let open: Vec<usize> = (0..tasks.len())
            .filter(|&i| answer[i].is_none() && bracket[i].1 - bracket[i].0 > MARGIN_TOLERANCE_DEG / 2.0)
            .collect();
        if open.is_empty() {
            break;
        }
        let mids: Vec<f64> = open.iter().map(|&i| 0.5 * (bracket[i].0 + bracket[i].1)).collect();
        let at: Vec<Release> = open
            .iter()
            .zip(&mids)
            .map(|(&i, mid)| {
                let (r, direction) = tasks[i];
                Release { attack_deg: r.attack_deg + direction * mid, ..r }
            })
            .collect();
        for ((&i, mid), end) in open.iter().zip(mids).zip(optimise::ranges_and_ends(model, &at, env)) {
            match end.map(|e| e.1) {
                Some(End::Tail) => bracket[i].1 = mid,
                _ => bracket[i].0 = mid,
            }
        }
    }
    answer.into_iter().zip(bracket).map(|(a, b)| a.unwrap_or(Some(b.1))).collect()
}

/// Why an evaluation could not be made.
#[derive(Debug, Clone, PartialEq)]
pub enum EvaluateError {
    /// The release height is outside its hard limits.
    Height(inputs::InputProblem),
    /// A javelin's optimum at one VN could not be found.
    Optimise {
        /// The javelin's name.
        javelin: String,
        /// The thrower's VN, m/s.
        vn_mps: f64,
        /// Why.
        error: optimise::OptimiseError,
    },
    /// A javelin's optimum release could not be flown again.
    Flight {
        /// The javelin's name.
        javelin: String,
        /// The thrower's VN, m/s.
        vn_mps: f64,
        /// Why.
        error: FlightError,
    },
}

impl std::fmt::Display for EvaluateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EvaluateError::Height(p) => write!(f, "{p}"),
            EvaluateError::Optimise { javelin, vn_mps, error } => write!(f, "{javelin} at VN {vn_mps} m/s: {error}"),
            EvaluateError::Flight { javelin, vn_mps, error } => write!(f, "{javelin} at VN {vn_mps} m/s: {error}"),
        }
    }
}

impl std::error::Error for EvaluateError {}

/// One javelin at one VN: its optimum (as `optimise` finds it from [`start`]) and what follows from it.
pub fn at_speed(model: &dyn AeroModel, vn: f64, height_m: f64, env: &Environment) -> Result<AtSpeed, EvaluateError> {
    let o = optimise::optimise(model, &start(vn, height_m), env, &OptimiseOptions::default())
        .map_err(|error| EvaluateError::Optimise { javelin: model.javelin().name.clone(), vn_mps: vn, error })?;
    let best = start(vn, height_m).with_technique(o.optimum.technique());
    let margins = attack_margins(model, &[(best, -1.0), (best, 1.0)], env);
    let (down, up) = (margins.first().copied().flatten(), margins.get(1).copied().flatten());
    row_at(model, vn, (best, o.optimum.range_m), (down, up), env)
}

/// [`at_speed`] of one javelin at every VN of `vns`, together: the optima searched together through the
/// batch ([`optimise::optimise_many`]), the attack margins found together ([`attack_margins`]), the
/// spreads on all cores. The same rows as [`at_speed`] at each VN.
pub fn at_speeds(
    model: &dyn AeroModel,
    vns: &[f64],
    height_m: f64,
    env: &Environment,
) -> Vec<Result<AtSpeed, EvaluateError>> {
    let javelin = || model.javelin().name.clone();
    let starts: Vec<Release> = vns.iter().map(|&vn| start(vn, height_m)).collect();
    // (A row shows no sensitivities: the optima are found without them.)
    let opts = OptimiseOptions::default();
    let optima = optimise::optimise_many_with(model, &starts, env, &opts, optimise::Sensitivities::Skipped);
    let best: Vec<Result<Optimal, EvaluateError>> = vns
        .iter()
        .zip(optima)
        .map(|(vn, o)| match o {
            Ok(o) => Ok((start(*vn, height_m).with_technique(o.optimum.technique()), o.optimum.range_m)),
            Err(error) => Err(EvaluateError::Optimise { javelin: javelin(), vn_mps: *vn, error }),
        })
        .collect();
    let tasks: Vec<(Release, f64)> =
        best.iter().filter_map(|b| b.as_ref().ok()).flat_map(|b| [(b.0, -1.0), (b.0, 1.0)]).collect();
    let mut margins = attack_margins(model, &tasks, env).into_iter();
    let rows: Vec<_> = vns
        .iter()
        .zip(best)
        .map(|(vn, b)| (*vn, b.map(|b| (b, (margins.next().flatten(), margins.next().flatten())))))
        .collect();
    rows.into_par_iter()
        .map(|(vn, row)| {
            let (best, margins) = row?;
            row_at(model, vn, best, margins, env)
        })
        .collect()
}

/// An optimum release and its range, m.
type Optimal = (Release, f64);
/// The attack margins down and up, deg (`None`: none within the hard limits).
type Margins = (Option<f64>, Option<f64>);

/// The row of one javelin at VN `vn` from its optimum (the release and its range) and its attack margins
/// (down, up): the landing, and the score and P(valid).
fn row_at(
    model: &dyn AeroModel,
    vn: f64,
    (best, range_m): Optimal,
    (down, up): Margins,
    env: &Environment,
) -> Result<AtSpeed, EvaluateError> {
    let f = simulate(model, &best, env, &Settings::summary_only()).map_err(|error| EvaluateError::Flight {
        javelin: model.javelin().name.clone(),
        vn_mps: vn,
        error,
    })?;
    let judged = spread::judge(model, &best, env, &spread::DEFAULT_SD, DRAWS, SEED);
    Ok(AtSpeed {
        angle_deg: best.angle_deg,
        attack_deg: best.attack_deg,
        pitch_rate_dps: best.pitch_rate_dps,
        range_m,
        landing_theta_deg: f.summary.landing_theta_deg,
        attack_margin_down_deg: down,
        attack_margin_up_deg: up,
        score_m: judged.score_m,
        p_valid: judged.p_valid,
        p_failed: judged.p_failed,
        first_failure: judged.first_failure,
    })
}

/// Evaluates `model` against `against` for the throwers of `speeds`, released at `height_m`, no wind.
pub fn evaluate(
    model: &dyn AeroModel,
    against: &dyn AeroModel,
    speeds: &Speeds,
    height_m: f64,
    env: &Environment,
) -> Result<Evaluation, EvaluateError> {
    if let inputs::Verdict::Refused(m) = inputs::check(Var::Height, height_m) {
        return Err(EvaluateError::Height(m));
    }
    let vns = speeds.values();
    // Each javelin's VNs together (a batch takes one model), the two javelins on two threads.
    let (done_model, done_against) =
        rayon::join(|| at_speeds(model, &vns, height_m, env), || at_speeds(against, &vns, height_m, env));
    let mut rows = Vec::new();
    for ((vn, m), a) in vns.iter().zip(done_model).zip(done_against) {
        let (m, a) = (m?, a?);
        rows.push(Row { speed_mps: *vn, gain_m: m.range_m - a.range_m, model: m, against: a });
    }
    Ok(Evaluation {
        rules: Rules { model: rules::check(model.javelin()), against: rules::check(against.javelin()) },
        model_name: model.javelin().name.clone(),
        against_name: against.javelin().name.clone(),
        height_m,
        rows,
    })
}

/// The landing angle theta at contact over a grid of psi(0) and alpha_K(0) at one VN (q(0) 0): what the
/// report's contours show, theta = 0 being the tip-first boundary.
#[derive(Debug, Clone, PartialEq)]
pub struct LandingGrid {
    /// VN, m/s.
    pub vn: f64,
    /// psi(0) axis (columns).
    pub angles: optimise::Axis,
    /// alpha_K(0) axis (rows).
    pub attacks: optimise::Axis,
    /// theta at contact, deg, row-major (alpha outer, psi inner); `None` where the release cannot be thrown
    /// or its flight failed.
    pub theta_deg: Vec<Option<f64>>,
    /// Which end touched first at each point.
    pub first_contact: Vec<Option<End>>,
}

/// [`LandingGrid`] of `model` at `vn` on the given axes, every point through the batch path on all cores.
pub fn landing_grid(
    model: &dyn AeroModel,
    vn: f64,
    height_m: f64,
    env: &Environment,
    angles: optimise::Axis,
    attacks: optimise::Axis,
) -> LandingGrid {
    let base = start(vn, height_m);
    let releases: Vec<Release> = (0..attacks.n)
        .flat_map(|j| {
            (0..angles.n).map(move |i| {
                let mut r = base;
                angles.var.set(&mut r, angles.value(i));
                attacks.var.set(&mut r, attacks.value(j));
                r
            })
        })
        .collect();
    let outcomes = optimise::landings(model, &releases, env, optimise::Threads::All);
    LandingGrid {
        vn,
        angles,
        attacks,
        theta_deg: outcomes.iter().map(|o| o.landing().map(|l| l.landing_theta_deg)).collect(),
        first_contact: outcomes.iter().map(|o| o.landing().map(|l| l.first_contact)).collect(),
    }
}

/// Which end lands first over a grid of psi(0) and alpha_K(0) at one VN (q(0) 0): the tip-first region of a
/// javelin. Row-major (alpha outer, psi inner); `None` where the release cannot be thrown.
pub fn tip_first_region(
    model: &dyn AeroModel,
    vn: f64,
    height_m: f64,
    env: &Environment,
    angles: &optimise::Axis,
    attacks: &optimise::Axis,
) -> Vec<Option<End>> {
    let map = optimise::range_map(
        model,
        env,
        &optimise::MapGrid { base: start(vn, height_m), x: *angles, y: *attacks },
        optimise::MapPitchRate::AsGiven,
        &|_, _| {},
    );
    map.map_or_else(|_| Vec::new(), |m| m.first_contact)
}
