//! The speculative parallel settling of `settling: Dynamics(parallel: true)` (issue 16):
//! the fragments of a generation (or the discs of the sedimentation) settled in batches,
//! one fragment per lane (thread) at once, each speculative result kept only when nothing
//! committed before it could have changed a bit of it, so that the output is the
//! sequential loop's for any number of threads.

use crate::io::output::thread_cpu_seconds;
use crate::offlattice::model::deposit::Deposit;
use crate::offlattice::settle::{
    settle_into, Cancel, Contact, Footprint, Fragment, Outcome, Release, SettlingMethod,
};
use crate::scene::{OffLatticeScene, Settling};

/// The number of lanes a scene's settling runs on: the run's threads (rayon's pool), if the
/// scene asks for the parallel settling and there is more than one; None: the plain loop.
pub fn lanes_for(scene: &OffLatticeScene) -> Option<usize> {
    let asked = matches!(&scene.settling, Settling::Dynamics(p) if p.parallel);
    let threads = rayon::current_num_threads();
    (asked && threads > 1).then_some(threads)
}

/// How the fragments of a generation (or the discs of the sedimentation) are settled,
/// when not simply one after the other.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InOrder {
    /// Speculatively on this many lanes ([`settle_speculatively`]).
    Lanes(usize),
    /// In batches of at most this many fragments at once ([`settle_batched`]).
    Batches(usize),
}

/// The scene's way of settling in order: its batches (whatever the threads: the batch's
/// composition is part of the result), else its lanes; None: one after the other.
pub fn in_order_for(scene: &OffLatticeScene) -> Option<InOrder> {
    match &scene.settling {
        Settling::Dynamics(p) if p.batch > 0 => Some(InOrder::Batches(p.batch as usize)),
        _ => lanes_for(scene).map(InOrder::Lanes),
    }
}

/// What is committed of a fragment settled in order: its index, outcome, world positions
/// and contacts, and the deposit it has just joined.
pub type Commit<'a> = dyn FnMut(usize, &Outcome, &[(f64, f64, f64)], &[Contact], &Deposit) + 'a;

/// Settle `frags` (released at `releases`) in order into `deposit` in batches of at most
/// `size` by `method` ([`SettlingMethod::settle_batch`]): each batch settles the next
/// fragments at once on the deposit as it is, none meeting another; then they are
/// committed in order, each kept only if nothing committed before it since the batch
/// began could have changed what its settling read ([`still_valid`]: the deposit's top is
/// the same and no new disc lies in a column its searches visited), so that the deposit
/// it settled on was, inside its footprint, the one the one-by-one order gives it. The
/// first that is not ends the batch; the next batch starts with it. Which fragments share
/// a batch depends on the order and `size` only, so the output is the same on any number
/// of threads. A method that cannot batch settles one at a time (`settle_into`).
pub fn settle_batched(
    method: &mut dyn SettlingMethod,
    size: usize,
    frags: &[Fragment],
    releases: &[Release],
    deposit: &mut Deposit,
    commit: &mut Commit,
) -> Speculation {
    assert!(size > 0, "a batch holds at least one fragment");
    assert_eq!(frags.len(), releases.len());
    let mut spec = Speculation::default();
    let mut n = 0;
    while n < frags.len() {
        let m = size.min(frags.len() - n);
        let (snap_len, snap_top) = (deposit.len(), deposit.top());
        let t = thread_cpu_seconds();
        let Some(outs) = method.settle_batch(&frags[n..n + m], &releases[n..n + m], deposit) else {
            for k in n..frags.len() {
                let out = settle_into(method, &frags[k], releases[k], deposit);
                commit(k, &out, method.world(), method.contacts(), deposit);
            }
            return spec;
        };
        let secs = thread_cpu_seconds() - t;
        spec.batches += 1;
        spec.speculated += (m - 1) as u64;
        spec.lane_seconds += secs;
        spec.critical_seconds += secs;
        for (i, b) in outs.iter().enumerate() {
            if i > 0 && !spec.keeps(b.footprint, deposit, snap_len, snap_top, m - i - 1) {
                break;
            }
            for &(x, y, r) in &b.world {
                deposit.insert(x, y, r);
            }
            commit(n, &b.outcome, &b.world, &b.contacts, deposit);
            n += 1;
        }
    }
    spec
}

