//! `crumble analyse`: analyse a sweep directory into analysis.json, REPORT.md, tables/ and
//! plots/.

use super::push_flag;
use crumble::studies::reproduce::analyse::{analyse_into_partial, Beside, Provenance};
use std::path::PathBuf;

/// Analyse a sweep directory: analysis.json, REPORT.md, tables/ and plots/.
#[derive(clap::Args)]
pub struct Args {
    dir: PathBuf,
    /// Write the outputs here instead of into DIR.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write REPORT.md at this path, its links pointing into the output folder.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Analyse a sweep with runs missing (a killed or unfinished sweep): REPORT.md names
    /// them in its first lines and analysis.json lists them (`missing_runs`). Without it,
    /// missing runs are an error listing them.
    #[arg(long)]
    partial: bool,
    /// Write into an output directory that holds files crumble did not write: they are
    /// kept, never replaced or removed (crumble replaces and removes only what its
    /// manifest lists).
    #[arg(long)]
    force: bool,
    /// NAME=DIR: the analysis (folder or analysis.json) of the same profile under another
    /// reading of the model, e.g. `--beside 'mesh_offset Random=results/paper_random'`.
    /// REPORT.md's differences from the paper then say, under each, whether it persists
    /// under that reading. Repeatable.
    #[arg(long, value_name = "NAME=DIR")]
    beside: Vec<String>,
}

pub fn run(args: Args) -> Result<(), String> {
    let Args {
        dir,
        out,
        report,
        partial,
        force,
        beside,
    } = args;
    crumble::io::ownership::set_force(force);

    if !dir.is_dir() {
        return Err(format!(
            "{}: not a sweep directory ({}); give the directory `crumble sweep --out` wrote",
            dir.display(),
            if dir.exists() {
                "a file"
            } else {
                "it does not exist"
            }
        ));
    }
    let target = out.clone().unwrap_or_else(|| dir.clone());
    let mut cmd = format!("crumble analyse {}", dir.display());
    push_flag(&mut cmd, "--out", out.as_deref());
    push_flag(&mut cmd, "--report", report.as_deref());
    if partial {
        cmd.push_str(" --partial");
    }
    for b in &beside {
        cmd.push_str(&format!(" --beside '{b}'"));
    }
    let beside = beside
        .iter()
        .map(|b| Beside::parse(b))
        .collect::<Result<Vec<_>, _>>()?;
    analyse_into_partial(
        &dir,
        &target,
        &Provenance {
            command: cmd,
            beside,
            ..Default::default()
        },
        report.as_deref(),
        partial,
    )
    .map(|()| eprintln!("report: {}", target.join("REPORT.md").display()))
}
