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
    /// Names of the two analyses in the table, as `A,B`.
    #[arg(long, default_value = "a,b")]
    names: String,
    /// Also write the table to this file (atomically).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<(), String> {
    let Args { a, b, names, out } = args;
    let Some((na, nb)) = names.split_once(',') else {
        return Err(format!("--names {names:?}: give two names, as A,B"));
    };
    let mut cmd = format!(
        "crumble side-by-side {} {} --names {names:?}",
        a.display(),
        b.display()
    );
    push_flag(&mut cmd, "--out", out.as_deref());
    let md = crumble::studies::reproduce::side_by_side::side_by_side(
        &a,
        &b,
        (na.trim(), nb.trim()),
        &cmd,
    )?;
    write_out(out, &md)?;
    crumble::io::output::print_out(&md);
    Ok(())
}
