//! Javelin models from TOML tables, format 1 (SPEC.md section 2).
//!
//! Parsing has two stages, as ripgrep does with its raw and checked arguments: serde reads the text into
//! `RawFile`-like structs that keep the byte span of every field, then [`TableModel::from_toml`] checks
//! every rule and builds the model. Every error names the file, the line and the field.
//!
//! *Architecture invariant*: this module reads no files itself; callers hand it the text and a name for it.

use crate::aero::{AeroError, AeroModel, AeroReference, Coefficients, FieldProblem, Javelin, Lookup};
use crate::flight::Coef;
use crate::lanes::Real;
use serde::Deserialize;
use std::cell::Cell;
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
    name: Spanned<String>,
    maker: Option<Spanned<String>>,
    rules: Option<Spanned<String>>,
    rule_set: Option<Spanned<String>>,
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
    source: Option<Spanned<String>>,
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
    /// Segment k (alpha k to k + 1) as CL, its rise, CD, its rise, CM, its rise: the inline lookup's one
    /// contiguous row a segment (the rises are the differences the interpolation takes), after a row of the
    /// first angle's values with no rise and before one of the last angle's.
    segments: Vec<[f64; 6]>,
}

impl SpeedTable {
    /// Builds a table, noticing a uniform alpha spacing.
    pub fn new(airspeed_mps: f64, alpha_rad: Vec<f64>, coefficients: Vec<Coefficients>) -> SpeedTable {
        let n = alpha_rad.len();
        let step = if n >= 2 { (alpha_rad[n - 1] - alpha_rad[0]) / (n - 1) as f64 } else { 0.0 };
        let uniform = n >= 2 && alpha_rad.windows(2).all(|w| ((w[1] - w[0]) - step).abs() <= 1e-12 * step.abs());
        // Between a row for below the first angle and one for above the last, each with no rise: the inline
        // lookup clamps alpha by clamping the row (no clamp of the fraction along it, on the single flight's
        // chain), and gives the ends' values exactly.
        let flat = |c: &Coefficients| [c.cl, 0.0, c.cd, 0.0, c.cm, 0.0];
        let segments = coefficients
            .first()
            .map(flat)
            .into_iter()
            .chain(coefficients.windows(2).map(|w| {
                let (lo, hi) = (w[0], w[1]);
                [lo.cl, hi.cl - lo.cl, lo.cd, hi.cd - lo.cd, lo.cm, hi.cm - lo.cm]
            }))
            .chain(coefficients.last().map(flat))
            .collect();
        SpeedTable { airspeed_mps, alpha_rad, coefficients, inv_uniform_step: uniform.then_some(1.0 / step), segments }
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
    /// The tables, in increasing air speed ([`TableModel::tables`]).
    tables: Vec<SpeedTable>,
    /// With exactly two tables of one length, each segment of both side by side (the slower first): the
    /// inline lookup's one contiguous row a lane. Empty otherwise.
    pairs: Vec<[f64; 12]>,
    origin: String,
}

/// [`TableModel::pairs`] of these tables.
fn pairs_of(tables: &[SpeedTable]) -> Vec<[f64; 12]> {
    match tables {
        [lo, hi] if lo.segments.len() == hi.segments.len() => lo
            .segments
            .iter()
            .zip(&hi.segments)
            .map(|(a, b)| [a[0], a[1], a[2], a[3], a[4], a[5], b[0], b[1], b[2], b[3], b[4], b[5]])
            .collect(),
        _ => Vec::new(),
    }
}

fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// The dotted field a line of TOML text belongs to, for messages of the TOML parser that have a place but
/// no field name: `aero.table[1].points[2]` for the third row of the second table's points, `javelin.mass_kg`
/// for a key. A small scan of the lines up to the error, not a parser: it follows table headers, keys and
/// the rows of a multi-line array.
fn field_at_line(text: &str, line: usize) -> String {
    let mut section = String::new();
    let mut counts: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    let mut key: Option<String> = None;
    let mut row: Option<usize> = None;
    let mut depth = 0i32;
    for l in text.lines().take(line.max(1)) {
        let code = l.split('#').next().unwrap_or("").trim();
        if code.is_empty() {
            continue;
        }
        if depth == 0 && code.starts_with("[[") && code.ends_with("]]") {
            let name = code[2..code.len() - 2].trim().to_string();
            let n = counts.entry(name.clone()).and_modify(|n| *n += 1).or_insert(0);
            section = format!("{name}[{n}]");
            (key, row) = (None, None);
            continue;
        }
        if depth == 0
            && code.starts_with('[')
            && code.ends_with(']')
            && code[1..].starts_with(|c: char| c.is_ascii_alphabetic())
        {
            section = code[1..code.len() - 1].trim().to_string();
            (key, row) = (None, None);
            continue;
        }
        let value = if depth == 0 {
            match code.split_once('=') {
                Some((k, v)) => {
                    key = Some(k.trim().to_string());
                    row = None;
                    v.trim()
                }
                None => code,
            }
        } else {
            // Inside an array, a line that does not open a row is an element of its own (a stray value).
            if depth == 1 && !code.starts_with('[') && !code.starts_with(']') {
                row = Some(row.map_or(0, |r| r + 1));
            }
            code
        };
        // Rows of a multi-line array: each `[` opened at depth 1 starts a new row.
        for c in value.chars() {
            match c {
                '[' => {
                    depth += 1;
                    if depth == 2 {
                        row = Some(row.map_or(0, |r| r + 1));
                    }
                }
                ']' => depth = (depth - 1).max(0),
                _ => {}
            }
        }
    }
    let mut field = section;
    if let Some(k) = key {
        if !field.is_empty() {
            field.push('.');
        }
        field.push_str(&k);
        if let Some(r) = row {
            field.push_str(&format!("[{r}]"));
        }
    }
    if field.is_empty() { "(file)".into() } else { field }
}

struct Checker<'a> {
    file: &'a str,
    text: &'a str,
    errors: Vec<DataError>,
}

