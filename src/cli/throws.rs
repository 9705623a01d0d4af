//! `javelin throws FILE`: measured throws flown, compared, summed up and fitted (docs/throws.md).

use super::{TableFormat, out, write_or_fail};
use crate::catalog;
use crate::throws::{self, BadRowList, Javelins, ReadOptions, Report};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The flags of `javelin throws`.
#[derive(clap::Args, Debug)]
pub struct ThrowsArgs {
    /// The throws file (CSV with a header row; columns in docs/throws.md).
    pub file: PathBuf,
    /// The javelin for rows without a `javelin` column value: a name or a path [default: apollo-men-800].
    /// With `--write-corrected`, the fitted javelin to write when several have a fit.
    #[arg(long)]
    pub model: Option<String>,
    /// Only this athlete's throws.
    #[arg(long)]
    pub athlete: Option<String>,
    /// Fly the good rows, report and skip the bad ones.
    #[arg(long)]
    pub skip_bad: bool,
    /// Output format (CSV: one row per throw).
    #[arg(long, value_enum, default_value_t = TableFormat::Text)]
    pub format: TableFormat,
    /// Write the fitted javelin, its CL and CD scaled, to this new TOML file.
    #[arg(long)]
    pub write_corrected: Option<PathBuf>,
    /// The field separator (`;` for files from spreadsheets in many locales).
    #[arg(long, default_value_t = ',')]
    pub delimiter: char,
    /// Numbers are written with a decimal comma (30,5).
    #[arg(long)]
    pub decimal_comma: bool,
    /// Write a report for the coach into this folder: report.html (a page per athlete, then the model
    /// check) and report.md with its figures.
    #[arg(long)]
    pub report: Option<PathBuf>,
}

/// A bad row in the command line's words: the flags that read a file written for another locale.
pub fn worded(b: &throws::BadRow) -> String {
    match b.hint {
        Some(throws::ReadHint::Semicolons) => format!("{b} [--delimiter ';' --decimal-comma]"),
        Some(throws::ReadHint::DecimalComma) => format!("{b} [--decimal-comma]"),
        None => b.to_string(),
    }
}

/// Why the throws of a file could not be flown as asked (exit 1), worded in its `Display`.
#[derive(Debug)]
pub enum ThrowsFileError {
    /// `--delimiter` not one ASCII punctuation character (other than `#`) or a tab.
    Delimiter(char),
    /// The reader refused the file's rows or columns: each bad row with the flags that read a file written
    /// for another locale, one a line, the first [`throws::MAX_ROWS_SHOWN`], then how many more.
    Rows(throws::ThrowsError),
    /// Rows refused once read: javelins that cannot be found, throws that cannot be flown.
    Refused(throws::ThrowsError),
    /// `--athlete` names no one in the file.
    NoAthlete {
        /// The file as named.
        file: String,
        /// The athlete asked for.
        athlete: String,
        /// The athletes in the file, sorted, each once.
        athletes: Vec<String>,
    },
    /// `--skip-bad` skipped every throw (the file as named).
    NoneLeft(String),
}

impl std::fmt::Display for ThrowsFileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ThrowsFileError::Delimiter(d) => write!(
                f,
                "--delimiter '{d}': expected one ASCII character such as , ; or a tab (not #, which starts a comment)"
            ),
            ThrowsFileError::Rows(e) => {
                let shown: Vec<String> = e.0.rows.iter().take(throws::MAX_ROWS_SHOWN).map(worded).collect();
                f.write_str(&shown.join("\n"))?;
                let more = e.0.count() - shown.len();
                if more > 0 {
                    write!(f, "\nand {more} more problems (the first {} are shown)", shown.len())?;
                }
                Ok(())
            }
            ThrowsFileError::Refused(e) => e.fmt(f),
            ThrowsFileError::NoAthlete { file, athlete, athletes } => {
                write!(f, "{file}: no throws by '{athlete}'; the athletes are {}", athletes.join(", "))
            }
            ThrowsFileError::NoneLeft(file) => write!(f, "{file}: no throw is left to fly"),
        }
    }
}

impl std::error::Error for ThrowsFileError {}

/// What reading a throws file has to say on stderr: the rows skipped (the first
/// [`throws::MAX_ROWS_SHOWN`], then how many more), then notes.
#[derive(Default)]
pub struct Warnings {
    /// The rows skipped, in words.
    pub skipped: throws::BadRowList<String>,
    /// Notes (javelins named in several ways).
    pub notes: Vec<String>,
}

