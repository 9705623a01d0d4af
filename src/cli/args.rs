//! The command line's arguments as clap reads them: the program's flags (`Cli`), one `#[derive(Args)]` struct
//! per command, the output formats and the values the flags choose among. Typed by the value parsers of
//! `parse`; checked by each command's module.

use super::parse::{parse_axis, parse_topic, parse_var, parse_whole, parse_window_size};
use super::{design, evaluate, spread, throws, track};
use crate::catalog;
use crate::inputs::Var;
use crate::optimise::Axis;
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// Javelin flight simulator. Without a subcommand it opens the window.
#[derive(Parser, Debug)]
#[command(
    name = "javelin",
    version,
    about,
    disable_help_subcommand = true,
    after_help = "Exit codes: 0 done; 1 bad input or a file (a value outside its range, a model, throws, script or \
        settings file with a problem, a file that cannot be read or written); 2 usage (an unknown command or flag, a \
        value of the wrong form, flags that do not go together or do not apply)."
)]
pub struct Cli {
    /// What to do (none: open the window).
    #[command(subcommand)]
    pub command: Option<Command>,
    /// The user model folder: replaces ./models and the user data directory, for the window, `shot` and
    /// `script` alike (or set JAVELIN_MODELS_DIR).
    #[arg(long, global = true)]
    pub models_dir: Option<PathBuf>,
    /// Window only: write one line per frame (frame time) to this file.
    #[arg(long, global = true, hide = true)]
    pub frame_log: Option<PathBuf>,
    /// Window only: replay this keystroke script through the real event path.
    #[arg(long, hide = true)]
    pub replay: Option<PathBuf>,
    /// Window only: where `dump NAME` of a replayed script writes the window's read-back PNGs.
    #[arg(long, hide = true)]
    pub replay_out: Option<PathBuf>,
    /// Window only: run the optimiser and maps of a replay on worker threads, as interactive use does
    /// (for frame-time logs; the screens then depend on thread timing).
    #[arg(long, hide = true)]
    pub replay_threads: bool,
    /// Window only: the replay's window size, WxH (default 1280x1024, twice the frame; other sizes show
    /// the frame scaled sharp-bilinear, as a window of any size does).
    #[arg(long, hide = true, value_parser = parse_window_size)]
    pub replay_size: Option<(u32, u32)>,
}

/// The subcommands. Each parses into its own raw arguments (`XxxArgs`, typed by clap's value parsers), which
/// its module checks into the values it runs on; every numeric flag takes negative numbers (a value out of
/// range is then refused with its limits, not read as an unknown flag).
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Fly one release and print the summary (text, JSON) or every sample (CSV).
    #[command(allow_negative_numbers = true)]
    Fly(FlyArgs),
    /// Find the release angle, attack angle and pitch rate that throw furthest for this thrower.
    #[command(alias = "optimize", allow_negative_numbers = true)]
    Optimise(OptimiseArgs),
    /// The spread of range when the release scatters: statistics, P(valid), the expected score.
    #[command(allow_negative_numbers = true)]
    Spread(spread::SpreadArgs),
    /// A prototype against a reference javelin, thrower by thrower: optima, gain, landing angle, attack
    /// margins, score and P(valid), and the rules.
    #[command(allow_negative_numbers = true)]
    Evaluate(evaluate::EvaluateArgs),
    /// A javelin from its profile (outline and mass): mass properties, the table computed from the shape,
    /// its key numbers, the optima and the rules; --write-table writes the table as a model file.
    Design(design::DesignArgs),
    /// Range over a grid of two release variables, e.g. `--x angle:20:50:31 --y attack:-10:20:31`.
    #[command(allow_negative_numbers = true)]
    Map(MapArgs),
    /// List, show or check javelin models.
    Models {
        #[command(subcommand)]
        action: ModelsAction,
    },
    /// Render one screen to PNG without a window.
    ///
    /// Screens: title, input, help, presets, flight, result, optimise, graph, map, isometric, compare, caution,
    /// throws (with --throws FILE), spread, evaluate (the chosen --model against the next bundled one).
    /// Graphs (--graph): forces, pitch-rate, speed, angles, height, coefficients, or any:COLUMN[:x] (e.g. any:alpha:x).
    #[command(allow_negative_numbers = true)]
    Shot(ShotArgs),
    /// Drive the whole program headless with a keystroke script (key, type, wait, dump) on a virtual clock.
    Script(ScriptArgs),
    /// Measured throws (CSV) flown and compared: by throw, by athlete (VN, spread, optimum), by javelin
    /// (residuals, and the fit of lift_factor and drag_factor). See docs/throws.md.
    #[command(allow_negative_numbers = true)]
    Throws(throws::ThrowsArgs),
    /// The release from a tracked flight (a CSV of tracked points, or a C3D motion-capture file): VK(0),
    /// psi(0), alpha_K(0), q(0) and z(0) with their standard errors. See docs/track.md.
    #[command(allow_negative_numbers = true)]
    Track(track::TrackArgs),
    /// Print the HELP for one input, or for all of them and the sets of realistic inputs.
    Help(HelpArgs),
}

