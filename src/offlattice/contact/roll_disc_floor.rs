//! A disc of a rolling fragment meets the floor y = 0.
//!
//! The gap of disc m (centre p0 at θ = 0, radius r_m) on the rolling path ([`RollPath`])
//! is p_y(θ) − r_m, Lipschitz with the path's speed bound at p0.

use super::roll_first_contact::roll_first_contact;
use super::roll_path::RollPath;

/// First θ in [0, `limit`] at which disc (p0, rm) on `path` touches the floor; 0 when it
/// touches now and the motion presses it down; None: no contact.
pub fn roll_disc_floor(path: &RollPath, p0: (f64, f64), rm: f64, limit: f64) -> Option<f64> {
    let gap = |t: f64| path.point(p0, t).1 - rm;
    let rate0 = path.velocity0(p0).1;
    roll_first_contact(gap, path.speed_bound(p0), rate0, limit)
}
