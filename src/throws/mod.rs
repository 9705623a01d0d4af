//! Measured throws (docs/throws.md): a CSV file of releases measured on video or from a launching
//! machine, with the official distances, read and checked row by row ([`parse`]), then flown and compared,
//! summed up by athlete and by javelin, and the javelin's lift and drag fitted to the throws ([`analyse`]).
//!
//! *Architecture invariant*: no IO here. The text comes in, a report goes out; models are found through a
//! function the caller gives, so the command line, the screens and the tests share every rule.
//!
//! One module a job: `read` reads the file into [`Throw`]s and `row` checks one row; `rows` is the bad rows
//! and their list; `javelins` the javelins the rows name; `analyse` flies the throws and sums them up, with
//! each athlete's numbers in `athletes` and the fit of lift and drag in `fit`; `report` holds the report's
//! types, and `loaded` a file read for the screens.

mod analyse;
mod athletes;
mod fit;
mod javelins;
mod loaded;
mod read;
mod report;
mod row;
mod rows;

pub use analyse::{BadRows, analyse};
pub use athletes::{Scatter, athlete_scatter};
pub use fit::{FIT_LIMITS, FIT_SAMPLE, FitError, FitFailure, fit_lift_drag};
pub use javelins::{Javelins, same_javelin};
pub use loaded::Loaded;
pub use read::{ReadOptions, Throw, ThrowsFile, parse};
pub use report::{AthleteOptimum, AthleteReport, Fit, ModelReport, ReleaseStats, Report, SingleChange, ThrowResult};
pub use row::DateProblem;
pub use rows::{BadRow, BadRowKind, BadRowList, LoadError, MAX_ROWS_SHOWN, ReadHint, ThrowsError};

/// Every column a throws file may have, in the order of docs/throws.md.
pub(crate) const COLUMNS: [&str; 13] = [
    "athlete",
    "date",
    "javelin",
    "release_speed_mps",
    "angle_deg",
    "attack_deg",
    "attitude_deg",
    "pitch_rate_dps",
    "height_m",
    "wind_mps",
    "behind_line_m",
    "distance_m",
    "landing",
];

/// The columns every file must have (and one of `attack_deg`, `attitude_deg`).
pub(crate) const REQUIRED: [&str; 4] = ["release_speed_mps", "angle_deg", "height_m", "distance_m"];

/// attack_deg and attitude_deg both given may differ by this much (rounding of the two), deg.
pub(crate) const ATTACK_ATTITUDE_TOLERANCE_DEG: f64 = 0.05;
/// The official distances accepted, m (the world record is 98.48 m; old-rules javelins flew 104.80 m).
pub(crate) const DISTANCE_LIMITS_M: [f64; 2] = [0.0, 150.0];
/// How far behind the foul line the CG may be at release, m.
pub(crate) const BEHIND_LINE_LIMITS_M: [f64; 2] = [0.0, 10.0];
/// The most throws a file may have (each is flown, and each athlete optimised).
pub const MAX_THROWS: usize = 100_000;
/// A javelin needs this many throws for the fit of its lift and drag.
pub(crate) const MIN_THROWS_FOR_FIT: usize = 3;

/// VN from a measured VK(0) and psi(0): the speed/angle relation of docs/flight-model.md inverted (the
/// relation is VN less a function of psi alone, so VN is VK(0) plus that function).
pub fn nominal_speed(release_speed_mps: f64, angle_deg: f64) -> f64 {
    release_speed_mps - crate::flight::speed_angle_relation(0.0, angle_deg)
}
