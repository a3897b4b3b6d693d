//! `crumble check`: check a scene as `run` would (packing file and memory included) and
//! print it resolved, with the load report of an imported packing.

use crumble::io::output::{print_out, say};
use crumble::scene::Scene;
use std::path::PathBuf;

/// Check a scene file (the embedded default scene when SCENE is left out) as `run`
/// would, packing file and memory included, and print it resolved.
#[derive(clap::Args)]
pub struct Args {
    scene: Option<PathBuf>,
    #[arg(long = "set", value_name = "KEY=VALUE")]
    overrides: Vec<String>,
    /// The run directory `crumble run` would write (default: runs/<scene name>): the
    /// estimate of what the run writes is checked against the free space of its
    /// filesystem.
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<(), String> {
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| super::default_run_dir(args.scene.as_ref()));
    let (s, est, (disk, free)) = crumble::run::prepare::prepare_into(
        args.scene.as_deref(),
        &args.overrides,
        rayon::current_num_threads(),
        &out,
    )
    .map_err(|e| e.to_string())?;
    print_out(&(s.to_ron() + "\n"));
    // The load report of an imported (File or Import) packing.
    if let Scene::OffLattice(o) = &s {
        if let Some(l) = o.imported_packing().map_err(|e| e.to_string())? {
            print_out(&format!(
                "\n{}\n",
                crumble::offlattice::model::import_report::LoadReport::of(&l)
            ));
        }
    }
    if let Scene::OffLattice(o) = &s {
        for w in o.settling_warnings() {
            say(&format!("warning: {w}"));
        }
    }
    let mem = crumble::core::memory::machine_memory();
    say(&format!(
        "memory estimate (an upper bound): {} of the {} this process may use ({})",
        crumble::core::memory::human(est.bytes()),
        crumble::core::memory::human(mem.bytes as f64),
        mem.source
    ));
    let human = crumble::core::memory::human;
    say(&format!(
        "disk estimate (an upper bound): {} in {:.0} snapshots into {}, of the {} free on its filesystem ({})",
        human(disk.bytes()),
        disk.snapshots,
        out.display(),
        free.bytes.map_or("unknown".into(), human),
        free.at.display()
    ));
    Ok(())
}
