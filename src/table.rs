//! Javelin models from TOML tables, format 1 (docs/flight-model.md).
//!
//! Parsing has two stages, as ripgrep does with its raw and checked arguments: serde reads the text into
//! `RawFile`-like structs that keep the byte span of every field, then [`TableModel::from_toml`] checks
//! every rule and builds the model. Every error names the file, the line and the field.
//!
//! *Architecture invariant*: this module reads no files itself; callers hand it the text and a name for it.

use crate::aero::{
    AeroError, AeroModel, AeroReference, CoefProblem, Coefficients, FieldProblem, Javelin, Lookup, ModelSource,
    SpeedTable, Tables,
};
use crate::text::line_of;
use serde::Deserialize;
use std::fmt;
use toml::Spanned;

/// The table format this code reads.
pub const FORMAT: i64 = 1;

mod error;

pub use error::{DataError, DataErrors, DataKind};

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

/// A javelin whose coefficients come from tables: linear in alpha, linear in air speed between tables and
/// clamped outside them.
#[derive(Debug, Clone, PartialEq)]
pub struct TableModel {
    javelin: Javelin,
    reference: AeroReference,
    /// The file's `source` note.
    pub source: String,
    /// The tables, in increasing air speed.
    tables: Tables,
    /// Where the model came from.
    from: ModelSource,
    /// The profile it was computed from, as a profile file's text.
    profile_text: Option<String>,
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

/// A TOML syntax error as a data error: its line, and the field that line belongs to.
pub(crate) fn syntax_error(text: &str, file: &str, e: &toml::de::Error) -> DataErrors {
    let line = e.span().map(|s| line_of(text, s.start));
    let field = line.map(|l| field_at_line(text, l)).unwrap_or_else(|| "(file)".into());
    DataErrors(vec![DataError {
        file: file.into(),
        line,
        field,
        kind: DataKind::Syntax(plain_words(e.message().trim())),
    }])
}

/// A parser's message without the program's own type names: serde says "expected struct RawJavelin" or
/// "expected enum Kind", names no user can act on; they become "a table" and "one of the allowed words".
pub(crate) fn plain_words(message: &str) -> String {
    const NAMED: [(&str, &str); 5] = [
        ("newtype struct ", "a value"),
        ("tuple struct ", "an array"),
        ("unit struct ", "a value"),
        ("struct ", "a table"),
        ("enum ", "one of the allowed words"),
    ];
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    'scan: while !rest.is_empty() {
        for (kind, words) in NAMED {
            if let Some(after) = rest.strip_prefix(kind) {
                let name_len = after.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(after.len());
                if name_len > 0 && after.starts_with(|c: char| c.is_ascii_uppercase()) {
                    out.push_str(words);
                    rest = &after[name_len..];
                    continue 'scan;
                }
            }
        }
        let mut chars = rest.chars();
        if let Some(c) = chars.next() {
            out.push(c);
        }
        rest = chars.as_str();
    }
    out
}

impl RawJavelin {
    /// The javelin as written (checked afterwards).
    fn javelin(&self) -> Javelin {
        let text = |s: &Option<Spanned<String>>| s.as_ref().map_or_else(String::new, |m| m.get_ref().clone());
        Javelin {
            name: self.name.get_ref().clone(),
            maker: text(&self.maker),
            rules: text(&self.rules),
            rule_set: self.rule_set.as_ref().map(|m| m.get_ref().clone()),
            mass_kg: *self.mass_kg.get_ref(),
            length_m: *self.length_m.get_ref(),
            diameter_m: *self.diameter_m.get_ref(),
            cg_from_tip_m: *self.cg_from_tip_m.get_ref(),
            pitch_inertia_kgm2: *self.pitch_inertia_kgm2.get_ref(),
        }
    }
}

impl RawAero {
    /// The reference values as written (checked afterwards).
    fn reference(&self) -> AeroReference {
        AeroReference {
            reference_area_m2: *self.reference_area_m2.get_ref(),
            reference_length_m: *self.reference_length_m.get_ref(),
            moment_reference_from_tip_m: *self.moment_reference_from_tip_m.get_ref(),
            pitch_damping_cmq: self.pitch_damping_cmq.as_ref().map_or(0.0, |s| *s.get_ref()),
        }
    }
}

/// Where in the text a checked field of `[javelin]` or `[aero]` was written.
fn span_of(j: &RawJavelin, a: &RawAero, field: &str) -> Option<std::ops::Range<usize>> {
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
}

/// Collects the problems of a data file (a model, a profile), each with its file, line and field.
pub(crate) struct Checker<'a> {
    pub(crate) file: &'a str,
    pub(crate) text: &'a str,
    pub(crate) errors: Vec<DataError>,
}

