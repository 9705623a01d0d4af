//! The implement rules (docs/bench.md): World Athletics javelin specifications kept as data in
//! `help/rules.toml` (compiled in), and the check of a javelin against the rule set it names.

use crate::aero::Javelin;
use crate::text::num;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::sync::OnceLock;

/// One implement specification.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RuleSet {
    /// The key a model names in `rule_set` (`men-800`).
    pub key: String,
    /// What it is, in words.
    pub name: String,
    /// Where the figures come from.
    pub source: String,
    /// The least mass, kg.
    pub mass_min_kg: f64,
    /// Overall length, m.
    pub length_m: [f64; 2],
    /// Tip to centre of gravity, m.
    pub cg_from_tip_m: [f64; 2],
    /// Diameter of the shaft at its thickest point, m.
    pub diameter_m: [f64; 2],
    /// The rules of shape, checked on a profile (docs/design.md); `None` where the file has none.
    #[serde(default)]
    pub shape: Option<ShapeRules>,
}

/// The rules of shape of one implement's table of dimensions: what a profile of that mass must be.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeRules {
    /// Where they come from, and whether they were checked against the rule's text.
    pub source: String,
    /// The width of the grip, m.
    pub grip_width_m: [f64; 2],
    /// The metal head's length (checked when the mass is given as parts), m.
    pub head_length_m: [f64; 2],
    /// The diameter 150 mm from the tip, at most this share of the largest.
    pub tip_150mm_max_share: f64,
    /// The diameter midway between the tip and the CG, at least this share of the largest.
    pub midway_min_share: f64,
    /// The diameter 150 mm from the tail, at least this share of the largest.
    pub tail_150mm_min_share: f64,
}

/// The rules of construction every javelin keeps, whatever its mass.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Construction {
    /// The most the grip's cord may exceed the shaft's diameter, m.
    pub grip_over_shaft_max_m: f64,
    /// The most the diameter may fall from immediately in front of the grip to immediately behind it, m.
    pub grip_taper_max_m: f64,
    /// How far below the largest diameter the one immediately in front of the grip may be and still be
    /// called the largest (a measurement's resolution), m.
    pub largest_in_front_tolerance_m: f64,
    /// The most the diameter may fall behind the head, m.
    pub behind_head_reduction_max_m: f64,
    /// How far behind the head that fall may extend, m.
    pub behind_head_extent_max_m: f64,
    /// The straight edge laid along the profile, m.
    pub straight_edge_m: f64,
    /// The feeler that must not pass between it and the profile, m.
    pub straight_feeler_m: f64,
    /// The feeler just behind the head, m.
    pub behind_head_feeler_m: f64,
    /// The largest angle of the tip, deg.
    pub tip_angle_max_deg: f64,
    /// The least diameter at the tail, m.
    pub tail_min_m: f64,
    /// Each rule's place in the rules and whether its wording was checked against the text.
    pub citations: Citations,
}

/// Where each rule of construction is in the rules.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Citations {
    /// The grip covers the CG.
    pub grip_covers_cg: String,
    /// The grip over the shaft.
    pub grip_over_shaft: String,
    /// The largest diameter immediately in front of the grip.
    pub largest_in_front: String,
    /// The fall across the grip.
    pub grip_taper: String,
    /// The taper to the tip, with the reduction behind the head.
    pub taper_to_tip: String,
    /// The taper to the tail.
    pub taper_to_tail: String,
    /// The straight-or-convex profile.
    pub straight_or_convex: String,
    /// The tip's angle.
    pub tip_angle: String,
    /// The tail's least diameter.
    pub tail_min: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RulesFile {
    #[allow(dead_code)]
    format: i64,
    construction: Construction,
    rule_set: Vec<RuleSet>,
}

