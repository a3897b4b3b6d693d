//! Rule variant: **rolling without slipping** (scene `settling: Rolling`).
//!
//! The same rule as [`crate::offlattice::settle`] (fall to the first contact; at rest by
//! rule 3 when the COM's x lies between the leftmost and rightmost contact point), but the
//! motion on a support is rolling without slipping instead of the pivot about the support
//! disc's centre:
//!
//! - on a deposited disc of radius r_j, the fragment's disc of radius r_i keeps touching it
//!   while the body turns by (r_i + r_j)/r_i times the angle its centre sweeps about the
//!   support's centre; on the floor it rolls along the floor (the body turns by dx / r_i);
//! - the sense is the one that lowers the COM: the body turns about the contact point (the
//!   instantaneous centre), so the COM descends while it is beside the contact point;
//! - the roll ends at the first of (a) a new contact ([`roll_disc_disc`],
//!   [`roll_disc_floor`]: conservative Lipschitz bound and bisection to 1e-12 along the
//!   non-circular path) → rule 3 again; (b) roll-off: the contact normal turning horizontal
//!   → the fragment falls again; (c) the COM straight above the contact point (at rest on it
//!   by rule 3, [`Rest::Stable`](super::Rest::Stable)) or straight below
//!   ([`Rest::Hanging`](super::Rest::Hanging))
//!   ([`roll_com_over_contact`]);
//! - the supports tried, outermost on the COM's side first, are those of the default rule
//!   (the floor, or a deposited disc whose centre is below the fragment's disc's); there is
//!   no own-disc pivot (a disc wedged in a pocket cannot turn about its own centre without
//!   slipping), so a fragment whose every roll is blocked at once is jammed (counted, and
//!   hooked when one of its contacts does not support it), as in the default rule;
//! - `max_pivot_steps` caps the rolls (counted in `pivots`; `own_disc_pivots` stays 0).
//!
//! The rule's loop is the default rule's own ([`Rule::settle_with`], with the closed-form
//! geometry); this file is its motion on a support, [`Roll`].

use crate::core::tolerances::CONTACT_TOL;
use crate::offlattice::contact::roll_com_over_contact::roll_com_over_contact;
use crate::offlattice::contact::roll_disc_disc::roll_disc_disc;
use crate::offlattice::contact::roll_disc_floor::roll_disc_floor;
use crate::offlattice::contact::roll_path::RollPath;
use crate::offlattice::model::deposit::Deposit;
use crate::offlattice::settle::kinematic::{ClosedForm, Move, Rule, SupportMotion, Touching};
use crate::offlattice::settle::{Contact, Pose};
use std::f64::consts::{PI, TAU};

/// Arc length (mean radii) that the fastest disc of a rolling fragment may sweep per search
/// window: only deposited discs near each disc's window are solved. Any positive value
/// gives the same contacts; it only sets the cost.
pub const ROLL_WINDOW_ARC: f64 = 4.0;

/// The rolling settler: the rule with [`Roll`] on a support, and its scratch buffers.
pub type Roller = Rule<Roll>;

impl Roller {
    /// A rolling settler capped at `max_steps` rolls.
    pub fn new(max_steps: u32) -> Self {
        Rule::with_motion(max_steps, Roll)
    }
}

/// Step 4's motion in this variant: rolling without slipping on the support. Its first new
/// contact is found in closed form ([`roll_sweep`]), so it pairs with the closed-form
/// geometry only.
#[derive(Clone, Copy, Debug)]
pub struct Roll;

