//! Finding javelin models by name or path: the bundled ones (compiled in), then `models/` beside the
//! working directory, then the user's data directory, then any path given (SPEC.md section 2).
//!
//! This is the one module of the library that reads model files; the parsers themselves do no IO.

use crate::aero::AeroModel;
use crate::plugin::{self, PluginError};
use crate::table::{DataErrors, TableModel};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The bundled javelins: (short name, TOML text). Shipped in `models/` and compiled into the binary.
pub const BUNDLED: [(&str, &str); 3] = [
    ("apollo-men-800", include_str!("../models/apollo-men-800.toml")),
    ("aerodyne-ladies-600", include_str!("../models/aerodyne-ladies-600.toml")),
    ("old-rules-men-800", include_str!("../models/old-rules-men-800.toml")),
];

/// The default model's short name.
pub const DEFAULT_MODEL: &str = "apollo-men-800";

/// A model ready to fly, shared between threads and screens.
pub type Model = Arc<dyn AeroModel>;

/// Why a model could not be had.
#[derive(Debug)]
pub enum ModelError {
    /// No bundled model, file or library goes by that name.
    NotFound {
        /// What was asked for.
        name: String,
        /// Where it was looked for.
        searched: Vec<String>,
    },
    /// The file could not be read (not a regular file, too large, not UTF-8, ...).
    File(crate::files::FileError),
    /// A TOML file with bad data.
    Data(DataErrors),
    /// A plugin library that could not be used.
    Plugin(PluginError),
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::NotFound { name, searched } => {
                write!(
                    f,
                    "no javelin model named '{name}' (looked in: {}); `javelin models list` shows them",
                    searched.join(", ")
                )
            }
            ModelError::File(e) => write!(f, "{e}"),
            ModelError::Data(e) => write!(f, "{e}"),
            ModelError::Plugin(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ModelError {}

/// A bundled model by its short name.
pub fn bundled(name: &str) -> Option<Model> {
    BUNDLED.iter().find(|(n, _)| *n == name).map(|(n, text)| {
        let m = TableModel::from_toml(text, &format!("bundled:{n}"))
            .unwrap_or_else(|e| panic!("bundled model {n} is invalid (a build defect, tested): {e}"));
        Arc::new(m) as Model
    })
}

/// The directories searched for user models, in order: `models/` in the working directory, then the
/// user's data directory (`$XDG_DATA_HOME/javelin/models` on Linux).
pub fn model_dirs() -> Vec<PathBuf> {
    let mut dirs = vec![PathBuf::from("models")];
    if let Some(d) = dirs::data_dir() {
        dirs.push(d.join("javelin").join("models"));
    }
    dirs
}

/// True when a path names a shared library by its extension.
pub fn is_library(path: &Path) -> bool {
    matches!(path.extension().and_then(|e| e.to_str()), Some("so" | "dylib" | "dll"))
}

/// Loads a model from a file: TOML by default, a plugin for `.so`, `.dylib` and `.dll`.
pub fn load_path(path: &Path) -> Result<Model, ModelError> {
    if is_library(path) {
        // Said as a file problem (`lib.so: no such file`), before the plugin loader would say it as its own.
        if let Some(why) = crate::files::not_a_regular_file(path) {
            let e = crate::files::FileError { path: path.to_path_buf(), line: None, message: why };
            return Err(ModelError::File(e));
        }
        return plugin::load(path).map(|m| Arc::new(m) as Model).map_err(ModelError::Plugin);
    }
    let text = crate::files::read_text(path).map_err(ModelError::File)?;
    TableModel::from_toml(&text, &path.display().to_string()).map(|m| Arc::new(m) as Model).map_err(ModelError::Data)
}

/// Finds a model: a bundled short name, a file stem in the model directories, or a path.
pub fn find(name: &str) -> Result<Model, ModelError> {
    if let Some(m) = bundled(name) {
        return Ok(m);
    }
    let path = Path::new(name);
    // Anything at that path (a file, a directory, a dangling link) is what the user meant: load it or say
    // what it is, rather than "no model named".
    if std::fs::symlink_metadata(path).is_ok() {
        return load_path(path);
    }
    let mut searched = vec!["bundled".to_string()];
    for dir in model_dirs() {
        for ext in ["toml", plugin::LIB_EXT] {
            let candidate = dir.join(format!("{name}.{ext}"));
            if candidate.is_file() {
                return load_path(&candidate);
            }
        }
        searched.push(dir.display().to_string());
    }
    Err(ModelError::NotFound { name: name.to_string(), searched })
}

/// A model the user can pick: its short name and where it lives.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Short name (file stem) to pass to [`find`].
    pub key: String,
    /// "bundled" or the file's path.
    pub origin: String,
}

/// Every model that can be found: bundled first, then the files in the model directories.
pub fn list() -> Vec<Entry> {
    let mut out: Vec<Entry> =
        BUNDLED.iter().map(|(n, _)| Entry { key: n.to_string(), origin: "bundled".into() }).collect();
    for dir in model_dirs() {
        let Ok(rd) = std::fs::read_dir(&dir) else { continue };
        let mut files: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
        files.sort();
        for p in files {
            let is_toml = p.extension().and_then(|e| e.to_str()) == Some("toml");
            if !(is_toml || is_library(&p)) {
                continue;
            }
            let Some(stem) = p.file_stem().and_then(|s| s.to_str()) else { continue };
            // A copy of a bundled file in ./models is the bundled model; list it once.
            if out.iter().any(|e| e.key == stem) {
                continue;
            }
            out.push(Entry { key: stem.to_string(), origin: p.display().to_string() });
        }
    }
    out
}
