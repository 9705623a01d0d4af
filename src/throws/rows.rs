//! The bad rows of a throws file: each with its line, column and message, the list that keeps the first
//! [`MAX_ROWS_SHOWN`] and counts the rest, and the errors made of them.

use super::row::DateProblem;
use serde::Serialize;
use std::fmt;

/// A bad row (or header): where, which column, what is wrong.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BadRow {
    /// The file, as named to the user.
    pub file: String,
    /// The line.
    pub line: usize,
    /// The column, when one is to blame.
    pub column: Option<String>,
    /// What is wrong, its details as data (the words, with what was expected, are made by `Display`; in JSON
    /// they are the row's `message`).
    #[serde(rename = "message", serialize_with = "as_words")]
    pub kind: BadRowKind,
    /// How the file might be read instead, when its rows look written for another locale.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hint: Option<ReadHint>,
}

fn as_words<S: serde::Serializer>(kind: &BadRowKind, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(kind)
}

/// The kinds of [`BadRow`]: what is wrong with a row, a header or the whole file (docs/throws.md).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum BadRowKind {
    /// The header row is not CSV (the CSV reader's words).
    HeaderUnreadable(String),
    /// No header row.
    Empty,
    /// The header is separated by semicolons (as written).
    HeaderSemicolons(String),
    /// A column the format does not have (its name as written).
    UnknownColumn(String),
    /// A column named twice.
    ColumnTwice,
    /// A column that is needed is not in the header.
    ColumnMissing,
    /// Neither attack_deg nor attitude_deg in the header.
    NoAttackColumn,
    /// A quote opened and not closed on its line.
    UnclosedQuote,
    /// A row that is not CSV (the CSV reader's words).
    NotCsv(String),
    /// Not as many fields as the header has columns.
    FieldCount {
        /// Fields in the row.
        found: usize,
        /// Columns in the header.
        expected: usize,
        /// The row looks split by decimal commas.
        decimal_commas: bool,
    },
    /// A row the reader cannot read (its words).
    Unreadable(String),
    /// More throws than a file may have.
    TooManyThrows(usize),
    /// No throw to fly: none in the file (`false`), or every row bad (`true`).
    NothingToFly {
        /// Every row was bad.
        every_row_bad: bool,
    },
    /// An empty field where a number is needed.
    NumberMissing,
    /// A number that is not finite (as written).
    NotFinite(String),
    /// A number written with a decimal comma (as written).
    DecimalComma(String),
    /// Not a number (as written).
    NotANumber(String),
    /// A release variable outside its hard limits (docs/inputs.md).
    Refused(crate::inputs::InputProblem),
    /// The measured release speed VK(0) outside the speed's hard limits.
    SpeedRefused(crate::inputs::InputProblem),
    /// A distance outside its range.
    Outside {
        /// The value, m.
        value_m: f64,
        /// The range in words.
        range: &'static str,
    },
    /// attack_deg disagrees with attitude_deg and angle_deg.
    AttackDisagrees {
        /// attitude_deg.
        attitude_deg: f64,
        /// angle_deg.
        angle_deg: f64,
        /// attack_deg.
        attack_deg: f64,
    },
    /// Neither attack_deg nor attitude_deg in the row.
    AttackMissing,
    /// A date that is not one of the calendar written YYYY-MM-DD.
    NotADate {
        /// As written.
        text: String,
        /// Why not.
        why: DateProblem,
    },
    /// A landing that is not tip, tail or blank (as written).
    NotALanding(String),
    /// A name a screen or a terminal cannot show as it is.
    Text(crate::aero::TextProblem),
    /// The throw's flight failed.
    Flight(crate::flight::FlightError),
    /// The javelin of the row could not be had (the words of why); `named` when the row names it.
    Javelin {
        /// Why not.
        why: String,
        /// The row names its javelin (else it is the default one).
        named: bool,
    },
}

