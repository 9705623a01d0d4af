//! Finding javelin models by name or path: the bundled ones (compiled in), then `models/` beside the
//! working directory, then the user's data directory, then any path given (docs/flight-model.md).
//!
//! This is the one module of the library that reads model files; the parsers themselves do no IO.

use crate::aero::{AeroModel, ModelSource};
use crate::plugin::{self, PluginError};
use crate::table::{DataErrors, TableModel};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The bundled javelins: (short name, TOML text). Shipped in `models/` and compiled into the binary.
/// The title screen offers these.
pub const BUNDLED: [(&str, &str); 4] = [
    ("apollo-men-800", include_str!("../models/apollo-men-800.toml")),
    ("aerodyne-ladies-600", include_str!("../models/aerodyne-ladies-600.toml")),
    ("old-rules-men-800", include_str!("../models/old-rules-men-800.toml")),
    ("women-600", include_str!("../models/women-600.toml")),
];

/// The profiles of the bundled tables' javelins (docs/design.md): bundled and found by name, so that each
/// rule change is measured outline against outline by one model; on the title screen after the tables.
pub const BUNDLED_PROFILES: [(&str, &str); 3] = [
    ("apollo-men-800-profile", include_str!("../models/apollo-men-800-profile.toml")),
    ("old-rules-men-800-profile", include_str!("../models/old-rules-men-800-profile.toml")),
    ("aerodyne-ladies-600-profile", include_str!("../models/aerodyne-ladies-600-profile.toml")),
];

/// The text of a bundled model or profile by its short name.
pub fn bundled_text(name: &str) -> Option<&'static str> {
    BUNDLED.iter().chain(&BUNDLED_PROFILES).find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// A model from a TOML text, `file` naming it: a profile (a `[profile]` table) gives the table computed from
/// its outline with the calibrated constants, a model its table.
pub fn model_from_toml(text: &str, file: &str, source: ModelSource) -> Result<TableModel, DataErrors> {
    if crate::profile::is_profile(text) {
        let p = crate::profile::Profile::from_toml(text, file)?;
        Ok(p.model(&crate::profile::CALIBRATED, source))
    } else {
        Ok(TableModel::from_toml(text, file)?.with_source(source))
    }
}

/// The default model's short name.
pub(crate) const DEFAULT_MODEL: &str = "apollo-men-800";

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
            // A name with a folder or a model file's extension is a file the user meant.
            ModelError::NotFound { name, searched } if looks_like_a_file(name) => write!(
                f,
                "{}: no such file, nor a model of that name (looked in: {}); `javelin models list` shows them",
                crate::text::printable(name),
                searched.join(", ")
            ),
            ModelError::NotFound { name, searched } => {
                write!(
                    f,
                    "no javelin model named '{}' (looked in: {}); `javelin models list` shows them",
                    crate::text::printable(name),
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
    BUNDLED.iter().chain(&BUNDLED_PROFILES).find(|(n, _)| *n == name).map(|(n, text)| {
        let m = model_from_toml(text, &format!("bundled:{n}"), ModelSource::Bundled { name: n.to_string() })
            .unwrap_or_else(|e| panic!("bundled model {n} is invalid (a build defect, tested): {e}"));
        Arc::new(m) as Model
    })
}

/// The model folders set for this process (`--models-dir`), replacing the defaults.
static MODEL_DIRS: std::sync::OnceLock<Vec<PathBuf>> = std::sync::OnceLock::new();

/// Sets the user model folders for this process (`--models-dir DIR`): they replace `./models` and the
/// user's data directory everywhere (the window, `shot`, `script`). The first call wins.
pub fn set_model_dirs(dirs: Vec<PathBuf>) {
    let _ = MODEL_DIRS.set(dirs);
}

/// The directories searched for user models, in order: those set by [`set_model_dirs`], else the folder of
/// `JAVELIN_MODELS_DIR`, else `models/` in the working directory, then the user's data directory
/// (`$XDG_DATA_HOME/javelin/models` on Linux).
pub fn model_dirs() -> Vec<PathBuf> {
    if let Some(d) = MODEL_DIRS.get() {
        return d.clone();
    }
    if let Some(d) = std::env::var_os("JAVELIN_MODELS_DIR").filter(|d| !d.is_empty()) {
        return vec![PathBuf::from(d)];
    }
    let mut dirs = vec![PathBuf::from("models")];
    if let Some(d) = dirs::data_dir() {
        dirs.push(d.join("javelin").join("models"));
    }
    dirs
}

/// Who chose the user model folder: a flag of the command line or the environment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ChosenBy {
    /// [`set_model_dirs`] (the command line's flag).
    Setting,
    /// The environment variable `JAVELIN_MODELS_DIR`.
    Environment,
}

