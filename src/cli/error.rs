//! `CliError`, the one error of the command line: the library's typed errors as they reach the edge, each
//! with its exit code, worded here and only here (with the flag or the file that led to it).
//!
//! Exit codes (`javelin --help` says them too): 0 done; 1 bad input or a file (a value outside its range, a
//! model, throws, script or settings file with a problem, a file that cannot be read or written); 2 usage (the
//! command line itself: an unknown command or flag, a value of the wrong form, flags that do not go together or
//! do not apply to what was asked).

use crate::catalog::ModelError;
use crate::files::{FileError, WriteError};
use crate::headless::{SaveError, ScriptError, ShotError};
use crate::inputs::ReleaseProblems;
use std::fmt;
use std::path::PathBuf;

/// The exit code of bad input or a file.
pub const EXIT_INPUT: u8 = 1;
/// The exit code of a command line that cannot be used as given (clap's own code for its usage errors).
pub const EXIT_USAGE: u8 = 2;

/// Why a command did not do what was asked.
#[derive(Debug)]
pub enum CliError {
    /// The command line itself: flags that do not go together, or a flag that does not apply (exit 2).
    Usage(UsageError),
    /// A javelin that could not be had (exit 1).
    Model(ModelError),
    /// A file that could not be read (exit 1).
    File(FileError),
    /// A file or folder that could not be written, and the flag that named it (exit 1).
    Write {
        /// The flag (`--out`), when a flag named the path.
        flag: Option<&'static str>,
        /// What the writer refused.
        error: WriteError,
    },
    /// An output file that is there already (exit 1): the flag that named it, and the flag that would
    /// overwrite it (`None`: name a new file).
    Exists {
        /// The flag that named the file.
        flag: &'static str,
        /// What the writer said.
        error: WriteError,
        /// The flag that overwrites it, when one does.
        force: Option<&'static str>,
    },
    /// Two outputs of one command that name one file (exit 1).
    SameFile {
        /// The flag that named it first.
        first: &'static str,
        /// The flag that named it again.
        second: &'static str,
        /// The file.
        path: std::path::PathBuf,
    },
    /// A flag's value outside its range, or flags whose values do not go together (exit 1).
    Flag(super::release::FlagProblem),
    /// A report's figure that could not be drawn (exit 1).
    Figure(crate::report::FigureError),
    /// The standard output could not be written (exit 1).
    Output(std::io::Error),
    /// Release values outside their hard limits, each with the flag that gave it (exit 1).
    Refused(ReleaseProblems),
    /// A screen that could not be set up for `shot`, with the flag that would set it up where one does (exit 1).
    Shot(ShotError),
    /// A screen that could not be written as a PNG file, and the flag that named it (exit 1).
    Save {
        /// The flag that named the file.
        flag: &'static str,
        /// What the writer or the encoder said.
        error: SaveError,
    },
    /// A keystroke script that does not parse (exit 1).
    ScriptFile {
        /// The script's file.
        file: PathBuf,
        /// Where and why.
        error: crate::script::ScriptError,
    },
    /// A keystroke script that ran and failed: a step's file, or an `expect` (exit 1).
    Script {
        /// The script's file.
        file: PathBuf,
        /// The step's line and what went wrong.
        error: ScriptError,
    },
    /// The window did not open or did not run to the end (exit 1).
    #[cfg(feature = "gui")]
    Window(crate::window::WindowError),
    /// This build has no window (built without the feature `gui`; exit 1).
    #[cfg(not(feature = "gui"))]
    NoWindow,
    /// A CSV text that could not be made (exit 1).
    Csv(super::flights::CsvError),
    /// A flag of `javelin track` whose value cannot be used (exit 1).
    TrackFlag(super::track::TrackFlagError),
    /// A report that could not be printed to PDF (exit 1).
    Pdf(super::evaluate::pdf::PdfError),
    /// `design --optimise` that found no design to write (exit 1).
    Optimise(super::design::OptimiseError),
    /// `throws --write-corrected` that could not write the corrected javelin, or wrote one that does not load
    /// and fly (exit 1).
    Corrected(super::throws::CorrectedError),
    /// A data file that could not be read again to hash it for the JSON's `meta.input` (exit 1).
    Hash(super::meta::InputError),
    /// A flight that the model could not fly (exit 1).
    Flight(crate::flight::FlightError),
    /// `optimise` that found no optimum (exit 1): with `--valid-only`, the flag that asked for a tip landing.
    Search(crate::optimise::OptimiseError),
    /// `map` whose grid could not be flown (exit 1).
    Map(crate::optimise::MapError),
    /// `map --out` naming a file that is neither CSV nor JSON (exit 1).
    MapOut(PathBuf),
    /// `shot --time` not a time of 0 s or more (exit 1).
    Time(f64),
    /// `evaluate` that could not judge the javelin (exit 1): `--height`'s problem named after the flag.
    Evaluate(crate::evaluate::EvaluateError),
    /// A screen that could not be made into a PNG (exit 1).
    Png(crate::fb::PngError),
    /// A JSON report that could not be made (exit 1).
    Json(serde_json::Error),
    /// `models check`: some of the files are not valid models (each said on stderr already; exit 1).
    InvalidModels {
        /// The files that are not.
        failed: usize,
        /// The files checked.
        files: usize,
    },
    /// A track file that could not be read (exit 1).
    Track(super::track::TrackFileError),
    /// A throws file whose throws could not be flown as asked (exit 1).
    Throws(super::throws::ThrowsFileError),
    /// The variability of `spread` or `optimise --robust` that cannot be used (exit 1).
    Variability(super::spread::VariabilityError),
    /// A profile that `design` cannot read, or a `design` output that cannot be written (exit 1).
    Design(super::design::DesignCliError),
}

