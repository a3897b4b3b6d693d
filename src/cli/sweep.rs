//! `crumble sweep`: run a sweep file (a base scene over mesh sizes and seeds) into a
//! directory tree, skipping finished runs; optionally one shard of it.

use super::{default_jobs, install_signals};
use crumble::studies::reproduce::sweep::{run_sweep, Shard, SweepFile};
use std::path::PathBuf;

/// Run a sweep file (a base scene over mesh sizes and seeds) into DIR/<model>/mesh_<l>/seed_<s>/;
/// finished runs (summary.json written) are skipped, unfinished ones redone.
#[derive(clap::Args)]
pub struct Args {
    sweep: PathBuf,
    #[arg(long)]
    out: PathBuf,
    /// Runs at once (default: the number of cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only the K-th of M disjoint slices of the runs (0 <= K < M), e.g. for a job array.
    #[arg(long, value_name = "K/M")]
    shard: Option<Shard>,
    #[arg(long)]
    quiet: bool,
    /// Write into an output directory that holds files crumble did not write: they are
    /// kept, never replaced or removed (crumble replaces and removes only what its
    /// manifest lists).
    #[arg(long)]
    force: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    let Args {
        sweep,
        out,
        jobs,
        shard,
        quiet,
        force,
    } = args;
    crumble::io::ownership::set_force(force);
    // The sweep file is an input: never among what the sweep overwrites.
    crumble::io::ownership::register_input(&sweep);
    // Runs of a sweep stop at a generation's end on SIGINT/SIGTERM, leaving a
    // checkpoint that the next sweep continues from.
    install_signals()?;
    let text = crumble::io::input::read_text(&sweep, "sweep file")?;
    let s = SweepFile::from_ron(&text).map_err(|e| format!("{}: {e}", sweep.display()))?;
    let r = run_sweep(
        &s,
        &text,
        &out,
        default_jobs(jobs)?,
        shard.unwrap_or(Shard::ALL),
        quiet,
    )?;
    if !quiet {
        eprintln!(
            "sweep: {} runs done, {} skipped as finished; directory {}",
            r.ran.len(),
            r.skipped.len(),
            out.display()
        );
    }
    Ok(())
}
