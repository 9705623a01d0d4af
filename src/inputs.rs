//! The release inputs as data: names, HELP texts, usual ranges and hard limits (`help/inputs.toml`), and
//! the sets of realistic inputs (`help/presets.toml`). One source for the input checks, the HELP screens
//! and `javelin help`. Both files are compiled in.

use crate::flight::Release;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;
use std::sync::OnceLock;

/// A release variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Var {
    /// VN (or VK(0) with the speed/angle relation off), m/s.
    Speed,
    /// psi(0), deg.
    Angle,
    /// alpha_K(0), deg.
    Attack,
    /// q(0), deg/s.
    PitchRate,
    /// z(0), m.
    Height,
    /// Vw, m/s.
    Wind,
}

impl Var {
    /// All six, in the order the input screen asks for them.
    pub const ALL: [Var; 6] = [Var::Speed, Var::Angle, Var::Attack, Var::PitchRate, Var::Height, Var::Wind];

    /// The key used on the command line and in the data files.
    pub fn key(self) -> &'static str {
        match self {
            Var::Speed => "speed",
            Var::Angle => "angle",
            Var::Attack => "attack",
            Var::PitchRate => "pitch-rate",
            Var::Height => "height",
            Var::Wind => "wind",
        }
    }

    /// This variable's value in a release.
    pub fn get(self, r: &Release) -> f64 {
        match self {
            Var::Speed => r.speed_mps,
            Var::Angle => r.angle_deg,
            Var::Attack => r.attack_deg,
            Var::PitchRate => r.pitch_rate_dps,
            Var::Height => r.height_m,
            Var::Wind => r.wind_mps,
        }
    }

    /// Sets this variable in a release.
    pub fn set(self, r: &mut Release, v: f64) {
        match self {
            Var::Speed => r.speed_mps = v,
            Var::Angle => r.angle_deg = v,
            Var::Attack => r.attack_deg = v,
            Var::PitchRate => r.pitch_rate_dps = v,
            Var::Height => r.height_m = v,
            Var::Wind => r.wind_mps = v,
        }
    }

    /// Its place in [`Var::ALL`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Its description from `help/inputs.toml`.
    pub fn spec(self) -> &'static InputSpec {
        let d = data();
        &d.inputs[d.by_var[self.index()]]
    }
}

/// A number for some of the six release variables, at most one each, kept in the order of [`Var::ALL`]: the
/// standard deviations of a scatter, the values a measured throw gives. Indexed by the variable, so no
/// search and no variable twice.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PerVar {
    values: [Option<f64>; 6],
}

impl PerVar {
    /// None set.
    pub const fn new() -> Self {
        PerVar { values: [None; 6] }
    }

    /// These values with `var` set to `value` (for constants).
    pub const fn with(mut self, var: Var, value: f64) -> Self {
        self.values[var.index()] = Some(value);
        self
    }

    /// The value of `var`, when it has one.
    pub fn get(&self, var: Var) -> Option<f64> {
        self.values[var.index()]
    }

    /// The value of `var`, 0 when it has none.
    pub fn get_or_zero(&self, var: Var) -> f64 {
        self.get(var).unwrap_or(0.0)
    }

    /// Sets the value of `var`; returns the one it replaced.
    pub fn insert(&mut self, var: Var, value: f64) -> Option<f64> {
        self.values[var.index()].replace(value)
    }

    /// The variables that have a value, with it, in the order of [`Var::ALL`].
    pub fn iter(&self) -> impl Iterator<Item = (Var, f64)> + '_ {
        Var::ALL.iter().filter_map(|v| self.get(*v).map(|x| (*v, x)))
    }

    /// Each value that is set, to change in place, in the order of [`Var::ALL`].
    pub fn iter_mut(&mut self) -> impl Iterator<Item = (Var, &mut f64)> + '_ {
        Var::ALL.iter().zip(self.values.iter_mut()).filter_map(|(v, x)| x.as_mut().map(|x| (*v, x)))
    }

    /// How many variables have a value.
    pub fn len(&self) -> usize {
        self.values.iter().flatten().count()
    }

    /// True when none has.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Only the values above 0 (a scatter without the variables that do not scatter).
    pub fn positive(&self) -> PerVar {
        self.iter().filter(|(_, x)| *x > 0.0).collect()
    }
}

/// From pairs; a later pair for the same variable wins.
impl FromIterator<(Var, f64)> for PerVar {
    fn from_iter<I: IntoIterator<Item = (Var, f64)>>(pairs: I) -> Self {
        let mut out = PerVar::new();
        for (v, x) in pairs {
            out.insert(v, x);
        }
        out
    }
}

impl<const N: usize> From<[(Var, f64); N]> for PerVar {
    fn from(pairs: [(Var, f64); N]) -> Self {
        pairs.into_iter().collect()
    }
}