impl CliError {
    /// The process's exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Usage(_) => EXIT_USAGE,
            CliError::Model(_)
            | CliError::File(_)
            | CliError::Write { .. }
            | CliError::Exists { .. }
            | CliError::SameFile { .. }
            | CliError::Flag(_)
            | CliError::Figure(_)
            | CliError::Output(_)
            | CliError::Refused(_)
            | CliError::Shot(_)
            | CliError::Save { .. }
            | CliError::ScriptFile { .. }
            | CliError::Script { .. }
            | CliError::Csv(_)
            | CliError::TrackFlag(_)
            | CliError::Pdf(_)
            | CliError::Optimise(_)
            | CliError::Corrected(_)
            | CliError::Hash(_)
            | CliError::Flight(_)
            | CliError::Search(_)
            | CliError::Map(_)
            | CliError::MapOut(_)
            | CliError::Time(_)
            | CliError::Evaluate(_)
            | CliError::Png(_)
            | CliError::Json(_)
            | CliError::InvalidModels { .. }
            | CliError::Track(_)
            | CliError::Throws(_)
            | CliError::Variability(_)
            | CliError::Design(_) => EXIT_INPUT,
            #[cfg(feature = "gui")]
            CliError::Window(_) => EXIT_INPUT,
            #[cfg(not(feature = "gui"))]
            CliError::NoWindow => EXIT_INPUT,
        }
    }

    /// A write refused at the path a flag named.
    pub fn write(flag: &'static str, error: WriteError) -> CliError {
        CliError::Write { flag: Some(flag), error }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Usage(e) => e.fmt(f),
            CliError::Model(e) => e.fmt(f),
            CliError::File(e) => e.fmt(f),
            CliError::Write { flag: Some(flag), error: e @ WriteError::Exists(_) } => write!(f, "{flag} {e}"),
            CliError::Write { flag: Some(flag), error } => write!(f, "{flag} {error}"),
            CliError::Write { flag: None, error } => error.fmt(f),
            CliError::Exists { flag, error, force: Some(force) } => write!(f, "{flag} {error} ({force} overwrites it)"),
            CliError::Exists { flag, error, force: None } => write!(f, "{flag} {error} (name a new file)"),
            CliError::SameFile { first, second, path } => {
                write!(f, "{first} and {second} both name {}: give each its own file", path.display())
            }
            CliError::Flag(p) => p.fmt(f),
            CliError::Figure(e) => e.fmt(f),
            CliError::Output(e) => write!(f, "cannot write the output: {e}"),
            CliError::Refused(p) => {
                let lines: Vec<String> = p.refused.iter().map(|p| format!("--{}: {p}", p.var.key())).collect();
                f.write_str(&lines.join("\n"))
            }
            // The screens that need a flag say which.
            CliError::Shot(e @ ShotError::DesignNeedsProfile(_)) => write!(f, "{e}: --model NAME"),
            CliError::Shot(e @ ShotError::ThrowsNeedsFile) => write!(f, "{e}: --throws FILE"),
            CliError::Shot(e) => e.fmt(f),
            CliError::Save { flag, error } => write!(f, "{flag} {error}"),
            // The script's own words name its line; the file is named here.
            CliError::ScriptFile { file, error } => write!(f, "{}: {error}", file.display()),
            CliError::Script { file, error } => write!(f, "{}: {error}", file.display()),
            CliError::Csv(e) => e.fmt(f),
            CliError::TrackFlag(e) => e.fmt(f),
            CliError::Pdf(e) => e.fmt(f),
            CliError::Optimise(e) => e.fmt(f),
            CliError::Corrected(e) => e.fmt(f),
            CliError::Hash(e) => e.fmt(f),
            CliError::Flight(e) => e.fmt(f),
            CliError::Search(e @ crate::optimise::OptimiseError::NoValidLanding { .. }) => {
                write!(f, "{e} (or without --valid-only)")
            }
            CliError::Search(e) => e.fmt(f),
            CliError::Map(e) => e.fmt(f),
            CliError::MapOut(path) => write!(
                f,
                "--out {}: the map is written as FILE.csv or FILE.json (pictures: `javelin shot --screen map`)",
                path.display()
            ),
            CliError::Time(t) => {
                write!(f, "--time {t}: expected a time of 0 s or more (a time past the landing shows the landing)")
            }
            CliError::Evaluate(crate::evaluate::EvaluateError::Height(p)) => write!(f, "--height: {p}"),
            CliError::Evaluate(e) => e.fmt(f),
            CliError::Png(e) => e.fmt(f),
            CliError::Json(e) => e.fmt(f),
            CliError::InvalidModels { failed, files } => write!(f, "{failed} of {files} model files are invalid"),
            CliError::Track(e) => e.fmt(f),
            CliError::Throws(e) => e.fmt(f),
            CliError::Variability(e) => e.fmt(f),
            CliError::Design(e) => e.fmt(f),
            #[cfg(feature = "gui")]
            CliError::Window(e) => e.fmt(f),
            #[cfg(not(feature = "gui"))]
            CliError::NoWindow => f.write_str(
                "this build has no window (built without the `gui` feature); see `javelin --help` for the commands",
            ),
        }
    }
}

