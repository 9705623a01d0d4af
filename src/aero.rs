//! The aerodynamic model trait: what the simulator needs to know about a javelin.
//!
//! A model is a javelin (mass, length, CG, pitch inertia) plus CL, CD and CM as functions of the angle of
//! attack and the air speed. TOML tables, plugin libraries and any future kind implement
//! [`AeroModel`]; the simulator never asks which it has.
//!
//! *Architecture invariant*: nothing here does IO, and nothing here panics on data from a file or a plugin.

mod tables;

pub(crate) use tables::Row;
pub use tables::{SpeedTable, Tables};

use crate::lanes::Real;
pub use crate::text::TextProblem;
use crate::text::{num, text_problem};
use serde::Serialize;
use std::fmt;
use std::path::{Path, PathBuf};

/// The physical javelin: the numbers a manufacturer measures on the implement itself.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Javelin {
    /// Name shown to the user, e.g. "Apollo 800 g new rules (men)".
    pub name: String,
    /// Maker, free text.
    pub maker: String,
    /// The rules it is made to, free text (empty when unknown).
    pub rules: String,
    /// The implement specification it is checked against: a key of `help/rules.toml` (`men-800`, ...),
    /// or `None` when it names none (docs/bench.md).
    pub rule_set: Option<String>,
    /// Mass in kg.
    pub mass_kg: f64,
    /// Overall length, tip to tail, in m.
    pub length_m: f64,
    /// Largest diameter in m.
    pub diameter_m: f64,
    /// Distance of the centre of gravity from the tip, in m.
    pub cg_from_tip_m: f64,
    /// Moment of inertia about the pitch axis through the CG, in kg m^2.
    pub pitch_inertia_kgm2: f64,
}

/// How the coefficients are made dimensional.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AeroReference {
    /// Reference area S in m^2.
    pub reference_area_m2: f64,
    /// Reference length l in m.
    pub reference_length_m: f64,
    /// Distance from the tip of the point that CM is given about, in m.
    pub moment_reference_from_tip_m: f64,
    /// Pitch damping derivative Cmq (per unit of q l / 2V); 0 when the model has none.
    pub pitch_damping_cmq: f64,
}

/// Lift, drag and pitching-moment coefficients at one angle of attack and air speed: of one flight (`f64`),
/// or of every lane of a batch (a lane type of `crate::lanes`), in the flight's inner loop.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Coefficients<T: Real = f64> {
    /// Lift coefficient (perpendicular to the air-relative velocity).
    pub cl: T,
    /// Drag coefficient (along the air-relative velocity, opposing it).
    pub cd: T,
    /// Pitching-moment coefficient about the model's moment reference point, nose-up positive.
    pub cm: T,
}

/// The answer of a model: the coefficients, and whether the angle of attack was outside the model's data
/// and had to be clamped to its edge.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Lookup {
    /// The coefficients.
    pub coefficients: Coefficients,
    /// True when alpha (or the air speed, for a speed-dependent model) was outside the data and clamped.
    pub clamped_alpha: bool,
}

/// A model that could not give coefficients (a plugin's error return or a non-finite value).
#[derive(Debug, Clone, PartialEq)]
pub struct AeroError {
    /// The model's name.
    pub model: String,
    /// Angle of attack asked for, in degrees.
    pub alpha_deg: f64,
    /// Air speed asked for, in m/s.
    pub airspeed_mps: f64,
    /// What went wrong (boxed: an error of a flight stays as small as the words it replaced).
    pub kind: Box<AeroKind>,
}

/// The kinds of [`AeroError`]: what went wrong, its details as data (the words are made by `Display`).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum AeroKind {
    /// A plugin returned an error code instead of coefficients.
    PluginCode {
        /// The plugin, as its source names it.
        plugin: String,
        /// The code it returned (not 0).
        code: i32,
    },
    /// A plugin answered with coefficients no javelin can have.
    PluginAnswer {
        /// The plugin, as its source names it.
        plugin: String,
        /// What is wrong with the answer.
        problem: CoefProblem,
    },
    /// A model outside the crate (a library user's `AeroModel`, a test model) refused: the text is that model's
    /// own message, kept as it gave it, not words this crate makes (a plugin's refusal is a `PluginCode`).
    Refused(String),
}

impl fmt::Display for AeroKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AeroKind::PluginCode { plugin, code } => write!(f, "the plugin {plugin} returned error code {code}"),
            AeroKind::PluginAnswer { plugin, problem } => {
                write!(f, "the plugin {plugin} returned a bad answer: {problem}")
            }
            AeroKind::Refused(why) => f.write_str(why),
        }
    }
}