impl Warnings {
    /// Prints them on stderr: a file of bad rows never floods the terminal.
    pub fn print(&self) {
        let BadRowList { rows, more } = &self.skipped;
        for w in rows {
            eprintln!("{w}");
        }
        if *more > 0 {
            eprintln!("and {more} more skipped rows (the first {} are shown)", rows.len());
        }
        if !self.skipped.is_empty() {
            eprintln!("{} bad row(s) skipped", self.skipped.count());
        }
        for n in &self.notes {
            eprintln!("{n}");
        }
    }
}

/// Reads, checks and resolves a throws file: the throws (only `athlete`'s when given), their javelins, and
/// the warnings for skipped rows.
pub fn load(
    file: &Path,
    model: &str,
    athlete: Option<&str>,
    opts: &ReadOptions,
) -> Result<(Vec<throws::Throw>, Javelins, Warnings), super::CliError> {
    let text = crate::files::read_text(file)?;
    let name = file.display().to_string();
    let parsed = throws::parse(&text, &name, opts).map_err(ThrowsFileError::Rows)?;
    let mut warnings = Warnings::default();
    parsed.skipped.rows.iter().for_each(|b| warnings.skipped.push(format!("skipped: {}", worded(b))));
    warnings.skipped.more += parsed.skipped.more;
    let mut list = parsed.throws;
    if let Some(a) = athlete {
        if !list.iter().any(|t| t.athlete == a) {
            let mut athletes: Vec<String> = list.iter().map(|t| t.athlete.clone()).collect();
            athletes.sort_unstable();
            athletes.dedup();
            return Err(ThrowsFileError::NoAthlete { file: name, athlete: a.to_string(), athletes }.into());
        }
        list.retain(|t| t.athlete == a);
    }
    // The javelins the rows name are read from the file's own folder; --model from the working directory
    // (a row that spells it the same way names the file beside the throws, for every row).
    let folder = file.parent().unwrap_or(Path::new("")).to_path_buf();
    let model_in_rows = list.iter().any(|t| t.javelin.as_deref() == Some(model));
    let find = |k: &str| {
        if k == model && !model_in_rows { catalog::find(k) } else { catalog::find_beside(k, &folder) }
    };
    let javelins = if opts.skip_bad {
        let (javelins, bad) = Javelins::resolve_skipping(&mut list, model, &name, &find);
        bad.iter().for_each(|b| warnings.skipped.push(format!("skipped: {b}")));
        if list.is_empty() {
            return Err(ThrowsFileError::NoneLeft(name).into());
        }
        javelins
    } else {
        Javelins::resolve(&list, model, &name, &find).map_err(ThrowsFileError::Refused)?
    };
    for (first, others) in javelins.other_names() {
        warnings
            .notes
            .push(format!("note: {} name the same javelin as {first}: flown and fitted as one", others.join(", ")));
    }
    Ok((list, javelins, warnings))
}

/// What is written where is checked before any work: the corrected table is TOML, a new file; the report
/// folder can take the report.
fn check_outputs(a: &ThrowsArgs) -> Result<(), super::CliError> {
    if let Some(path) = &a.write_corrected {
        crate::files::check_extension(path, &["toml"], "the corrected javelin (a TOML table)")
            .map_err(CorrectedError::Write)?;
        if std::fs::symlink_metadata(path).is_ok_and(|m| m.is_dir()) {
            return Err(CorrectedError::Folder(path.clone()).into());
        }
        crate::files::check_writable(path, crate::files::Overwrite::Never).map_err(CorrectedError::Write)?;
    }
    // A report folder that cannot take the report is refused before the throws are flown.
    if let Some(dir) = &a.report {
        super::check_out_folder("--report", dir, &["report.html", "report.md"])?;
    }
    Ok(())
}

