//! Static equilibrium of a settled fragment: an independent check of every rest state,
//! whatever method produced it. The force-balance predicate itself (non-negative least
//! squares on the contacts' friction-cone edges) lives at the seam's level,
//! [`crate::offlattice::settle::balance`], because the dynamics method also uses it before
//! freezing a sleeping body and no method may import `checks/`; it is re-exported here
//! under its old path. The judge that shares no code with it is
//! [`crate::offlattice::checks::vertex_balance`].

pub use crate::offlattice::settle::balance::*;
