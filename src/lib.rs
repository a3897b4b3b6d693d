//! crumble: cohesive powders under repeated fragmentation and reagglomeration.
//!
//! The two models of D. E. Wolf, T. Pöschel, T. Schwager, A. Weuster and L. Brendel,
//! "Fractal substructures due to fragmentation and reagglomeration", Powders and Grains 2009:
//! the off-lattice model in [`offlattice`], the lattice model in [`lattice`].
//!
//! The layout, folder by folder, and the way dependencies run: `docs/architecture.md`.

pub mod core;
pub mod io;
pub mod lattice;
pub mod offlattice;
pub mod run;
pub mod scene;
pub mod studies;
