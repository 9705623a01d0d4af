//! The best javelin the rules allow (docs/design.md): a search over what the rules leave free, from a
//! profile. The knobs are the centre of gravity (mass moved between head and tail, the total kept), the
//! grip's place (the grip and the stations at its edges moved together), and the tail's diameter (the
//! stations behind the grip scaled by a factor that grows linearly from 1 at the grip to `tail_scale` at the
//! tail). A design is legal when it keeps every rule of its rule set, of size and of shape, and the rules of
//! construction every javelin keeps whatever its rule set; the total mass is kept. Its merit is the
//! expected score (the mean distance of tip-first throws, a tail-first landing scoring 0) at each evaluate VN's
//! optimum under the default variability, averaged over the VNs. The draws are the same for every design
//! (common random numbers), so that two designs are compared on the same throws.

use crate::aero::{AeroModel, ModelSource};
use crate::flight::Environment;
use crate::profile::{Constants, Mass, Profile};
use rayon::prelude::*;
use std::fmt;

/// Draws per VN of a design's score (fewer than evaluate's 2 000: the search compares hundreds of designs;
/// the same draws for each, so the comparison is fair).
pub const DESIGN_DRAWS: usize = 600;
/// The seed of those draws.
pub const DESIGN_SEED: u64 = 1;
/// The release height of the search, m.
pub const HEIGHT_M: f64 = 1.8;

/// What the search may change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Knobs {
    /// The centre of gravity from the tip, m.
    pub cg_from_tip_m: f64,
    /// How far the grip (and the stations at its edges) moves towards the tail, m.
    pub grip_shift_m: f64,
    /// The tail's diameters behind the grip scaled by this at the tail (1 at the grip).
    pub tail_scale: f64,
}

/// Why a design search cannot start.
#[derive(Debug, Clone, PartialEq)]
pub enum DesignError {
    /// The profile names no rule set: there are no rules to search within.
    NoRuleSet,
    /// The rule set is not in help/rules.toml.
    UnknownRuleSet(String),
    /// The starting profile breaks its rules: the search starts from a legal javelin.
    StartIllegal(Vec<crate::rules::Violation>),
    /// The starting javelin has no score (it cannot be thrown at a VN).
    StartCannotFly(NoScore),
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DesignError::NoRuleSet => {
                write!(f, "the profile names no rule_set: the search keeps to a rule set's rules")
            }
            DesignError::UnknownRuleSet(k) => write!(f, "rule set {k:?} is not in help/rules.toml"),
            DesignError::StartIllegal(v) => {
                let rules: Vec<String> = v.iter().map(|r| r.to_string()).collect();
                write!(f, "the starting profile breaks its rules ({}); start from a legal javelin", rules.join("; "))
            }
            DesignError::StartCannotFly(why) => write!(f, "the starting javelin has no optimum {why}"),
        }
    }
}

impl std::error::Error for DesignError {}

/// The knobs of `p` as it is.
pub fn knobs_of(p: &Profile) -> Knobs {
    Knobs { cg_from_tip_m: p.mass_properties().1, grip_shift_m: 0.0, tail_scale: 1.0 }
}

