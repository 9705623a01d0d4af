//! `javelin track FILE`: the release from a tracked flight (docs/track.md): a CSV of tracked points or a C3D
//! motion-capture file in; VK(0), psi(0), alpha_K(0), q(0) and z(0) with their standard errors out, as text,
//! JSON, or one row of a throws file that `javelin throws` reads.

use super::meta::Meta;
use super::{ReportFormat, out, write_or_fail};
use crate::catalog::{self, Model};
use crate::flight::{self, Environment, Settings};
use crate::track::{self, Fitted, Names, Pixels, Problem, ReadOptions, Track, TrackError};
use serde_json::Value;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The flags of `javelin track`.
#[derive(clap::Args, Debug)]
pub struct TrackArgs {
    /// The track: a CSV of tracked points (time_s,point,x_m,y_m or x_px,y_px) or a C3D file.
    pub file: PathBuf,
    /// The javelin tracked (its length and tip-to-CG place the CG between tip and tail).
    #[arg(long, default_value = "apollo-men-800")]
    pub model: String,
    /// The release instant, s on the track's clock (default: the file's `# release_s`, else where the hand
    /// parts from the grip, else the first sample).
    #[arg(long)]
    pub release_at: Option<f64>,
    /// A CSV in pixels: pixels per metre.
    #[arg(long)]
    pub scale: Option<f64>,
    /// A CSV in pixels: the pixel X_PX,Y_PX of the ground under the release (y down in the image).
    #[arg(long, value_parser = parse_origin, allow_hyphen_values = true)]
    pub origin: Option<[f64; 2]>,
    /// The tip point's name in the file [default: tip].
    #[arg(long)]
    pub tip: Option<String>,
    /// The tail point's name in the file [default: tail].
    #[arg(long)]
    pub tail: Option<String>,
    /// The hand point's name in the file [default: hand].
    #[arg(long)]
    pub hand: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
    /// Print a throws file (its header and this throw's row) instead: `javelin throws` reads it.
    #[arg(long, requires = "distance")]
    pub throws_row: bool,
    /// With --throws-row: the athlete [default: athlete].
    #[arg(long, requires = "throws_row")]
    pub athlete: Option<String>,
    /// With --throws-row: the date, YYYY-MM-DD.
    #[arg(long, requires = "throws_row")]
    pub date: Option<String>,
    /// With --throws-row: the measured, official distance in m.
    #[arg(long, requires = "throws_row")]
    pub distance: Option<f64>,
}

/// `X_PX,Y_PX`, two finite numbers.
fn parse_origin(s: &str) -> Result<[f64; 2], String> {
    let bad = || format!("'{s}': expected X_PX,Y_PX, two numbers (the pixel of the ground under the release)");
    let (x, y) = s.split_once(',').ok_or_else(bad)?;
    match (x.trim().parse::<f64>(), y.trim().parse::<f64>()) {
        (Ok(x), Ok(y)) if x.is_finite() && y.is_finite() => Ok([x, y]),
        _ => Err(bad()),
    }
}

/// A track file that could not be read, or a track whose release could not be fitted (exit 1), worded in its
/// `Display`: a track's problem with the flags that mend it.
#[derive(Debug)]
pub enum TrackFileError {
    /// The file could not be read to the end (its name, and what the system said).
    Unreadable {
        /// The file as named.
        name: String,
        /// What the system said.
        error: std::io::Error,
    },
    /// Larger than any track this program reads (the file as named).
    TooLarge(String),
    /// What is in the file, or the fit of its release, refused.
    Track(TrackError),
}

