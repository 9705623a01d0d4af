//! What is wrong with a track: [`TrackError`] (the file, the line or frame) and its [`Problem`], worded once.

use super::{MAX_SAMPLES, MIN_SAMPLES, Place, WINDOW_S};
use std::fmt;

/// What is wrong with a track: where, and what.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackError {
    /// The file.
    pub file: String,
    /// The line or frame, when the problem has one.
    pub at: Option<Place>,
    /// What is wrong.
    pub problem: Problem,
}

/// What is wrong with a track.
#[derive(Debug, Clone, PartialEq)]
pub enum Problem {
    /// No header row before the data.
    NoHeader,
    /// A column the reader does not know.
    UnknownColumn(String),
    /// A column named twice.
    RepeatedColumn(String),
    /// A column that must be there is not.
    MissingColumn(&'static str),
    /// Both metres and pixels, or x in one and y in the other.
    MixedUnits,
    /// A row with another number of fields than the header.
    Fields {
        /// The header's.
        expected: usize,
        /// The row's.
        found: usize,
    },
    /// A value that is not a number.
    NotANumber {
        /// The column.
        column: String,
        /// The text.
        text: String,
    },
    /// A value that is not finite (NaN or infinite), or a coordinate absurdly far.
    NotFinite {
        /// The column or marker.
        what: String,
    },
    /// A point's time is below its previous one.
    TimeBackwards {
        /// The point.
        point: String,
        /// Its time here, s.
        t_s: f64,
        /// Its time before, s.
        before_s: f64,
    },
    /// A point at a time it already had.
    TimeRepeated {
        /// The point.
        point: String,
        /// The time, s.
        t_s: f64,
    },
    /// A point tracked at a time another point has, missing there.
    PointMissing {
        /// The point missing.
        point: String,
        /// The time, s.
        t_s: f64,
    },
    /// A point (or marker) named by no row (or label) of the file.
    NoSuchPoint {
        /// Which point: "tip", "tail" or "hand".
        role: &'static str,
        /// The name looked for.
        name: String,
        /// The names the file has.
        found: Vec<String>,
    },
    /// Pixel coordinates without the scale and origin that turn them into metres.
    PixelsNeedScale,
    /// A scale and origin given for a file in metres.
    ScaleForMetres,
    /// A `# release_s = T` line that is not one.
    BadReleaseLine(String),
    /// The release instant is not inside the track.
    ReleaseOutside {
        /// The release, s.
        release_s: f64,
        /// The track's first time, s.
        first_s: f64,
        /// The track's last time, s.
        last_s: f64,
    },
    /// Too few samples after the release for the fit.
    TooFewSamples {
        /// The release, s.
        release_s: f64,
        /// Samples within the window after it.
        found: usize,
    },
    /// More samples than a track may have.
    TooManySamples(usize),
    /// The C3D file could not be read.
    C3d(String),
    /// The C3D file's point units are not a length the reader knows.
    Units(String),
    /// The C3D file's frame rate is not a rate.
    FrameRate(f64),
    /// The C3D file's vertical axis (its POINT:Y_SCREEN) is not an axis.
    UpAxis(String),
    /// A C3D marker without a position at a frame (a gap in the capture).
    MarkerGap {
        /// The marker's label.
        marker: String,
    },
    /// Tip and tail at the same place: no attitude.
    NoLength,
    /// A byte that is not UTF-8 in a file that is not C3D.
    NotText,
}

impl fmt::Display for TrackError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.at {
            Some(Place::Line(l)) => write!(f, "{}:{l}: {}", self.file, self.problem),
            Some(at) => write!(f, "{}: {at}: {}", self.file, self.problem),
            None => write!(f, "{}: {}", self.file, self.problem),
        }
    }
}

impl std::error::Error for TrackError {}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use crate::text::num;
        match self {
            Problem::NoHeader => write!(f, "no header row: expected time_s,point,x_m,y_m (or x_px,y_px)"),
            Problem::UnknownColumn(c) => {
                write!(f, "unknown column '{c}': expected time_s, point, and x_m,y_m or x_px,y_px")
            }
            Problem::RepeatedColumn(c) => write!(f, "column '{c}' is named twice"),
            Problem::MissingColumn(c) => write!(f, "no column {c}: expected time_s,point,x_m,y_m (or x_px,y_px)"),
            Problem::MixedUnits => write!(f, "x and y must both be in metres (x_m,y_m) or both in pixels (x_px,y_px)"),
            Problem::Fields { expected, found } => {
                write!(f, "{found} fields where the header has {expected}")
            }
            Problem::NotANumber { column, text } => write!(f, "column {column}: '{text}' is not a number"),
            Problem::NotFinite { what } => write!(f, "{what} is not a finite number (NaN or infinite)"),
            Problem::TimeBackwards { point, t_s, before_s } => write!(
                f,
                "times out of order: {point} at {} s after {} s (each point's rows must go forward in time)",
                num(*t_s),
                num(*before_s)
            ),
            Problem::TimeRepeated { point, t_s } => write!(f, "time repeated: {point} at {} s twice", num(*t_s)),
            Problem::PointMissing { point, t_s } => {
                write!(f, "point missing: no {point} at {} s, where the other points are tracked", num(*t_s))
            }
            Problem::NoSuchPoint { role, name, found } => {
                let found = if found.is_empty() { "none".to_string() } else { found.join(", ") };
                write!(f, "no {role} point named '{name}' (the file has: {found})")
            }
            Problem::PixelsNeedScale => write!(
                f,
                "the points are in pixels (x_px,y_px): the scale (pixels per metre) and the origin (the \
                 pixel of the ground under the release) are needed to turn them into metres"
            ),
            Problem::ScaleForMetres => {
                write!(f, "the points are in metres (x_m,y_m): a scale and origin apply only to pixels")
            }
            Problem::BadReleaseLine(t) => {
                write!(f, "'{t}': expected '# release_s = T' with T the release instant in seconds")
            }
            Problem::ReleaseOutside { release_s, first_s, last_s } => write!(
                f,
                "the release at {} s is outside the track ({} to {} s)",
                num(*release_s),
                num(*first_s),
                num(*last_s)
            ),
            Problem::TooFewSamples { release_s, found } => write!(
                f,
                "too few samples after the release at {} s: {found} within {WINDOW_S} s, at least {MIN_SAMPLES} \
                 needed (film at 60 frames a second or more, and track the flight for {WINDOW_S} s)",
                num(*release_s)
            ),
            Problem::TooManySamples(n) => write!(f, "{n} samples: at most {MAX_SAMPLES} are read"),
            Problem::C3d(e) => write!(f, "not a C3D file this program reads: {e}"),
            Problem::Units(u) => write!(f, "point units '{u}': expected mm, cm or m"),
            Problem::FrameRate(r) => write!(f, "frame rate {} Hz: expected a rate above 0", num(*r)),
            Problem::UpAxis(a) => write!(f, "vertical axis '{a}': expected +X, -X, +Y, -Y, +Z or -Z"),
            Problem::MarkerGap { marker } => write!(
                f,
                "marker {marker} has no position (a gap in the capture): fill the gap, or cut the trial to \
                 the frames where the javelin's markers are all seen"
            ),
            Problem::NotText => write!(f, "not UTF-8 text, and not a C3D file (save a CSV as UTF-8)"),
            Problem::NoLength => write!(f, "tip and tail are at the same place: the javelin's attitude is unknown"),
        }
    }
}
