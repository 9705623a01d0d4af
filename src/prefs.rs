//! Settings that last between sessions of the window: the last javelin, the release values and the window
//! size, as a small TOML file in the user's config directory. A corrupt file is reported and replaced, never
//! fatal. Besides `catalog`, this is the one module of the library that touches files.

use crate::files::WriteError;
use crate::flight::Release;
use crate::text::line_of;
use serde::Serialize;

/// Checks one `[release]` value of a settings file as the input screen checks a typed value (hard limits
/// of `help/inputs.toml`); a bad one is reported through `say` and the default kept.
fn check_release_value(r: &mut Release, key: &str, v: &toml::Value, say: &mut dyn FnMut(PrefsKind)) {
    use crate::flight::SpeedKind;
    use crate::inputs::{Var, Verdict, check};
    match (key, v) {
        ("speed_kind", toml::Value::String(s)) if s == "nominal" => return r.speed_kind = SpeedKind::Nominal,
        ("speed_kind", toml::Value::String(s)) if s == "at_release" => return r.speed_kind = SpeedKind::AtRelease,
        ("speed_kind", _) => return say(PrefsKind::NotOneOf { expected: "\"nominal\" or \"at_release\"" }),
        // Settings saved before the speed had a kind of its own.
        ("speed_is_nominal", toml::Value::Boolean(b)) => {
            return r.speed_kind = if *b { SpeedKind::Nominal } else { SpeedKind::AtRelease };
        }
        ("speed_is_nominal", _) => return say(PrefsKind::NotOneOf { expected: "true or false" }),
        _ => {}
    }
    let var = match key {
        "speed_mps" => Var::Speed,
        "angle_deg" => Var::Angle,
        "attack_deg" => Var::Attack,
        "pitch_rate_dps" => Var::PitchRate,
        "height_m" => Var::Height,
        "wind_mps" => Var::Wind,
        _ => return say(PrefsKind::Unknown),
    };
    let value = match v {
        toml::Value::Float(f) => *f,
        toml::Value::Integer(i) => *i as f64,
        other => return say(PrefsKind::NotANumber { found: other.type_str() }),
    };
    match check(var, value) {
        Verdict::Refused(_) => say(PrefsKind::OutsideLimits { var, value, default: var.get(r) }),
        Verdict::Fine | Verdict::Caution(_) => var.set(r, value),
    }
}

/// Copies a bad settings file to the first free `NAME.bad`, `NAME.bad.2`, ... beside it (never overwriting).
fn keep_bad_copy(path: &std::path::Path) -> Result<std::path::PathBuf, WriteError> {
    let bytes = crate::files::read_bytes(path).map_err(|e| WriteError::Io(path.to_path_buf(), e))?;
    let name = path.file_name().map_or_else(|| "settings.toml".into(), |n| n.to_string_lossy().into_owned());
    let names = (1..1000).map(|n| {
        let suffix = if n == 1 { ".bad".to_string() } else { format!(".bad.{n}") };
        path.with_file_name(format!("{name}{suffix}"))
    });
    match crate::files::write_first_free(names, &bytes) {
        Ok(Some(bad)) => Ok(bad),
        Ok(None) => Err(WriteError::NoFreeName(path.with_file_name(format!("{name}.bad")))),
        Err((p, e)) => Err(WriteError::Io(p, e)),
    }
}

/// The saved settings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Prefs {
    /// The settings format.
    pub format: i64,
    /// The javelin: a bundled short name or a path.
    pub model: String,
    /// The release values.
    pub release: Release,
    /// Window width in pixels.
    pub window_width: u32,
    /// Window height in pixels.
    pub window_height: u32,
    /// Where screen dumps go.
    pub dump_dir: String,
    /// The last throws file typed on the throws screen (empty: none yet).
    pub throws_file: String,
}

impl Default for Prefs {
    fn default() -> Self {
        Prefs {
            format: 1,
            model: crate::catalog::DEFAULT_MODEL.into(),
            release: Release::default(),
            window_width: 960,
            window_height: 768,
            dump_dir: "dumps".into(),
            throws_file: String::new(),
        }
    }
}

/// One problem found in a settings file: where it is (its line, its setting) and what is wrong (its details as
/// data; the words, with what was used instead, are made once by `Display`).
#[derive(Debug, Clone, PartialEq)]
pub struct PrefsProblem {
    /// 1-based line in the file.
    pub line: Option<usize>,
    /// The setting, by its dotted key (`release.speed_mps`, `format`), when the problem is one setting's.
    pub key: Option<String>,
    /// What is wrong (for tests to match).
    pub kind: PrefsKind,
}