/// What is wrong with the model folder chosen on purpose ([`set_model_dirs`] or `JAVELIN_MODELS_DIR`): who
/// chose it, the folder, and in words what is there instead (`None` when nothing was chosen, or it is a
/// folder). A missing folder, a file or a link loop is said, not taken as a folder without models.
pub(crate) fn chosen_dir_problem() -> Option<(ChosenBy, PathBuf, String)> {
    let (by, dir) = match (MODEL_DIRS.get(), std::env::var_os("JAVELIN_MODELS_DIR")) {
        (Some(d), _) => (ChosenBy::Setting, d.first()?.clone()),
        (None, Some(d)) if !d.is_empty() => (ChosenBy::Environment, PathBuf::from(d)),
        _ => return None,
    };
    crate::files::not_a_folder(&dir).map(|why| (by, dir, why))
}

/// True when a path names a shared library by its extension.
pub(crate) fn is_library(path: &Path) -> bool {
    matches!(path.extension().and_then(|e| e.to_str()), Some("so" | "dylib" | "dll"))
}

/// Loads a model from a file: TOML by default, a plugin for `.so`, `.dylib` and `.dll`.
pub fn load_path(path: &Path) -> Result<Model, ModelError> {
    if is_library(path) {
        // Said as a file problem (`lib.so: no such file`), before the plugin loader would say it as its own.
        if let Some(kind) = crate::files::regular_file_problem(path) {
            return Err(ModelError::File(crate::files::FileError::new(path, kind)));
        }
        return plugin::load(path).map(|m| Arc::new(m) as Model).map_err(ModelError::Plugin);
    }
    let text = crate::files::read_text(path).map_err(ModelError::File)?;
    model_from_toml(&text, &path.display().to_string(), ModelSource::File { path: path.to_path_buf() })
        .map(|m| Arc::new(m) as Model)
        .map_err(ModelError::Data)
}

/// Finds a model: a file in the model directories named by its stem (`my-prototype`) or its file name
/// (`my-prototype.toml`), a bundled short name, or a path. A user's file with a bundled model's name wins
/// over the bundled one unless it is a copy of it (`shadowing` names it, for a note); a copy of a bundled
/// file is the bundled model.
pub fn find(name: &str) -> Result<Model, ModelError> {
    match locate(name)? {
        Located::Bundled(m) => Ok(m),
        Located::File(path) => load_path(&path),
    }
}

/// Whether a model's name is written as a file's: with a folder in it, or a model file's extension.
fn looks_like_a_file(name: &str) -> bool {
    has_folder(Path::new(name)) || has_model_extension(name)
}

/// Whether a name has a folder in it (`sub/proto.toml`, `../proto.so`, an absolute path).
fn has_folder(path: &Path) -> bool {
    path.components().count() > 1 || path.is_absolute()
}

/// Whether a name ends as a model file's does: `.toml`, or a plugin library's extension.
fn has_model_extension(name: &str) -> bool {
    name.ends_with(".toml") || is_library(Path::new(name))
}

/// Where a name leads, before any file is read: a bundled model, or the file to load.
enum Located {
    Bundled(Model),
    File(PathBuf),
}

/// What [`find`] finds, without reading the file it finds.
fn locate(name: &str) -> Result<Located, ModelError> {
    if let Some(user) = shadowing(name) {
        return Ok(Located::File(user));
    }
    if let Some(m) = bundled(name) {
        return Ok(Located::Bundled(m));
    }
    let path = Path::new(name);
    // Anything at that path (a file, a directory, a dangling link) is what the user meant: load it or say
    // what it is, rather than "no model named".
    if crate::files::is_there(path) {
        return Ok(Located::File(path.to_path_buf()));
    }
    let mut searched = vec!["bundled".to_string()];
    for dir in model_dirs() {
        if let Some(candidate) = in_folder(&dir, name) {
            return Ok(Located::File(candidate));
        }
        searched.push(dir.display().to_string());
    }
    Err(ModelError::NotFound { name: name.to_string(), searched })
}

/// Finds a javelin named inside a file (a throws file's `javelin` column): a name with a folder in it
/// (`sub/proto.toml`, `../proto.so`) is read from `folder`, the file's own folder, not from the working
/// directory; a bare file name with a model's extension (`proto.toml`) is looked for there first, then as
/// [`find`] would; a short name (`apollo-men-800`, `proto`) is found as [`find`] finds it. The path of a file
/// found is made canonical before it is read, so that one file named in several ways is one source.
pub(crate) fn find_beside(name: &str, folder: &Path) -> Result<Model, ModelError> {
    let path = Path::new(name);
    let file = if has_folder(path) || (has_model_extension(name) && crate::files::exists(&folder.join(path))) {
        folder.join(path)
    } else {
        match locate(name)? {
            Located::Bundled(m) => return Ok(m),
            Located::File(file) => file,
        }
    };
    load_path(&crate::files::canonical(file))
}

/// The model file `name` names in `dir`: `NAME.toml` or `NAME.so` by its stem, or `NAME` itself when it is
/// a file name with a model's extension (a bare file name, not a path).
fn in_folder(dir: &Path, name: &str) -> Option<PathBuf> {
    let bare = Path::new(name).components().count() == 1;
    let by_name = (bare && (name.ends_with(".toml") || is_library(Path::new(name)))).then(|| dir.join(name));
    let by_stem = ["toml", plugin::LIB_EXT].map(|ext| dir.join(format!("{name}.{ext}")));
    by_name.into_iter().chain(by_stem).find(|p| crate::files::is_file(p))
}