impl fmt::Display for BadRowKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use super::{ATTACK_ATTITUDE_TOLERANCE_DEG, COLUMNS, MAX_THROWS, REQUIRED};
        use crate::text::{num, printable};
        const EXPORT_HINT: &str = super::row::EXPORT_HINT;
        match self {
            BadRowKind::HeaderUnreadable(e) => write!(f, "the header row cannot be read: {e}"),
            BadRowKind::Empty => {
                write!(f, "the file is empty: expected a header row naming the columns ({})", REQUIRED.join(", "))
            }
            BadRowKind::HeaderSemicolons(header) => write!(
                f,
                "the header is separated by semicolons ('{header}'), as spreadsheets write CSV in many locales: \
                    {EXPORT_HINT}, or read it as separated by semicolons (with decimal commas if numbers are written \
                    30,5)"
            ),
            BadRowKind::UnknownColumn(h) => {
                write!(f, "unknown column '{}'; the columns are {}", printable(h), COLUMNS.join(", "))
            }
            BadRowKind::ColumnTwice => f.write_str("the column is named twice"),
            BadRowKind::ColumnMissing => f.write_str("this column is needed and the header does not have it"),
            BadRowKind::NoAttackColumn => {
                f.write_str("one of attack_deg (alpha_K(0)) or attitude_deg (theta(0)) is needed")
            }
            BadRowKind::UnclosedQuote => {
                f.write_str("a quote (\") opens this field and is not closed on the line: close it, or remove it")
            }
            BadRowKind::NotCsv(e) => write!(f, "cannot be read as CSV: {e}"),
            BadRowKind::FieldCount { found, expected, decimal_commas } => {
                write!(f, "{found} fields where the header has {expected}")?;
                if *decimal_commas {
                    write!(
                        f,
                        " (numbers with decimal commas, like 30,5, split a field in two: {EXPORT_HINT}, or read it \
                            as separated by semicolons with decimal commas)"
                    )?;
                }
                Ok(())
            }
            BadRowKind::Unreadable(e) => write!(f, "cannot be read: {e}"),
            BadRowKind::TooManyThrows(n) => {
                write!(f, "{n} throws: at most {MAX_THROWS} are read at once (split the file by athlete or season)")
            }
            BadRowKind::NothingToFly { every_row_bad } => {
                let why = if *every_row_bad { "every row is bad" } else { "the file has a header and no throws" };
                write!(f, "{why}: nothing to fly")
            }
            BadRowKind::NumberMissing => f.write_str("is empty; a number is needed"),
            BadRowKind::NotFinite(t) => write!(f, "'{}' is not a finite number", printable(t)),
            BadRowKind::DecimalComma(t) => {
                write!(f, "'{}' has a decimal comma: {EXPORT_HINT}, or read it with decimal commas", printable(t))
            }
            BadRowKind::NotANumber(t) => write!(f, "'{}' is not a number", printable(t)),
            BadRowKind::Refused(p) => p.fmt(f),
            BadRowKind::SpeedRefused(p) => {
                let s = p.var.spec();
                let [lo, hi] = p.range();
                let low = if s.lower_exclusive { format!("above {lo}") } else { format!("at least {lo}") };
                write!(
                    f,
                    "the release speed VK(0) = {} {} is outside the limits: it must be {low} and at most {hi} {}",
                    num(p.value),
                    s.unit,
                    s.unit
                )
            }
            BadRowKind::Outside { value_m, range } => write!(f, "{} m is outside {range}", num(*value_m)),
            BadRowKind::AttackDisagrees { attitude_deg, angle_deg, attack_deg } => write!(
                f,
                "attitude {} deg minus angle {} deg is {} deg, but attack_deg says {} deg (they may differ by \
                    {ATTACK_ATTITUDE_TOLERANCE_DEG} deg at most)",
                num(*attitude_deg),
                num(*angle_deg),
                num(attitude_deg - angle_deg),
                num(*attack_deg)
            ),
            BadRowKind::AttackMissing => f.write_str("is empty, and so is attitude_deg: one of them is needed"),
            BadRowKind::NotADate { text, why } => write!(f, "'{}' is not a date: {why}", printable(text)),
            BadRowKind::NotALanding(t) => write!(f, "'{}' is not a landing: expected tip, tail or blank", printable(t)),
            BadRowKind::Text(why) => why.fmt(f),
            BadRowKind::Flight(e) => e.fmt(f),
            BadRowKind::Javelin { why, named: true } => f.write_str(why),
            BadRowKind::Javelin { why, named: false } => write!(f, "the javelin of rows that name none: {why}"),
        }
    }
}