impl fmt::Display for Var {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.key())
    }
}

impl FromStr for Var {
    type Err = UnknownVar;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Var::ALL.into_iter().find(|v| v.key() == s).ok_or_else(|| UnknownVar(s.to_string()))
    }
}

/// A name that is not one of the release variables.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownVar(pub String);

impl fmt::Display for UnknownVar {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown variable '{}': expected one of speed, angle, attack, pitch-rate, height, wind",
            crate::text::printable(&self.0)
        )
    }
}

impl std::error::Error for UnknownVar {}

/// A grid of values of one variable (a map's axis, an evaluation's speeds) that cannot be used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GridError {
    /// Too few or too many points.
    Points {
        /// Points asked for.
        n: usize,
        /// The range allowed.
        allowed: [usize; 2],
    },
    /// The first value is not below the last (an evaluation's speeds) or equals it (a map's axis).
    Order {
        /// First value.
        from: f64,
        /// Last value.
        to: f64,
    },
    /// An end outside the variable's hard limits.
    Outside(InputProblem),
}

impl fmt::Display for GridError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GridError::Points { n, allowed: [lo, hi] } => write!(f, "{n} points: expected {lo} to {hi}"),
            GridError::Order { from, to } => write!(
                f,
                "the first value {} must be below the last {}",
                crate::text::num(*from),
                crate::text::num(*to)
            ),
            GridError::Outside(p) => write!(f, "{p}"),
        }
    }
}

impl std::error::Error for GridError {}

/// Checks that `v` is inside `var`'s hard limits, as a grid's end.
pub(crate) fn grid_end(var: Var, v: f64) -> Result<(), GridError> {
    match check(var, v) {
        Verdict::Refused(p) => Err(GridError::Outside(p)),
        _ => Ok(()),
    }
}

/// One input's HELP and limits.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct InputSpec {
    /// Command-line key.
    pub key: String,
    /// Plain name.
    pub name: String,
    /// The paper's symbol.
    pub symbol: String,
    /// Unit.
    pub unit: String,
    /// Plain words.
    pub plain: String,
    /// The science.
    pub science: String,
    /// Usual range: a caution outside.
    pub usual: [f64; 2],
    /// Hard limits: refused outside.
    pub limits: [f64; 2],
    /// The lower limit itself is refused.
    #[serde(default)]
    pub lower_exclusive: bool,
    /// Typical values, in words.
    pub typical: String,
}

impl InputSpec {
    /// The hard limits in words, as every message and screen gives them: `-10 to 80 deg`,
    /// `above 0 to 50 m/s`.
    pub(crate) fn limits_text(&self) -> String {
        let [lo, hi] = self.limits;
        let low = if self.lower_exclusive { format!("above {lo}") } else { format!("{lo}") };
        format!("{low} to {hi} {}", self.unit)
    }
}

/// A set of realistic inputs.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Preset {
    /// Name shown in the list.
    pub name: String,
    /// The javelin it is meant for.
    pub model: String,
    /// VN, m/s.
    pub speed_mps: f64,
    /// psi(0), deg.
    pub angle_deg: f64,
    /// alpha_K(0), deg.
    pub attack_deg: f64,
    /// q(0), deg/s.
    pub pitch_rate_dps: f64,
    /// z(0), m.
    pub height_m: f64,
    /// Vw, m/s.
    pub wind_mps: f64,
    /// One line about it.
    pub note: String,
}

impl Preset {
    /// The release it describes (speed/angle relation on).
    pub fn release(&self) -> Release {
        Release {
            speed_mps: self.speed_mps,
            speed_kind: crate::flight::SpeedKind::Nominal,
            angle_deg: self.angle_deg,
            attack_deg: self.attack_deg,
            pitch_rate_dps: self.pitch_rate_dps,
            height_m: self.height_m,
            wind_mps: self.wind_mps,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct InputsFile {
    #[allow(dead_code)]
    format: i64,
    input: Vec<InputSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PresetsFile {
    #[allow(dead_code)]
    format: i64,
    preset: Vec<Preset>,
}

struct Data {
    inputs: Vec<InputSpec>,
    /// Where each variable's entry is in `inputs`, by [`Var::index`]: found once here, not by its key on
    /// every check (the checks of a spread's draws were 1.6% of its time).
    by_var: [usize; 6],
    presets: Vec<Preset>,
}

fn data() -> &'static Data {
    static DATA: OnceLock<Data> = OnceLock::new();
    DATA.get_or_init(|| {
        // Compiled-in data, checked by the tests below: a failure here is a build defect, not user input.
        let i: InputsFile = toml::from_str(include_str!("../help/inputs.toml")).expect("help/inputs.toml is valid");
        let p: PresetsFile = toml::from_str(include_str!("../help/presets.toml")).expect("help/presets.toml is valid");
        // Tested: the data file has an entry for every variable (inputs::tests).
        let by_var = Var::ALL.map(|v| i.input.iter().position(|s| s.key == v.key()).unwrap_or(0));
        Data { inputs: i.input, by_var, presets: p.preset }
    })
}

/// The sets of realistic inputs.
pub fn presets() -> &'static [Preset] {
    &data().presets
}

/// What the checks say about one value.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Within the usual range.
    Fine,
    /// Allowed, but unusual: the user is asked to keep or re-enter it.
    Caution(InputProblem),
    /// Outside the hard limits.
    Refused(InputProblem),
}

/// A value outside its usual range (a caution) or its hard limits (refused): the variable, the value, and
/// the range it left. Worded by its `Display` in the program's own words (a variable's name and symbol, no
/// flag); the command line and the screens add where the value came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputProblem {
    /// The variable.
    pub var: Var,
    /// The value given.
    pub value: f64,
    /// Outside the hard limits (refused) or only the usual range (a caution).
    pub severity: Severity,
}

