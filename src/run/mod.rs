//! `crumble run` for both models: the run directory, its checkpoints and resume
//! ([`checkpoint`], the models' states in it [`state`], their encoding [`codec`]),
//! SIGINT/SIGTERM ([`signals`]), the one run loop ([`driver`]), each model's part in it
//! ([`offlattice`], [`lattice`]) and the columns of its `generations.csv`
//! ([`observables`]).

pub mod checkpoint;
pub mod codec;
pub mod dir;
pub mod driver;
pub mod lattice;
pub mod observables;
pub mod offlattice;
pub mod prepare;
pub mod signals;
pub mod state;
pub mod vtk;

use checkpoint::RunOptions;
use driver::run_model;
use std::error::Error;
use std::path::Path;

/// `crumble run` with the run directory options, for either model.
pub fn run_with(
    scene: &crate::scene::Scene,
    overrides: &[String],
    out: &Path,
    opts: RunOptions,
) -> Result<(), Box<dyn Error>> {
    match scene {
        crate::scene::Scene::OffLattice(_) => {
            run_model::<offlattice::OffLatticeRun>(scene, overrides, out, opts)
        }
        crate::scene::Scene::Lattice(_) => {
            run_model::<lattice::LatticeRun>(scene, overrides, out, opts)
        }
    }
}

/// `crumble run` of `scene` into `out` (a fresh run directory, or the same run found
/// finished there).
pub fn run(
    scene: &crate::scene::Scene,
    overrides: &[String],
    out: &Path,
    quiet: bool,
) -> Result<(), Box<dyn Error>> {
    run_with(scene, overrides, out, RunOptions::plain(quiet))
}
