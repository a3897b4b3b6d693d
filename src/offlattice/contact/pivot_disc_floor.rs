//! A disc orbiting a pivot meets the floor.
//!
//! Disc i has centre P + u, |u| = d, polar angle a; turning by sense·φ its height is
//! P.y + d sin(a + sense·φ). It touches the floor y = 0 where its centre is at height ri:
//! sin θ = κ = (ri − P.y) / d, θ = asin κ or π − asin κ. |κ| > 1: it never comes down to
//! the floor (or never rises off it).

use super::{angle_to, first_root};
use crate::core::tolerances::CONTACT_TOL;
use std::f64::consts::PI;

/// First turning angle φ in [0, 2π) at which the disc of radius `ri` at P + u touches the
/// floor, turning about P = (·, `py`) in `sense`.
pub fn pivot_disc_floor(u: (f64, f64), py: f64, ri: f64, sense: f64) -> Option<f64> {
    let d = (u.0 * u.0 + u.1 * u.1).sqrt();
    if d == 0.0 {
        return None;
    }
    let touching = (py + u.1 - ri).abs() < CONTACT_TOL;
    if touching {
        // κ = ±1 within the tolerance (the disc touching the floor straight below or above
        // the pivot): the roots are ill-conditioned, decide from the heights (see
        // `pivot_disc_disc`).
        if py - d > ri - CONTACT_TOL {
            return None; // at its lowest now: any turn lifts it off the floor
        }
        if py + d < ri + CONTACT_TOL {
            return Some(0.0); // at its highest now: any turn presses it into the floor
        }
    }
    let kappa = (ri - py) / d;
    if !(-1.0..=1.0).contains(&kappa) {
        return None;
    }
    let theta_c = kappa.asin();
    let a = u.1.atan2(u.0);
    let phi1 = angle_to(a, theta_c, sense);
    let phi2 = angle_to(a, PI - theta_c, sense);
    // dy/dφ = sense · d cos a = sense · u.x: pressed into the floor when negative.
    let approaching = sense * u.0 < 0.0;
    first_root(phi1, phi2, touching, approaching)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn swing_down_to_the_floor() {
        // Pivot at height 2, disc of radius 1 level with it at distance 2: turning
        // clockwise it touches the floor when 2 + 2 sin(-φ) = 1, φ = 30°.
        let phi = pivot_disc_floor((2.0, 0.0), 2.0, 1.0, -1.0).unwrap();
        assert!((phi - PI / 6.0).abs() < 1e-12, "{phi}");
        // Starting straight above the pivot: 2 + 2 cos φ = 1, φ = 120°.
        let phi = pivot_disc_floor((0.0, 2.0), 2.0, 1.0, -1.0).unwrap();
        assert!((phi - (FRAC_PI_2 + PI / 6.0)).abs() < 1e-12, "{phi}");
    }

    #[test]
    fn too_high_never_reaches() {
        assert_eq!(pivot_disc_floor((1.0, 0.0), 5.0, 1.0, 1.0), None);
    }
}
