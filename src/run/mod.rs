//! `crumble run` for both models: the run directory, its checkpoints and resume
//! ([`checkpoint`]), SIGINT/SIGTERM ([`signals`]), and the run loop of each model
//! ([`offlattice`], [`lattice`]) that writes generations.csv, snapshots and summary.json.

pub mod checkpoint;
pub mod dir;
pub mod lattice;
pub mod offlattice;
pub mod prepare;
pub mod signals;
pub mod vtk;
