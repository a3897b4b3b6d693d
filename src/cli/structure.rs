//! `crumble structure`: structure measures (fractal dimension, correlations, coordination,
//! porosity) of run directories' snapshots, or with `--table` the d_f table over them.

use super::{install_signals, write_out};
use crumble::io::output::print_out;
use crumble::offlattice::structure::{report, table as tab};
use crumble::run::signals;
use std::path::{Path, PathBuf};

/// Structure of off-lattice packings measured on the snapshots: box counting,
/// mass–radius of fragments, sandbox, pair correlation, coordination, porosity profile.
/// Writes RUNDIR/structure/ (CSV, SVG, structure.json) for each run directory; with
/// --table, also the d_f table of several run directories side by side.
#[derive(clap::Args)]
pub struct Args {
    /// Run directories written by `crumble run`.
    #[arg(required = true)]
    rundirs: Vec<PathBuf>,
    /// One generation (default: the last snapshot).
    #[arg(long, conflicts_with = "generations")]
    generation: Option<u32>,
    /// Pool the snapshots of generations a..b (inclusive), e.g. 60..120.
    #[arg(long)]
    generations: Option<String>,
    /// Contact tolerance of the coordination numbers (default: CONTACT_TOL, 1e-9).
    #[arg(long)]
    contact_tol: Option<f64>,
    /// Build the d_f table over the run directories (off-lattice and lattice): each
    /// off-lattice run pooled over the snapshots of the second half of its generations.
    #[arg(long)]
    table: bool,
    /// Where to write the table (with --table; default: print it).
    #[arg(long)]
    out: Option<PathBuf>,
    /// A paragraph for the table's header (repeatable), e.g. the commands of the sweep.
    #[arg(long)]
    note: Vec<String>,
    /// With --table: copy the small CSV files and the SVG plots of each run's
    /// structure/ into this directory, one folder per run directory.
    #[arg(long)]
    plots: Option<PathBuf>,
    /// Write into a `structure/` (or a --plots folder) holding files crumble did not
    /// write: they are kept, never replaced or removed; with --table, also replace an
    /// --out file crumble did not write.
    #[arg(long)]
    force: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    crumble::io::ownership::set_force(args.force);
    let tol = args
        .contact_tol
        .unwrap_or(crumble::core::tolerances::CONTACT_TOL);
    // Gaps below the tolerance count as contacts (mean radii): it must be > 0 (0 or less
    // counts only overlaps, NaN nothing) and at most the largest bond gap of an import,
    // half a mean radius (a gap that wide is no contact in any model).
    let max = crumble::io::import::MAX_BOND_GAP;
    if !(tol.is_finite() && tol > 0.0 && tol <= max) {
        return Err(format!(
            "--contact-tol: {tol:?}; allowed a finite number in (0, {max}] (mean radii)"
        ));
    }
    if args.table {
        return table(args, tol);
    }
    let sel = match (args.generation, &args.generations) {
        (Some(g), _) => report::Selection::One(g),
        (None, Some(r)) => report::Selection::parse(r)?,
        (None, None) => report::Selection::Last,
    };
    // SIGINT/SIGTERM stop the command with no partial output; it exits 128 + the signal.
    install_signals()?;
    for dir in &args.rundirs {
        let r = one(dir, sel, tol)?;
        print_out(&format!("{}: {}\n", dir.display(), report::summary(&r)));
    }
    Ok(())
}

/// One run directory's structure, written to its `structure/` whole (the directory
/// locked, the old folder replaced only at the end); a signal stops it with no partial
/// output.
fn one(dir: &Path, sel: report::Selection, tol: f64) -> Result<report::StructureReport, String> {
    let stopped = || match signals::interrupted() {
        Some(sig) => Err(format!(
            "interrupted by {}; {} left as it was",
            signals::Interrupted {
                signal: sig,
                generation: 0,
                dir: dir.to_path_buf(),
            }
            .signal_name(),
            dir.join("structure").display()
        )),
        None => Ok(()),
    };
    report::measure(dir, sel, tol, &stopped)
}

/// `--table`: the d_f table over the run directories, printed and written to `--out`.
fn table(args: Args, tol: f64) -> Result<(), String> {
    // The command line, each --note's text left out (it is printed above).
    let mut argv = std::env::args_os().map(|a| a.to_string_lossy().into_owned());
    argv.next();
    let mut cmd = vec!["crumble".to_string()];
    while let Some(a) = argv.next() {
        if a == "--note" {
            argv.next();
            cmd.push("--note '…'".into());
        } else {
            cmd.push(a);
        }
    }
    let cmd = cmd.join(" ");
    let mut md = tab::table(&args.rundirs, tol, &cmd, &args.note)?;
    if let Some(dest) = args.plots {
        let copied = tab::copy_plots(&args.rundirs, &dest)?;
        md.push_str("Plots (SVG) and small CSV files of the first run of each mesh (copied from its `structure/`):\n\n");
        for c in copied {
            md.push_str(&format!("- `{}/`\n", c.display()));
        }
        md.push('\n');
    }
    print_out(&md);
    write_out(args.out, &md)
}
