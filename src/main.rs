//! The `crumble` binary: parse the command line, run its command (`src/cli/`, one file per
//! subcommand) and exit with its status.

mod cli;

use clap::Parser;
use crumble::io::output::say;
use std::process::ExitCode;

fn main() -> ExitCode {
    // Every argument must be UTF-8 (file names included): the scene, the run directory's
    // records and the messages all hold text, and a path crumble cannot write back as it
    // was given cannot be resumed or named. Refused with exit 1 naming the argument,
    // before clap (whose refusal is a usage error, exit 2) or anything else sees it.
    if let Some((k, a)) = std::env::args_os()
        .enumerate()
        .skip(1)
        .find(|(_, a)| a.to_str().is_none())
    {
        say(&format!(
            "crumble: argument {k} (`{}`) is not UTF-8: crumble takes UTF-8 arguments only, file names included; rename the file or pass another path",
            a.to_string_lossy()
        ));
        return ExitCode::FAILURE;
    }
    match cli::dispatch(cli::Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            say(&format!("crumble: {e}"));
            // A command stopped by a signal exits as the shell expects (128 + its number),
            // whichever layer turned the stop into an error.
            match crumble::run::signals::interrupted() {
                Some(sig) => ExitCode::from(crumble::run::signals::exit_code(sig)),
                None => ExitCode::FAILURE,
            }
        }
    }
}