/// How far outside its ranges a value is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    /// Outside the usual range, inside the hard limits.
    Unusual,
    /// Outside the hard limits.
    Refused,
}

impl InputProblem {
    /// The range the value left: the hard limits when refused, the usual range otherwise.
    pub fn range(&self) -> [f64; 2] {
        let s = self.var.spec();
        if self.severity == Severity::Refused { s.limits } else { s.usual }
    }
}

impl fmt::Display for InputProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = self.var.spec();
        let value = crate::text::num(self.value);
        match self.severity {
            Severity::Refused => {
                let [lo, hi] = s.limits;
                let low = if s.lower_exclusive { format!("above {lo}") } else { format!("at least {lo}") };
                write!(
                    f,
                    "{} {} = {value} {} is outside the limits: it must be {low} and at most {hi} {}",
                    s.name, s.symbol, s.unit, s.unit
                )
            }
            Severity::Unusual => {
                let [ulo, uhi] = s.usual;
                write!(f, "{} {} = {value} {} is unusual (usually {ulo} to {uhi} {})", s.name, s.symbol, s.unit, s.unit)
            }
        }
    }
}

/// Checks one value against its usual range and hard limits.
pub fn check(var: Var, value: f64) -> Verdict {
    let s = var.spec();
    let [lo, hi] = s.limits;
    let below = if s.lower_exclusive { value <= lo } else { value < lo };
    if !value.is_finite() || below || value > hi {
        return Verdict::Refused(InputProblem { var, value, severity: Severity::Refused });
    }
    let [ulo, uhi] = s.usual;
    if value < ulo || value > uhi {
        return Verdict::Caution(InputProblem { var, value, severity: Severity::Unusual });
    }
    Verdict::Fine
}

/// The problems of a release's inputs: the refusals (if any) and the cautions.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReleaseProblems {
    /// Values outside their hard limits: the release cannot be thrown.
    pub refused: Vec<InputProblem>,
    /// Values outside their usual range.
    pub cautions: Vec<InputProblem>,
}

impl fmt::Display for ReleaseProblems {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let words: Vec<String> = self.refused.iter().map(ToString::to_string).collect();
        f.write_str(&words.join("; "))
    }
}

/// Checks every input of a release: `Ok` with the cautions, or `Err` with the refusals (and the cautions).
pub fn check_release(r: &Release) -> Result<Vec<InputProblem>, ReleaseProblems> {
    let mut p = ReleaseProblems::default();
    for v in Var::ALL {
        match check(v, v.get(r)) {
            Verdict::Fine => {}
            Verdict::Caution(m) => p.cautions.push(m),
            Verdict::Refused(m) => p.refused.push(m),
        }
    }
    if p.refused.is_empty() { Ok(p.cautions) } else { Err(p) }
}

/// What a user typed that is not a number, for the variable it was typed for.
#[derive(Debug, Clone, PartialEq)]
pub struct NotANumber {
    /// The variable being entered.
    pub var: Var,
    /// What was typed (trimmed).
    pub typed: String,
}

impl fmt::Display for NotANumber {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = self.var.spec();
        write!(f, "'{}' is not a number: type {} in {}, e.g. {}", self.typed, s.name.to_lowercase(), s.unit, s.usual[0])
    }
}

impl std::error::Error for NotANumber {}

/// Parses what a user typed as a number, with a message that says what was expected.
pub fn parse_value(var: Var, text: &str) -> Result<f64, NotANumber> {
    let t = text.trim();
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(NotANumber { var, typed: t.to_string() }),
    }
}
