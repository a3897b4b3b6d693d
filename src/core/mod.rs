//! Leaves that every other part uses and that use nothing of crumble: the error type of a
//! scene, named tolerances, the seeded random streams, the NNLS kernel, the machine's
//! memory against a scene's estimate and the disk a run writes against the free space.

pub mod disk;
pub mod error;
pub mod memory;
pub mod nnls;
pub mod paper;
pub mod rng;
pub mod sum;
pub mod tolerances;