/// How a file that looks written by a spreadsheet in another locale might be read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReadHint {
    /// Fields separated by semicolons, numbers with decimal commas.
    Semicolons,
    /// Numbers with decimal commas.
    DecimalComma,
}

impl fmt::Display for BadRow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.column {
            Some(c) => write!(f, "{}:{}: column {c}: {}", self.file, self.line, self.kind),
            None => write!(f, "{}:{}: {}", self.file, self.line, self.kind),
        }
    }
}

/// Why a throws file was refused: the bad rows (the first [`MAX_ROWS_SHOWN`] of them, then how many more),
/// or one problem with the whole file.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrowsError(pub BadRowList);

impl ThrowsError {
    /// The error of these bad rows (at most [`MAX_ROWS_SHOWN`] kept, the rest counted).
    pub(crate) fn of(rows: Vec<BadRow>) -> ThrowsError {
        let mut list = BadRowList::default();
        rows.into_iter().for_each(|r| list.push(r));
        ThrowsError(list)
    }

    /// The error of one bad row.
    pub(super) fn one(row: BadRow) -> ThrowsError {
        ThrowsError(BadRowList { rows: vec![row], more: 0 })
    }
}

/// Why a throws file was not read for the screens: the file itself could not be read, or what is in it was
/// refused. The screens word it; the command line has its own words for the same two cases.
#[derive(Debug, Clone, PartialEq)]
pub enum LoadError {
    /// Missing, not a regular file, too large or not text.
    File(crate::files::FileError),
    /// Its rows (or its columns) were refused.
    Rows(ThrowsError),
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoadError::File(e) => write!(f, "Throws file: {e}"),
            LoadError::Rows(e) => write!(f, "Throws file not read: {e}"),
        }
    }
}

impl std::error::Error for LoadError {}

/// The most bad rows a message names, and the most a file read keeps; the rest are counted ("and N more"),
/// so a file of a million bad rows costs no more memory than one of fifty.
pub const MAX_ROWS_SHOWN: usize = 50;

/// Bad rows (or their words) as they are found: the first [`MAX_ROWS_SHOWN`] kept, the others counted.
#[derive(Debug, Clone, PartialEq)]
pub struct BadRowList<T = BadRow> {
    /// The first ones.
    pub rows: Vec<T>,
    /// How many more there were.
    pub more: usize,
}

impl<T> Default for BadRowList<T> {
    fn default() -> Self {
        BadRowList { rows: Vec::new(), more: 0 }
    }
}

impl<T> BadRowList<T> {
    /// Keeps `row`, or counts it when the list is full.
    pub(crate) fn push(&mut self, row: T) {
        if self.rows.len() < MAX_ROWS_SHOWN { self.rows.push(row) } else { self.more += 1 }
    }

    /// True when there is none.
    pub(crate) fn is_empty(&self) -> bool {
        self.rows.is_empty() && self.more == 0
    }

    /// How many there were, those kept and those counted.
    pub fn count(&self) -> usize {
        self.rows.len() + self.more
    }
}

impl fmt::Display for ThrowsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let lines: Vec<String> = self.0.rows.iter().take(MAX_ROWS_SHOWN).map(|b| b.to_string()).collect();
        f.write_str(&lines.join("\n"))?;
        let more = self.0.count().saturating_sub(lines.len());
        if more > 0 {
            write!(f, "\nand {more} more problems (the first {} are shown)", lines.len())?;
        }
        Ok(())
    }
}

impl std::error::Error for ThrowsError {}