fn file() -> Option<&'static RulesFile> {
    static DATA: OnceLock<Option<RulesFile>> = OnceLock::new();
    // Tested: the shipped file parses (tests/suite/modules).
    DATA.get_or_init(|| toml::from_str::<RulesFile>(include_str!("../help/rules.toml")).ok()).as_ref()
}

/// The rules of construction every javelin keeps.
pub(crate) fn construction() -> Option<&'static Construction> {
    file().map(|f| &f.construction)
}

/// Every rule set of `help/rules.toml`.
pub fn all() -> &'static [RuleSet] {
    file().map_or(&[], |f| f.rule_set.as_slice())
}

/// The rule set with this key.
pub fn find(key: &str) -> Option<&'static RuleSet> {
    all().iter().find(|r| r.key == key)
}

/// The keys, for messages.
pub(crate) fn keys() -> String {
    all().iter().map(|r| r.key.as_str()).collect::<Vec<_>>().join(", ")
}

/// One field outside its allowed range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Violation {
    /// The field of `[javelin]`.
    pub field: String,
    /// Its value.
    pub value: f64,
    /// What is allowed, in words with the unit.
    pub allowed: String,
    /// The rule set.
    #[serde(skip)]
    pub rule_set: String,
    /// The unit.
    #[serde(skip)]
    pub unit: &'static str,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {} {}: outside {} for {}", self.field, num(self.value), self.unit, self.allowed, self.rule_set)
    }
}

/// A javelin's standing under its rule set (the JSON object of docs/bench.md).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RulesReport {
    /// The rule set named, if any.
    pub rule_set: Option<String>,
    /// Whether every checked field is inside its range (`None` without a rule set).
    pub conforms: Option<bool>,
    /// The fields outside.
    pub violations: Vec<Violation>,
}

impl RulesReport {
    /// One line for the user: `men-800: conforms`, `no rule set`, or the violations.
    pub fn summary(&self) -> String {
        match (&self.rule_set, self.conforms) {
            (None, _) => "no rule set named".into(),
            (Some(k), Some(true)) => format!("{k}: conforms (mass, length, tip to CG, diameter)"),
            (Some(k), _) if self.violations.is_empty() => format!("{k}: unknown rule set (known: {})", keys()),
            (Some(_), _) => self.violations.iter().map(|v| v.to_string()).collect::<Vec<_>>().join("; "),
        }
    }
}

/// Checks a javelin against the rule set it names.
pub fn check(j: &Javelin) -> RulesReport {
    let Some(key) = &j.rule_set else {
        return RulesReport { rule_set: None, conforms: None, violations: Vec::new() };
    };
    let Some(r) = find(key) else {
        return RulesReport { rule_set: Some(key.clone()), conforms: Some(false), violations: Vec::new() };
    };
    let mut v = Vec::new();
    let mut range = |field: &str, value: f64, [lo, hi]: [f64; 2], digits: usize| {
        // A hair of rounding (1e-9) is not a violation: 0.92 m written in a file is 0.92 m.
        if !(lo - 1e-9..=hi + 1e-9).contains(&value) {
            v.push(Violation {
                field: field.into(),
                value,
                allowed: format!("{lo:.digits$} to {hi:.digits$} m"),
                rule_set: key.clone(),
                unit: "m",
            });
        }
    };
    range("length_m", j.length_m, r.length_m, 2);
    range("cg_from_tip_m", j.cg_from_tip_m, r.cg_from_tip_m, 2);
    range("diameter_m", j.diameter_m, r.diameter_m, 3);
    // A NaN mass is not at least anything: written so that it is a violation.
    if j.mass_kg.is_nan() || j.mass_kg < r.mass_min_kg - 1e-9 {
        v.push(Violation {
            field: "mass_kg".into(),
            value: j.mass_kg,
            allowed: format!("at least {:.3} kg", r.mass_min_kg),
            rule_set: key.clone(),
            unit: "kg",
        });
    }
    RulesReport { rule_set: Some(key.clone()), conforms: Some(v.is_empty()), violations: v }
}
