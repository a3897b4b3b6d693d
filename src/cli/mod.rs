//! The `crumble` command line: the parser, the dispatch to one module per subcommand (its
//! arguments and its `run`), and the steps several commands share.

use clap::{Parser, Subcommand};
use crumble::scene::Scene;
use std::path::{Path, PathBuf};

mod analyse;
mod check;
mod compare;
mod figure;
mod local_slopes;
mod report_run;
mod reproduce;
mod rule_variants;
mod run;
mod side_by_side;
mod speed_accuracy;
mod structure;
mod sweep;

#[derive(Parser)]
#[command(
    name = "crumble",
    version,
    about = "Cohesive powders under repeated fragmentation and reagglomeration"
)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

/// The subcommands, in the order of `crumble --help`; each one's help text is the doc
/// comment of its `Args`.
#[derive(Subcommand)]
enum Command {
    Run(run::Args),
    Check(check::Args),
    RuleVariants(rule_variants::Args),
    Structure(structure::Args),
    Compare(compare::Args),
    SpeedAccuracy(speed_accuracy::Args),
    Sweep(sweep::Args),
    Analyse(analyse::Args),
    SideBySide(side_by_side::Args),
    LocalSlopes(local_slopes::Args),
    ReportRun(report_run::Args),
    Figure(figure::Args),
    Reproduce(reproduce::Args),
}

/// Run the command named on the command line (`crumble run` with its defaults when none is).
pub fn dispatch(cli: Cli) -> Result<(), String> {
    let command = cli
        .command
        .unwrap_or_else(|| Command::Run(run::Args::default()));
    // The name the manifests record as the writer of each output.
    crumble::io::ownership::set_command(match &command {
        Command::Run(_) => "run",
        Command::Check(_) => "check",
        Command::RuleVariants(_) => "rule-variants",
        Command::Structure(_) => "structure",
        Command::Compare(_) => "compare",
        Command::SpeedAccuracy(_) => "speed-accuracy",
        Command::Sweep(_) => "sweep",
        Command::Analyse(_) => "analyse",
        Command::SideBySide(_) => "side-by-side",
        Command::LocalSlopes(_) => "local-slopes",
        Command::ReportRun(_) => "report-run",
        Command::Figure(_) => "figure",
        Command::Reproduce(_) => "reproduce",
    });
    match command {
        Command::Run(a) => run::run(a),
        Command::Check(a) => check::run(a),
        Command::RuleVariants(a) => rule_variants::run(a),
        Command::Structure(a) => structure::run(a),
        Command::Compare(a) => compare::run(a),
        Command::SpeedAccuracy(a) => speed_accuracy::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Analyse(a) => analyse::run(a),
        Command::SideBySide(a) => side_by_side::run(a),
        Command::LocalSlopes(a) => local_slopes::run(a),
        Command::ReportRun(a) => report_run::run(a),
        Command::Figure(a) => figure::run(a),
        Command::Reproduce(a) => reproduce::run(a),
    }
}

/// The number of runs at once of `--jobs` (default: the number of cores); `--jobs 0` is
/// refused (no number of runs at once is 0; taking it as 1 would hide the mistake).
fn default_jobs(jobs: Option<usize>) -> Result<usize, String> {
    match jobs {
        Some(0) => {
            Err("--jobs: 0 runs at once; allowed >= 1 (default: the number of cores)".into())
        }
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

/// A scene file (the embedded default scene when `None`) with its `--set` overrides,
/// checked as a run would check it.
fn load(scene: Option<&PathBuf>, overrides: &[String]) -> Result<Scene, String> {
    load_estimated(scene, overrides).map(|(s, _)| s)
}

/// [`load`], with the scene's memory estimate: the one prepare step of the library.
fn load_estimated(
    scene: Option<&PathBuf>,
    overrides: &[String],
) -> Result<(Scene, crumble::core::memory::Estimate), String> {
    crumble::run::prepare::prepare(
        scene.map(|p| p.as_path()),
        overrides,
        rayon::current_num_threads(),
    )
    .map_err(|e| e.to_string())
}

/// The run directory of `crumble run` without `--out`: `runs/<scene name>`.
fn default_run_dir(scene: Option<&PathBuf>) -> PathBuf {
    let name = scene
        .and_then(|p| p.file_stem())
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "default".into());
    PathBuf::from("runs").join(name)
}

/// Install the SIGINT/SIGTERM handlers: a run stops at a generation's end with a
/// checkpoint, and the command exits 128 + the signal's number (see `main`).
fn install_signals() -> Result<(), String> {
    crumble::run::signals::install().map_err(|e| format!("signal handlers: {e}"))
}

/// Write a command's report to its `--out` file, if it has one (atomically).
fn write_out(out: Option<PathBuf>, text: &str) -> Result<(), String> {
    match out {
        Some(p) => {
            crumble::io::output::write_file_out(&p, text.as_bytes()).map_err(|e| e.to_string())
        }
        None => Ok(()),
    }
}

/// Append ` FLAG PATH` to a command line recorded in a report, if the option was given.
fn push_flag(cmd: &mut String, flag: &str, value: Option<&Path>) {
    if let Some(p) = value {
        cmd.push_str(&format!(" {flag} {}", p.display()));
    }
}
