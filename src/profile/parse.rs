//! Reading a profile file: the TOML as written, checked field by field, every problem named by line and field.

use super::{Grip, MAX_STATIONS, Mass, Profile};
use crate::table::{Checker, DataErrors, DataKind, syntax_error};
use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    format: Spanned<i64>,
    javelin: RawJavelin,
    profile: RawProfile,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJavelin {
    name: Spanned<String>,
    maker: Option<String>,
    rules: Option<String>,
    rule_set: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProfile {
    stations: Spanned<Vec<Spanned<toml::Value>>>,
    grip: Spanned<RawGrip>,
    #[serde(default)]
    surface_roughness_m: Option<Spanned<f64>>,
    mass: Option<Spanned<RawMass>>,
    parts: Option<Spanned<RawParts>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGrip {
    from_tip_m: f64,
    to_tip_m: f64,
    over_shaft_m: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMass {
    mass_kg: f64,
    cg_from_tip_m: f64,
    pitch_inertia_kgm2: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHead {
    length_m: f64,
    mass_kg: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParts {
    head: RawHead,
    shaft_kg_per_m: f64,
    grip_kg: f64,
}

impl Checker<'_> {
    /// A number that must lie in `lo..=hi` (and be finite).
    fn within(
        &mut self,
        span: &std::ops::Range<usize>,
        field: &str,
        value: f64,
        (lo, hi): (f64, f64),
        unit: &'static str,
    ) {
        if !(value.is_finite() && (lo..=hi).contains(&value)) {
            self.at(Some(span.clone()), field, DataKind::OutOfRange { value, lo, hi, unit });
        }
    }
}

impl Profile {
    /// Parses and checks a format-1 profile; `file` names it in messages. Every problem is named by line and
    /// field.
    pub fn from_toml(text: &str, file: &str) -> Result<Profile, DataErrors> {
        let raw: RawFile = toml::from_str(text).map_err(|e| read_error(text, file, &e))?;
        let mut ck = Checker { file, text, errors: Vec::new() };
        if *raw.format.get_ref() != crate::table::FORMAT {
            ck.at(Some(raw.format.span()), "format", DataKind::Format { found: *raw.format.get_ref() });
            return Err(DataErrors(ck.errors));
        }
        let p = &raw.profile;
        let stations = check_stations(&mut ck, &p.stations);
        let length = stations.last().map_or(f64::NAN, |s| s[0]);
        let g = p.grip.get_ref();
        let grip = Grip { from_tip_m: g.from_tip_m, to_tip_m: g.to_tip_m, over_shaft_m: g.over_shaft_m };
        let gs = p.grip.span();
        if !(grip.from_tip_m.is_finite()
            && grip.to_tip_m.is_finite()
            && grip.from_tip_m > 0.0
            && grip.to_tip_m > grip.from_tip_m
            && (length.is_nan() || grip.to_tip_m < length))
        {
            let kind = DataKind::GripOutside { from_tip_m: grip.from_tip_m, to_tip_m: grip.to_tip_m, length_m: length };
            ck.at(Some(gs.clone()), "profile.grip", kind);
        }
        ck.within(&gs, "profile.grip.over_shaft_m", grip.over_shaft_m, (0.0, 0.02), "m");
        let roughness_m = p.surface_roughness_m.as_ref().map_or(0.0, |r| *r.get_ref());
        if let Some(r) = &p.surface_roughness_m {
            ck.within(&r.span(), "profile.surface_roughness_m", roughness_m, (0.0, 0.001), "m");
        }
        let Some(mass) = check_mass(&mut ck, p, length) else {
            return Err(DataErrors(ck.errors));
        };
        if let Some(rs) = &raw.javelin.rule_set
            && crate::rules::find(rs.get_ref()).is_none()
        {
            // (`DataKind::RuleSet` words it with the rule sets there are.)
            ck.at(Some(rs.span()), "javelin.rule_set", DataKind::RuleSet(rs.get_ref().clone()));
        }
        let name = raw.javelin.name.get_ref().clone();
        if let Some(pr) = crate::text::text_problem(&name) {
            ck.at(Some(raw.javelin.name.span()), "javelin.name", DataKind::Text(pr));
        }
        if !ck.errors.is_empty() {
            return Err(DataErrors(ck.errors));
        }
        let profile = Profile {
            name,
            maker: raw.javelin.maker.clone().unwrap_or_default(),
            rules: raw.javelin.rules.clone().unwrap_or_default(),
            rule_set: raw.javelin.rule_set.as_ref().map(|r| r.get_ref().clone()),
            stations,
            grip,
            roughness_m,
            mass,
        };
        // The physical numbers the outline and mass give, checked as a model file's are.
        let j = profile.javelin();
        let problems = j.problems();
        if !problems.is_empty() {
            for p in problems {
                // A text field's problem is at its own line; a number's is computed from the stations.
                let span = match p.field.as_str() {
                    "javelin.name" => raw.javelin.name.span(),
                    "javelin.rule_set" => raw.javelin.rule_set.as_ref().map_or(raw.javelin.name.span(), |r| r.span()),
                    _ => raw.profile.stations.span(),
                };
                let field = if p.field.starts_with("javelin.name") || p.field.starts_with("javelin.rule_set") {
                    p.field.clone()
                } else {
                    p.field.replace("javelin.", "profile (computed) ")
                };
                ck.at(Some(span), field, DataKind::Field(p.kind));
            }
            return Err(DataErrors(ck.errors));
        }
        Ok(profile)
    }
}

/// Checks the mass, measured or as parts (one of the two); `None` when neither or both are given.
fn check_mass(ck: &mut Checker<'_>, p: &RawProfile, length: f64) -> Option<Mass> {
    Some(match (&p.mass, &p.parts) {
        (Some(m), None) => {
            let (s, v) = (m.span(), m.get_ref());
            ck.within(&s, "profile.mass.mass_kg", v.mass_kg, (0.1, 5.0), "kg");
            if !(v.cg_from_tip_m.is_finite() && v.cg_from_tip_m > 0.0 && (length.is_nan() || v.cg_from_tip_m < length))
            {
                let kind = DataKind::CgOutside { cg_m: v.cg_from_tip_m, length_m: length };
                ck.at(Some(s.clone()), "profile.mass.cg_from_tip_m", kind);
            }
            if let Some(i) = v.pitch_inertia_kgm2 {
                ck.within(&s, "profile.mass.pitch_inertia_kgm2", i, (0.001, 10.0), "kg m^2");
            }
            Mass::Measured {
                mass_kg: v.mass_kg,
                cg_from_tip_m: v.cg_from_tip_m,
                pitch_inertia_kgm2: v.pitch_inertia_kgm2,
            }
        }
        (None, Some(parts)) => {
            let (s, v) = (parts.span(), parts.get_ref());
            ck.within(
                &s,
                "profile.parts.head.length_m",
                v.head.length_m,
                (0.01, if length.is_nan() { 5.0 } else { length }),
                "m",
            );
            ck.within(&s, "profile.parts.head.mass_kg", v.head.mass_kg, (0.0, 5.0), "kg");
            ck.within(&s, "profile.parts.shaft_kg_per_m", v.shaft_kg_per_m, (0.0, 5.0), "kg/m");
            ck.within(&s, "profile.parts.grip_kg", v.grip_kg, (0.0, 1.0), "kg");
            Mass::Parts {
                head_length_m: v.head.length_m,
                head_kg: v.head.mass_kg,
                shaft_kg_per_m: v.shaft_kg_per_m,
                grip_kg: v.grip_kg,
            }
        }
        (Some(m), Some(_)) => {
            ck.at(Some(m.span()), "profile.mass", DataKind::MassTwice);
            return None;
        }
        (None, None) => {
            ck.at(Some(p.grip.span()), "profile.mass", DataKind::MassMissing);
            return None;
        }
    })
}

/// Checks the stations: at least three, at most [`MAX_STATIONS`], each `[from tip m, diameter m]` as two
/// numbers, strictly increasing from 0, diameters of a javelin's size.
fn check_stations(ck: &mut Checker<'_>, raw: &Spanned<Vec<Spanned<toml::Value>>>) -> Vec<[f64; 2]> {
    let rows = raw.get_ref();
    if rows.len() < 3 || rows.len() > MAX_STATIONS {
        let kind = DataKind::StationCount { found: rows.len(), most: MAX_STATIONS };
        ck.at(Some(raw.span()), "profile.stations", kind);
        return Vec::new();
    }
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(rows.len());
    for (i, r) in rows.iter().enumerate() {
        let field = format!("profile.stations[{i}]");
        let Some([x, d]) = pair(r.get_ref()) else {
            ck.at(Some(r.span()), field, DataKind::StationNotPair(shown(r.get_ref())));
            continue;
        };
        if i == 0 && x != 0.0 {
            ck.at(Some(r.span()), &field, DataKind::TipNotAtZero(x));
        }
        if let Some(prev) = out.last()
            && x <= prev[0]
        {
            ck.at(Some(r.span()), &field, DataKind::StationOrder { at_m: x, before_m: prev[0] });
        }
        if !(0.0..=0.05).contains(&d) {
            ck.at(Some(r.span()), &field, DataKind::Diameter(d));
        }
        if !(0.0..=4.0).contains(&x) {
            ck.at(Some(r.span()), &field, DataKind::StationPlace(x));
        }
        out.push([x, d]);
    }
    out
}

/// A station's two numbers (integers or floats), when it is an array of two finite numbers.
fn pair(v: &toml::Value) -> Option<[f64; 2]> {
    let number = |v: &toml::Value| match v {
        toml::Value::Float(f) if f.is_finite() => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    };
    match v.as_array()?.as_slice() {
        [a, b] => Some([number(a)?, number(b)?]),
        _ => None,
    }
}

/// A value as the user wrote it, shortened, for a message.
fn shown(v: &toml::Value) -> String {
    let s = v.to_string();
    let s: String = s.chars().take(60).collect();
    crate::text::printable(&s).into_owned()
}

/// A TOML error in a profile, in the user's words: where it is (a table header by its text, else the field
/// at that line) and what was expected, without the reader's internal names.
fn read_error(text: &str, file: &str, e: &toml::de::Error) -> DataErrors {
    let mut errors = syntax_error(text, file, e);
    for err in &mut errors.0 {
        if let Some(line) = err.line
            && let Some(t) = text.lines().nth(line - 1).map(str::trim)
            && t.starts_with('[')
        {
            err.field = format!("the table header {}", crate::text::printable(t));
        }
        let DataKind::Syntax(message) = &mut err.kind else { continue };
        *message = plain_words(message);
        // A table where something else was written: say which keys it holds.
        let keys = match err.field.as_str() {
            "profile.parts.head" => Some("{ length_m, mass_kg }"),
            "profile.grip" => Some("{ from_tip_m, to_tip_m, over_shaft_m }"),
            "profile.mass" => Some("[profile.mass] with mass_kg, cg_from_tip_m (and pitch_inertia_kgm2)"),
            "profile.parts" => Some("[profile.parts] with head, shaft_kg_per_m and grip_kg"),
            _ => None,
        };
        if let Some(keys) = keys
            && message.ends_with("expected a table")
        {
            *message = format!("{message} {keys}");
        }
    }
    errors
}

/// Serde's words for the file's parts replaced by what the file should hold.
fn plain_words(message: &str) -> String {
    [
        ("struct RawFile", "a profile file (format, [javelin] and [profile])"),
        ("struct RawJavelin", "a table [javelin] with name (and maker, rules, rule_set)"),
        ("struct RawProfile", "a table [profile] with stations, grip and [profile.mass] or [profile.parts]"),
        ("struct RawGrip", "a table { from_tip_m, to_tip_m, over_shaft_m } of numbers"),
        ("struct RawMass", "a table [profile.mass] with mass_kg, cg_from_tip_m (and pitch_inertia_kgm2)"),
        ("struct RawHead", "a table { length_m, mass_kg } of numbers"),
        ("struct RawParts", "a table [profile.parts] with head, shaft_kg_per_m and grip_kg"),
    ]
    .iter()
    .fold(message.to_owned(), |m, (from, to)| m.replace(from, to))
}
