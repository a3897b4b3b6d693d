//! `crumble-bench`: the speed and memory benchmarks of crumble, each printed as Markdown
//! (and written to `--out`), apart from the library so that what exists only to be
//! measured is neither compiled into crumble nor shipped in its Python wheel (as rapier's
//! `benchmarks2d`). Every report carries the stamp of the library it measured: commit,
//! machine, load.
//!
//!   cargo run --release -p crumble-bench -- off-lattice --out results/offlattice_bench.md

mod dynamics;
mod dynamics_batch;
mod dynamics_convergence;
mod dynamics_parallel;
mod kinematic_parry;
mod lattice;
mod offlattice;
mod parallel;
mod report;
mod reproduce;
mod run_tables;

use clap::{Parser, ValueEnum};
use crumble::io::output::print_out;
use std::path::PathBuf;
use std::process::ExitCode;

/// Speed and memory benchmark of a model; prints a Markdown report.
#[derive(Parser)]
#[command(name = "crumble-bench", version)]
struct Args {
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
    /// dynamics-convergence only: run just the families whose name starts with this
    /// (e.g. "CCD"), each against its own reference, into a report of their own.
    #[arg(long)]
    family: Option<String>,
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
    /// `crumble reproduce quick` as a whole, on one thread and on every core.
    Reproduce,
}

/// The report of the chosen benchmark.
fn report(model: BenchModel, quick: bool, family: Option<&str>) -> String {
    match model {
        BenchModel::OffLattice => offlattice::offlattice(quick),
        BenchModel::Lattice => lattice::bench(quick),
        BenchModel::KinematicParry => kinematic_parry::kinematic_parry(quick),
        BenchModel::RunTables => run_tables::bench(quick),
        BenchModel::Dynamics => dynamics::bench(quick),
        BenchModel::DynamicsParallel => dynamics_parallel::bench(quick),
        BenchModel::DynamicsConvergence => dynamics_convergence::bench(quick, family),
        BenchModel::DynamicsBatch => dynamics_batch::bench(quick),
        BenchModel::Parallel => parallel::bench(quick),
        BenchModel::Reproduce => reproduce::bench(quick),
    }
}

fn main() -> ExitCode {
    // A profile of the `reproduce` benchmark, run in a process of its own.
    if let Ok(spec) = std::env::var(reproduce::CHILD) {
        crumble::io::ownership::set_command("bench");
        return match reproduce::child(&spec) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("crumble-bench: {e}");
                ExitCode::FAILURE
            }
        };
    }
    let args = Args::parse();
    // The name the manifests record as the writer of an --out file.
    crumble::io::ownership::set_command("bench");
    crumble::io::ownership::set_force(args.force);
    if args.family.is_some() && !matches!(args.model, BenchModel::DynamicsConvergence) {
        eprintln!("crumble-bench: --family is an option of dynamics-convergence only");
        return ExitCode::FAILURE;
    }
    let report = report(args.model, args.quick, args.family.as_deref());
    print_out(&report);
    if let Some(out) = args.out {
        if let Err(e) = crumble::io::output::write_file_out(&out, report.as_bytes()) {
            eprintln!("crumble-bench: {e}");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
