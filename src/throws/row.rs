//! One row of a throws file checked: its numbers within their limits, the attack angle from attack or
//! attitude, the date on the calendar, the landing and the names; every problem as (column, message).

use super::read::{ReadOptions, Throw};
use super::rows::BadRowKind;
use super::{ATTACK_ATTITUDE_TOLERANCE_DEG, BEHIND_LINE_LIMITS_M, DISTANCE_LIMITS_M};
use crate::flight::{End, Release};
use crate::inputs::{self, Var, Verdict};
use serde::Deserialize;
use std::fmt;

/// Whether `text` is a number written with a decimal comma (30,5), and not one as it is.
pub(super) fn has_decimal_comma(text: &str) -> bool {
    text.parse::<f64>().is_err() && text.contains(',') && text.replace(',', ".").parse::<f64>().is_ok()
}

/// One row as the csv crate and serde give it: every column as text, `None` when absent or empty.
#[derive(Debug, Default, Deserialize)]
pub(super) struct RawRow {
    athlete: Option<String>,
    date: Option<String>,
    javelin: Option<String>,
    release_speed_mps: Option<String>,
    angle_deg: Option<String>,
    attack_deg: Option<String>,
    attitude_deg: Option<String>,
    pitch_rate_dps: Option<String>,
    height_m: Option<String>,
    wind_mps: Option<String>,
    behind_line_m: Option<String>,
    distance_m: Option<String>,
    landing: Option<String>,
}

pub(super) const EXPORT_HINT: &str = "export the sheet as comma-separated CSV with decimal points";

/// A problem of one row: its column and what is wrong.
type Problem = (&'static str, BadRowKind);

/// A number from one column: finite, with the decimal point (or comma, when asked for).
fn number(column: &'static str, text: &str, opts: &ReadOptions) -> Result<f64, Problem> {
    let t = if opts.decimal_comma { text.replace(',', ".") } else { text.to_string() };
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err((column, BadRowKind::NotFinite(text.into()))),
        Err(_) if !opts.decimal_comma && has_decimal_comma(text) => {
            Err((column, BadRowKind::DecimalComma(text.into())))
        }
        Err(_) => Err((column, BadRowKind::NotANumber(text.into()))),
    }
}

/// Checks a value of a release variable against its hard limits (docs/inputs.md).
fn limited(column: &'static str, var: Var, v: f64) -> Result<f64, Problem> {
    match inputs::check(var, v) {
        // A measured speed is called what it is: the release speed VK(0) itself, not the nominal speed VN
        // the limits are written for (the same limits hold for both).
        Verdict::Refused(m) if var == Var::Speed => Err((column, BadRowKind::SpeedRefused(m))),
        Verdict::Refused(m) => Err((column, BadRowKind::Refused(m))),
        _ => Ok(v),
    }
}

/// `v` inside `[lo, hi]` (with `lower_exclusive`, above `lo`); `range` says the range in words.
fn within(
    column: &'static str,
    v: f64,
    [lo, hi]: [f64; 2],
    lower_exclusive: bool,
    range: &'static str,
) -> Result<f64, Problem> {
    if (lo..=hi).contains(&v) && !(lower_exclusive && v <= lo) {
        Ok(v)
    } else {
        Err((column, BadRowKind::Outside { value_m: v, range }))
    }
}

/// The throw a row describes, or every problem with it as (column, message).
pub(super) fn check_row(raw: &RawRow, line: usize, opts: &ReadOptions) -> Result<Throw, Vec<Problem>> {
    let mut problems = Vec::new();
    let mut need = |column: &'static str, v: &Option<String>| -> Option<f64> {
        match v.as_deref() {
            None => {
                problems.push((column, BadRowKind::NumberMissing));
                None
            }
            Some(t) => number(column, t, opts).map_err(|e| problems.push(e)).ok(),
        }
    };
    let speed = need("release_speed_mps", &raw.release_speed_mps);
    let angle = need("angle_deg", &raw.angle_deg);
    let height = need("height_m", &raw.height_m);
    let distance = need("distance_m", &raw.distance_m);
    let mut opt = |column: &'static str, v: &Option<String>| -> Option<f64> {
        v.as_deref().and_then(|t| number(column, t, opts).map_err(|e| problems.push(e)).ok())
    };
    let attack = opt("attack_deg", &raw.attack_deg);
    let attitude = opt("attitude_deg", &raw.attitude_deg);
    let pitch = opt("pitch_rate_dps", &raw.pitch_rate_dps).unwrap_or(0.0);
    let wind = opt("wind_mps", &raw.wind_mps).unwrap_or(0.0);
    let behind = opt("behind_line_m", &raw.behind_line_m).unwrap_or(0.0);
    let mut checked = |r: Result<f64, Problem>| r.map_err(|e| problems.push(e)).ok();
    let speed = speed.and_then(|v| checked(limited("release_speed_mps", Var::Speed, v)));
    let angle = angle.and_then(|v| checked(limited("angle_deg", Var::Angle, v)));
    let height = height.and_then(|v| checked(limited("height_m", Var::Height, v)));
    let distance = distance.and_then(|v| checked(within("distance_m", v, DISTANCE_LIMITS_M, true, "above 0 to 150 m")));
    checked(limited("pitch_rate_dps", Var::PitchRate, pitch));
    checked(limited("wind_mps", Var::Wind, wind));
    checked(within("behind_line_m", behind, BEHIND_LINE_LIMITS_M, false, "0 to 10 m"));
    let attack = match attack_of(attack, attitude, angle) {
        Ok(k) => k.and_then(|k| checked(Ok(k))),
        Err(e) => checked(Err(e)),
    };
    let landing = match text_fields(raw) {
        Ok(landing) => landing,
        Err(p) => {
            problems.extend(p);
            None
        }
    };
    match (speed, angle, attack, height, distance) {
        (Some(speed), Some(angle), Some(attack), Some(height), Some(distance)) if problems.is_empty() => Ok(Throw {
            line,
            athlete: raw.athlete.clone().unwrap_or_else(|| "athlete".into()),
            date: raw.date.clone(),
            javelin: raw.javelin.clone(),
            release: Release {
                speed_mps: speed,
                speed_kind: crate::flight::SpeedKind::AtRelease,
                angle_deg: angle,
                attack_deg: attack,
                pitch_rate_dps: pitch,
                height_m: height,
                wind_mps: wind,
            },
            behind_line_m: behind,
            distance_m: distance,
            landing,
        }),
        _ => Err(problems),
    }
}

