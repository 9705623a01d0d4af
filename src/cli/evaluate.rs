//! `javelin evaluate`: a prototype against a reference, thrower by thrower, and the rules (docs/bench.md);
//! `--format html|md --out-dir DIR` writes the report of docs/reports.md (`crate::report`).

use super::{out, write_or_fail};
use crate::catalog;
use crate::evaluate::{self, Evaluation, Speeds};
use crate::report::evaluate::{Entrant, EvaluateReport, OPTIMUM_HEADS, optimum_rows};
use clap::ValueEnum;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Output formats of `evaluate`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum EvaluateFormat {
    /// A readable report.
    Text,
    /// One JSON object.
    Json,
    /// DIR/report.html, self-contained (figures inline as SVG), in --out-dir.
    Html,
    /// DIR/report.md and its figures as PNG files, in --out-dir.
    Md,
    /// DIR/report.pdf, A4, report.html printed by a headless Chromium, in --out-dir.
    Pdf,
}

/// The flags of `javelin evaluate`.
#[derive(clap::Args, Debug)]
pub struct EvaluateArgs {
    /// The prototype: a name or path.
    #[arg(long)]
    pub model: String,
    /// The reference javelin: a name or path.
    #[arg(long)]
    pub against: String,
    /// The throwers' VN: FROM:TO:N.
    #[arg(long, default_value = "24:32:5", allow_hyphen_values = true, value_parser = super::parse_speeds)]
    pub speeds: Speeds,
    /// Release height z(0), m.
    #[arg(long, default_value_t = 1.8)]
    pub height: f64,
    /// Output format (html: DIR/report.html; md: DIR/report.md with its figures; pdf: DIR/report.pdf through a
    /// headless Chromium).
    #[arg(long, value_enum, default_value_t = EvaluateFormat::Text)]
    pub format: EvaluateFormat,
    /// Where --format html, md or pdf writes the report (a new folder, or one without the report's files).
    #[arg(long)]
    pub out_dir: Option<PathBuf>,
}

pub fn run(a: EvaluateArgs) -> Result<(), super::CliError> {
    let speeds = a.speeds;
    let document = matches!(a.format, EvaluateFormat::Html | EvaluateFormat::Md | EvaluateFormat::Pdf);
    if document && a.out_dir.is_none() {
        return Err(super::CliError::usage(
            "--format html, md and pdf write DIR/report.html, DIR/report.md or DIR/report.pdf: give --out-dir DIR",
        ));
    }
    if !document && a.out_dir.is_some() {
        return Err(super::CliError::usage("--out-dir applies to --format html, md and pdf"));
    }
    // A PDF needs a browser: said before any work, and before the folder is made.
    let browser = if a.format == EvaluateFormat::Pdf { Some(pdf::browser()?) } else { None };
    if let Some(dir) = &a.out_dir {
        let file = match a.format {
            EvaluateFormat::Html => "report.html",
            EvaluateFormat::Pdf => "report.pdf",
            _ => "report.md",
        };
        super::check_out_folder("--out-dir", dir, &[file])?;
    }
    let model = catalog::find(&a.model)?;
    let against = catalog::find(&a.against)?;
    let bar = super::progress_bar(1, "evaluate");
    bar.set_message(format!("{} speeds x 2 javelins", speeds.n));
    let env = crate::flight::Environment::default();
    let e = evaluate::evaluate(&*model, &*against, &speeds, a.height, &env)?;
    bar.finish_and_clear();
    let mut o = out();
    match a.format {
        EvaluateFormat::Json => {
            let mut meta = super::meta::Meta::new(&*model, &env, None)
                .with("dt_s", crate::flight::DT_DEFAULT_S)
                .with("speeds_mps", speeds)
                .with("height_m", a.height)
                .with("sd", super::meta::sds(&crate::spread::DEFAULT_SD))
                .with("draws", evaluate::DRAWS)
                .with("seed", evaluate::SEED);
            meta.against = Some(catalog::provenance(&*against));
            Ok(write_or_fail(writeln!(o, "{}", meta.json(&e)))?)
        }
        EvaluateFormat::Text => Ok(write_or_fail(o.write_all(text(&e).as_bytes()))?),
        EvaluateFormat::Html | EvaluateFormat::Md | EvaluateFormat::Pdf => {
            let dir = a.out_dir.unwrap_or_default();
            let made = super::made_line();
            let written = report(&e, [&*model, &*against], &env, made, (a.format, browser.as_deref()), &dir)?;
            for p in written {
                let _ = writeln!(o, "{}", p.display());
            }
            Ok(())
        }
    }
}