impl SupportMotion<ClosedForm> for Roll {
    /// One roll on the support of contact `c`; `pose` is updated. (The sense follows from
    /// the COM's side of the contact point, so `side` is not needed.)
    fn on_support(
        &mut self,
        _geo: &mut ClosedForm,
        at: &Touching,
        pose: &mut Pose,
        c: &Contact,
        _side: f64,
    ) -> Move {
        let deposit = at.deposit;
        let me = at.world[c.disc];
        let support = c
            .with
            .map(|(j, x, y)| (x, y, deposit.discs()[j as usize].r));
        let dx = pose.x - c.x;
        if dx == 0.0 {
            return Move::Blocked; // the COM over the contact: rule 3 holds already
        }
        let path = RollPath {
            support,
            ci: (me.0, me.1),
            ri: me.2,
            sense: -dx.signum(),
        };
        // (b) roll-off: the centre's polar angle about Q reaches 0 or π.
        let phi_roll = match support {
            Some((qx, qy, _)) => {
                let a = (me.1 - qy).atan2(me.0 - qx);
                if a > 0.0 && a < PI {
                    if path.sense < 0.0 {
                        a
                    } else {
                        PI - a
                    }
                } else {
                    0.0 // not a supporting contact (excluded before): leaves at once
                }
            }
            None => f64::INFINITY,
        };
        // (c) the COM over (under) the contact point: within a half orbit on a disc, a
        // full body turn on the floor.
        let search = if support.is_some() { phi_roll } else { TAU };
        let phi_bottom =
            roll_com_over_contact(&path, (pose.x, pose.y), search).unwrap_or(f64::INFINITY);
        let limit = phi_roll.min(phi_bottom);
        let phi_hit = roll_sweep(&path, at.world, c, limit, deposit);
        if phi_hit == 0.0 {
            return Move::Blocked;
        }
        let phi = phi_hit.min(limit);
        let com = path.point((pose.x, pose.y), phi);
        pose.x = com.0;
        pose.y = com.1;
        pose.angle += path.sense * path.k() * phi;
        if phi_hit <= limit {
            Move::Contact
        } else if phi_bottom <= phi_roll {
            Move::Bottom
        } else {
            Move::RollOff
        }
    }

    /// False: a disc wedged in a pocket cannot turn about its own centre without slipping.
    fn own_disc_pivot(&self) -> bool {
        false
    }
}

/// First θ in [0, `limit`] at which a disc of the fragment (`world`), rolling on `path`,
/// touches a deposited disc or the floor; 0 if a contact is pressed at once; above `limit`
/// (infinite) if none. The rolling disc and its support are skipped (they stay touching).
/// The path is searched in windows of θ over which no disc moves more than
/// [`ROLL_WINDOW_ARC`]; only deposited discs in reach of each disc's window are solved.
pub fn roll_sweep(
    path: &RollPath,
    world: &[(f64, f64, f64)],
    c: &Contact,
    limit: f64,
    deposit: &Deposit,
) -> f64 {
    let rmax = deposit.rmax();
    let skip = c.with.map(|(j, _, _)| j);
    let mut best = f64::INFINITY;
    // The floor, over the whole roll.
    for (m, &(x, y, r)) in world.iter().enumerate() {
        if c.with.is_none() && m == c.disc {
            continue; // rolling on the floor
        }
        if let Some(t) = roll_disc_floor(path, (x, y), r, limit.min(best)) {
            best = best.min(t);
        }
    }
    if best == 0.0 {
        return 0.0;
    }
    let lmax = world
        .iter()
        .map(|&(x, y, _)| path.speed_bound((x, y)))
        .fold(0.0f64, f64::max);
    let window = (ROLL_WINDOW_ARC / lmax.max(1e-300)).min(1.0);
    let mut a = 0.0f64;
    while a < limit {
        let b = (a + window).min(limit);
        for (m, &(x, y, r)) in world.iter().enumerate() {
            let p = path.point((x, y), a);
            let reach = path.speed_bound((x, y)) * (b - a) + r + rmax + CONTACT_TOL;
            deposit.for_each_in_box(
                p.0 - reach,
                p.0 + reach,
                p.1 - reach,
                p.1 + reach,
                |j, xj, d| {
                    if m == c.disc && Some(j) == skip {
                        return;
                    }
                    let end = b.min(best);
                    if let Some(t) = roll_disc_disc(path, (x, y), r, (xj, d.y), d.r, end) {
                        // Pairs touching now are judged over the whole window from 0.
                        if t < best {
                            best = t;
                        }
                    }
                },
            );
            if best == 0.0 {
                return 0.0;
            }
        }
        if best <= b {
            break;
        }
        a = b;
    }
    best
}
