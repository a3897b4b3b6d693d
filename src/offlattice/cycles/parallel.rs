//! The speculative parallel settling of `settling: Dynamics(parallel: true)` (issue 16):
//! the fragments of a generation (or the discs of the sedimentation) settled in batches,
//! one fragment per lane (thread) at once, each speculative result kept only when nothing
//! committed before it could have changed a bit of it, so that the output is the
//! sequential loop's for any number of threads.

use crate::io::output::thread_cpu_seconds;
use crate::offlattice::model::deposit::Deposit;
use crate::offlattice::settle::{Cancel, Footprint, Fragment, Outcome, Release, SettlingMethod};
use crate::scene::{OffLatticeScene, Settling};

/// The number of lanes a scene's settling runs on: the run's threads (rayon's pool), if the
/// scene asks for the parallel settling and there is more than one; None: the plain loop.
pub fn lanes_for(scene: &OffLatticeScene) -> Option<usize> {
    let asked = matches!(&scene.settling, Settling::Dynamics(p) if p.parallel);
    let threads = rayon::current_num_threads();
    (asked && threads > 1).then_some(threads)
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
/// the lane that settled it (its world positions and contacts).
pub fn settle_speculatively(
    lanes: &mut [Box<dyn SettlingMethod>],
    frags: &[Fragment],
    releases: &[Release],
    deposit: &mut Deposit,
    mut commit: impl FnMut(usize, &Outcome, &dyn SettlingMethod, &Deposit),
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
            if i > 0 {
                match still_valid(lanes[i].footprint(), deposit, snap_len, snap_top) {
                    Ok(()) => spec.accepted += 1,
                    Err(why) => {
                        match why {
                            Stale::Top => spec.rejected_top += 1,
                            Stale::Columns => spec.rejected_columns += 1,
                            Stale::Unknown => spec.rejected_unknown += 1,
                        }
                        spec.dropped += (m - i - 1) as u64;
                        break;
                    }
                }
            }
            for &(x, y, r) in lanes[i].world() {
                deposit.insert(x, y, r);
            }
            commit(n, out, &*lanes[i], deposit);
            n += 1;
        }
    }
    spec
}
