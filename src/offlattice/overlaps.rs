//! Overlaps between given discs (a scene's list or a packing file), periodic images included.

use crate::offlattice::deposit::{Deposit, Disc};
use crate::scene::SceneError;
use crate::tolerances::CONTACT_TOL;

/// Given discs must not overlap (beyond the contact tolerance): name the pair that
/// overlaps most.
pub fn check_no_overlaps(
    discs: &[(f64, f64, f64)],
    width: f64,
    rmax: f64,
) -> Result<(), SceneError> {
    let (overlap, pair) = worst_overlap(discs.iter().copied(), width, rmax);
    match pair {
        Some((i, j)) if overlap > CONTACT_TOL => {
            let (x, y, r) = discs[i];
            Err(SceneError::field(
                &format!("initial[{i}]"),
                format!("({x}, {y}, {r})"),
                format!("no overlap with other discs; overlaps initial[{j}] by {overlap:e}"),
            ))
        }
        _ => Ok(()),
    }
}

/// The largest overlap between any two discs of a packing (0 if none), for checks.
pub fn max_overlap(discs: &[Disc], width: f64, rmax: f64) -> f64 {
    worst_overlap(discs.iter().map(|d| (d.x, d.y, d.r)), width, rmax).0
}

/// The largest overlap (at least 0) between two of the discs, and the pair (later, earlier
/// index) where it is, periodic images included: each disc against those before it, over
/// the deposit grid.
fn worst_overlap(
    discs: impl ExactSizeIterator<Item = (f64, f64, f64)>,
    width: f64,
    rmax: f64,
) -> (f64, Option<(usize, usize)>) {
    let mut dep = Deposit::with_capacity(width, rmax, discs.len());
    let (mut worst, mut pair) = (0.0f64, None);
    for (i, (x, y, r)) in discs.enumerate() {
        dep.for_each_near(x, y, r + rmax, |j, xj, d| {
            let overlap = r + d.r - ((xj - x).powi(2) + (d.y - y).powi(2)).sqrt();
            if overlap > worst {
                (worst, pair) = (overlap, Some((i, j as usize)));
            }
        });
        dep.insert(x, y, r);
    }
    (worst, pair)
}

/// Does a settled fragment (its discs `world`, x unwrapped, deposit indices `first_own`..)
/// break its method's outcome: a disc below the floor by more than `tol`, or overlapping a
/// deposited disc that is not its own by more than `tol`?
pub fn has_violation(
    world: &[(f64, f64, f64)],
    deposit: &Deposit,
    first_own: usize,
    tol: f64,
) -> bool {
    let rmax = deposit.rmax();
    world.iter().any(|&(x, y, r)| {
        let mut bad = y - r < -tol;
        deposit.for_each_near(x, y, r + rmax, |j, xj, d| {
            if (j as usize) < first_own {
                let dist = ((xj - x).powi(2) + (d.y - y).powi(2)).sqrt();
                bad |= r + d.r - dist > tol;
            }
        });
        bad
    })
}