impl Checker<'_> {
    /// Records a problem; `span` is where it is in the text, when it has a place (a missing field has none).
    fn at(&mut self, span: Option<std::ops::Range<usize>>, field: impl Into<String>, message: impl Into<String>) {
        self.errors.push(DataError {
            file: self.file.to_string(),
            line: span.map(|s| line_of(self.text, s.start)),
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
                let field = line.map(|l| field_at_line(text, l)).unwrap_or_else(|| "(file)".into());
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
                Some(raw.format.span()),
                "format",
                format!("this program reads format {FORMAT}, the file says {}", raw.format.get_ref()),
            );
            return Err(DataErrors(ck.errors));
        }
        let j = &raw.javelin;
        let javelin = Javelin {
            name: j.name.get_ref().clone(),
            maker: j.maker.as_ref().map_or_else(String::new, |m| m.get_ref().clone()),
            rules: j.rules.as_ref().map_or_else(String::new, |m| m.get_ref().clone()),
            rule_set: j.rule_set.as_ref().map(|m| m.get_ref().clone()),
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
        let span_of = |field: &str| -> Option<std::ops::Range<usize>> {
            match field {
                "javelin.name" => Some(j.name.span()),
                "javelin.maker" => j.maker.as_ref().map(|s| s.span()),
                "javelin.rules" => j.rules.as_ref().map(|s| s.span()),
                "javelin.rule_set" => j.rule_set.as_ref().map(|s| s.span()),
                "javelin.mass_kg" => Some(j.mass_kg.span()),
                "javelin.length_m" => Some(j.length_m.span()),
                "javelin.diameter_m" => Some(j.diameter_m.span()),
                "javelin.cg_from_tip_m" => Some(j.cg_from_tip_m.span()),
                "javelin.pitch_inertia_kgm2" => Some(j.pitch_inertia_kgm2.span()),
                "aero.reference_area_m2" => Some(a.reference_area_m2.span()),
                "aero.reference_length_m" => Some(a.reference_length_m.span()),
                "aero.moment_reference_from_tip_m" => Some(a.moment_reference_from_tip_m.span()),
                "aero.pitch_damping_cmq" => a.pitch_damping_cmq.as_ref().map(|s| s.span()),
                _ => None,
            }
        };
        let problems: Vec<FieldProblem> =
            javelin.problems().into_iter().chain(reference.problems(javelin.length_m)).collect();
        // Coefficient bounds need sane reference values; with bad ones only finiteness and signs are checked.
        let bounds = if problems.is_empty() {
            javelin.coefficient_bounds(&reference)
        } else {
            Coefficients { cl: f64::MAX, cd: f64::MAX, cm: f64::MAX }
        };
        for p in problems {
            ck.at(span_of(&p.field), p.field, p.message);
        }
        if let Some(rs) = &j.rule_set
            && crate::rules::find(rs.get_ref()).is_none()
        {
            ck.at(
                Some(rs.span()),
                "javelin.rule_set",
                format!(
                    "'{}' is not a rule set of help/rules.toml; expected one of {}",
                    crate::files::printable(rs.get_ref()),
                    crate::rules::keys()
                ),
            );
        }
        if let Some(s) = &a.source
            && let Some(p) = crate::aero::text_problem(s.get_ref())
        {
            ck.at(Some(s.span()), "aero.source", p);
        }
        let tables = check_tables(&mut ck, a, &bounds);
        if !ck.errors.is_empty() {
            return Err(DataErrors(ck.errors));
        }
        Ok(TableModel {
            javelin,
            reference,
            symmetric: a.symmetric,
            source: a.source.as_ref().map_or_else(String::new, |s| s.get_ref().clone()),
            pairs: pairs_of(&tables),
            tables,
            origin: file.to_string(),
        })
    }

    /// This model as a format-1 TOML file that [`TableModel::from_toml`] reads back to the same model.
    /// Numbers are written with Rust's shortest round-trip form, so nothing is lost.
    pub fn to_toml(&self) -> String {
        let j = &self.javelin;
        let r = &self.reference;
        let q = |s: &str| toml::Value::String(s.to_string()).to_string();
        let mut t = format!("format = {FORMAT}\n\n[javelin]\n");
        t += &format!("name = {}\n", q(&j.name));
        t += &format!("maker = {}\n", q(&j.maker));
        t += &format!("rules = {}\n", q(&j.rules));
        if let Some(rs) = &j.rule_set {
            t += &format!("rule_set = {}\n", q(rs));
        }
        t += &format!(
            "mass_kg = {:?}\nlength_m = {:?}\ndiameter_m = {:?}\ncg_from_tip_m = {:?}\npitch_inertia_kgm2 = {:?}\n\n",
            j.mass_kg, j.length_m, j.diameter_m, j.cg_from_tip_m, j.pitch_inertia_kgm2
        );
        t += "[aero]\n";
        t += &format!(
            "reference_area_m2 = {:?}\nreference_length_m = {:?}\nmoment_reference_from_tip_m = {:?}\npitch_damping_cmq = {:?}\n",
            r.reference_area_m2, r.reference_length_m, r.moment_reference_from_tip_m, r.pitch_damping_cmq
        );
        t += &format!("symmetric = {}\nsource = {}\n", self.symmetric, q(&self.source));
        for table in &self.tables {
            t += "\n[[aero.table]]\n";
            if self.tables.len() > 1 {
                t += &format!("airspeed_mps = {:?}\n", table.airspeed_mps);
            }
            t += "# alpha_deg, cl, cd, cm\npoints = [\n";
            for (a, c) in table.alpha_rad.iter().zip(&table.coefficients) {
                t += &format!("  [{:?}, {:?}, {:?}, {:?}],\n", a.to_degrees(), c.cl, c.cd, c.cm);
            }
            t += "]\n";
        }
        t
    }

    /// A copy with CL and CD multiplied by `lift` and `drag` (CM unchanged), under a new name and source.
    pub fn scaled(&self, lift: f64, drag: f64, name: &str, source: &str) -> TableModel {
        let mut m = self.clone();
        m.javelin.name = name.to_string();
        m.source = source.to_string();
        for t in &mut m.tables {
            let c =
                t.coefficients.iter().map(|c| Coefficients { cl: c.cl * lift, cd: c.cd * drag, cm: c.cm }).collect();
            *t = SpeedTable::new(t.airspeed_mps, std::mem::take(&mut t.alpha_rad), c);
        }
        m.pairs = pairs_of(&m.tables);
        m
    }

    /// The tables, in increasing air speed.
    pub fn tables(&self) -> &[SpeedTable] {
        &self.tables
    }

    /// The smallest and largest alpha the data cover, in radians (mirrored for a symmetric model).
    pub fn alpha_range_rad(&self) -> (f64, f64) {
        let t = &self.tables[0];
        let hi = *t.alpha_rad.last().unwrap_or(&0.0);
        if self.symmetric { (-hi, hi) } else { (t.alpha_rad[0], hi) }
    }
}

