//! Settings that last between sessions of the window: the last javelin, the release values and the window
//! size, as a small TOML file in the user's config directory. A corrupt file is reported and replaced, never
//! fatal. Besides `catalog`, this is the one module of the library that touches files.

use crate::flight::Release;
use serde::{Deserialize, Serialize};

/// The saved settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
}

impl Default for Prefs {
    fn default() -> Self {
        Prefs {
            format: 1,
            model: crate::catalog::DEFAULT_MODEL.into(),
            release: Release::default(),
            window_width: 1280,
            window_height: 1024,
            dump_dir: "dumps".into(),
        }
    }
}

impl Prefs {
    /// Parses saved settings; the message says what is wrong.
    pub fn from_toml(text: &str) -> Result<Prefs, String> {
        let p: Prefs = toml::from_str(text).map_err(|e| e.message().trim().to_string())?;
        if p.format != 1 {
            return Err(format!("settings format {} is not 1", p.format));
        }
        if !(320..=16384).contains(&p.window_width) || !(256..=16384).contains(&p.window_height) {
            return Err(format!("window size {}x{} is not usable", p.window_width, p.window_height));
        }
        Ok(p)
    }

    /// The text to save.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// The settings file: `$XDG_CONFIG_HOME/javelin/settings.toml` on Linux.
    pub fn default_path() -> Option<std::path::PathBuf> {
        dirs::config_dir().map(|d| d.join("javelin").join("settings.toml"))
    }

    /// Loads the settings: a missing file gives the defaults; a corrupt one gives the defaults, is replaced by
    /// them, and the message says so.
    pub fn load(path: &std::path::Path) -> (Prefs, Option<String>) {
        match std::fs::read_to_string(path) {
            Err(_) => (Prefs::default(), None),
            Ok(text) => match Prefs::from_toml(&text) {
                Ok(p) => (p, None),
                Err(e) => {
                    let replaced = match Prefs::default().save(path) {
                        Ok(()) => "replaced by the defaults".to_string(),
                        Err(w) => format!("the defaults are used ({w})"),
                    };
                    (Prefs::default(), Some(format!("Settings {} were corrupt ({e}); {replaced}", path.display())))
                }
            },
        }
    }

    /// Saves the settings, creating the folder.
    pub fn save(&self, path: &std::path::Path) -> Result<(), String> {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        std::fs::write(path, self.to_toml()).map_err(|e| format!("{}: cannot save settings: {e}", path.display()))
    }

    /// The short name or path of a model's origin, as `Session::select_model` takes it.
    pub fn model_key(origin: &str) -> String {
        origin.strip_prefix("bundled:").unwrap_or(origin).to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_round_trip_and_corrupt_files_are_errors() {
        let p = Prefs { model: "aerodyne-ladies-600".into(), window_width: 900, ..Prefs::default() };
        assert_eq!(Prefs::from_toml(&p.to_toml()), Ok(p));
        for bad in ["", "format = 1", "not toml at all [", "format = 2\nmodel = 'x'"] {
            assert!(Prefs::from_toml(bad).is_err(), "{bad:?}");
        }
        let p = Prefs { window_width: 10, ..Prefs::default() };
        assert!(Prefs::from_toml(&p.to_toml()).unwrap_err().contains("window size"));
        assert_eq!(Prefs::model_key("bundled:apollo-men-800"), "apollo-men-800");
        assert_eq!(Prefs::model_key("/x/libp.so"), "/x/libp.so");
    }

    #[test]
    fn a_corrupt_settings_file_is_reported_and_replaced() {
        let dir = std::env::temp_dir().join(format!("javelin-prefs-{}", std::process::id()));
        let path = dir.join("settings.toml");
        assert_eq!(Prefs::load(&path), (Prefs::default(), None), "missing: the defaults, quietly");
        let mine = Prefs { model: "old-rules-men-800".into(), ..Prefs::default() };
        mine.save(&path).unwrap();
        assert_eq!(Prefs::load(&path), (mine, None));
        std::fs::write(&path, "format = 1\nmodel = [").unwrap();
        let (p, message) = Prefs::load(&path);
        assert_eq!(p, Prefs::default());
        let m = message.unwrap();
        assert!(m.contains("were corrupt") && m.contains("replaced by the defaults"), "{m}");
        assert_eq!(Prefs::load(&path), (Prefs::default(), None), "the file was replaced");
        std::fs::remove_dir_all(&dir).ok();
    }
}
