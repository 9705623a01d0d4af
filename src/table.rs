//! Javelin models from TOML tables, format 1 (SPEC.md section 2).
//!
//! Parsing has two stages, as ripgrep does with its raw and checked arguments: serde reads the text into
//! [`RawFile`]-like structs that keep the byte span of every field, then [`TableModel::from_toml`] checks
//! every rule and builds the model. Every error names the file, the line and the field.
//!
//! *Architecture invariant*: this module reads no files itself; callers hand it the text and a name for it.

use crate::aero::{AeroError, AeroModel, AeroReference, Coefficients, FieldProblem, Javelin, Lookup};
use serde::Deserialize;
use std::fmt;
use toml::Spanned;

/// The table format this code reads.
pub const FORMAT: i64 = 1;

/// One problem in a model file: where it is and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct DataError {
    /// The file (or a name for the text, such as `bundled:apollo-men-800`).
    pub file: String,
    /// 1-based line, when the problem has a place in the text.
    pub line: Option<usize>,
    /// The field, e.g. `aero.table[0].points[3]`.
    pub field: String,
    /// What is wrong and what was expected.
    pub message: String,
}

impl fmt::Display for DataError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}: {}", self.file, line, self.field, self.message),
            None => write!(f, "{}: {}: {}", self.file, self.field, self.message),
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

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    format: Spanned<i64>,
    javelin: RawJavelin,
    aero: RawAero,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJavelin {
    name: String,
    #[serde(default)]
    maker: String,
    #[serde(default)]
    rules: String,
    mass_kg: Spanned<f64>,
    length_m: Spanned<f64>,
    diameter_m: Spanned<f64>,
    cg_from_tip_m: Spanned<f64>,
    pitch_inertia_kgm2: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAero {
    reference_area_m2: Spanned<f64>,
    reference_length_m: Spanned<f64>,
    moment_reference_from_tip_m: Spanned<f64>,
    pitch_damping_cmq: Option<Spanned<f64>>,
    #[serde(default)]
    symmetric: bool,
    #[serde(default)]
    source: String,
    table: Spanned<Vec<RawTable>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTable {
    airspeed_mps: Option<Spanned<f64>>,
    points: Spanned<Vec<Spanned<Vec<f64>>>>,
}

/// Coefficients at one air speed, against alpha.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedTable {
    /// The air speed of this table in m/s (NaN-free; the only table's speed is 0 when none was given).
    pub airspeed_mps: f64,
    /// Angles of attack in radians, strictly increasing.
    pub alpha_rad: Vec<f64>,
    /// Coefficients at each alpha.
    pub coefficients: Vec<Coefficients>,
    /// 1 / the spacing of alpha when it is uniform (to 1e-12 relative): a direct index instead of a search.
    pub inv_uniform_step: Option<f64>,
}

impl SpeedTable {
    /// Builds a table, noticing a uniform alpha spacing.
    pub fn new(airspeed_mps: f64, alpha_rad: Vec<f64>, coefficients: Vec<Coefficients>) -> SpeedTable {
        let n = alpha_rad.len();
        let step = if n >= 2 { (alpha_rad[n - 1] - alpha_rad[0]) / (n - 1) as f64 } else { 0.0 };
        let uniform = n >= 2 && alpha_rad.windows(2).all(|w| ((w[1] - w[0]) - step).abs() <= 1e-12 * step.abs());
        SpeedTable { airspeed_mps, alpha_rad, coefficients, inv_uniform_step: uniform.then_some(1.0 / step) }
    }
}

impl SpeedTable {
    #[inline]
    fn at(&self, alpha_rad: f64) -> (Coefficients, bool) {
        let a = &self.alpha_rad;
        let c = &self.coefficients;
        let last = a.len() - 1;
        if alpha_rad <= a[0] {
            return (c[0], alpha_rad < a[0]);
        }
        if alpha_rad >= a[last] {
            return (c[last], alpha_rad > a[last]);
        }
        // a[0] < alpha < a[last]: the segment k from a[k] to a[k + 1], and the fraction t along it. A uniform
        // grid gives both from one multiplication (no search, no division).
        let (k, t) = match self.inv_uniform_step {
            Some(inv_step) => {
                let pos = (alpha_rad - a[0]) * inv_step;
                let k = (pos as usize).min(last - 1);
                (k, pos - k as f64)
            }
            None => {
                let k = a.partition_point(|&x| x <= alpha_rad) - 1;
                (k, (alpha_rad - a[k]) / (a[k + 1] - a[k]))
            }
        };
        let (lo, hi) = (c[k], c[k + 1]);
        (
            Coefficients {
                cl: lo.cl + t * (hi.cl - lo.cl),
                cd: lo.cd + t * (hi.cd - lo.cd),
                cm: lo.cm + t * (hi.cm - lo.cm),
            },
            false,
        )
    }
}

/// A javelin whose coefficients come from tables: linear in alpha, linear in air speed between tables and
/// clamped outside them.
#[derive(Debug, Clone, PartialEq)]
pub struct TableModel {
    javelin: Javelin,
    reference: AeroReference,
    /// True when rows give alpha >= 0 and CL, CM are odd and CD even in alpha.
    pub symmetric: bool,
    /// The file's `source` note.
    pub source: String,
    /// The tables, in increasing air speed.
    pub tables: Vec<SpeedTable>,
    origin: String,
}

fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// The field a line of TOML text belongs to, for messages from the TOML parser that have a place but no field
/// name: the key on that line, else the nearest key or table header above it (inside a multi-line array).
fn key_on_line(text: &str, line: usize) -> String {
    let lines: Vec<&str> = text.lines().take(line.max(1)).collect();
    for (i, l) in lines.iter().enumerate().rev() {
        let l = l.trim();
        let key = match l.split_once('=') {
            Some((k, _)) => k.trim(),
            // A table header ([aero], [[aero.table]]), not a row of numbers.
            None if l.starts_with('[')
                && l.ends_with(']')
                && l[1..].starts_with(|c: char| c == '[' || c.is_ascii_alphabetic()) =>
            {
                l
            }
            None => "",
        };
        if !key.is_empty() && !key.starts_with('#') {
            return if i + 1 == lines.len() { key.to_string() } else { format!("{key} (near)") };
        }
    }
    "(file)".to_string()
}

struct Checker<'a> {
    file: &'a str,
    text: &'a str,
    errors: Vec<DataError>,
}