impl fmt::Display for AeroError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "model '{}' failed at alpha {:.3} deg, air speed {:.3} m/s: {}",
            self.model, self.alpha_deg, self.airspeed_mps, self.kind
        )
    }
}

impl std::error::Error for AeroError {}

/// Where a model came from: the identity of its data, for provenance (docs/reports.md).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ModelSource {
    /// Compiled in from `models/NAME.toml`.
    Bundled {
        /// The short name.
        name: String,
    },
    /// A TOML file.
    File {
        /// Its path, as given.
        path: PathBuf,
    },
    /// A plugin library.
    Plugin {
        /// Its path, as given.
        path: PathBuf,
    },
    /// Made in the program (a test model, a copy computed from another) with no file behind it.
    Made {
        /// What it was made from, in words.
        origin: String,
    },
}

impl ModelSource {
    /// What selects this model again (the settings' `model`, `--model`): the short name of a bundled model,
    /// the path of a file or library, the name of a made one.
    pub fn key(&self) -> String {
        match self {
            ModelSource::Bundled { name } => name.clone(),
            ModelSource::File { path } | ModelSource::Plugin { path } => path.display().to_string(),
            ModelSource::Made { origin } => origin.clone(),
        }
    }

    /// The file or library behind the model, when there is one.
    pub fn path(&self) -> Option<&Path> {
        match self {
            ModelSource::File { path } | ModelSource::Plugin { path } => Some(path),
            ModelSource::Bundled { .. } | ModelSource::Made { .. } => None,
        }
    }

    /// "bundled", "file", "plugin" or "made".
    pub fn kind(&self) -> &'static str {
        match self {
            ModelSource::Bundled { .. } => "bundled",
            ModelSource::File { .. } => "file",
            ModelSource::Plugin { .. } => "plugin",
            ModelSource::Made { .. } => "made",
        }
    }
}

/// `bundled:NAME`, the path, or what a made model was made from: how the screens and `models show` name it.
impl fmt::Display for ModelSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelSource::Bundled { name } => write!(f, "bundled:{name}"),
            _ => f.write_str(&self.key()),
        }
    }
}

/// An aerodynamic model of a javelin. Implementations must be cheap to call (the simulator calls
/// [`AeroModel::coefficients`] four times per integration step) and safe to call from several threads.
pub trait AeroModel: Send + Sync {
    /// The implement.
    fn javelin(&self) -> &Javelin;
    /// The reference quantities of the coefficients.
    fn reference(&self) -> &AeroReference;
    /// CL, CD, CM at angle of attack `alpha_rad` (in (-pi, pi], nose-up positive) and air speed `airspeed_mps`.
    fn coefficients(&self, alpha_rad: f64, airspeed_mps: f64) -> Result<Lookup, AeroError>;
    /// Where the model came from: bundled, a file, a library, or made in the program.
    fn source(&self) -> &ModelSource;
    /// What kind of model it is ("table", "plugin", ...).
    fn kind(&self) -> &'static str;
    /// Lines about the model for `javelin models show` and `check` (its source, ABI version, ...).
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }
    /// Where the model's data came from (a table file's `source` note), when it says.
    fn source_note(&self) -> Option<&str> {
        None
    }
    /// The text of the profile file the model was computed from (docs/design.md), when it was: what the
    /// DESIGN screen edits. `None` for a measured table or a plugin.
    fn profile_text(&self) -> Option<&str> {
        None
    }
    /// The coefficient tables, when the model is made of them (to write a corrected copy); `None` otherwise.
    fn tables(&self) -> Option<&Tables> {
        None
    }
    /// The tables and the factors on CL and CD that give this model's coefficients, when it is made of
    /// tables (or scales a model that is): the flight then looks the tables up itself, inlined in its loop.
    fn scaled_tables(&self) -> Option<(&Tables, f64, f64)> {
        self.tables().map(|t| (t, 1.0, 1.0))
    }

    /// The coefficients for a group of lanes of the batch path (one flight a lane): `out` gets CL, CD and
    /// CM lane by lane and `clamped` whether each lane's alpha was outside the data. On an error, the lane
    /// that failed and why. The default asks [`AeroModel::coefficients`] lane by lane, so plugins (C ABI v1,
    /// unchanged) and test models work as they are; a table model answers the whole group at once.
    fn coefficients_lanes(
        &self,
        alpha_rad: &crate::lanes::L,
        airspeed_mps: &crate::lanes::L,
        out: &mut LaneCoefficients,
        clamped: &mut [bool; crate::lanes::LANES],
    ) -> Result<(), (usize, AeroError)> {
        for i in 0..crate::lanes::LANES {
            let l = self.coefficients(alpha_rad[i], airspeed_mps[i]).map_err(|e| (i, e))?;
            out.cl[i] = l.coefficients.cl;
            out.cd[i] = l.coefficients.cd;
            out.cm[i] = l.coefficients.cm;
            clamped[i] = l.clamped_alpha;
        }
        Ok(())
    }
}