/// Checks one row `[alpha_deg, cl, cd, cm]` of a table, given the alpha of the row before it (None for the
/// first row). A pure check: the row's alpha in radians and its coefficients, or what is wrong.
fn check_row(
    r: &[f64],
    prev_deg: Option<f64>,
    symmetric: bool,
    bounds: &Coefficients,
) -> Result<(f64, Coefficients), String> {
    if r.len() != 4 {
        return Err(format!("expected 4 numbers [alpha_deg, cl, cd, cm], found {}", r.len()));
    }
    if let Some(bad) = r.iter().position(|v| !v.is_finite()) {
        return Err(format!("{} is not a finite number ({})", ["alpha_deg", "cl", "cd", "cm"][bad], r[bad]));
    }
    let (alpha, c) = (r[0], Coefficients { cl: r[1], cd: r[2], cm: r[3] });
    if !(-180.0..=180.0).contains(&alpha) {
        return Err(format!("alpha_deg must be within -180 to 180, found {}", crate::aero::num(alpha)));
    }
    if symmetric && alpha < 0.0 {
        return Err(format!("symmetric tables give alpha >= 0 only, found {}", crate::aero::num(alpha)));
    }
    match prev_deg {
        Some(p) if alpha == p => {
            return Err(format!(
                "alpha {} deg appears twice: alpha must be strictly increasing",
                crate::aero::num(alpha)
            ));
        }
        Some(p) if alpha < p => {
            return Err(format!(
                "alpha {} deg comes after {} deg: alpha must be strictly increasing",
                crate::aero::num(alpha),
                crate::aero::num(p)
            ));
        }
        _ => {}
    }
    if symmetric {
        if prev_deg.is_none() && alpha != 0.0 {
            return Err(format!(
                "a symmetric table starts at alpha 0 (it is mirrored there), found {}",
                crate::aero::num(alpha)
            ));
        }
        if alpha == 0.0 && (c.cl != 0.0 || c.cm != 0.0) {
            return Err(format!(
                "a symmetric table has cl = cm = 0 at alpha 0 (they are odd in alpha), found cl {} and cm {}",
                crate::aero::num(c.cl),
                crate::aero::num(c.cm)
            ));
        }
    }
    match c.problem(bounds) {
        Some(p) => Err(p),
        None => Ok((alpha.to_radians(), c)),
    }
}

