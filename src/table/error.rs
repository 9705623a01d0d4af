//! The problems of a model or profile file: each a [`DataError`] (file, line, field) of a [`DataKind`], its
//! words made once by `Display`.

use super::{FORMAT, RowProblem};
use crate::aero::{FieldKind, TextProblem};
use std::fmt;

/// One problem in a model file: where it is and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct DataError {
    /// The file (or a name for the text, such as `bundled:apollo-men-800`).
    pub file: String,
    /// 1-based line, when the problem has a place in the text.
    pub line: Option<usize>,
    /// The field, e.g. `aero.table[0].points[3]`.
    pub field: String,
    /// What is wrong, its details as data (the words, with what was expected, are made by `Display`).
    pub kind: DataKind,
}

/// The kinds of [`DataError`], in a model file or a profile file (docs/bad-input.md).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum DataKind {
    /// The text is not TOML of the expected shape (the reader's words, the program's type names replaced).
    Syntax(String),
    /// Another format number than this program's [`FORMAT`].
    Format {
        /// The number the file gives.
        found: i64,
    },
    /// A javelin's or its reference's number or text (the checks of a model: [`FieldKind`]).
    Field(FieldKind),
    /// A rule set that `help/rules.toml` does not have: the name the file gives (the words list the ones it
    /// has).
    RuleSet(String),
    /// A text a screen or a terminal cannot show as it is.
    Text(TextProblem),
    /// A row of a coefficient table.
    Row(RowProblem),
    /// A number outside its range (or not finite).
    OutOfRange {
        /// The value.
        value: f64,
        /// The lowest allowed.
        lo: f64,
        /// The highest allowed.
        hi: f64,
        /// Its unit.
        unit: &'static str,
    },
    /// Several tables, and this one without its air speed.
    AirspeedMissing,
    /// Tables not in increasing air speed.
    AirspeedOrder,
    /// No `[[aero.table]]`.
    NoTable,
    /// A table of fewer than two points.
    TooFewPoints {
        /// How many it has.
        found: usize,
    },
    /// A profile's grip not inside the javelin, front before back.
    GripOutside {
        /// Its front, m from the tip.
        from_tip_m: f64,
        /// Its back, m from the tip.
        to_tip_m: f64,
        /// The javelin's length (NaN when the stations do not give one), m.
        length_m: f64,
    },
    /// A profile's measured CG not inside the javelin.
    CgOutside {
        /// The CG, m from the tip.
        cg_m: f64,
        /// The javelin's length, m.
        length_m: f64,
    },
    /// A profile with both `[profile.mass]` and `[profile.parts]`.
    MassTwice,
    /// A profile with neither `[profile.mass]` nor `[profile.parts]`.
    MassMissing,
    /// A profile with too few or too many stations.
    StationCount {
        /// How many it has.
        found: usize,
        /// The most a profile may have.
        most: usize,
    },
    /// A station that is not two finite numbers (as written, shortened).
    StationNotPair(String),
    /// The first station not at the tip.
    TipNotAtZero(f64),
    /// A station not behind the one before.
    StationOrder {
        /// This station, m from the tip.
        at_m: f64,
        /// The one before, m from the tip.
        before_m: f64,
    },
    /// A station's diameter not of a javelin's size, m.
    Diameter(f64),
    /// A station farther than a javelin is long, m from the tip.
    StationPlace(f64),
}

impl fmt::Display for DataKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use crate::text::num;
        match self {
            DataKind::Syntax(words) => f.write_str(words),
            DataKind::RuleSet(given) => write!(
                f,
                "'{}' is not a rule set of help/rules.toml; expected one of {}",
                crate::text::printable(given),
                crate::rules::keys()
            ),
            DataKind::Text(p) => p.fmt(f),
            DataKind::Format { found } => write!(f, "this program reads format {FORMAT}, the file says {found}"),
            DataKind::Field(k) => k.fmt(f),
            DataKind::Row(p) => p.fmt(f),
            DataKind::OutOfRange { value, lo, hi, unit } => {
                write!(f, "must be {} to {} {unit}, found {}", num(*lo), num(*hi), num(*value))
            }
            DataKind::AirspeedMissing => {
                f.write_str("missing: every table needs airspeed_mps when there are several tables")
            }
            DataKind::AirspeedOrder => f.write_str("tables must be given in strictly increasing airspeed_mps"),
            DataKind::NoTable => f.write_str("at least one [[aero.table]] is needed"),
            DataKind::TooFewPoints { found } => write!(f, "needs at least two points, found {found}"),
            DataKind::GripOutside { from_tip_m, to_tip_m, length_m } => write!(
                f,
                "the grip must lie inside the javelin, front before back: from_tip_m {} to to_tip_m {} on a javelin \
                    of {} m",
                num(*from_tip_m),
                num(*to_tip_m),
                num(*length_m)
            ),
            DataKind::CgOutside { cg_m, length_m } => {
                write!(f, "the CG must lie inside the javelin (0 to {} m), found {}", num(*length_m), num(*cg_m))
            }
            DataKind::MassTwice => f.write_str("give [profile.mass] (measured) or [profile.parts], not both"),
            DataKind::MassMissing => f.write_str("missing: [profile.mass] (measured) or [profile.parts]"),
            DataKind::StationCount { found, most } => {
                write!(f, "needs three to {most} stations (tip, largest diameter, tail, ...), found {found}")
            }
            DataKind::StationNotPair(shown) => {
                write!(f, "expected two finite numbers [from tip m, diameter m], found {shown}")
            }
            DataKind::TipNotAtZero(x) => write!(f, "the first station is the tip, at 0 m; found {}", num(*x)),
            DataKind::StationOrder { at_m, before_m } => write!(
                f,
                "{} m comes after {} m: stations must be strictly increasing from the tip",
                num(*at_m),
                num(*before_m)
            ),
            DataKind::Diameter(d) => write!(f, "a diameter of 0 to 0.05 m is expected, found {}", num(*d)),
            DataKind::StationPlace(x) => write!(f, "a station 0 to 4 m from the tip is expected, found {}", num(*x)),
        }
    }
}

impl fmt::Display for DataError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}: {}", self.file, line, self.field, self.kind),
            None => write!(f, "{}: {}: {}", self.file, self.field, self.kind),
        }
    }
}

/// All the problems found in one file (never empty).
#[derive(Debug, Clone, PartialEq)]
pub struct DataErrors(pub Vec<DataError>);

impl fmt::Display for DataErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

impl std::error::Error for DataErrors {}
