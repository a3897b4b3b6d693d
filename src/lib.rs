//! crumble: cohesive powders under repeated fragmentation and reagglomeration.
//!
//! The two models of D. E. Wolf, T. Pöschel, T. Schwager, A. Weuster and L. Brendel,
//! "Fractal substructures due to fragmentation and reagglomeration", Powders and Grains 2009.
//!
//! Off-lattice model, as the paper reads:
//! - [`packing`]: the initial packing (random sequential sedimentation, or given discs);
//! - [`fragments`]: the packing cut by a square mesh into portions, and each portion's
//!   connected fragments;
//! - [`settling`]: a fragment falls as a rigid body to its first contact, then rolls until
//!   its centre of mass lies between two contacts; the closed-form contact solvers are in
//!   [`contact`], one file per geometric question;
//! - [`cycles`]: the fragmentation–reagglomeration cycles and the run directory;
//! - [`analysis`]: heights, bulk solid fraction, fragment masses.
//!
//! Lattice model: [`lattice`].

pub mod analysis;
pub mod bench;
pub mod contact;
pub mod cycles;
pub mod deposit;
pub mod fragments;
pub mod lattice;
pub mod output;
pub mod packing;
pub mod rng;
pub mod scene;
pub mod settling;
