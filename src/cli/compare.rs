//! `crumble compare`: settle each fragment of one generation of a kinematic run by every
//! settling method from the same release onto the same deposit, and tabulate the rest states.

use super::{load, push_flag};
use crumble::scene::Scene;
use std::path::PathBuf;

/// Settle each fragment of one generation of a kinematic run by every settling method
/// (the kinematic rule, rigid-body dynamics) from the same release onto the same
/// deposit; writes compare.csv, compare.md and equilibrium.md (needs `--features dynamics`).
#[derive(clap::Args)]
pub struct Args {
    /// An off-lattice RON scene file (its settling field is ignored: the kinematic run).
    scene: PathBuf,
    /// The generation whose fragments are compared (>= 1).
    #[arg(long)]
    generation: u32,
    #[arg(long)]
    out: PathBuf,
    /// Also write the equilibrium table here (e.g. results/equilibrium.md).
    #[arg(long)]
    equilibrium_out: Option<PathBuf>,
    #[arg(long = "set", value_name = "KEY=VALUE")]
    overrides: Vec<String>,
    #[arg(long)]
    quiet: bool,
    /// Replace files in OUT (or the --equilibrium-out file) that crumble did not write.
    #[arg(long)]
    force: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    let Args {
        scene,
        generation,
        out,
        equilibrium_out,
        overrides,
        quiet,
        force,
    } = args;
    crumble::io::ownership::set_force(force);

    let s = load(Some(&scene), &overrides)?;
    let Scene::OffLattice(o) = &s else {
        return Err("compare takes an off-lattice scene".to_string());
    };
    let mut command = format!(
        "crumble compare {} --generation {generation} --out {}",
        scene.display(),
        out.display()
    );
    push_flag(
        &mut command,
        "--equilibrium-out",
        equilibrium_out.as_deref(),
    );
    for o in &overrides {
        command += &format!(" --set {o}");
    }
    crumble::studies::compare::run(
        o,
        generation,
        &out,
        equilibrium_out.as_deref(),
        &command,
        quiet,
    )
}