impl Checker<'_> {
    /// Records a problem; `span` is where it is in the text, when it has a place (a missing field has none).
    pub(crate) fn at(&mut self, span: Option<std::ops::Range<usize>>, field: impl Into<String>, kind: DataKind) {
        self.errors.push(DataError {
            file: self.file.to_string(),
            line: span.map(|s| line_of(self.text, s.start)),
            field: field.into(),
            kind,
        });
    }
}

impl TableModel {
    /// Parses and checks a format-1 model. `file` names the text in messages (a path, or `bundled:NAME`).
    pub fn from_toml(text: &str, file: &str) -> Result<TableModel, DataErrors> {
        let raw: RawFile = toml::from_str(text).map_err(|e| syntax_error(text, file, &e))?;
        let mut ck = Checker { file, text, errors: Vec::new() };
        if *raw.format.get_ref() != FORMAT {
            ck.at(Some(raw.format.span()), "format", DataKind::Format { found: *raw.format.get_ref() });
            return Err(DataErrors(ck.errors));
        }
        let (j, a) = (&raw.javelin, &raw.aero);
        let (javelin, reference) = (j.javelin(), a.reference());
        let span_of = |field: &str| span_of(j, a, field);
        let problems: Vec<FieldProblem> =
            javelin.problems().into_iter().chain(reference.problems(javelin.length_m)).collect();
        // Coefficient bounds need sane reference values; with bad ones only finiteness and signs are checked.
        let bounds = if problems.is_empty() {
            javelin.coefficient_bounds(&reference)
        } else {
            Coefficients { cl: f64::MAX, cd: f64::MAX, cm: f64::MAX }
        };
        for p in problems {
            ck.at(span_of(&p.field), p.field, DataKind::Field(p.kind));
        }
        if let Some(rs) = &j.rule_set
            && crate::rules::find(rs.get_ref()).is_none()
        {
            // (`DataKind::RuleSet` words it with the rule sets there are.)
            ck.at(Some(rs.span()), "javelin.rule_set", DataKind::RuleSet(rs.get_ref().clone()));
        }
        if let Some(s) = &a.source
            && let Some(p) = crate::text::text_problem(s.get_ref())
        {
            ck.at(Some(s.span()), "aero.source", DataKind::Text(p));
        }
        let tables = check_tables(&mut ck, a, &bounds);
        if !ck.errors.is_empty() {
            return Err(DataErrors(ck.errors));
        }
        Ok(TableModel {
            javelin,
            reference,
            source: a.source.as_ref().map_or_else(String::new, |s| s.get_ref().clone()),
            tables: Tables::new(a.symmetric, tables),
            from: ModelSource::File { path: file.into() },
            profile_text: None,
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
            "reference_area_m2 = {:?}\nreference_length_m = {:?}\nmoment_reference_from_tip_m = \
                {:?}\npitch_damping_cmq = {:?}\n",
            r.reference_area_m2, r.reference_length_m, r.moment_reference_from_tip_m, r.pitch_damping_cmq
        );
        t += &format!("symmetric = {}\nsource = {}\n", self.tables.symmetric, q(&self.source));
        let tables = self.tables.tables();
        for table in tables {
            t += "\n[[aero.table]]\n";
            if tables.len() > 1 {
                t += &format!("airspeed_mps = {:?}\n", table.airspeed_mps);
            }
            t += "# alpha_deg, cl, cd, cm\npoints = [\n";
            for (a, c) in table.alpha_rad.iter().zip(&table.coefficients) {
                t += &format!("  [{:?}, {:?}, {:?}, {:?}],\n", degrees_as_typed(*a), c.cl, c.cd, c.cm);
            }
            t += "]\n";
        }
        t
    }

    /// A model of `javelin` and `reference` with these `tables` (a corrected copy, a table computed from a
    /// profile), from `from`; `source` is its note of where the data came from.
    pub(crate) fn from_parts(
        javelin: Javelin,
        reference: AeroReference,
        tables: Tables,
        source: &str,
        from: ModelSource,
    ) -> Self {
        TableModel { javelin, reference, source: source.to_string(), tables, from, profile_text: None }
    }

    /// This model, said to come from `from` (a bundled model is read from its text, then named so).
    pub(crate) fn with_source(self, from: ModelSource) -> Self {
        TableModel { from, ..self }
    }

    /// This model, computed from the profile of this text.
    pub(crate) fn with_profile_text(self, text: String) -> Self {
        TableModel { profile_text: Some(text), ..self }
    }
}

/// An angle read in degrees and kept in radians, in degrees again as it was typed: the shortest decimal
/// whose conversion gives these radians back (6.0, not the 6.000000000000001 of a plain conversion), so a
/// file written from a table reads back to the same table and shows the angles it was made with.
pub(crate) fn degrees_as_typed(rad: f64) -> f64 {
    let plain = rad.to_degrees();
    (0..=15)
        .map(|digits| {
            let scale = 10f64.powi(digits);
            (plain * scale).round() / scale
        })
        .find(|d| d.to_radians() == rad)
        .unwrap_or(plain)
}

/// What is wrong with one row `[alpha_deg, cl, cd, cm]` of a table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RowProblem {
    /// Not four numbers.
    Length(usize),
    /// A number (named by its column) is NaN or infinite.
    NotFinite {
        /// The column's name.
        column: &'static str,
        /// Its value.
        value: f64,
    },
    /// alpha outside -180 to 180 deg.
    AlphaRange(f64),
    /// A negative alpha in a symmetric table.
    NegativeInSymmetric(f64),
    /// The same alpha as the row before.
    AlphaTwice(f64),
    /// An alpha below the row before's.
    AlphaDecreasing {
        /// This row's alpha, deg.
        alpha: f64,
        /// The row before's, deg.
        before: f64,
    },
    /// A symmetric table's first row is not at alpha 0.
    SymmetricStart(f64),
    /// A symmetric table with cl or cm not 0 at alpha 0.
    SymmetricZero {
        /// cl at alpha 0.
        cl: f64,
        /// cm at alpha 0.
        cm: f64,
    },
    /// The coefficients themselves.
    Coefficients(CoefProblem),
}

