//! The `javelin` binary: the window (feature `gui`) when run alone, subcommands for scripts and tests. The
//! command line and the window live in the library (crate-private); this is their entry.

fn main() -> std::process::ExitCode {
    javelin::run_binary()
}