impl Checker<'_> {
    fn at(&mut self, span: std::ops::Range<usize>, field: impl Into<String>, message: impl Into<String>) {
        self.errors.push(DataError {
            file: self.file.to_string(),
            line: Some(line_of(self.text, span.start)),
            field: field.into(),
            message: message.into(),
        });
    }
}

impl TableModel {
    /// Parses and checks a format-1 model. `file` names the text in messages (a path, or `bundled:NAME`).
    pub fn from_toml(text: &str, file: &str) -> Result<TableModel, DataErrors> {
        let raw: RawFile = match toml::from_str(text) {
            Ok(raw) => raw,
            Err(e) => {
                let line = e.span().map(|s| line_of(text, s.start));
                let field = line.map(|l| key_on_line(text, l)).unwrap_or_else(|| "(file)".into());
                return Err(DataErrors(vec![DataError {
                    file: file.into(),
                    line,
                    field,
                    message: e.message().trim().to_string(),
                }]));
            }
        };
        let mut ck = Checker { file, text, errors: Vec::new() };
        if *raw.format.get_ref() != FORMAT {
            ck.at(
                raw.format.span(),
                "format",
                format!("this program reads format {FORMAT}, the file says {}", raw.format.get_ref()),
            );
            return Err(DataErrors(ck.errors));
        }
        let j = &raw.javelin;
        let javelin = Javelin {
            name: j.name.clone(),
            maker: j.maker.clone(),
            rules: j.rules.clone(),
            mass_kg: *j.mass_kg.get_ref(),
            length_m: *j.length_m.get_ref(),
            diameter_m: *j.diameter_m.get_ref(),
            cg_from_tip_m: *j.cg_from_tip_m.get_ref(),
            pitch_inertia_kgm2: *j.pitch_inertia_kgm2.get_ref(),
        };
        let a = &raw.aero;
        let reference = AeroReference {
            reference_area_m2: *a.reference_area_m2.get_ref(),
            reference_length_m: *a.reference_length_m.get_ref(),
            moment_reference_from_tip_m: *a.moment_reference_from_tip_m.get_ref(),
            pitch_damping_cmq: a.pitch_damping_cmq.as_ref().map_or(0.0, |s| *s.get_ref()),
        };
        let span_of = |field: &str| -> std::ops::Range<usize> {
            match field {
                "javelin.mass_kg" => j.mass_kg.span(),
                "javelin.length_m" => j.length_m.span(),
                "javelin.diameter_m" => j.diameter_m.span(),
                "javelin.cg_from_tip_m" => j.cg_from_tip_m.span(),
                "javelin.pitch_inertia_kgm2" => j.pitch_inertia_kgm2.span(),
                "aero.reference_area_m2" => a.reference_area_m2.span(),
                "aero.reference_length_m" => a.reference_length_m.span(),
                "aero.moment_reference_from_tip_m" => a.moment_reference_from_tip_m.span(),
                "aero.pitch_damping_cmq" => a.pitch_damping_cmq.as_ref().map_or(0..0, |s| s.span()),
                _ => 0..0,
            }
        };
        let problems: Vec<FieldProblem> = javelin.problems().into_iter().chain(reference.problems()).collect();
        for p in problems {
            ck.at(span_of(&p.field), p.field, p.message);
        }
        let tables = check_tables(&mut ck, a);
        if !ck.errors.is_empty() {
            return Err(DataErrors(ck.errors));
        }
        Ok(TableModel {
            javelin,
            reference,
            symmetric: a.symmetric,
            source: a.source.clone(),
            tables,
            origin: file.to_string(),
        })
    }

