//! First contact of a gap function along a rolling path, with a pair that may be touching
//! at the start (the convention of the closed-form solvers in [`super`]: a pair pressed
//! together now answers 0, a pair separating now is ignored until it has come clear).

use super::roll_path::first_root;
use crate::core::tolerances::CONTACT_TOL;

/// First θ in [0, `limit`] at which `gap` (Lipschitz with constant `lip`) reaches 0.
/// `rate0` is dgap/dθ at θ = 0 (used only when the pair touches now, gap(0) < CONTACT_TOL):
/// negative, the motion presses the pair and the answer is 0; otherwise the pair is
/// followed until it is clear by CONTACT_TOL and its next meeting is sought from there,
/// unless it first sinks CONTACT_TOL/2 deeper than it started (a tangential start that
/// presses at second order: 0 as well).
pub fn roll_first_contact(
    gap: impl Fn(f64) -> f64,
    lip: f64,
    rate0: f64,
    limit: f64,
) -> Option<f64> {
    let g0 = gap(0.0);
    if g0 >= CONTACT_TOL {
        return first_root(&gap, lip, 0.0, limit);
    }
    if rate0 < 0.0 {
        return Some(0.0);
    }
    let floor = g0.min(0.0) - 0.5 * CONTACT_TOL;
    let sink = first_root(|t| gap(t) - floor, lip, 0.0, limit);
    let clear = first_root(|t| CONTACT_TOL - gap(t), lip, 0.0, limit);
    match (clear, sink) {
        (None, Some(_)) => Some(0.0),
        (None, None) => None, // stays touching within the tolerance over the whole turn
        (Some(tc), Some(ts)) if ts < tc => Some(0.0),
        (Some(tc), _) => first_root(&gap, lip, tc, limit),
    }
}