/// Computes the landing-angle grids, then writes `DIR/report.html`, `DIR/report.md` and its figures, or
/// `DIR/report.pdf` (printed by `browser`); returns the files written. The folder is checked for every file
/// before the first is written, and nothing is overwritten.
fn report(
    e: &Evaluation,
    models: [&dyn crate::aero::AeroModel; 2],
    env: &crate::flight::Environment,
    made: String,
    (format, browser): (EvaluateFormat, Option<&Path>),
    dir: &Path,
) -> Result<Vec<PathBuf>, super::CliError> {
    if format == EvaluateFormat::Pdf {
        crate::files::report_folder(dir, &["report.pdf"])?;
    }
    let vn = e.rows.get(e.rows.len() / 2).map_or(28.0, |r| r.speed_mps);
    let angles = crate::optimise::Axis { var: crate::inputs::Var::Angle, from: 15.0, to: 55.0, n: 81 };
    let attacks = crate::optimise::Axis { var: crate::inputs::Var::Attack, from: -20.0, to: 30.0, n: 51 };
    let grids = models.map(|m| evaluate::landing_grid(m, vn, e.height_m, env, angles, attacks));
    let provenance = models.map(catalog::provenance);
    let [a, b] = [0, 1].map(|k| Entrant { model: models[k], provenance: &provenance[k], grid: &grids[k] });
    let doc = EvaluateReport { evaluation: e, entrants: [a, b], made }.document();
    match (format, browser) {
        (EvaluateFormat::Pdf, Some(browser)) => {
            let html = doc.html().map_err(super::CliError::Figure)?;
            let bytes = pdf::print(browser, &html)?;
            let path = dir.join("report.pdf");
            crate::headless::write_new_file(&path, &bytes)?;
            Ok(vec![path])
        }
        (EvaluateFormat::Html, _) => super::write_report(&doc, dir, super::ReportForms::Html),
        _ => super::write_report(&doc, dir, super::ReportForms::Markdown),
    }
}

/// Printing a report to PDF through a headless Chromium (docs/reports.md): the one place the program runs
/// another program. The page is written to a private temporary folder, printed there on A4 without the
/// browser's header and footer, and only the finished PDF is handed back.
pub mod pdf {
    use std::path::{Path, PathBuf};
    use std::time::{Duration, Instant};

    /// The browsers tried, in order: Debian's headless shell, then the full browser under its two names.
    pub const BROWSERS: [&str; 3] = ["chromium-headless-shell", "chromium", "chromium-browser"];

    /// The longest a print may take before it is given up (a hung browser is not waited for forever).
    const TIMEOUT: Duration = Duration::from_secs(120);

    /// The first of [`BROWSERS`] on `PATH`, or the words that say which package to install.
    pub fn browser() -> Result<PathBuf, PdfError> {
        let path = std::env::var_os("PATH").unwrap_or_default();
        for name in BROWSERS {
            for dir in std::env::split_paths(&path) {
                let candidate = dir.join(name);
                if crate::files::not_a_regular_file(&candidate).is_none() {
                    return Ok(candidate);
                }
            }
        }
        Err(PdfError::NoBrowser)
    }

