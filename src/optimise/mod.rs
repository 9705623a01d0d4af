//! The best release for a thrower, the sensitivity of the range to each input, and range maps
//! (docs/optimiser.md). The thrower's VN, z(0) and wind are fixed; psi(0), alpha_K(0) and q(0) are free,
//! unless held. The search is the crate's `dsc` (Davies-Swann-Campey) on the simulator's range.
//!
//! One module a job: `flights` flies releases (one, or many through the batch) and gives their ranges and
//! sensitivities; `search` is the DSC search on the free variables, alone or many stepped together;
//! `optimum` is an optimisation from a thrower's release (its start, its search, its sensitivities); `map`
//! is the range map, with the q(0) of each row's cells searched together in `qrow`.

mod flights;
mod map;
mod optimum;
mod qrow;
mod search;

pub use flights::{Accept, Threads, landings, outcomes, range_of, ranges_and_ends, ranges_of, sensitivities};
pub use map::{Axis, MAP_BLOCKS, MapError, MapGrid, MapPitchRate, RangeMap, range_map};
pub(crate) use optimum::{Sensitivities, optimise_many_with};
pub use optimum::{optimise, optimise_many};
pub use search::{search, search_many};

use crate::flight::{End, FlightError, Technique};
use crate::inputs::{self, Var};
use serde::Serialize;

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

/// The unit of a release variable (from `help/inputs.toml`).
pub fn unit_of(v: Var) -> &'static str {
    v.spec().unit.as_str()
}

/// The scale of each free variable: one unit of the search's coordinates.
pub(crate) fn scale_of(v: Var) -> f64 {
    match v {
        Var::PitchRate => 10.0,
        _ => 2.0,
    }
}

impl Point {
    /// The technique of this release.
    pub fn technique(&self) -> Technique {
        Technique { angle_deg: self.angle_deg, attack_deg: self.attack_deg, pitch_rate_dps: self.pitch_rate_dps }
    }
}
