//! `crumble reproduce`: both sweeps of a profile (quick or the paper's sizes), then the
//! analysis.

use super::{default_jobs, install_signals};
use clap::ValueEnum;
use crumble::studies::reproduce::sweep::Shard;
use std::path::PathBuf;

/// Both sweeps of a profile (quick: minutes; paper: the paper's sizes), then the analysis.
#[derive(clap::Args)]
pub struct Args {
    /// Which sizes: the quick profile (minutes on 2 cores) or the paper's (hours).
    #[arg(value_enum, default_value = "quick")]
    profile: Profile,
    /// The directory of both sweeps (OUT/offlattice, OUT/lattice) and the analysis
    /// (OUT/REPORT.md, analysis.json, tables/, plots/). Finished runs in it are skipped,
    /// interrupted ones resumed from their checkpoints.
    #[arg(long)]
    out: PathBuf,
    /// Runs at once (default: the number of cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only slice K of M of each sweep's runs (0 <= K < M), e.g. one task of a job
    /// array; the analysis is then left out: `crumble analyse OUT` once every slice is done.
    #[arg(long, value_name = "K/M")]
    shard: Option<Shard>,
    /// No progress on stderr (errors are still reported).
    #[arg(long)]
    quiet: bool,
    /// Write into an output directory that holds files crumble did not write: they are
    /// kept, never replaced or removed (crumble replaces and removes only what its
    /// manifest lists).
    #[arg(long)]
    force: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum Profile {
    /// scenes/reproduce_offlattice_quick.ron and scenes/reproduce_lattice_quick.ron.
    Quick,
    /// scenes/reproduce_offlattice_paper.ron and scenes/reproduce_lattice_paper.ron.
    Paper,
}

pub fn run(args: Args) -> Result<(), String> {
    install_signals()?;
    crumble::io::ownership::set_force(args.force);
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