impl fmt::Display for RowProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use crate::text::num;
        match *self {
            RowProblem::Length(n) => write!(f, "expected 4 numbers [alpha_deg, cl, cd, cm], found {n}"),
            RowProblem::NotFinite { column, value } => write!(f, "{column} is not a finite number ({value})"),
            RowProblem::AlphaRange(a) => write!(f, "alpha_deg must be within -180 to 180, found {}", num(a)),
            RowProblem::NegativeInSymmetric(a) => {
                write!(f, "symmetric tables give alpha >= 0 only, found {}", num(a))
            }
            RowProblem::AlphaTwice(a) => {
                write!(f, "alpha {} deg appears twice: alpha must be strictly increasing", num(a))
            }
            RowProblem::AlphaDecreasing { alpha, before } => {
                write!(f, "alpha {} deg comes after {} deg: alpha must be strictly increasing", num(alpha), num(before))
            }
            RowProblem::SymmetricStart(a) => {
                write!(f, "a symmetric table starts at alpha 0 (it is mirrored there), found {}", num(a))
            }
            RowProblem::SymmetricZero { cl, cm } => write!(
                f,
                "a symmetric table has cl = cm = 0 at alpha 0 (they are odd in alpha), found cl {} and cm {}",
                num(cl),
                num(cm)
            ),
            RowProblem::Coefficients(p) => p.fmt(f),
        }
    }
}

impl std::error::Error for RowProblem {}

/// Checks one row `[alpha_deg, cl, cd, cm]` of a table, given whether it is the first row and the alpha the
/// row before it gives (None for the first row, and after a row whose alpha is itself wrong). A pure check:
/// the row's alpha in radians and its coefficients, or what is wrong.
fn check_row(
    r: &[f64],
    first: bool,
    prev_deg: Option<f64>,
    symmetric: bool,
    bounds: &Coefficients,
) -> Result<(f64, Coefficients), RowProblem> {
    if r.len() != 4 {
        return Err(RowProblem::Length(r.len()));
    }
    if let Some(bad) = r.iter().position(|v| !v.is_finite()) {
        return Err(RowProblem::NotFinite { column: ["alpha_deg", "cl", "cd", "cm"][bad], value: r[bad] });
    }
    let (alpha, c) = (r[0], Coefficients { cl: r[1], cd: r[2], cm: r[3] });
    if !(-180.0..=180.0).contains(&alpha) {
        return Err(RowProblem::AlphaRange(alpha));
    }
    if symmetric && alpha < 0.0 {
        return Err(RowProblem::NegativeInSymmetric(alpha));
    }
    match prev_deg {
        Some(p) if alpha == p => return Err(RowProblem::AlphaTwice(alpha)),
        Some(before) if alpha < before => return Err(RowProblem::AlphaDecreasing { alpha, before }),
        _ => {}
    }
    if symmetric {
        if first && alpha != 0.0 {
            return Err(RowProblem::SymmetricStart(alpha));
        }
        if alpha == 0.0 && (c.cl != 0.0 || c.cm != 0.0) {
            return Err(RowProblem::SymmetricZero { cl: c.cl, cm: c.cm });
        }
    }
    match c.problem(bounds) {
        Some(p) => Err(RowProblem::Coefficients(p)),
        None => Ok((alpha.to_radians(), c)),
    }
}