pub fn run(a: ThrowsArgs) -> Result<(), super::CliError> {
    let delimiter = u8::try_from(a.delimiter)
        .ok()
        .filter(|d| (d.is_ascii_punctuation() && *d != b'#') || *d == b'\t')
        .ok_or(ThrowsFileError::Delimiter(a.delimiter))?;
    check_outputs(&a)?;
    let opts = ReadOptions { delimiter, decimal_comma: a.decimal_comma, skip_bad: a.skip_bad };
    let model = a.model.clone().unwrap_or_else(|| catalog::DEFAULT_MODEL.to_string());
    let (list, javelins, mut warnings) = load(&a.file, &model, a.athlete.as_deref(), &opts)?;
    // --model beside rows that name their javelins: say which is flown.
    let unnamed = list.iter().filter(|t| t.javelin.is_none()).count();
    if unnamed == 0 && a.model.is_some() && a.write_corrected.is_none() {
        eprintln!("note: every row names its javelin; --model {model} is not flown");
    } else if unnamed > 0 && unnamed < list.len() {
        eprintln!("note: {unnamed} of {} rows name no javelin and are flown with {model}", list.len());
    }
    let name = a.file.display().to_string();
    let bar = super::progress_bar((javelins.models.len() + list.len()) as u64, "throws");
    let tick = |what: &str| {
        bar.set_message(what.to_string());
        bar.inc(1);
    };
    let report = throws::analyse(
        &list,
        &javelins,
        &model,
        &name,
        if a.skip_bad { throws::BadRows::Skip } else { throws::BadRows::Refuse },
        &tick,
    )
    .map_err(ThrowsFileError::Refused)?;
    bar.finish_and_clear();
    report.skipped.iter().for_each(|b| warnings.skipped.push(format!("skipped: {b}")));
    warnings.print();
    let mut o = out();
    match a.format {
        TableFormat::Json => {
            // The default javelin as flown (loaded already when a row used it).
            let model = match javelins.by_key(&model) {
                Some(m) => m.clone(),
                None => catalog::find(&model)?,
            };
            let meta = super::meta::Meta::new(&*model, &crate::flight::Environment::default(), None)
                .with_input(super::meta::input(&a.file)?)
                .with("file", &name)
                .with("dt_s", crate::flight::DT_DEFAULT_S)
                .with("delimiter", a.delimiter.to_string())
                .with("decimal_comma", a.decimal_comma)
                .with("skip_bad", a.skip_bad)
                .with("javelins", javelins.models.iter().map(|(_, m)| catalog::provenance(&**m)).collect::<Vec<_>>());
            write_or_fail(writeln!(o, "{}", meta.json(&report)))?
        }
        TableFormat::Csv => write_or_fail(o.write_all(csv_text(&report)?.as_bytes()))?,
        TableFormat::Text => write_or_fail(o.write_all(text(&report, &name).as_bytes()))?,
    }
    if let Some(path) = &a.write_corrected {
        let written = write_corrected(&report, &javelins, a.model.as_deref(), path, &name)?;
        eprintln!("{written}");
    }
    if let Some(dir) = &a.report {
        let doc = crate::report::throws::document(&report, &list, &name, super::made_line());
        for p in super::write_report(&doc, dir, super::ReportForms::Both)? {
            eprintln!("wrote {}", p.display());
        }
    }
    Ok(())
}

/// One row per throw, every cell made inert to a spreadsheet (an athlete named `=HYPERLINK(...)` is text).
fn csv_text(r: &Report) -> Result<String, super::flights::CsvError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for t in &r.throws {
        w.serialize(t)?;
    }
    let raw = w.into_inner().map_err(|e| super::flights::CsvError::Flush(e.into_error()))?;
    // The rows as the serializer laid them out (header and all), read back cell by cell.
    let mut records = csv::ReaderBuilder::new().has_headers(false).from_reader(raw.as_slice());
    let (header, rows): (Vec<String>, Vec<Vec<String>>) = {
        let mut all = records.records().map(|r| r.map(|r| r.iter().map(String::from).collect::<Vec<_>>()));
        let header = all.next().transpose()?.unwrap_or_default();
        (header, all.collect::<Result<_, _>>()?)
    };
    if header.is_empty() {
        return Ok(String::new());
    }
    super::flights::csv_table(&header, &rows)
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "-".into(), |v| format!("{v:.digits$}"))
}