fn check_tables(ck: &mut Checker<'_>, a: &RawAero, bounds: &Coefficients) -> Vec<SpeedTable> {
    let raw_tables = a.table.get_ref();
    if raw_tables.is_empty() {
        ck.at(Some(a.table.span()), "aero.table", "at least one [[aero.table]] is needed");
        return Vec::new();
    }
    let several = raw_tables.len() > 1;
    // Each good table with the index it has in the file, so that later messages name the right one.
    let mut tables: Vec<(usize, SpeedTable)> = Vec::with_capacity(raw_tables.len());
    for (ti, t) in raw_tables.iter().enumerate() {
        let tname = format!("aero.table[{ti}]");
        let speed = match &t.airspeed_mps {
            Some(s) => {
                let v = *s.get_ref();
                if !(v.is_finite() && (0.0..=200.0).contains(&v)) {
                    ck.at(
                        Some(s.span()),
                        format!("{tname}.airspeed_mps"),
                        format!("must be 0 to 200 m/s, found {}", crate::aero::num(v)),
                    );
                }
                v
            }
            None => {
                if several {
                    ck.at(
                        Some(t.points.span()),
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
                Some(t.points.span()),
                format!("{tname}.points"),
                format!("needs at least two points, found {}", rows.len()),
            );
            continue;
        }
        let mut alpha_rad = Vec::with_capacity(rows.len());
        let mut coefficients = Vec::with_capacity(rows.len());
        let mut prev: Option<f64> = None;
        for (ri, row) in rows.iter().enumerate() {
            match check_row(row.get_ref(), prev, a.symmetric, bounds) {
                Ok((alpha, c)) => {
                    prev = Some(row.get_ref()[0]);
                    alpha_rad.push(alpha);
                    coefficients.push(c);
                }
                Err(m) => ck.at(Some(row.span()), format!("{tname}.points[{ri}]"), m),
            }
        }
        tables.push((ti, SpeedTable::new(speed, alpha_rad, coefficients)));
    }
    if several {
        for w in tables.windows(2) {
            let ((_, lo), (ti, hi)) = (&w[0], &w[1]);
            if hi.airspeed_mps <= lo.airspeed_mps {
                let span = raw_tables[*ti].airspeed_mps.as_ref().map(|s| s.span());
                ck.at(
                    span,
                    format!("aero.table[{ti}].airspeed_mps"),
                    "tables must be given in strictly increasing airspeed_mps",
                );
            }
        }
    }
    tables.into_iter().map(|(_, t)| t).collect()
}

impl TableModel {
    /// The coefficients and whether alpha was clamped: linear in alpha, linear in speed between tables.
    #[inline]
    fn lookup(&self, alpha_rad: f64, airspeed_mps: f64) -> (Coefficients, bool) {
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
        (c, clamped)
    }
}

impl AeroModel for TableModel {
    fn javelin(&self) -> &Javelin {
        &self.javelin
    }

    fn reference(&self) -> &AeroReference {
        &self.reference
    }

    fn coefficients(&self, alpha_rad: f64, airspeed_mps: f64) -> Result<Lookup, AeroError> {
        let (coefficients, clamped_alpha) = self.lookup(alpha_rad, airspeed_mps);
        Ok(Lookup { coefficients, clamped_alpha })
    }

    fn coefficients_lanes(
        &self,
        alpha_rad: &crate::lanes::L,
        airspeed_mps: &crate::lanes::L,
        out: &mut crate::aero::LaneCoefficients,
        clamped: &mut [bool; crate::lanes::LANES],
    ) -> Result<(), (usize, AeroError)> {
        for i in 0..crate::lanes::LANES {
            let (c, k) = self.lookup(alpha_rad[i], airspeed_mps[i]);
            (out.cl[i], out.cd[i], out.cm[i], clamped[i]) = (c.cl, c.cd, c.cm, k);
        }
        Ok(())
    }

    fn origin(&self) -> &str {
        &self.origin
    }

    fn kind(&self) -> &'static str {
        "table"
    }

    fn table(&self) -> Option<&TableModel> {
        Some(self)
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

/// The tables of a table model whose speed tables share one uniform alpha grid (the bundled ones do), with
/// the factors on CL and CD of a scaled model: looked up inline and without a branch, for one flight (`f64`)
/// or every lane of a batch (`Lanes`), by the same code. Other tables go through [`AeroModel::coefficients`]
/// and [`AeroModel::coefficients_lanes`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct UniformTables<'a> {
    /// The segments of the only table, or of both tables side by side (`TableModel::pairs`).
    t0: &'a [[f64; 6]],
    pairs: Option<&'a [[f64; 12]]>,
    symmetric: bool,
    a0: f64,
    inv_step: f64,
    /// The position of alpha = 0 among the rows: 1 - alpha 0 / step.
    pos0: f64,
    a_last: f64,
    /// The slowest table's speed, and 1 / the difference of the two speeds (0 with one table).
    v0: f64,
    inv_dv: f64,
    lift: f64,
    drag: f64,
}

impl<'a> UniformTables<'a> {
    /// The model's tables when they can be looked up this way: one table, or two on one uniform grid
    /// (linear in speed between them, clamped outside).
    pub(crate) fn new(model: &'a dyn AeroModel) -> Option<UniformTables<'a>> {
        let (t, lift, drag) = model.scaled_table()?;
        let first = t.tables.first()?;
        let inv_step = first.inv_uniform_step?;
        let n = first.alpha_rad.len();
        // The same grid, and a row for every angle: `lookup` relies on it.
        let same_grid = t.tables.iter().all(|s| s.alpha_rad == first.alpha_rad && s.coefficients.len() == n)
            && (t.tables.len() == 1 || t.pairs.len() == n + 1);
        if !same_grid || t.tables.len() > 2 || n < 2 {
            return None;
        }
        let t1 = t.tables.get(1);
        let inv_dv = t1.map_or(0.0, |t1| 1.0 / (t1.airspeed_mps - first.airspeed_mps));
        Some(UniformTables {
            t0: &first.segments,
            pairs: t1.map(|_| &t.pairs[..]),
            v0: first.airspeed_mps,
            inv_dv,
            symmetric: t.symmetric,
            a0: first.alpha_rad[0],
            inv_step,
            pos0: 1.0 - first.alpha_rad[0] * inv_step,
            a_last: first.alpha_rad[n - 1],
            lift,
            drag,
        })
    }

    /// CL, CD, CM and whether alpha was clamped, for one flight or every lane of a batch (the same code): as
    /// [`TableModel`]'s own lookup, to rounding. No branch per lane (one on the number of tables); each lane
    /// loads one contiguous row a table.
    #[inline(always)]
    pub(crate) fn lookup<T: Real>(&self, alpha_rad: T, airspeed_mps: T) -> (Coef<T>, T::Mask) {
        self.lookup_by(alpha_rad, airspeed_mps, &Fresh)
    }

    /// [`UniformTables::lookup`] for one flight, the row guessed from its last lookup (`guess`): the same bits
    /// as `lookup`, whatever the guess.
    #[inline(always)]
    pub(crate) fn lookup_guessed(&self, alpha_rad: f64, airspeed_mps: f64, guess: &RowGuess) -> (Coef<f64>, bool) {
        self.lookup_by(alpha_rad, airspeed_mps, guess)
    }

    /// The lookup, with `segment` for the row and the fraction along it.
    #[inline(always)]
    fn lookup_by<T: Real>(&self, alpha_rad: T, airspeed_mps: T, segment: &impl Segment<T>) -> (Coef<T>, T::Mask) {
        let c = T::splat;
        let (a, sign) = if self.symmetric {
            (alpha_rad.abs(), T::select(alpha_rad.lt(c(0.0)), c(-1.0), c(1.0)))
        } else {
            (alpha_rad, c(1.0))
        };
        let clamped = a.lt(c(self.a0)) | a.gt(c(self.a_last));
        // The position among the rows, whose first is for below the table (`SpeedTable::segments`): 1 + (alpha -
        // alpha 0) / step, one fused multiply-add. Its row and the fraction along it: outside the table the
        // row is an end's, with no rise, so the fraction needs no clamp.
        let pos = a.mul_add(c(self.inv_step), c(self.pos0));
        let rows = self.pairs.map_or(self.t0.len(), <[_]>::len);
        let (kf, t) = segment.segment(pos, rows);
        let [cl, cd, cm] = match self.pairs {
            // One table: a row of six a lane.
            None => T::interpolate6(kf, t, self.t0),
            // Two: linear in speed between them, clamped outside.
            Some(pairs) => {
                let s = ((airspeed_mps - c(self.v0)) * c(self.inv_dv)).max(c(0.0)).min(c(1.0));
                T::interpolate12(kf, t, s, pairs)
            }
        };
        let coef = Coef { cl: cl * (sign * c(self.lift)), cd: cd * c(self.drag), cm: cm * sign };
        (coef, clamped)
    }
}

/// One flight's guess of the row its next table lookup falls in: the row of its last lookup (alpha moves
/// little from one stage to the next, and the rows are a degree or more apart).
///
/// The single flight's step is one chain of dependent operations, and a row's loads that wait for its number
/// (a conversion, a clamp, an address) put about 16 cycles a right-hand side on it. With the guess the loads
/// do not wait: whether the guess is right is a branch, which the CPU predicts and checks beside the chain,
/// and the fraction along the row is one subtraction. A wrong guess takes the cold path, `Real::segment`,
/// and guesses that row next time. A hint, never an answer: any guess gives the bits of no guess. (Measured,
/// the default flight: 11.46 -> 9.95 us, best of four alternated.) The lane types gather each lane's row as
/// before: the batch's chains are many, and a guess a lane would be a branch a lane.
#[derive(Debug, Clone, Default)]
pub(crate) struct RowGuess(Cell<usize>);

/// How a lookup finds its row and the fraction along it (a trait, not a closure, so that it is always
/// inlined: a closure here was a call a right-hand side).
trait Segment<T: Real> {
    /// The row `pos` falls in among `rows` rows and `pos` less its number, as [`Real::segment`] gives them.
    fn segment(&self, pos: T, rows: usize) -> (T::Row, T);
}

/// [`Real::segment`] itself.
struct Fresh;

impl<T: Real> Segment<T> for Fresh {
    #[inline(always)]
    fn segment(&self, pos: T, rows: usize) -> (T::Row, T) {
        T::segment(pos, rows)
    }
}

impl Segment<f64> for RowGuess {
    #[inline(always)]
    fn segment(&self, pos: f64, rows: usize) -> (usize, f64) {
        let k = self.0.get();
        // For pos in [k, k + 1), pos - k is exact (Sterbenz, or k = 0), and it is what `segment` gives: the
        // truncation of pos is k, within the rows (k came from `segment`, or is 0). A NaN fails both tests.
        let t = pos - k as f64;
        if (0.0..1.0).contains(&t) {
            return (k, t);
        }
        let (k, t) = anew(pos, rows);
        self.0.set(k);
        (k, t)
    }
}

/// [`Real::segment`] of one `f64`, out of line: a call, so that the guess's test stays a branch (a select
/// would make the loads wait for it).
#[cold]
#[inline(never)]
fn anew(pos: f64, rows: usize) -> (usize, f64) {
    <f64 as Real>::segment(pos, rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog;

    /// The inline lookup gives the model's own coefficients to rounding at every angle, inside the table,
    /// on its grid points, at and beyond both ends (where alpha is clamped), for negative angles of the
    /// symmetric tables, and between and beyond two speed tables; and it says where alpha was clamped.
    #[test]
    fn the_inline_lookup_gives_the_models_coefficients() {
        for name in ["apollo-men-800", "aerodyne-ladies-600", "old-rules-men-800"] {
            let model = catalog::bundled(name).expect("bundled");
            let inline = UniformTables::new(&*model).expect("a uniform table");
            let table = model.table().expect("a table model");
            let grid = &table.tables()[0].alpha_rad;
            let (first, last) = (grid[0], grid[grid.len() - 1]);
            let mut alphas: Vec<f64> = (0..=4000).map(|i| -3.2 + 6.4 * f64::from(i) / 4000.0).collect();
            alphas.extend(grid.iter().flat_map(|&a| [a, -a, a.next_up(), a.next_down()]));
            for &a in &alphas {
                for v in [5.0, 20.0, 24.0, 30.0, 45.0] {
                    let want = model.coefficients(a, v).expect("answers");
                    let (got, clamped) = inline.lookup(a, v);
                    let w = want.coefficients;
                    for (g, w, what) in [(got.cl, w.cl, "cl"), (got.cd, w.cd, "cd"), (got.cm, w.cm, "cm")] {
                        assert!((g - w).abs() <= 1e-14, "{name}: {what} at alpha {a}, {v} m/s: {g} vs {w}");
                    }
                    assert_eq!(clamped, want.clamped_alpha, "{name}: clamped at alpha {a}");
                    let a_abs = if table.symmetric { a.abs() } else { a };
                    if a_abs >= last || a_abs <= first {
                        // Clamped to an end: that end's values exactly.
                        assert_eq!(
                            (got.cl, got.cd, got.cm),
                            (want.coefficients.cl, want.coefficients.cd, want.coefficients.cm)
                        );
                    }
                }
            }
        }
    }

    /// The guessed row changes no bit, whatever the guess: every row, the rows beyond the table, and the
    /// guess the lookups leave; at angles in every row, at and beside the grid points, beyond both ends, and
    /// a NaN. And a lookup leaves its own row as the guess.
    #[test]
    fn a_guessed_row_gives_the_bits_of_no_guess() {
        for name in ["apollo-men-800", "aerodyne-ladies-600", "old-rules-men-800"] {
            let model = catalog::bundled(name).expect("bundled");
            let inline = UniformTables::new(&*model).expect("a uniform table");
            let grid = &model.table().expect("a table model").tables()[0].alpha_rad;
            let mut alphas: Vec<f64> = (0..=800).map(|i| -3.2 + 6.4 * f64::from(i) / 800.0).collect();
            alphas.extend(grid.iter().flat_map(|&a| [a, -a, a.next_up(), a.next_down()]));
            alphas.push(f64::NAN);
            let bits = |c: Coef<f64>| [c.cl.to_bits(), c.cd.to_bits(), c.cm.to_bits()];
            let carried = RowGuess::default();
            for guess in (0..grid.len() + 4).map(Some).chain([None]) {
                for &a in &alphas {
                    let guess = guess.map_or_else(|| carried.clone(), |k| RowGuess(Cell::new(k)));
                    for v in [20.0, 24.0, 30.0] {
                        let (want, want_clamped) = inline.lookup(a, v);
                        let (got, clamped) = inline.lookup_guessed(a, v, &guess);
                        assert_eq!(bits(got), bits(want), "{name}: alpha {a}, {v} m/s, guess {:?}", guess.0);
                        assert_eq!(clamped, want_clamped);
                        if !a.is_nan() {
                            let a_t = if inline.symmetric { a.abs() } else { a };
                            let pos = a_t.mul_add(inline.inv_step, inline.pos0);
                            let last = inline.pairs.map_or(inline.t0.len(), <[_]>::len) - 1;
                            let row = (pos.floor().max(0.0) as usize).min(last);
                            // (A guess beyond the rows, which no lookup leaves, may stand: the gathers clamp it to
                            // the last row, whose rise is 0.)
                            if guess.0.get() <= last {
                                assert_eq!(guess.0.get(), row, "{name}: the row of alpha {a}");
                            }
                        }
                    }
                    carried.0.set(guess.0.get());
                }
            }
        }
    }
}
