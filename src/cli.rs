//! The command line: `fly`, `optimise`, `map`, `models`, `help`, `shot`, `script`. Text, JSON and CSV
//! output for scripts and tests. Errors go to stderr with a non-zero exit, never a panic.
//!
//! A module a job: `args` (what clap reads), `parse` (the value parsers), `release` (the shared release and air
//! flags checked), `out` (the output files checked, reports, stdout), `error` (`CliError` and the exit codes),
//! `shot` (`shot` and `script`), and one module a command family (`flights`, `models`, `spread`, `evaluate`,
//! `design`, `throws`, `track`); `meta` is the `meta` object of every JSON output. Here: [`run`].

use javelin::optimise::OptimiseOptions;

pub use args::*;
pub use error::CliError;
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
                    javelin::spread::DEFAULT_SD
                } else {
                    spread::sds(&a.sd, None, None, &a.release.model)?.0
                };
                let objective = match a.objective {
                    ObjectiveArg::Score => javelin::spread::Objective::Score,
                    ObjectiveArg::P10 => javelin::spread::Objective::P10,
                };
                return spread::robust(
                    &a.release,
                    &opts,
                    javelin::spread::Draws { sd: &sd, n: a.n, seed: a.seed },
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
            let overwrite = if a.force { javelin::files::Overwrite::Allowed } else { javelin::files::Overwrite::Never };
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