/// The readable report: throws, athletes, javelins.
pub fn text(r: &Report, file: &str) -> String {
    let mut t = format!("throws of {file}\n\n");
    t += "line  athlete          javelin                         measured  simulated  residual  landing \
        (sim/recorded)\n";
    for x in &r.throws {
        t += &format!(
            "{:>4}  {:<16} {:<30} {:>8.2}  {:>9.2}  {:>+8.2}  {}/{}\n",
            x.line,
            x.athlete,
            x.javelin,
            x.measured_m,
            x.simulated_m,
            x.residual_m,
            x.first_contact.as_str(),
            x.landing_recorded.map_or("-", |e| e.as_str())
        );
    }
    for a in &r.athletes {
        t += &format!(
            "\nathlete {} ({} throws, javelin {}): VN mean {:.2} m/s, max {:.2} m/s\n",
            a.athlete, a.throws, a.javelin, a.vn_mean_mps, a.vn_max_mps
        );
        t += "             VK(0) m/s  psi(0) deg  alpha_K(0) deg  q(0) deg/s  z(0) m\n";
        for (label, s) in [("  mean", &a.mean), ("  sd", &a.sd)] {
            t += &format!(
                "{label:<12} {:>9.2}  {:>10.2}  {:>14.2}  {:>10.2}  {:>6.2}\n",
                s.speed_mps, s.angle_deg, s.attack_deg, s.pitch_rate_dps, s.height_m
            );
        }
        match (&a.optimum, &a.note) {
            (Some(o), _) => {
                t += &format!(
                    "  optimum      psi(0) {:.1} deg, alpha_K(0) {:.1} deg, q(0) {:.1} deg/s: {:.2} m, {} over the \
                        mean release\n",
                    o.angle_deg,
                    o.attack_deg,
                    o.pitch_rate_dps,
                    o.range_m,
                    opt(a.gain_over_mean_m, 2) + " m"
                );
            }
            (None, Some(n)) => t += &format!("  optimum      none: {n}\n"),
            (None, None) => {}
        }
        match &a.best_single_change {
            Some(c) => {
                t += &format!(
                    "  best change  {} by {:+.2} {} (one sd): {:+.2} m\n",
                    c.var,
                    c.by,
                    crate::optimise::unit_of(c.var),
                    c.gain_m
                )
            }
            None => t += "  best change  none (one throw, or no spread in the technique)\n",
        }
    }
    for m in &r.models {
        t += &format!(
            "\njavelin {} ({} throws): residual mean {:+.2} m, RMS {:.2} m, largest {:+.2} m\n",
            m.javelin, m.throws, m.residual_mean_m, m.residual_rms_m, m.residual_max_m
        );
        match (&m.fit, &m.note) {
            (Some(f), _) => {
                t += &format!(
                    "  model check  lift_factor {:.4} +- {:.4}, drag_factor {:.4} +- {:.4}: RMS {:.2} m after the \
                        fit\n",
                    f.lift_factor, f.lift_factor_se, f.drag_factor, f.drag_factor_se, f.rms_after_m
                );
            }
            (None, Some(n)) => t += &format!("  model check  none: {n}\n"),
            (None, None) => {}
        }
    }
    t
}

/// The most characters a model file's texts (`name`, `source`) may have.
const MAX_TEXT: usize = crate::text::MAX_TEXT_CHARS;

/// Why `--write-corrected` wrote nothing, or wrote a file that does not load and fly (exit 1), worded in its
/// `Display`.
#[derive(Debug)]
pub enum CorrectedError {
    /// No javelin has a fit: the notes that say why.
    NoFit(Vec<String>),
    /// Several javelins have a fit and `--model` named none of them: their keys.
    SeveralFits(Vec<String>),
    /// The fitted javelin (its key) is not among those loaded.
    NotLoaded(String),
    /// The fitted javelin is not a table model.
    NotTables {
        /// The javelin's name.
        javelin: String,
        /// Its kind ("plugin", ...).
        kind: &'static str,
        /// The fit.
        fit: throws::Fit,
    },
    /// The scaled tables give a coefficient no javelin of this size can have.
    Bounds {
        /// The fit.
        fit: throws::Fit,
        /// The angle of attack, in degrees as typed.
        alpha_deg: f64,
        /// What is wrong there.
        problem: crate::aero::CoefProblem,
    },
    /// The corrected table does not load back (a bug).
    LoadBack(crate::table::DataErrors),
    /// The file could not be written (or is there already), in the flag's words.
    Write(crate::files::WriteError),
    /// A folder is there.
    Folder(PathBuf),
    /// The written file does not load as a model.
    Load(crate::catalog::ModelError),
    /// The written javelin does not fly a typical release.
    Fly {
        /// The file written.
        path: PathBuf,
        /// Why it does not fly.
        error: crate::flight::FlightError,
    },
}

