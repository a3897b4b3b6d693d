//! The `crumble` binary: parse the command line, run its command (`src/cli/`, one file per
//! subcommand) and exit with its status.

mod cli;

use clap::Parser;
use crumble::io::output::say;
use std::process::ExitCode;

fn main() -> ExitCode {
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
