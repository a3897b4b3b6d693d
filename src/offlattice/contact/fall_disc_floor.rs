//! A disc falling straight down onto the floor y = 0: it touches at t = yi - ri.

use crate::core::tolerances::CONTACT_TOL;

/// Fall distance to the floor, or None if the disc is below it by more than the tolerance
/// (which the settling never produces).
#[inline]
pub fn fall_disc_floor(yi: f64, ri: f64) -> Option<f64> {
    let t = yi - ri;
    (t >= -CONTACT_TOL).then(|| t.max(0.0))
}

#[cfg(test)]
mod tests {
    #[test]
    fn floor_contact() {
        assert_eq!(super::fall_disc_floor(3.5, 1.0), Some(2.5));
        assert_eq!(super::fall_disc_floor(1.0, 1.0), Some(0.0));
    }
}
