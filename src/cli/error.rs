//! `CliError`, the one error of the command line: the library's typed errors as they reach the edge, each
//! with its exit code, worded here and only here (with the flag or the file that led to it).
//!
//! Exit codes (`javelin --help` says them too): 0 done; 1 bad input or a file (a value outside its range, a
//! model, throws, script or settings file with a problem, a file that cannot be read or written); 2 usage (the
//! command line itself: an unknown command or flag, a value of the wrong form, flags that do not go together or
//! do not apply to what was asked).

use crate::catalog::ModelError;
use crate::files::{FileError, WriteError};
use std::fmt;

/// The exit code of bad input or a file.
pub const EXIT_INPUT: u8 = 1;
/// The exit code of a command line that cannot be used as given (clap's own code for its usage errors).
pub const EXIT_USAGE: u8 = 2;

/// Why a command did not do what was asked.
#[derive(Debug)]
pub enum CliError {
    /// The command line itself: flags that do not go together, or a flag that does not apply (exit 2).
    Usage(String),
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
    /// Bad input, worded by the command that found it: a value outside its range, a file's problem (exit 1).
    Input(String),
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
            | CliError::Input(_) => EXIT_INPUT,
        }
    }

    /// A usage error: the command line itself.
    pub fn usage(words: impl Into<String>) -> CliError {
        CliError::Usage(words.into())
    }

    /// A write refused at the path a flag named.
    pub fn write(flag: &'static str, error: WriteError) -> CliError {
        CliError::Write { flag: Some(flag), error }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Usage(m) | CliError::Input(m) => f.write_str(m),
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
        }
    }
}

impl std::error::Error for CliError {}

impl From<String> for CliError {
    fn from(words: String) -> CliError {
        CliError::Input(words)
    }
}

impl From<&str> for CliError {
    fn from(words: &str) -> CliError {
        CliError::Input(words.to_string())
    }
}

impl From<ModelError> for CliError {
    fn from(e: ModelError) -> CliError {
        CliError::Model(e)
    }
}

impl From<FileError> for CliError {
    fn from(e: FileError) -> CliError {
        CliError::File(e)
    }
}

impl From<WriteError> for CliError {
    fn from(error: WriteError) -> CliError {
        CliError::Write { flag: None, error }
    }
}

impl From<super::release::FlagProblem> for CliError {
    fn from(p: super::release::FlagProblem) -> CliError {
        CliError::Flag(p)
    }
}
