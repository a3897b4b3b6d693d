//! Static equilibrium of a fragment on its contacts: the force-balance predicate that both
//! a settling method (Dynamics, before it freezes a sleeping body) and the checks
//! (`crate::offlattice::checks::equilibrium`, which re-exports it) use. It sits here, at the
//! seam's level, because a method may not import `checks/` (docs/architecture.md); the
//! checks' independent judge of the dynamics' rests is the brute force over contact-force
//! vertices in `crate::offlattice::checks::vertex_balance`, which shares no code with it.
//!
//! Given the fragment's contacts at its final pose (point and inward normal, from the
//! geometry), do non-negative contact forces exist that balance its weight and the torque
//! about its centre of mass (COM)?
//!
//! - Frictionless (μ = 0): normal forces only; contact i adds the column
//!   (n_i, (p_i − c) × n_i).
//! - Coulomb friction μ: the force at contact i lies in the cone |f_t| ≤ μ f_n, which in
//!   2D is exactly the non-negative combinations of its two edge rays n_i ± μ t_i; each
//!   adds a column.
//!
//! With the weight normalised to 1 (pointing down), balance reads A f = b = (0, 1, 0),
//! f ≥ 0. It is solved as non-negative least squares (Lawson & Hanson 1974, chapter 23:
//! [`nnls`]), and the fragment is in equilibrium when the residual |A f − b| is at most
//! [`EQUILIBRIUM_TOL`] (forces in units of the weight, torques in weight × mean radius).
//! `tests/oracles/offlattice_equilibrium.rs` checks it on hand-worked cases and against a brute
//! force over every subset of at most three columns (Carathéodory: a point of a cone in
//! R³ is a non-negative combination of at most three of its generators).

use super::Contact;
use crate::core::nnls::nnls;

/// Largest residual of the force and torque balance (in units of the weight and of weight
/// × mean radius) that still counts as balanced. The kinematic rule's geometry is exact to
/// ~1e-12 and the NNLS solve to ~1e-14, so an exact rest state passes by orders of
/// magnitude; a COM one 1e-6 radius beside a single support fails, as it should to the
/// precision of the contacts. Dynamics poses carry contact-normal errors of order the
/// resting penetration (1e-4); their check uses [`equilibrium_tol_for`].
pub const EQUILIBRIUM_TOL: f64 = 1e-6;

/// The residual tolerance for contacts located to within `contact_tol` (a dynamics pose):
/// a normal tilted by δ/r changes the torque by ~δ, so the tolerance is the contact
/// tolerance itself, and never below [`EQUILIBRIUM_TOL`].
pub fn equilibrium_tol_for(contact_tol: f64) -> f64 {
    contact_tol.max(EQUILIBRIUM_TOL)
}

/// One contact as the balance sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Support {
    /// Contact point (world).
    pub point: (f64, f64),
    /// Unit normal pointing into the fragment (the direction a normal force pushes it).
    pub normal: (f64, f64),
}

/// The supports of a fragment (discs `world`, x unwrapped) from its contacts: the floor
/// pushes up at the disc's lowest point; a deposited disc pushes along the line of centres.
pub fn supports_from_contacts(world: &[(f64, f64, f64)], contacts: &[Contact]) -> Vec<Support> {
    contacts
        .iter()
        .filter_map(|c| {
            let (x, y, r) = world[c.disc];
            match c.with {
                None => Some(Support {
                    point: (x, y - r),
                    normal: (0.0, 1.0),
                }),
                Some((_, xj, yj)) => {
                    let (dx, dy) = (x - xj, y - yj);
                    let d = (dx * dx + dy * dy).sqrt();
                    if d == 0.0 {
                        return None; // concentric: no direction, no force
                    }
                    let n = (dx / d, dy / d);
                    Some(Support {
                        point: (x - n.0 * r, y - n.1 * r),
                        normal: n,
                    })
                }
            }
        })
        .collect()
}

/// The columns of the balance: one per contact (μ = 0) or two (the friction cone's
/// edge rays n ± μ t), each (force x, force y, torque about the COM).
pub fn balance_columns(com: (f64, f64), supports: &[Support], mu: f64) -> Vec<[f64; 3]> {
    let mut cols = Vec::with_capacity(supports.len() * 2);
    for s in supports {
        let arm = (s.point.0 - com.0, s.point.1 - com.1);
        let col = |f: (f64, f64)| [f.0, f.1, arm.0 * f.1 - arm.1 * f.0];
        if mu == 0.0 {
            cols.push(col(s.normal));
        } else {
            let t = (-s.normal.1, s.normal.0);
            cols.push(col((s.normal.0 + mu * t.0, s.normal.1 + mu * t.1)));
            cols.push(col((s.normal.0 - mu * t.0, s.normal.1 - mu * t.1)));
        }
    }
    cols
}

/// The right-hand side: contact forces carry the unit weight, and no net torque.
pub const WEIGHT_BALANCE: [f64; 3] = [0.0, 1.0, 0.0];

/// The smallest residual |A f − b| over f ≥ 0 of the balance of a fragment with COM
/// `com` on `supports` with friction `mu`.
pub fn balance_residual(com: (f64, f64), supports: &[Support], mu: f64) -> f64 {
    let cols = balance_columns(com, supports, mu);
    let (_, res) = nnls(&cols, WEIGHT_BALANCE);
    res
}

/// Is the fragment in static equilibrium (residual at most `tol`)?
pub fn in_equilibrium(com: (f64, f64), supports: &[Support], mu: f64, tol: f64) -> bool {
    balance_residual(com, supports, mu) <= tol
}
