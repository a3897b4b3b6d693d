//! crumble: cohesive powders under repeated fragmentation and reagglomeration.
//!
//! The two models of D. E. Wolf, T. Pöschel, T. Schwager, A. Weuster and L. Brendel,
//! "Fractal substructures due to fragmentation and reagglomeration", Powders and Grains 2009:
//! the off-lattice model in [`offlattice`], the lattice model in [`lattice`].
//!
//! Shared by both: [`scene`] (the RON scene format and its validation), [`import`]
//! (packings written by other programs), [`output`] (the run directory, atomic files,
//! pictures, progress), [`rng`] (seeded streams) and [`tolerances`] (named tolerances, a
//! leaf module). Long runs: [`checkpoint`] (checkpoints, resume, who owns a run
//! directory), [`signals`] (SIGINT/SIGTERM), [`resources`] (the memory a scene needs,
//! checked before anything is allocated), [`vtk`] (ParaView snapshots).

pub mod checkpoint;
pub mod import;
pub mod lattice;
pub mod offlattice;
pub mod output;
pub mod plot;
pub mod reproduce;
pub mod resources;
pub mod rng;
pub mod scene;
pub mod signals;
pub mod tolerances;
pub mod vtk;
