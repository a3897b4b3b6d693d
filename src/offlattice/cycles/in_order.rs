//! The one loop that settles a run of fragments in their order: the sedimentation of
//! generation 0 (single discs) and the fragments of every cycle. Each fragment is made,
//! with its release drawn, in that order, and settled one after the other (each made just
//! before it settles), on the speculative lanes (a [`LaneBlock`] of fragments made at a
//! time) or in batches (all made first) ([`InOrder`]); every result is committed in the
//! order, after it joined the deposit. Which way it settles changes the bits of a
//! batched settling only (a batch's composition is part of its result); the plain loop and
//! the lanes give the one-by-one order's output.

use super::parallel::{settle_batched, settle_speculatively, InOrder, Speculation};
use crate::offlattice::model::deposit::Deposit;
use crate::offlattice::settle::{settle_into, Contact, Fragment, Outcome, Release, SettlingMethod};

/// How many fragments the lanes get at a time ([`settle_in_order`]'s `lane_block`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LaneBlock {
    /// Every fragment in one call: the cycles. The lanes clone the deposit once per call,
    /// and here it is the generation's new deposit, empty when the call begins; blocks
    /// would clone it again, grown, at every block.
    Whole,
    /// Blocks of about this many discs: the sedimentation of single discs, whose copies
    /// would otherwise be as large as the packing; each block's lanes clone the deposit as
    /// it has grown (cheap beside the dynamics, the only method with lanes there).
    Discs(usize),
}

/// The sedimentation's [`LaneBlock`]: 65,536 discs (about 2 MB of fragments and releases)
/// keep the lanes' pipeline, which drains at a block's end, busy for many fragments
/// between drains. The lanes' output does not depend on where a block ends.
pub const SEDIMENT_BLOCK_DISCS: usize = 1 << 16;

/// What each settled fragment is committed with: its index in the run, the fragment, its
/// outcome, its discs' world positions and contacts, and the deposit it joined.
pub type Committed<'a> =
    dyn FnMut(usize, &Fragment, &Outcome, &[(f64, f64, f64)], &[Contact], &Deposit) + 'a;

/// Settle `n` fragments into `deposit` in order. `next(k, frag)` makes the k-th fragment
/// in `frag` (whose discs it replaces: the storage is reused from block to block, so the
/// sedimentation of single discs allocates nothing per disc) and draws its release; it is
/// called for k = 0, 1, … in that order, so the random draws come in one order whatever
/// the blocks. Lanes take `lane_block` at a time; batches take every fragment at once
/// (which fragments share a batch is part of its result). `order` None settles them one after the other on
/// `settler`; `Lanes(t)` on the first `t` of `lanes` ([`settle_speculatively`]);
/// `Batches(size)` on `settler` ([`settle_batched`]). `commit` sees each fragment, in
/// order, after it joined the deposit.
pub fn settle_in_order(
    settler: &mut dyn SettlingMethod,
    lanes: &mut [Box<dyn SettlingMethod>],
    order: Option<InOrder>,
    lane_block: LaneBlock,
    n: usize,
    next: &mut dyn FnMut(usize, &mut Fragment) -> Release,
    deposit: &mut Deposit,
    commit: &mut Committed,
) -> Speculation {
    let Some(order) = order else {
        // One after the other: one fragment's storage, made and settled in turn (a block
        // would only move every fragment out of the cache between its making and its
        // settling).
        let mut frag = Fragment { discs: Vec::new() };
        for k in 0..n {
            let release = next(k, &mut frag);
            let out = settle_into(settler, &frag, release, deposit);
            commit(k, &frag, &out, settler.world(), settler.contacts(), deposit);
        }
        return Speculation::default();
    };
    let block_discs = match order {
        InOrder::Lanes(_) => match lane_block {
            LaneBlock::Discs(d) => d,
            LaneBlock::Whole => usize::MAX,
        },
        InOrder::Batches(_) => usize::MAX,
    };
    let mut spec = Speculation::default();
    let mut store: Vec<Fragment> = Vec::new();
    let mut releases = Vec::new();
    let mut done = 0;
    while done < n {
        releases.clear();
        let (mut m, mut discs) = (0, 0);
        while done + m < n && (m == 0 || discs < block_discs) {
            if store.len() == m {
                store.push(Fragment { discs: Vec::new() });
            }
            releases.push(next(done + m, &mut store[m]));
            discs += store[m].len();
            m += 1;
        }
        let frags = &store[..m];
        let base = done;
        let mut each = |k: usize,
                        out: &Outcome,
                        world: &[(f64, f64, f64)],
                        contacts: &[Contact],
                        deposit: &Deposit| {
            commit(base + k, &frags[k], out, world, contacts, deposit)
        };
        let s = match order {
            InOrder::Lanes(threads) => {
                settle_speculatively(&mut lanes[..threads], frags, &releases, deposit, &mut each)
            }
            InOrder::Batches(size) => {
                settle_batched(settler, size, frags, &releases, deposit, &mut each)
            }
        };
        spec.add(&s);
        done += frags.len();
    }
    spec
}