impl std::fmt::Display for TrackFileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrackFileError::Unreadable { name, error } => write!(f, "{name}: cannot read: {error}"),
            TrackFileError::TooLarge(name) => write!(
                f,
                "{name}: larger than {} MB: not a track this program reads",
                crate::files::MAX_TEXT_BYTES >> 17
            ),
            TrackFileError::Track(e) => match &e.problem {
                Problem::PixelsNeedScale => write!(f, "{e} [--scale PX_PER_M --origin X_PX,Y_PX]"),
                Problem::ScaleForMetres => write!(f, "{e} [drop --scale and --origin]"),
                Problem::NoSuchPoint { role, .. } => write!(f, "{e} [--{role} NAME]"),
                Problem::ReleaseOutside { .. } => write!(f, "{e} [--release-at S]"),
                _ => e.fmt(f),
            },
        }
    }
}

impl std::error::Error for TrackFileError {}

/// A flag of `javelin track` whose value cannot be used (exit 1), worded in its `Display`.
#[derive(Debug, Clone, PartialEq)]
pub enum TrackFlagError {
    /// `--scale` not above 0 (or not finite).
    Scale(f64),
    /// `--scale` without `--origin`.
    ScaleNeedsOrigin,
    /// `--origin` without `--scale`.
    OriginNeedsScale,
    /// `--tip`, `--tail` or `--hand` (the flag's name) given an empty name.
    EmptyName(&'static str),
    /// `--release-at` not a finite time.
    ReleaseAt,
    /// `--athlete` empty, too long or with control characters.
    Athlete,
    /// `--date` not `YYYY-MM-DD`.
    Date(String),
    /// `--distance` outside 0 to 200 m.
    Distance(f64),
    /// `--throws-row` with `--format json`.
    ThrowsRowJson,
}

impl std::fmt::Display for TrackFlagError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrackFlagError::Scale(s) => {
                write!(f, "--scale {}: expected pixels per metre above 0", crate::text::num(*s))
            }
            TrackFlagError::ScaleNeedsOrigin => {
                f.write_str("--scale needs --origin X_PX,Y_PX (the pixel of the ground under the release)")
            }
            TrackFlagError::OriginNeedsScale => f.write_str("--origin needs --scale PX_PER_M"),
            TrackFlagError::EmptyName(flag) => write!(f, "--{flag}: the name is empty"),
            TrackFlagError::ReleaseAt => f.write_str("--release-at: expected a time in seconds"),
            TrackFlagError::Athlete => {
                f.write_str("--athlete: expected a name of 1 to 200 characters without control characters")
            }
            TrackFlagError::Date(date) => write!(f, "--date '{date}': expected YYYY-MM-DD"),
            TrackFlagError::Distance(d) => write!(f, "--distance {}: expected 0 to 200 m", crate::text::num(*d)),
            TrackFlagError::ThrowsRowJson => {
                f.write_str("--throws-row prints a throws file (CSV): it does not go with --format json")
            }
        }
    }
}

impl std::error::Error for TrackFlagError {}

/// The reading options from the flags, checked.
fn options(a: &TrackArgs) -> Result<ReadOptions, TrackFlagError> {
    let pixels = match (a.scale, a.origin) {
        (None, None) => None,
        (Some(s), Some(o)) if s.is_finite() && s > 0.0 => Some(Pixels { scale_px_per_m: s, origin_px: o }),
        (Some(s), Some(_)) => return Err(TrackFlagError::Scale(s)),
        (Some(_), None) => return Err(TrackFlagError::ScaleNeedsOrigin),
        (None, Some(_)) => return Err(TrackFlagError::OriginNeedsScale),
    };
    let d = Names::default();
    let names = Names {
        tip: a.tip.clone().unwrap_or(d.tip),
        tail: a.tail.clone().unwrap_or(d.tail),
        hand: a.hand.clone().unwrap_or(d.hand),
    };
    for (flag, n) in [("tip", &names.tip), ("tail", &names.tail), ("hand", &names.hand)] {
        if n.trim().is_empty() {
            return Err(TrackFlagError::EmptyName(flag));
        }
    }
    if let Some(t) = a.release_at
        && !t.is_finite()
    {
        return Err(TrackFlagError::ReleaseAt);
    }
    Ok(ReadOptions { names, pixels })
}

