//! `meta`, the provenance of every JSON output (docs/json.md, docs/reports.md): the program, its version and
//! the git commit it was built from, when the output was made, the model (name, origin, path and the SHA-256
//! of the bytes it was read from), the data file read (its path and SHA-256), the air, the centre release
//! where there is one, and the settings that shaped the numbers.

use crate::catalog::{self, Provenance};
use crate::flight::{Environment, Release, WindProfile};
use crate::inputs::Var;
use serde::Serialize;
use serde_json::{Map, Value};
use std::path::Path;

/// The git commit the binary was built from (`build.rs`): the hash, with `-dirty` when the work tree had
/// changes; `None` for a build outside a git checkout.
pub const COMMIT: Option<&str> = option_env!("JAVELIN_COMMIT");

/// The `meta` object.
#[derive(Debug, Serialize)]
pub struct Meta {
    /// "javelin".
    pub program: &'static str,
    /// The program's version.
    pub version: &'static str,
    /// The git commit of the build ([`COMMIT`]); `null` outside a checkout.
    pub commit: Option<&'static str>,
    /// When the output was made: RFC 3339, UTC ([`created`]).
    pub created: String,
    /// The model flown.
    pub model: Provenance,
    /// The reference javelin, for `evaluate`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub against: Option<Provenance>,
    /// The data file read (throws, a track), by path and SHA-256.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub input: Option<Input>,
    /// The air (none for `models show`: a model has no air).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub air: Option<Air>,
    /// The centre release, where there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub release: Option<Release>,
    /// The settings that shaped the numbers (`dt_s`, `n`, `seed`, `sd`, ...).
    pub settings: Map<String, Value>,
}

/// The air of `meta`.
#[derive(Debug, Serialize)]
pub struct Air {
    /// Density, kg/m^3.
    pub rho_kgm3: f64,
    /// Gravity, m/s^2.
    pub g_mps2: f64,
    /// The wind at 1 m, m/s (the release's).
    pub wind_mps: f64,
    /// The exponent of the wind's power law with height; `null` for a uniform wind.
    pub wind_exponent: Option<f64>,
}

/// A data file read: its path as given and the SHA-256 of its bytes (lowercase hexadecimal).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Input {
    /// The path, as given on the command line.
    pub path: String,
    /// The SHA-256 of the bytes read.
    pub sha256: String,
}

/// The `meta.input` of the data file at `path` whose bytes were `bytes` (hash what was read, not the file
/// again: it may have changed since).
pub fn input_of(path: &Path, bytes: &[u8]) -> Input {
    Input { path: path.display().to_string(), sha256: crate::sha256::hex(bytes) }
}

/// The `meta.input` of the data file at `path`, read again to hash it.
pub fn input(path: &Path) -> Result<Input, InputError> {
    let bytes = crate::files::read_bytes(path).map_err(|error| InputError { path: path.to_path_buf(), error })?;
    Ok(input_of(path, &bytes))
}

/// A data file that could not be read again to hash it (exit 1), worded in its `Display`.
#[derive(Debug)]
pub struct InputError {
    /// The file.
    pub path: std::path::PathBuf,
    /// What the system said.
    pub error: std::io::Error,
}

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: cannot be read: {}", self.path.display(), self.error)
    }
}

impl std::error::Error for InputError {}

/// Seconds since 1970 of this output: `SOURCE_DATE_EPOCH` when it is set to a whole number (a reproducible
/// output), else the clock.
pub fn now_seconds() -> i64 {
    std::env::var("SOURCE_DATE_EPOCH").ok().and_then(|s| s.trim().parse::<i64>().ok()).unwrap_or_else(|| {
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs() as i64)
    })
}

/// `meta.created`: [`now_seconds`] in RFC 3339, UTC (`2026-12-23T18:22:05Z`).
pub fn created() -> String {
    crate::report::rfc3339(now_seconds())
}

impl Meta {
    /// The meta of a command that flew `model` in `env`, from `release` (the wind is the release's).
    pub fn new(model: &dyn crate::aero::AeroModel, env: &Environment, release: Option<Release>) -> Meta {
        let wind_exponent = match env.wind_profile {
            WindProfile::Uniform => None,
            WindProfile::PowerLaw { exponent } => Some(exponent),
        };
        let air = Air {
            rho_kgm3: env.rho_kgm3,
            g_mps2: env.g_mps2,
            wind_mps: release.map_or(0.0, |r| r.wind_mps),
            wind_exponent,
        };
        Meta { air: Some(air), release, ..Meta::of_model(model) }
    }

    /// The meta of a command about a model alone (`models show`): no air, no release.
    pub fn of_model(model: &dyn crate::aero::AeroModel) -> Meta {
        Meta {
            program: "javelin",
            version: env!("CARGO_PKG_VERSION"),
            commit: COMMIT,
            created: created(),
            model: catalog::provenance(model),
            against: None,
            input: None,
            air: None,
            release: None,
            settings: Map::new(),
        }
    }

    /// With one more setting.
    pub fn with(mut self, key: &str, value: impl Serialize) -> Meta {
        self.settings.insert(key.to_string(), serde_json::to_value(value).unwrap_or(Value::Null));
        self
    }

    /// With the data file read.
    pub fn with_input(self, input: Input) -> Meta {
        Meta { input: Some(input), ..self }
    }

    /// `value` as pretty JSON with this `meta` added (a value that is not an object is put under `result`).
    pub fn json(&self, value: &impl Serialize) -> String {
        let meta = serde_json::to_value(self).unwrap_or(Value::Null);
        let object = match serde_json::to_value(value).unwrap_or(Value::Null) {
            Value::Object(mut o) => {
                o.insert("meta".into(), meta);
                o
            }
            other => {
                let mut o = Map::new();
                o.insert("meta".into(), meta);
                o.insert("result".into(), other);
                o
            }
        };
        serde_json::to_string_pretty(&Value::Object(object)).unwrap_or_default()
    }
}

/// A release variable's key in JSON, with its unit: `speed_mps`, `angle_deg`, `attack_deg`,
/// `pitch_rate_dps`, `height_m`, `wind_mps`.
pub fn var_key(v: Var) -> &'static str {
    match v {
        Var::Speed => "speed_mps",
        Var::Angle => "angle_deg",
        Var::Attack => "attack_deg",
        Var::PitchRate => "pitch_rate_dps",
        Var::Height => "height_m",
        Var::Wind => "wind_mps",
    }
}

/// Standard deviations as a JSON object, variable by variable, each key with its unit ([`var_key`]).
pub fn sds(sd: &crate::inputs::PerVar) -> Map<String, Value> {
    sd.iter().map(|(v, s)| (var_key(v).to_string(), Value::from(s))).collect()
}
