//! Overlaps between given discs (a scene's list or a packing file), periodic images included.

use crate::core::error::SceneError;
use crate::core::tolerances::CONTACT_TOL;
use crate::offlattice::model::deposit::{Deposit, Disc};

/// Given discs must not overlap (beyond the contact tolerance): name the first pair found
/// that does (the search stops there: O(N) pairs, see [`search_overlaps`]).
pub fn check_no_overlaps(
    discs: &[(f64, f64, f64)],
    width: f64,
    rmax: f64,
) -> Result<(), SceneError> {
    match search_overlaps(discs, width, rmax, CONTACT_TOL, CONTACT_TOL).beyond {
        Some((i, j, overlap)) => {
            let (x, y, r) = discs[i];
            Err(SceneError::field(
                &format!("initial[{i}]"),
                format!("({x}, {y}, {r})"),
                format!("no overlap with other discs; overlaps initial[{j}] by {overlap:e}"),
            ))
        }
        None => Ok(()),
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

/// Visit every pair of discs whose gap is below `gap_below`, periodic images included, as
/// (later index, earlier index, gap) (gap < 0: an overlap): each disc against those before
/// it, over the deposit grid.
pub fn for_each_near_pair(
    discs: &[(f64, f64, f64)],
    width: f64,
    rmax: f64,
    gap_below: f64,
    mut f: impl FnMut(usize, usize, f64),
) {
    let mut dep = Deposit::with_capacity(width, rmax, discs.len());
    for (i, &(x, y, r)) in discs.iter().enumerate() {
        dep.for_each_near(x, y, r + rmax + gap_below.max(0.0), |j, xj, d| {
            let gap = ((xj - x).powi(2) + (d.y - y).powi(2)).sqrt() - (r + d.r);
            if gap < gap_below {
                f(i, j as usize, gap);
            }
        });
        dep.insert(x, y, r);
    }
}

/// Every pair overlapping by more than `min_overlap`: (later index, earlier index, overlap).
pub fn overlapping_pairs(
    discs: &[(f64, f64, f64)],
    width: f64,
    rmax: f64,
    min_overlap: f64,
) -> Vec<(usize, usize, f64)> {
    let mut out = Vec::new();
    for_each_near_pair(discs, width, rmax, -min_overlap, |i, j, gap| {
        out.push((i, j, -gap))
    });
    out
}

/// What [`search_overlaps`] found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OverlapSearch {
    /// Pairs overlapping by more than `min_overlap` and at most `refuse_above`, in the
    /// order found: (later index, earlier index, overlap).
    pub pairs: Vec<(usize, usize, f64)>,
    /// The first pair found overlapping by more than `refuse_above`, where the search
    /// stopped: (later index, earlier index, overlap).
    pub beyond: Option<(usize, usize, f64)>,
    /// How many pairs were examined (their distance computed): the cost of the search.
    pub pairs_examined: u64,
}

/// Every pair overlapping by more than `min_overlap`, periodic images included, each disc
/// against those before it over the deposit grid, stopping at the first pair that
/// overlaps by more than `refuse_above` (a file is refused for it; the bound below needs
/// `refuse_above < 2 rmin`).
///
/// Why this is O(N) pairs whatever the input: until the search stops, no two of the discs
/// already in the grid overlap by more than `refuse_above`, so the discs shrunk by
/// `refuse_above / 2` are disjoint, and a disc's neighbourhood (the three columns of
/// width `2 rmax` around it, `2 (r + rmax)` high) holds at most as many of them as fit in
/// it by area; a neighbourhood holding more is itself proof of an overlap beyond the limit,
/// found on the first pair examined with the next disc. Duplicated lines stop at the
/// second disc, where collecting every pair before looking at the worst would take
/// quadratic time and memory (20,000 identical atoms: 2·10^8 pairs, 4.7 GB).
pub fn search_overlaps(
    discs: &[(f64, f64, f64)],
    width: f64,
    rmax: f64,
    min_overlap: f64,
    refuse_above: f64,
) -> OverlapSearch {
    let mut out = OverlapSearch::default();
    let mut dep = Deposit::with_capacity(width, rmax, discs.len());
    for (i, &(x, y, r)) in discs.iter().enumerate() {
        dep.for_each_near(x, y, r + rmax, |j, xj, d| {
            if out.beyond.is_some() {
                return;
            }
            out.pairs_examined += 1;
            let overlap = r + d.r - ((xj - x).powi(2) + (d.y - y).powi(2)).sqrt();
            if overlap > refuse_above {
                out.beyond = Some((i, j as usize, overlap));
            } else if overlap > min_overlap {
                out.pairs.push((i, j as usize, overlap));
            }
        });
        if out.beyond.is_some() {
            break;
        }
        dep.insert(x, y, r);
    }
    out
}

/// Overlaps of a packing split by where they are: between discs of one body (fragment of
/// the last cycle: inherited from an imported packing, carried rigidly) or of two bodies
/// (made by the settling, which must never make any).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyOverlaps {
    /// Largest overlap between discs of different bodies (0 if none).
    pub between: f64,
    /// Largest overlap between discs of one body (0 if none).
    pub within: f64,
    /// Pairs of one body overlapping by more than the contact tolerance.
    pub within_pairs: usize,
}

/// [`BodyOverlaps`] of `discs`, `body[i]` the body of disc i.
pub fn overlaps_by_body(discs: &[Disc], body: &[u32], width: f64, rmax: f64) -> BodyOverlaps {
    let list: Vec<(f64, f64, f64)> = discs.iter().map(|d| (d.x, d.y, d.r)).collect();
    let mut out = BodyOverlaps::default();
    for_each_near_pair(&list, width, rmax, 0.0, |i, j, gap| {
        if body[i] == body[j] {
            out.within = out.within.max(-gap);
            out.within_pairs += (-gap > CONTACT_TOL) as usize;
        } else {
            out.between = out.between.max(-gap);
        }
    });
    out
}