    /// The smallest and largest alpha the data cover, in radians (mirrored for a symmetric model).
    pub fn alpha_range_rad(&self) -> (f64, f64) {
        let t = &self.tables[0];
        let hi = *t.alpha_rad.last().unwrap_or(&0.0);
        if self.symmetric { (-hi, hi) } else { (t.alpha_rad[0], hi) }
    }
}

fn check_tables(ck: &mut Checker<'_>, a: &RawAero) -> Vec<SpeedTable> {
    let raw_tables = a.table.get_ref();
    if raw_tables.is_empty() {
        ck.at(a.table.span(), "aero.table", "at least one [[aero.table]] is needed");
        return Vec::new();
    }
    let several = raw_tables.len() > 1;
    let mut tables = Vec::with_capacity(raw_tables.len());
    for (ti, t) in raw_tables.iter().enumerate() {
        let tname = format!("aero.table[{ti}]");
        let speed = match &t.airspeed_mps {
            Some(s) => {
                let v = *s.get_ref();
                if !(v.is_finite() && v >= 0.0) {
                    ck.at(
                        s.span(),
                        format!("{tname}.airspeed_mps"),
                        format!("must be a finite number >= 0, found {v}"),
                    );
                }
                v
            }
            None => {
                if several {
                    ck.at(
                        t.points.span(),
                        format!("{tname}.airspeed_mps"),
                        "missing: every table needs airspeed_mps when there are several tables",
                    );
                }
                0.0
            }
        };
        let rows = t.points.get_ref();
        if rows.len() < 2 {
            ck.at(
                t.points.span(),
                format!("{tname}.points"),
                format!("needs at least two points, found {}", rows.len()),
            );
            continue;
        }
        let mut alpha_rad = Vec::with_capacity(rows.len());
        let mut coefficients = Vec::with_capacity(rows.len());
        let mut prev: Option<f64> = None;
        for (ri, row) in rows.iter().enumerate() {
            let field = format!("{tname}.points[{ri}]");
            let r = row.get_ref();
            if r.len() != 4 {
                ck.at(row.span(), field, format!("expected 4 numbers [alpha_deg, cl, cd, cm], found {}", r.len()));
                continue;
            }
            if let Some(bad) = r.iter().position(|v| !v.is_finite()) {
                let col = ["alpha_deg", "cl", "cd", "cm"][bad];
                ck.at(row.span(), field, format!("{col} is not a finite number ({})", r[bad]));
                continue;
            }
            let (alpha, cl, cd, cm) = (r[0], r[1], r[2], r[3]);
            if !(-180.0..=180.0).contains(&alpha) {
                ck.at(row.span(), field, format!("alpha_deg must be within -180 to 180, found {alpha}"));
                continue;
            }
            if a.symmetric && alpha < 0.0 {
                ck.at(row.span(), field, format!("symmetric tables give alpha >= 0 only, found {alpha}"));
                continue;
            }
            if cd < 0.0 {
                ck.at(row.span(), field, format!("cd must not be negative, found {cd}"));
                continue;
            }
            if let Some(p) = prev {
                if alpha == p {
                    ck.at(
                        row.span(),
                        field,
                        format!("alpha {alpha} deg appears twice: alpha must be strictly increasing"),
                    );
                    continue;
                } else if alpha < p {
                    ck.at(
                        row.span(),
                        field,
                        format!("alpha {alpha} deg comes after {p} deg: alpha must be strictly increasing"),
                    );
                    continue;
                }
            }
            prev = Some(alpha);
            alpha_rad.push(alpha.to_radians());
            coefficients.push(Coefficients { cl, cd, cm });
        }
        tables.push(SpeedTable::new(speed, alpha_rad, coefficients));
    }
    if several {
        for w in 1..tables.len() {
            if tables[w].airspeed_mps <= tables[w - 1].airspeed_mps {
                let span = raw_tables[w].airspeed_mps.as_ref().map_or(0..0, |s| s.span());
                ck.at(
                    span,
                    format!("aero.table[{w}].airspeed_mps"),
                    "tables must be given in strictly increasing airspeed_mps",
                );
            }
        }
    }
    tables
}