/// `start` changed by `k`; `None` when the change is refused: it leaves no outline (stations out of order, a
/// diameter below zero), it cannot put the CG there with the total mass kept (a part would weigh less than
/// nothing, or no part can move), or it gives a design that would not read back as a profile file (a number
/// that is not finite or outside a profile's limits). Every design the search scores and writes is one.
pub fn apply(start: &Profile, k: &Knobs) -> Option<Profile> {
    if ![k.cg_from_tip_m, k.grip_shift_m, k.tail_scale].iter().all(|v| v.is_finite()) {
        return None;
    }
    let mut p = start.clone();
    let (from, to) = (start.grip.from_tip_m, start.grip.to_tip_m);
    let edge = |x: f64| (x - from).abs() < 1e-9 || (x - to).abs() < 1e-9;
    let l = start.length_m();
    let back = to + k.grip_shift_m;
    for s in &mut p.stations {
        if edge(s[0]) {
            s[0] += k.grip_shift_m;
        }
        if s[0] > back && l > back {
            s[1] *= 1.0 + (k.tail_scale - 1.0) * (s[0] - back) / (l - back);
        }
    }
    if p.stations.windows(2).any(|w| w[1][0] <= w[0][0]) || p.stations.iter().any(|s| s[1] < 0.0) {
        return None;
    }
    p.grip.from_tip_m += k.grip_shift_m;
    p.grip.to_tip_m += k.grip_shift_m;
    move_cg(&mut p, start, k.cg_from_tip_m)?;
    let mass = |q: &Profile| q.mass_properties().0;
    if !finite(&p) || (mass(&p) - mass(start)).abs() > 1e-9 * mass(start).max(1.0) {
        return None;
    }
    // The design as a profile file would read it: refused where the file would be.
    Profile::from_toml(&p.to_toml(), "design").ok()?;
    Some(p)
}

/// Whether every number of `p` is finite (a design never holds inf or NaN).
fn finite(p: &Profile) -> bool {
    let g = p.grip;
    let mass = match p.mass {
        Mass::Measured { mass_kg, cg_from_tip_m, pitch_inertia_kgm2 } => {
            vec![mass_kg, cg_from_tip_m, pitch_inertia_kgm2.unwrap_or(0.0)]
        }
        Mass::Parts { head_length_m, head_kg, shaft_kg_per_m, grip_kg } => {
            vec![head_length_m, head_kg, shaft_kg_per_m, grip_kg]
        }
    };
    let (m, cg, inertia) = p.mass_properties();
    p.stations
        .iter()
        .flatten()
        .chain(&[g.from_tip_m, g.to_tip_m, g.over_shaft_m, p.roughness_m])
        .chain(&mass)
        .chain(&[m, cg, inertia])
        .all(|v| v.is_finite())
}

/// Moves mass between the head and the tail so that the CG is at `cg`, the total mass kept; `None` when it
/// cannot be. A measured mass moves a lump from the head's middle to the tail's (0.3 m from the tail), its
/// inertia changed by it exactly; a mass of parts is rebalanced between the head and the shaft, the head's
/// mass and the shaft's mass a metre solved together so that both the total and the CG are where they must
/// be (a head that runs to the tail leaves no shaft to move mass to: the CG stays).
fn move_cg(p: &mut Profile, start: &Profile, cg: f64) -> Option<()> {
    if (cg - start.mass_properties().1).abs() < 1e-12 {
        return Some(());
    }
    match start.mass {
        Mass::Measured { mass_kg, pitch_inertia_kgm2, .. } => {
            let (_, c0, i0) = start.mass_properties();
            let (xh, xt) = (0.15, start.length_m() - 0.3);
            if xt <= xh {
                return None;
            }
            let dm = mass_kg * (cg - c0) / (xt - xh);
            // The second moment about the tip gains the lump's move; the inertia is about the new CG. An
            // inertia that was not measured stays the wall's own (the outline decides it).
            let second = i0 + mass_kg * c0 * c0 + dm * (xt * xt - xh * xh);
            let inertia = pitch_inertia_kgm2.map(|_| second - mass_kg * cg * cg);
            p.mass = Mass::Measured { mass_kg, cg_from_tip_m: cg, pitch_inertia_kgm2: inertia };
        }
        Mass::Parts { head_length_m, head_kg, shaft_kg_per_m, grip_kg } => {
            // The mass and the first moment are linear in the head's mass and the shaft's a metre: three
            // evaluations give the two-by-two system that keeps the start's mass with the CG at `cg`.
            let (m0, ..) = start.mass_properties();
            let moments = |h: f64, s: f64| {
                let mut q = p.clone();
                q.mass = Mass::Parts { head_length_m, head_kg: h, shaft_kg_per_m: s, grip_kg };
                let (m, c, _) = q.mass_properties();
                [m, m * c]
            };
            let base = moments(head_kg, shaft_kg_per_m);
            let dh = moments(head_kg + 0.01, shaft_kg_per_m);
            let ds = moments(head_kg, shaft_kg_per_m + 0.01);
            let (a11, a12) = ((dh[0] - base[0]) / 0.01, (ds[0] - base[0]) / 0.01);
            let (a21, a22) = ((dh[1] - base[1]) / 0.01, (ds[1] - base[1]) / 0.01);
            let (r1, r2) = (m0 - base[0], m0 * cg - base[1]);
            let det = a11 * a22 - a12 * a21;
            if !det.is_finite() || det.abs() < 1e-12 {
                return None;
            }
            let h = head_kg + (r1 * a22 - a12 * r2) / det;
            let s = shaft_kg_per_m + (a11 * r2 - a21 * r1) / det;
            if !(h.is_finite() && s.is_finite() && h >= 0.0 && s >= 0.0) {
                return None;
            }
            p.mass = Mass::Parts { head_length_m, head_kg: h, shaft_kg_per_m: s, grip_kg };
        }
    }
    Some(())
}

