//! Settling by rigid-body dynamics (feature `dynamics`, rapier2d-f64): the cross-check of
//! the kinematic rule.
//!
//! The fragment is one dynamic rigid body whose collider is a compound of a ball per disc,
//! all of density 1 (mass ∝ r², the kinematic rule's COM), released from the kinematic
//! rule's release height above the whole deposit (`method::release_pose_above_top`: the same
//! random numbers give the same start),
//! with zero velocity,
//! under gravity [`DYNAMICS_GRAVITY`]. The deposit's discs near its path are fixed
//! colliders (`world`: a corridor around the fall column, grown when the body nears its
//! edges; the world is kept between the fragments of one growing deposit). The vertical
//! free fall from the release to the first contact is not stepped: the body starts
//! [`BALLISTIC_GAP`] above the closed-form first contact with the speed √(2 g d) of that
//! fall (no rotation: released at rest, gravity exerts no torque about the COM). It is
//! settled when it has been slow for `time_until_sleep` (COM speed below `sleep_linear`,
//! angular speed below `sleep_angular`: the method's own countdown, rapier never puts the
//! body to sleep) *and* it is in static equilibrium at the scene's friction on its
//! contacts at that pose ([`crate::offlattice::settle::balance`]); slow but out of
//! equilibrium it is stepped on with its velocity unchanged (counted: `wakeups` in
//! generations.csv). It is
//! then frozen into the deposit at its final pose. A body
//! still awake after `max_steps` steps is frozen where it is and reported as
//! `Rest::StepCap` (counted in generations.csv's `step_cap`), never silently kept.
//!
//! With `batch: K` up to K fragments share one world at once, each meeting only the deposit
//! (`Dynamics::batch`). With `parallel: true` each fragment gets a world of its own and
//! the method reports its
//! `Footprint`: the x range of every search of the deposit it made (the corridor with its
//! growths and surface probe, the fall, the gate's and the final contact searches), for the
//! speculative parallel settling (`offlattice::cycles::parallel`).
//!
//! Resting contacts are worked out from the final pose geometrically, with the scene's
//! `contact_tol` (rapier's contact manifolds can be stale after sleep: contact recycling
//! keeps points up to 0.05 radii away, or an empty list;
//! `tests/regressions/dynamics_resting_contacts_come_from_the_final_pose.rs`).
//!
//! The parameters ([`DynamicsParams`], `params.rs`) are compiled without the feature: a
//! scene naming `Dynamics` is read and checked by any crumble, and refused only at its
//! validation when the feature is missing.

mod params;
pub use params::*;

#[cfg(feature = "dynamics")]
mod method;
#[cfg(feature = "dynamics")]
pub use method::*;
#[cfg(feature = "dynamics")]
pub mod world;
