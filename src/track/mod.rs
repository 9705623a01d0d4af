//! The release from a tracked flight (docs/track.md): a coach's video (tip and tail tracked in a
//! video-analysis tool, as a CSV of points in metres or pixels) or a lab's motion capture (a C3D file) in,
//! the release every other command takes out: VK(0), psi(0), alpha_K(0), q(0) and z(0), each with its
//! standard error.
//!
//! The method: the CG from tip and tail (the model's tip-to-CG on the line between them); the release
//! instant given, or where the hand marker parts from the grip (a change-point fit), or the first sample;
//! then, over [`WINDOW_S`] of flight after it, second-order polynomials fitted by least squares to the CG's
//! two coordinates in the throwing plane and to the javelin's inclination (Wood 1982; docs/track.md),
//! their values and slopes at the release instant giving the release, their covariance the standard errors.
//! The residuals, the fitted accelerations and the markers' spacing then say when the track is not a
//! javelin in free flight.
//!
//! Pure: the text or bytes of a file in, numbers out; no IO, and nothing in a file makes it panic.
//!
//! A module a job: `read` (the CSV and C3D readers), `error` (what is wrong with a track), `fit` (the release
//! fitted over the window after it, and what the fit says of the track), `parting` (where the hand parts
//! from the grip), `shown` (a track fitted and flown for the screens).

use serde::Serialize;
use std::fmt;

mod error;
mod fit;
mod parting;
pub mod read;
mod shown;

pub use error::{Problem, TrackError};
pub use fit::{Fitted, Geometry, Note, PlanePoint, ReleaseFrom, ReleaseValues, fit};
pub use read::{Names, Pixels, ReadOptions};
pub use shown::{LoadError, Shown};

/// The stretch of flight after release that the polynomials are fitted over, s. With 3 mm of tracking
/// noise at 240 Hz this reaches 0.1 m/s, 0.3 deg and 8 deg/s; a tenth of a second does not.
pub const WINDOW_S: f64 = 0.2;
/// The fewest samples after release that the fit takes (three coefficients, and residuals to judge them).
pub(crate) const MIN_SAMPLES: usize = 8;
/// The most samples a track may have (a minute at 1000 Hz and more): bounded work for any file.
pub(crate) const MAX_SAMPLES: usize = 200_000;

/// A point in the lab or the throwing plane, m: x and y horizontal, z up.
pub(crate) type P3 = [f64; 3];

/// Where a sample came from in its file, for messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Place {
    /// A CSV file's line (of the sample's tip row).
    Line(usize),
    /// A C3D file's frame (1-based, as the file numbers them).
    Frame(usize),
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Place::Line(l) => write!(f, "line {l}"),
            Place::Frame(n) => write!(f, "frame {n}"),
        }
    }
}

/// One instant of a track: tip, tail and (when tracked) hand, in metres, z up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackSample {
    /// Time, s.
    pub t_s: f64,
    /// The javelin's tip.
    pub tip: P3,
    /// The javelin's tail.
    pub tail: P3,
    /// The throwing hand (its marker), when tracked.
    pub hand: Option<P3>,
    /// Where in the file.
    pub at: Place,
}

/// A track read from a file: the samples in time order, and what the file said of them.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// The file's name, for messages.
    pub file: String,
    /// The samples, times strictly increasing.
    pub samples: Vec<TrackSample>,
    /// The release instant the file states (`# release_s = T` in a CSV), s.
    pub release_s: Option<f64>,
    /// What was read, in a few words ("CSV in metres", "C3D, mm, Z up, 250 Hz").
    pub kind: String,
}
