//! `crumble rule-variants`: the quick off-lattice reproduction for each settling-rule
//! variant, side by side with the paper, each variant's rest states checked.

use super::default_jobs;
use crumble::studies::reproduce::rule_variants as rv;
use std::path::PathBuf;

/// The quick off-lattice reproduction for each settling-rule variant of the plan
/// `scenes/rule_variants.ron` (embedded), through the sweep and analysis pipeline, side
/// by side with the paper, and every rest state of each variant checked against its own
/// equilibrium model; writes OUT (Markdown) and the h_∞(l) figure beside it (.svg,
/// .png, .csv). Finished runs under RUNS are skipped.
#[derive(clap::Args)]
pub struct Args {
    /// Runs directory: one sweep per variant in RUNS/<slug>/ (default
    /// runs/rule_variants; with --quick, runs/rule_variants_quick).
    #[arg(long)]
    runs: Option<PathBuf>,
    /// The table (default results/rule_variants.md; with --quick, RUNS/rule_variants.md).
    #[arg(long)]
    out: Option<PathBuf>,
    /// The plan's tiny profile (seconds), for a test of the command.
    #[arg(long)]
    quick: bool,
    /// Runs of a sweep at once (default: the number of cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// No progress on stderr (errors are still reported).
    #[arg(long)]
    quiet: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    let Args {
        runs,
        out,
        quick,
        jobs,
        quiet,
    } = args;
    let plan = rv::Plan::embedded()?;
    let runs = runs.unwrap_or_else(|| {
        PathBuf::from(if quick {
            "runs/rule_variants_quick"
        } else {
            "runs/rule_variants"
        })
    });
    let out = out.unwrap_or_else(|| {
        if quick {
            runs.join("rule_variants.md")
        } else {
            PathBuf::from("results/rule_variants.md")
        }
    });
    let command = format!(
        "crumble rule-variants --runs {} --out {}{}",
        runs.display(),
        out.display(),
        if quick { " --quick" } else { "" }
    );
    let opts = rv::Options {
        runs,
        out,
        quick,
        jobs: default_jobs(jobs)?,
        quiet,
        command,
    };
    rv::run(&plan, &opts).map(|_| ())
}