/// Reads the track file: C3D by its extension or its first bytes, else the CSV.
pub fn read(path: &Path, opts: &ReadOptions) -> Result<(Track, Vec<u8>), super::CliError> {
    let name = path.display().to_string();
    if let Some(problem) = crate::files::regular_file_problem(path) {
        return Err(crate::files::FileError::new(path, problem).into());
    }
    let unreadable = |error| TrackFileError::Unreadable { name: name.clone(), error };
    let size = crate::files::size(path).map_err(unreadable)?;
    if size > crate::files::MAX_TEXT_BYTES * 8 {
        return Err(TrackFileError::TooLarge(name).into());
    }
    let bytes = crate::files::read_bytes(path).map_err(unreadable)?;
    // A damaged file can make the C3D reader panic; the reader catches it and words it, and the panic's own
    // report is kept off the terminal meanwhile.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let track = track::read::from_bytes(&bytes, &name, opts);
    std::panic::set_hook(hook);
    let track = track.map_err(TrackFileError::Track)?;
    Ok((track, bytes))
}

/// `javelin track`.
pub fn run(a: TrackArgs) -> Result<(), super::CliError> {
    if a.throws_row && a.format == ReportFormat::Json {
        return Err(TrackFlagError::ThrowsRowJson.into());
    }
    let row = match (a.throws_row, a.distance) {
        (true, Some(d)) => Some(ThrowsRow::checked(a.athlete.as_deref(), a.date.as_deref(), d)?),
        _ => None,
    };
    let opts = options(&a)?;
    let model = catalog::find(&a.model)?;
    let (track, bytes) = read(&a.file, &opts)?;
    let fitted =
        track::fit(&track, track::Geometry::of(model.javelin()), a.release_at).map_err(TrackFileError::Track)?;
    let env = Environment::default();
    let flown = flight::simulate(&*model, &fitted.flight_release(), &env, &Settings::summary_only());
    let mut o = out();
    if let Some(row) = row {
        for n in &fitted.notes {
            eprintln!("note: {n}");
        }
        return write_or_fail(write!(o, "{}", row.file(&model, &fitted)));
    }
    match a.format {
        ReportFormat::Text => write_or_fail(write!(o, "{}", text(&track, &model, &fitted, &flown))),
        ReportFormat::Json => {
            let meta = Meta::new(&*model, &env, Some(fitted.flight_release())).with("window_s", track::WINDOW_S);
            let report = Report::of(&fitted, &flown);
            let mut v: Value = serde_json::from_str(&meta.json(&report))?;
            v["meta"]["input"] =
                serde_json::json!({"path": a.file.display().to_string(), "sha256": crate::sha256::hex(&bytes)});
            write_or_fail(writeln!(o, "{}", serde_json::to_string_pretty(&v).unwrap_or_default()))
        }
    }
}

/// The JSON of `javelin track` (docs/track.md).
#[derive(serde::Serialize)]
struct Report<'a> {
    release: &'a track::ReleaseValues,
    sd: &'a track::ReleaseValues,
    release_s: f64,
    release_from: track::ReleaseFrom,
    samples: usize,
    track_samples: usize,
    window_s: f64,
    residual_m: f64,
    accel_mps2: [f64; 2],
    notes: Vec<String>,
    simulated: Option<Simulated>,
}

/// The flight from the fitted release, still air.
#[derive(serde::Serialize)]
struct Simulated {
    range_m: f64,
    first_contact: &'static str,
}