/// The kinds of [`PrefsProblem`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum PrefsKind {
    /// The file could not be read (the defaults are used).
    File(crate::files::FileProblem),
    /// The file is not TOML, in the TOML reader's words (the defaults are used).
    Syntax(String),
    /// Another settings format than 1, or none (the defaults are used).
    Format {
        /// The format the file gives, when it gives a number.
        found: Option<i64>,
    },
    /// A setting this program does not have (ignored).
    Unknown,
    /// A value that is not one of those the setting takes (the default is used).
    NotOneOf {
        /// The values it takes, in words (`true or false`).
        expected: &'static str,
    },
    /// A release value that is not a number (the default is used).
    NotANumber {
        /// The TOML type found (`string`).
        found: &'static str,
    },
    /// A release value outside the hard limits of `help/inputs.toml` (the default is used).
    OutsideLimits {
        /// The release variable.
        var: crate::inputs::Var,
        /// The value found.
        value: f64,
        /// The default used instead.
        default: f64,
    },
    /// A window size outside its range (the default is used).
    OutsideRange {
        /// The value found.
        value: i64,
        /// The least allowed.
        lo: u32,
        /// The most allowed.
        hi: u32,
        /// Its unit.
        unit: &'static str,
    },
    /// A name a screen or a terminal cannot show as it is (the default is used).
    Text(crate::text::TextProblem),
    /// A setting of another TOML type than its own (the default is used).
    WrongType {
        /// The TOML type found (`array`).
        found: &'static str,
    },
}

impl std::fmt::Display for PrefsProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::text::num;
        if let Some(l) = self.line {
            write!(f, "line {l}: ")?;
        }
        let key = self.key.as_deref().unwrap_or("?");
        match &self.kind {
            PrefsKind::File(problem) => write!(f, "{problem}; the defaults are used"),
            PrefsKind::Syntax(words) => write!(f, "{words}; the defaults are used"),
            PrefsKind::Format { found } => {
                let found = found.map_or_else(|| "none".to_string(), |n| n.to_string());
                write!(f, "settings format {found}, this program reads format 1; the defaults are used")
            }
            PrefsKind::Unknown => write!(f, "unknown setting '{key}' (ignored)"),
            PrefsKind::NotOneOf { expected } => write!(f, "{key} must be {expected}; the default is used"),
            PrefsKind::NotANumber { found } => write!(f, "{key} must be a number, found {found}; the default is used"),
            PrefsKind::OutsideLimits { var, value, default } => write!(
                f,
                "{key} = {} is outside the limits ({}); the default {} is used",
                num(*value),
                var.spec().limits_text(),
                num(*default)
            ),
            PrefsKind::OutsideRange { value, lo, hi, unit } => {
                write!(f, "{key} = {value} is outside {lo} to {hi} {unit}; the default is used")
            }
            PrefsKind::Text(why) => write!(f, "{key} {why}; the default is used"),
            PrefsKind::WrongType { found } => write!(f, "{key} has the wrong type ({found}); the default is used"),
        }
    }
}

impl std::error::Error for PrefsProblem {}

/// The line of every key of a settings file, top-level (`None`) and inside a table (`Some("release")`),
/// from the spans the TOML parser gives its keys.
type KeyLines = std::collections::HashMap<(Option<String>, String), usize>;

fn key_lines(text: &str) -> KeyLines {
    let mut lines = KeyLines::new();
    let Ok(doc) = toml::de::DeTable::parse(text) else { return lines };
    for (k, v) in doc.get_ref() {
        lines.insert((None, k.get_ref().to_string()), line_of(text, k.span().start));
        if let Some(inner) = v.get_ref().as_table() {
            for (k2, _) in inner {
                lines.insert((Some(k.get_ref().to_string()), k2.get_ref().to_string()), line_of(text, k2.span().start));
            }
        }
    }
    lines
}