    /// Why a PDF could not be printed (exit 1), worded in its `Display`.
    #[derive(Debug)]
    pub enum PdfError {
        /// None of [`BROWSERS`] is on `PATH`.
        NoBrowser,
        /// No private folder could be made under the temporary folder (the system's error, when it gave one).
        Scratch {
            /// The temporary folder.
            base: PathBuf,
            /// What the system said.
            error: Option<std::io::Error>,
        },
        /// The page could not be written to the private folder.
        Page {
            /// The page's file.
            path: PathBuf,
            /// What the system said.
            error: std::io::Error,
        },
        /// The browser could not be started.
        Start {
            /// The browser.
            browser: PathBuf,
            /// What the system said.
            error: std::io::Error,
        },
        /// The browser did not finish within [`TIMEOUT`].
        Timeout {
            /// The browser.
            browser: PathBuf,
        },
        /// The browser could not be waited for.
        Wait {
            /// The browser.
            browser: PathBuf,
            /// What the system said.
            error: std::io::Error,
        },
        /// The browser finished without a PDF.
        Failed {
            /// The browser.
            browser: PathBuf,
            /// How it ended.
            status: std::process::ExitStatus,
            /// Its last line on its standard error (as it wrote it).
            why: String,
        },
    }

    impl std::fmt::Display for PdfError {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            match self {
                PdfError::NoBrowser => write!(
                    f,
                    "--format pdf prints the report through a headless Chromium, and none is on PATH (looked for {}): \
                     install the Debian package chromium-headless-shell (apt-get install chromium-headless-shell) or \
                     chromium; nothing written",
                    BROWSERS.join(", ")
                ),
                PdfError::Scratch { base, error: Some(e) } => {
                    write!(f, "cannot make a folder to print in under {}: {e}", base.display())
                }
                PdfError::Scratch { base, error: None } => {
                    write!(f, "cannot make a folder to print in under {}", base.display())
                }
                PdfError::Page { path, error } => write!(f, "cannot write {}: {error}", path.display()),
                PdfError::Start { browser, error } => write!(f, "{} cannot be started: {error}", browser.display()),
                PdfError::Timeout { browser } => write!(
                    f,
                    "{} did not print the report within {} s; nothing written",
                    browser.display(),
                    TIMEOUT.as_secs()
                ),
                PdfError::Wait { browser, error } => write!(f, "{}: {error}", browser.display()),
                PdfError::Failed { browser, status, why } => write!(
                    f,
                    "{} did not print the report ({status}: {}); nothing written",
                    browser.display(),
                    crate::text::printable(why)
                ),
            }
        }
    }

    impl std::error::Error for PdfError {}

    /// True when this process runs as root (Chromium then needs `--no-sandbox`).
    fn as_root() -> bool {
        std::fs::read_to_string("/proc/self/status").is_ok_and(|s| {
            s.lines().find(|l| l.starts_with("Uid:")).and_then(|l| l.split_whitespace().nth(2)) == Some("0")
        })
    }

    /// A new private folder for the print, removed when dropped.
    struct Scratch(PathBuf);

    impl Drop for Scratch {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    fn scratch() -> Result<Scratch, PdfError> {
        let base = std::env::temp_dir();
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
        for k in 0..100u32 {
            let dir = base.join(format!("javelin-pdf-{}-{nanos}-{k}", std::process::id()));
            match std::fs::create_dir(&dir) {
                Ok(()) => return Ok(Scratch(dir)),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(PdfError::Scratch { base, error: Some(e) }),
            }
        }
        Err(PdfError::Scratch { base, error: None })
    }

    /// `html` printed to PDF by `browser`: the PDF's bytes.
    pub fn print(browser: &Path, html: &str) -> Result<Vec<u8>, PdfError> {
        let dir = scratch()?;
        let page = dir.0.join("report.html");
        let out = dir.0.join("report.pdf");
        std::fs::write(&page, html).map_err(|error| PdfError::Page { path: page.clone(), error })?;
        let mut cmd = std::process::Command::new(browser);
        cmd.arg("--headless").arg("--disable-gpu").arg("--no-first-run").arg("--no-pdf-header-footer");
        if as_root() {
            cmd.arg("--no-sandbox");
        }
        cmd.arg(format!("--user-data-dir={}", dir.0.join("profile").display()))
            .arg(format!("--print-to-pdf={}", out.display()))
            .arg(format!("file://{}", page.display()))
            .stdin(std::process::Stdio::null())
            .stdout(std::process::Stdio::null());
        // Its words to a file, not a pipe: a pipe nobody reads until the end could fill and stall it.
        let words = dir.0.join("stderr.txt");
        if let Ok(f) = std::fs::File::create(&words) {
            cmd.stderr(f);
        }
        let mut child = cmd.spawn().map_err(|error| PdfError::Start { browser: browser.to_path_buf(), error })?;
        let until = Instant::now() + TIMEOUT;
        let status = loop {
            match child.try_wait() {
                Ok(Some(status)) => break status,
                Ok(None) if Instant::now() < until => std::thread::sleep(Duration::from_millis(50)),
                Ok(None) => {
                    let _ = child.kill();
                    let _ = child.wait();
                    return Err(PdfError::Timeout { browser: browser.to_path_buf() });
                }
                Err(error) => return Err(PdfError::Wait { browser: browser.to_path_buf(), error }),
            }
        };
        let bytes = std::fs::read(&out).unwrap_or_default();
        if !status.success() || !bytes.starts_with(b"%PDF") {
            let why = std::fs::read_to_string(&words).unwrap_or_default();
            let why = why.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("no word from it").to_string();
            return Err(PdfError::Failed { browser: browser.to_path_buf(), status, why });
        }
        Ok(bytes)
    }
}

