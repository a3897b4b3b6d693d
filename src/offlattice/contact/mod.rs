//! Closed-form contact solvers, one file per geometric question (parry's layout):
//!
//! - [`fall_disc_disc`]: how far a disc falls straight down before it touches another disc;
//! - [`fall_disc_floor`]: how far it falls before it touches the floor y = 0;
//! - [`pivot_disc_disc`]: by what angle a disc orbiting a pivot turns before it touches
//!   another disc (law of cosines);
//! - [`pivot_disc_floor`]: by what angle it turns before it touches the floor;
//! - [`roll_path`], [`roll_disc_disc`], [`roll_disc_floor`], [`roll_com_over_contact`]:
//!   the same questions for a fragment rolling without slipping on its support (bracketed
//!   roots under a Lipschitz bound; [`crate::offlattice::settle::rolling`]).
//!
//! Every solver takes a pair that may already be touching (within
//! [`CONTACT_TOL`](crate::core::tolerances::CONTACT_TOL)) and then answers 0 when the motion presses
//! the pair together and ignores the pair when the motion separates it, as parry's shape
//! casts do with `stop_at_penetration: false`.

pub mod fall_disc_disc;
pub mod fall_disc_floor;
pub mod pivot_disc_disc;
pub mod pivot_disc_floor;
pub mod roll_com_over_contact;
pub mod roll_disc_disc;
pub mod roll_disc_floor;
pub mod roll_first_contact;
pub mod roll_path;

pub use fall_disc_disc::fall_disc_disc;
pub use fall_disc_floor::fall_disc_floor;
pub use pivot_disc_disc::pivot_disc_disc;
pub use pivot_disc_floor::pivot_disc_floor;

use std::f64::consts::TAU;

/// `a` reduced to [0, 2π).
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    // The solvers' angles are sums of a few angles in (-2π, 2π]: a couple of turns added
    // or taken away reduce them without a division (rem_euclid is a libm fmod call).
    let mut w = a;
    if w.is_nan() || w.abs() >= 8.0 * TAU {
        w = w.rem_euclid(TAU);
    }
    while w < 0.0 {
        w += TAU;
    }
    while w >= TAU {
        w -= TAU;
    }
    w
}

/// Turning angle from the current angle `theta0` to the target angle `target` in the
/// sense `sense` (+1 counter-clockwise, -1 clockwise), in [0, 2π).
#[inline]
pub fn angle_to(theta0: f64, target: f64, sense: f64) -> f64 {
    wrap_angle(sense * (target - theta0))
}

/// Of two roots (turning angles in [0, 2π)) of a pair that touches now, the one that is the
/// current position: the one nearest to 0 (or, equivalently, to 2π).
#[inline]
fn nearest_to_zero(phi: f64) -> f64 {
    phi.min(TAU - phi)
}

/// First root of a pair given its two roots `phi_a`, `phi_b` (turning angles in [0, 2π)),
/// whether it touches now and whether the motion presses it together now.
#[inline]
fn first_root(phi_a: f64, phi_b: f64, touching: bool, approaching: bool) -> Option<f64> {
    if !touching {
        return Some(phi_a.min(phi_b));
    }
    if approaching {
        return Some(0.0);
    }
    // Touching and separating (or sliding tangentially): the root at the current position
    // is this contact being left; the other root is the next time the pair meets.
    if nearest_to_zero(phi_a) <= nearest_to_zero(phi_b) {
        Some(phi_b)
    } else {
        Some(phi_a)
    }
}
