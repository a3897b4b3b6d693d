//! `crumble local-slopes`: the local exponent of a per-run quantity between neighbouring
//! meshes, per reading, from one or more analyses (CSV, Markdown beside it, plot).

use super::push_flag;
use crumble::studies::reproduce::local_slopes::{self, Source};
use std::path::PathBuf;

/// The local slope d ln q / d ln l between neighbouring meshes of a per-run quantity of
/// the analyses (`h_inf`: α; `m_c`: the chunk-mass exponent; `n0`: the relaxation exponent z), one series per reading;
/// several analyses of one reading are merged into one mesh series (e.g. the paper profile
/// and a sweep at larger meshes). Writes OUT (CSV: l_low,l_high,slope,se, then the reading
/// and the analyses), OUT with .md (command, stamp, table against the paper) and the plot
/// OUT's stem + `_plot` (.svg, .png, .csv).
#[derive(clap::Args)]
pub struct Args {
    /// READING=ANALYSIS_DIR (a folder `crumble analyse` wrote, or its analysis.json), once
    /// per analysis.
    #[arg(required = true)]
    sources: Vec<Source>,
    /// The per-run column of the analysis whose local exponent is taken.
    #[arg(long, default_value = "h_inf")]
    quantity: String,
    /// The model whose runs are read.
    #[arg(long, default_value = "offlattice", value_parser = ["offlattice", "lattice"])]
    model: String,
    #[arg(long)]
    out: PathBuf,
    /// A paragraph printed under the title of the .md (e.g. how the runs were made).
    #[arg(long)]
    note: Option<String>,
    /// Replace --out files that crumble did not write (never a file of an output
    /// directory such as a run directory's).
    #[arg(long)]
    force: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    crumble::io::ownership::set_force(args.force);
    if args.out.extension().is_none_or(|e| e != "csv") {
        return Err(format!(
            "--out {}: give a .csv file (the .md and the plot are written beside it)",
            args.out.display()
        ));
    }
    let stamp = crumble::io::output::Stamp::start();
    let mut cmd = String::from("crumble local-slopes");
    for s in &args.sources {
        cmd.push_str(&format!(" {}={}", shell_word(&s.reading), s.path.display()));
    }
    cmd.push_str(&format!(
        " --quantity {} --model {}",
        args.quantity, args.model
    ));
    push_flag(&mut cmd, "--out", Some(&args.out));
    if args.note.is_some() {
        cmd.push_str(" --note '<the paragraph below>'");
    }
    let slopes = local_slopes::local_slopes(&args.sources, &args.model, &args.quantity)?;
    if slopes.is_empty() {
        return Err("fewer than two meshes in every reading: no slope to take".into());
    }
    let md = stamp.stamp(&local_slopes::report(
        &slopes,
        &args.quantity,
        &cmd,
        args.note.as_deref(),
    ));
    let io = |p: &std::path::Path, e: std::io::Error| format!("{}: {e}", p.display());
    crumble::io::output::write_file_out(&args.out, local_slopes::csv(&slopes).as_bytes())
        .map_err(|e| io(&args.out, e))?;
    let md_path = args.out.with_extension("md");
    crumble::io::output::write_file_out(&md_path, md.as_bytes()).map_err(|e| io(&md_path, e))?;
    let stem = args.out.with_file_name(format!(
        "{}_plot",
        args.out.file_stem().unwrap_or_default().to_string_lossy()
    ));
    local_slopes::plot(&stem, &slopes, &args.quantity)?;
    print!("{md}");
    Ok(())
}

/// A reading name as the shell would need it quoted in the recorded command.
fn shell_word(s: &str) -> String {
    if s.chars()
        .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}
