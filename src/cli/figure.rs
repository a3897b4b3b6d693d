//! `crumble figure`: a run's snapshot pictures at chosen generations as one panel (the
//! paper's Fig. 1 and Fig. 6).

use std::path::PathBuf;

/// Assemble a run's snapshot pictures at the given generations into one PNG panel,
/// labelled a), b), … with the generation under each, every sub-panel at the same scale
/// (the paper's Fig. 1 and Fig. 6); beside it OUT with the extension .md names the
/// command, the stamp and each sub-panel's source picture.
#[derive(clap::Args)]
pub struct Args {
    /// A run directory written by `crumble run` with `output.pictures` on.
    run: PathBuf,
    /// The generations, comma separated, in panel order (each must have a snapshot
    /// picture in the run), e.g. 0,1,2,3,4,120.
    #[arg(long, value_delimiter = ',', required = true)]
    generations: Vec<u32>,
    /// The PNG to write (and its .md beside it).
    #[arg(long)]
    out: PathBuf,
    /// Sub-panels per row.
    #[arg(long, default_value_t = 3)]
    columns: u32,
    /// Width of a sub-panel in pixels (default 600, or for narrower pictures the largest
    /// whole multiple of their width not above 600).
    #[arg(long)]
    panel_width: Option<u32>,
    /// The line above the panels (default: model, mesh, width, size and seed of the run).
    #[arg(long)]
    title: Option<String>,
    /// Replace an --out file that crumble did not write (never a file of an output
    /// directory such as a run directory's).
    #[arg(long)]
    force: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    crumble::io::ownership::set_force(args.force);
    let gens = args
        .generations
        .iter()
        .map(|g| g.to_string())
        .collect::<Vec<_>>()
        .join(",");
    let mut command = format!(
        "crumble figure {} --generations {gens} --out {}",
        args.run.display(),
        args.out.display()
    );
    if args.columns != 3 {
        command.push_str(&format!(" --columns {}", args.columns));
    }
    if let Some(w) = args.panel_width {
        command.push_str(&format!(" --panel-width {w}"));
    }
    if let Some(t) = &args.title {
        command.push_str(&format!(" --title {t:?}"));
    }
    let spec = crumble::studies::figure::FigureSpec {
        run: args.run,
        generations: args.generations,
        out: args.out,
        columns: args.columns,
        panel_width: args.panel_width,
        title: args.title,
        command,
    };
    let r = crumble::studies::figure::figure(&spec)?;
    crumble::io::output::print_out(&format!(
        "{}: {} × {} pixels, {} sub-panels of {} × {}; {}\n",
        spec.out.display(),
        r.size.0,
        r.size.1,
        r.panels.len(),
        r.panels[0].cell.2,
        r.panels[0].cell.3,
        r.markdown.display()
    ));
    Ok(())
}