/// How the speculative parallel settling went ([`settle_speculatively`]): figures that
/// depend on the number of lanes (never the output), for the tests and the benchmark.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Speculation {
    /// Batches settled at once (one per lane, the first of each exact).
    pub batches: u64,
    /// Fragments settled speculatively (by a lane other than the first of a batch).
    pub speculated: u64,
    /// Speculative results kept: nothing committed since their snapshot could change them.
    pub accepted: u64,
    /// Rejected (settled again): a fragment committed before raised the deposit's top.
    pub rejected_top: u64,
    /// Rejected (settled again): a disc committed before lies in a column they searched.
    pub rejected_columns: u64,
    /// Rejected (settled again): the method did not report what it read.
    pub rejected_unknown: u64,
    /// Speculative results after a rejected one in their batch, dropped unexamined (they
    /// are settled again in the next batch).
    pub dropped: u64,
    /// CPU seconds of every settling of every lane (the threads' own clocks: time spent
    /// waiting for a core on a loaded machine is not counted).
    pub lane_seconds: f64,
    /// Sum over the batches of the CPU seconds of the batch's slowest lane (a speculation
    /// stopped under way counted until it stopped): an estimate of the elapsed
    /// time of the settling on a machine with a free core per lane (a timing, like the one
    /// above, for the benchmark).
    pub critical_seconds: f64,
}

impl Speculation {
    /// Is a speculative result with `footprint`, settled on the deposit when it held
    /// `snap_len` discs under the top `snap_top`, still valid ([`still_valid`])? Counted
    /// as kept, or as rejected for its reason with the `behind` results after it in its
    /// batch dropped.
    fn keeps(
        &mut self,
        footprint: Option<Footprint>,
        deposit: &Deposit,
        snap_len: usize,
        snap_top: f64,
        behind: usize,
    ) -> bool {
        match still_valid(footprint, deposit, snap_len, snap_top) {
            Ok(()) => {
                self.accepted += 1;
                true
            }
            Err(why) => {
                match why {
                    Stale::Top => self.rejected_top += 1,
                    Stale::Columns => self.rejected_columns += 1,
                    Stale::Unknown => self.rejected_unknown += 1,
                }
                self.dropped += behind as u64;
                false
            }
        }
    }

    pub fn add(&mut self, o: &Speculation) {
        self.batches += o.batches;
        self.speculated += o.speculated;
        self.accepted += o.accepted;
        self.rejected_top += o.rejected_top;
        self.rejected_columns += o.rejected_columns;
        self.rejected_unknown += o.rejected_unknown;
        self.dropped += o.dropped;
        self.lane_seconds += o.lane_seconds;
        self.critical_seconds += o.critical_seconds;
    }
}

/// Why a speculative result is not kept.
enum Stale {
    Top,
    Columns,
    Unknown,
}

/// Is a result computed on the deposit as it was when it held `snap_len` discs and had the
/// top `snap_top` still the one the deposit gives now? Yes when the top is the same (the
/// release height, and the corridor's surface probe, read it) and none of the discs added
/// since lies in a column that a search over the result's footprint visits: every read of
/// the settling then returns what it returned (in the same order), so the settling repeats
/// bit for bit.
fn still_valid(
    footprint: Option<Footprint>,
    deposit: &Deposit,
    snap_len: usize,
    snap_top: f64,
) -> Result<(), Stale> {
    if deposit.top() != snap_top {
        return Err(Stale::Top);
    }
    let Some(fp) = footprint else {
        return Err(Stale::Unknown);
    };
    if (snap_len..deposit.len()).any(|j| deposit.search_visits(fp.xlo, fp.xhi, j as u32)) {
        return Err(Stale::Columns);
    }
    Ok(())
}