impl std::fmt::Display for CorrectedError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CorrectedError::NoFit(notes) => write!(f, "--write-corrected: no javelin has a fit ({})", notes.join("; ")),
            CorrectedError::SeveralFits(keys) => write!(
                f,
                "--write-corrected: several javelins have a fit ({}); name the one to write with --model NAME",
                keys.join(", ")
            ),
            CorrectedError::NotLoaded(key) => write!(f, "--write-corrected: javelin '{key}' is not loaded"),
            CorrectedError::NotTables { javelin, kind, fit } => write!(
                f,
                "--write-corrected: '{javelin}' is a {kind} model; only a table model can be written with its tables \
                    scaled (apply lift_factor {:.4} and drag_factor {:.4} in the plugin)",
                fit.lift_factor, fit.drag_factor
            ),
            CorrectedError::Bounds { fit, alpha_deg, problem } => write!(
                f,
                "--write-corrected: lift_factor {:.4} and drag_factor {:.4} give, at alpha {} deg, {problem}: the \
                    throws do not fit this javelin's tables; nothing written",
                fit.lift_factor,
                fit.drag_factor,
                crate::text::num(*alpha_deg)
            ),
            CorrectedError::LoadBack(e) => write!(f, "the corrected table does not load back (a bug): {e}"),
            CorrectedError::Write(e @ crate::files::WriteError::Exists(_)) => {
                write!(f, "--write-corrected {e} (choose a new name)")
            }
            CorrectedError::Write(e) => write!(f, "--write-corrected {e}"),
            CorrectedError::Folder(path) => {
                write!(f, "--write-corrected {}: is a folder; name the new TOML file to write", path.display())
            }
            CorrectedError::Load(e) => e.fmt(f),
            CorrectedError::Fly { path, error } => {
                write!(f, "{}: the corrected javelin does not fly a typical release: {error}", path.display())
            }
        }
    }
}

impl std::error::Error for CorrectedError {}

/// `text` cut to `most` characters, with "..." at the cut.
fn cut(text: &str, most: usize) -> String {
    if text.chars().count() <= most {
        return text.to_string();
    }
    text.chars().take(most.saturating_sub(3)).collect::<String>() + "..."
}

/// The corrected javelin's `source`: what the fit did (the throws file by its name, the factors, their
/// standard errors, the RMS), after the model's own note cut to what is left of the 200 characters, so
/// that the file always loads back, from any throws path and after any number of corrections.
fn corrected_source(old: &str, file: &str, fit: &throws::Fit, throws: usize) -> String {
    let name = Path::new(file).file_name().map_or_else(|| file.to_string(), |n| n.to_string_lossy().into_owned());
    let what = format!(
        "corrected to the throws of {}: CL x {:.4} (se {:.4}), CD x {:.4} (se {:.4}), RMS {:.2} m over {throws} throws",
        cut(&crate::text::printable(&name), 40),
        fit.lift_factor,
        fit.lift_factor_se,
        fit.drag_factor,
        fit.drag_factor_se,
        fit.rms_after_m
    );
    if old.is_empty() {
        return cut(&what, MAX_TEXT);
    }
    let room = MAX_TEXT.saturating_sub(what.chars().count() + 2);
    if room < 8 { cut(&what, MAX_TEXT) } else { format!("{}; {what}", cut(old, room)) }
}

/// The corrected javelin's name: "NAME (corrected)", then "(corrected 2)", "(corrected 3)" for a javelin
/// corrected again; never past 200 characters.
fn corrected_name(name: &str) -> String {
    let (base, n) = match name.strip_suffix(')').and_then(|s| s.rsplit_once(" (corrected")) {
        Some((base, "")) => (base, 2),
        Some((base, k)) => match k.trim().parse::<u32>() {
            Ok(k) => (base, k + 1),
            Err(_) => (name, 1),
        },
        None => (name, 1),
    };
    let tail = if n == 1 { " (corrected)".to_string() } else { format!(" (corrected {n})") };
    cut(base, MAX_TEXT - tail.len()) + &tail
}

