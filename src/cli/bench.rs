//! `crumble bench`: the speed and memory benchmark of a model, printed as Markdown (and
//! written to `--out`).

use super::write_out;
use clap::ValueEnum;
use crumble::io::output::print_out;
use std::path::PathBuf;

/// Speed and memory benchmark of a model; prints a Markdown report.
#[derive(clap::Args)]
pub struct Args {
    #[arg(value_enum)]
    model: BenchModel,
    /// Small sizes only (a minute), for a smoke test of the benchmark itself.
    #[arg(long)]
    quick: bool,
    /// Also write the report to this file (atomically).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Replace an --out file that crumble did not write (never a file of an output
    /// directory such as a run directory's).
    #[arg(long)]
    force: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum BenchModel {
    OffLattice,
    Lattice,
    /// The kinematic rule by closed forms and by parry2d-f64, on the same fragments.
    KinematicParry,
    /// `crumble run` of a tiny scene, short and long: a generation's cost stays flat.
    RunTables,
    /// Rigid-body dynamics (needs `--features dynamics`): where its steps and time go, in
    /// the plain method and with each speed-up, against the kinematic rule on the same
    /// fragments; and how often whole runs' rests are static equilibria.
    Dynamics,
    /// The speculative parallel settling of `Dynamics(parallel: true)` (needs `--features
    /// dynamics`): its wall and CPU time on one and two threads, the speculations kept and
    /// rejected, and the packings against the one-thread run's.
    DynamicsParallel,
    /// Whole-run statistics of the dynamics (solid fraction, fragment mass, height, capped
    /// and overlapping shares, over seeds) against each of its numerical settings (needs
    /// `--features dynamics`).
    DynamicsConvergence,
    /// Rigid-body dynamics in batches (`Dynamics(batch: K)`, needs `--features dynamics`):
    /// cost per body-step against bodies per world, and whole runs of a wide system
    /// against the kinematic rule.
    DynamicsBatch,
    /// The speculative parallel settling of every method: one thread against two at 10^6
    /// discs, and the kept share and the speed-up on a free core per lane for 1 … 16 lanes.
    Parallel,
}

pub fn run(args: Args) -> Result<(), String> {
    let quick = args.quick;
    crumble::io::ownership::set_force(args.force);
    let report = match args.model {
        BenchModel::OffLattice => crumble::studies::bench_offlattice::offlattice(quick),
        BenchModel::Lattice => crumble::studies::bench_lattice::bench(quick),
        BenchModel::KinematicParry => {
            crumble::studies::bench_kinematic_parry::kinematic_parry(quick)
        }
        BenchModel::RunTables => crumble::studies::bench_run_tables::bench(quick),
        BenchModel::Dynamics => crumble::studies::bench_dynamics::bench(quick),
        BenchModel::DynamicsParallel => crumble::studies::bench_dynamics_parallel::bench(quick),
        BenchModel::DynamicsConvergence => crumble::studies::dynamics_convergence::bench(quick),
        BenchModel::DynamicsBatch => crumble::studies::bench_dynamics_batch::bench(quick),
        BenchModel::Parallel => crumble::studies::bench_parallel::bench(quick),
    };
    print_out(&report);
    write_out(args.out, &report)
}
