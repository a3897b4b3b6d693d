//! `crumble speed-accuracy`: the speed-accuracy chart of the settling methods and the
//! emergent comparison of kinematic and dynamics runs.

use std::path::PathBuf;

/// The speed-accuracy chart of the settling methods and the emergent comparison of
/// kinematic and dynamics runs: writes speed_accuracy.{csv,svg,png,md} and
/// emergent_dynamics.md into OUT (needs `--features dynamics`).
#[derive(clap::Args)]
pub struct Args {
    #[arg(long, default_value = "results")]
    out: PathBuf,
    /// Smaller scenes (a smoke test of the command itself).
    #[arg(long)]
    quick: bool,
    #[arg(long)]
    quiet: bool,
    /// Replace files in OUT that crumble did not write.
    #[arg(long)]
    force: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    crumble::io::ownership::set_force(args.force);
    crumble::studies::speed_accuracy::run(&args.out, args.quick, args.quiet)
}
