//! The parsers of flag values (clap's `value_parser`s): a map axis, the throwers' speeds, a whole number, a
//! variable, a help topic, a window size. Each error is a [`ValueError`], its words made once by `Display`
//! (clap puts them after the flag: `invalid value 'X' for '--x <X>': ...`, exit 2).

use super::args::HelpTopic;
use crate::evaluate::Speeds;
use crate::inputs::{GridError, UnknownVar, Var};
use crate::optimise::Axis;
use std::fmt;

/// Why the text of a flag's value is not a value of its kind.
#[derive(Debug, Clone, PartialEq)]
pub enum ValueError {
    /// Not `WIDTHxHEIGHT` with each 320 to 4096 (the text).
    WindowSize(String),
    /// Not a release variable.
    Var(UnknownVar),
    /// Neither `columns` nor a release variable.
    Topic(UnknownVar),
    /// Not a whole number of 0 or more (the text, trimmed).
    Whole {
        /// The text.
        text: String,
        /// What it is instead.
        kind: NotWhole,
    },
    /// Not of the form `expected` (the whole text, and the form with an example).
    Form {
        /// The text.
        text: String,
        /// The form, e.g. `VAR:FROM:TO:N, e.g. angle:20:50:31`.
        expected: &'static str,
    },
    /// A part of a `FROM:TO:N`-like value that is not a finite number.
    NotFinite {
        /// The whole text.
        text: String,
        /// Which part (`FROM`, `TO`).
        part: &'static str,
        /// The part as written.
        found: String,
    },
    /// The `N` of a `FROM:TO:N`-like value that is not a whole number.
    Count {
        /// The whole text.
        text: String,
        /// `N` as written.
        found: String,
    },
    /// A map axis the grid refuses.
    Axis {
        /// The whole text.
        text: String,
        /// Why.
        error: GridError,
    },
    /// Throwers' speeds the grid refuses.
    Speeds {
        /// The whole text.
        text: String,
        /// Why.
        error: GridError,
    },
}

/// What a text that should be a whole number of 0 or more is instead.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NotWhole {
    /// A negative number.
    Negative,
    /// A number with a fraction, or one too large.
    Fraction,
    /// Not a number at all.
    NotANumber,
}

impl fmt::Display for ValueError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ValueError::WindowSize(s) => {
                write!(f, "'{s}': expected WIDTHxHEIGHT in pixels, each 320 to 4096 (e.g. 1000x800)")
            }
            ValueError::Var(e) => e.fmt(f),
            ValueError::Topic(e) => write!(f, "{e}; or columns"),
            ValueError::Whole { text, kind: NotWhole::Negative } => {
                write!(f, "{text} is negative: expected a whole number of 0 or more")
            }
            ValueError::Whole { text, kind: NotWhole::Fraction } => {
                write!(f, "{text} is not a whole number (or too large)")
            }
            ValueError::Whole { text, kind: NotWhole::NotANumber } => {
                write!(f, "'{text}' is not a number: expected a whole number of 0 or more")
            }
            ValueError::Form { text, expected } => write!(f, "'{text}': expected {expected}"),
            ValueError::NotFinite { text, part, found } => {
                write!(f, "'{text}': {part} '{found}' is not a finite number")
            }
            ValueError::Count { text, found } => write!(f, "'{text}': N '{found}' is not a whole number"),
            ValueError::Axis { text, error } => match error {
                GridError::Order { .. } => write!(f, "'{text}': FROM and TO must be different numbers"),
                GridError::Points { n, allowed: [lo, hi] } => write!(f, "'{text}': N must be {lo} to {hi}, found {n}"),
                GridError::Outside(p) => write!(
                    f,
                    "'{text}': {} is outside the limits of {} ({})",
                    crate::text::num(p.value),
                    p.var.spec().name.to_lowercase(),
                    p.var.spec().limits_text()
                ),
            },
            ValueError::Speeds { text, error } => match error {
                GridError::Order { .. } => write!(f, "'{text}': FROM must be below TO"),
                GridError::Points { n, allowed: [lo, hi] } => write!(f, "'{text}': N must be {lo} to {hi}, found {n}"),
                GridError::Outside(p) => write!(f, "'{text}': {p}"),
            },
        }
    }
}

impl std::error::Error for ValueError {}

/// A window size `WxH`, each 320 to 4096 pixels.
pub fn parse_window_size(s: &str) -> Result<(u32, u32), ValueError> {
    let bad = || ValueError::WindowSize(s.to_string());
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (w.trim().parse().map_err(|_| bad())?, h.trim().parse().map_err(|_| bad())?);
    if (320..=4096).contains(&w) && (320..=4096).contains(&h) { Ok((w, h)) } else { Err(bad()) }
}

/// `columns` or a release variable.
pub fn parse_topic(s: &str) -> Result<HelpTopic, ValueError> {
    if s.trim() == "columns" {
        return Ok(HelpTopic::Columns);
    }
    s.trim().parse().map(HelpTopic::Var).map_err(ValueError::Topic)
}

/// A release variable by its key (`speed`, `angle`, `attack`, `pitch-rate`, `height`, `wind`).
pub fn parse_var(s: &str) -> Result<Var, ValueError> {
    s.trim().parse().map_err(ValueError::Var)
}

/// A whole number of 0 or more (`--n`, `--seed`): a negative one is refused as such, not as "an invalid digit".
pub fn parse_whole<T: std::str::FromStr>(s: &str) -> Result<T, ValueError> {
    let t = s.trim();
    t.parse().map_err(|_| {
        let kind = match t.parse::<f64>() {
            Ok(v) if v < 0.0 => NotWhole::Negative,
            Ok(_) => NotWhole::Fraction,
            Err(_) => NotWhole::NotANumber,
        };
        ValueError::Whole { text: t.to_string(), kind }
    })
}

/// A number of a `FROM:TO:N`-like flag, finite.
fn number(whole: &str, part: &'static str, t: &str) -> Result<f64, ValueError> {
    match t.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(ValueError::NotFinite { text: whole.to_string(), part, found: t.to_string() }),
    }
}

/// A count of a `FROM:TO:N`-like flag.
fn count(whole: &str, t: &str) -> Result<usize, ValueError> {
    t.trim().parse().map_err(|_| ValueError::Count { text: whole.to_string(), found: t.to_string() })
}

/// A map axis `VAR:FROM:TO:N`, checked as [`Axis::new`] checks it.
pub fn parse_axis(s: &str) -> Result<Axis, ValueError> {
    let parts: Vec<&str> = s.split(':').collect();
    let [var, from, to, n] = parts[..] else {
        return Err(ValueError::Form { text: s.to_string(), expected: "VAR:FROM:TO:N, e.g. angle:20:50:31" });
    };
    let var = parse_var(var)?;
    let (from, to, n) = (number(s, "FROM", from)?, number(s, "TO", to)?, count(s, n)?);
    Axis::new(var, from, to, n).map_err(|error| ValueError::Axis { text: s.to_string(), error })
}

/// The throwers' speeds `FROM:TO:N`, checked as [`Speeds::new`] checks them.
pub fn parse_speeds(s: &str) -> Result<Speeds, ValueError> {
    let parts: Vec<&str> = s.split(':').collect();
    let [from, to, n] = parts[..] else {
        return Err(ValueError::Form { text: s.to_string(), expected: "FROM:TO:N, e.g. 24:32:5" });
    };
    let (from, to, n) = (number(s, "FROM", from)?, number(s, "TO", to)?, count(s, n)?);
    Speeds::new(from, to, n).map_err(|error| ValueError::Speeds { text: s.to_string(), error })
}