/// `javelin fly`.
#[derive(Args, Debug)]
pub struct FlyArgs {
    #[command(flatten)]
    pub release: ReleaseArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// `javelin optimise`.
#[derive(Args, Debug)]
pub struct OptimiseArgs {
    #[command(flatten)]
    pub release: ReleaseArgs,
    /// Hold a variable at its input value (repeatable).
    #[arg(long, value_enum)]
    pub hold: Vec<Held>,
    /// Accept only tip-first (valid) landings.
    #[arg(long)]
    pub valid_only: bool,
    /// Flight budget of the search (10 to 100000).
    #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u32).range(10..=100_000))]
    pub max_flights: u32,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
    /// Also find the robust optimum: the release that does best under the scatter of --sd.
    #[arg(long)]
    pub robust: bool,
    /// With --robust: a standard deviation, VAR=SD (repeatable; default the variability of the bench
    /// (docs/bench.md): speed=0.3 angle=2 attack=3 pitch-rate=5).
    #[arg(long, requires = "robust", value_parser = spread::parse_sd)]
    pub sd: Vec<(Var, f64)>,
    /// With --robust: draws per candidate (common random numbers).
    #[arg(long, default_value_t = 2000, requires = "robust", value_parser = parse_whole::<usize>)]
    pub n: usize,
    /// With --robust: the seed of the draws.
    #[arg(long, default_value_t = 1, requires = "robust", value_parser = parse_whole::<u64>)]
    pub seed: u64,
    /// With --robust: what to maximise.
    #[arg(long, value_enum, default_value_t = ObjectiveArg::Score, requires = "robust")]
    pub objective: ObjectiveArg,
}

/// `javelin map`.
#[derive(Args, Debug)]
pub struct MapArgs {
    /// Columns: VAR:FROM:TO:N with VAR one of speed, angle, attack, pitch-rate, height, wind.
    #[arg(long, allow_hyphen_values = true, value_parser = parse_axis)]
    pub x: Axis,
    /// Rows: VAR:FROM:TO:N.
    #[arg(long, allow_hyphen_values = true, value_parser = parse_axis)]
    pub y: Axis,
    #[command(flatten)]
    pub release: ReleaseArgs,
    /// Optimise q(0) at every grid point.
    #[arg(long)]
    pub optimise_pitch_rate: bool,
    /// Write the map to FILE.csv or FILE.json (default: CSV on stdout); other extensions are refused.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite --out when it exists.
    #[arg(long)]
    pub force: bool,
}

/// `javelin shot`.
#[derive(Args, Debug)]
pub struct ShotArgs {
    /// The screen.
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(crate::headless::SHOT_SCREENS))]
    pub screen: String,
    #[command(flatten)]
    pub release: ReleaseArgs,
    /// Flight screen: the time of the flight to show, 0 s or more (default, and past it: the landing).
    #[arg(long)]
    pub time: Option<f64>,
    /// Graph screen: which graph.
    #[arg(long)]
    pub graph: Option<String>,
    /// Input, help and caution screens: the variable (speed, angle, attack, pitch-rate, height, wind).
    #[arg(long, value_parser = parse_var)]
    pub var: Option<Var>,
    /// Throws screen: the throws file.
    #[arg(long)]
    pub throws: Option<String>,
    /// Black and white, as a printer would (white paper, black ink, dithered greys).
    #[arg(long)]
    pub bw: bool,
    /// Which phase of the flashing colours (0 or 1).
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u8).range(0..=1))]
    pub flash_phase: u8,
    /// Pixels per screen pixel (1 to 4).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=4))]
    pub scale: u8,
    /// The PNG to write (a new file, or with --force over one).
    #[arg(long)]
    pub out: PathBuf,
    /// Overwrite --out when it exists.
    #[arg(long)]
    pub force: bool,
    /// Also write the texts drawn (string, box, ink and paper in RGB) to this new JSON file.
    #[arg(long)]
    pub texts: Option<PathBuf>,
}

