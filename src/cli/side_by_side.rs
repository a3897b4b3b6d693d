//! `crumble side-by-side`: two analyses of one profile in one table, printed (and written
//! to `--out`).

use super::{push_flag, write_out};
use std::path::PathBuf;

/// Put two analyses (folders `crumble analyse` wrote, or their analysis.json) side by
/// side: every quantity of both, with stat, sys and the difference in standard errors.
#[derive(clap::Args)]
pub struct Args {
    a: PathBuf,
    b: PathBuf,
    /// Name of the first analysis in the table.
    #[arg(long, default_value = "a")]
    name_a: String,
    /// Name of the second analysis in the table.
    #[arg(long, default_value = "b")]
    name_b: String,
    /// Also write the table to this file (atomically).
    #[arg(long)]
    out: Option<PathBuf>,
    /// A paragraph printed under the title (e.g. the commands that made the runs).
    #[arg(long)]
    note: Option<String>,
    /// Replace an --out file that crumble did not write (never a file of an output
    /// directory such as a run directory's).
    #[arg(long)]
    force: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    let Args {
        a,
        b,
        name_a,
        name_b,
        out,
        note,
        force,
    } = args;
    crumble::io::ownership::set_force(force);
    let mut cmd = format!(
        "crumble side-by-side {} {} --name-a {name_a:?} --name-b {name_b:?}",
        a.display(),
        b.display()
    );
    push_flag(&mut cmd, "--out", out.as_deref());
    if note.is_some() {
        // The note is printed whole under the command; quoted here it could break the
        // Markdown code span that holds the command.
        cmd.push_str(" --note '<the paragraph below>'");
    }
    let md = crumble::studies::reproduce::side_by_side::side_by_side(
        &a,
        &b,
        (&name_a, &name_b),
        &cmd,
        note.as_deref(),
    )?;
    write_out(out, &md)?;
    crumble::io::output::print_out(&md);
    Ok(())
}