/// Coefficients for a group of lanes, as structure of arrays.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LaneCoefficients {
    /// CL lane by lane.
    pub cl: crate::lanes::L,
    /// CD lane by lane.
    pub cd: crate::lanes::L,
    /// CM lane by lane.
    pub cm: crate::lanes::L,
}

/// A problem with one field of a model's data, found while checking it.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldProblem {
    /// Dotted name of the field, e.g. `javelin.mass_kg`.
    pub field: String,
    /// What is wrong, its details as data (the words are made by `Display`).
    pub kind: FieldKind,
}

/// The kinds of [`FieldProblem`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum FieldKind {
    /// NaN or infinite where a number of `lo` to `hi` is expected.
    NotFinite {
        /// The value.
        value: f64,
        /// The plausible range, lowest.
        lo: f64,
        /// The plausible range, highest.
        hi: f64,
        /// Its unit (empty for a pure number).
        unit: &'static str,
    },
    /// A finite number outside the range a javelin's can have.
    Implausible {
        /// The value.
        value: f64,
        /// The plausible range, lowest.
        lo: f64,
        /// The plausible range, highest.
        hi: f64,
        /// Its unit (empty for a pure number).
        unit: &'static str,
    },
    /// The CG is not inside the javelin.
    CgOutside {
        /// The CG from the tip, m.
        cg_m: f64,
        /// The javelin's length, m.
        length_m: f64,
    },
    /// More pitch inertia than a body of this mass and length can have.
    InertiaTooLarge {
        /// The inertia given, kg m^2.
        inertia_kgm2: f64,
        /// The javelin's mass, kg.
        mass_kg: f64,
        /// The most it can have, kg m^2.
        most_kgm2: f64,
    },
    /// The name is empty.
    EmptyName,
    /// A text a screen or a terminal cannot show as it is.
    Text(TextProblem),
}

impl fmt::Display for FieldKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let spaced = |unit: &str| if unit.is_empty() { String::new() } else { format!(" {unit}") };
        match self {
            FieldKind::NotFinite { value, lo, hi, unit } => {
                write!(
                    f,
                    "must be a finite number, found {value}; expected {} to {}{}",
                    num(*lo),
                    num(*hi),
                    spaced(unit)
                )
            }
            FieldKind::Implausible { value, lo, hi, unit } => {
                let unit = spaced(unit);
                write!(
                    f,
                    "{}{unit} is not plausible for a javelin: expected {} to {}{unit}",
                    num(*value),
                    num(*lo),
                    num(*hi)
                )
            }
            FieldKind::CgOutside { cg_m, length_m } => write!(
                f,
                "the CG must lie inside the javelin (above 0 and below length_m = {} m), found {} m",
                num(*length_m),
                num(*cg_m)
            ),
            FieldKind::InertiaTooLarge { inertia_kgm2, mass_kg, most_kgm2 } => write!(
                f,
                "{} kg m^2 is more than a javelin of {} kg can have about its CG (at most mass x (distance to the \
                    farther end)^2 = {} kg m^2)",
                num(*inertia_kgm2),
                num(*mass_kg),
                num(*most_kgm2)
            ),
            FieldKind::EmptyName => f.write_str("is empty; name the javelin as the lists and screens should show it"),
            FieldKind::Text(why) => why.fmt(f),
        }
    }
}

impl fmt::Display for FieldProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.kind)
    }
}

