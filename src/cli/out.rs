//! What a command writes: the output files checked before any work ([`OutFile`], [`check_out_files`],
//! [`check_out_folder`]), a report's folder ([`write_report`]), the standard output ([`out`], [`write_or_fail`])
//! and the progress bar on stderr.

use super::CliError;
use crate::files::WriteError;

/// A report's line under its title: when (UTC; `SOURCE_DATE_EPOCH` when set, for a reproducible report),
/// the program and its version, and the command line that made it (to make it again).
pub fn made_line() -> String {
    let now = std::env::var("SOURCE_DATE_EPOCH").ok().and_then(|s| s.trim().parse::<i64>().ok()).unwrap_or_else(|| {
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs() as i64)
    });
    let args: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| {
            let a = a.to_string_lossy().into_owned();
            if a.is_empty() || a.contains([' ', '\'', '"']) { format!("'{}'", a.replace('\'', "'\\''")) } else { a }
        })
        .collect();
    format!(
        "Made {} by javelin {} with: javelin {}",
        crate::report::utc(now),
        env!("CARGO_PKG_VERSION"),
        args.join(" ")
    )
}

/// Which forms of a report to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReportForms {
    /// `report.html` alone.
    Html,
    /// `report.md` and its figures.
    Markdown,
    /// Both.
    Both,
}

/// Writes `doc` into `dir` in `forms`; returns the files written. The folder is checked for every file
/// before the first is written (a refused report writes nothing), and nothing is overwritten.
pub fn write_report(
    doc: &crate::report::Document,
    dir: &std::path::Path,
    forms: ReportForms,
) -> Result<Vec<std::path::PathBuf>, CliError> {
    let html = matches!(forms, ReportForms::Html | ReportForms::Both);
    let md = matches!(forms, ReportForms::Markdown | ReportForms::Both);
    let mut names: Vec<String> = if md { doc.markdown_names() } else { Vec::new() };
    if html {
        names.insert(0, "report.html".into());
    }
    let names_ref: Vec<&str> = names.iter().map(String::as_str).collect();
    crate::files::report_folder(dir, &names_ref)?;
    let mut files = Vec::new();
    if html {
        files.push(("report.html".to_string(), doc.html().map_err(CliError::Figure)?.into_bytes()));
    }
    if md {
        files.extend(doc.markdown().map_err(CliError::Figure)?);
    }
    let mut written = Vec::new();
    for (name, bytes) in files {
        let path = dir.join(name);
        crate::headless::write_new_file(&path, &bytes)?;
        written.push(path);
    }
    Ok(written)
}

/// One file a command writes, checked with every other before the command does any work: a command that
/// fails writes nothing (docs/bad-input.md).
pub struct OutFile<'a> {
    /// The flag that names it (`--out`).
    pub flag: &'static str,
    /// The path given.
    pub path: &'a std::path::Path,
    /// What is written there, in words ("a screen").
    pub what: &'static str,
    /// The extensions it may have.
    pub extensions: &'static [&'static str],
    /// Whether it may replace a file (`--force`); the hint names the flag that allows it, when there is one.
    pub overwrite: crate::files::Overwrite,
    /// The flag that allows overwriting (`--force`), for the hint; `None` when nothing does.
    pub force: Option<&'static str>,
}

impl<'a> OutFile<'a> {
    /// A new file, never over one.
    pub fn new(
        flag: &'static str,
        path: &'a std::path::Path,
        what: &'static str,
        extensions: &'static [&'static str],
    ) -> OutFile<'a> {
        OutFile { flag, path, what, extensions, overwrite: crate::files::Overwrite::Never, force: None }
    }

    /// An output that `--force` lets replace a file.
    pub fn forced(
        flag: &'static str,
        path: &'a std::path::Path,
        what: &'static str,
        extensions: &'static [&'static str],
        overwrite: crate::files::Overwrite,
    ) -> OutFile<'a> {
        OutFile { flag, path, what, extensions, overwrite, force: Some("--force") }
    }
}

/// Checks every output file of a command before its first flight and its first write: the extension, the
/// path (no symbolic link on the way, a folder that is there, no file unless overwriting is asked for), and
/// that no two outputs name one file.
pub fn check_out_files(files: &[OutFile<'_>]) -> Result<(), CliError> {
    use crate::files::Overwrite;
    for (i, f) in files.iter().enumerate() {
        crate::files::check_extension(f.path, f.extensions, f.what).map_err(|e| CliError::write(f.flag, e))?;
        crate::files::check_writable(f.path, f.overwrite).map_err(|error| match (&error, f.force) {
            (WriteError::Exists(_), Some(force)) if f.overwrite == Overwrite::Never => {
                CliError::Exists { flag: f.flag, error, force: Some(force) }
            }
            (WriteError::Exists(_), _) => CliError::Exists { flag: f.flag, error, force: None },
            _ => CliError::write(f.flag, error),
        })?;
        if let Some(g) = files[..i].iter().find(|g| same_file(g.path, f.path)) {
            return Err(CliError::SameFile { first: g.flag, second: f.flag, path: f.path.to_path_buf() });
        }
    }
    Ok(())
}

/// Checks a folder a command writes into (a report's, a script's) before any work, as [`check_out_files`]
/// checks files: no symbolic link on the way, a folder or nothing there, none of `files` in it already.
pub fn check_out_folder(flag: &'static str, dir: &std::path::Path, files: &[&str]) -> Result<(), CliError> {
    crate::files::check_folder(dir, files).map_err(|e| CliError::write(flag, e))
}

/// Whether two paths name one file: the same name in the same folder, however the folder is spelt.
fn same_file(a: &std::path::Path, b: &std::path::Path) -> bool {
    let place = |p: &std::path::Path| {
        let folder = match p.parent() {
            Some(f) if !f.as_os_str().is_empty() => f.to_path_buf(),
            _ => std::path::PathBuf::from("."),
        };
        (crate::files::canonical(folder), p.file_name().map(|n| n.to_os_string()))
    };
    place(a) == place(b)
}

/// A progress bar on stderr, drawn only when stderr is a terminal.
pub fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::with_draw_target(Some(len), indicatif::ProgressDrawTarget::stderr());
    bar.set_style(
        indicatif::ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("#> "),
    );
    bar.set_prefix(what.to_string());
    bar
}

/// The standard output, locked.
pub(crate) fn out() -> std::io::StdoutLock<'static> {
    std::io::stdout().lock()
}

/// A write to the standard output, its failure a [`CliError::Output`].
pub(crate) fn write_or_fail(r: std::io::Result<()>) -> Result<(), CliError> {
    r.map_err(CliError::Output)
}
