//! The command line: `fly`, `optimise`, `map`, `models`, `help`, `shot`, `script`. Text, JSON and CSV
//! output for scripts and tests. Errors go to stderr with a non-zero exit, never a panic.
//!
//! A module a job: `args` (what clap reads), `parse` (the value parsers), `release` (the shared release and air
//! flags checked), `out` (the output files checked, reports, stdout), `error` (`CliError` and the exit codes),
//! `shot` (`shot` and `script`), and one module a command family (`flights`, `models`, `spread`, `evaluate`,
//! `design`, `throws`, `track`); `meta` is the `meta` object of every JSON output. Here: [`main`], what the
//! binary runs (the window when no subcommand is given), and [`run`], a subcommand.

use crate::optimise::OptimiseOptions;
use clap::Parser;
use std::process::ExitCode;

pub use args::*;
pub use error::{CliError, UsageError};
pub use out::*;
pub use parse::*;

mod args;
mod design;
pub mod error;
mod evaluate;
mod flights;
mod meta;
mod models;
mod out;
mod parse;
mod release;
mod shot;
mod spread;
mod throws;
mod track;

/// Runs a subcommand; `Err` is the error for stderr and the exit code.
pub fn run(command: Command) -> Result<(), CliError> {
    match command {
        Command::Fly(a) => Ok(flights::fly(&a.release, a.format)?),
        Command::Optimise(a) => {
            a.release.no_dt("optimise")?;
            let opts = OptimiseOptions {
                hold: a.hold.iter().map(|h| flights::held_var(*h)).collect(),
                valid_only: a.valid_only,
                max_flights: a.max_flights as usize,
            };
            if a.robust {
                let sd = if a.sd.is_empty() {
                    crate::spread::DEFAULT_SD
                } else {
                    spread::sds(&a.sd, None, None, &a.release.model)?.0
                };
                let objective = match a.objective {
                    ObjectiveArg::Score => crate::spread::Objective::Score,
                    ObjectiveArg::P10 => crate::spread::Objective::P10,
                };
                return spread::robust(
                    &a.release,
                    &opts,
                    crate::spread::Draws { sd: &sd, n: a.n, seed: a.seed },
                    objective,
                    a.format,
                );
            }
            Ok(flights::optimise_cmd(&a.release, &opts, a.format)?)
        }
        Command::Evaluate(a) => evaluate::run(a),
        Command::Design(a) => Ok(design::run(a)?),
        Command::Spread(a) => spread::run(a),
        Command::Map(a) => {
            a.release.no_dt("map")?;
            let overwrite = if a.force { crate::files::Overwrite::Allowed } else { crate::files::Overwrite::Never };
            Ok(flights::map_cmd(a.x, a.y, &a.release, a.optimise_pitch_rate, a.out.map(|p| (p, overwrite)))?)
        }
        Command::Models { action } => Ok(models::models(action)?),
        Command::Throws(a) => Ok(throws::run(a)?),
        Command::Track(a) => Ok(track::run(a)?),
        Command::Help(HelpArgs { topic: Some(HelpTopic::Columns) }) => Ok(models::columns()?),
        Command::Help(HelpArgs { topic: Some(HelpTopic::Var(v)) }) => Ok(models::help(Some(v))?),
        Command::Help(HelpArgs { topic: None }) => Ok(models::help(None)?),
        Command::Shot(a) => shot::shot(a),
        Command::Script(a) => shot::script(a),
    }
}

/// The binary: the command line read, the model folder checked, then a subcommand run or the window opened
/// (feature `gui`); an error goes to stderr with its exit code.
pub(crate) fn main() -> ExitCode {
    let mut args = Cli::parse();
    crate::batch::init_thread_pool();
    if let Some(dir) = &args.models_dir {
        crate::catalog::set_model_dirs(vec![dir.clone()]);
    }
    // A model folder named on purpose that is not one is said, not taken as a folder without models.
    if let Some((by, dir, why)) = crate::catalog::chosen_dir_problem() {
        let who = match by {
            crate::catalog::ChosenBy::Setting => "--models-dir",
            crate::catalog::ChosenBy::Environment => "JAVELIN_MODELS_DIR",
        };
        let words = format!("{who} {}: {why}; expected a folder of model files", dir.display());
        eprintln!("javelin: {}", crate::catalog::one_line(&words));
        return ExitCode::FAILURE;
    }
    let window_only = [
        ("--frame-log", args.frame_log.is_some()),
        ("--replay", args.replay.is_some()),
        ("--replay-out", args.replay_out.is_some()),
        ("--replay-threads", args.replay_threads),
        ("--replay-size", args.replay_size.is_some()),
    ];
    let result = match (args.command.take(), window_only.iter().find(|(_, given)| *given)) {
        // Flags that do not apply to what was asked are refused, not ignored (docs/bad-input.md).
        (Some(_), Some((flag, _))) => Err(UsageError::WindowOnly(flag).into()),
        (Some(command), None) => run(command),
        (None, _) if args.replay_size.is_some() && args.replay.is_none() => {
            Err(UsageError::ReplaySizeWithoutReplay.into())
        }
        (None, _) => open_window(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // Messages quote names and paths from files: control characters are escaped, never printed raw.
            eprintln!("javelin: {}", crate::text::printable(&e.to_string()));
            ExitCode::from(e.exit_code())
        }
    }
}

#[cfg(not(feature = "gui"))]
fn open_window(_args: &Cli) -> Result<(), CliError> {
    Err(CliError::NoWindow)
}

#[cfg(feature = "gui")]
fn open_window(args: &Cli) -> Result<(), CliError> {
    crate::window::run(crate::window::Options {
        frame_log: args.frame_log.clone(),
        replay: args.replay.clone(),
        replay_out: args.replay_out.clone(),
        replay_threads: args.replay_threads,
        replay_size: args.replay_size,
    })
    .map_err(CliError::Window)
}