/// The plausible range of each physical number of a javelin and its reference values (docs/bad-input.md):
/// numbers of a javelin's size, so that a typo (a diameter of 100 m, a moment point 1e300 m away) is an error
/// at load time and not a flight that never ends. The moment reference is checked against the javelin's own
/// length instead (within one length of the javelin: [`AeroReference::problems`]).
pub(crate) const PLAUSIBLE: [(&str, f64, f64, &str); 7] = [
    ("javelin.mass_kg", 0.1, 5.0, "kg"),
    ("javelin.length_m", 0.5, 4.0, "m"),
    ("javelin.diameter_m", 0.005, 0.1, "m"),
    ("javelin.pitch_inertia_kgm2", 1e-4, 10.0, "kg m^2"),
    ("aero.reference_area_m2", 1e-5, 1.0, "m^2"),
    ("aero.reference_length_m", 0.01, 5.0, "m"),
    ("aero.pitch_damping_cmq", -100.0, 100.0, ""),
];

/// How large a coefficient may be: |CL| and CD times the reference area, and |CM| times area and length,
/// at most this many times the javelin's planform (length x diameter, and times length for CM). A body in air
/// has force coefficients of a few units on its planform; the bundled javelins stay below 1.5.
pub(crate) const MAX_PLANFORM_COEFFICIENT: f64 = 5.0;

fn range_problem(field: &str, value: f64, lo: f64, hi: f64, unit: &'static str) -> Option<FieldProblem> {
    if value.is_finite() && value >= lo && value <= hi {
        return None;
    }
    let kind = if value.is_finite() {
        FieldKind::Implausible { value, lo, hi, unit }
    } else {
        FieldKind::NotFinite { value, lo, hi, unit }
    };
    Some(FieldProblem { field: field.into(), kind })
}

fn plausible(field: &str, v: f64) -> Option<FieldProblem> {
    let (_, lo, hi, unit) = PLAUSIBLE.iter().find(|p| p.0 == field)?;
    range_problem(field, v, *lo, *hi, unit)
}

impl Javelin {
    /// Checks the physical numbers: finite, of a javelin's size, the CG inside the javelin, an inertia that a
    /// body of this mass and length can have.
    pub fn problems(&self) -> Vec<FieldProblem> {
        let mut out = Vec::new();
        for (field, v) in [
            ("javelin.mass_kg", self.mass_kg),
            ("javelin.length_m", self.length_m),
            ("javelin.diameter_m", self.diameter_m),
            ("javelin.pitch_inertia_kgm2", self.pitch_inertia_kgm2),
        ] {
            out.extend(plausible(field, v));
        }
        let cg = self.cg_from_tip_m;
        if !cg.is_finite() || cg <= 0.0 || (self.length_m.is_finite() && cg >= self.length_m) {
            out.push(FieldProblem {
                field: "javelin.cg_from_tip_m".into(),
                kind: FieldKind::CgOutside { cg_m: cg, length_m: self.length_m },
            });
        } else if out.is_empty() {
            // No mass distribution along the javelin has more inertia than all of it at the farther end.
            let far = cg.max(self.length_m - cg);
            let most = self.mass_kg * far * far;
            if self.pitch_inertia_kgm2 > most {
                out.push(FieldProblem {
                    field: "javelin.pitch_inertia_kgm2".into(),
                    kind: FieldKind::InertiaTooLarge {
                        inertia_kgm2: self.pitch_inertia_kgm2,
                        mass_kg: self.mass_kg,
                        most_kgm2: most,
                    },
                });
            }
        }
        if self.name.trim().is_empty() {
            out.push(FieldProblem { field: "javelin.name".into(), kind: FieldKind::EmptyName });
        }
        for (field, text) in
            [("javelin.name", &self.name), ("javelin.maker", &self.maker), ("javelin.rules", &self.rules)]
        {
            if let Some(p) = text_problem(text) {
                out.push(FieldProblem { field: field.into(), kind: FieldKind::Text(p) });
            }
        }
        out
    }

    /// The largest |CL|, CD and |CM| this javelin's reference values allow (see [`MAX_PLANFORM_COEFFICIENT`]).
    pub(crate) fn coefficient_bounds(&self, r: &AeroReference) -> Coefficients {
        let planform = self.length_m * self.diameter_m;
        let force = MAX_PLANFORM_COEFFICIENT * planform / r.reference_area_m2;
        Coefficients { cl: force, cd: force, cm: force * self.length_m / r.reference_length_m }
    }

    /// Distance from the CG forward to the tip, in m (d_f of docs/flight-model.md).
    pub fn cg_to_tip_m(&self) -> f64 {
        self.cg_from_tip_m
    }

    /// Distance from the CG back to the tail, in m (d_b of docs/flight-model.md).
    pub fn cg_to_tail_m(&self) -> f64 {
        self.length_m - self.cg_from_tip_m
    }
}

