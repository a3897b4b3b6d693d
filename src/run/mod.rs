//! `crumble run` for both models: the run directory, its checkpoints and resume
//! ([`checkpoint`]), SIGINT/SIGTERM ([`signals`]), the one run loop ([`driver`]) and each
//! model's part in it ([`offlattice`], [`lattice`]).

pub use driver::{run, run_with};

pub mod checkpoint;
pub mod dir;
pub mod driver;
pub mod lattice;
pub mod offlattice;
pub mod prepare;
pub mod signals;
pub mod vtk;
