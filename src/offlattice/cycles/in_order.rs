//! The one loop that settles a run of fragments in their order: the sedimentation of
//! generation 0 (single discs) and the fragments of every cycle. Each fragment is made,
//! with its release drawn, in that order, a block at a time, and settled one after the
//! other, on the speculative lanes or in batches ([`InOrder`]); every result is committed
//! in the order, after it joined the deposit. Which way it settles changes the bits of a
//! batched settling only (a batch's composition is part of its result); the plain loop and
//! the lanes give the one-by-one order's output.

use super::parallel::{settle_batched, settle_speculatively, InOrder, Speculation};
use crate::offlattice::model::deposit::Deposit;
use crate::offlattice::settle::{settle_into, Contact, Fragment, Outcome, Release, SettlingMethod};

/// Discs the lanes get ahead of the settling at most (one block): their fragments and
/// releases are drawn a block at a time so that neither the sedimentation of 10^6 discs
/// nor a generation of large fragments holds a second copy of the packing; 65,536 discs
/// (about 2 MB) keep the lanes' pipeline, which drains at a block's end, full for about
/// 0.1 s of settling between drains. The lanes' output does not depend on where a block
/// ends; batches take every fragment in one block, as their output does.
pub const BLOCK_DISCS: usize = 1 << 16;

/// What each settled fragment is committed with: its index in the run, the fragment, its
/// outcome, its discs' world positions and contacts, and the deposit it joined.
pub type Committed<'a> =
    dyn FnMut(usize, &Fragment, &Outcome, &[(f64, f64, f64)], &[Contact], &Deposit) + 'a;

/// Settle `n` fragments into `deposit` in order. `next(k, frag)` makes the k-th fragment
/// in `frag` (whose discs it replaces: the storage is reused from block to block, so the
/// sedimentation of single discs allocates nothing per disc) and draws its release; it is
/// called for k = 0, 1, … in that order, so the random draws come in one order whatever
/// the blocks. `order` None settles them one after the other on
/// `settler`; `Lanes(t)` on the first `t` of `lanes` ([`settle_speculatively`]);
/// `Batches(size)` on `settler` ([`settle_batched`]). `commit` sees each fragment, in
/// order, after it joined the deposit.
pub fn settle_in_order(
    settler: &mut dyn SettlingMethod,
    lanes: &mut [Box<dyn SettlingMethod>],
    order: Option<InOrder>,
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
        InOrder::Batches(_) => usize::MAX,
        InOrder::Lanes(_) => BLOCK_DISCS,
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
