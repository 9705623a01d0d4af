//! What a batch gives for each release ([`Landing`], [`Outcome`]), and the lane types it can fly on
//! ([`LanePath`]).

use crate::flight::{End, FlightError};
#[cfg(target_arch = "x86_64")]
use crate::lanes::{self, Wide};
use serde::Serialize;

/// What a batch flight gives: the summary numbers that maps, searches and spreads need.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Landing {
    /// Range R: x of the first contact point, m.
    pub range_m: f64,
    /// Which end touched first.
    pub first_contact: End,
    /// Time of first contact, s.
    pub flight_time_s: f64,
    /// theta at contact, deg.
    pub landing_theta_deg: f64,
    /// Integration steps taken (not counting the landing search).
    pub steps: usize,
    /// Steps in which alpha was outside the model's table and clamped.
    pub clamped_steps: usize,
}

/// What became of one release of a batch that was checked before it flew.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// It flew and came down.
    Landed(Landing),
    /// It could not be thrown: outside the inputs' hard limits, or refused by the flight itself (see
    /// [`FlightError::is_refusal`]).
    Refused,
    /// It was thrown, but the flight failed: the model gave an error or numbers no javelin has.
    Failed,
}

impl Outcome {
    /// The outcome of a flight's result.
    pub(crate) fn of(result: &Result<Landing, FlightError>) -> Outcome {
        match result {
            Ok(l) => Outcome::Landed(*l),
            Err(e) if e.is_refusal() => Outcome::Refused,
            Err(_) => Outcome::Failed,
        }
    }

    /// The landing, when it landed.
    pub fn landing(&self) -> Option<&Landing> {
        match self {
            Outcome::Landed(l) => Some(l),
            Outcome::Refused | Outcome::Failed => None,
        }
    }

    /// The range, when it landed.
    pub fn range_m(&self) -> Option<f64> {
        self.landing().map(|l| l.range_m)
    }

    /// The range when it landed tip first (a valid throw).
    pub fn tip_first_m(&self) -> Option<f64> {
        self.landing().filter(|l| l.first_contact == End::Tip).map(|l| l.range_m)
    }

    /// What a throw scores: the range when tip first, 0 otherwise (a foul, a refusal, a failure).
    pub fn score_m(&self) -> f64 {
        self.tip_first_m().unwrap_or(0.0)
    }
}

/// The lane types a batch can fly on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LanePath {
    /// Plain arrays of `f64`: every CPU.
    Portable,
    /// Four AVX2 registers, with FMA.
    Avx2,
    /// Two AVX-512 registers (F and DQ).
    Avx512,
}

impl LanePath {
    /// Every path, narrowest first.
    pub const ALL: [LanePath; 3] = [LanePath::Portable, LanePath::Avx2, LanePath::Avx512];

    /// Whether this CPU has the path's instructions.
    pub fn available(self) -> bool {
        match self {
            LanePath::Portable => true,
            #[cfg(target_arch = "x86_64")]
            LanePath::Avx2 => <lanes::avx::Avx as Wide>::available().is_some(),
            #[cfg(target_arch = "x86_64")]
            LanePath::Avx512 => <lanes::avx512::Avx512 as Wide>::available().is_some(),
            #[cfg(not(target_arch = "x86_64"))]
            LanePath::Avx2 | LanePath::Avx512 => false,
        }
    }
}