impl std::error::Error for CliError {}

/// A command line that cannot be used as given, beyond what clap refuses itself (exit 2): flags that do not go
/// together, or a flag that does not apply to what was asked (refused, not ignored: docs/bad-input.md).
#[derive(Debug, Clone, PartialEq)]
pub enum UsageError {
    /// `evaluate --format html`, `md` or `pdf` without `--out-dir`.
    DocumentNeedsOutDir,
    /// `evaluate --out-dir` with a format that writes no folder.
    OutDirWithoutDocument,
    /// `spread --from-throws` with release flags, which the athlete's mean release replaces: the flags given.
    CentredOnThrows(Vec<&'static str>),
    /// `--dt` on a command that flies with the default step: the command.
    DtNotFly(&'static str),
    /// A `shot` flag given for a screen it does not set up.
    ShotFlag {
        /// The flag, without its dashes (`time`).
        flag: &'static str,
        /// The screens it applies to.
        screens: &'static [&'static str],
        /// The screen asked for.
        screen: String,
    },
    /// A flag of the window given with a subcommand (`--replay`).
    WindowOnly(&'static str),
    /// `--replay-size` without `--replay`.
    ReplaySizeWithoutReplay,
}

impl fmt::Display for UsageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UsageError::DocumentNeedsOutDir => f.write_str(
                "--format html, md and pdf write DIR/report.html, DIR/report.md or DIR/report.pdf: give --out-dir DIR",
            ),
            UsageError::OutDirWithoutDocument => f.write_str("--out-dir applies to --format html, md and pdf"),
            UsageError::CentredOnThrows(given) => write!(
                f,
                "with --from-throws the spread is centred on the athlete's mean release: leave out {} (or use --sd \
                    alone)",
                given.join(", ")
            ),
            UsageError::DtNotFly(command) => write!(
                f,
                "--dt applies to `fly` only; `{command}` flies with the default step of {} s",
                crate::flight::DT_DEFAULT_S
            ),
            UsageError::ShotFlag { flag, screens, screen } => {
                write!(f, "--{flag} applies to the {} screen(s), not to '{screen}'", screens.join(", "))
            }
            UsageError::WindowOnly(flag) => {
                write!(f, "{flag} applies to the window only (javelin {flag} ...), not to a subcommand")
            }
            UsageError::ReplaySizeWithoutReplay => {
                f.write_str("--replay-size applies with --replay SCRIPT (a window opened for use takes its saved size)")
            }
        }
    }
}

/// `From` each error the commands return, into the variant that holds it (so that `?` makes it a [`CliError`]).
macro_rules! holds {
    ($($error:ty => $variant:ident),* $(,)?) => {
        $(impl From<$error> for CliError {
            fn from(e: $error) -> CliError {
                CliError::$variant(e)
            }
        })*
    };
}

holds! {
    UsageError => Usage,
    ModelError => Model,
    FileError => File,
    super::flights::CsvError => Csv,
    super::track::TrackFlagError => TrackFlag,
    super::evaluate::pdf::PdfError => Pdf,
    super::design::OptimiseError => Optimise,
    super::throws::CorrectedError => Corrected,
    super::meta::InputError => Hash,
    crate::flight::FlightError => Flight,
    crate::optimise::MapError => Map,
    crate::evaluate::EvaluateError => Evaluate,
    crate::fb::PngError => Png,
    serde_json::Error => Json,
    super::track::TrackFileError => Track,
    super::throws::ThrowsFileError => Throws,
    super::spread::VariabilityError => Variability,
    super::design::DesignCliError => Design,
    super::release::FlagProblem => Flag,
}

impl From<WriteError> for CliError {
    fn from(error: WriteError) -> CliError {
        CliError::Write { flag: None, error }
    }
}