impl AeroReference {
    /// Checks the reference numbers: of a javelin's size, a moment point within one length of the javelin
    /// of `length_m`.
    pub(crate) fn problems(&self, length_m: f64) -> Vec<FieldProblem> {
        let mut out = Vec::new();
        for (field, v) in [
            ("aero.reference_area_m2", self.reference_area_m2),
            ("aero.reference_length_m", self.reference_length_m),
            ("aero.pitch_damping_cmq", self.pitch_damping_cmq),
        ] {
            out.extend(plausible(field, v));
        }
        let len = if length_m.is_finite() && length_m > 0.0 { length_m } else { 4.0 };
        out.extend(range_problem(
            "aero.moment_reference_from_tip_m",
            self.moment_reference_from_tip_m,
            -len,
            2.0 * len,
            "m",
        ));
        out
    }
}

/// What is wrong with one answer of a model (a table row, a plugin's reply).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoefProblem {
    /// A coefficient (`"cl"`, `"cd"` or `"cm"`) is NaN or infinite.
    NotFinite {
        /// Which coefficient.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// A coefficient is larger in size than a body in air can have for this javelin's reference values.
    TooLarge {
        /// Which coefficient.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The largest size allowed.
        limit: f64,
    },
    /// CD is negative (a drag that pushes the javelin forward).
    NegativeDrag(f64),
}

impl fmt::Display for CoefProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            CoefProblem::NotFinite { what, value } => write!(f, "{what} is not a finite number ({value})"),
            CoefProblem::TooLarge { what, value, limit } => write!(
                f,
                "{what} {} is larger than a body in air can have: |{what}| at most {} for this javelin's reference \
                    values",
                num(value),
                num(limit)
            ),
            CoefProblem::NegativeDrag(cd) => write!(f, "cd must not be negative, found {}", num(cd)),
        }
    }
}

impl std::error::Error for CoefProblem {}

impl Coefficients {
    /// Checks one answer of a model: finite, CD not negative, and every coefficient within `bounds`.
    pub(crate) fn problem(&self, bounds: &Coefficients) -> Option<CoefProblem> {
        for (what, value, limit) in [("cl", self.cl, bounds.cl), ("cd", self.cd, bounds.cd), ("cm", self.cm, bounds.cm)]
        {
            if !value.is_finite() {
                return Some(CoefProblem::NotFinite { what, value });
            }
            if value.abs() > limit {
                return Some(CoefProblem::TooLarge { what, value, limit });
            }
        }
        (self.cd < 0.0).then_some(CoefProblem::NegativeDrag(self.cd))
    }
}

/// A model with its CL and CD multiplied by factors (CM unchanged): what the fit of measured throws
/// varies (docs/throws.md). The javelin and reference values are the inner model's.
pub struct Scaled<'a> {
    /// The model scaled.
    pub inner: &'a dyn AeroModel,
    /// Factor on CL.
    pub lift: f64,
    /// Factor on CD.
    pub drag: f64,
}

impl AeroModel for Scaled<'_> {
    fn javelin(&self) -> &Javelin {
        self.inner.javelin()
    }
    fn reference(&self) -> &AeroReference {
        self.inner.reference()
    }
    fn coefficients(&self, alpha_rad: f64, airspeed_mps: f64) -> Result<Lookup, AeroError> {
        let mut l = self.inner.coefficients(alpha_rad, airspeed_mps)?;
        l.coefficients.cl *= self.lift;
        l.coefficients.cd *= self.drag;
        Ok(l)
    }
    fn coefficients_lanes(
        &self,
        alpha_rad: &crate::lanes::L,
        airspeed_mps: &crate::lanes::L,
        out: &mut LaneCoefficients,
        clamped: &mut [bool; crate::lanes::LANES],
    ) -> Result<(), (usize, AeroError)> {
        self.inner.coefficients_lanes(alpha_rad, airspeed_mps, out, clamped)?;
        for i in 0..crate::lanes::LANES {
            out.cl[i] *= self.lift;
            out.cd[i] *= self.drag;
        }
        Ok(())
    }
    fn source(&self) -> &ModelSource {
        self.inner.source()
    }
    fn kind(&self) -> &'static str {
        self.inner.kind()
    }
    fn scaled_tables(&self) -> Option<(&Tables, f64, f64)> {
        self.inner.scaled_tables().map(|(t, l, d)| (t, l * self.lift, d * self.drag))
    }
}