/// alpha_K(0) from the row's attack angle, or from its attitude and release angle; an error where they
/// disagree or neither is given (`None`: it cannot be had, and another column says why).
fn attack_of(attack: Option<f64>, attitude: Option<f64>, angle: Option<f64>) -> Result<Option<f64>, Problem> {
    match (attack, attitude, angle) {
        (Some(k), Some(th), Some(psi)) if (th - psi - k).abs() > ATTACK_ATTITUDE_TOLERANCE_DEG => {
            Err(("attitude_deg", BadRowKind::AttackDisagrees { attitude_deg: th, angle_deg: psi, attack_deg: k }))
        }
        (Some(k), _, _) => limited("attack_deg", Var::Attack, k).map(Some),
        (None, Some(th), Some(psi)) => limited("attitude_deg", Var::Attack, th - psi).map(Some),
        (None, None, _) => Err(("attack_deg", BadRowKind::AttackMissing)),
        (None, Some(_), None) => Ok(None),
    }
}

/// The row's text columns checked (date, landing, names): the landing recorded, or the problems.
fn text_fields(raw: &RawRow) -> Result<Option<End>, Vec<Problem>> {
    let mut problems = Vec::new();
    if let Some(d) = &raw.date
        && let Err(why) = date_problem(d)
    {
        problems.push(("date", BadRowKind::NotADate { text: d.clone(), why }));
    }
    let landing = match raw.landing.as_deref().map(str::to_ascii_lowercase).as_deref() {
        None => None,
        Some("tip") => Some(End::Tip),
        Some("tail") => Some(End::Tail),
        Some(_) => {
            problems.push(("landing", BadRowKind::NotALanding(raw.landing.clone().unwrap_or_default())));
            None
        }
    };
    for (column, text) in [("athlete", &raw.athlete), ("javelin", &raw.javelin)] {
        if let Some(p) = text.as_deref().and_then(crate::text::text_problem) {
            problems.push((column, BadRowKind::Text(p)));
        }
    }
    if problems.is_empty() { Ok(landing) } else { Err(problems) }
}

/// Why a text is not a date of the calendar written YYYY-MM-DD.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DateProblem {
    /// Not written YYYY-MM-DD.
    Shape,
    /// A month outside 1 to 12.
    Month(u32),
    /// A day the month does not have.
    Day {
        /// The year (for February's days).
        year: u32,
        /// The month, 1 to 12.
        month: u32,
        /// How many days it has.
        days: u32,
    },
}

impl fmt::Display for DateProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const MONTHS: [&str; 12] = [
            "January",
            "February",
            "March",
            "April",
            "May",
            "June",
            "July",
            "August",
            "September",
            "October",
            "November",
            "December",
        ];
        match *self {
            DateProblem::Shape => f.write_str("expected one written YYYY-MM-DD"),
            DateProblem::Month(m) => write!(f, "there is no month {m} (expected 01 to 12)"),
            DateProblem::Day { year, month, days } => {
                write!(f, "{} {year} has days 01 to {days}", MONTHS[(month as usize).clamp(1, 12) - 1])
            }
        }
    }
}

/// Why `s` is not a date of the calendar written YYYY-MM-DD (the Gregorian calendar: February has 29 days
/// in a year divisible by 4, except a century not divisible by 400).
fn date_problem(s: &str) -> Result<(), DateProblem> {
    let b = s.as_bytes();
    let digits = |r: std::ops::Range<usize>| b[r].iter().all(u8::is_ascii_digit);
    if b.len() != 10 || b[4] != b'-' || b[7] != b'-' || !digits(0..4) || !digits(5..7) || !digits(8..10) {
        return Err(DateProblem::Shape);
    }
    // Ten ASCII bytes, every one a digit but the dashes: the slices are on character boundaries.
    let number = |r: std::ops::Range<usize>| s[r].parse::<u32>().unwrap_or(0);
    let (year, month, day) = (number(0..4), number(5..7), number(8..10));
    if !(1..=12).contains(&month) {
        return Err(DateProblem::Month(month));
    }
    let leap = year % 4 == 0 && (year % 100 != 0 || year % 400 == 0);
    let days = match month {
        2 if leap => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    };
    if (1..=days).contains(&day) { Ok(()) } else { Err(DateProblem::Day { year, month, days }) }
}
