//! The off-lattice model of the paper (section "The off-lattice model"), as the paper reads:
//!
//! - [`packing`]: the initial packing (random sequential sedimentation, or given discs,
//!   checked by [`overlaps`]);
//! - [`fragments`]: the packing cut by a square mesh into portions, and each portion's
//!   connected fragments;
//! - [`settling`]: a fragment falls as a rigid body to its first contact, then rolls until
//!   its centre of mass lies between two contacts; the closed-form contact solvers are in
//!   [`contact`], one file per geometric question, over the [`deposit`] and its grid;
//! - [`kinematic_parry`]: the same rule with parry2d-f64 doing the fall and the contacts;
//! - [`cycles`]: the fragmentation–reagglomeration cycles and the run directory;
//! - [`analysis`]: heights, bulk solid fraction, fragment masses; [`picture`]: Fig. 1;
//! - [`structure`]: the structure measured on snapshots (box counting, mass–radius,
//!   sandbox, g(r), coordination, porosity) and the d_f table (`crumble structure`).
//!
//! Dependencies run one way: [`crate::tolerances`] → [`contact`] → [`deposit`] →
//! [`settling`] → [`fragments`] / [`packing`] → [`cycles`] → [`bench`].

pub mod analysis;
pub mod bench;
pub mod bench_kinematic_parry;
pub mod compare;
pub mod contact;
pub mod cycles;
pub mod deposit;
#[cfg(feature = "dynamics")]
pub mod dynamics;
pub mod equilibrium;
pub mod fragments;
pub mod kinematic_parry;
pub mod no_slip;
pub mod overlaps;
pub mod packing;
pub mod picture;
pub mod quasi_static;
pub mod rest_check;
pub mod rolling;
pub mod settling;
pub mod speed_accuracy;
pub mod structure;