/// A file in the model directories that goes by a bundled model's name and is not a copy of it: the file a
/// lookup of that name loads instead of the bundled model (the command line says so).
pub(crate) fn shadowing(name: &str) -> Option<PathBuf> {
    let text = bundled_text(name)?;
    model_dirs().into_iter().find_map(|dir| {
        let p = dir.join(format!("{name}.toml"));
        if !crate::files::is_file(&p) {
            return None;
        }
        // A file of another size differs without being read (however large it is).
        if crate::files::size(&p).ok()? != text.len() as u64 {
            return Some(p);
        }
        let bytes = crate::files::read_bytes(&p).ok()?;
        (bytes != text.as_bytes()).then_some(p)
    })
}

/// A model file named on the command line (`models check FILE`): the path itself, or, when nothing is
/// there and it is a bare file name, the file of that name in the model directories.
pub(crate) fn resolve_file(path: &Path) -> PathBuf {
    if crate::files::is_there(path) || path.components().count() != 1 {
        return path.to_path_buf();
    }
    let name = path.to_string_lossy();
    model_dirs().into_iter().find_map(|dir| in_folder(&dir, &name)).unwrap_or_else(|| path.to_path_buf())
}

/// A model the user can pick: its short name and where it lives.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Short name (file stem) to pass to [`find`].
    pub key: String,
    /// Bundled, or the file or library it is read from.
    pub source: ModelSource,
}

/// Every model that can be found: bundled first, then the files in the model directories.
pub fn list() -> Vec<Entry> {
    list_with_problems().0
}

/// [`list`], and a line for each file in the model directories that looks like a model but cannot be
/// listed (a file name that is not UTF-8 cannot be typed as a model's name): what `models list` and the
/// window report instead of leaving it out without a word.
pub(crate) fn list_with_problems() -> (Vec<Entry>, Vec<String>) {
    let mut problems = Vec::new();
    let mut out: Vec<Entry> = BUNDLED
        .iter()
        .chain(&BUNDLED_PROFILES)
        .map(|(n, _)| Entry { key: n.to_string(), source: ModelSource::Bundled { name: n.to_string() } })
        .collect();
    for dir in model_dirs() {
        for p in crate::files::entries(&dir) {
            let is_toml = p.extension().and_then(|e| e.to_str()) == Some("toml");
            if !(is_toml || is_library(&p)) {
                continue;
            }
            let Some(stem) = p.file_stem().and_then(|s| s.to_str()) else {
                problems.push(format!("{:?}: the file name is not UTF-8; rename it to use the model", p));
                continue;
            };
            // A name is one line of a list: a newline or another control character in it would print raw
            // (and could forge a line of the list), so the file is named escaped and not listed.
            if stem.chars().any(|c| c.is_control() || crate::text::is_bidi_control(c)) {
                problems.push(format!(
                    "{}: the file name has a control character; rename it to use the model",
                    one_line(&p.display().to_string())
                ));
                continue;
            }
            // A copy of a bundled file in ./models is the bundled model; list it once. A different file of a
            // bundled name is listed too (it is what the name loads: `shadowing`).
            if out.iter().any(|e| e.key == stem) && shadowing(stem).as_deref() != Some(p.as_path()) {
                continue;
            }
            let source =
                if is_toml { ModelSource::File { path: p.clone() } } else { ModelSource::Plugin { path: p.clone() } };
            out.push(Entry { key: stem.to_string(), source });
        }
    }
    (out, problems)
}

/// A name on one line: every control character (a newline, a tab, ESC, BEL) and bidirectional control
/// escaped as `\u{a}`.
pub(crate) fn one_line(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_control() || crate::text::is_bidi_control(c) {
                c.escape_unicode().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// What identifies a model's data: its name, where it came from, and the SHA-256 of the bytes it was read
/// from (the file's, or the bundled TOML text's; `None` for a model with no file behind it).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Provenance {
    /// The javelin's name.
    pub name: String,
    /// "bundled", "file", "plugin" or "made".
    pub origin: &'static str,
    /// The file's path (`models/NAME.toml` for a bundled model).
    pub path: Option<String>,
    /// The SHA-256 of the file's bytes, lowercase hexadecimal.
    pub sha256: Option<String>,
}

/// The provenance of `model` (reads its file to hash it: this module is the models' IO).
pub fn provenance(model: &dyn AeroModel) -> Provenance {
    let source = model.source();
    let (path, sha256) = match source {
        ModelSource::Bundled { name } => {
            let text = bundled_text(name);
            (Some(format!("models/{name}.toml")), text.map(|t| crate::sha256::hex(t.as_bytes())))
        }
        ModelSource::File { path } | ModelSource::Plugin { path } => {
            (Some(path.display().to_string()), crate::files::read_bytes(path).ok().map(|b| crate::sha256::hex(&b)))
        }
        ModelSource::Made { .. } => (None, None),
    };
    Provenance { name: model.javelin().name.clone(), origin: source.kind(), path, sha256 }
}