/// Settle `frags` (released at `releases`) in order into `deposit`, speculatively in
/// parallel on the lanes `lanes` (one settling method each): each batch settles the next
/// `lanes.len()` fragments at once on the deposit as it is, the first exactly, the others
/// speculatively (on a deposit without the fragments ahead of them in the batch). Then
/// they are committed in order: a speculative result is kept only if nothing committed
/// since its snapshot could have changed it ([`Footprint`]: the deposit's top is the same
/// and no new disc lies in a column its searches visited); the first that is not ends the
/// batch, and the next batch starts with it (settled exactly, on the deposit as it is
/// then). Every result kept is therefore bit for bit what the method gives settling the
/// fragments one after the other in a fresh state each (`settle_into` in order), for any
/// number of lanes, provided the method reports a footprint only for a settling that
/// depends on nothing else (a Dynamics world per fragment). `commit` is called for each
/// fragment in order, after its discs joined the deposit, with its index, its outcome and
/// the world positions and contacts of the lane that settled it.
pub fn settle_speculatively(
    lanes: &mut [Box<dyn SettlingMethod>],
    frags: &[Fragment],
    releases: &[Release],
    deposit: &mut Deposit,
    commit: &mut Commit,
) -> Speculation {
    use rayon::prelude::*;
    assert!(!lanes.is_empty(), "at least one lane");
    assert_eq!(frags.len(), releases.len());
    let mut spec = Speculation::default();
    let mut n = 0;
    while n < frags.len() {
        let m = lanes.len().min(frags.len() - n);
        let (snap_len, snap_top) = (deposit.len(), deposit.top());
        // Set by the first lane when it is done: the batch's speculations stop as soon as
        // they are sure to be rejected (the top rose; a search visited the column of one
        // of its discs). The time they would still take is saved; the result of a stopped
        // settling is rejected in any case (`Cancel`).
        let cancel = std::sync::Arc::new(Cancel::default());
        for lane in &mut lanes[1..m] {
            lane.set_cancel(Some(cancel.clone()));
        }
        let snapshot: &Deposit = deposit;
        let outs: Vec<(Outcome, f64)> = lanes[..m]
            .par_iter_mut()
            .enumerate()
            .map(|(i, lane)| {
                let t = thread_cpu_seconds();
                let out = lane.settle(&frags[n + i], releases[n + i], snapshot);
                if i == 0 && m > 1 {
                    // The top as `Deposit::insert` will make it.
                    let world = lane.world();
                    let top = world
                        .iter()
                        .fold(snap_top, |top, &(_, y, r)| top.max(y + r));
                    let _ = cancel.ahead.set(world.iter().map(|d| d.0).collect());
                    if top != snap_top {
                        cancel.now.store(true, std::sync::atomic::Ordering::Relaxed);
                    }
                }
                (out, thread_cpu_seconds() - t)
            })
            .collect();
        for lane in &mut lanes[1..m] {
            lane.set_cancel(None);
        }
        spec.batches += 1;
        spec.speculated += (m - 1) as u64;
        spec.lane_seconds += outs.iter().map(|o| o.1).sum::<f64>();
        // On a free core per lane, the batch lasts as long as its slowest lane (a
        // speculation stopped under way counted until it stopped).
        spec.critical_seconds += outs.iter().map(|o| o.1).fold(0.0, f64::max);
        for (i, (out, _)) in outs.iter().enumerate() {
            if i > 0 && !spec.keeps(lanes[i].footprint(), deposit, snap_len, snap_top, m - i - 1) {
                break;
            }
            for &(x, y, r) in lanes[i].world() {
                deposit.insert(x, y, r);
            }
            commit(n, out, lanes[i].world(), lanes[i].contacts(), deposit);
            n += 1;
        }
    }
    spec
}
