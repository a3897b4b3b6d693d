//! A disc orbiting a pivot meets a fixed disc (law of cosines).
//!
//! Disc i has centre P + u, disc j centre P + v, relative to the pivot P. The fragment
//! turns rigidly about P by the signed angle sense·φ, φ ≥ 0, so |u| = d stays fixed and
//! the polar angle of u goes from a to a + sense·φ. With D = |v| and b its polar angle the
//! centre distance obeys
//!     dist² = d² + D² − 2 d D cos(θ),   θ = a + sense·φ − b,
//! so the pair touches (dist = R = ri + rj) where cos θ = κ = (d² + D² − R²) / (2 d D),
//! at θ = ±acos κ. |κ| > 1: the circles of radius d and D about P never bring the discs
//! within R (no contact whatever the angle). The first contact is the smallest φ ≥ 0 that
//! reaches either root; a pair touching now is handled as in [`super`].

use super::{angle_to, first_root};
use crate::core::tolerances::CONTACT_TOL;

/// First turning angle φ in [0, 2π) at which disc i (centre P + u) touches disc j (centre
/// P + v), turning in `sense` (+1 counter-clockwise, −1 clockwise); `rr` = ri + rj.
pub fn pivot_disc_disc(u: (f64, f64), v: (f64, f64), rr: f64, sense: f64) -> Option<f64> {
    let d2 = u.0 * u.0 + u.1 * u.1;
    let dd2 = v.0 * v.0 + v.1 * v.1;
    let d = d2.sqrt();
    let dd = dd2.sqrt();
    if d == 0.0 || dd == 0.0 {
        return None; // disc i on the pivot does not move; disc j on the pivot is the pivot
    }
    let dx = u.0 - v.0;
    let dy = u.1 - v.1;
    let dist = (dx * dx + dy * dy).sqrt();
    let touching = (dist - rr).abs() < CONTACT_TOL;
    if touching {
        // κ = ±1 within the tolerance: the pair touches on the line through the pivot
        // (tests/regressions/a_collinear_touching_pair_does_not_stop_the_turn.rs). There
        // the roots ±acos κ are ill-conditioned (κ = 1 − 1e-16 gives ±1e-8) and the sign of
        // the cross product below is rounding, so decide from the distances instead.
        if (d - dd).abs() > rr - CONTACT_TOL {
            // Closest approach |d − D| now: any turn separates the pair, and it never
            // comes closer than the tolerance (its next meeting is a full turn away).
            return None;
        }
        if d + dd < rr + CONTACT_TOL {
            // Farthest apart now: any turn presses the pair together.
            return Some(0.0);
        }
    }
    let kappa = (d2 + dd2 - rr * rr) / (2.0 * d * dd);
    if !(-1.0..=1.0).contains(&kappa) {
        return None;
    }
    let theta_c = kappa.acos();
    // θ0 = a − b, the angle from v to u, from one atan2 of their cross and dot products.
    let theta0 = (v.0 * u.1 - v.1 * u.0).atan2(v.0 * u.0 + v.1 * u.1);
    let phi_plus = angle_to(theta0, theta_c, sense);
    let phi_minus = angle_to(theta0, -theta_c, sense);
    // d(dist²)/dφ = 2 d D sense sin θ0: the pair is pressed together when it is negative.
    // Written with the cross product of u and v (sin θ0 · d · D = v × u) to avoid
    // the rounding of the angles.
    let cross = v.0 * u.1 - v.1 * u.0;
    let approaching = sense * cross < 0.0;
    first_root(phi_plus, phi_minus, touching, approaching)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn rot(p: (f64, f64), a: f64) -> (f64, f64) {
        (p.0 * a.cos() - p.1 * a.sin(), p.0 * a.sin() + p.1 * a.cos())
    }

    fn dist(a: (f64, f64), b: (f64, f64)) -> f64 {
        ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt()
    }

    #[test]
    fn quarter_turn_onto_a_disc() {
        // Disc i at (2, 0) from P turns counter-clockwise; disc j (same radius 1) sits at
        // angle 90° + the angle subtended by contact: 2·asin(1/2) = 60° short of it.
        let v = (0.0, 2.0);
        let phi = pivot_disc_disc((2.0, 0.0), v, 2.0, 1.0).unwrap();
        assert!((phi - (FRAC_PI_2 - PI / 3.0)).abs() < 1e-12, "{phi}");
        assert!((dist(rot((2.0, 0.0), phi), v) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn clockwise_reaches_the_other_root() {
        let v = (0.0, 2.0);
        let phi = pivot_disc_disc((2.0, 0.0), v, 2.0, -1.0).unwrap();
        // Clockwise from 0° the disc must go round to 90° + 60° = 150°: 210° of turning.
        assert!(
            (phi - (2.0 * PI - (FRAC_PI_2 + PI / 3.0))).abs() < 1e-12,
            "{phi}"
        );
    }

    #[test]
    fn out_of_reach_pair_never_meets() {
        assert_eq!(pivot_disc_disc((1.0, 0.0), (10.0, 0.0), 2.0, 1.0), None);
    }

    #[test]
    fn touching_pair_pressed_together_blocks_at_zero() {
        // Disc i at (2,0), disc j touching it at angle 60° from P, both at distance 2.
        let v = rot((2.0, 0.0), PI / 3.0);
        assert_eq!(pivot_disc_disc((2.0, 0.0), v, 2.0, 1.0), Some(0.0));
        // Turning the other way separates them: next contact after a full turn less 120°.
        let phi = pivot_disc_disc((2.0, 0.0), v, 2.0, -1.0).unwrap();
        assert!((phi - (2.0 * PI - 2.0 * PI / 3.0)).abs() < 1e-12, "{phi}");
    }

    #[test]
    fn collinear_touching_pair_is_left_by_either_turn() {
        // Disc i at distance 2 from P, disc j on the same ray at 4, touching (R = 2): the
        // distance is smallest now, either sense separates them. Rays at many angles, so
        // that κ rounds to 1 − ε, and 1 + ε, and 1.
        for k in 0..100 {
            let a = 0.0628 * k as f64;
            let (c, s) = (a.cos(), a.sin());
            for sense in [1.0, -1.0] {
                let phi = pivot_disc_disc((2.0 * c, 2.0 * s), (4.0 * c, 4.0 * s), 2.0, sense);
                assert_eq!(phi, None, "ray {a}, sense {sense}");
            }
        }
    }
}
