//! `crumble report-run`: a Markdown summary of one run directory, printed (and written to
//! `--out`).

use super::{push_flag, write_out};
use std::path::PathBuf;

/// Write a Markdown summary of one run directory (scene, summary.json, generations, box counts).
#[derive(clap::Args)]
pub struct Args {
    run: PathBuf,
    /// Also write the report to this file (atomically).
    #[arg(long)]
    out: Option<PathBuf>,
    /// A line printed under the title (e.g. the machine's load during the run).
    #[arg(long)]
    note: Option<String>,
    /// Replace an --out file that crumble did not write (never a file of an output
    /// directory such as a run directory's).
    #[arg(long)]
    force: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    let Args {
        run,
        out,
        note,
        force,
    } = args;
    crumble::io::ownership::set_force(force);

    let mut cmd = format!("crumble report-run {}", run.display());
    push_flag(&mut cmd, "--out", out.as_deref());
    if let Some(n) = &note {
        cmd.push_str(&format!(" --note {n:?}"));
    }
    let md = crumble::studies::reproduce::report_run::report_run(&run, &cmd, note.as_deref())?;
    // The file first, then stdout, where a closed pipe (`| head -1`) is not an error.
    write_out(out, &md)?;
    crumble::io::output::print_out(&md);
    Ok(())
}