/// `javelin script`.
#[derive(Args, Debug)]
pub struct ScriptArgs {
    /// The script file.
    pub file: PathBuf,
    /// Where `dump NAME` writes NAME.png (and the program's own dumps go to DIR/dumps).
    #[arg(long)]
    pub out_dir: PathBuf,
    /// Add this javelin (name or path) to the list and select it.
    #[arg(long)]
    pub model: Option<String>,
}

/// `javelin help`.
#[derive(Args, Debug)]
pub struct HelpArgs {
    /// One of speed, angle, attack, pitch-rate, height, wind; or `columns` (the columns of `fly --format csv`).
    #[arg(value_parser = parse_topic)]
    pub topic: Option<HelpTopic>,
}

/// What `javelin help` explains.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HelpTopic {
    /// One release input.
    Var(Var),
    /// The columns of `fly --format csv`.
    Columns,
}

/// `javelin models ...`
#[derive(Subcommand, Debug)]
pub enum ModelsAction {
    /// Every model that can be found: bundled, then ./models and the user data directory.
    List,
    /// One model's javelin, reference values and tables.
    Show {
        /// A name from `models list`, or a path.
        name: String,
        /// Output format.
        #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
        format: ReportFormat,
    },
    /// Check model files (TOML or plugin libraries): exit 0 when all are valid, 1 with the errors when not.
    Check {
        /// Files to check.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
}

/// Output formats.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// A readable summary.
    Text,
    /// One JSON object.
    Json,
    /// The samples, one row per step.
    Csv,
}

/// Output formats of a report (no per-sample CSV).
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReportFormat {
    /// A readable report.
    Text,
    /// One JSON object.
    Json,
}

/// Output formats of a report that has a table (CSV: its rows).
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableFormat {
    /// A readable report.
    Text,
    /// One JSON object.
    Json,
    /// The table, one row per item.
    Csv,
}

/// What a robust optimisation maximises.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObjectiveArg {
    /// The expected score (a foul scores 0).
    Score,
    /// The 10th percentile of the score.
    P10,
}

/// Variables the optimiser can hold.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Held {
    /// psi(0)
    Angle,
    /// alpha_K(0)
    Attack,
    /// q(0)
    PitchRate,
}

/// The release and the air, as flags shared by every command that flies.
#[derive(Args, Debug, Clone)]
pub struct ReleaseArgs {
    /// Javelin: a name from `javelin models list`, a TOML file or a plugin library.
    #[arg(long, default_value = catalog::DEFAULT_MODEL)]
    pub model: String,
    /// Nominal speed VN in m/s (the release speed itself with --fixed-speed).
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    pub speed: f64,
    /// Release angle psi(0) in deg.
    #[arg(long, default_value_t = 35.0, allow_negative_numbers = true)]
    pub angle: f64,
    /// Attack angle alpha_K(0) in deg.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub attack: f64,
    /// Pitch rate q(0) in deg/s, nose-up positive.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub pitch_rate: f64,
    /// Release height z(0) of the CG in m.
    #[arg(long, default_value_t = 1.8, allow_negative_numbers = true)]
    pub height: f64,
    /// Wind at 1 m in m/s, tailwind positive.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub wind: f64,
    /// Air density in kg/m^3 (default 1.20; or give --temperature, --pressure, --altitude).
    #[arg(long, allow_negative_numbers = true, conflicts_with_all = ["temperature", "pressure", "altitude"])]
    pub rho: Option<f64>,
    /// Air temperature in deg C (with --pressure and --altitude instead of --rho; default 20).
    #[arg(long, allow_negative_numbers = true)]
    pub temperature: Option<f64>,
    /// Sea-level pressure in hPa (default 1013.25).
    #[arg(long, allow_negative_numbers = true)]
    pub pressure: Option<f64>,
    /// Altitude of the field in m (default 0).
    #[arg(long, allow_negative_numbers = true)]
    pub altitude: Option<f64>,
    /// Wind profile exponent: W(z) = W(1 m) z^a (default: uniform wind).
    #[arg(long, allow_negative_numbers = true)]
    pub wind_exponent: Option<f64>,
    /// Take --speed as the release speed VK(0): the speed/angle relation off.
    #[arg(long)]
    pub fixed_speed: bool,
    /// RK4 step in s, 0.0001 to 0.2 (default 0.05); `fly` only.
    #[arg(long, allow_negative_numbers = true)]
    pub dt: Option<f64>,
}