/// The tables with CL and CD to 6 significant digits: the fit's factors are known to about 4, and a file of
/// 0.003319358785847655 reads worse than one of 0.00331936 for nothing.
fn rounded(t: &crate::aero::Tables) -> crate::aero::Tables {
    let six = |v: f64| {
        if v == 0.0 || !v.is_finite() {
            return v;
        }
        let scale = 10f64.powi(5 - v.abs().log10().floor() as i32);
        (v * scale).round() / scale
    };
    let tables = t
        .tables()
        .iter()
        .map(|s| {
            let c = s.coefficients.iter().map(|c| crate::aero::Coefficients { cl: six(c.cl), cd: six(c.cd), cm: c.cm });
            crate::aero::SpeedTable::new(s.airspeed_mps, s.alpha_rad.clone(), c.collect())
        })
        .collect();
    crate::aero::Tables::new(t.symmetric, tables)
}

/// Coefficients no javelin of this size can have are refused with words, before anything is written.
fn within_bounds(
    scaled: &crate::aero::Tables,
    m: &dyn crate::aero::AeroModel,
    fit: &throws::Fit,
) -> Result<(), CorrectedError> {
    let bounds = m.javelin().coefficient_bounds(m.reference());
    for t in scaled.tables() {
        for (a, c) in t.alpha_rad.iter().zip(&t.coefficients) {
            if let Some(p) = c.problem(&bounds) {
                return Err(CorrectedError::Bounds {
                    fit: *fit,
                    alpha_deg: crate::table::degrees_as_typed(*a),
                    problem: p,
                });
            }
        }
    }
    Ok(())
}

/// Writes the fitted javelin's tables scaled, checks that the file loads and flies, and says what it did.
fn write_corrected(
    r: &Report,
    javelins: &Javelins,
    model: Option<&str>,
    path: &Path,
    file: &str,
) -> Result<String, CorrectedError> {
    let fitted: Vec<(&throws::ModelReport, throws::Fit)> =
        r.models.iter().filter_map(|m| m.fit.map(|fit| (m, fit))).collect();
    let (chosen, fit) = match fitted.as_slice() {
        [] => return Err(CorrectedError::NoFit(r.models.iter().filter_map(|m| m.note.clone()).collect())),
        [one] => *one,
        many => {
            let asked = model.and_then(|k| javelins.index(k));
            many.iter()
                .copied()
                .find(|(m, _)| asked.is_some() && javelins.index(&m.key) == asked)
                .ok_or_else(|| CorrectedError::SeveralFits(many.iter().map(|(m, _)| m.key.clone()).collect()))?
        }
    };
    let Some(m) = javelins.by_key(&chosen.key) else {
        return Err(CorrectedError::NotLoaded(chosen.key.clone()));
    };
    let tables =
        m.tables().ok_or_else(|| CorrectedError::NotTables { javelin: chosen.javelin.clone(), kind: m.kind(), fit })?;
    let scaled = rounded(&tables.scaled(fit.lift_factor, fit.drag_factor));
    within_bounds(&scaled, &**m, &fit)?;
    let source = corrected_source(m.source_note().unwrap_or(""), file, &fit, chosen.throws);
    let mut javelin_spec = m.javelin().clone();
    javelin_spec.name = corrected_name(&javelin_spec.name);
    let corrected = crate::table::TableModel::from_parts(
        javelin_spec,
        m.reference().clone(),
        scaled,
        &source,
        crate::aero::ModelSource::Made { origin: format!("{} corrected to {file}", m.javelin().name) },
    );
    // The whole story in comments, which have no length limit: the throws file's path as given, and the
    // note of the javelin corrected in full.
    let mut toml_text = format!(
        "# {} corrected to measured throws by `javelin throws` (javelin {}).\n# throws file: {}\n",
        crate::text::printable(&m.javelin().name),
        env!("CARGO_PKG_VERSION"),
        crate::text::printable(file),
    );
    if let Some(note) = m.source_note().filter(|n| !n.is_empty()) {
        toml_text += &format!("# the corrected javelin's source: {}\n", crate::text::printable(note));
    }
    toml_text += &corrected.to_toml();
    crate::table::TableModel::from_toml(&toml_text, &path.display().to_string()).map_err(CorrectedError::LoadBack)?;
    crate::files::write_file(path, toml_text.as_bytes(), crate::files::Overwrite::Never)
        .map_err(CorrectedError::Write)?;
    let back = catalog::load_path(path).map_err(CorrectedError::Load)?;
    crate::flight::simulate(
        &*back,
        &crate::flight::Release::default(),
        &crate::flight::Environment::default(),
        &crate::flight::Settings::summary_only(),
    )
    .map_err(|error| CorrectedError::Fly { path: path.to_path_buf(), error })?;
    Ok(format!("wrote {} (loads and flies)", path.display()))
}
