//! A disc of a rolling fragment meets a fixed (deposited) disc.
//!
//! The fragment's disc m (centre p0 at θ = 0, radius r_m) follows the rolling path
//! ([`RollPath`]); the gap to disc n (centre X, radius r_n) is |p(θ) − X| − (r_m + r_n),
//! Lipschitz with the path's speed bound at p0. Its first root: [`roll_first_contact`].

use super::roll_first_contact::roll_first_contact;
use super::roll_path::RollPath;

/// First θ in [0, `limit`] at which disc (p0, rm) on `path` touches the fixed disc
/// (x, rn); 0 when they touch now and the motion presses them; None: no contact.
pub fn roll_disc_disc(
    path: &RollPath,
    p0: (f64, f64),
    rm: f64,
    x: (f64, f64),
    rn: f64,
    limit: f64,
) -> Option<f64> {
    let rr = rm + rn;
    let gap = |t: f64| {
        let p = path.point(p0, t);
        (p.0 - x.0).hypot(p.1 - x.1) - rr
    };
    let v = path.velocity0(p0);
    let (nx, ny) = (p0.0 - x.0, p0.1 - x.1);
    let d = nx.hypot(ny);
    let rate0 = if d > 0.0 {
        (nx * v.0 + ny * v.1) / d
    } else {
        -1.0
    };
    roll_first_contact(gap, path.speed_bound(p0), rate0, limit)
}
