//! Where a rolling fragment's centre of mass comes over (or under) its contact point.
//!
//! Rolling without slipping, the body turns about the contact point with its support (the
//! instantaneous centre), so the COM's height changes at the rate ω·(x_COM − x_contact):
//! rolling in the sense that lowers the COM, it descends until x_COM = x_contact, the
//! bottom of its path, where it is at rest on that one contact (by rule 3 when the COM is
//! above the contact point; hanging when below).

use super::roll_path::{first_root, RollPath};

/// First θ in [0, `limit`] at which the COM (at `com` for θ = 0) is straight above or below
/// the contact point; None if not within `limit`.
pub fn roll_com_over_contact(path: &RollPath, com: (f64, f64), limit: f64) -> Option<f64> {
    let cp0 = path.contact_point(0.0);
    let side = (com.0 - cp0.0).signum();
    let f = |t: f64| {
        let tr = path.at(t);
        let c = path.carry(com, tr);
        side * (c.0 - path.contact_point(t).0)
    };
    // The contact point moves at r_j per unit θ on a disc (it is on the segment Q c_i at
    // r_j from Q), at r_i on the floor (below c_i).
    let cp_speed = match path.support {
        Some((_, _, rj)) => rj,
        None => path.ri,
    };
    first_root(f, path.speed_bound(com) + cp_speed, 0.0, limit)
}