impl<'a> Report<'a> {
    fn of(f: &'a Fitted, flown: &Result<flight::Flight, flight::FlightError>) -> Report<'a> {
        Report {
            release: &f.release,
            sd: &f.sd,
            release_s: f.release_s,
            release_from: f.release_from,
            samples: f.samples,
            track_samples: f.track_samples,
            window_s: f.window_s,
            residual_m: f.residual_m,
            accel_mps2: f.accel_mps2,
            notes: f.notes.iter().map(|n| n.to_string()).collect(),
            simulated: flown
                .as_ref()
                .ok()
                .map(|fl| Simulated { range_m: fl.summary.range_m, first_contact: fl.summary.first_contact.as_str() }),
        }
    }
}

fn text(track: &Track, model: &Model, f: &Fitted, flown: &Result<flight::Flight, flight::FlightError>) -> String {
    let (r, sd) = (&f.release, &f.sd);
    let mut t = String::new();
    t += &format!("track          {} ({}, {} samples)\n", track.file, track.kind, f.track_samples);
    t += &format!("javelin        {}\n", model.javelin().name);
    t += &format!("release at     {:.4} s ({})\n", f.release_s, f.release_from.as_str());
    t += &format!(
        "fit            {} samples over {:.3} s after release, residual {:.1} mm\n",
        f.samples,
        f.window_s,
        f.residual_m * 1e3
    );
    t += &format!("VK(0)          {:.2} +- {:.2} m/s\n", r.vk_mps, sd.vk_mps);
    t += &format!("psi(0)         {:.2} +- {:.2} deg\n", r.psi_deg, sd.psi_deg);
    t += &format!("alpha_K(0)     {:.2} +- {:.2} deg\n", r.alpha_k_deg, sd.alpha_k_deg);
    t += &format!("q(0)           {:.1} +- {:.1} deg/s\n", r.q_dps, sd.q_dps);
    t += &format!("z(0)           {:.3} +- {:.3} m\n", r.z_m, sd.z_m);
    match flown {
        Ok(fl) => {
            t += &format!(
                "flown          {:.2} m, {} first (this release, still air)\n",
                fl.summary.range_m,
                fl.summary.first_contact.as_str()
            )
        }
        Err(e) => t += &format!("flown          not flown: {e}\n"),
    }
    for n in &f.notes {
        t += &format!("note           {n}\n");
    }
    t += &format!(
        "fly it         javelin fly --model {} --fixed-speed --speed {:.2} --angle {:.2} --attack {:.2} \
         --pitch-rate {:.1} --height {:.3}\n",
        model.source().key(),
        r.vk_mps,
        r.psi_deg,
        r.alpha_k_deg,
        r.q_dps,
        r.z_m
    );
    t
}

/// `--throws-row`: the athlete, date and distance of the throw, checked.
struct ThrowsRow {
    athlete: String,
    date: String,
    distance_m: f64,
}

impl ThrowsRow {
    fn checked(athlete: Option<&str>, date: Option<&str>, distance_m: f64) -> Result<ThrowsRow, TrackFlagError> {
        let athlete = athlete.unwrap_or("athlete").trim().to_string();
        if athlete.is_empty() || athlete.chars().count() > 200 || athlete.chars().any(char::is_control) {
            return Err(TrackFlagError::Athlete);
        }
        let date = date.unwrap_or("").trim().to_string();
        let ok_date = date.is_empty()
            || (date.len() == 10
                && date.char_indices().all(|(i, c)| if i == 4 || i == 7 { c == '-' } else { c.is_ascii_digit() }));
        if !ok_date {
            return Err(TrackFlagError::Date(date));
        }
        if !(distance_m.is_finite() && (0.0..=200.0).contains(&distance_m)) {
            return Err(TrackFlagError::Distance(distance_m));
        }
        Ok(ThrowsRow { athlete, date, distance_m })
    }

    /// The throws file: its header and this throw (docs/throws.md), the speed as the measured VK(0).
    fn file(&self, model: &Model, f: &Fitted) -> String {
        let cell = |s: &str| {
            if s.contains([',', '"']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
        };
        let r = &f.release;
        format!(
            "athlete,date,javelin,release_speed_mps,angle_deg,attack_deg,pitch_rate_dps,height_m,distance_m\n\
             {},{},{},{:.3},{:.3},{:.3},{:.2},{:.4},{}\n",
            cell(&self.athlete),
            self.date,
            cell(&model.source().key()),
            r.vk_mps,
            r.psi_deg,
            r.alpha_k_deg,
            r.q_dps,
            r.z_m,
            self.distance_m
        )
    }
}