/// Every rule `p` breaks, of size and of shape. The rules of construction (`Profile::shape_checks`, the
/// universal ones) are among them whatever the rule set: every design search keeps them, even on a rule set
/// with few rules (the grip over the CG, no station behind the grip under the least tail diameter, the grip
/// at most 8 mm over the shaft, ...).
pub fn violations(p: &Profile) -> Vec<crate::rules::Violation> {
    let mut v = crate::rules::check(&p.javelin()).violations;
    v.extend(p.shape_violations());
    v
}

/// Every rule `p` breaks, of size and of shape, in words.
pub fn broken_rules(p: &Profile) -> Vec<String> {
    violations(p).iter().map(|v| v.to_string()).collect()
}

/// The fields of the rules `p` breaks (a rule's name without its numbers).
fn broken_fields(p: &Profile) -> Vec<String> {
    violations(p).into_iter().map(|v| v.field).collect()
}

/// Why a javelin has no score: the first VN at which no optimum was found, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct NoScore {
    /// The VN, m/s.
    pub speed_mps: f64,
    /// The optimiser's reason.
    pub why: crate::optimise::OptimiseError,
}

impl fmt::Display for NoScore {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "at VN {} m/s: {}", crate::text::num(self.speed_mps), self.why)
    }
}

/// A design's merit: the mean over `speeds` of the score at each VN's optimum (m); the first VN without an
/// optimum, and why, when there is one.
pub fn expected_score(model: &dyn AeroModel, speeds: &[f64], env: &Environment) -> Result<f64, NoScore> {
    // The optima of every VN searched together through the batch, then each VN's draws.
    let starts: Vec<_> = speeds.iter().map(|&vn| crate::evaluate::start(vn, HEIGHT_M)).collect();
    // (Only the optima's releases count: they are found without the sensitivities.)
    let opts = crate::optimise::OptimiseOptions::default();
    let optima =
        crate::optimise::optimise_many_with(model, &starts, env, &opts, crate::optimise::Sensitivities::Skipped);
    let scores: Vec<Result<f64, NoScore>> = speeds
        .par_iter()
        .zip(starts)
        .zip(optima)
        .map(|((&vn, start), o)| {
            let o = o.map_err(|why| NoScore { speed_mps: vn, why })?;
            let best = start.with_technique(o.optimum.technique());
            let sd = &crate::spread::DEFAULT_SD;
            Ok(crate::spread::judge(model, &best, env, sd, DESIGN_DRAWS, DESIGN_SEED).score_m)
        })
        .collect();
    let scores: Vec<f64> = scores.into_iter().collect::<Result<_, _>>()?;
    Ok(scores.iter().sum::<f64>() / scores.len().max(1) as f64)
}

