//! The aerodynamic model trait: what the simulator needs to know about a javelin.
//!
//! A model is a javelin (mass, length, CG, pitch inertia) plus CL, CD and CM as functions of the angle of
//! attack and the air speed. TOML tables ([`crate::table`]), plugin libraries ([`crate::plugin`]) and any
//! future kind implement [`AeroModel`]; the simulator never asks which it has.
//!
//! *Architecture invariant*: nothing here does IO, and nothing here panics on data from a file or a plugin.

use serde::Serialize;
use std::fmt;

/// The physical javelin: the numbers a manufacturer measures on the implement itself.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Javelin {
    /// Name shown to the user, e.g. "Apollo 800 g new rules (men)".
    pub name: String,
    /// Maker, free text.
    pub maker: String,
    /// The rules it is made to, free text (empty when unknown).
    pub rules: String,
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

/// Lift, drag and pitching-moment coefficients at one angle of attack and air speed.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Coefficients {
    /// Lift coefficient (perpendicular to the air-relative velocity).
    pub cl: f64,
    /// Drag coefficient (along the air-relative velocity, opposing it).
    pub cd: f64,
    /// Pitching-moment coefficient about the model's moment reference point, nose-up positive.
    pub cm: f64,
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
    /// What went wrong.
    pub message: String,
}

impl fmt::Display for AeroError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "model '{}' failed at alpha {:.3} deg, air speed {:.3} m/s: {}",
            self.model, self.alpha_deg, self.airspeed_mps, self.message
        )
    }
}

impl std::error::Error for AeroError {}

/// An aerodynamic model of a javelin. Implementations must be cheap to call (the simulator calls
/// [`AeroModel::coefficients`] four times per integration step) and safe to call from several threads.
pub trait AeroModel: Send + Sync {
    /// The implement.
    fn javelin(&self) -> &Javelin;
    /// The reference quantities of the coefficients.
    fn reference(&self) -> &AeroReference;
    /// CL, CD, CM at angle of attack `alpha_rad` (in (-pi, pi], nose-up positive) and air speed `airspeed_mps`.
    fn coefficients(&self, alpha_rad: f64, airspeed_mps: f64) -> Result<Lookup, AeroError>;
    /// Where the model came from, for the user: "bundled", a file path, a library path.
    fn origin(&self) -> &str;
    /// What kind of model it is ("table", "plugin", ...).
    fn kind(&self) -> &'static str;
    /// Lines about the model for `javelin models show` and `check` (its source, ABI version, ...).
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }
}

/// A problem with one field of a model's data, found while checking it.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldProblem {
    /// Dotted name of the field, e.g. `javelin.mass_kg`.
    pub field: String,
    /// What is wrong and what was expected.
    pub message: String,
}

impl Javelin {
    /// Checks the physical numbers: finite, positive, the CG inside the javelin.
    pub fn problems(&self) -> Vec<FieldProblem> {
        let mut out = Vec::new();
        let positive = [
            ("javelin.mass_kg", self.mass_kg),
            ("javelin.length_m", self.length_m),
            ("javelin.diameter_m", self.diameter_m),
            ("javelin.pitch_inertia_kgm2", self.pitch_inertia_kgm2),
        ];
        for (field, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                out.push(FieldProblem {
                    field: field.into(),
                    message: format!("must be a finite number above 0, found {v}"),
                });
            }
        }
        let cg = self.cg_from_tip_m;
        if !cg.is_finite() || cg <= 0.0 || (self.length_m.is_finite() && cg >= self.length_m) {
            out.push(FieldProblem {
                field: "javelin.cg_from_tip_m".into(),
                message: format!(
                    "the CG must lie inside the javelin (above 0 and below length_m = {}), found {cg}",
                    self.length_m
                ),
            });
        }
        out
    }

    /// Distance from the CG forward to the tip, in m (the spec's d_f).
    pub fn cg_to_tip_m(&self) -> f64 {
        self.cg_from_tip_m
    }

    /// Distance from the CG back to the tail, in m (the spec's d_b).
    pub fn cg_to_tail_m(&self) -> f64 {
        self.length_m - self.cg_from_tip_m
    }
}

impl AeroReference {
    /// Checks the reference numbers: positive area and length, a finite moment point and damping.
    pub fn problems(&self) -> Vec<FieldProblem> {
        let mut out = Vec::new();
        for (field, v) in
            [("aero.reference_area_m2", self.reference_area_m2), ("aero.reference_length_m", self.reference_length_m)]
        {
            if !(v.is_finite() && v > 0.0) {
                out.push(FieldProblem {
                    field: field.into(),
                    message: format!("must be a finite number above 0, found {v}"),
                });
            }
        }
        for (field, v) in [
            ("aero.moment_reference_from_tip_m", self.moment_reference_from_tip_m),
            ("aero.pitch_damping_cmq", self.pitch_damping_cmq),
        ] {
            if !v.is_finite() {
                out.push(FieldProblem { field: field.into(), message: format!("must be a finite number, found {v}") });
            }
        }
        out
    }
}