impl Prefs {
    /// Parses saved settings, checking every value as if it had been typed: a bad value is reported with its
    /// line and replaced by the default, the rest is kept. An unreadable file (a TOML syntax error, another
    /// format) gives the defaults and one problem.
    pub fn from_toml_checked(text: &str) -> (Prefs, Vec<PrefsProblem>) {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut problems = Vec::new();
        let table: toml::Table = match toml::from_str(text) {
            Ok(t) => t,
            Err(e) => {
                let line = e.span().map(|s| line_of(text, s.start));
                let kind = PrefsKind::Syntax(e.message().trim().to_string());
                problems.push(PrefsProblem { line, key: None, kind });
                return (Prefs::default(), problems);
            }
        };
        let mut p = Prefs::default();
        // The keys' lines only when there is a problem to place (a second parse, with spans).
        let lines = std::cell::OnceCell::new();
        let mut say = |section: Option<&str>, key: &str, kind: PrefsKind| {
            let lines = lines.get_or_init(|| key_lines(text));
            let line = lines.get(&(section.map(str::to_string), key.to_string())).copied();
            let dotted = section.map_or_else(|| key.to_string(), |s| format!("{s}.{key}"));
            problems.push(PrefsProblem { line, key: Some(dotted), kind });
        };
        match table.get("format").and_then(toml::Value::as_integer) {
            Some(1) => {}
            found => {
                say(None, "format", PrefsKind::Format { found });
                return (Prefs::default(), problems);
            }
        }
        for (key, value) in &table {
            let full = key.as_str();
            match (full, value) {
                ("format", _) => {}
                ("model" | "dump_dir" | "throws_file", toml::Value::String(v)) => match crate::text::text_problem(v) {
                    Some(why) => say(None, full, PrefsKind::Text(why)),
                    None if full == "model" => p.model = v.clone(),
                    None if full == "throws_file" => p.throws_file = v.clone(),
                    None => p.dump_dir = v.clone(),
                },
                ("window_width" | "window_height", toml::Value::Integer(v)) => {
                    let (lo, hi) = if full == "window_width" { (320, 16384) } else { (256, 16384) };
                    match u32::try_from(*v) {
                        Ok(n) if (lo..=hi).contains(&n) => {
                            if full == "window_width" {
                                p.window_width = n
                            } else {
                                p.window_height = n
                            }
                        }
                        _ => say(None, full, PrefsKind::OutsideRange { value: *v, lo, hi, unit: "pixels" }),
                    }
                }
                ("release", toml::Value::Table(r)) => {
                    for (k, v) in r {
                        check_release_value(&mut p.release, k, v, &mut |m| say(Some("release"), k, m));
                    }
                }
                (_, v)
                    if ["model", "dump_dir", "throws_file", "window_width", "window_height", "release"]
                        .contains(&full) =>
                {
                    say(None, full, PrefsKind::WrongType { found: v.type_str() })
                }
                _ => say(None, full, PrefsKind::Unknown),
            }
        }
        (p, problems)
    }

    /// Parses saved settings strictly: the first problem is an error (for tests and tools).
    pub fn from_toml(text: &str) -> Result<Prefs, PrefsProblem> {
        let (p, mut problems) = Prefs::from_toml_checked(text);
        if problems.is_empty() { Ok(p) } else { Err(problems.swap_remove(0)) }
    }

    /// The text to save.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// The settings file: `$XDG_CONFIG_HOME/javelin/settings.toml` on Linux.
    pub fn default_path() -> Option<std::path::PathBuf> {
        dirs::config_dir().map(|d| d.join("javelin").join("settings.toml"))
    }

    /// Loads the settings: a missing file gives the defaults quietly. A file with problems gives the good
    /// values and the defaults for the bad ones; it is kept beside as `settings.toml.bad` (the first free of
    /// `.bad`, `.bad.2`, ...), replaced by the corrected settings, and the message says all of it.
    pub fn load(path: &std::path::Path) -> (Prefs, Option<String>) {
        if !crate::files::is_there(path) {
            return (Prefs::default(), None);
        }
        let (prefs, problems) = match crate::files::read_text(path) {
            Ok(text) => Prefs::from_toml_checked(&text),
            Err(e) => (Prefs::default(), vec![PrefsProblem { line: e.line, key: None, kind: PrefsKind::File(e.kind) }]),
        };
        if problems.is_empty() {
            return (prefs, None);
        }
        let list: Vec<String> = problems.iter().map(PrefsProblem::to_string).collect();
        let kept = keep_bad_copy(path);
        let saved = match (&kept, prefs.save(path)) {
            (Ok(bad), Ok(())) => format!("kept as {} and corrected", bad.display()),
            (Ok(bad), Err(w)) => format!("kept as {} ({w})", bad.display()),
            (Err(w), _) => format!("left as it is ({w})"),
        };
        (prefs, Some(format!("Settings {} ({saved}): {}", path.display(), list.join("; "))))
    }

    /// Loads the settings from the user's config directory (see [`Prefs::load`]); the defaults when there is
    /// no config directory.
    pub fn load_default() -> (Prefs, Option<String>) {
        match Prefs::default_path() {
            Some(path) => Prefs::load(&path),
            None => (Prefs::default(), None),
        }
    }

    /// Saves the settings to the user's config directory (nothing when there is none).
    pub fn save_default(&self) -> Result<(), WriteError> {
        Prefs::default_path().map_or(Ok(()), |path| self.save(&path))
    }

    /// Saves the settings, creating the folder.
    pub fn save(&self, path: &std::path::Path) -> Result<(), WriteError> {
        if let Some(dir) = path.parent() {
            crate::files::create_folders(dir)?;
        }
        crate::files::write_own_file(path, self.to_toml().as_bytes())
    }
}
