//! A disc falling straight down onto a fixed disc.
//!
//! Disc i (centre (xi, yi), radius ri) moves by (0, -t), t ≥ 0. It touches disc j when
//! (xi - xj)² + (yi - t - yj)² = (ri + rj)², i.e. at the upper root
//! t = yi - yj - sqrt(R² - dx²), provided |dx| < R. A pair whose upper contact point lies
//! above disc i (disc i beside or below disc j) never meets on the way down: its distance
//! only grows, so it is ignored, also when it touches now.

use crate::core::tolerances::CONTACT_TOL;

/// Fall distance t ≥ 0 to the first contact of disc i with disc j, or None if they never
/// meet while i falls. `dx = xi - xj` (the periodic image already chosen by the caller).
#[inline]
pub fn fall_disc_disc(dx: f64, yi: f64, ri: f64, yj: f64, rj: f64) -> Option<f64> {
    let rr = ri + rj;
    let h2 = rr * rr - dx * dx;
    if h2 <= 0.0 {
        return None; // the vertical strips of the two discs do not overlap
    }
    let h = h2.sqrt();
    let t = (yi - yj) - h;
    // t slightly negative (within the tolerance) is a pair touching now and pressed
    // together by the fall: it blocks at once. Further below, disc i is already past the
    // upper root (beside or below disc j) and moving away.
    if t >= -CONTACT_TOL {
        Some(t.max(0.0))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_on_fall_stops_at_sum_of_radii() {
        assert_eq!(
            fall_disc_disc(0.0, 10.0, 1.0, 2.0, 1.5),
            Some(10.0 - 2.0 - 2.5)
        );
    }

    #[test]
    fn oblique_fall_matches_pythagoras() {
        let t = fall_disc_disc(1.2, 5.0, 1.0, 1.0, 1.0).unwrap();
        let y = 5.0 - t;
        assert!(((1.2f64).powi(2) + (y - 1.0).powi(2) - 4.0).abs() < 1e-12);
    }

    #[test]
    fn strips_apart_never_meet() {
        assert_eq!(fall_disc_disc(2.0001, 5.0, 1.0, 1.0, 1.0), None);
    }

    #[test]
    fn disc_beside_or_below_is_ignored() {
        // Disc i at the height of disc j's centre, touching it from the side: falls free.
        assert_eq!(fall_disc_disc(2.0 - 1e-12, 1.0, 1.0, 1.0, 1.0), None);
        assert_eq!(fall_disc_disc(0.0, -5.0, 1.0, 1.0, 1.0), None);
    }

    #[test]
    fn resting_pair_blocks_at_once() {
        let h = (4.0f64 - 1.0).sqrt();
        assert_eq!(fall_disc_disc(1.0, 1.0 + h, 1.0, 1.0, 1.0), Some(0.0));
    }
}
