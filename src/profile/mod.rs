//! A javelin described by its outline and its mass (docs/design.md): the profile file, the mass properties,
//! the aerodynamic table computed from the shape by the physical model of docs/aerodynamics.md, and the rules
//! of shape.
//!
//! The outline is piecewise linear between its stations, and every quantity (mass properties, areas, loads,
//! moments) is an integral over it computed exactly on each segment (`outline`), so that two descriptions of
//! the same shape (one station more on a straight segment, or four hundred) are the same javelin.

mod aero;
pub(crate) mod outline;
mod parse;
mod shape;
mod write;

pub use aero::{
    AERO_MODEL, CALIBRATED, CALIBRATION_SPEED_MPS, Constants, DragTerms, KeyNumbers, Margin, NU_AIR, Stability,
    TABLE_SPEEDS, calibrate, centre_of_pressure, cylinder_crossflow_cd, rms_against, skin_friction,
};
pub use shape::{NOT_CHECKED, ShapeCheck};

use crate::aero::Javelin;
use outline::Segment;

/// The most stations a profile may have (a javelin's outline needs tens; a limit keeps every computation on
/// it, and each edit on the DESIGN screen, within milliseconds).
pub const MAX_STATIONS: usize = 2000;

/// Where the grip is, and how much it stands over the shaft.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grip {
    /// Its front edge from the tip, m.
    pub from_tip_m: f64,
    /// Its back edge from the tip, m (`to_tip_m` in the file: the far end of the cord from the tip).
    pub to_tip_m: f64,
    /// How much the cord's diameter exceeds the shaft's, m.
    pub over_shaft_m: f64,
}

/// The mass as measured, or as parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mass {
    /// Weighed and balanced; the inertia computed from the outline and a uniform wall when not given.
    Measured {
        /// kg.
        mass_kg: f64,
        /// m from the tip.
        cg_from_tip_m: f64,
        /// kg m^2 about the CG, when measured.
        pitch_inertia_kgm2: Option<f64>,
    },
    /// A head spread evenly over its length, a shaft of so many kg a metre from the head to the tail, and a
    /// grip spread evenly over the grip.
    Parts {
        /// The head's length from the tip, m.
        head_length_m: f64,
        /// Its mass, kg.
        head_kg: f64,
        /// The shaft's mass a metre, kg/m.
        shaft_kg_per_m: f64,
        /// The grip's mass, kg.
        grip_kg: f64,
    },
}

/// A javelin as its outline and mass.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// The javelin's names and rules (its numbers are computed from the outline and the mass).
    pub name: String,
    /// Its maker.
    pub maker: String,
    /// The rules it is made to, in words.
    pub rules: String,
    /// The rule set of `help/rules.toml` it is checked against.
    pub rule_set: Option<String>,
    /// `[from tip m, diameter m]`, from the tip to the tail, strictly increasing.
    pub stations: Vec<[f64; 2]>,
    /// The grip.
    pub grip: Grip,
    /// The surface's roughness height, m (0: smooth).
    pub roughness_m: f64,
    /// The mass.
    pub mass: Mass,
}

/// True when a TOML text is a profile (it has a `[profile]` table) rather than a model.
pub(crate) fn is_profile(text: &str) -> bool {
    text.lines().any(|l| {
        let t = l.trim();
        t == "[profile]" || t.starts_with("[profile.")
    })
}

impl Profile {
    /// The length, m.
    pub fn length_m(&self) -> f64 {
        self.stations.last().map_or(0.0, |s| s[0])
    }

    /// The largest diameter of the shaft (the grip's cord not counted), m.
    pub fn max_diameter_m(&self) -> f64 {
        self.stations.iter().map(|s| s[1]).fold(0.0, f64::max)
    }

    /// The shaft's diameter at `x` from the tip (linear between stations; 0 outside the javelin).
    pub fn diameter_at(&self, x: f64) -> f64 {
        let s = &self.stations;
        match s.iter().position(|p| p[0] >= x) {
            Some(0) if x == s[0][0] => s[0][1],
            Some(0) => 0.0,
            Some(i) => {
                let (a, b) = (s[i - 1], s[i]);
                a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0])
            }
            None => 0.0,
        }
    }

    /// The shaft's segments, from the tip to the tail.
    pub(crate) fn shaft(&self) -> Vec<Segment> {
        outline::segments(&self.stations)
    }

    /// The outline the air sees: the shaft with the grip's cord over it (its front and rear steps included as
    /// vertical segments).
    pub(crate) fn outer(&self) -> Vec<Segment> {
        outline::with_sleeve(&self.stations, self.grip.from_tip_m, self.grip.to_tip_m, self.grip.over_shaft_m)
    }

    /// Mass (kg), CG from the tip (m) and pitch inertia about the CG (kg m^2). Measured numbers are kept; an
    /// inertia not measured is that of a uniform wall (mass per metre proportional to the diameter) with the
    /// measured mass and CG. Exact integrals over the outline and the parts.
    pub fn mass_properties(&self) -> (f64, f64, f64) {
        match self.mass {
            Mass::Parts { head_length_m, head_kg, shaft_kg_per_m, grip_kg } => {
                let (l, g) = (self.length_m(), self.grip);
                // Three uniform pieces: the head, the shaft behind it, the grip; each a rod's moments.
                let rod = |a: f64, b: f64, m: f64| [m, m * 0.5 * (a + b), m * (a * a + a * b + b * b) / 3.0];
                let pieces = [
                    rod(0.0, head_length_m, head_kg),
                    rod(head_length_m, l, shaft_kg_per_m * (l - head_length_m).max(0.0)),
                    rod(g.from_tip_m, g.to_tip_m, grip_kg),
                ];
                let [m, mx, mxx] = pieces.iter().fold([0.0; 3], |s, p| [s[0] + p[0], s[1] + p[1], s[2] + p[2]]);
                let cg = mx / m;
                (m, cg, mxx - m * cg * cg)
            }
            Mass::Measured { mass_kg, cg_from_tip_m, pitch_inertia_kgm2 } => {
                let segs = self.shaft();
                let [m, mx, mxx] = [0, 1, 2].map(|k| outline::integral(&segs, |x, d| d * x.powi(k)));
                // The wall's distribution scaled to the measured mass, its second moment about the measured CG.
                let k = mass_kg / m;
                let about_cg = k * (mxx - 2.0 * cg_from_tip_m * mx + cg_from_tip_m * cg_from_tip_m * m);
                (mass_kg, cg_from_tip_m, pitch_inertia_kgm2.unwrap_or(about_cg))
            }
        }
    }

    /// The javelin's physical numbers.
    pub fn javelin(&self) -> Javelin {
        let (mass_kg, cg_from_tip_m, pitch_inertia_kgm2) = self.mass_properties();
        Javelin {
            name: self.name.clone(),
            maker: self.maker.clone(),
            rules: self.rules.clone(),
            rule_set: self.rule_set.clone(),
            mass_kg,
            length_m: self.length_m(),
            diameter_m: self.max_diameter_m(),
            cg_from_tip_m,
            pitch_inertia_kgm2,
        }
    }
}