fn check_tables(ck: &mut Checker<'_>, a: &RawAero, bounds: &Coefficients) -> Vec<SpeedTable> {
    let raw_tables = a.table.get_ref();
    if raw_tables.is_empty() {
        ck.at(Some(a.table.span()), "aero.table", DataKind::NoTable);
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
                    let kind = DataKind::OutOfRange { value: v, lo: 0.0, hi: 200.0, unit: "m/s" };
                    ck.at(Some(s.span()), format!("{tname}.airspeed_mps"), kind);
                }
                v
            }
            None => {
                if several {
                    ck.at(Some(t.points.span()), format!("{tname}.airspeed_mps"), DataKind::AirspeedMissing);
                }
                0.0
            }
        };
        let rows = t.points.get_ref();
        if rows.len() < 2 {
            ck.at(Some(t.points.span()), format!("{tname}.points"), DataKind::TooFewPoints { found: rows.len() });
            continue;
        }
        let mut alpha_rad = Vec::with_capacity(rows.len());
        let mut coefficients = Vec::with_capacity(rows.len());
        let mut prev: Option<f64> = None;
        for (ri, row) in rows.iter().enumerate() {
            let r = row.get_ref();
            match check_row(r, ri == 0, prev, a.symmetric, bounds) {
                Ok((alpha, c)) => {
                    alpha_rad.push(alpha);
                    coefficients.push(c);
                }
                Err(m) => ck.at(Some(row.span()), format!("{tname}.points[{ri}]"), DataKind::Row(m)),
            }
            // The next row is checked against the alpha this row gives, good or bad, when that alpha is
            // itself usable (else against the last one that was): one bad row is one error, not a cascade
            // over every row after it.
            if let Some(&v) = r.first()
                && v.is_finite()
                && (-180.0..=180.0).contains(&v)
                && !(a.symmetric && v < 0.0)
            {
                prev = Some(v);
            }
        }
        tables.push((ti, SpeedTable::new(speed, alpha_rad, coefficients)));
    }
    if several {
        for w in tables.windows(2) {
            let ((_, lo), (ti, hi)) = (&w[0], &w[1]);
            if hi.airspeed_mps <= lo.airspeed_mps {
                let span = raw_tables[*ti].airspeed_mps.as_ref().map(|s| s.span());
                ck.at(span, format!("aero.table[{ti}].airspeed_mps"), DataKind::AirspeedOrder);
            }
        }
    }
    tables.into_iter().map(|(_, t)| t).collect()
}

impl AeroModel for TableModel {
    fn javelin(&self) -> &Javelin {
        &self.javelin
    }

    fn reference(&self) -> &AeroReference {
        &self.reference
    }

    fn coefficients(&self, alpha_rad: f64, airspeed_mps: f64) -> Result<Lookup, AeroError> {
        let (coefficients, clamped_alpha) = self.tables.lookup(alpha_rad, airspeed_mps);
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
            let (c, k) = self.tables.lookup(alpha_rad[i], airspeed_mps[i]);
            (out.cl[i], out.cd[i], out.cm[i], clamped[i]) = (c.cl, c.cd, c.cm, k);
        }
        Ok(())
    }

    fn source(&self) -> &ModelSource {
        &self.from
    }

    fn kind(&self) -> &'static str {
        "table"
    }

    fn tables(&self) -> Option<&Tables> {
        Some(&self.tables)
    }

    fn source_note(&self) -> Option<&str> {
        Some(&self.source)
    }

    fn profile_text(&self) -> Option<&str> {
        self.profile_text.as_deref()
    }

    fn notes(&self) -> Vec<String> {
        let (lo, hi) = self.tables.alpha_range_rad();
        let tables = self.tables.tables();
        let speeds: Vec<String> = tables.iter().map(|t| format!("{}", t.airspeed_mps)).collect();
        vec![
            format!("source: {}", if self.source.is_empty() { "(not given)" } else { &self.source }),
            format!(
                "{} table(s){}, alpha {:.1} to {:.1} deg{}",
                tables.len(),
                if tables.len() > 1 { format!(" at {} m/s", speeds.join(", ")) } else { String::new() },
                lo.to_degrees(),
                hi.to_degrees(),
                if self.tables.symmetric { " (symmetric)" } else { "" }
            ),
        ]
    }
}
