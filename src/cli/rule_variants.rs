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
    /// Another plan file than the embedded `scenes/rule_variants.ron` (e.g.
    /// `scenes/rule_variants_dynamics.ron`); the default RUNS is then runs/<its stem> and
    /// the default OUT results/<its stem>.md.
    #[arg(long)]
    plan: Option<PathBuf>,
    /// Runs of a sweep at once (default: the number of cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// No progress on stderr (errors are still reported).
    #[arg(long)]
    quiet: bool,
    /// Write into RUNS, or OUT's folder, holding files crumble did not write (they are
    /// kept), and replace an OUT crumble did not write.
    #[arg(long)]
    force: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    let Args {
        runs,
        out,
        quick,
        plan: plan_path,
        jobs,
        quiet,
        force,
    } = args;
    crumble::io::ownership::set_force(force);

    let (plan, stem, plan_name) = match &plan_path {
        None => (
            rv::Plan::embedded()?,
            "rule_variants".to_string(),
            "scenes/rule_variants.ron".to_string(),
        ),
        Some(p) => {
            crumble::io::ownership::register_input(p);
            let text = crumble::io::input::read_text(p, "plan file")?;
            let plan = rv::Plan::from_ron(&text).map_err(|e| format!("{}: {e}", p.display()))?;
            let stem = p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "rule_variants".into());
            (plan, stem, p.display().to_string())
        }
    };
    let runs = runs.unwrap_or_else(|| {
        PathBuf::from(if quick {
            format!("runs/{stem}_quick")
        } else {
            format!("runs/{stem}")
        })
    });
    let out = out.unwrap_or_else(|| {
        if quick {
            runs.join(format!("{stem}.md"))
        } else {
            PathBuf::from(format!("results/{stem}.md"))
        }
    });
    let command = format!(
        "crumble rule-variants{} --runs {} --out {}{}",
        plan_path
            .as_ref()
            .map(|p| format!(" --plan {}", p.display()))
            .unwrap_or_default(),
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
        plan_name,
    };
    rv::run(&plan, &opts).map(|_| ())
}