/// The outcome of a design search.
#[derive(Debug, Clone, PartialEq)]
pub struct Designed {
    /// The best legal design found.
    pub profile: Profile,
    /// Its knobs.
    pub knobs: Knobs,
    /// The start's knobs.
    pub start_knobs: Knobs,
    /// The start's expected score, m.
    pub start_score_m: f64,
    /// The design's, m.
    pub score_m: f64,
    /// The rules that stop the design from going further: a small step of a knob breaks them.
    pub binding: Vec<String>,
    /// Designs scored.
    pub designs: usize,
}

/// The knobs as the search's scaled variables: 10 mm of CG, 10 mm of grip, 5 % of tail diameter a unit.
const SCALE: [f64; 3] = [0.01, 0.01, 0.05];

fn knobs_at(x: &[f64], start: &Knobs) -> Knobs {
    Knobs {
        cg_from_tip_m: start.cg_from_tip_m + x[0] * SCALE[0],
        grip_shift_m: start.grip_shift_m + x[1] * SCALE[1],
        tail_scale: start.tail_scale + x[2] * SCALE[2],
    }
}

/// Searches the legal design with the best expected score over `speeds`, from `start` (which must be
/// legal), by the Davies-Swann-Campey search on the knobs (an illegal design is worse than any legal one).
/// `progress` hears of each design scored (of at most `max_designs`).
pub fn optimise_design(
    start: &Profile,
    constants: &Constants,
    speeds: &[f64],
    max_designs: usize,
    progress: &dyn crate::progress::Progress,
) -> Result<Designed, DesignError> {
    let key = start.rule_set.clone().ok_or(DesignError::NoRuleSet)?;
    crate::rules::find(&key).ok_or_else(|| DesignError::UnknownRuleSet(key.clone()))?;
    let broken = violations(start);
    if !broken.is_empty() {
        return Err(DesignError::StartIllegal(broken));
    }
    let env = Environment::default();
    let score = |p: &Profile| {
        let m = p.model(constants, ModelSource::Made { origin: format!("a design from {}", p.name) });
        expected_score(&m, speeds, &env)
    };
    let start_knobs = knobs_of(start);
    let start_score_m = score(start).map_err(DesignError::StartCannotFly)?;
    let mut designs = 1;
    let objective = |x: &[f64]| -> f64 {
        designs += 1;
        progress.done(designs.min(max_designs), max_designs);
        let Some(p) = apply(start, &knobs_at(x, &start_knobs)) else { return 1e9 };
        if !violations(&p).is_empty() {
            return 1e9;
        }
        score(&p).map_or(1e9, |s| -s)
    };
    let opts = crate::dsc::DscOptions {
        initial_step: 1.0,
        step_tolerance: 0.02,
        max_evaluations: max_designs.saturating_sub(1).max(1),
        shrink: 0.2,
    };
    let r = crate::dsc::minimise(objective, &[0.0, 0.0, 0.0], &opts);
    let (knobs, score_m) =
        if r.value < -start_score_m { (knobs_at(&r.x, &start_knobs), -r.value) } else { (start_knobs, start_score_m) };
    let profile = apply(start, &knobs).unwrap_or_else(|| start.clone());
    Ok(Designed {
        binding: binding_rules(start, &knobs),
        profile,
        knobs,
        start_knobs,
        start_score_m,
        score_m,
        designs: r.evaluations + 1,
    })
}

/// The rules a small step of any knob from `k` would break (each once, in the order found).
fn binding_rules(start: &Profile, k: &Knobs) -> Vec<String> {
    let steps = [0.003, 0.003, 0.02];
    let mut out: Vec<String> = Vec::new();
    for (i, s) in steps.iter().enumerate() {
        for dir in [-1.0, 1.0] {
            let mut x = [0.0; 3];
            x[i] = dir * s / SCALE[i];
            let Some(p) = apply(start, &knobs_at(&x, k)) else { continue };
            for f in broken_fields(&p) {
                if !out.contains(&f) {
                    out.push(f);
                }
            }
        }
    }
    out
}