/// The readable report.
pub fn text(e: &Evaluation) -> String {
    let mut t = format!(
        "prototype {}\nreference {}\nrelease height {:.2} m, no wind; each optimum by DSC from psi(0) 35, alpha_K(0) \
            0, q(0) 0;\nscore and P(valid) under sd speed 0.3 m/s, angle 2 deg, attack 3 deg, pitch rate 5 deg/s ({} \
            draws)\n\n",
        e.model_name,
        e.against_name,
        e.height_m,
        evaluate::DRAWS
    );
    t += &wrapped(crate::report::evaluate::MARGINS_MEANING, 110);
    t += "\n";
    let widths: Vec<usize> = OPTIMUM_HEADS
        .iter()
        .enumerate()
        .map(|(k, h)| e.rows.iter().flat_map(optimum_rows).map(|c| c[k].len()).chain([h.len()]).max().unwrap_or(0))
        .collect();
    let line = |cells: &[String]| -> String {
        let padded: Vec<String> = cells
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(k, (c, w))| if k == 1 { format!("{c:<w$}") } else { format!("{c:>w$}") })
            .collect();
        padded.join("  ") + "\n"
    };
    t += &line(&OPTIMUM_HEADS.map(String::from));
    for r in &e.rows {
        for cells in optimum_rows(r) {
            t += &line(&cells);
        }
        t += &format!("      gain {:+.2} m\n", r.gain_m);
        for (label, a) in [("prototype", &r.model), ("reference", &r.against)] {
            if let Some(f) = super::spread::failures(a.p_failed, evaluate::DRAWS, a.first_failure.as_ref()) {
                t += &format!("      {label}: {f}\n");
            }
        }
    }
    t += &format!("\nrules: prototype {}\n       reference {}\n", e.rules.model.summary(), e.rules.against.summary());
    t
}

/// `text` in lines of at most `width` characters, broken between words.
fn wrapped(text: &str, width: usize) -> String {
    let mut out = String::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            out += &line;
            out.push('\n');
            line.clear();
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line += word;
    }
    out + &line + "\n"
}
