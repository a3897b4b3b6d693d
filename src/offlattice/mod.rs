//! The off-lattice model of the paper (section "The off-lattice model"), as the paper reads:
//!
//! - [`model`]: the packing and its observables: the deposit and its grid, the cut by a
//!   square mesh into portions and their connected fragments, heights and solid fraction,
//!   overlaps of given discs;
//! - [`contact`]: the closed-form contact solvers, one file per geometric question;
//! - [`settle`]: a fragment falls as a rigid body to its first contact, then rolls until
//!   its centre of mass lies between two contacts: the seam, the registry of methods and
//!   one file or folder per method (the kinematic rule, through parry, rolling,
//!   quasi-static descent, rigid-body dynamics);
//! - [`cycles`]: the initial packing and the fragmentation–reagglomeration cycles;
//! - [`checks`]: static equilibrium, no-slip and the rest check of settled fragments,
//!   which no settling method imports;
//! - [`structure`]: the structure measured on snapshots; [`picture`]: Fig. 1.

pub mod checks;
pub mod contact;
pub mod cycles;
pub mod model;
pub mod picture;
pub mod settle;
pub mod structure;
