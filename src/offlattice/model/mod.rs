//! The packing of the off-lattice model and what is measured on it: the deposit of discs
//! and its grid ([`deposit`]), the cut into portions and fragments ([`fragments`]),
//! heights, bulk solid fraction and fragment masses ([`analysis`]), the discs a scene
//! gives ([`given`]: listed, from a file, or imported and brought into the frame by
//! [`import_frame`], with its [`import_report`]), their overlaps ([`overlaps`]) and the
//! memory the model needs ([`memory`]).

pub mod analysis;
pub mod deposit;
pub mod fragments;
pub mod given;
pub mod import_frame;
pub mod import_report;
pub mod memory;
pub mod overlaps;
