//! crumble: cohesive powders under repeated fragmentation and reagglomeration.
//!
//! The two models of D. E. Wolf, T. Pöschel, T. Schwager, A. Weuster and L. Brendel,
//! "Fractal substructures due to fragmentation and reagglomeration", Powders and Grains 2009:
//! the off-lattice model in [`offlattice`], the lattice model in [`lattice`].
//!
//! The folders are the architecture, each depending only on those listed before it
//! (docs/architecture.md draws it): [`core`] (leaves: error type, tolerances, seeded
//! streams, NNLS) · [`offlattice`] and [`lattice`] (the models) · [`io`] (imports, output
//! files, pictures, VTK) · [`scene`] (the scene format, its validation and the one
//! `prepare` step that reads and admits a scene) · [`run`] (`crumble run`: run
//! directories, checkpoints, signals) · [`studies`] (compare, speed–accuracy, benchmarks,
//! sweeps and the paper's analysis). The command line is in `src/main.rs` and `src/cli/`.

pub mod core;
pub mod io;
pub mod lattice;
pub mod offlattice;
pub mod run;
pub mod scene;
pub mod studies;