impl AeroModel for TableModel {
    fn javelin(&self) -> &Javelin {
        &self.javelin
    }

    fn reference(&self) -> &AeroReference {
        &self.reference
    }

    fn coefficients(&self, alpha_rad: f64, airspeed_mps: f64) -> Result<Lookup, AeroError> {
        let (a, sign) = if self.symmetric && alpha_rad < 0.0 { (-alpha_rad, -1.0) } else { (alpha_rad, 1.0) };
        let tables = &self.tables;
        let (mut c, clamped) = if tables.len() == 1 || airspeed_mps <= tables[0].airspeed_mps {
            tables[0].at(a)
        } else if airspeed_mps >= tables[tables.len() - 1].airspeed_mps {
            tables[tables.len() - 1].at(a)
        } else {
            let i = tables.partition_point(|t| t.airspeed_mps <= airspeed_mps);
            let (lo, hi) = (&tables[i - 1], &tables[i]);
            let s = (airspeed_mps - lo.airspeed_mps) / (hi.airspeed_mps - lo.airspeed_mps);
            let (cl, k) = lo.at(a);
            let (ch, _) = hi.at(a);
            (
                Coefficients {
                    cl: cl.cl + s * (ch.cl - cl.cl),
                    cd: cl.cd + s * (ch.cd - cl.cd),
                    cm: cl.cm + s * (ch.cm - cl.cm),
                },
                k,
            )
        };
        c.cl *= sign;
        c.cm *= sign;
        Ok(Lookup { coefficients: c, clamped_alpha: clamped })
    }

    fn origin(&self) -> &str {
        &self.origin
    }

    fn kind(&self) -> &'static str {
        "table"
    }

    fn notes(&self) -> Vec<String> {
        let (lo, hi) = self.alpha_range_rad();
        let speeds: Vec<String> = self.tables.iter().map(|t| format!("{}", t.airspeed_mps)).collect();
        vec![
            format!("source: {}", if self.source.is_empty() { "(not given)" } else { &self.source }),
            format!(
                "{} table(s){}, alpha {:.1} to {:.1} deg{}",
                self.tables.len(),
                if self.tables.len() > 1 { format!(" at {} m/s", speeds.join(", ")) } else { String::new() },
                lo.to_degrees(),
                hi.to_degrees(),
                if self.symmetric { " (symmetric)" } else { "" }
            ),
        ]
    }
}
