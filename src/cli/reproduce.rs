//! `crumble reproduce`: both sweeps of a profile (quick or the paper's sizes), then the
//! analysis.

use super::{default_jobs, install_signals};
use clap::ValueEnum;
use crumble::studies::reproduce::sweep::Shard;
use std::path::PathBuf;

/// Both sweeps of a profile (quick: minutes; paper: the paper's sizes), then the analysis.
#[derive(clap::Args)]
pub struct Args {
    #[arg(value_enum, default_value = "quick")]
    profile: Profile,
    #[arg(long)]
    out: PathBuf,
    #[arg(long)]
    jobs: Option<usize>,
    #[arg(long, value_name = "K/M")]
    shard: Option<Shard>,
    #[arg(long)]
    quiet: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum Profile {
    Quick,
    Paper,
}

pub fn run(args: Args) -> Result<(), String> {
    install_signals()?;
    crumble::studies::reproduce::reproduce(
        match args.profile {
            Profile::Quick => "quick",
            Profile::Paper => "paper",
        },
        &args.out,
        default_jobs(args.jobs)?,
        args.shard.unwrap_or(Shard::ALL),
        args.quiet,
    )
}
